#!/usr/bin/env bash
# The command line: --help, --version, per-command help, unknown commands.
. "$(dirname "$0")/lib.sh"
run "$S" --help
expect_rc 0 "--help"
grep -q 'usage: suffsim <command>' "$T/out" || fail "--help text"
cp "$T/out" "$T/help"
for c in validate criteria; do
    grep -q "^  $c " "$T/help" || fail "--help does not list $c"
    run "$S" $c --help
    expect_rc 0 "$c --help"
    grep -q "usage: suffsim $c" "$T/out" || fail "$c --help text"
done
run "$S" --version
expect_rc 0 "--version"
grep -Eq '^suffsim [0-9]+\.[0-9]+\.[0-9]+ \(commit [0-9a-f]+(-dirty)?|unknown\)' "$T/out" || fail "version line: $(cat "$T/out")"
run "$S" critera x
expect_rc 2 "unknown command"
grep -q "did you mean 'criteria'" "$T/err" || fail "no suggestion for a typo"
run "$S"
expect_rc 2 "no command"
run "$S" validate --bogus x
expect_rc 2 "unknown option"
finish
