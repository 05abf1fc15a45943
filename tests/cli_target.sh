#!/usr/bin/env bash
# Steering to a target from the command line: burrow plan refuses a target
# outside the reachable set (exit 2, the reason), plans one beside the start,
# and burrow run --target reaches it closed-loop within 10 mm although the
# planner's model turns 20 % less than the co-simulation (reduced.table_scale = 0.8),
# commanding fewer arcs with its hysteresis than without; the pose model's
# cells are cached between commands.
# usage: tests/cli_target.sh BURROW SOURCE_DIR
set -u
burrow=$1
src=$2
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cd "$work"
. "$src/tests/cli_lib.sh"
sc="$src/scenarios/target_side.ini"

# below the start: no roll turns the nose down (held: the plane only)
expect 2 "refused: outside the reachable set" -- plan "$sc" --target 0.35,0,-0.08 --out below
expect 2 "--target 1,2: expected X,Y,Z" -- plan "$sc" --target 1,2 --out bad
expect 2 "above the free surface" -- plan "$sc" --target 0.3,0,0.01 --out above
expect 2 "needs rft" -- plan "$sc" --set medium.law=paper --out paper
expect 0 "reached: " -- plan "$sc" --set output.plots=false --out plan
if grep -q '"outcome":[[:space:]]*"reached"' plan/plan.json && [ "$(head -1 plan/plan.csv)" = "slid_m,nose_x_m,nose_y_m,nose_z_m" ]; then ok
else bad "plan.json / plan.csv"; fi

# closed loop with the model's turn scaled by 0.8
expect 0 "reached target within" -- run "$sc" --target 0.35,0.03,-0.045 --set reduced.table_scale=0.8 --set sim.duration_s=16 \
  --set output.plots=false --out loop
e=$(grep -o '"final_error_m":[[:space:]]*[0-9.e+-]*' loop/target.json | grep -o '[0-9.e+-]*$')
if awk -v e="$e" 'BEGIN { exit !(e < 0.010) }'; then ok; else bad "closed loop final error $e m, expected < 0.010"; fi
if [ -s loop/trajectory.csv ] && [ -s loop/target.csv ]; then ok; else bad "closed-loop files"; fi
# the hysteresis (target.keep_m, on by default) keeps held rolls: the same
# loop without it commands more arcs
expect 0 "reached target within" -- run "$sc" --target 0.35,0.03,-0.045 --set reduced.table_scale=0.8 --set sim.duration_s=16 \
  --set target.keep_m=0 --set output.plots=false --out loop0
a1=$(grep -o '"arcs_commanded":[[:space:]]*[0-9]*' loop/target.json | grep -o '[0-9]*$')
a0=$(grep -o '"arcs_commanded":[[:space:]]*[0-9]*' loop0/target.json | grep -o '[0-9]*$')
if [ -n "$a1" ] && [ -n "$a0" ] && [ "$a1" -lt "$a0" ]; then ok; else bad "arcs commanded with the hysteresis $a1, without $a0"; fi

# on the pose model with its cells cached (reduced.pose_table_file): the
# second plan reads the 24 cells the first solved and plans the same; a
# cache whose cell the code does not solve to the same bits, or another
# scenario's, is solved again; a cache that does not parse is refused
pose="--set reduced.kinematics=pose --set reduced.pose_table_file=cells.txt --set output.plots=false"
cells_of() { grep -o '"cells_solved":[[:space:]]*[0-9]*' "$1/plan.json" | grep -o '[0-9]*$'; }
arcs_of() { tr -d ' \n\t' < "$1/plan.json" | grep -o '"arcs":\[[^]]*\]'; }
expect 0 "reached: " -- plan "$sc" $pose --out pose1
expect 0 "reached: " -- plan "$sc" $pose --out pose2
if [ "$(cells_of pose1)" = 24 ] && [ "$(cells_of pose2)" = 0 ] && [ -n "$(arcs_of pose1)" ] &&
   [ "$(arcs_of pose1)" = "$(arcs_of pose2)" ] && cmp -s pose1/plan.csv pose2/plan.csv; then ok
else bad "pose table cache: cells $(cells_of pose1) then $(cells_of pose2)"; fi
# the first cell altered: not this code's, every cell solved again
awk 'NR == 3 { $2 = "0x1p-3" } { print }' cells.txt > cells.alt && mv cells.alt cells.txt
expect 0 "reached: " -- plan "$sc" $pose --out pose3
if [ "$(cells_of pose3)" = 24 ] && cmp -s pose1/plan.csv pose3/plan.csv; then ok; else bad "stale cache: $(cells_of pose3) cells"; fi
expect 0 "reached: " -- plan "$sc" $pose --set actuator.volts=11.4 --out pose4
if [ "$(cells_of pose4)" = 24 ]; then ok; else bad "another scenario's cache: $(cells_of pose4) cells"; fi
# the key altered: another scenario's, solved again
sed '2s/key [0-9a-f]*/key 0000000000000000/' cells.txt > cells.alt && mv cells.alt cells.txt
expect 0 "reached: " -- plan "$sc" $pose --set actuator.volts=11.4 --out pose6
if [ "$(cells_of pose6)" = 24 ]; then ok; else bad "a cache with another key: $(cells_of pose6) cells"; fi
printf 'not a cell\n' >> cells.txt
expect 2 "cells.txt:27: reduced.pose_table_file" -- plan "$sc" $pose --set actuator.volts=11.4 --out pose5

echo "$pass passed, $fail failed"
[ $fail -eq 0 ]
