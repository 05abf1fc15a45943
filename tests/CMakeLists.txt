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
bw_add_test(test_thrust SOURCES test_thrust.c LIBS burrow_robot)
