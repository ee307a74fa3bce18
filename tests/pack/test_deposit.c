/*
 * test_deposit.c - the deposition methods and the compaction by
 * displacement: each test pins what makes the method that method (the
 * tube holds every grain before its lift, the stream's mass follows its
 * rate to within a grain, layers are settled batches, the rain's impact
 * speed stays below its bound) on small beds that pour in a second or two.
 */
#include "harness.h"
#include "pack.h"
#include "pack_internal.h"

#include <stdlib.h>

/* Two fractions: 6-8 mm and 4 mm, 70/30 % by mass. */
static psd two(void)
{
    psd p;
    psd_init(&p);
    p.density = 2500;
    p.n = 2;
    p.f[0] = (psd_fraction){"F1", 6, 8, 6, 70, PSD_DRAW_RADIUS};
    p.f[1] = (psd_fraction){"F2", 4, 4, 4, 30, PSD_DRAW_RADIUS};
    return p;
}

/* A monitor that keeps the series it is sent. */
typedef struct keep {
    char name[16][32];
    double t[16][4096], v[16][4096];
    size_t n[16];
    int nser;
} keep;

static void keep_series(void *ctx, const char *name, double t, double v)
{
    keep *k = ctx;
    int s;
    for (s = 0; s < k->nser; s++)
        if (strcmp(k->name[s], name) == 0)
            break;
    if (s == k->nser) {
        if (k->nser == 16)
            return;
        snprintf(k->name[k->nser++], sizeof k->name[0], "%s", name);
    }
    if (k->n[s] < 4096) {
        k->t[s][k->n[s]] = t;
        k->v[s][k->n[s]++] = v;
    }
}

static int series_of(const keep *k, const char *name)
{
    for (int s = 0; s < k->nser; s++)
        if (strcmp(k->name[s], name) == 0)
            return s;
    return -1;
}

static pack_pour_options small(const char *method)
{
    pack_pour_options o = PACK_POUR_OPTIONS_INIT;
    o.container_diameter = 0.05;
    o.material.youngs = 5e7;
    o.deposition.method = method;
    o.seed = 7;
    return o;
}

TEST(deposition_methods_are_the_registry_and_unknown_ones_are_refused)
{
    const char *const *m = pack_deposition_methods();
    const char *want[] = {"cloud", "stream", "tube", "pluviation", "layers", NULL};
    for (int i = 0; want[i]; i++) {
        CHECK_STR(m[i], want[i]);
        CHECK(pack_deposition_summary(want[i]) != NULL);
    }
    CHECK(m[5] == NULL);
    psd p = two();
    pack_pour_options o = small("funnel");
    pack_pour_result r;
    core_error e;
    CHECK_EQ_INT(pack_pour(&p, 0.1, &o, &r, &e), CORE_EINVAL);
    CHECK_CONTAINS(e.msg, "unknown deposition method 'funnel' (known: cloud, stream, tube, "
                          "pluviation, layers)");
}

TEST(tube_holds_every_grain_until_it_is_lifted)
{
    psd p = two();
    pack_pour_options o = small("tube");
    o.deposition.tube.radius = 0.014;
    o.deposition.tube.lift_speed = 0.2;
    pack_pour_result r, c;
    core_error e;
    int rc = pack_pour(&p, 0.08, &o, &r, &e);
    CHECK_MSG(rc == CORE_OK, "tube: %s", e.msg);
    if (rc == CORE_OK) {
        CHECK_EQ_INT(r.deposit.outside_tube, 0); /* nothing outside before the lift */
        CHECK(r.deposit.tube_lift > 0.02);
        /* after the lift the grains spread over the whole container */
        size_t out = 0;
        for (size_t i = 0; i < r.final.n; i++)
            out += hypot(r.final.x[i], r.final.y[i]) > 0.014 + r.final.r[i];
        CHECK(out > r.final.n / 4);
        /* and the bed is lower than the column the tube held */
        CHECK(r.bed_height < r.deposit.tube_lift);
    }
    pack_pour_result_free(&r);
    o.deposition.tube.radius = 0.002; /* narrower than the grains */
    CHECK_EQ_INT(pack_pour(&p, 0.08, &o, &c, &e), CORE_EINVAL);
    CHECK_CONTAINS(e.msg, "deposition.tube.radius");
}

TEST(stream_inserts_its_mass_at_the_rate_to_within_one_grain)
{
    psd p = two();
    pack_pour_options o = small("stream");
    o.deposition.stream.rate = 0.2;
    o.deposition.stream.region_height = 0.03;
    static keep k;
    memset(&k, 0, sizeof k);
    o.monitor.ctx = &k;
    o.monitor.series = keep_series;
    pack_pour_result r;
    core_error e;
    int rc = pack_pour(&p, 0.12, &o, &r, &e);
    CHECK_MSG(rc == CORE_OK, "stream: %s", e.msg);
    int s = series_of(&k, "inserted_mass");
    CHECK(s >= 0);
    if (rc == CORE_OK && s >= 0) {
        double dtb = (-1.1 + sqrt(1.1 * 1.1 + 2 * 9.81 * 0.03)) / 9.81;
        CHECK(k.n[s] >= 10); /* many batches */
        for (size_t i = 0; i < k.n[s]; i++) {
            double due = fmin(0.2 * (k.t[s][i] + dtb), r.mass_kg);
            CHECK_MSG(fabs(k.v[s][i] - due) <= r.deposit.grain_mass_max,
                      "batch %zu at %.4f s: %.5f kg inserted, %.5f due (grain %.5f kg)", i,
                      k.t[s][i], k.v[s][i], due, r.deposit.grain_mass_max);
        }
        CHECK(r.deposit.mass_lag_max <= r.deposit.grain_mass_max);
        CHECK_NEAR(k.v[s][k.n[s] - 1], r.mass_kg, 1e-12);
        CHECK_NEAR(r.deposit.placing_time, k.t[s][k.n[s] - 1] + dtb, 2 * dtb);
    }
    pack_pour_result_free(&r);
}

TEST(layers_are_settled_batches_of_every_fraction)
{
    psd p = two();
    pack_pour_options o = small("layers");
    o.deposition.layers.count = 3;
    static keep k;
    memset(&k, 0, sizeof k);
    o.monitor.ctx = &k;
    o.monitor.series = keep_series;
    pack_pour_result r;
    core_error e;
    int rc = pack_pour(&p, 0.1, &o, &r, &e);
    CHECK_MSG(rc == CORE_OK, "layers: %s", e.msg);
    int sh = series_of(&k, "layer_height"), sv = series_of(&k, "layer_veq");
    CHECK(sh >= 0 && sv >= 0);
    if (rc == CORE_OK && sh >= 0 && sv >= 0) {
        CHECK_EQ_INT(r.deposit.batches, 3);
        CHECK_EQ_INT(k.n[sh], 3);
        for (size_t i = 0; i < k.n[sv]; i++)
            CHECK(k.v[sv][i] < o.settle_speed); /* each batch settled before the next */
        for (size_t i = 1; i < k.n[sh]; i++)
            CHECK(k.v[sh][i] > k.v[sh][i - 1] + 0.003); /* each on the one before */
    }
    pack_pour_result_free(&r);
    o.deposition.layers.method = "layers";
    CHECK_EQ_INT(pack_pour(&p, 0.1, &o, &r, &e), CORE_EINVAL);
    CHECK_CONTAINS(e.msg, "deposition.layers.method");
}

TEST(pluviation_keeps_the_impact_speed_below_its_bound_where_a_cloud_does_not)
{
    psd p = two();
    pack_pour_options o = small("pluviation");
    o.deposition.pluviation.rate = 0.3;
    o.deposition.pluviation.drop_height = 0.02;
    pack_pour_result r, c;
    core_error e;
    int rc = pack_pour(&p, 0.15, &o, &r, &e);
    CHECK_MSG(rc == CORE_OK, "pluviation: %s", e.msg);
    o.deposition.method = "cloud";
    int rc2 = pack_pour(&p, 0.15, &o, &c, &e);
    CHECK_MSG(rc2 == CORE_OK, "cloud: %s", e.msg);
    if (rc == CORE_OK && rc2 == CORE_OK) {
        /* sqrt(2 g (drop + slab + D_max)), the slab two D_max thick */
        double bound = sqrt(2 * 9.81 * (0.02 + 3 * 0.008));
        CHECK_NEAR(r.deposit.speed_bound, bound, 1e-12);
        CHECK(r.deposit.impact_speed_max > 0.3 * bound);
        CHECK(r.deposit.impact_speed_max <= bound);
        CHECK(c.deposit.impact_speed_max > bound); /* a cloud drops from its whole height */
        CHECK(r.deposit.batches > 5);
        CHECK(fabs(r.mass_kg - c.mass_kg) < 1e-12);
    }
    pack_pour_result_free(&r);
    pack_pour_result_free(&c);
}

TEST(compaction_by_displacement_drives_the_plate_its_distance_and_lowers_the_bed)
{
    psd p = two();
    pack_pour_options o = small("cloud");
    pack_pour_result loose, dense;
    core_error e;
    int rc = pack_pour(&p, 0.1, &o, &loose, &e);
    CHECK_MSG(rc == CORE_OK, "pour: %s", e.msg);
    o.compaction.method = "displacement";
    o.compaction.start = 0.002;
    o.compaction.distance = 0.004;
    o.compaction.speed = 0.02;
    rc = pack_pour(&p, 0.1, &o, &dense, &e);
    CHECK_MSG(rc == CORE_OK, "displacement: %s", e.msg);
    if (rc == CORE_OK) {
        CHECK_NEAR(dense.bed_height_poured, loose.bed_height, 1e-12); /* the same pour */
        CHECK_NEAR(dense.plate_travel, 0.004, 0.02 * 0.004 + 1e-9);
        /* the plate, from 2 mm above the highest grain, ends 2 mm below where
         * that grain's top was: no grain sticks out above it (beyond the
         * contact overlap) */
        double top0 = 0, top1 = 0;
        for (size_t i = 0; i < loose.final.n; i++)
            top0 = fmax(top0, loose.final.z[i] + loose.final.r[i]);
        for (size_t i = 0; i < dense.final.n; i++)
            top1 = fmax(top1, dense.final.z[i] + dense.final.r[i]);
        CHECK(top1 <= top0 - 0.002 + 0.4 * 0.002);
        CHECK(dense.bed_height < loose.bed_height);
        CHECK(dense.plate_stress > 0);
        CHECK(dense.stress_ratio_selfweight > 0);
    }
    pack_pour_result_free(&loose);
    pack_pour_result_free(&dense);
}

/* Issue 12, acceptance 3: at E = 5e7 the thesis's 20 kPa, applied as given
 * under gravity (the job layer's default stress rule keeps the plate's ratio
 * to the bed's self-weight instead of scaling it with E), lowers a poured
 * bed measurably: by more than a hundredth of its height, far more than the
 * Hertz overlaps of 20 kPa alone (about (p/E)^(2/3) ~ 0.5 % of a radius). */
TEST(twenty_kpa_at_e_5e7_lowers_the_poured_bed_measurably)
{
    psd p = two();
    pack_pour_options o = small("cloud");
    pack_pour_result loose, dense;
    core_error e;
    int rc = pack_pour(&p, 0.1, &o, &loose, &e);
    CHECK_MSG(rc == CORE_OK, "pour: %s", e.msg);
    o.compaction.stress = 20e3;
    rc = pack_pour(&p, 0.1, &o, &dense, &e);
    CHECK_MSG(rc == CORE_OK, "compaction: %s", e.msg);
    if (rc == CORE_OK) {
        CHECK_NEAR(dense.bed_height_poured, loose.bed_height, 1e-12); /* the same pour */
        double drop = (loose.bed_height - dense.bed_height) / loose.bed_height;
        CHECK_MSG(drop > 0.01, "20 kPa lowered the bed by %.4f of its height", drop);
        CHECK(dense.porosity < loose.porosity);
        CHECK_NEAR(dense.plate_stress, 20e3, 0.05 * 20e3);
        /* recorded for every compaction: 20 kPa is far above the few hundred
         * pascals of self-weight at the base of a bed a few cm high */
        CHECK_MSG(dense.stress_ratio_selfweight > 10, "ratio %g", dense.stress_ratio_selfweight);
    }
    pack_pour_result_free(&loose);
    pack_pour_result_free(&dense);
}

TEST(a_bed_that_does_not_settle_says_what_moves_and_which_knobs_help)
{
    /* 0.1 s of simulated time is too short for the cloud to land: the error
     * names the moving grain and the knobs, not only v_eq */
    psd p = two();
    pack_pour_options o = small("cloud");
    o.settle_tmin = 0.05;
    o.max_time = 0.1;
    pack_pour_result r;
    core_error e;
    core_error_clear(&e);
    CHECK_EQ_INT(pack_pour(&p, 0.1, &o, &r, &e), CORE_EFAIL);
    CHECK_CONTAINS(e.msg, "did not settle within 0.1 s");
    CHECK_CONTAINS(e.msg, "the most energetic, grain ");
    CHECK_CONTAINS(e.msg, "mm from the axis");
    CHECK_CONTAINS(e.msg, "raise dem.max_time");
}

/* A world of default options with one default material (its id in *mid). */
static dem_world *one_material_world(int *mid)
{
    dem_options o = DEM_OPTIONS_INIT;
    dem_world *w = NULL;
    core_error e;
    core_error_clear(&e);
    CHECK_EQ_INT(dem_world_create(&w, &o, &e), CORE_OK);
    dem_material m = DEM_MATERIAL_INIT;
    CHECK_EQ_INT(dem_world_add_material(w, &m, mid, &e), CORE_OK);
    return w;
}

TEST(settling_leaves_out_a_bead_that_rolls_for_ever)
{
    /* 1000 equal grains at rest and one rolling at 0.5 m/s: v_eq over every
     * grain is sqrt(0.25 / 1000) = 15.8 mm/s, far above the 1 mm/s test, yet
     * the bed is at rest; leaving out 0.2 % of the mass leaves out the bead,
     * 0.05 % (less than one grain) leaves it in */
    core_error e;
    core_error_clear(&e);
    int mid;
    dem_world *w = one_material_world(&mid);
    uint64_t id = 0;
    for (int k = 0; k < 1000; k++) {
        double x[3] = {0.01 * (k % 10), 0.01 * ((k / 10) % 10), 0.01 * (k / 100)};
        CHECK_EQ_INT(dem_world_add_particle(w, x, 0.002, mid, 0, &id, &e), CORE_OK);
    }
    double v[3] = {0.5, 0, 0}, om[3] = {0, 0, 0};
    CHECK_EQ_INT(dem_world_set_velocity(w, 137, v, om, &e), CORE_OK);
    CHECK_NEAR(pack_veq(w, 0.0), sqrt(0.25 / 1000), 1e-12);
    CHECK_NEAR(pack_veq(w, 0.0005), sqrt(0.25 / 1000), 1e-12);
    CHECK_NEAR(pack_veq(w, 0.002), 0.0, 1e-15);
    dem_world_destroy(w);
}

/* The bed is the grains that touch another grain or the floor: a grain in
 * flight, or one rolling round the wall above the bed (seen in an SFT step:
 * a 5 mm grain at 0.65 m going round at 3 m/s), neither sets the plate's
 * start nor adds a cell half a metre high to the bed height.  Without a
 * single grain touching, every grain counts. */
TEST(the_bed_leaves_out_a_grain_in_flight)
{
    core_error e;
    core_error_clear(&e);
    int mid;
    dem_world *w = one_material_world(&mid);
    dem_wall_spec fl = DEM_WALL_SPEC_INIT;
    CHECK_EQ_INT(dem_world_add_wall(w, &fl, NULL, &e), CORE_OK);
    const double r = 0.002, R = 0.02, cell = 0.008;
    double flyer[3] = {0.0, 0.0, 0.5};
    CHECK_EQ_INT(dem_world_add_particle(w, flyer, r, mid, 0, NULL, &e), CORE_OK);
    CHECK_NEAR(pack_top_of_bed(w), 0.5 + r, 1e-12); /* alone: it is the bed */
    for (int k = 0; k < 64; k++) {                  /* a layer on the floor, 8 x 8 */
        double x[3] = {-0.014 + 0.004 * (k % 8), -0.014 + 0.004 * (k / 8), r - 1e-6};
        CHECK_EQ_INT(dem_world_add_particle(w, x, r, mid, 0, NULL, &e), CORE_OK);
    }
    double on_top[3] = {0.002, 0.002, 3.0 * r - 2e-6}; /* resting on the layer */
    CHECK_EQ_INT(dem_world_add_particle(w, on_top, r, mid, 0, NULL, &e), CORE_OK);
    CHECK_EQ_INT(dem_world_step(w, 1, &e), CORE_OK);
    CHECK_NEAR(pack_top_of_bed(w), 4.0 * r, 1e-5);
    double h = pack_bed_height(w, R, cell), all = dem_world_bed_height(w, 0.0, 0.0, R, cell);
    CHECK(all > h + 0.02); /* the old definition: the flyer's cell half a metre up */
    CHECK(h > 2.0 * r - 1e-5 && h < 2.5 * r);
    dem_world_destroy(w);
}
