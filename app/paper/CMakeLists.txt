# app/paper: the paper's statements (facts), the readings factorial
add_library(burrow_app_paper STATIC
  paper.c
  readings.c)
target_include_directories(burrow_app_paper PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(burrow_app_paper PUBLIC burrow_app_scenario
                      PRIVATE OpenMP::OpenMP_C burrow_flags m)
