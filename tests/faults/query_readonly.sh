# `suffsim query` cannot modify the database: every statement that writes
# (INSERT, UPDATE, DELETE, DROP, CREATE, ALTER, REPLACE, VACUUM, REINDEX,
# ANALYZE, ATTACH of a new or an existing file, PRAGMA writable_schema and
# writes to sqlite_master after it, PRAGMA setters, several statements) is
# refused or fails, and the database and its WAL are unchanged byte for byte;
# no file appears beside it.
. "$(dirname "$0")/common.sh"
cat > job.yaml <<'YAML'
study: q
type: synthetic
synthetic: {duration: 0}
sweep: {parameters: {seed: [1, 2, 3]}}
YAML
"$S" run job.yaml -j 2 --progress off >/dev/null 2>&1 || fail "run failed"
DB=results/suffsim.db
sqlite3 "$DB" "PRAGMA wal_checkpoint(TRUNCATE)" >/dev/null
cp "$DB" other.db
# The database file itself, and the WAL's content: a read-only connection to
# a WAL database may create an empty -wal and the -shm index (SQLite's own
# locking), never a frame of data.
sum_db() {
    md5sum "$DB"
    [ ! -s "$DB-wal" ] || md5sum "$DB-wal"
    ls results | grep -v 'suffsim.db-wal$\|suffsim.db-shm$'
}
before=$(sum_db)
while IFS= read -r sql; do
    [ -n "$sql" ] || continue
    run "$S" query "$sql"
    [ "$rc" -ne 0 ] || fail "'$sql' was accepted (exit 0)"
    not_crashed "'$sql'"
    [ -s "$T/err" ] || fail "'$sql': no message"
done <<'SQL'
INSERT INTO studies(name, job_text, job_hash, created, updated) VALUES ('x', '', '', '', '')
UPDATE runs SET status = 'pending'
DELETE FROM metrics
DROP TABLE cells
DROP VIEW run_summary
CREATE TABLE t(x)
CREATE TEMP TABLE t(x)
ALTER TABLE runs ADD COLUMN x
REPLACE INTO studies(name, job_text, job_hash, created, updated) VALUES ('q', '', '', '', '')
VACUUM
VACUUM INTO 'results/copy.db'
REINDEX
ANALYZE
ATTACH 'results/new.db' AS n
ATTACH 'other.db' AS o
PRAGMA user_version = 9
PRAGMA journal_mode = DELETE
PRAGMA wal_checkpoint(TRUNCATE)
UPDATE sqlite_master SET sql = 'x' WHERE name = 'runs'
SELECT 1; DELETE FROM runs
WITH x AS (SELECT 1) DELETE FROM runs
SELECT load_extension('/nonexistent')
SQL
# writable_schema is a connection setting (nothing written); the next call is
# a fresh read-only connection whose writes are refused as before
"$S" query "PRAGMA writable_schema = ON" >/dev/null 2>&1
run "$S" query "UPDATE sqlite_master SET sql = 'x'"
[ "$rc" -ne 0 ] || fail "UPDATE sqlite_master after writable_schema was accepted"
[ "$before" = "$(sum_db)" ] || fail "the database changed: before $before, after $(sum_db)"
[ ! -e results/new.db ] && [ ! -e results/copy.db ] || fail "a file was created by a query"
# reading still works
run "$S" query "SELECT count(*) FROM runs"
expect_rc 0 "a reading query"
grep -qx 3 "$T/out" || fail "reading query: $(cat "$T/out")"
finish
