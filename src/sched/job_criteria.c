/*
 * job_criteria.c - the `criteria` job type through the run engine: the same
 * assessment as `suffsim criteria` (psd_assess: thesis section 6.3, the
 * geometric criteria of Table 1.1, C_H,Exp), recorded as metrics (verdicts
 * as 0 stable, 1 marginal, 2 unstable, 3 undefined, unit "verdict") and, per
 * fraction, as rows of the table `packing_model` (d_rep_mm, f_ra_percent,
 * pdf_percent, delta_ra_percent, suffusive, mobile).
 */
#include "sched.h"
#include "sched_int.h"

#include <stdio.h>

static void verdict(sched_sink *s, const char *name, psd_verdict v)
{
    sched_sink_metric(s, name, (double)v, "verdict");
}

static int first_error(core_errlist *errs, int rc, const char *what, core_error *err)
{
    char buf[1400];
    core_error_set(err, rc, "%s",
                   errs->count ? core_error_format(&errs->items[0], buf, sizeof buf) : what);
    core_errlist_free(errs);
    return rc;
}

/* psd_assess of the run's psd as given, with the job's options. */
static int assess(const sched_run_ctx *ctx, psd *p, psd_assessment *a, core_error *err)
{
    const io_node *root = ctx->params;
    io_psd_extra extra;
    core_errlist errs;
    core_errlist_init(&errs);
    int rc = io_psd_read(ctx->doc, io_map_get(root, "psd"), "psd", p, &extra, &errs);
    if (rc)
        return first_error(&errs, rc, "bad psd", err);
    /* A simulation's truncation of the soil is not the soil's: assess the
     * psd as given. */
    if (extra.truncated)
        *p = extra.full;
    psd_assess_options opt;
    if ((rc = io_assess_options_read(ctx->doc, root, p, &opt, &errs)))
        return first_error(&errs, rc, "bad criteria options", err);
    core_errlist_free(&errs);
    opt.pm.separation_mm = extra.separation_mm;
    return psd_assess(p, &opt, a, err);
}

int sched_soil_model(const sched_run_ctx *ctx, psd *p, psd_pm_result *r, core_error *err)
{
    psd_assessment a;
    int rc = assess(ctx, p, &a, err);
    if (!rc)
        *r = a.pm;
    return rc;
}

int sched_criteria_record(const sched_run_ctx *ctx, sched_sink *sink, core_error *err)
{
    psd p;
    psd_assessment a;
    int rc = assess(ctx, &p, &a, err);
    if (rc)
        return rc;
    const psd_pm_result *r = &a.pm;
    sched_sink_metric(sink, "d_max", psd_dmax(&p) * 1e-3, "m");
    sched_sink_metric(sink, "d_min", psd_dmin(&p) * 1e-3, "m");
    sched_sink_metric(sink, "d10", psd_dx(&p, 10) * 1e-3, "m");
    sched_sink_metric(sink, "d60", psd_dx(&p, 60) * 1e-3, "m");
    sched_sink_metric(sink, "cu", psd_cu(&p), "1");
    sched_sink_metric(sink, "cc", psd_cc(&p), "1");
    verdict(sink, "packing_model.verdict", r->verdict);
    sched_sink_metric(sink, "packing_model.rev_width", r->width * 1e-3, "m");
    sched_sink_metric(sink, "packing_model.sum_ra", r->sum_ra * 1e-6, "m2");
    sched_sink_metric(sink, "packing_model.suffusive_mass", r->suffusive_mass, "%");
    sched_sink_metric(sink, "packing_model.positive_areas", (double)r->nareas, "1");
    verdict(sink, "kenney_lau.verdict", a.kl.verdict);
    sched_sink_metric(sink, "kenney_lau.min_h_over_f", a.kl.min_hf, "1");
    verdict(sink, "kezdi.verdict", a.kz.verdict);
    sched_sink_metric(sink, "kezdi.max_d15c_over_d85f", a.kz.max_ratio, "1");
    verdict(sink, "burenkova.verdict", a.bu.verdict);
    sched_sink_metric(sink, "burenkova.d90_over_d60", a.bu.h1, "1");
    sched_sink_metric(sink, "burenkova.d90_over_d15", a.bu.h2, "1");
    verdict(sink, "wan_fell.verdict", a.wf.verdict);
    sched_sink_metric(sink, "wan_fell.probability", a.wf.probability, "1");
    verdict(sink, "istomina.verdict", a.is.verdict);
    verdict(sink, "sherard.verdict", a.sh.verdict);
    sched_sink_metric(sink, "sherard.d15c_over_d85f", a.sh.ratio, "1");
    for (size_t i = 0; i < p.n; i++) {
        char name[64];
        snprintf(name, sizeof name, "packing_model.delta_ra.%s", p.f[i].name);
        sched_sink_metric(sink, name, r->dra[i], "%");
        sched_sink_cell(sink, "packing_model", (long)i, "fraction", 0, p.f[i].name);
        sched_sink_cell(sink, "packing_model", (long)i, "d_rep_mm", p.f[i].d_rep, NULL);
        sched_sink_cell(sink, "packing_model", (long)i, "f_ra_percent", r->f_ra[i], NULL);
        sched_sink_cell(sink, "packing_model", (long)i, "pdf_percent", r->pdf[i], NULL);
        sched_sink_cell(sink, "packing_model", (long)i, "delta_ra_percent", r->dra[i], NULL);
        sched_sink_cell(sink, "packing_model", (long)i, "suffusive", r->suffusive[i], NULL);
        sched_sink_cell(sink, "packing_model", (long)i, "mobile", r->mobile[i], NULL);
    }
    if (a.has_ch_exp && a.ch_rc == CORE_OK)
        sched_sink_metric(sink, "ch_exp", a.ch_exp, "1");
    return CORE_OK;
}

static int run(const sched_run_ctx *ctx, sched_sink *sink, core_error *err)
{
    return sched_criteria_record(ctx, sink, err);
}

const sched_job_type sched_job_criteria = {
    "criteria", "internal-stability assessment of a soil (suffusion criteria)", NULL, run, NULL};
