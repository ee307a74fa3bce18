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
    int rc = pack_rain_fits(c, "pluviation", d->pluviation.rate, dtb, vslab, d->pluviation.fill,
                            "the release slab", "a lower rate", err);
    if (rc)
        return rc;
    c->stats->speed_bound = sqrt(d->pluviation.velocity * d->pluviation.velocity +
                                 2.0 * g * (d->pluviation.drop_height + slab + c->dmax));
    pack_rain rain;
    memset(&rain, 0, sizeof rain);
    pack_deposit_cylinder(c, R, 0.0, slab, &rain.region);
    rain.rate = d->pluviation.rate;
    rain.interval = dtb;
    rain.velocity = d->pluviation.velocity;
    rain.above_surface = 1;
    rain.above_surface_by = d->pluviation.drop_height;
    rain.sub = 2;
    /* the last grains fall from the top of the slab to the bed */
    const double tf = pack_fall_time(d->pluviation.drop_height + slab, d->pluviation.velocity, g);
    return pack_deposit_rain_settle(c, &rain, tf, err);
}

const pack_deposit_method pack_deposit_pluviation = {
    "pluviation", "a rain at a mass rate from a fixed drop height above the bed surface",
    pluviation_run};
