#!/usr/bin/env python3
"""Bed height and porosity of a LIGGGHTS dump (id radius x y z), with the
definition of dem-benchmarks.md and of dem_world_bed_height(): the mean, over
square cells of side d_max whose centres lie inside the container circle, of
the highest z + r in the cell; n = 1 - V_solid / (pi R^2 H)."""
import math
import sys


def main():
    dump, R, cell = sys.argv[1], float(sys.argv[2]), float(sys.argv[3])
    rows = []
    with open(dump) as f:
        lines = f.read().split("\n")
    at = next(i for i, l in enumerate(lines) if l.startswith("ITEM: ATOMS"))
    for l in lines[at + 1:]:
        p = l.split()
        if len(p) >= 5:
            rows.append((float(p[1]), float(p[2]), float(p[3]), float(p[4])))
    nc = int(math.ceil(2 * R / cell))
    x0 = y0 = -0.5 * nc * cell
    top = {}
    for r, x, y, z in rows:
        a, b = math.floor((x - x0) / cell), math.floor((y - y0) / cell)
        if a < 0 or b < 0 or a >= nc or b >= nc:
            continue
        top[(a, b)] = max(top.get((a, b), -1e300), z + r)
    s, n = 0.0, 0
    for (a, b), t in top.items():
        xc, yc = x0 + (a + 0.5) * cell, y0 + (b + 0.5) * cell
        if xc * xc + yc * yc <= R * R:
            s += t
            n += 1
    H = s / n if n else 0.0
    vs = sum(4.0 / 3.0 * math.pi * r ** 3 for r, _, _, _ in rows)
    por = 1 - vs / (math.pi * R * R * H) if H > 0 else float("nan")
    print("bed_height=%.6g porosity=%.6g particles=%d" % (H, por, len(rows)))


main()
