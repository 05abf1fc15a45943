# app/scenario: the key table, loading and validating scenario files, the one
# scenario -> defs translation (spec_defs.c), the memory budget of a 3D run
add_library(burrow_app_scenario STATIC
  keys.c
  scenario.c
  spec_defs.c
  budget.c
  case.c)
target_include_directories(burrow_app_scenario PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(burrow_app_scenario PUBLIC burrow_cosim burrow_plan
                      PRIVATE PkgConfig::INIH burrow_flags m)
