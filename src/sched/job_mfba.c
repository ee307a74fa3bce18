/*
 * job_mfba.c - the `mfba` job type: growth of the PSD in a periodic cube to
 * a target pressure (thesis 4.4, appendix B.2); apparent and overlap-
 * corrected porosity (metric `porosity` is the corrected one), pressure,
 * coordination, frame, sections with periodic images and their C_H.
 */
#include "job_dem.h"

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
    double box = io_num(io_path_get(root, "mfba.box_dmax"), 4.0) * 1e-3 * psd_dmax(&p);
    o.box_side = box;
    o.insertion_fraction = io_num(io_path_get(root, "mfba.insertion_fraction"), 0.35);
    o.target_fraction = io_num(io_path_get(root, "mfba.target_fraction"), 0.65);
    double p_kpa = io_num(io_path_get(root, "mfba.pressure"), 10000.0);
    o.target_pressure = 1e3 * p_kpa * sf;
    o.pressure_tolerance = io_num(io_path_get(root, "mfba.pressure_tolerance"), 0.05);
    o.grow_every = (uint64_t)io_num(io_path_get(root, "mfba.grow_every"), 1000);
    o.relax_time = io_num(io_path_get(root, "mfba.relax_time"), 5.0);
    o.dt_fraction = io_num(io_path_get(root, "dem.dt_fraction"), 0.2);
    o.settle_speed = io_num(io_path_get(root, "dem.settle_speed"), 1e-3);
    o.threads = (int)io_num(io_path_get(root, "dem.threads"), 1);
    o.monitor.frame_every = io_num(io_path_get(root, "output.frame_every"), 0.0);
    o.seed = ctx->seed;
    o.stream = 2;
    sched_sink_metric(sink, "mfba.pressure_asked", 1e3 * p_kpa, "Pa");
    sched_sink_metric(sink, "mfba.pressure_target", o.target_pressure, "Pa");
    sched_sink_metric(sink, "mfba.box_side", box, "m");
    sched_sink_metric(sink, "material.youngs_modulus", o.material.youngs, "Pa");
    jd_series *ser = jd_series_create(sink);
    if (!ser)
        return core_error_set(err, CORE_ENOMEM, "out of memory");
    jd_series_monitor(ser, &o.monitor);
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
