/*
 * verify.c - the verification suite, part 1: its registry and the
 * particle-impact benchmarks (normal impact after Chung & Ooi 2011 tests 1
 * and 2, for the Hertz law and the linear spring-dashpot "hooke"; oblique
 * impact after their tests 4 and 5).
 *
 * Theory.  The elastic (e = 1) Hertz contact lasts
 * t_c = 2.868 (m*^2 / (R* Y*^2 v))^(1/5) (Johnson 1985, sec. 11.4).  With
 * damping the law of LIGGGHTS (F = k_n d + gamma_n d', gamma_n ~ d^(1/4))
 * is a nonlinear oscillator whose duration and restitution have no closed
 * form; restitution is independent of speed but is not exactly the e put
 * into beta (Antypov & Elliott 2011, EPL 94, 50004).  The reference is
 * therefore the oscillator m* d'' = -(4/3) Y* sqrt(R*) d^(3/2) - gamma_n(d) d'
 * integrated with RK4 at 20,000 steps per contact: the suite reports the
 * DEM result against that, and the nominal e beside it.
 *
 * Oblique impacts are checked in the gross-sliding regime, where theory is
 * exact (Maw, Barber & Fawcett 1976; Chung & Ooi 2011 eqs. 16-18): the
 * tangential impulse is mu times the integral of |F_n|, so
 * v_t' = v_t - J_t/m, w' = 5 J_t / (2 m r), tan(rebound) = v_t'/v_n'.
 * They use e = 1 and E = 7e10 Pa (Chung & Ooi's aluminium alloy): LIGGGHTS's
 * Coulomb test looks at the spring force only and adds the tangential
 * dashpot on top (tangential_model_history.h), so with e < 1 the force early
 * in the contact exceeds mu |F_n| and no rigid-body theory applies; a stiff
 * contact keeps the spheres' tangential travel during contact far below r.
 */
#include "dem_internal.h"
#include "verify_internal.h"

#include <stdio.h>
#include <string.h>

/* ---- the reference oscillator -------------------------------------------- */

typedef struct osc {
    double Y, reff, meff, beta;
} osc;

static void osc_rhs(const osc *o, double d, double dd, double *acc, double *force)
{
    double dp = d > 0 ? d : 0.0;
    double a = sqrt(o->reff * dp);
    double kn = (4.0 / 3.0) * o->Y * a;
    double gn = -2.0 * 0.91287092917527685576 * o->beta * sqrt(2.0 * o->Y * a * o->meff);
    /* F_n = k_n d - gamma_n v_n with v_n = -d' */
    double F = kn * dp + gn * dd;
    *force = F;
    *acc = -F / o->meff;
}

void dem_verify_oscillator(double Y, double reff, double meff, double e, double v0,
                           double *duration, double *e_out, double *int_abs_fn, double *max_overlap)
{
    osc o = {Y, reff, meff, 0.0};
    double le = log(e);
    o.beta = le / sqrt(le * le + M_PI * M_PI);
    double tc = 2.868 * pow(meff * meff / (reff * Y * Y * v0), 0.2);
    double h = tc / 20000.0;
    double d = 0.0, dd = v0, t = 0.0, J = 0.0, dmax = 0.0;
    *duration = NAN;
    *e_out = NAN;
    for (long s = 0; s < 10000000; s++) {
        double a1, a2, a3, a4, f1, f2, f3, f4;
        osc_rhs(&o, d, dd, &a1, &f1);
        osc_rhs(&o, d + 0.5 * h * dd, dd + 0.5 * h * a1, &a2, &f2);
        osc_rhs(&o, d + 0.5 * h * (dd + 0.5 * h * a1), dd + 0.5 * h * a2, &a3, &f3);
        osc_rhs(&o, d + h * (dd + 0.5 * h * a2), dd + h * a3, &a4, &f4);
        double nd = d + h * (dd + h * (a1 + a2 + a3) / 6.0);
        double ndd = dd + h * (a1 + 2 * a2 + 2 * a3 + a4) / 6.0;
        J += h * (fabs(f1) + 2 * fabs(f2) + 2 * fabs(f3) + fabs(f4)) / 6.0;
        if (nd > dmax)
            dmax = nd;
        if (nd <= 0.0 && s > 10) {
            /* linear interpolation of the crossing */
            double frac = d / (d - nd);
            *duration = t + frac * h;
            *e_out = -(dd + frac * (ndd - dd)) / v0;
            break;
        }
        d = nd;
        dd = ndd;
        t += h;
    }
    if (int_abs_fn)
        *int_abs_fn = J;
    if (max_overlap)
        *max_overlap = dmax;
}

/* ---- helpers -------------------------------------------------------------- */

int dem_verify_emit_values(dem_verify_ctx *c, const char *name, const char *quantity,
                           double measured, double theory, double rel_err, double tol, int pass,
                           const char *note)
{
    dem_verify_result r;
    memset(&r, 0, sizeof r);
    snprintf(r.name, sizeof r.name, "%s", name);
    snprintf(r.quantity, sizeof r.quantity, "%s", quantity);
    r.measured = measured;
    r.theory = theory;
    r.rel_err = rel_err;
    r.tolerance = tol;
    r.pass = pass;
    snprintf(r.note, sizeof r.note, "%s", note ? note : "");
    return dem_verify_emit_result(c, &r);
}

int dem_verify_emit(dem_verify_ctx *c, const char *name, const char *quantity, double measured,
                    double theory, double tol, const char *note)
{
    double rel_err = theory != 0.0 ? fabs(measured - theory) / fabs(theory) : fabs(measured);
    return dem_verify_emit_values(c, name, quantity, measured, theory, rel_err, tol,
                                  isfinite(measured) && rel_err <= tol, note);
}

int dem_verify_emit_result(dem_verify_ctx *c, dem_verify_result *r)
{
    if (!r->pass)
        c->failed++;
    return c->sink ? c->sink(c->ctx, r) : 0;
}

/* A world with one material, no gravity, a small fraction of t_R; law NULL:
 * the default contact law. */
static int impact_world(dem_world **w, const char *law, double E, double e, double mu, double frac,
                        core_error *err)
{
    dem_options o = DEM_OPTIONS_INIT;
    o.contact_law = law;
    o.gravity[2] = 0.0;
    o.dt_fraction = frac;
    o.energy_check = 0;
    int rc = dem_world_create(w, &o, err);
    if (rc)
        return rc;
    dem_material m = DEM_MATERIAL_INIT;
    m.youngs = E;
    m.restitution = e;
    m.friction = mu;
    return dem_world_add_material(*w, &m, NULL, err);
}

typedef struct impact_out {
    double duration, e, vt, omega, vn_after;
    double m, meff, reff; /* sphere 0's mass, the pair's effective mass and radius */
} impact_out;

/* Run until the contact has ended; overlap found from the positions. */
static int impact_run(dem_world *w, int wall, double r, impact_out *out, core_error *err)
{
    double prev = -1.0, t_start = -1.0, t_end = -1.0;
    int rc = CORE_OK;
    for (int s = 0; s < 200000; s++) {
        dem_particles p;
        dem_world_get_particles(w, &p);
        double d;
        if (wall)
            d = r - p.x[0][2];
        else {
            double dx[3] = {p.x[0][0] - p.x[1][0], p.x[0][1] - p.x[1][1], p.x[0][2] - p.x[1][2]};
            d = p.radius[0] + p.radius[1] - sqrt(dem_dot(dx, dx));
        }
        double t = dem_world_get_time(w);
        if (s > 0 && prev <= 0.0 && d > 0.0 && t_start < 0)
            t_start = t - dem_world_get_dt(w) * d / (d - prev);
        if (s > 0 && prev > 0.0 && d <= 0.0 && t_start >= 0) {
            t_end = t - dem_world_get_dt(w) * d / (d - prev);
            break;
        }
        prev = d;
        if ((rc = dem_world_step(w, 1, err)))
            return rc;
    }
    if (t_end < 0) {
        /* the code itself, not core_error_set's result (the same value):
         * the static analyzer does not see into error.c, and would take *out
         * as written */
        core_error_set(err, CORE_EFAIL, "impact did not end");
        return CORE_EFAIL;
    }
    /* a few steps more: no force acts once apart */
    if ((rc = dem_world_step(w, 3, err)))
        return rc;
    out->duration = t_end - t_start;
    dem_particles p;
    dem_world_get_particles(w, &p);
    size_t i0 = p.id[0] == 0 ? 0 : 1;
    out->vt = p.v[i0][0];
    out->omega = p.omega[i0][1];
    out->vn_after = p.v[i0][2];
    out->m = w->m[0];
    out->meff = wall ? out->m : 0.5 * out->m;
    out->reff = wall ? r : 0.5 * r;
    return CORE_OK;
}

/* One impact case: builds its world in *w (destroyed by impact_cases). */
typedef int (*impact_case_fn)(dem_verify_ctx *c, dem_world **w, int wall, size_t k,
                              core_error *err);

/* Every case k < ncases for a sphere on the floor (wall = 1) and two
 * spheres, the floor first when wall_first. */
static int impact_cases(dem_verify_ctx *c, int wall_first, size_t ncases, impact_case_fn run,
                        core_error *err)
{
    for (int pass = 0; pass <= 1; pass++)
        for (size_t k = 0; k < ncases; k++) {
            dem_world *w = NULL;
            int rc = run(c, &w, wall_first ? 1 - pass : pass, k, err);
            dem_world_destroy(w);
            if (rc)
                return rc;
        }
    return CORE_OK;
}

/* ---- normal impact -------------------------------------------------------- */

/* One sphere of radius r at x with velocity v, over the floor. */
static int sphere_on_floor(dem_world *w, double r, const double x[3], const double v[3],
                           core_error *err)
{
    dem_wall_spec ws = DEM_WALL_SPEC_INIT;
    int rc;
    if ((rc = dem_world_add_wall(w, &ws, NULL, err)) ||
        (rc = dem_world_add_particle(w, x, r, 0, 0, NULL, err)) ||
        (rc = dem_world_set_velocity(w, 0, v, NULL, err)))
        return rc;
    return CORE_OK;
}

/* Two spheres of radius r, 0 at x0 with velocity va, 1 at x1 with vb. */
static int two_spheres(dem_world *w, double r, const double x0[3], const double va[3],
                       const double x1[3], const double vb[3], core_error *err)
{
    int rc;
    if ((rc = dem_world_add_particle(w, x0, r, 0, 0, NULL, err)) ||
        (rc = dem_world_add_particle(w, x1, r, 0, 0, NULL, err)) ||
        (rc = dem_world_set_velocity(w, 0, va, NULL, err)) ||
        (rc = dem_world_set_velocity(w, 1, vb, NULL, err)))
        return rc;
    return CORE_OK;
}

/* A head-on impact at speed v0, 0.1 mm before contact: one sphere of
 * radius r falling on the floor (wall) or two approaching each other. */
static int head_on(dem_world *w, int wall, double r, double v0, core_error *err)
{
    if (wall) {
        double x[3] = {0, 0, r + 1e-4}, v[3] = {0, 0, -v0};
        return sphere_on_floor(w, r, x, v, err);
    }
    double x0[3] = {0, 0, r + 1e-4}, x1[3] = {0, 0, -r - 1e-4};
    double va[3] = {0, 0, -v0}, vb[3] = {0, 0, v0};
    return two_spheres(w, r, x0, va, x1, vb, err);
}

static const double kImpactE[] = {1.0, 0.1, 0.3, 0.5, 0.9};

static int impact_case(dem_verify_ctx *c, dem_world **wp, int wall, size_t k, core_error *err)
{
    const double *es = kImpactE;
    const double r = 0.002, v0 = 0.5;
    int rc;
    if ((rc = impact_world(wp, NULL, 5e6, es[k], 0.0, 0.002, err)))
        return rc;
    dem_world *w = *wp;
    if ((rc = head_on(w, wall, r, v0, err)))
        return rc;
    double vrel = wall ? v0 : 2 * v0;
    impact_out io;
    if ((rc = impact_run(w, wall, r, &io, err)))
        return rc;
    const dem_pair_props *pp = &w->pp[0][0];
    double meff = io.meff, reff = io.reff;
    double t_th, e_th;
    dem_verify_oscillator(pp->Y, reff, meff, es[k], vrel, &t_th, &e_th, NULL, NULL);
    /* sphere 0 comes at -v0 in both set-ups (head_on); two spheres
     * part at the same speed, so the ratio is e for both */
    double e_meas = io.vn_after / v0;
    char name[64], note[160];
    const char *kind = wall ? "wall" : "sphere";
    snprintf(name, sizeof name, "impact.%s.duration.e%g", kind, es[k]);
    if (es[k] == 1.0) {
        double tc = 2.868 * pow(meff * meff / (reff * pp->Y * pp->Y * vrel), 0.2);
        snprintf(note, sizeof note, "Hertz: t_c = 2.868 (m*^2/(R* Y*^2 v))^(1/5); dt = %.3g s",
                 dem_world_get_dt(w));
        rc = dem_verify_emit(c, name, "contact duration (s)", io.duration, tc, 0.01, note);
    } else {
        snprintf(note, sizeof note,
                 "theory: LIGGGHTS damped Hertz oscillator integrated numerically (RK4); "
                 "dt = %.3g s",
                 dem_world_get_dt(w));
        rc = dem_verify_emit(c, name, "contact duration (s)", io.duration, t_th, 0.01, note);
    }
    if (rc)
        return rc;
    snprintf(name, sizeof name, "impact.%s.restitution.e%g", kind, es[k]);
    snprintf(note, sizeof note,
             "theory: the damped oscillator's restitution (nominal e = %g; law's e = %.4f)", es[k],
             e_th);
    return dem_verify_emit(c, name, "restitution", e_meas, e_th, 0.01, note);
}

static int verify_impact(dem_verify_ctx *c, core_error *err)
{
    return impact_cases(c, 0, sizeof kImpactE / sizeof *kImpactE, impact_case, err);
}

/* ---- oblique impact (gross sliding) --------------------------------------- */

static const double kObliqueAngles[] = {45.0, 60.0, 75.0};

static int oblique_case(dem_verify_ctx *c, dem_world **wp, int wall, size_t k, core_error *err)
{
    const double *angles = kObliqueAngles;
    const double r = 0.002, vn = 0.5, mu = 0.1, e = 1.0;
    int rc;
    double vt = vn * tan(angles[k] * M_PI / 180.0);
    if ((rc = impact_world(wp, NULL, 7e10, e, mu, 0.01, err)))
        return rc;
    dem_world *w = *wp;
    if (wall) {
        double x[3] = {0, 0, r + 1e-5}, v[3] = {vt, 0, -vn};
        if ((rc = sphere_on_floor(w, r, x, v, err)))
            return rc;
    } else {
        /* centres aligned at mid-contact, so that the rotation of the
         * normal while the spheres slide past each other cancels */
        double tc0, e0;
        dem_verify_oscillator(w->pp[0][0].Y, 0.5 * r,
                              0.5 * (4.0 / 3.0) * M_PI * r * r * r * w->mat[0].density, e, 2 * vn,
                              &tc0, &e0, NULL, NULL);
        double sx = vt * (1e-5 / vn + 0.5 * tc0);
        double x0[3] = {-sx, 0, r + 1e-5}, x1[3] = {sx, 0, -r - 1e-5};
        double va[3] = {vt, 0, -vn}, vb[3] = {-vt, 0, vn};
        if ((rc = two_spheres(w, r, x0, va, x1, vb, err)))
            return rc;
    }
    impact_out io;
    if ((rc = impact_run(w, wall, r, &io, err)))
        return rc;
    const dem_pair_props *pp = &w->pp[0][0];
    double m = io.m, meff = io.meff, reff = io.reff;
    double vrel = wall ? vn : 2 * vn;
    double t_th, e_th, Jabs;
    dem_verify_oscillator(pp->Y, reff, meff, e, vrel, &t_th, &e_th, &Jabs, NULL);
    double Jt = mu * Jabs;
    double vt_th = vt - Jt / m;
    double vn_th = e_th * vn;
    double w_th = 2.5 * Jt / (m * r);
    double ang_th = atan2(vt_th, vn_th) * 180.0 / M_PI;
    double ang = atan2(io.vt, io.vn_after) * 180.0 / M_PI;
    /* sliding throughout: the contact point never sticks */
    int sliding = vt - 3.5 * Jt / m > 0.0;
    char name[64], note[160];
    const char *kind = wall ? "wall" : "sphere";
    snprintf(name, sizeof name, "oblique.%s.rebound_angle.%g", kind, angles[k]);
    snprintf(note, sizeof note,
             "Chung & Ooi 2011 test %d, gross sliding%s (mu = %g, e = %g): rigid-body "
             "impulse theory",
             wall ? 4 : 5, sliding ? "" : " NOT reached", mu, e);
    if ((rc = dem_verify_emit(c, name, "rebound angle (deg)", ang, ang_th, 0.02, note)))
        return rc;
    snprintf(name, sizeof name, "oblique.%s.omega.%g", kind, angles[k]);
    return dem_verify_emit(c, name, "angular velocity (rad/s)", fabs(io.omega), w_th, 0.02, note);
}

static int verify_oblique(dem_verify_ctx *c, core_error *err)
{
    return impact_cases(c, 1, sizeof kObliqueAngles / sizeof *kObliqueAngles, oblique_case, err);
}

/* ---- normal impact, linear spring-dashpot ("hooke") ------------------------- */

/* The contact law "hooke" (contact_hooke.c) is a linear oscillator
 * m* d'' + c d' + k d = 0 from d = 0, d' = v: the contact, which ends when
 * the overlap does, lasts t_c = pi / sqrt(k/m* - (c/2m*)^2) and rebounds with
 * exp(-(c/2m*) t_c), at any speed.  k and c as LIGGGHTS's
 * normal_model_hooke.h makes them from the material and the characteristic
 * velocity v_c: k = 16/15 sqrt(R*) Y* (15 m* v_c^2 / (16 sqrt(R*) Y*))^(1/5),
 * c = sqrt(4 m* k ln^2 e / (ln^2 e + pi^2)). */
static const struct {
    double e, v0;
} kHookeCases[] = {{1.0, 0.5}, {0.1, 0.5}, {0.3, 0.5}, {0.5, 0.5}, {0.9, 0.5}, {0.5, 2.0}};

static int hooke_case(dem_verify_ctx *c, dem_world **wp, int wall, size_t k, core_error *err)
{
    const double r = 0.002;
    const double e = kHookeCases[k].e, v0 = kHookeCases[k].v0;
    int rc;
    if ((rc = impact_world(wp, "hooke", 5e6, e, 0.0, 0.002, err)))
        return rc;
    dem_world *w = *wp;
    if ((rc = head_on(w, wall, r, v0, err)))
        return rc;
    impact_out io;
    if ((rc = impact_run(w, wall, r, &io, err)))
        return rc;
    const double Y = w->pp[0][0].Y, vc = w->opt.v_impact;
    const double meff = io.meff, reff = io.reff;
    const double kn =
        (16.0 / 15.0) * sqrt(reff) * Y * pow(15.0 * meff * vc * vc / (16.0 * sqrt(reff) * Y), 0.2);
    const double le2 = log(e) * log(e);
    const double cn = sqrt(4.0 * meff * kn * le2 / (le2 + M_PI * M_PI));
    const double half = cn / (2.0 * meff);
    const double tc = M_PI / sqrt(kn / meff - half * half);
    const double e_th = exp(-half * tc);
    char name[64], note[160];
    const char *kind = wall ? "wall" : "sphere";
    const char *speed = v0 != 0.5 ? ".v2" : "";
    snprintf(name, sizeof name, "hooke.%s.duration.e%g%s", kind, e, speed);
    snprintf(note, sizeof note,
             "linear spring-dashpot: t_c = pi/sqrt(k/m* - (c/2m*)^2), k = %.4g N/m, "
             "v = %g m/s; dt = %.3g s",
             kn, wall ? v0 : 2 * v0, dem_world_get_dt(w));
    if ((rc = dem_verify_emit(c, name, "contact duration (s)", io.duration, tc, 0.01, note)))
        return rc;
    snprintf(name, sizeof name, "hooke.%s.restitution.e%g%s", kind, e, speed);
    snprintf(note, sizeof note, "linear spring-dashpot: e = exp(-(c/2m*) t_c) (nominal e = %g)", e);
    return dem_verify_emit(c, name, "restitution", io.vn_after / v0, e_th, 0.01, note);
}

static int verify_hooke(dem_verify_ctx *c, core_error *err)
{
    return impact_cases(c, 0, sizeof kHookeCases / sizeof *kHookeCases, hooke_case, err);
}

/* ---- registry ------------------------------------------------------------- */

typedef struct verify_group {
    const char *name;
    int (*run)(dem_verify_ctx *c, core_error *err);
} verify_group;

/* The groups in the order `suffsim verify` runs them. */
#define VERIFY_GROUPS(X)                                                                           \
    X(impact, verify_impact)                                                                       \
    X(hooke, verify_hooke)                                                                         \
    X(oblique, verify_oblique)                                                                     \
    X(energy, dem_verify_energy)                                                                   \
    X(column, dem_verify_column)                                                                   \
    X(pour, dem_verify_pour)                                                                       \
    X(extremes, dem_verify_extremes)                                                               \
    /* end of the list */

#define VERIFY_GROUP(name, fn) {#name, fn},
static const verify_group kGroups[] = {VERIFY_GROUPS(VERIFY_GROUP)};
#define VERIFY_NAME(name, fn) #name,
static const char *const kGroupNames[] = {VERIFY_GROUPS(VERIFY_NAME) NULL};

const char *const *dem_verify_groups(void)
{
    return kGroupNames;
}

int dem_verify_run(const char *group, int full, dem_verify_sink sink, void *ctx, int *failed,
                   core_error *err)
{
    dem_verify_ctx c = {sink, ctx, full, 0};
    int found = 0, rc = CORE_OK;
    for (size_t i = 0; i < sizeof kGroups / sizeof *kGroups; i++) {
        if (group && strcmp(group, kGroups[i].name) != 0)
            continue;
        found = 1;
        if ((rc = kGroups[i].run(&c, err)))
            break;
    }
    if (!found && !rc) {
        char known[256];
        size_t len = 0;
        known[0] = '\0';
        for (size_t i = 0; kGroupNames[i] && len < sizeof known; i++)
            len += (size_t)snprintf(known + len, sizeof known - len, "%s%s", i ? ", " : "",
                                    kGroupNames[i]);
        rc = core_error_set(err, CORE_EINVAL, "unknown verification group '%s' (known: %s)", group,
                            known);
    }
    if (failed)
        *failed = c.failed;
    return rc;
}
