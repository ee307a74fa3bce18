/*
 * wall.c - wall types, found by name (adding one is a check/overlap pair of
 * functions and one line of kWallTypes), and the motion of walls: fixed,
 * constant velocity, or a servo that moves a plate along its normal to hold
 * a target force (a proportional controller, as LIGGGHTS fix
 * mesh/surface/stress/servo without its integral term, whose gain is capped
 * by the stiffness and damping of the plate's contacts so that it cannot
 * oscillate).
 */
#include "dem_internal.h"

#include <stdio.h>
#include <string.h>

/* The servo's loop gain per step, g (gamma + S dt): below 1, see below. */
#define DEM_SERVO_LOOP_GAIN 0.5

static int plane_check(const dem_wall_spec *s, core_error *err)
{
    double nn = dem_dot(s->normal, s->normal);
    if (!(nn > 0.0) || !isfinite(nn))
        return core_error_set(err, CORE_EINVAL, "plane wall: the normal must be a non-zero vector");
    if (s->radius < 0.0)
        return core_error_set(err, CORE_EINVAL, "plane wall: disc radius must be >= 0");
    return CORE_OK;
}

/* Signed distance from the plane along n; a disc (radius > 0) touches only
 * spheres whose centre projects inside it, and from both sides: it is a
 * thin plate, as LIGGGHTS's mesh plates are, so that a grain above a
 * compaction plate rests on it (a one-sided disc pushed it through with an
 * overlap of its whole distance).  A sphere whose centre is behind a disc
 * touches its back face (the side flips only at an overlap of r). */
static int plane_overlap(const dem_wall *wl, const double x[3], double r, double *delta,
                         double n[3])
{
    double d[3] = {x[0] - wl->p[0], x[1] - wl->p[1], x[2] - wl->p[2]};
    double h = dem_dot(d, wl->n), side = 1.0;
    if (wl->spec.radius > 0.0) {
        double q[3] = {d[0] - h * wl->n[0], d[1] - h * wl->n[1], d[2] - h * wl->n[2]};
        if (dem_dot(q, q) > wl->spec.radius * wl->spec.radius)
            return 0;
        if (h < 0.0)
            side = -1.0;
    }
    *delta = r - side * h;
    n[0] = side * wl->n[0];
    n[1] = side * wl->n[1];
    n[2] = side * wl->n[2];
    return 1;
}

static int cylinder_check(const dem_wall_spec *s, core_error *err)
{
    if (!(s->radius > 0.0))
        return core_error_set(err, CORE_EINVAL, "cylinder wall: radius must be > 0 (found %g)",
                              s->radius);
    if (s->normal[0] != 0.0 || s->normal[1] != 0.0 || !(s->normal[2] != 0.0))
        return core_error_set(err, CORE_EINVAL,
                              "cylinder wall: only a vertical axis (0, 0, 1) is supported");
    if (s->motion == DEM_WALL_SERVO)
        return core_error_set(err, CORE_EINVAL, "cylinder wall: servo motion is for plates");
    return CORE_OK;
}

/* Inside of a vertical cylinder: overlap r - (R - rho), normal towards the axis. */
static int cylinder_overlap(const dem_wall *wl, const double x[3], double r, double *delta,
                            double n[3])
{
    double dx = x[0] - wl->p[0], dy = x[1] - wl->p[1];
    double rho = sqrt(dx * dx + dy * dy);
    *delta = r - (wl->spec.radius - rho);
    if (rho > 0.0) {
        n[0] = -dx / rho;
        n[1] = -dy / rho;
    } else {
        n[0] = 1.0;
        n[1] = 0.0;
    }
    n[2] = 0.0;
    return 1;
}

static int tube_check(const dem_wall_spec *s, core_error *err)
{
    if (!(s->radius > 0.0) || !(s->length > 0.0))
        return core_error_set(err, CORE_EINVAL,
                              "tube wall: radius and length must be > 0 (found %g and %g m)",
                              s->radius, s->length);
    if (s->normal[0] != 0.0 || s->normal[1] != 0.0 || !(s->normal[2] > 0.0))
        return core_error_set(err, CORE_EINVAL,
                              "tube wall: only a vertical axis (0, 0, 1) is supported");
    if (s->motion == DEM_WALL_SERVO)
        return core_error_set(err, CORE_EINVAL, "tube wall: servo motion is for plates");
    return CORE_OK;
}

/* A thin two-sided tube: the sphere against the nearest point of the shell
 * segment rho = R, z0 <= z <= z0 + length (in the sphere's meridian
 * plane), which covers the inner face, the outer face and the two rims. */
static int tube_overlap(const dem_wall *wl, const double x[3], double r, double *delta, double n[3])
{
    double dx = x[0] - wl->p[0], dy = x[1] - wl->p[1];
    double rho = sqrt(dx * dx + dy * dy);
    double z0 = wl->p[2], z1 = z0 + wl->spec.length;
    double zc = x[2] < z0 ? z0 : x[2] > z1 ? z1 : x[2];
    double er0 = rho > 0.0 ? dx / rho : 1.0, er1 = rho > 0.0 ? dy / rho : 0.0;
    double dr = rho - wl->spec.radius, dz = x[2] - zc;
    double d = sqrt(dr * dr + dz * dz);
    if (!(d < r))
        return 0;
    *delta = r - d;
    if (d > 0.0) {
        n[0] = dr / d * er0;
        n[1] = dr / d * er1;
        n[2] = dz / d;
    } else { /* the centre on the shell itself: push it inwards */
        n[0] = -er0;
        n[1] = -er1;
        n[2] = 0.0;
    }
    return 1;
}

static const dem_wall_type kWallTypes[] = {
    {"plane", plane_check, plane_overlap},
    {"cylinder", cylinder_check, cylinder_overlap},
    {"tube", tube_check, tube_overlap},
};

/* "plane, cylinder, tube" for messages. */
static void wall_type_names(char *buf, size_t len)
{
    size_t at = 0;
    buf[0] = '\0';
    for (size_t i = 0; i < sizeof kWallTypes / sizeof *kWallTypes && at < len; i++)
        at += (size_t)snprintf(buf + at, len - at, "%s%s", i ? ", " : "", kWallTypes[i].name);
}

const dem_wall_type *dem_wall_type_find(const char *name, int *index)
{
    for (size_t i = 0; i < sizeof kWallTypes / sizeof *kWallTypes; i++)
        if (name && strcmp(kWallTypes[i].name, name) == 0) {
            if (index)
                *index = (int)i;
            return &kWallTypes[i];
        }
    return NULL;
}

const dem_wall_type *dem_wall_type_get(int index)
{
    return &kWallTypes[index];
}

int dem_world_add_wall(dem_world *w, const dem_wall_spec *spec, int *id, core_error *err)
{
    int type;
    if (!dem_wall_type_find(spec->type, &type)) {
        char known[128];
        wall_type_names(known, sizeof known);
        return core_error_set(err, CORE_EINVAL, "unknown wall type '%s' (known: %s)",
                              spec->type ? spec->type : "(null)", known);
    }
    if (w->nwalls >= DEM_MAX_WALLS)
        return core_error_set(err, CORE_ERANGE, "at most %d walls", DEM_MAX_WALLS);
    if (spec->material < 0 || spec->material >= w->nmat)
        return core_error_set(err, CORE_EINVAL, "wall material %d is not defined", spec->material);
    int rc = kWallTypes[type].check(spec, err);
    if (rc)
        return rc;
    if ((rc = dem_world_wall_slots(w, w->nwalls + 1, err)))
        return rc;
    if (spec->motion == DEM_WALL_SERVO && !(spec->servo_gain > 0.0 && spec->servo_vmax > 0.0))
        return core_error_set(err, CORE_EINVAL,
                              "servo plate: servo_gain and servo_vmax must be > 0");
    dem_wall *wl = &w->walls[w->nwalls];
    memset(wl, 0, sizeof *wl);
    wl->type = type;
    wl->spec = *spec;
    wl->spec.type = kWallTypes[type].name;
    double nn = sqrt(dem_dot(spec->normal, spec->normal));
    for (int k = 0; k < 3; k++) {
        wl->p[k] = spec->point[k];
        wl->n[k] = spec->normal[k] / nn;
        wl->v[k] = spec->motion == DEM_WALL_VELOCITY ? spec->velocity[k] : 0.0;
    }
    if (id)
        *id = w->nwalls;
    w->nwalls++;
    return CORE_OK;
}

/* Move every wall by one step.  The servo reads last step's force: the
 * compressive force on the plate is -F.n (particles push it against n). */
void dem_walls_move(dem_world *w, double dt)
{
    for (int i = 0; i < w->nwalls; i++) {
        dem_wall *wl = &w->walls[i];
        if (wl->spec.motion == DEM_WALL_SERVO) {
            double fc = -dem_dot(wl->force, wl->n);
            /* The plate's force answers its speed within the step: through
             * the contacts' damping (dF = gamma dv) and stiffness (dF = S
             * dv dt), summed over the contacts it has now.  With the gain
             * g, the force error obeys e_n = e_n-1 (1 - g (gamma + S dt))
             * + g gamma e_n-2, stable without oscillation while
             * g (gamma + S dt) <= DEM_SERVO_LOOP_GAIN < 1; a larger gain
             * (a fixed one, reckoned for one contact, on a plate that
             * touches fifty grains) flips the speed between +vmax and -vmax
             * every step and the plate stalls.  So the gain asked for is
             * the most the servo uses. */
            double g = wl->spec.servo_gain;
            double load = wl->damp + wl->stiff * dt;
            if (load > 0.0 && g * load > DEM_SERVO_LOOP_GAIN)
                g = DEM_SERVO_LOOP_GAIN / load;
            double vs = g * (wl->spec.target_force - fc);
            if (vs > wl->spec.servo_vmax)
                vs = wl->spec.servo_vmax;
            if (vs < -wl->spec.servo_vmax)
                vs = -wl->spec.servo_vmax;
            /* too little force: move into the particles (along +n) */
            for (int k = 0; k < 3; k++)
                wl->v[k] = vs * wl->n[k];
        }
        if (wl->spec.motion != DEM_WALL_FIXED)
            for (int k = 0; k < 3; k++)
                wl->p[k] += wl->v[k] * dt;
    }
}

int dem_world_set_wall_target(dem_world *w, int id, double target_force, core_error *err)
{
    if (id < 0 || id >= w->nwalls)
        return core_error_set(err, CORE_EINVAL, "no wall %d (the world has %d)", id, w->nwalls);
    if (!(w->walls[id].spec.servo_gain > 0.0))
        return core_error_set(err, CORE_EINVAL, "wall %d is not servo-controlled", id);
    if (!(target_force >= 0.0) || !isfinite(target_force))
        return core_error_set(err, CORE_EINVAL, "servo target force must be >= 0 (found %g N)",
                              target_force);
    w->walls[id].spec.target_force = target_force;
    return CORE_OK;
}

int dem_world_get_wall(const dem_world *w, int id, double force[3], double *position,
                       core_error *err)
{
    if (id < 0 || id >= w->nwalls)
        return core_error_set(err, CORE_EINVAL, "no wall %d (the world has %d)", id, w->nwalls);
    const dem_wall *wl = &w->walls[id];
    if (force)
        for (int k = 0; k < 3; k++)
            force[k] = wl->force[k];
    if (position)
        *position = dem_dot(wl->p, wl->n);
    return CORE_OK;
}

int dem_world_set_wall_velocity(dem_world *w, int id, const double v[3], core_error *err)
{
    if (id < 0 || id >= w->nwalls)
        return core_error_set(err, CORE_EINVAL, "no wall %d (the world has %d)", id, w->nwalls);
    dem_wall *wl = &w->walls[id];
    if (wl->spec.motion == DEM_WALL_SERVO || wl->spec.servo_gain > 0.0)
        return core_error_set(err, CORE_EINVAL, "wall %d is servo-controlled", id);
    if (!isfinite(v[0]) || !isfinite(v[1]) || !isfinite(v[2]))
        return core_error_set(err, CORE_EINVAL, "wall velocity must be finite");
    int moving = v[0] != 0.0 || v[1] != 0.0 || v[2] != 0.0;
    wl->spec.motion = moving ? DEM_WALL_VELOCITY : DEM_WALL_FIXED;
    for (int k = 0; k < 3; k++)
        wl->v[k] = wl->spec.velocity[k] = v[k];
    return CORE_OK;
}

int dem_world_remove_wall(dem_world *w, int id, core_error *err)
{
    if (id < 0 || id >= w->nwalls)
        return core_error_set(err, CORE_EINVAL, "no wall %d (the world has %d)", id, w->nwalls);
    memmove(&w->walls[id], &w->walls[id + 1], (size_t)(w->nwalls - id - 1) * sizeof *w->walls);
    w->nwalls--;
    /* every particle's wall histories move down with their walls */
    const size_t ws = (size_t)w->wstride;
    for (size_t i = 0; i < w->n; i++) {
        double(*h)[3] = &w->whist[i * ws];
        for (int k = id; k < w->nwalls; k++)
            memcpy(h[k], h[k + 1], sizeof h[k]);
        memset(h[w->nwalls], 0, sizeof h[w->nwalls]);
        if (w->wrhist) {
            double(*rh)[3] = &w->wrhist[i * ws];
            for (int k = id; k < w->nwalls; k++)
                memcpy(rh[k], rh[k + 1], sizeof rh[k]);
            memset(rh[w->nwalls], 0, sizeof rh[w->nwalls]);
        }
    }
    w->forces_valid = 0;
    w->ts_dirty = 1;
    w->e_ref_set = 0;
    return CORE_OK;
}

int dem_world_wall_count(const dem_world *w)
{
    return w->nwalls;
}

int dem_world_set_wall_servo(dem_world *w, int id, int on, core_error *err)
{
    if (id < 0 || id >= w->nwalls)
        return core_error_set(err, CORE_EINVAL, "no wall %d (the world has %d)", id, w->nwalls);
    dem_wall *wl = &w->walls[id];
    if (!(wl->spec.servo_gain > 0.0 && wl->spec.servo_vmax > 0.0))
        return core_error_set(err, CORE_EINVAL, "wall %d was not made a servo plate", id);
    wl->spec.motion = on ? DEM_WALL_SERVO : DEM_WALL_FIXED;
    wl->v[0] = wl->v[1] = wl->v[2] = 0.0;
    return CORE_OK;
}
