#!/usr/bin/env bash
# tests/dem_refit.sh BURROW SRC: the DEM calibration reruns from the checked-in
# data alone (docs/dem/<case>.json with its scenario <case>.ini, no LIGGGHTS)
# and gives the same fit, bit for bit: docs/dem/calibration.json and the
# fragment scenarios/media/dem_5mm.ini; and the plates' table
# docs/dem-plates/plates.csv gives the fit of docs/dem-plates/fit.txt. A case
# whose scenario does not build the body its DEM run drove is refused.
set -u
burrow=$(cd "$(dirname "$1")" && pwd)/$(basename "$1") src=$(cd "$2" && pwd)
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cd "$work" || exit 1
fail=0
bad() { echo "FAIL: $*"; fail=1; }

if "$burrow" dem-fit --cases "$src/docs/dem" --out refit > refit.log 2>&1; then
  cmp -s refit/calibration.json "$src/docs/dem/calibration.json" ||
    bad "calibration.json differs from docs/dem/calibration.json: $(diff refit/calibration.json "$src/docs/dem/calibration.json" | head -5)"
  cmp -s refit/dem_5mm.ini "$src/scenarios/media/dem_5mm.ini" ||
    bad "the fragment differs from scenarios/media/dem_5mm.ini: $(diff refit/dem_5mm.ini "$src/scenarios/media/dem_5mm.ini" | head -5)"
  # the output folder holds the same pairs: a rerun from it is the same fit
  n=$(ls refit/*.ini | grep -vc dem_5mm.ini)
  [ "$n" -eq 10 ] || bad "refit/ holds $n case scenarios, expected 10"
else
  bad "dem-fit --cases docs/dem failed: $(tail -3 refit.log)"
fi

# a case with the wrong scenario (another body length) is refused, naming it
mkdir wrong
cp "$src/docs/dem/cyl_axial_30.json" wrong/
sed 's/^length_m = .*/length_m = 0.08/' "$src/docs/dem/cyl_axial_30.ini" > wrong/cyl_axial_30.ini
"$burrow" dem-fit --cases wrong --out w > wrong.log 2>&1
rc=$?
[ "$rc" -eq 2 ] && grep -q "cyl_axial_30.ini builds one of .*m^3: not the scenario of that run" wrong.log ||
  bad "a case with another body: exit $rc, $(cat wrong.log)"
# a .json without its .ini is not a case
rm wrong/cyl_axial_30.ini
"$burrow" dem-fit --cases wrong --out w > wrong.log 2>&1
rc=$?
[ "$rc" -eq 2 ] && grep -q "no case folder with a dem.json and no <case>.json with its <case>.ini" wrong.log ||
  bad "a .json alone: exit $rc, $(cat wrong.log)"

# the plates' table refits to the checked-in fit (docs/dem-plates/fit.txt,
# every row beside Li's and the fitted form), the paths aside
if "$burrow" dem-plates --fit "$src/docs/dem-plates/plates.csv" --out plates > plates.txt 2> plates.err; then
  sed "s|$src/||g; s|plates/plates_alpha|docs/dem-plates/plates_alpha|g" plates.txt > plates.norm
  cmp -s plates.norm "$src/docs/dem-plates/fit.txt" ||
    bad "dem-plates --fit differs from docs/dem-plates/fit.txt: $(diff plates.norm "$src/docs/dem-plates/fit.txt" | head -5)"
  [ -s plates/plates_alpha_x.png ] && [ -s plates/plates_alpha_z.png ] || bad "dem-plates --fit drew no plots"
else
  bad "dem-plates --fit docs/dem-plates/plates.csv failed: $(cat plates.err)"
fi

# the same for the table at the default walls (docs/dem-plates/plates_w70.csv)
if "$burrow" dem-plates --fit "$src/docs/dem-plates/plates_w70.csv" --out w70 > w70.txt 2> w70.err; then
  sed "s|$src/||g; s|w70/plates_alpha|docs/dem-plates/w70/plates_alpha|g" w70.txt > w70.norm
  cmp -s w70.norm "$src/docs/dem-plates/fit_w70.txt" ||
    bad "dem-plates --fit differs from docs/dem-plates/fit_w70.txt: $(diff w70.norm "$src/docs/dem-plates/fit_w70.txt" | head -5)"
else
  bad "dem-plates --fit docs/dem-plates/plates_w70.csv failed: $(cat w70.err)"
fi

# the predictions side by side (scripts/dem-plates-compare) rebuild from the
# checked-in reports; on two made-up reports of one case (DEM -2 +- 0.1 N
# along x, laws -3 and -1 N: ratios 1.50 and 0.50; F_z 0.05 +- 0.1: no
# ratio) the arithmetic is the hand's; a report of other cases is refused
pd="$src/docs/dem-plates"
if (cd "$src" && python3 scripts/dem-plates-compare "$OLDPWD/compare.md" \
      "30 mm walls, 30 deg grid=docs/dem-plates/predict.md" "30 mm walls, 45 deg grid=docs/dem-plates/predict_w30_g45.md" \
      "70 mm walls, 45 deg grid=docs/dem-plates/predict_w70.md" \
      "30 mm walls, 30 deg grid, overburden=docs/dem-plates/predict_overburden.md" \
      "30 mm walls, 45 deg grid, overburden=docs/dem-plates/predict_w30_g45_overburden.md" \
      "70 mm walls, 45 deg grid, overburden=docs/dem-plates/predict_w70_overburden.md") > cmp.log 2>&1; then
  cmp -s compare.md "$pd/predict_compare.md" ||
    bad "the predictions side by side differ from docs/dem-plates/predict_compare.md: $(diff compare.md "$pd/predict_compare.md" | head -5)"
else
  bad "dem-plates-compare on the checked-in reports failed: $(cat cmp.log)"
fi
# the measured law's prediction reruns without LIGGGHTS: dem-fit under the 70 mm
# table with the term gives predict_w70_overburden.md's steady forces and
# calibration; and scenarios/media/dem_measured.ini holds that law's keys (the
# table, zeta = 1, overburden.md's keys) with the smoothing the steering uses
obkeys=$(sed -n '/^```$/,/^```$/p' "$pd/overburden.md" | grep '^medium\.' | sed -E 's/ *= */=/; s/^/--set /' | tr '\n' ' ')
# shellcheck disable=SC2086
if (cd "$src" && "$burrow" dem-fit --cases docs/dem --set medium.rft_coefficients=docs/dem-plates/plates_w70.csv \
      --set medium.rft_zeta=1 $obkeys --out "$OLDPWD/pw70" --report "$OLDPWD/pw70.md" --quiet) > pw70.log 2>&1; then
  steady() { sed -n '/^## Steady forces/,/^## Sideslip/p' "$1"; grep '^| rft, superposed weights' "$1"; }
  [ -n "$(steady pw70.md)" ] && [ "$(steady pw70.md)" = "$(steady "$pd/predict_w70_overburden.md")" ] ||
    bad "dem-fit under the 70 mm table with the term differs from predict_w70_overburden.md: $(diff <(steady pw70.md) <(steady "$pd/predict_w70_overburden.md") | head -4)"
else
  bad "dem-fit under the 70 mm table failed: $(tail -3 pw70.log)"
fi
frag=$(grep -E '^[a-z_]+ *=' "$src/scenarios/media/dem_measured.ini" | sed -E 's/ *= */=/' | sort | tr '\n' ' ')
want=$(printf '%s\n' law=rft rft_coefficients=docs/dem-plates/plates_w70.csv rft_zeta=1 rft_smooth_deg=2 \
  $(echo "$obkeys" | tr ' ' '\n' | grep '^medium\.' | sed 's/^medium\.//') | sort | tr '\n' ' ')
[ -n "$obkeys" ] && [ "$frag" = "$want" ] || bad "dem_measured.ini's keys: $frag, expected $want"

mkrep() { # NAME LAW_X LAW_Z RMS0 RMS: a dem-fit report of one case
  printf '## Steady forces: DEM and the laws

| case | component | DEM mean +- sd | paper | rft superpose | rft fitted |
|---|---|---|---|---|---|
'
  printf '| robot_fwd_45 | force x, N | -2 +- 0.1 | 0 | %s (x) | 0 |
|  | force z, N | 0.05 +- 0.1 | 0 | %s (x) | 0 |
' "$2" "$3"
  printf '
## Calibration

| law | fitted parameters | RMS residual | RMS with the defaults |
|---|---|---|---|
'
  printf '| rft, superposed weights | zeta = 1 | %s | %s |
' "$5" "$4"
} 
mkrep a -3 -0.2 0.5 0.1 > ra.md
mkrep b -1 0.3 0.4 0.2 > rb.md
if python3 "$src/scripts/dem-plates-compare" made_cmp.md "A=ra.md" "B=rb.md" > mc.log 2>&1; then
  grep -q "^| robot_fwd_45 | force x, N | -2 +- 0.1 | -3 (1.50) | -1 (0.50) |$" made_cmp.md &&
    grep -q "^|  | force z, N | 0.05 +- 0.1 | -0.2 | 0.3 |$" made_cmp.md &&
    grep -q "^| axial motion: vertical force downward (the DEM's: 0 of 1, 0 beyond one sd) | 1 of 1 | 0 of 1 |$" made_cmp.md &&
    grep -q "^| RMS residual, nothing tuned | 0.500 | 0.400 |$" made_cmp.md || bad "the side by side of made-up reports: $(cat made_cmp.md)"
else
  bad "dem-plates-compare on made-up reports failed: $(cat mc.log)"
fi
sed 's/robot_fwd_45/robot_slip2_45/' rb.md > rc.md
python3 "$src/scripts/dem-plates-compare" x.md "A=ra.md" "C=rc.md" > none.log 2>&1
[ $? -eq 2 ] && grep -q "rc.md: not the cases and components of ra.md" none.log || bad "reports of other cases: $(cat none.log)"

# the plates' spread over beds rebuilds from the checked-in tables; on two
# made-up beds of one row (alpha_x 0.1 and 0.3: mean 0.2, sd 0.141; sd over
# travel 0.01 and 0.03: mean 0.02) the arithmetic is the hand's
if python3 "$src/scripts/dem-plates-beds" beds.md "$src/docs/dem-plates/plates.csv" \
    "$src"/docs/dem-plates/beds/plates_seed*.csv > beds.log 2>&1; then
  cmp -s beds.md "$src/docs/dem-plates/beds.md" ||
    bad "the spread over beds differs from docs/dem-plates/beds.md: $(diff beds.md "$src/docs/dem-plates/beds.md" | head -5)"
else
  bad "dem-plates-beds on the checked-in tables failed: $(cat beds.log)"
fi
hdr="beta_deg,gamma_deg,depth_m,alpha_x_n_cm3,alpha_z_n_cm3,alpha_x_sd_n_cm3,alpha_z_sd_n_cm3"
printf '# a\n%s\n0,90,0.06,0.1,0.5,0.01,0.02\n45,0,0.06,1,1,1,1\n' "$hdr" > b1.csv
printf '%s\n0,90,0.06,0.3,0.5,0.03,0.04\n' "$hdr" > b2.csv
if python3 "$src/scripts/dem-plates-beds" made.md b1.csv b2.csv > made.log 2>&1; then
  grep -q "^| 0° | 90° | 60 mm | 0.100, 0.300 | 0.200 | 0.141 | 0.020 | 0.500, 0.500 | 0.500 | 0.000 | 0.030 |$" made.md ||
    bad "the spread over two made-up beds: $(cat made.md)"
  [ "$(grep -c '^| 45°' made.md)" -eq 0 ] || bad "a row not in every table was compared"
else
  bad "dem-plates-beds on made-up beds failed: $(cat made.log)"
fi
python3 "$src/scripts/dem-plates-beds" x.md b1.csv nothere.csv > none.log 2>&1
[ $? -eq 2 ] && grep -q "nothere.csv: not a plates table" none.log || bad "a missing table: $(cat none.log)"

# the walls' bias rebuilds from the checked-in tables; on made-up ones
# (alpha_x 0.1 -> 0.01: ratio 0.10; alpha_z 0.5 -> 0.25: 0.50; the row at 45° in
# one table only is left out)
if python3 "$src/scripts/dem-plates-walls" walls.md "$src/docs/dem-plates/plates.csv" \
    "$src/docs/dem-plates/plates_w70.csv" "30 mm" "70 mm" > walls.log 2>&1; then
  cmp -s walls.md "$src/docs/dem-plates/walls.md" ||
    bad "the walls' bias differs from docs/dem-plates/walls.md: $(diff walls.md "$src/docs/dem-plates/walls.md" | head -5)"
else
  bad "dem-plates-walls on the checked-in tables failed: $(cat walls.log)"
fi
printf '%s\n0,90,0.06,0.01,0.25,0.01,0.02\n' "$hdr" > b3.csv
if python3 "$src/scripts/dem-plates-walls" wmade.md b1.csv b3.csv > wmade.log 2>&1; then
  grep -q "^| 0° | 90° | 60 mm | 0.1000 +- 0.0100 -> 0.0100 +- 0.0100 | 0.10 | 0.5000 +- 0.0200 -> 0.2500 +- 0.0200 | 0.50 |$" wmade.md &&
    grep -q "^- alpha_z: median ratio 0.50 over 1 rows (0.50 to 0.50)$" wmade.md &&
    [ "$(grep -c '^| 45°' wmade.md)" -eq 0 ] || bad "the walls' bias of made-up tables: $(cat wmade.md)"
else
  bad "dem-plates-walls on made-up tables failed: $(cat wmade.log)"
fi
python3 "$src/scripts/dem-plates-walls" x.md b1.csv nothere.csv > none.log 2>&1
[ $? -eq 2 ] && grep -q "nothere.csv: not a plates table" none.log || bad "walls, a missing table: $(cat none.log)"

# the linearity in depth rebuilds from the checked-in table; on a made-up
# table (alpha_z 0.5 +- 0.03 at 60 mm, 0.4 +- 0.04 at 90 mm: ratio 0.80, the
# difference -0.1 over sd 0.05 is -2.0; alpha_x 0.01 -> 0.02, sd 0.01 each:
# no ratio, +0.7) the arithmetic is the hand's
if python3 "$src/scripts/dem-plates-depths" depths.md "$src/docs/dem-plates/plates.csv" > depths.log 2>&1; then
  cmp -s depths.md "$src/docs/dem-plates/depths.md" ||
    bad "the linearity in depth differs from docs/dem-plates/depths.md: $(diff depths.md "$src/docs/dem-plates/depths.md" | head -5)"
else
  bad "dem-plates-depths on the checked-in table failed: $(cat depths.log)"
fi
printf '%s\n0,90,0.06,0.01,0.5,0.01,0.03\n0,90,0.09,0.02,0.4,0.01,0.04\n45,0,0.06,1,1,1,1\n' "$hdr" > d1.csv
if python3 "$src/scripts/dem-plates-depths" dmade.md d1.csv > dmade.log 2>&1; then
  grep -q "^| 0° | 90° | 60 → 90 mm | 0.010 → 0.020 | – | +0.7 | 0.500 → 0.400 | 0.80 | -2.0 |$" dmade.md ||
    bad "the linearity in depth of a made-up table: $(cat dmade.md)"
  [ "$(grep -c '^| 45°' dmade.md)" -eq 0 ] || bad "a row at one depth was compared"
else
  bad "dem-plates-depths on a made-up table failed: $(cat dmade.log)"
fi
python3 "$src/scripts/dem-plates-depths" x.md b2.csv > none.log 2>&1
[ $? -eq 2 ] && grep -q "no (beta, gamma) at two depths" none.log || bad "a table at one depth: $(cat none.log)"

# the force by face of a case (scripts/dem-faces) on a made-up one: a 20 mm
# cube, centre 50 mm deep in a bed of 1000 kg/m^3, every facet at a stress of
# (0, 0, -100) Pa: each face -0.04 N; at rest the top -0.16 N (1000 g 0.04 m
# over 4 cm^2), the bottom +0.24 N, all +0.08 N (Archimedes: 1000 g 8 cm^3);
# two snapshots in the window; wound the other way, the same
cat > mkcube.py <<'PY'
import json, os, sys
d = sys.argv[1]
os.makedirs(d + "/post", exist_ok=True)
h, z0 = 0.01, -0.05
P = [(x, y, z0 + z) for x in (-h, h) for y in (-h, h) for z in (-h, h)]
idx = lambda x, y, z: 4 * (x > 0) + 2 * (y > 0) + (z > 0)
quads = [  # outward, counter-clockwise seen from outside
    [(1, 0, 0), (1, 1, 0), (1, 1, 1), (1, 0, 1)], [(0, 0, 0), (0, 0, 1), (0, 1, 1), (0, 1, 0)],
    [(0, 1, 0), (0, 1, 1), (1, 1, 1), (1, 1, 0)], [(0, 0, 0), (1, 0, 0), (1, 0, 1), (0, 0, 1)],
    [(0, 0, 1), (1, 0, 1), (1, 1, 1), (0, 1, 1)], [(0, 0, 0), (0, 1, 0), (1, 1, 0), (1, 0, 0)]]
tris = []
for q in quads:
    a, b, c, e = (idx(*v) for v in q)
    tris += [(a, b, c), (a, c, e)] if sys.argv[2] == "out" else [(a, c, b), (a, e, c)]
L = ["# vtk DataFile Version 5.1", "made up", "ASCII", "DATASET POLYDATA", f"POINTS {len(P)} float"]
L += [" ".join(f"{c:g}" for c in p) for p in P]
L += [f"POLYGONS {len(tris) + 1} {3 * len(tris)}", "OFFSETS vtktypeint64", " ".join(str(3 * k) for k in range(len(tris) + 1)),
      "CONNECTIVITY vtktypeint64", " ".join(" ".join(map(str, t)) for t in tris), "", f"CELL_DATA {len(tris)}",
      "FIELD FieldData 1", f"stress 3 {len(tris)} double", " ".join("0 0 -100" for _ in tris)]
for s in (0, 5000, 10000):
    open(f"{d}/post/stress_{s}.vtk", "w").write("\n".join(L) + "\n")
json.dump({"window": {"from_m": 0.004, "to_m": 0.01}, "cost": {"drag_steps": 10000}, "series": {"travel_m": [0.0, 0.01]},
           "case": {"rpy_deg": [0, 0, 0]}, "bed": {"bulk_density_kg_m3": 1000.0, "surface_z_m": 0.0}}, open(d + "/dem.json", "w"))
PY
python3 mkcube.py cube out && python3 mkcube.py cube_in in
if python3 "$src/scripts/dem-faces" faces.md "cube=cube" > faces.log 2>&1 &&
    python3 "$src/scripts/dem-faces" faces_in.md "cube=cube_in" >> faces.log 2>&1; then
  grep -q "^| cube | 1 (2) | top | +0.00 | +0.00 | -0.04 | -0.16 |$" faces.md &&
    grep -q "^| cube | 1 (2) | bottom | +0.00 | +0.00 | -0.04 | +0.24 |$" faces.md &&
    grep -q "^| cube | 1 (2) | all | +0.00 | +0.00 | -0.24 | +0.08 |$" faces.md || bad "the faces of a made-up cube: $(cat faces.md)"
  cmp -s faces.md faces_in.md || bad "the faces of a cube wound inward differ: $(diff faces.md faces_in.md | head -4)"
else
  bad "dem-faces on a made-up cube failed: $(cat faces.log)"
fi
python3 "$src/scripts/dem-faces" x.md "none=nothere" > none.log 2>&1
[ $? -eq 2 ] && grep -q "nothere: not a burrow dem case" none.log || bad "a missing case: $(cat none.log)"

# the overburden on the faces not led (scripts/dem-overburden, numpy): the
# checked-in page rebuilds from the checked-in snapshots; on a made-up prism
# along x (dragged along x, 16 sides, centre 50 mm deep) whose every facet
# carries sigma = (A0 + A1 n_z) d inward and 0.2 sigma against the motion,
# the fit gives A0 = 0.0120, A1 = 0.0050, shear / normal 0.200 and the shear
# per unit depth the generator computes, exactly; wound inward, the same
py=${BW_PYTHON:-python3}
ob="$src/docs/dem-plates/overburden"
if ! "$py" -c "import numpy" 2> /dev/null; then
  echo "dem_refit: $py has no numpy (python3-numpy, scripts/install-deps): dem-overburden not checked"
elif (cd "$src" && "$py" scripts/dem-overburden "$OLDPWD/overburden.md" \
      "$ob/cyl_axial_45_w70_s0,$ob/cyl_axial_45_w70_s1,$ob/cyl_axial_45_w70_s2" \
      "$ob/robot_fwd_45_w70" "$ob/robot_slip2_45_w70" "$ob/robot_slip5_45_w70" \
      "$ob/cyl_lateral_45_w70") > ob.log 2>&1; then
  cmp -s overburden.md "$src/docs/dem-plates/overburden.md" ||
    bad "the overburden differs from docs/dem-plates/overburden.md: $(diff overburden.md "$src/docs/dem-plates/overburden.md" | head -5)"
else
  bad "dem-overburden on the checked-in snapshots failed: $(cat ob.log)"
fi
cat > mkprism.py <<'PY'
import json, math, os, sys
d = sys.argv[1]
os.makedirs(d + "/post", exist_ok=True)
N, R, L, z0 = 16, 0.016, 0.06, -0.05
P = [(x, R * math.cos(2 * math.pi * k / N), z0 + R * math.sin(2 * math.pi * k / N)) for x in (-L / 2, L / 2) for k in range(N)]
P += [(-L / 2, 0.0, z0), (L / 2, 0.0, z0)]
tris = []
for k in range(N):
    a, b = k, (k + 1) % N
    tris += [(a, b, N + b), (a, N + b, N + a), (2 * N, b, a), (2 * N + 1, N + a, N + b)]
inward = sys.argv[2] == "in"
if inward:
    tris = [(t[0], t[2], t[1]) for t in tris]
stress, num, den = [], 0.0, 0.0
for t in tris:
    A, B, C = (P[i] for i in t)
    u = [B[j] - A[j] for j in range(3)]; v = [C[j] - A[j] for j in range(3)]
    n = [u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2], u[0] * v[1] - u[1] * v[0]]
    m = math.sqrt(sum(x * x for x in n)); n = [(-x if inward else x) / m for x in n]
    depth = -(A[2] + B[2] + C[2]) / 3
    sig = (0.012 + 0.005 * n[2]) * 1e6 * depth
    tau = 0.2 * sig if abs(n[0]) < 0.5 else 0.0
    stress.append([-sig * n[0] - tau, -sig * n[1], -sig * n[2]])
    if abs(n[0]) < 0.05 and depth > 0.003:  # the facets the script fits: sum tau A / sum d A
        num += tau * m / 2; den += depth * m / 2
L_ = ["# vtk DataFile Version 5.1", "made up", "ASCII", "DATASET POLYDATA", f"POINTS {len(P)} float"]
L_ += [" ".join(f"{c:.9g}" for c in p) for p in P]
L_ += [f"POLYGONS {len(tris) + 1} {3 * len(tris)}", "OFFSETS vtktypeint64", " ".join(str(3 * k) for k in range(len(tris) + 1)),
       "CONNECTIVITY vtktypeint64", " ".join(" ".join(map(str, t)) for t in tris), "", f"CELL_DATA {len(tris)}",
       "FIELD FieldData 1", f"stress 3 {len(tris)} double", " ".join(" ".join(f"{x:.12g}" for x in s) for s in stress)]
open(f"{d}/post/stress_10000.vtk", "w").write("\n".join(L_) + "\n")
json.dump({"window": {"from_m": 0.004, "to_m": 0.01}, "cost": {"drag_steps": 10000}, "series": {"travel_m": [0.0, 0.01]},
           "case": {"velocity_m_s": [0.02, 0, 0]}, "bed": {"bulk_density_kg_m3": 1000.0, "surface_z_m": 0.0}}, open(d + "/dem.json", "w"))
print(f"{num / den * 1e-6:.5f}")
PY
if "$py" -c "import numpy" 2> /dev/null; then
  if ay=$("$py" mkprism.py prism out) && "$py" mkprism.py prism_in in > /dev/null &&
      "$py" "$src/scripts/dem-overburden" prism.md prism > prism.log 2>&1 &&
      "$py" "$src/scripts/dem-overburden" prism_in.md prism_in > prism_in.log 2>&1; then
    grep -q "^| prism | fit | 0.0120 | 0.0050 | $ay | 0.200 |$" prism.md ||
      bad "the overburden of a made-up prism (alpha_y $ay): $(grep '^| prism' prism.md)"
    grep -q "^--set medium.rft_overburden=0.0120 --set medium.rft_overburden_nz=0.0050 " prism.log || bad "the prism's keys: $(cat prism.log)"
    [ "$(sed 's/prism_in/prism/g' prism_in.md)" = "$(cat prism.md)" ] || bad "the prism wound inward differs: $(diff prism.md prism_in.md | head -4)"
  else
    bad "dem-overburden on a made-up prism failed: $(cat prism.log prism_in.log 2> /dev/null)"
  fi
  "$py" "$src/scripts/dem-overburden" x.md nothere > none.log 2>&1
  [ $? -eq 2 ] && grep -q "nothere: not a burrow dem case" none.log || bad "a missing case for dem-overburden: $(cat none.log)"
fi

[ "$fail" -eq 0 ] && echo "dem_refit: the fit from docs/dem reproduces calibration.json and the fragment; the plates' fit reproduces docs/dem-plates/fit.txt their spread over beds docs/dem-plates/beds.md and their linearity in depth docs/dem-plates/depths.md; the overburden docs/dem-plates/overburden.md"
exit "$fail"
