# Self-describing HDF5 run files (issue 16): real runs (a synthetic job with
# frames, velocities, contacts and a 1-D series; a tiny pour with sections
# and an n x 2 series) opened with /usr/bin/python3 + h5py, no suffsim code:
# every attribute is a str (variable-length UTF-8; only the frames' numeric
# `time` is a number), every dataset has a known `units` attribute, and every
# n x 2 series has `columns` ["time", <name>] with one unit per column.  The
# files still pass suffsim's own reader (`suffsim archive` checks each).
. "$(dirname "$0")/../cli/lib.sh"
cd "$T"
PY=/usr/bin/python3
$PY -c "import h5py" 2>/dev/null || { echo "SKIP: /usr/bin/python3 has no h5py"; exit 77; }
cat > synthetic.yaml <<'YAML'
study: h5-synthetic
type: synthetic
synthetic: {duration: 0, particles: 30, frames: 3}
YAML
cat > pa.yaml <<YAML
study: h5-pa
type: pa
psd:
  file: $SRC/jobs/soils/psd2.yaml
  mass_scale: 0.05
  truncate: {below: 4.0, rule: lump}
container: {diameter_dmax: 3}
compaction: {stress: 0}
measure:
  sections: {spacing_dmax: 0.5, px_per_dmax: 10, max_div: 3}
YAML
for j in synthetic pa; do
    run "$S" run $j.yaml -j 1 --progress off --db r/s.db --results r
    expect_rc 0 "suffsim run $j.yaml"
done
files=$(sqlite3 -readonly r/s.db "SELECT h5_path FROM runs WHERE h5_path IS NOT NULL ORDER BY study")
[ "$(echo "$files" | grep -c '\.h5$')" = 2 ] || fail "expected two run files, found: $files"
$PY - $files <<'EOF' || fail "the run files are not self-describing (above)"
import sys, h5py, numpy as np
bad = []
seen = {'series2': 0, 'series1': 0, 'sections': 0, 'frames': 0}
for path in sys.argv[1:]:
    f = h5py.File(path, 'r')
    def check_attrs(name, obj):
        for k, v in obj.attrs.items():
            if name.startswith('frames/') and isinstance(obj, h5py.Group) and k == 'time':
                if not isinstance(v, (float, np.floating)):
                    bad.append(f'{path}:{name}@time is {type(v).__name__}, not a number')
                continue
            items = list(v) if isinstance(v, np.ndarray) else [v]
            for x in items:
                if not isinstance(x, str):
                    bad.append(f'{path}:/{name}@{k} is {type(x).__name__} ({x!r:.40}), not str')
    check_attrs('', f)
    for k in ('run_id', 'study', 'parameters', 'suffsim_version', 'suffsim_git_commit'):
        if k not in f.attrs:
            bad.append(f'{path}: root attribute {k} missing')
    def visit(name, obj):
        check_attrs(name, obj)
        if not isinstance(obj, h5py.Dataset):
            return
        u = obj.attrs.get('units')
        if u is None:
            bad.append(f'{path}:/{name} has no units')
            return
        units = list(u) if isinstance(u, np.ndarray) else [u]
        if any(x in ('', 'unknown') for x in units):
            bad.append(f'{path}:/{name} units {units}')
        if name.startswith('series/'):
            if obj.ndim == 2 and obj.shape[1] == 2:
                seen['series2'] += 1
                cols = list(obj.attrs.get('columns', []))
                series = name.split('/')[-1]
                if cols != ['time', series]:
                    bad.append(f'{path}:/{name} columns {cols}, expected ["time", "{series}"]')
                if len(units) != 2 or units[0] != 's':
                    bad.append(f'{path}:/{name} units {units}: one per column, time in s')
            else:
                seen['series1'] += 1
        if name.startswith('sections/'):
            seen['sections'] += 1
        if name.startswith('frames/'):
            seen['frames'] += 1
            want = {'position': 'm', 'radius': 'm', 'velocity': 'm/s', 'fraction': '1', 'contacts': '1'}
            if units != [want[name.split('/')[-1]]]:
                bad.append(f'{path}:/{name} units {units}')
    f.visititems(visit)
for k, n in seen.items():
    if n == 0:
        bad.append(f'no {k} dataset was looked at')
for b in bad:
    print(b)
print('checked: %s' % seen)
sys.exit(1 if bad else 0)
EOF
# suffsim's own reader (h5check.c) takes the variable-length strings
run "$S" archive h5-pa -o pa.tar.gz --db r/s.db --results r
expect_rc 0 "suffsim archive of the new files"
run "$S" replay pa.tar.gz --into replay -j 1
expect_rc 0 "suffsim replay of the new files"
finish
