#!/usr/bin/python3
"""The rev-diameter table of docs/VALIDATION.md from a suffsim database (read-only):
    /usr/bin/python3 scripts/rev-diameter-table.py DB"""
import sqlite3, json, sys
db = sqlite3.connect(f"file:{sys.argv[1]}?mode=ro", uri=True)
print("| D / D_max | heights after F1/F1..2/F1..3/F1..4 (cm) | h_r | ANNP | plateau (2 %) | ANNP jump | C_H (COV) % | porosity |")
print("| --- | --- | --- | --- | --- | --- | --- | --- |")
rows = []
for rid, p, cpu in db.execute("select id, params, cpu_s from runs where study='rev-diameter' and status='done'"):
    d = json.loads(p)['container']['diameter_dmax']
    m = dict(db.execute("select name, value from metrics where run_id=?", (rid,)).fetchall())
    rows.append((d, m, cpu))
for d, m, cpu in sorted(rows, key=lambda r: r[0]):
    h = [m['step%d.bed_height' % k] for k in (1, 2, 3, 4)]
    hm = max(h)
    pl = m.get('separation.plateau')
    pls = 'u' if pl is None else 'F1..%d' % pl
    an = m.get('separation.annp')
    ans = '-' if an is None else 'into F%d' % (an + 1)
    print(f"| {d:g} | " + '/'.join('%.1f' % (100 * x) for x in h) + " | " + '/'.join('%.2f' % (x / hm) for x in h)
          + " | " + '/'.join('%.2f' % m['step%d.annp' % k] for k in (1, 2, 3, 4)) + f" | {pls} | {ans} | {m['ch']:.1f} ({m['ch_cov']:.1f}) | {m['porosity']:.3f} |")
lift = [100 * (m['step4.bed_height'] / m['step3.bed_height'] - 1) for d, m, c in rows]
lift3 = [100 * (m['step3.bed_height'] / m['step2.bed_height'] - 1) for d, m, c in rows]
print('F4 lift %.1f..%.1f %%, F3 lift %.1f..%.1f %%' % (min(lift), max(lift), min(lift3), max(lift3)), 'cpu', ['%.0f' % c for d, m, c in sorted(rows, key=lambda r: r[0])])
