# The examples built against an installed burrow:
#   cmake -S examples -B build-examples -DCMAKE_PREFIX_PATH=/usr/local
#   cmake --build build-examples
cmake_minimum_required(VERSION 3.16)
project(burrow_examples LANGUAGES C)
find_package(burrow 0.1 REQUIRED)
add_executable(run_scenario run_scenario.c)
set_target_properties(run_scenario PROPERTIES C_STANDARD 11 C_STANDARD_REQUIRED ON C_EXTENSIONS OFF)
target_link_libraries(run_scenario PRIVATE burrow::burrow)
