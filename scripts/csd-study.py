#!/usr/bin/python3
"""The pore network's D_c* over the runs of a study (issue 17, item 4), per case and
across seeds, with the fractions it lets through beside what the thesis saw.

    /usr/bin/python3 scripts/csd-study.py DB --study STUDY [--suffsim BIN] [--jobs DIR]

For every finished run with a run file, `suffsim csd --packing RUN.h5 --soil SOIL
--json`, SOIL the run's soil file (jobs/soils/<psd name>.yaml, lower case; the
run's container is read from the run's own files).
- st runs (jobs/st-seeds.yaml): grouped by st.case; two networks per run: every
  bead in the packing (F1..F6, the finer beads lumped into F6 as the ST jobs build
  them) and the skeleton alone (--fractions 1..5: F1..F5).  The fractions that pass
  in most seeds are put beside the thesis's observation (st.measured: moved,
  suffusive) and the packing model's prediction (suffsim criteria SOIL), each
  marked agree or differ.
- sft runs: grouped by soil, container diameter, mass scale and steps; the packing
  is the skeleton of the steps made (F1..Fk); per later fraction in how many seeds
  it is finer than D_c* (could be carried through the skeleton: fill) or not.
Per group: seeds, the bed's D_c* (mean, sd, 95 % interval of the mean, Student t),
D_c*/D_max, and the D_c* of the depth windows (3 D_max thick) over all seeds.  Reads the database read-only; needs scipy.
"""
import argparse
import json
import math
import os
import sqlite3
import subprocess
import sys

from scipy import stats


def ci95(v):
    n = len(v)
    m = sum(v) / n
    if n < 2:
        return m, float("nan"), float("nan")
    sd = math.sqrt(sum((x - m) ** 2 for x in v) / (n - 1))
    return m, sd, stats.t.ppf(0.975, n - 1) * sd / math.sqrt(n)


def csd(binary, h5, soil, extra):
    out = subprocess.run([binary, "csd", "--packing", h5, "--soil", soil, "--json"] + extra,
                         capture_output=True, text=True)
    if out.returncode != 0:
        sys.exit(f"{h5}: suffsim csd failed: {out.stderr.strip()}")
    return json.loads(out.stdout)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("db")
    ap.add_argument("--study", required=True)
    ap.add_argument("--suffsim", default="build/src/cli/suffsim")
    ap.add_argument("--jobs", default="jobs")
    a = ap.parse_args()
    db = sqlite3.connect(f"file:{a.db}?mode=ro", uri=True)
    rows = db.execute(
        "SELECT id, job_type, params, h5_path FROM runs WHERE study = ? AND status = 'done' "
        "ORDER BY idx", (a.study,)).fetchall()
    groups, measured, soils = {}, {}, {}
    for rid, jt, params, h5 in rows:
        if not h5 or not os.path.exists(h5):
            continue
        p = json.loads(params)
        soil = os.path.join(a.jobs, "soils", p["psd"]["name"].lower() + ".yaml")
        if jt == "st":
            case = p["st"]["case"]
            measured[case] = p["st"].get("measured", {})
            variants = (("all beads F1..F6", []), ("skeleton F1..F5", ["--fractions", "1,2,3,4,5"]))
            for vname, extra in variants:
                key = (case, vname)
                groups.setdefault(key, []).append(csd(a.suffsim, h5, soil, extra))
                soils[key] = soil
        elif jt == "sft":
            k = p["sft"]["steps"]
            key = (f"{p['psd']['name']} {p['container']['diameter']} mm x{p['psd']['mass_scale']}",
                   f"skeleton F1..F{k}")
            groups.setdefault(key, []).append(csd(a.suffsim, h5, soil, []))
            soils[key] = soil
    if not groups:
        sys.exit("no finished run with a run file in the study")
    names = [f["name"] for f in next(iter(groups.values()))[0]["soil_fractions"]]
    print("| case | network | seeds | D_c* of the bed [mm]: mean ± sd (95 % CI) | D_c*/D_max |"
          " D_c* of the windows [mm]: min / median / max (n) |"
          " seeds in which each fraction is finer than D_c* (" + " ".join(names) + ") |")
    print("|---|---|---|---|---|---|---|")
    most = {}
    for key, ds in sorted(groups.items()):
        dc = [d["bed"]["dc_mm"] for d in ds]
        m, sd, h = ci95(dc)
        passes = [sum(1 for d in ds if d["soil_fractions"][i]["finer_percent"] > 0)
                  for i in range(len(names))]
        most[key] = [names[i] for i in range(len(names)) if 2 * passes[i] > len(ds)]
        win = sorted(w["dc_mm"] for d in ds for w in d["windows"])
        wtxt = (f"{win[0]:.2f} / {win[len(win) // 2]:.2f} / {win[-1]:.2f} ({len(win)})"
                if win else "-")
        print(f"| {key[0]} | {key[1]} | {len(ds)} | {m:.3f} ± {sd:.3f} (± {h:.3f}) |"
              f" {m / ds[0]['dmax_mm']:.4f} | {wtxt} | {' '.join(str(x) for x in passes)} |")
    if not measured:
        return
    print()
    print("| case | network | finer than D_c* in most seeds | thesis: moved / suffusive |"
          " vs moved | vs suffusive | packing model: suffusive |")
    print("|---|---|---|---|---|---|---|")
    for key, pas in sorted(most.items()):
        pm = subprocess.run([a.suffsim, "criteria", soils[key], "--json"], capture_output=True,
                            text=True)
        pm_suff = json.loads(pm.stdout)["packing_model"]["suffusive"] if pm.returncode == 0 else []
        mv = measured[key[0]].get("moved", [])
        su = measured[key[0]].get("suffusive", [])
        print(f"| {key[0]} | {key[1]} | {', '.join(pas) or '-'} | {', '.join(mv)} /"
              f" {', '.join(su)} | {'agree' if pas == mv else 'differ'} |"
              f" {'agree' if pas == su else 'differ'} | {', '.join(pm_suff)} |")


if __name__ == "__main__":
    main()
