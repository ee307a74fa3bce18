/*
 * verify_bulk.c - the verification suite, part 2: energy conservation,
 * the weight on the floor of a settled column, the packing fraction of a
 * monodisperse pour, and the extremes (size ratio 100:1, E from 1e5 to
 * 7e10 Pa, dt near and above the limit).
 */
#include "dem_internal.h"
#include "verify_internal.h"

#include <stdio.h>
#include <string.h>

static double max_overlap_ratio(const dem_world *w)
{
    double m = 0.0;
    for (size_t p = 0; p < w->npairs; p++) {
        size_t i, j;
        double d[3];
        if (!dem_contact_pair(w, p, &i, &j, d))
            continue;
        double delta = w->r[i] + w->r[j] - sqrt(dem_dot(d, d));
        m = fmax(m, delta / fmin(w->r[i], w->r[j]));
    }
    for (size_t i = 0; i < w->n; i++)
        for (int k = 0; k < w->nwalls; k++) {
            double delta, nrm[3];
            if (dem_wall_type_get(w->walls[k].type)
                    ->overlap(&w->walls[k], w->x[i], w->r[i], &delta, nrm))
                m = fmax(m, delta / w->r[i]);
        }
    return m;
}

static int all_finite(const dem_world *w)
{
    for (size_t i = 0; i < w->n; i++)
        for (int k = 0; k < 3; k++)
            if (!isfinite(w->x[i][k]) || !isfinite(w->v[i][k]) || !isfinite(w->w[i][k]))
                return 0;
    return 1;
}

static int add_box_walls(dem_world *w, const double lo[3], const double hi[3], int mat,
                         int floor_only, core_error *err)
{
    int rc = CORE_OK;
    for (int k = 0; k < 3 && !rc; k++)
        for (int s = 0; s < 2 && !rc; s++) {
            if (floor_only && !(k == 2 && s == 0))
                continue;
            dem_wall_spec ws = DEM_WALL_SPEC_INIT;
            ws.material = mat;
            ws.normal[0] = ws.normal[1] = ws.normal[2] = 0.0;
            ws.normal[k] = s ? -1.0 : 1.0;
            ws.point[k] = s ? hi[k] : lo[k];
            rc = dem_world_add_wall(w, &ws, NULL, err);
        }
    return rc;
}

static int bound_result(dem_verify_ctx *c, const char *name, const char *quantity, double measured,
                        double bound, const char *note)
{
    return dem_verify_emit_values(c, name, quantity, measured, bound,
                                  bound != 0.0 ? measured / bound : measured, 1.0,
                                  isfinite(measured) && measured <= bound, note);
}

static int range_result(dem_verify_ctx *c, const char *name, const char *quantity, double measured,
                        double lo, double hi, const char *note)
{
    double theory = 0.5 * (lo + hi);
    return dem_verify_emit_values(c, name, quantity, measured, theory,
                                  fabs(measured - theory) / theory, 0.5 * (hi - lo) / theory,
                                  isfinite(measured) && measured >= lo && measured <= hi, note);
}

/* The outcome of a dt beyond the limit: refused, or stopped as unstable. */
static int dt_result(dem_verify_ctx *c, const char *name, double dt_factor, int pass,
                     const char *note, core_error *err)
{
    core_error_clear(err);
    return dem_verify_emit_values(c, name, "dt / limit", dt_factor, 1.0, dt_factor - 1.0, 0.0, pass,
                                  note);
}

/* ---- 3. energy conservation ------------------------------------------------ */

#define ENERGY_DT_FRACTION 0.05

int dem_verify_energy(dem_verify_ctx *c, core_error *err)
{
    dem_options o = DEM_OPTIONS_INIT;
    o.gravity[2] = 0.0;
    o.energy_check = 0;
    o.dt_fraction = ENERGY_DT_FRACTION;
    dem_world *w = NULL;
    int rc = dem_world_create(&w, &o, err);
    if (rc)
        return rc;
    dem_material m = DEM_MATERIAL_INIT;
    m.restitution = 1.0;
    m.friction = 0.0;
    double lo[3] = {0, 0, 0}, hi[3] = {0.03, 0.03, 0.03};
    core_rng rng;
    core_rng_init(&rng, 42, 3);
    const uint64_t steps = 100000;
    if ((rc = dem_world_add_material(w, &m, NULL, err)) ||
        (rc = add_box_walls(w, lo, hi, 0, 0, err)))
        goto out;
    for (int a = 0; a < 3; a++)
        for (int b = 0; b < 3; b++)
            for (int k = 0; k < 3; k++) {
                double x[3] = {0.005 + 0.01 * a, 0.005 + 0.01 * b, 0.005 + 0.01 * k};
                double v[3];
                uint64_t id;
                for (int q = 0; q < 3; q++)
                    v[q] = core_rng_range(&rng, -0.5, 0.5);
                if ((rc = dem_world_add_particle(w, x, 0.002, 0, 0, &id, err)) ||
                    (rc = dem_world_set_velocity(w, id, v, NULL, err)))
                    goto out;
            }
    if ((rc = dem_world_step(w, 1, err)))
        goto out;
    dem_energy e0, e1;
    dem_world_get_energy(w, &e0);
    if ((rc = dem_world_step(w, steps, err)))
        goto out;
    dem_world_get_energy(w, &e1);
    double E0 = e0.kinetic_trans + e0.kinetic_rot + e0.elastic;
    double E1 = e1.kinetic_trans + e1.kinetic_rot + e1.elastic;
    dem_contact_stats cs;
    dem_world_get_contact_stats(w, &cs);
    char note[160];
    snprintf(note, sizeof note,
             "27 spheres in a box, e = 1, mu = 0, %llu steps of dt = %.3g s (%g t_R); E = kinetic "
             "+ Hertz elastic",
             (unsigned long long)steps, dem_world_get_dt(w), ENERGY_DT_FRACTION);
    rc =
        dem_verify_emit(c, "energy.e1_mu0.drift_1e5_steps", "total energy (J)", E1, E0, 1e-4, note);
out:
    dem_world_destroy(w);
    return rc;
}

/* ---- 4. settled column: floor force = weight ------------------------------- */

int dem_verify_column(dem_verify_ctx *c, core_error *err)
{
    dem_options o = DEM_OPTIONS_INIT;
    o.energy_check = 0;
    dem_world *w = NULL;
    int rc = dem_world_create(&w, &o, err);
    if (rc)
        return rc;
    dem_material m = DEM_MATERIAL_INIT, mw = DEM_MATERIAL_INIT;
    m.friction = 0.3;
    int mp, mwall, mfloor, floor_id;
    const size_t n = c->full ? 400 : 120;
    const double R = 0.01, r = 0.0015;
    double *radii = core_malloc(n * sizeof *radii);
    if (!radii) {
        dem_world_destroy(w);
        return core_error_set(err, CORE_ENOMEM, "out of memory");
    }
    core_rng rng;
    core_rng_init(&rng, 7, 1);
    for (size_t i = 0; i < n; i++)
        radii[i] = r * core_rng_range(&rng, 0.9, 1.1);
    dem_wall_spec fl = DEM_WALL_SPEC_INIT, cy = DEM_WALL_SPEC_INIT;
    cy.type = "cylinder";
    cy.radius = R;
    dem_insert_spec ins = {DEM_REGION_CYLINDER, {0, 0, 0.001}, {0, 0, 0.25}, {0, 0}, R, 11, 2, 0};
    if ((rc = dem_world_add_material(w, &m, &mp, err)) ||
        (rc = dem_world_add_material(w, &mw, &mwall, err)) ||
        (rc = dem_world_add_material(w, &m, &mfloor, err)) ||
        /* frictionless side wall: it then carries no weight (no Janssen effect);
         * the floor keeps friction, or a sphere spinning on it never stops */
        (rc = dem_world_set_pair(w, mp, mwall, 0.3, 0.0, 0.0, err)))
        goto out;
    fl.material = mfloor;
    cy.material = mwall;
    if ((rc = dem_world_add_wall(w, &fl, &floor_id, err)) ||
        (rc = dem_world_add_wall(w, &cy, NULL, err)) ||
        (rc = dem_world_insert(w, &ins, n, radii, NULL, NULL, NULL, err)))
        goto out;
    uint64_t steps;
    if ((rc = dem_world_settle(w, 1e-3, 1000, 0.3, 1000000, &steps, err)))
        goto out;
    /* then on translation only: a sphere spinning about its contact normal
     * feels no Hertz-Mindlin torque and keeps its spin for ever */
    for (double vt = 1.0; vt >= 1e-5 && steps < 2000000; steps += 1000) {
        dem_energy en;
        double mass = 0.0;
        if ((rc = dem_world_step(w, 1000, err)))
            goto out;
        dem_world_get_energy(w, &en);
        for (size_t i = 0; i < w->n; i++)
            mass += w->m[i];
        vt = sqrt(2.0 * en.kinetic_trans / mass);
    }
    double fz = 0.0, weight = 0.0;
    const int avg = 5000;
    for (int s = 0; s < avg; s++) {
        double f[3];
        if ((rc = dem_world_step(w, 1, err)))
            goto out;
        dem_world_get_wall(w, floor_id, f, NULL, NULL);
        fz += -f[2] / avg;
    }
    for (size_t i = 0; i < w->n; i++)
        weight += w->m[i] * -w->opt.gravity[2];
    char note[160];
    snprintf(note, sizeof note,
             "%zu spheres settled (%llu steps, translational v_eq < 1e-5 m/s) in a frictionless "
             "cylinder; floor "
             "force averaged over %d steps",
             n, (unsigned long long)steps, avg);
    rc = dem_verify_emit(c, "column.floor_force_equals_weight", "floor force (N)", fz, weight, 1e-3,
                         note);
out:
    core_free(radii);
    dem_world_destroy(w);
    return rc;
}

/* ---- 5. monodisperse pour -------------------------------------------------- */

static int pour_one(dem_verify_ctx *c, double mu, core_error *err)
{
    const double d = 0.004, r = 0.5 * d;
    const double L = c->full ? 0.0637 : mu > 0 ? 0.0403 : 0.0253;
    const size_t n = c->full ? 5000 : mu > 0 ? 1500 : 800;
    dem_options o = DEM_OPTIONS_INIT;
    o.periodic[0] = o.periodic[1] = 1;
    o.box_lo[0] = o.box_lo[1] = 0.0;
    o.box_hi[0] = o.box_hi[1] = L;
    dem_world *w = NULL;
    int rc = dem_world_create(&w, &o, err);
    if (rc)
        return rc;
    dem_material m = DEM_MATERIAL_INIT;
    m.friction = mu;
    /* frictionless: 10x stiffer, or the Hertz overlaps under the bed's own
     * weight add ~0.5 % of apparent solid (sphere volumes counted twice) */
    if (mu == 0.0)
        m.youngs = 5e7;
    double vol = (double)n * (4.0 / 3.0) * M_PI * r * r * r;
    double top = 0.002 + vol / (0.2 * L * L);
    dem_insert_spec ins = {DEM_REGION_BOX, {0, 0, 0.001}, {L, L, top}, {0, 0}, 0, 5, 9, 0};
    double *radii = core_malloc(n * sizeof *radii);
    double *prof = NULL;
    if (!radii) {
        rc = core_error_set(err, CORE_ENOMEM, "out of memory");
        goto out;
    }
    for (size_t i = 0; i < n; i++)
        radii[i] = r;
    dem_wall_spec fl = DEM_WALL_SPEC_INIT;
    if ((rc = dem_world_add_material(w, &m, NULL, err)) ||
        (rc = dem_world_add_wall(w, &fl, NULL, err)) ||
        (rc = dem_world_insert(w, &ins, n, radii, NULL, NULL, NULL, err)))
        goto out;
    uint64_t steps;
    if ((rc = dem_world_settle(w, 1e-3, 1000, 0.3, 400000, &steps, err)))
        goto out;
    double zmax = 0.0;
    for (size_t i = 0; i < w->n; i++)
        zmax = fmax(zmax, w->x[i][2] + w->r[i]);
    double dz = 0.25 * d;
    size_t nb = (size_t)ceil(zmax / dz);
    prof = core_calloc(nb, sizeof *prof);
    if (!prof) {
        rc = core_error_set(err, CORE_ENOMEM, "out of memory");
        goto out;
    }
    dem_world_solid_fraction_profile(w, 0.0, dz, nb, L * L, prof);
    double sum = 0.0;
    size_t cnt = 0;
    for (size_t b = 0; b < nb; b++) {
        double z = ((double)b + 0.5) * dz;
        if (z > 5 * d && z < zmax - 4 * d) {
            sum += prof[b];
            cnt++;
        }
    }
    double phi = cnt ? sum / (double)cnt : 0.0;
    dem_contact_stats cs;
    dem_world_get_contact_stats(w, &cs);
    char name[64], note[160];
    snprintf(name, sizeof name, "pour.mono.mu%g.core_solid_fraction", mu);
    if (mu > 0)
        snprintf(note, sizeof note,
                 "%zu spheres, periodic x,y, settled in %llu steps; poured frictional spheres "
                 "0.58-0.64 (Scott 1960, Onoda & Liniger 1990); Z = %.2f",
                 n, (unsigned long long)steps, cs.coordination);
    else
        snprintf(
            note, sizeof note,
            "%zu spheres, frictionless, E = 5e7 Pa, settled in %llu steps; random close packing "
            "0.62-0.645 (Scott & Kilgour 1969, O'Hern 2003); Z = %.2f",
            n, (unsigned long long)steps, cs.coordination);
    rc = mu > 0 ? range_result(c, name, "solid fraction", phi, 0.58, 0.64, note)
                : range_result(c, name, "solid fraction", phi, 0.62, 0.645, note);
out:
    core_free(radii);
    core_free(prof);
    dem_world_destroy(w);
    return rc;
}

int dem_verify_pour(dem_verify_ctx *c, core_error *err)
{
    int rc = pour_one(c, 0.1, err);
    return rc ? rc : pour_one(c, 0.0, err);
}

/* ---- 6. extremes ----------------------------------------------------------- */

/* Spheres dropped on a floor (and on one big sphere when big > 0). */
static int drop(dem_verify_ctx *c, const char *name, double E, double big, double dt_factor,
                int unsafe, core_error *err)
{
    dem_options o = DEM_OPTIONS_INIT;
    o.allow_unsafe_dt = unsafe;
    dem_world *w = NULL;
    int rc = dem_world_create(&w, &o, err);
    if (rc)
        return rc;
    dem_material m = DEM_MATERIAL_INIT;
    m.youngs = E;
    const double r = big > 0 ? 0.0001 : 0.002;
    const size_t n = big > 0 ? 300 : 40;
    double side = big > 0 ? 0.01 : 0.03;
    double lo[3] = {-side, -side, 0}, hi[3] = {side, side, 1.0};
    double zlo = big > 0 ? 2 * big + 0.0005 : 0.003;
    dem_insert_spec ins = {DEM_REGION_BOX,
                           {-0.5 * side, -0.5 * side, zlo},
                           {0.5 * side, 0.5 * side, zlo + (big > 0 ? 0.004 : 0.02)},
                           {0, 0},
                           0,
                           3,
                           4,
                           0};
    double *radii = core_malloc(n * sizeof *radii);
    char note[160];
    if (!radii) {
        rc = core_error_set(err, CORE_ENOMEM, "out of memory");
        goto out;
    }
    for (size_t i = 0; i < n; i++)
        radii[i] = r;
    if ((rc = dem_world_add_material(w, &m, NULL, err)) ||
        (rc = add_box_walls(w, lo, hi, 0, 0, err)))
        goto out;
    if (big > 0) {
        double xb[3] = {0, 0, big};
        if ((rc = dem_world_add_particle(w, xb, big, 0, 1, NULL, err)))
            goto out;
    }
    if ((rc = dem_world_insert(w, &ins, n, radii, NULL, NULL, NULL, err)))
        goto out;
    for (size_t i = 0; i < w->n; i++)
        if (w->r[i] < big || big == 0) {
            double v[3] = {0, 0, -0.3};
            if ((rc = dem_world_set_velocity(w, w->id[i], v, NULL, err)))
                goto out;
        }
    dem_timestep_info ti;
    if ((rc = dem_world_timestep(w, &ti, err)))
        goto out;
    if (dt_factor > 0) {
        rc = dem_world_set_dt(w, dt_factor * ti.limit, err);
        if (dt_factor > 1.0 && !unsafe) {
            /* must be refused with both numbers in the message */
            int refused = rc == CORE_ERANGE && strstr(err->msg, "safe limit") != NULL;
            snprintf(note, sizeof note, "dt = %.3g x limit %s: %.100s", dt_factor,
                     refused ? "refused" : "NOT refused", refused ? err->msg : "");
            rc = dt_result(c, name, dt_factor, refused, note, err);
            goto out;
        }
        if (rc)
            goto out;
    }
    dem_energy e0;
    dem_world_get_energy(w, &e0);
    double E0 = e0.kinetic_trans + e0.kinetic_rot + e0.potential;
    double tmax = big > 0 ? 0.03 : 0.06;
    uint64_t steps = (uint64_t)(tmax / dem_world_get_dt(w));
    double omax = 0.0;
    int finite = 1;
    uint64_t chunk = steps / 50 + 1;
    for (uint64_t s = 0; s < steps && !rc; s += chunk) {
        rc = dem_world_step(w, chunk, err);
        omax = fmax(omax, max_overlap_ratio(w));
        finite = finite && all_finite(w);
    }
    if (unsafe) {
        int clear = rc == CORE_EFAIL && strstr(err->msg, "unstable") != NULL;
        snprintf(note, sizeof note, "dt = %.3g x limit forced: %s %.110s", dt_factor,
                 clear ? "stopped:" : "NOT stopped", clear ? err->msg : "");
        rc = dt_result(c, name, dt_factor, clear, note, err);
        goto out;
    }
    if (rc)
        goto out;
    dem_energy e1;
    dem_world_get_energy(w, &e1);
    double E1 = e1.kinetic_trans + e1.kinetic_rot + e1.potential + e1.elastic;
    snprintf(note, sizeof note,
             "%zu spheres r = %g m, E = %g Pa, dt = %.3g s (%.2f x limit): finite %s, energy "
             "%.4g -> %.4g J",
             n, r, E, dem_world_get_dt(w), dem_world_get_dt(w) / ti.limit, finite ? "yes" : "NO",
             E0, E1);
    char nm[64];
    snprintf(nm, sizeof nm, "%s.max_overlap", name);
    double bound = o.overlap_limit;
    if ((rc = bound_result(c, nm, "max overlap / radius", finite ? omax : NAN, bound, note)))
        goto out;
    snprintf(nm, sizeof nm, "%s.energy_bounded", name);
    rc = bound_result(c, nm, "E_end / E_start", finite ? E1 / E0 : NAN, 1.0 + 1e-12,
                      "total energy (kinetic + gravity + elastic) must not grow: walls are fixed");
out:
    core_free(radii);
    dem_world_destroy(w);
    return rc;
}

int dem_verify_extremes(dem_verify_ctx *c, core_error *err)
{
    int rc;
    if ((rc = drop(c, "extremes.size_ratio_100", 5e6, 0.01, 0, 0, err)) ||
        (rc = drop(c, "extremes.E_1e5", 1e5, 0, 0, 0, err)) ||
        (rc = drop(c, "extremes.E_7e10", 7e10, 0, 0, 0, err)) ||
        (rc = drop(c, "extremes.dt_0.5_limit", 5e6, 0, 0.5, 0, err)) ||
        (rc = drop(c, "extremes.dt_0.9_limit", 5e6, 0, 0.9, 0, err)) ||
        (rc = drop(c, "extremes.dt_1.5_limit", 5e6, 0, 1.5, 0, err)) ||
        (rc = drop(c, "extremes.dt_5_limit_forced", 5e6, 0, 5.0, 1, err)))
        return rc;
    return CORE_OK;
}
