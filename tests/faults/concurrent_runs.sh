# Two `suffsim run` of the same study at once: the second is refused at once
# with a message saying which process holds the database; the first finishes
# every run, once, and the database is consistent.
. "$(dirname "$0")/common.sh"
cat > job.yaml <<'YAML'
study: twice
type: synthetic
synthetic: {duration: 0.4, particles: 10, frames: 1}
sweep: {parameters: {seed: [1, 2, 3, 4, 5, 6]}}
YAML
"$S" run job.yaml -j 1 --progress off >first.out 2>first.err &
first=$!
# wait until the first holds the lock and has started a run
for i in $(seq 100); do
    [ "$(sqlite3 -readonly results/suffsim.db "SELECT count(*) FROM runs WHERE status = 'running'" 2>/dev/null)" = 1 ] && break
    sleep 0.1
done
[ "$(sqlite3 -readonly results/suffsim.db "SELECT count(*) FROM runs WHERE status = 'running'")" = 1 ] || fail "the first run did not start"
t0=$(date +%s)
run "$S" run job.yaml -j 1 --progress off
[ "$rc" -ne 0 ] || fail "a second run of the same study at once exited 0"
not_crashed "second run"
grep -q 'another `suffsim run`' "$T/err" || fail "no clear refusal: $(head -c 400 "$T/err")"
grep -q "by process $first on " "$T/err" || fail "the refusal does not name the process holding the lock ($first): $(head -c 400 "$T/err")"
names results/suffsim.db "second run"
[ $(( $(date +%s) - t0 )) -lt 10 ] || fail "the second run waited instead of refusing"
# the same through --results given explicitly (same database path, spelled differently)
run "$S" run job.yaml -j 1 --progress off --db ./results/../results/suffsim.db
[ "$rc" -ne 0 ] || fail "a second run (path spelled differently) exited 0"
grep -q 'another `suffsim run`' "$T/err" || fail "no clear refusal (other spelling): $(head -c 400 "$T/err")"
wait $first
[ $? -eq 0 ] || fail "the first run failed: $(head -c 400 first.err)"
[ "$(sqlite3 -readonly results/suffsim.db "SELECT count(*) FROM runs WHERE status = 'done' AND attempts = 1")" = 6 ] ||
    fail "not every run done exactly once: $(sqlite3 -readonly results/suffsim.db "SELECT status, attempts, count(*) FROM runs GROUP BY 1, 2")"
db_consistent results/suffsim.db results
# afterwards the lock is free again
run "$S" run job.yaml -j 1 --progress off
expect_rc 0 "a run after the first finished"
finish
