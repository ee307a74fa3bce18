#!/usr/bin/env bash
# `suffsim report` end to end: a small SFT sweep (mass x diameter, sections,
# criteria) is run, reported, and the page checked: every chart present and
# well formed, nothing fetched from the network, errors for bad input; then
# headless Chromium renders it (skipped, exit 77, when no Chromium is
# installed: scripts/install-deps.sh --test installs chromium-headless-shell).
. "$SUFFSIM_SOURCE_DIR/tests/cli/lib.sh"

cat >"$T/job.yaml" <<YAML
study: report-test
type: sft
psd:
  file: $SRC/jobs/soils/psd2.yaml
  mass_scale: 0.05
  truncate: {below: 4.0, rule: lump}
container: {diameter_dmax: 3}
measure:
  sections: {spacing_dmax: 0.5, px_per_dmax: 16}
criteria: {}
sweep:
  parameters:
    psd.mass_scale: [0.05, 0.04]
    container.diameter_dmax: [3, 4]
YAML
run "$S" run "$T/job.yaml" -j 2 --db "$T/db/suffsim.db" --results "$T/res"
expect_rc 0 "run the study"

run "$S" report report-test --db "$T/db/suffsim.db" -o "$T/rep"
expect_rc 0 "report"
grep -q "$T/rep/index.html" "$T/out" || fail "report does not print the page's path"
grep -q "4 run(s), 9 figure(s)" "$T/err" || fail "expected 4 runs and 9 figures (2 SFT groups): $(cat "$T/err")"
for f in psd criterion sft-height sft-annp rev-map ch-rev ch-cov; do
    ls "$T/rep"/fig*-"$f".svg >/dev/null 2>&1 || fail "no $f chart"
done
html="$T/rep/index.html"
[ "$(grep -o '<svg ' "$html" | wc -l)" -eq 9 ] || fail "index.html should inline 9 charts"
grep -qi '<script' "$html" && fail "the page must not contain scripts"
grep -o 'https\?://[^"]*' "$html" | grep -v '^http://www.w3.org/2000/svg$' | grep -q . &&
    fail "the page refers to the network: $(grep -o 'https\?://[^"]*' "$html" | sort -u)"
grep -q 'PSD2: packing-model verdict <b>unstable</b>' "$html" ||
    fail "the criterion of the full PSD2 (unstable) is not in the page"
grep -q 'nan\|inf<' "$html" && fail "NaN or Inf in the page"
# the REV map says its seeds per cell and the decision per diameter
[ "$(grep -o '>n=1<' "$T/rep"/fig*-rev-map.svg | wc -l)" -eq 4 ] || fail "the REV map should say n=1 in its 4 cells"
grep -q 'PSD2, REV by the skeleton over seeds: 3 D_max: [a-z]' "$html" || fail "no REV decision per diameter"
ls "$T/rep"/*.tmp >/dev/null 2>&1 && fail "temporary files left behind"
if [ -x /usr/bin/python3 ]; then
    /usr/bin/python3 - "$T/rep" <<'PY' || fail "an SVG chart is not well-formed XML"
import glob, sys, xml.etree.ElementTree as ET
files = glob.glob(sys.argv[1] + "/*.svg")
assert len(files) == 9, files
for f in files:
    root = ET.parse(f).getroot()
    assert root.tag.endswith("svg"), f
PY
fi
# a second report replaces the first, the same charts; a chart it did not
# write (an earlier, larger report's) is removed, other files are kept
: >"$T/rep/fig99-old.svg"
: >"$T/rep/notes.txt"
run "$S" report report-test --db "$T/db/suffsim.db" -o "$T/rep"
expect_rc 0 "report again"
[ "$(ls "$T/rep" | wc -l)" -eq 11 ] || fail "a second report should replace the first: $(ls "$T/rep")"
[ -e "$T/rep/fig99-old.svg" ] && fail "a stale chart was left"
[ -e "$T/rep/notes.txt" ] || fail "a file that is not a chart was removed"

# bad input
run "$S" report no-such-study --db "$T/db/suffsim.db" -o "$T/rep2"
expect_rc 2 "unknown study"
grep -q "no study 'no-such-study'" "$T/err" || fail "unknown study: $(cat "$T/err")"
[ -e "$T/rep2" ] && fail "an unknown study must not create the output directory"
run "$S" report report-test --db "$T/none/suffsim.db" -o "$T/rep3"
[ "$rc" -ne 0 ] || fail "a missing database must fail"
grep -q "$T/none/suffsim.db" "$T/err" || fail "a missing database is not named: $(cat "$T/err")"
echo "not a database" >"$T/bad.db"
run "$S" report report-test --db "$T/bad.db" -o "$T/rep4"
[ "$rc" -ne 0 ] || fail "a corrupt database must fail"
grep -q "bad.db" "$T/err" || fail "a corrupt database is not named: $(cat "$T/err")"
# a database that fails a metric's lookup is an error naming the database,
# the run and the metric (not a missing metric, drawn as none)
if command -v sqlite3 >/dev/null 2>&1; then
    cp "$T/db/suffsim.db" "$T/nometrics.db"
    sqlite3 "$T/nometrics.db" "ALTER TABLE metrics RENAME TO metrics_gone" ||
        fail "cannot rename the metrics table"
    run "$S" report report-test --db "$T/nometrics.db" -o "$T/rep5"
    expect_rc 1 "a database whose metrics cannot be read"
    grep -q "nometrics.db: run [0-9a-f]*: metric [a-z_.]*: .*no such table: metrics" "$T/err" ||
        fail "a failed metric lookup is not named: $(cat "$T/err")"
    [ -e "$T/rep5/index.html" ] && fail "a failed report must write no page"
fi
: >"$T/file"
run "$S" report report-test --db "$T/db/suffsim.db" -o "$T/file/sub"
expect_rc 1 "output below a file"
run "$S" report
expect_rc 2 "no study given"

# render it
# Seeds of one cell are one series: the mean over the seeds with its 95 %
# interval as error bars (fig_ch.c), named "(3 seeds)"
sed -e 's/^study: report-test/study: report-seeds/' -e '/^sweep:/,$d' "$T/job.yaml" >"$T/seeds.yaml"
printf 'sweep:\n  parameters:\n    seed: [1, 2, 3]\n' >>"$T/seeds.yaml"
run "$S" run "$T/seeds.yaml" -j 2 --db "$T/db/suffsim.db" --results "$T/res"
expect_rc 0 "run the seeds study"
run "$S" report report-seeds --db "$T/db/suffsim.db" -o "$T/rep-seeds"
expect_rc 0 "report the seeds study"
grep -q '>mean (3 seeds)<' "$T/rep-seeds"/fig*-ch-rev.svg || fail "C_H of 3 seeds is not one series with its interval"
grep -q '>mean (3 seeds)<' "$T/rep-seeds"/fig*-ch-cov.svg || fail "the COV of C_H of 3 seeds is not one series"

chrome=""
for c in chromium-headless-shell chromium chromium-browser google-chrome; do
    if command -v "$c" >/dev/null 2>&1; then chrome=$c; break; fi
done
if [ -z "$chrome" ]; then
    echo "SKIPPED: no Chromium installed (scripts/install-deps.sh --test installs chromium-headless-shell)"
    [ "$fails" -ne 0 ] && finish
    exit 77
fi
flags=(--headless --no-sandbox --disable-gpu --user-data-dir="$T/chrome" --window-size=1200,2400)
timeout 120 "$chrome" "${flags[@]}" --dump-dom "file://$html" >"$T/dom" 2>"$T/chrome.err" ||
    fail "$chrome --dump-dom failed: $(tail -3 "$T/chrome.err")"
[ "$(grep -o '<svg ' "$T/dom" | wc -l)" -eq 9 ] || fail "Chromium DOM does not hold the 9 charts"
timeout 120 "$chrome" "${flags[@]}" --screenshot="$T/shot.png" "file://$html" >/dev/null 2>"$T/chrome.err" ||
    fail "$chrome --screenshot failed: $(tail -3 "$T/chrome.err")"
if [ -x /usr/bin/python3 ] && /usr/bin/python3 -c 'import skimage' 2>/dev/null; then
    /usr/bin/python3 - "$T/shot.png" <<'PY' || fail "the rendered page is blank or has no coloured chart"
import sys, numpy as np, skimage.io
im = skimage.io.imread(sys.argv[1])[..., :3].astype(int)
assert im.shape[1] == 1200, im.shape
ink = (im.sum(axis=2) < 600).mean()                      # anything not near-white
blue = ((im[..., 2] > 150) & (im[..., 0] < 60)).mean()   # the first series colour, #0072B2
print(f"rendered {im.shape[1]}x{im.shape[0]}: {100*ink:.1f} % ink, {100*blue:.2f} % series blue")
assert ink > 0.02 and blue > 0.0005
PY
else
    [ -s "$T/shot.png" ] || fail "no screenshot"
fi
finish
