/*
 * step.c - forces and time integration.
 *
 * One step is velocity Verlet as LIGGGHTS fix nve/sphere (Allen & Tildesley
 * 1987, sec. 3.2): v += F/m dt/2, w += T/I dt/2, x += v dt; walls move;
 * the list is rebuilt if a particle moved more than skin/2; new forces;
 * v += F/m dt/2, w += T/I dt/2.
 *
 * Determinism: the pair loop writes each pair's force into the pair's own
 * slot; each particle then sums its pairs in list order (owned pairs, then
 * the pairs where it is the partner).  The wall reactions are summed per
 * fixed block of DEM_BLOCK particles and the blocks in order.  No atomics
 * on floating point, so any thread count gives the same bits.
 *
 * Instability: a non-finite position, an overlap above overlap_limit of the
 * smaller radius, or a total energy (kinetic + gravitational + elastic -
 * work of moving walls) that grows by more than 10 % of the largest
 * kinetic + elastic energy seen stops the run with CORE_EFAIL.
 */
#include "dem_internal.h"

#include <string.h>

static int wblk_reserve(dem_world *w, size_t nblk, core_error *err)
{
    size_t need = nblk * (size_t)(w->nwalls + 1) * 5;
    if (need <= w->wblk_cap)
        return CORE_OK;
    double *q = core_realloc(w->wblk, need * sizeof *q);
    if (!q)
        return core_error_set(err, CORE_ENOMEM, "out of memory for wall reductions");
    w->wblk = q;
    w->wblk_cap = need;
    return CORE_OK;
}

int dem_forces(dem_world *w, core_error *err)
{
    const size_t n = w->n, np = w->npairs;
    const int nt = DEM_NT(w);
    const double dt = w->dt;
    const double lim = w->opt.overlap_limit;
    const dem_contact_eval_fn eval = w->law->eval;
    const int rolling = w->rolling;
    size_t bad_pair = SIZE_MAX;

    /* 1. pair forces into pair slots */
#pragma omp parallel for num_threads(nt) schedule(static) reduction(min : bad_pair) if (n > DEM_PAR_MIN)
    for (size_t p = 0; p < np; p++) {
        const int32_t i = w->pi[p], j = w->pj[p];
        double d[3] = {w->x[i][0] - w->x[j][0], w->x[i][1] - w->x[j][1], w->x[i][2] - w->x[j][2]};
        dem_min_image(w, d);
        const double cut = w->r[i] + w->r[j];
        const double d2 = dem_dot(d, d);
        if (d2 >= cut * cut) {
            if (w->pcontact[p]) {
                w->pcontact[p] = 0;
                w->hist[p][0] = w->hist[p][1] = w->hist[p][2] = 0.0;
                w->rhist[p][0] = w->rhist[p][1] = w->rhist[p][2] = 0.0;
                w->pen[p] = 0.0;
                w->pfn[p] = 0.0;
            }
            continue;
        }
        const double dist = sqrt(d2);
        dem_contact_in in;
        in.delta = cut - dist;
        const double inv = dist > 0.0 ? 1.0 / dist : 0.0;
        for (int k = 0; k < 3; k++) {
            in.n[k] = d[k] * inv;
            in.vr[k] = w->v[i][k] - w->v[j][k];
            in.wr[k] = w->r[i] * w->w[i][k] + w->r[j] * w->w[j][k];
            in.wroll[k] = w->w[i][k] - w->w[j][k];
        }
        in.reff = w->r[i] * w->r[j] / cut;
        in.meff = w->m[i] * w->m[j] / (w->m[i] + w->m[j]);
        in.pp = &w->pp[w->mat_of[i]][w->mat_of[j]];
        in.dt = dt;
        dem_contact_out out;
        eval(&in, w->hist[p], rolling ? w->rhist[p] : NULL, &out);
        for (int k = 0; k < 3; k++) {
            w->pf[p][k] = out.f[k];
            w->pta[p][k] = out.t_arm[k];
            w->ptr[p][k] = out.t_roll[k];
        }
        w->pfn[p] = out.fn;
        w->pen[p] = out.energy;
        w->pcontact[p] = 1;
        if (in.delta > lim * fmin(w->r[i], w->r[j]) && p < bad_pair)
            bad_pair = p;
    }
    if (bad_pair != SIZE_MAX) {
        size_t i = (size_t)w->pi[bad_pair], j = (size_t)w->pj[bad_pair];
        double d[3] = {w->x[i][0] - w->x[j][0], w->x[i][1] - w->x[j][1], w->x[i][2] - w->x[j][2]};
        dem_min_image(w, d);
        double delta = w->r[i] + w->r[j] - sqrt(dem_dot(d, d));
        return core_error_set(err, CORE_EFAIL,
                              "unstable: at step %llu particles %llu and %llu (r = %.4g, %.4g m) "
                              "overlap by %.4g m, %.3g of the smaller radius (limit %.3g), dt = "
                              "%.4g s (safe limit %.4g s)",
                              (unsigned long long)w->step, (unsigned long long)w->id[i],
                              (unsigned long long)w->id[j], w->r[i], w->r[j], delta,
                              delta / fmin(w->r[i], w->r[j]), lim, dt, w->dt_limit);
    }

    /* 2. per particle: sum pairs in list order, walls, gravity */
    const size_t nblk = (n + DEM_BLOCK - 1) / DEM_BLOCK;
    const int nw = w->nwalls;
    const size_t stride = (size_t)(nw + 1) * 5;
    int rc = wblk_reserve(w, nblk > 0 ? nblk : 1, err);
    if (rc)
        return rc;
    size_t bad_wall = SIZE_MAX;
#pragma omp parallel for num_threads(nt) schedule(static) reduction(min : bad_wall) if (nblk > 1)
    for (size_t b = 0; b < nblk; b++) {
        double *acc = &w->wblk[b * stride];
        memset(acc, 0, stride * sizeof *acc);
        size_t i1 = (b + 1) * DEM_BLOCK < n ? (b + 1) * DEM_BLOCK : n;
        for (size_t i = b * DEM_BLOCK; i < i1; i++) {
            double F[3] = {0, 0, 0}, T[3] = {0, 0, 0};
            const double ri = w->r[i];
            for (size_t p = w->row[i]; p < w->row[i + 1]; p++) {
                if (!w->pcontact[p])
                    continue;
                for (int k = 0; k < 3; k++) {
                    F[k] += w->pf[p][k];
                    T[k] += -ri * w->pta[p][k] + w->ptr[p][k];
                }
            }
            for (size_t q = w->rev_start[i]; q < w->rev_start[i + 1]; q++) {
                size_t p = w->rev[q];
                if (!w->pcontact[p])
                    continue;
                for (int k = 0; k < 3; k++) {
                    F[k] -= w->pf[p][k];
                    T[k] += -ri * w->pta[p][k] - w->ptr[p][k];
                }
            }
            for (int k = 0; k < nw; k++) {
                const dem_wall *wl = &w->walls[k];
                double *h = w->whist[i * DEM_MAX_WALLS + k];
                double *rh = w->wrhist[i * DEM_MAX_WALLS + k];
                dem_contact_in in;
                if (!dem_wall_type_get(wl->type)->overlap(wl, w->x[i], ri, &in.delta, in.n) ||
                    in.delta <= 0.0) {
                    h[0] = h[1] = h[2] = 0.0;
                    rh[0] = rh[1] = rh[2] = 0.0;
                    continue;
                }
                for (int c = 0; c < 3; c++) {
                    in.vr[c] = w->v[i][c] - wl->v[c];
                    in.wr[c] = ri * w->w[i][c];
                    in.wroll[c] = w->w[i][c];
                }
                in.reff = ri;
                in.meff = w->m[i];
                in.pp = &w->pp[w->mat_of[i]][wl->spec.material];
                in.dt = dt;
                dem_contact_out out;
                eval(&in, h, rolling ? rh : NULL, &out);
                for (int c = 0; c < 3; c++) {
                    F[c] += out.f[c];
                    T[c] += -ri * out.t_arm[c] + out.t_roll[c];
                    acc[k * 5 + c] -= out.f[c];
                }
                acc[k * 5 + 3] += dem_dot(out.f, wl->v); /* power on the particles */
                acc[k * 5 + 4] += out.energy;
                if (in.delta > lim * ri && i < bad_wall)
                    bad_wall = i;
            }
            const double mi = w->m[i];
            for (int k = 0; k < 3; k++) {
                w->f[i][k] = F[k] + mi * w->opt.gravity[k];
                w->t[i][k] = T[k];
            }
        }
    }
    /* 3. wall reactions, blocks in order */
    w->wall_elastic = 0.0;
    for (int k = 0; k < nw; k++) {
        double s[5] = {0, 0, 0, 0, 0};
        for (size_t b = 0; b < nblk; b++)
            for (int c = 0; c < 5; c++)
                s[c] += w->wblk[b * stride + (size_t)k * 5 + c];
        for (int c = 0; c < 3; c++)
            w->walls[k].force[c] = s[c];
        w->walls[k].work += s[3] * dt;
        w->wall_elastic += s[4];
    }
    if (bad_wall != SIZE_MAX)
        return core_error_set(err, CORE_EFAIL,
                              "unstable: at step %llu particle %llu (r = %.4g m) overlaps a wall "
                              "by more than %.3g of its radius, dt = %.4g s (safe limit %.4g s)",
                              (unsigned long long)w->step, (unsigned long long)w->id[bad_wall],
                              w->r[bad_wall], lim, dt, w->dt_limit);
    w->forces_valid = 1;
    return CORE_OK;
}

static int gravity_along_periodic(const dem_world *w)
{
    for (int k = 0; k < 3; k++)
        if (w->opt.periodic[k] && w->opt.gravity[k] != 0.0)
            return 1;
    return 0;
}

static double total_energy(const dem_world *w, double *kin_el)
{
    dem_energy e;
    dem_world_get_energy(w, &e);
    *kin_el = e.kinetic_trans + e.kinetic_rot + e.elastic;
    return e.kinetic_trans + e.kinetic_rot + e.potential + e.elastic - e.wall_work;
}

static int energy_check(dem_world *w, core_error *err)
{
    double ke;
    double E = total_energy(w, &ke);
    if (!w->e_ref_set) {
        w->e_ref = E;
        w->e_scale = ke;
        w->e_ref_set = 1;
        return CORE_OK;
    }
    if (ke > w->e_scale)
        w->e_scale = ke;
    double tol = 0.1 * w->e_scale + 1e-12 * fabs(w->e_ref);
    if (!(E - w->e_ref <= tol)) {
        /* name the fastest particle */
        size_t imax = 0;
        double vmax = -1.0;
        for (size_t i = 0; i < w->n; i++) {
            double v2 = dem_dot(w->v[i], w->v[i]);
            if (!(v2 <= vmax)) {
                vmax = v2;
                imax = i;
            }
        }
        return core_error_set(err, CORE_EFAIL,
                              "unstable: at step %llu the energy grew by %.4g J without input "
                              "(reference %.4g J, kinetic+elastic scale %.4g J); fastest particle "
                              "%llu at %.4g m/s; dt = %.4g s (safe limit %.4g s)",
                              (unsigned long long)w->step, E - w->e_ref, w->e_ref, w->e_scale,
                              (unsigned long long)(w->n ? w->id[imax] : 0), sqrt(vmax), w->dt,
                              w->dt_limit);
    }
    return CORE_OK;
}

int dem_world_step(dem_world *w, uint64_t nsteps, core_error *err)
{
    int rc = dem_world_ensure_timestep(w, err);
    if (rc)
        return rc;
    if (w->n == 0) {
        w->step += nsteps;
        w->time += nsteps * w->dt;
        return CORE_OK;
    }
    if (w->skin == 0.0) {
        double rmin = INFINITY;
        for (size_t i = 0; i < w->n; i++)
            rmin = fmin(rmin, w->r[i]);
        w->skin = w->opt.skin > 0.0 ? w->opt.skin : rmin;
    }
    /* minimum image needs the cut-off below half of each periodic length */
    for (int k = 0; k < 3; k++)
        if (w->opt.periodic[k]) {
            double rmax = 0.0;
            for (size_t i = 0; i < w->n; i++)
                rmax = fmax(rmax, w->r[i]);
            if (2.0 * rmax + w->skin >= 0.5 * w->box_len[k])
                return core_error_set(err, CORE_ERANGE,
                                      "periodic length %.4g m along %c is too small for particles "
                                      "of diameter %.4g m (needs > 2 (d_max + skin) = %.4g m)",
                                      w->box_len[k], "xyz"[k], 2 * rmax,
                                      2 * (2 * rmax + w->skin));
        }
    const int nt = DEM_NT(w);
    const int check_energy = w->opt.energy_check > 0 && !gravity_along_periodic(w);
    if (w->need_rebuild || !w->forces_valid) {
        if (w->need_rebuild && (rc = dem_neighbours_build(w, err)))
            return rc;
        if ((rc = dem_forces(w, err)))
            return rc;
    }
    const double half_skin2 = 0.25 * w->skin * w->skin;
    for (uint64_t s = 0; s < nsteps; s++) {
        const double dt = w->dt, hdt = 0.5 * dt;
        const size_t n = w->n;
        int rebuild = 0;
        size_t bad = SIZE_MAX;
#pragma omp parallel for num_threads(nt) schedule(static) reduction(|| : rebuild) reduction(min : bad) if (n > DEM_PAR_MIN)
        for (size_t i = 0; i < n; i++) {
            double d[3];
            for (int k = 0; k < 3; k++) {
                w->v[i][k] += hdt * w->f[i][k] * w->inv_m[i];
                w->w[i][k] += hdt * w->t[i][k] * w->inv_I[i];
                double x = w->x[i][k] + dt * w->v[i][k];
                if (w->opt.periodic[k]) {
                    if (x < w->box_lo[k])
                        x += w->box_len[k];
                    else if (x >= w->box_hi[k])
                        x -= w->box_len[k];
                }
                w->x[i][k] = x;
                d[k] = x - w->xref[i][k];
            }
            if (!(isfinite(w->x[i][0]) && isfinite(w->x[i][1]) && isfinite(w->x[i][2])) && i < bad)
                bad = i;
            dem_min_image(w, d);
            if (dem_dot(d, d) > half_skin2)
                rebuild = 1;
        }
        w->step++;
        w->time += dt;
        if (bad != SIZE_MAX)
            return core_error_set(err, CORE_EFAIL,
                                  "unstable: at step %llu particle %llu has a non-finite position "
                                  "(r = %.4g m), dt = %.4g s (safe limit %.4g s)",
                                  (unsigned long long)w->step, (unsigned long long)w->id[bad],
                                  w->r[bad], dt, w->dt_limit);
        dem_walls_move(w, dt);
        if (rebuild || w->need_rebuild)
            if ((rc = dem_neighbours_build(w, err)))
                return rc;
        if ((rc = dem_forces(w, err)))
            return rc;
#pragma omp parallel for num_threads(nt) schedule(static) if (n > DEM_PAR_MIN)
        for (size_t i = 0; i < n; i++)
            for (int k = 0; k < 3; k++) {
                w->v[i][k] += hdt * w->f[i][k] * w->inv_m[i];
                w->w[i][k] += hdt * w->t[i][k] * w->inv_I[i];
            }
        if (check_energy && w->step % (uint64_t)w->opt.energy_check == 0 &&
            (rc = energy_check(w, err)))
            return rc;
        if (w->has_obs && w->step % w->obs.interval == 0 &&
            w->obs.on_step(w->obs.ctx, w, w->step) != 0)
            return core_error_set(err, CORE_EINTR, "stopped by the observer at step %llu",
                                  (unsigned long long)w->step);
    }
    return CORE_OK;
}

int dem_world_settle(dem_world *w, double v_eq_max, uint64_t every, double t_min,
                     uint64_t max_steps, uint64_t *steps, core_error *err)
{
    uint64_t done = 0;
    if (every == 0)
        every = 1000;
    int rc = CORE_OK;
    for (;;) {
        if (done >= max_steps) {
            rc = core_error_set(err, CORE_EFAIL, "not settled after %llu steps",
                                (unsigned long long)done);
            break;
        }
        uint64_t k = every < max_steps - done ? every : max_steps - done;
        if ((rc = dem_world_step(w, k, err)))
            break;
        done += k;
        if (w->time + 1e-12 < t_min)
            continue;
        dem_energy e;
        dem_world_get_energy(w, &e);
        double mass = 0.0;
        for (size_t i = 0; i < w->n; i++)
            mass += w->m[i];
        double veq = mass > 0 ? sqrt(2.0 * (e.kinetic_trans + e.kinetic_rot) / mass) : 0.0;
        if (veq < v_eq_max)
            break;
    }
    if (steps)
        *steps = done;
    return rc;
}
