# Acceptance 3: a run that segfaults is recorded failed with its error (and
# its log), the others complete; failed runs are re-run only with
# --retry-failed.  Also: 60 runs in --dry-run and 60 rows after the run
# (acceptance 1), and Ctrl-C (SIGINT) marks running runs interrupted.
. "$(dirname "$0")/common.sh"
n=$("$S" run "$SRC/jobs/examples/synthetic.yaml" --dry-run --json | $PY -c 'import json,sys; print(len(json.load(sys.stdin)))')
expect_eq "$n" 60 "runs in --dry-run --json"
sed -e 's/duration: 0.2/duration: 0.01/' -e 's/particles: 200/particles: 0/' "$SRC/jobs/examples/synthetic.yaml" >sixty.yaml
"$S" run sixty.yaml -j 2 --progress off >/dev/null 2>&1 || fail "the 60-run study failed"
expect_eq "$(q "SELECT count(*) FROM runs WHERE study = 'synthetic-demo' AND status = 'done'")" 60 "rows in runs"

cat > crash.yaml <<'YAML'
study: crash
type: synthetic
synthetic: {duration: 0.01, crash_rate: 0.3}
sweep:
  parameters:
    seed: [1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15, 16, 17, 18, 19, 20]
YAML
"$S" run crash.yaml -j 2 --progress off >out.txt 2>err.txt
expect_eq "$?" 1 "exit status with crashed runs"
crashed=$(q "SELECT count(*) FROM runs WHERE study = 'crash' AND status = 'failed' AND error LIKE '%signal 11%'")
done_=$(q "SELECT count(*) FROM runs WHERE study = 'crash' AND status = 'done'")
[ "$crashed" -ge 1 ] || fail "no run crashed (crash_rate 0.3 over 20 runs)"
expect_eq $((crashed + done_)) 20 "crashed + done"
log=$(q "SELECT log_path FROM runs WHERE study = 'crash' AND status = 'failed' LIMIT 1")
grep -q "crashes on purpose" "$log" || fail "the crashed run's log $log does not say why"
"$S" status crash --db results/suffsim.db | grep -q "signal 11" || fail "status does not show the crash"
"$S" run crash.yaml -j 2 --progress off >out.txt 2>&1
expect_eq "$(q "SELECT max(attempts) FROM runs WHERE study = 'crash'")" 1 "attempts without --retry-failed"
"$S" run crash.yaml -j 2 --progress off --retry-failed >out.txt 2>&1
expect_eq "$(q "SELECT count(*) FROM runs WHERE study = 'crash' AND attempts = 2")" "$crashed" "retried runs"
expect_eq "$(q "SELECT count(*) FROM runs WHERE study = 'crash' AND status = 'done'")" "$done_" "done after retry (the same runs crash again)"

cat > slow.yaml <<'YAML'
study: slow
type: synthetic
synthetic: {duration: 3}
sweep: {parameters: {seed: [1, 2, 3, 4]}}
YAML
"$S" run slow.yaml -j 2 --progress off >out.txt 2>&1 &
pid=$!
sleep 1
kill -INT "$pid"
wait "$pid"
expect_eq "$?" 1 "exit status after SIGINT"
expect_eq "$(q "SELECT count(*) FROM runs WHERE study = 'slow' AND status = 'interrupted'")" 2 "interrupted runs"
expect_eq "$(q "SELECT count(*) FROM runs WHERE study = 'slow' AND status = 'pending'")" 2 "pending runs"
echo "ok: $crashed crashed, $done_ done"
