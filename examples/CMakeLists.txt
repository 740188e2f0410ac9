# The dempack program: one executable, one source file per subcommand.
file(GLOB DEMPACK_CLI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/dempack/*.cpp)
# The build's identity (commit, compiler, flags) for summary.json and `dempack version`, made again
# at every build: a program relinked during a long study says which code made each result.
string(TOUPPER "${CMAKE_BUILD_TYPE}" DEMPACK_BUILD_TYPE_UPPER)
set(DEMPACK_BUILD_DESCRIPTION
    "${CMAKE_CXX_COMPILER_ID} ${CMAKE_CXX_COMPILER_VERSION} ${CMAKE_BUILD_TYPE} ${CMAKE_CXX_FLAGS} ${CMAKE_CXX_FLAGS_${DEMPACK_BUILD_TYPE_UPPER}}")
set(DEMPACK_BUILD_ID_SOURCE ${CMAKE_CURRENT_BINARY_DIR}/build_id.cpp)
set(DEMPACK_BUILD_ID_ARGS -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DOUT=${DEMPACK_BUILD_ID_SOURCE}
    "-DDESCRIPTION=${DEMPACK_BUILD_DESCRIPTION}" -P ${PROJECT_SOURCE_DIR}/cmake/build_id.cmake)
execute_process(COMMAND ${CMAKE_COMMAND} ${DEMPACK_BUILD_ID_ARGS})   # so that the file exists at configure time
add_custom_target(dempack_build_id COMMAND ${CMAKE_COMMAND} ${DEMPACK_BUILD_ID_ARGS} BYPRODUCTS ${DEMPACK_BUILD_ID_SOURCE}
                  COMMENT "" VERBATIM)
add_executable(dempack_cli ${DEMPACK_CLI_SOURCES} ${DEMPACK_BUILD_ID_SOURCE})
add_dependencies(dempack_cli dempack_build_id)
# pack, bench and collide each instantiate the solver for every row of the model table. Compiled
# as one translation unit they instantiate and optimise it once, not three times: 160 s of
# compiling instead of 320 s under the sanitizers (2026-12-21), which CI pays on top of release.
set_source_files_properties(dempack/pack.cpp dempack/bench.cpp dempack/collide.cpp PROPERTIES UNITY_GROUP solver_commands)
set_target_properties(dempack_cli PROPERTIES UNITY_BUILD ON UNITY_BUILD_MODE GROUP)
set_target_properties(dempack_cli PROPERTIES OUTPUT_NAME dempack)
target_link_libraries(dempack_cli PRIVATE dempack::scenario)   # the core and the TOML scenario reader
dempack_set_warnings(dempack_cli)
# The figure script goes next to the program, which runs it at the end of pack, analyze and study.
configure_file(${PROJECT_SOURCE_DIR}/scripts/dempack_plot.py ${CMAKE_RUNTIME_OUTPUT_DIRECTORY}/dempack_plot.py COPYONLY)

# Small numbered programs that users copy from: the core library alone.
file(GLOB DEMPACK_EXAMPLES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/[0-9][0-9]_*.cpp)
foreach(src IN LISTS DEMPACK_EXAMPLES)
  get_filename_component(name ${src} NAME_WE)
  add_executable(example_${name} ${src})
  target_link_libraries(example_${name} PRIVATE dempack::dempack)
  dempack_set_warnings(example_${name})
endforeach()
