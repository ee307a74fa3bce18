/*
 * forces_impl.h - the force evaluation of one step, as a template: a contact
 * law's file defines DEM_EVAL (its static evaluation function) and
 * DEM_FORCES_NAME and includes this, so the law is inlined into the loops.
 *
 * Determinism: every particle sums its pairs in pair order, as the
 * one-thread loop adds them.  With nt threads the pair list is cut into nt
 * ranges of consecutive pairs, one thread's each.  A particle whose pairs
 * all lie in one range (about 98 % of them on two threads: the list is in
 * the particles' spatial order) is summed directly by that range's thread,
 * in its order; a particle shared between ranges is summed after the loop,
 * in pair order, from its pairs' forces (every pair keeps its force in pf,
 * which the stress tensor reads too) and their torque parts, which the
 * loop writes to compact slots (sta, str) for the pairs that touch a
 * shared particle.  The wall reactions are summed per fixed block of
 * DEM_BLOCK particles and the blocks in order.  No atomics on floating
 * point, so any thread count gives the same bits.
 */
#include <string.h>

#ifndef DEM_EVAL
#error "define DEM_EVAL and DEM_FORCES_NAME before including forces_impl.h"
#endif

static int dem_wblk_reserve(dem_world *w, size_t nblk, core_error *err)
{
    size_t need = nblk * (size_t)(w->nwalls + 1) * DEM_WACC;
    if (need <= w->wblk_cap)
        return CORE_OK;
    double *q = core_realloc(w->wblk, need * sizeof *q);
    if (!q)
        return core_error_set(err, CORE_ENOMEM, "out of memory for wall reductions");
    w->wblk = q;
    w->wblk_cap = need;
    return CORE_OK;
}

#define DEM_CAT2(a, b) a##b
#define DEM_CAT(a, b) DEM_CAT2(a, b)
/* A pair's rolling torque from its slot s, or without rolling friction (no
 * slots held) the +0.0 that the law's out.t_roll is then - the same
 * additions. */
#define DEM_STR(w, s, k, rolling) ((rolling) ? (w)->str[s][k] : 0.0)

/* The threaded merge: the force and torque on a particle of radius ri from
 * the pair p (slot s) it is the partner of. */
static inline void merge_partner(const dem_world *w, size_t p, size_t s, double ri, int rolling,
                                 double F[3], double T[3])
{
    if (!w->pcontact[p])
        return;
    for (int k = 0; k < 3; k++) {
        F[k] -= w->pf[p][k];
        T[k] += -ri * w->sta[s][k] - DEM_STR(w, s, k, rolling);
    }
}

/* One pair: 1 and its force when in contact; a pair that has separated
 * loses its history. */
static inline __attribute__((always_inline)) int DEM_CAT(DEM_FORCES_NAME,
                                                         _pair)(dem_world *w, size_t p, int rolling,
                                                                dem_contact_out *out, double *delta)
{
    const int32_t i = w->pi[p], j = w->pj[p];
    double d[3] = {w->x[i][0] - w->x[j][0], w->x[i][1] - w->x[j][1], w->x[i][2] - w->x[j][2]};
    dem_min_image(w, d);
    const double cut = w->r[i] + w->r[j];
    const double d2 = dem_dot(d, d);
    if (d2 >= cut * cut) {
        if (w->pcontact[p]) {
            w->pcontact[p] = 0;
            w->hist[p][0] = w->hist[p][1] = w->hist[p][2] = 0.0;
            if (rolling)
                w->rhist[p][0] = w->rhist[p][1] = w->rhist[p][2] = 0.0;
            w->pfn[p] = 0.0;
        }
        return 0;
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
    in.ri = w->r[i];
    in.rj = w->r[j];
    in.pp = &w->pp[w->mat_of[i]][w->mat_of[j]];
    in.dt = w->dt;
    DEM_EVAL(&in, w->hist[p], rolling ? w->rhist[p] : NULL, out);
    for (int k = 0; k < 3; k++)
        w->pf[p][k] = out->f[k];
    w->pfn[p] = out->fn;
    w->pcontact[p] = 1;
    *delta = in.delta;
    return 1;
}

static int DEM_FORCES_NAME(dem_world *w, core_error *err)
{
    const size_t n = w->n, np = w->npairs;
    const int nt = DEM_NT(w) < DEM_MAX_THREADS ? DEM_NT(w) : DEM_MAX_THREADS;
    const double dt = w->dt;
    const double lim = w->opt.overlap_limit;
    const int rolling = w->rolling;
    /* one thread: accumulate in the pair loop, in pair order; several: pair
     * slots, then each particle merges its owned and partner pairs in pair
     * order - the same additions in the same order, so the same bits */
    const int serial = nt == 1 || n <= DEM_PAR_MIN;
    size_t bad_pair = SIZE_MAX;
    double omax = 0.0; /* the largest overlap / smaller radius of this step */
    if (!serial) {
        if (++w->bal_steps >= DEM_BALANCE_EVERY)
            w->merge_valid = 0; /* time to move the cuts */
        if (rolling && w->str_cap < w->nslots)
            w->merge_valid = 0; /* rolling friction came in: its slots */
        int rc0 = dem_neighbours_merge_index(w, nt, err);
        if (rc0)
            return rc0;
    }

    /* 1. pair forces */
    if (serial) {
        memset(w->f, 0, n * sizeof *w->f);
        memset(w->t, 0, n * sizeof *w->t);
        for (size_t p = 0; p < np; p++) {
            dem_contact_out out;
            double delta;
            if (!DEM_CAT(DEM_FORCES_NAME, _pair)(w, p, rolling, &out, &delta))
                continue;
            const int32_t i = w->pi[p], j = w->pj[p];
            const double ri = w->r[i], rj = w->r[j];
            for (int k = 0; k < 3; k++) {
                w->f[i][k] += out.f[k];
                w->f[j][k] -= out.f[k];
                w->t[i][k] += -ri * out.t_arm[k] + out.t_roll[k];
                w->t[j][k] += -rj * out.t_arm[k] - out.t_roll[k];
            }
            const double ratio = delta / fmin(ri, rj);
            if (ratio > omax)
                omax = ratio;
            if (ratio > lim && p < bad_pair)
                bad_pair = p;
        }
    } else {
        /* range t: pairs [pcut[t], pcut[t + 1]), as
         * dem_neighbours_merge_index cut them; a team smaller than nt takes
         * several ranges, which changes nothing */
        const unsigned char *shared = w->shared;
#pragma omp parallel num_threads(nt)
        {
#pragma omp for schedule(static)
            for (size_t i = 0; i < n; i++)
                for (int k = 0; k < 3; k++)
                    w->f[i][k] = w->t[i][k] = 0.0;
#pragma omp for schedule(static, 1) reduction(min : bad_pair) reduction(max : omax)
            for (int t = 0; t < nt; t++) {
                const size_t p0 = w->pcut[t], p1 = w->pcut[t + 1];
                size_t slot = w->slot_start[t]; /* the next pair touching a shared particle */
                const double t0 = DEM_WTIME();
                for (size_t p = p0; p < p1; p++) {
                    const int32_t i = w->pi[p], j = w->pj[p];
                    const int si = shared[i] == DEM_SHARED, sj = shared[j] == DEM_SHARED;
                    const size_t s = slot;
                    slot += (size_t)(si | sj);
                    dem_contact_out out;
                    double delta;
                    if (!DEM_CAT(DEM_FORCES_NAME, _pair)(w, p, rolling, &out, &delta))
                        continue;
                    const double ri = w->r[i], rj = w->r[j];
                    if (si | sj) {
                        for (int k = 0; k < 3; k++)
                            w->sta[s][k] = out.t_arm[k];
                        if (rolling)
                            for (int k = 0; k < 3; k++)
                                w->str[s][k] = out.t_roll[k];
                    }
                    if (!si)
                        for (int k = 0; k < 3; k++) {
                            w->f[i][k] += out.f[k];
                            w->t[i][k] += -ri * out.t_arm[k] + out.t_roll[k];
                        }
                    if (!sj)
                        for (int k = 0; k < 3; k++) {
                            w->f[j][k] -= out.f[k];
                            w->t[j][k] += -rj * out.t_arm[k] - out.t_roll[k];
                        }
                    const double ratio = delta / fmin(ri, rj);
                    if (ratio > omax)
                        omax = ratio;
                    if (ratio > lim && p < bad_pair)
                        bad_pair = p;
                }
                w->time_pair[t] += DEM_WTIME() - t0;
            }
        }
    }
    if (omax > w->overlap_max)
        w->overlap_max = omax;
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

    /* 2a. threaded: the shared particles' pair sums */
    if (!serial) {
        const size_t ns = w->nshared;
#pragma omp parallel for num_threads(nt) schedule(static) if (ns > 64)
        for (size_t s = 0; s < ns; s++) {
            const size_t i = (size_t)w->shared_list[s];
            size_t q = w->srev_start[s];
            const size_t qe = w->srev_start[s + 1];
            double F[3] = {0, 0, 0}, T[3] = {0, 0, 0};
            const double ri = w->r[i];
            /* i's pairs in pair order, as the one-thread loop adds
             * them: the pairs it owns are the range [row[i], row[i+1]),
             * and every pair it is the partner of lies outside it, so
             * the order is those below the range, its own, those above */
            const size_t a0 = w->row[i], a1 = w->row[i + 1];
            for (; q < qe && w->srev[q] < a0; q++)
                merge_partner(w, w->srev[q], w->srev_slot[q], ri, rolling, F, T);
            for (size_t p = a0, so = w->own_slot[s]; p < a1; p++, so++) {
                if (!w->pcontact[p])
                    continue;
                for (int k = 0; k < 3; k++) {
                    F[k] += w->pf[p][k];
                    T[k] += -ri * w->sta[so][k] + DEM_STR(w, so, k, rolling);
                }
            }
            for (; q < qe; q++)
                merge_partner(w, w->srev[q], w->srev_slot[q], ri, rolling, F, T);
            for (int k = 0; k < 3; k++) {
                w->f[i][k] = F[k];
                w->t[i][k] = T[k];
            }
        }
    }

    /* 2b. per particle: the pair sums, walls, gravity */
    const size_t nblk = (n + DEM_BLOCK - 1) / DEM_BLOCK;
    const int nw = w->nwalls;
    const size_t stride = (size_t)(nw + 1) * DEM_WACC;
    int rc = dem_wblk_reserve(w, nblk > 0 ? nblk : 1, err);
    if (rc)
        return rc;
    size_t bad_wall = SIZE_MAX;
    /* thread t takes blocks [bcut[t], bcut[t + 1]) (one thread: all) */
    const int ntw = serial || nblk < 2 ? 1 : nt;
    size_t bcut[DEM_MAX_THREADS + 1];
    bcut[0] = 0;
    bcut[1] = nblk;
    if (ntw > 1)
        for (int t = 1; t <= ntw; t++) {
            size_t c = t == ntw ? nblk : (size_t)(w->cut_blk[t] * (double)nblk + 0.5);
            c = c > nblk ? nblk : c;
            bcut[t] = c < bcut[t - 1] ? bcut[t - 1] : c;
        }
#pragma omp parallel for num_threads(ntw) schedule(static, 1) reduction(min                        \
                                                                        : bad_wall)                \
    reduction(max                                                                                  \
              : omax) if (ntw > 1)
    for (int t = 0; t < ntw; t++) {
        const double t0 = DEM_WTIME();
        for (size_t b = bcut[t]; b < bcut[t + 1]; b++) {
            double *acc = &w->wblk[b * stride];
            memset(acc, 0, stride * sizeof *acc);
            size_t i1 = (b + 1) * DEM_BLOCK < n ? (b + 1) * DEM_BLOCK : n;
            for (size_t i = b * DEM_BLOCK; i < i1; i++) {
                double F[3] = {w->f[i][0], w->f[i][1], w->f[i][2]};
                double T[3] = {w->t[i][0], w->t[i][1], w->t[i][2]};
                const double ri = w->r[i];
                for (int k = 0; k < nw; k++) {
                    const dem_wall *wl = &w->walls[k];
                    double *h = w->whist[i * (size_t)w->wstride + k];
                    double *rh = rolling ? w->wrhist[i * (size_t)w->wstride + k] : NULL;
                    dem_contact_in in;
                    if (!dem_wall_contact(wl, w->x[i], ri, &in.delta, in.n)) {
                        /* no contact: the history is cleared (written only when set) */
                        if (h[0] != 0.0 || h[1] != 0.0 || h[2] != 0.0)
                            h[0] = h[1] = h[2] = 0.0;
                        if (rolling)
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
                    in.ri = ri;
                    in.rj = 0.0;
                    in.pp = &w->pp[w->mat_of[i]][wl->spec.material];
                    in.dt = dt;
                    dem_contact_out out;
                    DEM_EVAL(&in, h, rolling ? rh : NULL, &out);
                    for (int c = 0; c < 3; c++) {
                        F[c] += out.f[c];
                        T[c] += -ri * out.t_arm[c] + out.t_roll[c];
                        acc[k * DEM_WACC + c] -= out.f[c];
                    }
                    acc[k * DEM_WACC + 3] += dem_dot(out.f, wl->v); /* power on the particles */
                    acc[k * DEM_WACC + 4] += out.stiff;             /* for the servo's gain */
                    acc[k * DEM_WACC + 5] += out.damp;
                    if (in.delta > omax * ri)
                        omax = in.delta / ri;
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
        if (ntw > 1)
            w->time_blk[t] += DEM_WTIME() - t0;
    }
    if (omax > w->overlap_max)
        w->overlap_max = omax;
    /* 3. wall reactions, blocks in order */
    for (int k = 0; k < nw; k++) {
        double s[DEM_WACC] = {0, 0, 0, 0, 0, 0};
        for (size_t b = 0; b < nblk; b++)
            for (int c = 0; c < DEM_WACC; c++)
                s[c] += w->wblk[b * stride + (size_t)k * DEM_WACC + c];
        for (int c = 0; c < 3; c++)
            w->walls[k].force[c] = s[c];
        w->walls[k].work += s[3] * dt;
        w->walls[k].stiff = s[4];
        w->walls[k].damp = s[5];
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
