/*
 * sft.c - the rules of the sequential fill test, the REV rule and the MFBA
 * growth factor (thesis sections 3.2-3.5, 4.3-4.4, appendix B).
 */
#include "pack.h"

#include <math.h>
#include <string.h>

int pack_sft_step_masses(const psd *p, double total_mass_kg, size_t k, double *mass_kg,
                         double *step_total_kg, core_error *err)
{
    if (k == 0 || k > p->n)
        return core_error_set(err, CORE_EINVAL, "SFT step F1..F%zu: the PSD has %zu fractions", k,
                              p->n);
    if (!(total_mass_kg > 0))
        return core_error_set(err, CORE_EINVAL, "the sample mass must be positive, found %g kg",
                              total_mass_kg);
    double sum = 0;
    for (size_t i = 0; i < k; i++) {
        mass_kg[i] = total_mass_kg * p->f[i].mass / 100.0;
        sum += mass_kg[i];
    }
    *step_total_kg = sum;
    return CORE_OK;
}

size_t pack_sft_separation_plateau(const double *h, size_t n, double tol)
{
    double hmax = 0;
    for (size_t i = 0; i < n; i++)
        if (h[i] > hmax)
            hmax = h[i];
    for (size_t i = 0; i < n; i++)
        if (h[i] >= (1.0 - tol) * hmax)
            return i + 1;
    return 0;
}

size_t pack_sft_separation_annp(const double *annp, size_t n)
{
    size_t best = 0;
    double rise = 0;
    for (size_t i = 0; i + 1 < n; i++)
        if (annp[i + 1] - annp[i] > rise) {
            rise = annp[i + 1] - annp[i];
            best = i + 1;
        }
    return best;
}

void pack_rev_rule_eval(double mass_kg, double ratio, pack_rev_rule *out)
{
    /* eq. 4.3: M_REV > 3.2 kg; eq. 4.4: M_REV > 1.01 (D_cyl/D_max) - 1.66 kg
     * and D_cyl/D_max >= 5. */
    double lim = 1.01 * ratio - 1.66;
    out->mass_limit_kg = lim > 3.2 ? lim : 3.2;
    out->mass_ok = mass_kg > out->mass_limit_kg;
    out->diameter_ok = ratio >= 5.0;
    out->satisfied = out->mass_ok && out->diameter_ok;
}

double pack_mfba_growrate(double pressure, double target)
{
    /* Appendix B.2: growrate = 1.01^((growpress + growpressdelta - cpress) /
     * growpress), growpressdelta = growpress / 1e4. */
    return pow(1.01, (target + target / 1e4 - pressure) / target);
}

double pack_mfba_growrate_base(double pressure, double target, double log_base)
{
    double x = (target + target / 1e4 - pressure) / target;
    if (x > 1.0)
        x = 1.0;
    if (x < -1.0)
        x = -1.0;
    return exp(log_base * x);
}

size_t pack_sft_separation_annp6(const double *annp, size_t n)
{
    /* thesis 4.3.3: "by ANNP higher than 6 in a SFT process all coarser
     * fractions belong to the soil skeleton": at the first step whose ANNP
     * exceeds 6 the fractions coarser than the one it adds are the
     * skeleton */
    for (size_t i = 0; i < n; i++)
        if (annp[i] > 6.0)
            return i;
    return 0;
}

int pack_sft_plateau_determined(size_t k, size_t n)
{
    /* the first step within the tolerance of the largest height is a
     * plateau only when a later step confirms it */
    return k > 0 && k < n;
}

int pack_sft_separation_seeds(const double *h, size_t nseeds, size_t nsteps, double tol,
                              double conf, pack_sft_seed_rule *out, core_error *err)
{
    memset(out, 0, sizeof *out);
    if (nseeds < 2 || nsteps < 2 || nsteps > PSD_MAX_FRACTIONS)
        return core_error_set(err, CORE_EINVAL,
                              "the plateau over seeds needs 2 or more seeds and 2..%d steps (found "
                              "%zu seeds, %zu steps)",
                              PSD_MAX_FRACTIONS, nseeds, nsteps);
    if (!(conf > 0.5 && conf < 1.0) || !(tol > 0.0))
        return core_error_set(err, CORE_EINVAL,
                              "the plateau over seeds needs 0.5 < confidence < 1 and tol > 0");
    out->nsteps = nsteps;
    out->nseeds = nseeds;
    const double tq = core_t_quantile(conf, (double)(nseeds - 1));
    for (size_t k = 1; k < nsteps; k++) {
        double sum = 0.0, sq = 0.0;
        for (size_t s = 0; s < nseeds; s++) {
            const double *hs = h + s * nsteps;
            double hmax = 0.0;
            for (size_t j = 0; j < nsteps; j++)
                hmax = fmax(hmax, hs[j]);
            double lift = hmax > 0.0 ? (hs[k] - hs[k - 1]) / hmax : 0.0;
            sum += lift;
            sq += lift * lift;
        }
        double mean = sum / (double)nseeds;
        double var = (sq - (double)nseeds * mean * mean) / (double)(nseeds - 1);
        double sd = var > 0.0 ? sqrt(var) : 0.0;
        out->lift_mean[k] = mean;
        out->lift_sd[k] = sd;
        out->lift_upper[k] = mean + tq * sd / sqrt((double)nseeds);
        if (!out->skeleton && out->lift_upper[k] < tol)
            out->skeleton = k; /* step k + 1 adds fill: the skeleton is F1..Fk */
    }
    return CORE_OK;
}
