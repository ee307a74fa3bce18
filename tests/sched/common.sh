# Shared by the run engine's shell tests: a scratch directory, the binary,
# and small assertions.  Every failure prints what was expected and exits 1.
set -u
S=$(realpath "${SUFFSIM_BINARY:?SUFFSIM_BINARY is not set}")
SRC=${SUFFSIM_SOURCE_DIR:?SUFFSIM_SOURCE_DIR is not set}
PY=/usr/bin/python3
T=$(mktemp -d "${TMPDIR:-/tmp}/suffsim-sched-XXXXXX")
trap 'rm -rf "$T"' EXIT
cd "$T"

fail() { echo "FAIL: $*" >&2; exit 1; }
# q SQL: one value from the database (read-only, through suffsim query)
q() { "$S" query --db "${DB:-results/suffsim.db}" "$1" | sed -n 2p; }
expect_eq() { [ "$1" = "$2" ] || fail "$3: expected '$2', found '$1'"; }
