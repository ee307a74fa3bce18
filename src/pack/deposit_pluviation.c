/*
 * deposit_pluviation.c - deposition method `pluviation`: a rain of the
 * grains (in random order) at `rate` kg/s released at `velocity` from a
 * slab drop_height above the current surface of the bed (the surface of the
 * grains at rest, pack_bed_surface), as air pluviation of sands is done
 * (e.g. Rad & Tumay 1987): the impact speed stays near
 * sqrt(v0^2 + 2 g drop_height), whatever the height of the bed, which lowers
 * the overlaps of soft materials and lets a grain find its place before the
 * next lands on it.  Every batch is inserted when the last has fallen
 * through the slab (two D_max thick).
 */
#include "pack_internal.h"

#include <math.h>
#include <string.h>

static int pluviation_run(pack_deposit_ctx *c, core_error *err)
{
    const pack_pour_options *o = c->o;
    const pack_deposition *d = c->d;
    const double R = 0.5 * o->container_diameter, g = 9.81;
    if (!(d->pluviation.rate > 0.0) || d->pluviation.drop_height < 0.0 ||
        d->pluviation.velocity < 0.0 || !(d->pluviation.fill > 0.0))
        return core_error_set(err, CORE_EINVAL,
                              "deposition.pluviation needs rate > 0, drop_height >= 0, velocity "
                              ">= 0 and fill > 0 (found %g kg/s, %g m, %g m/s, %g)",
                              d->pluviation.rate, d->pluviation.drop_height, d->pluviation.velocity,
                              d->pluviation.fill);
    const double slab = 2.0 * c->dmax;
    const double dtb = pack_fall_time(slab, d->pluviation.velocity, g);
    const double vslab = M_PI * R * R * slab;
    const double batch_fraction = d->pluviation.rate * dtb / c->density / vslab;
    if (batch_fraction > d->pluviation.fill)
        return core_error_set(err, CORE_EINVAL,
                              "deposition.pluviation: %g kg/s puts %.3g kg (solid fraction %.3g) "
                              "into the release slab every %.3g s, more than its fill %g: a lower "
                              "rate helps",
                              d->pluviation.rate, d->pluviation.rate * dtb, batch_fraction, dtb,
                              d->pluviation.fill);
    c->stats->speed_bound = sqrt(d->pluviation.velocity * d->pluviation.velocity +
                                 2.0 * g * (d->pluviation.drop_height + slab + c->dmax));
    pack_rain rain;
    memset(&rain, 0, sizeof rain);
    rain.region.region = DEM_REGION_CYLINDER;
    rain.region.radius = R;
    rain.region.hi[2] = slab;
    rain.region.seed = o->seed;
    rain.rate = d->pluviation.rate;
    rain.interval = dtb;
    rain.velocity = d->pluviation.velocity;
    rain.above_surface = 1;
    rain.above_surface_by = d->pluviation.drop_height;
    rain.sub = 2;
    pack_frame local, *f = pack_frame_of(o->cursor, &local, PACK_FRAME_METHOD, err);
    if (!f)
        return err->code;
    int rc = CORE_OK;
    if (f->phase == 0) { /* 0 raining, 1 the last grains falling, 2 settling */
        rc = pack_deposit_rain(c, &rain, err);
        f->phase = 1;
    }
    /* the last grains land before the settling check starts */
    if (!rc && f->phase == 1) {
        double tf = pack_fall_time(d->pluviation.drop_height + slab, d->pluviation.velocity, g);
        rc = pack_deposit_step(c, pack_steps_for(c->w, tf), 20, err);
        f->phase = 2;
    }
    if (!rc)
        rc = pack_deposit_settle(c, err);
    pack_frame_done(o->cursor, f);
    return rc;
}

const pack_deposit_method pack_deposit_pluviation = {
    "pluviation", "a rain at a mass rate from a fixed drop height above the bed surface",
    pluviation_run};
