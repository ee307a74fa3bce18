/*
 * grid.c - contact detection: a multilevel hash grid and Verlet lists.
 *
 * Which scheme and why: the hierarchical grid of Ogarko & Luding (2012,
 * Comput. Phys. Commun. 183, "A fast multilevel algorithm for contact
 * detection of arbitrarily polydisperse objects"), as in MercuryDPM's
 * HGrid.  Particles are put in levels by size (the enlarged radius
 * r + skin/2 doubles from one level to the next), each level has cells of
 * twice its largest enlarged radius, and a particle searches its own level
 * over the 27 neighbouring cells and the coarser levels over the cells that
 * overlap its box enlarged by the coarser level's largest radius; finer
 * levels are never searched from a coarse particle (the fine one finds the
 * pair).  A fine particle thus visits O(levels) cells, each holding O(1)
 * particles, whatever the size ratio - unlike one grid sized by the largest
 * particle (LIGGGHTS `neighbor bin`), where it scans (r_max/r_min)^3 of them.
 * Cells are hashed (key = level and the three cell coordinates), so memory
 * is O(N) for any domain.
 *
 * The list is a Verlet list: all pairs closer than r_i + r_j + (s_i + s_j)/2,
 * s_i the particle's skin (one for all, or adapted to its speed:
 * skins_assign); it is rebuilt when a particle has moved more than s_i/2
 * since the last build (step.c checks).  A particle's enlarged radius
 * r + s/2 sets its level, so a fast fine with a long skin simply sits on a
 * coarser level.  On each rebuild the particles are re-sorted along a
 * Morton curve of the finest cells, for cache locality, and the tangential
 * history of the contacts is carried over by particle id.
 */
#include "dem_internal.h"

#include <stdlib.h>
#include <string.h>

void dem_grid_free(dem_grid *g)
{
    core_free(g->level);
    core_free(g->next);
    core_free(g->slots);
    core_free(g->at);
    for (int t = 0; t < DEM_MAX_THREADS; t++)
        core_free(g->tbuf[t]);
    memset(g, 0, sizeof *g);
}

/* A cell's key: level (4 bits) and its coordinates modulo 2^9, 2^9 and
 * 2^10.  Cells that far apart alias into one list, which costs only
 * candidate pairs (the distance test rejects them), never a miss; and never
 * a pair found twice, since a search visits at most 3 consecutive cells per
 * axis and no two of them alias (levels_assign keeps a periodic axis's
 * cell count off the two counts where its wrap-around would). */
#define KEY_BITS_X 9
#define KEY_BITS_Z 10
_Static_assert(DEM_MAX_LEVELS <= 16, "the level takes 4 bits of the key");
static inline uint32_t cell_key(int level, int64_t ix, int64_t iy, int64_t iz)
{
    const uint64_t mx = (1u << KEY_BITS_X) - 1, mz = (1u << KEY_BITS_Z) - 1;
    return ((uint32_t)level << 28) | (uint32_t)(((uint64_t)ix & mx) << (KEY_BITS_X + KEY_BITS_Z)) |
           (uint32_t)(((uint64_t)iy & mx) << KEY_BITS_Z) | (uint32_t)((uint64_t)iz & mz);
}

static inline size_t hash_slot(uint32_t key, size_t mask)
{
    return (size_t)(((uint64_t)key * 0x9E3779B97F4A7C15ULL) >> 21) & mask;
}

static inline int32_t cell_head(const dem_grid *g, uint32_t key)
{
    size_t mask = g->hcap - 1, s = hash_slot(key, mask);
    for (;;) {
        const dem_cell_slot c = g->slots[s];
        if (c.head < 0)
            return -1;
        if (c.key == key)
            return c.head;
        s = (s + 1) & mask;
    }
}

int dem_neighbours_alloc_pairs(dem_world *w, size_t np, core_error *err)
{
    if (np <= w->pcap && w->pi)
        return CORE_OK;
    size_t cap = w->pcap ? w->pcap : 1024;
    while (cap < np)
        cap *= 2;
#define GROWP(field, flags)                                                                        \
    if (DEM_PF_HELD(w, flags)) {                                                                   \
        void *p_ = core_realloc(w->field, cap * sizeof *w->field);                                 \
        if (!p_)                                                                                   \
            return core_error_set(err, CORE_ENOMEM, "out of memory for %zu neighbour pairs", np);  \
        w->field = p_;                                                                             \
    }
    DEM_PAIR_FIELDS(GROWP)
#undef GROWP
    w->pcap = cap;
    return CORE_OK;
}

void dem_neighbours_index(dem_world *w)
{
    size_t n = w->n, np = w->npairs;
    for (size_t i = 0; i <= n; i++)
        w->row[i] = 0;
    for (size_t p = 0; p < np; p++)
        w->row[w->pi[p] + 1]++;
    for (size_t i = 0; i < n; i++)
        w->row[i + 1] += w->row[i];
    w->merge_valid = 0;
}

/* The index of particle i in the sorted list l of n, or n. */
static size_t find_in(const int32_t *l, size_t n, int32_t i)
{
    size_t lo = 0, hi = n;
    while (lo < hi) {
        size_t mid = lo + (hi - lo) / 2;
        if (l[mid] < i)
            lo = mid + 1;
        else
            hi = mid;
    }
    return lo < n && l[lo] == i ? lo : n;
}

/* Grow *p to hold `need` items of `size` bytes (capacity *cap, at least
 * `want`). */
static int grow(void **p, size_t *cap, size_t need, size_t want, size_t size)
{
    if (need <= *cap && *p)
        return 0;
    size_t c = want > need ? want : need;
    void *q = core_realloc(*p, (c ? c : 1) * size);
    if (!q)
        return -1;
    *p = q;
    *cap = c;
    return 0;
}

/* Move nt cuts (fractions, cut[0] = 0, cut[nt] = 1) halfway towards those
 * that would have given each range the same share of the measured times
 * (the time spread evenly over its range); clears the times. */
static void rebalance(double *cut, double *time, int nt)
{
    double tot = 0.0;
    for (int t = 0; t < nt; t++)
        tot += time[t];
    if (tot > 0.0) {
        double nc[DEM_MAX_THREADS + 1];
        nc[0] = 0.0;
        nc[nt] = 1.0;
        int t = 0;
        double acc = 0.0;
        for (int k = 1; k < nt; k++) {
            double target = tot * (double)k / (double)nt;
            while (t < nt - 1 && acc + time[t] < target)
                acc += time[t++];
            double f = time[t] > 0.0 ? (target - acc) / time[t] : 0.5;
            f = f < 0.0 ? 0.0 : f > 1.0 ? 1.0 : f;
            nc[k] = cut[t] + f * (cut[t + 1] - cut[t]);
        }
        for (int k = 1; k < nt; k++)
            cut[k] = 0.5 * (cut[k] + nc[k]);
    }
    for (int t = 0; t < nt; t++)
        time[t] = 0.0;
}

/* The cuts as indices into count items, non-decreasing, 0 and count at the
 * ends. */
static void cut_index(const double *cut, int nt, size_t count, size_t *out)
{
    out[0] = 0;
    for (int t = 1; t < nt; t++) {
        size_t c = (size_t)(cut[t] * (double)count + 0.5);
        c = c > count ? count : c;
        out[t] = c < out[t - 1] ? out[t - 1] : c;
    }
    out[nt] = count;
}

int dem_neighbours_merge_index(dem_world *w, int nt, core_error *err)
{
    if (w->merge_valid && w->merge_nt == nt)
        return CORE_OK;
    size_t n = w->n, np = w->npairs;
    /* the load balance: even cuts for a new thread count, else moved
     * towards the times measured since the last index */
    if (w->cut_nt != nt) {
        for (int t = 0; t <= nt; t++)
            w->cut_pair[t] = w->cut_blk[t] = (double)t / (double)nt;
        for (int t = 0; t < nt; t++)
            w->time_pair[t] = w->time_blk[t] = 0.0;
        w->cut_nt = nt;
    } else {
        rebalance(w->cut_pair, w->time_pair, nt);
        rebalance(w->cut_blk, w->time_blk, nt);
    }
    cut_index(w->cut_pair, nt, np, w->pcut);
    w->bal_steps = 0;
    size_t cap = w->sh_cap, cap2 = w->sh_cap;
    if (grow((void **)&w->shared, &cap, n, w->cap, 1) ||
        grow((void **)&w->shared_list, &cap2, n, w->cap, sizeof *w->shared_list))
        return core_error_set(err, CORE_ENOMEM, "out of memory for the threaded force merge");
    w->sh_cap = cap < cap2 ? cap : cap2;
    /* each particle: the range of its pairs, or shared between ranges */
    unsigned char *sh = w->shared;
    memset(sh, 0xFF, n);
    for (int t = 0; t < nt; t++)
        for (size_t p = w->pcut[t]; p < w->pcut[t + 1]; p++) {
            int32_t ij[2] = {w->pi[p], w->pj[p]};
            for (int k = 0; k < 2; k++) {
                unsigned char *c = &sh[ij[k]];
                if (*c == 0xFF)
                    *c = (unsigned char)t;
                else if (*c != (unsigned char)t)
                    *c = DEM_SHARED;
            }
        }
    w->nshared = 0;
    for (size_t i = 0; i < n; i++)
        if (sh[i] == DEM_SHARED)
            w->shared_list[w->nshared++] = (int32_t)i;
    /* the shared particles' partner pairs, by particle, in pair order
     * (stable counting sort: count into srev_start[k + 1], place with
     * srev_start[k] as the cursor, then shift back by one), and the slots
     * of the pairs that touch a shared particle, in pair order */
    const size_t ns = w->nshared;
    size_t scap = w->srs_cap, scap2 = w->srs_cap;
    if (grow((void **)&w->srev_start, &scap, ns + 1, 0, sizeof *w->srev_start) ||
        grow((void **)&w->own_slot, &scap2, ns + 1, 0, sizeof *w->own_slot))
        return core_error_set(err, CORE_ENOMEM, "out of memory for the threaded force merge");
    w->srs_cap = scap < scap2 ? scap : scap2;
    size_t *rs = w->srev_start;
    for (size_t k = 0; k <= ns; k++)
        rs[k] = 0;
    for (size_t p = 0; p < np; p++)
        if (sh[w->pj[p]] == DEM_SHARED)
            rs[find_in(w->shared_list, ns, w->pj[p]) + 1]++;
    for (size_t k = 0; k < ns; k++)
        rs[k + 1] += rs[k];
    size_t rcap = w->srev_cap, rcap2 = w->srev_cap;
    if (grow((void **)&w->srev, &rcap, rs[ns], rs[ns] + rs[ns] / 2, sizeof *w->srev) ||
        grow((void **)&w->srev_slot, &rcap2, rs[ns], rs[ns] + rs[ns] / 2, sizeof *w->srev_slot))
        return core_error_set(err, CORE_ENOMEM, "out of memory for the threaded force merge");
    w->srev_cap = rcap < rcap2 ? rcap : rcap2;
    size_t slot = 0;
    int t = 0;
    for (size_t p = 0; p < np; p++) {
        while (t < nt && p >= w->pcut[t]) /* ranges may be empty */
            w->slot_start[t++] = slot;
        const int32_t i = w->pi[p], j = w->pj[p];
        if (sh[i] != DEM_SHARED && sh[j] != DEM_SHARED)
            continue;
        if (sh[i] == DEM_SHARED && p == w->row[i])
            w->own_slot[find_in(w->shared_list, ns, i)] = slot;
        if (sh[j] == DEM_SHARED) {
            size_t q = rs[find_in(w->shared_list, ns, j)]++;
            w->srev[q] = p;
            w->srev_slot[q] = slot;
        }
        slot++;
    }
    while (t <= nt)
        w->slot_start[t++] = slot;
    for (size_t k = ns; k > 0; k--)
        rs[k] = rs[k - 1];
    rs[0] = 0;
    if (grow((void **)&w->sta, &w->sta_cap, slot, slot + slot / 2, sizeof *w->sta) ||
        (w->rolling && grow((void **)&w->str, &w->str_cap, slot, slot + slot / 2, sizeof *w->str)))
        return core_error_set(err, CORE_ENOMEM, "out of memory for the threaded force merge");
    w->nslots = slot;
    w->merge_nt = nt;
    w->merge_valid = 1;
    return CORE_OK;
}

/* ---- spatial sort ------------------------------------------------------- */

static uint64_t spread3(uint64_t v)
{
    v &= 0x1FFFFF;
    v = (v | v << 32) & 0x1F00000000FFFFULL;
    v = (v | v << 16) & 0x1F0000FF0000FFULL;
    v = (v | v << 8) & 0x100F00F00F00F00FULL;
    v = (v | v << 4) & 0x10C30C30C30C30C3ULL;
    v = (v | v << 2) & 0x1249249249249249ULL;
    return v;
}

typedef struct sort_item {
    uint64_t key;
    size_t idx;
} sort_item;
/* The sort's items, and then each array's permutation, live in xref: it is
 * not sorted (DEM_PF_NOSORT) and the build resets it after the sort, so it
 * is free from the sort on.  No scratch is held for them. */
_Static_assert(sizeof(sort_item) <= sizeof *((dem_world *)0)->xref, "sort items live in xref");

static int cmp_item(const void *a, const void *b)
{
    const sort_item *x = a, *y = b;
    if (x->key != y->key)
        return x->key < y->key ? -1 : 1;
    return x->idx < y->idx ? -1 : (x->idx > y->idx);
}

/* Reorder an array of n rows of `slots` elements of `elem` bytes by perm,
 * one slot at a time through tmp (n elements of at most 24 B): row k takes
 * row perm[k]. */
static void permute_rows(void *base, size_t elem, size_t slots, const int32_t *perm, size_t n,
                         unsigned char *tmp)
{
    unsigned char *a = base;
    for (size_t s = 0; s < slots; s++) {
        for (size_t k = 0; k < n; k++)
            memcpy(tmp + k * elem, a + ((size_t)perm[k] * slots + s) * elem, elem);
        for (size_t k = 0; k < n; k++)
            memcpy(a + (k * slots + s) * elem, tmp + k * elem, elem);
    }
}

#define PERMUTE(field, flags)                                                                      \
    if (!((flags)&DEM_PF_NOSORT) && DEM_PF_HELD(w, flags)) {                                       \
        _Static_assert(sizeof *((dem_world *)0)->field <= sizeof *((dem_world *)0)->xref,          \
                       "an element fits the permutation's scratch");                               \
        permute_rows(w->field, sizeof *w->field, (flags)&DEM_PF_WALLS ? (size_t)w->wstride : 1,    \
                     perm, n, (unsigned char *)w->xref);                                           \
    }

/* Sort the particles along a Morton curve of cells of side `cell`.  Leaves
 * xref overwritten (the build resets it) and the grid's next array holding
 * the permutation (grid_fill rewrites it). */
static void spatial_sort(dem_world *w, double cell)
{
    dem_grid *g = &w->grid;
    size_t n = w->n;
    double lo[3] = {INFINITY, INFINITY, INFINITY};
    for (size_t i = 0; i < n; i++)
        for (int k = 0; k < 3; k++)
            if (w->x[i][k] < lo[k])
                lo[k] = w->x[i][k];
    sort_item *items = (sort_item *)(void *)w->xref;
    for (size_t i = 0; i < n; i++) {
        uint64_t c[3];
        for (int k = 0; k < 3; k++) {
            double q = floor((w->x[i][k] - lo[k]) / cell);
            c[k] = q < 0 ? 0 : q > 2097151.0 ? 2097151 : (uint64_t)q;
        }
        items[i].key = spread3(c[0]) | spread3(c[1]) << 1 | spread3(c[2]) << 2;
        items[i].idx = i;
    }
    qsort(items, n, sizeof *items, cmp_item);
    int32_t *perm = g->next;
    int identity = 1;
    for (size_t i = 0; i < n; i++) {
        perm[i] = (int32_t)items[i].idx;
        if (items[i].idx != i)
            identity = 0;
    }
    if (identity)
        return;
    DEM_PARTICLE_FIELDS(PERMUTE)
}

/* ---- build -------------------------------------------------------------- */

typedef struct old_contact {
    uint64_t a, b;
    double h[3];
} old_contact;

static int grid_alloc(dem_world *w, core_error *err)
{
    dem_grid *g = &w->grid;
    size_t n = w->n;
    if (n > g->cap) {
        size_t cap = n + n / 2 + 16;
        core_free(g->level);
        core_free(g->next);
        g->level = core_malloc(cap * sizeof *g->level);
        g->next = core_malloc(cap * sizeof *g->next);
        if (!g->level || !g->next) {
            g->cap = 0;
            return core_error_set(err, CORE_ENOMEM, "out of memory for the contact grid");
        }
        g->cap = cap;
    }
    size_t hcap = 64;
    while (hcap < 2 * n)
        hcap *= 2;
    if (hcap != g->hcap) {
        core_free(g->slots);
        g->slots = core_malloc(hcap * sizeof *g->slots);
        if (!g->slots) {
            g->hcap = 0;
            return core_error_set(err, CORE_ENOMEM, "out of memory for the contact grid");
        }
        g->hcap = hcap;
    }
    if (w->next_id + 1 > g->atcap) {
        core_free(g->at);
        g->atcap = w->next_id + 1 + w->next_id / 2;
        g->at = core_malloc(g->atcap * sizeof *g->at);
        if (!g->at)
            return core_error_set(err, CORE_ENOMEM, "out of memory for the contact grid");
    }
    return CORE_OK;
}

static inline int64_t cell_coord(const dem_world *w, int level, int k, double x)
{
    const dem_grid *g = &w->grid;
    double c = g->cell[level][k];
    if (w->opt.periodic[k]) {
        int64_t q = (int64_t)floor((x - w->box_lo[k]) / c);
        int64_t nc = g->ncell[level][k];
        q %= nc;
        if (q < 0)
            q += nc;
        return q;
    }
    return (int64_t)floor(x / c);
}

/* Each particle's skin for the list about to be built: the world's skin,
 * or (dem_options.skin_steps) one that lasts a particle moving at its
 * present speed skin_steps steps - so that a few fast fines thrown up from a
 * settling bed no longer force a build of the whole list every few steps;
 * their own lists are longer instead. */
static void skins_assign(dem_world *w)
{
    const double s0 = w->skin, smax = s0 * w->opt.skin_max;
    const double k = 2.0 * w->opt.skin_steps * w->dt;
    int adapt = w->opt.skin_steps > 0.0;
    for (int a = 0; a < 3; a++)
        if (w->opt.periodic[a])
            adapt = 0; /* the periodic length check assumes one skin */
    for (size_t i = 0; i < w->n; i++) {
        double s = s0;
        if (adapt) {
            double v = sqrt(dem_dot(w->v[i], w->v[i]));
            s = k * v;
            s = s < s0 ? s0 : s > smax ? smax : s;
        }
        w->sk[i] = s;
    }
}

int dem_grid_level(double ratio, int nlevels)
{
    int l = (int)floor(log2(ratio));
    if (l < 0)
        l = 0;
    if (l >= nlevels)
        l = nlevels - 1;
    return l;
}

static void levels_assign(dem_world *w)
{
    dem_grid *g = &w->grid;
    size_t n = w->n;
    double remin = INFINITY;
    for (size_t i = 0; i < n; i++)
        if (w->r[i] + 0.5 * w->sk[i] < remin)
            remin = w->r[i] + 0.5 * w->sk[i];
    g->nlevels = 1;
    for (int l = 0; l < DEM_MAX_LEVELS; l++)
        g->rmax[l] = 0.0;
    for (size_t i = 0; i < n; i++) {
        double re = w->r[i] + 0.5 * w->sk[i];
        int l = dem_grid_level(re / remin, DEM_MAX_LEVELS);
        g->level[i] = (uint8_t)l;
        if (l + 1 > g->nlevels)
            g->nlevels = l + 1;
        if (re > g->rmax[l])
            g->rmax[l] = re;
    }
    for (int l = 0; l < g->nlevels; l++) {
        if (g->rmax[l] == 0.0)
            g->rmax[l] = remin * pow(2.0, l + 1); /* empty level: any size works */
        double s = 2.0 * g->rmax[l];
        for (int k = 0; k < 3; k++) {
            if (w->opt.periodic[k]) {
                int nc = (int)floor(w->box_len[k] / s);
                if (nc < 1)
                    nc = 1;
                /* cells nc - 1 and 0, or nc - 2 and 0, are one window of a
                 * wrapped search: they must not alias in cell_key */
                const int kb = k == 2 ? KEY_BITS_Z : KEY_BITS_X;
                while (nc > (1 << kb) && (nc % (1 << kb) == 1 || nc % (1 << kb) == 2))
                    nc--;
                g->ncell[l][k] = nc;
                g->cell[l][k] = w->box_len[k] / nc;
            } else {
                g->ncell[l][k] = 0;
                g->cell[l][k] = s;
            }
        }
    }
}

static void grid_fill(dem_world *w)
{
    dem_grid *g = &w->grid;
    size_t mask = g->hcap - 1;
    for (size_t s = 0; s < g->hcap; s++)
        g->slots[s].head = -1;
    /* push in reverse index order so each cell lists its particles ascending */
    for (size_t ii = w->n; ii-- > 0;) {
        int l = g->level[ii];
        uint32_t key = cell_key(l, cell_coord(w, l, 0, w->x[ii][0]),
                                cell_coord(w, l, 1, w->x[ii][1]), cell_coord(w, l, 2, w->x[ii][2]));
        size_t s = hash_slot(key, mask);
        while (g->slots[s].head >= 0 && g->slots[s].key != key)
            s = (s + 1) & mask;
        if (g->slots[s].head < 0) {
            g->slots[s].key = key;
            g->next[ii] = -1;
        } else {
            g->next[ii] = g->slots[s].head;
        }
        g->slots[s].head = (int32_t)ii;
    }
}

/* The cell range of level m along axis k for a box [x - h, x + h]; for a
 * periodic axis the range is wrapped and never longer than the cell count. */
static inline void cell_range(const dem_world *w, int m, int k, double x, double h, int64_t *a,
                              int64_t *b)
{
    const dem_grid *g = &w->grid;
    double c = g->cell[m][k];
    if (w->opt.periodic[k]) {
        double o = w->box_lo[k];
        *a = (int64_t)floor((x - h - o) / c);
        *b = (int64_t)floor((x + h - o) / c);
        if (*b - *a + 1 >= g->ncell[m][k]) {
            *a = 0;
            *b = g->ncell[m][k] - 1;
        }
    } else {
        *a = (int64_t)floor((x - h) / c);
        *b = (int64_t)floor((x + h) / c);
    }
}

static inline int64_t wrap(const dem_world *w, int m, int k, int64_t q)
{
    if (!w->opt.periodic[k])
        return q;
    int64_t nc = w->grid.ncell[m][k];
    q %= nc;
    return q < 0 ? q + nc : q;
}

/* Partners of particle i (the pairs it owns) appended to buf. */
static size_t search_one(const dem_world *w, size_t i, int32_t **buf, size_t *len, size_t *cap,
                         int *oom)
{
    const dem_grid *g = &w->grid;
    const double *xi = w->x[i];
    const double rei = w->r[i] + 0.5 * w->sk[i];
    const int li = g->level[i];
    size_t start = *len;
    for (int m = li; m < g->nlevels; m++) {
        double h = rei + g->rmax[m];
        int64_t a[3], b[3];
        for (int k = 0; k < 3; k++)
            cell_range(w, m, k, xi[k], h, &a[k], &b[k]);
        for (int64_t cx = a[0]; cx <= b[0]; cx++)
            for (int64_t cy = a[1]; cy <= b[1]; cy++)
                for (int64_t cz = a[2]; cz <= b[2]; cz++) {
                    uint32_t key =
                        cell_key(m, wrap(w, m, 0, cx), wrap(w, m, 1, cy), wrap(w, m, 2, cz));
                    for (int32_t j = cell_head(g, key); j >= 0; j = g->next[j]) {
                        if (m == li && (size_t)j <= i)
                            continue;
                        double d[3] = {xi[0] - w->x[j][0], xi[1] - w->x[j][1], xi[2] - w->x[j][2]};
                        dem_min_image(w, d);
                        double cut = rei + w->r[j] + 0.5 * w->sk[j];
                        if (dem_dot(d, d) >= cut * cut)
                            continue;
                        if (*len == *cap) {
                            size_t nc = *cap ? 2 * *cap : 4096;
                            int32_t *q = core_realloc(*buf, nc * sizeof *q);
                            if (!q) {
                                *oom = 1;
                                return 0;
                            }
                            *buf = q;
                            *cap = nc;
                        }
                        (*buf)[(*len)++] = j;
                    }
                }
    }
    return *len - start;
}

int dem_neighbours_build(dem_world *w, core_error *err)
{
    size_t n = w->n;
    int rc = grid_alloc(w, err);
    if (rc)
        return rc;
    dem_grid *g = &w->grid;

    /* 1. keep the contacts' history by id */
    size_t nold = 0;
    for (size_t p = 0; p < w->npairs; p++)
        if (w->pcontact[p])
            nold++;
    /* the rolling histories apart, held only with rolling friction */
    old_contact *old = nold ? core_malloc(nold * sizeof *old) : NULL;
    double(*orh)[3] = nold && w->rolling ? core_malloc(nold * sizeof *orh) : NULL;
    if (nold && (!old || (w->rolling && !orh))) {
        core_free(old);
        core_free(orh);
        return core_error_set(err, CORE_ENOMEM, "out of memory rebuilding the neighbour list");
    }
    nold = 0;
    for (size_t p = 0; p < w->npairs; p++)
        if (w->pcontact[p]) {
            old_contact *o = &old[nold++];
            o->a = w->id[w->pi[p]];
            o->b = w->id[w->pj[p]];
            memcpy(o->h, w->hist[p], sizeof o->h);
            if (orh)
                memcpy(orh[nold - 1], w->rhist[p], sizeof orh[0]);
        }

    /* 2. skins, levels, spatial sort, cells */
    skins_assign(w);
    levels_assign(w);
    spatial_sort(w, 2.0 * g->rmax[0]);
    levels_assign(w); /* the level array follows the new order */
    grid_fill(w);

    /* 3. search, each thread over a contiguous range of owners */
    int nt = DEM_NT(w);
    if (nt > DEM_MAX_THREADS)
        nt = DEM_MAX_THREADS;
    size_t tlen[DEM_MAX_THREADS] = {0};
    int oom = 0;
    /* one thread writes the partners straight into pj (the old list's are
     * no longer read): no thread buffer of 4 B per pair beside it; with
     * several, the first does (its owners come first) and the others into
     * buffers, copied in after it */
    const int direct = !(n > DEM_PAR_MIN && nt > 1);
    size_t pj_cap = w->pcap;
#pragma omp parallel num_threads(direct ? 1 : nt)
    {
#ifdef _OPENMP
        int tid = omp_get_thread_num(), tn = omp_get_num_threads();
#else
        int tid = 0, tn = 1;
#endif
        size_t lo = n * (size_t)tid / (size_t)tn, hi = n * (size_t)(tid + 1) / (size_t)tn;
        size_t len = 0;
        int my_oom = 0;
        int32_t **buf = tid == 0 ? &w->pj : &g->tbuf[tid];
        size_t *cap = tid == 0 ? &pj_cap : &g->tcap[tid];
        for (size_t i = lo; i < hi && !my_oom; i++)
            w->row[i + 1] = search_one(w, i, buf, &len, cap, &my_oom);
        tlen[tid] = len;
        if (my_oom) {
#pragma omp atomic write
            oom = 1;
        }
    }
    if (oom) {
        rc = core_error_set(err, CORE_ENOMEM, "out of memory building the neighbour list");
        goto out;
    }
    w->row[0] = 0;
    for (size_t i = 0; i < n; i++)
        w->row[i + 1] += w->row[i];
    size_t np = w->row[n];
    rc = dem_neighbours_alloc_pairs(w, np, err);
    if (rc)
        goto out;
    if (!direct) {
        size_t at = tlen[0];
        for (int t = 1; t < nt; t++) {
            if (tlen[t])
                memcpy(w->pj + at, g->tbuf[t], tlen[t] * sizeof *w->pj);
            at += tlen[t];
        }
    }
    w->npairs = np;
#pragma omp parallel for num_threads(nt) schedule(static) if (n > DEM_PAR_MIN)
    for (size_t i = 0; i < n; i++)
        for (size_t p = w->row[i]; p < w->row[i + 1]; p++) {
            w->pi[p] = (int32_t)i;
            w->hist[p][0] = w->hist[p][1] = w->hist[p][2] = 0.0;
            if (w->rolling)
                w->rhist[p][0] = w->rhist[p][1] = w->rhist[p][2] = 0.0;
            w->pcontact[p] = 0;
            w->pfn[p] = 0.0;
        }
    w->merge_valid = 0; /* the search has set row */

    /* 4. carry the history over: xi is the displacement of i relative to j,
     * so it changes sign when the pair's roles swap */
    for (size_t i = 0; i < n; i++)
        g->at[w->id[i]] = (uint32_t)i;
    for (size_t c = 0; c < nold; c++) {
        size_t a = g->at[old[c].a], b = g->at[old[c].b];
        double s = 1.0;
        size_t p = SIZE_MAX;
        for (size_t q = w->row[a]; q < w->row[a + 1]; q++)
            if ((size_t)w->pj[q] == b) {
                p = q;
                break;
            }
        if (p == SIZE_MAX) {
            s = -1.0;
            for (size_t q = w->row[b]; q < w->row[b + 1]; q++)
                if ((size_t)w->pj[q] == a) {
                    p = q;
                    break;
                }
        }
        if (p == SIZE_MAX)
            continue; /* cannot happen for a pair in contact: it is within the cut-off */
        for (int k = 0; k < 3; k++) {
            w->hist[p][k] = s * old[c].h[k];
            if (orh)
                w->rhist[p][k] = s * orh[c][k];
        }
        w->pcontact[p] = 1;
    }
    for (size_t i = 0; i < n; i++)
        for (int k = 0; k < 3; k++)
            w->xref[i][k] = w->x[i][k];
    w->need_rebuild = 0;
    w->rebuilds++;
out:
    if (rc) {
        /* the sort has used xref as its scratch and the search may have
         * written pj: a failed build leaves a world with no list that
         * rebuilds at its next step, never stale references */
        for (size_t i = 0; i < n; i++)
            for (int k = 0; k < 3; k++)
                w->xref[i][k] = w->x[i][k];
        w->need_rebuild = 1;
        w->npairs = 0; /* its partners may be half overwritten: no list */
        for (size_t i = 0; i <= n; i++)
            w->row[i] = 0;
        w->merge_valid = 0;
    }
    core_free(old);
    core_free(orh);
    return rc;
}
