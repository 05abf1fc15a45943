# core: status codes, error messages, atomic output files, the version
# version.h from the project's VERSION (the one source), next to the headers
# once installed
configure_file(version.h.in ${CMAKE_CURRENT_BINARY_DIR}/include/version.h @ONLY)
add_library(burrow_core STATIC core.c)
target_include_directories(burrow_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
                           ${CMAKE_CURRENT_BINARY_DIR}/include)
find_package(Threads REQUIRED)
target_link_libraries(burrow_core PUBLIC burrow_flags m PRIVATE Threads::Threads)
