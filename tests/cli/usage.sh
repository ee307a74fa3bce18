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
# Numbers of options are read whole: junk after them is an error, not ignored
# (strtol stopped at it and the rest was dropped).
run "$S" status --failures 3x
expect_rc 2 "status --failures 3x"
grep -q "a count, not '3x'" "$T/err" || fail "status --failures 3x: $(cat "$T/err")"
run "$S" replay none.tar.gz --seed 7y
expect_rc 2 "replay --seed 7y"
grep -q "not '7y'" "$T/err" || fail "replay --seed 7y: $(cat "$T/err")"
run "$S" replay none.tar.gz -j 2z
expect_rc 2 "replay -j 2z"
finish
