/*
 * deposit_layers.c - deposition method `layers`: the sample in `count`
 * batches, each holding 1/count of every fraction's mass (to within one
 * grain), each placed by layers.method onto the bed of the batches before
 * it and settled there, as the laboratory reconstituted its SFT samples
 * ("in four layers using four batches consisted of the same mass of each
 * fraction", thesis 3.3, the SRT).  With layers.compact every batch but the
 * last is compacted as the compaction block says and the plate lifted off
 * before the next (the last is compacted by the pour itself).
 */
#include "pack_internal.h"

#include <math.h>
#include <string.h>

static int layers_run(pack_deposit_ctx *c, core_error *err)
{
    const pack_pour_options *o = c->o;
    const pack_deposition *d = c->d;
    const int k = d->layers.count;
    const double R = 0.5 * o->container_diameter;
    if (k < 1 || k > PACK_MAX_LAYERS)
        return core_error_set(err, CORE_EINVAL, "deposition.layers.count must be 1..%d (found %d)",
                              PACK_MAX_LAYERS, k);
    const char *each = d->layers.method ? d->layers.method : "cloud";
    if (strcmp(each, "layers") == 0 || !pack_deposit_find(each))
        return core_error_set(err, CORE_EINVAL,
                              "deposition.layers.method must name another deposition method "
                              "(found '%s')",
                              each);
    /* Each fraction's grains, in the order drawn, split at k equal shares of
     * the fraction's mass: batch b gets the grains whose mass midpoint lies
     * in the b-th share. */
    int *batch = core_malloc((c->n ? c->n : 1) * sizeof *batch);
    double *r = core_malloc((c->n ? c->n : 1) * sizeof *r);
    int *fr_of = core_malloc((c->n ? c->n : 1) * sizeof *fr_of);
    int rc = CORE_OK;
    if (!batch || !r || !fr_of) {
        rc = core_error_set(err, CORE_ENOMEM, "out of memory for %zu grains", c->n);
        goto out;
    }
    double total[PSD_MAX_FRACTIONS] = {0}, acc[PSD_MAX_FRACTIONS] = {0};
    for (size_t i = 0; i < c->n; i++)
        total[c->frac[i]] += c->r[i] * c->r[i] * c->r[i];
    for (size_t i = 0; i < c->n; i++) {
        int fr = c->frac[i];
        double v = c->r[i] * c->r[i] * c->r[i];
        int b = (int)floor((acc[fr] + 0.5 * v) / total[fr] * k);
        batch[i] = b < 0 ? 0 : b >= k ? k - 1 : b;
        acc[fr] += v;
    }
    pack_deposition dl = *d;
    dl.method = each;
    /* The frame: u[0] the batch, phase 1 placing it, 2 compacting it, 3
     * settling after its plate is lifted; bytes: the batch's statistics. */
    pack_frame local, *fm = pack_frame_of(o->cursor, &local, PACK_FRAME_METHOD, err);
    if (!fm) {
        rc = err->code;
        goto out;
    }
    if ((rc = pack_frame_bytes(fm, sizeof(pack_deposit_stats), err)))
        goto done;
    if (fm->phase == 0)
        fm->phase = 1;
    pack_deposit_stats *st = (pack_deposit_stats *)fm->bytes;
    while (!rc && (int)fm->u[0] < k) {
        const int b = (int)fm->u[0];
        if (fm->phase == 1) {
            size_t m = 0;
            for (size_t i = 0; i < c->n; i++)
                if (batch[i] == b) {
                    r[m] = c->r[i];
                    fr_of[m] = c->frac[i];
                    m++;
                }
            pack_deposit_ctx lc = *c;
            lc.d = &dl;
            lc.n = m;
            lc.r = r;
            lc.frac = fr_of;
            lc.stream = core_rng_substream(c->stream, 10 + (uint64_t)b);
            lc.stats = st;
            if (m > 0 && (rc = pack_deposit_run(&lc, err)))
                break;
            c->stats->impact_speed_max = fmax(c->stats->impact_speed_max, st->impact_speed_max);
            c->stats->mass_lag_max = fmax(c->stats->mass_lag_max, st->mass_lag_max);
            c->stats->outside_tube += st->outside_tube;
            c->stats->tube_lift = fmax(c->stats->tube_lift, st->tube_lift);
            c->stats->speed_bound = fmax(c->stats->speed_bound, st->speed_bound);
            c->stats->batches++;
            memset(st, 0, sizeof *st);
            if (o->monitor.series) {
                double t = dem_world_get_time(c->w);
                o->monitor.series(o->monitor.ctx, "layer_height", t,
                                  dem_world_bed_height(c->w, 0.0, 0.0, R, c->dmax));
                o->monitor.series(o->monitor.ctx, "layer_veq", t,
                                  pack_veq(c->w, o->settle_exclude));
            }
            fm->phase =
                d->layers.compact && b < k - 1 && pack_compaction_active(&o->compaction) ? 2 : 4;
        }
        if (fm->phase == 2) {
            double stress;
            int plate = -1;
            if ((rc = pack_compact(c->w, o, c->mid, c->rmax, c->density, &stress, &plate, NULL,
                                   c->steps, err)) ||
                (rc = dem_world_remove_wall(c->w, plate, err)))
                break;
            fm->phase = 3;
        }
        if (fm->phase == 3 && (rc = pack_deposit_settle(c, err)))
            break;
        fm->u[0]++;
        fm->phase = 1;
    }
    c->stats->placing_time = dem_world_get_time(c->w);
done:
    pack_frame_done(o->cursor, fm);
out:
    core_free(batch);
    core_free(r);
    core_free(fr_of);
    return rc;
}

const pack_deposit_method pack_deposit_layers = {
    "layers",
    "batches of 1/k of every fraction's mass, each placed and settled on the one before (SRT)",
    layers_run};
