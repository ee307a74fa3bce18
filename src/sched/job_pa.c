/*
 * job_pa.c - the `pa` job type: one pour of the job's PSD and mass into a
 * cylinder, with compaction (thesis section 4.3, appendix B.1); bed height,
 * porosity (metric `porosity`), layers and their COV, ANNP and coordination
 * per fraction, plate history, final frame, and sections with C_H.
 */
#include "job_dem.h"
#include "job_extra.h"

static int run(const sched_run_ctx *ctx, sched_sink *sink, core_error *err)
{
    psd p;
    double mass;
    pack_pour_options o;
    int rc = jd_read_sample(ctx, "a pour", &p, &mass, &o, sink, err);
    if (rc)
        return rc;
    jd_series *ser;
    if ((rc = jd_series_open(ctx, sink, &o.monitor, 1, &ser, err)))
        return rc;
    pack_pour_result r;
    if ((rc = pack_pour(&p, mass, &o, &r, err))) {
        jx_unstable_hint(&o, rc, err);
        goto out;
    }
    jd_pour_metrics(sink, "", &p, &r);
    sched_sink_counts(sink, (long long)r.n, (long long)r.steps);
    if ((rc = jd_series_flush(ser, "")) || (rc = jd_frame(sink, &r.final, r.sim_time, r.steps)))
        goto out_r;
    long row = 0;
    rc = jd_sections(ctx, &r.final, &p, 0.5 * o.container_diameter, r.bed_height, "", &row, sink,
                     err);
    if (!rc)
        rc = jd_csd(ctx, &r.final, 0.5 * o.container_diameter, sink, err);
out_r:
    pack_pour_result_free(&r);
out:
    jd_series_destroy(ser);
    return rc;
}

int sched_check_pa(const sched_run_ctx *ctx, core_errlist *errs)
{
    psd p;
    return jx_check_poured(ctx, "a pour", &p, errs);
}

/* the blocks this type reads, made by the plan when the job leaves them out */
static const char *const kBlocks[] = {"material", "dem",    "deposition", "compaction",
                                      "measure",  "output", NULL};

const sched_job_type sched_job_pa = {
    "pa", "pouring algorithm: pour and compact a PSD in a cylinder", "pa", run, kBlocks};
