/*
 * deposit.c - the registry of deposition methods (how the grains reach the
 * container: one file deposit_<name>.c each, and one line of kMethods
 * below) and what the methods share: a random order of the grains, batches
 * inserted with a start velocity, the surface of a bed still being rained
 * on, and stepping that keeps the fastest grain.
 */
#include "pack_internal.h"

#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <string.h>

extern const pack_deposit_method pack_deposit_cloud;
extern const pack_deposit_method pack_deposit_stream;
extern const pack_deposit_method pack_deposit_tube;
extern const pack_deposit_method pack_deposit_pluviation;
extern const pack_deposit_method pack_deposit_layers;

static const pack_deposit_method *const kMethods[] = {
    &pack_deposit_cloud,      &pack_deposit_stream, &pack_deposit_tube,
    &pack_deposit_pluviation, &pack_deposit_layers,
};
#define NMETHODS (sizeof kMethods / sizeof kMethods[0])

const pack_deposit_method *pack_deposit_find(const char *name)
{
    if (!name)
        name = "cloud";
    for (size_t i = 0; i < NMETHODS; i++)
        if (strcmp(kMethods[i]->name, name) == 0)
            return kMethods[i];
    return NULL;
}

const char *const *pack_deposition_methods(void)
{
    static const char *names[NMETHODS + 1];
    for (size_t i = 0; i < NMETHODS; i++)
        names[i] = kMethods[i]->name;
    names[NMETHODS] = NULL;
    return names;
}

const char *pack_deposition_summary(const char *method)
{
    const pack_deposit_method *m = pack_deposit_find(method);
    return m ? m->summary : NULL;
}

int pack_deposit_run(pack_deposit_ctx *c, core_error *err)
{
    const pack_deposit_method *m = pack_deposit_find(c->d->method);
    if (!m) {
        char known[128];
        size_t at = 0;
        for (size_t i = 0; i < NMETHODS && at < sizeof known; i++)
            at += (size_t)snprintf(known + at, sizeof known - at, "%s%s", i ? ", " : "",
                                   kMethods[i]->name);
        return core_error_set(err, CORE_EINVAL, "unknown deposition method '%s' (known: %s)",
                              c->d->method, known);
    }
    /* assigned, not accumulated: a resumed deposition passes here again */
    double mmax = 0.0, mtot = 0.0;
    for (size_t i = 0; i < c->n; i++) {
        double mi = c->density * 4.0 / 3.0 * M_PI * c->r[i] * c->r[i] * c->r[i];
        mmax = fmax(mmax, mi);
        mtot += mi;
    }
    c->stats->grain_mass_max = mmax;
    c->stats->mass_total = mtot;
    return m->run(c, err);
}

int pack_deposit_shuffled(const pack_deposit_ctx *c, uint64_t sub, size_t **order, core_error *err)
{
    size_t *o = core_malloc((c->n ? c->n : 1) * sizeof *o);
    if (!o) {
        /* the code itself, not core_error_set's result (the same value):
         * the static analyzer does not see into error.c */
        core_error_set(err, CORE_ENOMEM, "out of memory for %zu grains", c->n);
        return CORE_ENOMEM;
    }
    for (size_t i = 0; i < c->n; i++)
        o[i] = i;
    core_rng rng;
    core_rng_init(&rng, c->o->seed, core_rng_substream(c->stream, sub));
    for (size_t i = c->n; i > 1; i--) { /* Fisher-Yates */
        size_t j = (size_t)floor(core_rng_uniform(&rng) * (double)i);
        if (j >= i)
            j = i - 1;
        size_t t = o[i - 1];
        o[i - 1] = o[j];
        o[j] = t;
    }
    *order = o;
    return CORE_OK;
}

int pack_deposit_batch(pack_deposit_ctx *c, const dem_insert_spec *region, const size_t *idx,
                       size_t m, double v0, unsigned char *placed, double *mass, core_error *err)
{
    if (m == 0)
        return CORE_OK;
    double *r = core_malloc(m * sizeof *r);
    int *f = core_malloc(m * sizeof *f), *mats = core_malloc(m * sizeof *mats);
    int rc = CORE_OK;
    if (!r || !f || !mats) {
        rc = core_error_set(err, CORE_ENOMEM, "out of memory for a batch of %zu grains", m);
        goto out;
    }
    for (size_t k = 0; k < m; k++) {
        size_t i = idx ? idx[k] : k;
        r[k] = c->r[i];
        f[k] = c->frac[i];
        mats[k] = c->mid;
    }
    dem_particles p;
    dem_world_get_particles(c->w, &p);
    uint64_t first = 0; /* ids are given in order of addition, from 0 */
    for (size_t i = 0; i < p.n; i++)
        if (p.id[i] + 1 > first)
            first = p.id[i] + 1;
    size_t got = 0;
    rc = placed ? dem_world_insert_some(c->w, region, m, r, mats, f, placed, &got, err)
                : dem_world_insert(c->w, region, m, r, mats, f, &got, err);
    if (rc)
        goto out;
    for (size_t k = 0; k < m; k++)
        if (!placed || placed[k])
            *mass += c->density * 4.0 / 3.0 * M_PI * r[k] * r[k] * r[k];
    if (v0 != 0.0) {
        double v[3] = {0.0, 0.0, -v0};
        for (uint64_t id = first; id < first + got; id++)
            if ((rc = dem_world_set_velocity(c->w, id, v, NULL, err)))
                goto out;
    }
out:
    core_free(r);
    core_free(f);
    core_free(mats);
    return rc;
}

/* The rain's frame: phase 1 before batch u[0] is inserted, 2 while its
 * interval is stepped, 3 done; u[1] the next grain of the order, u[2] the
 * grains waiting (bytes: their indices), d[0] the mass placed, d[1] the mass
 * taken from the order, i[0] whether the log was warned, t0 the start. */
enum { RAIN_INSERT = 1, RAIN_STEP, RAIN_DONE };

int pack_deposit_rain(pack_deposit_ctx *c, const pack_rain *rain, core_error *err)
{
    const pack_pour_options *o = c->o;
    size_t *order = NULL;
    unsigned char *placed = NULL;
    pack_frame local, *f = pack_frame_of(o->cursor, &local, PACK_FRAME_RAIN, err);
    if (!f)
        return err->code;
    int rc = pack_deposit_shuffled(c, rain->sub, &order, err);
    if (!rc)
        rc = pack_frame_bytes(f, (c->n ? c->n : 1) * sizeof(size_t), err);
    if (!rc && !(placed = core_malloc(c->n ? c->n : 1))) {
        rc = CORE_ENOMEM;
        core_error_set(err, rc, "out of memory for %zu grains", c->n);
    }
    if (rc)
        goto out;
    if (f->phase == 0) {
        f->t0 = dem_world_get_time(c->w);
        f->phase = RAIN_INSERT;
    }
    const double g = 9.81;
    const uint64_t nb = pack_steps_for(c->w, rain->interval);
    size_t *pend = (size_t *)f->bytes;
    while (f->phase != RAIN_DONE) {
        if (f->phase == RAIN_INSERT) {
            size_t k = (size_t)f->u[0], next = (size_t)f->u[1], npend = (size_t)f->u[2];
            if (next >= c->n && npend == 0) {
                f->phase = RAIN_DONE;
                break;
            }
            /* the grains left over from the last batch first, then new ones
             * until the mass due by the end of this interval (to half a
             * grain) */
            double due = rain->rate * (double)(k + 1) * rain->interval;
            double m = f->d[1];
            while (next < c->n) {
                double rr = c->r[order[next]];
                double mi = c->density * 4.0 / 3.0 * M_PI * rr * rr * rr;
                if (m + 0.5 * mi > due)
                    break;
                m += mi;
                pend[npend++] = order[next++];
            }
            f->d[1] = m;
            dem_insert_spec ins = rain->region;
            if (rain->above_surface) {
                double z = pack_bed_surface(c->w, 0.5 * o->container_diameter, c->dmax,
                                            0.05 * sqrt(2.0 * g * c->dmax)) +
                           rain->above_surface_by;
                double h = rain->region.hi[2] - rain->region.lo[2];
                ins.lo[2] = z;
                ins.hi[2] = z + h;
            }
            ins.stream = core_rng_substream(c->stream, 100 + k);
            if ((rc = pack_deposit_batch(c, &ins, pend, npend, rain->velocity, placed, &f->d[0],
                                         err)))
                goto out;
            size_t keep = 0;
            for (size_t q = 0; q < npend; q++)
                if (!placed[q])
                    pend[keep++] = pend[q];
            npend = keep;
            f->u[1] = next;
            f->u[2] = npend;
            double t = dem_world_get_time(c->w);
            double lag = fabs(
                f->d[0] - fmin(rain->rate * (t - f->t0 + rain->interval), c->stats->mass_total));
            if (lag > c->stats->mass_lag_max)
                c->stats->mass_lag_max = lag;
            if (npend > 0 && !f->i[0]) {
                core_log(CORE_LOG_WARN,
                         "deposition %s: the insertion region is full; %zu grains wait for the "
                         "next batch, so the mass lags the rate %g kg/s (a lower rate or a "
                         "larger region helps)",
                         c->d->method, npend, rain->rate);
                f->i[0] = 1;
            }
            if (o->monitor.series)
                o->monitor.series(o->monitor.ctx, "inserted_mass", t - f->t0, f->d[0]);
            c->stats->batches++;
            f->phase = RAIN_STEP;
        }
        if ((rc = pack_deposit_step(c, nb, 20, err)))
            goto out;
        if (++f->u[0] > 100000) {
            rc = core_error_set(err, CORE_EFAIL,
                                "deposition %s: grains still wait after 100000 batches (the "
                                "insertion region cannot take them)",
                                c->d->method);
            goto out;
        }
        f->phase = RAIN_INSERT;
    }
    c->stats->placing_time = dem_world_get_time(c->w) - f->t0;
out:
    pack_frame_done(o->cursor, f);
    core_free(order);
    core_free(placed);
    return rc;
}

int pack_deposit_rain_settle(pack_deposit_ctx *c, const pack_rain *rain, double fall,
                             core_error *err)
{
    const pack_pour_options *o = c->o;
    pack_frame local, *f = pack_frame_of(o->cursor, &local, PACK_FRAME_METHOD, err);
    if (!f)
        return err->code;
    int rc = CORE_OK;
    if (f->phase == 0) {
        rc = pack_deposit_rain(c, rain, err);
        f->phase = 1;
    }
    /* the last grains land before the settling check starts */
    if (!rc && f->phase == 1 && fall >= 0.0) {
        rc = pack_deposit_step(c, pack_steps_for(c->w, fall), 20, err);
        f->phase = 2;
    }
    if (!rc)
        rc = pack_deposit_settle(c, err);
    pack_frame_done(o->cursor, f);
    return rc;
}

int pack_rain_fits(const pack_deposit_ctx *c, const char *method, double rate, double dtb,
                   double volume, double fill, const char *into, const char *helps, core_error *err)
{
    const double batch_fraction = rate * dtb / c->density / volume;
    if (batch_fraction > fill)
        return core_error_set(err, CORE_EINVAL,
                              "deposition.%s: %g kg/s puts %.3g kg (solid fraction %.3g) into %s "
                              "every %.3g s, more than its fill %g: %s helps",
                              method, rate, rate * dtb, batch_fraction, into, dtb, fill, helps);
    return CORE_OK;
}

double pack_deposit_volume(const pack_deposit_ctx *c, double *rmax)
{
    double vs = 0.0;
    *rmax = 0.0;
    for (size_t i = 0; i < c->n; i++) {
        vs += 4.0 / 3.0 * M_PI * c->r[i] * c->r[i] * c->r[i];
        *rmax = fmax(*rmax, c->r[i]);
    }
    return vs;
}

void pack_deposit_cylinder(const pack_deposit_ctx *c, double R, double lo, double hi,
                           dem_insert_spec *ins)
{
    memset(ins, 0, sizeof *ins);
    ins->region = DEM_REGION_CYLINDER;
    ins->radius = R;
    ins->lo[2] = lo;
    ins->hi[2] = hi;
    ins->seed = c->o->seed;
    ins->stream = c->stream;
}

/* The grains slower than v_rest, for dem_bed_height_of. */
typedef struct resting_grains {
    dem_particles p;
    double v2; /* v_rest^2 */
} resting_grains;

static int resting_sphere_top(const void *ctx, size_t i, double *x, double *y, double *top)
{
    const resting_grains *g = ctx;
    const dem_particles *p = &g->p;
    *x = p->x[i][0];
    *y = p->x[i][1];
    *top = p->x[i][2] + p->radius[i];
    return !(p->v[i][0] * p->v[i][0] + p->v[i][1] * p->v[i][1] + p->v[i][2] * p->v[i][2] >= g->v2);
}

double pack_bed_surface(const dem_world *w, double R, double cell, double v_rest)
{
    resting_grains g;
    dem_world_get_particles(w, &g.p);
    g.v2 = v_rest * v_rest;
    return dem_bed_height_of(g.p.n, resting_sphere_top, &g, 0.0, 0.0, R, cell);
}

double pack_speed_max(const dem_world *w)
{
    dem_particles p;
    dem_world_get_particles(w, &p);
    double v2 = 0.0;
    for (size_t i = 0; i < p.n; i++)
        v2 = fmax(v2, p.v[i][0] * p.v[i][0] + p.v[i][1] * p.v[i][1] + p.v[i][2] * p.v[i][2]);
    return sqrt(v2);
}

int pack_deposit_step(pack_deposit_ctx *c, uint64_t nsteps, uint64_t block, core_error *err)
{
    pack_frame local, *f = pack_frame_of(c->o->cursor, &local, PACK_FRAME_STEPS, err);
    if (!f)
        return err->code;
    if (f->phase == 0) { /* u[0]: the steps left */
        f->u[0] = nsteps;
        f->phase = 1;
    }
    if (block == 0)
        block = 1;
    int rc = CORE_OK;
    while (f->u[0] > 0) {
        uint64_t k = f->u[0] < block ? f->u[0] : block;
        if (pack_stop_requested(&c->o->monitor)) {
            rc = pack_stop_here(c->o->cursor, &c->o->monitor, c->w, err);
            break;
        }
        if ((rc = pack_safe_point(c->o->cursor, &c->o->monitor, c->w, 0, err)) ||
            (rc = dem_world_step(c->w, k, err)))
            break;
        *c->steps += k;
        f->u[0] -= k;
        double v = pack_speed_max(c->w);
        if (v > c->stats->impact_speed_max)
            c->stats->impact_speed_max = v;
    }
    pack_frame_done(c->o->cursor, f);
    return rc;
}

uint64_t pack_steps_for(const dem_world *w, double seconds)
{
    double dt = dem_world_get_dt(w);
    if (!(dt > 0.0) || !(seconds > 0.0))
        return 1;
    double k = floor(seconds / dt + 0.5);
    return k < 1.0 ? 1 : (uint64_t)k;
}

double pack_fall_time(double h, double v0, double g)
{
    /* h = v0 t + g t^2 / 2 */
    if (!(g > 0.0))
        return v0 > 0.0 ? h / v0 : INFINITY;
    return (-v0 + sqrt(v0 * v0 + 2.0 * g * h)) / g;
}

int pack_hint(core_error *err, int rc, const char *fmt, ...)
{
    size_t n = strnlen(err->msg, sizeof err->msg);
    if (n + 4 >= sizeof err->msg)
        return rc;
    err->msg[n++] = ' ';
    err->msg[n++] = '(';
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(err->msg + n, sizeof err->msg - n, fmt, ap);
    va_end(ap);
    n = strnlen(err->msg, sizeof err->msg);
    if (n + 1 < sizeof err->msg) {
        err->msg[n] = ')';
        err->msg[n + 1] = '\0';
    }
    return rc;
}

int pack_deposit_settle(pack_deposit_ctx *c, core_error *err)
{
    return pack_settle_tracking(c->w, c->o, c->steps, &c->stats->impact_speed_max, err);
}
