#!/usr/bin/env bash
# tests/dem_convergence_report.sh SRC: the DEM convergence page rebuilds from
# the checked-in runs alone (docs/dem-convergence/<case>.json, no LIGGGHTS),
# byte for byte; the report's arithmetic on a case made up here (three beds
# of known means) gives the means, spreads and changes computed by hand.
set -u
src=$(cd "$1" && pwd)
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cd "$work" || exit 1
fail=0
bad() { echo "FAIL: $*"; fail=1; }
report="$src/scripts/dem-convergence-report"

if python3 "$report" "$src/docs/dem-convergence" page.md > log.txt 2>&1; then
  cmp -s page.md "$src/docs/dem-convergence.md" ||
    bad "the page differs from docs/dem-convergence.md: $(diff page.md "$src/docs/dem-convergence.md" | head -5)"
else
  bad "dem-convergence-report on docs/dem-convergence failed: $(tail -3 log.txt)"
fi

# made-up beds (walls): at 30 mm the beds' means 5, 6, 7 N (sd over beds 1), at 50 mm
# 6, 6.5, 7 (sd 0.5); the step changes the mean by +0.5 N, +8.3 %, within the
# pooled spread sqrt((1 + 0.25) / 2) = 0.79 N; each bed's window holds two
# samples 0.2 N either side of its mean (sd over travel 0.28)
mkdir cases
mk() { # name mean
  python3 - "$1" "$2" <<'PY'
import json, sys
name, m = sys.argv[1], float(sys.argv[2])
travel = [0.005 * k for k in range(7)]  # 0 .. 30 mm
force = [[-(m - 0.2), 0, 0.1]] * 5 + [[-(m - 0.2), 0, 0.1], [-(m + 0.2), 0, 0.1]]
d = {"bed": {"beads": 1000}, "cost": {"loop_wall_s": 10.0, "s_per_particle_step": 1e-7, "particle_steps": 1e8},
     "window": {"from_m": 0.025, "to_m": 0.03},
     "series": {"travel_m": travel, "force_n": force}}
json.dump(d, open(f"cases/{name}.json", "w"))
open(f"cases/{name}.cmd", "w").write(f"burrow dem --out out/{name}\n")
PY
}
mk walls_c30_s0 5; mk walls_c30_s1 6; mk walls_c30_s2 7
mk walls_c50_s0 6; mk walls_c50_s1 6.5; mk walls_c50_s2 7
# at 70 mm 6.6, 6.7, 6.8: the changes 0.5 then 0.2 N shrink by 0.4 a step, the
# geometric limit 6.7 + 0.2 * 0.4 / 0.6 = 6.83 N
mk walls_c70_s0 6.6; mk walls_c70_s1 6.7; mk walls_c70_s2 6.8
if python3 "$report" cases made.md > log.txt 2>&1; then
  grep -q "^| 30 mm | 3 | 5.00, 6.00, 7.00 | 6.00 | 1.00 | 0.28 | 0.10 ± 0.00 | 1000 | 1e+08 | 10 s |$" made.md ||
    bad "30 mm row: $(grep '^| 30 mm' made.md)"
  grep -q "^| 50 mm | 3 | 6.00, 6.50, 7.00 | 6.50 | 0.50 | 0.28 |" made.md || bad "50 mm row: $(grep '^| 50 mm' made.md)"
  grep -q "^| 30 mm → 50 mm | +0.50 N | +8.3 % | 0.79 N | 0.65 N | yes |$" made.md ||
    bad "the step: $(grep '^| 30 mm →' made.md)"
  grep -q "limit is 6.83 N; from it, 30 mm -12 %, 50 mm -5 %, 70 mm -2 %." made.md ||
    bad "the limit: $(grep 'limit is' made.md)"
  grep -q "^| 0.30 s | 0 (not run) |" made.md || bad "settling 0.30 s not marked as not run"
  grep -q "burrow dem --out out/walls_c50_s2" made.md || bad "the commands are not listed"
else
  bad "dem-convergence-report on made-up cases failed: $(tail -3 log.txt)"
fi
# a fourth wall step, 90 mm at 6.68, 6.78, 6.88: the limit is taken from the last
# three settings, 50/70/90 mm (changes 0.2 then 0.08 N, r = 0.4): 6.78 + 0.08 *
# 0.4 / 0.6 = 6.83 N, and every setting's distance from it is given
mk walls_c90_s0 6.68; mk walls_c90_s1 6.78; mk walls_c90_s2 6.88
if python3 "$report" cases made4.md > log.txt 2>&1; then
  grep -q "limit is 6.83 N; from it, 30 mm -12 %, 50 mm -5 %, 70 mm -2 %, 90 mm -1 %." made4.md ||
    bad "the limit over four steps: $(grep 'limit is' made4.md)"
  grep -q "^| 70 mm → 90 mm | +0.08 N | +1.2 % |" made4.md || bad "the 90 mm step: $(grep '^| 70 mm →' made4.md)"
else
  bad "dem-convergence-report on four wall steps failed: $(tail -3 log.txt)"
fi
python3 "$report" nothere x.md > log.txt 2>&1
[ $? -eq 2 ] && grep -q "nothere: not a folder of cases" log.txt || bad "a missing folder: $(cat log.txt)"

[ "$fail" -eq 0 ] && echo "dem_convergence_report: the page rebuilds from docs/dem-convergence; the statistics are right"
exit "$fail"
