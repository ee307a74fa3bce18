#!/usr/bin/python3
"""The MFBA REV of thesis 4.5 under two rules, from a suffsim database.

    /usr/bin/python3 scripts/mfba-rev.py DB [--study mfba-rev] [--metric porosity] [--cov 1.0]

Per cube size (mfba.box_dmax): the number of seeds, the mean of the metric,
its sd, its COV over the seeds (%), the 95 % interval of the mean
(cell_stats.ci95), and Welch's t against the largest size with its
Welch-Satterthwaite degrees of freedom and the two-sided 95 % critical t.
Then the two REV rules:
  - mean rule (Welch): the smallest size from which no larger size's mean
    differs significantly from the largest size's;
  - tolerance rule: the smallest size from which every size (itself and the
    larger ones) has a COV over the seeds at or below --cov per cent (1 %,
    the thesis's maximum-likelihood reading).
Reads the database read-only; needs scipy for the t quantile.
"""
import argparse
import json
import math
import sqlite3
import sys

from scipy import stats


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("db")
    ap.add_argument("--study", default="mfba-rev")
    ap.add_argument("--metric", default="porosity")
    ap.add_argument("--cov", type=float, default=1.0)
    a = ap.parse_args()
    db = sqlite3.connect(f"file:{a.db}?mode=ro", uri=True)
    vals = {}
    for params, value in db.execute(
            "SELECT r.params, m.value FROM runs r JOIN metrics m ON m.run_id = r.id "
            "WHERE r.study = ? AND r.status = 'done' AND m.name = ?", (a.study, a.metric)):
        size = json.loads(params)["mfba"]["box_dmax"]
        vals.setdefault(size, []).append(value)
    if not vals:
        sys.exit(f"{a.db}: no done runs of study {a.study} with metric {a.metric}")
    sizes = sorted(vals)
    big = vals[sizes[-1]]
    nb, mb, vb = len(big), sum(big) / len(big), stats.tvar(big) if len(big) > 1 else math.nan
    print(f"study {a.study}, metric {a.metric}, {sum(len(v) for v in vals.values())} runs")
    print("| cube | n | mean | sd | COV (%) | 95 % interval | Welch t | df | critical t (95 %) |")
    print("| --- | --- | --- | --- | --- | --- | --- | --- | --- |")
    differs, cov = {}, {}
    for s in sizes:
        v = vals[s]
        n, m = len(v), sum(v) / len(v)
        var = stats.tvar(v) if n > 1 else math.nan
        sd = math.sqrt(var)
        cov[s] = 100 * sd / abs(m)
        half = stats.t.ppf(0.975, n - 1) * sd / math.sqrt(n) if n > 1 else math.nan
        if s == sizes[-1]:
            t = df = tc = None
            differs[s] = False
        else:
            se2 = var / n + vb / nb
            t = (m - mb) / math.sqrt(se2)
            df = se2 ** 2 / ((var / n) ** 2 / (n - 1) + (vb / nb) ** 2 / (nb - 1))
            tc = stats.t.ppf(0.975, df)
            differs[s] = abs(t) > tc
        cell = (f"| {s:g} × D_max | {n} | {m:.4f} | {sd:.4f} | {cov[s]:.2f} | "
                f"{m - half:.4f}–{m + half:.4f} | ")
        cell += "— | — | — |" if t is None else f"{t:+.2f} | {df:.1f} | {tc:.2f} |"
        print(cell)

    def smallest(ok):
        rev = None
        for s in reversed(sizes):
            if not ok(s):
                break
            rev = s
        return rev

    rev_mean = smallest(lambda s: not differs[s])
    rev_tol = smallest(lambda s: cov[s] <= a.cov)
    fmt = lambda s: "none of the sizes run" if s is None else f"{s:g} × D_max"
    print(f"\nREV by the mean rule (Welch, 95 %, against {sizes[-1]:g} × D_max): {fmt(rev_mean)}")
    print(f"REV by the tolerance rule (COV over the seeds <= {a.cov:g} %): {fmt(rev_tol)}")


if __name__ == "__main__":
    main()
