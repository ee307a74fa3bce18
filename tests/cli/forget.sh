# `suffsim forget STUDY [--failed | --run ID] [--dry-run]` (issue 16): failed
# runs (a deterministic input error that --retry-failed cannot help) are
# removed from the database, with their metrics and cells, and their files;
# --dry-run changes nothing; --run takes a unique prefix; the whole study goes
# without either; running runs and a locked database are refused (exit 2,
# exit 3); an archive made before forgetting still replays, and the study
# can be archived and replayed again afterwards.
. "$(dirname "$0")/lib.sh"
cd "$T"
cat > job.yaml <<'YAML'
study: forget-me
type: synthetic
synthetic: {duration: 0, particles: 10, frames: 1, failure_rate: 0.5}
sweep: {parameters: {seed: [1, 2, 3, 4, 5, 6, 7, 8]}}
YAML
q() { sqlite3 -readonly r/s.db "$1"; }
run "$S" run job.yaml -j 2 --progress off --db r/s.db --results r
nfail=$(q "SELECT count(*) FROM runs WHERE status = 'failed'")
ndone=$(q "SELECT count(*) FROM runs WHERE status = 'done'")
[ "$nfail" -ge 1 ] && [ "$ndone" -ge 2 ] || fail "the study should have failed and done runs: $nfail failed, $ndone done"
run "$S" archive forget-me -o before.tar.gz --db r/s.db --results r
expect_rc 0 "archive before forgetting"
failed_ids=$(q "SELECT id FROM runs WHERE status = 'failed'")
fid=$(echo "$failed_ids" | head -1)
ls r/forget-me/$fid.* > /dev/null 2>&1 || fail "the failed run $fid has no files to forget"
# --dry-run: lists, changes nothing
run "$S" forget forget-me --failed --dry-run --db r/s.db --results r
expect_rc 0 "forget --failed --dry-run"
grep -q "run $fid failed" "$T/out" || fail "--dry-run does not list $fid: $(cat "$T/out")"
[ "$(q "SELECT count(*) FROM runs WHERE status = 'failed'")" = "$nfail" ] || fail "--dry-run removed runs"
ls r/forget-me/$fid.* > /dev/null 2>&1 || fail "--dry-run removed files"
# --failed
run "$S" forget forget-me --failed --db r/s.db --results r
expect_rc 0 "forget --failed"
[ "$(q "SELECT count(*) FROM runs WHERE status = 'failed'")" = 0 ] || fail "failed runs left after forget --failed"
[ "$(q "SELECT count(*) FROM runs WHERE status = 'done'")" = "$ndone" ] || fail "forget --failed removed done runs"
for id in $failed_ids; do
    ! ls r/forget-me/$id.* > /dev/null 2>&1 || fail "files of $id left: $(ls r/forget-me/$id.*)"
    [ "$(q "SELECT count(*) FROM metrics WHERE run_id = '$id'") $(q "SELECT count(*) FROM cells WHERE run_id = '$id'")" = "0 0" ] ||
        fail "metrics or cells of $id left"
done
[ "$(q "PRAGMA foreign_key_check")" = "" ] || fail "dangling rows after forget"
run "$S" status forget-me --db r/s.db --results r
grep -q " 0 failed" "$T/out" || fail "status still shows failed runs: $(cat "$T/out")"
# --run with a prefix; an unknown one is exit 2
did=$(q "SELECT id FROM runs WHERE status = 'done' ORDER BY idx LIMIT 1")
run "$S" forget forget-me --run "${did:0:8}" --db r/s.db --results r
expect_rc 0 "forget --run PREFIX"
[ "$(q "SELECT count(*) FROM runs WHERE id = '$did'")" = 0 ] || fail "--run $did left the run"
! ls r/forget-me/$did.* > /dev/null 2>&1 || fail "--run left the files of $did"
[ "$(q "SELECT count(*) FROM runs")" = $((ndone - 1)) ] || fail "--run removed other runs"
run "$S" forget forget-me --run abcdef0123 --db r/s.db --results r
expect_rc 2 "forget --run of an unknown run"
run "$S" forget no-such-study --db r/s.db --results r
expect_rc 2 "forget of an unknown study"
# archives keep working: the one made before, and a new one
run "$S" replay before.tar.gz --into rp1 -j 2
expect_rc 0 "replay of an archive made before forgetting"
run "$S" archive forget-me -o after.tar.gz --db r/s.db --results r
expect_rc 0 "archive after forgetting"
run "$S" replay after.tar.gz --into rp2 -j 2
expect_rc 0 "replay of an archive made after forgetting"
# a running run is refused; a locked database is busy (exit 3)
rid=$(q "SELECT id FROM runs ORDER BY idx LIMIT 1")
sqlite3 r/s.db "UPDATE runs SET status = 'running' WHERE id = '$rid'"
run "$S" forget forget-me --run "$rid" --db r/s.db --results r
expect_rc 2 "forget of a running run"
grep -q "marked running" "$T/err" || fail "no reason given for refusing a running run: $(cat "$T/err")"
sqlite3 r/s.db "UPDATE runs SET status = 'done' WHERE id = '$rid'"
cat > slow.yaml <<'YAML'
study: slow
type: synthetic
synthetic: {duration: 3, particles: 0}
YAML
"$S" run slow.yaml -j 1 --progress off --db r/s.db --results r > slow.out 2>&1 &
slow=$!
for i in $(seq 100); do [ "$(q "SELECT count(*) FROM runs WHERE study = 'slow' AND status = 'running'")" = 1 ] && break; sleep 0.1; done
run "$S" forget forget-me --db r/s.db --results r
expect_rc 3 "forget while another suffsim run holds the database"
grep -q "process $slow" "$T/err" || fail "the busy message does not name process $slow: $(cat "$T/err")"
wait $slow
# the whole study
run "$S" forget forget-me --db r/s.db --results r
expect_rc 0 "forget STUDY"
[ "$(q "SELECT count(*) FROM runs WHERE study = 'forget-me'") $(q "SELECT count(*) FROM studies WHERE name = 'forget-me'")" = "0 0" ] ||
    fail "forget STUDY left rows"
[ ! -e r/forget-me ] || fail "forget STUDY left r/forget-me: $(ls r/forget-me)"
[ "$(q "SELECT count(*) FROM runs WHERE study = 'slow'")" = 1 ] || fail "forget STUDY touched another study"
"$S" --help | grep -q "forget" || fail "suffsim --help does not list forget"
finish
