#!/usr/bin/env bash
# Frames while the engine runs (output.frame_every) and the LIGGGHTS-style
# text dump (output.dump: liggghts): a tiny pour writes a frame every 0.05 s
# of simulated time and the final packing, to the HDF5 file and to
# <id>.dump with the same particles; the dump reads back with
# `suffsim ch --packing`; without the output block only the final frame is
# written and there is no dump.
. "$SUFFSIM_SOURCE_DIR/tests/cli/lib.sh"
sed "s|../../../jobs/soils|$SRC/jobs/soils|" "$SRC/tests/data/jobs/pa-tiny.yaml" > "$T/pa.yaml"
cp "$T/pa.yaml" "$T/plain.yaml"
sed -i 's/^study: pa-tiny/study: pa-plain/' "$T/plain.yaml"
printf 'output: {frame_every: 0.05, dump: liggghts}\n' >> "$T/pa.yaml"
db="$T/s.db"
for j in pa plain; do
    run "$S" run "$T/$j.yaml" --db "$db" --results "$T/results" --progress off
    expect_rc 0 "run $j"
done
dump=$(ls "$T"/results/pa-tiny/*.dump 2>/dev/null)
[ -n "$dump" ] || fail "no dump file: $(ls "$T"/results/pa-tiny)"
h5=$(ls "$T"/results/pa-tiny/*.h5)
[ -z "$(ls "$T"/results/pa-plain/*.dump 2>/dev/null)" ] || fail "a dump without output.dump"
[ -z "$(find "$T/results" -name '*.tmp.*')" ] || fail "temporary files left"
steps=$(sqlite3 -readonly "$db" "SELECT steps FROM runs WHERE study = 'pa-tiny'")
if /usr/bin/python3 -c 'import h5py, numpy' 2>/dev/null; then
    /usr/bin/python3 - "$h5" "$dump" "$steps" "$(ls "$T"/results/pa-plain/*.h5)" <<'PY' || fail "frames and dump"
import sys, h5py, numpy as np
h5, dump, steps, plain = sys.argv[1], sys.argv[2], int(sys.argv[3]), sys.argv[4]
f = h5py.File(h5, 'r')
names = sorted(f['frames'])
# the dump's snapshots
snaps, lines = [], open(dump).read().split('\n')
i = 0
while i < len(lines):
    if lines[i] == 'ITEM: TIMESTEP':
        step = int(lines[i + 1]); n = int(lines[i + 3])
        assert lines[i + 4].startswith('ITEM: BOX BOUNDS ff ff ff'), lines[i + 4]
        assert lines[i + 8] == 'ITEM: ATOMS id type x y z vx vy vz radius', lines[i + 8]
        rows = np.array([[float(v) for v in l.split()] for l in lines[i + 9:i + 9 + n]])
        snaps.append((step, rows)); i += 9 + n
    else:
        i += 1
assert len(names) == len(snaps) >= 5, (len(names), len(snaps))
st = [s for s, _ in snaps]
assert st == sorted(st) and len(set(st)) == len(st) and st[-1] == steps, (st, steps)
times = [f['frames'][k].attrs['time'] for k in names]
assert all(b > a for a, b in zip(times, times[1:])), times
# an engine frame every 0.05 s: equal step intervals, dt * interval = 0.05 s to half a step
d = np.diff(st[:-1])
assert (d == d[0]).all(), d
dt = (times[1] - times[0]) / d[0]
assert abs(d[0] * dt - 0.05) <= 0.5 * dt, (d[0], dt)
for k, (step, rows) in zip(names, snaps):
    g = f['frames'][k]
    pos, rad = g['position'][:], g['radius'][:]
    assert rows.shape == (len(rad), 9), rows.shape
    assert np.allclose(rows[:, 2:5], pos, rtol=1e-9, atol=1e-12), k
    assert np.allclose(rows[:, 8], rad, rtol=1e-9), k
    assert (rows[:, 1] == g['fraction'][:] + 1).all(), k
    ids = rows[:, 0].astype(int)
    assert sorted(ids) == list(range(1, len(rad) + 1)), k
    if 'velocity' in g:
        assert np.allclose(rows[:, 5:8], g['velocity'][:], rtol=1e-9, atol=1e-12), k
# the pour without output block: the final packing only, identical to the last frame
p = h5py.File(plain, 'r')
assert sorted(p['frames']) == ['000000'], sorted(p['frames'])
assert np.array_equal(p['frames/000000/position'][:], f['frames'][names[-1]]['position'][:])
print('frames', len(names), 'interval', d[0], 'steps of', dt)
PY
fi
run "$S" ch --packing "$dump" --json
expect_rc 0 "suffsim ch --packing on the dump"
n_last=$(awk '/ITEM: NUMBER OF ATOMS/{getline; n=$1} END{print n}' "$dump")
grep -q "\"spheres\": $n_last," "$T/out" || fail "ch read $(grep spheres "$T/out") of the dump's $n_last"
finish
