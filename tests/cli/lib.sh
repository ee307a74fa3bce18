# Helpers for the CLI test scripts.
set -u
S=${SUFFSIM_BINARY:?SUFFSIM_BINARY must name the suffsim binary}
SRC=${SUFFSIM_SOURCE_DIR:?}
T=$(mktemp -d)
trap 'rm -rf "$T"' EXIT
fails=0
fail() { echo "FAILED: $*" >&2; fails=$((fails + 1)); }
# run CMD... : sets rc, out (stdout file), err (stderr file)
run() { "$@" >"$T/out" 2>"$T/err"; rc=$?; }
expect_rc() { [ "$rc" -eq "$1" ] || fail "$2: exit $rc, expected $1; stderr: $(head -c 600 "$T/err")"; }
finish() { if [ "$fails" -ne 0 ]; then echo "$fails check(s) failed" >&2; exit 1; fi; echo "all checks passed"; }
