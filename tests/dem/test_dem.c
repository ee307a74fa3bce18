/*
 * test_dem.c - the DEM engine: contact law, time step, contact detection,
 * insertion, walls, observables, determinism and restart, and the
 * verification suite (each group of `suffsim verify` is one test here).
 */
#include "dem.h"
#include "dem_internal.h"
#include "harness.h"

#include <stdlib.h>
#include <string.h>

#ifdef _OPENMP
#include <omp.h>
#endif

static dem_world *world(const dem_options *o, const dem_material *m)
{
    dem_world *w = NULL;
    core_error e;
    dem_options def = DEM_OPTIONS_INIT;
    dem_material md = DEM_MATERIAL_INIT;
    CHECK(dem_world_create(&w, o ? o : &def, &e) == 0);
    CHECK(dem_world_add_material(w, m ? m : &md, NULL, &e) == 0);
    return w;
}

/* ---- time step ----------------------------------------------------------- */

TEST(rayleigh_time_of_smallest_particle_sets_default_dt)
{
    dem_world *w = world(NULL, NULL);
    core_error e;
    double x[3] = {0, 0, 0.1}, y[3] = {0, 0, 0.2};
    CHECK(dem_world_add_particle(w, x, 0.002, 0, 0, NULL, &e) == 0);
    CHECK(dem_world_add_particle(w, y, 0.001, 0, 0, NULL, &e) == 0);
    dem_timestep_info ti;
    CHECK(dem_world_timestep(w, &ti, &e) == 0);
    /* t_R = pi r sqrt(rho/G)/(0.1631 nu + 0.8766), G = E/(2(1+nu)), r = 1 mm */
    double G = 5e6 / 2.6;
    double tr = M_PI * 0.001 * sqrt(2500.0 / G) / (0.1631 * 0.3 + 0.8766);
    CHECK_NEAR(ti.rayleigh, tr, 1e-12 * tr);
    CHECK_NEAR(ti.dt, 0.2 * tr, 1e-12 * tr);
    CHECK(ti.limit >= ti.dt);
    dem_world_destroy(w);
}

TEST(dt_above_safe_limit_is_refused_with_both_numbers)
{
    dem_world *w = world(NULL, NULL);
    core_error e;
    double x[3] = {0, 0, 0.1};
    CHECK(dem_world_add_particle(w, x, 0.002, 0, 0, NULL, &e) == 0);
    dem_timestep_info ti;
    CHECK(dem_world_timestep(w, &ti, &e) == 0);
    CHECK_EQ_INT(dem_world_set_dt(w, 1.5 * ti.limit, &e), CORE_ERANGE);
    char lim[32], dt[32];
    snprintf(lim, sizeof lim, "%.4g", ti.limit);
    snprintf(dt, sizeof dt, "%.4g", 1.5 * ti.limit);
    CHECK_CONTAINS(e.msg, lim);
    CHECK_CONTAINS(e.msg, dt);
    CHECK(dem_world_set_dt(w, 0.9 * ti.limit, &e) == 0);
    CHECK_NEAR(dem_world_get_dt(w), 0.9 * ti.limit, 1e-18);
    dem_world_destroy(w);
}

TEST(unknown_names_and_bad_values_are_rejected)
{
    dem_world *w = NULL;
    core_error e;
    dem_options o = DEM_OPTIONS_INIT;
    o.contact_law = "walton_braun";
    CHECK_EQ_INT(dem_world_create(&w, &o, &e), CORE_EINVAL);
    /* the "known:" list is the registry's */
    CHECK_CONTAINS(e.msg, "(known: hertz");
    for (size_t i = 0; dem_contact_law_name(i); i++)
        CHECK_CONTAINS(e.msg, dem_contact_law_name(i));
    /* the name saved states of earlier builds carry still loads */
    o.contact_law = "hertz_history";
    CHECK_EQ_INT(dem_world_create(&w, &o, &e), CORE_OK);
    dem_world_destroy(w);
    w = world(NULL, NULL);
    dem_wall_spec ws = DEM_WALL_SPEC_INIT;
    ws.type = "sphere";
    CHECK_EQ_INT(dem_world_add_wall(w, &ws, NULL, &e), CORE_EINVAL);
    ws.type = "cylinder";
    ws.radius = -1;
    CHECK_EQ_INT(dem_world_add_wall(w, &ws, NULL, &e), CORE_EINVAL);
    dem_material m = DEM_MATERIAL_INIT;
    m.restitution = 0.0;
    CHECK_EQ_INT(dem_world_add_material(w, &m, NULL, &e), CORE_EINVAL);
    double x[3] = {0, 0, 0};
    CHECK_EQ_INT(dem_world_add_particle(w, x, -1.0, 0, 0, NULL, &e), CORE_EINVAL);
    CHECK_EQ_INT(dem_world_add_particle(w, x, 1e-3, 3, 0, NULL, &e), CORE_EINVAL);
    dem_world_destroy(w);
}

/* ---- contact law --------------------------------------------------------- */

TEST(hertz_normal_force_of_a_static_overlap)
{
    dem_options o = DEM_OPTIONS_INIT;
    o.gravity[2] = 0;
    dem_world *w = world(&o, NULL);
    core_error e;
    const double r = 0.002, delta = 1e-5;
    double a[3] = {0, 0, r - 0.5 * delta}, b[3] = {0, 0, -r + 0.5 * delta};
    CHECK(dem_world_add_particle(w, a, r, 0, 0, NULL, &e) == 0);
    CHECK(dem_world_add_particle(w, b, r, 0, 0, NULL, &e) == 0);
    CHECK(dem_world_step(w, 0, &e) == 0);
    dem_particles p;
    dem_world_get_particles(w, &p);
    /* F = 4/3 Y* sqrt(R* d) d, Y* = E / (2 (1 - nu^2)), R* = r/2 */
    double Y = 5e6 / (2 * (1 - 0.09));
    double F = (4.0 / 3.0) * Y * sqrt(0.5 * r * delta) * delta;
    size_t top = p.x[0][2] > 0 ? 0 : 1;
    CHECK_NEAR(p.force[top][2], F, 1e-9 * F);
    CHECK_NEAR(p.force[1 - top][2], -F, 1e-9 * F);
    dem_world_destroy(w);
}

TEST(coulomb_limit_caps_tangential_force_when_sliding)
{
    dem_options o = DEM_OPTIONS_INIT;
    o.gravity[2] = -9.81;
    o.energy_check = 0;
    dem_material m = DEM_MATERIAL_INIT;
    m.friction = 0.2;
    dem_world *w = world(&o, &m);
    core_error e;
    dem_wall_spec fl = DEM_WALL_SPEC_INIT;
    CHECK(dem_world_add_wall(w, &fl, NULL, &e) == 0);
    double x[3] = {0, 0, 0.002 - 1e-6}, v[3] = {1.0, 0, 0};
    uint64_t id;
    CHECK(dem_world_add_particle(w, x, 0.002, 0, 0, &id, &e) == 0);
    CHECK(dem_world_step(w, 200, &e) == 0);
    CHECK(dem_world_set_velocity(w, id, v, NULL, &e) == 0);
    CHECK(dem_world_step(w, 5, &e) == 0);
    double f[3];
    CHECK(dem_world_get_wall(w, 0, f, NULL, &e) == 0);
    /* the wall feels mu * F_n backwards-to-forwards: |F_x| = mu |F_z| */
    CHECK_NEAR(fabs(f[0]), 0.2 * fabs(f[2]), 1e-9 * fabs(f[2]));
    dem_world_destroy(w);
}

/* ---- contact detection --------------------------------------------------- */

static void brute_force_check(dem_world *w)
{
    /* every pair within r_i + r_j + skin is in the list exactly once */
    size_t n = w->n, expect = 0;
    for (size_t i = 0; i < n; i++)
        for (size_t j = i + 1; j < n; j++) {
            double d[3] = {w->x[i][0] - w->x[j][0], w->x[i][1] - w->x[j][1],
                           w->x[i][2] - w->x[j][2]};
            dem_min_image(w, d);
            double cut = w->r[i] + w->r[j] + w->skin;
            if (dem_dot(d, d) < cut * cut) {
                expect++;
                int found = 0;
                for (size_t p = w->row[i]; p < w->row[i + 1]; p++)
                    found += (size_t)w->pj[p] == j;
                for (size_t p = w->row[j]; p < w->row[j + 1]; p++)
                    found += (size_t)w->pj[p] == i;
                CHECK_MSG(found == 1, "pair %zu-%zu found %d times", i, j, found);
            }
        }
    CHECK_EQ_INT(w->npairs, expect);
}

static void random_spheres(dem_world *w, size_t n, double rmin, double rmax, double L,
                           uint64_t seed)
{
    core_rng rng;
    core_error e;
    core_rng_init(&rng, seed, 1);
    for (size_t i = 0; i < n; i++) {
        /* log-uniform radii: every level of the grid populated */
        double r = rmin * pow(rmax / rmin, core_rng_uniform(&rng));
        if (i < 3)
            r = rmax;
        double x[3] = {core_rng_range(&rng, 0, L), core_rng_range(&rng, 0, L),
                       core_rng_range(&rng, 0, L)};
        CHECK(dem_world_add_particle(w, x, r, 0, 0, NULL, &e) == 0);
    }
}

TEST(multilevel_grid_finds_every_pair_size_ratio_100)
{
    dem_options o = DEM_OPTIONS_INIT;
    o.gravity[2] = 0;
    o.energy_check = 0;
    o.overlap_limit = 1.0;
    dem_world *w = world(&o, NULL);
    core_error e;
    random_spheres(w, 3000, 0.0001, 0.01, 0.05, 11);
    w->skin = 0.0001;
    CHECK(dem_neighbours_build(w, &e) == 0);
    CHECK(w->grid.nlevels >= 6);
    brute_force_check(w);
    dem_world_destroy(w);
}

TEST(multilevel_grid_finds_pairs_across_periodic_boundaries)
{
    dem_options o = DEM_OPTIONS_INIT;
    o.gravity[2] = 0;
    o.energy_check = 0;
    o.overlap_limit = 1.0;
    for (int k = 0; k < 3; k++) {
        o.periodic[k] = 1;
        o.box_hi[k] = 0.05;
    }
    dem_world *w = world(&o, NULL);
    core_error e;
    random_spheres(w, 2000, 0.0005, 0.005, 0.05, 12);
    w->skin = 0.0005;
    CHECK(dem_neighbours_build(w, &e) == 0);
    brute_force_check(w);
    dem_world_destroy(w);
}

TEST(periodic_contact_across_the_boundary_pushes_apart)
{
    dem_options o = DEM_OPTIONS_INIT;
    o.gravity[2] = 0;
    o.periodic[0] = 1;
    o.box_hi[0] = 0.05;
    dem_world *w = world(&o, NULL);
    core_error e;
    double a[3] = {0.0005, 0, 0}, b[3] = {0.0495 - 0.0025, 0, 0};
    CHECK(dem_world_add_particle(w, a, 0.002, 0, 0, NULL, &e) == 0);
    CHECK(dem_world_add_particle(w, b, 0.002, 0, 0, NULL, &e) == 0);
    CHECK(dem_world_step(w, 0, &e) == 0);
    dem_particles p;
    dem_world_get_particles(w, &p);
    size_t ia = p.id[0] == 0 ? 0 : 1;
    CHECK(p.force[ia][0] > 0); /* a is pushed in +x, away from b's image */
    CHECK(p.force[1 - ia][0] < 0);
    dem_world_destroy(w);
}

/* ---- insertion ----------------------------------------------------------- */

TEST(insertion_places_without_overlap_inside_the_cylinder_largest_first)
{
    dem_world *w = world(NULL, NULL);
    core_error e;
    dem_wall_spec cy = DEM_WALL_SPEC_INIT, fl = DEM_WALL_SPEC_INIT;
    cy.type = "cylinder";
    cy.radius = 0.03;
    CHECK(dem_world_add_wall(w, &fl, NULL, &e) == 0);
    CHECK(dem_world_add_wall(w, &cy, NULL, &e) == 0);
    size_t n = 2000;
    double *r = malloc(n * sizeof *r);
    for (size_t i = 0; i < n; i++)
        r[i] = i % 10 == 0 ? 0.004 : 0.0008;
    dem_insert_spec ins = {DEM_REGION_CYLINDER, {0, 0, 0.0}, {0, 0, 0.08}, {0, 0}, 0.029, 5, 1, 0};
    size_t placed;
    CHECK(dem_world_insert(w, &ins, n, r, NULL, NULL, &placed, &e) == 0);
    CHECK_EQ_INT(placed, n);
    dem_particles p;
    dem_world_get_particles(w, &p);
    /* largest first: the first 200 ids are the big ones */
    for (size_t i = 0; i < p.n; i++) {
        CHECK(p.id[i] < 200 ? p.radius[i] == 0.004 : p.radius[i] == 0.0008);
        double rho = sqrt(p.x[i][0] * p.x[i][0] + p.x[i][1] * p.x[i][1]);
        CHECK(rho + p.radius[i] <= 0.029 + 1e-12);
        CHECK(p.x[i][2] - p.radius[i] >= -1e-12 && p.x[i][2] + p.radius[i] <= 0.08 + 1e-12);
        for (size_t j = i + 1; j < p.n; j++) {
            double d[3] = {p.x[i][0] - p.x[j][0], p.x[i][1] - p.x[j][1], p.x[i][2] - p.x[j][2]};
            CHECK(dem_dot(d, d) >= (p.radius[i] + p.radius[j]) * (p.radius[i] + p.radius[j]));
        }
    }
    /* same seed, same placement */
    dem_world *w2 = world(NULL, NULL);
    CHECK(dem_world_add_wall(w2, &fl, NULL, &e) == 0);
    CHECK(dem_world_add_wall(w2, &cy, NULL, &e) == 0);
    CHECK(dem_world_insert(w2, &ins, n, r, NULL, NULL, NULL, &e) == 0);
    char h1[65], h2[65];
    dem_world_state_hash(w, h1);
    dem_world_state_hash(w2, h2);
    CHECK_STR(h1, h2);
    free(r);
    dem_world_destroy(w);
    dem_world_destroy(w2);
}

TEST(insertion_reports_a_full_region)
{
    dem_world *w = world(NULL, NULL);
    core_error e;
    double r[200];
    for (int i = 0; i < 200; i++)
        r[i] = 0.002;
    dem_insert_spec ins = {DEM_REGION_BOX, {0, 0, 0}, {0.01, 0.01, 0.01}, {0, 0}, 0, 1, 1, 200};
    size_t placed;
    CHECK_EQ_INT(dem_world_insert(w, &ins, 200, r, NULL, NULL, &placed, &e), CORE_EFAIL);
    CHECK(placed < 200);
    CHECK_CONTAINS(e.msg, "too full");
    dem_particles p;
    dem_world_get_particles(w, &p);
    CHECK_EQ_INT(p.n, 0); /* all or nothing */
    dem_world_destroy(w);
}

/* ---- walls --------------------------------------------------------------- */

/* A disc plate is a thin plate, touched from both sides (LIGGGHTS's mesh
 * plates are): a grain that lands on the back of a compaction plate rests
 * there.  One-sided, the grain above had an overlap of its whole height
 * above the plate and the run stopped on the overlap guard. */
TEST(a_disc_plate_holds_a_grain_that_lands_on_its_back)
{
    dem_world *w = world(NULL, NULL);
    core_error e;
    dem_wall_spec fl = DEM_WALL_SPEC_INIT, pl = DEM_WALL_SPEC_INIT;
    pl.point[2] = 0.02;
    pl.normal[2] = -1; /* into the bed below it */
    pl.radius = 0.01;
    CHECK(dem_world_add_wall(w, &fl, NULL, &e) == 0);
    CHECK(dem_world_add_wall(w, &pl, NULL, &e) == 0);
    double above[3] = {0.002, 0, 0.025}, below[3] = {-0.002, 0, 0.01};
    CHECK(dem_world_add_particle(w, above, 0.001, 0, 0, NULL, &e) == 0);
    CHECK(dem_world_add_particle(w, below, 0.001, 0, 0, NULL, &e) == 0);
    int rc = CORE_OK;
    while (rc == CORE_OK && dem_world_get_time(w) < 0.5)
        rc = dem_world_step(w, 1000, &e);
    CHECK_EQ_INT(rc, CORE_OK);
    dem_particles p;
    dem_world_get_particles(w, &p);
    for (size_t i = 0; i < p.n; i++) {
        double want = p.x[i][0] > 0 ? 0.021 : 0.001; /* on the plate's back; on the floor */
        CHECK_NEAR(p.x[i][2], want, 2e-5);
        CHECK(fabs(p.v[i][2]) < 1e-3);
    }
    dem_world_destroy(w);
}

TEST(servo_plate_holds_its_target_force)
{
    dem_options o = DEM_OPTIONS_INIT;
    o.energy_check = 0;
    dem_world *w = world(&o, NULL);
    core_error e;
    dem_wall_spec fl = DEM_WALL_SPEC_INIT, cy = DEM_WALL_SPEC_INIT, pl = DEM_WALL_SPEC_INIT;
    cy.type = "cylinder";
    cy.radius = 0.01;
    pl.point[2] = 0.03;
    pl.normal[2] = -1;
    pl.radius = 0.01;
    pl.motion = DEM_WALL_SERVO;
    pl.target_force = 0.5;
    pl.servo_gain = 0.2;
    pl.servo_vmax = 0.05;
    int plate;
    CHECK(dem_world_add_wall(w, &fl, NULL, &e) == 0);
    CHECK(dem_world_add_wall(w, &cy, NULL, &e) == 0);
    CHECK(dem_world_add_wall(w, &pl, &plate, &e) == 0);
    double r[60];
    for (int i = 0; i < 60; i++)
        r[i] = 0.0015;
    dem_insert_spec ins = {DEM_REGION_CYLINDER, {0, 0, 0}, {0, 0, 0.029}, {0, 0}, 0.0099, 3, 3, 0};
    CHECK(dem_world_insert(w, &ins, 60, r, NULL, NULL, NULL, &e) == 0);
    CHECK(dem_world_step(w, 40000, &e) == 0);
    double f[3], z;
    double mean = 0;
    for (int s = 0; s < 100; s++) {
        CHECK(dem_world_step(w, 10, &e) == 0);
        CHECK(dem_world_get_wall(w, plate, f, &z, &e) == 0);
        mean += -(-f[2]) / 100; /* plate normal is -z: compressive force is +F_z */
    }
    CHECK_NEAR(mean, 0.5, 0.02);
    CHECK(-z < 0.03); /* position along its normal -z: it moved down */
    dem_world_destroy(w);
}

/* A plate on 49 grains with a gain that suits one contact: the damping of
 * all 49 answers the plate's speed within the step, and a fixed gain made
 * the speed flip between +vmax and -vmax every step, the plate standing
 * still with a force far from its target (the 7 x D_max SFT of PSD2 stalled
 * at 916 Pa for 200 Pa).  The engine caps the gain by the contacts'
 * damping and stiffness, so the force settles on the target. */
TEST(servo_plate_on_many_grains_settles_on_its_target)
{
    dem_options o = DEM_OPTIONS_INIT;
    o.energy_check = 0;
    dem_world *w = world(&o, NULL);
    core_error e;
    dem_wall_spec fl = DEM_WALL_SPEC_INIT, pl = DEM_WALL_SPEC_INIT;
    pl.point[2] = 0.0102;
    pl.normal[2] = -1;
    pl.radius = 0.05;
    pl.motion = DEM_WALL_SERVO;
    pl.target_force = 1.0;
    pl.servo_gain = 1.0;
    pl.servo_vmax = 0.05;
    int plate;
    CHECK(dem_world_add_wall(w, &fl, NULL, &e) == 0);
    CHECK(dem_world_add_wall(w, &pl, &plate, &e) == 0);
    for (int i = 0; i < 7; i++)
        for (int j = 0; j < 7; j++) {
            double x[3] = {-0.03 + 0.01001 * i, -0.03 + 0.01001 * j, 0.005};
            CHECK(dem_world_add_particle(w, x, 0.005, 0, 0, NULL, &e) == 0);
        }
    CHECK(dem_world_step(w, 20000, &e) == 0);
    double f[3], lo = 1e30, hi = -1e30, mean = 0;
    for (int s = 0; s < 200; s++) {
        CHECK(dem_world_step(w, 1, &e) == 0);
        CHECK(dem_world_get_wall(w, plate, f, NULL, &e) == 0);
        lo = fmin(lo, f[2]);
        hi = fmax(hi, f[2]);
        mean += f[2] / 200;
    }
    CHECK_NEAR(mean, 1.0, 0.02);
    CHECK(hi - lo < 0.05);
    dem_world_destroy(w);
}

/* The no_rotation knob: an oblique impact on the floor spins the sphere up
 * through friction; without rotation the spin stays exactly zero, the
 * friction then only brakes the sliding, and more of the tangential speed
 * is lost (a rolling sphere keeps 5/7 of it). */
TEST(without_rotation_an_oblique_impact_leaves_the_spin_zero)
{
    double vt[2], spin[2];
    for (int nr = 0; nr < 2; nr++) {
        dem_options o = DEM_OPTIONS_INIT;
        o.energy_check = 0;
        o.no_rotation = nr;
        o.gravity[2] = 0.0;
        dem_material m = DEM_MATERIAL_INIT;
        m.friction = 0.5;
        dem_world *w = world(&o, &m);
        core_error e;
        dem_wall_spec fl = DEM_WALL_SPEC_INIT;
        CHECK(dem_world_add_wall(w, &fl, NULL, &e) == 0);
        double x[3] = {0, 0, 0.0051}, v[3] = {1.0, 0, -0.5}, om[3] = {0, 3, 0};
        uint64_t id;
        CHECK(dem_world_add_particle(w, x, 0.005, 0, 0, &id, &e) == 0);
        CHECK(dem_world_set_velocity(w, id, v, nr ? om : NULL, &e) ==
              0); /* ignored without rotation */
        CHECK(dem_world_step(w, 2000, &e) == 0);
        dem_particles p;
        dem_world_get_particles(w, &p);
        vt[nr] = p.v[0][0];
        spin[nr] = p.omega[0][1];
        CHECK(p.v[0][2] > 0); /* it rebounded */
        dem_energy en;
        dem_world_get_energy(w, &en);
        if (nr)
            CHECK(en.kinetic_rot == 0.0);
        dem_world_destroy(w);
    }
    CHECK(fabs(spin[0]) > 1.0); /* rolling: omega ~ v_t / r */
    CHECK(spin[1] == 0.0);
    CHECK(vt[1] < vt[0]); /* sliding loses more of v_t */
    CHECK(vt[1] > 0.0);
}

/* ---- observables --------------------------------------------------------- */

TEST(solid_fraction_profile_integrates_to_the_solid_volume)
{
    dem_world *w = world(NULL, NULL);
    core_error e;
    double x[3] = {0, 0, 0.0123}, y[3] = {0.01, 0, 0.0051};
    CHECK(dem_world_add_particle(w, x, 0.003, 0, 0, NULL, &e) == 0);
    CHECK(dem_world_add_particle(w, y, 0.002, 0, 0, NULL, &e) == 0);
    double prof[40], sum = 0;
    dem_world_solid_fraction_profile(w, 0.0, 0.001, 40, 1e-4, prof);
    for (int b = 0; b < 40; b++)
        sum += prof[b] * 1e-4 * 0.001;
    CHECK_NEAR(sum, dem_world_solid_volume(w), 1e-15);
    CHECK_NEAR(dem_world_bed_height(w, 0, 0, 0.02, 0.005), 0.5 * (0.0153 + 0.0071), 1e-12);
    dem_world_destroy(w);
}

TEST(contact_stress_of_a_compressed_pair)
{
    dem_options o = DEM_OPTIONS_INIT;
    o.gravity[2] = 0;
    for (int k = 0; k < 3; k++) {
        o.periodic[k] = 1;
        o.box_hi[k] = 0.02;
    }
    dem_world *w = world(&o, NULL);
    core_error e;
    double a[3] = {0.01, 0.01, 0.01 + 0.002 - 5e-6}, b[3] = {0.01, 0.01, 0.01 - 0.002 + 5e-6};
    CHECK(dem_world_add_particle(w, a, 0.002, 0, 0, NULL, &e) == 0);
    CHECK(dem_world_add_particle(w, b, 0.002, 0, 0, NULL, &e) == 0);
    CHECK(dem_world_step(w, 0, &e) == 0);
    double s[9];
    dem_world_get_stress(w, 0, s);
    dem_particles p;
    dem_world_get_particles(w, &p);
    double F = fabs(p.force[0][2]), l = 0.004 - 1e-5;
    CHECK_NEAR(s[8], F * l / 8e-6, 1e-9 * F * l / 8e-6);
    CHECK_NEAR(s[0], 0.0, 1e-12);
    dem_contact_stats cs;
    dem_world_get_contact_stats(w, &cs);
    CHECK_EQ_INT(cs.contacts, 1);
    CHECK_NEAR(cs.coordination, 1.0, 1e-12);
    int c[2], nb[2];
    CHECK(dem_world_count_neighbours(w, 0.0005, c, nb, &e) == 0);
    CHECK_EQ_INT(c[0], 1);
    CHECK_EQ_INT(nb[1], 1);
    CHECK_EQ_INT(dem_world_count_neighbours(w, 1.0, NULL, nb, &e), CORE_ERANGE);
    dem_world_destroy(w);
}

/* ---- determinism --------------------------------------------------------- */

/* A pour big enough (> DEM_PAR_MIN particles) for the loops to go parallel,
 * with rolling friction mu_r. */
static dem_world *pour_world_mu(int threads, double mu_r)
{
    dem_options o = DEM_OPTIONS_INIT;
    o.threads = threads;
    o.periodic[0] = o.periodic[1] = 1;
    o.box_hi[0] = o.box_hi[1] = 0.06;
    dem_material m = DEM_MATERIAL_INIT;
    m.rolling_friction = mu_r;
    dem_world *w = world(&o, &m);
    core_error e;
    dem_wall_spec fl = DEM_WALL_SPEC_INIT;
    CHECK(dem_world_add_wall(w, &fl, NULL, &e) == 0);
    size_t n = 3000;
    double *r = malloc(n * sizeof *r);
    core_rng rng;
    core_rng_init(&rng, 99, 1);
    for (size_t i = 0; i < n; i++)
        r[i] = core_rng_range(&rng, 0.001, 0.002);
    dem_insert_spec ins = {DEM_REGION_BOX, {0, 0, 0}, {0.06, 0.06, 0.04}, {0, 0}, 0, 7, 2, 0};
    CHECK(dem_world_insert(w, &ins, n, r, NULL, NULL, NULL, &e) == 0);
    free(r);
    return w;
}

static dem_world *pour_world(int threads)
{
    return pour_world_mu(threads, 0.05);
}

/* Step both worlds the same number of steps; their states must be the same
 * bits. */
static void step_both_same_bits(dem_world *a, dem_world *b, uint64_t steps)
{
    core_error e;
    char h1[65], h2[65];
    CHECK(dem_world_step(a, steps, &e) == 0);
    CHECK(dem_world_step(b, steps, &e) == 0);
    dem_world_state_hash(a, h1);
    dem_world_state_hash(b, h2);
    CHECK_STR(h1, h2);
}

/* Two and three threads cut the pair list into ranges: most particles are
 * summed in their range's loop, those shared between ranges after it; both
 * ways must give the one-thread bits. */
TEST(one_two_and_three_threads_are_bit_identical)
{
    core_error e;
    char h1[65], h2[65], h3[65], h4[65];
    dem_world *a = pour_world(1), *b = pour_world(2), *c = pour_world(2), *d = pour_world(3);
    CHECK(dem_world_step(a, 2000, &e) == 0);
    CHECK(dem_world_step(b, 2000, &e) == 0);
    CHECK(dem_world_step(c, 2000, &e) == 0);
    CHECK(dem_world_step(d, 2000, &e) == 0);
    dem_world_state_hash(a, h1);
    dem_world_state_hash(b, h2);
    dem_world_state_hash(c, h3);
    dem_world_state_hash(d, h4);
    CHECK_STR(h1, h2);
    CHECK_STR(h2, h3);
    CHECK_STR(h1, h4);
    dem_contact_stats cs;
    dem_world_get_contact_stats(a, &cs);
    CHECK(cs.contacts > 500); /* the bed is landing: contacts and history matter */
    /* both ways were taken: some particles shared between the ranges, most not */
    CHECK(b->merge_nt == 2 && d->merge_nt == 3);
    CHECK(b->nshared > 0 && b->nshared < b->n / 4);
    CHECK(d->nshared > b->nshared && d->nshared < d->n / 2);
    dem_world_destroy(a);
    dem_world_destroy(b);
    dem_world_destroy(c);
    dem_world_destroy(d);
}

TEST(restart_from_saved_state_continues_bit_for_bit)
{
    core_error e;
    dem_world *a = pour_world(2);
    CHECK(dem_world_step(a, 1200, &e) == 0);
    void *buf;
    size_t len;
    CHECK(dem_world_save(a, &buf, &len, &e) == 0);
    dem_world *b = NULL;
    CHECK(dem_world_load(&b, buf, len, &e) == 0);
    step_both_same_bits(a, b, 500);
    CHECK_EQ_INT(dem_world_get_step(b), 1700);
    /* a corrupt buffer is refused, naming what is wrong */
    dem_world *c = NULL;
    CHECK_EQ_INT(dem_world_load(&c, buf, len / 2, &e), CORE_EINVAL);
    CHECK_CONTAINS(e.msg, "truncated");
    for (size_t cut = 1; cut < len; cut += len / 97 + 1) {
        CHECK_EQ_INT(dem_world_load(&c, buf, cut, &e), CORE_EINVAL);
        CHECK(c == NULL);
    }
    unsigned char *bad = core_malloc(len);
    memcpy(bad, buf, len);
    bad[8] = 1; /* another format version */
    CHECK_EQ_INT(dem_world_load(&c, bad, len, &e), CORE_EINVAL);
    CHECK_CONTAINS(e.msg, "format version 1");
    memcpy(bad, buf, len);
    /* the first record's element size, as another build's struct would have */
    size_t at = 16 + 2 + 5;
    uint32_t elem;
    memcpy(&elem, bad + at, 4);
    elem += 8;
    memcpy(bad + at, &elem, 4);
    CHECK_EQ_INT(dem_world_load(&c, bad, len, &e), CORE_EINVAL);
    CHECK_CONTAINS(e.msg, "another build");
    core_free(bad);
    core_free(buf);
    dem_world_destroy(a);
    dem_world_destroy(b);
}

/* Without rolling friction the rolling histories and torques are not held
 * (48 B per pair): one and two threads, and a save and load, still give the
 * same bits, and the saved state is smaller by what is not held. */
TEST(without_rolling_friction_no_rolling_arrays_and_the_same_bits)
{
    core_error e;
    dem_world *a = pour_world_mu(1, 0.0), *b = pour_world_mu(2, 0.0);
    dem_world *ra = pour_world_mu(2, 0.05);
    step_both_same_bits(a, b, 1200);
    CHECK(dem_world_step(ra, 1200, &e) == 0);
    void *buf, *rbuf;
    size_t len, rlen;
    CHECK(dem_world_save(b, &buf, &len, &e) == 0);
    CHECK(dem_world_save(ra, &rbuf, &rlen, &e) == 0);
    dem_contact_stats cs, rcs;
    dem_world_get_contact_stats(b, &cs);
    dem_world_get_contact_stats(ra, &rcs);
    CHECK(cs.contacts > 500 && cs.pairs >= cs.contacts);
    /* a pair saves 65 B (ids 4 + 4, history 24, force 24 + 8, flag 1), and
     * with rolling friction 24 B more (its rolling history), as a particle
     * and wall slot does (3000 particles, 1 wall each) */
    CHECK_EQ_INT((long long)rlen - (long long)len,
                 89LL * (long long)rcs.pairs - 65LL * (long long)cs.pairs + 24LL * 3000);
    dem_world *c = NULL;
    CHECK(dem_world_load(&c, buf, len, &e) == 0);
    step_both_same_bits(b, c, 500);
    core_free(buf);
    core_free(rbuf);
    dem_world_destroy(a);
    dem_world_destroy(b);
    dem_world_destroy(c);
    dem_world_destroy(ra);
}

/* Rolling friction switched on after the grains are in: the arrays it needs
 * come in then, zeroed, and the run is the one that had it from the start. */
TEST(rolling_friction_switched_on_late_gives_the_same_bits)
{
    core_error e;
    dem_world *a = pour_world_mu(2, 0.05), *b = pour_world_mu(2, 0.0);
    dem_material m = DEM_MATERIAL_INIT;
    CHECK(dem_world_set_pair(b, 0, 0, m.restitution, m.friction, 0.05, &e) == 0);
    step_both_same_bits(a, b, 1500);
    /* and off again, mid-run: no rolling torque, no crash (ASan, valgrind) */
    CHECK(dem_world_set_pair(b, 0, 0, m.restitution, m.friction, 0.0, &e) == 0);
    CHECK(dem_world_step(b, 200, &e) == 0);
    dem_world_destroy(a);
    dem_world_destroy(b);
}

/* The grid's cell keys hold the coordinates modulo 2^9 (x, y) and 2^10 (z):
 * cells that far apart share a list.  That must cost only candidates: in a
 * periodic axis of 513, 514 (where the wrap-around window would hold two
 * cells of one key) and 600 cells, and along 1100 cells of an open axis,
 * the list is every pair within the cut-off, once. */
TEST(grid_keys_alias_far_cells_but_never_miss_or_double_a_pair)
{
    const double r = 0.001, cell = 3 * r; /* skin r: enlarged radius 1.5 r */
    const double counts[] = {513.5, 514.5, 600.5, 0.0};
    for (int c = 0; counts[c] > 0.0; c++) {
        dem_options o = DEM_OPTIONS_INIT;
        o.gravity[2] = 0.0;
        o.periodic[0] = 1;
        o.box_hi[0] = counts[c] * cell;
        dem_world *w = world(&o, NULL);
        core_error e;
        const double L = o.box_hi[0];
        /* a chain of touching grains across the wrap */
        for (int k = 0; k < 40; k++) {
            double x[3] = {fmod(L - 20 * 1.9 * r + k * 1.9 * r, L), 0.0, 0.0};
            CHECK(dem_world_add_particle(w, x, r, 0, 0, NULL, &e) == 0);
        }
        /* grains 512 cells apart along x (one key), and 1024 along z */
        for (int k = 0; k < 5; k++) {
            double a[3] = {(37 + 60 * k) * cell + 0.5 * r, 0.05, 0.0};
            double b[3] = {a[0] + 512 * cell, 0.05, 0.0};
            double t[3] = {a[0], 0.05 + 1.9 * r, 0.0};
            double z[3] = {a[0], 0.05, 1024 * cell};
            double z2[3] = {a[0] + 1.9 * r, 0.05, 1024 * cell};
            CHECK(dem_world_add_particle(w, a, r, 0, 0, NULL, &e) == 0);
            CHECK(dem_world_add_particle(w, b, r, 0, 0, NULL, &e) == 0);
            CHECK(dem_world_add_particle(w, t, r, 0, 0, NULL, &e) == 0);
            CHECK(dem_world_add_particle(w, z, r, 0, 0, NULL, &e) == 0);
            CHECK(dem_world_add_particle(w, z2, r, 0, 0, NULL, &e) == 0);
        }
        CHECK(dem_world_step(w, 1, &e) == 0);
        CHECK(dem_neighbours_build(w, &e) == 0);
        /* periodic worlds have one skin: brute_force_check's w->skin */
        brute_force_check(w);
        CHECK_EQ_INT((long long)w->npairs, 39 + 5 + 5);
        dem_world_destroy(w);
    }
}

/* What a one-thread world without walls or rolling friction holds: no wall
 * history, no threaded-merge index, no thread buffer; and a second thread
 * brings the merge index in and gives the same bits. */
TEST(a_one_thread_world_without_walls_holds_no_merge_index_or_wall_history)
{
    dem_options o = DEM_OPTIONS_INIT;
    o.gravity[2] = 0.0;
    o.threads = 1;
    for (int k = 0; k < 3; k++) {
        o.periodic[k] = 1;
        o.box_hi[k] = 0.035;
    }
    dem_world *a = world(&o, NULL), *b = NULL;
    core_error e;
    double rr[5000];
    for (int i = 0; i < 5000; i++)
        rr[i] = 0.0006 + 0.0004 * (double)(i % 7) / 6.0;
    dem_insert_spec ins = {DEM_REGION_BOX, {0, 0, 0}, {0.035, 0.035, 0.035}, {0, 0}, 0, 7, 2,
                           100000};
    CHECK(dem_world_insert(a, &ins, 5000, rr, NULL, NULL, NULL, &e) == 0);
    for (uint64_t id = 0; id < 5000; id++) {
        double v[3] = {0.1 * (double)(id % 3) - 0.1, 0.05, -0.05 * (double)(id % 2)};
        CHECK(dem_world_set_velocity(a, id, v, NULL, &e) == 0);
    }
    CHECK(dem_world_step(a, 300, &e) == 0);
    CHECK_EQ_INT(a->wstride, 0);
    CHECK(a->shared == NULL && a->srev == NULL && !a->merge_valid);
    for (int t = 0; t < DEM_MAX_THREADS; t++)
        CHECK(a->grid.tbuf[t] == NULL);
    void *buf;
    size_t len;
    CHECK(dem_world_save(a, &buf, &len, &e) == 0);
    CHECK(dem_world_load(&b, buf, len, &e) == 0);
    core_free(buf);
    dem_world_set_threads(b, 2);
    step_both_same_bits(a, b, 300);
    CHECK(a->shared == NULL);
    CHECK(b->shared != NULL && b->merge_valid);
    /* the first thread's partners go straight into the list */
    CHECK(b->grid.tbuf[0] == NULL && b->grid.tbuf[1] != NULL);
    dem_contact_stats cs;
    dem_world_get_contact_stats(a, &cs);
    CHECK(cs.contacts > 20); /* a gas at solid fraction 0.25: the histories matter */
    dem_world_destroy(a);
    dem_world_destroy(b);
}

TEST(instability_stops_with_step_particle_and_dt)
{
    dem_options o = DEM_OPTIONS_INIT;
    o.allow_unsafe_dt = 1;
    dem_world *w = world(&o, NULL);
    core_error e;
    dem_wall_spec fl = DEM_WALL_SPEC_INIT;
    CHECK(dem_world_add_wall(w, &fl, NULL, &e) == 0);
    double x[3] = {0, 0, 0.0021}, v[3] = {0, 0, -2.0};
    CHECK(dem_world_add_particle(w, x, 0.002, 0, 0, NULL, &e) == 0);
    CHECK(dem_world_set_velocity(w, 0, v, NULL, &e) == 0);
    dem_timestep_info ti;
    CHECK(dem_world_timestep(w, &ti, &e) == 0);
    CHECK(dem_world_set_dt(w, 20 * ti.limit, &e) == 0);
    int rc = dem_world_step(w, 1000, &e);
    CHECK_EQ_INT(rc, CORE_EFAIL);
    CHECK_CONTAINS(e.msg, "unstable: at step");
    CHECK_CONTAINS(e.msg, "particle");
    CHECK_CONTAINS(e.msg, "dt =");
    dem_world_destroy(w);
}

/* ---- the linear spring-dashpot ("hooke") ---------------------------------- */

/* Its elastic energy is its springs' (1/2 k_n d^2, not Hertz's d^(5/2)): an
 * elastic, frictionless head-on impact at 1 m/s keeps kinetic + elastic
 * energy through the contact (Hertz's formula would be 29 % short there). */
TEST(hooke_elastic_impact_keeps_kinetic_plus_spring_energy)
{
    dem_options o = DEM_OPTIONS_INIT;
    o.contact_law = "hooke";
    o.gravity[2] = 0.0;
    o.dt_fraction = 0.01;
    dem_material m = DEM_MATERIAL_INIT;
    m.restitution = 1.0;
    m.friction = 0.0;
    dem_world *w = world(&o, &m);
    core_error e;
    const double r = 0.002;
    double x0[3] = {0, 0, r + 1e-5}, x1[3] = {0, 0, -r - 1e-5};
    double va[3] = {0, 0, -0.5}, vb[3] = {0, 0, 0.5};
    CHECK(dem_world_add_particle(w, x0, r, 0, 0, NULL, &e) == 0);
    CHECK(dem_world_add_particle(w, x1, r, 0, 0, NULL, &e) == 0);
    CHECK(dem_world_set_velocity(w, 0, va, NULL, &e) == 0);
    CHECK(dem_world_set_velocity(w, 1, vb, NULL, &e) == 0);
    dem_energy en;
    dem_world_get_energy(w, &en);
    const double e0 = en.kinetic_trans;
    double dev = 0.0, el_max = 0.0;
    for (int s = 0; s < 400; s++) {
        CHECK(dem_world_step(w, 1, &e) == 0);
        dem_world_get_energy(w, &en);
        double tot = en.kinetic_trans + en.kinetic_rot + en.elastic;
        if (fabs(tot - e0) > dev)
            dev = fabs(tot - e0);
        if (en.elastic > el_max)
            el_max = en.elastic;
    }
    CHECK(el_max > 0.9 * e0); /* the contact took (almost) all of it */
    CHECK_MSG(dev < 2e-3 * e0, "energy deviates by %g of %g J", dev, e0);
    dem_world_destroy(w);
}

TEST(the_registry_lists_hertz_first_and_hooke)
{
    CHECK_STR(dem_contact_law_name(0), "hertz");
    int hooke = 0;
    for (size_t i = 0; dem_contact_law_name(i); i++)
        hooke += strcmp(dem_contact_law_name(i), "hooke") == 0;
    CHECK_EQ_INT(hooke, 1);
}

/* ---- the verification suite (suffsim verify) ------------------------------ */

static int print_sink(void *ctx, const dem_verify_result *r)
{
    (void)ctx;
    printf("  %-44s %s measured %.6g theory %.6g rel.err %.3g (%s)\n", r->name,
           r->pass ? "pass" : "FAIL", r->measured, r->theory, r->rel_err, r->note);
    return 0;
}

static void run_group(const char *g)
{
    core_error e;
    core_error_clear(&e);
    int failed = -1;
    int rc = dem_verify_run(g, 0, print_sink, NULL, &failed, &e);
    CHECK_MSG(rc == 0, "%s: %s", g, e.msg);
    CHECK_EQ_INT(failed, 0);
}

TEST(verify_normal_impact_duration_and_restitution)
{
    run_group("impact");
}
TEST(verify_hooke_linear_spring_dashpot_impact)
{
    run_group("hooke");
}
TEST(verify_oblique_impact_chung_ooi)
{
    run_group("oblique");
}
TEST(verify_energy_conserved_elastic_frictionless)
{
    run_group("energy");
}
TEST(verify_column_floor_force_equals_weight)
{
    run_group("column");
}
TEST(verify_pour_packing_fraction)
{
    run_group("pour");
}
TEST(verify_extremes_bounded_or_clear_error)
{
    run_group("extremes");
}

TEST(verify_unknown_group_is_an_error)
{
    core_error e;
    int failed;
    CHECK_EQ_INT(dem_verify_run("nosuch", 0, NULL, NULL, &failed, &e), CORE_EINVAL);
    CHECK_CONTAINS(e.msg, "impact");
}

TEST(wall_added_after_particles_keeps_their_wall_history)
{
    dem_options o = DEM_OPTIONS_INIT;
    o.energy_check = 0;
    dem_world *w = world(&o, NULL);
    core_error e;
    dem_wall_spec fl = DEM_WALL_SPEC_INIT, cy = DEM_WALL_SPEC_INIT;
    cy.type = "cylinder";
    cy.radius = 0.01;
    CHECK(dem_world_add_wall(w, &fl, NULL, &e) == 0);
    double x[3] = {0, 0, 0.002 - 1e-6}, v[3] = {0.05, 0, 0};
    CHECK(dem_world_add_particle(w, x, 0.002, 0, 0, NULL, &e) == 0);
    CHECK(dem_world_set_velocity(w, 0, v, NULL, &e) == 0);
    CHECK(dem_world_step(w, 20, &e) == 0);
    double h0[3] = {w->whist[0][0], w->whist[0][1], w->whist[0][2]};
    CHECK(h0[0] != 0.0);
    CHECK(dem_world_add_wall(w, &cy, NULL, &e) == 0);
    CHECK(w->wstride >= 2);
    CHECK(w->whist[0][0] == h0[0] && w->whist[0][1] == h0[1] && w->whist[0][2] == h0[2]);
    CHECK(dem_world_step(w, 20, &e) == 0);
    dem_world_destroy(w);
}

/* ---- cohesion, the tube, wall velocity and removal ----------------------- */

TEST(sjkr_cohesion_subtracts_k_times_the_intersection_area)
{
    dem_options o = DEM_OPTIONS_INIT;
    o.gravity[2] = 0;
    dem_material m = DEM_MATERIAL_INIT;
    m.cohesion = 3e5;
    dem_world *w = world(&o, &m);
    core_error e;
    const double r1 = 0.002, r2 = 0.001, delta = 2e-5, d = r1 + r2 - delta;
    double a[3] = {0, 0, d}, b[3] = {0, 0, 0};
    CHECK(dem_world_add_particle(w, a, r1, 0, 0, NULL, &e) == 0);
    CHECK(dem_world_add_particle(w, b, r2, 0, 0, NULL, &e) == 0);
    CHECK(dem_world_step(w, 0, &e) == 0);
    dem_particles p;
    dem_world_get_particles(w, &p);
    double Y = 5e6 / (2 * (1 - 0.09)), reff = r1 * r2 / (r1 + r2);
    double Fh = (4.0 / 3.0) * Y * sqrt(reff * delta) * delta;
    /* the circle where the two surfaces cut: a^2 = r1^2 - x^2 with x the
     * distance of its plane from the centre of sphere 1 */
    double x = (d * d + r1 * r1 - r2 * r2) / (2 * d);
    double Fc = 3e5 * M_PI * (r1 * r1 - x * x);
    size_t top = p.x[0][2] > p.x[1][2] ? 0 : 1;
    CHECK(Fc > 0.05 * Fh); /* the case tests something */
    CHECK_NEAR(p.force[top][2], Fh - Fc, 1e-9 * Fh);
    dem_world_destroy(w);
}

TEST(sjkr_cohesion_conserves_energy_without_damping)
{
    /* e = 1, no friction: a sphere bouncing on a cohesive one keeps its
     * kinetic + Hertz - cohesive energy; it is caught in the well */
    dem_options o = DEM_OPTIONS_INIT;
    o.gravity[2] = 0;
    dem_material m = DEM_MATERIAL_INIT;
    m.restitution = 1.0;
    m.friction = 0.0;
    m.cohesion = 2e5;
    o.dt = 1e-5; /* a fifth of the default: the cohesive well (a negative
                    stiffness 2 pi R* k_c) wants it resolved */
    dem_world *w = world(&o, &m);
    core_error e;
    double a[3] = {0, 0, 0.0041}, b[3] = {0, 0, 0};
    uint64_t ia;
    CHECK(dem_world_add_particle(w, a, 0.002, 0, 0, &ia, &e) == 0);
    CHECK(dem_world_add_particle(w, b, 0.002, 0, 0, NULL, &e) == 0);
    double v[3] = {0, 0, -0.2};
    CHECK(dem_world_set_velocity(w, ia, v, NULL, &e) == 0);
    dem_energy e0, e1;
    dem_world_get_energy(w, &e0);
    double E0 = e0.kinetic_trans + e0.elastic, emin = INFINITY;
    for (int k = 0; k < 400; k++) {
        CHECK(dem_world_step(w, 10, &e) == 0);
        dem_world_get_energy(w, &e1);
        emin = fmin(emin, e1.elastic);
        double E1 = e1.kinetic_trans + e1.kinetic_rot + e1.elastic;
        CHECK_NEAR(E1, E0, 2e-3 * E0);
    }
    CHECK(emin < -1e-9); /* the cohesive well was entered */
    dem_world_destroy(w);
}

TEST(tube_wall_pushes_from_inside_outside_and_at_its_rim)
{
    dem_options o = DEM_OPTIONS_INIT;
    o.gravity[2] = 0;
    dem_world *w = world(&o, NULL);
    core_error e;
    dem_wall_spec t = DEM_WALL_SPEC_INIT;
    t.type = "tube";
    t.radius = 0.03;
    t.length = 0.1;
    t.point[2] = 0.05;
    CHECK(dem_world_add_wall(w, &t, NULL, &e) == 0);
    const double r = 0.002, d = 1e-5;
    double in[3] = {0.03 - r + d, 0, 0.1}, out[3] = {0, 0.03 + r - d, 0.1};
    double rim[3] = {0.03, 0, 0.05 - r + d}, free_[3] = {0, 0, 0.1};
    CHECK(dem_world_add_particle(w, in, r, 0, 0, NULL, &e) == 0);
    CHECK(dem_world_add_particle(w, out, r, 0, 1, NULL, &e) == 0);
    CHECK(dem_world_add_particle(w, rim, r, 0, 2, NULL, &e) == 0);
    CHECK(dem_world_add_particle(w, free_, r, 0, 3, NULL, &e) == 0);
    CHECK(dem_world_step(w, 0, &e) == 0);
    dem_particles p;
    dem_world_get_particles(w, &p);
    double F = (4.0 / 3.0) * (5e6 / (2 * (1 - 0.09))) * sqrt(r * d) * d;
    for (size_t i = 0; i < p.n; i++) {
        switch (p.group[i]) {
        case 0:
            CHECK_NEAR(p.force[i][0], -F, 1e-9 * F);
            break; /* towards the axis */
        case 1:
            CHECK_NEAR(p.force[i][1], F, 1e-9 * F);
            break; /* away from it */
        case 2:
            CHECK_NEAR(p.force[i][2], -F, 1e-9 * F);
            break; /* below the rim: down */
        default:
            CHECK(p.force[i][0] == 0 && p.force[i][1] == 0 && p.force[i][2] == 0);
        }
    }
    t.length = 0;
    CHECK_EQ_INT(dem_world_add_wall(w, &t, NULL, &e), CORE_EINVAL);
    CHECK_CONTAINS(e.msg, "length");
    t.type = "funnel";
    CHECK_EQ_INT(dem_world_add_wall(w, &t, NULL, &e), CORE_EINVAL);
    CHECK_CONTAINS(e.msg, "known: plane, cylinder, tube");
    dem_world_destroy(w);
}

TEST(a_lifted_tube_moves_at_its_speed_and_releases_its_column)
{
    dem_material m = DEM_MATERIAL_INIT;
    m.youngs = 5e7;
    dem_world *w = world(NULL, &m);
    core_error e;
    dem_wall_spec fl = DEM_WALL_SPEC_INIT, cyl = DEM_WALL_SPEC_INIT, t = DEM_WALL_SPEC_INIT;
    cyl.type = "cylinder";
    cyl.radius = 0.05;
    t.type = "tube";
    t.radius = 0.012;
    t.length = 0.2;
    int tid;
    CHECK(dem_world_add_wall(w, &fl, NULL, &e) == 0);
    CHECK(dem_world_add_wall(w, &cyl, NULL, &e) == 0);
    CHECK(dem_world_add_wall(w, &t, &tid, &e) == 0);
    dem_insert_spec ins = {0};
    ins.region = DEM_REGION_CYLINDER;
    ins.radius = 0.012;
    ins.hi[2] = 0.15;
    ins.seed = 3;
    double radii[40];
    for (int k = 0; k < 40; k++)
        radii[k] = 0.003;
    CHECK(dem_world_insert(w, &ins, 40, radii, NULL, NULL, NULL, &e) == 0);
    CHECK(dem_world_step(w, 20000, &e) == 0);
    dem_particles p;
    dem_world_get_particles(w, &p);
    for (size_t i = 0; i < p.n; i++)
        CHECK(hypot(p.x[i][0], p.x[i][1]) < 0.012 - 0.003 + 1e-4);
    double v[3] = {0, 0, 0.5}, pos0, pos1;
    CHECK(dem_world_get_wall(w, tid, NULL, &pos0, &e) == 0);
    CHECK(dem_world_set_wall_velocity(w, tid, v, &e) == 0);
    double t0 = dem_world_get_time(w);
    CHECK(dem_world_step(w, 40000, &e) == 0);
    CHECK(dem_world_get_wall(w, tid, NULL, &pos1, &e) == 0);
    CHECK_NEAR(pos1 - pos0, 0.5 * (dem_world_get_time(w) - t0), 1e-9);
    dem_world_get_particles(w, &p);
    int outside = 0;
    for (size_t i = 0; i < p.n; i++)
        outside += hypot(p.x[i][0], p.x[i][1]) > 0.012 + 0.003;
    CHECK(outside >= 10);
    double zero[3] = {0, 0, 0};
    CHECK(dem_world_set_wall_velocity(w, tid, zero, &e) == 0);
    CHECK(dem_world_step(w, 10, &e) == 0);
    CHECK(dem_world_get_wall(w, tid, NULL, &pos0, &e) == 0);
    CHECK(dem_world_get_wall(w, tid, NULL, &pos1, &e) == 0);
    dem_world_destroy(w);
}

TEST(removing_a_wall_renumbers_the_others_and_frees_what_it_held)
{
    dem_world *w = world(NULL, NULL);
    core_error e;
    dem_wall_spec fl = DEM_WALL_SPEC_INIT, roof = DEM_WALL_SPEC_INIT;
    roof.point[2] = 1.0;
    roof.normal[2] = -1.0;
    CHECK(dem_world_add_wall(w, &fl, NULL, &e) == 0);
    CHECK(dem_world_add_wall(w, &roof, NULL, &e) == 0);
    double x[3] = {0, 0, 0.0019};
    CHECK(dem_world_add_particle(w, x, 0.002, 0, 0, NULL, &e) == 0);
    CHECK(dem_world_step(w, 2000, &e) == 0);
    dem_particles p;
    dem_world_get_particles(w, &p);
    CHECK(p.x[0][2] > 0.0015); /* resting on the floor */
    CHECK(dem_world_remove_wall(w, 0, &e) == 0);
    CHECK_EQ_INT(dem_world_wall_count(w), 1);
    double pos;
    CHECK(dem_world_get_wall(w, 0, NULL, &pos, &e) == 0);
    CHECK_NEAR(pos, -1.0, 1e-15); /* the roof is wall 0 now */
    CHECK(dem_world_step(w, 2000, &e) == 0);
    dem_world_get_particles(w, &p);
    CHECK(p.x[0][2] < 0.0); /* nothing holds it any more */
    CHECK_EQ_INT(dem_world_remove_wall(w, 1, &e), CORE_EINVAL);
    dem_world_destroy(w);
}
