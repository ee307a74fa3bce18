# Self-describing HDF5 run files (issue 16): real runs - a synthetic job
# (frames with velocities and contacts, a 1-D series), a tiny pour with
# sections, and a two-step SFT (pluviation, compaction, frames while the
# engine runs: step-prefixed n x 2 series of the plate, the mass and v_eq) -
# are opened with /usr/bin/python3 + h5py, no suffsim code, by
# h5_self_describing.py: every attribute is a str (only the frames' `time` is
# a number), every dataset has a known `units` attribute, every series has
# `columns` and `units` with one entry per column.  The same check rejects a
# file written before issue 16 (bytes attributes, no units), so it can fail.
# Every series name the packing protocols emit has a unit in h5run.c's table.
# New files and old ones pass suffsim's own reader (`suffsim archive` and
# `replay` check each run file).
. "$(dirname "$0")/../cli/lib.sh"
cd "$T"
PY=/usr/bin/python3
CHECK=$SRC/tests/io/h5_self_describing.py
$PY -c "import h5py" 2>/dev/null || { echo "SKIP: /usr/bin/python3 has no h5py"; exit 77; }
cat > synthetic.yaml <<'YAML'
study: h5-synthetic
type: synthetic
synthetic: {duration: 0, particles: 30, frames: 3}
YAML
cat > pa.yaml <<YAML
study: h5-pa
type: pa
psd:
  file: $SRC/jobs/soils/psd2.yaml
  mass_scale: 0.05
  truncate: {below: 4.0, rule: lump}
container: {diameter_dmax: 3}
compaction: {stress: 0}
measure:
  sections: {spacing_dmax: 0.5, px_per_dmax: 10, max_div: 3}
YAML
cat > sft.yaml <<YAML
study: h5-sft
type: sft
psd:
  file: $SRC/jobs/soils/psd2.yaml
  mass_scale: 0.05
  truncate: {below: 4.0, rule: lump}
container: {diameter_dmax: 3}
deposition: {method: pluviation, pluviation: {rate: 0.2}}
compaction: {stress: 20}
measure:
  sections: {spacing_dmax: 0.5, px_per_dmax: 10, max_div: 3}
sft: {steps: 2}
output: {frame_every: 0.5}
YAML
for j in synthetic pa sft; do
    run "$S" run $j.yaml -j 1 --progress off --db r/s.db --results r
    expect_rc 0 "suffsim run $j.yaml"
done
files=$(sqlite3 -readonly r/s.db "SELECT h5_path FROM runs WHERE h5_path IS NOT NULL ORDER BY study")
[ "$(echo "$files" | grep -c '\.h5$')" = 3 ] || fail "expected three run files, found: $files"
# shellcheck disable=SC2086
$PY "$CHECK" --all-kinds $files >check.txt 2>&1 || fail "the run files are not self-describing:
$(head -20 check.txt)"
tail -1 check.txt

# The check can fail: a real file of before issue 16 (the fuzz corpus's) has
# fixed-length byte-string attributes and no units.
old=$SRC/tests/fuzz/corpus/h5run/synthetic-3-particles-2-frames.h5
$PY "$CHECK" "$old" >old.txt 2>&1 && fail "the check passed a run file of before issue 16"
grep -q '@run_id is bytes' old.txt || fail "a bytes attribute went unnoticed: $(head -3 old.txt)"
grep -q 'position has no units' old.txt || fail "a dataset without units went unnoticed: $(head -3 old.txt)"

# Every series the packing protocols (src/pack) and the job types (src/sched)
# write has its unit in io_h5run_units' table, not only those these runs hit
# (layer_height, pressure, ...): a new series without one fails here.
names=$( (grep -ohE 'series\([^"]*"[a-z_]+"' "$SRC"/src/pack/*.c | grep -oE '"[a-z_]+"'
          grep -ohE '"/series/[a-z_]+"' "$SRC"/src/sched/*.c | sed 's,/series/,,') | sort -u)
[ "$(echo "$names" | wc -l)" -ge 8 ] || fail "found only these series names in src/: $names"
for n in $names; do
    grep -qE "\{$n, \"[^\"]+\"\}" "$SRC/src/io/h5run.c" || fail "series $n has no unit in src/io/h5run.c"
done

# suffsim's own reader (h5check.c) takes the new files and the old ones
run "$S" archive h5-sft -o sft.tar.gz --db r/s.db --results r
expect_rc 0 "suffsim archive of the new files"
run "$S" replay sft.tar.gz --into replay-sft -j 1
expect_rc 0 "suffsim replay of the new files"
syn=$(echo "$files" | grep h5-synthetic)
cp "$old" "$syn"
run "$S" archive h5-synthetic -o old.tar.gz --db r/s.db --results r
expect_rc 0 "suffsim archive of a run file of before issue 16"
run "$S" replay old.tar.gz --into replay-old -j 1
expect_rc 0 "suffsim replay of a run file of before issue 16"
finish
