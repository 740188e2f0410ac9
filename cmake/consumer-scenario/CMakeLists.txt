# A separate project that reads a scenario file with an installed dempack: the scenario component
# (dempack::scenario: the core and toml++).
cmake_minimum_required(VERSION 3.25)
project(dempack_scenario_consumer LANGUAGES CXX)
find_package(dempack CONFIG REQUIRED COMPONENTS scenario)
add_executable(scenario_consumer main.cpp)
target_link_libraries(scenario_consumer PRIVATE dempack::scenario)
