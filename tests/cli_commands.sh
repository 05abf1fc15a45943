# Command-line tests of the model commands (sourced by tests/cli.sh, which
# defines expect, ok, bad, $burrow, $src and runs in a scratch folder).

# ---- bad input: exit 2, one line naming file:line: section.key = value: reason ----
printf '[robot]\nradius_m = -0.01\n' > neg.ini
expect 2 "^burrow: neg.ini:2: robot.radius_m = -0.01: must be > 0$" -- thrust neg.ini --out o
printf '[robot]\nshell_mass_kg = -0.1\n' > negmass.ini
expect 2 "negmass.ini:2: robot.shell_mass_kg = -0.1: must be > 0" -- thrust negmass.ini --out o
printf '[actuator]\nfreq = 3\n' > unk.ini
expect 2 "unk.ini:2: actuator.freq = 3: unknown key \(did you mean actuator.freq_hz\?\)" -- thrust unk.ini --out o
printf '[actuatr]\nfreq_hz = 3\n' > sec.ini
expect 2 "sec.ini:2: .*unknown section \[actuatr\]" -- thrust sec.ini --out o
printf '[actuator]\nfreq_hz = three\n' > type.ini
expect 2 "type.ini:2: actuator.freq_hz = three: expected a real number" -- thrust type.ini --out o
printf '[actuator]\nfreq_hz = nan\n' > nan.ini
expect 2 "nan.ini:2: actuator.freq_hz = nan: must be a finite number" -- thrust nan.ini --out o
printf '[actuator]\nduty = 2\n' > range.ini
expect 2 "range.ini:2: actuator.duty = 2: must be in \(0, 1\)" -- thrust range.ini --out o
expect 2 "missing.ini: cannot open" -- thrust missing.ini --out o
: > empty.ini
expect 2 "empty.ini: empty scenario" -- thrust empty.ini --out o
head -c 3000 /dev/urandom | tr -d '\n' > bin.ini; printf '\001\000' >> bin.ini
expect 2 "bin.ini:1: (binary data|line is)" -- thrust bin.ini --out o
{ printf '[steering]\nschedule = '; head -c 1048576 /dev/zero | tr '\0' '1'; printf '\n'; } > long.ini
expect 2 "long.ini:2: line is 1048588 bytes long" -- thrust long.ini --out o
printf '[actuator]\nfreq_hz = 5\nfreq_hz = 6\n' > dup.ini
expect 2 "dup.ini:3: actuator.freq_hz = 6: duplicated key \(first set at line 2\)" -- thrust dup.ini --out o
expect 2 "--set actuator.freq_hz: expected section.key=value" -- thrust --set actuator.freq_hz --out o
expect 2 "--set: actuator.fmax_n = -1: must be >= 0" -- thrust --set actuator.fmax_n=-1 --out o
expect 2 "unknown option '--frob'" -- thrust --frob
expect 2 "--set: steering.spin_period_m = 0.02: a duty cycle counts time \(steering.spin_period_s\) or distance" -- path --set steering.spin_period_m=0.02 --set steering.spin_period_s=1 --out o
# a duty cycle over 20 mm slid forward at 10 mm/s is the one over 2 s (the needle model)
"$burrow" path --quiet --set steering.spin_period_m=0.02 --set steering.spin_duty=0.5 --set reduced.speed_m_s=0.01 --set sim.duration_s=4 --set output.plots=false --out pm > /dev/null 2>&1
"$burrow" path --quiet --set steering.spin_period_s=2 --set steering.spin_duty=0.5 --set reduced.speed_m_s=0.01 --set sim.duration_s=4 --set output.plots=false --out ps > /dev/null 2>&1
if [ -s pm/path.csv ] && cmp -s pm/path.csv ps/path.csv; then ok; else bad "spin_period_m = 0.02 at 0.01 m/s differs from spin_period_s = 2"; fi
# the tabulated model's rows are co-simulations evaluated at the start pose only: the
# run's snapshot volume (here ~7 GB, were it a 3D run) is neither warned about nor
# counted against memory
"$burrow" path "$src/scenarios/s_curve.ini" --quiet --set reduced.kinematics=table --set reduced.table_step_deg=120 \
  --set sim.duration_s=600 --set sim.sample_hz=100 --set cosim.snapshot_every=1 --set output.plots=false --out ptab > ptab.out 2> ptab.err
if [ -s ptab/path.csv ] && [ ! -s ptab.err ]; then ok; else bad "path with the table: $(head -c 300 ptab.err)"; fi
# a row the co-simulation refuses names its roll before the key
expect 2 "turn table row at psi = 0 deg: --set: cosim.disturbed_res_m = 0.02: voxels wider" -- path "$src/scenarios/s_curve.ini" \
  --set reduced.kinematics=table --set cosim.disturbed_res_m=0.02 --out o
expect 2 "missing SCENARIO.ini" -- run
printf '[steering]\nschedule = 0:0, 10\n' > sched.ini
expect 2 "sched.ini:2: steering.schedule = 0:0, 10: expected" -- run sched.ini --out o
if [ -e o/thrust.csv ] || [ -e o/summary.json ]; then bad "bad input left output files"; else ok; fi

# ---- the commands work and write what they say ----
expect 0 "mean velocity" -- thrust --set sim.cycles=20 --set sim.skip_cycles=5 --out th
for f in thrust.csv events.csv summary.json thrust.png; do
  if [ -s "th/$f" ]; then ok; else bad "thrust did not write $f"; fi
done
if grep -q '"mean_velocity_m_s"' th/summary.json && grep -q '"state_fraction"' th/summary.json &&
   grep -qE '"diverged":[[:space:]]*false' th/summary.json; then ok; else bad "thrust summary.json keys"; fi
if ls th/*.tmp.* > /dev/null 2>&1; then bad "temporary files left in th/"; else ok; fi

expect 0 "bicycle model" -- path "$src/scenarios/fig3_bicycle.ini" --out pa
if [ -s pa/path.csv ] && [ -s pa/path_top.png ]; then ok; else bad "path outputs"; fi

expect 0 "reduced model" -- run "$src/scenarios/s_curve.ini" --model reduced --set sim.duration_s=4 --out ru
for f in trajectory.csv summary.json path_top.png path_side.png axial.png inner.png; do
  if [ -s "ru/$f" ]; then ok; else bad "run did not write $f"; fi
done
if head -1 ru/trajectory.csv | grep -q '^t_s,x_m,y_m,z_m,qw,qx,qy,qz,roll_deg,pitch_deg,yaw_deg,s_rel_m,v_axial_m_s,state,f_solenoid_n,psi_deg$'; then ok; else bad "trajectory.csv header"; fi
for k in model scenario duration_s net_displacement_m mean_axial_speed_m_s path_length_m segments \
         final_position_m final_rpy_deg depth_change_m disturbed_volume_m3 wall_time_s realtime_factor \
         steps resolved_scenario; do
  if grep -q "\"$k\"" ru/summary.json; then ok; else bad "summary.json lacks $k"; fi
done
expect 2 "--model frob: expected one of reduced\|cosim" -- run "$src/scenarios/s_curve.ini" --model frob --out o

# ---- the 3D co-simulation: files for ParaView and octovis ----
expect 0 "cosim model" -- run "$src/scenarios/s_curve.ini" --set sim.duration_s=2 --out co
for f in trajectory.csv summary.json disturbed.bt robot.pvd robot_000000.vtp path.vtp path_top.png; do
  if [ -s "co/$f" ]; then ok; else bad "cosim run did not write $f"; fi
done
if grep -q '"model":[[:space:]]*"cosim"' co/summary.json && head -c 16 co/disturbed.bt | grep -q "Octomap"; then ok; else bad "cosim summary or .bt header"; fi
if grep -q '<VTKFile type="Collection"' co/robot.pvd && grep -q '<VTKFile type="PolyData"' co/robot_000000.vtp; then ok; else bad "VTK files"; fi
# the same scenario twice gives the same bytes
"$burrow" run "$src/scenarios/s_curve.ini" --set sim.duration_s=2 --out co2 --quiet > /dev/null 2>&1
if cmp -s co/trajectory.csv co2/trajectory.csv; then ok; else bad "cosim trajectory.csv differs between two runs"; fi
if cmp -s co/robot_000050.vtp co2/robot_000050.vtp && cmp -s co/path.vtp co2/path.vtp; then ok; else bad "cosim snapshots differ between two runs"; fi
# Ctrl-C: the run stops, keeps what it has, leaves nothing half-written
"$burrow" run "$src/scenarios/s_curve.ini" --set sim.duration_s=100000 --out intr --quiet > /dev/null 2> intr.err &
pid=$!
for i in $(seq 1 100); do [ -s intr/robot_000000.vtp ] && break; sleep 0.1; done
sleep 0.5
kill -INT $pid
wait $pid
rc=$?
if [ $rc -eq 130 ]; then ok; else bad "interrupted run exited $rc, expected 130: $(cat intr.err)"; fi
if [ -s intr/trajectory.csv ] && [ -s intr/summary.json ] && [ -s intr/robot.pvd ]; then ok; else bad "interrupted run lost its files"; fi
if ls intr/*.tmp.* > /dev/null 2>&1; then bad "interrupted run left temporary files"; else ok; fi
n=$(awk -F, 'NR > 1 && NF != 16' intr/trajectory.csv | wc -l)
if [ "$n" -eq 0 ] && [ "$(wc -l < intr/trajectory.csv)" -gt 2 ]; then ok; else bad "interrupted trajectory.csv has broken rows"; fi

# ---- sweeps: bad files, determinism over thread counts ----
printf '[sweep]\nmodel = thrust\naxis.1 = actuator.freqq: 1:2:3\n' > sw_unk.ini
expect 2 "sw_unk.ini:3: sweep.axis.1 = actuator.freqq: 1:2:3: unknown key \(did you mean actuator.freq_hz\?\)" -- sweep sw_unk.ini --out o
printf '[sweep]\nmodel = thrust\naxis.1 = actuator.freq_hz: 1:2:0\n' > sw_zero.ini
expect 2 "sw_zero.ini:3: sweep.axis.1 = .*count must be >= 1" -- sweep sw_zero.ini --out o
printf '[sweep]\nmodel = thrust\naxis.1 = actuator.freq_hz: 5:2:4\n' > sw_rev.ini
expect 2 "sw_rev.ini:3: sweep.axis.1 = .*reversed or empty range" -- sweep sw_rev.ini --out o
printf '[sweep]\nmodel = thrust\naxis.1 = actuator.duty: 0.5:1.5:3\n' > sw_range.ini
expect 2 "sw_range.ini:3: actuator.duty = 1: must be in|sw_range.ini:3: actuator.duty = 1.5" -- sweep sw_range.ini --out o
printf '[sweep]\nmodel = frob\naxis.1 = actuator.freq_hz: 1:2:3\n' > sw_model.ini
expect 2 "sw_model.ini:2: sweep.model = frob: expected one of" -- sweep sw_model.ini --out o
printf '[sweep]\nmodel = thrust\naxis.1 = actuator.freq_hz: 2:14:7\naxis.2 = actuator.fmax_n: 0.5:3:5\n[sim]\ncycles = 40\nskip_cycles = 10\n[actuator]\nsaturate = false\n' > sw.ini
expect 0 "35 points" -- sweep sw.ini --threads 1 --out s1
expect 0 "35 points" -- sweep sw.ini --threads 2 --out s2
if cmp -s s1/sweep.csv s2/sweep.csv; then ok; else bad "sweep.csv differs between 1 and 2 threads"; fi
if [ "$(wc -l < s1/sweep.csv)" -eq 36 ] && [ -s s1/sweep.png ]; then ok; else bad "sweep outputs"; fi
if [ -e s1/sweep.record ]; then bad "sweep record left after a complete sweep"; else ok; fi

# ---- golden outputs of whole scenarios ----
while read -r name v d ev; do
  case "$name" in "#"*|"") continue ;; esac
  "$burrow" thrust "$src/scenarios/$name.ini" --quiet --set output.plots=false --out "g_$name" > /dev/null 2>&1
  got=$(tr -d ' \t\n' < "g_$name/summary.json" |
        sed -E 's/.*"mean_velocity_m_s":([^,]*),"net_displacement_m":([^,]*),.*"events":([0-9]+),.*/\1 \2 \3/')
  if echo "$got $v $d $ev" | awk '{ rv = ($1 - $4) / $4; rd = ($2 - $5) / $5;
        if (rv < 0) rv = -rv; if (rd < 0) rd = -rd; exit !(rv < 1e-9 && rd < 1e-9 && $3 == $6) }'; then
    ok
  else
    bad "golden $name: got '$got', expected '$v $d $ev'"
  fi
done < "$src/tests/golden/thrust.txt"

# ---- the 1-D check mode through burrow compare agrees with the reduced model ----
expect 0 "cosim vs reduced" -- compare "$src/scenarios/check_1d.ini" --out cmp
rel=$(tr -d ' \t\n' < cmp/compare.json | sed -E 's/.*"net_displacement_m":\{[^}]*"relative_difference":([^,}]*).*/\1/')
if awk -v r="$rel" 'BEGIN { exit !(r < 0.01 && r > -0.01) }'; then ok; else bad "1-D check compare: relative difference $rel"; fi
if [ -s cmp/compare_top.png ] && [ -s cmp/cosim/trajectory.csv ] && [ -s cmp/reduced/trajectory.csv ]; then ok; else bad "compare outputs"; fi

# ---- compare in 3D with --fit: the schedule 0:0, 1:90, 2:180 over 3 s; compare.json's
# errors are consistent (max >= final >= 0, max >= rms, heading max >= final), the fit's
# residual dropped (the plain needle's and the tabulated model's), and every plot and
# the error table exist ----
expect 0 "fit, needle: curvature" -- compare "$src/scenarios/s_curve.ini" --fit --set "steering.schedule=0:0, 1:90, 2:180" \
  --set sim.duration_s=3 --set cosim.mesh_edge_m=0.008 --set cosim.snapshot_every=0 --out cmp3
j=$(tr -d ' \t\n' < cmp3/compare.json)
field() { printf '%s' "$j" | sed -E "s/.*\"$1\":\{[^}]*\"$2\":([^,}]*).*/\1/"; }
pmax=$(field position_error max_m); pfin=$(field position_error final_m); prms=$(field position_error rms_m)
hmax=$(field heading_error max_deg); hfin=$(field heading_error final_deg)
r0=$(field needle residual_rms_before_m); r1=$(field needle residual_rms_m)
t0=$(field table residual_rms_before_m); t1=$(field table residual_rms_m)
if awk -v a="$pmax" -v b="$pfin" -v c="$prms" -v h="$hmax" -v g="$hfin" -v r0="$r0" -v r1="$r1" -v t0="$t0" -v t1="$t1" \
   'BEGIN { exit !(a >= b && b >= 0 && a >= c && c > 0 && h >= g && g >= 0 && r1 < r0 && t1 < t0) }'; then ok
else bad "compare --fit: position error $pmax/$pfin/$prms, heading $hmax/$hfin, residual $r0 -> $r1, table $t0 -> $t1"; fi
if printf '%s' "$j" | grep -q '"compared_point":{"name":"nose","body_x_m":0.2'; then ok
else bad "compare.json: the compared point"; fi
rows=$(grep -c . cmp3/compare_error.csv)
if [ "$rows" -gt 100 ] && [ -s cmp3/compare_front.png ] && [ -s cmp3/compare_3d.png ] && [ -s cmp3/compare_error.png ]; then ok
else bad "compare 3D outputs ($rows rows in compare_error.csv)"; fi
# --fit with the bicycle: compare.json names the key's value (as reduced/summary.json's
# resolved scenario does) and the needle's fit, whose curvature the reduced run takes as phi0
expect 0 "fit, needle: curvature" -- compare "$src/scenarios/s_curve.ini" --fit --set reduced.kinematics=bicycle \
  --set sim.duration_s=1 --set cosim.mesh_edge_m=0.008 --set cosim.snapshot_every=0 --set output.plots=false --out cmpb
jb=$(tr -d ' \t\n' < cmpb/compare.json); sb=$(tr -d ' \t\n' < cmpb/reduced/summary.json)
kb=$(printf '%s' "$sb" | sed -E 's/.*"kinematics":"([a-z]*)".*/\1/')
pb=$(printf '%s' "$jb" | sed -E 's/.*"needle":\{[^}]*"phi0_deg":([^,}]*).*/\1/')
ps=$(printf '%s' "$sb" | sed -E 's/.*"phi0_deg":([^,}]*).*/\1/')
if [ "$kb" = bicycle ] && printf '%s' "$jb" | grep -q "\"reduced_kinematics\":\"$kb\"" &&
   printf '%s' "$jb" | grep -q '"used_by_the_reduced_run":"needle"' &&
   awk -v a="$pb" -v b="$ps" 'BEGIN { d = a - b; exit !(a > 0 && d < 1e-9 && d > -1e-9) }'; then ok
else bad "compare --fit, bicycle: summary kinematics '$kb', fitted phi0 $pb vs the run's $ps: $(printf '%s' "$jb" | head -c 200)"; fi
expect 2 "--fit and --fit-phi0" -- compare "$src/scenarios/s_curve.ini" --fit --fit-phi0 --out cmp4

# ---- the S-curve: one flip of the heading rate, two arcs fitted within 1 mm, radii within 10 % ----
expect 0 "cosim model" -- run "$src/scenarios/s_curve.ini" --set cosim.snapshot_every=0 --set output.plots=false --out sc
# the golden hash of the trajectory (Box2D style): the same bytes everywhere
golden=$(grep -v '^#' "$src/tests/golden/s_curve.sha256")
got=$(sha256sum sc/trajectory.csv | cut -d' ' -f1)
if [ "$got" = "$golden" ]; then ok; else bad "s_curve trajectory.csv hash $got, golden $golden (tests/golden/s_curve.sha256)"; fi
# the heading rate over 1 s windows (500 samples), the time scale of the arcs
flips=$(awk -F, 'NR > 1 && (NR - 2) % 500 == 0 { if (NR > 2) { r = $11 - prev; s = r > 0 ? 1 : (r < 0 ? -1 : 0);
                 if (s != 0 && last != 0 && s != last) n++; if (s != 0) last = s } prev = $11 } END { print n + 0 }' sc/trajectory.csv)
if [ "$flips" -eq 1 ]; then ok; else bad "s_curve: heading rate changed sign $flips times, expected 1"; fi
seg=$(tr -d ' \t\n' < sc/summary.json | grep -oE '"radius_m":[^,]*,"effective_phi0_deg":[^,]*,"fit_rms_m":[^,]*' |
      sed -E 's/"radius_m":([^,]*),"effective_phi0_deg":[^,]*,"fit_rms_m":(.*)/\1 \2/' | tr '\n' ' ')
if echo "$seg" | awk '{ if (NF != 4) exit 1; d = ($1 - $3) / ($1 > $3 ? $1 : $3); if (d < 0) d = -d;
                        exit !(d < 0.1 && $2 < 1e-3 && $4 < 1e-3) }'; then ok; else bad "s_curve arcs (R1 rms1 R2 rms2): $seg"; fi

# ---- a co-simulation sweep: the same bytes for 1 and 2 threads ----
printf '[sweep]\nmodel = cosim\nbase = %s\naxis.1 = actuator.volts: 9:11:2\n[sim]\nduration_s = 0.6\n[cosim]\nsnapshot_every = 0\n' "$src/scenarios/s_curve.ini" > swc.ini
expect 0 "2 points" -- sweep swc.ini --threads 1 --out c1
expect 0 "2 points" -- sweep swc.ini --threads 2 --out c2
if cmp -s c1/sweep.csv c2/sweep.csv; then ok; else bad "cosim sweep.csv differs between 1 and 2 threads"; fi

# ---- burrow force: a buried closed body under the paper law feels gamma rho g V upward ----
cat > cube.stl <<'STL'
solid cube
facet normal 0 0 -1
 outer loop
  vertex 0 0 0
  vertex 0 1 0
  vertex 1 1 0
 endloop
endfacet
facet normal 0 0 -1
 outer loop
  vertex 0 0 0
  vertex 1 1 0
  vertex 1 0 0
 endloop
endfacet
facet normal 0 0 1
 outer loop
  vertex 0 0 1
  vertex 1 0 1
  vertex 1 1 1
 endloop
endfacet
facet normal 0 0 1
 outer loop
  vertex 0 0 1
  vertex 1 1 1
  vertex 0 1 1
 endloop
endfacet
facet normal 0 -1 0
 outer loop
  vertex 0 0 0
  vertex 1 0 0
  vertex 1 0 1
 endloop
endfacet
facet normal 0 -1 0
 outer loop
  vertex 0 0 0
  vertex 1 0 1
  vertex 0 0 1
 endloop
endfacet
facet normal 0 1 0
 outer loop
  vertex 0 1 0
  vertex 0 1 1
  vertex 1 1 1
 endloop
endfacet
facet normal 0 1 0
 outer loop
  vertex 0 1 0
  vertex 1 1 1
  vertex 1 1 0
 endloop
endfacet
facet normal -1 0 0
 outer loop
  vertex 0 0 0
  vertex 0 0 1
  vertex 0 1 1
 endloop
endfacet
facet normal -1 0 0
 outer loop
  vertex 0 0 0
  vertex 0 1 1
  vertex 0 1 0
 endloop
endfacet
facet normal 1 0 0
 outer loop
  vertex 1 0 0
  vertex 1 1 0
  vertex 1 1 1
 endloop
endfacet
facet normal 1 0 0
 outer loop
  vertex 1 0 0
  vertex 1 1 1
  vertex 1 0 1
 endloop
endfacet
endsolid cube
STL
# a 20 mm cube (file in mm), its top 30 mm deep: F_z = gamma rho g V = 0.5 * 1510 * 9.81 * 8e-6
expect 0 "force_n" -- force --mesh cube.stl --set robot.mesh_scale=0.02 --position 0,0,-0.05 --facets f.csv --vtp f.vtp
fz=$(tr -d ' \t\n' < out.txt | sed -E 's/.*"force_n":\[([^],]*),([^],]*),([^]]*)\].*/\3/')
if awk -v f="$fz" 'BEGIN { e = 0.5 * 1510 * 9.81 * 8e-6; d = (f - e) / e; if (d < 0) d = -d; exit !(d < 1e-9) }'; then ok; else bad "force on a buried cube: F_z = $fz"; fi
if [ "$(wc -l < f.csv)" -eq 13 ] && grep -q "<Polys>" f.vtp; then ok; else bad "force --facets / --vtp"; fi
head -n 40 cube.stl > open.stl; echo "endsolid cube" >> open.stl
expect 2 "open.stl" -- force --mesh open.stl
expect 2 "--velocity 1,2: expected three finite numbers" -- force --velocity 1,2
# the parametric robot as the medium sees it: no faces where shell and tip
# touch, so its buried area is the outer surface in closed form (30 deg bevel:
# 2 pi R (L - b) + pi R b + pi R^2 + pi R^2 / sin a, b = 2R / tan a), not 2 pi R^2 more
expect 0 "parametric robot" -- force --set robot.bevel_deg=30 --set robot.depth_m=0.1
ar=$(tr -d ' \t\n' < out.txt | sed -E 's/.*"buried_area_m2":([^,}]*).*/\1/')
if awk -v a="$ar" 'BEGIN { R = 0.016; L = 0.2; pi = atan2(0, -1); t = pi / 6; b = 2 * R * cos(t) / sin(t);
    e = 2 * pi * R * (L - b) + pi * R * b + pi * R * R + pi * R * R / sin(t);
    d = (a - e) / e; if (d < 0) d = -d; exit !(d < 0.005) }'; then ok; else bad "force on the parametric robot: buried area $ar"; fi

# ---- the reduced model in 3D: bounds, speed, the rft drag; the weight key ----
printf '[sim]\nduration_s = 60\n' > red.ini
# rolled to 90 deg the needle turns up on R = 0.495 m: it stops where its front
# (0.2 m ahead of the rear) reaches the surface, with the time in the summary
expect 0 "stopped: breached the surface at t = " -- run red.ini --set sim.model=reduced --set steering.roll_deg=90 --set sim.duration_s=60 --set reduced.speed_m_s=0.005 --set output.plots=false --out red90
if grep -q '"stopped":[[:space:]]*true' red90/summary.json && grep -q '"mean_axial_speed_m_s":[[:space:]]*0.005,' red90/summary.json; then ok; else bad "reduced: no stop or speed in summary.json"; fi
tb=$(sed -nE 's/.*"stop_message":[[:space:]]*"breached the surface at t = ([0-9.e+-]+) s.*/\1/p' red90/summary.json)
if awk -v t="$tb" 'BEGIN { k = sin(22 * atan2(0, -1) / 180) / cos(22 * atan2(0, -1) / 180) / 0.2; lo = 0; hi = 1.5;
    for (i = 0; i < 100; ++i) { m = (lo + hi) / 2; if (-0.045 + (1 - cos(m)) / k + 0.2 * sin(m) > 0) hi = m; else lo = m }
    e = lo / (k * 0.005); d = t - e; if (d < 0) d = -d; exit !(d < 1e-3) }'; then ok; else bad "reduced breach time $tb"; fi
# under rft the reduced model's drag is the co-simulation's axial resistance
expect 0 "" -- run red.ini --set sim.model=reduced --set medium.law=rft --set sim.duration_s=1 --set output.plots=false --out redrft
expect 0 "" -- run red.ini --set medium.law=rft --set sim.duration_s=0.01 --set output.plots=false --out cosrft
a=$(sed -nE 's/.*"axial_resistance_fwd_n":[[:space:]]*([^,]*),.*/\1/p' redrft/summary.json)
b=$(sed -nE 's/.*"axial_resistance_fwd_n":[[:space:]]*([^,]*),.*/\1/p' cosrft/summary.json)
if [ -n "$a" ] && [ "$a" = "$b" ] && grep -q '"weight":[[:space:]]*"balance"' cosrft/summary.json; then ok; else bad "rft drag reduced $a vs cosim $b, or no weight mode"; fi
expect 2 "cosim.weight = heavy: expected one of held\|bearing\|balance" -- run red.ini --set cosim.weight=heavy --out o

# ---- limits and failed points ----
printf '[sweep]\nmodel = thrust\naxis.1 = actuator.freq_hz: 1:2:1000000\naxis.2 = actuator.fmax_n: 1:2:1000000\n' > sw_big.ini
expect 2 "sw_big.ini:4: sweep.axis.2: more than 10000000 points" -- sweep sw_big.ini --out o
expect 2 "--set: sim.sample_hz = 1000000000000: .*at most 1e8" -- path --set sim.sample_hz=1e12 --set reduced.speed_m_s=0.001 --out o
expect 2 "sim.skip_cycles = 3000000000: expected an integer" -- thrust --set sim.skip_cycles=3000000000 --out o
printf 'junk line\n[sim]\ncycles = x\n' > syn.ini
expect 2 "syn.ini:1: syntax error" -- thrust syn.ini --out o
# a point that fails when it runs: its mesh past the memory budget (the 10 m
# fin's 20,000 triangles need ~0.013 GB of the 0.01 GB given)
printf '[sweep]\nmodel = thrust\naxis.1 = robot.fin_width_m: 0.01:10:3\n[robot]\nfin_length_m = 0.02\n[medium]\nlaw = rft\n[sim]\ncycles = 20\nskip_cycles = 5\n' > sw_fail.ini
BURROW_MEMORY_GB=0.01 "$burrow" sweep sw_fail.ini --out sf > /dev/null 2> sf.err
rc=$?
if [ $rc -eq 1 ] && grep -q ",failed" sf/sweep.csv && [ "$(grep -c ',ok\|,stalled\|,backward' sf/sweep.csv)" -eq 2 ]; then ok; else bad "sweep with a failing point: rc $rc, $(cat sf.err)"; fi
printf '[sweep]\nmodel = thrust\nbase = nothere.ini\naxis.1 = actuator.freq_hz: 1:2:2\n' > sw_base.ini
expect 2 "sw_base.ini:3: sweep.base = nothere.ini: .*cannot open" -- sweep sw_base.ini --out o

# ---- long values of [sweep] and [obstacle.NAME] keys continue on indented lines ----
printf '[sweep]\nmodel = thrust\naxis.1 = actuator.freq_hz:\n   1:2:2\nmetrics = mean_velocity_m_s,\n  events\n[sim]\ncycles = 10\nskip_cycles = 2\n[obstacle.g]\ntype = hull\npoints_m = 0,0,0; 0.1,0,0;\n  0,0.1,0; 0,0,0.1\n' > cont.ini
expect 0 "2 points" -- sweep cont.ini --out ct
if [ "$(head -1 ct/sweep.csv)" = "index,actuator.freq_hz,status,mean_velocity_m_s,events" ] &&
   tr -d '\n' < ct/sweep.json | grep -q '"points_m":[[:space:]]*"0,0,0; 0.1,0,0; 0,0.1,0; 0,0,0.1"'; then ok; else bad "continuation lines in [sweep] / [obstacle]"; fi
expect 2 "--mesh.*cannot open|/nope.stl" -- force --mesh /nope.stl
expect 2 "is a directory" -- thrust . --out o

# ---- burrow dem: without LIGGGHTS it says how to install it (exit 2); the deck needs none ----
if PATH=/nonexistent "$burrow" dem --set robot.bevel_deg=90 --set robot.length_m=0.06 --position -0.03,0,-0.045 \
  --velocity 0.02,0,0 --out dem_nol > out.txt 2> err.txt; then
  bad "burrow dem without liggghts succeeded"
elif [ $? -eq 2 ] && grep -q "scripts/install-deps --dem" err.txt && [ "$(wc -l < err.txt)" -eq 1 ]; then ok
else bad "burrow dem without liggghts: $(cat err.txt)"; fi
PATH=/nonexistent "$burrow" dem --set robot.bevel_deg=90 --set robot.length_m=0.06 --position -0.03,0,-0.045 \
  --velocity 0.02,0,0 --out dem_deck --deck-only --quiet > out.txt 2> err.txt
if [ $? -eq 0 ] && grep -q "^fix mv all move/mesh mesh body linear 0.02 0 0$" dem_deck/deck.in && [ -s dem_deck/body.stl ] \
  && [ -s dem_deck/case.ini ]; then ok; else bad "burrow dem --deck-only: $(cat err.txt)"; fi
expect 2 "--velocity 0,0,0: the body must move" -- dem --velocity 0,0,0 --deck-only --out dem_v0
expect 2 "--ranks 0: expected an integer" -- dem --velocity 0.02,0,0 --ranks 0 --deck-only --out dem_r0
expect 2 "not convex" -- dem --mesh "$src/tests/data/dem/dent.stl" --set robot.mesh_scale=0.001 --position 0,0,-0.05 --velocity 0.02,0,0 --deck-only --out dem_nc
expect 2 "dem.seed.*prime" -- dem --set dem.seed=15485861 --velocity 0.02,0,0 --deck-only --out dem_seed
expect 2 "no case folder with a dem.json" -- dem-fit --cases .
# ---- burrow dem-plates: the plate decks need no LIGGGHTS; --fit refits a table ----
PATH=/nonexistent "$burrow" dem-plates --deck-only --step-deg 90 --depths 0.06 --out plates --quiet > out.txt 2> err.txt
if [ $? -eq 0 ] && [ "$(ls plates | wc -l)" -eq 4 ] && [ -s plates/b+90_g+00_d060mm/deck.in ] \
  && grep -q "move/mesh mesh body linear 0.02 0 0$" plates/b+90_g+00_d060mm/deck.in
then ok; else bad "dem-plates --deck-only: $(ls plates 2>&1 | head -5) $(cat err.txt)"; fi
# a case with forces to the end of the drag is read, not rerun; one an
# interrupted run left (forces half way) is rerun: a stand-in liggghts on PATH
# writes a whole drag of constant forces (F_x 1, F_z 2 N) and counts its runs
mkdir -p fakebin
cat > fakebin/liggghts <<'FAKE'
#!/bin/sh
n=$(awk '/^run /{n=$2} END{print n}' deck.in)
echo run >> ../fake_runs.txt
: > log.liggghts
{ echo "# TimeStep f_body[1] ..."; s=500; while [ "$s" -le "$n" ]; do echo "$s 1 0 2 0 0 0 0 0 -0.06"; s=$((s + 500)); done; } > forces.txt
FAKE
chmod +x fakebin/liggghts
cp -r plates plates_resume
for c in b+00_g+00 b+00_g+90 b+90_g+90; do
  (cd "plates_resume/${c}_d060mm" && PATH=../../fakebin:$PATH liggghts > /dev/null && sed -i 's/ 1 0 2 / 3 0 4 /' forces.txt)
done
sed -i '/^15500 /,$d' plates_resume/b+00_g+90_d060mm/forces.txt
rm -f plates_resume/fake_runs.txt
PATH="$PWD/fakebin:$PATH" "$burrow" dem-plates --step-deg 90 --depths 0.06 --out plates_resume > out.txt 2> err.txt
if [ $? -eq 0 ] && [ "$(wc -l < plates_resume/fake_runs.txt)" -eq 2 ] \
  && grep -q "beta   +0 gamma  +90 depth 0.06 m: rerun (its forces.txt ends at 0.015 of 0.03 m" out.txt \
  && grep -q " 1 0 2 " plates_resume/b+00_g+90_d060mm/forces.txt \
  && grep -q " 3 0 4 " plates_resume/b+90_g+90_d060mm/forces.txt
then ok; else bad "dem-plates resume: runs $(cat plates_resume/fake_runs.txt 2>&1 | wc -l) $(cat out.txt err.txt)"; fi
if PATH=/nonexistent "$burrow" dem-plates --step-deg 90 --out plates_nol > out.txt 2> err.txt; then
  bad "dem-plates without liggghts succeeded"
elif [ $? -eq 2 ] && grep -q "scripts/install-deps --dem" err.txt; then ok; else bad "dem-plates without liggghts: $(cat err.txt)"; fi
expect 2 "--step-deg 7: expected a divisor of 90" -- dem-plates --step-deg 7 --deck-only --out plates7
expect 2 "--depths 0,x: expected" -- dem-plates --depths 0,x --deck-only --out platesx
expect 2 "expected depths >= 0.0555 m" -- dem-plates --depths 0.04,0.09 --deck-only --out plates_shallow
if [ -e plates_shallow ]; then bad "dem-plates with too shallow a depth made its folder"; else ok; fi
expect 2 "nothere.csv: cannot read" -- dem-plates --fit nothere.csv
