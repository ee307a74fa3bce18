/*
 * contact_hooke.c - the contact law "hooke": the linear spring-dashpot of
 * LIGGGHTS 3.8 `pair_style gran model hooke tangential history [cohesion
 * sjkr] [rolling_friction epsd2]` with its default settings
 * (tangential_damping on, ktToKnUser off, limitForce off, viscous off).
 *
 * Source: LIGGGHTS-PUBLIC 3.8 src/normal_model_hooke.h (the tangential,
 * cohesion and rolling models are contact_parts.h, shared with "hertz").
 * LIGGGHTS derives constant stiffnesses from the material and a
 * characteristic impact velocity v_c (its global property
 * characteristicVelocity): k_n is the linear spring whose largest overlap
 * at v_c is the Hertz contact's,
 *     k_n = 16/15 sqrt(R*) Y* (15 m* v_c^2 / (16 sqrt(R*) Y*))^(1/5),
 * k_t = k_n, and the dashpots make the restitution e exactly:
 *     gamma_n = sqrt(4 m* k_n ln^2 e / (ln^2 e + pi^2)) = -2 beta sqrt(k_n m*),
 *     gamma_t = gamma_n.
 * suffsim's v_c is dem_options.v_impact (2 m/s), the speed the time step is
 * already chosen for.  A normal impact then lasts
 *     t_c = pi / sqrt(k_n/m* - (gamma_n / 2 m*)^2)
 * and rebounds with e, whatever the speed (suffsim verify, group hooke).
 */
#include "contact_parts.h"

/* k_n of normal_model_hooke.h (Y* the pair's effective modulus). */
static inline double hooke_kn(const dem_pair_props *pp, double reff, double meff, double v_char)
{
    const double sr = sqrt(reff);
    return (16.0 / 15.0) * sr * pp->Y *
           pow(15.0 * meff * v_char * v_char / (16.0 * sr * pp->Y), 0.2);
}

DEM_INLINE void hooke_history_eval(const dem_contact_in *in, double v_char, double hist[3],
                                   double rhist[3], dem_contact_out *out)
{
    const double kn = hooke_kn(in->pp, in->reff, in->meff, v_char);
    const double kt = kn;
    /* beta = ln e / sqrt(ln^2 e + pi^2) <= 0, so gn >= 0 */
    const double gn = -2.0 * in->pp->beta * sqrt(kn * in->meff);
    const double gt = gn;
    /* F_n = k_n d - gamma_n v_n, v_n = v_rel . n (negative approaching); an
     * attractive F_n is not clipped (limitForce off). */
    const double vn = dem_dot(in->vr, in->n);
    const double Fn = dem_cohesion_sjkr(in, kn * in->delta - gn * vn);
    dem_tangential_history(in, vn, Fn, kt, gt, hist, out);
    out->fn = Fn;
    out->stiff = kn;
    out->damp = gn;
    dem_rolling_epsd2(in, kn, Fn, rhist, out);
}

/* 1/2 k_n d^2 + 1/2 k_t xi^2 */
static double hooke_elastic(const dem_pair_props *pp, double reff, double meff, double delta,
                            const double hist[3], double v_char)
{
    const double kn = hooke_kn(pp, reff, meff, v_char);
    return 0.5 * kn * delta * delta + 0.5 * kn * dem_dot(hist, hist);
}

/* forces_impl.h calls DEM_EVAL(&in, hist, rhist, &out) where its world is
 * `w`: the characteristic velocity comes from there. */
#define DEM_EVAL(in, hist, rhist, out) hooke_history_eval(in, w->opt.v_impact, hist, rhist, out)
#define DEM_FORCES_NAME hooke_history_forces
#include "forces_impl.h"

const dem_contact_law dem_law_hooke = {"hooke", hooke_history_forces, hooke_elastic};
