#!/usr/bin/env bash
# Issue 16, item 7 and the report's slips:
#  - an SFT run's runs.particles is its final packing's (the last step's),
#    not the sum over the steps;
#  - the C_H charts have no point for j = 1 (one sub-image: trivially 100 %);
#  - runs of an earlier version of the job file that failed are listed apart
#    ("Runs of earlier versions"), not in the Runs table, and a failed run
#    shows no particle count.
. "$SUFFSIM_SOURCE_DIR/tests/cli/lib.sh"
db="$T/db/s.db"
cat >"$T/sft.yaml" <<YAML
study: sft-counts
type: sft
psd:
  file: $SRC/jobs/soils/psd2.yaml
  mass_scale: 0.05
  truncate: {below: 4.0, rule: lump}
container: {diameter_dmax: 3}
measure:
  sections: {spacing_dmax: 0.5, px_per_dmax: 10, max_div: 3}
YAML
run "$S" run "$T/sft.yaml" --db "$db" --results "$T/res" -j 2 --progress off
expect_rc 0 "the SFT"
run "$S" query --db "$db" --csv "SELECT r.particles, (SELECT c.value FROM cells c WHERE c.run_id = r.id AND c.tbl = 'sft_steps' AND c.col = 'particles' ORDER BY c.row DESC LIMIT 1) AS last, (SELECT sum(c.value) FROM cells c WHERE c.run_id = r.id AND c.tbl = 'sft_steps' AND c.col = 'particles') AS total FROM runs r WHERE r.study = 'sft-counts'"
/usr/bin/env python3 - "$T/out" <<'PY' || fail "runs.particles is not the last step's: $(cat "$T/out")"
import sys
n, last, total = (float(x) for x in open(sys.argv[1]).read().splitlines()[1].split(','))
assert n == last and total > last, (n, last, total)
PY
run "$S" report sft-counts --db "$db" -o "$T/rep1"
expect_rc 0 "report of the SFT"
# max_div 3: j = 2 and 3, one point each (the run is the only series)
n=$(grep -o '<circle' "$T"/rep1/fig*-ch-rev.svg | wc -l)
[ "$n" -eq 2 ] || fail "ch-rev: expected the points of j = 2, 3 only, found $n"
n=$(grep -o '<circle' "$T"/rep1/fig*-ch-cov.svg | wc -l)
[ "$n" -eq 2 ] || fail "ch-cov: expected the points of j = 2, 3 only, found $n"

# An earlier version of a job whose runs partly failed (crashes), then the
# job changed: its failed runs are apart, its done runs stay.
cat >"$T/v1.yaml" <<'YAML'
study: versions
type: synthetic
synthetic: {duration: 0.01, crash_rate: 0.4}
sweep:
  parameters:
    seed: [1, 2, 3, 4, 5, 6, 7, 8]
YAML
run "$S" run "$T/v1.yaml" --db "$db" --results "$T/res" -j 2 --progress off
nfail=$("$S" query --db "$db" --csv "SELECT count(*) FROM runs WHERE study = 'versions' AND status = 'failed'" | sed -n 2p)
[ "$nfail" -ge 1 ] || fail "the first version should have crashed runs"
sed 's/crash_rate: 0.4/crash_rate: 0, a: 3/' "$T/v1.yaml" >"$T/v2.yaml"
run "$S" run "$T/v2.yaml" --db "$db" --results "$T/res" -j 2 --progress off
expect_rc 0 "the second version"
run "$S" query --db "$db" --csv "SELECT count(*) FROM runs WHERE study = 'versions' AND idx IS NULL"
grep -qx 8 <(sed -n 2p "$T/out") || fail "the 8 runs of the first version should have no idx: $(cat "$T/out")"
run "$S" report versions --db "$db" -o "$T/rep2"
expect_rc 0 "report of two versions"
html="$T/rep2/index.html"
grep -q "Runs of earlier versions of the job file" "$html" || fail "no section for the earlier version's runs"
/usr/bin/env python3 - "$html" "$db" "$nfail" <<'PY' || fail "the earlier version's failed runs are not apart"
import re, sqlite3, sys
html, db, nfail = open(sys.argv[1]).read(), sqlite3.connect(sys.argv[2]), int(sys.argv[3])
failed = [r[0] for r in db.execute("SELECT id FROM runs WHERE study = 'versions' AND status = 'failed'")]
assert len(failed) == nfail
runs = html.split('<h2>Runs</h2>')[1].split('<h2>')[0]
old = html.split('<h2>Runs of earlier versions of the job file</h2>')[1].split('<h2>')[0]
for rid in failed:
    assert rid in old and rid not in runs, rid
assert old.count('<tr>') == nfail + 1, old.count('<tr>')
# the Runs table: 8 new runs and the first version's done ones, none failed
assert runs.count('<tr>') == 1 + 8 + (8 - nfail), runs.count('<tr>')
assert 'class="failed"' not in runs
PY
finish
