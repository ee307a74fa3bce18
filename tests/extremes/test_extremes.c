/*
 * test_extremes.c - the engine, the PSD functions and the image analysis at
 * the edges of what they accept (issue 7, "Stability at the extremes").
 *
 * Every case ends in one of two outcomes, and the test says which with one
 * line on stdout,
 *
 *     extremes: <case> -> <numbers> (bounded result)
 *     extremes: <case> -> error CORE_E... '<message>' (clear error)
 *
 * and asserts that no number it reads back is NaN or infinite, that a
 * bounded result is also the physically right one (within a stated
 * tolerance), and that an error comes with a message.  The table of
 * outcomes is docs/EXTREMES.md.
 */
#include "analysis.h"
#include "dem.h"
#include "dem_internal.h"
#include "harness.h"
#include "io.h"
#include "psd.h"

#include <stdarg.h>
#include <stdlib.h>
#include <sys/resource.h>

/* ---- verdicts -------------------------------------------------------------- */

static void bounded(const char *cas, const char *fmt, ...) __attribute__((format(printf, 2, 3)));
static void bounded(const char *cas, const char *fmt, ...)
{
    char buf[512];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(buf, sizeof buf, fmt, ap);
    va_end(ap);
    printf("extremes: %s -> %s (bounded result)\n", cas, buf);
    fflush(stdout);
}

/* An error is clear when it has a code and a message that says something. */
static void clear_error(const char *cas, int rc, const core_error *e)
{
    CHECK_MSG(rc < 0, "%s: expected an error, got %d", cas, rc);
    CHECK_MSG(strlen(e->msg) > 10, "%s: error %s without a message", cas, core_strerror(rc));
    printf("extremes: %s -> error %s '%s' (clear error)\n", cas, core_strerror(rc), e->msg);
    fflush(stdout);
}

#define CHECK_FINITE(x) CHECK_MSG(isfinite((double)(x)), "%s is not finite: %g", #x, (double)(x))

/* ---- DEM helpers ------------------------------------------------------------ */

static dem_world *world(const dem_options *o, const dem_material *m)
{
    dem_world *w = NULL;
    core_error e;
    CHECK_MSG(dem_world_create(&w, o, &e) == 0, "%s", e.msg);
    CHECK_MSG(dem_world_add_material(w, m, NULL, &e) == 0, "%s", e.msg);
    return w;
}

static int add_floor(dem_world *w)
{
    core_error e;
    dem_wall_spec fl = DEM_WALL_SPEC_INIT;
    int id = -1;
    CHECK_MSG(dem_world_add_wall(w, &fl, &id, &e) == 0, "%s", e.msg);
    return id;
}

/* Every particle's state and every energy term is a finite number. */
static void check_world_finite(const dem_world *w)
{
    dem_particles p;
    dem_world_get_particles(w, &p);
    size_t bad = 0;
    for (size_t i = 0; i < p.n; i++)
        for (int k = 0; k < 3; k++)
            bad += !isfinite(p.x[i][k]) + !isfinite(p.v[i][k]) + !isfinite(p.omega[i][k]) +
                   !isfinite(p.force[i][k]);
    CHECK_MSG(bad == 0, "%zu non-finite particle values", bad);
    dem_energy en;
    dem_world_get_energy(w, &en);
    CHECK_FINITE(en.kinetic_trans);
    CHECK_FINITE(en.kinetic_rot);
    CHECK_FINITE(en.potential);
    CHECK_FINITE(en.elastic);
}

static double total_energy(const dem_world *w)
{
    dem_energy en;
    dem_world_get_energy(w, &en);
    return en.kinetic_trans + en.kinetic_rot + en.potential + en.elastic - en.wall_work;
}

/* Largest particle-particle and particle-wall overlap / smaller radius. */
static double max_overlap_ratio(const dem_world *w)
{
    double worst = 0.0;
    for (size_t p = 0; p < w->npairs; p++) {
        size_t i = (size_t)w->pi[p], j = (size_t)w->pj[p];
        double d[3] = {w->x[i][0] - w->x[j][0], w->x[i][1] - w->x[j][1], w->x[i][2] - w->x[j][2]};
        dem_min_image(w, d);
        double delta = w->r[i] + w->r[j] - sqrt(dem_dot(d, d));
        worst = fmax(worst, delta / fmin(w->r[i], w->r[j]));
    }
    for (size_t i = 0; i < w->n; i++)
        for (int k = 0; k < w->nwalls; k++)
            if (w->walls[k].spec.type && strcmp(w->walls[k].spec.type, "plane") == 0)
                worst = fmax(worst, (w->r[i] - (w->x[i][2] - w->walls[k].p[2])) / w->r[i]);
    return worst;
}

/* ---- 1. size ratio 200:1 (PSD1) --------------------------------------------- */

static psd load_psd1(void)
{
    char path[1024];
    core_errlist errs;
    io_doc *doc = NULL;
    io_doc_kind kind;
    psd p;
    psd_init(&p);
    snprintf(path, sizeof path, "%s/jobs/soils/psd1.yaml", th_source_dir());
    core_errlist_init(&errs);
    int rc = io_load_document(path, &doc, &kind, &errs);
    CHECK_MSG(rc == CORE_OK, "%s: %s", path, errs.count ? errs.items[0].msg : "?");
    if (rc == CORE_OK)
        CHECK(io_psd_read(doc, io_doc_root(doc), "", &p, NULL, &errs) == CORE_OK);
    io_doc_free(doc);
    core_errlist_free(&errs);
    return p;
}

/* Every pair closer than r_i + r_j + skin is in the Verlet list exactly once. */
static void brute_force_check(dem_world *w)
{
    size_t n = w->n, expect = 0, wrong = 0;
    char *seen = calloc(n, 1);
    CHECK(seen != NULL);
    for (size_t i = 0; seen && i < n; i++) {
        for (size_t p = w->row[i]; p < w->row[i + 1]; p++)
            seen[w->pj[p]]++;
        for (size_t j = i + 1; j < n; j++) {
            double d[3] = {w->x[i][0] - w->x[j][0], w->x[i][1] - w->x[j][1],
                           w->x[i][2] - w->x[j][2]};
            dem_min_image(w, d);
            double cut = w->r[i] + w->r[j] + w->skin;
            int near = dem_dot(d, d) < cut * cut;
            expect += (size_t)near;
            int found = seen[j];
            for (size_t p = w->row[j]; p < w->row[j + 1]; p++)
                found += (size_t)w->pj[p] == i;
            if (found != near)
                wrong++;
        }
        for (size_t p = w->row[i]; p < w->row[i + 1]; p++)
            seen[w->pj[p]] = 0;
    }
    free(seen);
    CHECK_MSG(wrong == 0, "%zu pairs missing or doubled", wrong);
    CHECK_EQ_INT(w->npairs, expect);
}

/* Two PSD1 F1 grains (D = 25 mm) side by side, a few grains of every other
 * fraction, and nfine F8 fines (D = 0.125 mm, ratio 200) in shells around
 * the big ones; positions only (the list is checked, no forces). */
static dem_world *psd1_shell_world(const psd *p, size_t nfine, uint64_t seed)
{
    dem_options o = DEM_OPTIONS_INIT;
    dem_material m = DEM_MATERIAL_INIT;
    o.gravity[2] = 0;
    o.energy_check = 0;
    dem_world *w = world(&o, &m);
    core_error e;
    core_rng rng;
    core_rng_init(&rng, seed, 7);
    const double R = 0.5e-3 * psd_dmax(p), rf = 0.5e-3 * psd_dmin(p);
    const double c[2][3] = {{0, 0, 0}, {2 * R + 2e-4, 0, 0}};
    for (int b = 0; b < 2; b++)
        CHECK(dem_world_add_particle(w, c[b], R, 0, 0, NULL, &e) == 0);
    for (size_t f = 1; f + 1 < p->n; f++)
        for (int k = 0; k < 3; k++) {
            double r = 0.5e-3 * core_rng_range(&rng, p->f[f].d_min, p->f[f].d_max + 1e-12);
            double x[3] = {core_rng_range(&rng, -R, 3 * R), core_rng_range(&rng, -R, R),
                           R + 3 * r + core_rng_range(&rng, 0, R)};
            CHECK(dem_world_add_particle(w, x, r, 0, (int)f, NULL, &e) == 0);
        }
    for (size_t i = 0; i < nfine; i++) {
        const double *cb = c[i & 1];
        double u[3], uu;
        do {
            for (int k = 0; k < 3; k++)
                u[k] = core_rng_range(&rng, -1, 1);
            uu = dem_dot(u, u);
        } while (uu > 1.0 || uu < 1e-6);
        double r = rf * core_rng_range(&rng, 1.0, 2.0); /* F8's range: 0.125-0.25 mm */
        double dist = R + core_rng_range(&rng, -0.2 * r, 6 * r), s = dist / sqrt(uu);
        double x[3] = {cb[0] + s * u[0], cb[1] + s * u[1], cb[2] + s * u[2]};
        CHECK(dem_world_add_particle(w, x, r, 0, (int)p->n - 1, NULL, &e) == 0);
    }
    w->skin = rf;
    return w;
}

TEST(size_ratio_200_psd1_neighbour_list_is_exact)
{
    psd p = load_psd1();
    CHECK_EQ_INT(p.n, 8);
    CHECK_NEAR(psd_dmax(&p) / psd_dmin(&p), 200.0, 1e-9);
    dem_world *w = psd1_shell_world(&p, 3000, 1);
    core_error e;
    CHECK_MSG(dem_neighbours_build(w, &e) == 0, "%s", e.msg);
    CHECK(w->grid.nlevels >= 7);
    brute_force_check(w);
    bounded("size ratio 200 (PSD1 D 25 mm .. 0.125 mm), 3000 fines",
            "%d grid levels, %zu list pairs = brute force", w->grid.nlevels, w->npairs);
    dem_world_destroy(w);
}

static double build_cpu_per_particle(const psd *p, size_t nfine)
{
    dem_world *w = psd1_shell_world(p, nfine, 2);
    core_error e;
    CHECK(dem_neighbours_build(w, &e) == 0); /* first build: allocation */
    double t0 = core_time_cpu();
    for (int k = 0; k < 3; k++)
        CHECK(dem_neighbours_build(w, &e) == 0);
    double t = (core_time_cpu() - t0) / (3.0 * (double)w->n);
    dem_world_destroy(w);
    return t;
}

TEST(size_ratio_200_neighbour_build_cost_is_linear)
{
    /* a single grid sized by the 25 mm grains would scan (200)^3 fine cells'
     * worth per grain; the multilevel grid's cost per particle must not grow
     * with N.  CPU time (not wall) of three rebuilds at N and 8N. */
    psd p = load_psd1();
    double t1 = build_cpu_per_particle(&p, 10000);
    double t8 = build_cpu_per_particle(&p, 80000);
    CHECK_FINITE(t1);
    CHECK_FINITE(t8);
    double ratio = t1 > 0 ? t8 / t1 : 1.0;
    CHECK_MSG(ratio < 3.0, "cost per particle grew %.2fx from 10k to 80k fines", ratio);
    bounded("size ratio 200 neighbour build, 10k -> 80k fines",
            "%.3g -> %.3g us CPU per particle (x%.2f)", 1e6 * t1, 1e6 * t8, ratio);
}

TEST(size_ratio_200_pair_and_cluster_settle)
{
    /* a D = 20 mm grain on the floor, one D = 0.1 mm fine on its apex, and a
     * cluster of 125 fines dropped on its flank: gravity, e 0.3, mu 0.5. */
    dem_options o = DEM_OPTIONS_INIT;
    dem_material m = DEM_MATERIAL_INIT;
    m.friction = 0.5;
    dem_world *w = world(&o, &m);
    add_floor(w);
    core_error e;
    const double R = 0.01, rf = 0.5e-4;
    double xb[3] = {0, 0, R}, xa[3] = {0, 0, 2 * R + rf + 1e-5};
    uint64_t big, apex;
    CHECK(dem_world_add_particle(w, xb, R, 0, 0, &big, &e) == 0);
    CHECK(dem_world_add_particle(w, xa, rf, 0, 1, &apex, &e) == 0);
    for (int i = 0; i < 5; i++)
        for (int j = 0; j < 5; j++)
            for (int k = 0; k < 5; k++) {
                double x[3] = {0.004 + 2.2 * rf * i, 2.2 * rf * j, 2 * R + 4e-4 + 2.2 * rf * k};
                CHECK(dem_world_add_particle(w, x, rf, 0, 2, NULL, &e) == 0);
            }
    double E0 = 0;
    CHECK(dem_world_step(w, 0, &e) == 0);
    E0 = total_energy(w);
    double worst = 0;
    int rc = 0;
    for (int s = 0; s < 30 && rc == 0; s++) {
        rc = dem_world_step(w, 1000, &e);
        worst = fmax(worst, max_overlap_ratio(w));
    }
    CHECK_MSG(rc == 0, "%s", e.msg);
    check_world_finite(w);
    double E1 = total_energy(w);
    CHECK_MSG(E1 <= E0 + 1e-12 * fabs(E0), "energy grew from %g to %g J", E0, E1);
    CHECK(worst < o.overlap_limit);
    dem_particles p;
    dem_world_get_particles(w, &p);
    double za = 0, zb = 0, zmin = INFINITY;
    for (size_t i = 0; i < p.n; i++) {
        if (p.id[i] == apex)
            za = p.x[i][2];
        else if (p.id[i] == big)
            zb = p.x[i][2];
        zmin = fmin(zmin, (p.x[i][2] - p.radius[i]) / p.radius[i]);
    }
    /* the fine rests on the apex: centre R + rf above the grain's, to its overlap */
    CHECK_NEAR(za - zb, R + rf, 0.05 * rf);
    CHECK(zmin > -0.1); /* nobody sinks into the floor */
    bounded("size ratio 200 settle (20 mm grain + 126 x 0.1 mm fines, 30k steps)",
            "apex fine at %.4g rf above contact, max overlap %.3g r, energy %.4g -> %.4g J",
            (za - zb - R) / rf, worst, E0, E1);
    dem_world_destroy(w);
}

/* ---- 2. Young's modulus 1e5 .. 7e10 Pa ------------------------------------- */

/* A 2 mm-radius sphere hits the floor at v0 (from 1 um above it).  *e_vel =
 * separation speed / impact speed; *h_ratio = rebound height / drop height,
 * the apex of the ballistic flight from the separation state (exact: no
 * need to integrate the flight).  dt_fraction 0.002 t_R keeps the O(dt)
 * error of the half-step dashpot (docs/dem.md) at 0.2 %. */
static int bounce(double E, double e_rest, double v0, int gravity, double *e_vel, double *h_ratio,
                  double *max_ov, core_error *err)
{
    dem_options o = DEM_OPTIONS_INIT;
    o.dt_fraction = 0.002;
    const double g = gravity ? 9.81 : 0.0, r = 0.002, gap = 1e-6;
    o.gravity[2] = -g;
    dem_material m = DEM_MATERIAL_INIT;
    m.youngs = E;
    m.restitution = e_rest;
    m.friction = 0.0;
    dem_world *w = world(&o, &m);
    add_floor(w);
    double x[3] = {0, 0, r + gap}, v[3] = {0, 0, -v0};
    CHECK(dem_world_add_particle(w, x, r, 0, 0, NULL, err) == 0);
    CHECK(dem_world_set_velocity(w, 0, v, NULL, err) == 0);
    int rc = dem_world_step(w, 0, err);
    double ov = 0;
    int touched = 0;
    for (long s = 0; rc == 0 && s < 1000000; s++) {
        if ((rc = dem_world_step(w, 1, err)))
            break;
        double z = w->x[0][2];
        ov = fmax(ov, (r - z) / r);
        if (z < r)
            touched = 1;
        else if (touched)
            break;
    }
    if (rc == 0) {
        check_world_finite(w);
        double z = w->x[0][2], vz = w->v[0][2];
        double v_in = sqrt(v0 * v0 + 2 * g * gap);
        *e_vel = vz / v_in;
        *h_ratio = g > 0 ? (z - r + vz * vz / (2 * g)) / (gap + v0 * v0 / (2 * g)) : 0.0;
        *max_ov = ov;
    }
    dem_world_destroy(w);
    return rc;
}

TEST(youngs_modulus_1e5_to_7e10_bounces_with_nominal_restitution)
{
    static const double Es[] = {1e5, 5e6, 7e10};
    for (size_t k = 0; k < sizeof Es / sizeof *Es; k++) {
        /* no gravity: the contact law alone (at E = 1e5 the contact lasts
         * 5 ms, in which gravity would take 0.05 m/s off the rebound) */
        double em = 0, hr = 0, ov = 0;
        core_error e;
        int rc = bounce(Es[k], 0.5, 0.1, 0, &em, &hr, &ov, &e);
        CHECK_MSG(rc == 0, "E %g: %s", Es[k], e.msg);
        CHECK_FINITE(em);
        CHECK_NEAR(em, 0.5, 0.005);
        CHECK(ov < 0.4);
        char cas[96];
        snprintf(cas, sizeof cas, "E = %.0e Pa, sphere on floor at 0.1 m/s, e 0.5, no gravity",
                 Es[k]);
        bounded(cas, "restitution %.4f, max overlap %.3g r", em, ov);
    }
}

TEST(soft_1e5_pa_hard_impact_stops_with_overlap_error)
{
    /* at E = 1e5 Pa a 2 m/s impact would press the sphere 2.3 r deep */
    double em = 0, hr = 0, ov = 0;
    core_error e;
    int rc = bounce(1e5, 0.5, 2.0, 1, &em, &hr, &ov, &e);
    CHECK_EQ_INT(rc, CORE_EFAIL);
    CHECK_CONTAINS(e.msg, "overlap");
    clear_error("E = 1e5 Pa, sphere on floor at 2 m/s", rc, &e);
}

/* ---- 3. time step at and beyond the limit ----------------------------------- */

/* A 3x3x3 lattice of 2 mm spheres dropped on the floor, e = 1, mu = 0, at
 * dt = factor * the safe limit; the energy error after nsteps. */
static int lattice_drop(double factor, int force, uint64_t nsteps, double *drift, double *dt_used,
                        core_error *err)
{
    dem_options o = DEM_OPTIONS_INIT;
    o.allow_unsafe_dt = force;
    dem_material m = DEM_MATERIAL_INIT;
    m.restitution = 1.0;
    m.friction = 0.0;
    dem_world *w = world(&o, &m);
    add_floor(w);
    const double r = 0.002;
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++)
            for (int k = 0; k < 3; k++) {
                double x[3] = {2.05 * r * i + 0.1 * r * k, 2.05 * r * j, r + 1e-4 + 2.05 * r * k};
                CHECK(dem_world_add_particle(w, x, r, 0, 0, NULL, err) == 0);
            }
    dem_timestep_info ti;
    int rc = dem_world_timestep(w, &ti, err);
    if (rc == 0)
        rc = dem_world_set_dt(w, factor * ti.limit, err);
    *dt_used = factor * ti.limit;
    if (rc == 0) {
        double E0 = total_energy(w);
        rc = dem_world_step(w, nsteps, err);
        if (rc == 0) {
            check_world_finite(w);
            dem_energy en;
            dem_world_get_energy(w, &en);
            *drift = (total_energy(w) - E0) / fabs(en.potential);
        }
    }
    dem_world_destroy(w);
    return rc;
}

TEST(dt_near_the_limit_is_stable_and_conserves_energy)
{
    static const double f[] = {0.5, 0.95, 1.0};
    for (size_t k = 0; k < 3; k++) {
        double drift = 0, dt = 0;
        core_error e;
        int rc = lattice_drop(f[k], 0, 20000, &drift, &dt, &e);
        CHECK_MSG(rc == 0, "dt %g x limit: %s", f[k], e.msg);
        CHECK_FINITE(drift);
        CHECK_MSG(fabs(drift) < 0.01, "dt %g x limit: energy error %g of |PE|", f[k], drift);
        char cas[96];
        snprintf(cas, sizeof cas, "dt = %.2f dt_limit (%.3g s), 27 elastic spheres, 20k steps",
                 f[k], dt);
        bounded(cas, "energy error %.2e of |potential|", drift);
    }
}

TEST(dt_above_the_limit_is_refused)
{
    double drift = 0, dt = 0;
    core_error e;
    int rc = lattice_drop(1.2, 0, 100, &drift, &dt, &e);
    CHECK_EQ_INT(rc, CORE_ERANGE);
    CHECK_CONTAINS(e.msg, "above the safe limit");
    clear_error("dt = 1.2 dt_limit", rc, &e);
}

TEST(dt_far_beyond_the_limit_when_forced_is_detected_or_bounded)
{
    /* allow_unsafe_dt: the engine must either stay bounded (energy error
     * below 10 %) or stop with an instability error, never return NaN */
    static const double f[] = {1.2, 3, 10, 30, 100, 1000};
    int errors = 0;
    for (size_t k = 0; k < sizeof f / sizeof *f; k++) {
        double drift = 0, dt = 0;
        core_error e;
        core_error_clear(&e);
        int rc = lattice_drop(f[k], 1, 20000, &drift, &dt, &e);
        char cas[96];
        snprintf(cas, sizeof cas, "dt = %g dt_limit (%.3g s) forced, 27 elastic spheres", f[k], dt);
        if (rc == 0) {
            CHECK_FINITE(drift);
            CHECK_MSG(fabs(drift) < 0.1, "%s: energy error %g undetected", cas, drift);
            bounded(cas, "energy error %.2e of |potential|", drift);
        } else {
            CHECK_EQ_INT(rc, CORE_EFAIL);
            CHECK_CONTAINS(e.msg, "unstable");
            clear_error(cas, rc, &e);
            errors++;
        }
    }
    CHECK(errors >= 2); /* 1000 x is no simulation */
}

/* ---- 4. friction 0 and 1 ----------------------------------------------------- */

/* A sphere resting on the floor, given a sliding speed v0: with friction it
 * ends rolling at 5/7 v0 (a solid sphere: angular momentum about the contact
 * point is conserved); without it slides on at v0, not spinning. */
static void slide(double mu, double *v_end, double *w_end)
{
    dem_options o = DEM_OPTIONS_INIT;
    dem_material m = DEM_MATERIAL_INIT;
    m.friction = mu;
    m.youngs = 5e7;
    dem_world *w = world(&o, &m);
    add_floor(w);
    core_error e;
    const double r = 0.002, v0 = 0.1;
    double x[3] = {0, 0, r}, v[3] = {v0, 0, 0};
    CHECK(dem_world_add_particle(w, x, r, 0, 0, NULL, &e) == 0);
    CHECK(dem_world_step(w, 3000, &e) == 0); /* come to rest on the floor */
    CHECK(dem_world_set_velocity(w, 0, v, NULL, &e) == 0);
    CHECK_MSG(dem_world_step(w, 20000, &e) == 0, "%s", e.msg);
    check_world_finite(w);
    *v_end = w->v[0][0];
    *w_end = w->w[0][1] * r;
    dem_world_destroy(w);
}

TEST(friction_0_slides_and_friction_1_rolls_at_five_sevenths)
{
    double v = 0, wr = 0;
    slide(0.0, &v, &wr);
    CHECK_NEAR(v, 0.1, 1e-6);
    CHECK_NEAR(wr, 0.0, 1e-9);
    bounded("mu = 0, sphere sliding at 0.1 m/s", "v %.6f m/s, omega r %.2g m/s", v, wr);
    slide(1.0, &v, &wr);
    CHECK_NEAR(v, 0.1 * 5.0 / 7.0, 0.002);
    CHECK_NEAR(wr, v, 0.002); /* rolling without slip: omega_y r = v_x */
    bounded("mu = 1, sphere sliding at 0.1 m/s", "v %.5f m/s (5/7 v0 = %.5f), omega r %.5f m/s", v,
            0.1 * 5.0 / 7.0, wr);
}

/* ---- 5. restitution 0.05 and 0.99 ---------------------------------------- */

TEST(restitution_005_and_099_rebound_height_ratio_is_e_squared)
{
    static const double es[] = {0.05, 0.99};
    for (int k = 0; k < 2; k++) {
        /* E = 7e10: a short contact (gravity acts little during it) */
        double em = 0, ratio = 0, ov = 0;
        core_error e;
        int rc = bounce(7e10, es[k], 0.5, 1, &em, &ratio, &ov, &e);
        CHECK_MSG(rc == 0, "%s", e.msg);
        double want = es[k] * es[k];
        CHECK_FINITE(ratio);
        /* tolerance: 0.2 % on e from dt, gravity during the 10 us contact */
        CHECK_NEAR(ratio, want, 0.02 * want);
        char cas[64];
        snprintf(cas, sizeof cas, "e = %g, drop at 0.5 m/s", es[k]);
        bounded(cas, "rebound height ratio %.5f (e^2 = %.5f)", ratio, want);
    }
}

/* ---- 6. one particle ------------------------------------------------------ */

TEST(one_particle_free_fall_is_exact)
{
    dem_options o = DEM_OPTIONS_INIT;
    dem_material m = DEM_MATERIAL_INIT;
    dem_world *w = world(&o, &m);
    core_error e;
    double x[3] = {0, 0, 1.0};
    CHECK(dem_world_add_particle(w, x, 0.001, 0, 0, NULL, &e) == 0);
    CHECK(dem_world_step(w, 10000, &e) == 0);
    check_world_finite(w);
    double t = dem_world_get_time(w);
    double z = 1.0 - 0.5 * 9.81 * t * t;
    /* velocity Verlet is exact for constant acceleration: round-off only */
    CHECK_NEAR(w->x[0][2], z, 1e-12);
    CHECK_NEAR(w->v[0][2], -9.81 * t, 1e-12);
    bounded("1 particle, free fall 10k steps", "z - (z0 - g t^2/2) = %.2g m at t = %.4g s",
            w->x[0][2] - z, t);
    dem_world_destroy(w);
}

TEST(one_particle_resting_on_a_wall_carries_its_weight)
{
    static const double Es[] = {1e5, 7e10};
    for (int k = 0; k < 2; k++) {
        dem_options o = DEM_OPTIONS_INIT;
        dem_material m = DEM_MATERIAL_INIT;
        m.youngs = Es[k];
        dem_world *w = world(&o, &m);
        int fl = add_floor(w);
        core_error e;
        const double r = 0.002;
        double x[3] = {0, 0, r};
        CHECK(dem_world_add_particle(w, x, r, 0, 0, NULL, &e) == 0);
        CHECK_MSG(dem_world_settle(w, 1e-6, 1000, 0.01, 2000000, NULL, &e) == 0, "%s", e.msg);
        check_world_finite(w);
        double f[3];
        CHECK(dem_world_get_wall(w, fl, f, NULL, &e) == 0);
        double weight = w->m[0] * 9.81;
        CHECK_NEAR(-f[2], weight, 1e-4 * weight);
        /* Hertz static overlap: m g = 4/3 Y* sqrt(r) d^(3/2), Y* = E / (2 (1 - nu^2)) */
        double Y = Es[k] / (2 * (1 - 0.09));
        double d = pow(weight / (4.0 / 3.0 * Y * sqrt(r)), 2.0 / 3.0);
        CHECK_NEAR(r - w->x[0][2], d, 1e-3 * d);
        char cas[64];
        snprintf(cas, sizeof cas, "1 particle resting on the floor, E = %.0e Pa", Es[k]);
        bounded(cas, "wall force / weight %.6f, overlap %.4g m (Hertz %.4g m)", -f[2] / weight,
                r - w->x[0][2], d);
        dem_world_destroy(w);
    }
}

TEST(zero_particles_step_and_settle)
{
    dem_options o = DEM_OPTIONS_INIT;
    dem_material m = DEM_MATERIAL_INIT;
    dem_world *w = world(&o, &m);
    core_error e;
    uint64_t steps = 99;
    CHECK(dem_world_step(w, 10, &e) == 0);
    CHECK(dem_world_settle(w, 1e-3, 10, 0.0, 100, &steps, &e) == 0);
    CHECK_FINITE(dem_world_get_time(w));
    CHECK(dem_world_solid_volume(w) == 0.0);
    dem_contact_stats cs;
    dem_world_get_contact_stats(w, &cs);
    CHECK_FINITE(cs.coordination);
    CHECK_FINITE(cs.coordination_nr);
    bounded("0 particles, step + settle", "%llu steps, coordination %g", (unsigned long long)steps,
            cs.coordination);
    dem_world_destroy(w);
}

/* ---- 7. a million particles ------------------------------------------------- */

#if defined(__SANITIZE_ADDRESS__) || defined(SUFFSIM_EXTREMES_SMALL)
#define BIG_SIDE 46 /* 97,336: sanitizers cost ~3x time and memory */
#else
#define BIG_SIDE 100 /* 1,000,000 */
#endif

TEST(million_particles_build_and_step)
{
    dem_options o = DEM_OPTIONS_INIT;
    dem_material m = DEM_MATERIAL_INIT;
    o.gravity[2] = 0;
    o.threads = 1;
    const int n = BIG_SIDE;
    const double r = 0.001, a = 2.1 * r;
    o.skin = 0.25 * r; /* list: the 6 lattice neighbours, not the 12 diagonal ones */
    for (int k = 0; k < 3; k++) {
        o.periodic[k] = 1;
        o.box_hi[k] = n * a;
    }
    dem_world *w = world(&o, &m);
    core_error e;
    core_rng rng;
    core_rng_init(&rng, 5, 0);
    double t0 = core_time_wall();
    for (int i = 0; i < n; i++)
        for (int j = 0; j < n; j++)
            for (int k = 0; k < n; k++) {
                /* jittered lattice: gaps 0 .. 0.1 r, so some contacts form */
                double x[3] = {(i + 0.5) * a + core_rng_range(&rng, -0.02, 0.02) * r,
                               (j + 0.5) * a + core_rng_range(&rng, -0.02, 0.02) * r,
                               (k + 0.5) * a + core_rng_range(&rng, -0.02, 0.02) * r};
                if (dem_world_add_particle(w, x, r, 0, 0, NULL, &e) != 0) {
                    CHECK_MSG(0, "%s", e.msg);
                    dem_world_destroy(w);
                    return;
                }
            }
    for (uint64_t id = 0; id < (uint64_t)n * n * n; id += 997) {
        double v[3] = {0.01, -0.01, 0.005};
        CHECK(dem_world_set_velocity(w, id, v, NULL, &e) == 0);
    }
    double t1 = core_time_wall();
    CHECK_MSG(dem_world_step(w, 3, &e) == 0, "%s", e.msg);
    double t2 = core_time_wall();
    check_world_finite(w);
    dem_contact_stats cs;
    dem_world_get_contact_stats(w, &cs);
    CHECK_FINITE(cs.coordination);
    struct rusage ru;
    getrusage(RUSAGE_SELF, &ru);
    double mb = ru.ru_maxrss / 1024.0;
    double per = mb * 1048576.0 / ((double)n * n * n);
    /* docs/dem.md: ~290 B per particle + ~150 B per list pair (3 here),
     * capacities growing by 2x */
#if defined(__SANITIZE_ADDRESS__)
    (void)per;
#else
    CHECK_MSG(per < 1200, "%.0f B per particle", per);
#endif
    char cas[64];
    snprintf(cas, sizeof cas, "%d particles, periodic lattice, build + 3 steps", n * n * n);
    bounded(cas, "add %.2f s, build+3 steps %.2f s, %zu pairs, max RSS %.0f MB (%.0f B/particle)",
            t1 - t0, t2 - t1, w->npairs, mb, per);
    dem_world_destroy(w);
}

/* ---- 8. degenerate PSDs ------------------------------------------------------ */

static void one_fraction(psd *p, double dmin, double dmax, double mass)
{
    psd_init(p);
    snprintf(p->name, sizeof p->name, "one");
    p->density = 2650;
    p->n = 1;
    snprintf(p->f[0].name, sizeof p->f[0].name, "F1");
    p->f[0].d_min = dmin;
    p->f[0].d_max = dmax;
    p->f[0].d_rep = dmin;
    p->f[0].mass = mass;
}

/* Run everything psd.h offers on p; each result finite or a clear error /
 * an UNDEFINED verdict.  Returns the number of psd_check issues. */
static size_t exercise_psd(const char *cas, const psd *p)
{
    psd_issue iss[8];
    size_t nis = psd_check(p, 0.01, iss, 8);
    for (size_t i = 0; i < nis && i < 8; i++)
        CHECK(strlen(iss[i].msg) > 5);
    char line[600];
    int len = snprintf(line, sizeof line, "psd_check: %zu issues", nis);
    double d10 = psd_dx(p, 10), d60 = psd_dx(p, 60), cu = psd_cu(p), cc = psd_cc(p);
    double dmax = psd_dmax(p), dmin = psd_dmin(p), pass = psd_passing(p, 1.0);
    double d[2 * PSD_MAX_FRACTIONS + 2], pc[2 * PSD_MAX_FRACTIONS + 2];
    size_t nc = psd_curve(p, d, pc, 2 * PSD_MAX_FRACTIONS + 2);
    for (size_t i = 0; i < nc; i++) {
        CHECK_FINITE(d[i]);
        CHECK_FINITE(pc[i]);
    }
    double counts[PSD_MAX_FRACTIONS];
    psd_expected_counts(p, 1.0, counts);
    for (size_t i = 0; i < p->n; i++)
        CHECK_FINITE(counts[i]);
    int ok = nis == 0;
    if (ok) {
        CHECK_FINITE(d10);
        CHECK_FINITE(d60);
        CHECK_FINITE(cu);
        CHECK_FINITE(cc);
        CHECK_FINITE(dmax);
        CHECK_FINITE(dmin);
        CHECK_FINITE(pass);
        len += snprintf(line + len, sizeof line - (size_t)len,
                        "; D10 %.4g D60 %.4g Cu %.4g Cc %.4g", d10, d60, cu, cc);
    }
    psd_pm_options po = PSD_PM_OPTIONS_INIT;
    psd_pm_result pm;
    core_error e;
    core_error_clear(&e);
    int rc = psd_packing_model(p, &po, &pm, &e);
    if (rc == 0) {
        CHECK_FINITE(pm.sum_ra);
        CHECK_FINITE(pm.suffusive_mass);
        for (size_t i = 0; i < pm.n; i++) {
            CHECK_FINITE(pm.f_ra[i]);
            CHECK_FINITE(pm.dra[i]);
        }
        for (size_t k = 0; k + 1 < pm.nareas; k++)
            CHECK_FINITE(pm.ratio[k]);
        len += snprintf(line + len, sizeof line - (size_t)len, "; packing model %s",
                        psd_verdict_name(pm.verdict));
    } else {
        char c2[160];
        snprintf(c2, sizeof c2, "%s, packing model", cas);
        clear_error(c2, rc, &e);
    }
    psd_kl_result kl;
    psd_kezdi_result kz;
    psd_sherard_result sh;
    psd_burenkova_result bu;
    psd_wanfell_result wf;
    psd_istomina_result is;
    int rcs[6] = {psd_kenney_lau(p, &kl), psd_kezdi(p, &kz),    psd_sherard(p, 1.0, &sh),
                  psd_burenkova(p, &bu),  psd_wan_fell(p, &wf), psd_istomina(p, &is)};
    psd_verdict vs[6] = {kl.verdict, kz.verdict, sh.verdict, bu.verdict, wf.verdict, is.verdict};
    /* every field, whatever the verdict: an undefined criterion says so by
     * its verdict, never with a NaN or Inf in its numbers */
    double vals[6][4] = {
        {kl.f_max, kl.min_hf, kl.at_f, kl.at_d}, {kz.max_ratio, kz.at_d, kz.at_p, 0},
        {sh.split_mm, sh.passing, sh.ratio, 0},  {bu.h1, bu.h2, bu.lower, bu.upper},
        {wf.h1, wf.h2, wf.z, wf.probability},    {is.cu, 0, 0, 0}};
    static const char *names[6] = {"K&L", "Kezdi", "Sherard", "Burenkova", "Wan&Fell", "Istomina"};
    for (int k = 0; k < 6; k++) {
        for (int q = 0; q < 4; q++)
            CHECK_MSG(isfinite(vals[k][q]), "%s: %s field %d is %g (verdict %s)", cas, names[k], q,
                      vals[k][q], psd_verdict_name(vs[k]));
        len += snprintf(line + len, sizeof line - (size_t)len, " %s:%s", names[k],
                        rcs[k] ? core_strerror(rcs[k]) : psd_verdict_letter(vs[k]));
    }
    if (nis) /* the soil is refused; what the functions do if called anyway */
        printf("extremes: %s -> error psd_check '%s'; called anyway: %s (clear error)\n", cas,
               iss[0].msg, line);
    else
        bounded(cas, "%s", line);
    return nis;
}

TEST(psd_with_one_fraction_gives_finite_criteria)
{
    psd p;
    one_fraction(&p, 1.0, 2.0, 100.0);
    CHECK_EQ_INT(exercise_psd("PSD with one fraction 1-2 mm", &p), 0);
    CHECK(psd_cu(&p) >= 1.0);
}

TEST(psd_with_zero_width_range_gives_finite_criteria)
{
    psd p;
    one_fraction(&p, 1.0, 1.0, 100.0);
    CHECK_EQ_INT(exercise_psd("PSD with one zero-width fraction d = 1 mm", &p), 0);
    CHECK_NEAR(psd_cu(&p), 1.0, 1e-12);
    CHECK_NEAR(psd_cc(&p), 1.0, 1e-12);
    CHECK_NEAR(psd_dx(&p, 50), 1.0, 1e-12);
    /* Burenkova's band is empty at h'' = 1: undefined, not "unstable" */
    psd_burenkova_result bu;
    CHECK(psd_burenkova(&p, &bu) == 0);
    CHECK_EQ_INT(bu.verdict, PSD_UNDEFINED);
}

TEST(psd_empty_and_massless_are_reported)
{
    psd p;
    psd_init(&p);
    CHECK(exercise_psd("PSD with no fractions", &p) > 0);
    one_fraction(&p, 1.0, 2.0, 0.0);
    CHECK(exercise_psd("PSD with one fraction of zero mass", &p) > 0);
    CHECK(isnan(psd_dx(&p, 50))); /* documented: D_x of a massless PSD is undefined */
    psd_pm_result pm;
    core_error pe;
    CHECK_EQ_INT(psd_packing_model(&p, NULL, &pm, &pe), CORE_EINVAL);
    /* a zero-mass fraction among others is allowed and harmless */
    psd q;
    one_fraction(&q, 2.0, 4.0, 100.0);
    q.n = 2;
    q.f[1] = q.f[0];
    snprintf(q.f[1].name, sizeof q.f[1].name, "F2");
    q.f[1].d_min = 0.5;
    q.f[1].d_max = 1.0;
    q.f[1].d_rep = 0.5;
    q.f[1].mass = 0.0;
    CHECK_EQ_INT(exercise_psd("PSD with a zero-mass finest fraction", &q), 0);
    core_error e;
    psd out;
    int rc = psd_truncate(&q, 10.0, PSD_CUT_DROP, &out, &e);
    clear_error("truncate below 10 mm (nothing left)", rc, &e);
    rc = psd_first(&q, 0, &out, &e);
    if (rc)
        clear_error("first 0 fractions", rc, &e);
    else
        CHECK(exercise_psd("first 0 fractions", &out) > 0);
    double sz[2] = {1.0, 1.0}, pp[2] = {0.0, 100.0};
    rc = psd_from_curve(&out, sz, pp, 2, &e);
    if (rc)
        clear_error("gradation curve with a zero-width step", rc, &e);
    else
        exercise_psd("gradation curve with a zero-width step", &out);
    double ch;
    rc = psd_ch_exp(1.0, 1.0, 0.5, &ch, &e);
    CHECK_EQ_INT(rc, CORE_EUNDEF);
    clear_error("C_H,Exp with h_ASL == h_SRT", rc, &e);
}

/* ---- 9. degenerate images ---------------------------------------------------- */

/* Label, C_H, fractal dimension of img: each finite or a clear error. */
static void exercise_image(const char *cas, const an_image *img, int expect_regions)
{
    core_error e;
    char line[400];
    int len = 0;
    double sf = an_image_solid_fraction(img);
    CHECK_FINITE(sf);
    CHECK(sf >= 0 && sf <= 1);
    len += snprintf(line, sizeof line, "solid %.3g", sf);
    an_regions rs;
    an_regions_init(&rs);
    for (int conn = 4; conn <= 8; conn += 4) {
        int32_t *lab = malloc(((size_t)img->w * (size_t)img->h + 1) * sizeof *lab);
        int rc = an_label(img, conn, lab, &rs, &e);
        CHECK_MSG(rc == 0, "%s: label: %s", cas, e.msg);
        if (rc == 0 && conn == 8) {
            if (expect_regions >= 0)
                CHECK_EQ_INT(rs.n, expect_regions);
            double area = 0;
            for (size_t i = 0; i < rs.n; i++) {
                const an_region *r = &rs.r[i];
                double maj, min;
                an_region_axes(r, &maj, &min);
                CHECK_FINITE(r->cx);
                CHECK_FINITE(r->cy);
                CHECK_FINITE(an_region_equiv_diameter(r));
                CHECK_FINITE(an_region_orientation(r));
                CHECK_FINITE(an_region_eccentricity(r));
                CHECK_FINITE(maj);
                CHECK_FINITE(min);
                area += r->area;
            }
            CHECK_NEAR(area, sf * img->w * img->h, 1e-6);
            len += snprintf(line + len, sizeof line - (size_t)len, ", %zu regions", rs.n);
        }
        free(lab);
    }
    an_regions_free(&rs);
    for (int mode = 0; mode < 2; mode++) {
        an_ch_options o = AN_CH_OPTIONS_INIT;
        o.mode = (an_ch_mode)mode;
        o.max_div = img->w >= 5 && img->h >= 5 ? 5 : 1;
        an_ch_result res;
        core_error_clear(&e);
        int rc = an_ch_compute(img, &o, &res, &e);
        if (rc == 0) {
            int def = 0;
            for (int j = 0; j < res.ndiv; j++) {
                CHECK_FINITE(res.div[j].ch);
                def += res.div[j].defined;
            }
            len +=
                snprintf(line + len, sizeof line - (size_t)len,
                         ", C_H(%s) j=1: %s %.4g, %d/%d divisions defined", an_ch_mode_name(o.mode),
                         res.div[0].defined ? "" : "undefined", res.div[0].ch, def, res.ndiv);
        } else {
            char c2[160];
            snprintf(c2, sizeof c2, "%s, C_H (%s)", cas, an_ch_mode_name(o.mode));
            clear_error(c2, rc, &e);
        }
    }
    double D = NAN;
    core_error_clear(&e);
    int rc = an_fractal_dimension(img, 0, 0, img->w, img->h, &D, &e);
    if (rc == 0) {
        CHECK_FINITE(D);
        CHECK(D >= 0 && D <= 2.0 + 1e-9);
        len += snprintf(line + len, sizeof line - (size_t)len, ", fractal D %.4g", D);
    } else {
        char c2[160];
        snprintf(c2, sizeof c2, "%s, fractal dimension", cas);
        clear_error(c2, rc, &e);
    }
    bounded(cas, "%s", line);
}

static an_image make(int w, int h, int (*solid)(int x, int y, int w, int h))
{
    an_image img;
    core_error e;
    CHECK(an_image_create(&img, w, h, &e) == 0);
    for (int y = 0; y < h; y++)
        for (int x = 0; x < w; x++)
            img.px[(size_t)y * w + x] = (uint8_t)(solid ? solid(x, y, w, h) : 0);
    return img;
}
static int all(int x, int y, int w, int h)
{
    (void)x, (void)y, (void)w, (void)h;
    return 1;
}
static int dots(int x, int y, int w, int h)
{
    (void)w, (void)h;
    return x % 3 == 1 && y % 3 == 1;
}
static int huge(int x, int y, int w, int h)
{
    double dx = x + 0.5 - 0.5 * w, dy = y + 0.5 - 0.5 * h;
    return dx * dx + dy * dy <= 0.49 * 0.49 * w * h;
}
static int center(int x, int y, int w, int h)
{
    return x == w / 2 && y == h / 2;
}

TEST(images_all_solid_all_void_and_1x1)
{
    an_image img = make(100, 100, all);
    exercise_image("image 100x100 all solid", &img, 1);
    an_image_destroy(&img);
    img = make(100, 100, NULL);
    exercise_image("image 100x100 all void", &img, 0);
    an_image_destroy(&img);
    img = make(1, 1, all);
    exercise_image("image 1x1 solid", &img, 1);
    an_image_destroy(&img);
    img = make(1, 1, NULL);
    exercise_image("image 1x1 void", &img, 0);
    an_image_destroy(&img);
    img = make(1, 200, all);
    exercise_image("image 1x200 all solid", &img, 1);
    an_image_destroy(&img);
    img = make(0, 0, NULL);
    exercise_image("image 0x0", &img, 0);
    an_image_destroy(&img);
}

TEST(images_of_one_pixel_particles_and_one_huge_particle)
{
    an_image img = make(99, 99, dots);
    exercise_image("image 99x99 of 1089 one-pixel particles", &img, 33 * 33);
    an_image_destroy(&img);
    img = make(100, 100, center);
    exercise_image("image 100x100 with a single solid pixel", &img, 1);
    an_image_destroy(&img);
    img = make(400, 400, huge);
    exercise_image("image 400x400 with one huge disc", &img, 1);
    an_image_destroy(&img);
}

TEST(ch_statistics_of_too_few_sections_are_undefined)
{
    core_error e;
    an_ch_stats st;
    double v[2] = {50.0, 0.0};
    int def[2] = {1, 0};
    int rc = an_ch_stats_compute(v, def, 2, &st, &e);
    CHECK_EQ_INT(rc, CORE_EUNDEF);
    clear_error("C_H statistics of one defined section", rc, &e);
    rc = an_ch_stats_compute(v, NULL, 0, &st, &e);
    CHECK_EQ_INT(rc, CORE_EUNDEF);
    clear_error("C_H statistics of no sections", rc, &e);
    double same[3] = {40.0, 40.0, 40.0};
    CHECK(an_ch_stats_compute(same, NULL, 3, &st, &e) == 0);
    CHECK_FINITE(st.cov);
    CHECK_NEAR(st.cov, 0.0, 1e-12);
    bounded("C_H statistics of 3 equal sections", "mean %g, COV %g %%, %s", st.mean, st.cov,
            an_quality_name(st.quality));
    an_gray g = {4, 4, NULL, 255};
    uint16_t px[16] = {0};
    g.px = px;
    double level;
    rc = an_otsu_level(&g, &level, &e);
    CHECK_EQ_INT(rc, CORE_EUNDEF);
    clear_error("Otsu level of a single-valued grey image", rc, &e);
}
