# The Slurm back end for real: a single-node Slurm on localhost
# (slurm_cluster.sh), a 24-run study submitted as one job array, two of its
# tasks killed (scancel: SIGTERM, the run records itself interrupted; and
# SIGKILL: no result file, collect records it interrupted), collected by the
# dependent job, re-submitted (only those two), and the database compared
# with a local `suffsim run` of the same job: same run ids, same statuses,
# same metrics and cells bit for bit.  A re-submission of the finished study
# submits nothing.  Beside it, a one-run DEM study whose task outlives its
# one-minute --time: Slurm stops it (TIMEOUT), it checkpoints and is recorded
# interrupted, the next submission submits it again and it resumes from its
# checkpoint to the metrics of an uninterrupted local run.  Skipped (exit
# 77) when Slurm cannot start here.
. "$(dirname "$0")/common.sh"
. "$(dirname "$0")/slurm_cluster.sh"
trap 'slurm_cluster_stop; rm -rf "$T"' EXIT
trap 'exit 143' TERM INT HUP   # so that the EXIT trap stops the daemons then too
skip() { echo "SKIP: $*"; exit 77; }
t_start=$(date +%s)
slurm_cluster_start "$T/cluster" || skip "no single-node Slurm here (see above)"

# wait_gone SECONDS JOBID...: until Slurm has none of these jobs left.
wait_gone() {
    local k t=$1 ids
    shift
    ids=$(echo "$@" | tr ' ' ,)
    for k in $(seq 1 $((t * 2))); do
        [ -z "$(squeue -h -j "$ids" -o %i 2>/dev/null)" ] && return 0
        sleep 0.5
    done
    squeue >&2
    fail "Slurm still has job(s) $ids after $t s"
}
# task_state ARRAY TASK: its squeue state ("" once it has ended)
task_state() { squeue -h -j "$1_$2" -o %T 2>/dev/null | head -1; }
wait_running() {
    local k
    for k in $(seq 1 240); do
        [ "$(task_state "$1" "$2")" = RUNNING ] && return 0
        sleep 0.5
    done
    fail "task $1_$2 never ran"
}

# 24 runs: 22 short ones and two (tasks 22 and 23) long enough to be killed.
durations=$(printf '0.05, %.0s' $(seq 1 22))
cat > job.yaml <<YAML
study: slurm-demo
type: synthetic
synthetic: {duration: 0.05, samples: 1000, particles: 20, frames: 1}
sweep:
  combine: zip
  parameters:
    seed: [$(seq -s ', ' 1 24)]
    synthetic.duration: [${durations}12, 12]
YAML
# The time-limit study first: a DEM run (a pour of some 60 grains, held
# for 300 s of simulated time, about two minutes of CPU) that outlives its
# one-minute --time.  Its uninterrupted twin runs locally meanwhile.
cat > slow.yaml <<'YAML'
study: slurm-timeout
type: pa
psd: {fractions: [{d: 4, mass: 100}], total_mass: 0.004, density: 2650}
container: {diameter: 16}
deposition: {method: cloud}
compaction: {stress: 0}
dem: {settle_tmin: 300, max_time: 400}
measure:
  sections: {enabled: false}
YAML
"$S" run slow.yaml --backend slurm --db timeout.db --time 1 --no-collect-job >slow.txt 2>&1 ||
    { cat slow.txt; fail "the time-limit study's submission failed"; }
TA=$(cat results/slurm-timeout/slurm/001/array_id)
[ ! -e results/slurm-timeout/slurm/001/collect.sh ] || fail "a collect job despite --no-collect-job"
SUFFSIM_CHECKPOINT_EVERY=0 "$S" run slow.yaml -j 1 --db slowref/db --results slowref --progress off \
    >slowref.txt 2>&1 &
slowref=$!

"$S" run job.yaml -j 2 --db local/suffsim.db --results local --progress off >local.txt 2>&1 ||
    { cat local.txt; fail "the local reference run failed"; }

"$S" run job.yaml --backend slurm --max-parallel 4 --time 5 >submit.txt 2>&1 ||
    { cat submit.txt; fail "the first submission failed"; }
grep -q "24 submitted as array job" submit.txt || { cat submit.txt; fail "not 24 tasks submitted"; }
sub=results/slurm-demo/slurm/001
A=$(cat $sub/array_id)
grep -q -- "--array=0-23%4" $sub/task.sh || { cat $sub/task.sh; fail "no %4 throttle in the array"; }
grep -q -- "--time=5" $sub/task.sh || fail "no --time in the submission"
expect_eq "$(wc -l < $sub/runs.tsv)" 24 "lines of the runs file"
scontrol show job "$A" | grep -q 'ArrayTaskThrottle=4' || fail "Slurm does not have the array's throttle"
expect_eq "$(q "SELECT count(*) FROM runs WHERE study = 'slurm-demo' AND status = 'running' AND host = 'slurm'")" 24 \
    "runs marked running at submission"

# While the array is in Slurm, a re-submission submits nothing.
"$S" run job.yaml --backend slurm >resub.txt 2>&1 || { cat resub.txt; fail "re-submission failed"; }
grep -q ", 0 submitted (nothing to submit)" resub.txt || { cat resub.txt; fail "re-submitted active runs"; }
[ ! -e results/slurm-demo/slurm/002 ] || fail "a submission directory for nothing"

"$S" status slurm-demo >status.txt || fail "status failed"
grep -q "slurm: array job $A" status.txt || { cat status.txt; fail "status shows no Slurm state"; }

# Kill the two long tasks: one as scancel does (SIGTERM), one with SIGKILL.
wait_running "$A" 22
sleep 1
scancel "${A}_22"
wait_running "$A" 23
sleep 1
scancel --batch --signal=KILL "${A}_23"
C=$(cat $sub/collect_id) || fail "no collect job"
grep -q "collected by job $C" submit.txt || fail "the submission does not name its collect job"
wait_gone 120 "$A" "$C"
[ -s $sub/collect.out ] || fail "the dependent collect job left no output"
id22=$(sed -n 23p $sub/runs.tsv | cut -f1)
id23=$(sed -n 24p $sub/runs.tsv | cut -f1)
expect_eq "$(q "SELECT count(*) FROM runs WHERE status = 'done'")" 22 "done after the first array"
expect_eq "$(q "SELECT status FROM runs WHERE id = '$id22'")" interrupted "the scancel'ed run"
expect_eq "$(q "SELECT status FROM runs WHERE id = '$id23'")" interrupted "the SIGKILL'ed run"
err23=$(q "SELECT error FROM runs WHERE id = '$id23'")
case "$err23" in *"ended without a result file"*) ;;
    *) fail "the killed run's error does not say its task ended without a result: $err23" ;; esac
"$S" status slurm-demo >status.txt || fail "status failed"
grep -q "22 done, 0 failed, 2 interrupted" status.txt || { cat status.txt; fail "status after the array"; }

# Collecting again changes nothing.
before=$(sqlite3 results/suffsim.db "SELECT count(*), total(attempts) FROM runs; SELECT count(*) FROM metrics")
"$S" collect slurm-demo >collect.txt 2>&1 || { cat collect.txt; fail "collect failed"; }
grep -q "0 result file(s) merged" collect.txt || { cat collect.txt; fail "collect merged again"; }
expect_eq "$(sqlite3 results/suffsim.db "SELECT count(*), total(attempts) FROM runs; SELECT count(*) FROM metrics")" \
    "$before" "database after a second collect"

# The re-submission runs the two interrupted runs only.
"$S" run job.yaml --backend slurm --json >resub.json || { cat resub.json; fail "re-submission failed"; }
expect_eq "$($PY -c 'import json; print(json.load(open("resub.json"))["submitted"])')" 2 "runs re-submitted"
expect_eq "$(cut -f1 results/slurm-demo/slurm/002/runs.tsv | sort | tr '\n' ' ')" \
    "$(printf '%s\n' "$id22" "$id23" | sort | tr '\n' ' ')" "the re-submitted runs"
A2=$($PY -c 'import json; print(json.load(open("resub.json"))["array_id"])')
C2=$($PY -c 'import json; print(json.load(open("resub.json"))["collect_id"])')
wait_gone 120 "$A2" "$C2"
expect_eq "$(q "SELECT count(*) FROM runs WHERE status = 'done'")" 24 "done after the re-submission"

# The database equals the local run's: ids, statuses, metrics, cells.
sqlite3 results/suffsim.db >diff.txt <<'SQL'
ATTACH 'local/suffsim.db' AS l;
SELECT 'runs only here', * FROM (SELECT id, study, idx, cell, status, params FROM main.runs
                                 EXCEPT SELECT id, study, idx, cell, status, params FROM l.runs);
SELECT 'runs only local', * FROM (SELECT id, study, idx, cell, status, params FROM l.runs
                                  EXCEPT SELECT id, study, idx, cell, status, params FROM main.runs);
SELECT 'metric differs', * FROM (SELECT run_id, name, value, unit, rel_tol FROM main.metrics
                                 EXCEPT SELECT run_id, name, value, unit, rel_tol FROM l.metrics);
SELECT 'metric differs (local)', * FROM (SELECT run_id, name, value, unit, rel_tol FROM l.metrics
                                 EXCEPT SELECT run_id, name, value, unit, rel_tol FROM main.metrics);
SELECT 'cell differs', * FROM (SELECT run_id, tbl, row, col, value, text FROM main.cells
                               EXCEPT SELECT run_id, tbl, row, col, value, text FROM l.cells);
SELECT 'cell differs (local)', * FROM (SELECT run_id, tbl, row, col, value, text FROM l.cells
                               EXCEPT SELECT run_id, tbl, row, col, value, text FROM main.cells);
SQL
[ ! -s diff.txt ] || { head -20 diff.txt; fail "the Slurm database differs from the local one"; }
nm=$(q "SELECT count(*) FROM metrics")
[ "$nm" -gt 100 ] || fail "only $nm metrics: the comparison compared nothing"
expect_eq "$nm" "$(DB=local/suffsim.db q "SELECT count(*) FROM metrics")" "metric count"
expect_eq "$(q "SELECT count(*) FROM runs WHERE h5_path IS NOT NULL")" 24 "runs with an HDF5 file"

# Finished: a re-submission submits nothing and calls no sbatch.
"$S" run job.yaml --backend slurm >resub.txt 2>&1 || { cat resub.txt; fail "last re-submission failed"; }
grep -q "24 done, 0 still queued or running in Slurm, 0 failed or stale left out, 0 submitted" resub.txt ||
    { cat resub.txt; fail "a finished study was re-submitted"; }
[ ! -e results/slurm-demo/slurm/003 ] || fail "a third submission directory"
[ -z "$(squeue -h -o %i -n suffsim-slurm-demo)" ] || fail "jobs in the queue after a re-submission of nothing"

# The time limit: Slurm stopped the task (SIGTERM at the limit: the run
# writes a checkpoint and records itself interrupted); collect merges that,
# the next submission submits it again and it goes on from its checkpoint
# to the same metrics as the uninterrupted local run.
wait_gone 150 "$TA"
scontrol show job "$TA" | grep -q "JobState=TIMEOUT" ||
    { scontrol show job "$TA"; fail "the time-limit task did not end by its time limit"; }
"$S" collect slurm-timeout --db timeout.db >collect.txt 2>&1 || { cat collect.txt; fail "collect of the time-limit study"; }
expect_eq "$(DB=timeout.db q "SELECT status FROM runs WHERE study = 'slurm-timeout'")" interrupted "the timed-out run"
ls results/slurm-timeout/*.ckpt >/dev/null 2>&1 || fail "the timed-out run left no checkpoint"
"$S" status slurm-timeout --db timeout.db >status.txt 2>&1
grep -q "goes on from its checkpoint: " status.txt || { cat status.txt; fail "status shows no checkpoint"; }
# The re-submission's limit is generous: on a slow machine (CI's ran the
# remaining minute of CPU in more than five) the test must still see it end.
"$S" run slow.yaml --backend slurm --db timeout.db --time 30 --no-collect-job --json >slow.json ||
    fail "re-submission of the timed-out run failed"
expect_eq "$($PY -c 'import json; print(json.load(open("slow.json"))["submitted"])')" 1 \
    "the timed-out run re-submitted"
TB=$($PY -c 'import json; print(json.load(open("slow.json"))["array_id"])')
wait_gone 1800 "$TB"
scontrol show job "$TB" 2>/dev/null | grep -q "JobState=TIMEOUT" &&
    fail "the re-submitted run outlived its 30-minute limit too"
"$S" collect slurm-timeout --db timeout.db >collect.txt 2>&1 || { cat collect.txt; fail "second collect"; }
[ "$(DB=timeout.db q "SELECT status FROM runs WHERE study = 'slurm-timeout'")" = done ] || {
    scontrol show job "$TB"; tail -20 results/slurm-timeout/*.log; fail "the resumed run is not done"; }
grep -qh "resumed from its checkpoint" results/slurm-timeout/*.log ||
    { tail -5 results/slurm-timeout/*.log; fail "the re-submitted run did not resume from its checkpoint"; }
wait "$slowref" || { cat slowref.txt; fail "the local uninterrupted run failed"; }
"$S" query --db timeout.db "SELECT name, value FROM metrics WHERE name NOT LIKE 'time.%' ORDER BY 1" >slow.tab
"$S" query --db slowref/db "SELECT name, value FROM metrics WHERE name NOT LIKE 'time.%' ORDER BY 1" >slowref.tab
[ "$(wc -l <slow.tab)" -gt 10 ] || fail "the resumed run has almost no metrics"
diff slow.tab slowref.tab >/dev/null || { diff slow.tab slowref.tab | head; fail "the resumed run's metrics differ from the uninterrupted run's"; }
echo "slurm test: 24 runs submitted, 2 killed and re-submitted, collected, database equal to a" \
    "local run ($nm metrics); a DEM run stopped by its time limit recorded interrupted," \
    "re-submitted and resumed from its checkpoint to the uninterrupted run's metrics; $(($(date +%s) - t_start)) s"
