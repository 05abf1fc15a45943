# robot: geometry, mass properties, the medium-facing mesh, and the robot
# built in the engine (assembly: robot -> engine, media), on the reduced
# models (thrust model, kinematics, actuator laws: reduced/)
add_library(burrow_robot STATIC
  geometry.c
  assembly.c)
target_include_directories(burrow_robot PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(burrow_robot PUBLIC burrow_reduced burrow_core burrow_engine burrow_media
                      burrow_flags m)
