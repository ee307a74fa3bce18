/*
 * test_analysis_ch3d.c - 3D C_H (issue 17, item 1): 3D labelling, the
 * simple-cubic lattice (every division whose sub-volumes hold whole cells
 * gives 100 %), a packing's spheres against the labelled components of its
 * voxels, the shared eq. 5.5 against the 2D code, and 3D against the 2D
 * sections of the three axes.
 */
#include "analysis.h"
#include "harness.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

/* n^3 spheres of diameter d at period a >= d (touching when a = d). */
static void sc_lattice(an_packing *p, int n, double d, double a)
{
    core_error err;
    an_packing_init(p);
    for (int i = 0; i < n; i++)
        for (int j = 0; j < n; j++)
            for (int k = 0; k < n; k++)
                CHECK(an_packing_add(p, (i + 0.5) * a, (j + 0.5) * a, (k + 0.5) * a, d / 2, 0,
                                     &err) == 0);
    for (int q = 0; q < 3; q++) {
        p->lo[q] = 0;
        p->hi[q] = n * a;
    }
}

/* The voxel volume of p over its box at h = dmax / ppd, with sphere labels. */
static void voxelize(const an_packing *p, double ppd, an_volume *v, int32_t **lab, size_t *nlab)
{
    core_error err;
    an_grid g;
    CHECK(an_grid_make(p->lo, p->hi, an_packing_dmax(p), ppd, 0, &g, &err) == 0);
    an_slicer *s;
    CHECK(an_slicer_create(p, &g, NULL, &s, &err) == 0);
    CHECK(an_volume_create(v, g.n[0], g.n[1], g.n[2], &err) == 0);
    *lab = malloc((size_t)g.n[0] * g.n[1] * g.n[2] * sizeof **lab);
    CHECK(*lab != NULL);
    CHECK(an_slicer_voxelize(s, v, *lab, &err) == 0);
    *nlab = an_slicer_images(s);
    an_slicer_destroy(s);
}

TEST(label3d_connectivity)
{
    core_error err;
    an_volume v;
    CHECK(an_volume_create(&v, 4, 4, 4, &err) == 0);
    int32_t lab[64];
    size_t n;
    /* two voxels touching at a corner, one touching the second at a face */
    v.vx[0] = 1;                   /* (0,0,0) */
    v.vx[1 + 4 * (1 + 4 * 1)] = 1; /* (1,1,1) */
    v.vx[2 + 4 * (1 + 4 * 1)] = 1; /* (2,1,1) */
    v.vx[3 + 4 * (3 + 4 * 3)] = 1; /* (3,3,3), alone */
    CHECK(an_label3d(&v, 26, lab, &n, &err) == 0);
    CHECK_EQ_INT(n, 2);
    CHECK_EQ_INT(lab[0], 1);
    CHECK_EQ_INT(lab[2 + 4 * (1 + 4 * 1)], 1);
    CHECK_EQ_INT(lab[63], 2);
    CHECK(an_label3d(&v, 6, lab, &n, &err) == 0);
    CHECK_EQ_INT(n, 3);
    CHECK_EQ_INT(lab[1 + 4 * (1 + 4 * 1)], lab[2 + 4 * (1 + 4 * 1)]);
    CHECK(lab[0] != lab[1 + 4 * (1 + 4 * 1)]);
    CHECK(an_label3d(&v, 8, lab, &n, &err) == CORE_EINVAL);
    /* a U shape joined late: one component, numbered by its first voxel */
    memset(v.vx, 0, 64);
    for (int y = 0; y < 4; y++) {
        v.vx[0 + 4 * y] = 1;
        v.vx[3 + 4 * y] = 1;
    }
    for (int x = 0; x < 4; x++)
        v.vx[x + 4 * 3] = 1;
    CHECK(an_label3d(&v, 6, lab, &n, &err) == 0);
    CHECK_EQ_INT(n, 1);
    CHECK_EQ_INT(lab[3], 1);
    an_volume_destroy(&v);
}

/* Section 7.2's check: a sub-volume holding whole lattice cells is the same
 * in every position, so C_H = 100 %; the divisions that cut cells differ. */
static void lattice_case(double d, double a, int cells, double ppd, int use_labels,
                         const int *whole, int u)
{
    core_error err;
    an_packing p;
    sc_lattice(&p, cells, d, a);
    an_volume v;
    int32_t *lab;
    size_t nlab, npart;
    voxelize(&p, ppd, &v, &lab, &nlab);
    an_ch3d_options o = AN_CH3D_OPTIONS_INIT;
    o.max_div = u;
    an_ch_result res;
    CHECK(an_ch3d_compute(&v, use_labels ? lab : NULL, use_labels ? nlab : 0, &o, &res, &npart,
                          &err) == 0);
    CHECK_EQ_INT(npart, (size_t)cells * cells * cells);
    CHECK_EQ_INT(res.ndiv, u);
    int cut_below = 0;
    for (int j = 1; j <= u; j++) {
        const an_ch_division *dv = &res.div[j - 1];
        CHECK(dv->defined);
        if (whole[j - 1]) {
            if (fabs(dv->ch - 100.0) > 1e-9)
                fprintf(stderr, "lattice j=%d side %d: C_H %.12f\n", j, dv->side_px, dv->ch);
            CHECK(fabs(dv->ch - 100.0) <= 1e-9);
        } else if (dv->ch < 100.0 - 1e-6) {
            cut_below++;
        }
    }
    CHECK(cut_below > 0); /* the check can fail: cut cells are not 100 % */
    free(lab);
    an_volume_destroy(&v);
    an_packing_free(&p);
}

TEST(ch3d_simple_cubic_lattice)
{
    /* touching spheres, D = 10 mm, 10 voxels per cell, 6^3 cells = 60^3
     * voxels: sides 60, 30, 20, 15, 12, 10 -> whole cells at j = 1, 2, 3, 6 */
    const int whole[6] = {1, 1, 1, 0, 0, 1};
    lattice_case(0.010, 0.010, 6, 10, 1, whole, 6);
    /* apart (period 12 mm): the labelled components are the spheres, so
     * the image path (no labels given) gives the same */
    lattice_case(0.010, 0.012, 6, 10, 1, whole, 6);
    lattice_case(0.010, 0.012, 6, 10, 0, whole, 6);
    /* 4^3 cells at 15 voxels per cell: sides 60, 30, 20, 15 -> j = 1, 2, 4 */
    const int whole4[4] = {1, 1, 0, 1};
    lattice_case(0.010, 0.010, 4, 15, 1, whole4, 4);
}

/* Random spheres (radii r0..r1) with gaps of at least gap between surfaces,
 * inside the box [0, L]^3 (centres at least r from the faces). */
static void random_spheres(an_packing *p, double L, double r0, double r1, double gap, int tries,
                           unsigned seed)
{
    core_error err;
    an_packing_init(p);
    srand(seed);
    for (int t = 0; t < tries; t++) {
        double r = r0 + (r1 - r0) * rand() / (double)RAND_MAX, c[3];
        for (int q = 0; q < 3; q++)
            c[q] = r + (L - 2 * r) * rand() / (double)RAND_MAX;
        int ok = 1;
        for (size_t i = 0; i < p->n && ok; i++) {
            double dx = c[0] - p->x[i], dy = c[1] - p->y[i], dz = c[2] - p->z[i];
            ok = sqrt(dx * dx + dy * dy + dz * dz) >= r + p->r[i] + gap;
        }
        if (ok)
            CHECK(an_packing_add(p, c[0], c[1], c[2], r, 0, &err) == 0);
    }
    for (int q = 0; q < 3; q++) {
        p->lo[q] = 0;
        p->hi[q] = L;
    }
}

/* A packing's spheres and the 26-connected components of its voxels are the
 * same particles when the spheres are apart by more than a voxel diagonal:
 * the 3D C_H of the two agrees (the TIFF round trip of `suffsim ch --3d` is
 * this comparison through a file, tests/analysis/ch3d.sh). */
TEST(ch3d_spheres_equal_components_when_apart)
{
    core_error err;
    an_packing p;
    /* D_max 8 mm at 16 voxels per D_max: h = 0.5 mm; gaps >= 2 h sqrt 3 */
    random_spheres(&p, 0.060, 0.0015, 0.004, 2 * 0.0005 * sqrt(3.0) + 1e-6, 4000, 17);
    CHECK(p.n > 100);
    an_volume v;
    int32_t *lab;
    size_t nlab, n1, n2;
    voxelize(&p, 16, &v, &lab, &nlab);
    an_ch3d_options o = AN_CH3D_OPTIONS_INIT;
    o.max_div = 6;
    an_ch_result a, b;
    CHECK(an_ch3d_compute(&v, lab, nlab, &o, &a, &n1, &err) == 0);
    CHECK(an_ch3d_compute(&v, NULL, 0, &o, &b, &n2, &err) == 0);
    CHECK_EQ_INT(n1, p.n);
    CHECK_EQ_INT(n2, p.n);
    CHECK_EQ_INT(b.conn, 26);
    for (int j = 0; j < 6; j++) {
        CHECK(a.div[j].defined && b.div[j].defined);
        CHECK_EQ_INT(a.div[j].side_px, b.div[j].side_px);
        CHECK(fabs(a.div[j].ch - b.div[j].ch) <= 1e-9);
    }
    CHECK(fabs(a.div[0].ch - 100.0) <= 1e-12);
    CHECK(a.div[1].ch < 100.0 - 1e-3); /* a random packing is no lattice */
    /* 6-connectivity sees the same particles (they are apart) */
    o.conn = 6;
    CHECK(an_ch3d_compute(&v, NULL, 0, &o, &b, &n2, &err) == 0);
    CHECK_EQ_INT(n2, p.n);
    CHECK(fabs(a.div[5].ch - b.div[5].ch) <= 1e-9);
    /* a parameter subset and the errors */
    o.nparams = 1;
    o.params[0] = "porosity";
    CHECK(an_ch3d_compute(&v, lab, nlab, &o, &b, NULL, &err) == 0);
    CHECK(b.div[5].defined);
    o.params[0] = "fractal";
    CHECK(an_ch3d_compute(&v, lab, nlab, &o, &b, NULL, &err) == CORE_EINVAL);
    o.params[0] = "number";
    o.max_div = AN_CH_MAX_DIV + 1;
    CHECK(an_ch3d_compute(&v, lab, nlab, &o, &b, NULL, &err) == CORE_EINVAL);
    an_volume small;
    CHECK(an_volume_create(&small, 9, 3, 9, &err) == 0);
    o.max_div = 4; /* 3 voxels cannot be divided 4 ways */
    CHECK(an_ch3d_compute(&small, NULL, 0, &o, &b, NULL, &err) == CORE_ERANGE);
    an_volume_destroy(&small);
    free(lab);
    an_volume_destroy(&v);
    an_packing_free(&p);
}

/* Undefined as in 2D: no particle centre anywhere (an empty volume), or no
 * pore (all solid). */
TEST(ch3d_undefined)
{
    core_error err;
    an_volume v;
    CHECK(an_volume_create(&v, 8, 8, 8, &err) == 0);
    an_ch_result res;
    CHECK(an_ch3d_compute(&v, NULL, 0, NULL, &res, NULL, &err) == 0);
    CHECK(!res.div[1].defined);
    CHECK_EQ_INT(res.div[1].undefined_param, 0); /* number */
    memset(v.vx, 1, 512);
    CHECK(an_ch3d_compute(&v, NULL, 0, NULL, &res, NULL, &err) == 0);
    CHECK(!res.div[1].defined);
    CHECK_EQ_INT(res.div[1].undefined_param, 1); /* porosity */
    CHECK(fabs(an_volume_solid_fraction(&v) - 1.0) < 1e-15);
    an_volume_destroy(&v);
}

/* Eq. 5.5 (shared with 2D, an_ch_from_values) on eight sub-volumes, by
 * hand. */
TEST(ch3d_porosity_only_by_hand)
{
    core_error err;
    an_volume v;
    CHECK(an_volume_create(&v, 4, 4, 4, &err) == 0);
    /* j = 2: sub-volume (0,0,0) full, the other seven empty */
    for (int z = 0; z < 2; z++)
        for (int y = 0; y < 2; y++)
            for (int x = 0; x < 2; x++)
                v.vx[x + 4 * (y + 4 * z)] = 1;
    an_ch3d_options o = AN_CH3D_OPTIONS_INIT;
    o.max_div = 2;
    o.nparams = 1;
    o.params[0] = "porosity";
    an_ch_result res;
    CHECK(an_ch3d_compute(&v, NULL, 0, &o, &res, NULL, &err) == 0);
    /* porosities 0, 1 x 7, normalised by 1: variance (N - 1) of {0, 1 x 7}
     * = (7/8 * 1/8 * 8) / 7 = 1/8 -> C_H = 87.5 % */
    CHECK(res.div[1].defined);
    CHECK(fabs(res.div[1].ch - 87.5) < 1e-12);
    an_volume_destroy(&v);
}

/* 3D against the mean section C_H of the three axes (sections every
 * D_max / 2 at the same voxels), on a random loose packing in a cube: the
 * figures are printed for docs/analysis.md.  A sub-volume of side s holds
 * about s / D_mean times as many grains as a sub-image of side s, so its
 * parameters scatter less and the 3D C_H is above all three axes. */
TEST(ch3d_against_the_three_axes)
{
    core_error err;
    an_packing p;
    random_spheres(&p, 0.080, 0.001, 0.004, 0.0, 20000, 5);
    an_volume v;
    int32_t *lab;
    size_t nlab;
    voxelize(&p, 20, &v, &lab, &nlab);
    an_ch3d_options o = AN_CH3D_OPTIONS_INIT;
    an_ch_result r3;
    CHECK(an_ch3d_compute(&v, lab, nlab, &o, &r3, NULL, &err) == 0);
    double mean2[3][AN_CH_MAX_DIV];
    for (int ax = 0; ax < 3; ax++) {
        an_section_options so = AN_SECTION_OPTIONS_INIT;
        so.slice.axis = ax;
        an_sections ss;
        CHECK(an_sections_ch(&p, NULL, NULL, &so, &ss, &err) == 0);
        for (int j = 0; j < ss.ndiv; j++)
            mean2[ax][j] = ss.stats[j].mean;
        an_sections_free(&ss);
    }
    fprintf(stderr, "random packing of %zu spheres, solid %.4f, %d^3 voxels\n", p.n,
            an_volume_solid_fraction(&v), v.nx);
    for (int j = 0; j < r3.ndiv; j++) {
        fprintf(stderr, "  j=%d side %d vx: 3D %.4f %%  2D x %.4f  y %.4f  z %.4f\n", j + 1,
                r3.div[j].side_px, r3.div[j].ch, mean2[0][j], mean2[1][j], mean2[2][j]);
        if (j == 0)
            continue;
        double hi = fmax(mean2[0][j], fmax(mean2[1][j], mean2[2][j]));
        CHECK(r3.div[j].defined);
        /* pinned: above all three axes, not between them (docs/analysis.md,
         * "3D C_H", says why) */
        CHECK(r3.div[j].ch > hi);
    }
    free(lab);
    an_volume_destroy(&v);
    an_packing_free(&p);
}
