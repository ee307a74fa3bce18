# HDF5 run files: complete when the database points to them, readable by
# h5dump and h5py with no suffsim code, with the resolved parameters and the
# version as attributes, and an XDMF file whose every data item exists.
. "$(dirname "$0")/common.sh"
cat > job.yaml <<'YAML'
study: h5
type: synthetic
synthetic: {duration: 0, particles: 40, frames: 3}
sweep: {parameters: {seed: [1, 2]}}
YAML
"$S" run job.yaml -j 2 --progress off >/dev/null 2>&1 || fail "run failed"
f=$(q "SELECT h5_path FROM runs WHERE seed = 1")
id=$(q "SELECT id FROM runs WHERE seed = 1")
expect_eq "$f" "results/h5/$id.h5" "h5_path"
h5dump -H "$f" >dump.txt || fail "h5dump cannot read $f"
grep -q 'ATTRIBUTE "parameters"' dump.txt || fail "no parameters attribute"
grep -q 'DATASET "position"' dump.txt || fail "no position dataset"
params=$(q "SELECT params FROM runs WHERE seed = 1")
$PY - "$f" "$id" "$params" "results/h5/$id.xdmf" <<'PY' || fail "h5py/XDMF check failed"
import sys, json, h5py, xml.etree.ElementTree as ET
path, rid, params, xdmf = sys.argv[1:]
f = h5py.File(path, 'r')
# variable-length UTF-8 strings: h5py gives str (issue 16)
assert f.attrs['run_id'] == rid
assert json.loads(f.attrs['parameters']) == json.loads(params)
assert isinstance(f.attrs['suffsim_version'], str) and f.attrs['suffsim_version']
frames = sorted(f['frames'])
assert frames == ['000000', '000001', '000002'], frames
for k in frames:
    g = f['frames'][k]
    assert g['position'].shape == (40, 3) and g['radius'].shape == (40,)
    assert g['fraction'].dtype.kind == 'i' and g['velocity'].shape == (40, 3)
    assert 'time' in g.attrs
assert f['series/kinetic_energy'].shape == (3,)
items = [d.text.strip() for d in ET.parse(xdmf).iter('DataItem')]
assert len(items) == 3 * 5, len(items)
for it in items:
    name, ds = it.split(':')
    assert name == rid + '.h5' and ds in f, it
PY
echo ok
