# Exit codes and locks (issue 16): a second `suffsim run` on a database
# another run holds exits 3 ("busy", not 1 "a run failed") and names the
# holder; `suffsim status` tells the runs of a live scheduler (running) from
# those of one killed with SIGKILL (orphaned: the lock is free, or was taken
# since by another run), in text and JSON; the next run resumes them.
. "$(dirname "$0")/common.sh"
PY=/usr/bin/python3
cat > a.yaml <<'YAML'
study: busy-a
type: synthetic
synthetic: {duration: 4, particles: 0}
sweep: {parameters: {seed: [1, 2]}}
YAML
cat > b.yaml <<'YAML'
study: busy-b
type: synthetic
synthetic: {duration: 4, particles: 0}
YAML
running() { sqlite3 -readonly results/suffsim.db "SELECT count(*) FROM runs WHERE study = '$1' AND status = 'running'" 2>/dev/null; }
wait_running() {
    for i in $(seq 100); do [ "$(running "$1")" = 1 ] && return 0; sleep 0.1; done
    fail "$1: no run started"
}
json_get() { $PY -c "import json, sys; d = json.load(open('$1')); print(eval(sys.argv[1]))" "$2"; }

"$S" run a.yaml -j 1 --progress off > a1.out 2> a1.err &
first=$!
wait_running busy-a
# busy: exit 3, naming the holder
run "$S" run b.yaml -j 1 --progress off
expect_rc 3 "a second suffsim run on a locked database"
grep -q "by process $first on " "$T/err" || fail "the busy message does not name process $first: $(head -c 400 "$T/err")"
# a live scheduler: running, not orphaned
run "$S" status busy-a
expect_rc 0 "status while running"
grep -q "1 running" "$T/out" || fail "status of a live run: $(cat "$T/out")"
! grep -q "orphaned" "$T/out" || fail "a live run reported orphaned: $(cat "$T/out")"
grep -q "running under process $first on " "$T/out" || fail "status does not name the live scheduler: $(cat "$T/out")"
"$S" status busy-a --json > live.json || fail "status --json while running"
[ "$(json_get live.json "d['lock']['held'], d['lock']['pid'], d['studies'][0]['orphaned']")" = "(True, $first, 0)" ] ||
    fail "status --json of a live run: $(cat live.json)"
# kill -9 the scheduler (its workers die with it): the run is orphaned
kill -9 $first
wait $first 2>/dev/null
sleep 0.5
[ "$(running busy-a)" = 1 ] || fail "after kill -9 the database should still say running (it cannot know)"
run "$S" status busy-a
expect_rc 0 "status after kill -9"
grep -q "0 running, 1 orphaned" "$T/out" || fail "status after kill -9 of the scheduler: $(cat "$T/out")"
grep -q "lock is free" "$T/out" || fail "status does not say the lock is free: $(cat "$T/out")"
"$S" status busy-a --json > dead.json || fail "status --json after kill -9"
[ "$(json_get dead.json "d['lock']['held'], d['lock']['pid'], d['lock']['pid_alive'], d['studies'][0]['orphaned'], d['studies'][0]['counts']['running']")" = "(False, $first, False, 1, 1)" ] ||
    fail "status --json after kill -9: $(cat dead.json)"
# another study takes the lock: busy-a's run stays orphaned, busy-b's runs
# (CI once ran all of this inside one second, and status said busy-a's run was
# busy-b's: the lock file now says which study its holder runs)
# That second, made certain: busy-a's run is dated an hour ahead, so the
# start times alone cannot say it is older than busy-b's lock.
sqlite3 results/suffsim.db "UPDATE runs SET start_time = strftime('%Y-%m-%dT%H:%M:%SZ', 'now', '+1 hour') WHERE study = 'busy-a' AND status = 'running'" ||
    fail "cannot date busy-a's run"
"$S" run b.yaml -j 1 --progress off > b.out 2> b.err &
second=$!
wait_running busy-b
"$S" status --json > both.json || fail "status --json with two studies"
$PY - "$second" <<'EOF' || fail "status with the lock held by another study's run: $(cat both.json)"
import json, sys
d = json.load(open('both.json'))
s = {x['study']: x for x in d['studies']}
assert d['lock']['held'] and d['lock']['pid'] == int(sys.argv[1]), d['lock']
# the holder names its study: busy-a's run is orphaned even when busy-b took
# the lock in the second busy-a's run started (start_time has whole seconds)
assert d['lock']['study'] == 'busy-b', d['lock']
assert s['busy-a']['orphaned'] == 1, s['busy-a']
assert s['busy-b']['orphaned'] == 0 and s['busy-b']['counts']['running'] == 1, s['busy-b']
EOF
wait $second || fail "busy-b failed: $(head -c 400 b.err)"
# the next run of busy-a resumes its orphaned run
run "$S" run a.yaml -j 1 --progress off
expect_rc 0 "the run after the kill"
[ "$(sqlite3 -readonly results/suffsim.db "SELECT count(*) FROM runs WHERE study = 'busy-a' AND status = 'done'")" = 2 ] ||
    fail "busy-a not done after the rerun: $(sqlite3 -readonly results/suffsim.db "SELECT status, count(*) FROM runs GROUP BY 1")"
run "$S" status busy-a
! grep -q "orphaned" "$T/out" || fail "orphaned after the rerun: $(cat "$T/out")"
db_consistent results/suffsim.db results
finish
