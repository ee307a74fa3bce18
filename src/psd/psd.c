/*
 * psd.c - the particle size distribution model: checks, gradation curve,
 * D_x / C_U / C_C, expected particle counts, truncation and the cumulative
 * mixtures of the sequential fill test.
 */
#include "psd.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

void psd_init(psd *p)
{
    memset(p, 0, sizeof *p);
    p->density = 2650.0;
}

static void issue(psd_issue *issues, size_t max, size_t *n, int frac, const char *field,
                  const char *fmt, ...) __attribute__((format(printf, 6, 7)));

static void issue(psd_issue *issues, size_t max, size_t *n, int frac, const char *field,
                  const char *fmt, ...)
{
    if (*n < max) {
        va_list ap;
        issues[*n].fraction = frac;
        issues[*n].field = field;
        va_start(ap, fmt);
        vsnprintf(issues[*n].msg, sizeof issues[*n].msg, fmt, ap);
        va_end(ap);
    }
    (*n)++;
}

size_t psd_check(const psd *p, double tol, psd_issue *issues, size_t max)
{
    size_t n = 0;
    double sum = 0.0;
    if (p->n == 0) {
        issue(issues, max, &n, -1, "fractions", "a PSD needs at least one fraction");
        return n;
    }
    if (!(p->density > 0.0) || !isfinite(p->density))
        issue(issues, max, &n, -1, "density", "the density must be positive, found %g kg/m3",
              p->density);
    for (size_t i = 0; i < p->n; i++) {
        const psd_fraction *f = &p->f[i];
        int fi = (int)i;
        if (!(f->d_min > 0.0) || !isfinite(f->d_min))
            issue(issues, max, &n, fi, "d_min", "diameters must be positive, found %g mm",
                  f->d_min);
        if (!(f->d_max >= f->d_min) || !isfinite(f->d_max))
            issue(issues, max, &n, fi, "d_max",
                  "the range must have d_min <= d_max, found [%g, %g] mm", f->d_min, f->d_max);
        if (!(f->d_rep > 0.0) || !isfinite(f->d_rep))
            issue(issues, max, &n, fi, "d_rep",
                  "the representative diameter must be positive, found %g mm", f->d_rep);
        if (!(f->mass >= 0.0) || !isfinite(f->mass))
            issue(issues, max, &n, fi, "mass", "a mass share must be >= 0 %%, found %g", f->mass);
        else
            sum += f->mass;
        if (i > 0) {
            const psd_fraction *g = &p->f[i - 1];
            if (f->d_max > g->d_min * (1.0 + 1e-12))
                issue(issues, max, &n, fi, f->d_min == f->d_max ? "d" : "range",
                      "fractions must be listed coarsest first without overlap: %s reaches "
                      "%g mm, above the %g mm lower bound of %s",
                      f->name, f->d_max, g->d_min, g->name);
            if (!(f->d_rep < g->d_rep))
                issue(issues, max, &n, fi, "d_rep",
                      "representative diameters must decrease from fraction to fraction: "
                      "%s has %g mm after %g mm of %s",
                      f->name, f->d_rep, g->d_rep, g->name);
        }
    }
    if (fabs(sum - 100.0) > tol)
        issue(issues, max, &n, -1, "fractions",
              "the mass shares sum to %.6g %%; they must sum to 100 %% within %g", sum, tol);
    return n;
}

int psd_from_curve(psd *p, const double *size_mm, const double *passing, size_t n, core_error *err)
{
    double s[PSD_MAX_FRACTIONS + 1], q[PSD_MAX_FRACTIONS + 1];
    if (n < 2)
        return core_error_set(err, CORE_EINVAL, "a gradation curve needs at least 2 points");
    if (n > PSD_MAX_FRACTIONS + 1)
        return core_error_set(err, CORE_EINVAL, "a gradation curve has at most %d points",
                              PSD_MAX_FRACTIONS + 1);
    /* Sort by size, largest first (insertion sort: n is small). */
    for (size_t i = 0; i < n; i++) {
        s[i] = size_mm[i];
        q[i] = passing[i];
    }
    for (size_t i = 1; i < n; i++)
        for (size_t j = i; j > 0 && s[j] > s[j - 1]; j--) {
            double t = s[j];
            s[j] = s[j - 1];
            s[j - 1] = t;
            t = q[j];
            q[j] = q[j - 1];
            q[j - 1] = t;
        }
    for (size_t i = 0; i < n; i++) {
        if (!(s[i] > 0.0))
            return core_error_set(err, CORE_EINVAL, "sieve sizes must be positive, found %g mm",
                                  s[i]);
        if (!(q[i] >= 0.0 && q[i] <= 100.0))
            return core_error_set(err, CORE_EINVAL,
                                  "%% passing must lie in [0, 100], found %g at %g mm", q[i], s[i]);
        if (i > 0 && s[i] == s[i - 1])
            return core_error_set(err, CORE_EINVAL, "the sieve size %g mm appears twice", s[i]);
        if (i > 0 && q[i] > q[i - 1])
            return core_error_set(err, CORE_EINVAL,
                                  "%% passing must not grow as the sieve gets smaller: %g %% at "
                                  "%g mm after %g %% at %g mm",
                                  q[i], s[i], q[i - 1], s[i - 1]);
    }
    if (fabs(q[0] - 100.0) > 1e-9)
        return core_error_set(err, CORE_EINVAL,
                              "the curve must reach 100 %% passing at its largest size (%g mm "
                              "has %g %%)",
                              s[0], q[0]);
    if (q[n - 1] > 1e-9)
        return core_error_set(err, CORE_EINVAL,
                              "the curve must end at 0 %% passing (%g %% pass its smallest size "
                              "%g mm): add the pan size",
                              q[n - 1], s[n - 1]);
    double density = p->density > 0 ? p->density : 2650.0;
    char name[PSD_NAME];
    memcpy(name, p->name, sizeof name);
    psd_init(p);
    memcpy(p->name, name, sizeof name);
    p->density = density;
    for (size_t i = 0; i + 1 < n; i++) {
        double m = q[i] - q[i + 1];
        if (m <= 0.0)
            continue;
        psd_fraction *f = &p->f[p->n];
        snprintf(f->name, sizeof f->name, "F%zu", p->n + 1);
        f->d_max = s[i];
        f->d_min = s[i + 1];
        f->d_rep = s[i + 1];
        f->mass = m;
        p->n++;
    }
    if (p->n == 0)
        return core_error_set(err, CORE_EINVAL, "the curve holds no mass");
    return CORE_OK;
}

double psd_dmax(const psd *p)
{
    double d = 0;
    for (size_t i = 0; i < p->n; i++)
        if (p->f[i].d_max > d)
            d = p->f[i].d_max;
    return d;
}

double psd_dmin(const psd *p)
{
    double d = INFINITY;
    for (size_t i = 0; i < p->n; i++)
        if (p->f[i].d_min < d)
            d = p->f[i].d_min;
    return p->n ? d : 0.0;
}

size_t psd_curve(const psd *p, double *d, double *pass, size_t max)
{
    /* Walk from the finest fraction up: passing rises across each fraction's
     * range (vertically for a single diameter) and stays flat in gaps. */
    size_t k = 0;
    double below = 0.0;
    for (size_t ii = p->n; ii-- > 0;) {
        const psd_fraction *f = &p->f[ii];
        if (k + 2 > max)
            break;
        d[k] = f->d_min;
        pass[k] = below;
        k++;
        below += f->mass;
        d[k] = f->d_max;
        pass[k] = below;
        k++;
    }
    return k;
}

double psd_passing(const psd *p, double dd)
{
    double d[2 * PSD_MAX_FRACTIONS], q[2 * PSD_MAX_FRACTIONS];
    size_t k = psd_curve(p, d, q, 2 * (size_t)PSD_MAX_FRACTIONS);
    if (k == 0 || dd < d[0])
        return 0.0;
    if (dd >= d[k - 1])
        return q[k - 1];
    for (size_t i = 0; i + 1 < k; i++) {
        if (dd >= d[i] && dd <= d[i + 1]) {
            if (d[i + 1] == d[i])
                continue;
            if (dd == d[i + 1] && i + 2 < k && d[i + 2] == d[i + 1])
                continue; /* a vertical step at dd: take its top */
            double t = log(dd / d[i]) / log(d[i + 1] / d[i]);
            return q[i] + t * (q[i + 1] - q[i]);
        }
    }
    /* dd sits on a vertical step: the value above the step. */
    double best = 0.0;
    for (size_t i = 0; i < k; i++)
        if (d[i] <= dd)
            best = q[i];
    return best;
}

double psd_dx(const psd *p, double x)
{
    double d[2 * PSD_MAX_FRACTIONS], q[2 * PSD_MAX_FRACTIONS];
    size_t k = psd_curve(p, d, q, 2 * (size_t)PSD_MAX_FRACTIONS);
    /* undefined without fractions or without mass (the curve never rises) */
    if (k == 0 || !(q[k - 1] > 0.0))
        return NAN;
    if (x <= 0.0 || q[0] >= x - 1e-12)
        return d[0];
    for (size_t i = 0; i + 1 < k; i++) {
        if (q[i + 1] >= x - 1e-12) {
            /* q[i] < x here: the curve crosses x inside this segment. */
            if (d[i + 1] == d[i] || q[i + 1] <= x)
                return d[i + 1];
            double t = (x - q[i]) / (q[i + 1] - q[i]);
            return d[i] * pow(d[i + 1] / d[i], t);
        }
    }
    return d[k - 1];
}

double psd_cu(const psd *p)
{
    return psd_dx(p, 60.0) / psd_dx(p, 10.0);
}

double psd_cc(const psd *p)
{
    double d30 = psd_dx(p, 30.0);
    return d30 * d30 / (psd_dx(p, 10.0) * psd_dx(p, 60.0));
}

double psd_fraction_mean_volume(const psd_fraction *f)
{
    double r1 = 0.5e-3 * f->d_min, r2 = 0.5e-3 * f->d_max;
    double er3 = 0.25 * (r1 + r2) * (r1 * r1 + r2 * r2);
    return 4.0 / 3.0 * M_PI * er3;
}

void psd_expected_counts(const psd *p, double total_mass_kg, double *counts)
{
    for (size_t i = 0; i < p->n; i++) {
        double m = total_mass_kg * p->f[i].mass / 100.0;
        counts[i] = m / (p->density * psd_fraction_mean_volume(&p->f[i]));
    }
}

const char *psd_cut_rule_name(psd_cut_rule r)
{
    switch (r) {
    case PSD_CUT_LUMP:
        return "lump";
    case PSD_CUT_DROP:
        return "drop";
    default:
        return "none";
    }
}

int psd_truncate(const psd *in, double cut_mm, psd_cut_rule rule, psd *out, core_error *err)
{
    psd tmp = *in;
    size_t keep = 0;
    double moved = 0.0;
    for (size_t i = 0; i < in->n; i++) {
        if (in->f[i].d_max < cut_mm)
            moved += in->f[i].mass;
        else
            keep = i + 1;
    }
    /* Fractions are ordered, so the kept ones are a prefix; a fraction that
     * straddles the cut is kept whole. */
    for (size_t i = keep; i < in->n; i++)
        if (in->f[i].d_max >= cut_mm)
            return core_error_set(err, CORE_EINVAL, "fractions are not ordered coarsest first");
    if (keep == 0)
        return core_error_set(err, CORE_EINVAL,
                              "truncation at %g mm would remove every fraction (D_max is %g mm)",
                              cut_mm, psd_dmax(in));
    tmp.n = keep;
    tmp.cut_rule = rule;
    tmp.cut_mm = cut_mm;
    tmp.cut_count = in->n - keep;
    tmp.cut_mass = moved;
    if (rule == PSD_CUT_LUMP) {
        tmp.f[keep - 1].mass += moved;
    } else if (rule == PSD_CUT_DROP) {
        double kept = 100.0 - moved;
        if (!(kept > 0.0))
            return core_error_set(err, CORE_EINVAL, "truncation would leave no mass");
        for (size_t i = 0; i < keep; i++)
            tmp.f[i].mass *= 100.0 / kept;
    } else {
        return core_error_set(err, CORE_EINVAL, "unknown truncation rule");
    }
    *out = tmp;
    return CORE_OK;
}

int psd_first(const psd *in, size_t k, psd *out, core_error *err)
{
    if (k == 0 || k > in->n)
        return core_error_set(err, CORE_EINVAL, "F1..F%zu: the PSD has %zu fractions", k, in->n);
    psd tmp = *in;
    double sum = 0.0;
    for (size_t i = 0; i < k; i++)
        sum += in->f[i].mass;
    if (!(sum > 0.0))
        return core_error_set(err, CORE_EINVAL, "F1..F%zu hold no mass", k);
    tmp.n = k;
    for (size_t i = 0; i < k; i++)
        tmp.f[i].mass = in->f[i].mass * 100.0 / sum;
    *out = tmp;
    return CORE_OK;
}
