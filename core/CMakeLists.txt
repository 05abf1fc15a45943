# core: status codes, error messages, atomic output files, spatial math
add_library(burrow_core STATIC core.c spatial.c)
target_include_directories(burrow_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(burrow_core PUBLIC burrow_flags m)
