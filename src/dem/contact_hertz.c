/*
 * contact_hertz.c - the contact law "hertz" (the default) of LIGGGHTS 3.8
 * `pair_style gran model hertz tangential history [cohesion sjkr]
 * [rolling_friction epsd2]`: Hertz-Mindlin with damping from the
 * coefficient of restitution.
 *
 * Sources: LIGGGHTS-PUBLIC 3.8 src/normal_model_hertz.h (the tangential,
 * cohesion and rolling models are contact_parts.h); the formulas are also
 * written out in shared/reference/dem-benchmarks.md.  Di Renzo & Di Maio
 * (2004, Chem. Eng. Sci. 59) for Hertz-Mindlin.
 */
#include "contact_parts.h"

/* sqrt(5/6), normal_model_hertz.h */
#define DEM_SQRT_5_6 0.91287092917527685576

DEM_INLINE void hertz_history_eval(const dem_contact_in *in, double hist[3], double rhist[3],
                                   dem_contact_out *out)
{
    const dem_pair_props *pp = in->pp;
    const double delta = in->delta;
    /* a = sqrt(R* d), S_n = 2 Y* a, S_t = 8 G* a, k_n = 4/3 Y* a, k_t = S_t
     * (normal_model_hertz.h; Di Renzo & Di Maio 2004 eqs. 2, 13). */
    const double a = sqrt(in->reff * delta);
    const double Sn = 2.0 * pp->Y * a;
    const double St = 8.0 * pp->G * a;
    const double kn = (4.0 / 3.0) * pp->Y * a;
    const double kt = St;
    /* gamma = -2 sqrt(5/6) beta sqrt(S m*), beta = ln e / sqrt(ln^2 e + pi^2) */
    const double gn = -2.0 * DEM_SQRT_5_6 * pp->beta * sqrt(Sn * in->meff);
    const double gt = gn * pp->sqrt_st_sn; /* sqrt(S_t m*) = sqrt(S_n m*) sqrt(S_t / S_n) */

    /* normal: F_n = k_n d - gamma_n v_n, v_n = v_rel . n (negative approaching);
     * an attractive F_n is not clipped (LIGGGHTS default). */
    const double vn = dem_dot(in->vr, in->n);
    const double Fn = dem_cohesion_sjkr(in, kn * delta - gn * vn);
    dem_tangential_history(in, vn, Fn, kt, gt, hist, out);
    out->fn = Fn;
    out->stiff = Sn;
    out->damp = gn; /* beta < 0: gn >= 0 */
    dem_rolling_epsd2(in, kn, Fn, rhist, out);
}

/* Hertz energy (8/15) Y* sqrt(R*) d^(5/2) and the tangential spring
 * 1/2 k_t xi^2, k_t = 8 G* sqrt(R* d). */
static double hertz_elastic(const dem_pair_props *pp, double reff, double meff, double delta,
                            const double hist[3], double v_char)
{
    (void)meff;
    (void)v_char;
    return dem_hertz_energy(pp->Y, reff, delta) +
           4.0 * pp->G * sqrt(reff * delta) * dem_dot(hist, hist);
}

#define DEM_EVAL hertz_history_eval
#define DEM_FORCES_NAME hertz_history_forces
#include "forces_impl.h"

const dem_contact_law dem_law_hertz = {"hertz", hertz_history_forces, hertz_elastic};
