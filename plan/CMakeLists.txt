# plan: steering to a target (doorway include/plan.h): A* over duty-cycled
# arcs of the tabulated needle model, obstacles and limits. Engine-free: it
# needs the reduced kinematics only.
add_library(burrow_plan STATIC plan.c)
target_include_directories(burrow_plan PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(burrow_plan PUBLIC burrow_robot burrow_core PRIVATE burrow_flags m)
