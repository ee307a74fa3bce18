/*
 * job_mfba.c - the `mfba` job type: growth of the PSD in a periodic cube to
 * a target pressure (thesis 4.4, appendix B.2); apparent and overlap-
 * corrected porosity (metric `porosity` is the corrected one), pressure,
 * coordination, frame, sections with periodic images and their C_H.
 */
#include "job_dem.h"

#include <stddef.h>

/* The job file's paths into pack_mfba_options (defaults: the schema's).
 * box_side gets mfba.box_dmax in D_max and target_pressure mfba.pressure in
 * Pa at the reference E; run() turns both into what the options mean. */
#define MF(f) offsetof(pack_mfba_options, f)
const jb_param jd_mfba_params[] = {
    {"mfba.box_dmax", JB_NUM, MF(box_side), 1, 0},
    {"mfba.insertion_fraction", JB_NUM, MF(insertion_fraction), 1, 0},
    {"mfba.target_fraction", JB_NUM, MF(target_fraction), 1, 0},
    {"mfba.pressure", JB_NUM, MF(target_pressure), 1e3, 0}, /* kPa */
    {"mfba.pressure_tolerance", JB_NUM, MF(pressure_tolerance), 1, 0},
    {"mfba.grow_every", JB_U64, MF(grow_every), 1, 0},
    {"mfba.relax_time", JB_NUM, MF(relax_time), 1, 0},
    {"dem.dt_fraction", JB_NUM, MF(dt_fraction), 1, 0},
    {"dem.settle_speed", JB_NUM, MF(settle_speed), 1, 0},
    {"dem.threads", JB_INT, MF(threads), 1, 0},
    {"output.frame_every", JB_NUM, MF(monitor.frame_every), 1, 0},
};
const size_t jd_mfba_nparams = sizeof jd_mfba_params / sizeof *jd_mfba_params;

static int run(const sched_run_ctx *ctx, sched_sink *sink, core_error *err)
{
    psd p;
    double mass;
    int rc = jd_read_psd(ctx, &p, &mass, err);
    if (rc)
        return rc;
    const io_node *root = ctx->params;
    pack_mfba_options o = PACK_MFBA_OPTIONS_INIT;
    double sf;
    if ((rc = jd_read_material(root, &p, 0, &o.material, &sf, err)))
        return rc;
    if ((rc = jb_bind(root, jd_mfba_params, jd_mfba_nparams, &o, err)))
        return rc;
    /* the table binds the job file's units: box_dmax in D_max, pressure in kPa at the
     * reference E */
    const double box = o.box_side * 1e-3 * psd_dmax(&p), p_asked = o.target_pressure;
    o.box_side = box;
    o.target_pressure = p_asked * sf;
    o.seed = ctx->seed;
    o.stream = 2;
    sched_sink_metric(sink, "mfba.pressure_asked", p_asked, "Pa");
    sched_sink_metric(sink, "mfba.pressure_target", o.target_pressure, "Pa");
    sched_sink_metric(sink, "mfba.box_side", box, "m");
    sched_sink_metric(sink, "material.youngs_modulus", o.material.youngs, "Pa");
    jd_series *ser;
    if ((rc = jd_series_open(ctx, sink, &o.monitor, 0, &ser, err)))
        return rc;
    pack_mfba_result r;
    if ((rc = pack_mfba(&p, &o, &r, err)))
        goto out;
    sched_sink_metric(sink, "porosity", r.porosity.corrected, "1");
    sched_sink_metric(sink, "porosity_apparent", r.porosity.apparent, "1");
    sched_sink_metric(sink, "porosity_corrected", r.porosity.corrected, "1");
    sched_sink_metric(sink, "overlap_volume", r.porosity.overlap_volume, "m3");
    sched_sink_metric(sink, "pressure", r.pressure, "Pa");
    sched_sink_metric(sink, "pressure_grown", r.pressure_grown, "Pa");
    sched_sink_metric(sink, "grows", r.grows, "1");
    sched_sink_metric(sink, "radius_factor", r.radius_factor, "1");
    sched_sink_metric(sink, "coordination", r.coordination, "1");
    sched_sink_metric(sink, "particles", (double)r.n, "1");
    sched_sink_metric(sink, "particle_steps", r.particle_steps, "1");
    sched_sink_counts(sink, (long long)r.n, (long long)r.steps);
    if ((rc = jd_series_flush(ser, "")) || (rc = jd_frame(sink, &r.final, 0.0, r.steps)))
        goto out_r;
    long row = 0;
    rc = jd_sections(ctx, &r.final, &p, 0.0, 0.0, "", &row, sink, err);
    if (!rc)
        rc = jd_csd(ctx, &r.final, 0.0, sink, err);
out_r:
    pack_mfba_result_free(&r);
out:
    jd_series_destroy(ser);
    return rc;
}

/* the blocks this type reads, made by the plan when the job leaves them out */
static const char *const kBlocks[] = {"material", "dem", "measure", "output", "mfba", NULL};

const sched_job_type sched_job_mfba = {
    "mfba", "MFBA: growth of a PSD in a periodic cube to a target pressure", "mfba", run, kBlocks};
