#!/usr/bin/env bash
# Hostile inputs: a non-YAML file, an empty file, a 50 MB file, deeply nested
# YAML and invalid UTF-8 each give a clear error naming the file and exit 2;
# under valgrind (when installed) with no error and no leak.
. "$(dirname "$0")/lib.sh"
printf '' > "$T/empty.yaml"
head -c 4096 "$S" > "$T/binary.yaml"
printf 'study: [unclosed\n  type: {\n' > "$T/broken.yaml"
yes 'key: value' | head -c 52428800 > "$T/big.yaml"
/usr/bin/env python3 -c "print('a: ' + '[' * 20000 + ']' * 20000)" > "$T/deep.yaml"
printf 'study: x\ntype: criteria\ndescription: caf\xe9\n' > "$T/utf8.yaml"
printf 'study: x\ntype: criteria\npsd: {file: a.yaml}\nx: \xed\xa0\x80\n' > "$T/surrogate.yaml"
printf 'a: &a [x, x, x, x, x, x, x, x]\nb: &b [*a, *a, *a, *a, *a, *a, *a, *a]\nc: [*b, *b, *b, *b, *b, *b, *b, *b]\n' > "$T/laughs.yaml"
declare -A want=(
  [empty]="the file is empty"
  [binary]="not a text file"
  [broken]="not valid YAML"
  [big]="larger than 16 MiB"
  [deep]="nesting deeper than"
  [utf8]="invalid UTF-8"
  [surrogate]="invalid UTF-8"
  [laughs]="cannot tell what this document is"
)
vg=""
if [ -n "${SUFFSIM_NO_VALGRIND:-}" ]; then echo "SUFFSIM_NO_VALGRIND set (sanitizer build): running without valgrind" >&2; fi
if [ -z "${SUFFSIM_NO_VALGRIND:-}" ] && command -v valgrind >/dev/null 2>&1; then
    vg="valgrind -q --error-exitcode=99 --leak-check=full --errors-for-leak-kinds=definite,indirect,possible --show-leak-kinds=definite,indirect,possible"
else
    echo "valgrind not installed: running without it" >&2
fi
for k in "${!want[@]}"; do
    for cmd in validate criteria; do
        run $vg "$S" $cmd "$T/$k.yaml"
        expect_rc 2 "$cmd $k"
        grep -q "$k.yaml" "$T/err" || fail "$cmd $k: the error does not name the file"
        grep -q "${want[$k]}" "$T/err" || fail "$cmd $k: expected '${want[$k]}' in: $(head -c 400 "$T/err")"
        [ ! -s "$T/out" ] || fail "$cmd $k: printed on stdout"
    done
done
finish
