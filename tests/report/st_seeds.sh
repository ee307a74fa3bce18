#!/usr/bin/env bash
# The report's suffusion tests over seeds (issue 14, item 6): two tiny ST
# cases (layers, at once) with three seeds each; the per-case table gives
# the number of seeds, the mean COV of C_H and its 95 % interval (Student t),
# checked against the runs' own metrics by hand (sqlite3 + awk); a study of
# one seed per case has no such table.
. "$SUFFSIM_SOURCE_DIR/tests/cli/lib.sh"

sed -e 's/^study: st-tiny/study: st-two/' -e '/^  case: ST-A1$/d' -e '/^  preparation: layers$/d' \
    "$SRC/tests/data/jobs/st-tiny.yaml" >"$T/job.yaml"
sed -i "s#file: ../../../jobs/soils/psd1-st.yaml#file: $SRC/jobs/soils/psd1-st.yaml#" "$T/job.yaml"
cat >>"$T/job.yaml" <<YAML
sweep:
  combine: zip
  parameters:
    st.case: [ST-A, ST-B1, ST-A, ST-B1, ST-A, ST-B1]
    st.preparation: [layers, at_once, layers, at_once, layers, at_once]
    seed: [1, 1, 2, 2, 3, 3]
YAML
run "$S" run "$T/job.yaml" -j 2 --db "$T/suffsim.db" --results "$T/res"
expect_rc 0 "run the study"
run "$S" report st-two --db "$T/suffsim.db" -o "$T/rep"
expect_rc 0 "report"
html="$T/rep/index.html"
grep -q 'Over the seeds, per case' "$html" || fail "no per-case table over the seeds"
q() { sqlite3 -readonly "$T/suffsim.db" "$1"; }
for c in ST-A ST-B1; do
    vals=$(q "SELECT m.value FROM metrics m JOIN runs r ON r.id = m.run_id
              WHERE m.name = 'st.ch_cov_simulated' AND json_extract(r.params, '$.st.case') = '$c'")
    [ "$(echo "$vals" | wc -l)" = 3 ] || fail "$c: expected three runs, got: $vals"
    # t(0.975, 2) = 4.302652729911275
    want=$(echo "$vals" | awk '{ x[NR] = $1; s += $1 } END { m = s / NR
        for (i = 1; i <= NR; i++) v += (x[i] - m)^2; h = 4.302652729911275 * sqrt(v / (NR - 1)) / sqrt(NR)
        printf "<td>3</td>.*<td>%.2f</td><td>%.2f - %.2f</td>", m, m - h, m + h }')
    grep -E "<tr><td>$c</td><td>[a-z_]+</td>$want" "$html" >/dev/null ||
        fail "$c: want '$want' in $(grep -o "<tr><td>$c</td>[^\n]*</tr>" "$html" | tail -1)"
done
grep -qi '>nan<\|> nan\|nan -' "$html" && fail "NaN in the report"
# one seed per case: no table over the seeds
sed -e 's/^study: st-two/study: st-one/' -e 's/^    seed: .*/    seed: [1, 1]/' \
    -e 's/^    st.case: .*/    st.case: [ST-A, ST-B1]/' \
    -e 's/^    st.preparation: .*/    st.preparation: [layers, at_once]/' "$T/job.yaml" >"$T/one.yaml"
run "$S" run "$T/one.yaml" -j 2 --db "$T/suffsim.db" --results "$T/res"
expect_rc 0 "run the one-seed study"
run "$S" report st-one --db "$T/suffsim.db" -o "$T/rep-one"
expect_rc 0 "report the one-seed study"
grep -q 'Suffusion tests: predicted against measured' "$T/rep-one/index.html" || fail "no ST section"
grep -q 'Over the seeds, per case' "$T/rep-one/index.html" && fail "a table over seeds with one seed"
finish
