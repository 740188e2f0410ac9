# The dempack program: one executable, one source file per subcommand.
file(GLOB DEMPACK_CLI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/dempack/*.cpp)
add_executable(dempack_cli ${DEMPACK_CLI_SOURCES})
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
