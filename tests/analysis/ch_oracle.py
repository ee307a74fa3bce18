#!/usr/bin/python3
"""ch_oracle.py - a direct transcription of the MATLAB program of appendix C.3
(Salehi Sadaghiani 2016) into numpy + scikit-image, the test oracle for
suffsim's C_H (tests/analysis/test_analysis.c, acceptance item 1).

usage: ch_oracle.py MANIFEST
Each manifest line: IMAGE MODE U PARAM[,PARAM...]
  IMAGE  raw image: a text line "W H" then W*H bytes (0 pore, nonzero solid),
         already in the C.3 polarity (wb2: particles = 1)
  MODE   matlab | corrected
Output per line: "case K" then per division "j side C_H" (repr) or
"j side undefined" where MATLAB would produce NaN.

Lines follow the MATLAB; comments name the MATLAB statement they stand for.
"""
import sys
import warnings
from fractions import Fraction

import numpy as np
from skimage.measure import label, regionprops

warnings.simplefilter("ignore")  # 0/0 -> NaN, as in MATLAB


def read_image(path):
    with open(path, "rb") as f:
        w, h = (int(t) for t in f.readline().split())
        data = np.frombuffer(f.read(w * h), dtype=np.uint8)
    return (data.reshape(h, w) != 0).astype(np.uint8)


def ellipse_moments(coords):
    # regionprops' ComputeEllipseParams: x = column, y = row (1-based), y up,
    # normalised second central moments + 1/12.  The central moments are
    # formed exactly (integer sums) before rounding: for shapes with equal
    # principal moments the orientation is ill-conditioned, and floating
    # sums make it 0 or +-90 by chance (docs/analysis.md).
    y = [int(r) + 1 for r in coords[:, 0]]
    x = [int(c) + 1 for c in coords[:, 1]]
    a = len(x)
    sx, sy = sum(x), sum(y)
    sxx = sum(v * v for v in x)
    syy = sum(v * v for v in y)
    sxy = sum(p * q for p, q in zip(x, y))
    uxx = float(Fraction(a * sxx - sx * sx, a * a)) + 1.0 / 12
    uyy = float(Fraction(a * syy - sy * sy, a * a)) + 1.0 / 12
    uxy = -float(Fraction(a * sxy - sx * sy, a * a))     # y = -(y - ybar)
    common = np.sqrt((uxx - uyy) ** 2 + 4 * uxy ** 2)
    return uxx, uyy, uxy, common


def matlab_orientation(coords):
    uxx, uyy, uxy, common = ellipse_moments(coords)
    if uyy > uxx:
        num, den = uyy - uxx + common, 2 * uxy
    else:
        num, den = 2 * uxy, uxx - uyy + common
    if num == 0 and den == 0:
        return 0.0
    return 180 / np.pi * np.arctan(num / den)


def matlab_eccentricity(coords):
    uxx, uyy, uxy, common = ellipse_moments(coords)
    major = 2 * np.sqrt(2) * np.sqrt(uxx + uyy + common)
    minor = 2 * np.sqrt(2) * np.sqrt(max(uxx + uyy - common, 0))
    return 2 * np.sqrt(max((major / 2) ** 2 - (minor / 2) ** 2, 0)) / major


def haus_dim(image):
    # hausDim.m (appendix C.4)
    if image.size == 0:
        return float("nan")
    max_dim = max(image.shape)
    new_dim = int(2 ** np.ceil(np.log2(max_dim)))
    img = np.zeros((new_dim, new_dim), dtype=bool)
    img[: image.shape[0], : image.shape[1]] = image != 0
    counts, res = [], []
    box = new_dim
    while box >= 1:
        k = new_dim // box
        counts.append(img.reshape(k, box, k, box).any(axis=(1, 3)).sum())
        res.append(1.0 / box)
        box //= 2
    if len(counts) < 2 or min(counts) == 0:
        return float("nan")
    return np.polyfit(np.log(res), np.log(counts), 1)[0]


def subimage_values(sub, mode, u_width, params):
    if sub.size == 0:                                     # an empty (truncated) sub-image
        props = []
    else:
        lab = label(sub, connectivity=2)                  # bwconncomp(subImages{i}, 8)
        props = regionprops(lab)
    k = len(props)
    centroids = np.array([[p.centroid[1] + 1, p.centroid[0] + 1] for p in props])
    out = {}
    if mode == "matlab":
        out["number"] = 0 if k == 0 else max(k, 2)        # NUM = max(size(centroids))
    else:
        out["number"] = k
    if k >= 2:                                            # mean(pdist(centroids)), NaN -> 0
        d = [np.hypot(*(centroids[a] - centroids[b])) for a in range(k) for b in range(a + 1, k)]
        out["distance"] = np.mean(d)
    else:
        out["distance"] = 0.0
    areas = np.array([p.area for p in props], dtype=float)
    area_total = u_width ** 2                             # Area_Total = u_width^2
    out["porosity"] = (area_total - areas.sum()) / area_total
    edias = np.sqrt(4 * areas / np.pi)                    # 'EquivDiameter'
    out["diameter"] = edias.mean() if k else 0.0          # m_edia(isnan(m_edia)) = 0
    out["orientation"] = np.mean([matlab_orientation(p.coords) for p in props]) if k else 0.0
    out["eccentricity"] = np.mean([matlab_eccentricity(p.coords) for p in props]) if k else 0.0
    dfv = haus_dim(sub)
    out["fractal"] = 0.0 if np.isnan(dfv) else dfv
    return [out[p] for p in params]


def matlab_cov_abs_sum(c):
    if c.shape[0] == 1:
        # cov of a 1 x P row vector is the variance of its entries
        v = c[0]
        cm = np.array([[np.var(v, ddof=1) if v.size > 1 else v[0] * 0.0]])  # var(NaN) = NaN
    else:
        cm = np.atleast_2d(np.cov(c, rowvar=False, ddof=1))
    cm = np.where(cm < 0, cm * -1, cm)                    # while any(idx) ... *-1
    return cm.sum()                                       # sum(sum(COVMATRIX))


def coefficient(wb2, mode, u, params):
    rows, cols = wb2.shape
    n = rows if mode == "matlab" else min(rows, cols)     # n = Image_size(1,1)
    n0 = n
    result = []
    for j in range(1, u + 1):
        if mode == "matlab":
            if n % j != 0:                                # n = n - rem(n, j)
                n = n - n % j
            my_image = wb2[: min(n, rows), : min(n, cols)]  # imcrop(wb2, [0 0 n n])
        else:
            n = n0 - n0 % j
            my_image = wb2[:n, :n]
        u_width = n // j
        starts = range(1, n + 1, u_width)                 # x = 1:xBlockSize:n
        c = []
        for x in starts:
            for y in starts:
                sub = my_image[x - 1 : min(my_image.shape[0], x + u_width - 1),
                               y - 1 : min(my_image.shape[1], y + u_width - 1)]
                c.append(subimage_values(sub, mode, u_width, params))
        c = np.array(c, dtype=float)
        c = c / c.max(axis=0)                             # X ./ max(X), column by column
        s = matlab_cov_abs_sum(c)
        ch = (1 - s) * 100                                # C_H = (1 - sum) * 100
        result.append((j, u_width, ch))
    return result


def main():
    with open(sys.argv[1]) as f:
        cases = [line.split() for line in f if line.strip()]
    for k, (path, mode, u, params) in enumerate(cases):
        img = read_image(path)
        print("case", k)
        for j, side, ch in coefficient(img, mode, int(u), params.split(",")):
            print(j, side, "undefined" if not np.isfinite(ch) else repr(float(ch)))


if __name__ == "__main__":
    main()
