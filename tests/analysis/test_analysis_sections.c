/*
 * test_analysis_sections.c - packings to section images: lattice porosity
 * and its convergence with resolution, C_H of a simple-cubic lattice against
 * the thesis (section 5.5), component counts on random packings, periodic
 * images, the dump and x y z r readers.
 */
#include "analysis.h"
#include "harness.h"

#include <stdlib.h>

static void sc_lattice(an_packing *p, int n, double d)
{
    core_error err;
    an_packing_init(p);
    for (int i = 0; i < n; i++)
        for (int j = 0; j < n; j++)
            for (int k = 0; k < n; k++)
                CHECK(an_packing_add(p, (i + 0.5) * d, (j + 0.5) * d, (k + 0.5) * d, d / 2, 0,
                                     &err) == 0);
    for (int a = 0; a < 3; a++) {
        p->lo[a] = 0;
        p->hi[a] = n * d;
    }
}

/* FCC, touching spheres, conventional cell a, periodic box of n cells. */
static void fcc_lattice(an_packing *p, int n, double a)
{
    core_error err;
    const double b[4][3] = {{0, 0, 0}, {0.5, 0.5, 0}, {0.5, 0, 0.5}, {0, 0.5, 0.5}};
    an_packing_init(p);
    for (int i = 0; i < n; i++)
        for (int j = 0; j < n; j++)
            for (int k = 0; k < n; k++)
                for (int m = 0; m < 4; m++)
                    CHECK(an_packing_add(p, (i + b[m][0]) * a, (j + b[m][1]) * a, (k + b[m][2]) * a,
                                         a * sqrt(2.0) / 4, 0, &err) == 0);
    for (int d = 0; d < 3; d++) {
        p->lo[d] = 0;
        p->hi[d] = n * a;
        p->periodic[d] = 1;
    }
}

/* Porosity of the whole grid from all z layers. */
static double grid_porosity(const an_packing *p, double ppd, int ss)
{
    core_error err;
    an_grid g;
    CHECK(an_grid_make(p->lo, p->hi, an_packing_dmax(p), ppd, 0, &g, &err) == 0);
    an_slice_options so = AN_SLICE_OPTIONS_INIT;
    so.supersample = ss;
    an_slicer *s;
    CHECK(an_slicer_create(p, &g, &so, &s, &err) == 0);
    int w, h;
    an_slicer_size(s, &w, &h);
    an_image img;
    CHECK(an_image_create(&img, w, h, &err) == 0);
    double solid = 0;
    for (int k = 0; k < an_slicer_count(s); k++) {
        CHECK(an_slicer_render(s, k, &img, &err) == 0);
        solid += an_image_solid_fraction(&img);
    }
    an_image_destroy(&img);
    an_slicer_destroy(s);
    return 1.0 - solid / g.n[2];
}

TEST(sc_lattice_porosity_converges_to_1_minus_pi_over_6)
{
    an_packing p;
    sc_lattice(&p, 3, 0.01);
    const double exact = 1 - M_PI / 6;
    double prev = 1;
    const double ppd[4] = {8, 16, 32, 64};
    for (int i = 0; i < 4; i++) {
        double e = fabs(grid_porosity(&p, ppd[i], 1) - exact);
        fprintf(stderr, "SC 3D porosity error at %g px/D: %.3g\n", ppd[i], e);
        CHECK_MSG(e < 1.5 / ppd[i] * 0.1 + 1e-3 || e < prev, "error %g at %g px/D", e, ppd[i]);
        prev = e;
    }
    CHECK_MSG(prev < 1e-3, "porosity error %g at 64 px per D", prev);
    an_packing_free(&p);
}

TEST(fcc_periodic_porosity_uses_periodic_images)
{
    /* 1 - pi / (3 sqrt 2) = 0.2595: half the spheres cross the periodic box */
    an_packing p;
    fcc_lattice(&p, 2, 0.01);
    const double exact = 1 - M_PI / (3 * sqrt(2.0));
    double e16 = fabs(grid_porosity(&p, 16, 1) - exact),
           e48 = fabs(grid_porosity(&p, 48, 1) - exact);
    fprintf(stderr, "FCC periodic porosity error: %.3g at 16 px/D, %.3g at 48 px/D\n", e16, e48);
    CHECK(e48 < 2e-3);
    CHECK(e48 < e16 + 1e-4);
    p.periodic[0] = p.periodic[1] = p.periodic[2] = 0;
    double cut = grid_porosity(&p, 16, 1);
    CHECK_MSG(cut - exact > 0.1, "without periodic images the box loses solid (%g)", cut);
    an_packing_free(&p);
}

TEST(sc_section_through_centres_has_porosity_1_minus_pi_over_4)
{
    an_packing p;
    sc_lattice(&p, 4, 0.01);
    core_error err;
    const double exact = 1 - M_PI / 4;
    double errs[3];
    for (int t = 0; t < 3; t++) {
        an_grid g;
        CHECK(an_grid_make(p.lo, p.hi, 0.01, 16 << t, 0, &g, &err) == 0);
        an_slice_options so = AN_SLICE_OPTIONS_INIT;
        an_slicer *s;
        CHECK(an_slicer_create(&p, &g, &so, &s, &err) == 0);
        an_image img;
        CHECK(an_image_create(&img, g.n[0], g.n[1], &err) == 0);
        CHECK(an_slicer_render_at(s, 0.015, &img, &err) == 0);
        errs[t] = fabs(1 - an_image_solid_fraction(&img) - exact);
        an_image_destroy(&img);
        an_slicer_destroy(s);
    }
    fprintf(stderr, "SC section porosity error at 16/32/64 px/D: %.3g %.3g %.3g\n", errs[0],
            errs[1], errs[2]);
    CHECK(errs[2] < 4e-3);
    CHECK(errs[2] < errs[1] && errs[1] < errs[0]);
    an_packing_free(&p);
}

/* Mean coverage of z layer k of an SC lattice at ppd px per D, s x s samples. */
static double layer_coverage(const an_packing *p, int px, int ss, int k)
{
    core_error err;
    an_grid g;
    CHECK(an_grid_make(p->lo, p->hi, 0, 0, px, &g, &err) == 0);
    an_slice_options so = AN_SLICE_OPTIONS_INIT;
    so.supersample = ss;
    an_slicer *s;
    CHECK(an_slicer_create(p, &g, &so, &s, &err) == 0);
    uint8_t *cov = malloc((size_t)g.n[0] * g.n[1]);
    CHECK(an_slicer_render_coverage(s, k, cov, &err) == 0);
    double sum = 0;
    for (int i = 0; i < g.n[0] * g.n[1]; i++)
        sum += cov[i] / 255.0;
    free(cov);
    double f = sum / ((double)g.n[0] * g.n[1]);
    /* exact solid fraction of that plane: pi rc^2 / d^2 with rc from the
     * plane's height in its cell */
    double zc = (k + 0.5) * g.h, dz = fmod(zc, 0.01) - 0.005, rc2 = 0.005 * 0.005 - dz * dz;
    an_slicer_destroy(s);
    return fabs(f - M_PI * rc2 / 1e-4);
}

TEST(supersampled_coverage_gives_area_exact_sections)
{
    an_packing p;
    sc_lattice(&p, 4, 0.01);
    double e1 = 0, e8 = 0;
    for (int t = 0; t < 6; t++) {
        int px = 21 + 6 * t; /* 5.25 .. 12.75 px per D: not aligned with the lattice */
        e1 += layer_coverage(&p, px, 1, 3);
        e8 += layer_coverage(&p, px, 8, 3);
    }
    fprintf(stderr,
            "mean section area error at 5..14 px/D: %.3g centre-sampled, %.3g with 8x8 "
            "coverage\n",
            e1 / 6, e8 / 6);
    CHECK(e8 < e1 / 2);
    CHECK(e8 / 6 < 3e-3);
    an_packing_free(&p);
}

/* C_H of the z sections of an n x n x n simple-cubic lattice imaged at px
 * pixels across the box, sections every D/2 (an_slicer_layers' default);
 * mean and COV of C_H at division jsel. */
static void sc_ch(int n, int px, an_ch_mode mode, int jsel, double *mean, double *cov, int *side)
{
    an_packing p;
    core_error err;
    sc_lattice(&p, n, 0.01);
    an_grid g;
    CHECK(an_grid_make(p.lo, p.hi, 0.01, 0, px, &g, &err) == 0);
    an_slicer *s;
    CHECK(an_slicer_create(&p, &g, NULL, &s, &err) == 0);
    int ks[512], nk;
    CHECK(an_slicer_layers(s, 0, ks, 512, &nk) == 0);
    an_image img;
    CHECK(an_image_create(&img, g.n[0], g.n[1], &err) == 0);
    double ch[512];
    an_ch_options opt = AN_CH_OPTIONS_INIT;
    opt.mode = mode;
    for (int i = 0; i < nk; i++) {
        CHECK(an_slicer_render(s, ks[i], &img, &err) == 0);
        an_ch_result res;
        CHECK(an_ch_compute(&img, &opt, &res, &err) == 0);
        CHECK(res.div[jsel - 1].defined);
        ch[i] = res.div[jsel - 1].ch;
        *side = res.div[jsel - 1].side_px;
    }
    an_ch_stats st;
    CHECK(an_ch_stats_compute(ch, NULL, (size_t)nk, &st, &err) == 0);
    *mean = st.mean;
    *cov = st.cov;
    an_image_destroy(&img);
    an_slicer_destroy(s);
    an_packing_free(&p);
}

TEST(sc_lattice_ch_is_near_the_thesis_value_with_cov_below_1_percent)
{
    /* Thesis section 5.5 / Fig. 5.11: C_H = 92.58 % at 24 x 24 px sub-images,
     * COV 0.79 %.  The thesis does not give the lattice's size; C_H of a
     * lattice depends on how the sub-image side falls on the lattice period
     * (docs/analysis.md has the table).  Pinned here: 5 x 5 x 5 spheres,
     * 100 px across (the thesis's image size: matlab mode's j = 4 gives its
     * 24 px sub-images), sections every D/2; then 200 and 400 px. */
    double mean, cov;
    int side;
    for (int px = 100; px <= 400; px *= 2) {
        sc_ch(5, px, AN_CH_MATLAB, 4, &mean, &cov, &side);
        fprintf(stderr,
                "SC 5^3 lattice, %d px, matlab, %d px sub-images: C_H %.4f %%, COV %.4f %%\n", px,
                side, mean, cov);
        if (px == 100) {
            CHECK_EQ_INT(side, 24);
            CHECK_MSG(fabs(mean - 92.58) < 4.0, "C_H %g far from the thesis's 92.58", mean);
        }
        CHECK_MSG(cov < 1.0, "COV %g at %d px", cov, px);
        sc_ch(5, px, AN_CH_CORRECTED, 4, &mean, &cov, &side);
        fprintf(stderr,
                "SC 5^3 lattice, %d px, corrected, %d px sub-images: C_H %.4f %%, COV %.4f %%\n",
                px, side, mean, cov);
        CHECK_MSG(fabs(mean - 92.58) < 4.0, "corrected C_H %g at %d px", mean, px);
        CHECK_MSG(cov < 1.0, "corrected COV %g at %d px", cov, px);
    }
}

TEST(component_count_equals_cut_spheres_on_random_packings)
{
    /* property: non-touching spheres (gap >= 2 px) cut by a plane give one
     * component per cross-section that holds a pixel centre */
    for (int trial = 0; trial < 6; trial++) {
        core_rng rng;
        core_rng_init(&rng, 77, (uint64_t)trial);
        an_packing p;
        core_error err;
        an_packing_init(&p);
        const double L = 1.0, h = L / 200, gap = 2.0 * h;
        for (int tries = 0; tries < 4000 && p.n < 300; tries++) {
            double r = core_rng_range(&rng, 0.01, 0.06), c[3];
            for (int a = 0; a < 3; a++)
                c[a] = core_rng_range(&rng, 0, L);
            int ok = 1;
            for (size_t i = 0; i < p.n && ok; i++) {
                double dx = c[0] - p.x[i], dy = c[1] - p.y[i], dz = c[2] - p.z[i];
                ok = sqrt(dx * dx + dy * dy + dz * dz) > r + p.r[i] + gap;
            }
            if (ok)
                CHECK(an_packing_add(&p, c[0], c[1], c[2], r, 0, &err) == 0);
        }
        for (int a = 0; a < 3; a++) {
            p.lo[a] = 0;
            p.hi[a] = L;
        }
        an_grid g;
        CHECK(an_grid_make(p.lo, p.hi, 0, 0, 200, &g, &err) == 0);
        an_slice_options so = AN_SLICE_OPTIONS_INIT;
        so.axis = trial % 3;
        an_slicer *s;
        CHECK(an_slicer_create(&p, &g, &so, &s, &err) == 0);
        int w, hh;
        an_slicer_size(s, &w, &hh);
        an_image img;
        CHECK(an_image_create(&img, w, hh, &err) == 0);
        for (int k = 3; k < 200; k += 37) {
            CHECK(an_slicer_render(s, k, &img, &err) == 0);
            double c = (k + 0.5) * h;
            /* brute force: spheres whose section holds a pixel centre */
            size_t want = 0;
            for (size_t i = 0; i < p.n; i++) {
                const double q[3] = {p.x[i], p.y[i], p.z[i]};
                int au = so.axis == 0 ? 1 : 0, av = so.axis == 2 ? 1 : 2;
                double da = c - q[so.axis], rc2 = p.r[i] * p.r[i] - da * da;
                int hit = 0;
                for (int y = 0; y < hh && rc2 >= 0 && !hit; y++)
                    for (int x = 0; x < w && !hit; x++) {
                        double du = (x + 0.5) * h - q[au], dv = (y + 0.5) * h - q[av];
                        hit = du * du + dv * dv <= rc2;
                    }
                want += hit;
            }
            an_regions rs;
            an_regions_init(&rs);
            CHECK(an_label(&img, 8, NULL, &rs, &err) == 0);
            CHECK_MSG(rs.n == want, "trial %d layer %d: %zu components, %zu cut spheres", trial, k,
                      rs.n, want);
            CHECK(an_label(&img, 4, NULL, &rs, &err) == 0);
            CHECK_MSG(rs.n == want, "4-connectivity: %zu vs %zu", rs.n, want);
            an_regions_free(&rs);
        }
        an_image_destroy(&img);
        an_slicer_destroy(s);
        an_packing_free(&p);
    }
}

TEST(fraction_subset_keeps_only_chosen_fractions)
{
    an_packing p;
    core_error err;
    an_packing_init(&p);
    CHECK(an_packing_add(&p, 0.25, 0.5, 0.5, 0.2, 0, &err) == 0);
    CHECK(an_packing_add(&p, 0.75, 0.5, 0.5, 0.2, 2, &err) == 0);
    for (int a = 0; a < 3; a++)
        p.hi[a] = 1;
    an_grid g;
    CHECK(an_grid_make(p.lo, p.hi, 0.4, 20, 0, &g, &err) == 0);
    an_slice_options so = AN_SLICE_OPTIONS_INIT;
    so.fractions = 1u << 2;
    an_slicer *s;
    CHECK(an_slicer_create(&p, &g, &so, &s, &err) == 0);
    an_image img;
    CHECK(an_image_create(&img, g.n[0], g.n[1], &err) == 0);
    CHECK(an_slicer_render(s, g.n[2] / 2, &img, &err) == 0);
    an_regions rs;
    an_regions_init(&rs);
    CHECK(an_label(&img, 8, NULL, &rs, &err) == 0);
    CHECK_EQ_INT(rs.n, 1);
    CHECK(rs.r[0].cx > g.n[0] / 2);
    CHECK(an_slicer_render(s, 1000, &img, &err) == CORE_ERANGE);
    an_regions_free(&rs);
    an_image_destroy(&img);
    an_slicer_destroy(s);
    an_packing_free(&p);
}

TEST(dump_reader_takes_the_last_snapshot_and_periodicity)
{
    const char *dump =
        "ITEM: TIMESTEP\n0\nITEM: NUMBER OF ATOMS\n1\nITEM: BOX BOUNDS ff ff ff\n0 1\n0 1\n0 1\n"
        "ITEM: ATOMS id type x y z radius\n1 1 0.5 0.5 0.5 0.1\n"
        "ITEM: TIMESTEP\n1000\nITEM: NUMBER OF ATOMS\n2\nITEM: BOX BOUNDS pp pp ff\n"
        "0 0.02\n0 0.02\n-0.01 0.03\n"
        "ITEM: ATOMS id type x y z vx vy vz radius\n"
        "1 1 0.005 0.005 0.005 0 0 0 0.004\n2 3 0.015 0.015 0.02 0 0 0 0.002\n";
    an_packing p;
    core_error err;
    CHECK_MSG(an_packing_parse_dump(dump, strlen(dump), 1.0, &p, &err) == 0, "%s", err.msg);
    CHECK_EQ_INT(p.n, 2);
    CHECK_NEAR(p.r[0], 0.004, 0);
    CHECK_EQ_INT(p.fraction[1], 2);
    CHECK_NEAR(p.z[1], 0.02, 0);
    CHECK_EQ_INT(p.periodic[0], 1);
    CHECK_EQ_INT(p.periodic[2], 0);
    CHECK_NEAR(p.lo[2], -0.01, 0);
    CHECK_NEAR(an_packing_dmax(&p), 0.008, 1e-18);
    an_packing_free(&p);
    const char *bad = "ITEM: TIMESTEP\n0\nITEM: ATOMS id type x y z\n1 1 0 0 0\n";
    CHECK(an_packing_parse_dump(bad, strlen(bad), 1.0, &p, &err) == CORE_EINVAL);
    CHECK_CONTAINS(err.msg, "radius");
    CHECK(an_packing_parse_dump("hello", 5, 1.0, &p, &err) == CORE_EINVAL);
}

TEST(xyzr_reader_scales_and_reports_bad_lines)
{
    const char *txt = "# x y z r in mm\n1 2 3 0.5\n\n4 5 6 1 2  # fraction F2\n";
    an_packing p;
    core_error err;
    CHECK(an_packing_parse_xyzr(txt, strlen(txt), 1e-3, &p, &err) == 0);
    CHECK_EQ_INT(p.n, 2);
    CHECK_NEAR(p.x[1], 4e-3, 1e-18);
    CHECK_EQ_INT(p.fraction[1], 1);
    CHECK_NEAR(p.lo[0], 0.5e-3, 1e-18);
    CHECK_NEAR(p.hi[2], 7e-3, 1e-18);
    an_packing_free(&p);
    const char *bad = "1 2 3 0.5\n1 2 x\n";
    CHECK(an_packing_parse_xyzr(bad, strlen(bad), 1, &p, &err) == CORE_EINVAL);
    CHECK_EQ_INT(err.line, 2);
    const char *neg = "1 2 3 -1\n";
    CHECK(an_packing_parse_xyzr(neg, strlen(neg), 1, &p, &err) == CORE_EINVAL);
    CHECK_EQ_INT(err.line, 1);
}

TEST(cylinder_region_is_the_inscribed_square_and_cube)
{
    double lo[3], hi[3];
    core_error err;
    CHECK(an_region_cylinder(0, 0, 1, 0, 10, 0, lo, hi, &err) == 0);
    CHECK_NEAR(hi[0] - lo[0], sqrt(2.0), 1e-15);
    CHECK_NEAR(hi[2] - lo[2], 10, 0);
    CHECK(an_region_cylinder(0, 0, 1, 0, 10, 1, lo, hi, &err) == 0);
    CHECK_NEAR(hi[2] - lo[2], sqrt(2.0), 1e-15);
    CHECK_NEAR(lo[2] + hi[2], 10, 1e-15);
    CHECK(an_region_cylinder(0, 0, -1, 0, 10, 1, lo, hi, &err) == CORE_EINVAL);
}
