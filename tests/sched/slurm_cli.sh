# The Slurm back end without Slurm: fake sbatch/squeue on PATH record what
# they are given.  Usage errors name the option; a missing sbatch is a clear
# error (exit 1) before anything is written; the generated batch script,
# run by sh with a results directory whose name has a space and a quote,
# runs its task there; collect merges that task's result and records the
# tasks that ended without one interrupted; a second collect changes nothing.
. "$(dirname "$0")/common.sh"
cat > job.yaml <<'YAML'
study: fake
type: synthetic
synthetic: {duration: 0.01}
sweep: {parameters: {seed: [1, 2, 3]}}
YAML
expect_rc() { "$@" >out.txt 2>err.txt; rc=$?; }
expect_rc "$S" run job.yaml --partition x
expect_eq "$rc" 2 "--partition without --backend slurm"
grep -q -- "--partition needs --backend slurm" err.txt || fail "message: $(cat err.txt)"
expect_rc "$S" run job.yaml --backend slurm --max-parallel x
expect_eq "$rc" 2 "--max-parallel x"
grep -q -- "--max-parallel" err.txt || fail "message: $(cat err.txt)"
expect_rc "$S" run job.yaml --backend pbs
expect_eq "$rc" 2 "--backend pbs"
expect_rc "$S" run job.yaml --backend slurm -j 2
expect_eq "$rc" 2 "-j with slurm"
expect_rc "$S" collect
expect_eq "$rc" 2 "collect without a study"
expect_rc env PATH=/nonexistent "$S" run job.yaml --backend slurm
expect_eq "$rc" 1 "no sbatch on PATH"
grep -q "sbatch is not on PATH" err.txt || fail "no clear message without sbatch: $(cat err.txt)"
[ ! -e results ] || fail "a submission without sbatch wrote files"

mkdir bin
cat > bin/sbatch <<'SH'
#!/bin/sh
n=$(cat "$FAKE/n" 2>/dev/null || echo 100); n=$((n + 1)); echo $n > "$FAKE/n"
printf '%s\n' "$@" > "$FAKE/sbatch.$n"
echo "$n"
SH
cat > bin/squeue <<'SH'
#!/bin/sh
exit 0
SH
chmod +x bin/sbatch bin/squeue
export FAKE=$T PATH="$T/bin:$PATH"
R="$T/r e's"
"$S" run job.yaml --backend slurm --results "$R" --max-parallel 2 --time 10 >out.txt 2>err.txt ||
    fail "submission failed: $(cat err.txt)"
grep -q "3 submitted as array job 101, collected by job 102" out.txt || fail "summary: $(cat out.txt)"
grep -qx -- "--array=0-2%2" sbatch.101 || fail "no throttled array: $(cat sbatch.101)"
grep -qx -- "--time=10" sbatch.101 || fail "no --time: $(cat sbatch.101)"
grep -qx -- "--dependency=afterany:101" sbatch.102 || fail "the collect job does not wait: $(cat sbatch.102)"
sub="$R/fake/slurm/001"
SLURM_ARRAY_TASK_ID=1 sh "$sub/task.sh" || fail "the task script failed"
id1=$(sed -n 2p "$sub/runs.tsv" | cut -f1)
[ -f "$R/fake/$id1.result" ] || fail "the task wrote no result file under a quoted path"
[ -f "$R/fake/$id1.log" ] || fail "the task wrote no log"
"$S" collect fake --results "$R" >out.txt 2>err.txt || fail "collect failed: $(cat err.txt)"
grep -q "1 result file(s) merged (1 done" out.txt || fail "collect: $(cat out.txt)"
grep -q "2 task(s) ended without a result" out.txt || fail "collect: $(cat out.txt)"
expect_eq "$(q "SELECT status FROM runs WHERE id = '$id1'")" done "the task's run"
expect_eq "$(q "SELECT count(*) FROM runs WHERE status = 'interrupted' AND error LIKE '%Slurm task 101_%'")" 2 "lost tasks"
"$S" collect fake --results "$R" >out.txt 2>&1 || fail "second collect failed"
grep -q "0 result file(s) merged" out.txt || fail "second collect: $(cat out.txt)"
# The re-submission: the two interrupted runs only.
"$S" run job.yaml --backend slurm --results "$R" --json >out.json || fail "re-submission failed"
expect_eq "$($PY -c 'import json; print(json.load(open("out.json"))["submitted"])')" 2 "re-submitted"
grep -qx -- "--array=0-1" sbatch.103 || fail "the re-submitted array: $(cat sbatch.103)"
# sbatch refusing: its message, exit 1, the runs not marked running.
printf '#!/bin/sh\necho "sbatch: error: Invalid partition name specified" >&2\nexit 1\n' > bin/sbatch
"$S" run job.yaml --backend slurm --results "$R" --db other.db >out.txt 2>err.txt
expect_eq "$?" 1 "exit status when sbatch refuses"
grep -q "Invalid partition name" err.txt || fail "sbatch's message is not shown: $(cat err.txt)"
expect_eq "$(DB=other.db q "SELECT count(*) FROM runs WHERE status = 'running'")" 0 "runs marked running after a refusal"
echo "all checks passed"
