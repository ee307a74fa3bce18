/*
 * pour.c - the pouring algorithm (PA, thesis section 4.3 and appendix B.1):
 * the particles of a PSD placed in a cylindrical container by a deposition
 * method (deposit.c's registry: a cloud, a stream, a tube, a rain, layers)
 * and settled until the kinetic energy per particle is small, then
 * compacted by a disc plate (compact.c: by stress or by displacement);
 * bed height, porosity of the bed and of horizontal layers, ANNP and
 * coordination per fraction.
 */
#include "pack_internal.h"

#include <math.h>
#include <stdio.h>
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
        const double a3 = 1.0 / (r1 * r1 * r1), b3 = 1.0 / (r2 * r2 * r2);
        for (;;) {
            double ri = r1;
            if (r1 != r2 && p->f[i].draw == PSD_DRAW_LOG_MASS)
                /* number density as r^-4 on [r1, r2]: its CDF is
                 * (r1^-3 - r^-3) / (r1^-3 - r2^-3) */
                ri = 1.0 / cbrt(a3 - core_rng_uniform(&rng) * (a3 - b3));
            else if (r1 != r2)
                ri = core_rng_range(&rng, r1, r2);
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

typedef struct ke_item {
    double ke, m;
    size_t i;
} ke_item;

static int cmp_ke_desc(const void *a, const void *b)
{
    const ke_item *x = a, *y = b;
    if (x->ke != y->ke)
        return x->ke > y->ke ? -1 : 1;
    return x->i < y->i ? -1 : (x->i > y->i);
}

double pack_veq(const dem_world *w, double exclude)
{
    dem_energy e;
    dem_particles p;
    dem_world_get_energy(w, &e);
    dem_world_get_particles(w, &p);
    double m = 0;
    for (size_t i = 0; i < p.n; i++)
        m += p.mass[i];
    if (!(m > 0))
        return 0.0;
    if (!(exclude > 0.0) || p.n < 2)
        return sqrt(2.0 * e.kinetic_trans / m);
    /* dem.settle_exclude: the most energetic grains that together hold at
     * most this fraction of the mass are left out - a bead rolling round
     * the wall or along the surface for ever (no rolling resistance) does
     * not hold the whole bed unsettled */
    ke_item *it = core_malloc(p.n * sizeof *it);
    if (!it)
        return sqrt(2.0 * e.kinetic_trans / m);
    double ke = 0.0;
    for (size_t i = 0; i < p.n; i++) {
        const double *v = p.v[i];
        it[i].ke = 0.5 * p.mass[i] * (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
        it[i].m = p.mass[i];
        it[i].i = i;
        ke += it[i].ke;
    }
    qsort(it, p.n, sizeof *it, cmp_ke_desc);
    double left = exclude * m, mk = m;
    for (size_t k = 0; k + 1 < p.n && it[k].m <= left; k++) {
        left -= it[k].m;
        mk -= it[k].m;
        ke -= it[k].ke;
    }
    core_free(it);
    return ke > 0.0 && mk > 0.0 ? sqrt(2.0 * ke / mk) : 0.0;
}

const char *pack_unsettled_why(const dem_world *w, double settle_speed, char *buf, size_t size)
{
    /* what keeps the bed moving: the grain with the most kinetic energy, and
     * how many grains move faster than ten times the threshold */
    dem_particles p;
    dem_world_get_particles(w, &p);
    size_t imax = 0, fast = 0;
    double emax = -1.0;
    for (size_t i = 0; i < p.n; i++) {
        double v2 = p.v[i][0] * p.v[i][0] + p.v[i][1] * p.v[i][1] + p.v[i][2] * p.v[i][2];
        if (v2 > 100.0 * settle_speed * settle_speed)
            fast++;
        if (p.mass[i] * v2 > emax) {
            emax = p.mass[i] * v2;
            imax = i;
        }
    }
    if (!p.n) {
        snprintf(buf, size, "no grains");
        return buf;
    }
    const double *x = p.x[imax], *v = p.v[imax];
    snprintf(buf, size,
             "%zu grain(s) faster than %g m/s; the most energetic, grain %llu (d %.3g mm), "
             "moves at %.3g m/s at %.1f mm from the axis, %.1f mm up; raise dem.max_time, or "
             "dem.settle_speed where that motion does not matter",
             fast, 10.0 * settle_speed, (unsigned long long)p.id[imax], 2e3 * p.radius[imax],
             sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]), 1e3 * sqrt(x[0] * x[0] + x[1] * x[1]),
             1e3 * x[2]);
    return buf;
}

/* The grains of the bed: those that touch another grain or the floor.  A
 * grain in flight, or one rolling round the container wall (with no
 * rolling resistance a grain thrown against the wall at a few m/s stays up
 * there, held by friction, for seconds), is not part of the bed; counted,
 * it set the plate's start and a cell of the bed height half a metre up.
 * in[i] = 1 for a bed grain; when no grain qualifies every grain counts.
 * NULL when out of memory. */
static unsigned char *bed_grains(const dem_world *w, const dem_particles *p)
{
    unsigned char *in = core_malloc(p->n ? p->n : 1);
    int *c = core_malloc((p->n ? p->n : 1) * sizeof *c);
    core_error e;
    core_error_clear(&e);
    if (!in || !c || dem_world_count_neighbours(w, 0.0, c, NULL, &e)) {
        core_free(in);
        core_free(c);
        return NULL;
    }
    size_t k = 0;
    for (size_t i = 0; i < p->n; i++) {
        in[i] = c[i] > 0 || p->x[i][2] - p->radius[i] <= 0.0; /* the floor: z = 0 */
        k += in[i];
    }
    if (k == 0)
        memset(in, 1, p->n);
    core_free(c);
    return in;
}

double pack_top_of_bed(const dem_world *w)
{
    dem_particles p;
    dem_world_get_particles(w, &p);
    unsigned char *in = bed_grains(w, &p);
    double top = 0;
    for (size_t i = 0; i < p.n; i++)
        if ((!in || in[i]) && p.x[i][2] + p.radius[i] > top)
            top = p.x[i][2] + p.radius[i];
    core_free(in);
    return top;
}

typedef struct bed_set {
    dem_particles p;
    const unsigned char *in;
} bed_set;

static int bed_sphere_top(const void *ctx, size_t i, double *x, double *y, double *top)
{
    const bed_set *b = ctx;
    *x = b->p.x[i][0];
    *y = b->p.x[i][1];
    *top = b->p.x[i][2] + b->p.radius[i];
    return !b->in || b->in[i];
}

double pack_bed_height(const dem_world *w, double R, double cell)
{
    bed_set b;
    dem_world_get_particles(w, &b.p);
    unsigned char *in = bed_grains(w, &b.p);
    b.in = in;
    double h = dem_bed_height_of(b.p.n, bed_sphere_top, &b, 0.0, 0.0, R, cell);
    core_free(in);
    return h;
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

int pack_step_block(dem_world *w, const pack_pour_options *o, uint64_t *steps, core_error *err)
{
    uint64_t every = o->settle_every ? o->settle_every : 1000;
    if (pack_stop_requested(&o->monitor))
        return pack_stop_here(o->cursor, &o->monitor, w, err);
    /* the safe point before the block: a resumed loop starts its iteration
     * here again */
    int rc = pack_safe_point(o->cursor, &o->monitor, w, 0, err);
    if (!rc)
        rc = dem_world_step(w, every, err);
    if (!rc)
        *steps += every;
    return rc;
}

pack_frame *pack_frame_of(pack_cursor *c, pack_frame *local, int kind, core_error *err)
{
    if (c)
        return pack_enter(c, kind, err);
    memset(local, 0, sizeof *local);
    local->kind = kind;
    return local;
}

void pack_frame_done(pack_cursor *c, pack_frame *f)
{
    if (c)
        pack_leave(c);
    else
        core_free(f->bytes);
}

int pack_settle(dem_world *w, const pack_pour_options *o, uint64_t *steps, core_error *err)
{
    return pack_settle_tracking(w, o, steps, NULL, err);
}

int pack_settle_tracking(dem_world *w, const pack_pour_options *o, uint64_t *steps,
                         double *speed_max, core_error *err)
{
    pack_frame local, *f = pack_frame_of(o->cursor, &local, PACK_FRAME_SETTLE, err);
    if (!f)
        return err->code;
    if (f->phase == 0) {
        f->t0 = dem_world_get_time(w);
        f->phase = 1;
        pack_note_settle(o->cursor, 1, 0.0, 0.0);
    }
    int rc;
    for (;;) {
        if ((rc = pack_step_block(w, o, steps, err)))
            break;
        if (speed_max) {
            double vmax = pack_speed_max(w);
            if (vmax > *speed_max)
                *speed_max = vmax;
        }
        double t = dem_world_get_time(w);
        double v = pack_veq(w, o->settle_exclude);
        pack_note_settle(o->cursor, 0, v, o->settle_speed);
        series(&o->monitor, "v_eq", t, v);
        if (t - f->t0 >= o->settle_tmin && v < o->settle_speed)
            break;
        if (t - f->t0 > o->max_time) {
            char why[400];
            rc = core_error_set(err, CORE_EFAIL,
                                "the bed did not settle within %g s of simulated time (v_eq = "
                                "%.3g m/s, threshold %.3g m/s): %s",
                                o->max_time, v, o->settle_speed,
                                pack_unsettled_why(w, o->settle_speed, why, sizeof why));
            break;
        }
    }
    pack_frame_done(o->cursor, f);
    return rc;
}

int pack_world_open(const pack_pour_options *o, double density, dem_world **out, int *mid,
                    core_error *err)
{
    dem_world *w = NULL;
    dem_options dopt = DEM_OPTIONS_INIT;
    dopt.dt_fraction = o->dt_fraction;
    dopt.threads = o->threads;
    dopt.no_rotation = o->no_rotation;
    dopt.skin_steps = o->skin_steps;
    dopt.contact_law = o->contact_law;
    if (o->overlap_limit > 0)
        dopt.overlap_limit = o->overlap_limit;
    int rc = dem_world_create(&w, &dopt, err);
    if (rc)
        return rc;
    dem_material m = o->material;
    m.density = density;
    if ((rc = dem_world_add_material(w, &m, mid, err)))
        goto fail;
    /* the walls: the same material without cohesion (the scripts' walls,
     * wall/gran/hertz/history 1 0, had none) */
    dem_material mw = m;
    mw.cohesion = 0.0;
    int wid;
    if ((rc = dem_world_add_material(w, &mw, &wid, err)))
        goto fail;
    dem_wall_spec floor_ = DEM_WALL_SPEC_INIT;
    floor_.material = wid;
    if ((rc = dem_world_add_wall(w, &floor_, NULL, err)))
        goto fail;
    dem_wall_spec cyl = DEM_WALL_SPEC_INIT;
    cyl.type = "cylinder";
    cyl.radius = 0.5 * o->container_diameter;
    cyl.material = wid;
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

int pack_world_dt_for(dem_world *w, const pack_pour_options *o, double rmin, int mid,
                      dem_timestep_info *ti, core_error *err)
{
    /* the step of the smallest grain of the sample, fixed before the first
     * grain is placed: a deposition that adds grains over time keeps it */
    int rc = dem_world_timestep_for(w, rmin, mid, ti, err);
    if (rc)
        return rc;
    double dt = o->dt > 0 ? o->dt : ti->dt;
    if (o->dt > 0 && dt > ti->limit)
        return core_error_set(err, CORE_ERANGE,
                              "time step %.4g s is above the safe limit %.4g s (= min(0.5 t_R, "
                              "t_H/8) with Rayleigh time t_R = %.4g s and Hertz time t_H = %.4g s "
                              "of the smallest particle); use dt <= %.4g s",
                              dt, ti->limit, ti->rayleigh, ti->hertz, ti->limit);
    if ((rc = dem_world_set_dt(w, dt, err)))
        return rc;
    ti->dt = dt;
    return pack_watch(w, &o->monitor, err);
}

int pack_pour_measure(dem_world *w, const psd *p, const pack_pour_options *o, pack_pour_result *res,
                      core_error *err)
{
    const double R = 0.5 * o->container_diameter, area = M_PI * R * R;
    double dmax = 1e-3 * psd_dmax(p);
    res->sim_time = dem_world_get_time(w);
    res->bed_height = pack_bed_height(w, R, dmax);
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
    /* the wall effect apart: the core r < R - D_max and the ring along the
     * wall, both between the floor and the bed height */
    const double rc_core = R - dmax, H = res->bed_height;
    if (rc_core > 0 && H > 0) {
        double vc = pack_cylinder_solid_volume(&res->final, 0.0, 0.0, rc_core, 0.0, H);
        double va = pack_cylinder_solid_volume(&res->final, 0.0, 0.0, R, 0.0, H);
        res->porosity_core = 1.0 - vc / (M_PI * rc_core * rc_core * H);
        res->porosity_ring = 1.0 - (va - vc) / (M_PI * (R * R - rc_core * rc_core) * H);
    }
    return neighbour_stats(&res->final, o->annp_gap, p->n, &res->annp, res->annp_fraction,
                           &res->coordination, res->coordination_fraction, err);
}

/* The pour's phases (its frame's phase, POUR_* of pack_internal.h): 1
 * depositing, 2 deposited (poured height and porosity in d[0], d[1]), 3
 * compacted (plate stress, travel and ratio in d[2..4], the plate in i[0]),
 * 4 unloaded.  u[0]: the steps so far; bytes: the deposition's statistics. */

int pack_pour(const psd *p, double total_mass_kg, const pack_pour_options *opt,
              pack_pour_result *res, core_error *err)
{
    pack_pour_options o = opt ? *opt : (pack_pour_options)PACK_POUR_OPTIONS_INIT;
    dem_world *w = NULL;
    double *radii = NULL;
    int *frac = NULL;
    size_t n = 0;
    int rc;
    pack_cursor *own = NULL;
    pack_frame *f = NULL;
    memset(res, 0, sizeof *res);
    pack_spheres_init(&res->final);
    const double R = 0.5 * o.container_diameter;
    if (!(R > 0))
        return core_error_set(err, CORE_EINVAL, "the container diameter must be positive");
    if (o.layers < 1 || o.layers > PACK_MAX_LAYERS)
        return core_error_set(err, CORE_EINVAL, "layers must be 1..%d", PACK_MAX_LAYERS);
    if (!o.cursor) {
        /* a pour of its own (not a step of an SFT): its own cursor, restored
         * from the monitor's checkpoint when there is one */
        if (!(own = o.cursor = pack_cursor_create()))
            return core_error_set(err, CORE_ENOMEM, "out of memory");
        if (o.monitor.resume_from &&
            (rc = pack_cursor_load(own, o.monitor.resume_from, o.monitor.resume_len, err)))
            goto out;
    }
    if (!(f = pack_enter(o.cursor, PACK_FRAME_POUR, err))) {
        rc = err->code;
        goto out;
    }
    if ((rc = pack_frame_bytes(f, sizeof(pack_deposit_stats), err)))
        goto out;
    if ((rc = pack_psd_particles(p, total_mass_kg, o.seed, o.stream, &radii, &frac, &n, err)))
        goto out;
    if (n == 0) {
        rc = core_error_set(err, CORE_EINVAL,
                            "%g kg of this PSD makes no particle: the mass is below one particle "
                            "of F1",
                            total_mass_kg);
        goto out;
    }
    double rmax = 0, rmin = INFINITY;
    for (size_t i = 0; i < n; i++) {
        rmax = fmax(rmax, radii[i]);
        rmin = fmin(rmin, radii[i]);
        res->count[frac[i]]++;
        res->mass_kg += p->density * 4.0 / 3.0 * M_PI * radii[i] * radii[i] * radii[i];
    }
    res->n = n;
    o.cursor->pour_n = n;
    o.cursor->pour_compacts = pack_compaction_active(&o.compaction);
    o.cursor->pour_unloads = o.cursor->pour_compacts && o.compaction.unload;
    if (2.0 * rmax >= o.container_diameter) {
        rc = core_error_set(err, CORE_EINVAL,
                            "the container (%g mm) is not wider than the largest particle (%g mm)",
                            1e3 * o.container_diameter, 2e3 * rmax);
        goto out;
    }
    const int mid = 0; /* pack_world_open's first material */
    dem_timestep_info ti;
    if (f->phase == 0) {
        int m;
        if ((rc = pack_world_open(&o, p->density, &w, &m, err)) ||
            (rc = pack_world_dt_for(w, &o, rmin, mid, &ti, err)))
            goto out;
        f->phase = POUR_DEPOSIT;
    } else {
        /* resuming: the world as the checkpoint left it */
        if (!(w = pack_cursor_take_world(o.cursor))) {
            rc = core_error_set(err, CORE_EINVAL, "the checkpoint holds no world for the pour");
            goto out;
        }
        if ((rc = dem_world_timestep(w, &ti, err)) || (rc = pack_watch(w, &o.monitor, err)))
            goto out;
    }
    res->dt = ti.dt;
    res->t_rayleigh = ti.rayleigh;
    uint64_t *steps = &f->u[0];
    pack_deposit_stats *stats = (pack_deposit_stats *)f->bytes;
    double dmax = 1e-3 * psd_dmax(p);

    /* Deposition: the grains placed by the method and settled. */
    if (f->phase == POUR_DEPOSIT) {
        pack_deposit_ctx dc = {.w = w,
                               .o = &o,
                               .d = &o.deposition,
                               .mid = mid,
                               .n = n,
                               .r = radii,
                               .frac = frac,
                               .stream = core_rng_substream(o.stream, 1000),
                               .dmax = dmax,
                               .rmax = rmax,
                               .density = p->density,
                               .steps = steps,
                               .stats = stats};
        if ((rc = pack_deposit_run(&dc, err)))
            goto out;
        f->d[0] = pack_bed_height(w, R, dmax);
        f->d[1] = 1.0 - dem_world_solid_volume(w) / (M_PI * R * R * f->d[0]);
        f->i[0] = -1;
        f->phase = POUR_DEPOSITED;
    }
    pack_report(o.cursor, &o.monitor, w);
    res->bed_height_poured = f->d[0];
    res->porosity_poured = f->d[1];

    /* Compaction: a disc plate from above, held at the target stress or
     * driven down by displacement; then, when asked, unloading: the plate
     * lifted off and the bed settled again (its elastic rebound). */
    if (f->phase == POUR_DEPOSITED) {
        if (pack_compaction_active(&o.compaction)) {
            int pid;
            if ((rc = pack_compact(w, &o, mid, rmax, p->density, &f->d[2], &pid, &f->d[3], steps,
                                   err)))
                goto out;
            f->i[0] = pid;
            /* the plate's stress against the self-weight at the base of the
             * poured bed, rho_b g H = rho_s (1 - n) g H */
            double sw = p->density * (1.0 - f->d[1]) * 9.81 * f->d[0];
            f->d[4] = sw > 0 ? f->d[2] / sw : 0.0;
            f->d[5] = pack_bed_height(w, R, dmax);
        }
        f->phase = POUR_COMPACTED;
    }
    int pid = (int)f->i[0];
    res->plate_stress = f->d[2];
    res->plate_travel = f->d[3];
    res->stress_ratio_selfweight = f->d[4];
    if (pid >= 0 && o.compaction.unload) {
        res->bed_height_loaded = f->d[5];
        res->porosity_loaded =
            1.0 - dem_world_solid_volume(w) / (M_PI * R * R * res->bed_height_loaded);
        if (f->phase == POUR_COMPACTED && (rc = pack_unload(w, &o, pid, steps, err)))
            goto out;
    }
    f->phase = POUR_UNLOADED;
    pack_report(o.cursor, &o.monitor, w);

    res->deposit = *stats;
    res->steps = *steps;
    res->particle_steps = (double)*steps * (double)n;
    res->overlap_max = dem_world_overlap_max(w);
    dem_world_state_hash(w, res->state_hash);
    rc = pack_pour_measure(w, p, &o, res, err);
out:
    if (f)
        pack_leave(o.cursor);
    pack_cursor_destroy(own);
    dem_world_destroy(w);
    core_free(radii);
    core_free(frac);
    if (rc)
        pack_pour_result_free(res);
    return rc;
}
