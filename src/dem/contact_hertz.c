/*
 * contact_hertz.c - the contact law of LIGGGHTS 3.8
 * `pair_style gran model hertz tangential history [rolling_friction epsd2]`,
 * and the registry of contact laws (adding a law is one file and one line of
 * kLaws below).
 *
 * Sources: LIGGGHTS-PUBLIC 3.8 src/normal_model_hertz.h,
 * tangential_model_history.h, rolling_model_epsd2.h, cohesion_model_sjkr.h; the formulas are also
 * written out in /work/shared/reference/dem-benchmarks.md.  Di Renzo &
 * Di Maio (2004, Chem. Eng. Sci. 59) for Hertz-Mindlin; Iwashita & Oda
 * (1998) and Ai et al. (2011, Powder Technol. 206) for epsd2.
 */
#include "dem_internal.h"

#include <string.h>

/* sqrt(5/6), normal_model_hertz.h */
#define DEM_SQRT_5_6 0.91287092917527685576

static inline __attribute__((always_inline)) void hertz_history_eval(const dem_contact_in *in, double hist[3], double rhist[3],
                               dem_contact_out *out)
{
    const dem_pair_props *pp = in->pp;
    const double *n = in->n;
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
    const double vn = dem_dot(in->vr, n);
    double Fn = kn * delta - gn * vn;
    /* SJKR cohesion (LIGGGHTS cohesion_model_sjkr.h; the `1` cohesion flag
     * of LIGGGHTS 2.x `pair_style gran/hertz/history 1 1`, which the
     * thesis's scripts ran, appendix B.1): an attraction k_c A over the
     * area of the overlap's intersection circle.  It enters the Coulomb
     * limit below, as the total normal force does in LIGGGHTS. */
    if (pp->coh > 0.0)
        Fn -= pp->coh * dem_sjkr_area(in->ri, in->rj, delta);

    /* tangential relative velocity at the contact: v_t - (r_i w_i + r_j w_j) x n
     * (pair_gran.cpp / LAMMPS pair_gran_hooke_history.cpp) */
    double wxn[3];
    dem_cross(in->wr, n, wxn);
    double vt[3];
    for (int k = 0; k < 3; k++)
        vt[k] = in->vr[k] - vn * n[k] - wxn[k];

    /* tangential_model_history.h: shear += v_t dt, then its normal part is
     * removed ("rotate shear displacements"). */
    for (int k = 0; k < 3; k++)
        hist[k] += vt[k] * in->dt;
    const double rsht = dem_dot(hist, n);
    for (int k = 0; k < 3; k++)
        hist[k] -= rsht * n[k];
    const double shr2 = dem_dot(hist, hist);
    double Ft[3];
    for (int k = 0; k < 3; k++)
        Ft[k] = -kt * hist[k];
    /* Ft_shear = k_t |xi| > Ft_friction = mu |F_n|, compared squared */
    const double Ft_friction = pp->mu * fabs(Fn);
    if (kt * kt * shr2 > Ft_friction * Ft_friction) {
        /* sliding: scale to mu |F_n|, reset the spring, no damping */
        if (shr2 != 0.0) {
            const double ratio = Ft_friction / (kt * sqrt(shr2));
            for (int k = 0; k < 3; k++) {
                Ft[k] *= ratio;
                hist[k] = -Ft[k] / kt;
            }
        } else {
            Ft[0] = Ft[1] = Ft[2] = 0.0;
        }
    } else {
        for (int k = 0; k < 3; k++)
            Ft[k] -= gt * vt[k];
    }
    for (int k = 0; k < 3; k++)
        out->f[k] = Fn * n[k] + Ft[k];
    dem_cross(n, Ft, out->t_arm);
    out->fn = Fn;
    out->stiff = Sn;
    out->damp = gn; /* beta < 0: gn >= 0 */

    /* rolling_model_epsd2.h: k_r = 2.25 k_n mu_r^2 R*^2, the rolling torque
     * accumulates -k_r (w_rel dt) (tangential part), capped at mu_r R* |F_n|. */
    out->t_roll[0] = out->t_roll[1] = out->t_roll[2] = 0.0;
    if (rhist && pp->mu_r > 0.0) {
        double wr[3];
        const double wn = dem_dot(in->wroll, n);
        for (int k = 0; k < 3; k++)
            wr[k] = in->wroll[k] - wn * n[k];
        const double kr = 2.25 * kn * pp->mu_r * pp->mu_r * in->reff * in->reff;
        for (int k = 0; k < 3; k++)
            rhist[k] -= kr * wr[k] * in->dt;
        const double rn = dem_dot(rhist, n);
        for (int k = 0; k < 3; k++)
            rhist[k] -= rn * n[k];
        const double tmag = sqrt(dem_dot(rhist, rhist));
        const double tmax = pp->mu_r * in->reff * fabs(Fn);
        if (tmag > tmax && tmag > 0.0) {
            const double s = tmax / tmag;
            for (int k = 0; k < 3; k++)
                rhist[k] *= s;
        }
        for (int k = 0; k < 3; k++)
            out->t_roll[k] = rhist[k];
    }
}

#define DEM_EVAL hertz_history_eval
#define DEM_FORCES_NAME hertz_history_forces
#include "forces_impl.h"

static const dem_contact_law kLaws[] = {
    {"hertz_history", hertz_history_eval, hertz_history_forces},
};

const dem_contact_law *dem_contact_law_find(const char *name)
{
    if (!name)
        name = "hertz_history";
    for (size_t i = 0; i < sizeof kLaws / sizeof *kLaws; i++)
        if (strcmp(kLaws[i].name, name) == 0)
            return &kLaws[i];
    return NULL;
}
