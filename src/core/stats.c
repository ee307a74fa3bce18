/*
 * stats.c - Student's t distribution for the confidence statements of the
 * studies (a separation point that holds over seeds, intervals of a mean):
 * the CDF through the regularised incomplete beta function (continued
 * fraction, Lentz's method; Press et al., Numerical Recipes, 2nd ed., 6.4)
 * and the quantile by bisection on it.
 */
#include "core.h"

#include <math.h>

/* One term aa of Lentz's method: updates its c and d and returns the factor
 * d c that the fraction's value takes. */
#define LENTZ_TINY 1e-300

static double lentz_step(double aa, double *c, double *d)
{
    const double tiny = LENTZ_TINY;
    *d = 1.0 + aa * *d;
    if (fabs(*d) < tiny)
        *d = tiny;
    *c = 1.0 + aa / *c;
    if (fabs(*c) < tiny)
        *c = tiny;
    *d = 1.0 / *d;
    return *d * *c;
}

/* Continued fraction of the incomplete beta function I_x(a, b). */
static double betacf(double a, double b, double x)
{
    const double tiny = LENTZ_TINY, eps = 1e-15;
    double qab = a + b, qap = a + 1.0, qam = a - 1.0;
    double c = 1.0, d = 1.0 - qab * x / qap;
    if (fabs(d) < tiny)
        d = tiny;
    d = 1.0 / d;
    double h = d;
    for (int m = 1; m <= 300; m++) {
        int m2 = 2 * m;
        h *= lentz_step(m * (b - m) * x / ((qam + m2) * (a + m2)), &c, &d);
        double del = lentz_step(-(a + m) * (qab + m) * x / ((a + m2) * (qap + m2)), &c, &d);
        h *= del;
        if (fabs(del - 1.0) < eps)
            break;
    }
    return h;
}

static double ibeta(double a, double b, double x)
{
    if (x <= 0.0)
        return 0.0;
    if (x >= 1.0)
        return 1.0;
    double bt = exp(lgamma(a + b) - lgamma(a) - lgamma(b) + a * log(x) + b * log(1.0 - x));
    if (x < (a + 1.0) / (a + b + 2.0))
        return bt * betacf(a, b, x) / a;
    return 1.0 - bt * betacf(b, a, 1.0 - x) / b;
}

double core_t_cdf(double t, double df)
{
    if (!(df > 0.0) || isnan(t))
        return NAN;
    double x = df / (df + t * t);
    double tail = 0.5 * ibeta(0.5 * df, 0.5, x); /* P(T > |t|) */
    return t >= 0.0 ? 1.0 - tail : tail;
}

double core_t_quantile(double p, double df)
{
    if (!(p > 0.0 && p < 1.0) || !(df > 0.0))
        return NAN;
    double lo = -1e3, hi = 1e3;
    for (int i = 0; i < 200; i++) {
        double mid = 0.5 * (lo + hi);
        if (core_t_cdf(mid, df) < p)
            lo = mid;
        else
            hi = mid;
        if (hi - lo < 1e-12 * (1.0 + fabs(mid)))
            break;
    }
    return 0.5 * (lo + hi);
}
