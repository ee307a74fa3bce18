/*
 * insert.c - random sequential placement without overlap (as LIGGGHTS
 * fix insert/pack with all particles at once): largest first, uniform in a
 * box or a vertical cylinder, rejected when overlapping a wall or a sphere
 * already placed.  Overlap queries use a multilevel hash grid of the placed
 * spheres (levels by radius, as in grid.c), so a fine sphere checks
 * O(levels) cells whatever the size ratio.
 *
 * Random numbers: one core_rng stream (seed, stream) drawn in a fixed
 * order, so the placement is a function of the seed and the input only.
 */
#include "dem_internal.h"

#include <stdlib.h>
#include <string.h>

typedef struct ins_grid {
    int nlev;
    double rmin;
    double cell[DEM_MAX_LEVELS];
    double rmax[DEM_MAX_LEVELS];
    size_t hcap;
    uint64_t *keys;
    int32_t *heads;
    int32_t *next;
    size_t used;
} ins_grid;

static inline uint64_t ikey(int l, int64_t a, int64_t b, int64_t c)
{
    return ((uint64_t)l << 60) | (((uint64_t)a & 0xFFFFF) << 40) | (((uint64_t)b & 0xFFFFF) << 20) |
           ((uint64_t)c & 0xFFFFF);
}

static inline size_t islot(uint64_t key, size_t mask)
{
    return (size_t)((key * 0x9E3779B97F4A7C15ULL) >> 21) & mask;
}

static int ilevel(const ins_grid *g, double r)
{
    int l = (int)floor(log2(r / g->rmin));
    if (l < 0)
        l = 0;
    if (l >= g->nlev)
        l = g->nlev - 1;
    return l;
}

static int64_t icoord(const dem_world *w, const ins_grid *g, int l, int k, double x)
{
    int64_t q = (int64_t)floor(x / g->cell[l]);
    if (w->opt.periodic[k]) {
        /* periodic axes: cells of the box, wrapped */
        int64_t nc = (int64_t)floor(w->box_len[k] / g->cell[l]);
        if (nc < 1)
            nc = 1;
        double c = w->box_len[k] / (double)nc;
        q = (int64_t)floor((x - w->box_lo[k]) / c) % nc;
        if (q < 0)
            q += nc;
    }
    return q;
}

static void iput(const dem_world *w, ins_grid *g, size_t i)
{
    int l = ilevel(g, w->r[i]);
    uint64_t key = ikey(l, icoord(w, g, l, 0, w->x[i][0]), icoord(w, g, l, 1, w->x[i][1]),
                        icoord(w, g, l, 2, w->x[i][2]));
    size_t mask = g->hcap - 1, s = islot(key, mask);
    while (g->keys[s] != UINT64_MAX && g->keys[s] != key)
        s = (s + 1) & mask;
    if (g->keys[s] == UINT64_MAX) {
        g->keys[s] = key;
        g->next[i] = -1;
    } else {
        g->next[i] = g->heads[s];
    }
    g->heads[s] = (int32_t)i;
}

static int32_t ihead(const ins_grid *g, uint64_t key)
{
    size_t mask = g->hcap - 1, s = islot(key, mask);
    while (g->keys[s] != UINT64_MAX) {
        if (g->keys[s] == key)
            return g->heads[s];
        s = (s + 1) & mask;
    }
    return -1;
}

/* Does a sphere (x, r) overlap a placed one? */
static int ioverlaps(const dem_world *w, const ins_grid *g, const double x[3], double r)
{
    for (int l = 0; l < g->nlev; l++) {
        if (g->rmax[l] == 0.0)
            continue;
        double h = r + g->rmax[l];
        int64_t a[3], b[3], nc[3];
        for (int k = 0; k < 3; k++) {
            if (w->opt.periodic[k]) {
                nc[k] = (int64_t)floor(w->box_len[k] / g->cell[l]);
                if (nc[k] < 1)
                    nc[k] = 1;
                double c = w->box_len[k] / (double)nc[k];
                a[k] = (int64_t)floor((x[k] - h - w->box_lo[k]) / c);
                b[k] = (int64_t)floor((x[k] + h - w->box_lo[k]) / c);
                if (b[k] - a[k] + 1 >= nc[k]) {
                    a[k] = 0;
                    b[k] = nc[k] - 1;
                }
            } else {
                nc[k] = 0;
                a[k] = (int64_t)floor((x[k] - h) / g->cell[l]);
                b[k] = (int64_t)floor((x[k] + h) / g->cell[l]);
            }
        }
        for (int64_t p = a[0]; p <= b[0]; p++)
            for (int64_t q = a[1]; q <= b[1]; q++)
                for (int64_t s = a[2]; s <= b[2]; s++) {
                    int64_t c[3] = {p, q, s};
                    for (int k = 0; k < 3; k++)
                        if (nc[k]) {
                            c[k] %= nc[k];
                            if (c[k] < 0)
                                c[k] += nc[k];
                        }
                    for (int32_t j = ihead(g, ikey(l, c[0], c[1], c[2])); j >= 0; j = g->next[j]) {
                        double d[3] = {x[0] - w->x[j][0], x[1] - w->x[j][1], x[2] - w->x[j][2]};
                        dem_min_image(w, d);
                        double cut = r + w->r[j];
                        if (dem_dot(d, d) < cut * cut)
                            return 1;
                    }
                }
    }
    return 0;
}

typedef struct ins_item {
    double r;
    size_t k;
} ins_item;

static int cmp_desc(const void *a, const void *b)
{
    const ins_item *x = a, *y = b;
    if (x->r != y->r)
        return x->r > y->r ? -1 : 1;
    return x->k < y->k ? -1 : (x->k > y->k);
}

static int insert_impl(dem_world *w, const dem_insert_spec *spec, size_t n, const double *radii,
                       const int *materials, const int *groups, unsigned char *placed_flags,
                       size_t *inserted, core_error *err)
{
    ins_grid g;
    memset(&g, 0, sizeof g);
    ins_item *items = NULL;
    int rc = CORE_OK;
    size_t placed = 0;
    if (inserted)
        *inserted = 0;
    if (n == 0)
        return CORE_OK;
    for (int k = 0; k < 3; k++)
        if (spec->region == DEM_REGION_BOX ? !(spec->hi[k] > spec->lo[k])
                                           : (k == 2 && !(spec->hi[2] > spec->lo[2])))
            return core_error_set(err, CORE_EINVAL, "insertion region: hi must exceed lo on %c",
                                  "xyz"[k]);
    if (spec->region == DEM_REGION_CYLINDER && !(spec->radius > 0.0))
        return core_error_set(err, CORE_EINVAL, "insertion cylinder radius must be > 0");
    double rmin = INFINITY, rmax = 0.0;
    for (size_t i = 0; i < n; i++) {
        if (!(radii[i] > 0.0))
            return core_error_set(err, CORE_EINVAL, "insertion: radius %zu is not > 0", i);
        rmin = fmin(rmin, radii[i]);
        rmax = fmax(rmax, radii[i]);
    }
    for (size_t i = 0; i < w->n; i++) {
        rmin = fmin(rmin, w->r[i]);
        rmax = fmax(rmax, w->r[i]);
    }
    size_t total = w->n + n;
    if ((rc = dem_world_reserve(w, total, err)))
        return rc;
    g.rmin = rmin;
    g.nlev = 1 + (int)floor(log2(rmax / rmin));
    if (g.nlev > DEM_MAX_LEVELS)
        g.nlev = DEM_MAX_LEVELS;
    for (int l = 0; l < g.nlev; l++)
        g.cell[l] = 2.0 * rmin * pow(2.0, l + 1);
    g.cell[g.nlev - 1] = fmax(g.cell[g.nlev - 1], 2.0 * rmax);
    g.hcap = 64;
    while (g.hcap < 2 * total)
        g.hcap *= 2;
    g.keys = core_malloc(g.hcap * sizeof *g.keys);
    g.heads = core_malloc(g.hcap * sizeof *g.heads);
    g.next = core_malloc(total * sizeof *g.next);
    items = core_malloc(n * sizeof *items);
    if (!g.keys || !g.heads || !g.next || !items) {
        rc = core_error_set(err, CORE_ENOMEM, "out of memory for insertion");
        goto out;
    }
    for (size_t s = 0; s < g.hcap; s++)
        g.keys[s] = UINT64_MAX;
    for (size_t i = 0; i < w->n; i++) {
        iput(w, &g, i);
        int l = ilevel(&g, w->r[i]);
        g.rmax[l] = fmax(g.rmax[l], w->r[i]);
    }
    for (size_t i = 0; i < n; i++) {
        items[i].r = radii[i];
        items[i].k = i;
    }
    qsort(items, n, sizeof *items, cmp_desc);
    core_rng rng;
    core_rng_init(&rng, spec->seed, spec->stream);
    unsigned tries_max = spec->max_tries ? spec->max_tries : 10000;
    for (size_t c = 0; c < n; c++) {
        double r = items[c].r;
        size_t k = items[c].k;
        int ok = 0;
        double x[3];
        for (unsigned t = 0; t < tries_max && !ok; t++) {
            if (spec->region == DEM_REGION_BOX) {
                for (int a = 0; a < 3; a++) {
                    double lo = spec->lo[a] + (w->opt.periodic[a] ? 0.0 : r);
                    double hi = spec->hi[a] - (w->opt.periodic[a] ? 0.0 : r);
                    x[a] = hi > lo ? core_rng_range(&rng, lo, hi) : 0.5 * (lo + hi);
                }
            } else {
                double R = spec->radius - r;
                if (R < 0.0)
                    R = 0.0;
                /* uniform in the disc: rho = R sqrt(u) */
                double rho = R * sqrt(core_rng_uniform(&rng));
                double phi = 2.0 * M_PI * core_rng_uniform(&rng);
                x[0] = spec->center[0] + rho * cos(phi);
                x[1] = spec->center[1] + rho * sin(phi);
                double lo = spec->lo[2] + r, hi = spec->hi[2] - r;
                x[2] = hi > lo ? core_rng_range(&rng, lo, hi) : 0.5 * (lo + hi);
            }
            int hit = 0;
            for (int q = 0; q < w->nwalls && !hit; q++) {
                double delta, nrm[3];
                const dem_wall *wl = &w->walls[q];
                if (dem_wall_type_get(wl->type)->overlap(wl, x, r, &delta, nrm) && delta > 0.0)
                    hit = 1;
            }
            if (!hit && !ioverlaps(w, &g, x, r))
                ok = 1;
        }
        if (!ok && placed_flags) {
            placed_flags[k] = 0; /* no room for this one: the caller keeps it */
            continue;
        }
        if (!ok) {
            rc = core_error_set(err, CORE_EFAIL,
                                "insertion: no free place for sphere %zu of %zu (r = %.4g m) after "
                                "%u tries; the region is too full",
                                c + 1, n, r, tries_max);
            goto out;
        }
        if ((rc = dem_world_add_particle(w, x, r, materials ? materials[k] : 0,
                                         groups ? groups[k] : 0, NULL, err)))
            goto out;
        if (placed_flags)
            placed_flags[k] = 1;
        size_t i = w->n - 1;
        iput(w, &g, i);
        int l = ilevel(&g, r);
        g.rmax[l] = fmax(g.rmax[l], r);
        placed++;
    }
out:
    if (rc && placed > 0) {
        /* all or nothing: the world is left as it was (the grains placed
         * are the last ones, unsorted, and nothing has stepped since) */
        w->n -= placed;
        w->next_id -= placed;
        w->ts_dirty = 1;
    }
    if (inserted)
        *inserted = placed;
    core_free(g.keys);
    core_free(g.heads);
    core_free(g.next);
    core_free(items);
    return rc;
}

int dem_world_insert(dem_world *w, const dem_insert_spec *spec, size_t n, const double *radii,
                     const int *materials, const int *groups, size_t *inserted, core_error *err)
{
    return insert_impl(w, spec, n, radii, materials, groups, NULL, inserted, err);
}

int dem_world_insert_some(dem_world *w, const dem_insert_spec *spec, size_t n, const double *radii,
                          const int *materials, const int *groups, unsigned char *placed,
                          size_t *inserted, core_error *err)
{
    return insert_impl(w, spec, n, radii, materials, groups, placed, inserted, err);
}
