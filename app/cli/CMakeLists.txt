# app/cli: the burrow command line — the command table, options, signals (the
# only owner of the stop flag, passed down), the commands, and the executable.
# Nothing else links it: its headers are visible to no other app target.
add_library(burrow_app_cli STATIC
  cli.c
  commands.c
  sweep_cmd.c
  dem_cmd.c
  dem_fit.c
  dem_plates_cmd.c
  validate.c
  plan_cmd.c
  target_run.c
  dem_cosim_cmd.c)
target_include_directories(burrow_app_cli PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(burrow_app_cli
                      PUBLIC burrow_app_scenario burrow_app_output burrow_app_target burrow_app_sweep burrow_app_dem
                             burrow_app_paper burrow_app_demcouple
                      PRIVATE PkgConfig::GSL OpenMP::OpenMP_C burrow_flags m)

add_executable(burrow main.c)
target_link_libraries(burrow PRIVATE burrow_app_cli burrow_flags)
# where the scripts, tests and docs find it: build/cosim/burrow
set_target_properties(burrow PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/cosim)
