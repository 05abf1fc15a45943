# app/demcouple: the robot in a DEM bed (--model dem). The provider lives in
# burrow's own code and talks to LIGGGHTS in a separate process,
# burrow-dem-bed, built only when LIGGGHTS' C library is found (Debian
# libliggghts-dev: scripts/install-deps --dem).
add_library(burrow_app_demcouple STATIC dem_couple.c)
target_include_directories(burrow_app_demcouple PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(burrow_app_demcouple PUBLIC burrow_app_dem burrow_cosim burrow_robot
                      PRIVATE burrow_app_output burrow_flags m)

find_path(BW_LIGGGHTS_INCLUDE liggghts/library.h)
find_library(BW_LIGGGHTS_LIB liggghts)
if(BW_LIGGGHTS_INCLUDE AND BW_LIGGGHTS_LIB AND MPI_C_FOUND)
  add_executable(burrow-dem-bed dem_bed_server.c)
  target_include_directories(burrow-dem-bed PRIVATE ${BW_LIGGGHTS_INCLUDE})
  # LIGGGHTS' headers are not ours: no warnings flags beyond the defaults, and
  # its leaks at exit are its own (the server is not built with sanitizers)
  target_link_libraries(burrow-dem-bed PRIVATE ${BW_LIGGGHTS_LIB} MPI::MPI_C)
  set_target_properties(burrow-dem-bed PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/cosim)
  set(BW_DEM_BED $<TARGET_FILE:burrow-dem-bed> PARENT_SCOPE)
  set(BW_HAVE_DEM_BED 1 PARENT_SCOPE)
  message(STATUS "burrow: the robot in a DEM bed (burrow-dem-bed) ON")
else()
  set(BW_HAVE_DEM_BED 0 PARENT_SCOPE)
  message(STATUS "burrow: the robot in a DEM bed OFF (no LIGGGHTS library: scripts/install-deps --dem)")
endif()
