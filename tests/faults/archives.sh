# Hostile archives for `suffsim replay`, the cases tests/sched/archive_replay.sh
# does not cover: a hard link, an absolute symbolic link, a link followed by
# a file through it, a FIFO, a device, a pax header, a member that is not in
# the manifest, a manifest.json in another directory of the study name's length, a manifest that
# lists a missing member or gives another size, '..' and absolute names in a
# plain (not gzip) tar, and a truncated archive.  Each is refused (exit 2)
# with a message naming the member or saying what does not match, and
# nothing is written outside the replay directory.
. "$(dirname "$0")/common.sh"
cat > job.yaml <<'YAML'
study: arc
type: synthetic
synthetic: {duration: 0, particles: 10, frames: 1}
sweep: {parameters: {seed: [1, 2]}}
YAML
"$S" run job.yaml -j 2 --progress off >/dev/null 2>&1 || fail "run failed"
"$S" archive arc -o good.tar.gz >/dev/null 2>&1 || fail "archive failed"
mkdir victim good && tar xzf good.tar.gz -C good
/usr/bin/python3 - "$T" <<'PY'
import hashlib, io, json, os, sys, tarfile
T = sys.argv[1]
base = T + '/good/arc'
def members(extra_manifest=None, drop=None):
    m = json.load(open(base + '/manifest.json'))
    if extra_manifest:
        extra_manifest(m)
    out = [('arc/manifest.json', json.dumps(m).encode())]
    for e in json.load(open(base + '/manifest.json'))['members']:
        if e['name'] != drop:
            out.append((e['name'], open(T + '/good/' + e['name'], 'rb').read()))
    return out
def write(name, items, fmt=tarfile.USTAR_FORMAT, mode='w:gz'):
    with tarfile.open(T + '/' + name, mode, format=fmt) as t:
        for item in items:
            if isinstance(item, tarfile.TarInfo):
                t.addfile(item)
                continue
            n, data = item
            ti = tarfile.TarInfo(n); ti.size = len(data)
            t.addfile(ti, io.BytesIO(data))
def link(name, kind, target=''):
    ti = tarfile.TarInfo(name); ti.type = kind; ti.linkname = target
    return ti
good = members()
write('hardlink.tar.gz', good + [link('arc/hl', tarfile.LNKTYPE, 'arc/job.yaml')])
write('abssym.tar.gz', [link('arc/s', tarfile.SYMTYPE, T + '/victim')] + good)
write('symthrough.tar.gz', [link('arc/runs', tarfile.SYMTYPE, '../../victim')] + good)
write('fifo.tar.gz', good + [link('arc/fifo', tarfile.FIFOTYPE)])
write('device.tar.gz', good + [link('arc/dev', tarfile.CHRTYPE)])
pax = tarfile.TarInfo('arc/notes'); pax.size = 1; pax.pax_headers = {'comment': 'a pax extended header'}
with tarfile.open(T + '/pax.tar.gz', 'w:gz', format=tarfile.PAX_FORMAT) as t:
    t.addfile(pax, io.BytesIO(b'x'))
    for n, data in good:
        ti = tarfile.TarInfo(n); ti.size = len(data); t.addfile(ti, io.BytesIO(data))
write('unlisted.tar.gz', good + [('arc/extra.txt', b'not in the manifest')])
write('otherdir.tar.gz', good + [('xyz/manifest.json', b'{}')])
write('missing.tar.gz', members(drop=[e['name'] for e in json.load(open(base + '/manifest.json'))['members'] if e['name'].endswith('.h5')][0]))
def resize(m):
    m['members'][0]['sha256'] = '0' * 64
write('badsha.tar.gz', members(resize))
write('dotdot.tar', good + [('arc/../../victim/evil', b'x')], mode='w')
write('absolute.tar', good + [(T + '/victim/evil', b'x')], mode='w')
data = open(T + '/good.tar.gz', 'rb').read()
open(T + '/truncated.tar.gz', 'wb').write(data[:len(data) // 2])
PY
for a in hardlink abssym symthrough fifo device pax unlisted otherdir missing badsha dotdot absolute truncated; do
    f=$a.tar.gz
    [ -e "$f" ] || f=$a.tar
    run "$S" replay "$f" --into "r-$a"
    expect_rc 2 "replay of the $a archive"
    not_crashed "replay of the $a archive"
    case $a in
    unlisted | otherdir) want='not in the manifest' ;;
    missing) want='not in the archive' ;;
    badsha) want='does not match the manifest' ;;
    truncated) want='truncated' ;;
    *) want='refused' ;;
    esac
    grep -q "$want" "$T/err" || fail "$a: expected a message with '$want': $(head -c 400 "$T/err")"
done
[ -z "$(ls -A victim)" ] || fail "a hostile archive wrote outside its directory: $(ls -A victim)"
[ -z "$(find . -path ./victim -prune -o -type l -print)" ] || fail "a link was extracted: $(find . -type l)"
# the sound archive still replays
run "$S" replay good.tar.gz --into r-good
expect_rc 0 "replay of the sound archive"
finish
