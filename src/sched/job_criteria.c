/*
 * job_criteria.c - the `criteria` job type through the run engine: the same
 * assessment as `suffsim criteria` (thesis section 6.3 and the geometric
 * criteria of Table 1.1), recorded as metrics (verdicts as 0 stable,
 * 1 marginal, 2 unstable, 3 undefined, unit "verdict") and, per fraction, as
 * rows of the table `packing_model` (d_rep_mm, f_ra_percent, pdf_percent,
 * delta_ra_percent, suffusive, mobile).
 */
#include "sched.h"
#include "sched_int.h"

#include <stdio.h>

static void verdict(sched_sink *s, const char *name, psd_verdict v)
{
    sched_sink_metric(s, name, (double)v, "verdict");
}

int sched_soil_model(const sched_run_ctx *ctx, psd *p, psd_pm_result *r, core_error *err)
{
    const io_node *root = ctx->params;
    io_psd_extra extra;
    core_errlist errs;
    core_errlist_init(&errs);
    int rc = io_psd_read(ctx->doc, io_map_get(root, "psd"), "psd", p, &extra, &errs);
    if (rc) {
        char buf[1400];
        core_error_set(err, rc, "%s",
                       errs.count ? core_error_format(&errs.items[0], buf, sizeof buf) : "bad psd");
        core_errlist_free(&errs);
        return rc;
    }
    core_errlist_free(&errs);
    /* A simulation's truncation of the soil is not the soil's: assess the
     * psd as given. */
    if (extra.truncated)
        *p = extra.full;
    psd_pm_options opt = PSD_PM_OPTIONS_INIT;
    const io_node *pm = io_path_get(root, "criteria.packing_model");
    opt.rev_width_dmax = io_num(io_map_get(pm, "rev_width_dmax"), opt.rev_width_dmax);
    opt.rows = io_num(io_map_get(pm, "rows"), opt.rows);
    opt.filter_ratio = io_num(io_map_get(pm, "filter_ratio"), 0.0);
    opt.separation_mm = extra.separation_mm;
    return psd_packing_model(p, &opt, r, err);
}

int sched_criteria_record(const sched_run_ctx *ctx, sched_sink *sink, core_error *err)
{
    const io_node *root = ctx->params;
    psd p;
    psd_pm_result r;
    int rc = sched_soil_model(ctx, &p, &r, err);
    if (rc)
        return rc;
    psd_kl_result kl;
    psd_kezdi_result kz;
    psd_burenkova_result bu;
    psd_wanfell_result wf;
    psd_istomina_result is;
    psd_kenney_lau(&p, &kl);
    psd_kezdi(&p, &kz);
    psd_burenkova(&p, &bu);
    psd_wan_fell(&p, &wf);
    psd_istomina(&p, &is);

    sched_sink_metric(sink, "d_max", psd_dmax(&p) * 1e-3, "m");
    sched_sink_metric(sink, "d_min", psd_dmin(&p) * 1e-3, "m");
    sched_sink_metric(sink, "d10", psd_dx(&p, 10) * 1e-3, "m");
    sched_sink_metric(sink, "d60", psd_dx(&p, 60) * 1e-3, "m");
    sched_sink_metric(sink, "cu", psd_cu(&p), "1");
    sched_sink_metric(sink, "cc", psd_cc(&p), "1");
    verdict(sink, "packing_model.verdict", r.verdict);
    sched_sink_metric(sink, "packing_model.rev_width", r.width * 1e-3, "m");
    sched_sink_metric(sink, "packing_model.sum_ra", r.sum_ra * 1e-6, "m2");
    sched_sink_metric(sink, "packing_model.suffusive_mass", r.suffusive_mass, "%");
    sched_sink_metric(sink, "packing_model.positive_areas", (double)r.nareas, "1");
    verdict(sink, "kenney_lau.verdict", kl.verdict);
    sched_sink_metric(sink, "kenney_lau.min_h_over_f", kl.min_hf, "1");
    verdict(sink, "kezdi.verdict", kz.verdict);
    sched_sink_metric(sink, "kezdi.max_d15c_over_d85f", kz.max_ratio, "1");
    verdict(sink, "burenkova.verdict", bu.verdict);
    sched_sink_metric(sink, "burenkova.d90_over_d60", bu.h1, "1");
    sched_sink_metric(sink, "burenkova.d90_over_d15", bu.h2, "1");
    verdict(sink, "wan_fell.verdict", wf.verdict);
    sched_sink_metric(sink, "wan_fell.probability", wf.probability, "1");
    verdict(sink, "istomina.verdict", is.verdict);
    for (size_t i = 0; i < p.n; i++) {
        char name[64];
        snprintf(name, sizeof name, "packing_model.delta_ra.%s", p.f[i].name);
        sched_sink_metric(sink, name, r.dra[i], "%");
        sched_sink_cell(sink, "packing_model", (long)i, "fraction", 0, p.f[i].name);
        sched_sink_cell(sink, "packing_model", (long)i, "d_rep_mm", p.f[i].d_rep, NULL);
        sched_sink_cell(sink, "packing_model", (long)i, "f_ra_percent", r.f_ra[i], NULL);
        sched_sink_cell(sink, "packing_model", (long)i, "pdf_percent", r.pdf[i], NULL);
        sched_sink_cell(sink, "packing_model", (long)i, "delta_ra_percent", r.dra[i], NULL);
        sched_sink_cell(sink, "packing_model", (long)i, "suffusive", r.suffusive[i], NULL);
        sched_sink_cell(sink, "packing_model", (long)i, "mobile", r.mobile[i], NULL);
    }
    const io_node *ch = io_map_get(root, "experimental_homogeneity");
    const io_node *ha = io_map_get(ch, "h_max_asl"), *hs = io_map_get(ch, "h_max_srt");
    const io_node *hf = io_map_get(ch, "h_field");
    if (ha && hs && hf) {
        double chx;
        core_error e;
        core_error_clear(&e);
        if (psd_ch_exp(ha->num, hs->num, hf->num, &chx, &e) == CORE_OK)
            sched_sink_metric(sink, "ch_exp", chx, "1");
    }
    return CORE_OK;
}

static int run(const sched_run_ctx *ctx, sched_sink *sink, core_error *err)
{
    return sched_criteria_record(ctx, sink, err);
}

const sched_job_type sched_job_criteria = {
    "criteria", "internal-stability assessment of a soil (suffusion criteria)", NULL, run, NULL};
