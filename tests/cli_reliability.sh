#!/usr/bin/env bash
# Reliability and output safety through the burrow binary: no abort, no lost
# result, nothing written outside the output folder, interruptions and
# divergences labelled, the right key blamed.
# usage: tests/cli_reliability.sh BURROW SOURCE_DIR
set -u
burrow=$1
src=$2
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cd "$work"
. "$src/tests/cli_lib.sh"
sc=$src/scenarios/s_curve.ini
quick="--set output.plots=false --set cosim.snapshot_every=0"

# wait (up to 30 s) until file $1 exists
wait_for() { for _ in $(seq 300); do [ -e "$1" ] && return 0; sleep 0.1; done; return 1; }
# is summary.json $1 complete (its last line closes the object) and is its status $2
summary_is() { [ -s "$1" ] && tail -n 1 "$1" | grep -q '^}' && grep -qE "\"status\":[[:space:]]*\"$2\"" "$1"; }

# ---- 1. a sphere obstacle beside a turning path: ODE's NaN quaternion aborted
# the process (exit 134) and the files were lost; now the run ends normally or
# with a divergence, its files complete. (With the in-plane loop the tip grazed
# the rock at zero depth at t = 11.997 s, the contacts without a normal that
# made the NaN; the 3D steering loop slides slower and touches it otherwise.
# test_engine_failure replays that grazing contact itself.)
"$burrow" run "$sc" $quick --set sim.duration_s=12.05 --set obstacle.rock.type=sphere \
  --set obstacle.rock.radius_m=0.01 --set obstacle.rock.center_m=0.36,0.048,-0.045 \
  --out rock > rock.txt 2>&1
rc=$?
if [ $rc -eq 0 ] || [ $rc -eq 1 ]; then ok; else bad "sphere obstacle on the S-curve exited $rc: $(tail -3 rock.txt)"; fi
if summary_is rock/summary.json '(completed|diverged)' && [ "$(wc -l < rock/trajectory.csv)" -gt 100 ]; then ok
else bad "sphere obstacle run: summary.json or trajectory.csv incomplete"; fi
# the rock is on the path: the robot touched it (its end differs from the free run's)
"$burrow" run "$sc" $quick --set sim.duration_s=12.05 --out free > free.txt 2>&1
if [ "$(tail -1 rock/trajectory.csv | cut -d, -f2-3)" != "$(tail -1 free/trajectory.csv | cut -d, -f2-3)" ]; then ok
else bad "sphere obstacle run: the robot never touched the rock (same end as without it)"; fi
# the contact warnings are counted in summary.json
if tr -d ' \t\n' < rock/summary.json | grep -qE '"contacts_degenerate":\{"count":[0-9]'; then ok
else bad "sphere obstacle run: no contacts_degenerate count"; fi

# ... and a sweep containing that point completes (before: every rerun aborted)
printf '[sweep]\nmodel = cosim\nbase = %s\naxis.1 = actuator.volts: 11.5:11.5:1\n[sim]\nduration_s = 12.05\n[cosim]\nsnapshot_every = 0\n[output]\nplots = false\n[obstacle.rock]\ntype = sphere\nradius_m = 0.01\ncenter_m = 0.36,0.048,-0.045\n' "$sc" > swrock.ini
expect 0 "1 points of model cosim" -- sweep swrock.ini --threads 1 --out swrock
if [ "$(wc -l < swrock/sweep.csv)" -eq 2 ]; then ok; else bad "sweep with the rock point: sweep.csv incomplete"; fi

# ---- 2. resources: a voxel of 10 um is ~8 TB of map: refused at once, naming the key
expect 2 "cosim.disturbed_res_m = .*GB" -- run "$sc" --set cosim.disturbed_res_m=1e-5 --out vox
expect 2 "cosim.disturbed_res_m = .*at least" -- run "$sc" --set cosim.disturbed_res_m=1e-7 --out vox
expect 2 "cosim.disturbed_res_m = .*at most" -- run "$sc" --set cosim.disturbed_res_m=1e6 --out vox
expect 2 "cosim.mesh_edge_m = .*facets" -- run "$sc" --set cosim.mesh_edge_m=1e-5 --out vox
if [ -e vox/summary.json ]; then bad "a refused run wrote a summary"; else ok; fi

# ---- 3. the scenario name is a name: never a way out of out/
mkdir -p a/b/c
printf '[scenario]\nname = ../../../x\n' > a/b/c/trav.ini
(cd a/b/c && "$burrow" run trav.ini --set sim.duration_s=0.05 > ../../../trav.out 2> ../../../trav.err)
rc=$?
if [ $rc -eq 2 ] && grep -q "scenario.name = ../../../x: a name, not a path" trav.err; then ok
else bad "traversal name: exit $rc: $(cat trav.err)"; fi
if [ -e x ] || [ -e a/x ] || [ -e a/b/x ]; then bad "a scenario name wrote outside out/"; else ok; fi

# ---- 4. write errors name the file and the reason, exit 3
if [ -e /dev/full ]; then
  "$burrow" force "$sc" > /dev/full 2> full.err
  rc=$?
  if [ $rc -eq 3 ] && grep -q "standard output: write failed: No space left" full.err; then ok
  else bad "burrow force > /dev/full exited $rc: $(cat full.err)"; fi
fi
touch afile
expect 3 "afile: output folder: exists and is not a directory" -- run "$sc" --set sim.duration_s=0.05 --out afile
if [ "$(id -u)" -ne 0 ]; then
  mkdir ro && chmod 555 ro
  expect 3 "ro/x: cannot create directory: Permission denied" -- run "$sc" --set sim.duration_s=0.05 --out ro/x
  chmod 755 ro
fi

# ---- 5. temporaries a killed run left are removed by the next run into the folder
# (temporaries are named NAME.tmp.HOST.PID, HOST as burrow spells this host)
host=$(hostname | tr -c 'A-Za-z0-9\n-' '-')
mkdir -p tmpd
echo partial > "tmpd/robot_000010.vtp.tmp.$host.999999"
expect 0 "" -- run "$sc" $quick --set sim.duration_s=0.05 --out tmpd
if [ -e "tmpd/robot_000010.vtp.tmp.$host.999999" ]; then bad "stale temporary kept"; else ok; fi

# ---- 6. two runs, one folder: the second is refused, naming the holder
"$burrow" run "$sc" $quick --set sim.duration_s=20 --out shared > a.out 2> a.err &
pa=$!
wait_for shared/.burrow.lock
expect 3 "shared: output folder in use by another burrow \(pid $pa" -- run "$sc" --set sim.duration_s=0.05 --out shared
# ---- 7. ... and the first, interrupted, says so in its summary and on the console
kill -INT $pa
wait $pa
rc=$?
if [ $rc -eq 130 ]; then ok; else bad "interrupted run exited $rc"; fi
if summary_is shared/summary.json interrupted && grep -qE '"stopped_at_s":[[:space:]]*[0-9]' shared/summary.json &&
  ! grep -qE '"stopped_at_s":[[:space:]]*20[,.]' shared/summary.json; then ok
else bad "interrupted summary: $(grep -E 'status|stopped' shared/summary.json)"; fi
if grep -q "INTERRUPTED at t = " a.out; then ok; else bad "console does not say interrupted: $(head -2 a.out)"; fi

# ---- 8. SIGINT in the reduced model (the overlays run the same code): exit 130 long
# before the run would end (it needs hours: a stop within 30 s is the signal's, and
# the bound does not depend on the machine's load)
# interrupt NAME SECS ARGS...: run burrow ARGS (stdout NAME.out, stderr NAME.err),
# SIGINT after SECS; rc its exit code, ms the time from the signal to its end
interrupt() {
  local name=$1 secs=$2 pid t0
  shift 2
  "$burrow" "$@" > "$name.out" 2> "$name.err" &
  pid=$!
  sleep "$secs"
  t0=$(date +%s%N)
  kill -INT $pid
  wait $pid
  rc=$?
  ms=$((($(date +%s%N) - t0) / 1000000))
}
interrupt red 1 run "$sc" --model reduced --set sim.duration_s=20000 --set actuator.freq_hz=5000 \
  --set sim.sample_hz=0.01 --out red
if [ $rc -eq 130 ] && [ $ms -lt 30000 ]; then ok; else bad "SIGINT in the reduced model: exit $rc after $ms ms"; fi

# ---- 8b. SIGINT in burrow validate: no run starts, those in flight stop, no report
# (runs long enough that the signal lands among them in any build: the
# readings that follow them do not stop gracefully)
interrupt val 2 validate --scenarios "$src/scenarios" $quick --set sim.duration_s=200 --out val
if [ $rc -eq 130 ] && [ $ms -lt 30000 ] && [ ! -e val/validation.md ] && [ ! -e val/readings.csv ] &&
   grep -qE "^validate: interrupted: [0-9]+ of 19 runs finished \(.*; 0 of them failed\), [0-9]+ stopped in flight, [0-9]+ not started; the finished runs' files are in val/<run>/; validation.md needs every run and was not written" val.err
then ok; else bad "SIGINT in validate: exit $rc after $ms ms, $(ls val), $(cat val.err)"; fi
# the runs it lists as finished are complete in their folders, and only those
fin=$(sed -n 's/^validate: interrupted: [0-9]* of 19 runs finished (\(.*\); [0-9]* of them failed), [0-9]* stopped.*/\1/p' val.err | tr -d ,)
[ "$fin" = none ] && fin=
for d in $fin; do summary_is "val/$d/summary.json" completed || bad "validate: finished run $d incomplete"; done
if [ "$(ls val | wc -l)" -eq "$(echo $fin | wc -w)" ]; then ok; else bad "validate wrote runs it did not finish: $(ls val)"; fi

# ---- 9. NaN is never written as a number
"$burrow" path "$sc" --set reduced.speed_m_s=1e308 --set output.plots=false --out pnan > pnan.out 2> pnan.err
rc=$?
if [ $rc -eq 1 ] && grep -q "non-finite" pnan.err; then ok; else bad "path at 1e308 m/s exited $rc: $(cat pnan.err)"; fi
if grep -qiE 'nan|inf' pnan/path.csv; then bad "path.csv holds NaN or inf"; else ok; fi

# ---- 10. every rejection names the key that caused it
expect 2 "robot.mesh_edge_m = 1000: .*mesh_edge_m" -- run "$sc" --set robot.mesh_edge_m=1e3 --out k
expect 2 "robot.bevel_deg = .*tip" -- run "$sc" --set robot.bevel_deg=1e-6 --out k
expect 2 "medium.gravity_m_s2 = 0:" -- run "$sc" --set medium.gravity_m_s2=0 --out k
expect 2 "robot.shell_mass_kg = .*inertia" -- run "$sc" --set robot.shell_mass_kg=1e300 --set robot.inner_mass_kg=1e300 --out k
expect 2 "sim.dt_s = .*steps" -- run "$sc" --set sim.dt_s=4.9e-324 --out k

echo "$pass passed, $fail failed"
[ $fail -eq 0 ]
