/*
 * pour.c - the pouring algorithm (PA, thesis section 4.3 and appendix B.1):
 * particles of a PSD inserted at random without overlap above a cylindrical
 * container, poured under gravity until the kinetic energy per particle is
 * small, then compacted with a servo-driven disc plate to a target vertical
 * stress; bed height, porosity of the bed and of horizontal layers, ANNP and
 * coordination per fraction.
 */
#include "pack_internal.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

int pack_psd_particles(const psd *p, double total_mass_kg, uint64_t seed, uint64_t stream,
                       double **radii, int **fraction, size_t *n, core_error *err)
{
    size_t cap = 0, count = 0;
    double *r = NULL;
    int *f = NULL;
    *radii = NULL;
    *fraction = NULL;
    *n = 0;
    if (!(total_mass_kg > 0))
        return core_error_set(err, CORE_EINVAL, "the sample mass must be positive, found %g kg",
                              total_mass_kg);
    for (size_t i = 0; i < p->n; i++) {
        double target = total_mass_kg * p->f[i].mass / 100.0, acc = 0.0;
        double r1 = 0.5e-3 * p->f[i].d_min, r2 = 0.5e-3 * p->f[i].d_max;
        core_rng rng;
        core_rng_init(&rng, seed, core_rng_substream(stream, i));
        for (;;) {
            double ri = r1 == r2 ? r1 : core_rng_range(&rng, r1, r2);
            double mi = p->density * 4.0 / 3.0 * M_PI * ri * ri * ri;
            /* Stop when this particle would overshoot by more than half of it. */
            if (acc + 0.5 * mi > target)
                break;
            if (count >= 20000000u) {
                core_free(r);
                core_free(f);
                return core_error_set(err, CORE_ERANGE,
                                      "more than 20 million particles: reduce the mass or "
                                      "truncate the PSD (fraction %s alone needs more)",
                                      p->f[i].name);
            }
            if (count == cap) {
                size_t nc = cap ? 2 * cap : 1024;
                double *nr = core_realloc(r, nc * sizeof *nr);
                if (!nr)
                    goto nomem;
                r = nr;
                int *nf = core_realloc(f, nc * sizeof *nf);
                if (!nf)
                    goto nomem;
                f = nf;
                cap = nc;
            }
            r[count] = ri;
            f[count] = (int)i;
            count++;
            acc += mi;
        }
    }
    *radii = r;
    *fraction = f;
    *n = count;
    return CORE_OK;
nomem:
    core_free(r);
    core_free(f);
    return core_error_set(err, CORE_ENOMEM, "out of memory for %zu particles", count);
}

void pack_pour_result_free(pack_pour_result *r)
{
    pack_spheres_free(&r->final);
}

int pack_stop_requested(const pack_monitor *m)
{
    return m->should_stop && m->should_stop(m->ctx);
}

static int watch_step(void *ctx, const dem_world *w, uint64_t step)
{
    const pack_monitor *m = ctx;
    (void)step;
    return m->frame(m->ctx, w);
}

int pack_watch(dem_world *w, const pack_monitor *m, core_error *err)
{
    if (!m->frame || !(m->frame_every > 0))
        return CORE_OK;
    dem_timestep_info ti;
    int rc = dem_world_timestep(w, &ti, err);
    if (rc)
        return rc;
    double k = floor(m->frame_every / ti.dt + 0.5);
    dem_observer obs = {(void *)m, k < 1 ? 1 : (uint64_t)k, watch_step};
    dem_world_set_observer(w, &obs);
    return CORE_OK;
}

static void series(const pack_monitor *m, const char *name, double t, double v)
{
    if (m->series)
        m->series(m->ctx, name, t, v);
}

double pack_veq(const dem_world *w)
{
    dem_energy e;
    dem_particles p;
    dem_world_get_energy(w, &e);
    dem_world_get_particles(w, &p);
    double m = 0;
    for (size_t i = 0; i < p.n; i++)
        m += p.mass[i];
    return m > 0 ? sqrt(2.0 * e.kinetic_trans / m) : 0.0;
}

double pack_top_of_bed(const dem_world *w)
{
    dem_particles p;
    dem_world_get_particles(w, &p);
    double top = 0;
    for (size_t i = 0; i < p.n; i++)
        if (p.x[i][2] + p.radius[i] > top)
            top = p.x[i][2] + p.radius[i];
    return top;
}

int pack_spheres_of_world(const dem_world *w, pack_spheres *s, core_error *err)
{
    dem_particles p;
    dem_world_get_particles(w, &p);
    pack_spheres_free(s);
    pack_spheres_init(s);
    if (pack_spheres_reserve(s, p.n ? p.n : 1))
        return core_error_set(err, CORE_ENOMEM, "out of memory copying %zu particles", p.n);
    double lo[3] = {INFINITY, INFINITY, INFINITY}, hi[3] = {-INFINITY, -INFINITY, -INFINITY};
    for (size_t i = 0; i < p.n; i++) {
        pack_spheres_push(s, p.x[i][0], p.x[i][1], p.x[i][2], p.radius[i], p.group[i]);
        for (int a = 0; a < 3; a++) {
            if (p.x[i][a] - p.radius[i] < lo[a])
                lo[a] = p.x[i][a] - p.radius[i];
            if (p.x[i][a] + p.radius[i] > hi[a])
                hi[a] = p.x[i][a] + p.radius[i];
        }
    }
    for (int a = 0; a < 3; a++) {
        s->box_lo[a] = p.n ? lo[a] : 0.0;
        s->box_hi[a] = p.n ? hi[a] : 1.0;
    }
    return CORE_OK;
}

/* ANNP and coordination, overall and per fraction. */
static int neighbour_stats(const pack_spheres *s, double gap, size_t nfrac, double *annp,
                           double *annp_f, double *coord, double *coord_f, core_error *err)
{
    int *nb = core_calloc(s->n ? s->n : 1, sizeof *nb);
    int *ct = core_calloc(s->n ? s->n : 1, sizeof *ct);
    double sum_nb[PSD_MAX_FRACTIONS] = {0}, sum_ct[PSD_MAX_FRACTIONS] = {0};
    size_t cnt[PSD_MAX_FRACTIONS] = {0};
    int rc = CORE_OK;
    if (!nb || !ct) {
        rc = core_error_set(err, CORE_ENOMEM, "out of memory for neighbour counts");
        goto out;
    }
    if ((rc = pack_neighbours(s, gap, ct, nb, err)))
        goto out;
    double tn = 0, tc = 0;
    for (size_t i = 0; i < s->n; i++) {
        int f = s->fraction[i];
        if (f >= 0 && (size_t)f < nfrac) {
            sum_nb[f] += nb[i];
            sum_ct[f] += ct[i];
            cnt[f]++;
        }
        tn += nb[i];
        tc += ct[i];
    }
    *annp = s->n ? tn / (double)s->n : 0.0;
    *coord = s->n ? tc / (double)s->n : 0.0;
    for (size_t f = 0; f < nfrac; f++) {
        annp_f[f] = cnt[f] ? sum_nb[f] / (double)cnt[f] : 0.0;
        coord_f[f] = cnt[f] ? sum_ct[f] / (double)cnt[f] : 0.0;
    }
out:
    core_free(nb);
    core_free(ct);
    return rc;
}

/* One block of settle_every steps between the checks of the settling and
 * compaction loops, after a stop request is honoured. */
static int step_block(dem_world *w, const pack_pour_options *o, uint64_t *steps, core_error *err)
{
    uint64_t every = o->settle_every ? o->settle_every : 1000;
    if (pack_stop_requested(&o->monitor))
        return core_error_set(err, CORE_EINTR, "stopped on request");
    int rc = dem_world_step(w, every, err);
    if (!rc)
        *steps += every;
    return rc;
}

int pack_settle(dem_world *w, const pack_pour_options *o, uint64_t *steps, core_error *err)
{
    double t0 = dem_world_get_time(w);
    for (;;) {
        int rc = step_block(w, o, steps, err);
        if (rc)
            return rc;
        double t = dem_world_get_time(w);
        double v = pack_veq(w);
        series(&o->monitor, "v_eq", t, v);
        if (t - t0 >= o->settle_tmin && v < o->settle_speed)
            return CORE_OK;
        if (t - t0 > o->max_time)
            return core_error_set(err, CORE_EFAIL,
                                  "the bed did not settle within %g s of simulated time (v_eq = "
                                  "%.3g m/s, threshold %.3g m/s)",
                                  o->max_time, v, o->settle_speed);
    }
}

int pack_world_open(const pack_pour_options *o, double density, dem_world **out, int *mid,
                    core_error *err)
{
    dem_world *w = NULL;
    dem_options dopt = DEM_OPTIONS_INIT;
    dopt.dt_fraction = o->dt_fraction;
    dopt.threads = o->threads;
    dopt.no_rotation = o->no_rotation;
    if (o->overlap_limit > 0)
        dopt.overlap_limit = o->overlap_limit;
    int rc = dem_world_create(&w, &dopt, err);
    if (rc)
        return rc;
    dem_material m = o->material;
    m.density = density;
    if ((rc = dem_world_add_material(w, &m, mid, err)))
        goto fail;
    dem_wall_spec floor_ = DEM_WALL_SPEC_INIT;
    floor_.material = *mid;
    if ((rc = dem_world_add_wall(w, &floor_, NULL, err)))
        goto fail;
    dem_wall_spec cyl = DEM_WALL_SPEC_INIT;
    cyl.type = "cylinder";
    cyl.radius = 0.5 * o->container_diameter;
    cyl.material = *mid;
    if ((rc = dem_world_add_wall(w, &cyl, NULL, err)))
        goto fail;
    *out = w;
    return CORE_OK;
fail:
    dem_world_destroy(w);
    return rc;
}

int pack_world_dt(dem_world *w, const pack_pour_options *o, dem_timestep_info *ti, core_error *err)
{
    int rc = dem_world_timestep(w, ti, err);
    if (!rc && o->dt > 0 && !(rc = dem_world_set_dt(w, o->dt, err)))
        rc = dem_world_timestep(w, ti, err);
    if (!rc)
        rc = pack_watch(w, &o->monitor, err);
    return rc;
}

/* Step with the servo plate pid holding `target` Pa until the plate stress
 * is within the tolerance (a fraction of the compaction stress) and the bed
 * has settled; the plate's force and position go to the series.  target 0:
 * unloading. */
static int hold_plate(dem_world *w, const pack_pour_options *o, int pid, double target,
                      double *plate_stress, uint64_t *steps, core_error *err)
{
    const double R = 0.5 * o->container_diameter, area = M_PI * R * R;
    const double tol = o->stress_tolerance * o->compaction_stress;
    double t0 = dem_world_get_time(w);
    for (;;) {
        int rc = step_block(w, o, steps, err);
        if (rc)
            return rc;
        double f[3], z;
        dem_world_get_wall(w, pid, f, &z, NULL);
        double fc = f[2]; /* particles push the plate up: +z */
        double t = dem_world_get_time(w);
        series(&o->monitor, "plate_force", t, fc);
        series(&o->monitor, "plate_z", t, -z); /* position along -z normal: z = -(p.n) */
        double v = pack_veq(w);
        if (t - t0 >= o->settle_tmin && fabs(fc / area - target) < tol && v < o->settle_speed) {
            *plate_stress = fc / area;
            return CORE_OK;
        }
        if (t - t0 > o->max_time) {
            if (target > 0)
                return core_error_set(err, CORE_EFAIL,
                                      "compaction did not reach %g Pa within %g s (plate stress %g "
                                      "Pa, v_eq %.3g m/s)",
                                      target, o->max_time, fc / area, v);
            return core_error_set(err, CORE_EFAIL,
                                  "unloading did not settle within %g s (plate stress %g Pa, "
                                  "v_eq %.3g m/s)",
                                  o->max_time, fc / area, v);
        }
    }
}

int pack_compact(dem_world *w, const pack_pour_options *o, int mid, double rmax, double density,
                 double *plate_stress, int *plate_id, uint64_t *steps, core_error *err)
{
    const double R = 0.5 * o->container_diameter;
    double target = o->compaction_stress * M_PI * R * R;
    dem_wall_spec plate = DEM_WALL_SPEC_INIT;
    plate.point[2] = pack_top_of_bed(w); /* touching the highest particle */
    plate.normal[2] = -1.0;
    plate.radius = R;
    plate.material = mid;
    plate.motion = DEM_WALL_SERVO;
    plate.target_force = target;
    plate.servo_vmax = o->plate_speed;
    /* Servo gain g (m/s per N): full speed at zero force for large
     * targets, but stable.  The plate force answers the plate speed at
     * once through the contact damping gamma_n, so g gamma_n < 1 or the
     * servo flips sign every step; and g k dt < 0.2 for the contact
     * stiffness k.  Both at the target force on the largest particle
     * (Hertz F = K d^1.5, K = 4/3 E* sqrt(r); S_n = 2 E* sqrt(r d);
     * gamma_n = 2 sqrt(5/6) |beta| sqrt(S_n m), the LIGGGHTS damping),
     * k shared by about N = (R / r_max)^2 top particles. */
    double estar = o->material.youngs / (2.0 * (1.0 - o->material.poisson * o->material.poisson));
    double K = 4.0 / 3.0 * estar * sqrt(rmax);
    double ntop = (R / rmax) * (R / rmax);
    if (ntop < 1)
        ntop = 1;
    double k_est = 1.5 * pow(K, 2.0 / 3.0) * cbrt(target) * pow(ntop, 2.0 / 3.0);
    double d_t = pow(target / K, 2.0 / 3.0);
    double s_n = 2.0 * estar * sqrt(rmax * d_t);
    double le = log(o->material.restitution);
    double beta = fabs(le) / sqrt(le * le + M_PI * M_PI);
    double mmax = density * 4.0 / 3.0 * M_PI * rmax * rmax * rmax;
    double gamma = 2.0 * sqrt(5.0 / 6.0) * beta * sqrt(s_n * mmax);
    double g = o->plate_speed / target;
    g = fmin(g, 0.2 / (k_est * dem_world_get_dt(w)));
    if (gamma > 0)
        g = fmin(g, 0.3 / gamma);
    plate.servo_gain = g;
    int pid, rc;
    if ((rc = dem_world_add_wall(w, &plate, &pid, err)))
        return rc;
    if (plate_id)
        *plate_id = pid;
    return hold_plate(w, o, pid, o->compaction_stress, plate_stress, steps, err);
}

int pack_unload(dem_world *w, const pack_pour_options *o, int pid, uint64_t *steps,
                core_error *err)
{
    int rc = dem_world_set_wall_target(w, pid, 0.0, err);
    double stress;
    return rc ? rc : hold_plate(w, o, pid, 0.0, &stress, steps, err);
}

int pack_pour_measure(dem_world *w, const psd *p, const pack_pour_options *o,
                      pack_pour_result *res, core_error *err)
{
    const double R = 0.5 * o->container_diameter, area = M_PI * R * R;
    double dmax = 1e-3 * psd_dmax(p);
    res->sim_time = dem_world_get_time(w);
    res->bed_height = dem_world_bed_height(w, 0.0, 0.0, R, dmax);
    res->porosity = 1.0 - dem_world_solid_volume(w) / (area * res->bed_height);
    res->layers = o->layers;
    double sf[PACK_MAX_LAYERS];
    dem_world_solid_fraction_profile(w, 0.0, res->bed_height / o->layers, (size_t)o->layers, area,
                                     sf);
    double mean = 0, sd = 0;
    for (int k = 0; k < o->layers; k++) {
        res->layer_porosity[k] = 1.0 - sf[k];
        mean += res->layer_porosity[k];
    }
    mean /= o->layers;
    for (int k = 0; k < o->layers; k++)
        sd += (res->layer_porosity[k] - mean) * (res->layer_porosity[k] - mean);
    sd = o->layers > 1 ? sqrt(sd / (o->layers - 1)) : 0.0;
    res->layer_porosity_cov = mean > 0 ? 100.0 * sd / mean : 0.0;
    int rc = pack_spheres_of_world(w, &res->final, err);
    if (rc)
        return rc;
    return neighbour_stats(&res->final, o->annp_gap, p->n, &res->annp, res->annp_fraction,
                           &res->coordination, res->coordination_fraction, err);
}

int pack_pour(const psd *p, double total_mass_kg, const pack_pour_options *opt,
              pack_pour_result *res, core_error *err)
{
    pack_pour_options o = opt ? *opt : (pack_pour_options)PACK_POUR_OPTIONS_INIT;
    dem_world *w = NULL;
    double *radii = NULL;
    int *frac = NULL, *mats = NULL;
    size_t n = 0;
    int rc;
    memset(res, 0, sizeof *res);
    pack_spheres_init(&res->final);
    const double R = 0.5 * o.container_diameter;
    if (!(R > 0))
        return core_error_set(err, CORE_EINVAL, "the container diameter must be positive");
    if (o.layers < 1 || o.layers > PACK_MAX_LAYERS)
        return core_error_set(err, CORE_EINVAL, "layers must be 1..%d", PACK_MAX_LAYERS);
    if ((rc = pack_psd_particles(p, total_mass_kg, o.seed, o.stream, &radii, &frac, &n, err)))
        return rc;
    if (n == 0) {
        rc = core_error_set(err, CORE_EINVAL,
                            "%g kg of this PSD makes no particle: the mass is below one particle "
                            "of F1", total_mass_kg);
        goto out;
    }
    double rmax = 0, vs = 0;
    for (size_t i = 0; i < n; i++) {
        if (radii[i] > rmax)
            rmax = radii[i];
        vs += 4.0 / 3.0 * M_PI * radii[i] * radii[i] * radii[i];
        res->count[frac[i]]++;
        res->mass_kg += p->density * 4.0 / 3.0 * M_PI * radii[i] * radii[i] * radii[i];
    }
    res->n = n;
    if (2.0 * rmax >= o.container_diameter) {
        rc = core_error_set(err, CORE_EINVAL,
                            "the container (%g mm) is not wider than the largest particle (%g mm)",
                            1e3 * o.container_diameter, 2e3 * rmax);
        goto out;
    }
    int mid;
    if ((rc = pack_world_open(&o, p->density, &w, &mid, err)))
        goto out;

    /* The insertion cloud: the whole cylinder up to the height that holds
     * the particles at the insertion solid fraction.  Equal spheres in a
     * narrow cylinder (PSD3's 17.9 mm F1 in 3..5 x D_max) cannot be placed
     * at that fraction of the full cross-section, as their centres reach
     * only pi (R - r_max)^2: when random insertion runs out of room, the
     * pour starts again with the cloud reckoned on that cross-section.
     * Only then, because the taller cloud drops the grains from higher
     * (in a 3 x D_max cylinder of PSD2 at M, hard enough to overlap 5 mm
     * grains by 0.4 r at E = 5e7 Pa). */
    double r_acc = R - rmax;
    double h_full = vs / (o.insertion_fraction * M_PI * R * R) + 4.0 * rmax;
    double h_acc = vs / (o.insertion_fraction * M_PI * r_acc * r_acc) + 4.0 * rmax;
    dem_insert_spec ins;
    memset(&ins, 0, sizeof ins);
    ins.region = DEM_REGION_CYLINDER;
    ins.radius = R;
    ins.lo[2] = 0.0;
    ins.hi[2] = h_full;
    ins.seed = o.seed;
    ins.stream = core_rng_substream(o.stream, 1000);
    mats = core_calloc(n, sizeof *mats);
    if (!mats) {
        rc = core_error_set(err, CORE_ENOMEM, "out of memory");
        goto out;
    }
    size_t placed = 0;
    rc = dem_world_insert(w, &ins, n, radii, mats, frac, &placed, err);
    if (rc == CORE_EFAIL && placed < n && h_acc > h_full) {
        dem_world_destroy(w);
        w = NULL;
        core_error_clear(err);
        if ((rc = pack_world_open(&o, p->density, &w, &mid, err)))
            goto out;
        ins.hi[2] = h_acc;
        rc = dem_world_insert(w, &ins, n, radii, mats, frac, NULL, err);
    }
    if (rc)
        goto out;
    dem_timestep_info ti;
    if ((rc = pack_world_dt(w, &o, &ti, err)))
        goto out;
    res->dt = ti.dt;
    res->t_rayleigh = ti.rayleigh;

    /* Pour. */
    uint64_t steps = 0;
    if ((rc = pack_settle(w, &o, &steps, err)))
        goto out;
    if (o.monitor.progress)
        o.monitor.progress(o.monitor.ctx, o.compaction_stress > 0 ? 0.5 : 1.0);
    double dmax = 1e-3 * psd_dmax(p);
    res->bed_height_poured = dem_world_bed_height(w, 0.0, 0.0, R, dmax);
    res->porosity_poured = 1.0 - dem_world_solid_volume(w) / (M_PI * R * R * res->bed_height_poured);

    /* Compaction: a disc plate from above, servo-held at the target force;
     * then, when asked, unloading: the plate lifted until it no longer
     * presses and the bed settled again (its elastic rebound). */
    int pid = -1;
    if (o.compaction_stress > 0 &&
        (rc = pack_compact(w, &o, mid, rmax, p->density, &res->plate_stress, &pid, &steps, err)))
        goto out;
    if (o.compaction_stress > 0 && o.unload) {
        res->bed_height_loaded = dem_world_bed_height(w, 0.0, 0.0, R, dmax);
        res->porosity_loaded =
            1.0 - dem_world_solid_volume(w) / (M_PI * R * R * res->bed_height_loaded);
        if ((rc = pack_unload(w, &o, pid, &steps, err)))
            goto out;
    }
    if (o.monitor.progress)
        o.monitor.progress(o.monitor.ctx, 1.0);

    res->steps = steps;
    res->particle_steps = (double)steps * (double)n;
    rc = pack_pour_measure(w, p, &o, res, err);
out:
    dem_world_destroy(w);
    core_free(radii);
    core_free(frac);
    core_free(mats);
    if (rc)
        pack_pour_result_free(res);
    return rc;
}
