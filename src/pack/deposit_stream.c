/*
 * deposit_stream.c - deposition method `stream`: LIGGGHTS fix pour/dev as
 * the thesis's GSD2 script ran it (appendix B.1: an insertion region 9 cm
 * tall at the top of the cylinder, massflowrate 4.2 kg/s, start velocity
 * -1.1 m/s, vol 0.6): every time the last batch has fallen through the
 * region (its height from the start speed under gravity) a new batch is
 * inserted in it, at random without overlap, so that the inserted mass
 * follows rate x t to within one grain; the grains come in random order.
 * When all are in, the bed settles.
 */
#include "pack_internal.h"

#include <math.h>
#include <string.h>

static int stream_run(pack_deposit_ctx *c, core_error *err)
{
    const pack_pour_options *o = c->o;
    const pack_deposition *d = c->d;
    const double R = 0.5 * o->container_diameter, g = 9.81;
    if (!(d->stream.rate > 0.0) || !(d->stream.region_height > 0.0) || d->stream.velocity < 0.0 ||
        !(d->stream.fill > 0.0))
        return core_error_set(err, CORE_EINVAL,
                              "deposition.stream needs rate > 0, region_height > 0, velocity >= 0 "
                              "and fill > 0 (found %g kg/s, %g m, %g m/s, %g)",
                              d->stream.rate, d->stream.region_height, d->stream.velocity,
                              d->stream.fill);
    double rmax;
    const double vs = pack_deposit_volume(c, &rmax);
    if (!(d->stream.region_height > 2.0 * rmax))
        return core_error_set(err, CORE_EINVAL,
                              "deposition.stream.region_height (%g mm) must exceed the largest "
                              "grain (%g mm)",
                              1e3 * d->stream.region_height, 2e3 * rmax);
    /* one batch per fall through the region */
    const double dtb = pack_fall_time(d->stream.region_height, d->stream.velocity, g);
    const double vregion = M_PI * R * R * d->stream.region_height;
    int rc = pack_rain_fits(c, "stream", d->stream.rate, dtb, vregion, d->stream.fill, "the region",
                            "a lower rate or a taller region_height", err);
    if (rc)
        return rc;
    dem_particles p;
    dem_world_get_particles(c->w, &p);
    double bed = p.n ? dem_world_bed_height(c->w, 0.0, 0.0, R, c->dmax) : 0.0;
    double z0 = d->stream.region_bottom > 0.0 ? d->stream.region_bottom
                                              : bed + vs / (0.55 * M_PI * R * R) + c->dmax;
    pack_rain rain;
    memset(&rain, 0, sizeof rain);
    pack_deposit_cylinder(c, R, z0, z0 + d->stream.region_height, &rain.region);
    rain.rate = d->stream.rate;
    rain.interval = dtb;
    rain.velocity = d->stream.velocity;
    rain.sub = 1;
    return pack_deposit_rain_settle(c, &rain, -1.0, err);
}

const pack_deposit_method pack_deposit_stream = {
    "stream",
    "a stream from an insertion region at a mass flow rate and start speed (LIGGGHTS pour/dev, "
    "the GSD2 script)",
    stream_run};
