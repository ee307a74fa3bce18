#!/usr/bin/env bash
# `suffsim criteria`: tables in text, and the documented JSON object
# (docs/criteria-json.md) with the thesis's numbers.
. "$(dirname "$0")/lib.sh"
run "$S" criteria "$SRC/jobs/soils/psd1.yaml"
expect_rc 0 "criteria psd1"
grep -q 'verdict: unstable; suffusive: F6, F7, F8' "$T/out" || fail "psd1 verdict line"
grep -q 'D_F1 / D_F6 = 20 / 0.75 = 26.67 > 6.46' "$T/out" || fail "psd1 ratio line"
for k in 'Kenney & Lau' Kezdi Sherard Burenkova 'Wan & Fell' Istomina; do
    grep -q "$k" "$T/out" || fail "criterion $k missing"
done
PY=/usr/bin/python3
[ -x $PY ] || PY=python3
check_json() { # file, python assertions reading object `j`
    run "$S" criteria --json "$1"
    expect_rc 0 "criteria --json $1"
    $PY - "$T/out" "$2" <<'PYEOF' || fail "json checks on $1"
import json, sys
j = json.load(open(sys.argv[1]))
exec(sys.argv[2])
PYEOF
}
check_json "$SRC/jobs/soils/psd1.yaml" '
pm = j["packing_model"]
assert j["format"] == "suffsim.criteria/1"
assert pm["verdict"] == "unstable", pm["verdict"]
assert pm["suffusive"] == ["F6", "F7", "F8"]
assert pm["mobile"] == ["F2", "F3", "F4", "F5"]
assert abs(pm["sum_ra_mm2"] - 14040) < 1e-9
fr = [round(f["f_ra_percent"], 1) for f in pm["fractions"]]
assert fr == [42.7, 34.2, 10.7, 6.4, 2.8, 1.6, 1.1, 0.5], fr
d = [round(f["delta_ra_percent"], 1) for f in pm["fractions"]]
assert d == [9.7, -12.8, -5.6, -2.4, -0.8, 0.4, 6.0, 5.5], d
assert pm["area_ratios"][0]["coarse"] == "F1" and pm["area_ratios"][0]["fine"] == "F6"
assert set(j["table_1_1"]) == {"sherard", "kenney_lau", "kezdi", "burenkova", "wan_fell", "istomina", "packing_model"}
assert j["experimental_homogeneity"] is None
'
check_json "$SRC/jobs/soils/fuller.yaml" '
pm = j["packing_model"]
assert pm["verdict"] == "stable" and len(pm["positive_areas"]) == 1
assert pm["positive_areas"][0] == {"first": "F4", "last": "F8"}
'
check_json "$SRC/jobs/soils/psd1-9.yaml" '
pm = j["packing_model"]
assert pm["verdict"] == "unstable" and pm["suffusive"] == ["F8", "F9"]
assert abs(pm["sum_ra_mm2"] - 42322.5) < 1e-9
'
check_json "$SRC/tests/data/valid-job.yaml" '
e = j["experimental_homogeneity"]
assert abs(e["ch_exp_percent"] - 70.588235294117) < 1e-9, e
assert e["h_max_srt"] == 21.7 and e["h_max_asl"] == 25.1
'
check_json "$SRC/jobs/soils/psd2.yaml" '
assert j["psd"]["total_mass_kg"] == 5.405
assert all(f["expected_count"] > 0 for f in j["psd"]["fractions"])
'
# Stable: two runs give byte-identical JSON.
"$S" criteria --json "$SRC/jobs/soils/psd1.yaml" > "$T/a.json"
"$S" criteria --json "$SRC/jobs/soils/psd1.yaml" > "$T/b.json"
cmp -s "$T/a.json" "$T/b.json" || fail "JSON output not stable"
# D_s from the command line limits the mobile fractions.
run "$S" criteria --json --separation 4 "$SRC/jobs/soils/psd1.yaml"
grep -q '"separation_mm": 4' "$T/out" || fail "--separation not recorded"
# Errors: invalid input exits 2 and prints nothing on stdout.
run "$S" criteria "$SRC/tests/data/three-mistakes.yaml"
expect_rc 2 "criteria on an invalid job"
[ ! -s "$T/out" ] || fail "criteria printed results for an invalid job"
run "$S" criteria --separation -1 "$SRC/jobs/soils/psd1.yaml"
expect_rc 2 "bad --separation"
finish
