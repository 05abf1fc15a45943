# reduced: the reduced models and what they produce, without the rigid-body
# engine or the medium (doorway include/reduced.h): the hybrid stick-slip
# thrust model (exact, and its CVODE twin), bicycle / needle / tabulated
# needle kinematics, the actuator laws and roll schedules, trajectories and
# summaries, segment fits, the reduced pipeline, path comparison and the
# needle fit. It links core, SUNDIALS and GSL only.
add_library(burrow_reduced STATIC
  thrust.c
  thrust_cvode.c
  kinematics.c
  actuator.c
  traj.c
  fit.c
  reduced.c
  compare.c)
target_include_directories(burrow_reduced PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
                           PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(burrow_reduced PUBLIC burrow_core burrow_flags m
                      PRIVATE bw_sundials PkgConfig::GSL)
