/*
 * psd.h - particle size distributions and suffusion criteria.
 *
 * Units at this interface: diameters in mm, mass shares in % (of the total
 * mass), masses in kg, densities in kg/m^3, heights in the unit the caller
 * gives (C_H,Exp is a ratio).
 *
 * A PSD is an ordered list of fractions, coarsest first (F1 = the largest, as
 * in the thesis).  A fraction is a diameter range [d_min, d_max] with radii
 * uniform in number inside it (LIGGGHTS `radius uniform`), or one diameter
 * (d_min == d_max); d_rep is its representative diameter D_Fi for the
 * packing-model criterion and the discrete measures.
 *
 * The gradation curve (% passing against diameter) has a point at every
 * fraction bound; D_x is read from it by linear interpolation in log(d).
 */
#ifndef SUFFSIM_PSD_H
#define SUFFSIM_PSD_H

#include "core.h"

#include <stddef.h>

#define PSD_MAX_FRACTIONS 64
#define PSD_NAME 64

typedef struct psd_fraction {
    char name[16]; /* "F1", ... (or the name the soil file gives) */
    double d_min;  /* mm */
    double d_max;  /* mm; == d_min for a single diameter */
    double d_rep;  /* mm, representative diameter D_Fi */
    double mass;   /* % of the total mass */
    int draw;      /* how diameters are drawn inside [d_min, d_max]: PSD_DRAW_RADIUS or
                      PSD_DRAW_LOG_MASS */
} psd_fraction;

/* How the sizes of a range fraction are drawn (pack_psd_particles):
 *   RADIUS    radii uniform in number (LIGGGHTS `radius uniform`, the default);
 *   LOG_MASS  the mass spread evenly over log d, as in a sieve class of a graded
 *             soil: the number density falls as d^-4, so small grains are many. */
enum { PSD_DRAW_RADIUS = 0, PSD_DRAW_LOG_MASS = 1 };

typedef enum psd_cut_rule {
    PSD_CUT_NONE = 0,
    PSD_CUT_LUMP, /* mass below the cut becomes extra particles of the finest kept fraction
                     (thesis 6.4.2) */
    PSD_CUT_DROP  /* mass below the cut is left out; kept shares are renormalised to 100 % */
} psd_cut_rule;

typedef struct psd {
    char name[PSD_NAME];
    double density; /* kg/m^3 of the solid */
    size_t n;
    psd_fraction f[PSD_MAX_FRACTIONS];
    /* What truncation did to it (PSD_CUT_NONE when untouched). */
    psd_cut_rule cut_rule;
    double cut_mm;    /* fractions with d_max < cut_mm were affected */
    size_t cut_count; /* how many fractions were removed */
    double cut_mass;  /* % of the original mass moved (lump) or dropped */
} psd;

void psd_init(psd *p);

/* Semantic checks beyond the schema: diameters positive and d_min <= d_max,
 * fractions ordered coarsest first and not overlapping (touching bounds are
 * allowed), d_rep positive and strictly decreasing, masses >= 0 summing to
 * 100 within tol (in percentage points).  Each problem is reported with the
 * index of the fraction (-1: the whole PSD) and the field it concerns. */
typedef struct psd_issue {
    int fraction;      /* index, or -1 */
    const char *field; /* "mass", "d_min", "d_rep", ... */
    char msg[256];
} psd_issue;
/* Returns the number of issues (at most max are stored). */
size_t psd_check(const psd *p, double tol, psd_issue *issues, size_t max);

/* Gradation-curve input: (size mm, % passing) points in any order.
 * Discretisation: every interval between consecutive sieve sizes becomes one
 * fraction [s_k+1, s_k] with mass P(s_k) - P(s_k+1) and d_rep = s_k+1 (the
 * sieve it is retained on); intervals with zero mass are left out.  The curve
 * must be non-decreasing, reach 100 % at its largest size and 0 % at its
 * smallest (the pan).  Returns CORE_EINVAL with a message otherwise. */
int psd_from_curve(psd *p, const double *size_mm, const double *passing, size_t n, core_error *err);

/* The gradation curve: up to 2n+2 points (d mm ascending, % passing). */
size_t psd_curve(const psd *p, double *d, double *pass, size_t max);
/* % passing at diameter d. */
double psd_passing(const psd *p, double d);
/* D_x: the smallest diameter with at least x % passing (0 < x <= 100),
 * log-linear between curve points.  x <= 0 gives the smallest diameter.
 * NaN (and so C_U, C_C) for a PSD without fractions or without mass, which
 * psd_check reports; the criteria then give PSD_UNDEFINED or CORE_EINVAL,
 * and their result fields are 0, never NaN or Inf. */
double psd_dx(const psd *p, double x);
double psd_cu(const psd *p);   /* D60/D10 */
double psd_cc(const psd *p);   /* D30^2/(D10 D60) */
double psd_dmax(const psd *p); /* largest d_max */
double psd_dmin(const psd *p); /* smallest d_min */

/* Mean particle volume of a fraction (m^3): radii uniform in number in
 * [r1, r2] gives E[r^3] = (r1+r2)(r1^2+r2^2)/4. */
double psd_fraction_mean_volume(const psd_fraction *f);
/* Expected particle count of each fraction for a total mass (kg) at the
 * PSD's density; counts[i] is real-valued. */
void psd_expected_counts(const psd *p, double total_mass_kg, double *counts);

/* Truncation below cut_mm: fractions with d_max < cut_mm are removed; their
 * mass is lumped into the finest kept fraction or dropped (shares
 * renormalised).  The result records what was done.  CORE_EINVAL if nothing
 * would remain. */
int psd_truncate(const psd *in, double cut_mm, psd_cut_rule rule, psd *out, core_error *err);
/* Keep only the first k fractions (F1..Fk), shares renormalised: the
 * cumulative mixtures of the sequential fill test. */
int psd_first(const psd *in, size_t k, psd *out, core_error *err);
const char *psd_cut_rule_name(psd_cut_rule r);

/* ---- suffusion criteria ------------------------------------------------------ */

typedef enum psd_verdict {
    PSD_STABLE = 0,
    PSD_MARGINAL = 1,
    PSD_UNSTABLE = 2,
    PSD_UNDEFINED = 3 /* the criterion cannot be evaluated for this soil */
} psd_verdict;
const char *psd_verdict_name(psd_verdict v);   /* "stable", ... */
const char *psd_verdict_letter(psd_verdict v); /* "S", "M", "U", "-" (Table 1.1) */

/* The packing-model criterion, thesis section 6.3 (Tables 6.1, 6.2, 6.5). */
typedef struct psd_pm_options {
    double rev_width_dmax; /* W = rev_width_dmax * D_max (5) */
    double rows;           /* R_A,i = rows * D_Fi * W (3) */
    double filter_ratio;   /* coarse/fine ratio limit 1/(2/sqrt(3) - 1) = 6.464 (0: that) */
    double separation_mm;  /* D_s when known (e.g. from an SFT), 0 = unknown */
    /* "The mass of the washout is more than 3 %. Therefore PSD1 is internally
     * Unstable" (section 6.3): a soil with suffusive fractions is unstable
     * when their mass exceeds washout_limit (%), marginal when it does not;
     * 0 = no threshold (any suffusive fraction makes it unstable). */
    double washout_limit;
} psd_pm_options;
#define PSD_PM_WASHOUT_LIMIT 3.0
#define PSD_PM_OPTIONS_INIT                                                                        \
    {                                                                                              \
        .rev_width_dmax = 5.0, .rows = 3.0, .filter_ratio = 0.0, .separation_mm = 0.0,             \
        .washout_limit = PSD_PM_WASHOUT_LIMIT                                                      \
    }
/* 1 / (2/sqrt(3) - 1): the largest sphere that passes the constriction of
 * three touching equal circles has diameter (2/sqrt(3) - 1) D. */
double psd_filter_ratio(void);

#define PSD_PM_MAX_AREAS (PSD_MAX_FRACTIONS / 2 + 1)

typedef struct psd_pm_result {
    size_t n;
    double d_max;                      /* mm, D_max of the PSD */
    double width;                      /* mm, W */
    double three_d[PSD_MAX_FRACTIONS]; /* mm, rows * D_Fi */
    double ra[PSD_MAX_FRACTIONS];      /* mm^2, reserved area */
    double f_ra[PSD_MAX_FRACTIONS];    /* %, D_Fi / sum D_F */
    double pdf[PSD_MAX_FRACTIONS];     /* %, mass share */
    double dra[PSD_MAX_FRACTIONS];     /* %, PDF - f(R_A) */
    double sum_ra;                     /* mm^2 */
    size_t nareas;                     /* positive areas: runs of dra > 0 */
    size_t area_first[PSD_PM_MAX_AREAS];
    size_t area_last[PSD_PM_MAX_AREAS];
    /* The filter check of area k+1: filter_area[k] is the area it is checked
     * against (the nearest coarser area that is not washed out itself),
     * ratio[k] = D of the finest fraction of that area / D of the coarsest of
     * area k+1, ratio_ok[k] whether it is filter stable (ratio <= filter_ratio). */
    size_t filter_area[PSD_PM_MAX_AREAS];
    double ratio[PSD_PM_MAX_AREAS];
    int ratio_ok[PSD_PM_MAX_AREAS];
    double filter_ratio;
    double washout_limit; /* %, the threshold used (0 = none) */
    psd_verdict verdict;
    int suffusive[PSD_MAX_FRACTIONS]; /* can be washed out */
    int mobile[PSD_MAX_FRACTIONS];    /* can move, but is held */
    double suffusive_mass;            /* % */
    double separation_mm;             /* D_s used (0 = none given) */
} psd_pm_result;

int psd_packing_model(const psd *p, const psd_pm_options *opt, psd_pm_result *r, core_error *err);

/* Kenney & Lau (1985, 1986): H/F along the curve, H = P(4D) - P(D), F = P(D),
 * for F up to 20 % (C_U > 3, widely graded) or 30 % (C_U <= 3).  Stable when
 * min H/F >= 1.3 (the 1985 boundary), unstable below 1.0 (the 1986 boundary),
 * marginal between. */
typedef struct psd_kl_result {
    double f_max;  /* % */
    double min_hf; /* min H/F */
    double at_f;   /* % passing where the minimum occurs */
    double at_d;   /* mm */
    psd_verdict verdict;
} psd_kl_result;
int psd_kenney_lau(const psd *p, psd_kl_result *r);

/* Kezdi (1979): split the curve at every diameter; D15 of the coarse part
 * over D85 of the fine part must not exceed 4. */
typedef struct psd_kezdi_result {
    double max_ratio;
    double at_d; /* mm, split diameter of the maximum */
    double at_p; /* % passing at the split */
    psd_verdict verdict;
} psd_kezdi_result;
int psd_kezdi(const psd *p, psd_kezdi_result *r);

/* Sherard (1979): the soil is split at a separation diameter (1 mm, as the
 * thesis's Table 1.3 describes his method for broadly graded soils) and the
 * coarse part is checked as a filter for the fine part: D15c/D85f <= 4
 * stable, 4..5 marginal, > 5 unstable. */
typedef struct psd_sherard_result {
    double split_mm;
    double passing; /* % passing the split */
    double ratio;   /* D15c / D85f */
    psd_verdict verdict;
} psd_sherard_result;
int psd_sherard(const psd *p, double split_mm, psd_sherard_result *r);

/* Burenkova (1993): h' = D90/D60, h'' = D90/D15; stable when
 * 0.76 log10(h'') + 1 < h' < 1.86 log10(h'') + 1; undefined when h'' = 1
 * (one diameter: the band is empty). */
typedef struct psd_burenkova_result {
    double h1, h2, lower, upper;
    psd_verdict verdict;
} psd_burenkova_result;
int psd_burenkova(const psd *p, psd_burenkova_result *r);

/* Wan & Fell (2008), probability form for silt-sand-gravel soils:
 * P = e^Z / (1 + e^Z), Z = 2.378 log10(h'') - 3.648 h' + 3.701.
 * suffsim's reading: P <= 0.25 stable, P >= 0.75 unstable, else marginal. */
typedef struct psd_wanfell_result {
    double h1, h2, z, probability;
    psd_verdict verdict;
} psd_wanfell_result;
int psd_wan_fell(const psd *p, psd_wanfell_result *r);

/* Istomina (1957): C_U <= 10 stable, 10 < C_U <= 20 marginal (transition),
 * C_U > 20 unstable. */
typedef struct psd_istomina_result {
    double cu;
    psd_verdict verdict;
} psd_istomina_result;
int psd_istomina(const psd *p, psd_istomina_result *r);

/* Experimental homogeneity coefficient, thesis eq. 5.6:
 * C_H,Exp = (h_max,ASL - h_field) / (h_max,ASL - h_max,SRT), as a fraction
 * (x100 for %).  CORE_EUNDEF when h_max,ASL == h_max,SRT. */
int psd_ch_exp(double h_max_asl, double h_max_srt, double h_field, double *ch, core_error *err);
/* Equivalent field height, thesis eq. 5.7: h = 4 V / (pi 5^2 D_max^2), the
 * height of volume V in a cylinder of diameter 5 D_max (units: V in L^3,
 * D_max in L, h in L). */
double psd_h_eq_field(double volume, double d_max);

/* What a job gives for C_H,Exp (heights in cm, volume in cm^3; 0 = not
 * given): h_max,SRT directly or the SRT column with the step F1..k at which
 * it is read, the same for ALS, and h_field directly or the field volume. */
typedef struct psd_ch_exp_input {
    double h_max_srt, h_max_asl, h_field, field_volume;
    double srt_heights[PSD_MAX_FRACTIONS], asl_heights[PSD_MAX_FRACTIONS];
    size_t n_srt, n_asl;
    int srt_at, asl_at; /* 1-based, 0 = not given */
} psd_ch_exp_input;
/* The three heights of eq. 5.6 from the input (h_field by eq. 5.7 with
 * D_max of the psd in cm when only the volume is given).  CORE_EINVAL with a
 * message naming what is missing. */
int psd_ch_exp_heights(const psd_ch_exp_input *in, const psd *p, double *h_max_asl,
                       double *h_max_srt, double *h_field, core_error *err);

/* ---- the assessment of a soil: every criterion, once --------------------- */

/* The options of `suffsim criteria` and of the criteria job type alike. */
typedef struct psd_assess_options {
    psd_pm_options pm;
    double sherard_split_mm; /* 1 (thesis Table 1.3) */
    int has_ch_exp;          /* ch holds a job's experimental_homogeneity */
    psd_ch_exp_input ch;
} psd_assess_options;
#define PSD_ASSESS_OPTIONS_INIT                                                                    \
    {                                                                                              \
        .pm = PSD_PM_OPTIONS_INIT, .sherard_split_mm = 1.0, .has_ch_exp = 0                        \
    }

typedef struct psd_assessment {
    psd_pm_options pm_opt; /* as used */
    psd_pm_result pm;
    psd_kl_result kl;
    psd_kezdi_result kz;
    psd_sherard_result sh;
    psd_burenkova_result bu;
    psd_wanfell_result wf;
    psd_istomina_result is;
    int has_ch_exp;
    double h_max_srt, h_max_asl, h_field; /* cm */
    int ch_rc;                            /* CORE_OK, or CORE_EUNDEF (then ch_msg) */
    double ch_exp;                        /* fraction */
    char ch_msg[256];
} psd_assessment;

/* The packing model (section 6.3), the geometric criteria of Table 1.1 and,
 * when asked, C_H,Exp (eqs. 5.6, 5.7) of p.  Fails (CORE_EINVAL) when the
 * packing model cannot be evaluated or the C_H,Exp heights are incomplete;
 * an undefined C_H,Exp (h_max,ASL = h_max,SRT) is a result (ch_rc). */
int psd_assess(const psd *p, const psd_assess_options *opt, psd_assessment *a, core_error *err);

#endif /* SUFFSIM_PSD_H */
