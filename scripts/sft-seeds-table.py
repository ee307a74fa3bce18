#!/usr/bin/python3
"""The seeds table of an SFT study in docs/VALIDATION.md, from a suffsim database (read-only):
    /usr/bin/python3 scripts/sft-seeds-table.py DB [STUDY]

jobs/sft-psd2-f1f5.yaml (default STUDY sft-psd2-f1f5): per mass over its done seeds, per SFT step
the bed height (mm), h_r (the height over the run's highest step), the lift of the step
(h_k / h_(k-1) - 1, %), porosity, ANNP, the rise of ANNP into the step, the coordination and the
contacts per grain of the step's newest fraction, each as mean +- the half-width of a 95 % t
interval; the contacts per grain of every fraction in the last step.  Then the thesis's two
questions as tests over the seeds: where does the height reach its plateau (the first step k
after which every lift has a one-sided 95 % upper bound below 2 %), and is the ANNP's largest
rise into F5 (the rise into F5 minus the rise into F4, paired over seeds, its 95 % interval)?"""
import json
import math
import os
import sqlite3
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from seedstats import T95, T975, fmt, stats, tq  # noqa: E402

TOL = 0.02
db = sqlite3.connect(f"file:{sys.argv[1]}?mode=ro", uri=True)
study = sys.argv[2] if len(sys.argv) > 2 else 'sft-psd2-f1f5'
cells = {}
for rid, p, wall in db.execute("SELECT id, params, wall_s FROM runs WHERE study = ? AND status = 'done'"
                               " ORDER BY seed", (study,)):
    p = json.loads(p)
    m = dict(db.execute("SELECT name, value FROM metrics WHERE run_id = ?", (rid,)).fetchall())
    cells.setdefault(p['psd']['mass_scale'], []).append((p['seed'], rid, m, wall))
counts = dict(db.execute("SELECT status, count(*) FROM runs WHERE study = ? GROUP BY status", (study,)))
print(f"study {study}: runs {counts}")


def upper95(v):
    s = stats(v)
    if s[0] < 2:
        return v[0]
    return s[1] + tq(T95, s[0] - 1) * s[2] / math.sqrt(s[0])


for mass in sorted(cells):
    cell = cells[mass]
    S = min(int(max(k for k in range(1, 10) if f'step{k}.bed_height' in m)) for _, _, m, _ in cell)
    seeds = ', '.join(f"{s} ({r[:8]}, {w:.0f} s)" for s, r, _, w in cell)
    print(f"\nmass_scale {mass}: {len(cell)} seeds: {seeds}")
    print("| step | grains | h (mm) | h_r | lift (%) | porosity | ANNP | ANNP rise | coordination "
          "| contacts per grain of the newest fraction |")
    print("| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |")
    for k in range(1, S + 1):
        def col(name, scale=1.0, dec=1):
            return fmt(stats([m[f'step{k}.{name}'] for _, _, m, _ in cell]), scale, dec)
        hr = [m[f'step{k}.bed_height'] / max(m[f'step{j}.bed_height'] for j in range(1, S + 1))
              for _, _, m, _ in cell]
        lift = '-' if k == 1 else fmt(stats([m[f'step{k}.bed_height'] / m[f'step{k-1}.bed_height'] - 1
                                             for _, _, m, _ in cell]), 100, 1)
        rise = '-' if k == 1 else fmt(stats([m[f'step{k}.annp'] - m[f'step{k-1}.annp']
                                             for _, _, m, _ in cell]), 1, 2)
        grains = fmt(stats([m[f'step{k}.particles'] for _, _, m, _ in cell]), 1, 0)
        print(f"| F1..{k} | {grains} | {col('bed_height', 1000)} | {fmt(stats(hr), 1, 3)} | {lift} "
              f"| {col('porosity', 1, 3)} | {col('annp', 1, 2)} | {rise} | {col('coordination', 1, 2)} "
              f"| F{k} {col(f'coordination.F{k}', 1, 1)} |")
    fr = ', '.join(f"F{f} {fmt(stats([m[f'step{S}.coordination.F{f}'] for _, _, m, _ in cell]), 1, 1)}"
                   for f in range(1, S + 1))
    print(f"contacts per grain by fraction in F1..F{S}: {fr}")
    # the plateau: the first k after which every later lift stays below 2 % (one-sided 95 %)
    plateau = 'u'
    for k in range(1, S):
        if all(upper95([m[f'step{j+1}.bed_height'] / m[f'step{j}.bed_height'] - 1
                        for _, _, m, _ in cell]) < TOL for j in range(k, S)):
            plateau = f"F1..F{k}"
            break
    print(f"height plateau (every later lift's one-sided 95 % bound < {100 * TOL:.0f} %): {plateau}")
    if S >= 5:
        d = [(m['step5.annp'] - m['step4.annp']) - (m['step4.annp'] - m['step3.annp'])
             for _, _, m, _ in cell]
        s = stats(d)
        if s[0] > 1:
            print(f"ANNP rise into F5 minus rise into F4: {s[1]:.2f} ± {s[3]:.2f} (95 %, {s[0]} seeds,"
                  f" t {s[1] / (s[2] / math.sqrt(s[0])):.1f}, critical {tq(T975, s[0] - 1):.2f})")
        else:
            print(f"ANNP rise into F5 minus rise into F4: {s[1]:.2f} (one seed)")
