# A run whose input its job type rejects (issue 16): recorded with the status
# invalid, not failed, end to end: the run's summary and its hint (no
# --retry-failed for it), `status` (text and JSON), `query` on the views,
# `report`, `forget --failed`, `archive` and `replay`.  The synthetic job
# type's invalid_rate rejects the input of some runs the way a real job type
# rejects what its plan's checks did not see (CORE_EINVAL).
. "$(dirname "$0")/lib.sh"
cd "$T"
q() { sqlite3 -readonly r/s.db "$1"; }
# every run invalid: no --retry-failed hint at all
cat > all.yaml <<'YAML'
study: all-invalid
type: synthetic
synthetic: {duration: 0, invalid_rate: 1}
sweep: {parameters: {seed: [1, 2, 3]}}
YAML
run "$S" validate all.yaml
expect_rc 0 "validate (the rejection is the run's, not the plan's)"
run "$S" run all.yaml -j 2 --progress off --db r/s.db --results r
expect_rc 1 "run of a study whose runs are all invalid"
[ "$(q "SELECT group_concat(status) FROM runs WHERE study = 'all-invalid'")" = "invalid,invalid,invalid" ] ||
    fail "the runs are not recorded invalid: $(q "SELECT status FROM runs WHERE study = 'all-invalid'")"
grep -q "0 done now, 0 failed, 3 invalid, 0 interrupted" "$T/out" ||
    fail "the summary does not count 3 invalid and 0 failed: $(cat "$T/out")"
grep -q "3 run(s) invalid" "$T/err" || fail "no invalid message: $(cat "$T/err")"
grep -q "retry-failed runs them again" "$T/err" && fail "an invalid run gets the --retry-failed hint: $(cat "$T/err")"
grep -q "forget all-invalid --failed" "$T/err" || fail "the message does not say how to remove them: $(cat "$T/err")"
grep -q "CORE_EINVAL: synthetic input rejected" "$T/err" || fail "the first error is not shown: $(cat "$T/err")"
run "$S" run all.yaml -j 2 --progress off --db r/s.db --results r --json
grep -q '"invalid": 0' "$T/out" || fail "--json has no invalid count: $(cat "$T/out")"
# a mix: failed runs keep their hint, invalid ones get theirs, each counted apart
cat > mix.yaml <<'YAML'
study: mix
type: synthetic
synthetic: {duration: 0, failure_rate: 0.4, invalid_rate: 0.4}
sweep: {parameters: {seed: [1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12]}}
YAML
run "$S" run mix.yaml -j 2 --progress off --db r/s.db --results r --json
expect_rc 1 "run of the mixed study"
ninv=$(q "SELECT count(*) FROM runs WHERE study = 'mix' AND status = 'invalid'")
nfail=$(q "SELECT count(*) FROM runs WHERE study = 'mix' AND status = 'failed'")
ndone=$(q "SELECT count(*) FROM runs WHERE study = 'mix' AND status = 'done'")
[ "$ninv" -ge 1 ] && [ "$nfail" -ge 1 ] && [ "$ndone" -ge 1 ] ||
    fail "the mixed study should have invalid, failed and done runs: $ninv, $nfail, $ndone"
grep -q "\"done\": $ndone, \"failed\": $nfail, \"invalid\": $ninv," "$T/out" ||
    fail "the JSON summary does not count $ndone done, $nfail failed, $ninv invalid: $(cat "$T/out")"
grep -q "$ninv run(s) invalid" "$T/err" || fail "no invalid message for the mix: $(cat "$T/err")"
grep -q "$nfail run(s) failed: .*--retry-failed runs them again" "$T/err" ||
    fail "the failed runs lost their hint: $(cat "$T/err")"
[ "$(q "SELECT count(*) FROM runs WHERE status = 'invalid' AND error NOT LIKE 'CORE_EINVAL: %'")" = 0 ] ||
    fail "an invalid run without its error"
[ "$(q "SELECT count(*) FROM runs WHERE status = 'failed' AND error LIKE 'CORE_EINVAL: %'")" = 0 ] ||
    fail "an input error recorded failed"
# status, text and JSON
run "$S" status mix --db r/s.db --results r
expect_rc 0 "status"
grep -q "$ndone done, $nfail failed, $ninv invalid, 0 interrupted" "$T/out" ||
    fail "status does not show the invalid runs apart: $(cat "$T/out")"
[ "$(grep -c "^  invalid [0-9a-f]*: CORE_EINVAL: synthetic input rejected" "$T/out")" = "$ninv" ] ||
    fail "status does not list the $ninv invalid run(s) with their error: $(cat "$T/out")"
run "$S" status mix --json --failures 100 --db r/s.db --results r
expect_rc 0 "status --json"
echo "$ninv $nfail" > want.txt
/usr/bin/python3 - "$T/out" <<'PY' || fail "status --json: $(cat "$T/out")"
import json, sys
d = json.load(open(sys.argv[1]))['studies'][0]
ninv, nfail = map(int, open('want.txt').read().split())
assert d['counts']['invalid'] == ninv and d['counts']['failed'] == nfail, d['counts']
assert sum(d['counts'].values()) == d['runs'] == 12, d
st = [f['status'] for f in d['failures']]
assert st.count('invalid') == ninv and st.count('failed') == nfail, st
PY
# the views
run "$S" query --db r/s.db --csv "SELECT status, runs FROM study_status WHERE study = 'mix' ORDER BY status"
grep -q "^invalid,$ninv$" "$T/out" || fail "study_status: $(cat "$T/out")"
run "$S" query --db r/s.db --csv "SELECT count(*) FROM run_summary WHERE status = 'invalid' AND first_error LIKE 'CORE_EINVAL%'"
[ "$(sed -n 2p "$T/out")" = $((ninv + 3)) ] || fail "run_summary: $(cat "$T/out")"
run "$S" query --db r/s.db --csv "SELECT count(DISTINCT run_id) FROM latest_metrics WHERE study = 'mix'"
[ "$(sed -n 2p "$T/out")" = "$ndone" ] || fail "latest_metrics has other runs than the done ones: $(cat "$T/out")"
# the report
run "$S" report mix --db r/s.db --results r -o rep
expect_rc 0 "report"
grep -q '<td class="invalid">invalid</td>' rep/index.html || fail "the report does not show the invalid runs"
# --retry-failed runs them again (the same input: invalid again)
run "$S" run mix.yaml -j 2 --progress off --db r/s.db --results r --retry-failed
expect_rc 1 "--retry-failed"
[ "$(q "SELECT count(*) FROM runs WHERE study = 'mix' AND status = 'invalid' AND attempts = 2")" = "$ninv" ] ||
    fail "--retry-failed did not run the invalid runs again"
# archive and replay with invalid runs in the study
run "$S" archive mix -o mix.tar.gz --db r/s.db --results r
expect_rc 0 "archive of a study with invalid runs"
run "$S" replay mix.tar.gz --into rp -j 2
expect_rc 0 "replay of a study with invalid runs"
# forget --failed takes the invalid runs too, and their files
inv_ids=$(q "SELECT id FROM runs WHERE study = 'mix' AND status = 'invalid'")
run "$S" forget mix --failed --dry-run --db r/s.db --results r
for id in $inv_ids; do grep -q "$id" "$T/out" || fail "forget --failed --dry-run does not list $id: $(cat "$T/out")"; done
run "$S" forget mix --failed --db r/s.db --results r
expect_rc 0 "forget --failed"
[ "$(q "SELECT count(*) FROM runs WHERE study = 'mix' AND status IN ('failed', 'invalid')")" = 0 ] ||
    fail "forget --failed left failed or invalid runs"
[ "$(q "SELECT count(*) FROM runs WHERE study = 'mix'")" = "$ndone" ] || fail "forget --failed removed done runs"
for id in $inv_ids; do ! ls r/mix/$id.* > /dev/null 2>&1 || fail "files of $id left: $(ls r/mix/$id.*)"; done
run "$S" status mix --db r/s.db --results r
grep -q "$ndone done, 0 failed, 0 interrupted" "$T/out" || fail "status after forget: $(cat "$T/out")"
finish
