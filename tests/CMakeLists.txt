# Unit tests (cmocka), one program per module file; integration tests run the
# burrow binary over scenarios/.
bw_require_pkg(CMOCKA cmocka libcmocka-dev)

# bw_add_test(NAME SOURCES... LIBS lib...)
function(bw_add_test name)
  cmake_parse_arguments(T "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${T_SOURCES})
  target_link_libraries(${name} PRIVATE ${T_LIBS} PkgConfig::CMOCKA burrow_flags)
  add_test(NAME ${name} COMMAND ${name})
  set_tests_properties(${name} PROPERTIES ENVIRONMENT
    "BW_SOURCE_DIR=${PROJECT_SOURCE_DIR};BW_BINARY_DIR=${PROJECT_BINARY_DIR};ASAN_OPTIONS=detect_leaks=1")
endfunction()

bw_add_test(test_core SOURCES test_core.c LIBS burrow_core)
bw_add_test(test_spatial SOURCES test_spatial.c LIBS burrow_core)
# tests of the application link the app target they test; tests of library
# or module internals name the private headers they need explicitly
bw_add_test(test_scenario SOURCES test_scenario.c LIBS burrow_app_scenario)
bw_add_test(test_vtk SOURCES test_vtk.c LIBS burrow_app_output)
bw_add_test(test_plot_legend SOURCES test_plot_legend.c LIBS burrow_app_output)
bw_add_test(test_cosim SOURCES test_cosim.c LIBS burrow_app_sweep burrow_app_output)
target_include_directories(test_cosim PRIVATE ${PROJECT_SOURCE_DIR}/app/sweep ${PROJECT_SOURCE_DIR}/reduced)
# the loop from a def built in C: the library alone, no scenario file
bw_add_test(test_cosim_def SOURCES test_cosim_def.c LIBS burrow_cosim)
find_package(Threads REQUIRED)
bw_add_test(test_cosim_step SOURCES test_cosim_step.c LIBS burrow_cosim Threads::Threads)

# the application's layers: no app/ module but the command line uses its headers
add_test(NAME app_layers COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/app_layers.sh ${PROJECT_SOURCE_DIR})
# command-line tests over the burrow binary
add_test(NAME cli COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli.sh $<TARGET_FILE:burrow> ${PROJECT_SOURCE_DIR})
add_test(NAME cli_reliability COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli_reliability.sh $<TARGET_FILE:burrow> ${PROJECT_SOURCE_DIR})
add_test(NAME cli_safety COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli_safety.sh $<TARGET_FILE:burrow> ${PROJECT_SOURCE_DIR})
add_test(NAME scenarios_3d COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/scenarios_3d.sh $<TARGET_FILE:burrow> ${PROJECT_SOURCE_DIR})
add_test(NAME cli_target COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli_target.sh $<TARGET_FILE:burrow> ${PROJECT_SOURCE_DIR})
# every burrow command README.md and docs/*.md show, run as written (or as
# their docs-commands marker says: shortened, an expected exit code, skipped)
add_test(NAME docs_commands COMMAND ${BW_PYTHON_FOR_TOOLS} ${CMAKE_CURRENT_SOURCE_DIR}/docs_commands.py
         $<TARGET_FILE:burrow> ${PROJECT_SOURCE_DIR})
set_tests_properties(docs_commands PROPERTIES TIMEOUT 600 COST 500)
# the DEM calibration refitted from the checked-in docs/dem/ (no LIGGGHTS)
add_test(NAME dem_refit COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/dem_refit.sh $<TARGET_FILE:burrow> ${PROJECT_SOURCE_DIR})
set_tests_properties(dem_refit PROPERTIES ENVIRONMENT "BW_PYTHON=${BW_PYTHON_FOR_TOOLS}")
# the DEM convergence page rebuilt from the checked-in docs/dem-convergence/ (no LIGGGHTS)
add_test(NAME dem_convergence_report COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/dem_convergence_report.sh ${PROJECT_SOURCE_DIR})
set_tests_properties(cli PROPERTIES ENVIRONMENT "ASAN_OPTIONS=detect_leaks=1")
bw_add_test(test_kinematics SOURCES test_kinematics.c LIBS burrow_reduced)
bw_add_test(test_strokes SOURCES test_strokes.c LIBS burrow_reduced)
bw_add_test(test_plan SOURCES test_plan.c LIBS burrow_plan)
bw_add_test(test_geometry SOURCES test_geometry.c LIBS burrow_robot)
bw_add_test(test_media SOURCES test_media.c LIBS burrow_media)
bw_add_test(test_media_rft SOURCES test_media_rft.c LIBS burrow_media)
bw_add_test(test_rft_table SOURCES test_rft_table.c LIBS burrow_media)
bw_add_test(test_media_mesh SOURCES test_media_mesh.c LIBS burrow_media)
# Assimp's own leak when it refuses an ASCII STL is suppressed (tests/fuzz/lsan.supp)
set_tests_properties(test_media_mesh PROPERTIES ENVIRONMENT
  "BW_SOURCE_DIR=${PROJECT_SOURCE_DIR};ASAN_OPTIONS=detect_leaks=1;LSAN_OPTIONS=suppressions=${CMAKE_CURRENT_SOURCE_DIR}/fuzz/lsan.supp:print_suppressions=0")
bw_add_test(test_media_disturbed SOURCES test_media_disturbed.c LIBS burrow_media)
bw_add_test(test_media_shim SOURCES test_media_shim.c fail_new.cpp LIBS burrow_media)
# a 3D run whose map runs out of memory stops with its files (fail_new.cpp)
bw_add_test(test_cosim_oom SOURCES test_cosim_oom.c fail_new.cpp LIBS burrow_app_output)
bw_add_test(test_engine SOURCES test_engine.c LIBS burrow_engine)
bw_add_test(test_engine_collide SOURCES test_engine_collide.c LIBS burrow_engine)
bw_add_test(test_engine_threads SOURCES test_engine_threads.c LIBS burrow_engine OpenMP::OpenMP_C)
bw_add_test(test_engine_failure SOURCES test_engine_failure.c LIBS burrow_engine OpenMP::OpenMP_C)
set_tests_properties(test_engine_failure PROPERTIES ENVIRONMENT
  "ASAN_OPTIONS=detect_leaks=1;LSAN_OPTIONS=suppressions=${CMAKE_CURRENT_SOURCE_DIR}/lsan_ode_failure.supp")
bw_add_test(test_coupling SOURCES test_coupling.c LIBS burrow_app_scenario OpenMP::OpenMP_C)
bw_add_test(test_robot_check1d_rear SOURCES test_robot_check1d.c LIBS burrow_robot)
target_compile_definitions(test_robot_check1d_rear PRIVATE BW_CHECK1D_SIDE=0)
bw_add_test(test_robot_check1d_front SOURCES test_robot_check1d.c LIBS burrow_robot)
target_compile_definitions(test_robot_check1d_front PRIVATE BW_CHECK1D_SIDE=1)
bw_add_test(test_robot SOURCES test_robot.c LIBS burrow_robot OpenMP::OpenMP_C)
bw_add_test(test_thrust SOURCES test_thrust.c LIBS burrow_reduced)
bw_add_test(test_steer SOURCES test_steer.c LIBS burrow_cosim PkgConfig::GSL)
bw_add_test(test_steer3d SOURCES test_steer3d.c LIBS burrow_app_scenario PkgConfig::GSL)
bw_add_test(test_spin3d SOURCES test_spin3d.c LIBS burrow_app_scenario)

# sweeps past one process: shards and merges, resume records (always), and
# the same sweep over 2 and 3 MPI ranks with kills (when MPI is built in)
add_test(NAME sweep_shards COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/sweep_cluster.sh $<TARGET_FILE:burrow>
         ${PROJECT_SOURCE_DIR} shards)
set_tests_properties(sweep_shards PROPERTIES ENVIRONMENT "ASAN_OPTIONS=detect_leaks=1")
if(BURROW_MPI)
  if(NOT BW_MPIEXEC)
    message(FATAL_ERROR "mpirun not found: install the Debian package openmpi-bin (scripts/install-deps)")
  endif()
  add_test(NAME sweep_mpi COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/sweep_cluster.sh $<TARGET_FILE:burrow>
           ${PROJECT_SOURCE_DIR} mpi ${BW_MPIEXEC})
  set_tests_properties(sweep_mpi PROPERTIES ENVIRONMENT "ASAN_OPTIONS=detect_leaks=1" RUN_SERIAL ON)
endif()
# burrow compare in 3D: path errors, the needle fit, a short co-simulation
bw_add_test(test_compare3d SOURCES test_compare3d.c LIBS burrow_app_scenario)
# the two longest programs (about 400 and 150 s under the sanitizers) start
# first, so that on a fresh build (no timings recorded yet) they run beside
# the others instead of after them
set_tests_properties(test_compare3d PROPERTIES COST 1000)

# fuzzing: the harnesses of tests/fuzz built with clang in their own build
# directory and run ~20 s each, the key combinations for a fixed number of
# executions (skipped when clang is not installed)
if(BURROW_FUZZ)
  add_subdirectory(fuzz)
else()
  set(BW_FUZZ_DIR ${PROJECT_BINARY_DIR}/fuzz)
  set(BW_FUZZ_SECS 20 CACHE STRING "seconds each fuzz harness runs in make test")
  add_test(NAME fuzz_build COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/fuzz/run.sh build
           ${PROJECT_SOURCE_DIR} ${BW_FUZZ_DIR})
  set_tests_properties(fuzz_build PROPERTIES FIXTURES_SETUP fuzz SKIP_RETURN_CODE 77 TIMEOUT 900)
  foreach(h scenario sweep mesh)
    add_test(NAME fuzz_${h} COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/fuzz/run.sh run ${h}
             ${PROJECT_SOURCE_DIR} ${BW_FUZZ_DIR} ${BW_FUZZ_SECS})
    set_tests_properties(fuzz_${h} PROPERTIES FIXTURES_REQUIRED fuzz SKIP_RETURN_CODE 77
                         TIMEOUT 300)
  endforeach()
  # random --set combinations over every key: bounded by executions, not by
  # time, so the same inputs run on any machine
  set(BW_FUZZ_KEYS_RUNS 1000 CACHE STRING "executions of the key-combination harness in make test")
  add_test(NAME fuzz_keys COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/fuzz/run.sh runs keys
           ${PROJECT_SOURCE_DIR} ${BW_FUZZ_DIR} ${BW_FUZZ_KEYS_RUNS})
  set_tests_properties(fuzz_keys PROPERTIES FIXTURES_REQUIRED fuzz SKIP_RETURN_CODE 77 TIMEOUT 600)
endif()

# the DEM reference: the body, the deck, the readers (a checked-in LIGGGHTS
# run in tests/data/dem); the tiny-bed smoke run needs liggghts (skipped
# without it: exit 77)
bw_add_test(test_dem SOURCES test_dem.c LIBS burrow_app_dem burrow_app_cli)
add_test(NAME dem_smoke COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/dem_smoke.sh $<TARGET_FILE:burrow>)
set_tests_properties(dem_smoke PROPERTIES SKIP_RETURN_CODE 77 ENVIRONMENT "ASAN_OPTIONS=detect_leaks=1")

# the installed library: cmake --install into a fresh prefix, then every
# public header alone in C and C++ (and the exported symbols), the example
# built through pkg-config and through find_package(burrow) and run against
# the installed command
if(BURROW_SHARED)
  set(BW_TEST_PREFIX ${PROJECT_BINARY_DIR}/test-install/prefix)
  set(bw_san 0)
  if(BURROW_SANITIZE)
    set(bw_san 1)
  endif()
  add_test(NAME install_prefix COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/install.sh prefix
           ${PROJECT_BINARY_DIR} ${BW_TEST_PREFIX})
  set_tests_properties(install_prefix PROPERTIES FIXTURES_SETUP installed)
  add_test(NAME public_headers COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/install.sh headers
           ${PROJECT_SOURCE_DIR} ${BW_TEST_PREFIX} ${CMAKE_C_COMPILER} ${CMAKE_CXX_COMPILER} ${bw_san})
  add_test(NAME install_pkgconfig COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/install.sh pkgconfig
           ${PROJECT_SOURCE_DIR} ${BW_TEST_PREFIX} ${CMAKE_C_COMPILER} ${bw_san})
  add_test(NAME install_find_package COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/install.sh cmake
           ${PROJECT_SOURCE_DIR} ${BW_TEST_PREFIX} ${CMAKE_C_COMPILER} ${bw_san})
  set_tests_properties(public_headers install_pkgconfig install_find_package PROPERTIES
                       FIXTURES_REQUIRED installed
                       ENVIRONMENT "ASAN_OPTIONS=detect_leaks=1;BW_PYTHON=${BW_PYTHON_FOR_TOOLS}")
endif()

# the Python package (pytest): from the build tree against the command line,
# and imported from the installed tree. A sanitized libburrow.so needs the
# sanitizer runtimes loaded first into the interpreter (LD_PRELOAD), and
# Python's own allocations at exit are not burrow's leaks.
if(BURROW_PYTHON)
  execute_process(COMMAND ${Python3_EXECUTABLE} -c "import pytest" RESULT_VARIABLE bw_rc
                  OUTPUT_QUIET ERROR_QUIET)
  if(NOT bw_rc EQUAL 0)
    message(FATAL_ERROR "pytest not found for ${Python3_EXECUTABLE}: install the Debian package "
                        "python3-pytest (scripts/install-deps), or configure with -DBURROW_PYTHON=OFF")
  endif()
  set(bw_py_env "PYTHONPATH=${PROJECT_BINARY_DIR}/python" "PYTHONDONTWRITEBYTECODE=1"
      "BW_SOURCE_DIR=${PROJECT_SOURCE_DIR}"
      "BW_BINARY_DIR=${PROJECT_BINARY_DIR}")
  if(BURROW_SANITIZE)
    execute_process(COMMAND ${CMAKE_C_COMPILER} -print-file-name=libasan.so
                    OUTPUT_VARIABLE bw_asan OUTPUT_STRIP_TRAILING_WHITESPACE)
    execute_process(COMMAND ${CMAKE_C_COMPILER} -print-file-name=libubsan.so
                    OUTPUT_VARIABLE bw_ubsan OUTPUT_STRIP_TRAILING_WHITESPACE)
    list(APPEND bw_py_env "LD_PRELOAD=${bw_asan}:${bw_ubsan}" "ASAN_OPTIONS=detect_leaks=0")
  endif()
  add_test(NAME python COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider
           ${PROJECT_SOURCE_DIR}/python/tests)
  set_tests_properties(python PROPERTIES ENVIRONMENT "${bw_py_env}" TIMEOUT 900)
  add_test(NAME install_python COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/install.sh python
           ${PROJECT_SOURCE_DIR} ${BW_TEST_PREFIX} ${Python3_EXECUTABLE} ${BURROW_PYTHON_INSTALL_DIR})
  list(REMOVE_AT bw_py_env 0)  # not the build tree: the installed package
  set_tests_properties(install_python PROPERTIES FIXTURES_REQUIRED installed ENVIRONMENT "${bw_py_env}")
endif()
# the robot in a DEM bed on a tiny bed (skipped without burrow-dem-bed)
bw_add_test(test_dem_couple SOURCES test_dem_couple.c LIBS burrow_app_demcouple burrow_app_dem)
if(BW_HAVE_DEM_BED)
  target_compile_definitions(test_dem_couple PRIVATE "BW_DEM_BED=\"${BW_DEM_BED}\"")
endif()
add_test(NAME cli_dem_cosim COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli_dem_cosim.sh $<TARGET_FILE:burrow> ${PROJECT_SOURCE_DIR})
set_tests_properties(cli_dem_cosim PROPERTIES SKIP_RETURN_CODE 77 ENVIRONMENT "ASAN_OPTIONS=detect_leaks=1")
