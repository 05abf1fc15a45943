# cosim: the co-simulation library (doorway include/cosim.h): the coupling
# loop (cosim.c), trajectories and summaries (traj.c), the reduced pipeline
# (reduced.c) and the fits (fit.c). Built from def structs; it links no
# scenario, JSON or plotting library.
add_library(burrow_cosim STATIC
  cosim.c
  traj.c
  reduced.c
  fit.c
  compare.c
  steer.c)
target_include_directories(burrow_cosim PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
                           PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(burrow_cosim PUBLIC burrow_robot burrow_media burrow_engine burrow_core
                      PRIVATE burrow_flags PkgConfig::GSL m)
