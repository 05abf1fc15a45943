# app/dem: the DEM reference (LIGGGHTS): the body as one closed surface, the
# deck, running LIGGGHTS, reading what it wrote, the laws' series beside it
add_library(burrow_app_dem STATIC
  dem_deck.c
  dem_parse.c
  dem_run.c)
target_include_directories(burrow_app_dem PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(burrow_app_dem PUBLIC burrow_app_scenario PkgConfig::CJSON
                      PRIVATE burrow_app_output PkgConfig::QHULL burrow_flags m)
