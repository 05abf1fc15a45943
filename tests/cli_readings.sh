# Command-line tests of the paper's readings (sourced by tests/cli.sh, which
# defines expect, ok, bad, $burrow, $src and runs in a scratch folder).

# ---- the readings factorial: the same bytes on 1 and 2 threads ----
R="--set sim.cycles=60 --set sim.skip_cycles=20 --set sim.sample_hz=10 --depths 0.02:0.045:2 --map 3:3 --scan 5"
expect 0 "readings: 16 readings x 2 drags" -- readings $R --threads 1 --out rd1
expect 0 "" -- readings $R --threads 2 --out rd2 --quiet
if cmp -s rd1/readings.csv rd2/readings.csv; then ok; else bad "readings.csv differs between 1 and 2 threads"; fi
if [ "$(head -1 rd1/readings.csv)" = "stop_side,inner_friction,masses,solenoid,drag_n,claim,metric,value,reproduced" ] &&
   [ "$(wc -l < rd1/readings.csv)" -eq 97 ]; then ok; else bad "readings.csv header or row count"; fi
# a value exactly when reproduced, for the fig. 6/7 and fig. 10 rows
if awk -F, 'NR > 1 && $6 != "fig5" && (($8 != "") != ($9 == "yes")) { exit 1 }' rd1/readings.csv; then ok
else bad "readings.csv: a fig6_7/fig10 value without yes, or yes without a value"; fi

# ---- readings.csv rows agree with direct burrow thrust runs of the same settings ----
thrust_v() { # prints the mean velocity of burrow thrust with the given --set options
  "$burrow" thrust --quiet --set output.plots=false --set sim.cycles=60 --set sim.skip_cycles=20 \
    --set sim.sample_hz=10 "$@" --out th > /dev/null 2>&1
  tr -d ' \t\n' < th/summary.json | sed -E 's/.*"mean_velocity_m_s":([^,]*),.*/\1/'
}
sets() { # the --set options of a CSV row
  echo "--set robot.stop_side=$1 --set robot.inner_friction=$2 --set robot.masses=$3 --set actuator.eq7_sign=$4 --set reduced.drag_fwd_n=$5 --set reduced.drag_back_n=$5"
}
nrow=0
while IFS=, read -r side fr ms sol drag claim metric value rep; do
  [ "$claim" = fig5 ] || continue
  # shellcheck disable=SC2046
  got=$(thrust_v $(sets "$side" "$fr" "$ms" "$sol" "$drag") --set actuator.freq_hz=10 --set actuator.fmax_n=2)
  # summary.json prints numbers to 15 digits where they round-trip within cJSON's
  # own tolerance, readings.csv to 17: the same double within that
  if awk -v a="$got" -v b="$value" 'BEGIN { d = a - b; if (d < 0) d = -d; m = b < 0 ? -b : b;
                                           exit !(d <= 1e-14 * m) }'; then ok
  else bad "readings fig5 $side $fr $ms $sol $drag: csv $value, burrow thrust $got"; fi
  nrow=$((nrow + 1))
done < <(awk -F, 'NR > 1 && $5 < 1' rd1/readings.csv)
if [ "$nrow" -eq 16 ]; then ok; else bad "checked $nrow fig5 rows, expected 16"; fi
# a fig. 6/7 reversal: forward and reversed amplitudes of the map at its frequency
row=$(awk -F, 'NR > 1 && $6 == "fig6_7" && $9 == "yes" { print; exit }' rd1/readings.csv)
if [ -n "$row" ]; then
  IFS=, read -r side fr ms sol drag claim metric value rep <<< "$row"
  f=0; r=0
  for a in 0.5 2.75 5; do
    # shellcheck disable=SC2046
    v=$(thrust_v $(sets "$side" "$fr" "$ms" "$sol" "$drag") --set actuator.freq_hz="$value" --set actuator.fmax_n=$a)
    if awk -v v="$v" 'BEGIN { exit !(v > 2e-4) }'; then f=1; fi
    if awk -v v="$v" 'BEGIN { exit !(v < -2e-4) }'; then r=1; fi
  done
  if [ $f -eq 1 ] && [ $r -eq 1 ]; then ok; else bad "fig6_7 row $row: no reversal in direct runs"; fi
else
  bad "no reading reproduces figs. 6/7 in the small plan"
fi
expect 2 "--depths 1:2: expected LO:HI:N" -- readings --depths 1:2 --out rd3
expect 2 "robot.shell_mass_kg.*the readings choose the masses" -- readings --set robot.shell_mass_kg=0.2 --out rd3

# ---- the paper's statements: one table, quoted by the docs and the report ----
"$burrow" help paper --markdown > paper.md
awk '/<!-- burrow help paper --markdown -->/ { f = 1; next } /<!-- end -->/ { f = 0 } f' \
  "$src/docs/reduced-models.md" > docpaper.md
if [ -s paper.md ] && cmp -s paper.md docpaper.md; then ok
else bad "docs/reduced-models.md's table of the paper's statements differs from burrow help paper --markdown"; fi
# every "paper" cell of docs/validation.md is a statement of that table: "says (where)"
if awk -F'|' 'FNR == NR { if (FNR > 2) { w = $3; s = $4; gsub(/^ +| +$/, "", w); gsub(/^ +| +$/, "", s);
                                          known[s " (" w ")"] = 1 } next }
     /^\|/ { if (hdr) { if ($0 !~ /^\|---/) { c = $col; gsub(/^ +| +$/, "", c);
                          checked++; if (!(c in known)) { print "not from the table: " c; bad = 1 } } }
             else { col = 0; for (i = 2; i < NF; ++i) { h = $i; gsub(/^ +| +$/, "", h); if (h == "paper") col = i }
                    hdr = col > 0; n++ } next }
     { hdr = 0 }
     END { exit bad || checked < 8 }' paper.md "$src/docs/validation.md"; then ok
else bad "docs/validation.md has paper cells that are not in burrow help paper"; fi
