# `suffsim ch` on the formats researchers' data comes in (issue 16): a JPEG
# photo and a 16-bit TIFF stack of 64 slices give the same C_H as their PNG
# conversions (made here by /usr/bin/python3 with numpy, PIL and tifffile:
# no binary is committed), 8-bit, 1-bit, palette and RGB TIFFs the same as
# the 8-bit PNG; a truncated JPEG or TIFF and a foreign format are clear
# errors naming the file and the formats known; the new readers under
# valgrind (skipped with SUFFSIM_NO_VALGRIND=1 or without valgrind).
# Then --packing: every option the parser knows is in --help, --cube alone
# is an error naming what it needs, a run's dump is analysed in the run's
# cylinder container (not the bounding box) with the run's section
# parameters (its PSD's D_max, measure.sections from ID.h5), giving the
# run's own C_H and COV per division, and --sections-dir is created; the
# run file RUN.h5 (its last frame) likewise, in the same container with its
# own parameters (a pour, and an MFBA run's periodic cube).
. "$(dirname "$0")/../cli/lib.sh"
cd "$T"
PY=/usr/bin/python3
$PY -c "import numpy, PIL, tifffile" 2>/dev/null || { echo "SKIP: /usr/bin/python3 lacks numpy, PIL or tifffile"; exit 77; }
$PY - <<'EOF' || { echo "FAILED: making the test images" >&2; exit 1; }
import numpy as np
from PIL import Image
import tifffile
rng = np.random.default_rng(16)
def disks(h, w, n):
    yy, xx = np.mgrid[0:h, 0:w]
    m = np.zeros((h, w), bool)
    for _ in range(n):
        cy, cx, r = rng.uniform(0, h), rng.uniform(0, w), rng.uniform(2, 9)
        m |= (yy - cy) ** 2 + (xx - cx) ** 2 <= r * r
    return m
# a "photo": RGB grains on a darker ground, sensor noise, JPEG at quality 88
h, w = 120, 160
m = disks(h, w, 60)
rgb = np.zeros((h, w, 3))
for c, (on, off) in enumerate([(200, 60), (180, 50), (150, 70)]):
    rgb[..., c] = np.where(m, on, off)
rgb = np.clip(rgb + rng.normal(0, 12, rgb.shape), 0, 255).astype(np.uint8)
Image.fromarray(rgb).save('photo.jpg', quality=88)
Image.open('photo.jpg').save('photo.png')          # PIL's own decoding, as PNG
Image.fromarray(rgb[:, :, 0]).save('grey.jpg', quality=90)
Image.open('grey.jpg').save('grey.png')
# a stack: 64 slices of 16-bit sections, particles around 40000, pores 12000
st = np.zeros((64, 100, 100), np.uint16)
for k in range(64):
    st[k] = np.where(disks(100, 100, 40), 40000, 12000) + rng.integers(0, 3000, (100, 100))
tifffile.imwrite('stack.tif', st)
with tifffile.TiffWriter('stack_tiled.tif') as tw:   # tiled, deflate, one page each
    for k in range(3):
        tw.write(st[k], tile=(32, 32), compression='zlib')
for k in range(64):
    Image.fromarray(st[k]).save('slice%02d.png' % k)
# one 8-bit binary image in five TIFF flavours
a = (rng.random((50, 60)) > 0.6).astype(np.uint8) * 255
Image.fromarray(a).save('g8.png')
Image.fromarray(a).save('g8.tif')
Image.fromarray(a).convert('1').save('b1.tif')
Image.fromarray(a).convert('P').save('palette.tif', compression='tiff_lzw')
Image.fromarray(np.dstack([a, a, a])).save('rgb.tif', compression='tiff_deflate')
data = open('photo.jpg', 'rb').read()
open('truncated.jpg', 'wb').write(data[:len(data) // 2])
data = open('stack.tif', 'rb').read()
open('truncated.tif', 'wb').write(data[:len(data) // 3])
open('photo.gif', 'wb').write(b'GIF89a' + bytes(20))
EOF
# ch_of FILE [options]: the ch_percent values of --json, one line
ch_of() { "$S" ch "$@" --json | $PY -c "
import json, sys
d = json.load(sys.stdin)
print(' '.join(repr(x['ch_percent']) for x in d['divisions']))"; }
# the JPEG photo (colour and grey) against PIL's PNG conversion
for f in photo grey; do
    a=$(ch_of $f.jpg); b=$(ch_of $f.png)
    [ -n "$a" ] && [ "$a" = "$b" ] || fail "$f.jpg: C_H '$a', its PNG conversion '$b'"
done
"$S" ch photo.jpg --json | grep -q '"image_format": "JPEG"' || fail "photo.jpg: no image_format JPEG"
# the 16-bit stack: C_H per page equal to its PNG slice's, mean/COV over pages
"$S" ch stack.tif --json > stack.json || fail "stack.tif: exit $?"
for k in 00 01 31 63; do
    want=$(ch_of slice$k.png)
    got=$($PY -c "
import json
d = json.load(open('stack.json'))
p = d['page_results'][int('$k')]
assert p['bit_depth'] == 16, p['bit_depth']
print(' '.join(repr(x['ch_percent']) for x in p['divisions']))")
    [ -n "$want" ] && [ "$want" = "$got" ] || fail "stack.tif page $k: C_H '$got', slice$k.png '$want'"
done
$PY - <<'EOF' || fail "stack.tif: the summary over the pages is not the mean of the PNG slices"
import json, subprocess, os, statistics
d = json.load(open('stack.json'))
assert d['format'] == 'suffsim.ch-stack/1' and d['pages'] == 64 and len(d['page_results']) == 64
png = [json.loads(subprocess.run([os.environ['SUFFSIM_BINARY'], 'ch', 'slice%02d.png' % i, '--json'],
       capture_output=True, check=True).stdout)['divisions'] for i in range(64)]
for k, div in enumerate(d['divisions']):
    v = [p[k]['ch_percent'] for p in png]
    m = statistics.mean(v)
    assert abs(div['mean_ch_percent'] - m) < 1e-9 * max(1, abs(m)), (k, div, m)
    if k > 0:
        cov = statistics.stdev(v) / abs(m) * 100
        assert abs(div['cov_ch_percent'] - cov) < 1e-9 * max(1, cov), (k, div, cov)
print('stack: mean C_H over 64 pages equals the mean over the 64 PNG slices for j = 1..%d' % len(d['divisions']))
EOF
"$S" ch stack_tiled.tif --json > tiled.json || fail "stack_tiled.tif (tiled, zlib): exit $?"
got=$($PY -c "
import json
print(' '.join(repr(x['ch_percent']) for x in json.load(open('tiled.json'))['page_results'][2]['divisions']))")
[ "$got" = "$(ch_of slice02.png)" ] || fail "stack_tiled.tif page 3: '$got', slice02.png '$(ch_of slice02.png)'"
# 8-bit, 1-bit, palette, RGB TIFF: the same as the 8-bit PNG
want=$(ch_of g8.png --max-div 4)
for f in g8.tif b1.tif palette.tif rgb.tif; do
    got=$(ch_of $f --max-div 4)
    [ -n "$got" ] && [ "$got" = "$want" ] || fail "$f: C_H '$got', g8.png '$want'"
done
# broken and foreign files: exit 2, a message naming the file (and the formats)
for f in truncated.jpg truncated.tif photo.gif; do
    run "$S" ch $f
    expect_rc 2 "$f"
    grep -q "$f" "$T/err" || fail "$f: the message does not name the file: $(cat "$T/err")"
done
grep -q "truncated" <("$S" ch truncated.jpg 2>&1) || fail "truncated.jpg: no 'truncated' in the message"
run "$S" ch photo.gif
grep -q "GIF" "$T/err" && grep -q "PNG, JPEG and TIFF" "$T/err" || fail "photo.gif: the message names neither GIF nor the formats known: $(cat "$T/err")"
# under valgrind: the JPEG, the stack, a tiled TIFF, the RGBA path, the broken files
if [ "${SUFFSIM_NO_VALGRIND:-0}" != 1 ] && command -v valgrind >/dev/null; then
    for f in photo.jpg stack.tif stack_tiled.tif palette.tif b1.tif truncated.jpg truncated.tif photo.gif; do
        valgrind -q --error-exitcode=99 --leak-check=full --errors-for-leak-kinds=definite,indirect \
            "$S" ch $f --json > vg.out 2> vg.err
        r=$?
        [ $r -eq 0 ] || [ $r -eq 2 ] || fail "valgrind on $f: exit $r: $(head -c 1500 vg.err)"
        ! grep -q "==[0-9]*==" vg.err || fail "valgrind on $f reports: $(head -c 1500 vg.err)"
    done
else
    echo "note: valgrind part skipped"
fi

# ---- --packing ------------------------------------------------------------
# every option of the parser is in --help
"$S" ch --help > help.txt
for o in $(grep -o 'strcmp(o, "--[a-z-]*")' "$SRC/src/cli/cmd_ch.c" | grep -o -- '--[a-z-]*' | sort -u); do
    grep -q -- "$o" help.txt || fail "--help does not document $o"
done
# --cube alone on a packing that names no cylinder: an error that says what helps
for i in 0 1 2; do for j in 0 1 2; do for k in 0 1 2; do
    echo "$((10 * i + 5)) $((10 * j + 5)) $((10 * k + 5)) 5 1"; done; done; done > sc3.txt
run "$S" ch --packing sc3.txt --scale 0.001 --cube
expect_rc 2 "--cube without a cylinder"
grep -q -- "--cylinder-mm" "$T/err" || fail "--cube alone: the message does not name --cylinder-mm: $(cat "$T/err")"
run "$S" ch --packing sc3.txt --scale 0.001 --cube --cylinder-mm 15,15,15 --json
expect_rc 0 "--cube with --cylinder-mm"
grep -q '"region": "cube in cylinder"' "$T/out" || fail "--cube --cylinder-mm: not a cube in the cylinder"
run "$S" ch photo.png --cube
expect_rc 2 "--cube with an IMAGE"
# a run's dump: the run's cylinder container, from its .result
cat > pa.yaml <<YAML
study: ch-container
type: pa
psd:
  file: $SRC/jobs/soils/psd2.yaml
  mass_scale: 0.05
  truncate: {below: 4.0, rule: lump}
container: {diameter_dmax: 3}
compaction: {stress: 0}
measure:
  sections: {spacing_dmax: 0.5, px_per_dmax: 10, max_div: 3}
output: {dump: liggghts}
YAML
run "$S" run pa.yaml -j 1 --progress off --db r/s.db --results r
expect_rc 0 "the pour with a dump"
dump=$(ls r/ch-container/*.dump 2>/dev/null | head -1)
if [ -z "$dump" ]; then
    fail "the pour wrote no dump"
else
    # no section options: the run's own (its PSD's D_max and measure.sections, from ID.h5)
    run "$S" ch --packing "$dump" --json --sections-dir new/deep/sections
    expect_rc 0 "ch --packing RUN.dump"
    cp "$T/out" run.json
    run "$S" ch --packing "$dump" --px-per-dmax 10 --max-div 3 --json --box
    expect_rc 0 "ch --packing RUN.dump --box"
    cp "$T/out" box.json
    ls new/deep/sections/section_z*.png > /dev/null 2>&1 || fail "--sections-dir new/deep/sections was not created and filled"
    D=$(sqlite3 -readonly r/s.db "SELECT value FROM metrics WHERE name = 'container.diameter'")
    H=$(sqlite3 -readonly r/s.db "SELECT value FROM metrics WHERE name = 'bed_height'")
    P=$(sqlite3 -readonly r/s.db "SELECT value FROM metrics WHERE name = 'porosity'")
    CH=$(sqlite3 -readonly r/s.db "SELECT value FROM metrics WHERE name = 'ch'")
    $PY - "$D" "$H" "$P" "$CH" <<'EOF' || fail "ch --packing RUN.dump does not analyse the run's container"
import json, math, sys
D, H, P, CH = (float(x) for x in sys.argv[1:])
r, b = json.load(open('run.json')), json.load(open('box.json'))
assert r['region'] == 'square prism in cylinder' and r['region_source'] == 'run', r['region']
assert abs(r['container']['diameter_mm'] - 1e3 * D) < 1e-9 and abs(r['container']['bed_height_mm'] - 1e3 * H) < 1e-9
half = 1e3 * D / 2 / math.sqrt(2)
assert abs(r['region_lo_mm'][0] + half) < 1e-6 and abs(r['region_lo_mm'][1] + half) < 1e-6, r['region_lo_mm']
assert abs(r['region_lo_mm'][2]) < 1e-12, r['region_lo_mm']           # from the floor
assert b['region'] == 'box' and b['region_source'] == 'box'
# the corners outside the cylinder made the box's sections far more porous
pr, pb = r['mean_section_porosity'], b['mean_section_porosity']
# (the square inside the cylinder misses the wall zone, so it is denser
# than the whole bed: compare loosely)
assert abs(pr - P) < 0.12 and pb - pr > 0.15, (pr, pb, P)
# the run's own sections: D_max of the PSD (20 mm, not the largest sphere), its grid, its C_H
assert r['d_max_source'] == 'run' and r['d_max_mm'] == 20 and r['run_parameters'].endswith('.h5'), r
assert b['d_max_source'] == 'packing' and b['d_max_mm'] < 20, b['d_max_mm']
assert len(r['divisions']) == 3, len(r['divisions'])                  # max_div 3 of the job
chr_ = r['divisions'][2]['mean_ch_percent']
assert abs(chr_ - CH) <= 1e-9 * CH, (chr_, CH)
print('container region: porosity %.4f (run %.4f, box %.4f), C_H j=3 %.6f %% (run %.6f %%)' % (pr, P, pb, chr_, CH))
EOF
    # every division's mean and COV equal the run's metrics ch.jK.mean, ch.jK.cov
    sqlite3 -readonly r/s.db "SELECT name, value FROM metrics WHERE name LIKE 'ch.j%'" > run_ch.txt
    $PY - <<'EOF' || fail "ch --packing RUN.dump does not reproduce the run's C_H per division"
import json
r = json.load(open('run.json'))
m = dict((l.split('|')[0], float(l.split('|')[1])) for l in open('run_ch.txt') if l.strip())
assert len(m) == 6, m
for d in r['divisions']:
    k = d['j']
    for key, name in (('mean_ch_percent', 'mean'), ('cov_ch_percent', 'cov')):
        want, got = m['ch.j%d.%s' % (k, name)], d[key]
        assert abs(got - want) <= 1e-9 * max(1, abs(want)), (k, name, got, want)
print("ch --packing RUN.dump: C_H and COV of j = 1..3 equal the run's metrics")
EOF
    # an option given on the command line wins over the run's
    run "$S" ch --packing "$dump" --json --max-div 2
    expect_rc 0 "ch --packing RUN.dump --max-div 2"
    $PY -c "
import json
r = json.load(open('$T/out'))
assert len(r['divisions']) == 2 and r['d_max_source'] == 'run', r['divisions']
" || fail "--max-div given with a run's dump: not used"
    # the run file's parameters read (HDF5) under valgrind too
    if [ "${SUFFSIM_NO_VALGRIND:-0}" != 1 ] && command -v valgrind >/dev/null; then
        valgrind -q --error-exitcode=99 --leak-check=full --errors-for-leak-kinds=definite,indirect \
            "$S" ch --packing "$dump" --json > vg.out 2> vg.err ||
            fail "valgrind on ch --packing RUN.dump: $(head -c 1500 vg.err)"
        ! grep -q "==[0-9]*==" vg.err || fail "valgrind on ch --packing RUN.dump reports: $(head -c 1500 vg.err)"
    fi
    run "$S" ch --packing "$dump" --cube --json
    expect_rc 0 "ch --packing RUN.dump --cube"
    grep -q '"region": "cube in cylinder"' "$T/out" || fail "--cube on a run's dump: not the cube in the run's cylinder"
    cp "$dump" lone.dump
    run "$S" ch --packing lone.dump --json
    grep -q '"region_source": "box"' "$T/out" || fail "a dump without its run file: not its box"
    # the run file itself (RUN.h5, its last frame): the same container (from
    # RUN.result) and parameters (its own), the run's own C_H per division
    h5=${dump%.dump}.h5
    run "$S" ch --packing "$h5" --json
    expect_rc 0 "ch --packing RUN.h5"
    cp "$T/out" h5.json
    $PY - "$h5" <<'EOF' || fail "ch --packing RUN.h5 does not analyse the run as RUN.dump does"
import json, sys
h, r = json.load(open('h5.json')), json.load(open('run.json'))
assert h['packing'] == sys.argv[1] and h['run_parameters'] == sys.argv[1], h['run_parameters']
for k in ('spheres', 'region', 'region_source', 'container', 'd_max_source', 'd_max_mm', 'grid',
          'voxel_mm', 'region_lo_mm', 'periodic', 'fractions', 'mode'):
    assert h[k] == r[k], (k, h[k], r[k])
m = dict((l.split('|')[0], float(l.split('|')[1])) for l in open('run_ch.txt') if l.strip())
assert len(h['divisions']) == 3
for d in h['divisions']:
    for key, name in (('mean_ch_percent', 'mean'), ('cov_ch_percent', 'cov')):
        want, got = m['ch.j%d.%s' % (d['j'], name)], d[key]
        assert abs(got - want) <= 1e-9 * max(1, abs(want)), (d['j'], name, got, want)
print("ch --packing RUN.h5: the run's container and parameters; C_H and COV of j = 1..3 equal the run's metrics")
EOF
    run "$S" ch --packing "$h5" --cube --json
    expect_rc 0 "ch --packing RUN.h5 --cube"
    grep -q '"region": "cube in cylinder"' "$T/out" || fail "--cube on a run file: not the cube in the run's cylinder"
    if [ "${SUFFSIM_NO_VALGRIND:-0}" != 1 ] && command -v valgrind >/dev/null; then
        valgrind -q --error-exitcode=99 --leak-check=full --errors-for-leak-kinds=definite,indirect \
            "$S" ch --packing "$h5" --json > vg.out 2> vg.err ||
            fail "valgrind on ch --packing RUN.h5: $(head -c 1500 vg.err)"
        ! grep -q "==[0-9]*==" vg.err || fail "valgrind on ch --packing RUN.h5 reports: $(head -c 1500 vg.err)"
    fi
    # a run file without its result file: the spheres' box, as a lone dump's
    cp "$h5" lone.h5
    run "$S" ch --packing lone.h5 --json
    expect_rc 0 "ch --packing lone.h5"
    grep -q '"region_source": "box"' "$T/out" || fail "a run file without its result file: not its box"
fi
# an MFBA run's periodic dump: its box is the container; the run's section
# parameters give the run's own C_H and COV per division
cat > mf.yaml <<YAML
study: ch-mfba
type: mfba
psd:
  file: $SRC/jobs/soils/psd2.yaml
  truncate: {below: 4.0, rule: lump}
mfba: {box_dmax: 3}
measure:
  sections: {spacing_dmax: 0.5, px_per_dmax: 10, max_div: 3}
output: {dump: liggghts}
YAML
run "$S" run mf.yaml -j 1 --progress off --db m/s.db --results m
expect_rc 0 "the MFBA packing with a dump"
mdump=$(ls m/ch-mfba/*.dump 2>/dev/null | head -1)
if [ -z "$mdump" ]; then
    fail "the MFBA run wrote no dump"
else
    run "$S" ch --packing "$mdump" --json
    expect_rc 0 "ch --packing MFBA.dump"
    cp "$T/out" mfba.json
    sqlite3 -readonly m/s.db "SELECT name, value FROM metrics WHERE name LIKE 'ch.j%'" > mfba_ch.txt
    $PY - <<'EOF' || fail "ch --packing MFBA.dump does not reproduce the run's C_H"
import json
r = json.load(open('mfba.json'))
assert r['region_source'] == 'box' and all(r['periodic']) and r['d_max_source'] == 'run', r
m = dict((l.split('|')[0], float(l.split('|')[1])) for l in open('mfba_ch.txt') if l.strip())
assert len(m) == 6 and len(r['divisions']) == 3, (m, r['divisions'])
for d in r['divisions']:
    for key, name in (('mean_ch_percent', 'mean'), ('cov_ch_percent', 'cov')):
        want, got = m['ch.j%d.%s' % (d['j'], name)], d[key]
        assert abs(got - want) <= 1e-9 * max(1, abs(want)), (d['j'], name, got, want)
print("ch --packing MFBA.dump: C_H and COV of j = 1..3 equal the run's metrics")
EOF
    # the MFBA run file: a run file records no box, so its periodic cube comes
    # from RUN.result's mfba.box_side: the run's C_H again
    run "$S" ch --packing "${mdump%.dump}.h5" --json
    expect_rc 0 "ch --packing MFBA.h5"
    cp "$T/out" mfba_h5.json
    $PY - <<'EOF' || fail "ch --packing MFBA.h5 does not reproduce the run's C_H"
import json
h, r = json.load(open('mfba_h5.json')), json.load(open('mfba.json'))
assert h['region_source'] == 'box' and all(h['periodic']) and h['d_max_source'] == 'run', h
assert h['box_mm'][0][0] == 0 and abs(h['box_mm'][0][1] - r['box_mm'][0][1]) < 1e-6, (h['box_mm'], r['box_mm'])
assert h['grid'] == r['grid'] and h['spheres'] == r['spheres'], (h['grid'], r['grid'])
m = dict((l.split('|')[0], float(l.split('|')[1])) for l in open('mfba_ch.txt') if l.strip())
assert len(h['divisions']) == 3, h['divisions']
for d in h['divisions']:
    for key, name in (('mean_ch_percent', 'mean'), ('cov_ch_percent', 'cov')):
        want, got = m['ch.j%d.%s' % (d['j'], name)], d[key]
        assert abs(got - want) <= 1e-9 * max(1, abs(want)), (d['j'], name, got, want)
print("ch --packing MFBA.h5: C_H and COV of j = 1..3 equal the run's metrics")
EOF
fi
finish
