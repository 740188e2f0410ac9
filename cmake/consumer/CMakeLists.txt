# A separate project that uses an installed dempack, as a user's project would: the header-only
# core alone (dempack::dempack needs Eigen and OpenMP, not toml++).
cmake_minimum_required(VERSION 3.25)
project(dempack_consumer LANGUAGES CXX)
find_package(dempack CONFIG REQUIRED)
get_target_property(dempack_links dempack::dempack INTERFACE_LINK_LIBRARIES)
if(dempack_links MATCHES "toml")
  message(FATAL_ERROR "dempack::dempack links ${dempack_links}: the core must not need toml++")
endif()
add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE dempack::dempack)
