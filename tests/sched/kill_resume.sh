# Acceptance 2: SIGKILL the scheduler (and now and then a worker) at random
# moments during a 60-run study, re-run it each time; in the end every run
# is there exactly once and done, the database passes integrity_check, no
# metric row is duplicated or orphaned, and the metrics equal those of an
# uninterrupted run bit for bit.
. "$(dirname "$0")/common.sh"
cat > job.yaml <<'YAML'
study: kill-resume
type: synthetic
synthetic: {duration: 0.1, samples: 1000, particles: 20, frames: 1}
sweep:
  parameters:
    seed: [1, 2, 3]
    synthetic.a: [0.5, 1, 2, 4]
    synthetic.b: [0, 0.25, 0.5, 0.75, 1]
YAML
seed=${KILL_SEED:-$RANDOM}
RANDOM=$seed
echo "kill moments drawn with seed $seed (KILL_SEED=$seed reproduces them)"
kills=0
for round in $(seq 1 14); do
    "$S" run job.yaml -j 2 --progress off >/dev/null 2>round.err &
    pid=$!
    # 20 .. 420 ms into the session: planning, merging, running, finishing.
    sleep "0.$(printf '%03d' $((20 + RANDOM % 400)))"
    if [ $((round % 3)) = 0 ]; then
        # now and then a worker dies first (the scheduler records it interrupted);
        # workers are children of the scheduler's fork server
        for fsrv in $(ps -o pid= --ppid "$pid" 2>/dev/null); do
            for w in $(ps -o pid= --ppid "$fsrv" 2>/dev/null | head -1); do kill -9 "$w" 2>/dev/null; done
        done
        sleep 0.05
    fi
    if kill -9 "$pid" 2>/dev/null; then kills=$((kills + 1)); fi
    wait "$pid" 2>/dev/null
    ! grep -q "another \`suffsim run\` is using" round.err || fail "round $round: the killed scheduler's lock outlived it"
    ok=$("$S" query --db results/suffsim.db "PRAGMA integrity_check" 2>/dev/null | sed -n 2p)
    [ -z "$ok" ] || expect_eq "$ok" ok "integrity_check after kill $round"
    echo "round $round: $(q "SELECT count(*) FROM runs WHERE status = 'done'" 2>/dev/null) done"
done
[ "$kills" -ge 10 ] || fail "only $kills kills hit a running scheduler (need >= 10)"
"$S" run job.yaml -j 2 --progress off >out.txt 2>err.txt || { cat out.txt err.txt; fail "final run failed"; }
expect_eq "$(q "SELECT count(*) FROM runs")" 60 "runs"
expect_eq "$(q "SELECT count(DISTINCT id) FROM runs")" 60 "distinct run ids"
expect_eq "$(q "SELECT count(*) FROM runs WHERE status = 'done'")" 60 "done runs"
expect_eq "$(q "PRAGMA integrity_check")" ok "integrity_check"
expect_eq "$(q "SELECT count(*) FROM pragma_foreign_key_check")" 0 "foreign key violations"
expect_eq "$(q "SELECT count(*) FROM metrics WHERE run_id NOT IN (SELECT id FROM runs)")" 0 "orphaned metrics"
expect_eq "$(q "SELECT count(*) FROM (SELECT run_id, name FROM metrics GROUP BY 1, 2 HAVING count(*) > 1)")" 0 "duplicated metrics"
expect_eq "$(q "SELECT count(*) FROM metrics")" $((60 * 7)) "metric rows (7 per run)"
expect_eq "$(q "SELECT count(*) FROM runs WHERE h5_path IS NULL")" 0 "runs without HDF5 file"
for f in $(q "SELECT group_concat(h5_path, ' ') FROM runs"); do [ -f "$f" ] || fail "missing $f"; done
[ -z "$(ls results/kill-resume | grep '\.tmp\.' | head -1)" ] || fail "temporary files of killed workers remain"
# The same study without interruptions gives the same numbers, bit for bit.
"$S" run job.yaml -j 2 --progress off --db clean.db --results clean >/dev/null 2>&1 || fail "clean run failed"
"$S" query --db results/suffsim.db "SELECT run_id, name, quote(value) FROM metrics ORDER BY 1, 2" >a.txt
"$S" query --db clean.db "SELECT run_id, name, quote(value) FROM metrics ORDER BY 1, 2" >b.txt
cmp -s a.txt b.txt || { diff a.txt b.txt | head; fail "metrics differ from an uninterrupted run"; }
echo "ok: $kills kills, 60 runs exactly once"
