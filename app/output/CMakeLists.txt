# app/output: result files (CSV, JSON, PNG plots), progress lines, output
# folders, VTK for ParaView, a run's files, the 3D run with its outputs
add_library(burrow_app_output STATIC
  outdir.c
  output.c
  run_files.c
  vtk.c
  cosim_cmd.c)
target_include_directories(burrow_app_output PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
# the snapshot writer's thread (vtk.c)
find_package(Threads REQUIRED)
target_link_libraries(burrow_app_output PUBLIC burrow_app_scenario PkgConfig::CJSON
                      PRIVATE PkgConfig::PLPLOT Threads::Threads burrow_flags m)
