# cosim: scenario files, the coupling loop, outputs, comparisons, sweeps and
# the burrow command. The only module that sees every other one.
add_library(burrow_cosim STATIC
  keys.c
  scenario.c
  cli.c
  output.c
  fit.c
  sweep.c
  sweep_models.c
  models.c
  run.c
  commands.c
  vtk.c
  cosim_out.c
  validate.c
  coupling.c
  app/dem_deck.c
  app/dem_parse.c
  app/dem_run.c
  app/dem_cmd.c
  app/dem_fit.c)
target_include_directories(burrow_cosim PUBLIC ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_CURRENT_SOURCE_DIR}/app)
target_link_libraries(burrow_cosim PUBLIC burrow_robot burrow_media burrow_engine burrow_core PkgConfig::INIH PkgConfig::CJSON
                      PkgConfig::PLPLOT PkgConfig::GSL PkgConfig::QHULL OpenMP::OpenMP_C m)

add_executable(burrow main.c)
target_link_libraries(burrow PRIVATE burrow_cosim burrow_flags)
