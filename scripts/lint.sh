#!/usr/bin/env bash
# The lint stage of CI (.ci/run runs it before the build): clang-format and cppcheck over
# every C source, and with --tidy clang-tidy over src/.  Prints every finding as
# file:line: ... and exits 1 when there is any (0 when clean, 2 when a tool is missing).
#   scripts/lint.sh [--tidy] [BUILD_DIR]   (default build-lint; only configured, never built)
# The tools are Debian 12's clang-format, clang-tidy and cppcheck
# (scripts/install-deps.sh --test installs them).  cppcheck's suppressions are inline
# (cppcheck-suppress comments, each with its reason beside it); clang-tidy's checks and
# every check left out, each with its reason, are in .clang-tidy; a finding that is a false
# positive is suppressed where it is (NOLINT(check): reason).  CI (.ci/run) runs --tidy.
set -euo pipefail
cd "$(dirname "$0")/.."
tidy=0
if [ "${1:-}" = "--tidy" ]; then
    tidy=1
    shift
fi
build=${1:-build-lint}
jobs=${LINT_JOBS:-2}
tools=(clang-format cppcheck)
if [ "$tidy" = 1 ]; then tools+=(clang-tidy run-clang-tidy); fi
for t in "${tools[@]}"; do
    if ! command -v "$t" > /dev/null; then
        echo "lint: $t not found (scripts/install-deps.sh --test installs it)" >&2
        exit 2
    fi
done
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
mapfile -t files < <(git ls-files '*.c' '*.h' '*.cc')
fail=0
t0=$SECONDS

# 1. clang-format: every file as .clang-format lays it out.
if ! clang-format --dry-run --Werror "${files[@]}" 2> "$tmp/format.log"; then
    grep -E '^[^ ]+:[0-9]+:[0-9]+: ' "$tmp/format.log" | sed 's/: error: /: clang-format: /' || true
    echo "lint: clang-format: the files above differ from .clang-format's layout" \
         "(clang-format -i FILE)" >&2
    fail=1
fi
echo "lint: clang-format done ($((SECONDS - t0)) s)" >&2

# A compilation database (configure only) for cppcheck and clang-tidy, and the one
# generated header the sources include.
cmake -S . -B "$build" -DCMAKE_EXPORT_COMPILE_COMMANDS=ON > "$tmp/configure.log" 2>&1 ||
    { cat "$tmp/configure.log" >&2; exit 2; }
cmake --build "$build" --target suffsim_version_header > /dev/null

# 2. cppcheck: errors, warnings, performance and portability (not its style checks).
t1=$SECONDS
cppcheck --project="$build/compile_commands.json" -j "$jobs" -q --inline-suppr \
    --enable=warning,performance,portability --error-exitcode=1 \
    --suppress='*:/usr/*' -i "$build" \
    --template='{file}:{line}: cppcheck: {severity}: {message} [{id}]' 2> "$tmp/cppcheck.log" ||
    fail=1
if [ -s "$tmp/cppcheck.log" ]; then
    sed "s#^$PWD/##" "$tmp/cppcheck.log"
    fail=1
fi
echo "lint: cppcheck done ($((SECONDS - t1)) s)" >&2

# 3. (--tidy) clang-tidy: bugprone, cert and clang-analyzer checks (.clang-tidy) of every
# source file of src/ and of the project's headers it includes.
if [ "$tidy" = 1 ]; then
    t2=$SECONDS
    tidy_rc=0
    # The compile commands are gcc's: clang does not know some of its -W options
    # (-Wno-format-truncation), which -Werror (CI) would make errors.
    run-clang-tidy -p "$build" -j "$jobs" -quiet -extra-arg=-Wno-unknown-warning-option \
        "$PWD/src/" > "$tmp/tidy.log" 2> "$tmp/tidy.err" ||
        tidy_rc=1
    if sed 's/\x1b\[[0-9;]*m//g' "$tmp/tidy.log" |
        grep -E '^/[^ ]+:[0-9]+:[0-9]+: (warning|error): ' | sort -u |
        sed "s#^$PWD/##; s/: warning: /: clang-tidy: /; s/: error: /: clang-tidy: /" | grep .; then
        fail=1
    elif [ "$tidy_rc" != 0 ]; then
        grep -v -E 'warnings? generated|^Suppressed|^Use -header-filter' "$tmp/tidy.err" >&2 || true
        fail=1
    fi
    echo "lint: clang-tidy done ($((SECONDS - t2)) s)" >&2
fi

if [ "$fail" != 0 ]; then
    echo "lint: FAILED (findings above)" >&2
    exit 1
fi
echo "lint: clean ($((SECONDS - t0)) s)" >&2
