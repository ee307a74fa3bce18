# A full disk during a run: a 1 MiB tmpfs holds the results and the
# database, the study writes about 2 MiB of HDF5.  The run fails with a
# clear message and a non-zero exit; the database stays consistent and names
# only complete run files; after the disk grows, a resume completes every
# run, once.
. "$(dirname "$0")/common.sh"
small_fs "$T/small" 1m
cat > job.yaml <<'YAML'
study: full
type: synthetic
synthetic: {duration: 0, particles: 2000, frames: 2}
sweep: {parameters: {seed: [1, 2, 3, 4, 5, 6, 7, 8]}}
YAML
R=$T/small/results DB=$T/small/results/suffsim.db
run "$S" run job.yaml -j 2 --progress off --results "$R" --db "$DB"
[ "$rc" -ne 0 ] || fail "a run on a full disk exited 0"
not_crashed "run on a full disk"
grep -qi 'full\|no space' "$T/err" "$R"/full/*.log 2>/dev/null || fail "no message says the disk is full: $(head -c 600 "$T/err")"
db_consistent "$DB" "$R"
[ "$(sqlite3 -readonly "$DB" "SELECT count(*) FROM runs WHERE status = 'failed'")" = 0 ] ||
    fail "a run that could not write its files was recorded failed (not re-run): $(sqlite3 -readonly "$DB" "SELECT substr(error, 1, 200) FROM runs WHERE status = 'failed'")"
done1=$(sqlite3 -readonly "$DB" "SELECT count(*) FROM runs WHERE status = 'done'")
[ "$done1" -lt 8 ] || fail "every run done on a 1 MiB disk?"
# A second try on the still-full disk fails the same way and breaks nothing.
run "$S" run job.yaml -j 2 --progress off --results "$R" --db "$DB"
[ "$rc" -ne 0 ] || fail "a second run on the full disk exited 0"
not_crashed "second run on a full disk"
# Either the database cannot take the plan (the message names it) or it
# can, and the runs that could not write their files are reported
# interrupted, with the results directory and the full disk named.
grep -qF "$(basename "$DB")" "$T/err" || { grep -qF "$R" "$T/err" && grep -qi 'disk full' "$T/err"; } ||
    fail "second run on a full disk: the message names neither $DB nor $R (disk full): $(head -c 400 "$T/err")"
db_consistent "$DB" "$R"
# Free space (grow the tmpfs) and resume: every run done, each once.  A run
# whose files could not be written was recorded interrupted and is re-run.
mount -o remount,size=32m "$T/small" || fail "cannot grow the tmpfs"
run "$S" run job.yaml -j 2 --progress off --results "$R" --db "$DB"
expect_rc 0 "resume after freeing space"
db_consistent "$DB" "$R"
[ "$(sqlite3 -readonly "$DB" "SELECT count(*) FROM runs")" = 8 ] || fail "runs after resume: $(sqlite3 -readonly "$DB" "SELECT count(*) FROM runs")"
[ "$(sqlite3 -readonly "$DB" "SELECT count(*) FROM runs WHERE status = 'done' AND h5_path IS NOT NULL")" = 8 ] ||
    fail "not every run done with its HDF5 file: $(sqlite3 -readonly "$DB" "SELECT status, count(*) FROM runs GROUP BY status")"
[ "$(sqlite3 -readonly "$DB" "SELECT count(DISTINCT run_id) FROM metrics")" = 8 ] || fail "metrics of some run missing"
[ -z "$(find "$R" -name '*.tmp.*')" ] || fail "temporary files left: $(find "$R" -name '*.tmp.*')"
finish
