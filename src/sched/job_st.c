/*
 * job_st.c - the `st` job type: one suffusion-test validation case (thesis
 * 6.4, Table 6.3): the sample built by the case's preparation
 * (pack_layered: at once, layers, sublayers, descending), the C_H of a
 * section image near each layer's top surface and their COV (Table 6.3's
 * measure of homogeneity), the packing model's verdict and its suffusive
 * and mobile fractions of the soil as given (before any truncation), next
 * to the thesis's measured data for the case from the job file.
 *
 * Metrics: st.ch_cov_simulated, st.ch_mean_simulated (%), st.ch_cov_measured
 * (%, when given), st.washout_measured (%), st.porosity_simulated,
 * st.porosity_measured (1, when given), st.permeability_measured (m/s, when
 * given), st.layers, st.placements, st.compactions, the pour metrics of the
 * final sample (porosity, bed_height, ...) and those of sched_criteria_record.
 * Tables: st_layers (row = layer 1..n: ch or the text "undefined",
 * porosity, z_top, z_section, particles, mass) and st_fractions (row =
 * fraction index 0.. of the soil as given, as table packing_model: fraction,
 * predicted_suffusive, predicted_mobile, measured_moved and
 * measured_suffusive 0/1 when the job gives them).
 */
#include "analysis.h"
#include "job_dem.h"
#include "job_extra.h"
#include "sched_int.h"

#include <stddef.h>
#include <stdio.h>
#include <string.h>

/* The st block's keys (defaults: the schema's). */
typedef struct st_params {
    const char *preparation, *descending;
    int layers, sublayers;
    double section_depth_dmax;
} st_params;
#define SP(f) offsetof(st_params, f)
static const jb_param kStParams[] = {
    {"st.preparation", JB_STR, SP(preparation), 1, 0},
    {"st.descending", JB_STR, SP(descending), 1, 0},
    {"st.layers", JB_INT, SP(layers), 1, 0},
    {"st.sublayers", JB_INT, SP(sublayers), 1, 0},
    {"st.section_depth_dmax", JB_NUM, SP(section_depth_dmax), 1, 0},
};

/* Non-zero when the sequence of fraction names holds name. */
static int listed(const io_node *seq, const char *name)
{
    for (size_t i = 0; seq && i < seq->count; i++)
        if (seq->items[i]->str && strcmp(seq->items[i]->str, name) == 0)
            return 1;
    return 0;
}

static int record_fractions(const sched_run_ctx *ctx, sched_sink *sink, core_error *err)
{
    psd full;
    psd_pm_result r;
    int rc = sched_soil_model(ctx, &full, &r, err);
    if (rc)
        return rc;
    const io_node *moved = io_path_get(ctx->params, "st.measured.moved");
    const io_node *suff = io_path_get(ctx->params, "st.measured.suffusive");
    for (size_t i = 0; i < full.n; i++) {
        long row = (long)i;
        sched_sink_cell(sink, "st_fractions", row, "fraction", 0, full.f[i].name);
        sched_sink_cell(sink, "st_fractions", row, "predicted_suffusive", r.suffusive[i], NULL);
        sched_sink_cell(sink, "st_fractions", row, "predicted_mobile", r.mobile[i], NULL);
        if (moved)
            sched_sink_cell(sink, "st_fractions", row, "measured_moved",
                            listed(moved, full.f[i].name), NULL);
        if (suff)
            sched_sink_cell(sink, "st_fractions", row, "measured_suffusive",
                            listed(suff, full.f[i].name), NULL);
    }
    return CORE_OK;
}

static void record_measured(const io_node *root, sched_sink *sink)
{
    const io_node *m = io_path_get(root, "st.measured");
    const io_node *v;
    if ((v = io_map_get(m, "ch_cov")))
        sched_sink_metric(sink, "st.ch_cov_measured", v->num, "%");
    if ((v = io_map_get(m, "porosity")))
        sched_sink_metric(sink, "st.porosity_measured", 1e-2 * v->num, "1");
    if ((v = io_map_get(m, "permeability")))
        sched_sink_metric(sink, "st.permeability_measured", v->num, "m/s");
    if ((v = io_map_get(m, "washout")))
        sched_sink_metric(sink, "st.washout_measured", v->num, "%");
}

static int run(const sched_run_ctx *ctx, sched_sink *sink, core_error *err)
{
    const io_node *root = ctx->params;
    psd p;
    double mass;
    pack_layered_options o = PACK_LAYERED_OPTIONS_INIT;
    int rc = jd_read_sample(ctx, "an ST sample", &p, &mass, &o.pour, sink, err);
    if (rc)
        return rc;
    st_params sp;
    if ((rc = jb_bind(root, kStParams, sizeof kStParams / sizeof *kStParams, &sp, err)))
        return rc;
    const char *prep = sp.preparation;
    if (pack_prep_from_name(prep, &o.preparation))
        return core_error_set(err, CORE_EINVAL,
                              "st.preparation: unknown '%s' (at_once, layers, sublayers, "
                              "descending)",
                              prep);
    o.layers = sp.layers;
    o.sublayers = sp.sublayers;
    o.descending_whole = strcmp(sp.descending, "whole_sample") == 0;
    jd_series *ser;
    if ((rc = jd_series_open(ctx, sink, &o.pour.monitor, 0, &ser, err)))
        return rc;
    pack_layered_result r;
    rc = jx_unstable_hint(&o.pour, pack_layered(&p, mass, &o, &r, err), err);
    if (!rc)
        rc = jd_series_flush(ser, "");
    jd_series_destroy(ser);
    if (rc)
        return rc;
    const int n = r.layers;
    const double R = 0.5 * o.pour.container_diameter, dmax = 1e-3 * psd_dmax(&p);
    jd_pour_metrics(sink, "", &p, &r.pour);
    sched_sink_counts(sink, (long long)r.pour.n, (long long)r.pour.steps);
    if ((rc = jd_frame(sink, &r.pour.final, r.pour.sim_time, r.pour.steps)))
        goto out;

    /* The surface of each layer: a section D_max/2 (section_depth_dmax)
     * below its top, as the thesis's images of each layer's surface. */
    double z[PACK_MAX_LAYERS], ch[PACK_MAX_LAYERS];
    int def[PACK_MAX_LAYERS];
    double depth = dmax * sp.section_depth_dmax;
    for (int k = 0; k < n; k++) {
        double zlo = k ? r.layer[k - 1].z_top : 0.0;
        z[k] = r.layer[k].z_top - depth;
        if (z[k] < zlo)
            z[k] = 0.5 * (zlo + r.layer[k].z_top); /* a layer thinner than the depth */
    }
    if ((rc = jd_ch_at(ctx, &r.pour.final, &p, R, r.pour.bed_height, z, n, ch, def, NULL, err)))
        goto out;
    for (int k = 0; k < n; k++) {
        long row = k + 1;
        if (def[k])
            sched_sink_cell(sink, "st_layers", row, "ch", ch[k], NULL);
        else
            sched_sink_cell(sink, "st_layers", row, "ch", 0, "undefined");
        sched_sink_cell(sink, "st_layers", row, "porosity", r.layer[k].porosity, NULL);
        sched_sink_cell(sink, "st_layers", row, "z_top", r.layer[k].z_top, NULL);
        sched_sink_cell(sink, "st_layers", row, "z_section", z[k], NULL);
        sched_sink_cell(sink, "st_layers", row, "particles", (double)r.layer[k].n, NULL);
        sched_sink_cell(sink, "st_layers", row, "mass", r.layer[k].mass_kg, NULL);
    }
    an_ch_stats st;
    core_error e2;
    core_error_clear(&e2);
    if (an_ch_stats_compute(ch, def, (size_t)n, &st, &e2) == CORE_OK) {
        sched_sink_metric(sink, "st.ch_cov_simulated", st.cov, "%");
        sched_sink_metric(sink, "st.ch_mean_simulated", st.mean, "%");
    }
    sched_sink_metric(sink, "st.porosity_simulated", r.pour.porosity, "1");
    sched_sink_metric(sink, "st.layers", n, "1");
    sched_sink_metric(sink, "st.placements", (double)r.placements, "1");
    sched_sink_metric(sink, "st.compactions", (double)r.compactions, "1");
    record_measured(root, sink);
    if ((rc = record_fractions(ctx, sink, err)))
        goto out;
    rc = sched_criteria_record(ctx, sink, err);
out:
    pack_layered_result_free(&r);
    return rc;
}

/* the blocks this type reads, made by the plan when the job leaves them out */
static const char *const kBlocks[] = {"material", "dem",    "deposition", "compaction",
                                      "measure",  "output", NULL};

int sched_check_st(const sched_run_ctx *ctx, core_errlist *errs)
{
    psd p;
    return jx_check_poured(ctx, "an ST sample", &p, errs);
}

const sched_job_type sched_job_st = {
    "st", "suffusion-test validation case: a layered sample preparation and its layers' C_H", "st",
    run, kBlocks};
