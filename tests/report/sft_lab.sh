#!/usr/bin/env bash
# The report's section on SFTs against laboratory data: a tiny SFT of two
# steps with two "laboratory" tests, three seeds and two cells; the table of
# sft-lab.md is checked against means, sds, errors and porosities computed
# here from the database's own numbers (sqlite3 + awk), the per-run
# metrics against the job's data, and the figures counted.
. "$SUFFSIM_SOURCE_DIR/tests/cli/lib.sh"

cat >"$T/job.yaml" <<YAML
study: lab-test
type: sft
psd:
  file: $SRC/jobs/soils/psd2.yaml
  mass_scale: 0.05
  truncate: {below: 4.0, rule: lump}
container: {diameter_dmax: 3}
measure:
  sections: {enabled: false}
sft:
  steps: 2
  calibrate_steps: 1
  lab:
    - {name: A, height_cm: [5.0, 6.0], bulk_density: [1.40, 1.50]}
    - {name: B, height_cm: [5.4, 6.4], bulk_density: [1.44, 1.56]}
sweep:
  parameters:
    deposition: [{method: cloud}, {method: pluviation, pluviation: {rate: 0.3}}]
    seed: [1, 2, 3]
YAML
run "$S" run "$T/job.yaml" -j 2 --db "$T/suffsim.db" --results "$T/res"
expect_rc 0 "run the study"
run "$S" report lab-test --db "$T/suffsim.db" -o "$T/rep"
expect_rc 0 "report"
md="$T/rep/sft-lab.md"
[ -f "$md" ] || fail "no sft-lab.md"
[ "$(ls "$T/rep"/fig*-sft-lab.svg 2>/dev/null | wc -l)" -eq 2 ] || fail "expected a figure per cell"
grep -q '| laboratory (mean, range) | 2 tests | 5.20 (5.00–5.40) | 6.20 (6.00–6.40) |' "$md" ||
    fail "the laboratory row: $(grep laboratory "$md")"
# per run: the lab mean, range and in-band flag as the job's data say
q() { sqlite3 -readonly "$T/suffsim.db" "$1"; }
[ "$(q "SELECT count(*) FROM metrics WHERE name = 'step2.height_measured' AND abs(value - 0.062) < 1e-12")" = 6 ] ||
    fail "step2.height_measured is not the laboratory mean 6.2 cm in every run"
[ "$(q "SELECT count(*) FROM metrics WHERE name = 'step1.height_lab_max' AND abs(value - 0.054) < 1e-12")" = 6 ] ||
    fail "step1.height_lab_max is not 5.4 cm"
[ "$(q "SELECT count(*) FROM metrics WHERE name = 'sft.height_error_rms_heldout'")" = 6 ] ||
    fail "no held-out RMS"
# the cell of the cloud: mean, sd and error of each step by hand
for step in 1 2; do
    hs=$(q "SELECT c.height FROM sft_curve c JOIN runs r ON r.id = c.run_id
            WHERE c.step = $step AND json_extract(r.params, '$.deposition.method') = 'cloud'")
    want=$(echo "$hs" | awk -v lab=$([ $step = 1 ] && echo 5.2 || echo 6.2) '
        { h[NR] = 100 * $1; s += h[NR] } END {
          m = s / NR; for (i = 1; i <= NR; i++) v += (h[i] - m)^2; sd = sqrt(v / (NR - 1));
          printf "%.2f ± %.2f (%+.1f)", m, sd, 100 * (m - lab) / lab }')
    grep '^| 1\. ' "$md" | grep -qF "$want" || fail "step $step of cell 1: want '$want' in $(grep '^| 1\. ' "$md")"
done
# the porosity of F1..F2 by hand: 1 - V_s / (pi R^2 H) as the runs record it
n2=$(q "SELECT c.porosity FROM sft_curve c JOIN runs r ON r.id = c.run_id
        WHERE c.step = 2 AND json_extract(r.params, '$.deposition.method') = 'pluviation'" |
     awk '{ s += $1; x[NR] = $1 } END { m = s / NR; for (i = 1; i <= NR; i++) v += (x[i] - m)^2;
            printf "%.3f ± %.3f", m, sqrt(v / (NR - 1)) }')
grep '^| 2\. ' "$md" | grep -qF "$n2 |" || fail "porosity of cell 2: want '$n2' in $(grep '^| 2\. ' "$md")"
grep -q 'deposition: method=pluviation' "$md" || fail "the cells are not labelled by the swept values"
grep -q 'nan' "$md" && fail "NaN in sft-lab.md"
# a cell of one seed has no spread: its heights and porosity are printed
# without "± nan"
sed -e 's/^study: lab-test/study: lab-one/' -e 's/^    seed: \[1, 2, 3\]/    seed: [1]/' \
    -e 's/^    deposition: \[{method: cloud}, .*/    deposition: [{method: cloud}]/' "$T/job.yaml" >"$T/one.yaml"
run "$S" run "$T/one.yaml" -j 1 --db "$T/suffsim.db" --results "$T/res"
expect_rc 0 "run the one-seed study"
run "$S" report lab-one --db "$T/suffsim.db" -o "$T/rep-one"
expect_rc 0 "report the one-seed study"
grep -q '^| 1\. ' "$T/rep-one/sft-lab.md" || fail "no cell row in the one-seed report"
grep -qi 'nan' "$T/rep-one/sft-lab.md" && fail "NaN in the one-seed sft-lab.md: $(grep -i nan "$T/rep-one/sft-lab.md")"
finish
