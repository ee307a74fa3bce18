/*
 * deposit_tube.c - deposition method `tube`: the KGV-1 Semar scripts of
 * appendix B.1 and the laboratory's "pipe and a funnel" (thesis 3.3).  A
 * coaxial tube (a wall the engine knows: radius tube_radius, standing on
 * the bed or the floor) is filled with the grains at random without overlap
 * and they settle in it (step a); the tube is then lifted at lift_speed
 * until its lower rim clears the highest grain (step b), taken away, and
 * the bed settles.  The scripts lift an STL mesh tube of radius 34-35 mm in
 * a cylinder of radius 70-71 mm for 3 s; the speed is not in the text, so it
 * is a parameter (0.1 m/s lifts their 1/3 M column out in about 3 s).
 */
#include "pack_internal.h"

#include <math.h>
#include <string.h>

static int tube_run(pack_deposit_ctx *c, core_error *err)
{
    const pack_pour_options *o = c->o;
    const pack_deposition *d = c->d;
    const double R = 0.5 * o->container_diameter, Rt = d->tube.radius;
    double rmax;
    const double vs = pack_deposit_volume(c, &rmax);
    if (!(Rt > rmax) || !(Rt < R))
        return core_error_set(err, CORE_EINVAL,
                              "deposition.tube.radius (%g mm) must lie between the largest grain's "
                              "radius (%g mm) and the container's (%g mm)",
                              1e3 * Rt, 1e3 * rmax, 1e3 * R);
    if (!(d->tube.lift_speed > 0.0))
        return core_error_set(err, CORE_EINVAL, "deposition.tube.lift_speed must be > 0 (found %g)",
                              d->tube.lift_speed);
    /* The frame: phase 1 settling in the tube, 2 lifting, 3 settling after
     * it; i[0] the tube's wall id, d[0] its rim's start, d[1] the lift's
     * start time. */
    pack_frame local, *f = pack_frame_of(o->cursor, &local, PACK_FRAME_METHOD, err);
    if (!f)
        return err->code;
    int rc = CORE_OK;
    dem_particles p;
    if (f->phase == 0) {
        /* The tube's lower rim rests on the bed where the shell meets it:
         * just above the highest grain that would cut the shell. */
        dem_world_get_particles(c->w, &p);
        double zb = 0.0;
        for (size_t i = 0; i < p.n; i++) {
            double rho = hypot(p.x[i][0], p.x[i][1]);
            if (fabs(rho - Rt) < p.radius[i])
                zb = fmax(zb, p.x[i][2] + p.radius[i]);
        }
        /* inside the tube the grains are held up to the height that takes
         * them at the insertion solid fraction of the cross-section their
         * centres can reach */
        double ra = Rt - rmax;
        double h = vs / (o->insertion_fraction * M_PI * ra * ra) + 4.0 * rmax;
        dem_wall_spec tube = DEM_WALL_SPEC_INIT;
        tube.type = "tube";
        tube.radius = Rt;
        tube.point[2] = zb;
        tube.length = h + 4.0 * rmax;
        tube.material = c->mid + 1; /* the walls' material (pack_world_open) */
        int tid;
        if ((rc = dem_world_add_wall(c->w, &tube, &tid, err)))
            goto out;
        dem_insert_spec ins;
        pack_deposit_cylinder(c, Rt, zb, zb + h, &ins);
        double mass = 0.0;
        if ((rc = pack_deposit_batch(c, &ins, NULL, c->n, 0.0, NULL, &mass, err))) {
            if (rc == CORE_EFAIL)
                pack_hint(err, rc,
                          "the tube does not hold the grains at insertion fraction %g: a lower "
                          "dem.insertion_fraction helps",
                          o->insertion_fraction);
            goto out;
        }
        c->stats->batches = 1;
        f->i[0] = tid;
        f->d[0] = zb;
        f->phase = 1;
    }
    const int tid = (int)f->i[0];
    if (f->phase == 1) {
        /* step a: the grains settle in the tube */
        if ((rc = pack_deposit_settle(c, err)))
            goto out;
        dem_world_get_particles(c->w, &p);
        for (size_t i = 0; i < p.n; i++)
            if (p.id[i] >= p.n - c->n && hypot(p.x[i][0], p.x[i][1]) > Rt)
                c->stats->outside_tube++;
        /* step b: the tube lifted until its rim clears the highest grain */
        double v[3] = {0.0, 0.0, d->tube.lift_speed};
        if ((rc = dem_world_set_wall_velocity(c->w, tid, v, err)))
            goto out;
        f->d[1] = dem_world_get_time(c->w);
        f->phase = 2;
    }
    if (f->phase == 2) {
        const uint64_t block = o->settle_every ? o->settle_every : 1000;
        for (;;) {
            double rim;
            dem_world_get_wall(c->w, tid, NULL, &rim, NULL);
            if (rim > pack_top_of_bed(c->w) + rmax)
                break;
            if (dem_world_get_time(c->w) - f->d[1] > o->max_time) {
                rc = core_error_set(err, CORE_EFAIL,
                                    "the tube did not clear the grains within %g s of lifting at "
                                    "%g m/s (a faster deposition.tube.lift_speed helps)",
                                    o->max_time, d->tube.lift_speed);
                goto out;
            }
            if ((rc = pack_deposit_step(c, block, block, err)))
                goto out;
        }
        double rim;
        dem_world_get_wall(c->w, tid, NULL, &rim, NULL);
        c->stats->tube_lift = rim - f->d[0];
        c->stats->placing_time = dem_world_get_time(c->w) - f->d[1];
        if ((rc = dem_world_remove_wall(c->w, tid, err)))
            goto out;
        f->phase = 3;
    }
    rc = pack_deposit_settle(c, err);
out:
    pack_frame_done(o->cursor, f);
    return rc;
}

const pack_deposit_method pack_deposit_tube = {
    "tube", "grains in a coaxial tube that is then lifted out (the KGV-1 Semar scripts)", tube_run};
