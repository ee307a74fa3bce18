#!/usr/bin/python3
"""C_H at a fixed physical scale and the wall effect in the REV campaign (issue 14, item 3):
    /usr/bin/python3 scripts/rev-campaign-scale.py DB [STUDY]

Per soil and cylinder (k x D_max), over the five masses of the campaign (one seed each, so
the spread is that of the masses and the seeds together): the mean +- sd of C_H at j = 5
(the campaign's figure, whose sub-image grows with the cylinder), of C_H at fixed sub-image
sides of 0.5, 1 and 2 D_max (ch.side<k>.mean; j a side in brackets), and of the final step's
porosity in the core r < R - D_max and in the ring along the wall.  Then the slope of each
C_H figure against k (points per D_max of cylinder) with its 95 % interval, over all cells
of the soil, so that the rise of C_H with the cylinder is read at the same sub-image size."""
import json
import sqlite3
import statistics as st
import sys

from scipy import stats

db = sqlite3.connect(f"file:{sys.argv[1]}?mode=ro", uri=True)
study = sys.argv[2] if len(sys.argv) > 2 else "rev-campaign"
cells = {}
for rid, p in db.execute("select id, params from runs where study=? and status='done'", (study,)):
    p = json.loads(p)
    met = dict(db.execute("select name, value from metrics where run_id=?", (rid,)))
    cells.setdefault((p["psd"]["name"], p["container"]["diameter_dmax"]), []).append(met)
if not cells:
    sys.exit(f"{sys.argv[1]}: no done runs of study {study}")
last = max(int(k[4:k.index(".")]) for v in cells.values() for m in v for k in m
           if k.startswith("step") and k.endswith(".porosity_core"))
fig = [("C_H j=5", "ch", None), ("C_H 0.5 D_max", "ch.side0.5.mean", "ch.side0.5.j"),
       ("C_H 1 D_max", "ch.side1.mean", "ch.side1.j"), ("C_H 2 D_max", "ch.side2.mean", "ch.side2.j")]


def ms(xs, f="%.1f"):
    if not xs:
        return "-"
    return (f + " ± " + f) % (st.mean(xs), st.stdev(xs)) if len(xs) > 1 else f % xs[0]


for soil in sorted({k[0] for k in cells}):
    ks = sorted(k[1] for k in cells if k[0] == soil)
    print(f"| {soil} | runs | " + " | ".join(f[0] for f in fig) +
          f" | porosity core (step {last}) | porosity ring |")
    print("| --- " * (4 + len(fig)) + "|")
    for k in ks:
        rs = cells[(soil, k)]
        row = []
        for _, name, jn in fig:
            xs = [m[name] for m in rs if name in m]
            j = {int(m[jn]) for m in rs if jn and jn in m}
            row.append(ms(xs) + (f" (j {'/'.join(map(str, sorted(j)))})" if j else ""))
        core = [m[f"step{last}.porosity_core"] for m in rs if f"step{last}.porosity_core" in m]
        ring = [m[f"step{last}.porosity_ring"] for m in rs if f"step{last}.porosity_ring" in m]
        print(f"| {k} × D_max | {len(rs)} | " + " | ".join(row) +
              f" | {ms(core, '%.3f')} | {ms(ring, '%.3f')} |")
    print()
    for label, name, _ in fig:
        x = [k for k in ks for m in cells[(soil, k)] if name in m]
        y = [m[name] for k in ks for m in cells[(soil, k)] if name in m]
        if len(set(x)) < 2:
            print(f"{soil} {label}: fewer than two cylinders")
            continue
        r = stats.linregress(x, y)
        h = stats.t.ppf(0.975, len(x) - 2) * r.stderr
        print(f"{soil} {label}: slope {r.slope:+.2f} ± {h:.2f} points per D_max of cylinder "
              f"(95 %, {len(x)} runs, cylinders {min(x)}..{max(x)})")
    print()
