/*
 * job_sft.c - the `sft` job type: the sequential fill test (thesis 3.2-3.5,
 * 4.3): pours of F1, F1..2, ..., each with the fractions' masses of the full
 * sample, compacted alike; per step height, relative height, porosity, ANNP
 * (table sft_steps), the separation point by the plateau and ANNP rules, and
 * the REV rule of eqs. 4.3/4.4 for the sample.  Metric `porosity` is that of
 * the last step.
 */
#include "job_dem.h"
#include "sched_int.h"

#include <math.h>
#include <stdio.h>

typedef struct sft_ctx {
    const sched_run_ctx *ctx;
    sched_sink *sink;
    const psd *p;
    jd_series *ser;
    double cyl_r;
    long ch_row;
    core_error *err;
} sft_ctx;

static int on_step(void *c, const pack_sft_step *s, const pack_pour_result *pr)
{
    sft_ctx *x = c;
    char prefix[32];
    snprintf(prefix, sizeof prefix, "step%zu.", s->k);
    jd_pour_metrics(x->sink, prefix, x->p, pr);
    int rc = jd_series_flush(x->ser, prefix);
    if (rc)
        return rc;
    const io_node *sec = io_path_get(x->ctx->params, "measure.sections");
    int all = io_map_get(sec, "every_step") && io_map_get(sec, "every_step")->bval;
    if (all || s->k == (size_t)io_num(io_path_get(x->ctx->params, "sft.steps"), (double)x->p->n)) {
        if ((rc = jd_frame(x->sink, &pr->final, pr->sim_time, pr->steps)))
            return rc;
        if ((rc = jd_sections(x->ctx, &pr->final, x->p, x->cyl_r, pr->bed_height,
                              all ? prefix : "", &x->ch_row, x->sink, x->err)))
            return rc;
    }
    return CORE_OK;
}

static int run(const sched_run_ctx *ctx, sched_sink *sink, core_error *err)
{
    psd p;
    double mass;
    pack_pour_options o;
    int rc = jd_read_sample(ctx, "an SFT", &p, &mass, &o, sink, err);
    if (rc)
        return rc;
    size_t steps = (size_t)io_num(io_path_get(ctx->params, "sft.steps"), (double)p.n);
    double tol = io_num(io_path_get(ctx->params, "sft.plateau_tolerance"), 0.02);
    jd_series *ser = jd_series_create(sink);
    if (!ser)
        return core_error_set(err, CORE_ENOMEM, "out of memory");
    jd_series_monitor(ser, &o.monitor);
    sft_ctx x = {ctx, sink, &p, ser, 0.5 * o.container_diameter, 0, err};
    pack_sft_result r;
    rc = pack_sft(&p, mass, steps, &o, tol, on_step, &x, &r, err);
    jd_series_destroy(ser);
    if (rc)
        return rc;
    long long particles = 0, nsteps = 0;
    double sq_err = 0;
    size_t n_meas = 0;
    for (size_t k = 0; k < r.nsteps; k++) {
        const pack_sft_step *s = &r.step[k];
        char frac[32];
        snprintf(frac, sizeof frac, "F1..F%zu", s->k);
        long row = (long)s->k;
        sched_sink_cell(sink, "sft_steps", row, "fractions", 0, frac);
        sched_sink_cell(sink, "sft_steps", row, "height", s->height, NULL);
        sched_sink_cell(sink, "sft_steps", row, "relative_height", s->relative_height, NULL);
        sched_sink_cell(sink, "sft_steps", row, "mass", s->mass_kg, NULL);
        sched_sink_cell(sink, "sft_steps", row, "porosity", s->porosity, NULL);
        sched_sink_cell(sink, "sft_steps", row, "annp", s->annp, NULL);
        sched_sink_cell(sink, "sft_steps", row, "coordination", s->coordination, NULL);
        sched_sink_cell(sink, "sft_steps", row, "particles", (double)s->n, NULL);
        sched_sink_cell(sink, "sft_steps", row, "d_min_mm", p.f[k].d_min, NULL);
        const io_node *mh = io_path_get(ctx->params, "sft.measured_height_cm");
        if (mh && mh->kind == IO_SEQ && k < mh->count) {
            /* The laboratory's height of this step and how far the
             * simulation is from it (relative, %). */
            double hm = 1e-2 * io_num(mh->items[k], NAN);
            char name[64];
            sched_sink_cell(sink, "sft_steps", row, "measured_height", hm, NULL);
            snprintf(name, sizeof name, "step%zu.height_measured", s->k);
            sched_sink_metric(sink, name, hm, "m");
            snprintf(name, sizeof name, "step%zu.height_error", s->k);
            sched_sink_metric(sink, name, 100.0 * (s->height - hm) / hm, "%");
            sq_err += pow((s->height - hm) / hm, 2);
            n_meas++;
        }
        particles += (long long)s->n;
        nsteps += (long long)s->steps;
    }
    sched_sink_counts(sink, particles, nsteps);
    if (n_meas)
        sched_sink_metric(sink, "sft.height_error_rms", 100.0 * sqrt(sq_err / (double)n_meas), "%");
    const pack_sft_step *last = &r.step[r.nsteps - 1];
    sched_sink_metric(sink, "porosity", last->porosity, "1");
    sched_sink_metric(sink, "height_max", last->height / last->relative_height, "m");
    /* D_s: the skeleton F1..Fk (k = 0: none found). */
    sched_sink_metric(sink, "separation.plateau", (double)r.separation_plateau, "fraction");
    sched_sink_metric(sink, "separation.annp", (double)r.separation_annp, "fraction");
    if (r.separation_plateau > 0)
        sched_sink_metric(sink, "separation.plateau_d_mm",
                          p.f[r.separation_plateau - 1].d_min, "mm");
    /* The REV rule (eqs. 4.3, 4.4) for this sample, and whether the
     * skeleton formed: a plateau before the last step. */
    pack_rev_rule rule;
    double ratio = 1e3 * o.container_diameter / psd_dmax(&p);
    pack_rev_rule_eval(mass, ratio, &rule);
    sched_sink_metric(sink, "rev.mass_limit", rule.mass_limit_kg, "kg");
    sched_sink_metric(sink, "rev.rule_satisfied", rule.satisfied, "bool");
    sched_sink_metric(sink, "rev.skeleton_formed",
                      r.separation_plateau > 1 && r.separation_plateau < r.nsteps, "bool");
    sched_sink_metric(sink, "rev.diameter_ratio", ratio, "1");
    /* The suffusion criteria of the soil as given, when the job asks. */
    const io_node *cr = io_map_get(ctx->params, "criteria");
    if (cr && !cr->defaulted)
        return sched_criteria_record(ctx, sink, err);
    return CORE_OK;
}

const sched_job_type sched_job_sft = {
    "sft", "sequential fill test: pours of F1, F1..2, ... and the separation point", "sft", run};
