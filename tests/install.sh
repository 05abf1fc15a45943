#!/usr/bin/env bash
# tests/install.sh — the installed library as its users see it.
#   install.sh prefix  BIN PREFIX            cmake --install BIN into a fresh PREFIX
#   install.sh pkgconfig SRC PREFIX CC SAN   build examples/run_scenario.c through
#                                            pkg-config (burrow.pc) and run it
#   install.sh cmake SRC PREFIX CC SAN       the same through find_package(burrow)
#   install.sh python SRC PREFIX PY PYDIR   import the installed Python package and run it
#   install.sh headers SRC PREFIX CC CXX SAN every installed header alone in C11 and C++17,
#                                            every module header installed, BW_API on every
#                                            declaration, the library's exports exactly those
# SAN = 1 when the build is sanitized: the example is then compiled with the
# same sanitizers, as a program linking a sanitized libburrow.so must be.
set -u
mode=$1
shift
fail=0
bad() { fail=1; echo "FAIL: $*"; }

# the example's output against the installed command's trajectory.csv: the
# same scenario, so its last sample must be the same line
check_example() {
  local exe=$1 src=$2 prefix=$3 work=$4
  local args=(--set sim.duration_s=1 --set cosim.mesh_edge_m=0.008)
  "$exe" "$src/scenarios/s_curve.ini" sim.duration_s=1 cosim.mesh_edge_m=0.008 > "$work/example.txt" 2> "$work/example.err" ||
    { bad "$exe exited $?: $(head -c 400 "$work/example.err")"; return; }
  grep -q "^burrow $(cat "$work/version.txt"): scenario s_curve$" "$work/example.txt" ||
    bad "$exe: no 'burrow VERSION: scenario s_curve' line: $(head -c 300 "$work/example.txt")"
  "$prefix/bin/burrow" run "$src/scenarios/s_curve.ini" "${args[@]}" --set cosim.snapshot_every=0 \
    --set output.plots=false --out "$work/cli" --quiet > /dev/null 2> "$work/cli.err" ||
    { bad "installed burrow run failed: $(head -c 400 "$work/cli.err")"; return; }
  local want got
  want=$(tail -n 1 "$work/cli/trajectory.csv")
  got=$(tail -n 1 "$work/example.txt")
  [ "$want" = "$got" ] || bad "$exe's last sample '$got' differs from burrow run's '$want'"
  # a bad override is reported as the command line reports it (exit 2, key named)
  "$exe" "$src/scenarios/s_curve.ini" robot.radius_m=-1 > /dev/null 2> "$work/bad.err"
  local rc=$?
  [ $rc -eq 2 ] && grep -q 'robot.radius_m' "$work/bad.err" ||
    bad "$exe with robot.radius_m=-1: exit $rc, '$(head -c 300 "$work/bad.err")'"
}

san_flags() { [ "$1" = 1 ] && echo "-fsanitize=address,undefined -fno-omit-frame-pointer"; }

case "$mode" in
prefix)
  bin=$1 prefix=$2
  rm -rf "$prefix"
  cmake --install "$bin" --prefix "$prefix" > "$bin/install.log" 2>&1 ||
    { echo "FAIL: cmake --install: $(tail -n 5 "$bin/install.log")"; exit 1; }
  for f in lib/libburrow.so include/burrow/burrow.h include/burrow/version.h lib/pkgconfig/burrow.pc \
           lib/cmake/burrow/burrowConfig.cmake bin/burrow; do
    [ -e "$prefix/$f" ] || bad "not installed: $f"
  done
  # the SONAME carries the version (0.x: major.minor)
  soname=$(objdump -p "$prefix/lib/libburrow.so" | awk '$1 == "SONAME" { print $2 }')
  case "$soname" in libburrow.so.[0-9]*) ;; *) bad "SONAME '$soname'" ;; esac
  [ -e "$prefix/lib/$soname" ] || bad "no $soname in lib/"
  ;;
pkgconfig)
  src=$1 prefix=$2 cc=$3 san=$4
  work=$prefix/../example-pkgconfig
  rm -rf "$work" && mkdir -p "$work"
  export PKG_CONFIG_PATH=$prefix/lib/pkgconfig
  pkg-config --modversion burrow > "$work/version.txt" || bad "pkg-config --modversion burrow"
  # the one version: pkg-config's, version.h's and the command's agree
  v=$(cat "$work/version.txt")
  grep -q "#define BW_VERSION \"$v\"" "$prefix/include/burrow/version.h" || bad "version.h is not $v"
  "$prefix/bin/burrow" --version | head -n 1 | grep -qx "burrow $v" || bad "burrow --version is not $v"
  libdir=$(pkg-config --variable=libdir burrow)
  # shellcheck disable=SC2046
  "$cc" -std=c11 -Wall -Wextra -Wpedantic -Werror $(san_flags "$san") "$src/examples/run_scenario.c" \
    $(pkg-config --cflags --libs burrow) -Wl,-rpath,"$libdir" -o "$work/run_scenario" 2> "$work/cc.err" ||
    bad "compiling the example through pkg-config: $(head -c 600 "$work/cc.err")"
  [ -x "$work/run_scenario" ] && check_example "$work/run_scenario" "$src" "$prefix" "$work"
  ;;
cmake)
  src=$1 prefix=$2 cc=$3 san=$4
  work=$prefix/../example-cmake
  rm -rf "$work" && mkdir -p "$work"
  sed -n 's/^#define BW_VERSION "\(.*\)"$/\1/p' "$prefix/include/burrow/version.h" > "$work/version.txt"
  cmake -S "$src/examples" -B "$work/build" -DCMAKE_PREFIX_PATH="$prefix" -DCMAKE_C_COMPILER="$cc" \
    -DCMAKE_C_FLAGS="-Wall -Wextra -Wpedantic -Werror $(san_flags "$san")" > "$work/cmake.log" 2>&1 &&
    cmake --build "$work/build" >> "$work/cmake.log" 2>&1 ||
    bad "building the examples with find_package(burrow): $(tail -n 15 "$work/cmake.log")"
  [ -x "$work/build/run_scenario" ] && check_example "$work/build/run_scenario" "$src" "$prefix" "$work"
  ;;
headers)
  src=$1 prefix=$2 cc=$3 cxx=$4 san=$5
  work=$prefix/../headers
  rm -rf "$work" && mkdir -p "$work"
  inc=$prefix/include/burrow
  n=0
  for h in "$inc"/*.h; do
    name=$(basename "$h")
    printf '#include <burrow/%s>\ntypedef int bw_header_alone;\n' "$name" > "$work/$name.c"
    cp "$work/$name.c" "$work/$name.cpp"
    "$cc" -std=c11 -Wall -Wextra -Wpedantic -Werror -I"$prefix/include" -fsyntax-only "$work/$name.c" \
      2> "$work/$name.c.err" || bad "<burrow/$name> alone in C11: $(head -c 600 "$work/$name.c.err")"
    "$cxx" -std=c++17 -Wall -Wextra -Wpedantic -Werror -I"$prefix/include" -fsyntax-only "$work/$name.cpp" \
      2> "$work/$name.cpp.err" || bad "<burrow/$name> alone in C++17: $(head -c 600 "$work/$name.cpp.err")"
    n=$((n + 1))
  done
  [ "$n" -gt 10 ] || bad "only $n headers installed"
  # every header of the library modules' include folders is installed (the
  # scenario module's are the application's, but for case.h)
  for h in "$src"/{core,media,engine,robot,cosim}/include/*.h "$src/app/scenario/include/case.h"; do
    [ -e "$inc/$(basename "$h")" ] || bad "$h is not installed (cmake/library.cmake BW_PUBLIC_HEADERS)"
  done
  # BW_API on every declaration, and libburrow.so exports exactly those
  py=${BW_PYTHON:-python3}
  "$py" "$src/scripts/bw-api" missing "$inc"/*.h || bad "declarations without BW_API"
  "$py" "$src/scripts/bw-api" exports "$prefix/lib/libburrow.so" "$inc"/*.h || bad "libburrow.so's exports"
  ;;
python)
  src=$1 prefix=$2 py=$3 pydir=$4
  work=$prefix/../python
  rm -rf "$work" && mkdir -p "$work"
  # the installed package alone: no build tree on the path, run from elsewhere
  (cd "$work" && PYTHONPATH=$prefix/$pydir "$py" - "$src" "$prefix" > "$work/out.txt" 2>&1) <<'PY' ||
import os, sys
import burrow
src, prefix = sys.argv[1], sys.argv[2]
assert os.path.realpath(burrow.__file__).startswith(os.path.realpath(prefix)), burrow.__file__
v = open(os.path.join(prefix, "include", "burrow", "version.h")).read()
assert f'#define BW_VERSION "{burrow.version()}"' in v, burrow.version()
assert burrow.__version__ == burrow.version()
scn = burrow.load_scenario(os.path.join(src, "scenarios", "s_curve.ini"),
                           {"sim.duration_s": 1, "cosim.mesh_edge_m": 0.008})
sim = burrow.Cosim(scn)
sim.step(100)
traj = sim.run()
print(len(traj["t_s"]), traj["x_m"][-1], burrow.thrust().summary["mean_velocity_m_s"])
PY
    bad "the installed Python package: $(tail -n 20 "$work/out.txt")"
  ;;
*)
  echo "install.sh: unknown mode '$mode'" >&2
  exit 2
  ;;
esac
exit $fail
