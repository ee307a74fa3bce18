#!/usr/bin/python3
"""Table 6.3 with seeds, from a suffsim database (jobs/st-seeds.yaml).

    /usr/bin/python3 scripts/st-seeds.py DB [--study st-seeds] [--metric st.ch_cov_simulated]

Per case (st.case): the number of seeds, the mean of the metric (by default the
COV of C_H over the four layer-surface images, Table 6.3's measure), its sd,
the 95 % interval of the mean (Student t) and the thesis's value
(st.measured.ch_cov).  Then per pair of cases Welch's t, its
Welch-Satterthwaite degrees of freedom and the two-sided p, and the ranking
of the cases by their means with the pairs that are apart at 95 % marked,
beside the ranking of Table 6.3.  Reads the database read-only; needs scipy.
"""
import argparse
import itertools
import json
import math
import sqlite3
import sys

from scipy import stats


def welch(a, b):
    na, nb = len(a), len(b)
    va, vb = stats.tvar(a), stats.tvar(b)
    se2 = va / na + vb / nb
    t = (sum(a) / na - sum(b) / nb) / math.sqrt(se2)
    df = se2 * se2 / ((va / na) ** 2 / (na - 1) + (vb / nb) ** 2 / (nb - 1))
    return t, df, 2 * stats.t.sf(abs(t), df)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("db")
    ap.add_argument("--study", default="st-seeds")
    ap.add_argument("--metric", default="st.ch_cov_simulated")
    a = ap.parse_args()
    db = sqlite3.connect(f"file:{a.db}?mode=ro", uri=True)
    vals, lab = {}, {}
    for params, value in db.execute(
            "SELECT r.params, m.value FROM runs r JOIN metrics m ON m.run_id = r.id "
            "WHERE r.study = ? AND r.status = 'done' AND m.name = ?", (a.study, a.metric)):
        st = json.loads(params)["st"]
        vals.setdefault(st["case"], []).append(value)
        lab[st["case"]] = st.get("measured", {}).get("ch_cov")
    if not vals:
        sys.exit(f"{a.db}: no done runs of study {a.study} with metric {a.metric}")
    cases = sorted(vals)
    print(f"study {a.study}, metric {a.metric}, {sum(len(v) for v in vals.values())} runs")
    print("| case | seeds | mean | sd | 95 % interval of the mean | thesis (Table 6.3) |")
    print("| --- | --- | --- | --- | --- | --- |")
    for c in cases:
        v = vals[c]
        n, m = len(v), sum(v) / len(v)
        sd = stats.tstd(v) if n > 1 else math.nan
        h = stats.t.ppf(0.975, n - 1) * sd / math.sqrt(n) if n > 1 else math.nan
        t = "-" if lab[c] is None else f"{lab[c]:.2f}"
        print(f"| {c} | {n} | {m:.2f} | {sd:.2f} | {m - h:.2f} - {m + h:.2f} | {t} |")
    print()
    print("| pair | difference of the means | Welch t | df | p (two-sided) | apart at 95 % |")
    print("| --- | --- | --- | --- | --- | --- |")
    apart = set()
    for x, y in itertools.combinations(cases, 2):
        if len(vals[x]) < 2 or len(vals[y]) < 2:
            continue
        t, df, p = welch(vals[x], vals[y])
        d = sum(vals[x]) / len(vals[x]) - sum(vals[y]) / len(vals[y])
        if p < 0.05:
            apart.add((x, y))
        print(f"| {x} - {y} | {d:+.2f} | {t:+.2f} | {df:.1f} | {p:.3g} | "
              f"{'yes' if p < 0.05 else 'no'} |")
    print()
    mean = {c: sum(vals[c]) / len(vals[c]) for c in cases}
    sim = sorted(cases, key=lambda c: mean[c])
    print("ranking by the mean, lowest COV (most homogeneous) first: " +
          " < ".join(sim))
    thesis = sorted((c for c in cases if lab[c] is not None), key=lambda c: lab[c])
    print("ranking of Table 6.3: " + " < ".join(thesis))
    for x, y in zip(sim, sim[1:]):
        key = (x, y) if (x, y) in apart or (y, x) in apart else None
        print(f"  {x} below {y}: {'apart at 95 %' if key else 'not apart at 95 %'}")


if __name__ == "__main__":
    main()
