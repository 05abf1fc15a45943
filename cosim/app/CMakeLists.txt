# cosim/app: the application around the co-simulation library — scenario keys
# and files, the one scenario -> defs translation, the command line and its
# commands, output files, plots, VTK, sweeps and validation — and the burrow
# executable. Its headers are private: tests that need them add this folder.
add_library(burrow_app STATIC
  keys.c
  scenario.c
  spec_defs.c
  budget.c
  cli.c
  outdir.c
  output.c
  run_files.c
  sweep.c
  sweep_models.c
  sweep_record.c
  sweep_mpi.c
  sweep_cmd.c
  commands.c
  vtk.c
  cosim_cmd.c
  validate.c
  paper.c
  readings.c
  dem_deck.c
  dem_parse.c
  dem_run.c
  dem_cmd.c
  dem_fit.c
  case.c)
target_include_directories(burrow_app PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
# the snapshot writer's thread (vtk.c)
find_package(Threads REQUIRED)
target_link_libraries(burrow_app PUBLIC burrow_cosim PkgConfig::INIH PkgConfig::CJSON
                      PRIVATE PkgConfig::PLPLOT PkgConfig::GSL PkgConfig::QHULL OpenMP::OpenMP_C Threads::Threads burrow_flags m)

if(BURROW_MPI)
  target_link_libraries(burrow_app PRIVATE MPI::MPI_C)
  target_compile_definitions(burrow_app PRIVATE BW_HAVE_MPI)
endif()

add_executable(burrow main.c)
target_include_directories(burrow PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(burrow PRIVATE burrow_app burrow_flags)
# where the scripts and docs find it: build/cosim/burrow
set_target_properties(burrow PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/cosim)
