#!/usr/bin/env bash
# Sweeps past one process: the same sweep.csv bytes from one process, MPI
# ranks, merged shards and killed-and-resumed runs; the resume record's checks.
# usage: tests/sweep_cluster.sh BURROW SOURCE_DIR shards
#        tests/sweep_cluster.sh BURROW SOURCE_DIR mpi MPIRUN
set -u
burrow=$1
src=$2
mode=$3
mpirun=${4:-}
work=$(mktemp -d)
holder=
cleanup() {
  [ -n "$holder" ] && kill "$holder" 2> /dev/null
  rm -rf "$work"
}
trap cleanup EXIT
cd "$work"
pass=0
fail=0
ok() { pass=$((pass + 1)); }
bad() { fail=$((fail + 1)); echo "FAIL: $*"; }
same() { # same A B WHAT: byte-identical sweep.csv
  if cmp -s "$1" "$2"; then ok; else bad "$3: $2 differs from $1"; fi
}

# the small thrust sweep (35 points, two diverged, six stalled) and a small cosim sweep
printf '[sweep]\nmodel = thrust\naxis.1 = actuator.freq_hz: 2:14:7\naxis.2 = actuator.fmax_n: 0.5:3:5\n[sim]\ncycles = 40\nskip_cycles = 10\n[actuator]\nsaturate = false\n[output]\nplots = false\n' > sw.ini
printf '[sweep]\nmodel = cosim\nbase = %s\naxis.1 = actuator.volts: 9:11:3\n[sim]\nduration_s = 0.3\n[cosim]\nsnapshot_every = 0\n[output]\nplots = false\n' "$src/scenarios/s_curve.ini" > swc.ini
# a sweep to kill in the middle: its points grow from 200 to 16000 cycles, so
# the first lines are recorded at once and the last points keep it running
printf '[sweep]\nmodel = thrust\naxis.1 = actuator.freq_hz: 2:14:4\naxis.2 = sim.cycles: 200:16000:6\n[sim]\nskip_cycles = 50\n[output]\nplots = false\n' > long.ini

"$burrow" sweep sw.ini --threads 1 --out ref --quiet || bad "serial thrust sweep"
lines() { if [ -f "$1" ]; then wc -l < "$1"; else echo 0; fi; }

# wait until the record of DIR has more than N lines, while process PID runs
wait_lines() {
  while kill -0 "$3" 2> /dev/null; do
    [ "$(lines "$1/sweep.record")" -gt "$2" ] && return 0
    sleep 0.01
  done
  return 1
}
# after a kill: the sweep must have been stopped with points still to do
was_cut() {
  if [ -f "$1/sweep.record" ] && [ ! -e "$1/sweep.csv" ]; then ok
  else bad "$1: the sweep finished before it was killed: nothing was tested"; fi
}
# wait until no process holds the record's lock (the killed job is gone)
wait_free() {
  local i
  for i in $(seq 300); do
    flock -n "$1/sweep.record.lock" true 2> /dev/null && return 0
    sleep 0.1
  done
  return 1
}

if [ "$mode" = shards ]; then
  # ---- 3 shards into one folder, merged: the serial bytes ----
  for k in 0 1 2; do
    "$burrow" sweep sw.ini --shard $k/3 --out sh --quiet || bad "shard $k/3"
  done
  if [ "$(ls sh)" = "$(printf 'sweep-shard-0-of-3.record\nsweep-shard-1-of-3.record\nsweep-shard-2-of-3.record')" ]
  then ok; else bad "shard files: $(ls sh)"; fi
  "$burrow" sweep sw.ini --merge sh --out mg > mg.txt 2>&1 || bad "merge: $(cat mg.txt)"
  same ref/sweep.csv mg/sweep.csv "3 shards merged"
  # ---- each shard in its own folder (a job array with per-task folders) ----
  for k in 0 1 2; do "$burrow" sweep sw.ini --shard $k/3 --threads 2 --out d$k --quiet; done
  "$burrow" sweep sw.ini --merge d0 d1 d2 --out mg2 --quiet || bad "merge of three folders"
  same ref/sweep.csv mg2/sweep.csv "3 shards in 3 folders merged"
  # ---- a missing shard is named ----
  rm d1/sweep-shard-1-of-3.record
  "$burrow" sweep sw.ini --merge d0 d2 --out mg3 > /dev/null 2> err.txt
  rc=$?
  if [ $rc -eq 2 ] && grep -q "shard 1/3 is missing: no sweep-shard-1-of-3.record in d0, d2" err.txt &&
     [ ! -e mg3/sweep.csv ]; then ok; else bad "missing shard: rc $rc, $(cat err.txt)"; fi
  # ---- an incomplete shard is named ----
  head -3 d2/sweep-shard-2-of-3.record > t && mv t d2/sweep-shard-2-of-3.record
  "$burrow" sweep sw.ini --merge d0 d2 sh --out mg4 > /dev/null 2> err.txt
  rc=$?
  if [ $rc -eq 2 ] && grep -q "shard 2/3 is incomplete: 9 of its points missing in d2/sweep-shard-2-of-3.record" err.txt
  then ok; else bad "incomplete shard: rc $rc, $(cat err.txt)"; fi
  # ...and rerunning it resumes the two points it has and completes it
  "$burrow" sweep sw.ini --shard 2/3 --out d2 > out.txt || bad "shard 2/3 resumed"
  if grep -q "11 of 35 points .* 2 resumed" out.txt; then ok; else bad "shard resume: $(cat out.txt)"; fi
  "$burrow" sweep sw.ini --merge d0 d2 sh --out mg5 --quiet || bad "merge after the shard was finished"
  same ref/sweep.csv mg5/sweep.csv "merge with a finished shard"
  # ---- option errors ----
  "$burrow" sweep sw.ini --shard 3/3 --out o > /dev/null 2> err.txt
  if [ $? -eq 2 ] && grep -q -- "--shard 3/3: expected K/N with 0 <= K < N" err.txt; then ok; else bad "--shard 3/3: $(cat err.txt)"; fi
  "$burrow" sweep sw.ini --shard 1/3 --merge sh --out o > /dev/null 2> err.txt
  if [ $? -eq 2 ]; then ok; else bad "--shard with --merge accepted"; fi
  "$burrow" sweep sw.ini --merge --out o > /dev/null 2> err.txt
  if [ $? -eq 2 ] && grep -q "option '--merge' needs a value" err.txt; then ok; else bad "--merge without a folder: $(cat err.txt)"; fi
  # a shard of another sweep is refused, naming its file
  printf '[sweep]\nmodel = thrust\naxis.1 = actuator.freq_hz: 2:14:7\naxis.2 = actuator.fmax_n: 0.5:3:5\n[sim]\ncycles = 41\nskip_cycles = 10\n[actuator]\nsaturate = false\n' > sw41.ini
  "$burrow" sweep sw41.ini --merge sh --out o > /dev/null 2> err.txt
  if [ $? -eq 2 ] && grep -q "sh/sweep-shard-0-of-3.record: recorded by a different sweep" err.txt; then ok; else bad "merge of another sweep's shards: $(cat err.txt)"; fi

  # ---- resume: a truncated last line is dropped and its point recomputed ----
  # a sweep killed (SIGKILL) after some points, its record cut to the header,
  # ten points and half a line, as a kill during a write would leave it
  mkdir tr
  "$burrow" sweep long.ini --threads 1 --out tr --quiet > /dev/null 2>&1 &
  pid=$!
  wait_lines tr 6 $pid || bad "the killed sweep recorded nothing"
  kill -9 $pid 2> /dev/null
  wait $pid 2> /dev/null
  was_cut tr
  n=$(lines tr/sweep.record)
  head -5 tr/sweep.record > t
  torn=$(sed -n 6p tr/sweep.record)
  printf '%s' "${torn:0:$((${#torn} / 2))}" >> t # the first half, no newline
  mv t tr/sweep.record
  "$burrow" sweep long.ini --threads 2 --out tr > out.txt 2> err.txt || bad "resume after a torn line"
  if grep -q "sweep.record:6: truncated line dropped" err.txt && grep -q "4 resumed" out.txt; then ok
  else bad "torn line: $(cat err.txt) $(cat out.txt)"; fi
  "$burrow" sweep long.ini --threads 2 --out longref --quiet
  same longref/sweep.csv tr/sweep.csv "resumed after SIGKILL and a torn line (killed after $n lines)"
  if [ "$(ls tr)" = "$(printf 'sweep.csv\nsweep.json')" ]; then ok; else bad "files left after a complete sweep: $(ls tr)"; fi

  # ---- SIGINT: a graceful stop; the record valid, the rerun resumes to the same bytes ----
  # four cosim points of ~0.3 s each (more under ASan): interrupted after the first
  printf '[sweep]\nmodel = cosim\nbase = %s\naxis.1 = actuator.volts: 9:11:4\n[sim]\nduration_s = 2\n[cosim]\nsnapshot_every = 0\n[output]\nplots = false\n' "$src/scenarios/s_curve.ini" > swi.ini
  "$burrow" sweep swi.ini --threads 1 --out iref --quiet || bad "uninterrupted cosim sweep"
  mkdir si
  "$burrow" sweep swi.ini --threads 1 --out si > si.out 2> si.err &
  pid=$!
  wait_lines si 1 $pid || bad "the sweep to interrupt recorded nothing"
  kill -INT $pid
  wait $pid
  rc=$?
  n=$(($(lines si/sweep.record) - 1))
  if [ $rc -eq 130 ] && [ ! -e si/sweep.csv ] && [ ! -e si/sweep.json ] &&
     grep -qx "sweep: interrupted after $n of 4 points ($n this run); the record is si/sweep.record; rerun the same command to resume" si.err &&
     [ "$n" -ge 1 ] && [ "$n" -lt 4 ]; then ok
  else bad "SIGINT to a cosim sweep: rc $rc, $n points recorded, $(ls si), $(cat si.err)"; fi
  # every line of the record is whole and verified: the rerun drops nothing and resumes them all
  "$burrow" sweep swi.ini --threads 1 --out si > si.out 2> si.err || bad "resume after SIGINT: $(cat si.err)"
  if grep -q "; $n resumed)" si.out && ! grep -q dropped si.err; then ok; else bad "resume after SIGINT: $(cat si.out si.err)"; fi
  same iref/sweep.csv si/sweep.csv "interrupted by SIGINT after $n points, resumed"

  # ---- a changed sweep refuses to resume, with a clear message ----
  mkdir ch
  "$burrow" sweep long.ini --threads 1 --out ch --quiet > /dev/null 2>&1 &
  pid=$!
  wait_lines ch 3 $pid
  kill -9 $pid 2> /dev/null
  wait $pid 2> /dev/null
  was_cut ch
  "$burrow" sweep long.ini --set sim.cycles=301 --out ch > /dev/null 2> err.txt
  rc=$?
  if [ $rc -eq 2 ] && grep -q "ch/sweep.record: recorded by a different sweep (record [0-9a-f]*, long.ini now [0-9a-f]*): the sweep file, its base scenario or a --set changed since; delete the record to start over" err.txt
  then ok; else bad "changed sweep resumed: rc $rc, $(cat err.txt)"; fi
  "$burrow" sweep long.ini --out ch --quiet || bad "resume of the unchanged sweep"
  same longref/sweep.csv ch/sweep.csv "resumed after a refused changed sweep"

  # ---- a locked record: a second sweep into the same folder is refused ----
  rm -rf lk && mkdir lk
  flock lk/sweep.record.lock sleep 30 &
  holder=$!
  for i in $(seq 50); do flock -n lk/sweep.record.lock true 2> /dev/null || break; sleep 0.1; done
  "$burrow" sweep sw.ini --out lk > /dev/null 2> err.txt
  rc=$?
  if [ $rc -eq 3 ] && grep -q "lk/sweep.record: in use by another burrow sweep" err.txt; then ok; else bad "locked record: rc $rc, $(cat err.txt)"; fi
  kill "$holder"
  wait "$holder" 2> /dev/null
  holder=

  # ---- a failed point is recorded failed and never run again ----
  # a point that fails when it runs: its mesh past the memory budget (the 10 m
# fin's 20,000 triangles need ~0.013 GB of the 0.01 GB given)
printf '[sweep]\nmodel = thrust\naxis.1 = robot.fin_width_m: 0.01:10:3\n[robot]\nfin_length_m = 0.02\n[medium]\nlaw = rft\n[sim]\ncycles = 20\nskip_cycles = 5\n' > sw_fail.ini
  BURROW_MEMORY_GB=0.01 "$burrow" sweep sw_fail.ini --out fl > out.txt 2> err.txt
  rc=$?
  if [ $rc -eq 1 ] && grep -q "^2,10,failed,,,,,,," fl/sweep.csv && grep -q "point 2 failed" err.txt &&
     grep -q "1 failed points are kept as failed in fl/sweep.record" out.txt; then ok
  else bad "failed point: rc $rc, $(cat err.txt)"; fi
  cp fl/sweep.csv fl1.csv
  BURROW_MEMORY_GB=0.01 "$burrow" sweep sw_fail.ini --out fl > out.txt 2> err.txt
  rc=$?
  if [ $rc -eq 1 ] && ! grep -q "point 2 failed" err.txt && grep -q "3 resumed" out.txt; then ok
  else bad "failed point run again: rc $rc, $(cat err.txt) $(cat out.txt)"; fi
  same fl1.csv fl/sweep.csv "rerun of a sweep with a failed point"
fi

if [ "$mode" = mpi ]; then
  # OpenMPI leaks in MPI_Finalize from components it has already dlclose()d,
  # so LeakSanitizer shows them as <unknown module> and no suppression can
  # name them: leak detection is off for the ranks only. Every serial run here
  # and in the shards test, through the same sweep code, keeps it on.
  mpi=(env "ASAN_OPTIONS=${ASAN_OPTIONS:+$ASAN_OPTIONS:}detect_leaks=0" "$mpirun" --oversubscribe)
  [ "$(id -u)" -eq 0 ] && export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
  # ---- 2 and 3 ranks: the serial bytes, thrust and cosim ----
  for np in 2 3; do
    "${mpi[@]}" -np $np "$burrow" sweep sw.ini --threads 1 --out t$np > out.txt 2> err.txt ||
      bad "mpirun -np $np thrust: $(cat err.txt)"
    same ref/sweep.csv t$np/sweep.csv "thrust sweep on $np ranks"
  done
  if grep -q "35 points .* on 3 ranks x 1 threads" out.txt; then ok; else bad "3-rank summary: $(cat out.txt)"; fi
  "$burrow" sweep swc.ini --threads 1 --out cref --quiet || bad "serial cosim sweep"
  for np in 2 3; do
    "${mpi[@]}" -np $np "$burrow" sweep swc.ini --threads 1 --out c$np --quiet 2> err.txt ||
      bad "mpirun -np $np cosim: $(cat err.txt)"
    same cref/sweep.csv c$np/sweep.csv "cosim sweep on $np ranks"
  done
  # ---- SIGINT to mpirun: it sends SIGTERM to the ranks (about a second later,
  # SIGKILL a second after that); they stop, rank 0 says so, the record resumes ----
  # The sweep must outlast that second after its first point is recorded. An
  # optimised build runs its 24 points of 2 s in well under a second, so then
  # the points are lengthened to make the sweep take about 4 s (a sanitized
  # build takes longer than that at 2 s and keeps them).
  swm() {
    printf '[sweep]\nmodel = cosim\nbase = %s\naxis.1 = actuator.volts: 9:11:24\n[sim]\nduration_s = %s\n[cosim]\nsnapshot_every = 0\n[output]\nplots = false\n' "$src/scenarios/s_curve.ini" "$1" > swm.ini
    "$burrow" sweep swm.ini --threads 2 --out mref --quiet || bad "cosim sweep of 24 points of $1 s in one process"
  }
  t0=$(date +%s%N)
  swm 2
  ms=$((($(date +%s%N) - t0) / 1000000))
  if [ "$ms" -lt 4000 ]; then
    dur=$(((8000 + ms - 1) / (ms > 0 ? ms : 1)))
    [ "$dur" -le 64 ] || dur=64
    rm -rf mref
    swm "$dur"
  fi
  "${mpi[@]}" -np 2 "$burrow" sweep swm.ini --threads 1 --out mi > mi.out 2> mi.err &
  pid=$!
  wait_lines mi 1 $pid || bad "the sweep under mpirun to interrupt recorded nothing"
  kill -INT $pid
  wait $pid 2> /dev/null
  wait_free mi || bad "ranks still hold the record after SIGINT to mpirun"
  n=$(($(lines mi/sweep.record) - 1))
  if [ ! -e mi/sweep.csv ] && [ "$n" -lt 24 ] &&
     grep -qx "sweep: interrupted after $n of 24 points ($n this run); the record is mi/sweep.record; rerun the same command to resume" mi.err
  then ok; else bad "SIGINT to mpirun: $n points recorded, $(ls mi), $(cat mi.err)"; fi
  "$burrow" sweep swm.ini --threads 2 --out mi > mi.out 2> mi.err || bad "resume after SIGINT to mpirun: $(cat mi.err)"
  if grep -q "; $n resumed)" mi.out && ! grep -q dropped mi.err; then ok; else bad "resume after SIGINT to mpirun: $(cat mi.out mi.err)"; fi
  same mref/sweep.csv mi/sweep.csv "SIGINT to mpirun after $n points, resumed in one process"
  # ---- SIGKILL to mpirun mid-sweep, then resume on another rank count ----
  "$burrow" sweep long.ini --threads 2 --out longref --quiet
  "${mpi[@]}" -np 2 "$burrow" sweep long.ini --threads 1 --out km --quiet > /dev/null 2>&1 &
  pid=$!
  wait_lines km 3 $pid || bad "the sweep under mpirun recorded nothing"
  kill -9 $pid
  wait $pid 2> /dev/null
  wait_free km || bad "ranks still hold the record after mpirun was killed"
  was_cut km
  n=$(lines km/sweep.record)
  "${mpi[@]}" -np 3 "$burrow" sweep long.ini --threads 1 --out km > out.txt 2> err.txt || bad "resume after SIGKILL to mpirun: $(cat err.txt)"
  same longref/sweep.csv km/sweep.csv "killed mpirun after $n lines, resumed on 3 ranks"
  if grep -qE "\(.*[1-9][0-9]* resumed\)" out.txt && [ "$n" -lt 25 ]; then ok; else bad "nothing resumed: $(cat out.txt)"; fi
  # ---- SIGKILL to one worker rank: the job ends, the record holds what rank 0 received ----
  "${mpi[@]}" -np 3 "$burrow" sweep long.ini --threads 1 --out kr --quiet > /dev/null 2>&1 &
  pid=$!
  wait_lines kr 3 $pid || bad "the 3-rank sweep recorded nothing"
  victim=$(pgrep -P $pid | tail -1)
  [ -n "$victim" ] && kill -9 "$victim"
  wait $pid 2> /dev/null
  wait_free kr || bad "ranks still hold the record after a rank was killed"
  was_cut kr
  n=$(lines kr/sweep.record)
  # a changed sweep refuses to resume it under MPI too: every rank exits 2, one message
  "${mpi[@]}" -np 2 "$burrow" sweep long.ini --set sim.skip_cycles=51 --threads 1 --out kr > /dev/null 2> err.txt
  rc=$?
  if [ $rc -eq 2 ] && [ "$(grep -c "recorded by a different sweep" err.txt)" -eq 1 ]; then ok
  else bad "changed sweep under MPI: rc $rc, $(cat err.txt)"; fi
  "$burrow" sweep long.ini --threads 2 --out kr > out.txt 2> err.txt || bad "serial resume after a killed rank: $(cat err.txt)"
  same longref/sweep.csv kr/sweep.csv "killed rank after $n lines, resumed in one process"
fi

echo "sweep_cluster $mode: $pass passed, $fail failed"
[ $fail -eq 0 ]
