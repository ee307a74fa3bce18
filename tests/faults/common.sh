# Shared by the fault tests: tests/cli/lib.sh (run, expect_rc, fail, finish,
# $S, $SRC, $T) plus mounts that are undone on exit and database checks.
. "$(dirname "$0")/../cli/lib.sh"
S=$(realpath "$S")
cd "$T"
MOUNTS=()
cleanup() {
    for m in "${MOUNTS[@]}"; do umount -l "$m" 2>/dev/null; done
    rm -rf "$T"
}
trap cleanup EXIT
# small_fs DIR SIZE: a tmpfs of SIZE at DIR, or exit 77 (skipped) saying why.
small_fs() {
    mkdir -p "$1"
    if ! mount -t tmpfs -o "size=$2" tmpfs "$1" 2>"$T/mount.err"; then
        echo "SKIP: cannot mount a tmpfs (needs root and mount rights): $(cat "$T/mount.err")"
        exit 77
    fi
    MOUNTS+=("$1")
}
# not_crashed WHAT: the last `run` ended by itself (no signal, no sanitizer).
not_crashed() {
    [ "$rc" -lt 128 ] || fail "$1: killed by a signal (exit $rc)"
    ! grep -q 'Sanitizer\|runtime error' "$T/err" || fail "$1: sanitizer report: $(head -c 400 "$T/err")"
}
# names FILE WHAT: stderr of the last `run` names FILE (its base name).
names() { grep -qF "$(basename "$1")" "$T/err" || fail "$2: the message does not name $1: $(head -c 400 "$T/err")"; }
# db_consistent DB RESULTS: integrity_check ok, every h5_path is a complete
# run file (h5dump reads it, it has its frames), no temporary file is named.
db_consistent() {
    local ic
    ic=$(sqlite3 -readonly "$1" "PRAGMA integrity_check" 2>&1)
    [ "$ic" = ok ] || fail "integrity_check of $1: $ic"
    local n
    n=$(sqlite3 -readonly "$1" "SELECT count(*) FROM (SELECT run_id, name FROM metrics GROUP BY run_id, name HAVING count(*) > 1)")
    [ "$n" = 0 ] || fail "$n duplicated metrics in $1"
    n=$(sqlite3 -readonly "$1" "SELECT count(*) FROM runs WHERE h5_path LIKE '%.tmp.%' OR (h5_path IS NOT NULL AND status <> 'done')")
    [ "$n" = 0 ] || fail "$n runs point to a temporary or unfinished HDF5 file in $1"
    while read -r f; do
        [ -n "$f" ] || continue
        [ -f "$f" ] || { fail "the database names $f, which is missing"; continue; }
        h5dump -H "$f" >/dev/null 2>&1 || fail "the database names $f, which h5dump cannot read"
    done < <(sqlite3 -readonly "$1" "SELECT h5_path FROM runs WHERE h5_path IS NOT NULL")
}
