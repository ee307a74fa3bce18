# The run ids of every job in jobs/ (issue 15, acceptance 1): a run id is
# the hash of the run's resolved parameters, schema defaults included, so a
# refactor that moves a default, renames a key or changes how a job is
# resolved changes them, and every database and archive of that job would
# see new runs.  tests/data/run-ids.txt holds the ids as `suffsim run JOB
# --dry-run` gave them at commit 4f834c3 (and, for jobs added since, at
# their first commit); a change that means to change ids rewrites the file
# with SUFFSIM_RUN_IDS_WRITE=1 and says why in its commit message.
. "$(dirname "$0")/lib.sh"
want="$SRC/tests/data/run-ids.txt"
got="$T/run-ids.txt"
cd "$SRC/jobs" || exit 1
for j in *.yaml; do
    run "$S" run "$j" --dry-run
    expect_rc 0 "dry run of jobs/$j"
    awk -v j="$j" 'NR > 1 && $1 ~ /^[0-9a-f]+$/ { print j, $1 }' "$T/out" | sort >>"$got"
    [ -s "$T/out" ] && [ "$(awk 'NR > 1' "$T/out" | wc -l)" -gt 0 ] || fail "jobs/$j: no runs"
done
if [ "${SUFFSIM_RUN_IDS_WRITE:-0}" = 1 ] && [ "$fails" -eq 0 ]; then
    cp "$got" "$want"
    echo "wrote $want"
fi
[ -s "$want" ] || fail "no $want (SUFFSIM_RUN_IDS_WRITE=1 writes it)"
if ! diff "$want" "$got" >"$T/diff"; then
    fail "run ids differ from tests/data/run-ids.txt (< recorded, > now): $(head -20 "$T/diff")"
fi
[ "$(wc -l <"$got")" -ge 250 ] || fail "only $(wc -l <"$got") runs in jobs/"
finish
