# `suffsim csd` (issue 17, items 2 and 3): on a simple-cubic lattice of
# touching spheres every window's D_c* is the square's (sqrt 2 - 1) D and on
# a face-centred cubic one the triangle's (2 / sqrt 3 - 1) D, in the table
# and in the "suffsim.csd/1" object; --soil gives each fraction's share
# finer than D_c* and the verdict; --fractions builds the network of a
# subset; the usage and input errors name the option or the file.  Only
# /usr/bin/python3's standard library is used.
. "$(dirname "$0")/../cli/lib.sh"
cd "$T"
PY=/usr/bin/python3

# 8^3 touching spheres of D = 10 mm (fraction 1), and an FCC lattice of 5^3
# cells (fraction 2); 'x y z r fraction' in mm
$PY -c "
for i in range(8):
    for j in range(8):
        for k in range(8):
            print((i + .5) * 10, (j + .5) * 10, (k + .5) * 10, 5, 1)" >sc.txt
$PY -c "
a = 10 * 2 ** .5
for i in range(5):
    for j in range(5):
        for k in range(5):
            for b in ((0, 0, 0), (.5, .5, 0), (.5, 0, .5), (0, .5, .5)):
                print((i + b[0] + .5) * a, (j + b[1] + .5) * a, (k + b[2] + .5) * a, 5, 2)" >fcc.txt

run "$S" csd --packing sc.txt --scale 0.001
expect_rc 0 "csd sc lattice"
grep -q "(bed) *4.142 *0.4142" "$T/out" || fail "sc: the bed's D_c* is not 4.142 mm: $(cat "$T/out")"

run "$S" csd --packing sc.txt --scale 0.001 --json
expect_rc 0 "csd --json"
cp "$T/out" sc.json
run "$S" csd --packing fcc.txt --scale 0.001 --json
expect_rc 0 "csd fcc --json"
cp "$T/out" fcc.json
$PY - <<'PYEOF' || fail "lattices: D_c* is not the analytic constriction"
import json
for name, want in (('sc', 2 ** .5 - 1), ('fcc', 2 / 3 ** .5 - 1)):
    d = json.load(open(name + '.json'))
    assert d['format'] == 'suffsim.csd/1', d['format']
    assert abs(d['dmax_mm'] - 10) < 1e-12
    assert d['windows'], name
    for w in d['windows'] + [d['bed']]:
        assert abs(w['dc_over_dmax'] - want) < 1e-9, (name, w)
    c = d['csd'][0]
    assert c['group'] == 'all' and c['count'] == d['network']['faces_in_region'] > 0
    assert c['by_number_mm']['D5'] <= c['by_number_mm']['D50'] <= c['by_number_mm']['D95']
    print(name, 'D_c*/D =', d['bed']['dc_over_dmax'], 'windows', len(d['windows']))
PYEOF

# --soil: a soil whose fractions straddle D_c* = 4.142 mm
cat >soil.yaml <<'YAML'
name: straddle
density: 2650
fractions:
  - {name: F1, d: 10, mass: 80}
  - {name: F2, range: [2, 8], mass: 15}
  - {name: F3, d: 1, mass: 5}
YAML
run "$S" csd --packing sc.txt --scale 0.001 --soil soil.yaml --json
expect_rc 0 "csd --soil"
cp "$T/out" soil.json
$PY - <<'PYEOF' || fail "--soil: the shares finer than D_c* are wrong"
import json, math
d = json.load(open('soil.json'))
dc = d['bed']['dc_mm']
f = {x['name']: x['finer_percent'] for x in d['soil_fractions']}
assert f['F1'] == 0 and f['F3'] == 100, f
want = 100 * math.log(dc / 2) / math.log(8 / 2)  # uniform in log d over 2..8 mm
assert abs(f['F2'] - want) < 1e-9, (f['F2'], want)
assert abs(d['mass_finer_percent'] - (0.15 * want + 5)) < 1e-9
assert d['verdict'] == 'unstable'
assert d['packing_model']['verdict'] in ('stable', 'marginal', 'unstable'), d['packing_model']
PYEOF
run "$S" csd --packing sc.txt --scale 0.001 --soil soil.yaml
grep -q "verdict (csd): unstable; pass: F2, F3" "$T/out" || fail "table verdict: $(tail -2 "$T/out")"
# beside it, the packing model's verdict on the soil, as `suffsim criteria` gives it
run "$S" csd --packing sc.txt --scale 0.001 --soil "$SUFFSIM_SOURCE_DIR/jobs/soils/psd1-st.yaml"
grep -q "verdict (packing model, suffsim criteria): unstable; suffusive: F8, F9" "$T/out" ||
    fail "packing model beside: $(tail -2 "$T/out")"

# --fractions: the FCC spheres alone out of both lattices side by side
$PY -c "
for l in open('sc.txt'): x, y, z, r, f = l.split(); print(float(x) + 200, y, z, r, f)" >both.txt
cat fcc.txt >>both.txt
run "$S" csd --packing both.txt --scale 0.001 --fractions 2 --json
expect_rc 0 "csd --fractions"
$PY -c "
import json, sys
d = json.load(open('$T/out'))
assert d['spheres'] == 500 and d['fractions'] == [2], (d['spheres'], d['fractions'])
" || fail "--fractions 2 did not keep the 500 FCC spheres"

# errors: named option or file, exit 2 for usage, 1 for input
run "$S" csd
expect_rc 2 "csd without --packing"
grep -q -- "--packing FILE is required" "$T/err" || fail "no --packing: $(cat "$T/err")"
run "$S" csd --packing sc.txt --window-mm -3
expect_rc 2 "--window-mm -3"
grep -q -- "--window-mm" "$T/err" || fail "--window-mm: $(cat "$T/err")"
run "$S" csd --packing sc.txt --box --cylinder-mm 0,0,5
expect_rc 2 "--box with --cylinder-mm"
printf '0 0 0 1\n1 0 0 1\n' >two.txt
run "$S" csd --packing two.txt
expect_rc 2 "two spheres"
grep -q "at least 4 spheres" "$T/err" || fail "two spheres: $(cat "$T/err")"
run "$S" csd --packing sc.txt --scale 0.001 --fractions 7
[ "$rc" -ne 0 ] || fail "--fractions 7 of a one-fraction packing should fail"
grep -q "leaves 0 spheres" "$T/err" || fail "--fractions 7: $(cat "$T/err")"
run "$S" csd --packing missing.txt
[ "$rc" -ne 0 ] || fail "a missing file should fail"
grep -q "missing.txt" "$T/err" || fail "missing file not named: $(cat "$T/err")"
finish
