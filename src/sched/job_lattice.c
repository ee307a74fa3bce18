/*
 * job_lattice.c - the `lattice` job type: a simple-cubic, body-centred or
 * face-centred lattice of equal touching spheres, generated directly (no
 * DEM), its exact porosity (metric `porosity`) and the C_H of its sections
 * (thesis section 5.5: the lattice packing's C_H = 92.58 % at 24 x 24 px).
 */
#include "job_dem.h"
#include "sched_int.h"

#include <math.h>
#include <stddef.h>

/* The lattice block's scalars (defaults: the schema's; cells, an array, is
 * read below, and the schema gives it too). */
typedef struct lattice_params {
    const char *kind;
    double diameter; /* m */
} lattice_params;
static const jb_param kLatticeParams[] = {
    {"lattice.kind", JB_STR, offsetof(lattice_params, kind), 1, 0},
    {"lattice.diameter", JB_NUM, offsetof(lattice_params, diameter), 1e-3, 0}, /* mm */
};

static int run(const sched_run_ctx *ctx, sched_sink *sink, core_error *err)
{
    const io_node *lt = io_map_get(ctx->params, "lattice");
    lattice_params lp;
    int rc = jb_bind(ctx->params, kLatticeParams, sizeof kLatticeParams / sizeof *kLatticeParams,
                     &lp, err);
    if (rc)
        return rc;
    pack_lattice_kind kind;
    if (pack_lattice_from_name(lp.kind, &kind))
        return core_error_set(err, CORE_EINVAL, "lattice.kind: expected sc, bcc or fcc");
    double d = lp.diameter;
    const io_node *cells = io_map_get(lt, "cells");
    int nc[3] = {0, 0, 0};
    for (size_t k = 0; cells && k < 3 && k < cells->count; k++)
        nc[k] = (int)cells->items[k]->num;
    pack_spheres s;
    pack_spheres_init(&s);
    rc = pack_lattice_generate(kind, 0.5 * d, nc[0], nc[1], nc[2], &s, err);
    if (rc)
        return rc;
    pack_porosity por;
    if ((rc = pack_porosity_compute(&s, &por, err)))
        goto out;
    sched_sink_metric(sink, "porosity", por.corrected, "1");
    sched_sink_metric(sink, "porosity_exact", 1.0 - pack_lattice_solid_fraction(kind), "1");
    sched_sink_metric(sink, "particles", (double)s.n, "1");
    sched_sink_counts(sink, (long long)s.n, 0);
    if ((rc = jd_frame(sink, &s, 0.0, 0)))
        goto out;
    psd p;
    psd_init(&p);
    p.n = 1;
    p.f[0] = (psd_fraction){"F1", 1e3 * d, 1e3 * d, 1e3 * d, 100.0, PSD_DRAW_RADIUS};
    long row = 0;
    rc = jd_sections(ctx, &s, &p, 0.0, 0.0, "", &row, sink, err);
    if (!rc)
        rc = jd_csd(ctx, &s, 0.0, sink, err);
out:
    pack_spheres_free(&s);
    return rc;
}

/* the blocks this type reads, made by the plan when the job leaves them out */
static const char *const kBlocks[] = {"measure", "output", "lattice", NULL};

const sched_job_type sched_job_lattice = {
    "lattice", "regular lattice of equal spheres, its porosity and section C_H", "lattice", run,
    kBlocks};
