# Acceptance 4: archive -> replay in a fresh directory reproduces every
# metric bit for bit; a tampered member or a metric that differs is caught;
# crafted archives with '..', absolute paths or symlinks are refused and
# nothing is written outside the target directory.
. "$(dirname "$0")/common.sh"
cat > job.yaml <<'YAML'
study: arch
type: synthetic
synthetic: {duration: 0.01, particles: 30, frames: 2}
sweep:
  parameters:
    seed: [1, 2, 3]
    synthetic.a: [1, 2, 3, 4]
YAML
"$S" run job.yaml -j 2 --progress off >/dev/null 2>&1 || fail "run failed"
"$S" run "$SRC/jobs/examples/criteria-sweep.yaml" -j 2 --progress off >/dev/null 2>&1 || fail "criteria run failed"
"$S" archive arch -o arch.tar.gz >/dev/null || fail "archive failed"
"$S" archive psd1-criteria -o crit.tar.gz >/dev/null || fail "archive of the criteria study failed"
tar tzf arch.tar.gz | grep -q '^arch/manifest.json$' || fail "Debian tar cannot list the archive"
expect_eq "$(tar tzf arch.tar.gz | grep -c '\.h5$')" 12 "HDF5 files in the archive"
mkdir fresh && cd fresh
"$S" replay ../arch.tar.gz --into r >out.txt 2>err.txt || { cat out.txt err.txt; fail "replay failed"; }
grep -q "84 bit-for-bit equal, 0 within tolerance, 0 different, 0 missing" err.txt || { cat err.txt; fail "not every metric equal"; }
expect_eq "$(grep -c '	equal$' out.txt)" 84 "metric lines printed"
"$S" replay ../crit.tar.gz --into c --runs 3 >out.txt 2>err.txt || { cat out.txt err.txt; fail "criteria replay failed"; }
grep -q "3 run(s)" err.txt || fail "--runs 3 did not sample 3 runs"
"$S" replay ../arch.tar.gz --into r >/dev/null 2>&1
expect_eq "$?" 2 "replay into a non-empty directory"
cd ..

# A metric that changed in the archive (manifest updated to match) -> exit 1.
mkdir x && tar xzf arch.tar.gz -C x
sqlite3 x/arch/study.db "UPDATE metrics SET value = value * (1 + 1e-15) WHERE name = 'mean' AND run_id = (SELECT min(id) FROM runs)"
$PY - <<'PY'
import hashlib, json, tarfile, os
m = json.load(open('x/arch/manifest.json'))
for e in m['members']:
    e['sha256'] = hashlib.sha256(open('x/' + e['name'], 'rb').read()).hexdigest()
json.dump(m, open('x/arch/manifest.json', 'w'))
with tarfile.open('changed.tar.gz', 'w:gz', format=tarfile.USTAR_FORMAT) as t:
    t.add('x/arch', arcname='arch')
PY
"$S" replay changed.tar.gz --into ch >out.txt 2>err.txt
expect_eq "$?" 1 "replay of a changed metric"
grep -q "mean.*DIFFERENT" out.txt || { cat out.txt; fail "the changed metric is not reported"; }

# A member that does not match the manifest -> refused.
echo tampered >> x/arch/job.yaml
$PY -c "
import tarfile
with tarfile.open('tampered.tar.gz', 'w:gz', format=tarfile.USTAR_FORMAT) as t: t.add('x/arch', arcname='arch')"
"$S" replay tampered.tar.gz --into tp >out.txt 2>err.txt
expect_eq "$?" 2 "replay of a tampered archive"
grep -q "does not match the manifest" err.txt || { cat err.txt; fail "no clear message for a tampered member"; }

# Crafted archives: '..', absolute path, symlink out of the tree.
mkdir -p victim
$PY - <<'PY'
import io, tarfile
def mk(name, members):
    with tarfile.open(name, 'w:gz', format=tarfile.GNU_FORMAT) as t:
        for m, data, kind in members:
            ti = tarfile.TarInfo(m)
            if kind == 'sym':
                ti.type = tarfile.SYMTYPE; ti.linkname = data; t.addfile(ti)
            else:
                ti.size = len(data); t.addfile(ti, io.BytesIO(data))
mk('dotdot.tar.gz', [('arch/../../victim/evil', b'x', 'f')])
mk('abs.tar.gz', [('/tmp/suffsim-evil-abs', b'x', 'f')])
mk('sym.tar.gz', [('arch/link', '../../victim', 'sym'), ('arch/link/evil', b'x', 'f')])
PY
for a in dotdot abs sym; do
    "$S" replay $a.tar.gz --into "ex-$a" >out.txt 2>err.txt
    expect_eq "$?" 2 "replay of the $a archive"
    grep -q "refused" err.txt || { cat err.txt; fail "$a: no clear refusal"; }
done
[ -z "$(ls victim)" ] || fail "a crafted archive wrote outside its directory"
[ ! -e /tmp/suffsim-evil-abs ] || fail "an absolute member was written"
echo ok
