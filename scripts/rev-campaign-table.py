#!/usr/bin/python3
"""The REV campaign tables of docs/VALIDATION.md from a suffsim database:
    /usr/bin/python3 scripts/rev-campaign-table.py DB [STUDY]
heights after steps 1/2/3 (cm), C_H (COV), the plateau (u: undetermined) per cell, then per soil the
ranges the text quotes."""
import sqlite3, json, sys
db = sqlite3.connect(f"file:{sys.argv[1]}?mode=ro", uri=True); study = sys.argv[2] if len(sys.argv) > 2 else 'rev-campaign'
rows = db.execute("select id, params from runs where study=? and status='done'", (study,)).fetchall()
M = {}
for rid, p in rows:
    p = json.loads(p)
    met = dict(db.execute("select name, value from metrics where run_id=?", (rid,)).fetchall())
    M[(p['psd']['name'], p['psd']['mass_scale'], p['container']['diameter_dmax'])] = met
lab = {1.0: 'M', 0.5: '½M', 0.4: '⅖M', 0.25: '¼M', 0.2: '⅕M'}
for soil in ('PSD2', 'PSD3'):
    print(f"| {soil} | 3 × D_max | 4 | 5 | 6 | 7 |\n| --- | --- | --- | --- | --- | --- |")
    for m in (1.0, 0.5, 0.4, 0.25, 0.2):
        cells = []
        for d in (3, 4, 5, 6, 7):
            x = M.get((soil, m, d))
            if not x: cells.append('-'); continue
            h = '/'.join('%.1f' % (100 * x['step%d.bed_height' % k]) for k in (1, 2, 3))
            pl = ' F1..3' if x.get('separation.plateau', 0) == 3 else (' F1' if x.get('separation.plateau', 0) == 1 else ('' if 'separation.plateau' in x else ' u'))
            cells.append(f"{h}{pl}, {x['ch']:.1f} ({x['ch_cov']:.1f})")
        print(f"| {lab[m]} | " + ' | '.join(cells) + ' |')
    print()
import statistics as st
for soil in ('PSD2', 'PSD3'):
    xs = [(k, v) for k, v in M.items() if k[0] == soil]
    rise = [100 * (v['step2.bed_height'] / v['step1.bed_height'] - 1) for k, v in xs]
    lift3 = [100 * (v['step3.bed_height'] / v['step2.bed_height'] - 1) for k, v in xs]
    pl = {}
    for k, v in xs: pl[int(v.get('separation.plateau', 0))] = pl.get(int(v.get('separation.plateau', 0)), 0) + 1
    sk = sum(v['rev.skeleton_formed'] for k, v in xs); rule = [k for k, v in xs if v['rev.rule_satisfied'] > 0.5]
    ch3 = [v['ch'] for k, v in xs if k[2] == 3]; ch7 = [v['ch'] for k, v in xs if k[2] == 7]
    por = ['%.3f' % M[(soil, 1.0, d)]['porosity'] for d in (3, 4, 5, 6, 7)]
    por2 = ['%.3f' % M[(soil, 1.0, d)]['step2.porosity'] for d in (3, 4, 5, 6, 7)]
    print(soil, 'rise F1->F1..2 %.0f-%.0f %%' % (min(rise), max(rise)), 'F3 lift %.1f..%.1f %%' % (min(lift3), max(lift3)),
          'plateau', pl, 'skeleton formed', sk, 'rule', sorted(rule), 'C_H 3xD %.0f-%.0f 7xD %.0f-%.0f' % (min(ch3), max(ch3), min(ch7), max(ch7)),
          'porosity at M 3..7', por, 'step2 porosity at M', por2)
cpu = db.execute("select sum(cpu_s), sum(wall_s), count(*) from runs where study=? and status='done'", (study,)).fetchone()
print('cpu_s wall_s runs', cpu)
