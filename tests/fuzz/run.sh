#!/bin/sh
# tests/fuzz/run.sh — the fuzz harnesses in `make test` (and by hand).
#   run.sh build SRC DIR          configure SRC with clang and BURROW_FUZZ=ON in DIR
#                                 and build the three harnesses
#   run.sh run NAME SRC DIR SECS  run harness NAME (scenario, sweep, mesh) for SECS
#                                 seconds from a fresh copy of its seed corpus
#   run.sh runs NAME SRC DIR N    run harness NAME (keys) for N executions from a
#                                 fixed seed: the same inputs, the same length, in
#                                 every run
# SRC and DIR may be relative to the current folder; every log stays inside DIR.
# Exit 77 (ctest: skipped) when clang is not installed. A crash, sanitizer report
# or leak fails the run; the input that caused it is kept in DIR/artifacts/.
set -eu
mode=${1:-}
# absolute_dir PATH: PATH made absolute (created first when it does not exist)
absolute_dir() {
  mkdir -p "$1" && (cd "$1" && pwd)
}
if ! command -v clang >/dev/null 2>&1 || ! command -v clang++ >/dev/null 2>&1; then
  echo "fuzz: clang not installed (Debian package clang): skipped"
  exit 77
fi
case $mode in
build)
  src=$(cd "$2" && pwd) dir=$(absolute_dir "$3")
  cmake -S "$src" -B "$dir" -DCMAKE_C_COMPILER=clang -DCMAKE_CXX_COMPILER=clang++ \
    -DCMAKE_BUILD_TYPE=Release -DCMAKE_C_FLAGS_RELEASE="-O1 -gline-tables-only" \
    -DCMAKE_CXX_FLAGS_RELEASE="-O1 -gline-tables-only" -DBURROW_MPI=OFF -DBURROW_FUZZ=ON >"$dir/configure.log" 2>&1 ||
    { cat "$dir/configure.log"; exit 1; }
  cmake --build "$dir" --target fuzz_scenario fuzz_sweep fuzz_mesh fuzz_keys -j "${JOBS:-2}"
  ;;
run | runs)
  name=$2 src=$(cd "$3" && pwd) dir=$(absolute_dir "$4") limit=$5
  exe=$dir/tests/fuzz/fuzz_$name
  [ -x "$exe" ] || { echo "fuzz: $exe not built (run.sh build first)"; exit 1; }
  corpus=$dir/corpus-$name
  rm -rf "$corpus"
  mkdir -p "$corpus" "$dir/artifacts"
  case $name in
  scenario)
    cp "$src"/scenarios/*.ini "$corpus/"
    # the issue's obstacle-on-a-turning-path command line, as a file with --set
    { cat "$src/scenarios/s_curve.ini"
      printf '\n--set\nobstacle.rock.type=sphere\nobstacle.rock.radius_m=0.01\nobstacle.rock.center_m=0.36,0.048,-0.045\n'
    } >"$corpus/s_curve_set.ini"
    dict=$src/tests/fuzz/scenario.dict ;;
  sweep)
    grep -l '^\[sweep\]' "$src"/scenarios/*.ini | xargs -I{} cp {} "$corpus/"
    printf '[sweep]\nmodel = cosim\nbase = %s\naxis.1 = actuator.volts: 9:11:2\n[sim]\nduration_s = 0.6\n' \
      "$src/scenarios/s_curve.ini" >"$corpus/cosim_base.ini"
    printf '[sweep]\nmodel = thrust\naxis.1 = actuator.freq_hz: 2:14:7\naxis.2 = actuator.fmax_n: 0.5:3:5\nmetrics = mean_v_mm_s\n[sim]\ncycles = 40\nskip_cycles = 10\n' \
      >"$corpus/thrust_2d.ini"
    dict=$src/tests/fuzz/scenario.dict ;;
  mesh)
    cp "$src"/tests/fuzz/corpus/mesh/* "$corpus/"
    dict=$src/tests/fuzz/mesh.dict ;;
  keys)
    # records of (key, kind, arg): one key, a fin and a mesh edge, a roll
    # schedule of raw text
    printf '\000\000\000' >"$corpus/one"
    printf '\040\001\015\041\000\030\042\001\007' >"$corpus/fin"
    printf '\100\002\200%s' "0:0, 1:180, 2:0, 3:180, 4:0, 5:180, 6:0, 7:180, 8:0, 9:180" >"$corpus/schedule"
    dict=$src/tests/fuzz/scenario.dict ;;
  *) echo "fuzz: unknown harness $name"; exit 2 ;;
  esac
  # Assimp's leak in its OBJ importer is not ours: suppressed (lsan.supp)
  export LSAN_OPTIONS="suppressions=$src/tests/fuzz/lsan.supp:print_suppressions=0"
  export ASAN_OPTIONS="detect_leaks=1:allocator_may_return_null=1"
  export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1"
  cd "$dir"
  if [ "$mode" = runs ]; then bound="-runs=$limit -seed=1"; else bound="-max_total_time=$limit"; fi
  # shellcheck disable=SC2086
  "$exe" $bound -timeout=10 -rss_limit_mb=2048 -max_len=8192 \
    -dict="$dict" -artifact_prefix="$dir/artifacts/$name-" -print_final_stats=1 \
    "$corpus" 2>"$dir/fuzz-$name.log" || { tail -60 "$dir/fuzz-$name.log"; exit 1; }
  grep -E '^stat::number_of_executed_units|^Done|#[0-9]+.*DONE' "$dir/fuzz-$name.log" | tail -2
  ;;
*) echo "usage: run.sh build SRC DIR | run.sh run NAME SRC DIR SECONDS"; exit 2 ;;
esac
