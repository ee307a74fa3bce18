# `suffsim ch --3d` (issue 17, item 1, acceptance 1): a simple-cubic lattice
# gives C_H = 100 % wherever the sub-volumes hold whole cells; a packing
# voxelised and written as a multi-page TIFF (--write-tiff), and as a
# directory of PNG slices (--sections-dir at the voxel spacing), gives the
# same per-j 3D C_H and particle count as the packing itself (spheres apart
# by more than a voxel diagonal, so that the labelled components are the
# spheres); touching spheres merge in a stack (documented); a lattice job
# with measure.sections.ch3d puts the same per-j C_H into the database (and
# one without the key none); the --3d usage errors.  Only /usr/bin/python3's standard library is used.
. "$(dirname "$0")/../cli/lib.sh"
cd "$T"
PY=/usr/bin/python3

# 6^3 touching spheres, D = 10 mm; 10 voxels per D: sides 60 30 20 15 12 10
$PY -c "
for i in range(6):
    for j in range(6):
        for k in range(6):
            print((i + .5) * 10, (j + .5) * 10, (k + .5) * 10, 5)" >sc6.txt
run "$S" ch --3d --packing sc6.txt --scale 0.001 --px-per-dmax 10 --max-div 6 --json \
    --write-tiff sc6.tif
expect_rc 0 "ch --3d --packing lattice"
cp "$T/out" sc6.json
$PY - <<'EOF' || fail "lattice: C_H is not 100 % exactly where sub-volumes hold whole cells"
import json
d = json.load(open('sc6.json'))
assert d['format'] == 'suffsim.ch3d/1' and d['source'] == 'packing', d['format']
assert d['particles_found'] == 216 and d['particle_source'] == 'spheres'
assert d['voxels'] == [60, 60, 60] and abs(d['voxel_mm'] - 1) < 1e-12
for v in d['divisions']:
    whole = v['side_vx'] % 10 == 0
    assert v['defined'], v
    assert abs(v['side_dmax'] - v['side_vx'] / 10) < 1e-12, v
    if whole:
        assert abs(v['ch_percent'] - 100) <= 1e-9, v
    else:
        assert v['ch_percent'] < 100 - 1e-6, v
print('lattice: 100 % at j =', [v['j'] for v in d['divisions'] if v['side_vx'] % 10 == 0])
EOF
# the same lattice as a stack: touching spheres are one component
run "$S" ch --3d sc6.tif --voxel-mm 1 --dmax-mm 10 --max-div 6 --json
expect_rc 0 "ch --3d of the lattice's TIFF"
grep -q '"particles_found": 1,' "$T/out" || fail "touching spheres in a stack: not one component: $(head -c 400 "$T/out")"

# random spheres apart: D 4..8 mm in a 60 mm cube, surface gaps >= 2 sqrt(3) h
$PY - <<'EOF'
import random, math
random.seed(17)
L, h = 60.0, 0.5
gap = 2 * math.sqrt(3) * h + 1e-6
s = []
for _ in range(4000):
    r = random.uniform(2, 4)
    c = [random.uniform(r, L - r) for _ in range(3)]
    if all(math.dist(c, q[:3]) >= r + q[3] + gap for q in s):
        s.append(c + [r])
s.append([4, 4, 4, 4])  # the largest sphere: D_max = 8 mm exactly
s = [q for q in s[:-1] if math.dist(q[:3], [4, 4, 4]) >= q[3] + 4 + gap] + [s[-1]]
with open('apart.txt', 'w') as f:
    f.write('# x y z r (mm), spheres apart\n')
    for q in s:
        f.write('%.9f %.9f %.9f %.9f\n' % tuple(q))
    f.write('0 0 0 0.5\n%g %g %g 0.5\n' % (L, L, L))  # the box corners
EOF
run "$S" ch --3d --packing apart.txt --scale 0.001 --px-per-dmax 16 --max-div 6 --json \
    --write-tiff apart.tif
expect_rc 0 "ch --3d --packing apart.txt --write-tiff"
cp "$T/out" pack.json
run "$S" ch --3d apart.tif --voxel-mm 0.5 --dmax-mm 8 --max-div 6 --json
expect_rc 0 "ch --3d apart.tif"
cp "$T/out" tiff.json
# the PNG slices of every z layer (the 2D path's --sections-dir at spacing h)
run "$S" ch --packing apart.txt --scale 0.001 --px-per-dmax 16 --spacing-mm 0.5 \
    --sections-dir slices --max-div 1
expect_rc 0 "ch --packing --sections-dir slices"
run "$S" ch --3d slices --voxel-mm 0.5 --dmax-mm 8 --max-div 6 --json
expect_rc 0 "ch --3d slices/"
cp "$T/out" png.json
$PY - <<'EOF' || fail "the TIFF and PNG stacks of a packing do not give the packing's 3D C_H"
import json
p, t, g = (json.load(open(f)) for f in ('pack.json', 'tiff.json', 'png.json'))
assert t['source'] == 'stack' and t['input_format'] == 'TIFF' and g['input_format'] == 'PNG'
assert p['voxels'] == t['voxels'] == g['voxels'], (p['voxels'], t['voxels'], g['voxels'])
assert p['particles_found'] == t['particles_found'] == g['particles_found'], \
    (p['particles_found'], t['particles_found'], g['particles_found'])
assert abs(p['solid_fraction'] - t['solid_fraction']) < 1e-15
assert t['particle_source'] == 'components' and t['connectivity'] == 26
for a, b, c in zip(p['divisions'], t['divisions'], g['divisions']):
    assert a['side_vx'] == b['side_vx'] == c['side_vx']
    assert abs(a['side_mm'] - b['side_mm']) < 1e-12 and abs(a['side_dmax'] - b['side_dmax']) < 1e-12
    for x in (b, c):
        assert abs(a['ch_percent'] - x['ch_percent']) <= 1e-9, (a, x)
print('round trip: %d particles, C_H per j' % p['particles_found'],
      ['%.6f' % a['ch_percent'] for a in p['divisions']])
EOF
# the text table
run "$S" ch --3d apart.tif --voxel-mm 0.5 --max-div 3
expect_rc 0 "ch --3d table"
grep -q "sub-volumes" "$T/out" || fail "ch --3d table: no header: $(head -c 400 "$T/out")"

# usage errors (exit 2)
for args in "--3d apart.tif" "--3d apart.tif --voxel-mm 0.5 --conn 8" \
    "--3d apart.tif --voxel-mm 0.5 --write-tiff x.tif" "apart.tif --voxel-mm 0.5" \
    "--3d --packing apart.txt --voxel-mm 0.5" "--3d --packing apart.txt --compat matlab" \
    "--3d --packing apart.txt --axis x" "--3d apart.tif --voxel-mm 0.5 --params fractal" \
    "--3d apart.tif --voxel-mm 0.5 --min-area 4"; do
    # shellcheck disable=SC2086
    run "$S" ch $args
    expect_rc 2 "ch $args"
done
run "$S" ch --3d empty-dir --voxel-mm 1
expect_rc 1 "ch --3d of a missing directory"
mkdir empty && run "$S" ch --3d empty --voxel-mm 1
expect_rc 2 "ch --3d of a directory without PNG"
# the database: measure.sections.ch3d of a lattice job (off when absent)
for on in true absent; do
    extra=""
    [ "$on" = true ] && extra=", ch3d: true"
    cat >lat-$on.yaml <<EOF
study: lat3d-$on
type: lattice
lattice: {kind: sc, diameter: 10, cells: [6, 6, 6]}
measure:
  sections: {px_per_dmax: 10, max_div: 6$extra}
EOF
    run "$S" run lat-$on.yaml -j 1 --progress off --db db.sqlite --results res
    expect_rc 0 "suffsim run lat-$on.yaml"
done
run "$S" query --db db.sqlite --json "SELECT r.study, m.name, m.value FROM metrics m JOIN runs r ON r.id = m.run_id WHERE m.name LIKE 'ch.3d%'"
expect_rc 0 "query ch.3d metrics"
cp "$T/out" m.json
run "$S" query --db db.sqlite --json "SELECT row, col, value, text FROM cells WHERE tbl = 'ch3d'"
expect_rc 0 "query ch3d cells"
cp "$T/out" c.json
$PY - <<'EOF' || fail "measure.sections.ch3d: the database does not hold the packing's 3D C_H"
import json
def rows(f):
    t = open(f).read().strip()
    return json.loads(t) if t.startswith('[') else [json.loads(l) for l in t.splitlines() if l.strip()]
m = rows('m.json')
assert all(r['study'] == 'lat3d-true' for r in m), 'ch.3d metrics in a job without ch3d'
got = {r['name']: r['value'] for r in m}
cli = {'ch.3d.j%d' % v['j']: v['ch_percent'] for v in json.load(open('sc6.json'))['divisions']}
for k, v in cli.items():
    assert abs(got[k] - v) <= 1e-9, (k, got.get(k), v)
assert got['ch.3d'] == got['ch.3d.j6'] and got['ch.3d.particles'] == 216
assert abs(got['ch.3d.j4.side_dmax'] - 1.5) < 1e-12
c = rows('c.json')
assert len([r for r in c if r['col'] == 'division']) == 6, c
print('database: ch.3d.jJ of the lattice job equal ch --3d --packing')
EOF
run "$S" ch --help
grep -q -- "--write-tiff" "$T/out" && grep -q -- "--voxel-mm" "$T/out" || fail "--help lacks the --3d options"
finish
