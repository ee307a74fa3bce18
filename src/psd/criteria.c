/*
 * criteria.c - internal-stability (suffusion) criteria of a PSD.
 *
 * The packing-model criterion is the thesis's (Salehi Sadaghiani 2016,
 * section 6.3, eqs. 6.2-6.4, Tables 6.1, 6.2, 6.5).  The classic geometric
 * criteria carry their published formulas and sources below; together they
 * give the columns of the thesis's Table 1.1 for any soil.
 */
#include "psd.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

const char *psd_verdict_name(psd_verdict v)
{
    switch (v) {
    case PSD_STABLE:
        return "stable";
    case PSD_MARGINAL:
        return "marginal";
    case PSD_UNSTABLE:
        return "unstable";
    default:
        return "undefined";
    }
}

const char *psd_verdict_letter(psd_verdict v)
{
    switch (v) {
    case PSD_STABLE:
        return "S";
    case PSD_MARGINAL:
        return "M";
    case PSD_UNSTABLE:
        return "U";
    default:
        return "-";
    }
}

double psd_filter_ratio(void)
{
    /* Thesis eq. 6.3 and Fig. 6.7: three touching circles of diameter D leave
     * a constriction that passes a circle of (2/sqrt(3) - 1) D = 0.1547 D.
     * The thesis prints eq. 6.3 as D_Fj/D_Fi >= 6.46 (fine over coarse); the
     * text and eq. 6.4 use coarse/fine <= 6.46 for stability, as done here. */
    return 1.0 / (2.0 / sqrt(3.0) - 1.0);
}

int psd_packing_model(const psd *p, const psd_pm_options *opt, psd_pm_result *r, core_error *err)
{
    psd_pm_options o = PSD_PM_OPTIONS_INIT;
    if (opt)
        o = *opt;
    if (!(o.filter_ratio > 0.0))
        o.filter_ratio = psd_filter_ratio();
    memset(r, 0, sizeof *r);
    if (p->n == 0)
        return core_error_set(err, CORE_EINVAL, "the PSD has no fractions");
    double mass = 0.0;
    for (size_t i = 0; i < p->n; i++)
        mass += p->f[i].mass;
    if (!(mass > 0.0))
        return core_error_set(err, CORE_EINVAL, "the PSD has no mass (the shares sum to %g %%)",
                              mass);
    if (!(o.rev_width_dmax > 0.0) || !(o.rows > 0.0))
        return core_error_set(err, CORE_EINVAL, "REV width and rows must be positive");
    if (!(o.washout_limit >= 0.0) || !isfinite(o.washout_limit))
        return core_error_set(err, CORE_EINVAL,
                              "the washout limit must be a percentage >= 0 (found %g)",
                              o.washout_limit);
    r->n = p->n;
    /* D_max is D_F1, the representative diameter of the coarsest fraction
     * ("D_max ~ D_F1", section 6.3): W = 5 x 20 = 100 mm in Table 6.1. */
    r->d_max = p->f[0].d_rep;
    r->width = o.rev_width_dmax * r->d_max;
    r->filter_ratio = o.filter_ratio;
    r->washout_limit = o.washout_limit;
    r->separation_mm = o.separation_mm;
    double sum_d = 0.0;
    for (size_t i = 0; i < p->n; i++)
        sum_d += p->f[i].d_rep;
    for (size_t i = 0; i < p->n; i++) {
        r->three_d[i] = o.rows * p->f[i].d_rep;
        r->ra[i] = r->three_d[i] * r->width; /* R_A,i = 3 D_Fi W */
        r->sum_ra += r->ra[i];
        r->f_ra[i] = 100.0 * p->f[i].d_rep / sum_d; /* eq. 6.2 */
        r->pdf[i] = p->f[i].mass;
        r->dra[i] = r->pdf[i] - r->f_ra[i]; /* Delta R_A = PDF - f(R_A) */
    }
    /* Positive areas: maximal runs of fractions with Delta R_A > 0. */
    for (size_t i = 0; i < p->n;) {
        if (r->dra[i] > 0.0) {
            size_t j = i;
            while (j + 1 < p->n && r->dra[j + 1] > 0.0)
                j++;
            if (r->nareas < PSD_PM_MAX_AREAS) {
                r->area_first[r->nareas] = i;
                r->area_last[r->nareas] = j;
                r->nareas++;
            }
            i = j + 1;
        } else {
            i++;
        }
    }
    /* Filter stability between positive areas (section 6.3, eqs. 6.1, 6.3,
     * 6.4), coarsest first.  The ideal packing "is internally stable, if
     * enough number (respectively mass) of each fraction F_i are available to
     * filter the upcoming fraction F_i+1" (eq. 6.1), and a fraction that is
     * not filtered "can be washed out" (PSD1: "F6, F7, F8 can be washed out
     * through F1 so they are suffusiv particles").  A fraction that washes
     * out is gone and filters nothing, so each positive area is checked
     * against the nearest coarser area that is held, not against its
     * neighbour: the finest fraction of that area against the coarsest of
     * this one, coarse/fine <= 6.46.  PSD1: D_F1 / D_F6 = 20 / 0.75 = 26.7 >
     * 6.46.  With areas F1 | F3 | F5 of D 20, 2, 0.5 mm, F3 fails against F1
     * (10 > 6.46) and is washed out; F5 is then checked against F1, not F3:
     * 40 > 6.46, suffusive too (though 2 / 0.5 = 4 would hold). */
    int unstable = 0;
    size_t filter = 0; /* the area that filters the next: first the skeleton */
    for (size_t k = 0; k + 1 < r->nareas; k++) {
        r->filter_area[k] = filter;
        r->ratio[k] = p->f[r->area_last[filter]].d_rep / p->f[r->area_first[k + 1]].d_rep;
        r->ratio_ok[k] = r->ratio[k] <= o.filter_ratio;
        if (r->ratio_ok[k]) {
            filter = k + 1; /* held: it filters the finer areas */
        } else {
            unstable = 1;
            for (size_t i = r->area_first[k + 1]; i <= r->area_last[k + 1]; i++)
                r->suffusive[i] = 1;
        }
    }
    for (size_t i = 0; i < p->n; i++)
        if (r->suffusive[i])
            r->suffusive_mass += r->pdf[i];
    /* "The mass of the washout is more than 3 %. Therefore PSD1 is internally
     * Unstable (U)" (section 6.3, after eq. 6.4): suffsim reads the sentence
     * as a condition of the U verdict, with "more than" strict.  A soil whose
     * filter check fails but whose suffusive mass is at most the limit is
     * neither stable (a check failed: "Otherwise, the PSD is internally
     * unstable") nor unstable by that sentence: marginal.  The thesis's
     * soils are far above it (PSD1 15.1 %, Table 6.5 18.5 %).  A limit of 0
     * is the filter rule alone. */
    if (!unstable)
        r->verdict = PSD_STABLE;
    else if (o.washout_limit > 0.0 && !(r->suffusive_mass > o.washout_limit))
        r->verdict = PSD_MARGINAL;
    else
        r->verdict = PSD_UNSTABLE;
    /* Mobile: finer than the skeleton (the coarsest positive area), unable to
     * fill their reserved areas (Delta R_A < 0), and not suffusive; when D_s
     * is known, only fractions finer than D_s ("the particles which are
     * smaller than D_s and cannot fill their reserved areas", section 6.3). */
    if (r->nareas > 0) {
        for (size_t i = r->area_last[0] + 1; i < p->n; i++) {
            if (r->suffusive[i] || !(r->dra[i] < 0.0))
                continue;
            if (o.separation_mm > 0.0 && !(p->f[i].d_rep < o.separation_mm))
                continue;
            r->mobile[i] = 1;
        }
    }
    return CORE_OK;
}

/* ---- curve sampling shared by the geometric criteria --------------------------- */

#define NSAMPLES (4001 + 2 * PSD_MAX_FRACTIONS)

/* The curve where the geometric criteria look: every curve point and a
 * log-spaced grid between the smallest and largest diameter, with the
 * percentage passing at each. */
typedef struct samples {
    size_t n;
    double d[NSAMPLES];
    double pass[NSAMPLES];
} samples;

/* 0 for a PSD of no fractions. */
static int sample_curve(const psd *p, samples *sp)
{
    double d[2 * PSD_MAX_FRACTIONS], q[2 * PSD_MAX_FRACTIONS];
    sp->n = 0;
    if (p->n == 0)
        return 0;
    size_t k = psd_curve(p, d, q, 2 * (size_t)PSD_MAX_FRACTIONS), n = 0;
    if (k == 0)
        return 1;
    double lo = d[0], hi = d[k - 1];
    for (size_t i = 0; i < k && n < NSAMPLES; i++)
        sp->d[n++] = d[i];
    const size_t grid = 4000;
    for (size_t i = 0; i <= grid && n < NSAMPLES; i++)
        sp->d[n++] = lo * pow(hi / lo, (double)i / (double)grid);
    for (size_t i = 0; i < n; i++)
        sp->pass[i] = psd_passing(p, sp->d[i]);
    sp->n = n;
    return 1;
}

/* Terzaghi's retention ratio D15c/D85f of the coarse part (the filter) over
 * the fine part (the base) when the gradation is split where pp % pass:
 * Kezdi's at every split, Sherard's at one. */
static double split_ratio(const psd *p, double pp)
{
    double d85f = psd_dx(p, 0.85 * pp);
    double d15c = psd_dx(p, pp + 0.15 * (100.0 - pp));
    return d15c / d85f;
}

/* The sample where value() is least (sense 1) or greatest (-1), NaN
 * meaning "not here": 0 when there is none or the extreme is infinite. */
static int extreme(const psd *p, const samples *sp,
                   double (*value)(const psd *p, double d, double pass, double limit), double limit,
                   int sense, double *best, double *at_d, double *at_pass)
{
    *best = sense > 0 ? INFINITY : -INFINITY;
    for (size_t i = 0; i < sp->n; i++) {
        double v = value(p, sp->d[i], sp->pass[i], limit);
        if (sense > 0 ? v < *best : v > *best) {
            *best = v;
            *at_d = sp->d[i];
            *at_pass = sp->pass[i];
        }
    }
    return isfinite(*best);
}

/* Kenney & Lau's H/F at a point F % passing D, for F up to f_max. */
static double kl_hf(const psd *p, double d, double f, double f_max)
{
    if (!(f > 1e-9) || f > f_max + 1e-9)
        return NAN;
    return (psd_passing(p, 4.0 * d) - f) / f;
}

/* Kezdi's ratio at the split where pp % pass, with mass on both sides. */
static double kezdi_ratio(const psd *p, double d, double pp, double unused)
{
    (void)d;
    (void)unused;
    if (!(pp > 1e-6) || !(pp < 100.0 - 1e-6))
        return NAN;
    return split_ratio(p, pp);
}

int psd_kenney_lau(const psd *p, psd_kl_result *r)
{
    /* Kenney & Lau (1985), "Internal stability of granular filters", Can.
     * Geotech. J. 22:215-225, and the closure (1986) 23:420-423: at a point
     * of the curve with F % passing diameter D, H is the % between D and 4D.
     * Evaluated for F <= 20 % (widely graded, C_U > 3) or 30 % (narrowly
     * graded).  Boundary H/F = 1.3 (1985), revised to 1.0 (1986). */
    samples sp;
    memset(r, 0, sizeof *r);
    r->verdict = PSD_UNDEFINED;
    if (!sample_curve(p, &sp))
        return CORE_EINVAL;
    r->f_max = psd_cu(p) > 3.0 ? 20.0 : 30.0;
    if (!extreme(p, &sp, kl_hf, r->f_max, 1, &r->min_hf, &r->at_d, &r->at_f)) {
        r->min_hf = 0.0; /* no part of the curve below F_max: undefined, not Inf */
        return CORE_OK;
    }
    r->verdict = r->min_hf >= 1.3 ? PSD_STABLE : r->min_hf >= 1.0 ? PSD_MARGINAL : PSD_UNSTABLE;
    return CORE_OK;
}

int psd_kezdi(const psd *p, psd_kezdi_result *r)
{
    /* Kezdi (1979), "Soil Physics", Elsevier: split the gradation at a
     * diameter into a coarse part (the filter) and a fine part (the base) and
     * apply Terzaghi's retention rule D15c/D85f <= 4 to the two parts; the
     * soil is internally stable when it holds at every split. */
    samples sp;
    memset(r, 0, sizeof *r);
    r->verdict = PSD_UNDEFINED;
    if (!sample_curve(p, &sp))
        return CORE_EINVAL;
    if (!extreme(p, &sp, kezdi_ratio, 0.0, -1, &r->max_ratio, &r->at_d, &r->at_p)) {
        r->max_ratio = 0.0; /* no split with mass on both sides: undefined, not -Inf */
        return CORE_OK;
    }
    r->verdict = r->max_ratio <= 4.0 ? PSD_STABLE : PSD_UNSTABLE;
    return CORE_OK;
}

int psd_sherard(const psd *p, double split_mm, psd_sherard_result *r)
{
    /* Sherard (1979), "Sinkholes in dams of coarse, broadly graded soils",
     * 13th ICOLD, New Delhi, vol. 2, pp. 25-35: broadly graded soils are split
     * at a separation point (1 mm in the thesis's summary, Table 1.3) and the
     * base-filter rule D15F/D85B <= 4..5 (Terzaghi; Sherard et al. 1984)
     * applied to the coarse (filter) and fine (base) parts. */
    memset(r, 0, sizeof *r);
    r->split_mm = split_mm > 0 ? split_mm : 1.0;
    r->passing = psd_passing(p, r->split_mm);
    if (!(r->passing > 1e-9) || !(r->passing < 100.0 - 1e-9)) {
        r->verdict = PSD_UNDEFINED; /* nothing on one side of the split */
        return CORE_OK;
    }
    r->ratio = split_ratio(p, r->passing);
    r->verdict = r->ratio <= 4.0 ? PSD_STABLE : r->ratio <= 5.0 ? PSD_MARGINAL : PSD_UNSTABLE;
    return CORE_OK;
}

/* h' = D90/D60 and h'' = D90/D15 of Burenkova and Wan & Fell; 0 (both left
 * 0, no NaN in a result) where either is not finite. */
static int gradient_ratios(const psd *p, double *h1, double *h2)
{
    double d90 = psd_dx(p, 90.0), d60 = psd_dx(p, 60.0), d15 = psd_dx(p, 15.0);
    *h1 = d90 / d60;
    *h2 = d90 / d15;
    if (isfinite(*h1) && isfinite(*h2))
        return 1;
    *h1 = *h2 = 0;
    return 0;
}

int psd_burenkova(const psd *p, psd_burenkova_result *r)
{
    /* Burenkova (1993), "Assessment of suffusion in non-cohesive and graded
     * soils", Filters in Geotechnical and Hydraulic Engineering, Balkema,
     * pp. 357-360, as given by Wan & Fell (2008): h' = D90/D60,
     * h'' = D90/D15; internally stable for
     *   0.76 log(h'') + 1 < h' < 1.86 log(h'') + 1.
     * The thesis's Table 1.5 prints the bounds without the logarithm; that
     * reading cannot be met by any soil (h' < h'' always), so the published
     * form is used. */
    memset(r, 0, sizeof *r);
    if (!gradient_ratios(p, &r->h1, &r->h2)) {
        r->verdict = PSD_UNDEFINED;
        return CORE_OK;
    }
    r->lower = 0.76 * log10(r->h2) + 1.0;
    r->upper = 1.86 * log10(r->h2) + 1.0;
    if (!(r->lower < r->upper)) {
        /* h'' = 1 (D90 = D15, one diameter): the stable band is empty, the
         * criterion says nothing (it would call a uniform soil unstable) */
        r->verdict = PSD_UNDEFINED;
        return CORE_OK;
    }
    r->verdict = (r->h1 > r->lower && r->h1 < r->upper) ? PSD_STABLE : PSD_UNSTABLE;
    return CORE_OK;
}

int psd_wan_fell(const psd *p, psd_wanfell_result *r)
{
    /* Wan & Fell (2008), "Assessing the potential of internal instability and
     * suffusion in embankment dams and their foundations", J. Geotech.
     * Geoenviron. Eng. 134(3):401-407, for silt-sand-gravel soils:
     *   P = e^Z / (1 + e^Z),  Z = 2.378 log(h'') - 3.648 h' + 3.701,
     * with h' = D90/D60 and h'' = D90/D15, P the probability of internal
     * instability.  The paper draws contours of P; suffsim's verdict reads
     * P <= 0.25 as stable, P >= 0.75 as unstable and between as marginal. */
    memset(r, 0, sizeof *r);
    if (!gradient_ratios(p, &r->h1, &r->h2)) {
        r->verdict = PSD_UNDEFINED;
        return CORE_OK;
    }
    r->z = 2.378 * log10(r->h2) - 3.648 * r->h1 + 3.701;
    r->probability = 1.0 / (1.0 + exp(-r->z));
    r->verdict = r->probability <= 0.25   ? PSD_STABLE
                 : r->probability >= 0.75 ? PSD_UNSTABLE
                                          : PSD_MARGINAL;
    return CORE_OK;
}

int psd_istomina(const psd *p, psd_istomina_result *r)
{
    /* Istomina (1957), "Filtration stability of soils", Gostroizdat, Moscow,
     * as cited by Kenney & Lau (1985) and Wan & Fell (2008): C_U <= 10
     * internally stable, 10 < C_U <= 20 transitional, C_U > 20 unstable. */
    memset(r, 0, sizeof *r);
    r->cu = psd_cu(p);
    if (!isfinite(r->cu)) {
        r->cu = 0.0;
        r->verdict = PSD_UNDEFINED;
        return CORE_OK;
    }
    r->verdict = r->cu <= 10.0 ? PSD_STABLE : r->cu <= 20.0 ? PSD_MARGINAL : PSD_UNSTABLE;
    return CORE_OK;
}

int psd_ch_exp(double h_max_asl, double h_max_srt, double h_field, double *ch, core_error *err)
{
    /* Thesis eq. 5.6; Table 5.3: (25.10 - 22.70) / (25.10 - 21.70) = 70.6 %. */
    double den = h_max_asl - h_max_srt;
    if (!(fabs(den) > 0.0) || !isfinite(den))
        return core_error_set(err, CORE_EUNDEF,
                              "C_H,Exp is undefined: h_max,ASL equals h_max,SRT (%g)", h_max_asl);
    *ch = (h_max_asl - h_field) / den;
    return CORE_OK;
}

double psd_h_eq_field(double volume, double d_max)
{
    /* Thesis eq. 5.7: h_eq,field = 4 / (pi 5^2) * V_SFT / D_max^2. */
    return 4.0 / (M_PI * 25.0) * volume / (d_max * d_max);
}

int psd_ch_exp_heights(const psd_ch_exp_input *in, const psd *p, double *h_max_asl,
                       double *h_max_srt, double *h_field, core_error *err)
{
    /* h_max,SRT and h_max,S,ASL are read at a step of the SFT, not as the
     * column maxima (Table 5.3: SRT at F1..4, ALS at F1..5; docs/criteria.md). */
    if (in->h_max_srt > 0.0)
        *h_max_srt = in->h_max_srt;
    else if (in->srt_at > 0 && (size_t)in->srt_at <= in->n_srt)
        *h_max_srt = in->srt_heights[in->srt_at - 1];
    else
        return core_error_set(err, CORE_EINVAL,
                              "give h_max_srt, or srt_heights with srt_at (the step F1..k at "
                              "which the homogeneous skeleton reaches its height: the separation "
                              "fraction)");
    if (in->h_max_asl > 0.0)
        *h_max_asl = in->h_max_asl;
    else if (in->asl_at > 0 && (size_t)in->asl_at <= in->n_asl)
        *h_max_asl = in->asl_heights[in->asl_at - 1];
    else
        return core_error_set(err, CORE_EINVAL, "give h_max_asl, or asl_heights with asl_at");
    if (in->h_field > 0.0)
        *h_field = in->h_field;
    else if (in->field_volume > 0.0)
        *h_field = psd_h_eq_field(in->field_volume, psd_dmax(p) / 10.0); /* V cm^3, D_max cm */
    else
        return core_error_set(err, CORE_EINVAL, "give h_field or field_volume");
    return CORE_OK;
}

int psd_assess(const psd *p, const psd_assess_options *opt, psd_assessment *a, core_error *err)
{
    psd_assess_options def = PSD_ASSESS_OPTIONS_INIT;
    if (!opt)
        opt = &def;
    memset(a, 0, sizeof *a);
    a->pm_opt = opt->pm;
    int rc = psd_packing_model(p, &opt->pm, &a->pm, err);
    if (rc)
        return rc;
    psd_kenney_lau(p, &a->kl);
    psd_kezdi(p, &a->kz);
    psd_sherard(p, opt->sherard_split_mm, &a->sh);
    psd_burenkova(p, &a->bu);
    psd_wan_fell(p, &a->wf);
    psd_istomina(p, &a->is);
    if (opt->has_ch_exp) {
        if ((rc = psd_ch_exp_heights(&opt->ch, p, &a->h_max_asl, &a->h_max_srt, &a->h_field, err)))
            return rc;
        core_error e;
        core_error_clear(&e);
        a->has_ch_exp = 1;
        a->ch_rc = psd_ch_exp(a->h_max_asl, a->h_max_srt, a->h_field, &a->ch_exp, &e);
        if (a->ch_rc)
            snprintf(a->ch_msg, sizeof a->ch_msg, "%s", e.msg);
    }
    return CORE_OK;
}
