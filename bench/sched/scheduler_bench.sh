#!/bin/bash
# Scheduler overhead (issue 3, acceptance 6): 1,000 runs of a no-op synthetic
# job (duration 0, one sample, no HDF5 file) through `suffsim run` on all
# cores; the target is under 30 s.  Each run costs a fork, a result file, two
# SQLite commits and the bookkeeping, so this measures the engine alone.
#
#   bench/sched/scheduler_bench.sh [--smoke] [--binary PATH] [-j N]
#
# --smoke runs 100 runs and only checks that the bench works (ctest label
# bench-smoke); it asserts no timing.
set -eu
BIN=${SUFFSIM_BINARY:-}
N=1000
JOBS=""
while [ $# -gt 0 ]; do
    case "$1" in
        --smoke) N=100 ;;
        --binary) BIN=$2; shift ;;
        -j) JOBS="-j $2"; shift ;;
        *) echo "usage: $0 [--smoke] [--binary PATH] [-j N]" >&2; exit 2 ;;
    esac
    shift
done
if [ -z "$BIN" ]; then
    BIN=$(cd "$(dirname "$0")/../.." && pwd)/build/src/cli/suffsim
fi
BIN=$(realpath "$BIN")
T=$(mktemp -d "${TMPDIR:-/tmp}/suffsim-bench-XXXXXX")
trap 'rm -rf "$T"' EXIT
cd "$T"
if [ "$N" = 1000 ]; then seeds=$(seq -s, 1 10); else seeds=1; fi
cat > noop.yaml <<YAML
study: bench-noop
type: synthetic
synthetic: {duration: 0, samples: 1, particles: 0}
sweep:
  parameters:
    seed: [$seeds]
    synthetic.a: [1, 2, 3, 4, 5, 6, 7, 8, 9, 10]
    synthetic.b: [1, 2, 3, 4, 5, 6, 7, 8, 9, 10]
YAML
planned=$("$BIN" run noop.yaml --dry-run | sed -n 1p)
t0=$(date +%s.%N)
"$BIN" run noop.yaml $JOBS --progress off --json >summary.json 2>err.txt || { cat err.txt; exit 1; }
t1=$(date +%s.%N)
done_=$("$BIN" query "SELECT count(*) FROM runs WHERE status = 'done'" | sed -n 2p)
[ "$done_" = "$N" ] || { echo "expected $N done runs, found $done_" >&2; exit 1; }
wall=$(echo "$t1 - $t0" | bc -l)
printf '%s\n%d no-op runs in %.2f s (%.1f runs/s, %.1f ms per run), %s cores%s\n' \
    "$planned" "$N" "$wall" "$(echo "$N / $wall" | bc -l)" "$(echo "1000 * $wall / $N" | bc -l)" \
    "$(nproc)" "${JOBS:+, $JOBS}"
if [ "$N" = 1000 ]; then
    awk -v w="$wall" 'BEGIN { if (w < 30) print "PASS: under 30 s"; else { print "FAIL: 30 s or more"; exit 1 } }'
fi
