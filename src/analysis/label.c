/*
 * label.c - binary images, their run-length encoding, and connected-component
 * labelling with per-component moments.
 *
 * The labeller works on runs (maximal horizontal stretches of solid pixels),
 * not pixels: runs of consecutive rows that touch (4-connectivity: share a
 * column; 8-connectivity: also diagonally) are merged with a union-find, and
 * each run adds its closed-form moment sums to its component.  The cost is
 * linear in the number of pixels for the encoding (eight pixels at a time
 * where a row is uniform) and linear in the number of runs for everything
 * else, which is what makes C_H of many sub-images cheap: the image is
 * encoded once and every sub-image only clips runs.
 *
 * The regionprops quantities follow MATLAB's regionprops.m
 * (ComputeEllipseParams): normalised second central moments plus 1/12, y axis
 * pointing up, orientation in degrees.
 */
#include "an_internal.h"

#include <limits.h>
#include <math.h>
#include <string.h>
#if defined(__SSE2__)
#include <emmintrin.h>
#endif

__extension__ typedef __int128 an_i128;

/* ---- images -------------------------------------------------------------- */

int an_image_create(an_image *img, int w, int h, core_error *err)
{
    img->w = img->h = 0;
    img->px = NULL;
    if (w < 0 || h < 0 || (h > 0 && (size_t)w > SIZE_MAX / (size_t)h) ||
        (size_t)w * (size_t)h > INT32_MAX)
        return core_error_set(err, CORE_ERANGE, "image size %d x %d is not supported", w, h);
    img->px = core_calloc((size_t)w * (size_t)h + 1, 1);
    if (!img->px)
        return core_error_set(err, CORE_ENOMEM, "no memory for a %d x %d image", w, h);
    img->w = w;
    img->h = h;
    return CORE_OK;
}

void an_image_destroy(an_image *img)
{
    if (!img)
        return;
    core_free(img->px);
    img->px = NULL;
    img->w = img->h = 0;
}

double an_image_solid_fraction(const an_image *img)
{
    size_t n = (size_t)img->w * (size_t)img->h, solid = 0;
    if (n == 0)
        return 0.0;
    for (size_t i = 0; i < n; i++)
        solid += img->px[i] != 0;
    return (double)solid / (double)n;
}

/* ---- run-length encoding ---------------------------------------------------- */

void an_runs_free(an_runs *runs)
{
    core_free(runs->row_start);
    core_free(runs->s);
    core_free(runs->e);
    memset(runs, 0, sizeof *runs);
}

static int runs_push(an_runs *runs, int32_t s, int32_t e, core_error *err)
{
    if (runs->n == runs->cap) {
        size_t cap = runs->cap, cap2 = runs->cap;
        if (core_grow((void **)&runs->s, &cap, runs->n + 1, sizeof *runs->s) ||
            core_grow((void **)&runs->e, &cap2, runs->n + 1, sizeof *runs->e))
            return core_error_set(err, CORE_ENOMEM, "no memory for the runs of an image");
        runs->cap = cap < cap2 ? cap : cap2;
    }
    runs->s[runs->n] = s;
    runs->e[runs->n] = e;
    runs->n++;
    return CORE_OK;
}

#define ONES8 0x0101010101010101ull
#define HIGH8 0x8080808080808080ull

/* Index of the first pixel >= x of row p (length w) whose "solidness" is
 * want (0 or 1); w when there is none.  Eight pixels at a time: the lowest
 * nonzero byte of v, or of the zero-byte mask of v, is found with ctz
 * (little-endian byte order). */
static int scan_row(const uint8_t *p, int x, int w, int want)
{
#if defined(__SSE2__)
    /* sixteen pixels at a time: bit k of mask = pixel k is a pore */
    const __m128i zero = _mm_setzero_si128();
    while (x + 16 <= w) {
        __m128i v = _mm_loadu_si128((const __m128i *)(const void *)(p + x));
        unsigned m = (unsigned)_mm_movemask_epi8(_mm_cmpeq_epi8(v, zero));
        if (want)
            m = ~m & 0xffffu;
        if (m)
            return x + __builtin_ctz(m);
        x += 16;
    }
#endif
#if defined(__BYTE_ORDER__) && __BYTE_ORDER__ == __ORDER_LITTLE_ENDIAN__
    while (x + 8 <= w) {
        uint64_t v, m;
        memcpy(&v, p + x, 8);
        m = want ? v : ((v - ONES8) & ~v & HIGH8);
        if (m)
            return x + (__builtin_ctzll(m) >> 3);
        x += 8;
    }
#endif
    while (x < w && (p[x] != 0) != want)
        x++;
    return x;
}

/* The failures below return their code itself rather than core_error_set's
 * result (the same value), here and in the labeller: the static analyzer does
 * not see into error.c and would otherwise follow a failed allocation, as if
 * it had succeeded, into the loops that use the arrays. */
int an_runs_build(const an_image *img, an_runs *runs, core_error *err)
{
    /* an_image_create's sizes (w, h >= 0, w h <= INT32_MAX), and h + 1 must
     * not overflow below. */
    if (img->w < 0 || img->h < 0 || img->h == INT_MAX) {
        core_error_set(err, CORE_ERANGE, "image size %d x %d is not supported", img->w, img->h);
        return CORE_ERANGE;
    }
    runs->w = img->w;
    runs->h = img->h;
    runs->n = 0;
    if (img->h + 1 > runs->row_cap) {
        int32_t *rs = core_realloc(runs->row_start, ((size_t)img->h + 1) * sizeof *rs);
        if (!rs) {
            core_error_set(err, CORE_ENOMEM, "no memory for the runs of an image");
            return CORE_ENOMEM;
        }
        runs->row_start = rs;
        runs->row_cap = img->h + 1;
    }
    if (runs->cap < (size_t)img->h * 4 + 16) {
        size_t cap = (size_t)img->h * 4 + 16;
        int32_t *a = core_realloc(runs->s, cap * sizeof *a);
        if (a)
            runs->s = a;
        int32_t *b = a ? core_realloc(runs->e, cap * sizeof *b) : NULL;
        if (b)
            runs->e = b;
        if (!a || !b) {
            core_error_set(err, CORE_ENOMEM, "no memory for the runs of an image");
            return CORE_ENOMEM;
        }
        runs->cap = cap;
    }
    for (int y = 0; y < img->h; y++) {
        const uint8_t *p = img->px + (size_t)y * (size_t)img->w;
        runs->row_start[y] = (int32_t)runs->n;
        int x = 0;
        for (;;) {
            x = scan_row(p, x, img->w, 1);
            if (x >= img->w)
                break;
            int e = scan_row(p, x, img->w, 0);
            if (runs_push(runs, x, e, err))
                return CORE_ENOMEM;
            x = e;
        }
    }
    runs->row_start[img->h] = (int32_t)runs->n;
    return CORE_OK;
}

/* ---- the labeller ------------------------------------------------------------- */

void an_regions_init(an_regions *rs)
{
    memset(rs, 0, sizeof *rs);
}

void an_regions_free(an_regions *rs)
{
    core_free(rs->r);
    memset(rs, 0, sizeof *rs);
}

void an_labeller_init(an_labeller *lb)
{
    memset(lb, 0, sizeof *lb);
}

void an_labeller_free(an_labeller *lb)
{
    core_free(lb->s);
    core_free(lb->e);
    core_free(lb->parent);
    core_free(lb->lab);
    core_free(lb->wrow);
    core_free(lb->acc);
    core_free(lb->p1);
    core_free(lb->p2);
    memset(lb, 0, sizeof *lb);
}

static int labeller_reserve(an_labeller *lb, size_t nruns, int h, core_error *err)
{
    if (nruns > lb->cap) {
        size_t cap = nruns + nruns / 2 + 16;
        int32_t **arr[] = {&lb->s, &lb->e, &lb->parent, &lb->lab};
        for (size_t i = 0; i < sizeof arr / sizeof *arr; i++) {
            int32_t *p = core_realloc(*arr[i], cap * sizeof(int32_t));
            if (!p) {
                core_error_set(err, CORE_ENOMEM, "no memory for labelling");
                return CORE_ENOMEM;
            }
            *arr[i] = p;
        }
        lb->cap = cap;
    }
    if (h + 1 > lb->wrow_cap) {
        int32_t *p = core_realloc(lb->wrow, ((size_t)h + 1) * sizeof(int32_t));
        if (!p) {
            core_error_set(err, CORE_ENOMEM, "no memory for labelling");
            return CORE_ENOMEM;
        }
        lb->wrow = p;
        lb->wrow_cap = h + 1;
    }
    return CORE_OK;
}

/* Merge the sets of a and b; 1 if they were distinct. */
static inline int uf_union(int32_t *parent, int32_t a, int32_t b)
{
    a = uf_find(parent, a);
    b = uf_find(parent, b);
    if (a < b)
        parent[b] = a;
    else if (b < a)
        parent[a] = b;
    return a != b;
}

/* First run of row y (of the image) ending after column x0. */
static int32_t first_run_after(const an_runs *runs, int y, int x0)
{
    int32_t lo = runs->row_start[y], hi = runs->row_start[y + 1];
    while (lo < hi) {
        int32_t mid = lo + (hi - lo) / 2;
        if (runs->e[mid] <= x0)
            lo = mid + 1;
        else
            hi = mid;
    }
    return lo;
}

/* Prefix sums of x and x^2 (x = 1..w) so that a run's sums need no division. */
static int labeller_prefix(an_labeller *lb, int w, core_error *err)
{
    if (w <= lb->pcap)
        return CORE_OK;
    int64_t *p1 = core_realloc(lb->p1, ((size_t)w + 1) * sizeof *p1);
    if (!p1) {
        core_error_set(err, CORE_ENOMEM, "no memory for labelling");
        return CORE_ENOMEM;
    }
    lb->p1 = p1;
    int64_t *p2 = core_realloc(lb->p2, ((size_t)w + 1) * sizeof *p2);
    if (!p2) {
        core_error_set(err, CORE_ENOMEM, "no memory for labelling");
        return CORE_ENOMEM;
    }
    lb->p2 = p2;
    p1[0] = p2[0] = 0;
    for (int64_t x = 1; x <= w; x++) {
        p1[x] = p1[x - 1] + x;
        p2[x] = p2[x - 1] + x * x;
    }
    lb->pcap = w;
    return CORE_OK;
}

int an_label_window(const an_runs *runs, int x0, int y0, int w, int h, int conn, an_labeller *lb,
                    an_regions *out, core_error *err)
{
    out->n = 0;
    if (w <= 0 || h <= 0)
        return CORE_OK;
    if (conn != 4 && conn != 8) {
        core_error_set(err, CORE_EINVAL, "connectivity must be 4 or 8, not %d", conn);
        return CORE_EINVAL;
    }
    const int x1 = x0 + w, touch = conn == 8 ? 1 : 0;
    size_t need = (size_t)(runs->row_start[y0 + h] - runs->row_start[y0]);
    int rc = labeller_reserve(lb, need, h, err);
    if (rc || (rc = labeller_prefix(lb, w, err)))
        return rc;
    int32_t nr = 0, merges = 0;
    int32_t *S = lb->s, *E = lb->e, *P = lb->parent;
    for (int yy = 0; yy < h; yy++) {
        int y = y0 + yy;
        lb->wrow[yy] = nr;
        int32_t k = first_run_after(runs, y, x0), kend = runs->row_start[y + 1];
        for (; k < kend && runs->s[k] < x1; k++) {
            int32_t s = runs->s[k] < x0 ? x0 : runs->s[k];
            int32_t e = runs->e[k] > x1 ? x1 : runs->e[k];
            S[nr] = s - x0;
            E[nr] = e - x0;
            P[nr] = nr;
            nr++;
        }
        if (yy == 0)
            continue;
        int32_t i = lb->wrow[yy - 1], iend = lb->wrow[yy], j = lb->wrow[yy], jend = nr;
        while (i < iend && j < jend) {
            if (S[i] < E[j] + touch && S[j] < E[i] + touch)
                merges += uf_union(P, i, j);
            if (E[i] < E[j])
                i++;
            else
                j++;
        }
    }
    lb->wrow[h] = nr;
    /* One pass in raster order: compact labels (a root is never after its
     * runs, union keeps the smaller index) and integer moment sums. */
    const size_t ncomp = (size_t)(nr - merges);
    if (ncomp * 6 > lb->acc_cap) {
        size_t cap = lb->acc_cap;
        if (core_grow((void **)&lb->acc, &cap, ncomp * 6, sizeof *lb->acc))
            return core_error_set(err, CORE_ENOMEM, "no memory for region moments");
        lb->acc_cap = cap;
    }
    if (ncomp > out->cap) {
        size_t cap = out->cap;
        if (core_grow((void **)&out->r, &cap, ncomp, sizeof *out->r))
            return core_error_set(err, CORE_ENOMEM, "no memory for %zu regions", ncomp);
        out->cap = cap;
    }
    int64_t *acc = lb->acc;
    const int64_t *p1 = lb->p1, *p2 = lb->p2;
    const int area_only = lb->area_only;
    size_t nreg = 0;
    for (int yy = 0; yy < h; yy++) {
        const int64_t yv = yy + 1;
        for (int32_t i = lb->wrow[yy]; i < lb->wrow[yy + 1]; i++) {
            int32_t r = uf_find(P, i), l;
            int64_t *a;
            if (r == i) {
                l = (int32_t)nreg++;
                a = acc + 6 * (size_t)l;
                memset(a, 0, 6 * sizeof *a);
                out->r[l].first = (int32_t)((int64_t)yy * w + S[i]);
            } else {
                l = lb->lab[r];
                a = acc + 6 * (size_t)l;
            }
            lb->lab[i] = l;
            /* columns S+1 .. E (1-based) */
            int64_t n = E[i] - S[i];
            a[0] += n;
            if (area_only)
                continue;
            int64_t sx = p1[E[i]] - p1[S[i]];
            a[1] += sx;
            a[2] += n * yv;
            a[3] += p2[E[i]] - p2[S[i]];
            a[4] += n * yv * yv;
            a[5] += yv * sx;
        }
    }
    for (size_t l = 0; l < nreg; l++) {
        const int64_t *a = acc + 6 * l;
        an_region *r = &out->r[l];
        double A = (double)a[0], A2 = A * A;
        r->area = A;
        if (area_only) {
            r->cx = r->cy = r->mxx = r->myy = r->mxy = 0.0;
            continue;
        }
        r->cx = (double)a[1] / A;
        r->cy = (double)a[2] / A;
        /* exact integer central moments: (A Sxx - Sx^2) / A^2 */
        r->mxx = (double)((an_i128)a[0] * a[3] - (an_i128)a[1] * a[1]) / A2;
        r->myy = (double)((an_i128)a[0] * a[4] - (an_i128)a[2] * a[2]) / A2;
        r->mxy = (double)((an_i128)a[0] * a[5] - (an_i128)a[1] * a[2]) / A2;
    }
    out->n = nreg;
    return CORE_OK;
}

int an_label(const an_image *img, int conn, int32_t *labels, an_regions *out, core_error *err)
{
    an_runs runs;
    an_labeller lb;
    an_labeller_init(&lb);
    memset(&runs, 0, sizeof runs);
    out->n = 0;
    int rc = an_runs_build(img, &runs, err);
    if (rc)
        goto out;
    if ((rc = an_label_window(&runs, 0, 0, img->w, img->h, conn, &lb, out, err)))
        goto out;
    /* An empty image (w or h 0: an_label_window labels nothing and leaves
     * lb.wrow unset) has no pixels to label. */
    if (labels && img->w > 0 && img->h > 0) {
        memset(labels, 0, (size_t)img->w * (size_t)img->h * sizeof *labels);
        for (int y = 0; y < img->h; y++)
            for (int32_t i = lb.wrow[y]; i < lb.wrow[y + 1]; i++)
                for (int32_t x = lb.s[i]; x < lb.e[i]; x++)
                    labels[(size_t)y * (size_t)img->w + (size_t)x] = lb.lab[i] + 1;
    }
out:
    an_labeller_free(&lb);
    an_runs_free(&runs);
    return rc;
}

/* ---- regionprops ------------------------------------------------------------- */

double an_region_equiv_diameter(const an_region *r)
{
    return sqrt(4.0 * r->area / M_PI);
}

/* MATLAB's normalised moments: + 1/12, y up (so the xy moment flips sign). */
static void ellipse_moments(const an_region *r, double *uxx, double *uyy, double *uxy,
                            double *common)
{
    *uxx = r->mxx + 1.0 / 12.0;
    *uyy = r->myy + 1.0 / 12.0;
    *uxy = -r->mxy;
    *common = sqrt((*uxx - *uyy) * (*uxx - *uyy) + 4.0 * *uxy * *uxy);
}

void an_region_axes(const an_region *r, double *major, double *minor)
{
    double uxx, uyy, uxy, common;
    ellipse_moments(r, &uxx, &uyy, &uxy, &common);
    *major = 2.0 * sqrt(2.0) * sqrt(uxx + uyy + common);
    double m = uxx + uyy - common;
    *minor = 2.0 * sqrt(2.0) * sqrt(m > 0 ? m : 0.0);
}

double an_region_eccentricity(const an_region *r)
{
    double major, minor;
    an_region_axes(r, &major, &minor);
    double d = (major / 2) * (major / 2) - (minor / 2) * (minor / 2);
    return 2.0 * sqrt(d > 0 ? d : 0.0) / major;
}

double an_region_orientation(const an_region *r)
{
    double uxx, uyy, uxy, common, num, den;
    ellipse_moments(r, &uxx, &uyy, &uxy, &common);
    if (uyy > uxx) {
        num = uyy - uxx + common;
        den = 2.0 * uxy;
    } else {
        num = 2.0 * uxy;
        den = uxx - uyy + common;
    }
    if (num == 0.0 && den == 0.0)
        return 0.0;
    return (180.0 / M_PI) * atan(num / den);
}
