#!/usr/bin/env bash
# The unit tests under valgrind (memcheck, full leak check): every C test
# case of the build whose Release run took less than MAX_S seconds (from
# ctest's cost data, so run the suite once first), two at a time.  A
# memcheck error or a definite leak fails the case; the summary names each
# failing case and its log.  The slower cases (pours, the 1e6-particle
# extremes, determinism runs) take hours under valgrind and are left out:
# the script prints how many, and the ASan/UBSan pass of .ci/run covers
# them.  So are the cases labelled no-valgrind (the reason is where the label
# is set).
#   tests/valgrind/run-suite.sh BUILD_DIR [MAX_S]
set -uo pipefail
build=${1:?usage: run-suite.sh BUILD_DIR [MAX_S]}
max_s=${2:-0.5}
cost="$build/Testing/Temporary/CTestCostData.txt"
[ -f "$cost" ] || { echo "run-suite: no $cost: run ctest in $build first" >&2; exit 2; }
command -v valgrind >/dev/null || { echo "run-suite: valgrind is not installed" >&2; exit 2; }
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
ctest --test-dir "$build" --show-only=json-v1 > "$out/tests.json" || exit 2
/usr/bin/python3 - "$out/tests.json" "$cost" "$max_s" > "$out/list" <<'PY' || exit 2
import json, sys
tests = json.load(open(sys.argv[1]))['tests']
cost = {}
for line in open(sys.argv[2]):
    f = line.split()
    if len(f) == 3:
        cost[f[0]] = float(f[2])
limit, picked, slow = float(sys.argv[3]), 0, 0
for t in tests:
    cmd = t.get('command') or []
    # C test cases: <build>/tests/<mod>/test_<mod> <case>
    if len(cmd) != 2 or '/tests/' not in cmd[0] or not cmd[0].rsplit('/', 1)[-1].startswith('test_'):
        continue
    env = [p['value'] for p in t.get('properties', []) if p['name'] == 'ENVIRONMENT']
    labels = [l for p in t.get('properties', []) if p['name'] == 'LABELS' for l in p['value']]
    if 'no-valgrind' in labels:  # see the label's reason where it is set
        continue
    if cost.get(t['name'], 1e9) >= limit:
        slow += 1
        continue
    picked += 1
    print(t['name'], cmd[0], cmd[1], ';'.join(env[0]) if env else '', sep='\t')
print(f"run-suite: {picked} test cases under valgrind, {slow} slower ones left out", file=sys.stderr)
PY
export out
one() {
    IFS=$'\t' read -r name bin case env <<< "$1"
    local log="$out/$name.log"
    (
        IFS=';'
        for kv in $env; do export "$kv"; done
        export SUFFSIM_NO_VALGRIND=1 OMP_NUM_THREADS=2
        timeout 600 valgrind --error-exitcode=99 --leak-check=full --errors-for-leak-kinds=definite \
            --quiet "$bin" "$case" > "$log" 2>&1
    )
    local rc=$?
    if [ $rc -eq 0 ]; then echo "ok $name"; else echo "FAIL $name (exit $rc)"; fi
}
export -f one
t0=$(date +%s)
tr '\n' '\0' < "$out/list" | xargs -0 -P 2 -I{} bash -c 'one "$@"' _ {} > "$out/results"
fails=$(grep -c '^FAIL' "$out/results")
echo "run-suite: $(grep -c '^ok' "$out/results") clean, $fails failed, $(( $(date +%s) - t0 )) s"
if [ "$fails" -ne 0 ]; then
    grep '^FAIL' "$out/results"
    for n in $(grep '^FAIL' "$out/results" | awk '{print $2}'); do
        echo "---- $n"; tail -40 "$out/$n.log"
    done
    exit 1
fi
