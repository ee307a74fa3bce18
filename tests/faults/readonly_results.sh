# A read-only results directory (a tmpfs remounted read-only: root ignores
# permission bits).  With the database inside it, `suffsim run` refuses with
# a message naming the directory or database and changes nothing; with the
# database elsewhere, the runs that cannot write their files are not
# recorded done and nothing half-written is left or referenced.
. "$(dirname "$0")/common.sh"
small_fs "$T/ro" 8m
cat > job.yaml <<'YAML'
study: ro
type: synthetic
synthetic: {duration: 0, particles: 20, frames: 1}
sweep: {parameters: {seed: [1, 2, 3]}}
YAML
R=$T/ro/results
"$S" run job.yaml -j 2 --progress off --results "$R" --db "$R/suffsim.db" >/dev/null 2>&1 || fail "first run failed"
sqlite3 "$R/suffsim.db" "PRAGMA wal_checkpoint(TRUNCATE)" >/dev/null
cat > job.yaml <<'YAML'
study: ro
type: synthetic
synthetic: {duration: 0, particles: 20, frames: 1}
sweep: {parameters: {seed: [1, 2, 3, 4, 5, 6]}}
YAML
mount -o remount,ro "$T/ro" || { echo "SKIP: cannot remount the tmpfs read-only"; exit 77; }
snapshot() { (cd "$T/ro" && find . -type f -print0 | sort -z | xargs -0 md5sum); }
before=$(snapshot)
# 1. database and results both on the read-only file system
run "$S" run job.yaml -j 2 --progress off --results "$R" --db "$R/suffsim.db"
[ "$rc" -ne 0 ] || fail "run into a read-only results directory exited 0"
not_crashed "run, read-only results and database"
grep -q "$R" "$T/err" || fail "the message does not name the read-only place: $(head -c 400 "$T/err")"
grep -qi 'read-only\|readonly\|permission' "$T/err" || fail "the message does not say read-only: $(head -c 400 "$T/err")"
[ "$before" = "$(snapshot)" ] || fail "files on the read-only file system changed"
# 2. the database elsewhere (writable), the results directory read-only
mkdir db && cp "$R/suffsim.db" db/suffsim.db
run "$S" run job.yaml -j 2 --progress off --results "$R" --db db/suffsim.db
[ "$rc" -ne 0 ] || fail "run with read-only results exited 0"
not_crashed "run, read-only results"
grep -q "$R" "$T/err" || fail "no message names the results directory: $(head -c 400 "$T/err")"
new_done=$(sqlite3 -readonly db/suffsim.db "SELECT count(*) FROM runs WHERE status = 'done'")
[ "$new_done" = 3 ] || fail "$new_done runs done; only the 3 of the first run can be"
db_consistent db/suffsim.db "$R"
[ "$before" = "$(snapshot)" ] || fail "files on the read-only file system changed"
finish
