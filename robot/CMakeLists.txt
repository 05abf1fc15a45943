# robot: reduced models (hybrid stick-slip thrust model), later geometry,
# actuators and kinematics
add_library(burrow_robot STATIC thrust.c thrust_cvode.c)
target_include_directories(burrow_robot PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(burrow_robot PUBLIC burrow_core PRIVATE bw_sundials m)
