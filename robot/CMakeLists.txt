# robot: geometry, mass properties, reduced models (hybrid stick-slip thrust
# model, kinematics), actuators and controllers, and the robot built in the
# engine (assembly: robot -> engine, media)
add_library(burrow_robot STATIC
  geometry.c
  kinematics.c
  thrust.c
  thrust_cvode.c
  actuator.c
  assembly.c)
target_include_directories(burrow_robot PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(burrow_robot PUBLIC burrow_core burrow_engine burrow_media burrow_flags m
  PRIVATE bw_sundials)
