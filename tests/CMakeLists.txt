find_package(doctest REQUIRED)
include(doctest)

# `#include <dempack/io/scenario.hpp>` and the other headers of dempack::scenario, as one regex.
list(JOIN DEMPACK_SCENARIO_HEADERS "|" DEMPACK_SCENARIO_INCLUDE_REGEX)
string(REPLACE "." "\\." DEMPACK_SCENARIO_INCLUDE_REGEX "${DEMPACK_SCENARIO_INCLUDE_REGEX}")

# One doctest executable per test family (tests/<family>/, mirroring include/dempack/<family>/),
# each linked with the shared doctest main. That main (the whole doctest implementation) is compiled
# once, not once per family: under ASan it cost as much as a heavy test file each time. Tests run
# in a scratch directory under the build tree so that files they write never land in the source tree.
add_library(dempack_doctest_main STATIC ${CMAKE_CURRENT_SOURCE_DIR}/main.cpp)
target_link_libraries(dempack_doctest_main PUBLIC doctest::doctest)
dempack_set_warnings(dempack_doctest_main)
set(DEMPACK_TEST_WORKDIR ${CMAKE_CURRENT_BINARY_DIR}/work)
file(MAKE_DIRECTORY ${DEMPACK_TEST_WORKDIR})
file(GLOB DEMPACK_TEST_FAMILIES RELATIVE ${CMAKE_CURRENT_SOURCE_DIR} CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*)
foreach(family IN LISTS DEMPACK_TEST_FAMILIES)
  if(NOT IS_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/${family} OR family STREQUAL "headers")
    continue()
  endif()
  file(GLOB_RECURSE sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${family}/*.cpp)
  if(NOT sources)
    continue()
  endif()
  set(target dempack_test_${family})
  add_executable(${target} ${sources})
  # A family whose sources include a scenario header links dempack::scenario, the others the core alone.
  set(library dempack::dempack)
  foreach(src IN LISTS sources)
    file(STRINGS ${src} scenario_includes REGEX "#include <(${DEMPACK_SCENARIO_INCLUDE_REGEX})>")
    if(scenario_includes)
      set(library dempack::scenario)
    endif()
  endforeach()
  target_link_libraries(${target} PRIVATE ${library} dempack_doctest_main)
  target_include_directories(${target} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_definitions(${target} PRIVATE
    DEMPACK_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    DEMPACK_BIN_DIR="${PROJECT_BINARY_DIR}/bin")
  dempack_set_warnings(${target})
  # A family that calls the program (through support/run_dempack.hpp) needs it built first; the
  # others compile alongside it.
  if(TARGET dempack_cli)
    foreach(src IN LISTS sources)
      file(STRINGS ${src} program_includes REGEX "#include \"support/run_dempack.hpp\"")
      if(program_includes)
        add_dependencies(${target} dempack_cli)
        break()
      endif()
    endforeach()
  endif()
  # A case that cannot run here (e.g. tests/liggghts/ without liggghts) prints DEMPACK_TEST_SKIPPED:
  # ctest reports it as skipped, not passed.
  # ctest -j starts the costliest tests first. On a fresh checkout (CI: no CTestCostData.txt yet)
  # it knows only COST: these families' cases run the program for up to minutes (under ASan), and
  # started last they would leave one core idle at the end.
  set(cost 1)
  if(family STREQUAL "study")
    set(cost 100)
  elseif(family MATCHES "^(pack|liggghts|solver)$")
    set(cost 50)
  endif()
  doctest_discover_tests(${target} WORKING_DIRECTORY ${DEMPACK_TEST_WORKDIR} TEST_PREFIX "${family}: "
                         PROPERTIES SKIP_REGULAR_EXPRESSION "DEMPACK_TEST_SKIPPED" COST ${cost})
endforeach()

# Every public header compiles on its own: one generated translation unit per header, compiled
# by a ctest entry (so a header that is not self-contained fails the suite). The core headers are
# compiled against dempack::dempack alone and must not include toml++; the scenario headers
# (DEMPACK_SCENARIO_HEADERS) against dempack::scenario.
file(GLOB_RECURSE DEMPACK_PUBLIC_HEADERS CONFIGURE_DEPENDS RELATIVE ${PROJECT_SOURCE_DIR}/include
     ${PROJECT_SOURCE_DIR}/include/dempack/*.hpp)
list(FILTER DEMPACK_PUBLIC_HEADERS EXCLUDE REGEX "/detail/")
set(DEMPACK_CORE_HEADER_TUS "")
set(DEMPACK_SCENARIO_HEADER_TUS "")
foreach(header IN LISTS DEMPACK_PUBLIC_HEADERS)
  string(MAKE_C_IDENTIFIER ${header} tu_name)
  set(tu ${CMAKE_CURRENT_BINARY_DIR}/headers/${tu_name}.cpp)
  set(content "#include <${header}>\n#include <${header}>  // twice: #pragma once works\n")
  if(header IN_LIST DEMPACK_SCENARIO_HEADERS)
    list(APPEND DEMPACK_SCENARIO_HEADER_TUS ${tu})
  else()
    string(APPEND content "#ifdef TOMLPLUSPLUS_H\n#error \"${header} includes toml++: only the headers of dempack::scenario may\"\n#endif\n")
    list(APPEND DEMPACK_CORE_HEADER_TUS ${tu})
  endif()
  file(CONFIGURE OUTPUT ${tu} CONTENT "${content}")
endforeach()
add_library(dempack_header_check OBJECT EXCLUDE_FROM_ALL ${DEMPACK_CORE_HEADER_TUS})
target_link_libraries(dempack_header_check PRIVATE dempack::dempack)
dempack_set_warnings(dempack_header_check)
add_library(dempack_scenario_header_check OBJECT EXCLUDE_FROM_ALL ${DEMPACK_SCENARIO_HEADER_TUS})
target_link_libraries(dempack_scenario_header_check PRIVATE dempack::scenario)
dempack_set_warnings(dempack_scenario_header_check)
add_test(NAME headers_self_contained
         COMMAND ${CMAKE_COMMAND} --build ${PROJECT_BINARY_DIR} --target dempack_header_check
                 dempack_scenario_header_check)
# Some 200 s of compiling, one header after another: started first, it runs beside the others.
set_tests_properties(headers_self_contained PROPERTIES RESOURCE_LOCK build_tree COST 200)

# The build without pack types (another compiler than GCC or Clang, or DEMPACK_NO_SIMD), where
# every law runs one contact at a time: example 3 (a whole packing, so the force loop and every law
# of its model are instantiated) compiles there too.
add_library(dempack_no_packs_check OBJECT EXCLUDE_FROM_ALL ${PROJECT_SOURCE_DIR}/examples/03_pack_in_your_code.cpp)
target_link_libraries(dempack_no_packs_check PRIVATE dempack::dempack)
target_compile_definitions(dempack_no_packs_check PRIVATE DEMPACK_NO_SIMD)
dempack_set_warnings(dempack_no_packs_check)
add_test(NAME "the library compiles without pack types (DEMPACK_NO_SIMD)"
         COMMAND ${CMAKE_COMMAND} --build ${PROJECT_BINARY_DIR} --target dempack_no_packs_check)
set_tests_properties("the library compiles without pack types (DEMPACK_NO_SIMD)" PROPERTIES
                     RESOURCE_LOCK build_tree COST 20)

# Concept diagnostics: each file of tests/diagnostics/ plugs a deliberately broken law straight into
# ContactModel. Its build must fail, and the compiler's output must carry the library's message
# naming what is missing (contact/concepts.hpp, check_*), not only the raw concept trace.
set(DEMPACK_BROKEN_LAWS
  "broken_cohesion\;a CohesionLaw needs .static double range"
  "broken_tangential\;a TangentialLaw needs a nested type State"
  "broken_normal\;a NormalLaw's evaluate.. must be noexcept and return NormalResult")
foreach(entry IN LISTS DEMPACK_BROKEN_LAWS)
  list(GET entry 0 name)
  list(GET entry 1 message)
  add_library(dempack_${name} OBJECT EXCLUDE_FROM_ALL ${CMAKE_CURRENT_SOURCE_DIR}/diagnostics/${name}.cxx)
  target_link_libraries(dempack_${name} PRIVATE dempack::dempack)
  add_test(NAME "concept diagnostics: ${name} names the missing member"
           COMMAND ${CMAKE_COMMAND} --build ${PROJECT_BINARY_DIR} --target dempack_${name})
  set_tests_properties("concept diagnostics: ${name} names the missing member" PROPERTIES
                       PASS_REGULAR_EXPRESSION "${message}" RESOURCE_LOCK build_tree)
endforeach()

# ctest splits a discovered doctest name at ';', and the entry would then run no case and pass:
# refuse such names.
add_test(NAME test_names_have_no_semicolons
         COMMAND ${CMAKE_COMMAND} -DDIR=${CMAKE_CURRENT_SOURCE_DIR} -P ${PROJECT_SOURCE_DIR}/cmake/check_test_names.cmake)

# Full JKR against LAMMPS' pair_style granular jkr (docs/VALIDATION.md): three head-on impacts;
# skipped (exit 77) where LAMMPS (lmp) is not installed.
find_program(DEMPACK_PYTHON3 python3)
if(DEMPACK_PYTHON3)
  add_test(NAME "lammps: full JKR impacts agree with pair_style granular jkr within 1%"
           COMMAND ${DEMPACK_PYTHON3} ${PROJECT_SOURCE_DIR}/bench/scripts/lammps_jkr_compare.py
                   --dempack $<TARGET_FILE:dempack_cli>)
  set_tests_properties("lammps: full JKR impacts agree with pair_style granular jkr within 1%"
                       PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 300 COST 50)
endif()
