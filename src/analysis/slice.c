/*
 * slice.c - section images of a sphere packing (thesis section 5.2.2,
 * appendix C.1): the voxel layers of a grid perpendicular to x, y or z.
 *
 * A pixel is solid when its centre lies in (or on) a sphere; with
 * supersampling s, when at least half of its s x s sample points do.  The
 * spheres are indexed once per layer (compressed lists of the sphere images
 * that reach the layer's plane), so rendering a layer touches only the
 * spheres it cuts and fills whole pixel runs with memset.  Periodic
 * directions contribute the periodic images of spheres that cross the box.
 */
#include "an_internal.h"

#include <math.h>
#include <string.h>

typedef struct an_inst {
    double u, v, a, r; /* image column axis, row axis, section axis; radius */
} an_inst;

struct an_slicer {
    const an_packing *p;
    an_grid g;
    an_slice_options opt;
    int ax, au, av; /* section axis, column axis, row axis */
    int nk, w, h;
    an_inst *inst;
    size_t ninst;
    int32_t *start; /* nk + 1 */
    int32_t *list;
    uint8_t *fine; /* supersampling buffer */
};

static void axes_of(int axis, int *au, int *av)
{
    /* z: columns x, rows y; x: columns y, rows z; y: columns x, rows z */
    *au = axis == 0 ? 1 : 0;
    *av = axis == 2 ? 1 : 2;
}

void an_slicer_destroy(an_slicer *s)
{
    if (!s)
        return;
    core_free(s->inst);
    core_free(s->start);
    core_free(s->list);
    core_free(s->fine);
    core_free(s);
}

/* Layer range [k0, k1] whose centre planes the sphere image reaches. */
static void layer_range(const an_slicer *s, const an_inst *in, int *k0, int *k1)
{
    double lo = s->g.lo[s->ax], h = s->g.h;
    *k0 = (int)ceil((in->a - in->r - lo) / h - 0.5);
    *k1 = (int)floor((in->a + in->r - lo) / h - 0.5);
    if (*k0 < 0)
        *k0 = 0;
    if (*k1 > s->nk - 1)
        *k1 = s->nk - 1;
}

int an_slicer_create(const an_packing *p, const an_grid *g, const an_slice_options *opt,
                     an_slicer **out, core_error *err)
{
    static const an_slice_options defaults = AN_SLICE_OPTIONS_INIT;
    if (!opt)
        opt = &defaults;
    *out = NULL;
    if (opt->axis < 0 || opt->axis > 2)
        return core_error_set(err, CORE_EINVAL, "section axis must be 0, 1 or 2 (x, y, z)");
    if (opt->supersample < 1 || opt->supersample > 16)
        return core_error_set(err, CORE_EINVAL, "supersampling must be 1..16, not %d",
                              opt->supersample);
    an_slicer *s = core_calloc(1, sizeof *s);
    if (!s)
        return core_error_set(err, CORE_ENOMEM, "no memory for a slicer");
    s->p = p;
    s->g = *g;
    s->opt = *opt;
    s->ax = opt->axis;
    axes_of(s->ax, &s->au, &s->av);
    s->nk = g->n[s->ax];
    s->w = g->n[s->au];
    s->h = g->n[s->av];
    double L[3], glo[3], ghi[3];
    for (int a = 0; a < 3; a++) {
        L[a] = p->hi[a] - p->lo[a];
        glo[a] = g->lo[a];
        ghi[a] = g->lo[a] + g->n[a] * g->h;
    }
    /* every sphere image (periodic shifts -L, 0, +L) that reaches the grid */
    size_t cap = 0;
    int rc = CORE_OK;
    for (size_t i = 0; i < p->n; i++) {
        if (opt->fractions && !(opt->fractions >> p->fraction[i] & 1))
            continue;
        const double c[3] = {p->x[i], p->y[i], p->z[i]};
        for (int sx = -1; sx <= 1; sx++)
            for (int sy = -1; sy <= 1; sy++)
                for (int sz = -1; sz <= 1; sz++) {
                    const int sh[3] = {sx, sy, sz};
                    double q[3];
                    int skip = 0;
                    for (int a = 0; a < 3 && !skip; a++) {
                        if (sh[a] && !p->periodic[a])
                            skip = 1;
                        q[a] = c[a] + sh[a] * L[a];
                        if (q[a] + p->r[i] < glo[a] || q[a] - p->r[i] > ghi[a])
                            skip = 1;
                    }
                    if (skip)
                        continue;
                    if (s->ninst == cap &&
                        core_grow((void **)&s->inst, &cap, s->ninst + 1, sizeof *s->inst)) {
                        rc = core_error_set(err, CORE_ENOMEM, "no memory for sphere images");
                        goto fail;
                    }
                    s->inst[s->ninst++] = (an_inst){q[s->au], q[s->av], q[s->ax], p->r[i]};
                }
    }
    s->start = core_calloc((size_t)s->nk + 1, sizeof *s->start);
    if (!s->start) {
        rc = core_error_set(err, CORE_ENOMEM, "no memory for the layer index");
        goto fail;
    }
    size_t total = 0;
    for (size_t i = 0; i < s->ninst; i++) {
        int k0, k1;
        layer_range(s, &s->inst[i], &k0, &k1);
        for (int k = k0; k <= k1; k++)
            s->start[k + 1]++;
        if (k1 >= k0)
            total += (size_t)(k1 - k0 + 1);
    }
    if (total > INT32_MAX) {
        rc = core_error_set(err, CORE_ERANGE, "too many sphere-layer crossings (%zu)", total);
        goto fail;
    }
    for (int k = 0; k < s->nk; k++)
        s->start[k + 1] += s->start[k];
    s->list = core_malloc((total + 1) * sizeof *s->list);
    int32_t *fill = core_malloc(((size_t)s->nk + 1) * sizeof *fill);
    if (!s->list || !fill) {
        core_free(fill);
        rc = core_error_set(err, CORE_ENOMEM, "no memory for the layer index");
        goto fail;
    }
    memcpy(fill, s->start, (size_t)s->nk * sizeof *fill);
    for (size_t i = 0; i < s->ninst; i++) {
        int k0, k1;
        layer_range(s, &s->inst[i], &k0, &k1);
        for (int k = k0; k <= k1; k++)
            s->list[fill[k]++] = (int32_t)i;
    }
    core_free(fill);
    if (opt->supersample > 1) {
        size_t n = (size_t)s->w * s->h * (size_t)opt->supersample * (size_t)opt->supersample;
        s->fine = core_malloc(n + 1);
        if (!s->fine) {
            rc = core_error_set(err, CORE_ENOMEM, "no memory for supersampling");
            goto fail;
        }
    }
    *out = s;
    return CORE_OK;
fail:
    an_slicer_destroy(s);
    return rc;
}

int an_slicer_count(const an_slicer *s)
{
    return s->nk;
}

void an_slicer_size(const an_slicer *s, int *w, int *h)
{
    *w = s->w;
    *h = s->h;
}

/* Fill the disk of every listed sphere image cut by the plane at c into a
 * W x H buffer whose pixel (i, j) has its centre at (u0 + (i + 0.5) hs,
 * v0 + (j + 0.5) hs). */
static void fill_disks(const an_slicer *s, const int32_t *ids, size_t n, int all, double c,
                       uint8_t *buf, int32_t *lab, int W, int H, double hs)
{
    const double u0 = s->g.lo[s->au], v0 = s->g.lo[s->av];
    for (size_t t = 0; t < n; t++) {
        const size_t id = all ? t : (size_t)ids[t];
        const an_inst *in = &s->inst[id];
        double da = c - in->a, rc2 = in->r * in->r - da * da;
        if (rc2 < 0)
            continue;
        double rc = sqrt(rc2);
        int j0 = (int)ceil((in->v - rc - v0) / hs - 0.5),
            j1 = (int)floor((in->v + rc - v0) / hs - 0.5);
        if (j0 < 0)
            j0 = 0;
        if (j1 > H - 1)
            j1 = H - 1;
        for (int j = j0; j <= j1; j++) {
            double dv = v0 + (j + 0.5) * hs - in->v, hw2 = rc2 - dv * dv;
            if (hw2 < 0)
                continue;
            double hw = sqrt(hw2);
            int i0 = (int)ceil((in->u - hw - u0) / hs - 0.5),
                i1 = (int)floor((in->u + hw - u0) / hs - 0.5);
            if (i0 < 0)
                i0 = 0;
            if (i1 > W - 1)
                i1 = W - 1;
            if (i1 < i0)
                continue;
            memset(buf + (size_t)j * (size_t)W + (size_t)i0, 1, (size_t)i1 - (size_t)i0 + 1);
            /* labels: the sphere image listed first keeps a shared pixel */
            for (int i = i0; lab && i <= i1; i++)
                if (!lab[(size_t)j * (size_t)W + (size_t)i])
                    lab[(size_t)j * (size_t)W + (size_t)i] = (int32_t)id + 1;
        }
    }
}

/* Render into img (binary) or, when cov is not NULL, into the coverage
 * image cov (0..255 = share of the s x s samples that are solid). */
static int render(an_slicer *s, const int32_t *ids, size_t n, int all, double c, an_image *img,
                  uint8_t *cov, core_error *err)
{
    if (!cov && !img)
        return core_error_set(err, CORE_EINVAL, "no section image to render into");
    if (!cov && (img->w != s->w || img->h != s->h))
        return core_error_set(err, CORE_EINVAL, "the section image must be %d x %d, not %d x %d",
                              s->w, s->h, img->w, img->h);
    const int ss = s->opt.supersample;
    if (ss == 1) {
        uint8_t *out = cov ? cov : img->px;
        memset(out, 0, (size_t)s->w * (size_t)s->h);
        fill_disks(s, ids, n, all, c, out, NULL, s->w, s->h, s->g.h);
        if (cov)
            for (size_t i = 0; i < (size_t)s->w * (size_t)s->h; i++)
                cov[i] = cov[i] ? 255 : 0;
        return CORE_OK;
    }
    const int W = s->w * ss, H = s->h * ss, half = (ss * ss + 1) / 2;
    memset(s->fine, 0, (size_t)W * (size_t)H);
    fill_disks(s, ids, n, all, c, s->fine, NULL, W, H, s->g.h / ss);
    for (int j = 0; j < s->h; j++)
        for (int i = 0; i < s->w; i++) {
            int cnt = 0;
            for (int b = 0; b < ss; b++) {
                const uint8_t *q = s->fine + (size_t)(j * ss + b) * (size_t)W + (size_t)i * ss;
                for (int a = 0; a < ss; a++)
                    cnt += q[a];
            }
            size_t o = (size_t)j * (size_t)s->w + (size_t)i;
            if (cov)
                cov[o] = (uint8_t)((255 * cnt + ss * ss / 2) / (ss * ss));
            else
                img->px[o] = cnt >= half;
        }
    return CORE_OK;
}

int an_slicer_render(an_slicer *s, int k, an_image *img, core_error *err)
{
    if (k < 0 || k >= s->nk)
        return core_error_set(err, CORE_ERANGE, "layer %d is outside 0..%d", k, s->nk - 1);
    double c = s->g.lo[s->ax] + (k + 0.5) * s->g.h;
    return render(s, s->list + s->start[k], (size_t)(s->start[k + 1] - s->start[k]), 0, c, img,
                  NULL, err);
}

int an_slicer_render_at(an_slicer *s, double c, an_image *img, core_error *err)
{
    return render(s, NULL, s->ninst, 1, c, img, NULL, err);
}

int an_slicer_render_coverage(an_slicer *s, int k, uint8_t *cov, core_error *err)
{
    if (k < 0 || k >= s->nk)
        return core_error_set(err, CORE_ERANGE, "layer %d is outside 0..%d", k, s->nk - 1);
    double c = s->g.lo[s->ax] + (k + 0.5) * s->g.h;
    return render(s, s->list + s->start[k], (size_t)(s->start[k + 1] - s->start[k]), 0, c, NULL,
                  cov, err);
}

int an_slicer_layers(const an_slicer *s, double spacing, int *k, int cap, int *count)
{
    if (!(spacing > 0))
        spacing = 0.5 * an_packing_dmax(s->p);
    int step = (int)floor(spacing / s->g.h + 0.5);
    if (step < 1)
        step = 1;
    int n = 0;
    for (int kk = step / 2; kk < s->nk; kk += step) {
        if (n < cap)
            k[n] = kk;
        n++;
    }
    *count = n;
    return n <= cap ? CORE_OK : CORE_ERANGE;
}

size_t an_slicer_images(const an_slicer *s)
{
    return s->ninst;
}

int an_slicer_voxelize(an_slicer *s, an_volume *v, int32_t *labels, core_error *err)
{
    if (s->ax != 2 || s->opt.supersample != 1)
        return core_error_set(err, CORE_EINVAL,
                              "a voxel volume is rendered from sections perpendicular to z "
                              "without supersampling");
    if (v->nx != s->w || v->ny != s->h || v->nz != s->nk)
        return core_error_set(err, CORE_EINVAL,
                              "the voxel volume must be %d x %d x %d, not %d x "
                              "%d x %d",
                              s->w, s->h, s->nk, v->nx, v->ny, v->nz);
    if (s->ninst >= INT32_MAX)
        return core_error_set(err, CORE_ERANGE, "too many sphere images (%zu) to label", s->ninst);
    const size_t layer = (size_t)s->w * (size_t)s->h;
    for (int k = 0; k < s->nk; k++) {
        uint8_t *out = v->vx + (size_t)k * layer;
        int32_t *lab = labels ? labels + (size_t)k * layer : NULL;
        double c = s->g.lo[2] + (k + 0.5) * s->g.h;
        memset(out, 0, layer);
        if (lab)
            memset(lab, 0, layer * sizeof *lab);
        fill_disks(s, s->list + s->start[k], (size_t)(s->start[k + 1] - s->start[k]), 0, c, out,
                   lab, s->w, s->h, s->g.h);
    }
    return CORE_OK;
}
