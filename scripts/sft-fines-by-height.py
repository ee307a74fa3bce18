#!/usr/bin/python3
"""Where the fines of an SFT's final packing lie: the share of all solid and
of F4 and F5 (fractions 4 and 5) per height quarter, bottom to top, mean
over the done runs of each cell (docs/VALIDATION.md, the PSD1 laboratory
section).  Needs h5py and numpy (Debian's python3).

  /usr/bin/python3 scripts/sft-fines-by-height.py DB RESULTS/STUDY
"""
import h5py, numpy as np, glob, sqlite3, json, collections, sys
db = sqlite3.connect('file:%s?mode=ro' % sys.argv[1], uri=True)
acc = collections.defaultdict(list)
for f in sorted(glob.glob(sys.argv[2] + '/*.h5')):
    rid = f.split('/')[-1][:-3]
    r = db.execute("select seed, params from runs where id=? and status='done'", (rid,)).fetchone()
    if not r:
        continue
    p = json.loads(r[1])
    cell = '%s; %s; mu %g; mu_r %g' % (p['material'].get('profile'), p['deposition']['method'],
                                      p['material']['friction'], p['material']['rolling_friction'])
    with h5py.File(f) as h:
        fr = h['frames/000000/fraction'][:]; x = h['frames/000000/position'][:]; rad = h['frames/000000/radius'][:]
    z = x[:, 2]; m = rad ** 3
    H = np.max(z + rad)
    q = np.minimum((z / H * 4).astype(int), 3)
    row = [[m[q == i].sum() / m.sum() for i in range(4)]]
    for k in (3, 4):
        sel = fr == k
        row.append([m[sel & (q == i)].sum() / m[sel].sum() for i in range(4)])
    acc[cell].append(row)
print('| cell | seeds | all solid in quarters, bottom to top | F4 | F5 |')
print('| --- | --- | --- | --- | --- |')
for c, rows in acc.items():
    a = np.array(rows)
    mu = a.mean(0); sd = a.std(0, ddof=1) if len(a) > 1 else np.zeros_like(mu)
    f = lambda k: ' / '.join('%.2f' % v for v in mu[k])
    print('| %s | %d | %s | %s | %s |' % (c, len(a), f(0), f(1), f(2)))
