/*
 * porosity.c - apparent and overlap-corrected porosity of a sphere packing.
 *
 * The overlap volume is the sum over overlapping pairs of the lens volume
 * (two spherical caps).  Pairs (pack_pairs, also used for neighbour counts) are found with a
 * multilevel grid: each sphere sits in the level of its size (level L holds radii in
 * (r_max/2^(L+1), r_max/2^L], cells of edge >= 2 r_max/2^L), and each sphere searches its own and
 * every coarser level over the cells within reach, so the cost per sphere does not grow with the
 * size ratio (Ogarko & Luding 2012).  Cells are found by binary search in the spheres sorted by
 * cell key, so fine levels need no dense cell array.
 */
#include "pack.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

double pack_lens_volume(double r1, double r2, double d)
{
    if (d >= r1 + r2)
        return 0.0;
    double rs = r1 < r2 ? r1 : r2, rl = r1 < r2 ? r2 : r1;
    if (d <= rl - rs)
        return 4.0 / 3.0 * M_PI * rs * rs * rs; /* the smaller sphere is inside */
    /* Lens of two intersecting spheres (e.g. Weisstein, MathWorld "Sphere-Sphere
     * Intersection"): V = pi (r1 + r2 - d)^2 (d^2 + 2 d (r1 + r2) - 3 (r1 - r2)^2) / (12 d). */
    double s = r1 + r2 - d;
    return M_PI * s * s * (d * d + 2.0 * d * (r1 + r2) - 3.0 * (r1 - r2) * (r1 - r2)) / (12.0 * d);
}

#define MAX_LEVELS 24

typedef struct level {
    double rmax;    /* largest radius in the level */
    double cell[3]; /* cell edge per axis */
    long ncell[3];  /* cells per axis on periodic axes */
    size_t *idx;    /* sphere indices sorted by key */
    uint64_t *key;
    size_t n;
} level;

typedef struct grid {
    const pack_spheres *s;
    level lv[MAX_LEVELS];
    int nlev;
    int *lev_of;
    double len[3];
} grid;

static uint64_t cell_key(long ix, long iy, long iz)
{
    /* 21 bits per axis, offset so that negative coordinates map uniquely. */
    const long off = 1L << 20;
    return ((uint64_t)(ix + off) & 0x1fffff) << 42 | ((uint64_t)(iy + off) & 0x1fffff) << 21 |
           ((uint64_t)(iz + off) & 0x1fffff);
}

static long wrap(long i, long n)
{
    i %= n;
    return i < 0 ? i + n : i;
}

static void cell_of(const grid *g, const level *L, double x, double y, double z, long c[3])
{
    const double p[3] = {x, y, z};
    for (int a = 0; a < 3; a++) {
        long i = (long)floor((p[a] - g->s->box_lo[a]) / L->cell[a]);
        c[a] = g->s->periodic[a] ? wrap(i, L->ncell[a]) : i;
    }
}

static const level *g_sort_level;
static int cmp_idx(const void *a, const void *b)
{
    uint64_t ka = g_sort_level->key[*(const size_t *)a], kb = g_sort_level->key[*(const size_t *)b];
    return ka < kb ? -1 : ka > kb;
}

static void grid_free(grid *g)
{
    for (int l = 0; l < g->nlev; l++) {
        core_free(g->lv[l].idx);
        core_free(g->lv[l].key);
    }
    core_free(g->lev_of);
}

static int grid_build(grid *g, const pack_spheres *s, double gap)
{
    memset(g, 0, sizeof *g);
    g->s = s;
    double rmax = 0;
    for (size_t i = 0; i < s->n; i++)
        if (s->r[i] > rmax)
            rmax = s->r[i];
    for (int a = 0; a < 3; a++)
        g->len[a] = s->box_hi[a] - s->box_lo[a];
    g->lev_of = core_malloc((s->n ? s->n : 1) * sizeof *g->lev_of);
    if (!g->lev_of)
        return CORE_ENOMEM;
    for (size_t i = 0; i < s->n; i++) {
        int l = dem_grid_level(rmax / s->r[i], MAX_LEVELS);
        g->lev_of[i] = l;
        if (l + 1 > g->nlev)
            g->nlev = l + 1;
        g->lv[l].n++;
        if (s->r[i] > g->lv[l].rmax)
            g->lv[l].rmax = s->r[i];
    }
    for (int l = 0; l < g->nlev; l++) {
        level *L = &g->lv[l];
        double c = 2.0 * (L->rmax > 0 ? L->rmax : rmax / ldexp(1.0, l)) + gap;
        for (int a = 0; a < 3; a++) {
            L->cell[a] = c;
            if (s->periodic[a]) {
                L->ncell[a] = (long)floor(g->len[a] / c);
                if (L->ncell[a] < 1)
                    L->ncell[a] = 1;
                L->cell[a] = g->len[a] / (double)L->ncell[a];
            }
        }
        L->idx = core_malloc((L->n ? L->n : 1) * sizeof *L->idx);
        L->key = core_malloc((s->n ? s->n : 1) * sizeof *L->key);
        if (!L->idx || !L->key)
            return CORE_ENOMEM;
        L->n = 0;
    }
    for (size_t i = 0; i < s->n; i++) {
        level *L = &g->lv[g->lev_of[i]];
        long c[3];
        cell_of(g, L, s->x[i], s->y[i], s->z[i], c);
        L->key[i] = cell_key(c[0], c[1], c[2]);
        L->idx[L->n++] = i;
    }
    for (int l = 0; l < g->nlev; l++) {
        g_sort_level = &g->lv[l];
        qsort(g->lv[l].idx, g->lv[l].n, sizeof *g->lv[l].idx, cmp_idx);
    }
    return CORE_OK;
}

/* First position in level L whose key is >= k. */
static size_t lower_bound(const level *L, uint64_t k)
{
    size_t lo = 0, hi = L->n;
    while (lo < hi) {
        size_t mid = (lo + hi) / 2;
        if (L->key[L->idx[mid]] < k)
            lo = mid + 1;
        else
            hi = mid;
    }
    return lo;
}

static double min_image(const grid *g, int a, double d)
{
    if (g->s->periodic[a]) {
        double L = g->len[a];
        d -= L * nearbyint(d / L);
    }
    return d;
}

int pack_pairs(const pack_spheres *s, double gap, pack_pair_fn fn, void *ctx, core_error *err)
{
    grid g;
    if (s->n == 0)
        return CORE_OK;
    if (!(gap >= 0))
        return core_error_set(err, CORE_EINVAL, "the pair gap must be >= 0, found %g", gap);
    if (grid_build(&g, s, gap)) {
        grid_free(&g);
        return core_error_set(err, CORE_ENOMEM, "out of memory for the pair grid");
    }
    for (size_t i = 0; i < s->n; i++) {
        int li = g.lev_of[i];
        for (int l = 0; l <= li; l++) {
            const level *L = &g.lv[l];
            if (L->n == 0)
                continue;
            double reach = s->r[i] + L->rmax + gap;
            long c0[3], span[3];
            for (int a = 0; a < 3; a++) {
                double p = a == 0 ? s->x[i] : a == 1 ? s->y[i] : s->z[i];
                c0[a] = (long)floor((p - reach - s->box_lo[a]) / L->cell[a]);
                long c1 = (long)floor((p + reach - s->box_lo[a]) / L->cell[a]);
                span[a] = c1 - c0[a] + 1;
                if (s->periodic[a] && span[a] > L->ncell[a])
                    span[a] = L->ncell[a]; /* each distinct cell once */
            }
            for (long dx = 0; dx < span[0]; dx++)
                for (long dy = 0; dy < span[1]; dy++)
                    for (long dz = 0; dz < span[2]; dz++) {
                        long c[3] = {c0[0] + dx, c0[1] + dy, c0[2] + dz};
                        for (int a = 0; a < 3; a++)
                            if (s->periodic[a])
                                c[a] = wrap(c[a], L->ncell[a]);
                        uint64_t k = cell_key(c[0], c[1], c[2]);
                        for (size_t p = lower_bound(L, k); p < L->n && L->key[L->idx[p]] == k;
                             p++) {
                            size_t j = L->idx[p];
                            if (l == li && j <= i)
                                continue; /* same level: each pair once */
                            double ddx = min_image(&g, 0, s->x[j] - s->x[i]);
                            double ddy = min_image(&g, 1, s->y[j] - s->y[i]);
                            double ddz = min_image(&g, 2, s->z[j] - s->z[i]);
                            double d = sqrt(ddx * ddx + ddy * ddy + ddz * ddz);
                            if (d < s->r[i] + s->r[j] + gap)
                                fn(ctx, i, j, d);
                        }
                    }
        }
    }
    grid_free(&g);
    return CORE_OK;
}

typedef struct overlap_acc {
    const pack_spheres *s;
    double volume;
    size_t pairs;
} overlap_acc;

static void add_overlap(void *ctx, size_t i, size_t j, double d)
{
    overlap_acc *a = ctx;
    double v = pack_lens_volume(a->s->r[i], a->s->r[j], d);
    if (v > 0) {
        a->volume += v;
        a->pairs++;
    }
}

int pack_porosity_compute(const pack_spheres *s, pack_porosity *out, core_error *err)
{
    memset(out, 0, sizeof *out);
    double vbox = 1.0;
    for (int a = 0; a < 3; a++)
        vbox *= s->box_hi[a] - s->box_lo[a];
    if (!(vbox > 0))
        return core_error_set(err, CORE_EINVAL, "the box has no volume");
    double vs = 0;
    for (size_t i = 0; i < s->n; i++) {
        if (!(s->r[i] > 0) || !isfinite(s->x[i] + s->y[i] + s->z[i]))
            return core_error_set(err, CORE_EINVAL, "sphere %zu has radius %g or a bad position", i,
                                  s->r[i]);
        vs += 4.0 / 3.0 * M_PI * s->r[i] * s->r[i] * s->r[i];
    }
    overlap_acc acc = {s, 0.0, 0};
    int rc = pack_pairs(s, 0.0, add_overlap, &acc, err);
    if (rc)
        return rc;
    out->apparent = 1.0 - vs / vbox;
    out->corrected = 1.0 - (vs - acc.volume) / vbox;
    out->overlap_volume = acc.volume;
    out->overlapping_pairs = acc.pairs;
    return CORE_OK;
}

typedef struct neigh_acc {
    const pack_spheres *s;
    double gap;
    int *contacts, *neighbours;
} neigh_acc;

static void add_neighbour(void *ctx, size_t i, size_t j, double d)
{
    neigh_acc *a = ctx;
    double surf = d - a->s->r[i] - a->s->r[j];
    if (a->neighbours) {
        a->neighbours[i]++;
        a->neighbours[j]++;
    }
    if (surf < 0 && a->contacts) {
        a->contacts[i]++;
        a->contacts[j]++;
    }
}

int pack_neighbours(const pack_spheres *s, double gap, int *contacts, int *neighbours,
                    core_error *err)
{
    if (contacts)
        memset(contacts, 0, s->n * sizeof *contacts);
    if (neighbours)
        memset(neighbours, 0, s->n * sizeof *neighbours);
    neigh_acc acc = {s, gap, contacts, neighbours};
    return pack_pairs(s, gap, add_neighbour, &acc, err);
}

/* ---- solid volume inside a coaxial cylinder ---------------------------------- */

/* Area of the intersection of two discs of radii a and c whose centres are d
 * apart (the lens of two circles, e.g. Weisstein, MathWorld "Circle-Circle
 * Intersection"). */
static double disc_overlap(double a, double c, double d)
{
    if (d >= a + c)
        return 0.0;
    double m = a < c ? a : c;
    if (d <= fabs(c - a))
        return M_PI * m * m;
    double ca = (d * d + a * a - c * c) / (2.0 * d * a),
           cc = (d * d + c * c - a * a) / (2.0 * d * c);
    ca = ca > 1 ? 1 : ca < -1 ? -1 : ca;
    cc = cc > 1 ? 1 : cc < -1 ? -1 : cc;
    double k = (-d + a + c) * (d + a - c) * (d - a + c) * (d + a + c);
    return a * a * acos(ca) + c * c * acos(cc) - 0.5 * sqrt(k > 0 ? k : 0);
}

/* Eight-point Gauss-Legendre nodes and weights on [-1, 1]. */
static const double gl_x[8] = {-0.9602898564975363, -0.7966664774136267, -0.5255324099163290,
                               -0.1834346424956498, 0.1834346424956498,  0.5255324099163290,
                               0.7966664774136267,  0.9602898564975363};
static const double gl_w[8] = {0.1012285362903763, 0.2223810344533745, 0.3137066458778873,
                               0.3626837833783620, 0.3626837833783620, 0.3137066458778873,
                               0.2223810344533745, 0.1012285362903763};

/* Volume of one sphere (radius r, centre at distance d from the axis, z0)
 * inside x^2 + y^2 < rc^2, zlo < z < zhi: the integral over z of the disc
 * overlap, in z = z0 + r sin(phi) (which takes the square root off the
 * sphere's poles), split where the cut circle's radius r cos(phi) passes
 * |rc - d| or rc + d (where the overlap changes form), four 8-point panels
 * a piece. */
static double sphere_in_cylinder(double r, double d, double z0, double rc, double zlo, double zhi)
{
    double z1 = z0 - r > zlo ? z0 - r : zlo, z2 = z0 + r < zhi ? z0 + r : zhi;
    if (!(z2 > z1))
        return 0.0;
    if (d + r <= rc) /* a slab of the sphere: pi (r^2 u - u^3 / 3) between the planes */
        return M_PI *
               (r * r * (z2 - z1) -
                ((z2 - z0) * (z2 - z0) * (z2 - z0) - (z1 - z0) * (z1 - z0) * (z1 - z0)) / 3.0);
    if (d - r >= rc)
        return 0.0;
    double p1 = asin(fmax(-1.0, fmin(1.0, (z1 - z0) / r)));
    double p2 = asin(fmax(-1.0, fmin(1.0, (z2 - z0) / r)));
    double cut[6];
    int nc = 0;
    cut[nc++] = p1;
    const double at[2] = {fabs(rc - d), rc + d};
    for (int b = 0; b < 2; b++)
        if (at[b] < r) {
            double ph = acos(at[b] / r); /* r cos(phi) = at[b] at phi = +-ph */
            if (-ph > p1 && -ph < p2)
                cut[nc++] = -ph;
            if (ph > p1 && ph < p2)
                cut[nc++] = ph;
        }
    cut[nc++] = p2;
    /* sort the few breakpoints */
    for (int i = 1; i < nc; i++)
        for (int k = i; k > 0 && cut[k] < cut[k - 1]; k--) {
            double t = cut[k];
            cut[k] = cut[k - 1];
            cut[k - 1] = t;
        }
    double v = 0.0;
    for (int i = 0; i + 1 < nc; i++) {
        double h = (cut[i + 1] - cut[i]) / 4.0;
        for (int q = 0; q < 4; q++) {
            double mid = cut[i] + (q + 0.5) * h;
            for (int g = 0; g < 8; g++) {
                double ph = mid + 0.5 * h * gl_x[g], cph = cos(ph);
                v += 0.5 * h * gl_w[g] * disc_overlap(r * cph, rc, d) * r * cph;
            }
        }
    }
    return v;
}

double pack_cylinder_solid_volume(const pack_spheres *s, double cx, double cy, double rc,
                                  double zlo, double zhi)
{
    double v = 0.0;
    for (size_t i = 0; i < s->n; i++) {
        double dx = s->x[i] - cx, dy = s->y[i] - cy;
        v += sphere_in_cylinder(s->r[i], sqrt(dx * dx + dy * dy), s->z[i], rc, zlo, zhi);
    }
    return v;
}
