/*
 * world.c - the life of a dem_world: creation, materials and their pair
 * properties, particles, the time step (Rayleigh and Hertz times and the
 * safe limit), accessors and the state hash (save/load: world_save.c).
 */
#include "dem_internal.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

int dem_world_create(dem_world **out, const dem_options *opt, core_error *err)
{
    dem_options def = DEM_OPTIONS_INIT;
    *out = NULL;
    if (!opt)
        opt = &def;
    const dem_contact_law *law = dem_contact_law_find(opt->contact_law);
    char known[256];
    if (!law)
        return core_error_set(err, CORE_EINVAL, "unknown contact law '%s' (known: %s)",
                              opt->contact_law, dem_contact_law_list(known, sizeof known));
    if (!(opt->dt_fraction > 0.0 && opt->dt_fraction <= 1.0))
        return core_error_set(err, CORE_EINVAL, "dt_fraction must be in (0, 1] (found %g)",
                              opt->dt_fraction);
    if (!(opt->overlap_limit > 0.0 && opt->overlap_limit <= 2.0))
        return core_error_set(err, CORE_EINVAL, "overlap_limit must be in (0, 2] (found %g)",
                              opt->overlap_limit);
    if (opt->skin < 0.0 || opt->dt < 0.0 || !(opt->v_impact > 0.0))
        return core_error_set(err, CORE_EINVAL, "skin and dt must be >= 0 and v_impact > 0");
    if (!(opt->skin_steps >= 0.0) || !(opt->skin_max >= 1.0))
        return core_error_set(err, CORE_EINVAL,
                              "skin_steps must be >= 0 and skin_max >= 1 (found %g, %g)",
                              opt->skin_steps, opt->skin_max);
    for (int k = 0; k < 3; k++)
        if (opt->periodic[k] && !(opt->box_hi[k] > opt->box_lo[k]))
            return core_error_set(err, CORE_EINVAL, "periodic axis %c needs box_hi > box_lo",
                                  "xyz"[k]);
    dem_world *w = core_calloc(1, sizeof *w);
    if (!w)
        return core_error_set(err, CORE_ENOMEM, "out of memory creating the DEM world");
    w->opt = *opt;
    w->opt.contact_law = law->name;
    w->law = law;
    w->nthreads = opt->threads;
    for (int k = 0; k < 3; k++) {
        w->box_lo[k] = opt->box_lo[k];
        w->box_hi[k] = opt->box_hi[k];
        w->box_len[k] = opt->box_hi[k] - opt->box_lo[k];
    }
    w->dt_user = opt->dt;
    w->ts_dirty = 1;
    w->need_rebuild = 1;
    *out = w;
    return CORE_OK;
}

static void free_arrays(dem_world *w)
{
#define FREE(field, flags) core_free(w->field);
    DEM_PARTICLE_FIELDS(FREE)
    DEM_PAIR_FIELDS(FREE)
#undef FREE
    core_free(w->row);
    core_free(w->shared);
    core_free(w->shared_list);
    core_free(w->srev_start);
    core_free(w->srev);
    core_free(w->srev_slot);
    core_free(w->own_slot);
    core_free(w->sta);
    core_free(w->str);
    core_free(w->wblk);
}

void dem_world_destroy(dem_world *w)
{
    if (!w)
        return;
    free_arrays(w);
    dem_grid_free(&w->grid);
    core_free(w);
}

/* ---- materials ---------------------------------------------------------- */

static double beta_of(double e)
{
    /* beta = ln e / sqrt(ln^2 e + pi^2) (normal_model_hertz.h); e = 1 -> 0 */
    double le = log(e);
    return le / sqrt(le * le + M_PI * M_PI);
}

/* Allocate (zeroed) or free the arrays only rolling friction reads, to match
 * w->rolling, at the particle and pair capacities now held. */
static int rolling_arrays(dem_world *w, core_error *err)
{
    const size_t ws = (size_t)w->wstride;
#define ROLLA(field, cap, flags)                                                                   \
    if ((flags)&DEM_PF_ROLL) {                                                                     \
        if (!w->rolling) {                                                                         \
            core_free(w->field);                                                                   \
            w->field = NULL;                                                                       \
        } else if (!w->field && (cap) > 0) {                                                       \
            w->field = core_calloc((cap) * ((flags)&DEM_PF_WALLS ? ws : 1), sizeof *w->field);     \
            if (!w->field)                                                                         \
                return core_error_set(err, CORE_ENOMEM, "out of memory for rolling histories");    \
        }                                                                                          \
    }
#define ROLLP(field, flags) ROLLA(field, w->cap, flags)
#define ROLLQ(field, flags) ROLLA(field, w->pcap, flags)
    DEM_PARTICLE_FIELDS(ROLLP)
    DEM_PAIR_FIELDS(ROLLQ)
#undef ROLLP
#undef ROLLQ
#undef ROLLA
    return CORE_OK;
}

int dem_pair_props_update(dem_world *w, core_error *err)
{
    w->rolling = 0;
    for (int a = 0; a < w->nmat; a++)
        for (int b = 0; b < w->nmat; b++) {
            const dem_material *A = &w->mat[a], *B = &w->mat[b];
            dem_pair_props *p = &w->pp[a][b];
            /* LIGGGHTS mixing (normal_model_hertz.h, Di Renzo & Di Maio 2004 eq. 3, 14) */
            p->Y = 1.0 / ((1.0 - A->poisson * A->poisson) / A->youngs +
                          (1.0 - B->poisson * B->poisson) / B->youngs);
            p->G = 1.0 / (2.0 * (2.0 - A->poisson) * (1.0 + A->poisson) / A->youngs +
                          2.0 * (2.0 - B->poisson) * (1.0 + B->poisson) / B->youngs);
            if (!w->pair_set[a][b]) {
                p->e = 0.5 * (A->restitution + B->restitution);
                p->mu = 0.5 * (A->friction + B->friction);
                p->mu_r = 0.5 * (A->rolling_friction + B->rolling_friction);
            }
            p->coh = sqrt(A->cohesion * B->cohesion);
            p->beta = beta_of(p->e);
            p->sqrt_st_sn = sqrt(4.0 * p->G / p->Y);
            if (p->mu_r > 0.0)
                w->rolling = 1;
        }
    return rolling_arrays(w, err);
}

static int material_check(const dem_material *m, core_error *err)
{
    if (!(m->youngs > 0.0 && isfinite(m->youngs)))
        return core_error_set(err, CORE_EINVAL, "material: Young's modulus must be > 0 (found %g)",
                              m->youngs);
    if (!(m->poisson > -1.0 && m->poisson < 0.5))
        return core_error_set(err, CORE_EINVAL, "material: Poisson's ratio must be in (-1, 0.5)");
    if (!(m->density > 0.0))
        return core_error_set(err, CORE_EINVAL, "material: density must be > 0");
    if (!(m->restitution > 0.0 && m->restitution <= 1.0))
        return core_error_set(err, CORE_EINVAL,
                              "material: restitution must be in (0, 1] (found %g)", m->restitution);
    if (!(m->friction >= 0.0 && m->rolling_friction >= 0.0))
        return core_error_set(err, CORE_EINVAL, "material: friction coefficients must be >= 0");
    if (!(m->cohesion >= 0.0 && isfinite(m->cohesion)))
        return core_error_set(err, CORE_EINVAL,
                              "material: the cohesion energy density must be >= 0 (found %g J/m^3)",
                              m->cohesion);
    return CORE_OK;
}

int dem_world_add_material(dem_world *w, const dem_material *m, int *id, core_error *err)
{
    int rc = material_check(m, err);
    if (rc)
        return rc;
    if (w->nmat >= DEM_MAX_MATERIALS)
        return core_error_set(err, CORE_ERANGE, "at most %d materials", DEM_MAX_MATERIALS);
    w->mat[w->nmat] = *m;
    if (id)
        *id = w->nmat;
    w->nmat++;
    w->ts_dirty = 1;
    if ((rc = dem_pair_props_update(w, err))) {
        core_error ignored;
        w->nmat--; /* as it was: its arrays are held already */
        dem_pair_props_update(w, &ignored);
    }
    return rc;
}

int dem_world_set_pair(dem_world *w, int a, int b, double e, double mu, double mu_r,
                       core_error *err)
{
    if (a < 0 || b < 0 || a >= w->nmat || b >= w->nmat)
        return core_error_set(err, CORE_EINVAL, "no material pair (%d, %d)", a, b);
    if (!(e > 0.0 && e <= 1.0) || !(mu >= 0.0) || !(mu_r >= 0.0))
        return core_error_set(err, CORE_EINVAL,
                              "pair (%d, %d): need 0 < e <= 1, mu >= 0, mu_r >= 0", a, b);
    const dem_pair_props old_ab = w->pp[a][b], old_ba = w->pp[b][a];
    const int set_ab = w->pair_set[a][b], set_ba = w->pair_set[b][a];
    for (int s = 0; s < 2; s++) {
        int p = s ? b : a, q = s ? a : b;
        w->pair_set[p][q] = 1;
        w->pp[p][q].e = e;
        w->pp[p][q].mu = mu;
        w->pp[p][q].mu_r = mu_r;
    }
    int rc = dem_pair_props_update(w, err);
    if (rc) {
        core_error ignored;
        w->pp[a][b] = old_ab; /* as it was: its arrays are held already */
        w->pp[b][a] = old_ba;
        w->pair_set[a][b] = set_ab;
        w->pair_set[b][a] = set_ba;
        dem_pair_props_update(w, &ignored);
    }
    return rc;
}

/* ---- particles ---------------------------------------------------------- */

int dem_world_reserve(dem_world *w, size_t n, core_error *err)
{
    if (n <= w->cap)
        return CORE_OK;
    size_t cap = w->cap ? w->cap : 64;
    while (cap < n)
        cap *= 2;
#define GROW_N(field, count)                                                                       \
    do {                                                                                           \
        void *p_ = core_realloc(w->field, (count) * sizeof *w->field);                             \
        if (!p_)                                                                                   \
            return core_error_set(err, CORE_ENOMEM, "out of memory for %zu particles", n);         \
        w->field = p_;                                                                             \
    } while (0);
#define GROW(field, flags)                                                                         \
    if (DEM_PF_HELD(w, flags))                                                                     \
    GROW_N(field, cap *((flags)&DEM_PF_WALLS ? (size_t)w->wstride : 1))
    /* a world without walls holds no wall history: wstride 0 until the
     * first wall (dem_world_wall_slots) */
    DEM_PARTICLE_FIELDS(GROW)
    GROW_N(row, cap + 1)
#undef GROW
#undef GROW_N
    w->cap = cap;
    return CORE_OK;
}

void dem_world_set_mass_at(dem_world *w, size_t i)
{
    double r = w->r[i];
    double m = (4.0 / 3.0) * M_PI * r * r * r * w->mat[w->mat_of[i]].density;
    w->m[i] = m;
    w->inv_m[i] = 1.0 / m;
    /* solid sphere I = 2/5 m r^2; without rotation an infinite inertia: the
     * torques act on nothing and the spins stay what they are (zero) */
    w->inv_I[i] = w->opt.no_rotation ? 0.0 : 1.0 / (0.4 * m * r * r);
}

int dem_world_add_particle(dem_world *w, const double pos[3], double radius, int material,
                           int group, uint64_t *id, core_error *err)
{
    if (!(radius > 0.0 && isfinite(radius)))
        return core_error_set(err, CORE_EINVAL, "particle radius must be > 0 (found %g)", radius);
    if (material < 0 || material >= w->nmat)
        return core_error_set(err, CORE_EINVAL, "particle material %d is not defined", material);
    if (!isfinite(pos[0]) || !isfinite(pos[1]) || !isfinite(pos[2]))
        return core_error_set(err, CORE_EINVAL, "particle position is not finite");
    int rc = dem_world_reserve(w, w->n + 1, err);
    if (rc)
        return rc;
    size_t i = w->n++;
    for (int k = 0; k < 3; k++) {
        double x = pos[k];
        if (w->opt.periodic[k]) {
            x = w->box_lo[k] + fmod(x - w->box_lo[k], w->box_len[k]);
            if (x < w->box_lo[k])
                x += w->box_len[k];
        }
        w->x[i][k] = x;
        w->xref[i][k] = x;
        w->v[i][k] = w->w[i][k] = w->f[i][k] = w->t[i][k] = 0.0;
    }
    w->sk[i] = 0.0; /* set at the list build that its arrival calls for */
    w->r[i] = radius;
    w->mat_of[i] = material;
    w->group[i] = group;
    w->id[i] = w->next_id++;
    dem_world_set_mass_at(w, i);
    if (w->wstride > 0)
        memset(&w->whist[i * (size_t)w->wstride], 0, (size_t)w->wstride * sizeof *w->whist);
    if (w->wrhist && w->wstride > 0)
        memset(&w->wrhist[i * (size_t)w->wstride], 0, (size_t)w->wstride * sizeof *w->wrhist);
    if (id)
        *id = w->id[i];
    w->need_rebuild = 1;
    w->ts_dirty = 1;
    w->e_ref_set = 0;
    return CORE_OK;
}

static size_t index_of(const dem_world *w, uint64_t id)
{
    /* before the first sort ids are indices; after a build the grid maps them */
    if (id < w->n && w->id[id] == id)
        return (size_t)id;
    const dem_grid *g = &w->grid;
    if (g->at && id < g->atcap && g->at[id] < w->n && w->id[g->at[id]] == id)
        return g->at[id];
    for (size_t i = 0; i < w->n; i++)
        if (w->id[i] == id)
            return i;
    return SIZE_MAX;
}

int dem_world_set_velocity(dem_world *w, uint64_t id, const double v[3], const double omega[3],
                           core_error *err)
{
    size_t i = index_of(w, id);
    if (i != SIZE_MAX) {
        for (int k = 0; k < 3; k++) {
            if (v)
                w->v[i][k] = v[k];
            if (omega && !w->opt.no_rotation)
                w->w[i][k] = omega[k];
        }
        w->forces_valid = 0;
        w->e_ref_set = 0;
        return CORE_OK;
    }
    return core_error_set(err, CORE_EINVAL, "no particle with id %llu", (unsigned long long)id);
}

int dem_world_scale_radii(dem_world *w, double factor, core_error *err)
{
    if (!(factor > 0.0 && isfinite(factor)))
        return core_error_set(err, CORE_EINVAL, "radius factor must be > 0");
    for (size_t i = 0; i < w->n; i++) {
        w->r[i] *= factor;
        dem_world_set_mass_at(w, i);
    }
    w->need_rebuild = 1;
    w->ts_dirty = 1;
    w->e_ref_set = 0;
    w->skin = 0.0;
    return CORE_OK;
}

int dem_world_scale_box(dem_world *w, const double factor[3], core_error *err)
{
    for (int k = 0; k < 3; k++)
        if (w->opt.periodic[k] && !(factor[k] > 0.0 && isfinite(factor[k])))
            return core_error_set(err, CORE_EINVAL, "box factor must be > 0");
    for (int k = 0; k < 3; k++) {
        if (!w->opt.periodic[k])
            continue;
        double lo = w->box_lo[k], s = factor[k];
        for (size_t i = 0; i < w->n; i++) {
            w->x[i][k] = lo + (w->x[i][k] - lo) * s;
            w->xref[i][k] = lo + (w->xref[i][k] - lo) * s;
        }
        w->box_len[k] *= s;
        w->box_hi[k] = lo + w->box_len[k];
    }
    w->need_rebuild = 1;
    w->e_ref_set = 0;
    return CORE_OK;
}

int dem_world_wall_slots(dem_world *w, int slots, core_error *err)
{
    if (slots <= w->wstride || w->cap == 0) {
        if (w->cap == 0 && slots > w->wstride)
            w->wstride = slots;
        return CORE_OK;
    }
    /* re-lay the wall histories with the wider stride */
    size_t cap = w->cap, os = (size_t)w->wstride, ns = (size_t)slots;
    double(*h)[3] = core_calloc(cap * ns, sizeof *h);
    double(*rh)[3] = w->wrhist ? core_calloc(cap * ns, sizeof *rh) : NULL;
    if (!h || (w->wrhist && !rh)) {
        core_free(h);
        core_free(rh);
        return core_error_set(err, CORE_ENOMEM, "out of memory for wall contact history");
    }
    for (size_t i = 0; i < w->n; i++)
        for (size_t k = 0; k < os; k++)
            for (int c = 0; c < 3; c++) {
                h[i * ns + k][c] = w->whist[i * os + k][c];
                if (rh)
                    rh[i * ns + k][c] = w->wrhist[i * os + k][c];
            }
    core_free(w->whist);
    core_free(w->wrhist);
    w->whist = h;
    w->wrhist = rh;
    w->wstride = slots;
    return CORE_OK;
}

/* ---- time step ---------------------------------------------------------- */

/* Rayleigh time t_R = pi r sqrt(rho/G) / (0.1631 nu + 0.8766), G = E/(2(1+nu))
 * (LIGGGHTS fix check/timestep/gran; Li et al. 2005). */
static double rayleigh_time(double r, const dem_material *m)
{
    double G = m->youngs / (2.0 * (1.0 + m->poisson));
    return M_PI * r * sqrt(m->density / G) / (0.1631 * m->poisson + 0.8766);
}

/* Hertz contact time t_c = 2.868 (m*^2 / (R* Y*^2 v))^(1/5) (Johnson 1985,
 * sec. 11.4: t_c = 2.94 d_max / v with d_max = (15 m* v^2 / (16 Y* sqrt R*))^(2/5)). */
static double hertz_time(double meff, double reff, double Y, double v)
{
    return 2.868 * pow(meff * meff / (reff * Y * Y * v), 0.2);
}

int dem_world_timestep(dem_world *w, dem_timestep_info *info, core_error *err)
{
    if (w->ts_dirty) {
        double tr = INFINITY, th = INFINITY;
        double Ymax[DEM_MAX_MATERIALS];
        int present[DEM_MAX_MATERIALS] = {0};
        for (size_t i = 0; i < w->n; i++)
            present[w->mat_of[i]] = 1;
        for (int a = 0; a < w->nmat; a++) {
            Ymax[a] = 0.0;
            for (int b = 0; b < w->nmat; b++)
                if (present[b] && w->pp[a][b].Y > Ymax[a])
                    Ymax[a] = w->pp[a][b].Y;
            for (int k = 0; k < w->nwalls; k++) {
                double Yw = w->pp[a][w->walls[k].spec.material].Y;
                if (Yw > Ymax[a])
                    Ymax[a] = Yw;
            }
        }
        for (size_t i = 0; i < w->n; i++) {
            const dem_material *m = &w->mat[w->mat_of[i]];
            double t = rayleigh_time(w->r[i], m);
            if (t < tr)
                tr = t;
            /* the pair of two equal smallest spheres has the shortest contact */
            double h =
                hertz_time(0.5 * w->m[i], 0.5 * w->r[i], Ymax[w->mat_of[i]], w->opt.v_impact);
            if (h < th)
                th = h;
        }
        w->t_rayleigh = tr;
        w->t_hertz = th;
        /* safe limit: 0.5 t_R and 8 steps per fastest Hertz contact */
        w->dt_limit = fmin(0.5 * tr, th / 8.0);
        w->ts_dirty = 0;
        if (w->n > 0) {
            if (w->dt_user > 0.0) {
                if (w->dt_user > w->dt_limit && !w->opt.allow_unsafe_dt)
                    return core_error_set(err, CORE_ERANGE,
                                          "time step %.4g s is above the safe limit %.4g s "
                                          "(= min(0.5 t_R, t_H/8) with Rayleigh time t_R = %.4g s "
                                          "and Hertz time t_H = %.4g s of the smallest particle "
                                          "at %g m/s); use dt <= %.4g s",
                                          w->dt_user, w->dt_limit, tr, th, w->opt.v_impact,
                                          w->dt_limit);
                w->dt = w->dt_user;
            } else {
                w->dt = fmin(w->opt.dt_fraction * tr, w->dt_limit);
            }
        } else if (w->dt_user > 0.0) {
            w->dt = w->dt_user; /* set before the first particle: checked when they come */
        }
    }
    if (info) {
        info->rayleigh = w->t_rayleigh;
        info->hertz = w->t_hertz;
        info->limit = w->dt_limit;
        info->dt = w->dt;
    }
    return CORE_OK;
}

int dem_world_timestep_for(const dem_world *w, double radius, int material, dem_timestep_info *info,
                           core_error *err)
{
    if (material < 0 || material >= w->nmat)
        return core_error_set(err, CORE_EINVAL, "material %d is not defined", material);
    if (!(radius > 0.0))
        return core_error_set(err, CORE_EINVAL, "radius must be > 0 (found %g)", radius);
    const dem_material *m = &w->mat[material];
    double Ymax = 0.0;
    for (int b = 0; b < w->nmat; b++)
        Ymax = fmax(Ymax, w->pp[material][b].Y);
    for (int k = 0; k < w->nwalls; k++)
        Ymax = fmax(Ymax, w->pp[material][w->walls[k].spec.material].Y);
    double mass = (4.0 / 3.0) * M_PI * radius * radius * radius * m->density;
    double tr = rayleigh_time(radius, m);
    double th = hertz_time(0.5 * mass, 0.5 * radius, Ymax, w->opt.v_impact);
    info->rayleigh = tr;
    info->hertz = th;
    info->limit = fmin(0.5 * tr, th / 8.0);
    info->dt = fmin(w->opt.dt_fraction * tr, info->limit);
    return CORE_OK;
}

int dem_world_ensure_timestep(dem_world *w, core_error *err)
{
    return dem_world_timestep(w, NULL, err);
}

int dem_world_set_dt(dem_world *w, double dt, core_error *err)
{
    if (!(dt > 0.0 && isfinite(dt)))
        return core_error_set(err, CORE_EINVAL, "time step must be > 0 (found %g)", dt);
    double old = w->dt_user;
    w->dt_user = dt;
    w->ts_dirty = 1;
    int rc = dem_world_timestep(w, NULL, err);
    if (rc) {
        w->dt_user = old;
        w->ts_dirty = 1;
        core_error tmp;
        dem_world_timestep(w, NULL, &tmp);
    }
    return rc;
}

/* ---- accessors ---------------------------------------------------------- */

void dem_world_set_observer(dem_world *w, const dem_observer *obs)
{
    if (obs && obs->on_step && obs->interval > 0) {
        w->obs = *obs;
        w->has_obs = 1;
    } else {
        w->has_obs = 0;
    }
}

void dem_world_get_particles(const dem_world *w, dem_particles *p)
{
    p->n = w->n;
    p->x = (const double(*)[3])w->x;
    p->v = (const double(*)[3])w->v;
    p->omega = (const double(*)[3])w->w;
    p->force = (const double(*)[3])w->f;
    p->radius = w->r;
    p->mass = w->m;
    p->material = w->mat_of;
    p->group = w->group;
    p->id = w->id;
}

uint64_t dem_world_get_step(const dem_world *w)
{
    return w->step;
}
double dem_world_get_time(const dem_world *w)
{
    return w->time;
}
uint64_t dem_world_rebuilds(const dem_world *w)
{
    return w->rebuilds;
}
void dem_world_set_threads(dem_world *w, int threads)
{
    w->nthreads = threads < 0 ? 0 : threads;
}
double dem_world_get_dt(const dem_world *w)
{
    return w->dt;
}

void dem_world_get_box(const dem_world *w, double lo[3], double hi[3], int periodic[3])
{
    for (int a = 0; a < 3; a++) {
        periodic[a] = w->opt.periodic[a] != 0;
        lo[a] = periodic[a] ? w->box_lo[a] : INFINITY;
        hi[a] = periodic[a] ? w->box_hi[a] : -INFINITY;
    }
    for (size_t i = 0; i < w->n; i++)
        for (int a = 0; a < 3; a++)
            if (!periodic[a]) {
                lo[a] = fmin(lo[a], w->x[i][a] - w->r[i]);
                hi[a] = fmax(hi[a], w->x[i][a] + w->r[i]);
            }
    for (int a = 0; a < 3; a++)
        if (!periodic[a] && !(lo[a] <= hi[a]))
            lo[a] = hi[a] = 0.0; /* no particle */
}

void dem_world_state_hash(const dem_world *w, char hex[65])
{
    core_sha256_ctx c;
    core_sha256_init(&c);
    size_t *at = core_malloc((w->next_id + 1) * sizeof *at);
    if (!at) {
        snprintf(hex, 65, "%s", "out-of-memory");
        return;
    }
    for (size_t i = 0; i < w->n; i++)
        at[w->id[i]] = i;
    for (uint64_t id = 0; id < w->next_id; id++) {
        size_t i = at[id];
        core_sha256_update(&c, w->x[i], sizeof w->x[i]);
        core_sha256_update(&c, w->v[i], sizeof w->v[i]);
        core_sha256_update(&c, w->w[i], sizeof w->w[i]);
        core_sha256_update(&c, &w->r[i], sizeof w->r[i]);
    }
    for (size_t p = 0; p < w->npairs; p++) {
        if (!w->pcontact[p])
            continue;
        uint64_t ids[2] = {w->id[w->pi[p]], w->id[w->pj[p]]};
        core_sha256_update(&c, ids, sizeof ids);
        core_sha256_update(&c, w->hist[p], sizeof w->hist[p]);
    }
    core_free(at);
    uint8_t out[32];
    core_sha256_final(&c, out);
    for (int i = 0; i < 32; i++)
        snprintf(hex + 2 * (size_t)i, 3, "%02x", out[i]);
}
