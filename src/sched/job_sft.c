/*
 * job_sft.c - the `sft` job type: the sequential fill test (thesis 3.2-3.5,
 * 4.3): pours of F1, F1..2, ..., each with the fractions' masses of the full
 * sample, compacted alike; per step height, relative height, porosity, ANNP
 * (table sft_steps), the separation point by the plateau and ANNP rules, and
 * the REV rule of eqs. 4.3/4.4 for the sample.  Metric `porosity` is that of
 * the last step.
 */
#include "job_dem.h"
#include "job_extra.h"
#include "sched_int.h"

#include <math.h>
#include <stddef.h>
#include <stdio.h>

/* The sft block's numbers (defaults: the schema's; steps has none: every
 * fraction of the psd as simulated). */
typedef struct sft_params {
    int steps; /* 0: every fraction */
    double plateau_tolerance;
    int calibrate_steps;
} sft_params;
#define SP(f) offsetof(sft_params, f)
static const jb_param kSftParams[] = {
    {"sft.steps", JB_INT, SP(steps), 1, JB_OPTIONAL},
    {"sft.plateau_tolerance", JB_NUM, SP(plateau_tolerance), 1, 0},
    {"sft.calibrate_steps", JB_INT, SP(calibrate_steps), 1, 0},
};

typedef struct sft_ctx {
    const sched_run_ctx *ctx;
    sched_sink *sink;
    const psd *p;
    jd_series *ser;
    double cyl_r;
    size_t steps; /* the last step: the one whose sections are taken */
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
    jd_sec_params sp;
    if ((rc = jd_section_params(x->ctx, &sp, x->err)))
        return rc;
    int all = sp.every_step;
    if (all || s->k == x->steps) {
        if ((rc = jd_frame(x->sink, &pr->final, pr->sim_time, pr->steps)))
            return rc;
        if ((rc = jd_sections(x->ctx, &pr->final, x->p, x->cyl_r, pr->bed_height, all ? prefix : "",
                              &x->ch_row, x->sink, x->err)))
            return rc;
    }
    /* the pore network of the final packing only (the last step's) */
    if (s->k == x->steps && (rc = jd_csd(x->ctx, &pr->final, x->cyl_r, x->sink, x->err)))
        return rc;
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
    sft_params sp = {.steps = 0};
    if ((rc = jb_bind(ctx->params, kSftParams, sizeof kSftParams / sizeof *kSftParams, &sp, err)))
        return rc;
    size_t steps = sp.steps > 0 ? (size_t)sp.steps : p.n;
    double tol = sp.plateau_tolerance;
    jd_series *ser;
    if ((rc = jd_series_open(ctx, sink, &o.monitor, 1, &ser, err)))
        return rc;
    sft_ctx x = {ctx, sink, &p, ser, 0.5 * o.container_diameter, steps, 0, err};
    pack_sft_result r;
    rc = jx_unstable_hint(&o, pack_sft(&p, mass, steps, &o, tol, on_step, &x, &r, err), err);
    jd_series_destroy(ser);
    if (rc)
        return rc;
    long long nsteps = 0;
    /* The laboratory's SFTs: sft.lab (several tests, with their densities)
     * or the older sft.measured_height_cm (one curve). */
    const io_node *lab = io_path_get(ctx->params, "sft.lab");
    const io_node *mh = io_path_get(ctx->params, "sft.measured_height_cm");
    size_t ncal = (size_t)sp.calibrate_steps;
    double sq_all = 0, sq_cal = 0, sq_held = 0;
    size_t n_all = 0, n_cal = 0, n_held = 0;
    for (size_t k = 0; k < r.nsteps; k++) {
        const pack_sft_step *s = &r.step[k];
        char frac[32], name[64];
        snprintf(frac, sizeof frac, "F1..F%zu", s->k);
        long row = (long)s->k;
        sched_sink_cell(sink, "sft_steps", row, "fractions", 0, frac);
        sched_sink_cell(sink, "sft_steps", row, "height", s->height, NULL);
        sched_sink_cell(sink, "sft_steps", row, "relative_height", s->relative_height, NULL);
        sched_sink_cell(sink, "sft_steps", row, "mass", s->mass_kg, NULL);
        sched_sink_cell(sink, "sft_steps", row, "porosity", s->porosity, NULL);
        sched_sink_cell(sink, "sft_steps", row, "annp", s->annp, NULL);
        sched_sink_cell(sink, "sft_steps", row, "annp_coarse", s->annp_coarse, NULL);
        sched_sink_cell(sink, "sft_steps", row, "coordination", s->coordination, NULL);
        sched_sink_cell(sink, "sft_steps", row, "particles", (double)s->n, NULL);
        sched_sink_cell(sink, "sft_steps", row, "d_min_mm", p.f[k].d_min, NULL);
        /* the laboratory at this step: mean, range and porosity over the tests */
        double hsum = 0, hmin = INFINITY, hmax = -INFINITY, nsum = 0;
        int nh = 0, nn = 0;
        for (size_t t = 0; lab && lab->kind == IO_SEQ && t < lab->count; t++) {
            const io_node *hc = io_map_get(lab->items[t], "height_cm");
            const io_node *rho = io_map_get(lab->items[t], "bulk_density");
            if (hc && hc->kind == IO_SEQ && k < hc->count) {
                double hk = 1e-2 * io_num(hc->items[k], NAN);
                hsum += hk;
                hmin = fmin(hmin, hk);
                hmax = fmax(hmax, hk);
                nh++;
            }
            if (rho && rho->kind == IO_SEQ && k < rho->count) {
                /* g/cm3 against the soil's particle density in kg/m3 */
                nsum += 1.0 - 1e3 * io_num(rho->items[k], NAN) / p.density;
                nn++;
            }
        }
        if (!lab && mh && mh->kind == IO_SEQ && k < mh->count) {
            hsum = hmin = hmax = 1e-2 * io_num(mh->items[k], NAN);
            nh = 1;
        }
        if (nh) {
            /* the laboratory's height of this step (its mean over the tests)
             * and how far the simulation is from it (relative, %) */
            double hm = hsum / nh, e = (s->height - hm) / hm;
            sched_sink_cell(sink, "sft_steps", row, "measured_height", hm, NULL);
            snprintf(name, sizeof name, "step%zu.height_measured", s->k);
            sched_sink_metric(sink, name, hm, "m");
            snprintf(name, sizeof name, "step%zu.height_error", s->k);
            sched_sink_metric(sink, name, 100.0 * e, "%");
            if (lab) {
                sched_sink_cell(sink, "sft_steps", row, "lab_min", hmin, NULL);
                sched_sink_cell(sink, "sft_steps", row, "lab_max", hmax, NULL);
                snprintf(name, sizeof name, "step%zu.height_lab_min", s->k);
                sched_sink_metric(sink, name, hmin, "m");
                snprintf(name, sizeof name, "step%zu.height_lab_max", s->k);
                sched_sink_metric(sink, name, hmax, "m");
                /* inside the laboratory's range widened by 3 % of its mean */
                snprintf(name, sizeof name, "step%zu.in_lab_band", s->k);
                sched_sink_metric(sink, name,
                                  s->height >= hmin - 0.03 * hm && s->height <= hmax + 0.03 * hm,
                                  "bool");
            }
            sq_all += e * e;
            n_all++;
            if (ncal && s->k <= ncal) {
                sq_cal += e * e;
                n_cal++;
            } else if (ncal) {
                sq_held += e * e;
                n_held++;
            }
        }
        if (nn) {
            double nl = nsum / nn;
            sched_sink_cell(sink, "sft_steps", row, "porosity_lab", nl, NULL);
            snprintf(name, sizeof name, "step%zu.porosity_lab", s->k);
            sched_sink_metric(sink, name, nl, "1");
            snprintf(name, sizeof name, "step%zu.porosity_error", s->k);
            sched_sink_metric(sink, name, s->porosity - nl, "1");
        }
        nsteps += (long long)s->steps;
    }
    /* runs.particles: the final packing's (the last step's) grains, as for
     * every other job type; runs.steps: the engine's steps of all the pours */
    sched_sink_counts(sink, r.nsteps ? (long long)r.step[r.nsteps - 1].n : 0, nsteps);
    if (n_all)
        sched_sink_metric(sink, "sft.height_error_rms", 100.0 * sqrt(sq_all / (double)n_all), "%");
    if (n_cal)
        sched_sink_metric(sink, "sft.height_error_rms_calibration",
                          100.0 * sqrt(sq_cal / (double)n_cal), "%");
    if (n_held)
        sched_sink_metric(sink, "sft.height_error_rms_heldout",
                          100.0 * sqrt(sq_held / (double)n_held), "%");
    const pack_sft_step *last = &r.step[r.nsteps - 1];
    sched_sink_metric(sink, "porosity", last->porosity, "1");
    sched_sink_metric(sink, "height_max", last->height / last->relative_height, "m");
    /* D_s: the skeleton F1..Fk.  The plateau only when a later step
     * confirms it (else separation.plateau_undetermined); the ANNP rules on
     * all grains, on the F1 grains, and the thesis's "ANNP > 6" reading
     * (0: none found). */
    if (r.plateau_determined) {
        sched_sink_metric(sink, "separation.plateau", (double)r.separation_plateau, "fraction");
        sched_sink_metric(sink, "separation.plateau_d_mm", p.f[r.separation_plateau - 1].d_min,
                          "mm");
    }
    sched_sink_metric(sink, "separation.plateau_undetermined", !r.plateau_determined, "bool");
    sched_sink_metric(sink, "separation.annp", (double)r.separation_annp, "fraction");
    sched_sink_metric(sink, "separation.annp_coarse", (double)r.separation_annp_coarse, "fraction");
    sched_sink_metric(sink, "separation.annp6", (double)r.separation_annp6, "fraction");
    /* The REV rule (eqs. 4.3, 4.4) for this sample, and whether the
     * skeleton formed: a plateau before the last step. */
    pack_rev_rule rule;
    double ratio = 1e3 * o.container_diameter / psd_dmax(&p);
    pack_rev_rule_eval(mass, ratio, &rule);
    sched_sink_metric(sink, "rev.mass_limit", rule.mass_limit_kg, "kg");
    sched_sink_metric(sink, "rev.rule_satisfied", rule.satisfied, "bool");
    sched_sink_metric(sink, "rev.skeleton_formed", r.separation_plateau > 1 && r.plateau_determined,
                      "bool");
    sched_sink_metric(sink, "rev.diameter_ratio", ratio, "1");
    /* The suffusion criteria of the soil as given, when the job asks. */
    const io_node *cr = io_map_get(ctx->params, "criteria");
    if (cr && !cr->defaulted)
        return sched_criteria_record(ctx, sink, err);
    return CORE_OK;
}

int sched_check_sft(const sched_run_ctx *ctx, core_errlist *errs)
{
    psd p;
    int rc = jx_check_poured(ctx, "an SFT", &p, errs);
    if (rc)
        return rc;
    const io_node *st = io_path_get(ctx->params, "sft.steps");
    if (st && (st->num < 1 || st->num > (double)p.n)) {
        core_error e;
        core_error_clear(&e);
        core_error_set(&e, CORE_EINVAL,
                       "the SFT has one step per fraction: 1..%zu for this psd (as simulated, "
                       "after any truncation), found %g",
                       p.n, st->num);
        io_error_at(&e, ctx->doc, st, "sft.steps");
        core_errlist_push(errs, &e);
        return CORE_EINVAL;
    }
    return CORE_OK;
}

/* the blocks this type reads, made by the plan when the job leaves them out */
static const char *const kBlocks[] = {"material", "dem",    "deposition", "compaction",
                                      "measure",  "output", "sft",        NULL};

const sched_job_type sched_job_sft = {
    "sft", "sequential fill test: pours of F1, F1..2, ... and the separation point", "sft", run,
    kBlocks};
