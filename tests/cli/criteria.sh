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
# The filter rule on a probe soil (D 20/10/2/1/0.5/0.3 mm): positive areas
# F1 | F3 | F5..F6; F3 washes out through F1, so F5 is checked against F1
# (20 / 0.5 = 40), not F3, and is suffusive too.
cat > "$T/probe.yaml" <<'EOF2'
name: probe
density: 2650
fractions:
  - {name: F1, d: 20, mass: 62}
  - {name: F2, d: 10, mass: 10}
  - {name: F3, d: 2, mass: 12}
  - {name: F4, d: 1, mass: 2}
  - {name: F5, d: 0.5, mass: 10}
  - {name: F6, d: 0.3, mass: 4}
EOF2
check_json "$T/probe.yaml" '
pm = j["packing_model"]
assert [a["first"] for a in pm["positive_areas"]] == ["F1", "F3", "F5"], pm["positive_areas"]
r = pm["area_ratios"]
assert (r[0]["coarse"], r[0]["fine"], r[0]["ratio"], r[0]["filter_stable"]) == ("F1", "F3", 10, False), r
assert (r[1]["coarse"], r[1]["fine"], r[1]["ratio"], r[1]["filter_stable"]) == ("F1", "F5", 40, False), r
assert pm["suffusive"] == ["F3", "F5", "F6"], pm["suffusive"]
assert pm["verdict"] == "unstable"
'
run "$S" criteria "$T/probe.yaml"
grep -q 'D_F1 / D_F5 = 20 / 0.5 = 40.00 > 6.46: not filter stable' "$T/out" || fail "probe ratio line"
# The 3 % of section 6.3: PSD3's suffusive F6 is 2.3 % of the mass, so it is
# marginal by default, unstable with the limit off (0) or below 2.3.
check_json "$SRC/jobs/soils/psd3.yaml" '
pm = j["packing_model"]
assert pm["verdict"] == "marginal" and pm["suffusive"] == ["F6"], pm
assert pm["washout_limit_percent"] == 3 and abs(pm["suffusive_mass_percent"] - 2.3) < 1e-9
assert j["table_1_1"]["packing_model"] == "M"
'
run "$S" criteria --washout-limit 0 "$SRC/jobs/soils/psd3.yaml"
expect_rc 0 "--washout-limit 0"
grep -q 'verdict: unstable; suffusive: F6 (2.3 % of the mass)' "$T/out" || fail "limit 0: not unstable"
printf 'study: w\ntype: criteria\npsd: {file: %s}\ncriteria: {packing_model: {washout_limit: 2}}\n' \
    "$SRC/jobs/soils/psd3.yaml" > "$T/w.yaml"
check_json "$T/w.yaml" '
pm = j["packing_model"]
assert pm["verdict"] == "unstable" and pm["washout_limit_percent"] == 2, pm
'
run "$S" criteria --json --washout-limit 5 "$T/w.yaml" # the command line wins over the job
grep -q '"washout_limit_percent": 5' "$T/out" || fail "--washout-limit does not override the job"
for bad in -1 abc ''; do
    run "$S" criteria --washout-limit "$bad" "$SRC/jobs/soils/psd3.yaml"
    expect_rc 2 "--washout-limit '$bad'"
done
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
# A job without a psd block (a lattice) is an error located at the job's root.
run "$S" criteria "$SRC/jobs/lattice-ch.yaml"
expect_rc 2 "criteria on a job without psd"
grep -q 'lattice-ch.yaml:[0-9]*:[0-9]*: this job has no psd block: nothing to assess' "$T/err" ||
    fail "no psd block: $(cat "$T/err")"
finish
