# libFuzzer harnesses (BURROW_FUZZ=ON, clang only): the scenario loader with
# --set, the sweep parser, the mesh importer, and random --set combinations
# over every key up to what each command builds. Every burrow target is then
# built with -fsanitize=fuzzer-no-link,address,undefined (top-level
# CMakeLists.txt); the harnesses link libFuzzer's main. How to run them for
# hours: docs/reliability.md. `make test` builds and runs them briefly through
# tests/fuzz/run.sh.
foreach(h scenario sweep mesh keys)
  add_executable(fuzz_${h} fuzz_${h}.c)
  target_link_options(fuzz_${h} PRIVATE -fsanitize=fuzzer)
endforeach()
# the scenario and sweep parsers are the application's (app/scenario, app/sweep)
target_link_libraries(fuzz_scenario PRIVATE burrow_app_scenario burrow_flags)
target_link_libraries(fuzz_sweep PRIVATE burrow_app_sweep burrow_flags)
target_link_libraries(fuzz_mesh PRIVATE burrow_media burrow_flags)
# random key combinations through --set, then the builds of every command
target_link_libraries(fuzz_keys PRIVATE burrow_app_scenario burrow_flags)
