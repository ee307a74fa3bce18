/*
 * compact.c - compaction of a poured bed by a disc plate, the two ways the
 * thesis's scripts and tests did it (appendix B.1, section 6.4.1): by
 * stress (a servo holds the plate at a target force, as LIGGGHTS
 * mesh/surface/stress/servo without its integral term) and by displacement
 * (the plate driven down a set distance at a set speed and then held, the
 * KGV-1 Semar scripts' move/mesh linear); and unloading afterwards.
 */
#include "pack_internal.h"

#include <math.h>
#include <string.h>

int pack_compaction_active(const pack_compaction *c)
{
    if (c->method && strcmp(c->method, "displacement") == 0)
        return c->distance > 0.0;
    return c->stress > 0.0;
}

static int is_displacement(const pack_compaction *c)
{
    return c->method && strcmp(c->method, "displacement") == 0;
}

static void series(const pack_monitor *m, const char *name, double t, double v)
{
    if (m->series)
        m->series(m->ctx, name, t, v);
}

/* The plate's force and position into the series; returns the compressive
 * force (particles push the plate up: +z). */
static double plate_sample(dem_world *w, const pack_pour_options *o, int pid)
{
    double f[3], z;
    dem_world_get_wall(w, pid, f, &z, NULL);
    double t = dem_world_get_time(w);
    series(&o->monitor, "plate_force", t, f[2]);
    series(&o->monitor, "plate_z", t, -z); /* position along the -z normal: z = -(p.n) */
    return f[2];
}

/* Step with the servo plate pid holding `target` Pa until the plate stress
 * is within the tolerance (a fraction of the compaction stress) and the bed
 * has settled; the plate's force and position go to the series.  target 0:
 * unloading.  Once the stress is within the tolerance the plate is held
 * where it is while the bed settles (a servo that keeps correcting by
 * micrometres shakes the skeleton, and the fines rattling in its pores then
 * never come to rest); if the stress drifts out of the tolerance, the servo
 * takes over again. */
static int hold_plate(dem_world *w, const pack_pour_options *o, int pid, double target,
                      double *plate_stress, uint64_t *steps, core_error *err)
{
    const double R = 0.5 * o->container_diameter, area = M_PI * R * R;
    const double tol = o->compaction.tolerance * o->compaction.stress;
    pack_frame local, *f = pack_frame_of(o->cursor, &local, PACK_FRAME_HOLD, err);
    if (!f)
        return err->code;
    int rc = CORE_OK;
    if (f->phase == 0) { /* i[0]: the plate held still */
        f->t0 = dem_world_get_time(w);
        f->i[0] = 0;
        rc = dem_world_set_wall_servo(w, pid, 1, err);
        f->phase = 1;
        pack_note_settle(o->cursor, 1, 0.0, 0.0);
    }
    while (!rc) {
        if ((rc = pack_step_block(w, o, steps, err)))
            break;
        double fc = plate_sample(w, o, pid);
        double t = dem_world_get_time(w);
        double v = pack_veq(w, o->settle_exclude);
        pack_note_settle(o->cursor, 0, v, o->settle_speed);
        int within = fabs(fc / area - target) < tol;
        if (t - f->t0 >= o->settle_tmin && within && v < o->settle_speed) {
            *plate_stress = fc / area;
            break;
        }
        if (within != f->i[0] && (rc = dem_world_set_wall_servo(w, pid, !within, err)))
            break;
        f->i[0] = within;
        if (t - f->t0 > o->max_time) {
            if (target > 0)
                rc = core_error_set(err, CORE_EFAIL,
                                    "compaction did not reach %g Pa within %g s (plate stress %g "
                                    "Pa, v_eq %.3g m/s)",
                                    target, o->max_time, fc / area, v);
            else
                rc = core_error_set(err, CORE_EFAIL,
                                    "unloading did not settle within %g s (plate stress %g Pa, "
                                    "v_eq %.3g m/s)",
                                    o->max_time, fc / area, v);
        }
    }
    pack_frame_done(o->cursor, f);
    return rc;
}

/* The servo's gain g (m/s per N): full speed at zero force for large
 * targets, but stable.  The plate force answers the plate speed at once
 * through the contact damping gamma_n, so g gamma_n < 1 or the servo flips
 * sign every step; and g k dt < 0.2 for the contact stiffness k.  Both at
 * the target force on the largest particle (Hertz F = K d^1.5, K = 4/3 E*
 * sqrt(r); S_n = 2 E* sqrt(r d); gamma_n = 2 sqrt(5/6) |beta| sqrt(S_n m),
 * the LIGGGHTS damping), k shared by about N = (R / r_max)^2 top particles.
 * This is the first guess only: the engine caps the gain further by the
 * damping and stiffness of all the contacts the plate has (wall.c). */
static double servo_gain(const dem_world *w, const pack_pour_options *o, double target, double rmax,
                         double density)
{
    const double R = 0.5 * o->container_diameter;
    double estar = o->material.youngs / (2.0 * (1.0 - o->material.poisson * o->material.poisson));
    double K = 4.0 / 3.0 * estar * sqrt(rmax);
    double ntop = (R / rmax) * (R / rmax);
    if (ntop < 1)
        ntop = 1;
    double k_est = 1.5 * pow(K, 2.0 / 3.0) * cbrt(target) * pow(ntop, 2.0 / 3.0);
    double d_t = pow(target / K, 2.0 / 3.0);
    double s_n = 2.0 * estar * sqrt(rmax * d_t);
    double le = log(o->material.restitution);
    double beta = fabs(le) / sqrt(le * le + M_PI * M_PI);
    double mmax = density * 4.0 / 3.0 * M_PI * rmax * rmax * rmax;
    double gamma = 2.0 * sqrt(5.0 / 6.0) * beta * sqrt(s_n * mmax);
    double g = o->compaction.plate_speed / target;
    g = fmin(g, 0.2 / (k_est * dem_world_get_dt(w)));
    if (gamma > 0)
        g = fmin(g, 0.3 / gamma);
    return g;
}

/* By displacement: down `distance` at `speed`, then held where it is while
 * the bed settles under it.  Its frame: phase 1 driving (u[0] steps left),
 * 2 held (t0 its start). */
static int drive_plate(dem_world *w, const pack_pour_options *o, int pid, double *plate_stress,
                       uint64_t *steps, core_error *err)
{
    const pack_compaction *c = &o->compaction;
    const double R = 0.5 * o->container_diameter, area = M_PI * R * R;
    pack_frame local, *f = pack_frame_of(o->cursor, &local, PACK_FRAME_DRIVE, err);
    if (!f)
        return err->code;
    int rc = CORE_OK;
    if (f->phase == 0) {
        double v[3] = {0.0, 0.0, -c->speed};
        rc = dem_world_set_wall_velocity(w, pid, v, err);
        f->u[0] = pack_steps_for(w, c->distance / c->speed);
        f->phase = 1;
    }
    uint64_t every = o->settle_every ? o->settle_every : 1000;
    while (!rc && f->phase == 1 && f->u[0] > 0) {
        uint64_t k = f->u[0] < every ? f->u[0] : every;
        if (pack_stop_requested(&o->monitor)) {
            rc = pack_stop_here(o->cursor, &o->monitor, w, err);
            break;
        }
        if ((rc = pack_safe_point(o->cursor, &o->monitor, w, 0, err)))
            break;
        if ((rc = dem_world_step(w, k, err))) {
            if (rc == CORE_EFAIL)
                pack_hint(err, rc,
                          "while the plate was driven down by displacement: a shorter "
                          "compaction.distance, a slower compaction.speed or a stiffer "
                          "material.youngs_modulus helps");
            break;
        }
        *steps += k;
        f->u[0] -= k;
        plate_sample(w, o, pid);
    }
    if (!rc && f->phase == 1) {
        double zero[3] = {0.0, 0.0, 0.0};
        rc = dem_world_set_wall_velocity(w, pid, zero, err);
        f->t0 = dem_world_get_time(w);
        f->phase = 2;
    }
    while (!rc) {
        if ((rc = pack_step_block(w, o, steps, err)))
            break;
        double fc = plate_sample(w, o, pid);
        double t = dem_world_get_time(w), ve = pack_veq(w, o->settle_exclude);
        pack_note_settle(o->cursor, 0, ve, o->settle_speed);
        if (t - f->t0 >= o->settle_tmin && ve < o->settle_speed) {
            *plate_stress = fc / area;
            break;
        }
        if (t - f->t0 > o->max_time) {
            char why[400];
            rc = core_error_set(err, CORE_EFAIL,
                                "the bed did not settle under the held plate within %g s (plate "
                                "stress %g Pa, v_eq %.3g m/s): %s",
                                o->max_time, fc / area, ve,
                                pack_unsettled_why(w, o->settle_speed, why, sizeof why));
        }
    }
    pack_frame_done(o->cursor, f);
    return rc;
}

int pack_compact(dem_world *w, const pack_pour_options *o, int mid, double rmax, double density,
                 double *plate_stress, int *plate_id, double *travel, uint64_t *steps,
                 core_error *err)
{
    const pack_compaction *c = &o->compaction;
    const double R = 0.5 * o->container_diameter;
    const int disp = is_displacement(c);
    pack_frame local, *f = pack_frame_of(o->cursor, &local, PACK_FRAME_COMPACT, err);
    if (!f)
        return err->code;
    int rc = CORE_OK;
    if (f->phase == 0) { /* the plate added: i[0] its id, d[0] where it started */
        dem_wall_spec plate = DEM_WALL_SPEC_INIT;
        plate.point[2] = pack_top_of_bed(w) + (disp ? c->start : 0.0);
        plate.normal[2] = -1.0;
        plate.radius = R;
        plate.material = mid + 1; /* the walls' material (pack_world_open) */
        if (!disp) {
            double target = c->stress * M_PI * R * R;
            plate.motion = DEM_WALL_SERVO;
            plate.target_force = target;
            plate.servo_vmax = c->plate_speed;
            plate.servo_gain = servo_gain(w, o, target, rmax, density);
        } else if (!(c->speed > 0.0) || !(c->distance > 0.0) || c->start < 0.0) {
            rc = core_error_set(err, CORE_EINVAL,
                                "compaction by displacement needs distance > 0, speed > 0 and "
                                "start >= 0 (found %g m, %g m/s, %g m)",
                                c->distance, c->speed, c->start);
        }
        int pid = -1;
        if (!rc)
            rc = dem_world_add_wall(w, &plate, &pid, err);
        f->i[0] = pid;
        if (!rc)
            dem_world_get_wall(w, pid, NULL, &f->d[0], NULL);
        f->phase = 1;
    }
    int pid = (int)f->i[0];
    if (!rc)
        rc = disp ? drive_plate(w, o, pid, plate_stress, steps, err)
                  : hold_plate(w, o, pid, c->stress, plate_stress, steps, err);
    if (!rc) {
        if (plate_id)
            *plate_id = pid;
        if (travel) {
            double z1;
            dem_world_get_wall(w, pid, NULL, &z1, NULL);
            *travel = z1 - f->d[0]; /* position along the plate's -z normal: down is positive */
        }
    }
    pack_frame_done(o->cursor, f);
    return rc;
}

int pack_unload(dem_world *w, const pack_pour_options *o, int pid, uint64_t *steps, core_error *err)
{
    pack_frame local, *f = pack_frame_of(o->cursor, &local, PACK_FRAME_UNLOAD, err);
    if (!f)
        return err->code;
    int rc = CORE_OK, disp = is_displacement(&o->compaction);
    if (f->phase == 0) {
        /* a plate held by displacement is simply taken off; a servo plate's
         * target becomes 0, so it rises until it no longer presses */
        rc =
            disp ? dem_world_remove_wall(w, pid, err) : dem_world_set_wall_target(w, pid, 0.0, err);
        f->phase = 1;
    }
    double stress;
    if (!rc)
        rc = disp ? pack_settle(w, o, steps, err) : hold_plate(w, o, pid, 0.0, &stress, steps, err);
    pack_frame_done(o->cursor, f);
    return rc;
}
