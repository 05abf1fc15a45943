#!/usr/bin/env bash
# The 3D scenarios (scenarios/3d/) still do what their headers say: each runs
# (shorter where its header says so, with a coarser time step and medium
# refresh that move none of the outcomes by more than 2 %) and its trajectory
# is checked against the expected outcome.
# usage: tests/scenarios_3d.sh BURROW SOURCE_DIR
set -u
burrow=$1
src=$2
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cd "$work"
. "$src/tests/cli_lib.sh"
coarse="--set sim.dt_s=1e-3 --set cosim.medium_every=20 --set cosim.snapshot_every=0 --set output.plots=false"

# run NAME DURATION [OUT [ARGS...]]: scenarios/3d/NAME.ini into folder OUT (default NAME)
run() {
  local name=$1 dur=$2 out=${3:-$1}
  shift 2
  [ $# -gt 0 ] && shift
  "$burrow" run "$src/scenarios/3d/$name.ini" $coarse --set sim.duration_s="$dur" "$@" --quiet \
    --out "$out" > "$out.log" 2>&1 || bad "$out: burrow run failed: $(tail -n 3 "$out.log")"
}
# at FOLDER T: "t y z pitch yaw nose_z" of the last sample at or before T (nose: 0.2 m ahead)
at() {
  awk -F, -v T="$2" 'NR > 1 && $1 <= T + 1e-9 { r = $1 " " $3 " " $4 " " $10 " " $11 " " ($4 - 0.2 * sin($10 * 3.141592653589793 / 180)) }
                     END { print r }' "$1/trajectory.csv"
}
# check DESCRIPTION AWK-CONDITION VALUES...: the condition on $1.. of the values
check() {
  local what=$1 cond=$2
  shift 2
  if echo "$@" | awk "{ exit !($cond) }"; then ok; else bad "$what: $*"; fi
}

# climb: nose up, forward, the nose higher
run climb 4
read -r t y z p w nz <<< "$(at climb 4)"
check "climb at 4 s (pitch < -1.5 deg, nose higher, no breach)" '$1 < -1.5 && $2 > -0.045 && $3 > 3.9' "$p" "$nz" "$t"
check "climb: forward" '$1 == 1' "$(grep -cE '"progress":[[:space:]]*"forward"' climb/summary.json)"

# dive: nose down, the nose deeper
run dive 4
read -r t y z p w nz <<< "$(at dive 4)"
check "dive at 4 s (pitch > 0.8 deg, nose deeper)" '$1 > 0.8 && $2 < -0.045 - 0.002' "$p" "$nz"

# helix: yaw swings one way and back past zero; the lateral excursion stays small
run helix 7
read -r ymax ymin wmax wmin <<< "$(awk -F, 'NR == 2 { a = b = $3; c = d = $11 } NR > 1 { if ($3 > a) a = $3; if ($3 < b) b = $3; if ($11 > c) c = $11; if ($11 < d) d = $11 } END { print a, b, c, d }' helix/trajectory.csv)"
check "helix (yaw up past 1 deg and back below 0, |y| < 5 mm)" '$3 > 1 && $4 < 0 && $1 < 0.005 && $2 > -0.005' "$ymax" "$ymin" "$wmax" "$wmin"
if grep -qE '"planar":[[:space:]]*false' helix/summary.json; then ok; else bad "helix: no word that the path is not planar: $(grep -A3 segments helix/summary.json)"; fi

# straighten: the duty cycle halves the turn of the held bevel (one 4 s period)
run straighten 4
run straighten 4 straight0 --set steering.spin_period_s=0 --set steering.spin_duty=0
read -r _ _ _ _ w1 _ <<< "$(at straighten 4)"
read -r _ _ _ _ w0 _ <<< "$(at straight0 4)"
check "straighten: yaw with the duty cycle / yaw held (0.3 .. 0.65)" '$2 > 1 && $1 / $2 > 0.3 && $1 / $2 < 0.65' "$w1" "$w0"

# roll schedule: right (0 .. 4 s), down (4 .. 8 s), left (8 .. 12 s)
run roll_schedule 12
read -r _ _ _ p4 w4 n4 <<< "$(at roll_schedule 4)"
read -r _ _ _ p8 w8 n8 <<< "$(at roll_schedule 8)"
read -r _ _ _ p12 w12 n12 <<< "$(at roll_schedule 12)"
check "roll schedule: right turn to 4 s (yaw > 3 deg)" '$1 > 3' "$w4"
check "roll schedule: dive 4 .. 8 s (pitch +0.8 deg, yaw within 0.5 deg)" '$2 - $1 > 0.8 && $4 - $3 < 0.5 && $3 - $4 < 0.5' "$p4" "$p8" "$w4" "$w8"
check "roll schedule: left turn 8 .. 12 s (yaw down by 1 deg)" '$1 - $2 > 1' "$w8" "$w12"
check "roll schedule: the nose deeper at the end (10 mm)" '$1 < -0.055' "$n12"

echo "scenarios_3d: $pass passed, $fail failed"
[ "$fail" -eq 0 ]
