#!/usr/bin/env bash
# `suffsim validate`: a job with three mistakes reports all three with
# file:line:column and key path and exits 2; a valid file exits 0, silent.
. "$(dirname "$0")/lib.sh"
run "$S" validate "$SRC/tests/data/three-mistakes.yaml"
expect_rc 2 "three mistakes"
[ ! -s "$T/out" ] || fail "validate printed on stdout"
n=$(grep -c -E 'three-mistakes.yaml:[0-9]+:[0-9]+: [a-z_.]+(\[[0-9]+\])?[a-z_.]*: ' "$T/err")
[ "$n" -eq 3 ] || fail "expected 3 located errors, found $n: $(cat "$T/err")"
grep -q 'three-mistakes.yaml:11:20: psd.fractions\[3\].mass: expected a finite number' "$T/err" || fail "mass error"
grep -q "three-mistakes.yaml:14:5: criteria.packing_model.rev_widht_dmax: unknown key" "$T/err" || fail "unknown key error"
grep -q 'three-mistakes.yaml:15:7: seed: expected a value >= 0' "$T/err" || fail "seed error"

for f in tests/data/valid-job.yaml jobs/soils/psd1.yaml jobs/soils/psd1-9.yaml jobs/soils/psd2.yaml \
         jobs/soils/psd3.yaml jobs/soils/fuller.yaml; do
    run "$S" validate "$SRC/$f"
    expect_rc 0 "valid $f"
    [ ! -s "$T/out" ] || fail "$f: stdout not empty"
    [ ! -s "$T/err" ] || fail "$f: stderr not empty: $(cat "$T/err")"
done
# Several files at once: every error of every file.
run "$S" validate "$SRC/tests/data/three-mistakes.yaml" "$SRC/jobs/soils/psd1.yaml" "$T/missing.yaml"
expect_rc 2 "mixed files"
grep -q 'missing.yaml: cannot open' "$T/err" || fail "missing file not reported"
[ "$(grep -c 'three-mistakes.yaml:' "$T/err")" -ge 3 ] || fail "errors of the first file lost"
# A soil included by a job is checked too, errors located in the soil file.
mkdir -p "$T/soils"
printf 'fractions:\n  - {d: 10, mass: 60}\n  - {d: 5, mass: 30}\n' > "$T/soils/bad.yaml"
printf 'study: s\ntype: criteria\npsd: {file: soils/bad.yaml}\n' > "$T/job.yaml"
run "$S" validate "$T/job.yaml"
expect_rc 2 "bad included soil"
grep -q 'soils/bad.yaml:2:3: fractions: the mass shares sum to 90' "$T/err" || fail "included soil error: $(cat "$T/err")"
finish
