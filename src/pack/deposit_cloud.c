/*
 * deposit_cloud.c - deposition method `cloud`: every grain at once, at
 * random without overlap, largest first, in the container from the bed
 * surface up to the height that holds the grains at the insertion solid
 * fraction, then poured under gravity and settled (LIGGGHTS insert/pack
 * with insert_every once, which the thesis's scripts used "because problems
 * occurred by pouring the finer fractions", appendix B.1).
 */
#include "pack_internal.h"

#include <math.h>
#include <string.h>

static int cloud_run(pack_deposit_ctx *c, core_error *err)
{
    const pack_pour_options *o = c->o;
    const double R = 0.5 * o->container_diameter;
    double rmax;
    const double vs = pack_deposit_volume(c, &rmax);
    /* The cloud: the whole cylinder up to the height that holds the grains
     * at the insertion solid fraction.  Equal spheres in a narrow cylinder
     * (PSD3's 17.9 mm F1 in 3..5 x D_max) cannot be placed at that fraction
     * of the full cross-section, as their centres reach only pi (R -
     * r_max)^2: when random insertion runs out of room, the grains placed
     * are taken out again and the cloud is reckoned on that cross-section.
     * Only then, because the taller cloud drops the grains from higher (in
     * a 3 x D_max cylinder of PSD2 at M, hard enough to overlap 5 mm grains
     * by 0.4 r at E = 5e7 Pa). */
    pack_frame local, *f = pack_frame_of(o->cursor, &local, PACK_FRAME_METHOD, err);
    if (!f)
        return err->code;
    int rc = CORE_OK;
    if (f->phase == 1) /* resuming: the cloud is in, the bed settling */
        goto settle;
    dem_particles p;
    dem_world_get_particles(c->w, &p);
    double z0 = p.n ? dem_world_bed_height(c->w, 0.0, 0.0, R, c->dmax) : 0.0;
    double r_acc = R - rmax;
    double h_full = vs / (o->insertion_fraction * M_PI * R * R) + 4.0 * rmax;
    double h_acc = vs / (o->insertion_fraction * M_PI * r_acc * r_acc) + 4.0 * rmax;
    dem_insert_spec ins;
    pack_deposit_cylinder(c, R, z0, z0 + h_full, &ins);
    double mass = 0.0;
    rc = pack_deposit_batch(c, &ins, NULL, c->n, 0.0, NULL, &mass, err);
    if (rc == CORE_EFAIL && h_acc > h_full) {
        /* the failed placement left the world as it was */
        core_error_clear(err);
        ins.hi[2] = z0 + h_acc;
        mass = 0.0;
        rc = pack_deposit_batch(c, &ins, NULL, c->n, 0.0, NULL, &mass, err);
    }
    if (rc == CORE_EFAIL)
        pack_hint(err, rc,
                  "the cloud at insertion fraction %g does not fit: a lower "
                  "dem.insertion_fraction helps",
                  o->insertion_fraction);
    if (rc)
        goto out;
    c->stats->batches = 1;
    c->stats->placing_time = dem_world_get_time(c->w);
    f->phase = 1;
settle:
    rc = pack_deposit_settle(c, err);
out:
    pack_frame_done(o->cursor, f);
    return rc;
}

const pack_deposit_method pack_deposit_cloud = {
    "cloud", "every grain at once at random, largest first, then poured (LIGGGHTS insert/pack)",
    cloud_run};
