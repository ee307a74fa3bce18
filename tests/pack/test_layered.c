/*
 * test_layered.c - the layered sample preparations of the suffusion tests
 * (pack_layered, thesis 6.4.1, Table 6.3): layer count, layers stacked on
 * one another, mass conserved, sizes descending upwards in a DLS layer, the
 * same sample for the same seed.
 */
#include "harness.h"
#include "pack.h"

#include <string.h>

/* Two fractions: a skeleton of 8..10 mm and a 5 mm fill. */
static psd soil(void)
{
    psd p;
    psd_init(&p);
    p.density = 2500;
    p.n = 2;
    p.f[0] = (psd_fraction){"F1", 8, 10, 8, 70, PSD_DRAW_RADIUS};
    p.f[1] = (psd_fraction){"F2", 5, 5, 5, 30, PSD_DRAW_RADIUS};
    return p;
}

static pack_layered_options options(pack_prep_kind kind, int layers)
{
    pack_layered_options o = PACK_LAYERED_OPTIONS_INIT;
    o.pour.container_diameter = 0.04;
    o.pour.compaction.stress = 2000.0; /* Pa: 4e-4 of E = 5 MPa */
    o.pour.max_time = 5.0;
    o.pour.settle_tmin = 0.1;
    o.preparation = kind;
    o.layers = layers;
    return o;
}

static const double MASS = 0.06; /* kg: about 150 particles */

TEST(preparation_names_round_trip)
{
    for (int k = 0; k < 4; k++) {
        pack_prep_kind kind;
        CHECK(pack_prep_from_name(pack_prep_name((pack_prep_kind)k), &kind) == CORE_OK);
        CHECK_EQ_INT(kind, k);
    }
    pack_prep_kind kind;
    CHECK(pack_prep_from_name("dls", &kind) != CORE_OK);
}

TEST(layers_are_stacked_and_conserve_the_mass)
{
    psd p = soil();
    pack_layered_options o = options(PACK_PREP_LAYERS, 3);
    pack_layered_result r;
    core_error e;
    int rc = pack_layered(&p, MASS, &o, &r, &e);
    CHECK_MSG(rc == CORE_OK, "%s", e.msg);
    if (rc != CORE_OK)
        return;
    CHECK_EQ_INT(r.layers, 3);
    CHECK_EQ_INT(r.placements, 3);
    CHECK_EQ_INT(r.compactions, 3);
    CHECK_EQ_INT(r.pour.final.n, r.pour.n);
    size_t n = 0;
    double m = 0, m1 = 2500 * 4.0 / 3.0 * M_PI * 5e-3 * 5e-3 * 5e-3; /* the largest particle */
    for (int k = 0; k < 3; k++) {
        n += r.layer[k].n;
        m += r.layer[k].mass_kg;
        /* Each layer is a third of the sample to within a particle per fraction. */
        CHECK_MSG(fabs(r.layer[k].mass_kg - MASS / 3) < 2 * m1, "layer %d: %g kg", k,
                  r.layer[k].mass_kg);
        CHECK(r.layer[k].porosity > 0.2 && r.layer[k].porosity < 0.7);
        if (k > 0)
            CHECK(r.layer[k].z_top > r.layer[k - 1].z_top);
    }
    CHECK_EQ_INT(n, r.pour.n);
    CHECK_NEAR(m, r.pour.mass_kg, 1e-12);
    CHECK_NEAR(r.pour.mass_kg, MASS, 4 * m1);
    CHECK_NEAR(r.layer[2].z_top, r.pour.bed_height, 0.3 * 0.01);
    /* Layer k lies on layer k-1: its particles' mean height is above the
     * previous layer's top less D_max, and almost none sink below it. */
    for (int k = 1; k < 3; k++) {
        double zk = 0;
        size_t nk = 0, below = 0;
        for (size_t i = 0; i < r.pour.final.n; i++)
            if (r.layer_of[i] == k) {
                zk += r.pour.final.z[i];
                nk++;
                below += r.pour.final.z[i] < r.layer[k - 1].z_top - 0.01;
            }
        CHECK(nk > 0 && zk / nk > r.layer[k - 1].z_top - 0.01);
        CHECK_MSG(below * 10 < nk, "layer %d: %zu of %zu below the layer under it", k, below, nk);
    }
    pack_layered_result_free(&r);
}

TEST(descending_layers_put_the_coarse_fraction_at_the_bottom_of_each_layer)
{
    psd p = soil();
    pack_layered_options o = options(PACK_PREP_DESCENDING, 2);
    pack_layered_result r;
    core_error e;
    int rc = pack_layered(&p, MASS, &o, &r, &e);
    CHECK_MSG(rc == CORE_OK, "%s", e.msg);
    if (rc != CORE_OK)
        return;
    CHECK_EQ_INT(r.placements, 4); /* 2 layers x 2 fractions */
    CHECK_EQ_INT(r.compactions, 2);
    for (int k = 0; k < 2; k++) {
        double z[2] = {0, 0};
        size_t c[2] = {0, 0};
        for (size_t i = 0; i < r.pour.final.n; i++)
            if (r.layer_of[i] == k) {
                z[r.pour.final.fraction[i]] += r.pour.final.z[i];
                c[r.pour.final.fraction[i]]++;
            }
        CHECK(c[0] > 0 && c[1] > 0);
        CHECK_MSG(z[0] / c[0] < z[1] / c[1], "layer %d: F1 at %g m, F2 at %g m", k, z[0] / c[0],
                  z[1] / c[1]);
    }
    pack_layered_result_free(&r);
}

TEST(the_same_seed_gives_the_same_sample)
{
    psd p = soil();
    pack_layered_options o = options(PACK_PREP_SUBLAYERS, 2);
    o.pour.compaction.stress = 0;
    pack_layered_result a, b;
    core_error e;
    CHECK(pack_layered(&p, 0.03, &o, &a, &e) == CORE_OK);
    CHECK(pack_layered(&p, 0.03, &o, &b, &e) == CORE_OK);
    CHECK_EQ_INT(a.placements, 4);
    CHECK_EQ_INT(a.compactions, 0);
    CHECK(a.pour.final.n == b.pour.final.n);
    CHECK(memcmp(a.pour.final.z, b.pour.final.z, a.pour.final.n * sizeof(double)) == 0);
    CHECK(memcmp(a.layer_of, b.layer_of, a.pour.final.n * sizeof(int)) == 0);
    pack_layered_result_free(&a);
    pack_layered_result_free(&b);
    o.preparation = PACK_PREP_AT_ONCE;
    CHECK(pack_layered(&p, 0.03, &o, &a, &e) == CORE_OK);
    CHECK_EQ_INT(a.placements, 1);
    /* Placed in one go: the layers are equal slabs of the bed. */
    CHECK_NEAR(a.layer[0].z_top, 0.5 * a.pour.bed_height, 1e-12);
    pack_layered_result_free(&a);
}
