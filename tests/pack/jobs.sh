#!/usr/bin/env bash
# The packing job types through `suffsim run`: tiny pa, sft and mfba jobs and
# the lattice job each land in the database with a `porosity` metric; every
# job file in jobs/ validates and plans.
. "$SUFFSIM_SOURCE_DIR/tests/cli/lib.sh"
for f in "$SRC"/jobs/*.yaml "$SRC"/jobs/examples/*.yaml; do
    run "$S" validate "$f"
    expect_rc 0 "validate $f"
    run "$S" run "$f" --dry-run
    expect_rc 0 "dry-run $f"
done
db="$T/s.db"
for j in "$SRC"/tests/data/jobs/pa-tiny.yaml "$SRC"/tests/data/jobs/sft-tiny.yaml \
         "$SRC"/tests/data/jobs/mfba-tiny.yaml "$SRC"/tests/data/jobs/st-tiny.yaml \
         "$SRC"/jobs/lattice-ch.yaml; do
    run "$S" run "$j" --db "$db" --results "$T/results" -j 2 --progress off
    expect_rc 0 "run $j"
done
run "$S" query --db "$db" --csv "SELECT r.study, count(*) FROM runs r JOIN metrics m ON m.run_id = r.id WHERE m.name = 'porosity' AND r.status = 'done' GROUP BY r.study ORDER BY r.study"
expect_rc 0 "query porosity"
for st in lattice-ch mfba-tiny pa-tiny sft-tiny st-tiny; do
    grep -q "^$st," "$T/out" || fail "$st recorded no porosity: $(cat "$T/out")"
done
grep -q '^lattice-ch,3$' "$T/out" || fail "lattice-ch: expected 3 runs with porosity"
# The simple-cubic lattice: porosity 1 - pi/6 = 0.47640 exactly.
run "$S" query --db "$db" --csv "SELECT m.value FROM metrics m JOIN metrics k ON k.run_id = m.run_id WHERE m.name = 'porosity' AND k.name = 'porosity_exact' AND abs(k.value - 0.4764012244017) < 1e-12"
/usr/bin/env python3 - "$T/out" <<'PY' || fail "simple-cubic porosity"
import math, sys
v = float(open(sys.argv[1]).read().split()[1])
assert abs(v - (1 - math.pi / 6)) < 1e-12, v
PY
# The SFT recorded its steps and the separation point.
run "$S" query --db "$db" --csv "SELECT step, fractions, height FROM sft_curve WHERE study = 'sft-tiny' ORDER BY step"
[ "$(grep -c '^[0-9]' "$T/out")" -eq 3 ] || fail "sft-tiny: expected 3 SFT steps: $(cat "$T/out")"
# The ST case recorded each layer's surface C_H, their COV and the soil's
# fractions (9: assessed before the truncation to F1..F5).
run "$S" query --db "$db" --csv "SELECT c.row, c.value FROM cells c JOIN runs r ON r.id = c.run_id WHERE r.study = 'st-tiny' AND c.tbl = 'st_layers' AND c.col = 'z_top' ORDER BY c.row"
[ "$(grep -c '^[0-9]' "$T/out")" -eq 2 ] || fail "st-tiny: expected 2 layers: $(cat "$T/out")"
run "$S" query --db "$db" --csv "SELECT count(*) FROM cells c JOIN runs r ON r.id = c.run_id WHERE r.study = 'st-tiny' AND c.tbl = 'st_fractions' AND c.col = 'predicted_suffusive'"
grep -q '^9$' "$T/out" || fail "st-tiny: expected 9 fractions: $(cat "$T/out")"
run "$S" query --db "$db" --csv "SELECT count(*) FROM metrics m JOIN runs r ON r.id = m.run_id WHERE r.study = 'st-tiny' AND m.name IN ('st.ch_cov_simulated', 'st.porosity_simulated', 'st.porosity_measured', 'st.layers', 'packing_model.verdict')"
grep -q '^5$' "$T/out" || fail "st-tiny: st metrics missing: $(cat "$T/out")"
# The pour wrote its particles and plate history to the HDF5 file.
h5=$(ls "$T"/results/pa-tiny/*.h5 | head -1)
if command -v h5dump >/dev/null 2>&1; then
    h5dump -n "$h5" | grep -q "/series/plate_force" || fail "no plate history in $h5"
    h5dump -n "$h5" | grep -q "/frames/000000/position" || fail "no frame in $h5"
fi
# The section images are in the run's HDF5 file: as many as the `sections`
# metric, at the heights and with the solid fractions of table ch_sections.
# The simple-cubic lattice's sections through the sphere centres (every
# tenth, z = (k + 0.5) d) hold 100 discs of the sphere's diameter.
if /usr/bin/python3 -c 'import h5py, numpy' 2>/dev/null; then
    /usr/bin/python3 - "$db" "$T/results" <<'PY' || fail "section images in the HDF5 file"
import sqlite3, sys, json, h5py, numpy as np
db = sqlite3.connect(sys.argv[1])
runs = db.execute("SELECT id, h5_path, params FROM runs WHERE study = 'lattice-ch'").fetchall()
assert len(runs) == 3, runs
for rid, h5, params in runs:
    kind = json.loads(params)['lattice']['kind']
    n = db.execute("SELECT value FROM metrics WHERE run_id = ? AND name = 'sections'", (rid,)).fetchone()[0]
    cells = {}
    for row, col, v in db.execute("SELECT row, col, value FROM cells WHERE run_id = ? AND tbl = 'ch_sections' "
                                  "AND col IN ('section', 'solid_fraction', 'division')", (rid,)):
        cells.setdefault(row, {})[col] = v
    first = sorted((c['section'], c['solid_fraction']) for c in cells.values() if c['division'] == 1)
    f = h5py.File(h5, 'r')
    names = sorted(k for k in f['sections'] if k != 'z')
    assert len(names) == int(n) == len(first), (kind, len(names), n, len(first))
    z = f['sections/z'][:]
    for k, name in enumerate(names):
        img = f['sections'][name][:]
        assert img.dtype == np.uint8 and set(np.unique(img)) <= {0, 1}, (kind, name)
        zc, sf = first[k]
        assert abs(z[k] - zc) < 1e-12, (kind, k, z[k], zc)
        assert abs(img.mean() - sf) < 1e-12, (kind, k, img.mean(), sf)
    if kind == 'sc':
        assert names == ['%04d' % k for k in range(100)], names[:3]
        mid = f['sections']['0005'][:]  # z = 0.55 d: near the centres of the first layer
        assert 0.70 < mid.mean() < 0.85, mid.mean()  # pi/4 = 0.785 at the centre plane (10 px per d: 0.80)
PY
fi
# Every metric and every cell of these runs, bit for bit, against
# tests/data/golden-metrics.txt (issue 15, acceptance 1): a refactor that is
# meant to change nothing changes none of them.  The file was written at commit
# fd22bb4, before the clang-tidy fixes, and is rewritten on purpose with
# SUFFSIM_GOLDEN_WRITE=1 (say why in the commit).  The engine is bit-identical
# for any thread count on one machine; libm picks its code by CPU (the FMA
# variants of exp, pow, ...), so on a machine whose libm or FMA differs from
# the file's the comparison is reported and skipped, not failed.
golden="$SRC/tests/data/golden-metrics.txt"
machine="glibc $(ldd --version 2>/dev/null | head -1 | awk '{print $NF}'), fma $(grep -qw fma /proc/cpuinfo 2>/dev/null && echo yes || echo no)"
run "$S" query --db "$db" --csv "SELECT r.study, m.name, printf('%.17e', m.value) FROM metrics m JOIN runs r ON r.id = m.run_id ORDER BY r.study, r.id, m.name"
expect_rc 0 "query the metrics"
sed 's/^/metric,/' "$T/out" > "$T/golden"
run "$S" query --db "$db" --csv "SELECT r.study, r.id, c.tbl, c.row, c.col, printf('%.17e', c.value) FROM cells c JOIN runs r ON r.id = c.run_id ORDER BY r.study, r.id, c.tbl, c.row, c.col"
expect_rc 0 "query the cells"
awk -F, 'NR > 1 { print $1 "," $3 }' "$T/out" | sort -u |
    while IFS=, read -r st tbl; do
        printf 'cells,%s,%s,%s\n' "$st" "$tbl" "$(awk -F, -v st="$st" -v t="$tbl" 'NR > 1 && $1 == st && $3 == t' "$T/out" | sha256sum | cut -c1-16)"
    done >> "$T/golden"
if [ "${SUFFSIM_GOLDEN_WRITE:-0}" = 1 ]; then
    { echo "# $machine"; grep -v '^metric,study,' "$T/golden"; } > "$golden"
    echo "wrote $golden"
fi
if [ ! -s "$golden" ]; then
    fail "no $golden (SUFFSIM_GOLDEN_WRITE=1 writes it)"
elif [ "$(head -1 "$golden")" != "# $machine" ]; then
    echo "note: $golden was recorded on '$(head -1 "$golden" | cut -c3-)', this is '$machine': bitwise comparison skipped"
elif ! diff <(tail -n +2 "$golden") <(grep -v '^metric,study,' "$T/golden") > "$T/golden.diff"; then
    fail "metrics or cells differ from tests/data/golden-metrics.txt (< recorded, > now): $(head -20 "$T/golden.diff")"
fi
finish
