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
    double vs = 0.0, rmax = 0.0;
    for (size_t i = 0; i < c->n; i++) {
        vs += 4.0 / 3.0 * M_PI * c->r[i] * c->r[i] * c->r[i];
        rmax = fmax(rmax, c->r[i]);
    }
    if (!(d->stream.region_height > 2.0 * rmax))
        return core_error_set(err, CORE_EINVAL,
                              "deposition.stream.region_height (%g mm) must exceed the largest "
                              "grain (%g mm)",
                              1e3 * d->stream.region_height, 2e3 * rmax);
    /* one batch per fall through the region */
    const double dtb = pack_fall_time(d->stream.region_height, d->stream.velocity, g);
    const double vregion = M_PI * R * R * d->stream.region_height;
    const double batch_fraction = d->stream.rate * dtb / c->density / vregion;
    if (batch_fraction > d->stream.fill)
        return core_error_set(err, CORE_EINVAL,
                              "deposition.stream: %g kg/s puts %.3g kg (solid fraction %.3g) into "
                              "the region every %.3g s, more than its fill %g: a lower rate or a "
                              "taller region_height helps",
                              d->stream.rate, d->stream.rate * dtb, batch_fraction, dtb,
                              d->stream.fill);
    dem_particles p;
    dem_world_get_particles(c->w, &p);
    double bed = p.n ? dem_world_bed_height(c->w, 0.0, 0.0, R, c->dmax) : 0.0;
    double z0 = d->stream.region_bottom > 0.0 ? d->stream.region_bottom
                                              : bed + vs / (0.55 * M_PI * R * R) + c->dmax;
    pack_rain rain;
    memset(&rain, 0, sizeof rain);
    rain.region.region = DEM_REGION_CYLINDER;
    rain.region.radius = R;
    rain.region.lo[2] = z0;
    rain.region.hi[2] = z0 + d->stream.region_height;
    rain.region.seed = o->seed;
    rain.rate = d->stream.rate;
    rain.interval = dtb;
    rain.velocity = d->stream.velocity;
    rain.sub = 1;
    pack_frame local, *f = pack_frame_of(o->cursor, &local, PACK_FRAME_METHOD, err);
    if (!f)
        return err->code;
    int rc = CORE_OK;
    if (f->phase == 0) { /* 0 raining, 1 settling */
        rc = pack_deposit_rain(c, &rain, err);
        f->phase = 1;
    }
    if (!rc)
        rc = pack_deposit_settle(c, err);
    pack_frame_done(o->cursor, f);
    return rc;
}

const pack_deposit_method pack_deposit_stream = {
    "stream",
    "a stream from an insertion region at a mass flow rate and start speed (LIGGGHTS pour/dev, "
    "the GSD2 script)",
    stream_run};
