# Progress people can read (issue 16, acceptance 5): a two-run SFT study run
# off a terminal (stderr to a file) with plain progress lines every report
# (--progress-every 0).  The lines must name each run's phase and its SFT
# step ("step 1 of 2: ...", "step 2 of 2: ..."), its simulated time and
# particle-steps; the study's fraction (by particle-steps) and every run's
# fraction must never go backwards, and the ETA must be known before the
# first run has finished.  The checker is shown to reject lines whose
# fraction goes back (the old SFT progress: 50 %, 100 %, then 50 % again).
. "$(dirname "$0")/common.sh"
cat > sft.yaml <<YAML
study: progress
type: sft
psd:
  file: $SRC/jobs/soils/psd2.yaml
  mass_scale: 0.05
  truncate: {below: 4.0, rule: lump}
container: {diameter_dmax: 3}
deposition: {method: pluviation, pluviation: {rate: 0.2}}
compaction: {stress: 20}
measure: {sections: {enabled: false}}
sft: {steps: 2}
sweep:
  parameters:
    seed: [1, 2]
YAML

cat > check.py <<'PY'
"""Check suffsim run's plain progress lines (stderr of --progress plain)."""
import re
import sys

STUDY = re.compile(r"^suffsim run: (\d+)/(\d+) finished \(done \d+, failed \d+, interrupted \d+\), "
                   r"\d+ running, (?:([\d.]+) % \([\d.]+(?: [kMGTP])? particle-steps\), )?"
                   r"[\d.]+ (?:s|min \d+ s|h) elapsed, ETA (.*)$")
RUN = re.compile(r"^suffsim run:   run ([0-9a-f]{8})(?: ([\d.]+) %)?(?:, (.*?))?(?:, t = ([\d.e+-]+) s)?"
                 r"(?:, ([\d.]+(?: [kMGTP])?) particle-steps)?(?:, | )[\d.]+ (?:s|min|h).*$")


def fail(msg):
    print("FAIL: " + msg)
    sys.exit(1)


lines = open(sys.argv[1]).read().splitlines()
study, last_study, runs, phases, eta_early, nrun = [], -1.0, {}, set(), False, 0
for ln in lines:
    m = STUDY.match(ln)
    if m:
        if m.group(3) is not None:
            f = float(m.group(3))
            if f < last_study:
                fail("the study's fraction went back from %.1f %% to %.1f %%: %s" % (last_study, f, ln))
            last_study = f
            study.append(f)
        if m.group(1) == "0" and m.group(4) != "?":
            eta_early = True
        continue
    m = RUN.match(ln)
    if m:
        nrun += 1
        rid, f, phase = m.group(1), m.group(2), m.group(3)
        if f is not None:
            f = float(f)
            if f < runs.get(rid, -1.0):
                fail("run %s's fraction went back from %.1f %% to %.1f %%: %s" % (rid, runs[rid], f, ln))
            runs[rid] = f
        if phase:
            phases.add(phase)
        if phase and m.group(4) is None:
            fail("a run's line without its simulated time: " + ln)
        if phase and m.group(5) is None:
            fail("a run's line without its particle-steps: " + ln)
        continue
    if ln.startswith("suffsim run:"):
        fail("a progress line the checker does not know: " + ln)
if not study:
    fail("no study line with the fraction of the work")
if study[-1] != 100.0:
    fail("the last study line is at %.1f %%, not 100 %%" % study[-1])
if len(runs) != 2:
    fail("expected lines of two runs, found %d (%s)" % (len(runs), ", ".join(sorted(runs))))
for k in (1, 2):
    if not any(p.startswith("step %d of 2: " % k) for p in phases):
        fail("no phase of step %d of 2 among: %s" % (k, sorted(phases)))
names = {re.sub(r"^step \d of \d: ", "", p).split(" ")[0] for p in phases}
unknown = names - {"insert", "pour", "settle", "compact", "unload", "done"}
if unknown:
    fail("phases the docs do not name: %s" % sorted(unknown))
# which phases a line catches depends on the machine's speed; the grains
# are inserted for most of a step, and something follows
if "insert" not in names or len(names) < 2:
    fail("expected the phase insert and another one, found: %s" % sorted(names))
if not eta_early:
    fail("no ETA before the first run finished (ETA ? throughout)")
print("%d study lines, %d run lines, phases: %s" % (len(study), nrun, ", ".join(sorted(names))))
PY

"$S" run sft.yaml -j 1 --progress plain --progress-every 0 >out.txt 2>err.txt ||
    { cat out.txt err.txt; fail "the two-run SFT study failed"; }
grep -q "2 done now" out.txt || fail "expected both runs done: $(cat out.txt)"
$PY check.py err.txt || { cat err.txt; fail "the progress lines (above) are not as they should be"; }

# the checker fails on a fraction going back, of a run and of the study
grep -m1 "step 2 of 2" err.txt >back.txt
grep -m1 "step 1 of 2" err.txt >>back.txt
cat err.txt >>back.txt
$PY check.py back.txt >back.out && fail "the checker accepted a run's fraction going back"
grep -q "fraction went back" back.out || fail "the checker failed for another reason: $(cat back.out)"
awk '/% \(/ && !s {s = $0} {print} END {print s}' err.txt >back2.txt
$PY check.py back2.txt >back2.out && fail "the checker accepted the study's fraction going back"
grep -q "study's fraction went back" back2.out || fail "the checker failed for another reason: $(cat back2.out)"

# the lines come every S seconds: with the default 10 s this short study
# gets one block at the start and one at the end
"$S" run sft.yaml -j 2 --db again.db --progress plain >out2.txt 2>err2.txt ||
    { cat out2.txt err2.txt; fail "the study failed the second time"; }
n=$(grep -c "finished (done" err2.txt)
[ "$n" -le 3 ] || fail "--progress-every defaults to 10 s, found $n study lines in a few seconds"

# --progress-every takes seconds
"$S" run sft.yaml --progress-every soon >bad.txt 2>&1
expect_eq "$?" 2 "--progress-every soon"
grep -q "progress-every" bad.txt || fail "no message for a bad --progress-every: $(cat bad.txt)"
"$S" run --help | grep -q -- "--progress-every S" || fail "--progress-every is not in run --help"
echo "ok"
