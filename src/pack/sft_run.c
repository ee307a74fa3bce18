/*
 * sft_run.c - the sequential fill test as DEM pours: step k pours F1..Fk
 * with every fraction's mass of the full sample (appendix B.1's kgv/frakmass
 * rule), compacted as the options say; heights, relative heights, porosity,
 * ANNP, and the separation point by the plateau and ANNP rules.
 */
#include "pack.h"

#include <stdio.h>
#include <string.h>

int pack_sft(const psd *p, double total_mass_kg, size_t nsteps, const pack_pour_options *opt,
             double plateau_tol, pack_sft_step_fn on_step, void *ctx, pack_sft_result *res,
             core_error *err)
{
    memset(res, 0, sizeof *res);
    if (nsteps == 0 || nsteps > p->n)
        return core_error_set(err, CORE_EINVAL, "the SFT needs 1..%zu steps, asked %zu", p->n,
                              nsteps);
    res->plateau_tol = plateau_tol;
    double h[PSD_MAX_FRACTIONS], annp[PSD_MAX_FRACTIONS], annp1[PSD_MAX_FRACTIONS];
    for (size_t k = 1; k <= nsteps; k++) {
        double m[PSD_MAX_FRACTIONS], tot;
        psd step_psd;
        int rc = pack_sft_step_masses(p, total_mass_kg, k, m, &tot, err);
        if (rc)
            return rc;
        if ((rc = psd_first(p, k, &step_psd, err)))
            return rc;
        pack_pour_options o = *opt;
        o.stream = core_rng_substream(opt->stream, k);
        pack_pour_result pr;
        if ((rc = pack_pour(&step_psd, tot, &o, &pr, err))) {
            char msg[CORE_ERR_MSG];
            snprintf(msg, sizeof msg, "SFT step F1..F%zu: %s", k, err->msg);
            snprintf(err->msg, sizeof err->msg, "%s", msg);
            return rc;
        }
        pack_sft_step *s = &res->step[k - 1];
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
        h[k - 1] = s->height;
        annp[k - 1] = s->annp;
        annp1[k - 1] = s->annp_coarse;
        res->nsteps = k;
        if (on_step && (rc = on_step(ctx, s, &pr))) {
            pack_pour_result_free(&pr);
            return core_error_set(err, rc, "SFT step F1..F%zu: its results could not be kept", k);
        }
        pack_pour_result_free(&pr);
    }
    double hmax = 0;
    for (size_t k = 0; k < res->nsteps; k++)
        if (h[k] > hmax)
            hmax = h[k];
    for (size_t k = 0; k < res->nsteps; k++)
        res->step[k].relative_height = hmax > 0 ? h[k] / hmax : 0.0;
    res->separation_plateau = pack_sft_separation_plateau(h, res->nsteps, plateau_tol);
    res->plateau_determined =
        pack_sft_plateau_determined(res->separation_plateau, res->nsteps);
    res->separation_annp = pack_sft_separation_annp(annp, res->nsteps);
    res->separation_annp_coarse = pack_sft_separation_annp(annp1, res->nsteps);
    res->separation_annp6 = pack_sft_separation_annp6(annp, res->nsteps);
    return CORE_OK;
}
