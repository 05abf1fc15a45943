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

[ "$fail" -eq 0 ] && echo "dem_refit: the fit from docs/dem reproduces calibration.json and the fragment; the plates' fit reproduces docs/dem-plates/fit.txt"
exit "$fail"
