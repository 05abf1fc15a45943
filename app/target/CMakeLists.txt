# app/target: steering to a target from a scenario (doorway include/target.h):
# the planner's def from the scenario and the closed loop in the co-simulation,
# shared by burrow plan, burrow run --target and benchmarks/bench_target
add_library(burrow_app_target STATIC target.c)
target_include_directories(burrow_app_target PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(burrow_app_target PUBLIC burrow_app_scenario PRIVATE burrow_flags m)
