# robot: geometry, mass properties, reduced models (hybrid stick-slip thrust
# model, kinematics)
add_library(burrow_robot STATIC
  geometry.c
  kinematics.c
  thrust.c
  thrust_cvode.c)
target_include_directories(burrow_robot PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(burrow_robot PUBLIC burrow_core burrow_flags m PRIVATE bw_sundials)
