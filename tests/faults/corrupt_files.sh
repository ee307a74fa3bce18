# Corrupt and truncated HDF5 run files and databases: every command that
# reads them (archive and replay read run files; status, query, archive, run
# and replay read the database) says which file is damaged and exits
# non-zero, without a crash or a sanitizer report.
. "$(dirname "$0")/common.sh"
# noise N SEED: N pseudo-random bytes, the same every time (reproducible damage)
noise() { /usr/bin/python3 -c "import random, sys; random.seed($2); sys.stdout.buffer.write(bytes(random.getrandbits(8) for _ in range($1)))"; }
cat > job.yaml <<'YAML'
study: dmg
type: synthetic
synthetic: {duration: 0, particles: 30, frames: 2}
sweep: {parameters: {seed: [1, 2, 3]}}
YAML
"$S" run job.yaml -j 2 --progress off >/dev/null 2>&1 || fail "run failed"
"$S" archive dmg -o good.tar.gz >/dev/null 2>&1 || fail "archive of the sound study failed"
id=$(sqlite3 -readonly results/suffsim.db "SELECT id FROM runs WHERE seed = 1")
h5=results/dmg/$id.h5
cp "$h5" good.h5
size=$(stat -c %s good.h5)

# -- run files: truncated, superblock overwritten, metadata overwritten, not HDF5 at all
damage() { # damage KIND: make $h5 a damaged copy of good.h5
    cp good.h5 "$h5"
    case $1 in
    truncated) truncate -s $((size / 2)) "$h5" ;;
    empty) : > "$h5" ;;
    superblock) printf 'garbage!garbage!garbage!' | dd of="$h5" bs=1 seek=0 conv=notrunc 2>/dev/null ;;
    metadata) noise 1500 1 | dd of="$h5" bs=1 seek=96 conv=notrunc 2>/dev/null ;;
    text) echo "not an HDF5 file" > "$h5" ;;
    esac
}
for kind in truncated empty superblock metadata text; do
    damage $kind
    run "$S" archive dmg -o "bad-$kind.tar.gz"
    [ "$rc" -ne 0 ] || fail "archive with a $kind run file exited 0"
    not_crashed "archive, $kind run file"
    names "$h5" "archive, $kind run file"
    grep -q 'corrupt HDF5 run file' "$T/err" || fail "archive, $kind: no clear message: $(head -c 400 "$T/err")"
    [ ! -e "bad-$kind.tar.gz" ] || fail "archive, $kind: an archive was written anyway"
done
cp good.h5 "$h5"

# -- replay of an archive whose run file is damaged (manifest made to match)
mkdir x && tar xzf good.tar.gz -C x
truncate -s $((size / 3)) "x/dmg/runs/$id.h5"
/usr/bin/python3 - <<'PY'
import hashlib, json, tarfile
m = json.load(open('x/dmg/manifest.json'))
for e in m['members']:
    e['sha256'] = hashlib.sha256(open('x/' + e['name'], 'rb').read()).hexdigest()
json.dump(m, open('x/dmg/manifest.json', 'w'))
with tarfile.open('bad-h5.tar.gz', 'w:gz', format=tarfile.USTAR_FORMAT) as t:
    t.add('x/dmg', arcname='dmg')
PY
run "$S" replay bad-h5.tar.gz --into rp1
[ "$rc" -ne 0 ] || fail "replay of an archive with a truncated run file exited 0"
not_crashed "replay, truncated run file"
names "$id.h5" "replay, truncated run file"

# -- databases: truncated, header overwritten, pages overwritten
sqlite3 results/suffsim.db "PRAGMA wal_checkpoint(TRUNCATE)" >/dev/null
cp results/suffsim.db good.db
dbsize=$(stat -c %s good.db)
for kind in truncated header pages; do
    mkdir -p "d-$kind"
    db=d-$kind/suffsim.db
    cp good.db "$db"
    case $kind in
    truncated) truncate -s $((dbsize / 2)) "$db" ;;
    header) printf 'This is not SQLite format 3\0' | dd of="$db" bs=1 seek=0 conv=notrunc 2>/dev/null ;;
    pages) noise $((dbsize - 8192)) 2 | dd of="$db" bs=1 seek=4096 conv=notrunc 2>/dev/null ;;
    esac
    for cmd in status "query" archive run; do
        case $cmd in
        status) run "$S" status --db "$db" ;;
        query) run "$S" query --db "$db" "SELECT count(*), sum(length(params)) FROM runs" ;;
        archive) run "$S" archive dmg --db "$db" -o "d-$kind/a.tar.gz" ;;
        run) run "$S" run job.yaml --db "$db" --progress off -j 1 ;;
        esac
        [ "$rc" -ne 0 ] || fail "$cmd on a $kind database exited 0"
        not_crashed "$cmd, $kind database"
        names "$db" "$cmd, $kind database"
    done
done
# replay of an archive whose study.db is damaged (manifest made to match)
rm -rf x && mkdir x && tar xzf good.tar.gz -C x
noise 2000 3 | dd of=x/dmg/study.db bs=1 seek=4096 conv=notrunc 2>/dev/null
/usr/bin/python3 - <<'PY'
import hashlib, json, tarfile
m = json.load(open('x/dmg/manifest.json'))
for e in m['members']:
    e['sha256'] = hashlib.sha256(open('x/' + e['name'], 'rb').read()).hexdigest()
json.dump(m, open('x/dmg/manifest.json', 'w'))
with tarfile.open('bad-db.tar.gz', 'w:gz', format=tarfile.USTAR_FORMAT) as t:
    t.add('x/dmg', arcname='dmg')
PY
run "$S" replay bad-db.tar.gz --into rp2
[ "$rc" -ne 0 ] || fail "replay of an archive with a damaged study.db exited 0"
not_crashed "replay, damaged study.db"
names "study.db" "replay, damaged study.db"
finish
