#!/usr/bin/env bash
# `suffsim criteria` on degenerate soils (issue 7): one fraction, one
# diameter (zero-width range), a zero-mass fraction, no mass at all, no
# fractions.  Each gives a table and valid JSON without NaN/Inf, or exit 2
# with a message naming the problem; one verdict line per case.
. "$SUFFSIM_SOURCE_DIR/tests/cli/lib.sh"
PY=/usr/bin/python3
[ -x $PY ] || PY=python3
soil() { # name, fractions block
    printf 'name: %s\ndensity: 2650\nfractions:\n%s\n' "$1" "$2" >"$T/$1.yaml"
}
soil one '  - {name: F1, range: [1, 2], d_rep: 1, mass: 100}'
soil single '  - {name: F1, d: 1, d_rep: 1, mass: 100}'
soil zerofrac '  - {name: F1, range: [2, 4], d_rep: 2, mass: 100}
  - {name: F2, range: [0.5, 1], d_rep: 0.5, mass: 0}'
soil nomass '  - {name: F1, range: [1, 2], d_rep: 1, mass: 0}'
printf 'name: empty\ndensity: 2650\nfractions: []\n' >"$T/empty.yaml"

for s in one single zerofrac; do
    run "$S" criteria "$T/$s.yaml"
    expect_rc 0 "criteria $s"
    grep -qiE '(^|[^a-z])(nan|inf)([^a-z]|$)' "$T/out" && fail "$s: NaN/Inf in the table"
    run "$S" criteria --json "$T/$s.yaml"
    expect_rc 0 "criteria --json $s"
    $PY - "$T/out" >"$T/verdicts" <<'PYEOF' || fail "$s: JSON invalid or not finite"
import json, math, sys
def const(c):
    raise ValueError("non-finite number " + c)
j = json.load(open(sys.argv[1]), parse_constant=const)
def walk(x):
    if isinstance(x, float):
        assert math.isfinite(x), x
    elif isinstance(x, dict):
        for v in x.values(): walk(v)
    elif isinstance(x, list):
        for v in x: walk(v)
walk(j)
print(" ".join("%s:%s" % (k, v) for k, v in sorted(j["table_1_1"].items())))
PYEOF
    echo "extremes: suffsim criteria, soil '$s' -> exit 0, $(cat "$T/verdicts" 2>/dev/null) (bounded result)"
done
for s in nomass empty; do
    run "$S" criteria "$T/$s.yaml"
    expect_rc 2 "criteria $s"
    [ -s "$T/err" ] || fail "$s: exit 2 without a message"
    grep -q "$s.yaml" "$T/err" || fail "$s: the message does not name the file"
    echo "extremes: suffsim criteria, soil '$s' -> error exit 2 '$(head -1 "$T/err")' (clear error)"
done
finish
