#!/usr/bin/env bash
# burrow run --model dem from the command line on a tiny bed (about 1,600
# beads): a refused bed leaves no folder; a short run writes the co-simulation's
# files with "model": "dem", the bed's description and its VTK snapshots;
# compare --against DIR reads that run back; a folder that is not a DEM run is
# refused. Skipped (exit 77) without burrow-dem-bed (scripts/install-deps --dem).
# usage: tests/cli_dem_cosim.sh BURROW SOURCE_DIR
set -u
burrow=$1
src=$2
if [ ! -x "$(dirname "$burrow")/burrow-dem-bed" ]; then
  echo "cli_dem_cosim: skipped: burrow-dem-bed is not built (scripts/install-deps --dem)"
  exit 77
fi
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cd "$work"
. "$src/tests/cli_lib.sh"
cat > tiny.ini <<'EOF'
[robot]
radius_m = 0.013
length_m = 0.06
bevel_deg = 90
mesh_edge_m = 0.004
shell_mass_kg = 0.035
inner_mass_kg = 0.055
start_position_m = 0, 0, -0.03
stop_side = front
[actuator]
freq_hz = 5
volts = 11.5
[dem]
wall_clearance_m = 0.008
settle_s = 0.05
travel_m = 0.005
snapshots = 2
[sim]
duration_s = 0.02
sample_hz = 500
EOF

# refused before anything is made: the bed's estimate against dem.max_beads
expect 2 "tiny.ini:[0-9]+: dem.max_beads|dem.travel_m = .*beads" -- run tiny.ini --model dem --set dem.max_beads=100 --out refused
if [ ! -e refused ]; then ok; else bad "a refused bed left its folder"; fi
expect 2 "--ranks x: expected an integer" -- run tiny.ini --model dem --ranks x --out refused2

# a short run: the co-simulation's files, the bed's description, its snapshots
expect 0 "" -- run tiny.ini --model dem --out run
if grep -q '"model":[[:space:]]*"dem"' run/summary.json && grep -q '"dem_bed"' run/summary.json; then ok
else bad "summary.json: model dem with dem_bed"; fi
for f in trajectory.csv path_side.png robot.pvd dem/bed.in dem/bed.dump dem/log.liggghts; do
  if [ -s "run/$f" ]; then ok; else bad "run/$f missing"; fi
done
if ls run/dem/post/bed_*.vtk > /dev/null 2>&1 && ls run/dem/post/mesh_*.vtk > /dev/null 2>&1; then ok
else bad "no bed or mesh VTK snapshots in run/dem/post"; fi
beads=$(grep -m1 '"beads"' run/summary.json | grep -o '[0-9]*' | head -1)
if awk -v n="$beads" 'BEGIN { exit !(n >= 500 && n <= 5000) }'; then ok; else bad "beads = $beads"; fi
# the mesh tracks LIGGGHTS' own motion
e=$(grep -m1 '"mesh_tracking_error_m"' run/summary.json | sed 's/.*: *//; s/,$//')
if awk -v e="$e" 'BEGIN { exit !(e < 1e-12) }'; then ok; else bad "mesh tracking error $e m"; fi

# compare against that run; a co-simulation's folder is not a DEM run
expect 0 "vs DEM" -- compare tiny.ini --against run --set output.plots=false --out cmp
if grep -q '"against":[[:space:]]*"dem"' cmp/compare.json && grep -q '"turn_yaw_per_m"' cmp/compare.json; then ok
else bad "compare.json of --against DIR"; fi
expect 2 "not a DEM run" -- compare tiny.ini --against cmp/cosim --out cmp2

echo "cli_dem_cosim: $pass passed, $fail failed"
[ "$fail" -eq 0 ]
