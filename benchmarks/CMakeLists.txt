# Benchmark programs: each prints a table and writes one JSON file of
# {name, metric, value, unit, repeats, note} records; benchmarks/run collects them.
# They are never registered as tests.

# bw_add_bench(NAME SOURCES... LIBS lib...)
function(bw_add_bench name)
  cmake_parse_arguments(B "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${B_SOURCES})
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(${name} PRIVATE ${B_LIBS} burrow_flags)
  set_property(GLOBAL APPEND PROPERTY BW_BENCHES ${name})
endfunction()
bw_add_bench(bench_thrust SOURCES bench_thrust.c LIBS burrow_robot OpenMP::OpenMP_C)
