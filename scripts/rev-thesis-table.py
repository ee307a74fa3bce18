#!/usr/bin/python3
"""The rev-thesis tables of docs/VALIDATION.md from a suffsim database (read-only):
    /usr/bin/python3 scripts/rev-thesis-table.py DB [STUDY]

jobs/rev-thesis.yaml: the thesis's mass series at 7 x D_max and diameter series at 1/2 M
(Figs. 4.8-4.11), PSD2 and PSD3, 3-5 seeds per cell.  Per cell over its done seeds: the bed
height after each SFT step (cm), the lift of each step (h_k / h_(k-1) - 1, %), the spread of the
final height over seeds (COV, %), ANNP, porosity of the whole section and of the core, C_H at
j = 5 and at a 1 x D_max sub-image, each as mean +- the half-width of a 95 % t interval; the
skeleton over seeds (the plateau rule of the report's REV map: F1..Fk when the lift of step
k + 1 lies below 2 % with 95 % one-sided confidence; 'u' when no step's does), and the
thesis's REV rule (eqs. 4.3/4.4).  Then the thesis's findings, each as a test over seeds."""
import json
import math
import os
import sqlite3
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from seedstats import T95, T975, fmt, stats, tq, welch  # noqa: E402


def pearson(x, y):
    n = len(x)
    mx, my = sum(x) / n, sum(y) / n
    sxy = sum((a - mx) * (b - my) for a, b in zip(x, y))
    sxx = sum((a - mx) ** 2 for a in x)
    syy = sum((b - my) ** 2 for b in y)
    return sxy / math.sqrt(sxx * syy)


db = sqlite3.connect(f"file:{sys.argv[1]}?mode=ro", uri=True)
study = sys.argv[2] if len(sys.argv) > 2 else 'rev-thesis'
runs = {}
nsteps = 0
for rid, p, cpu in db.execute("SELECT id, params, cpu_s FROM runs WHERE study = ? AND status = 'done'",
                              (study,)):
    p = json.loads(p)
    m = dict(db.execute("SELECT name, value FROM metrics WHERE run_id = ?", (rid,)).fetchall())
    S = p['sft']['steps']
    nsteps = max(nsteps, S)
    key = (p['psd']['name'], p['psd']['mass_scale'], p['container']['diameter'])
    runs.setdefault(key, []).append((p['seed'], m, cpu, S))
counts = dict(db.execute("SELECT status, count(*) FROM runs WHERE study = ? GROUP BY status", (study,)))
cpu_total = sum(c for cell in runs.values() for _, _, c, _ in cell)
print(f"study {study}: {sum(len(v) for v in runs.values())} runs done of {sum(counts.values())}"
      f" ({counts}), {nsteps} SFT steps, {cpu_total:.0f} s CPU in the done runs")

MASS = {1.0: 'M', 0.494: '½M', 0.37: '⅖M', 0.247: '¼M', 0.185: '⅕M'}
TOL = 0.02


def heights(cell):
    return [[m[f'step{k}.bed_height'] for k in range(1, S + 1)] for _, m, _, S in cell]


def skeleton(cell):
    """The plateau rule over seeds: the first k whose next lift's one-sided 95 % upper bound
    is below the tolerance; 'u' when none."""
    hs = heights(cell)
    S = min(len(h) for h in hs)
    for k in range(1, S):
        lifts = [h[k] / h[k - 1] - 1 for h in hs]
        s = stats(lifts)
        if s[0] < 2:
            ok = lifts[0] < TOL
        else:
            ok = s[1] + tq(T95, s[0] - 1) * s[2] / math.sqrt(s[0]) < TOL
        if ok:
            return f"F1..{k}"
    return 'u'


def row(label, cell):
    hs = heights(cell)
    S = min(len(h) for h in hs)
    cols = [label, str(len(cell))]
    cols.append(' / '.join(fmt(stats([h[k] for h in hs]), 100) for k in range(S)))
    cols.append(' / '.join(fmt(stats([h[k] / h[k - 1] - 1 for h in hs]), 100) for k in range(1, S)))
    fin = stats([h[S - 1] for h in hs])
    cols.append(f"{100 * fin[2] / fin[1]:.1f}" if fin[0] > 1 else '-')
    ms = [m for _, m, _, _ in cell]
    cols.append(fmt(stats([m[f'step{S}.annp'] for m in ms]), 1, 2))
    cols.append(fmt(stats([m['porosity'] for m in ms]), 1, 3))
    cols.append(fmt(stats([m.get(f'step{S}.porosity_core') for m in ms]), 1, 3))
    cols.append(fmt(stats([m['ch'] for m in ms])))
    cols.append(fmt(stats([m.get('ch.side1.mean') for m in ms])))
    cols.append(skeleton(cell))
    rule = [m.get('rev.rule_satisfied') for m in ms]
    cols.append('yes' if all(r == 1 for r in rule) else 'no' if all(r == 0 for r in rule) else 'mixed')
    return '| ' + ' | '.join(cols) + ' |'


head = ("| {x} | seeds | height after F1/../F1..{S} (cm) | lift of F2/../F{S} (%) | COV of h (%) | "
        "ANNP | porosity | core porosity | C_H j=5 (%) | C_H 1 D_max (%) | skeleton | eq. 4.4 |")
sep = '| ' + ' | '.join(['---'] * 12) + ' |'
for soil in ('PSD2', 'PSD3'):
    print(f"\n{soil}, mass series at 7 x D_max (140 mm), mean ± 95 % interval over seeds:\n")
    print(head.format(x='mass', S=nsteps))
    print(sep)
    for ms in (1.0, 0.494, 0.37, 0.247, 0.185):
        c = runs.get((soil, ms, 140))
        if c:
            print(row(MASS[ms], c))
    print(f"\n{soil}, diameter series at ½M:\n")
    print(head.format(x='D / D_max', S=nsteps))
    print(sep)
    for d in (60, 80, 100, 120, 140):
        c = runs.get((soil, 0.494, d))
        if c:
            print(row(f"{d // 20}", c))

# The thesis's findings, tested over seeds.
print("\nFindings (95 % two-sided Welch tests unless said):")
for soil in ('PSD2', 'PSD3'):
    ser = [(ms, runs.get((soil, ms, 140))) for ms in (1.0, 0.494, 0.37, 0.247, 0.185)]
    ser = [(ms, c) for ms, c in ser if c and len(c) > 1]
    # (a) "the absolute heights of the simulations with more mass are more variable"
    sds = [(ms, stats([h[-1] for h in heights(c)])) for ms, c in ser]
    print(f"{soil} (a) sd of the final height over seeds by mass: "
          + ', '.join(f"{MASS[ms]} {100 * s[2]:.2f} cm (COV {100 * s[2] / s[1]:.1f} %)" for ms, s in sds))
    # (b) "curves with 1/4 M and 1/5 M reach their maximal height by the addition of F2"
    for ms, c in ser:
        hs = heights(c)
        S = min(len(h) for h in hs)
        later = [max(h[2:S]) / h[1] - 1 for h in hs] if S > 2 else []
        s = stats(later)
        if s:
            print(f"{soil} (b) {MASS[ms]}: max after F2 over height at F1..2: {100 * s[1]:+.2f} ± {100 * s[3]:.2f} %"
                  f" ({sum(1 for x in later if x <= 0)} of {s[0]} seeds reach their maximum at F1..2)")
    # (c) lift of the last steps against the cylinder at 1/2 M
    dser = [(d, runs.get((soil, 0.494, d))) for d in (60, 80, 100, 120, 140)]
    dser = [(d, c) for d, c in dser if c and len(c) > 1]
    for k in range(2, nsteps):
        parts = []
        for d, c in dser:
            hs = heights(c)
            if min(len(h) for h in hs) > k:
                s = stats([h[k] / h[k - 1] - 1 for h in hs])
                parts.append(f"{d // 20}x {100 * s[1]:+.2f} ± {100 * s[3]:.2f}")
        if parts:
            print(f"{soil} (c) lift of F{k + 1} at ½M by D/D_max (%): " + ', '.join(parts))
    # (e) "absolute sample height, number of particles and ANNP have a linear relationship"
    # (r >= 0.92): per run over its SFT steps, then the range over runs
    rs = {'height-particles': [], 'height-ANNP': [], 'particles-ANNP': []}
    for key, c in runs.items():
        if key[0] != soil:
            continue
        for _, m, _, S in c:
            h = [m[f'step{k}.bed_height'] for k in range(1, S + 1)]
            n = [m[f'step{k}.particles'] for k in range(1, S + 1)]
            a = [m[f'step{k}.annp'] for k in range(1, S + 1)]
            rs['height-particles'].append(pearson(h, n))
            rs['height-ANNP'].append(pearson(h, a))
            rs['particles-ANNP'].append(pearson(n, a))
    print(f"{soil} (e) Pearson r per run over its {nsteps} steps, median [min, max] over"
          f" {len(rs['height-ANNP'])} runs: " + ', '.join(
              f"{k} {sorted(v)[len(v) // 2]:.2f} [{min(v):.2f}, {max(v):.2f}]" for k, v in rs.items()))
    # (d) porosity between neighbouring masses, and F3's lift at 3 x against 7 x D_max
    for (m1, c1), (m2, c2) in zip(ser, ser[1:]):
        t, df = welch([m['porosity'] for _, m, _, _ in c1], [m['porosity'] for _, m, _, _ in c2])
        print(f"{soil} (d) porosity {MASS[m1]} vs {MASS[m2]}: Welch t = {t:+.2f}"
              f" (df {df:.1f}, critical {tq(T975, max(1, int(df))):.2f})")
    c3, c7 = runs.get((soil, 0.494, 60)), runs.get((soil, 0.494, 140))
    if c3 and c7 and len(c3) > 1 and len(c7) > 1:
        for k in range(2, nsteps):
            t, df = welch([h[k] / h[k - 1] - 1 for h in heights(c3)],
                          [h[k] / h[k - 1] - 1 for h in heights(c7)])
            print(f"{soil} (c) lift of F{k + 1}, 3x vs 7x D_max at ½M: Welch t = {t:+.2f}"
                  f" (df {df:.1f}, critical {tq(T975, max(1, int(df))):.2f})")
