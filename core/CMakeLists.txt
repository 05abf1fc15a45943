# core: status codes, error messages, atomic output files
add_library(burrow_core STATIC core.c)
target_include_directories(burrow_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
find_package(Threads REQUIRED)
target_link_libraries(burrow_core PUBLIC burrow_flags m Threads::Threads)
