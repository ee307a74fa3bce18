/*
 * step.c - forces and time integration.
 *
 * One step is velocity Verlet as LIGGGHTS fix nve/sphere (Allen & Tildesley
 * 1987, sec. 3.2): v += F/m dt/2, w += T/I dt/2, x += v dt; walls move;
 * the list is rebuilt if a particle moved more than half its skin; new forces;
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

int dem_forces(dem_world *w, core_error *err)
{
    return w->law->forces(w, err);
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
        w->time += (double)nsteps * w->dt;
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
                                      w->box_len[k], "xyz"[k], 2 * rmax, 2 * (2 * rmax + w->skin));
        }
    /* nt is read only by the OpenMP num_threads clauses below, which the
     * analyzer's dead-store check does not see. */
    const int nt = DEM_NT(w); // NOLINT(clang-analyzer-deadcode.DeadStores): read by num_threads
    const int check_energy = w->opt.energy_check > 0 && !gravity_along_periodic(w);
    if (w->need_rebuild || !w->forces_valid) {
        if (w->need_rebuild && (rc = dem_neighbours_build(w, err)))
            return rc;
        if ((rc = dem_forces(w, err)))
            return rc;
    }
    for (uint64_t s = 0; s < nsteps; s++) {
        const double dt = w->dt, hdt = 0.5 * dt;
        const size_t n = w->n;
        int rebuild = 0;
        size_t bad = SIZE_MAX;
#pragma omp parallel for num_threads(nt) schedule(static) reduction(||                             \
                                                                    : rebuild)                     \
    reduction(min                                                                                  \
              : bad) if (n > DEM_PAR_MIN)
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
            /* the pair (i, j) is in the list if it was closer than
             * r_i + r_j + (s_i + s_j)/2: valid while each moved less than
             * half its own skin */
            if (dem_dot(d, d) > 0.25 * w->sk[i] * w->sk[i])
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
