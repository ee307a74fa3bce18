# Resumable DEM runs (issue 13): an SFT of three steps is run once without a
# break; then again with a checkpoint every 0.3 s of wall time, its
# scheduler SIGKILLed at random moments (and once stopped with SIGINT) and
# started again each time, until it is done.  The resumed run must end with
# the same world state (its SHA-256 per step), the same metrics and cells
# and the same HDF5 datasets bit for bit.  A truncated checkpoint and one of
# another build are reported and the run starts over, to the same result;
# `suffsim status` shows where a stopped run will go on from.
. "$(dirname "$0")/common.sh"
cat > job.yaml <<YAML
study: ckpt
type: sft
psd:
  file: $SRC/jobs/soils/psd2.yaml
  mass_scale: 0.1
  truncate: {below: 4.0, rule: lump}
container: {diameter_dmax: 3}
deposition: {method: pluviation, pluviation: {rate: 0.2}}
compaction: {stress: 20}
measure:
  sections: {spacing_dmax: 0.5, px_per_dmax: 10, max_div: 3}
sft: {steps: 3}
output: {frame_every: 0.5, dump: liggghts}
YAML
# the same numbers: metrics and cells (incl. the world_state hashes)
dump_db() {
    "$S" query --db "$1" "SELECT name, value FROM metrics ORDER BY name" >"$2"
    "$S" query --db "$1" "SELECT tbl, row, col, value, text FROM cells ORDER BY 1, 2, 3" >>"$2"
}
SUFFSIM_CHECKPOINT_EVERY=0 "$S" run job.yaml -j 1 --progress off --db ref/db --results ref \
    >ref.txt 2>&1 || { cat ref.txt; fail "the uninterrupted run failed"; }
dump_db ref/db ref.tab
[ "$(grep -c sha256 ref.tab)" = 3 ] || fail "no world_state hash per step in the reference"
ls ref/ckpt/*.ckpt* >/dev/null 2>&1 && fail "a run without checkpoints left checkpoint files"

seed=${KILL_SEED:-$RANDOM}
RANDOM=$seed
echo "kill moments drawn with seed $seed (KILL_SEED=$seed reproduces them)"
export SUFFSIM_CHECKPOINT_EVERY=0.3
resumed=0
for round in $(seq 1 40); do
    [ "$("$S" query --db res/db "SELECT status FROM runs" 2>/dev/null | sed -n 2p)" = done ] && break
    "$S" run job.yaml -j 1 --progress off --db res/db --results res >round.txt 2>&1 &
    pid=$!
    sleep "$((1 + RANDOM % 2)).$(printf '%03d' $((RANDOM % 1000)))"
    if [ "$round" = 3 ]; then
        kill -INT "$pid" 2>/dev/null # stopped: the run writes a checkpoint as it stops
        wait "$pid"
        ls res/ckpt/*.ckpt >/dev/null 2>&1 || fail "a stopped run left no checkpoint"
        "$S" status ckpt --db res/db --results res >status.txt 2>&1
        grep -q "goes on from its checkpoint: SFT step" status.txt ||
            { cat status.txt; fail "status does not show the checkpoint's progress"; }
    else
        pkill -9 -P "$(pgrep -P "$pid" | head -1)" 2>/dev/null # the worker
        kill -9 "$pid" 2>/dev/null
        wait "$pid" 2>/dev/null
    fi
    grep -qh "resumed from its checkpoint" res/ckpt/*.log 2>/dev/null && resumed=$((resumed + 1))
done
"$S" run job.yaml -j 1 --progress off --db res/db --results res >final.txt 2>&1 ||
    { cat final.txt; fail "the last run failed"; }
[ "$resumed" -ge 2 ] || fail "only $resumed attempts went on from a checkpoint (need >= 2)"
dump_db res/db res.tab
diff ref.tab res.tab >diff.txt || { head -20 diff.txt; fail "the resumed run differs from the uninterrupted one"; }
ls res/ckpt/ | grep -q 'ckpt\|\.tmp\.' && fail "checkpoint or temporary files left: $(ls res/ckpt)"
cmp <(grep -v '^ITEM: TIMESTEP' ref/ckpt/*.dump) <(grep -v '^ITEM: TIMESTEP' res/ckpt/*.dump) ||
    fail "the dumps differ"
if [ -x "$PY" ] && "$PY" -c 'import h5py' 2>/dev/null; then
    "$PY" - ref/ckpt/*.h5 res/ckpt/*.h5 <<'PY' || fail "the HDF5 files differ"
import sys, h5py, numpy as np
def walk(g, p=''):
    out = {}
    for k, v in g.items():
        out.update({p + '/' + k: v[()]} if isinstance(v, h5py.Dataset) else walk(v, p + '/' + k))
    return out
a, b = (walk(h5py.File(f, 'r')) for f in sys.argv[1:3])
assert sorted(a) == sorted(b), (sorted(a), sorted(b))
assert all(np.array_equal(a[k], b[k]) for k in a), [k for k in a if not np.array_equal(a[k], b[k])]
print('HDF5: %d datasets equal' % len(a))
PY
fi

# A checkpoint that cannot be read: the run starts over, to the same result.
for bad in truncate build; do
    rm -rf bad
    "$S" run job.yaml -j 1 --progress off --db bad/db --results bad >bad.txt 2>&1 &
    pid=$!
    sleep 2.5
    kill -INT "$pid"
    wait "$pid"
    c=$(ls bad/ckpt/*.ckpt)
    if [ "$bad" = truncate ]; then
        head -c $(($(stat -c %s "$c") / 2)) "$c" >c.tmp && mv c.tmp "$c"
    else
        sed -i '2s/^build\t.*/build\tsuffsim 0.0.0\t0000000/' "$c"
    fi
    "$S" run job.yaml -j 1 --progress off --db bad/db --results bad >bad.txt 2>&1 ||
        { cat bad.txt; fail "$bad checkpoint: the run failed"; }
    grep -q "cannot be used" bad/ckpt/*.log || fail "$bad checkpoint: not reported"
    dump_db bad/db bad.tab
    diff -q ref.tab bad.tab >/dev/null || fail "$bad checkpoint: the run that started over differs"
done
echo "checkpoints: $resumed attempts resumed, the result equal to the uninterrupted run's; a" \
     "truncated checkpoint and one of another build reported and the run started over"
