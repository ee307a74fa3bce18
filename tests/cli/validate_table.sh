# Validate means runnable (issue 16): every file in tests/data/validate
# against a table of its expected messages and exit status.  For each file:
# `suffsim validate FILE` exits as the table says and prints each expected
# fragment on exactly one line (never twice), and no error beyond the table;
# `suffsim run FILE --dry-run` and `suffsim run FILE` print the same errors
# (the same lines), exit the same, and record nothing.  A file in the folder
# without a row in the table fails the test.
. "$(dirname "$0")/lib.sh"
D=$SRC/tests/data/validate
# file <TAB> exit status <TAB> a fragment that one error line must contain
# (one row per expected error; a valid file has one row with an empty fragment)
TABLE=$(cat <<'EOF'
base-and-sweep.yaml	2	2:1: missing required key 'container'
base-and-sweep.yaml	2	container.diameter_dmx: unknown key 'diameter_dmx' (did you mean 'diameter_dmax'?) (every sweep point)
empty-container.yaml	2	9:12: container: give diameter (mm) or diameter_dmax (x D_max) (sweep points 1, 3 of 3)
empty-container.yaml	2	psd.mass_scale: expected a value > 0
empty-container.yaml	2	found 0 (sweep point 2 of 3: psd.mass_scale = 0)
no-mass.yaml	2	6:3: psd.total_mass: the sample's mass (kg) is needed for a pour
sft-steps.yaml	2	10:14: sft.steps: the SFT has one step per fraction: 1..2 for this psd
sweep-95.yaml	2	7:5: psd.fractions: the mass shares sum to 95 %
sweep-95.yaml	2	(sweep point 2 of 2: psd.fractions[1].mass = 45)
sweep-unknown-key.yaml	2	12:30: container.diameter_dmx: unknown key 'diameter_dmx' (did you mean 'diameter_dmax'?) (every sweep point)
two-mistakes.yaml	2	2:1: missing required key 'container'
two-mistakes.yaml	2	4:13: psd.file: cannot use the soil file
two-mistakes.yaml	2	no-such-soil.yaml': cannot open: No such file or directory
type-pour.yaml	2	3:7: type: expected one of: criteria, synthetic, pa, sft, mfba, lattice, st; found the string "pour"
valid-sweep.yaml	0	
EOF
)
# The number of error lines each file must give (rows whose fragments share
# a line count once: empty-container's second and third, sweep-95's two,
# two-mistakes' second and third).
declare -A NERR=([base-and-sweep.yaml]=2 [empty-container.yaml]=2 [no-mass.yaml]=1
                 [sft-steps.yaml]=1 [sweep-95.yaml]=1 [sweep-unknown-key.yaml]=1
                 [two-mistakes.yaml]=2 [type-pour.yaml]=1 [valid-sweep.yaml]=0)
# the error lines of a stderr file: FILE:LINE:COLUMN: ... (the summary left out)
errlines() { grep -E "^[^ ]+\.yaml:[0-9]+:[0-9]+: " "$1" | sort; }
for path in "$D"/*.yaml; do
    f=$(basename "$path")
    rows=$(printf '%s\n' "$TABLE" | awk -F'\t' -v f="$f" '$1 == f')
    if [ -z "$rows" ] || [ -z "${NERR[$f]+x}" ]; then
        fail "$f: no row in the table"
        continue
    fi
    want_rc=$(printf '%s\n' "$rows" | head -1 | cut -f2)
    run "$S" validate "$path"
    expect_rc "$want_rc" "validate $f"
    [ ! -s "$T/out" ] || fail "validate $f printed on stdout: $(head -c 300 "$T/out")"
    errlines "$T/err" > "$T/validate.lines"
    n=$(wc -l < "$T/validate.lines")
    [ "$n" -eq "${NERR[$f]}" ] ||
        fail "validate $f: $n error line(s), expected ${NERR[$f]}: $(cat "$T/err")"
    if [ "${NERR[$f]}" -gt 0 ]; then
        grep -qF "$f: ${NERR[$f]} error" "$T/err" || fail "validate $f: no count of ${NERR[$f]} error(s): $(cat "$T/err")"
    fi
    [ "$(uniq -d "$T/validate.lines")" = "" ] || fail "validate $f printed an error twice: $(uniq -d "$T/validate.lines")"
    while IFS=$'\t' read -r _ _ frag; do
        [ -n "$frag" ] || continue
        c=$(grep -cF -- "$frag" "$T/validate.lines")
        [ "$c" -eq 1 ] || fail "validate $f: '$frag' on $c line(s), expected 1: $(cat "$T/err")"
    done <<< "$rows"
    # run --dry-run: the same errors, the same exit, nothing recorded
    run "$S" run "$path" --dry-run --db "$T/dry/s.db" --results "$T/dry"
    expect_rc "$want_rc" "run --dry-run $f"
    errlines "$T/err" > "$T/dry.lines"
    diff "$T/validate.lines" "$T/dry.lines" > "$T/diff" ||
        fail "run --dry-run $f reports other errors than validate: $(cat "$T/diff")"
    [ ! -e "$T/dry" ] || fail "run --dry-run $f wrote $(ls -R "$T/dry")"
    if [ "$want_rc" -ne 0 ]; then
        # and the run itself refuses it the same way, before recording anything
        run "$S" run "$path" --progress off --db "$T/real/s.db" --results "$T/real"
        expect_rc "$want_rc" "run $f"
        errlines "$T/err" > "$T/run.lines"
        diff "$T/validate.lines" "$T/run.lines" > "$T/diff" ||
            fail "run $f reports other errors than validate: $(cat "$T/diff")"
        if [ -e "$T/real/s.db" ]; then
            nr=$(sqlite3 -readonly "$T/real/s.db" "SELECT count(*) FROM runs" 2>/dev/null || echo 0)
            [ "$nr" = 0 ] || fail "run $f recorded $nr run(s)"
        fi
    else
        grep -q "3 run(s)" "$T/out" || fail "run --dry-run $f does not list its 3 runs: $(head -c 300 "$T/out")"
    fi
done
# the table names no file that is not there
for f in $(printf '%s\n' "$TABLE" | cut -f1 | sort -u); do
    [ -e "$D/$f" ] || fail "the table names $f, which is not in $D"
done
# all files at once: every file's errors, each once, exit 2
run "$S" validate "$D"/*.yaml
expect_rc 2 "validate of every file at once"
[ "$(errlines "$T/err" | uniq -d)" = "" ] || fail "validate of every file printed an error twice"
total=0
for f in "${!NERR[@]}"; do total=$((total + NERR[$f])); done
[ "$(errlines "$T/err" | wc -l)" -eq "$total" ] ||
    fail "validate of every file: $(errlines "$T/err" | wc -l) error lines, expected $total"
finish
