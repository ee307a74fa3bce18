/*
 * job_hint.c - the job-file hints added to an engine error.
 *
 * The engine (src/dem) reports what went wrong in its own terms: an overlap
 * of two spheres past its guard, a step too long for a contact.  It knows no
 * job file.  Here, where the engine's error becomes the run's, the message
 * gains the job-file keys that help and the values that would pass.
 */
#include "job_extra.h"

#include <ctype.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

double jx_youngs_for_overlap(double youngs, double ratio, double target)
{
    /* Hertz: F = (4/3) E* sqrt(R*) delta^(3/2), so under the same forces
     * delta ~ E^(-2/3) for a static load and, for an impact at a given
     * speed, delta ~ E^(-2/5); the impact is what trips the guard, and the
     * static rule asks for less, so the impact's exponent is the safe one. */
    if (!(youngs > 0) || !(ratio > 0) || !(target > 0))
        return youngs;
    return youngs * pow(ratio / target, 2.5);
}

/* x rounded up to two significant digits (5.03e6 -> 5.1e6). */
static double up2(double x)
{
    if (!(x > 0) || !isfinite(x))
        return x;
    double e = pow(10.0, floor(log10(x)) - 1.0);
    return ceil(x / e * (1.0 - 1e-12)) * e;
}

/* The numbers of s where pattern has %g (strtod's numbers), as sscanf reads
 * them with %lg: a blank in pattern matches any blanks, other characters
 * themselves; reading stops at the first mismatch.  The count read (at most
 * max). */
static int scan_numbers(const char *s, const char *pattern, double *v, int max)
{
    int n = 0;
    for (const char *f = pattern; *f;) {
        if (f[0] == '%' && f[1] == 'g') {
            char *e;
            if (n == max)
                break;
            double x = strtod(s, &e);
            if (e == s)
                break;
            v[n++] = x;
            s = e;
            f += 2;
        } else if (isspace((unsigned char)*f)) {
            while (isspace((unsigned char)*s))
                s++;
            f++;
        } else if (*f == *s) {
            s++;
            f++;
        } else {
            break;
        }
    }
    return n;
}

static void append(core_error *err, const char *text)
{
    size_t n = strnlen(err->msg, sizeof err->msg);
    snprintf(err->msg + n, sizeof err->msg - n, "%s", text);
}

int jx_unstable_hint(const pack_pour_options *o, int rc, core_error *err)
{
    if (rc != CORE_EFAIL || !err || !strstr(err->msg, "unstable:"))
        return rc;
    const char *method = o->deposition.method ? o->deposition.method : "cloud";
    const double E = o->material.youngs;
    char h[900], dep[200];
    /* the deposition: grains released near the bed land slower */
    if (strcmp(method, "pluviation") == 0)
        snprintf(dep, sizeof dep,
                 "a lower deposition.pluviation.drop_height (now %g mm) or velocity (now %g m/s)",
                 1e3 * o->deposition.pluviation.drop_height, o->deposition.pluviation.velocity);
    else if (strcmp(method, "stream") == 0)
        snprintf(dep, sizeof dep,
                 "a lower deposition.stream.velocity (now %g m/s), or deposition.method: "
                 "pluviation",
                 o->deposition.stream.velocity);
    else
        snprintf(dep, sizeof dep,
                 "deposition.method: pluviation or stream (now %s; grains released near the bed "
                 "land slower)",
                 method);
    const char *p = strstr(err->msg, "overlap by ");
    const char *q = strstr(err->msg, "(r = ");
    double ov[3], rr[2];
    if (p && scan_numbers(p, "overlap by %g m, %g of the smaller radius (limit %g)", ov, 3) == 3 &&
        ov[1] > 0 && ov[2] > 0) {
        const double delta = ov[0], limit = ov[2];
        double ratio = ov[1];
        /* The message prints the ratio to 3 digits, so 1.004 reads as the
         * limit 1 itself; the overlap and the radii give it to 4. */
        if (q && scan_numbers(q, "(r = %g, %g m)", rr, 2) == 2 && fmin(rr[0], rr[1]) > 0 &&
            delta > 0)
            ratio = delta / fmin(rr[0], rr[1]);
        double pass = up2(jx_youngs_for_overlap(E, ratio, limit));
        if (!(pass > E)) /* a stiffer material, never the one that failed */
            pass = up2(E * 1.01);
        double margin = up2(jx_youngs_for_overlap(E, ratio, 0.8 * limit));
        snprintf(h, sizeof h,
                 ". To pass, in the job file: material.youngs_modulus >= %.3g Pa (now %.3g; "
                 "overlaps at impact scale as E^(-2/5); %.2g leaves a 20 %% margin), or "
                 "dem.dt_fraction < %g (e.g. %g), or dem.overlap_limit > %.3g (now %g) if such "
                 "overlaps are acceptable, or %s",
                 pass, E, margin, o->dt_fraction, 0.5 * o->dt_fraction, ratio, limit, dep);
    } else {
        snprintf(h, sizeof h,
                 ". What helps, in the job file: a stiffer material.youngs_modulus (now %.3g Pa; "
                 "overlaps at impact scale as E^(-2/5)), dem.dt_fraction < %g (e.g. %g), a "
                 "larger dem.overlap_limit (now %g) if such overlaps are acceptable, or %s",
                 E, o->dt_fraction, 0.5 * o->dt_fraction, o->overlap_limit, dep);
    }
    append(err, h);
    return rc;
}
