# Acceptance 5: `suffsim query --json` on the documented views returns what
# docs/database.md says; writes through `query` are refused.
. "$(dirname "$0")/common.sh"
cat > job.yaml <<'YAML'
study: views
type: synthetic
synthetic: {duration: 0.01, crash_rate: 0.25}
sweep:
  parameters:
    synthetic.a: [1, 2]
    seed: [1, 2, 3, 4, 5, 6]
YAML
"$S" run job.yaml -j 2 --progress off >/dev/null 2>&1
failed=$(q "SELECT count(*) FROM runs WHERE status = 'failed'")
[ "$failed" -ge 1 ] || fail "expected a crashed run in this study"
"$S" query --json "SELECT * FROM study_status ORDER BY status" >ss.json || fail "study_status"
"$S" query --json "SELECT * FROM run_summary" >rs.json || fail "run_summary"
"$S" query --json "SELECT * FROM latest_metrics" >lm.json || fail "latest_metrics"
"$S" query --json "SELECT * FROM cell_stats WHERE name = 'abc'" >cs.json || fail "cell_stats"
"$S" query --json "SELECT * FROM sft_curve" >sft.json || fail "sft_curve"
"$S" query --csv "SELECT id, status FROM runs ORDER BY id" >runs.csv || fail "csv"
$PY - "$failed" <<'PY' || fail "views do not say what docs/database.md says"
import json, sys
failed = int(sys.argv[1])
ss = json.load(open('ss.json'))
assert set(ss[0]) == {'study', 'status', 'runs', 'wall_s', 'cpu_s'}, ss[0]
assert sum(r['runs'] for r in ss) == 12
assert {r['status']: r['runs'] for r in ss}.get('failed') == failed
rs = json.load(open('rs.json'))
assert len(rs) == 12
need = {'id', 'study', 'job_type', 'status', 'seed', 'cell', 'version', 'git_commit', 'host',
        'attempts', 'start_time', 'end_time', 'wall_s', 'cpu_s', 'particles', 'steps', 'h5_path',
        'first_error'}
assert need <= set(rs[0]), set(rs[0]) ^ need
assert all('signal 11' in r['first_error'] and '\n' not in r['first_error'] for r in rs if r['status'] == 'failed')
lm = json.load(open('lm.json'))
assert {'study', 'cell', 'seed', 'run_id', 'name', 'value', 'unit', 'version', 'git_commit', 'end_time'} <= set(lm[0])
assert len({r['run_id'] for r in lm}) == 12 - failed
cs = json.load(open('cs.json'))
# abc = a*b + c with b = c = 0: every run of a cell has 0, so sd = 0 and cov is null (mean 0)
assert len(cs) == 2 and all(r['mean'] == 0 and r['cov'] is None for r in cs), cs
assert {r['n'] for r in cs} <= set(range(1, 7)) and sum(r['n'] for r in cs) == 12 - failed
assert json.load(open('sft.json')) == []
PY
expect_eq "$(wc -l < runs.csv)" 13 "csv lines (header + 12)"
# Writes are refused, whatever the statement.
before=$(q "SELECT count(*) FROM runs")
for sql in "DELETE FROM runs" "UPDATE runs SET status = 'done'" "DROP TABLE metrics" \
           "INSERT INTO studies(name, job_text, job_hash, created, updated) VALUES ('x','','','','')" \
           "CREATE TABLE t(x)" "PRAGMA user_version = 7" "SELECT 1; DELETE FROM runs"; do
    "$S" query "$sql" >out.txt 2>err.txt
    expect_eq "$?" 2 "exit status of '$sql'"
    grep -qi "refused\|one statement\|readonly\|read-only" err.txt || { cat err.txt; fail "'$sql': no clear refusal"; }
done
expect_eq "$(q "SELECT count(*) FROM runs")" "$before" "runs after refused writes"
"$S" query "SELEC nonsense" >/dev/null 2>err.txt
expect_eq "$?" 2 "exit status of SQL that does not compile"
grep -q "syntax error" err.txt || { cat err.txt; fail "no message for bad SQL"; }
expect_eq "$(q "PRAGMA user_version")" 5 "schema version"
# cell_stats.cov is in %, like every other COV (schema version 2): 100 sd / |mean|
"$S" query --json "SELECT * FROM cell_stats WHERE name = 'mean'" >cm.json || fail "cell_stats mean"
$PY <<'PY' || fail "cell_stats.cov is not 100 sd / |mean|"
import json
rows = [r for r in json.load(open('cm.json')) if r['n'] > 1]
assert rows, rows
for r in rows:
    assert abs(r['cov'] - 100 * r['sd'] / abs(r['mean'])) <= 1e-9 * r['cov'], r
PY
# A database of version 1 (an archive's study.db, say): read-only, it is read
# with this version's views (cov in %) and left as it was; `suffsim run`
# migrates it.
cp results/suffsim.db v1.db
$PY - v1.db <<'PY' || fail "making a version-1 database"
import sqlite3, sys
db = sqlite3.connect(sys.argv[1])
db.executescript("""
DROP VIEW csd_summary; DROP VIEW ch_summary; DROP VIEW cell_stats;
CREATE VIEW cell_stats AS SELECT r.study, r.cell, m.name, m.unit, count(*) AS n, avg(m.value) AS mean,
  CASE WHEN count(*) > 1 THEN sqrt(max(0.0, (sum(m.value * m.value) - sum(m.value) * sum(m.value) / count(*)) / (count(*) - 1))) END AS sd,
  CASE WHEN count(*) > 1 AND avg(m.value) <> 0 THEN sqrt(max(0.0, (sum(m.value * m.value) - sum(m.value) * sum(m.value) / count(*)) / (count(*) - 1))) / abs(avg(m.value)) END AS cov,
  min(m.value) AS min, max(m.value) AS max FROM runs r JOIN metrics m ON m.run_id = r.id WHERE r.status = 'done' GROUP BY r.study, r.cell, m.name;
CREATE VIEW ch_summary AS SELECT * FROM cell_stats WHERE name = 'ch' OR name LIKE 'ch.%' OR name LIKE 'ch_%';
PRAGMA user_version = 1;""")
db.commit()
PY
expect_eq "$(DB=v1.db q "PRAGMA user_version")" 1 "version-1 schema version"
expect_eq "$(DB=v1.db q "SELECT round(cov, 9) FROM cell_stats WHERE name = 'mean' ORDER BY cov LIMIT 1")" \
          "$(q "SELECT round(cov, 9) FROM cell_stats WHERE name = 'mean' ORDER BY cov LIMIT 1")" "version-1 cell_stats.cov"
"$S" query --db v1.db --csv "SELECT count(*) FROM ch_summary" >/dev/null || fail "version-1 ch_summary"
# ... and version 5's csd_summary (a TEMP view over the TEMP cell_stats)
expect_eq "$(DB=v1.db q "SELECT count(*) FROM csd_summary")" 0 "version-1 csd_summary"
# ... and with version 4's interval (its TEMP views replaced by version 3's)
expect_eq "$(DB=v1.db q "SELECT round(ci95_hi - ci95_lo, 9) FROM cell_stats WHERE name = 'mean' ORDER BY cov LIMIT 1")" \
          "$(q "SELECT round(2 * ci95, 9) FROM cell_stats WHERE name = 'mean' ORDER BY cov LIMIT 1")" "version-1 cell_stats.ci95"
expect_eq "$(DB=v1.db q "PRAGMA user_version")" 1 "a read-only open changed the file"
"$S" run job.yaml -j 2 --db v1.db --progress off >/dev/null 2>&1
expect_eq "$(DB=v1.db q "PRAGMA user_version")" 5 "migrated schema version"
expect_eq "$(DB=v1.db q "SELECT count(*) FROM csd_summary")" 0 "csd_summary after the migration"
# A database of version 2 (runs.status without 'invalid'): `suffsim run`
# rebuilds the runs table and keeps every run, metric and cell; then an
# invalid run can be recorded.
cp results/suffsim.db v2.db
$PY - v2.db <<'PY' || fail "making a version-2 database"
import sqlite3, sys
db = sqlite3.connect(sys.argv[1])
sql = db.execute("SELECT sql FROM sqlite_master WHERE name = 'runs'").fetchone()[0]
assert ",'invalid'" in sql, sql
db.executescript("PRAGMA foreign_keys = OFF; PRAGMA legacy_alter_table = ON; DROP VIEW csd_summary;"
                 + sql.replace("runs", "runs_v2", 1).replace(",'invalid'", "") + ";"
                 "INSERT INTO runs_v2 SELECT * FROM runs; DROP TABLE runs;"
                 "ALTER TABLE runs_v2 RENAME TO runs;"
                 "CREATE INDEX runs_study_status ON runs(study, status);"
                 "CREATE INDEX runs_cell ON runs(study, cell); PRAGMA user_version = 2;")
db.commit()
try:
    db.execute("UPDATE runs SET status = 'invalid' WHERE rowid = (SELECT min(rowid) FROM runs)")
    sys.exit("a version-2 runs table took the status invalid")
except sqlite3.IntegrityError:
    pass
PY
counts="SELECT (SELECT count(*) FROM runs) || ' ' || (SELECT count(*) FROM metrics) || ' ' || (SELECT count(*) FROM cells) || ' ' || (SELECT count(*) FROM runs WHERE status = 'failed')"
before=$(DB=v2.db q "$counts")
expect_eq "$(DB=v2.db q "PRAGMA user_version")" 2 "version-2 schema version"
"$S" status --db v2.db >/dev/null || fail "status of a version-2 database"
cat > inv.yaml <<'YAML'
study: views-invalid
type: synthetic
synthetic: {duration: 0, invalid_rate: 1}
YAML
"$S" run inv.yaml --db v2.db --progress off >/dev/null 2>&1
expect_eq "$?" 1 "exit status of an invalid run"
expect_eq "$(DB=v2.db q "PRAGMA user_version")" 5 "migrated schema version (2 to 5)"
expect_eq "$(DB=v2.db q "SELECT count(*) FROM runs WHERE study = 'views-invalid' AND status = 'invalid'")" 1 \
          "the invalid run in a migrated database"
expect_eq "$(DB=v2.db q "$counts")" "$(echo "$before" | awk '{print $1 + 1, $2, $3, $4}')" \
          "runs, metrics, cells and failed runs kept by the migration"
expect_eq "$(sqlite3 -readonly v2.db "PRAGMA foreign_key_check")" "" "dangling rows after the migration"
expect_eq "$(sqlite3 -readonly v2.db "PRAGMA integrity_check")" "ok" "integrity after the migration"
"$S" query --db v2.db --csv "SELECT count(*) FROM cell_stats" >/dev/null || fail "the views after the migration"
echo ok
