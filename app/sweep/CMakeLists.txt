# app/sweep: sweep files, the point executor (OpenMP threads), resume
# records, MPI ranks (optional), CSV and plots of a sweep
add_library(burrow_app_sweep STATIC
  sweep.c
  sweep_models.c
  sweep_record.c
  sweep_mpi.c)
target_include_directories(burrow_app_sweep PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
                           PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(burrow_app_sweep PUBLIC burrow_app_scenario
                      PRIVATE burrow_app_output OpenMP::OpenMP_C burrow_flags m)
if(BURROW_MPI)
  target_link_libraries(burrow_app_sweep PRIVATE MPI::MPI_C)
  target_compile_definitions(burrow_app_sweep PRIVATE BW_HAVE_MPI)
endif()
