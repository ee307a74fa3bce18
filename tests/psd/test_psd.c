/*
 * test_psd.c - the PSD model and the suffusion criteria, pinned to the
 * numbers the thesis prints (Salehi Sadaghiani 2016): Tables 6.1, 6.2, 6.5
 * (packing model), 5.3 (C_H,Exp), appendix B.1 (SFT mass templates), and to
 * closed-form values for D_x, counts and truncation.
 *
 * "To the printed decimal": the tables print f(R_A) and Delta R_A with one
 * meaningful decimal (trailing zeros such as "6.40" or "+9.70" are layout,
 * not precision: 9.665 prints as +9.70), so each value is checked to lie
 * within half a unit of the first decimal of the printed number.
 */
#include "harness.h"
#include "io.h"
#include "psd.h"

#include <stdio.h>
#include <stdlib.h>

static psd load_soil(const char *name)
{
    char path[1024];
    core_errlist errs;
    io_doc *doc = NULL;
    io_doc_kind kind;
    psd p;
    psd_init(&p);
    snprintf(path, sizeof path, "%s/jobs/soils/%s", th_source_dir(), name);
    core_errlist_init(&errs);
    int rc = io_load_document(path, &doc, &kind, &errs);
    CHECK_MSG(rc == CORE_OK, "%s does not load: %s", path, errs.count ? errs.items[0].msg : "?");
    if (rc == CORE_OK) {
        CHECK(kind == IO_DOC_PSD);
        CHECK(io_psd_read(doc, io_doc_root(doc), "", &p, NULL, &errs) == CORE_OK);
    }
    io_doc_free(doc);
    core_errlist_free(&errs);
    return p;
}

static psd_pm_result packing_model(const psd *p)
{
    psd_pm_result r;
    psd_pm_options o = PSD_PM_OPTIONS_INIT;
    core_error e;
    CHECK(psd_packing_model(p, &o, &r, &e) == CORE_OK);
    return r;
}

#define CHECK_PRINTED(value, printed) CHECK_NEAR(value, printed, 0.05 + 1e-9)

TEST(table_6_1_psd1_packing_model_matches_every_printed_number)
{
    psd p = load_soil("psd1.yaml");
    psd_pm_result r = packing_model(&p);
    /* Table 6.1 columns D_Fi, 3xD_Fi, R_A (exact), f(R_A), PDF, Delta R_A. */
    static const double d[] = {20, 16, 5, 3, 1.3, 0.75, 0.5, 0.25};
    static const double three_d[] = {60, 48, 15, 9, 3.9, 2.25, 1.50, 0.75};
    static const double ra[] = {6000, 4800, 1500, 900, 390, 225, 150, 75};
    static const double f_ra[] = {42.7, 34.2, 10.7, 6.40, 2.80, 1.60, 1.10, 0.50};
    static const double pdf[] = {52.4, 21.4, 5.10, 4.00, 2.00, 2.00, 7.10, 6.00};
    static const double dra[] = {+9.70, -12.8, -5.60, -2.40, -0.80, +0.40, +6.00, +5.50};
    CHECK_EQ_INT(r.n, 8);
    CHECK_NEAR(r.width, 100.0, 1e-12); /* W = 5 x D_max = 5 x 20 mm */
    for (int i = 0; i < 8; i++) {
        CHECK_NEAR(p.f[i].d_rep, d[i], 1e-12);
        CHECK_NEAR(r.three_d[i], three_d[i], 1e-9);
        CHECK_NEAR(r.ra[i], ra[i], 1e-9);
        CHECK_PRINTED(r.f_ra[i], f_ra[i]);
        CHECK_PRINTED(r.pdf[i], pdf[i]);
        CHECK_PRINTED(r.dra[i], dra[i]);
    }
    CHECK_NEAR(r.sum_ra, 14040.0, 1e-9);
    /* Positive areas F1 and F6..F8; eq. 6.4: D_F1/D_F6 = 20/0.75 = 26.67 >
     * 6.46 (the thesis prints 26.66, the truncated value). */
    CHECK_EQ_INT(r.nareas, 2);
    CHECK_EQ_INT(r.area_first[0], 0);
    CHECK_EQ_INT(r.area_last[0], 0);
    CHECK_EQ_INT(r.area_first[1], 5);
    CHECK_EQ_INT(r.area_last[1], 7);
    CHECK_NEAR(r.ratio[0], 26.666666666666668, 1e-12);
    CHECK(!r.ratio_ok[0]);
    /* "F6, F7 and F8 can be washed out through F1 so they are suffusive ...
     * Therefore PSD1 is internally Unstable (U)". */
    CHECK(r.verdict == PSD_UNSTABLE);
    for (int i = 0; i < 8; i++)
        CHECK_EQ_INT(r.suffusive[i], i >= 5);
    CHECK_NEAR(r.suffusive_mass, 15.1, 1e-9);
    /* Mobile: between the skeleton (F1) and the suffusive area, unable to
     * fill their reserved areas: F2..F5. */
    for (int i = 0; i < 8; i++)
        CHECK_EQ_INT(r.mobile[i], i >= 1 && i <= 4);
}

TEST(table_6_2_fuller_curve_is_stable_with_one_positive_area)
{
    psd p = load_soil("fuller.yaml");
    psd_pm_result r = packing_model(&p);
    static const double ra[] = {9375, 7500, 6000, 1875, 1125, 487.5, 281.25, 187.5};
    static const double f_ra[] = {34.9, 28.0, 22.4, 7.0, 4.2, 1.80, 1.00, 0.70};
    static const double dra[] = {-26.4, -9.10, -4.70, +3.20, +10.2, +4.90, +3.60, +18.3};
    /* Table 6.2 prints the PDF rounded to whole percent (it sums to 101): the
     * unrounded shares of fuller.yaml round to the printed column. */
    static const double pdf_printed[] = {9.00, 19.0, 18.0, 10.0, 14.0, 7.00, 5.00, 19.0};
    CHECK_NEAR(r.width, 125.0, 1e-12);
    double sum_printed = 0;
    for (int i = 0; i < 8; i++) {
        CHECK_NEAR(r.ra[i], ra[i], 1e-9);
        CHECK_PRINTED(r.f_ra[i], f_ra[i]);
        CHECK_NEAR(r.pdf[i], pdf_printed[i], 0.5 + 1e-9);
        CHECK_PRINTED(r.dra[i], dra[i]);
        sum_printed += pdf_printed[i];
    }
    CHECK_NEAR(sum_printed, 101.0, 1e-9); /* the misprint the issue names */
    CHECK_NEAR(r.ra[6], 281.25, 1e-12);   /* printed 281.3 */
    CHECK_NEAR(r.sum_ra, 26831.25, 1e-9); /* printed 26831 */
    CHECK_EQ_INT(r.nareas, 1);            /* "two positive areas do not exist" */
    CHECK_EQ_INT(r.area_first[0], 3);
    CHECK_EQ_INT(r.area_last[0], 7);
    CHECK(r.verdict == PSD_STABLE);
    for (int i = 0; i < 8; i++)
        CHECK(!r.suffusive[i] && !r.mobile[i]);
}

TEST(table_6_5_psd1_nine_fractions_and_its_shifted_ra_column)
{
    psd p = load_soil("psd1-9.yaml");
    psd_pm_result r = packing_model(&p);
    /* Table 6.5 as printed.  Its R_A column from F4 on holds the next row's
     * value (4050 = 30 x 135 is F5's), while its sum 42322.5 is that of the
     * correct column: R_A,i = 3 D_Fi x 5 x 27 mm. */
    static const double ra_printed[] = {10935, 8910, 6480, 4050, 3240, 2025, 1215, 607.5, 281.3};
    static const double f_ra[] = {25.8, 21.1, 15.3, 11.5, 9.6, 7.7, 4.8, 2.9, 1.4};
    static const double pdf[] = {15.5, 44.1, 7.6, 3.9, 3.4, 3.2, 3.8, 3.5, 15};
    static const double dra[] = {-10.3, +23.0, -7.7, -7.60, -6.20, -4.50, -1.00, +0.60, +13.60};
    CHECK_NEAR(r.width, 135.0, 1e-12);
    for (int i = 0; i < 3; i++)
        CHECK_NEAR(r.ra[i], ra_printed[i], 1e-9);
    CHECK_NEAR(r.ra[3], 4860.0, 1e-9); /* corrected: 36 mm x 135 mm (printed 4050) */
    for (int i = 3; i < 8; i++)
        CHECK_NEAR(r.ra[i + 1], ra_printed[i], 1e-9); /* the shifted rows */
    CHECK_NEAR(r.ra[8], 607.5, 1e-9); /* corrected F9: 4.5 mm x 135 mm (printed 281.3) */
    CHECK_NEAR(r.sum_ra, 42322.5, 1e-9);
    for (int i = 0; i < 9; i++) {
        CHECK_PRINTED(r.f_ra[i], f_ra[i]);
        CHECK_PRINTED(r.pdf[i], pdf[i]);
        CHECK_PRINTED(r.dra[i], dra[i]);
    }
    /* "did not change the internal stability assessment": unstable, F2 is
     * the skeleton's positive area, F8..F9 (+0.6, +13.6) are not filtered by
     * it (22/3 = 7.33 > 6.46). */
    CHECK_EQ_INT(r.nareas, 2);
    CHECK_EQ_INT(r.area_first[0], 1);
    CHECK_EQ_INT(r.area_last[0], 1);
    CHECK_EQ_INT(r.area_first[1], 7);
    CHECK_EQ_INT(r.area_last[1], 8);
    CHECK_NEAR(r.ratio[0], 22.0 / 3.0, 1e-12);
    CHECK(r.verdict == PSD_UNSTABLE);
    CHECK(r.suffusive[7] && r.suffusive[8]);
    for (int i = 0; i < 7; i++)
        CHECK(!r.suffusive[i]);
    for (int i = 2; i <= 6; i++)
        CHECK(r.mobile[i]);
    CHECK(!r.mobile[0] && !r.mobile[1]);
}

TEST(filter_ratio_is_the_three_circle_constriction)
{
    /* 1 / (2/sqrt(3) - 1) = 6.4641..., printed 6.46 = 1/0.1547 (eq. 6.3). */
    CHECK_NEAR(psd_filter_ratio(), 6.464101615137754, 1e-12);
    CHECK_NEAR(1.0 / psd_filter_ratio(), 0.1547, 5e-5);
}

TEST(separation_point_limits_the_mobile_fractions)
{
    psd p = load_soil("psd1.yaml");
    psd_pm_result r;
    psd_pm_options o = PSD_PM_OPTIONS_INIT;
    core_error e;
    o.separation_mm = 4.0; /* D_s = F4 (Table 5.3): only F4 (3 mm) and F5 are finer */
    CHECK(psd_packing_model(&p, &o, &r, &e) == CORE_OK);
    for (int i = 0; i < 8; i++)
        CHECK_EQ_INT(r.mobile[i], i == 3 || i == 4);
}

/* ---- probe soils: the filter rule with three positive areas, the 3 % -------- */

/* Six single-diameter fractions F1..F6 with the given D (mm) and shares (%). */
static psd probe(const double d[6], const double mass[6])
{
    psd p;
    psd_init(&p);
    p.n = 6;
    for (size_t i = 0; i < 6; i++) {
        p.f[i] = (psd_fraction){"", d[i], d[i], d[i], mass[i], PSD_DRAW_RADIUS};
        snprintf(p.f[i].name, sizeof p.f[i].name, "F%zu", i + 1);
    }
    return p;
}

static const double kProbeD[6] = {20, 10, 2, 1, 0.5, 0.3}; /* f(R_A) 59.2 29.6 5.9 3.0 1.5 0.9 */

TEST(probe_a_washed_out_area_filters_nothing_so_the_next_finer_is_suffusive_too)
{
    /* Delta R_A + - + - + +: positive areas F1 | F3 | F5..F6.  F3 fails
     * against F1 (20 / 2 = 10 > 6.46) and washes out; a fraction that washes
     * out cannot filter, so F5 is checked against F1, not F3: 20 / 0.5 = 40
     * > 6.46, suffusive (against F3 it would hold, 2 / 0.5 = 4). */
    static const double m[6] = {62, 10, 12, 2, 10, 4};
    psd p = probe(kProbeD, m);
    psd_pm_result r = packing_model(&p);
    CHECK_EQ_INT(r.nareas, 3);
    CHECK_EQ_INT(r.area_first[1], 2);
    CHECK_EQ_INT(r.area_last[1], 2);
    CHECK_EQ_INT(r.area_first[2], 4);
    CHECK_EQ_INT(r.area_last[2], 5);
    CHECK_EQ_INT(r.filter_area[0], 0);
    CHECK_NEAR(r.ratio[0], 10.0, 1e-12);
    CHECK(!r.ratio_ok[0]);
    CHECK_EQ_INT(r.filter_area[1], 0); /* F1, the area still held */
    CHECK_NEAR(r.ratio[1], 40.0, 1e-12);
    CHECK(!r.ratio_ok[1]);
    static const int suffusive[6] = {0, 0, 1, 0, 1, 1}, mobile[6] = {0, 1, 0, 1, 0, 0};
    for (int i = 0; i < 6; i++) {
        CHECK_EQ_INT(r.suffusive[i], suffusive[i]);
        CHECK_EQ_INT(r.mobile[i], mobile[i]);
    }
    CHECK_NEAR(r.suffusive_mass, 26.0, 1e-12);
    CHECK_EQ_INT(r.verdict, PSD_UNSTABLE);
}

TEST(probe_a_held_area_filters_the_finer_ones)
{
    /* D 20/10/4/2/1/0.3, areas F1 | F3 | F5: F3 holds against F1 (20 / 4 =
     * 5) and so filters F5 (4 / 1 = 4), which the skeleton alone would not
     * (20 / 1 = 20): stable. */
    static const double d[6] = {20, 10, 4, 2, 1, 0.3}, m[6] = {60.5, 20, 12, 3, 4, 0.5};
    psd p = probe(d, m);
    psd_pm_result r = packing_model(&p);
    CHECK_EQ_INT(r.nareas, 3);
    CHECK_EQ_INT(r.filter_area[1], 1);
    CHECK_NEAR(r.ratio[1], 4.0, 1e-12);
    CHECK(r.ratio_ok[0] && r.ratio_ok[1]);
    CHECK_EQ_INT(r.verdict, PSD_STABLE);
    CHECK_NEAR(r.suffusive_mass, 0.0, 0);
}

static psd_verdict pm_verdict(const psd *p, double washout_limit, double *mass)
{
    psd_pm_result r;
    psd_pm_options o = PSD_PM_OPTIONS_INIT;
    core_error e;
    o.washout_limit = washout_limit;
    CHECK(psd_packing_model(p, &o, &r, &e) == CORE_OK);
    *mass = r.suffusive_mass;
    CHECK_NEAR(r.washout_limit, washout_limit, 0);
    return r.verdict;
}

TEST(probe_washout_of_at_most_3_percent_is_marginal_by_default_and_0_turns_the_limit_off)
{
    /* Areas F1 | F5; F5 fails against F1 (40 > 6.46) and is suffusive. */
    static const double small[6] = {62, 29, 5, 2, 1.6, 0.4};
    static const double three[6] = {62, 28, 5, 1.6, 3.0, 0.4};
    psd a = probe(kProbeD, small), b = probe(kProbeD, three);
    double mass;
    psd_pm_options def = PSD_PM_OPTIONS_INIT;
    CHECK_NEAR(def.washout_limit, 3.0, 0); /* the thesis's sentence applied by default */
    CHECK_EQ_INT(pm_verdict(&a, 3.0, &mass), PSD_MARGINAL);
    CHECK_NEAR(mass, 1.6, 1e-12);
    CHECK_EQ_INT(pm_verdict(&a, 1.0, &mass), PSD_UNSTABLE);
    CHECK_EQ_INT(pm_verdict(&a, 0.0, &mass), PSD_UNSTABLE); /* the filter rule alone */
    /* "more than 3 %": exactly 3 % is not more */
    CHECK_EQ_INT(pm_verdict(&b, 3.0, &mass), PSD_MARGINAL);
    CHECK_NEAR(mass, 3.0, 0);
    CHECK_EQ_INT(pm_verdict(&b, 2.99, &mass), PSD_UNSTABLE);
    /* The thesis's soils are far above the limit: PSD1 (15.1 %) stays U. */
    psd p1 = load_soil("psd1.yaml");
    CHECK_EQ_INT(pm_verdict(&p1, 3.0, &mass), PSD_UNSTABLE);
    CHECK_NEAR(mass, 15.1, 1e-9);
    /* A stable soil stays stable whatever the limit. */
    psd f = load_soil("fuller.yaml");
    CHECK_EQ_INT(pm_verdict(&f, 50.0, &mass), PSD_STABLE);
    psd_pm_result r;
    psd_pm_options o = PSD_PM_OPTIONS_INIT;
    core_error e;
    o.washout_limit = -1.0;
    CHECK_EQ_INT(psd_packing_model(&a, &o, &r, &e), CORE_EINVAL);
    CHECK_CONTAINS(e.msg, "washout");
}

TEST(table_5_3_experimental_homogeneity_is_70_6_percent)
{
    double ch;
    core_error e;
    /* h_max,ASL = 25.10 (step F1..5, not the column maximum 26.7) and
     * h_max,SRT = 21.70 (step F1..4 = D_s, not the column maximum 21.90). */
    CHECK(psd_ch_exp(25.10, 21.70, 22.70, &ch, &e) == CORE_OK);
    CHECK_NEAR(ch, 2.4 / 3.4, 1e-12);
    CHECK_NEAR(100.0 * ch, 70.6, 0.05);
    CHECK(psd_ch_exp(21.7, 21.7, 22.0, &ch, &e) == CORE_EUNDEF);
}

TEST(equivalent_field_height_is_the_height_in_a_5_dmax_cylinder)
{
    /* eq. 5.7: V = pi (5 D_max / 2)^2 h  <=>  h = 4 V / (pi 25 D_max^2). */
    double dmax = 2.5, h = 22.7;
    double v = M_PI * (2.5 * dmax) * (2.5 * dmax) * h;
    CHECK_NEAR(psd_h_eq_field(v, dmax), h, 1e-12);
}

/* Appendix B.1, script 1 (GSD2 = PSD2): the kgv templates of the SFT steps
 * are the shares of F1..Fk renormalised, and frakmass_k = 3.472 kg /
 * share(F1): the F1 mass stays the same in every step. */
TEST(sft_mixtures_reproduce_the_kgv_templates_of_appendix_b1)
{
    psd p = load_soil("psd2.yaml");
    static const double kgv[6][6] = {{1.0},
                                     {0.7829, 0.2171},
                                     {0.7481, 0.2075, 0.0444},
                                     {0.6878, 0.1908, 0.0408, 0.0806},
                                     {0.6674, 0.1851, 0.0396, 0.0783, 0.0296},
                                     {0.6424, 0.1782, 0.0381, 0.0753, 0.0285, 0.0375}};
    static const double frakmass[6] = {3.472, 4.435, 4.641, 5.048, 5.202, 5.405};
    core_error e;
    for (size_t k = 1; k <= 6; k++) {
        psd q;
        CHECK(psd_first(&p, k, &q, &e) == CORE_OK);
        /* Both the kgv6 shares of psd2.yaml and the templates are printed to
         * 4 decimals, so renormalising the former reproduces the latter to
         * 1e-4, not to the last printed digit. */
        for (size_t i = 0; i < k; i++)
            CHECK_NEAR(q.f[i].mass / 100.0, kgv[k - 1][i], 1e-4);
        CHECK_NEAR(3.472 / (q.f[0].mass / 100.0), frakmass[k - 1], 1.5e-3);
    }
    CHECK(psd_first(&p, 7, NULL, &e) == CORE_EINVAL);
}

TEST(dx_is_log_linear_between_curve_points)
{
    psd p;
    psd_init(&p);
    p.n = 1;
    p.f[0] = (psd_fraction){"F1", 1.0, 10.0, 1.0, 100.0, PSD_DRAW_RADIUS};
    CHECK_NEAR(psd_dx(&p, 50.0), sqrt(10.0), 1e-12);
    CHECK_NEAR(psd_dx(&p, 100.0), 10.0, 1e-12);
    CHECK_NEAR(psd_dx(&p, 10.0), pow(10.0, 0.1), 1e-12);
    CHECK_NEAR(psd_passing(&p, sqrt(10.0)), 50.0, 1e-9);
    CHECK_NEAR(psd_cu(&p), pow(10.0, 0.5), 1e-12);
    CHECK_NEAR(psd_cc(&p), pow(10.0, 0.6) / (pow(10.0, 0.1) * pow(10.0, 0.6)) * pow(10.0, 0.0),
               1e-9 * 10);
    /* Two single diameters: the curve is a staircase; D_x is the diameter
     * at which x is first reached. */
    p.n = 2;
    p.f[0] = (psd_fraction){"F1", 4.0, 4.0, 4.0, 70.0, PSD_DRAW_RADIUS};
    p.f[1] = (psd_fraction){"F2", 1.0, 1.0, 1.0, 30.0, PSD_DRAW_RADIUS};
    CHECK_NEAR(psd_dx(&p, 10.0), 1.0, 1e-12);
    CHECK_NEAR(psd_dx(&p, 30.0), 1.0, 1e-12);
    CHECK_NEAR(psd_dx(&p, 30.5), 1.0 * pow(4.0, 0.5 / 70.0 * 0.0) * 1.0 + 0.0,
               4.0); /* in the gap */
    CHECK_NEAR(psd_dx(&p, 60.0), 4.0, 1e-12);
    CHECK_NEAR(psd_passing(&p, 2.0), 30.0, 1e-12);
    CHECK_NEAR(psd_passing(&p, 4.0), 100.0, 1e-12);
}

TEST(dx_is_monotone_for_random_psds)
{
    core_rng rng;
    core_rng_init(&rng, 7, 1);
    for (int trial = 0; trial < 200; trial++) {
        psd p;
        psd_init(&p);
        p.n = 1 + core_rng_below(&rng, 8);
        double d = 50.0, left = 100.0;
        for (size_t i = 0; i < p.n; i++) {
            double hi = d, lo = d * core_rng_range(&rng, 0.2, 1.0);
            if (core_rng_uniform(&rng) < 0.3)
                lo = hi;
            double m = i + 1 == p.n ? left : left * core_rng_range(&rng, 0.05, 0.7);
            left -= m;
            p.f[i] = (psd_fraction){"F", lo, hi, lo, m, PSD_DRAW_RADIUS};
            d = lo * core_rng_range(&rng, 0.3, 1.0);
        }
        psd_issue iss[4];
        CHECK_EQ_INT(psd_check(&p, 1e-9, iss, 4), 0);
        double prev = 0;
        for (double x = 1; x <= 100; x += 1.0) {
            double dx = psd_dx(&p, x);
            CHECK(dx >= prev - 1e-12);
            CHECK(psd_passing(&p, dx) >= x - 1e-6);
            prev = dx;
        }
        psd_pm_result r = packing_model(&p);
        double sf = 0, sd = 0;
        for (size_t i = 0; i < p.n; i++) {
            sf += r.f_ra[i];
            sd += r.dra[i];
        }
        CHECK_NEAR(sf, 100.0, 1e-9);
        CHECK_NEAR(sd, 0.0, 1e-9);
    }
}

TEST(expected_counts_use_the_mean_cube_of_uniform_radii)
{
    psd p;
    psd_init(&p);
    p.density = 2500;
    p.n = 2;
    p.f[0] = (psd_fraction){"F1", 10.0, 10.0, 10.0, 50.0, PSD_DRAW_RADIUS};
    p.f[1] = (psd_fraction){"F2", 1.0, 3.0, 1.0, 50.0, PSD_DRAW_RADIUS};
    double c[2];
    psd_expected_counts(&p, 1.0, c);
    double m1 = 2500 * 4.0 / 3.0 * M_PI * pow(5e-3, 3);
    CHECK_NEAR(c[0], 0.5 / m1, 1e-9);
    /* radii uniform in [0.5, 1.5] mm: E[r^3] = (r2^4 - r1^4) / (4 (r2 - r1)). */
    double r1 = 0.5e-3, r2 = 1.5e-3;
    double er3 = (pow(r2, 4) - pow(r1, 4)) / (4 * (r2 - r1));
    CHECK_NEAR(c[1], 0.5 / (2500 * 4.0 / 3.0 * M_PI * er3), 1e-6);
}

TEST(truncation_lumps_or_drops_and_records_what_it_did)
{
    psd p = load_soil("psd1.yaml"), q;
    core_error e;
    /* Cut below 1 mm: F7 (0.25-0.75) and F8 go; 13.1 % of the mass. */
    CHECK(psd_truncate(&p, 1.0, PSD_CUT_LUMP, &q, &e) == CORE_OK);
    CHECK_EQ_INT(q.n, 6);
    CHECK_EQ_INT(q.cut_count, 2);
    CHECK_NEAR(q.cut_mass, 13.1, 1e-9);
    CHECK_NEAR(q.f[5].mass, 2.0 + 13.1, 1e-9);
    CHECK(q.cut_rule == PSD_CUT_LUMP);
    CHECK(psd_truncate(&p, 1.0, PSD_CUT_DROP, &q, &e) == CORE_OK);
    CHECK_NEAR(q.f[0].mass, 52.4 * 100.0 / 86.9, 1e-9);
    double s = 0;
    for (size_t i = 0; i < q.n; i++)
        s += q.f[i].mass;
    CHECK_NEAR(s, 100.0, 1e-9);
    CHECK(psd_truncate(&p, 100.0, PSD_CUT_DROP, &q, &e) == CORE_EINVAL);
}

TEST(curve_input_becomes_sieve_interval_fractions)
{
    psd p;
    core_error e;
    psd_init(&p);
    double s[] = {0.063, 2, 31.5, 8, 63, 0.5};
    double q[] = {0, 20, 90, 45, 100, 8};
    CHECK(psd_from_curve(&p, s, q, 6, &e) == CORE_OK);
    CHECK_EQ_INT(p.n, 5);
    CHECK_NEAR(p.f[0].d_max, 63, 0);
    CHECK_NEAR(p.f[0].d_min, 31.5, 0);
    CHECK_NEAR(p.f[0].mass, 10, 1e-12);
    CHECK_NEAR(p.f[4].mass, 8, 1e-12);
    CHECK_NEAR(psd_passing(&p, 8), 45, 1e-9);
    double bad[] = {100, 50, 60};
    double sz[] = {10, 5, 1};
    CHECK(psd_from_curve(&p, sz, bad, 3, &e) == CORE_EINVAL);
    double nopan[] = {100, 50, 10};
    CHECK(psd_from_curve(&p, sz, nopan, 3, &e) == CORE_EINVAL);
    CHECK_CONTAINS(e.msg, "pan");
}

TEST(geometric_criteria_rate_a_uniform_sand_stable_and_a_gap_graded_soil_unstable)
{
    psd u;
    psd_init(&u);
    u.n = 1;
    u.f[0] = (psd_fraction){"F1", 0.5, 1.0, 0.5, 100.0, PSD_DRAW_RADIUS};
    psd_kl_result kl;
    psd_kezdi_result kz;
    psd_istomina_result is;
    psd_kenney_lau(&u, &kl);
    psd_kezdi(&u, &kz);
    psd_istomina(&u, &is);
    CHECK(kl.verdict == PSD_STABLE);
    CHECK(kz.verdict == PSD_STABLE);
    CHECK(is.verdict == PSD_STABLE);
    CHECK_NEAR(is.cu, pow(2.0, 0.5), 1e-9);
    /* Gap graded: 80 % gravel 20-10 mm, 20 % sand 0.5-0.25 mm. */
    psd g;
    psd_init(&g);
    g.n = 2;
    g.f[0] = (psd_fraction){"F1", 10, 20, 10, 80, PSD_DRAW_RADIUS};
    g.f[1] = (psd_fraction){"F2", 0.25, 0.5, 0.25, 20, PSD_DRAW_RADIUS};
    psd_kenney_lau(&g, &kl);
    psd_kezdi(&g, &kz);
    CHECK(kl.verdict == PSD_UNSTABLE);
    CHECK(kz.verdict == PSD_UNSTABLE);
    CHECK(kz.max_ratio > 20.0);
    /* Kenney & Lau H/F in the gap: F = 20 %, H = P(4D) - P(D) = 0 -> 0. */
    CHECK_NEAR(kl.min_hf, 0.0, 1e-9);
    psd_wanfell_result wf;
    psd_wan_fell(&g, &wf);
    CHECK(wf.probability > 0.0 && wf.probability < 1.0);
    CHECK_NEAR(wf.z,
               2.378 * log10(psd_dx(&g, 90) / psd_dx(&g, 15)) -
                   3.648 * psd_dx(&g, 90) / psd_dx(&g, 60) + 3.701,
               1e-12);
}

TEST(check_reports_mass_sum_order_and_overlap)
{
    psd p;
    psd_init(&p);
    p.n = 3;
    p.f[0] = (psd_fraction){"F1", 10, 20, 10, 50, PSD_DRAW_RADIUS};
    p.f[1] = (psd_fraction){"F2", 5, 12, 5, 30, PSD_DRAW_RADIUS}; /* overlaps F1 */
    p.f[2] = (psd_fraction){"F3", 6, 6, 6, 10, PSD_DRAW_RADIUS};  /* above F2, sum 90 */
    psd_issue iss[8];
    size_t n = psd_check(&p, 0.5, iss, 8);
    CHECK(n >= 3);
    int saw_sum = 0, saw_overlap = 0;
    for (size_t i = 0; i < n && i < 8; i++) {
        if (iss[i].fraction == -1 && strstr(iss[i].msg, "sum to 90"))
            saw_sum = 1;
        if (iss[i].fraction == 1 && strstr(iss[i].msg, "overlap"))
            saw_overlap = 1;
    }
    CHECK(saw_sum);
    CHECK(saw_overlap);
}

TEST(sherard_splits_at_one_mm_and_applies_the_filter_rule)
{
    /* 80 % gravel 20-10 mm over 20 % sand 0.5-0.25 mm: the split at 1 mm
     * has 20 % passing; D85f = D17 is in the sand, D15c = D32 in the gravel. */
    psd g;
    psd_init(&g);
    g.n = 2;
    g.f[0] = (psd_fraction){"F1", 10, 20, 10, 80, PSD_DRAW_RADIUS};
    g.f[1] = (psd_fraction){"F2", 0.25, 0.5, 0.25, 20, PSD_DRAW_RADIUS};
    psd_sherard_result r;
    CHECK(psd_sherard(&g, 1.0, &r) == CORE_OK);
    CHECK_NEAR(r.passing, 20.0, 1e-9);
    CHECK_NEAR(r.ratio, psd_dx(&g, 32.0) / psd_dx(&g, 17.0), 1e-12);
    CHECK(r.verdict == PSD_UNSTABLE);
    psd u;
    psd_init(&u);
    u.n = 1;
    u.f[0] = (psd_fraction){"F1", 2, 4, 2, 100, PSD_DRAW_RADIUS};
    CHECK(psd_sherard(&u, 1.0, &r) == CORE_OK);
    CHECK(r.verdict == PSD_UNDEFINED); /* nothing finer than 1 mm */
}
