cmake_minimum_required(VERSION 3.25)
project(dempack VERSION 0.1.0 LANGUAGES CXX
        DESCRIPTION "Header-only DEM library for packing of cohesive micro-sized spheres")

include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

option(DEMPACK_ENABLE_OPENMP "Link OpenMP through dempack::dempack" ON)
option(DEMPACK_BUILD_TESTS "Build the doctest suite" ${PROJECT_IS_TOP_LEVEL})
option(DEMPACK_BUILD_EXAMPLES "Build the dempack program and the numbered examples" ${PROJECT_IS_TOP_LEVEL})
option(DEMPACK_BUILD_BENCHMARKS "Build the Google Benchmark microbenchmarks" ${PROJECT_IS_TOP_LEVEL})

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
if(DEMPACK_ENABLE_OPENMP)
  find_package(OpenMP REQUIRED COMPONENTS CXX)
endif()
# Scenario files are TOML (toml++, Debian's libtomlplusplus-dev): only dempack::scenario needs it.
# The program and the tests use it; a library-only build makes dempack::scenario when toml++ is there.
if(DEMPACK_BUILD_EXAMPLES OR DEMPACK_BUILD_TESTS)
  find_package(tomlplusplus 3 REQUIRED)
else()
  find_package(tomlplusplus 3 QUIET)
endif()

# The library: headers only, needing Eigen and OpenMP alone. Warning flags never go on this target
# (they would leak into users' builds); they live in cmake/dempack_warnings.cmake for our own
# executables.
add_library(dempack INTERFACE)
add_library(dempack::dempack ALIAS dempack)
target_compile_features(dempack INTERFACE cxx_std_20)
target_include_directories(dempack INTERFACE
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(dempack INTERFACE Eigen3::Eigen)
# Same input, same bits, on every platform: a compiler that fuses a * b + c into one FMA (GCC and
# Clang do where the target has FMA: aarch64, -march=native on x86) rounds once instead of twice,
# and the drawn radii, the placements and every force change. Not a warning flag: it is part of
# what the headers promise, so it travels to users' builds with the target.
target_compile_options(dempack INTERFACE $<$<COMPILE_LANG_AND_ID:CXX,GNU,Clang,AppleClang>:-ffp-contract=off>)
if(DEMPACK_ENABLE_OPENMP)
  target_link_libraries(dempack INTERFACE OpenMP::OpenMP_CXX)
endif()

# The TOML scenario layer on top of it: io/scenario.hpp, io/study.hpp and study/report.hpp (the
# headers that include toml++). Link dempack::scenario instead of dempack::dempack to read scenario
# files.
if(tomlplusplus_FOUND)
  add_library(dempack_scenario INTERFACE)
  add_library(dempack::scenario ALIAS dempack_scenario)
  set_target_properties(dempack_scenario PROPERTIES EXPORT_NAME scenario)
  target_link_libraries(dempack_scenario INTERFACE dempack tomlplusplus::tomlplusplus)
  set(DEMPACK_HAVE_SCENARIO ON)
  # Its headers (relative to include/): the only ones that may include toml++ (tests/CMakeLists.txt
  # checks that no other header does).
  set(DEMPACK_SCENARIO_HEADERS dempack/io/scenario.hpp dempack/io/study.hpp dempack/study/report.hpp)
else()
  set(DEMPACK_HAVE_SCENARIO OFF)
  message(STATUS "dempack: toml++ not found, dempack::scenario (the TOML scenario reader) is not built")
endif()

# Every executable of ours lands in build/<preset>/bin/.
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
list(APPEND CMAKE_MODULE_PATH ${PROJECT_SOURCE_DIR}/cmake)
include(dempack_warnings)

if(DEMPACK_BUILD_EXAMPLES)
  add_subdirectory(examples)
endif()
if(DEMPACK_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(DEMPACK_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()

# Install: headers, the exported INTERFACE target and a package config. A header-only package is
# architecture independent, so the config goes under share/.
install(DIRECTORY include/dempack DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(TARGETS dempack EXPORT dempackTargets)
set(DEMPACK_CMAKE_DIR ${CMAKE_INSTALL_DATADIR}/cmake/dempack)
install(EXPORT dempackTargets NAMESPACE dempack:: DESTINATION ${DEMPACK_CMAKE_DIR})
if(DEMPACK_HAVE_SCENARIO)
  # A separate export set, so that dempackConfig.cmake loads it only when toml++ is found.
  install(TARGETS dempack_scenario EXPORT dempackScenarioTargets)
  install(EXPORT dempackScenarioTargets NAMESPACE dempack:: DESTINATION ${DEMPACK_CMAKE_DIR})
endif()
configure_package_config_file(cmake/dempackConfig.cmake.in
  ${PROJECT_BINARY_DIR}/dempackConfig.cmake INSTALL_DESTINATION ${DEMPACK_CMAKE_DIR})
write_basic_package_version_file(${PROJECT_BINARY_DIR}/dempackConfigVersion.cmake
  COMPATIBILITY SameMajorVersion ARCH_INDEPENDENT)
install(FILES ${PROJECT_BINARY_DIR}/dempackConfig.cmake ${PROJECT_BINARY_DIR}/dempackConfigVersion.cmake
  DESTINATION ${DEMPACK_CMAKE_DIR})
