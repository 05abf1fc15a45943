#!/usr/bin/env bash
# Nothing outside the output folder is touched and no input exhausts the
# machine, through the burrow binary: output targets that are not regular
# files, planted links at locks and temporaries, which leftovers are removed,
# degenerate fins refused before the engine sees them, memory refused from
# the estimate, signals.
# usage: tests/cli_safety.sh BURROW SOURCE_DIR
set -u
burrow=$1
src=$2
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cd "$work"
. "$src/tests/cli_lib.sh"
sc=$src/scenarios/s_curve.ini
quick="--set output.plots=false --set cosim.snapshot_every=0"
host=$(hostname | tr -c 'A-Za-z0-9\n-' '-')

# ---- 1. output targets: a FIFO is written into, a device stays a device, a
# symbolic link or a directory is refused (exit 3), never replaced
mkfifo fifo
(cat fifo > fifo.got) &
reader=$!
expect 0 "" -- force "$sc" --facets fifo
wait $reader
if [ -p fifo ] && [ "$(head -c 8 fifo.got)" != "" ] && [ "$(wc -l < fifo.got)" -gt 100 ]; then ok
else bad "--facets FIFO: $(ls -l fifo), $(wc -l < fifo.got) lines read"; fi
mkfifo vfifo
(cat vfifo > vfifo.got) &
reader=$!
expect 0 "" -- force "$sc" --vtp vfifo
wait $reader
if [ -p vfifo ] && grep -q "VTKFile" vfifo.got; then ok; else bad "--vtp FIFO: $(ls -l vfifo)"; fi
# a character device of our own (mknod needs root; /dev/null itself is not
# put at risk)
if mknod cdev c 1 3 2> /dev/null; then
  expect 0 "" -- force "$sc" --facets cdev
  if [ -c cdev ]; then ok; else bad "--facets on a character device replaced it: $(ls -l cdev)"; fi
fi
echo keep > outside.txt
ln -s outside.txt link.csv
expect 3 "link.csv: is a symbolic link to a file" -- force "$sc" --facets link.csv
expect 3 "link.csv: is a symbolic link" -- force "$sc" --vtp link.csv
if [ -L link.csv ] && [ "$(cat outside.txt)" = keep ]; then ok; else bad "a link target was written"; fi
ln -s nowhere dangling.csv
expect 3 "dangling.csv: is a symbolic link to nothing" -- force "$sc" --facets dangling.csv
if [ ! -e nowhere ]; then ok; else bad "a dangling link's target was created"; fi
mkdir adir
expect 3 "adir: is a directory" -- force "$sc" --facets adir

# ---- 2. locks and temporaries are never followed through a planted link
mkdir -p lk
ln -s ../outside.txt lk/.burrow.lock
expect 3 "lk/.burrow.lock: is a symbolic link" -- run "$sc" $quick --set sim.duration_s=0.05 --out lk
if [ "$(cat outside.txt)" = keep ]; then ok; else bad "the folder lock truncated the link's target"; fi
printf '[sweep]\nmodel = thrust\nbase = %s\naxis.1 = actuator.volts: 8:12:2\n[sim]\ncycles = 4\nskip_cycles = 1\n[output]\nplots = false\n' "$sc" > sw.ini
mkdir -p swl
ln -s ../outside.txt swl/sweep.record.lock
expect 3 "sweep.record.lock: is a symbolic link" -- sweep sw.ini --threads 1 --out swl
if [ "$(cat outside.txt)" = keep ]; then ok; else bad "the record lock truncated the link's target"; fi
# a link planted under the name of the run's temporary for summary.json (the
# pid is known in advance: exec keeps it); today's name and the older
# NAME.tmp.PID both
mkdir -p tl
sh -c 'ln -s ../outside.txt "tl/summary.json.tmp.$1.$$"; ln -s ../outside.txt "tl/summary.json.tmp.$$";
  exec "$2" run "$3" --set output.plots=false --set cosim.snapshot_every=0 --set sim.duration_s=0.05 --out tl' \
  sh "$host" "$burrow" "$sc" > tl.out 2> tl.err
rc=$?
if [ "$(cat outside.txt)" = keep ]; then ok; else bad "a planted temporary link redirected summary.json"; fi
if [ $rc -eq 3 ] && grep -q "summary.json.tmp.$host.*exists and is not a leftover of burrow" tl.err; then ok
else bad "planted temporary link: exit $rc: $(cat tl.err)"; fi
# only burrow's own leftovers are removed: this host's dead pids, regular
# files; not another host's, not a user's file of a similar name, not a link
mkdir -p lo
echo a > "lo/trajectory.csv.tmp.$host.999999"
echo b > "lo/trajectory.csv.tmp.othernode.999999"
echo c > "lo/notes.tmp.999999"
ln -s ../outside.txt "lo/x.csv.tmp.$host.999998"
expect 0 "" -- run "$sc" $quick --set sim.duration_s=0.05 --out lo
if [ ! -e "lo/trajectory.csv.tmp.$host.999999" ]; then ok; else bad "this host's stale temporary kept"; fi
if [ -e "lo/trajectory.csv.tmp.othernode.999999" ]; then ok; else bad "another node's temporary removed"; fi
if [ -e lo/notes.tmp.999999 ]; then ok; else bad "a file that is not burrow's removed"; fi
if [ -L "lo/x.csv.tmp.$host.999998" ] && [ "$(cat outside.txt)" = keep ]; then ok; else bad "a link named like a temporary was removed or followed"; fi

# ---- 3. shards and the folder: a run is refused while a shard holds the folder
printf '[sweep]\nmodel = cosim\nbase = %s\naxis.1 = actuator.volts: 8:12:3\n[sim]\nduration_s = 200\n[cosim]\nsnapshot_every = 0\n[output]\nplots = false\n' "$sc" > swlong.ini
"$burrow" sweep swlong.ini --threads 1 --shard 0/2 --out sh > sh.out 2> sh.err &
ps=$!
for _ in $(seq 300); do [ -e sh/.burrow-shard-0-of-2.lock ] && break; sleep 0.1; done
expect 3 "sh: output folder in use by another burrow \(a sweep shard, pid $ps\)" -- run "$sc" $quick --set sim.duration_s=0.05 --out sh
expect 3 "sh: output folder in use by another burrow" -- sweep swlong.ini --threads 1 --out sh
kill -TERM $ps
wait $ps

# ---- 4. degenerate fins never reach the engine: exit 2 naming the key
expect 2 "robot.fin_width_m = .*at least" -- force "$sc" --set robot.fin_width_m=1e-9
expect 2 "robot.fin_thickness_m = .*at least" -- force "$sc" --set robot.fin_thickness_m=1e-13
expect 2 "robot.fin_width_m = .*at least" -- run "$sc" $quick --set robot.fin_width_m=1e-9 --out fin
expect 2 "robot.fin_thickness_m = .*at least" -- run "$sc" $quick --set robot.fin_thickness_m=1e-11 --out fin
expect 2 "robot.fin_length_m = .*at least" -- run "$sc" $quick --set robot.fin_length_m=1e-12 --out fin
# the thinnest fin accepted runs
expect 0 "" -- run "$sc" $quick --set robot.fin_thickness_m=1.6e-5 --set robot.fin_width_m=1.6e-5 --set sim.duration_s=0.2 --out fin

# ---- 5. memory: refused from the estimate before anything is built, with
# the estimate and the key (the timeout only keeps a regression from taking
# the machine's memory)
mem() {
  local pat=$1
  shift
  timeout 20 "$burrow" "$@" > mem.out 2> mem.err
  local rc=$?
  if [ $rc -eq 2 ] && grep -qE -- "$pat" mem.err; then ok; else bad "burrow $*: exit $rc: $(head -c 300 mem.err)"; fi
}
mem "robot.fin_width_m = 37000: .*facets \(~[0-9.e+]+ GB\) and this machine has" path "$sc" --set robot.fin_width_m=37000 --out m1
mem "robot.mesh_edge_m = 1e-300: .*facets" force "$sc" --set robot.mesh_edge_m=1e-300
mem "cosim.mesh_edge_m = 3.7e-12: .*facets" run "$sc" --model reduced --set cosim.mesh_edge_m=3.7e-12 --out m2
mem "robot.fin_width_m = 37000: the run needs" run "$sc" --set robot.fin_width_m=37000 --out m3
mem "robot.fin_length_m = 100000: .*facets" thrust "$sc" --set robot.fin_length_m=1e5 --out m4
mem "robot.length_m = 1000000000: .*facets" force "$sc" --set robot.length_m=1e9
mem "sim.duration_s = 1[.0-9]*e\+300: .*samples" run "$sc" --set sim.duration_s=1e300 --out m5
# input refused for its memory creates no output folder
if [ -e m2 ] || [ -e m3 ] || [ -e m5 ]; then bad "a refused run created its folder: $(ls -d m2 m3 m5 2> /dev/null)"; else ok; fi

# a sweep holds its threads' runs in memory at once: threads x the largest
# point's estimate must fit, else fewer threads (a note) or, when not even one
# run fits, exit 2 naming the point; the results do not depend on it
printf '[sweep]\nmodel = cosim\nbase = %s\naxis.1 = actuator.volts: 8:12:3\n[sim]\nduration_s = 0.05\n[cosim]\nsnapshot_every = 0\n[output]\nplots = false\n' "$sc" > swmem.ini
BURROW_MEMORY_GB=1e-6 "$burrow" sweep swmem.ini --threads 4 --out swm0 > swm0.out 2> swm0.err
rc=$?
est=$(sed -n 's/.*cosim.disturbed_res_m = 0.002: the run needs ~\([0-9.e+-]*\) GB.*(sweep point [0-9]*)$/\1/p' swm0.err)
if [ $rc -eq 2 ] && [ -n "$est" ] && [ "$(wc -l < swm0.err)" -eq 1 ] && [ ! -e swm0 ]; then ok
else bad "a sweep no run of which fits: exit $rc: $(cat swm0.err)"; fi
if [ -n "$est" ]; then
  gb=$(awk -v e="$est" 'BEGIN { printf "%.6g", 2.9 * e }')
  BURROW_MEMORY_GB=$gb "$burrow" sweep swmem.ini --threads 4 --out swm2 > swm2.out 2> swm2.err
  rc=$?
  if [ $rc -eq 0 ] && grep -q "note: 4 threads would hold 4 cosim runs in memory at once, up to ~.* GB each .*running on 2 threads" swm2.err &&
    grep -qE '"threads_per_rank":[[:space:]]*2' swm2/sweep.json; then ok
  else bad "sweep past its memory: exit $rc: $(cat swm2.err) $(grep threads swm2/sweep.json 2> /dev/null)"; fi
  "$burrow" sweep swmem.ini --threads 1 --out swm1 > swm1.out 2> swm1.err
  if cmp -s swm1/sweep.csv swm2/sweep.csv && ! grep -q "note:" swm1.err; then ok
  else bad "the sweep on fewer threads for its memory changed its results"; fi
fi

# input the model refuses only when it is built (a mesh that is not closed,
# a mass the engine cannot take) leaves no folder and no lock either, in
# every command that writes an --out; a folder that was there stays as it was
printf 'solid open\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 0.02 0 0\nvertex 0 0.02 0\nendloop\nendfacet\nendsolid open\n' > open.stl
bm="robot.mesh = open.stl: open.stl: mesh is not closed"
expect 2 "$bm" -- run "$sc" $quick --set robot.mesh=open.stl --out bc1
expect 2 "robot.inner_mass_kg = 1e-300: body 'inner mass'" -- run "$sc" $quick --set robot.inner_mass_kg=1e-300 --out bc2
expect 2 "$bm" -- run "$sc" $quick --model reduced --set reduced.kinematics=table --set robot.mesh=open.stl --out bc3
expect 2 "$bm" -- compare "$sc" $quick --set robot.mesh=open.stl --out bc4
expect 2 "$bm" -- path "$sc" --set reduced.kinematics=table --set robot.mesh=open.stl --out bc5
expect 2 "$bm" -- steer "$sc" --set robot.mesh=open.stl --out bc6
printf '[sweep]\nmodel = cosim\nbase = %s\naxis.1 = actuator.volts: 8:12:2\n[robot]\nmesh = %s/open.stl\n' "$sc" "$PWD" > swbad.ini
expect 2 "robot.mesh = .*open.stl: mesh is not closed.*\(sweep point 0\)" -- sweep swbad.ini --threads 1 --out bc7
if ls -d bc1 bc2 bc3 bc4 bc5 bc6 bc7 > /dev/null 2>&1 || ls -d bc? > /dev/null 2>&1; then
  bad "input refused by the model created a folder: $(ls -d bc? 2> /dev/null)"
else ok; fi
mkdir -p bckeep && echo mine > bckeep/notes.txt
expect 2 "$bm" -- run "$sc" $quick --set robot.mesh=open.stl --out bckeep
if [ "$(ls -A bckeep)" = notes.txt ] && [ "$(cat bckeep/notes.txt)" = mine ]; then ok
else bad "a refused run changed the folder it found: $(ls -A bckeep)"; fi

# values the key table advertises as valid are accepted or refused naming
# the key itself
expect 2 "actuator.duty = 1: .*in \(0, 1\)" -- run "$sc" $quick --set actuator.duty=1 --out adv
expect 2 "medium.gravity_m_s2 = 0: .*> 0" -- run "$sc" $quick --set medium.gravity_m_s2=0 --out adv
expect 2 "medium.gamma = 0: .*> 0" -- run "$sc" $quick --set medium.gamma=0 --out adv
expect 2 "medium.rft_smooth_deg = 45: .*in \[0, 28.6" -- run "$sc" $quick --set medium.rft_smooth_deg=45 --out adv
expect 0 "" -- run "$sc" $quick --set medium.rft_smooth_deg=28 --set sim.duration_s=0.05 --out adv

# a section name inih would cut (at 49 bytes) is refused, not merged
n40=obstacle.aaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaa
printf '[%s1]\ntype = sphere\nradius_m = 0.01\ncenter_m = 1,0,-1\n[%s2]\ntype = sphere\nradius_m = 0.01\ncenter_m = 2,0,-1\n' "$n40" "$n40" > longsec.ini
expect 2 "longsec.ini:1: section name of [0-9]+ bytes: at most 49" -- run longsec.ini $quick --out ls
# [sweep] keys appear once
printf '[sweep]\nmodel = thrust\nmodel = cosim\naxis.1 = actuator.volts: 8:12:2\n' > dup.ini
expect 2 "dup.ini:3: sweep.model: duplicated key \(first at line 2\)" -- sweep dup.ini --out dup
# a mesh named in a scenario file is found beside that file
mkdir -p msh/sub
printf 'v 0 0 0\nv 0.02 0 0\nv 0 0.02 0\nv 0 0 0.02\nf 1 3 2\nf 1 2 4\nf 1 4 3\nf 2 3 4\n' > msh/sub/tetra.obj
printf '[robot]\nmesh = tetra.obj\n' > msh/sub/m.ini
expect 0 "" -- force msh/sub/m.ini
# --help and --version report a failed standard output
if [ -e /dev/full ]; then
  "$burrow" --version > /dev/full 2> full.err
  rc=$?
  if [ $rc -eq 3 ] && grep -q "standard output: write failed" full.err; then ok; else bad "--version > /dev/full exited $rc"; fi
fi

# the disturbed map's span is checked from the start position and the surface
expect 2 "cosim.disturbed_res_m = .*start position" -- run "$sc" $quick --set robot.start_position_m=100,0,-0.045 --out span
expect 2 "cosim.disturbed_res_m = .*surface" -- run "$sc" $quick --set medium.surface_z_m=500 --out span

# ---- 6. --set values are refused, never cut, past 1023 bytes (as in a file)
long=$(printf '%s' "0:0"; for i in $(seq 1 200); do printf ', %d:%d' "$i" $((i % 2 * 180)); done)
expect 2 "--set steering.schedule: value is [0-9]+ bytes, longer than 1023" -- path "$sc" --set "steering.schedule=$long" --out lset

# ---- 6b. signals: SIGHUP (a closed terminal) stops a run like SIGTERM; a
# second signal ends it at once with no temporary left
wait_for() { for _ in $(seq 300); do [ -e "$1" ] && return 0; sleep 0.1; done; return 1; }
"$burrow" run "$sc" $quick --set sim.duration_s=200 --out hup > hup.out 2> hup.err &
p=$!
wait_for hup/.burrow.lock
sleep 1
kill -HUP $p
wait $p
rc=$?
if [ $rc -eq 130 ] && grep -qE '"status":[[:space:]]*"interrupted"' hup/summary.json; then ok
else bad "SIGHUP: exit $rc, $(grep status hup/summary.json 2> /dev/null)"; fi
# a run writing a snapshot every sample: the second SIGTERM lands while it
# stops (or after it stopped); either way no temporary is left. The lock is
# there while the run is (robot.pvd is written only at its end)
"$burrow" run "$sc" --set cosim.snapshot_every=1 --set sim.duration_s=200 \
  --out twice > twice.out 2> twice.err &
p=$!
wait_for twice/.burrow.lock
sleep 1
kill -TERM $p
sleep 0.3
kill -TERM $p 2> /dev/null
wait $p
rc=$?
if [ $rc -eq 130 ] || [ $rc -eq 143 ]; then ok; else bad "two SIGTERMs: exit $rc: $(tail -2 twice.err)"; fi
if ls twice/*.tmp.* > /dev/null 2>&1; then bad "two SIGTERMs left temporaries: $(ls twice | grep tmp)"; else ok; fi

# compare interrupted keeps the part of the 3D run that ran, as run does
"$burrow" compare "$sc" $quick --set sim.duration_s=200 --out cmpi > cmpi.out 2> cmpi.err &
p=$!
wait_for cmpi/.burrow.lock
sleep 2
kill -INT $p
wait $p
rc=$?
if [ $rc -eq 130 ] && grep -qE '"status":[[:space:]]*"interrupted"' cmpi/cosim/summary.json &&
  [ "$(wc -l < cmpi/cosim/trajectory.csv)" -gt 2 ] && [ ! -e cmpi/compare.json ] &&
  grep -q "burrow compare: interrupted at t = " cmpi.err; then ok
else bad "compare interrupted: exit $rc, $(ls cmpi cmpi/cosim 2> /dev/null | tr '\n' ' '), $(cat cmpi.err)"; fi

# ---- 7. plots: a write error is an error (exit 3), never a truncated PNG
# under its final name. Writes past 20 KB fail with EFBIG (RLIMIT_FSIZE,
# SIGXFSZ ignored): the CSV (0.5 s at 50 Hz) and JSON files fit, no plot does.
(trap '' XFSZ; ulimit -f 20; exec "$burrow" run "$sc" --set cosim.snapshot_every=0 --set sim.duration_s=0.5 \
  --set sim.sample_hz=50 --out png) > png.out 2> png.err
rc=$?
if [ $rc -eq 3 ] && grep -q "png/path_top.png: plot not written completely" png.err; then ok
else bad "plots past RLIMIT_FSIZE: exit $rc: $(cat png.err)"; fi
if ls png/*.png png/*.tmp.* > /dev/null 2>&1; then bad "a failed plot left a file: $(ls png)"; else ok; fi
if summary_ok=$(grep -c '"status"' png/summary.json) && [ "$summary_ok" -ge 1 ]; then ok; else bad "plots failing lost summary.json"; fi
# a full TMPDIR (PLplot keeps a file there): exit 3 naming the plot, not
# PLplot ending the process; needs a tiny tmpfs (mount: root)
mkdir -p fulltmp
if mount -t tmpfs -o size=64k tmpfs fulltmp 2> /dev/null; then
  dd if=/dev/zero of=fulltmp/fill bs=4k > /dev/null 2>&1
  TMPDIR=$PWD/fulltmp "$burrow" run "$sc" --set cosim.snapshot_every=0 --set sim.duration_s=0.5 --out ftmp > ftmp.out 2> ftmp.err
  rc=$?
  umount fulltmp
  if [ $rc -eq 3 ] && grep -q "ftmp/path_top.png: plot not written: PLplot" ftmp.err && ! grep -q "IMMEDIATE EXIT" ftmp.err; then ok
  else bad "full TMPDIR: exit $rc: $(cat ftmp.err)"; fi
else
  echo "skipped: a full TMPDIR needs a tmpfs mount, not permitted here"
fi

# ---- 8. the map's memory is watched during the run: past its share of the
# budget (BURROW_MEMORY_GB here) the run stops with every file complete.
# At 0.5 mm the robot alone is ~1.3 million voxels (~62 MB): admitted under
# 0.07 GB, the map with its inner nodes passes its share at once
BURROW_MEMORY_GB=0.07 "$burrow" run "$sc" $quick --set cosim.disturbed_res_m=0.0005 --set sim.duration_s=2 \
  --out mapcap > mapcap.out 2> mapcap.err
rc=$?
if [ $rc -eq 0 ] && grep -qE '"status":[[:space:]]*"stopped"' mapcap/summary.json &&
  grep -q "disturbed-soil map reached" mapcap/summary.json && [ -s mapcap/disturbed.bt ] &&
  [ "$(wc -l < mapcap/trajectory.csv)" -ge 2 ]; then ok
else bad "map past its budget: exit $rc, $(grep -E 'status|stop_message' mapcap/summary.json 2> /dev/null), $(tail -2 mapcap.err)"; fi

# ---- 9. a DEM bed no run can hold is refused naming its key (it wrote a
# deck of NaN); the thrust model's samples are budgeted before it computes
expect 2 "dem.wall_clearance_m = 1[.0-9]*e\+300: the bed would hold" -- dem --set robot.bevel_deg=90 --set robot.length_m=0.06 --position -0.03,0,-0.045 --velocity 0.02,0,0 --set dem.wall_clearance_m=1e300 --deck-only --out demw
if [ -e demw/deck.in ]; then bad "a refused DEM bed wrote its deck"; else ok; fi
mem "sim.sample_hz = .*samples over sim.cycles" thrust "$sc" --set actuator.freq_hz=1e-9 --set sim.cycles=3 --set sim.skip_cycles=1 --out thr

echo "$pass passed, $fail failed"
[ $fail -eq 0 ]
