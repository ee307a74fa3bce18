"""Statistics over seeds for the study tables of docs/VALIDATION.md (scripts/*-table.py):
mean, sd and the half-width of a 95 % t interval; Welch's t."""
import math

# two-sided 95 % (one-sided 97.5 %) and one-sided 95 % Student t quantiles for df 1..30; a
# fractional df (Welch) is rounded down and df > 30 takes df 30's, both conservative
T975 = [12.706, 4.303, 3.182, 2.776, 2.571, 2.447, 2.365, 2.306, 2.262, 2.228, 2.201, 2.179, 2.160,
        2.145, 2.131, 2.120, 2.110, 2.101, 2.093, 2.086, 2.080, 2.074, 2.069, 2.064, 2.060, 2.056,
        2.052, 2.048, 2.045, 2.042]
T95 = [6.314, 2.920, 2.353, 2.132, 2.015, 1.943, 1.895, 1.860, 1.833, 1.812, 1.796, 1.782, 1.771,
       1.761, 1.753, 1.746, 1.740, 1.734, 1.729, 1.725, 1.721, 1.717, 1.714, 1.711, 1.708, 1.706,
       1.703, 1.701, 1.699, 1.697]


def tq(table, df):
    return table[min(max(int(df), 1), len(table)) - 1]


def stats(v):
    v = [x for x in v if x is not None and not math.isnan(x)]
    n = len(v)
    if n == 0:
        return None
    m = sum(v) / n
    sd = math.sqrt(sum((x - m) ** 2 for x in v) / (n - 1)) if n > 1 else float('nan')
    ci = tq(T975, n - 1) * sd / math.sqrt(n) if n > 1 else float('nan')
    return n, m, sd, ci


def fmt(s, scale=1.0, dec=1):
    if s is None:
        return '-'
    n, m, sd, ci = s
    if n < 2:
        return f"{m * scale:.{dec}f}"
    return f"{m * scale:.{dec}f} ± {ci * scale:.{dec}f}"


def welch(a, b):
    """Welch's t statistic and its (Welch-Satterthwaite) degrees of freedom; the caller
    compares |t| with the two-sided 95 % t quantile at that df."""
    sa, sb = stats(a), stats(b)
    va, vb = sa[2] ** 2 / sa[0], sb[2] ** 2 / sb[0]
    t = (sa[1] - sb[1]) / math.sqrt(va + vb)
    df = (va + vb) ** 2 / (va ** 2 / (sa[0] - 1) + vb ** 2 / (sb[0] - 1))
    return t, df
