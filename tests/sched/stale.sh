# Runs made by another suffsim version or commit are reported by status and
# re-run only with --rerun-stale; a changed job file gives new runs and the
# old ones stay; a second scheduler on the same database is refused;
# run-task runs one run without the database.
. "$(dirname "$0")/common.sh"
cat > job.yaml <<'YAML'
study: st
type: synthetic
synthetic: {duration: 0.01}
sweep: {parameters: {seed: [1, 2, 3, 4]}}
YAML
"$S" run job.yaml -j 2 --progress off >/dev/null 2>&1 || fail "run failed"
sqlite3 results/suffsim.db "UPDATE runs SET git_commit = '0000older000' WHERE seed <= 2"
"$S" status st >out.txt || fail "status failed"
grep -q "2 done run(s) are stale" out.txt || { cat out.txt; fail "status does not report the stale runs"; }
expect_eq "$("$S" status st --json | $PY -c 'import json,sys; print(json.load(sys.stdin)["studies"][0]["stale"])')" 2 "stale in status --json"
"$S" run job.yaml -j 2 --progress off >out.txt 2>&1 || fail "second run failed"
grep -q "4 already done, 0 done now" out.txt || { cat out.txt; fail "stale runs were re-run without --rerun-stale"; }
"$S" run job.yaml -j 2 --progress off --rerun-stale >out.txt 2>&1 || fail "--rerun-stale failed"
grep -q "2 already done, 2 done now" out.txt || { cat out.txt; fail "--rerun-stale did not re-run the 2 stale runs"; }
expect_eq "$(q "SELECT count(*) FROM runs WHERE git_commit = '0000older000'")" 0 "stale runs left"

# A changed parameter: new runs, the old ones stay.
sed -i 's/duration: 0.01/duration: 0.02/' job.yaml
"$S" run job.yaml -j 2 --progress off >/dev/null 2>&1 || fail "run of the changed job failed"
expect_eq "$(q "SELECT count(*) FROM runs WHERE study = 'st'")" 8 "runs after the job changed"
expect_eq "$(q "SELECT count(DISTINCT cell) FROM runs WHERE study = 'st'")" 2 "cells"

# Two schedulers on one database: the second is refused and nothing breaks.
cat > slow.yaml <<'YAML'
study: slow2
type: synthetic
synthetic: {duration: 1.5}
sweep: {parameters: {seed: [1, 2]}}
YAML
"$S" run slow.yaml -j 2 --progress off >/dev/null 2>&1 &
pid=$!
sleep 0.5
"$S" run job.yaml -j 2 --progress off >out.txt 2>err.txt
expect_eq "$?" 3 "exit status of a second scheduler (3: the database is busy)"
grep -q "another \`suffsim run\` is using" err.txt || { cat err.txt; fail "no clear message for the second scheduler"; }
wait "$pid" || fail "the first scheduler failed"
expect_eq "$(q "SELECT count(*) FROM runs WHERE study = 'slow2' AND status = 'done'")" 2 "runs of the first scheduler"

# run-task: one run, no database.
id=$("$S" run job.yaml --dry-run | sed -n 2p | cut -c1-10)
"$S" run-task job.yaml --run "$id" --results rt >out.txt 2>err.txt || { cat err.txt; fail "run-task failed"; }
f=$(cat out.txt)
[ -f "$f" ] && grep -q "^status	done" "$f" || fail "run-task left no done result file"
[ ! -e rt/suffsim.db ] || fail "run-task created a database"
"$S" run-task job.yaml --run nosuchid --results rt >/dev/null 2>&1
expect_eq "$?" 2 "run-task with an unknown id"
echo ok
