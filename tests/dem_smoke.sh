#!/usr/bin/env bash
# Smoke run of burrow dem on a tiny bed (about 400 beads, a few seconds): the
# deck runs in LIGGGHTS and the result is physical. Skipped (exit 77) when
# liggghts is not installed (scripts/install-deps --dem).
# usage: tests/dem_smoke.sh BURROW
set -u
burrow=$1
if ! command -v liggghts > /dev/null 2>&1; then
  echo "dem_smoke: skipped: liggghts is not installed (scripts/install-deps --dem)"
  exit 77
fi
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
fail() { echo "FAIL: $*"; exit 1; }
# a cylinder R = 8 mm, L = 30 mm at 20 mm depth, dragged 4 mm along +x in beads
# of 3.5 / 4 / 4.5 mm, the walls 20 mm away
"$burrow" dem --set robot.bevel_deg=90 --set robot.length_m=0.03 --set robot.radius_m=0.008 \
  --set robot.tip_collar_m=0.005 --set robot.mesh_edge_m=0.004 --set dem.radius_m=0.0035,0.004,0.0045 \
  --set dem.wall_clearance_m=0.02 --set dem.travel_m=0.004 --set dem.steady_from_m=0.002 \
  --set dem.snapshots=1 --position -0.015,0,-0.02 --velocity 0.02,0,0 --out "$work/run" \
  > "$work/out.txt" 2>&1 || fail "burrow dem exited $?: $(tail -5 "$work/out.txt")"
j=$work/run/dem.json
[ -s "$j" ] || fail "no dem.json"
ls "$work"/run/post/stress_*.vtk > /dev/null 2>&1 || fail "no VTK stress snapshot"
# numbers from dem.json (cJSON prints one key per line)
num() { grep -m1 "\"$1\"" "$j" | sed 's/.*: *//; s/,$//'; }
vec0() { grep -m1 -A1 "\"$1\"" "$j" | tail -1 | tr -d ' ,'; }
beads=$(num beads)
awk -v n="$beads" 'BEGIN { exit !(n >= 200 && n <= 1000) }' || fail "beads = $beads, expected a few hundred"
rho=$(num bulk_density_kg_m3)
awk -v r="$rho" 'BEGIN { exit !(r > 900 && r < 1800) }' || fail "bulk density $rho kg/m^3"
# the bed resists the motion: the steady axial force (body x) is negative
fx=$(sed -n '/"dem": {/,/}/p' "$j" | grep -m1 -A1 '"force_body_n"' | tail -1 | tr -d ' ,')
awk -v f="$fx" 'BEGIN { exit !(f < 0) }' || fail "DEM axial force $fx N does not oppose the motion"
# --parse-only re-reads the same run to the same dem.json (bar the run's wall time)
"$burrow" dem --set robot.bevel_deg=90 --set robot.length_m=0.03 --set robot.radius_m=0.008 \
  --set robot.tip_collar_m=0.005 --set robot.mesh_edge_m=0.004 --set dem.radius_m=0.0035,0.004,0.0045 \
  --set dem.wall_clearance_m=0.02 --set dem.travel_m=0.004 --set dem.steady_from_m=0.002 \
  --set dem.snapshots=1 --position -0.015,0,-0.02 --velocity 0.02,0,0 --out "$work/run" --parse-only --quiet \
  || fail "--parse-only failed"
# another case's arguments do not match the deck in the folder
if "$burrow" dem --set robot.bevel_deg=90 --set robot.length_m=0.03 --set robot.radius_m=0.008 \
  --set robot.tip_collar_m=0.005 --set robot.mesh_edge_m=0.004 --set dem.radius_m=0.0035,0.004,0.0045 \
  --set dem.wall_clearance_m=0.02 --set dem.travel_m=0.004 --set dem.steady_from_m=0.002 \
  --set dem.snapshots=1 --position -0.015,0,-0.021 --velocity 0.02,0,0 --out "$work/run" --parse-only \
  > /dev/null 2> "$work/err.txt"; then fail "--parse-only accepted another case"; fi
grep -q "not the deck" "$work/err.txt" || fail "no mismatch message: $(cat "$work/err.txt")"
echo "dem_smoke: ok ($beads beads, bulk density $rho kg/m^3, axial force $fx N)"
