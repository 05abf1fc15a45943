cmake_minimum_required(VERSION 3.25)
project(burrow VERSION 0.1.0 LANGUAGES C CXX)

# ---- options ----
option(BURROW_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(BURROW_NATIVE "Optimise for this machine (-march=native)" OFF)
# cluster sweeps over MPI ranks: on by default when an MPI library is found
find_package(MPI COMPONENTS C QUIET)
option(BURROW_MPI "Cluster sweeps over MPI ranks (OpenMPI)" ${MPI_C_FOUND})
option(BURROW_FUZZ "Build the libFuzzer harnesses of tests/fuzz (clang only)" OFF)
# the installed library: libburrow.so beside the static module libraries the
# burrow executable and the tests link
option(BURROW_SHARED "Build the shared library libburrow.so (needed by the Python package)" ON)

set(CMAKE_C_STANDARD 11)
set(CMAKE_C_STANDARD_REQUIRED ON)
set(CMAKE_C_EXTENSIONS OFF)
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

# warnings for every target of this project (C only: the OctoMap shim keeps
# the library's own headers quiet with SYSTEM includes)
# snprintf truncation is intended wherever it is used (messages, labels)
set(BW_WARN -Wall -Wextra -Wpedantic $<$<COMPILE_LANG_AND_ID:C,GNU>:-Wno-format-truncation>
    $<$<COMPILE_LANGUAGE:C>:-Wmissing-prototypes>)
if(DEFINED ENV{CI})
  list(APPEND BW_WARN -Werror)
endif()
add_library(burrow_flags INTERFACE)
# -ffp-contract=off: no fused multiply-add contraction, so results are the
# same bytes on every machine and compiler mode (C_EXTENSIONS OFF implies it
# for GCC's C, but C++ and -march=native builds would not; say it)
target_compile_options(burrow_flags INTERFACE ${BW_WARN} -fno-math-errno -ffp-contract=off)
if(BURROW_NATIVE)
  target_compile_options(burrow_flags INTERFACE -march=native)
endif()
if(BURROW_SANITIZE)
  target_compile_options(burrow_flags INTERFACE -fsanitize=address,undefined
                         -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  target_link_options(burrow_flags INTERFACE -fsanitize=address,undefined)
endif()
if(BURROW_FUZZ)
  if(NOT CMAKE_C_COMPILER_ID MATCHES "Clang" OR NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "BURROW_FUZZ=ON needs clang (Debian package clang): "
                        "cmake -DCMAKE_C_COMPILER=clang -DCMAKE_CXX_COMPILER=clang++ -DBURROW_FUZZ=ON")
  endif()
  # every burrow target instrumented for coverage and checked by ASan+UBSan
  target_compile_options(burrow_flags INTERFACE -fsanitize=fuzzer-no-link,address,undefined
                         -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  target_link_options(burrow_flags INTERFACE -fsanitize=address,undefined)
endif()

# ---- dependencies: each missing one names its Debian package ----
find_package(PkgConfig)
if(NOT PkgConfig_FOUND)
  message(FATAL_ERROR "pkg-config not found: install the Debian package pkg-config (scripts/install-deps)")
endif()
macro(bw_require_pkg var module debpkg)
  pkg_check_modules(${var} QUIET IMPORTED_TARGET ${module})
  if(NOT ${var}_FOUND)
    message(FATAL_ERROR "${module} not found (pkg-config '${module}'): install the Debian package ${debpkg} (scripts/install-deps)")
  endif()
endmacro()
macro(bw_require_config pkg debpkg)
  find_package(${pkg} CONFIG QUIET)
  if(NOT ${pkg}_FOUND)
    message(FATAL_ERROR "${pkg} not found (CMake config '${pkg}'): install the Debian package ${debpkg} (scripts/install-deps)")
  endif()
endmacro()
bw_require_pkg(ODE ode libode-dev)
bw_require_config(ccd libccd-dev)
bw_require_config(octomap liboctomap-dev)
bw_require_pkg(INIH inih libinih-dev)
bw_require_pkg(CJSON libcjson libcjson-dev)
bw_require_pkg(PLPLOT plplot libplplot-dev)
bw_require_pkg(ASSIMP assimp libassimp-dev)
bw_require_pkg(GSL gsl libgsl-dev)
bw_require_pkg(QHULL qhull_r libqhull-dev)
find_package(OpenMP COMPONENTS C)
if(NOT OpenMP_C_FOUND)
  message(FATAL_ERROR "OpenMP not found: install the Debian package libgomp1 (gcc)")
endif()
find_library(SUNDIALS_CVODE sundials_cvode)
find_library(SUNDIALS_NVEC sundials_nvecserial)
find_path(SUNDIALS_INCLUDE cvode/cvode.h)
if(NOT SUNDIALS_CVODE OR NOT SUNDIALS_NVEC OR NOT SUNDIALS_INCLUDE)
  message(FATAL_ERROR "SUNDIALS CVODE not found: install the Debian package libsundials-dev (scripts/install-deps)")
endif()
add_library(bw_sundials INTERFACE)
target_include_directories(bw_sundials SYSTEM INTERFACE ${SUNDIALS_INCLUDE})
target_link_libraries(bw_sundials INTERFACE ${SUNDIALS_CVODE} ${SUNDIALS_NVEC})
if(BURROW_MPI AND NOT MPI_C_FOUND)
  message(FATAL_ERROR "MPI not found: install the Debian packages libopenmpi-dev openmpi-bin (scripts/install-deps), or configure with -DBURROW_MPI=OFF")
endif()
find_program(BW_MPIEXEC NAMES mpirun mpiexec)
message(STATUS "burrow: MPI sweeps ${BURROW_MPI}")

# the Python package: on by default when an interpreter with cffi and numpy
# (Debian's python3-cffi, python3-numpy) and Python's headers are found.
# Debian's /usr/bin/python3 first: the python3 first on PATH may be another
# interpreter without these packages.
if(NOT DEFINED Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python3_EXECUTABLE /usr/bin/python3)
endif()
find_package(Python3 COMPONENTS Interpreter Development.Module QUIET)
set(bw_python_found OFF)
if(Python3_Interpreter_FOUND AND Python3_Development.Module_FOUND)
  execute_process(COMMAND ${Python3_EXECUTABLE} -c "import cffi, numpy"
                  RESULT_VARIABLE bw_rc OUTPUT_QUIET ERROR_QUIET)
  if(bw_rc EQUAL 0)
    set(bw_python_found ON)
  endif()
endif()
option(BURROW_PYTHON "The Python package burrow (cffi over libburrow.so, numpy)" ${bw_python_found})
if(BURROW_PYTHON AND NOT bw_python_found)
  message(FATAL_ERROR "Python with cffi and numpy not found (${Python3_EXECUTABLE}): install the Debian "
                      "packages python3-cffi python3-numpy python3-dev (scripts/install-deps), or "
                      "configure with -DBURROW_PYTHON=OFF")
endif()
if(BURROW_PYTHON AND NOT BURROW_SHARED)
  message(FATAL_ERROR "BURROW_PYTHON needs BURROW_SHARED=ON (the package binds libburrow.so)")
endif()
# the interpreter the tests' helper scripts run with
if(Python3_Interpreter_FOUND)
  set(BW_PYTHON_FOR_TOOLS ${Python3_EXECUTABLE})
else()
  set(BW_PYTHON_FOR_TOOLS python3)
endif()
message(STATUS "burrow: Python package ${BURROW_PYTHON} (${Python3_EXECUTABLE})")

# the libraries' code is position-independent so libburrow.so can be made of
# it (cmake/library.cmake also compiles them with hidden visibility)
if(BURROW_SHARED)
  set(CMAKE_POSITION_INDEPENDENT_CODE ON)
endif()

# ---- modules: dependencies point one way (the README's layout table) ----
#   core  <- reduced, media, engine  <- robot  <- cosim  <- app
add_subdirectory(core)
add_subdirectory(reduced)
add_subdirectory(media)
add_subdirectory(engine)
add_subdirectory(robot)
add_subdirectory(cosim)
add_subdirectory(plan)
# the application: scenario files, outputs, sweeps, DEM, paper, command line
add_subdirectory(app)
# libburrow.so, the headers, install, CMake and pkg-config packages
include(cmake/library.cmake)
if(BURROW_PYTHON)
  add_subdirectory(python)
endif()

if(PROJECT_IS_TOP_LEVEL)
  enable_testing()
  add_subdirectory(tests)
  add_subdirectory(benchmarks)
endif()
