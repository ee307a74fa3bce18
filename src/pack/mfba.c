/*
 * mfba.c - MFBA packings (thesis section 4.4, appendix B.2; Winkler et al.
 * 2014): random sequential addition of the PSD's particles, largest first,
 * into a periodic cube at a low solid fraction, then growth of every radius
 * by the pressure-adaptive factor of appendix B.2 until the mean stress
 * reaches the target, then relaxation without gravity.
 *
 * Near the target the rule of appendix B.2 overshoots: one cycle of 1 %
 * radius growth adds about 0.01 R of overlap, several times the Hertz
 * overlap at p/E = 2e-4 (delta/R ~ (p/E)^(2/3) = 0.003).  The thesis stops at
 * the first crossing; suffsim keeps cycling with the same rule and halves
 * the logarithm of its base (1.01) at every overshoot, a bisection on the
 * radius, until |P - P_t| <= pressure_tolerance P_t.
 *
 * The particle set is the PSD's for the solid volume target_fraction x L^3;
 * it is inserted shrunk by (insertion_fraction / target_fraction)^(1/3), so
 * the diameter ratios (the normalised PSD) are those of the soil throughout,
 * as in the thesis.  The radius factor at the end says how far the grown
 * radii are from the soil's.
 */
#include "pack_internal.h"

#include <math.h>
#include <string.h>

void pack_mfba_result_free(pack_mfba_result *r)
{
    pack_spheres_free(&r->final);
}

static double mean_pressure(const dem_world *w)
{
    double s[9];
    dem_world_get_stress(w, 0.0, s);
    return (s[0] + s[4] + s[8]) / 3.0;
}

int pack_mfba(const psd *p, const pack_mfba_options *opt, pack_mfba_result *res, core_error *err)
{
    pack_mfba_options o = opt ? *opt : (pack_mfba_options)PACK_MFBA_OPTIONS_INIT;
    dem_world *w = NULL;
    double *radii = NULL;
    int *frac = NULL, *mats = NULL;
    size_t n = 0;
    int rc;
    memset(res, 0, sizeof *res);
    pack_spheres_init(&res->final);
    const double L = o.box_side;
    if (!(L > 0) || !(o.insertion_fraction > 0) || !(o.target_fraction > o.insertion_fraction) ||
        !(o.target_fraction < 1))
        return core_error_set(err, CORE_EINVAL,
                              "MFBA needs a positive box and 0 < insertion fraction < target "
                              "fraction < 1");
    if (!(o.target_pressure > 0))
        return core_error_set(err, CORE_EINVAL, "the target pressure must be positive");
    double mass = p->density * o.target_fraction * L * L * L;
    if ((rc = pack_psd_particles(p, mass, o.seed, o.stream, &radii, &frac, &n, err)))
        return rc;
    if (n == 0) {
        rc = core_error_set(err, CORE_EINVAL, "the box holds no particle of this PSD");
        goto out;
    }
    double shrink = cbrt(o.insertion_fraction / o.target_fraction);
    double rmax = 0;
    for (size_t i = 0; i < n; i++) {
        radii[i] *= shrink;
        if (radii[i] > rmax)
            rmax = radii[i];
        res->count[frac[i]]++;
    }
    res->n = n;
    if (4.0 * rmax >= L) {
        rc = core_error_set(err, CORE_EINVAL,
                            "the periodic box (%g mm) must be wider than two of its largest "
                            "particles at insertion (%g mm)",
                            1e3 * L, 4e3 * rmax);
        goto out;
    }
    dem_options dopt = DEM_OPTIONS_INIT;
    dopt.gravity[2] = 0.0;
    dopt.dt_fraction = o.dt_fraction;
    dopt.threads = o.threads;
    for (int a = 0; a < 3; a++) {
        dopt.periodic[a] = 1;
        dopt.box_lo[a] = 0.0;
        dopt.box_hi[a] = L;
    }
    if ((rc = dem_world_create(&w, &dopt, err)))
        goto out;
    dem_material m = o.material;
    m.density = p->density;
    int mid;
    if ((rc = dem_world_add_material(w, &m, &mid, err)))
        goto out;
    mats = core_calloc(n, sizeof *mats);
    if (!mats) {
        rc = core_error_set(err, CORE_ENOMEM, "out of memory");
        goto out;
    }
    dem_insert_spec ins;
    memset(&ins, 0, sizeof ins);
    ins.region = DEM_REGION_BOX;
    ins.hi[0] = ins.hi[1] = ins.hi[2] = L;
    ins.seed = o.seed;
    ins.stream = core_rng_substream(o.stream, 1000);
    if ((rc = dem_world_insert(w, &ins, n, radii, mats, frac, NULL, err)) ||
        (rc = pack_watch(w, &o.monitor, err)))
        goto out;

    /* Growth (appendix B.2): every grow_every steps, multiply the radii by
     * b^((P_t + P_t/1e4 - P)/P_t), b = 1.01, halving log b at each overshoot. */
    double factor = shrink, log_b = log(1.01);
    uint64_t steps = 0;
    int grows = 0, side = 1; /* +1: below the target, -1: above */
    for (;;) {
        if (o.monitor.should_stop && o.monitor.should_stop(o.monitor.ctx)) {
            rc = core_error_set(err, CORE_EINTR, "stopped on request");
            goto out;
        }
        if ((rc = dem_world_step(w, o.grow_every, err)))
            goto out;
        steps += o.grow_every;
        double P = mean_pressure(w);
        if (o.monitor.series)
            o.monitor.series(o.monitor.ctx, "pressure", dem_world_get_time(w), P);
        if (fabs(P - o.target_pressure) <= o.pressure_tolerance * o.target_pressure) {
            res->pressure_grown = P;
            break;
        }
        int now = P < o.target_pressure ? 1 : -1;
        if (now != side) {
            log_b *= 0.5;
            side = now;
        }
        if (grows >= o.max_grows) {
            rc = core_error_set(err, CORE_EFAIL,
                                "MFBA: the pressure reached %g Pa after %d growth cycles, not the "
                                "target %g Pa",
                                P, grows, o.target_pressure);
            goto out;
        }
        double g = pack_mfba_growrate_base(P, o.target_pressure, log_b);
        if ((rc = dem_world_scale_radii(w, g, err)))
            goto out;
        factor *= g;
        grows++;
        if (o.monitor.progress)
            o.monitor.progress(o.monitor.ctx, fmin(0.9, 0.9 * P / o.target_pressure));
    }
    res->grows = grows;
    res->radius_factor = factor;

    /* Relaxation: no more growth; until v_eq is small or relax_time. */
    double t0 = dem_world_get_time(w);
    uint64_t every = o.grow_every ? o.grow_every : 1000;
    while (dem_world_get_time(w) - t0 < o.relax_time) {
        if ((rc = dem_world_step(w, every, err)))
            goto out;
        steps += every;
        if (pack_veq(w, 0.0) < o.settle_speed)
            break;
    }
    res->pressure = mean_pressure(w);
    res->steps = steps;
    res->particle_steps = (double)steps * (double)n;
    {
        dem_particles dp;
        dem_world_get_particles(w, &dp);
        if (pack_spheres_reserve(&res->final, dp.n)) {
            rc = core_error_set(err, CORE_ENOMEM, "out of memory");
            goto out;
        }
        for (size_t i = 0; i < dp.n; i++) {
            /* Wrap into the box for analysis. */
            double x[3];
            for (int a = 0; a < 3; a++)
                x[a] = dp.x[i][a] - L * floor(dp.x[i][a] / L);
            pack_spheres_push(&res->final, x[0], x[1], x[2], dp.radius[i], dp.group[i]);
        }
        for (int a = 0; a < 3; a++) {
            res->final.box_lo[a] = 0.0;
            res->final.box_hi[a] = L;
            res->final.periodic[a] = 1;
        }
    }
    if ((rc = pack_porosity_compute(&res->final, &res->porosity, err)))
        goto out;
    dem_contact_stats cs;
    dem_world_get_contact_stats(w, &cs);
    res->coordination = cs.coordination;
out:
    dem_world_destroy(w);
    core_free(radii);
    core_free(frac);
    core_free(mats);
    if (rc)
        pack_mfba_result_free(res);
    return rc;
}
