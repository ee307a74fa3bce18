# measure.csd in a job (issue 17, item 2): a simple-cubic lattice job puts
# the pore network into the database, tables csd and csd_dc and metrics
# csd.*, with every window's and the bed's D_c* = (sqrt 2 - 1) D; a job
# without the key has none of them; with skeleton: 1 of a one-fraction
# lattice the fill group has its count (0) and no sizes; a tiny pour's
# metrics are those of `suffsim csd --packing` of the run's dump (the
# container's cylinder), and an SFT's and an MFBA's are there too; the view
# csd_summary and the report's csd figure show them; a bad value is refused
# by the schema.  Only /usr/bin/python3's standard library is used.
. "$(dirname "$0")/../cli/lib.sh"
cd "$T"
PY=/usr/bin/python3
rows() { "$S" query --db db.sqlite --json "$1" >"$2" || fail "query: $1"; }

# 6 x 6 x 8 cells of D = 10 mm: three windows of 3 D_max above the floor's
# D_max; sections off (not needed here)
for on in csd skel absent; do
    extra=""
    [ "$on" = csd ] && extra="
  csd: {}"
    [ "$on" = skel ] && extra="
  csd: {skeleton: 1, window_dmax: 2}"
    cat >lat-$on.yaml <<EOF
study: latcsd-$on
type: lattice
lattice: {kind: sc, diameter: 10, cells: [6, 6, 8]}
measure:
  sections: {enabled: false}$extra
EOF
    run "$S" run lat-$on.yaml -j 1 --progress off --db db.sqlite --results res
    expect_rc 0 "suffsim run lat-$on.yaml"
done
rows "SELECT r.study, m.name, m.value, m.unit FROM metrics m JOIN runs r ON r.id = m.run_id WHERE m.name LIKE 'csd.%'" m.json
rows "SELECT r.study, c.tbl, c.row, c.col, c.value, c.text FROM cells c JOIN runs r ON r.id = c.run_id WHERE c.tbl IN ('csd', 'csd_dc')" c.json
rows "SELECT study, name, n, mean FROM csd_summary" s.json
$PY - <<'EOF' || fail "measure.csd: the database does not hold the lattice's pore network"
import json
def rows(f):
    t = open(f).read().strip()
    return json.loads(t) if t.startswith('[') else [json.loads(l) for l in t.splitlines() if l.strip()]
want = 2 ** .5 - 1
m, c, s = rows('m.json'), rows('c.json'), rows('s.json')
assert not [r for r in m + c + s if r['study'] == 'latcsd-absent'], 'csd results in a job without measure.csd'
got = {r['name']: r for r in m if r['study'] == 'latcsd-csd'}
assert set(got) == {'csd.dc_bed_mm', 'csd.dc_bed_over_dmax', 'csd.d50_mm', 'csd.ds50_mm'}, sorted(got)
assert abs(got['csd.dc_bed_over_dmax']['value'] - want) <= 1e-9, got
assert abs(got['csd.dc_bed_mm']['value'] - 10 * want) <= 1e-8, got
assert got['csd.dc_bed_mm']['unit'] == 'mm' and got['csd.dc_bed_over_dmax']['unit'] == '1'
# the square faces are the CSD's narrowest constrictions: D5 .. D50 by number
assert abs(got['csd.d50_mm']['value'] - 10 * want) <= 1e-8, got
def table(study, tbl):
    t = {}
    for r in c:
        if r['study'] == study and r['tbl'] == tbl:
            t.setdefault(r['row'], {})[r['col']] = r['text'] if r['text'] is not None else r['value']
    return [t[k] for k in sorted(t)]
dc = table('latcsd-csd', 'csd_dc')
assert [r['layer'] for r in dc] == ['window'] * 2 + ['bed'], dc
for r in dc:
    assert abs(r['dc_over_dmax'] - want) <= 1e-9 and abs(r['dc_mm'] - 10 * want) <= 1e-8, r
assert abs(dc[-1]['z_lo_mm'] - 10) < 1e-9 and abs(dc[-1]['z_hi_mm'] - 70) < 1e-9, dc[-1]
assert abs(dc[0]['z_hi_mm'] - dc[0]['z_lo_mm'] - 30) < 1e-9, dc[0]
g = table('latcsd-csd', 'csd')
assert [r['group'] for r in g] == ['all'] and g[0]['count'] > 0, g
assert g[0]['d5_mm'] <= g[0]['d50_mm'] <= g[0]['d95_mm'] and g[0]['ds5_mm'] <= g[0]['ds95_mm']
assert abs(g[0]['d50_mm'] - got['csd.d50_mm']['value']) == 0
assert abs(g[0]['ds50_mm'] - got['csd.ds50_mm']['value']) == 0
# skeleton: 1 of one fraction: every face is skeleton, fill and mixed none
k = table('latcsd-skel', 'csd')
assert [r['group'] for r in k] == ['all', 'skeleton', 'skeleton+fill', 'fill'], k
assert k[0]['count'] == k[1]['count'] == g[0]['count'] and k[2]['count'] == k[3]['count'] == 0, k
assert 'd50_mm' not in k[3] and k[1]['d50_mm'] == k[0]['d50_mm'], k
assert len(table('latcsd-skel', 'csd_dc')) == 4, 'window_dmax 2: three windows and the bed'
assert {(r['study'], r['name']) for r in s} >= {('latcsd-csd', 'csd.dc_bed_over_dmax')}, s
print('database: D_c*/D =', got['csd.dc_bed_over_dmax']['value'], 'windows', len(dc) - 1)
EOF

# a tiny pour (pa-tiny) with its dump: the job's numbers are the CLI's
sed -e "s#file: ../../../jobs/soils#file: $SRC/jobs/soils#" -e 's/study: pa-tiny/study: pacsd/' \
    "$SRC/tests/data/jobs/pa-tiny.yaml" >pa.yaml
printf '  csd: {skeleton: 2}\noutput: {dump: liggghts}\n' >>pa.yaml
run "$S" run pa.yaml -j 1 --progress off --db db.sqlite --results res
expect_rc 0 "suffsim run pa.yaml"
rows "SELECT m.name, m.value FROM metrics m JOIN runs r ON r.id = m.run_id WHERE r.study = 'pacsd' AND m.name LIKE 'csd.%'" pm.json
rows "SELECT c.row, c.col, c.value, c.text FROM cells c JOIN runs r ON r.id = c.run_id WHERE r.study = 'pacsd' AND c.tbl = 'csd'" pc.json
run "$S" csd --packing "$(ls res/pacsd/*.dump)" --skeleton 2 --json
expect_rc 0 "suffsim csd --packing of the run's dump"
cp "$T/out" cli.json
$PY - <<'EOF' || fail "measure.csd of a pour: not what suffsim csd --packing gives"
import json
def rows(f):
    t = open(f).read().strip()
    return json.loads(t) if t.startswith('[') else [json.loads(l) for l in t.splitlines() if l.strip()]
m = {r['name']: r['value'] for r in rows('pm.json')}
d = json.load(open('cli.json'))
assert d['region'].endswith('.result'), d['region']  # the run's container cylinder
close = lambda a, b: abs(a - b) <= 1e-6 * max(abs(b), 1e-3)  # the dump's digits
assert close(m['csd.dc_bed_mm'], d['bed']['dc_mm']), (m, d['bed'])
assert close(m['csd.dc_bed_over_dmax'], d['bed']['dc_over_dmax']), (m, d['bed'])
assert close(m['csd.d50_mm'], d['csd'][0]['by_number_mm']['D50']), m
assert close(m['csd.ds50_mm'], d['csd'][0]['by_surface_mm']['D50']), m
t = {}
for r in rows('pc.json'):
    t.setdefault(r['row'], {})[r['col']] = r['text'] if r['text'] is not None else r['value']
assert [t[k]['group'] for k in sorted(t)] == [g['group'] for g in d['csd']], t
assert [t[k]['count'] for k in sorted(t)] == [g['count'] for g in d['csd']], t
print('pour: D_c* =', m['csd.dc_bed_mm'], 'mm, as suffsim csd')
EOF

# sft (the last step's packing, no stepK. prefix) and mfba (the cube's box)
for j in sft mfba; do
    sed -e "s#file: ../../../jobs/soils#file: $SRC/jobs/soils#" -e "s/study: $j-tiny/study: ${j}csd/" \
        "$SRC/tests/data/jobs/$j-tiny.yaml" >$j.yaml
    echo "  csd: {skeleton: 2}" >>$j.yaml
    run "$S" run $j.yaml -j 1 --progress off --db db.sqlite --results res
    expect_rc 0 "suffsim run $j.yaml"
    run "$S" query --db db.sqlite --csv "SELECT count(*) FROM metrics m JOIN runs r ON r.id = m.run_id WHERE r.study = '${j}csd' AND m.name LIKE '%csd.%'"
    [ "$(sed -n 2p "$T/out")" = 4 ] || fail "$j: not the four csd metrics: $(cat "$T/out")"
    run "$S" query --db db.sqlite --csv "SELECT count(*) FROM cells c JOIN runs r ON r.id = c.run_id WHERE r.study = '${j}csd' AND c.tbl = 'csd' AND c.col = 'group'"
    [ "$(sed -n 2p "$T/out")" = 4 ] || fail "$j: not the four groups of skeleton: 2: $(cat "$T/out")"
done

# the report: the pore network's figure and D_c* in the runs table
run "$S" report latcsd-csd --db db.sqlite -o rep
expect_rc 0 "suffsim report latcsd-csd"
ls rep/fig*-csd.svg >/dev/null 2>&1 || fail "the report has no csd figure: $(ls rep)"
grep -q "Pore network" rep/index.html || fail "the report has no Pore network section"
grep -q "D_c\* (mm)" rep/index.html || fail "the runs table lacks D_c*"
# a case per cell, the mean over its seeds: sc (sqrt 2 - 1) and fcc (2 / sqrt 3 - 1)
cat >sweep.yaml <<'EOF'
study: latcsd-sweep
type: lattice
lattice: {diameter: 10, cells: [5, 5, 8]}
measure:
  sections: {enabled: false}
  csd: {}
sweep:
  parameters:
    lattice.kind: [sc, fcc]
    seed: [1, 2]
EOF
run "$S" run sweep.yaml -j 2 --progress off --db db.sqlite --results res
expect_rc 0 "suffsim run sweep.yaml"
run "$S" report latcsd-sweep --db db.sqlite -o reps
expect_rc 0 "suffsim report latcsd-sweep"
grep -q "kind=sc</td><td>2</td><td>0.4142</td>" reps/index.html &&
    grep -q "kind=fcc</td><td>2</td><td>0.1547</td>" reps/index.html ||
    fail "the csd table lacks the cases' means over two seeds: $(grep -o '<td>[0-9]: [^/]*' reps/index.html)"
run "$S" report latcsd-absent --db db.sqlite -o rep0
expect_rc 0 "suffsim report latcsd-absent"
! ls rep0/fig*-csd.svg >/dev/null 2>&1 || fail "a csd figure for a study without measure.csd"

# the schema: window_dmax > 0, skeleton an integer >= 0, no other member
for bad in "{window_dmax: 0}" "{skeleton: -1}" "{skeleton: 1.5}" "{fractions: [1]}" "true"; do
    sed "s/csd: {}/csd: $bad/" lat-csd.yaml >bad.yaml
    run "$S" validate bad.yaml
    [ "$rc" -ne 0 ] || fail "measure.csd: $bad was accepted"
    grep -q "measure.csd" "$T/out" "$T/err" || fail "measure.csd: $bad not named: $(cat "$T/err")"
done
finish
