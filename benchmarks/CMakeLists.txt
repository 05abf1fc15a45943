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

# benches.txt lists the programs for benchmarks/run (written after every bw_add_bench)
cmake_language(DEFER DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR} CALL bw_write_bench_list)
function(bw_write_bench_list)
  get_property(benches GLOBAL PROPERTY BW_BENCHES)
  list(JOIN benches "\n" text)
  file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/benches.txt "${text}\n")
endfunction()
bw_add_bench(bench_engine SOURCES bench_engine.c LIBS burrow_engine)
bw_add_bench(bench_media SOURCES bench_media.c LIBS burrow_media)
bw_add_bench(bench_thrust SOURCES bench_thrust.c LIBS burrow_robot OpenMP::OpenMP_C)
bw_add_bench(bench_cosim SOURCES bench_cosim.c LIBS burrow_app_output OpenMP::OpenMP_C)
target_compile_definitions(bench_cosim PRIVATE BW_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
bw_add_bench(bench_step SOURCES bench_step.c LIBS burrow_app_scenario)
target_compile_definitions(bench_step PRIVATE BW_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
bw_add_bench(bench_robot SOURCES bench_robot.c LIBS burrow_robot)
if(BURROW_MPI AND BW_MPIEXEC)
  bw_add_bench(bench_sweep_mpi SOURCES bench_sweep_mpi.c LIBS burrow_app_sweep burrow_app_output)
  target_include_directories(bench_sweep_mpi PRIVATE ${PROJECT_SOURCE_DIR}/app/sweep)
  target_compile_definitions(bench_sweep_mpi PRIVATE BW_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                             BW_BURROW="$<TARGET_FILE:burrow>" BW_MPIEXEC="${BW_MPIEXEC}")
  add_dependencies(bench_sweep_mpi burrow)
endif()
bw_add_bench(bench_target SOURCES bench_target.c LIBS burrow_app_scenario)
target_compile_definitions(bench_target PRIVATE BW_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
# Python's step(n) against C (a Python program; its wrapper runs it on the
# build tree's package)
if(BURROW_PYTHON)
  file(GENERATE OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/bench_python
       CONTENT "#!/bin/sh\nPYTHONPATH=${PROJECT_BINARY_DIR}/python BW_SOURCE_DIR=${PROJECT_SOURCE_DIR} exec ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/bench_python.py \"$@\"\n"
       FILE_PERMISSIONS OWNER_READ OWNER_WRITE OWNER_EXECUTE GROUP_READ GROUP_EXECUTE WORLD_READ WORLD_EXECUTE)
  set_property(GLOBAL APPEND PROPERTY BW_BENCHES bench_python)
endif()
