/*
 * sft_run.c - the sequential fill test as DEM pours: step k pours F1..Fk
 * with every fraction's mass of the full sample (appendix B.1's kgv/frakmass
 * rule), compacted as the options say; heights, relative heights, porosity,
 * ANNP, and the separation point by the plateau and ANNP rules.
 */
#include "pack_internal.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

/* For progress reports only: each step's share of the SFT's work, by its
 * particle count (the same draw its pour makes) over its time step, which
 * the smallest grain sets (dt_fraction of its Rayleigh time, proportional to
 * its radius; a fixed dem.dt: the count alone).  It assumes steps of like
 * simulated time: PSD2's SFT at 1/5 M ran 1.0-2.4 s per step and did 0.55 G
 * particle-steps in step 4 against 11.1 G in step 5; this gives step 4 0.051
 * of step 5, the count alone 0.15.  Equal shares where a count cannot be had
 * (the step's pour then reports the error itself). */
static void sft_weights(const psd *p, double total_mass_kg, size_t nsteps,
                        const pack_pour_options *opt, pack_cursor *cur)
{
    double sum = 0.0;
    for (size_t k = 1; k <= nsteps; k++) {
        double m[PSD_MAX_FRACTIONS], tot;
        psd step_psd;
        double *r = NULL;
        int *fr = NULL;
        size_t n = 0;
        core_error e;
        core_error_clear(&e);
        if (pack_sft_step_masses(p, total_mass_kg, k, m, &tot, &e) ||
            psd_first(p, k, &step_psd, &e) ||
            pack_psd_particles(&step_psd, tot, opt->seed, core_rng_substream(opt->stream, k), &r,
                               &fr, &n, &e))
            n = 0;
        double rmin = INFINITY;
        for (size_t i = 0; i < n; i++)
            rmin = r[i] < rmin ? r[i] : rmin;
        core_free(r);
        core_free(fr);
        double wk = (double)n;
        if (n > 0 && opt->dt <= 0.0 && rmin > 0.0)
            wk /= rmin;
        cur->sft_weight[k - 1] = wk;
        sum += wk;
    }
    for (size_t k = 0; k < nsteps; k++)
        cur->sft_weight[k] = sum > 0 ? cur->sft_weight[k] / sum : 1.0 / (double)nsteps;
    cur->sft_steps = nsteps;
}

int pack_sft(const psd *p, double total_mass_kg, size_t nsteps, const pack_pour_options *opt,
             double plateau_tol, pack_sft_step_fn on_step, void *ctx, pack_sft_result *res,
             core_error *err)
{
    memset(res, 0, sizeof *res);
    if (nsteps == 0 || nsteps > p->n)
        return core_error_set(err, CORE_EINVAL, "the SFT needs 1..%zu steps, asked %zu", p->n,
                              nsteps);
    /* The SFT's frame: u[0] the steps done; bytes: their results.  A
     * checkpoint taken in step k resumes in step k, the steps before it
     * done (their on_step calls were made before). */
    pack_cursor *cur = pack_cursor_create();
    if (!cur)
        return core_error_set(err, CORE_ENOMEM, "out of memory");
    int rc = CORE_OK;
    pack_frame *f = NULL;
    if (opt->monitor.resume_from &&
        (rc = pack_cursor_load(cur, opt->monitor.resume_from, opt->monitor.resume_len, err)))
        goto out;
    if (!(f = pack_enter(cur, PACK_FRAME_SFT, err))) {
        rc = err->code;
        goto out;
    }
    if ((rc = pack_frame_bytes(f, sizeof *res, err)))
        goto out;
    sft_weights(p, total_mass_kg, nsteps, opt, cur);
    pack_sft_result *done = (pack_sft_result *)f->bytes;
    done->plateau_tol = plateau_tol;
    for (size_t k = (size_t)f->u[0] + 1; k <= nsteps; k++) {
        double m[PSD_MAX_FRACTIONS], tot;
        psd step_psd;
        if ((rc = pack_sft_step_masses(p, total_mass_kg, k, m, &tot, err)))
            goto out;
        if ((rc = psd_first(p, k, &step_psd, err)))
            goto out;
        pack_pour_options o = *opt;
        o.stream = core_rng_substream(opt->stream, k);
        o.cursor = cur;
        pack_pour_result pr;
        if ((rc = pack_pour(&step_psd, tot, &o, &pr, err))) {
            if (rc != CORE_EINTR) {
                char msg[CORE_ERR_MSG];
                snprintf(msg, sizeof msg, "SFT step F1..F%zu: %s", k, err->msg);
                snprintf(err->msg, sizeof err->msg, "%s", msg);
            }
            goto out;
        }
        pack_sft_step *s = &done->step[k - 1];
        s->k = k;
        s->mass_kg = pr.mass_kg;
        s->n = pr.n;
        s->height = pr.bed_height;
        s->porosity = pr.porosity;
        s->annp = pr.annp;
        s->annp_coarse = pr.annp_fraction[0];
        s->coordination = pr.coordination;
        s->layer_porosity_cov = pr.layer_porosity_cov;
        s->steps = pr.steps;
        s->particle_steps = pr.particle_steps;
        done->nsteps = k;
        f->u[0] = k;
        if (on_step && (rc = on_step(ctx, s, &pr))) {
            pack_pour_result_free(&pr);
            rc = core_error_set(err, rc, "SFT step F1..F%zu: its results could not be kept", k);
            goto out;
        }
        pack_pour_result_free(&pr);
    }
    *res = *done;
    double h[PSD_MAX_FRACTIONS], annp[PSD_MAX_FRACTIONS], annp1[PSD_MAX_FRACTIONS];
    double hmax = 0;
    /* read once: both loops cover the same steps (the static analyzer lost
     * that through the struct copy, and took h[] as unset) */
    const size_t ns = res->nsteps;
    for (size_t k = 0; k < ns; k++) {
        h[k] = res->step[k].height;
        annp[k] = res->step[k].annp;
        annp1[k] = res->step[k].annp_coarse;
        hmax = fmax(hmax, h[k]);
    }
    for (size_t k = 0; k < ns; k++)
        res->step[k].relative_height = hmax > 0 ? h[k] / hmax : 0.0;
    res->separation_plateau = pack_sft_separation_plateau(h, res->nsteps, plateau_tol);
    res->plateau_determined = pack_sft_plateau_determined(res->separation_plateau, res->nsteps);
    res->separation_annp = pack_sft_separation_annp(annp, res->nsteps);
    res->separation_annp_coarse = pack_sft_separation_annp(annp1, res->nsteps);
    res->separation_annp6 = pack_sft_separation_annp6(annp, res->nsteps);
out:
    if (f)
        pack_leave(cur);
    pack_cursor_destroy(cur);
    return rc;
}
