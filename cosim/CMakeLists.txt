# cosim: the co-simulation library (doorway include/cosim.h): the coupling
# loop (cosim.c) and the 3D steering balance (steer.c), on the robot, the
# medium and the reduced models. Built from def structs; it links no
# scenario, JSON or plotting library.
add_library(burrow_cosim STATIC
  cosim.c
  steer.c
  turn_table.c)
target_include_directories(burrow_cosim PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
                           PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(burrow_cosim PUBLIC burrow_robot burrow_reduced burrow_media burrow_engine burrow_core
                      PRIVATE burrow_flags PkgConfig::GSL m)
