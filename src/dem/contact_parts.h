/*
 * contact_parts.h - what the contact laws share after their normal model, as
 * LIGGGHTS composes `pair_style gran model M tangential history cohesion
 * sjkr rolling_friction epsd2` from separate models: SJKR cohesion, the
 * tangential spring with history and its Coulomb limit, epsd2 rolling
 * friction.  A law's file (contact_<name>.c) computes its normal force and
 * stiffnesses and calls these; they are inlined into its force loops.
 *
 * Sources: LIGGGHTS-PUBLIC 3.8 src/cohesion_model_sjkr.h,
 * tangential_model_history.h, rolling_model_epsd2.h; LAMMPS
 * pair_gran_hooke_history.cpp for the relative velocity at the contact;
 * Iwashita & Oda (1998) and Ai et al. (2011, Powder Technol. 206) for epsd2.
 */
#ifndef SUFFSIM_DEM_CONTACT_PARTS_H
#define SUFFSIM_DEM_CONTACT_PARTS_H

#include "dem_internal.h"

#define DEM_INLINE static inline __attribute__((always_inline))

/* SJKR cohesion (cohesion_model_sjkr.h; the `1` cohesion flag of LIGGGHTS
 * 2.x `pair_style gran/hertz/history 1 1`, which the thesis's scripts ran,
 * appendix B.1): an attraction k_c A over the area of the overlap's
 * intersection circle, taken off the normal force Fn.  It enters the
 * Coulomb limit, as the total normal force does in LIGGGHTS. */
DEM_INLINE double dem_cohesion_sjkr(const dem_contact_in *in, double Fn)
{
    if (in->pp->coh > 0.0)
        Fn -= in->pp->coh * dem_sjkr_area(in->ri, in->rj, in->delta);
    return Fn;
}

/* The tangential spring k_t with history and dashpot gamma_t, limited to
 * mu |Fn|; sets out->f (normal and tangential force on i) and out->t_arm.
 * vn = v_rel . n. */
DEM_INLINE void dem_tangential_history(const dem_contact_in *in, double vn, double Fn, double kt,
                                       double gt, double hist[3], dem_contact_out *out)
{
    const double *n = in->n;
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
    const double Ft_friction = in->pp->mu * fabs(Fn);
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
}

/* rolling_model_epsd2.h: k_r = 2.25 k_n mu_r^2 R*^2 (k_n the normal model's),
 * the rolling torque accumulates -k_r (w_rel dt) (tangential part), capped
 * at mu_r R* |F_n|.  Sets out->t_roll (zero without rolling friction). */
DEM_INLINE void dem_rolling_epsd2(const dem_contact_in *in, double kn, double Fn, double rhist[3],
                                  dem_contact_out *out)
{
    const dem_pair_props *pp = in->pp;
    const double *n = in->n;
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

#endif
