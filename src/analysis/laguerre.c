/*
 * laguerre.c - radical (Laguerre, power) tessellation of a sphere packing:
 * per sphere the cell of points whose power |x - c_i|^2 - r_i^2 is smallest,
 * its volume, and the cell porosity 1 - V_sphere / V_cell (thesis section
 * 5.5 compares the COV of these with C_H; Voro++'s -r mode computes the same
 * cells and is the test's reference).
 *
 * Each cell starts as the box (walls; along a periodic axis the slab of
 * width L centred on the sphere, which the sphere's own periodic images
 * bound) and is clipped by the radical plane of each neighbour j,
 *   2 x . (c_j - c_i) = |c_j|^2 - |c_i|^2 - r_j^2 + r_i^2,
 * nearest plane first.  Neighbours come from a cell grid; a neighbour at
 * centre distance D has its plane at (D^2 + r_i^2 - r_j^2) / 2D >=
 * (D^2 - r_max^2) / 2D from c_i, so once every neighbour within
 * R + sqrt(R^2 + r_max^2) has cut (R = farthest vertex) no other can: the
 * search radius is doubled until that holds.  Cells are convex polyhedra
 * kept as lists of polygons; clipping is Sutherland-Hodgman per face plus
 * the new face from the cut points ordered by angle.
 */
#include "an_internal.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#define MAXV 128 /* vertices per face */
#define MAXF 512 /* faces per cell (a coarse grain among fines has hundreds) */

typedef struct face {
    int n;
    double v[MAXV][3];
} face;

typedef struct poly {
    int nf;
    face f[MAXF];
} poly;

static void poly_box(poly *P, const double lo[3], const double hi[3])
{
    static const int q[6][4][3] = {
        {{0, 0, 0}, {0, 1, 0}, {0, 1, 1}, {0, 0, 1}}, {{1, 0, 0}, {1, 0, 1}, {1, 1, 1}, {1, 1, 0}},
        {{0, 0, 0}, {0, 0, 1}, {1, 0, 1}, {1, 0, 0}}, {{0, 1, 0}, {1, 1, 0}, {1, 1, 1}, {0, 1, 1}},
        {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}}, {{0, 0, 1}, {0, 1, 1}, {1, 1, 1}, {1, 0, 1}}};
    P->nf = 6;
    for (int f = 0; f < 6; f++) {
        P->f[f].n = 4;
        for (int k = 0; k < 4; k++)
            for (int a = 0; a < 3; a++)
                P->f[f].v[k][a] = q[f][k][a] ? hi[a] : lo[a];
    }
}

static double dot3(const double a[3], const double b[3])
{
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}

/* Clip P to n.x <= c.  eps: distances below it count as on the plane.
 * Returns 0, or -1 if a fixed capacity overflowed. */
static int poly_clip(poly *P, const double n[3], double c, double eps)
{
    double cut[2 * MAXF][3];
    int ncut = 0, out = 0;
    /* quick reject: nothing beyond the plane */
    for (int f = 0; f < P->nf && !out; f++)
        for (int k = 0; k < P->f[f].n; k++)
            if (dot3(n, P->f[f].v[k]) - c > eps) {
                out = 1;
                break;
            }
    if (!out)
        return 0;
    int nf = 0;
    face G;
    for (int f = 0; f < P->nf; f++) {
        face *F = &P->f[f];
        int all_in = 1;
        for (int k = 0; k < F->n && all_in; k++)
            all_in = dot3(n, F->v[k]) - c < -eps;
        if (all_in) { /* untouched: keep it (moved down over dropped faces) */
            if (nf != f) {
                P->f[nf].n = F->n;
                memcpy(P->f[nf].v, F->v, (size_t)F->n * sizeof F->v[0]);
            }
            nf++;
            continue;
        }
        G.n = 0;
        for (int k = 0; k < F->n; k++) {
            const double *a = F->v[k], *b = F->v[(k + 1) % F->n];
            double da = dot3(n, a) - c, db = dot3(n, b) - c;
            int ina = da <= eps, inb = db <= eps;
            if (ina) {
                if (G.n >= MAXV)
                    return -1;
                memcpy(G.v[G.n++], a, sizeof G.v[0]);
                if (fabs(da) <= eps && ncut < 2 * MAXF)
                    memcpy(cut[ncut++], a, sizeof cut[0]);
            }
            if (ina != inb && fabs(da) > eps && fabs(db) > eps) {
                double t = da / (da - db), p[3];
                for (int i = 0; i < 3; i++)
                    p[i] = a[i] + t * (b[i] - a[i]);
                if (G.n >= MAXV)
                    return -1;
                memcpy(G.v[G.n++], p, sizeof p);
                if (ncut < 2 * MAXF)
                    memcpy(cut[ncut++], p, sizeof p);
            }
        }
        if (G.n >= 3) {
            P->f[nf].n = G.n;
            memcpy(P->f[nf].v, G.v, (size_t)G.n * sizeof G.v[0]);
            nf++;
        }
    }
    /* the new face: unique cut points, ordered by angle around their mean */
    double u[MAXV][3];
    int nu = 0;
    for (int i = 0; i < ncut; i++) {
        int dup = 0;
        for (int k = 0; k < nu && !dup; k++) {
            double dx = cut[i][0] - u[k][0], dy = cut[i][1] - u[k][1], dz = cut[i][2] - u[k][2];
            dup = dx * dx + dy * dy + dz * dz <= 100 * eps * eps;
        }
        if (!dup) {
            if (nu >= MAXV)
                return -1;
            memcpy(u[nu++], cut[i], sizeof u[0]);
        }
    }
    if (nu >= 3) {
        if (nf >= MAXF)
            return -1;
        double m[3] = {0, 0, 0}, e1[3], e2[3], ang[MAXV];
        for (int k = 0; k < nu; k++)
            for (int i = 0; i < 3; i++)
                m[i] += u[k][i] / nu;
        /* in-plane basis */
        int ax = fabs(n[0]) < 0.6 ? 0 : fabs(n[1]) < 0.6 ? 1 : 2;
        double t[3] = {0, 0, 0};
        t[ax] = 1;
        e1[0] = n[1] * t[2] - n[2] * t[1];
        e1[1] = n[2] * t[0] - n[0] * t[2];
        e1[2] = n[0] * t[1] - n[1] * t[0];
        double l = sqrt(dot3(e1, e1));
        for (int i = 0; i < 3; i++)
            e1[i] /= l;
        e2[0] = n[1] * e1[2] - n[2] * e1[1];
        e2[1] = n[2] * e1[0] - n[0] * e1[2];
        e2[2] = n[0] * e1[1] - n[1] * e1[0];
        int idx[MAXV];
        for (int k = 0; k < nu; k++) {
            double d[3] = {u[k][0] - m[0], u[k][1] - m[1], u[k][2] - m[2]};
            ang[k] = atan2(dot3(d, e2), dot3(d, e1));
            idx[k] = k;
        }
        for (int a = 1; a < nu; a++) /* insertion sort: nu is small */
            for (int b = a; b > 0 && ang[idx[b]] < ang[idx[b - 1]]; b--) {
                int s = idx[b];
                idx[b] = idx[b - 1];
                idx[b - 1] = s;
            }
        face *F = &P->f[nf++];
        F->n = nu;
        for (int k = 0; k < nu; k++)
            memcpy(F->v[k], u[idx[k]], sizeof F->v[0]);
    }
    P->nf = nf;
    return 0;
}

/* Volume of a convex polyhedron: sum over faces of area x height / 3 from
 * an interior point o. */
static double poly_volume(const poly *P, const double o[3])
{
    double V = 0;
    for (int f = 0; f < P->nf; f++) {
        const face *F = &P->f[f];
        double s[3] = {0, 0, 0};
        for (int k = 1; k + 1 < F->n; k++) {
            double a[3], b[3];
            for (int i = 0; i < 3; i++) {
                a[i] = F->v[k][i] - F->v[0][i];
                b[i] = F->v[k + 1][i] - F->v[0][i];
            }
            s[0] += a[1] * b[2] - a[2] * b[1];
            s[1] += a[2] * b[0] - a[0] * b[2];
            s[2] += a[0] * b[1] - a[1] * b[0];
        }
        double d[3] = {F->v[0][0] - o[0], F->v[0][1] - o[1], F->v[0][2] - o[2]};
        V += fabs(dot3(s, d)) / 6.0;
    }
    return V;
}

static double poly_rmax2(const poly *P, const double o[3])
{
    double r = 0;
    for (int f = 0; f < P->nf; f++)
        for (int k = 0; k < P->f[f].n; k++) {
            const double *v = P->f[f].v[k];
            double d = (v[0] - o[0]) * (v[0] - o[0]) + (v[1] - o[1]) * (v[1] - o[1]) +
                       (v[2] - o[2]) * (v[2] - o[2]);
            if (d > r)
                r = d;
        }
    return r;
}

typedef struct cand {
    double d;    /* plane distance from c_i */
    double n[3]; /* unit normal towards j */
} cand;

static int cand_cmp(const void *a, const void *b)
{
    double x = ((const cand *)a)->d, y = ((const cand *)b)->d;
    return x < y ? -1 : x > y;
}

typedef struct grid3 {
    int n[3];
    double lo[3], cs;
    int32_t *start, *ids;
} grid3;

void an_cells_free(an_cells *c)
{
    core_free(c->volume);
    core_free(c->porosity);
    memset(c, 0, sizeof *c);
}

int an_laguerre_cells(const an_packing *p, an_cells *out, core_error *err)
{
    memset(out, 0, sizeof *out);
    const size_t N = p->n;
    double L[3], rmax = 0;
    for (int a = 0; a < 3; a++) {
        L[a] = p->hi[a] - p->lo[a];
        if (!(L[a] > 0))
            return core_error_set(err, CORE_EINVAL, "the packing's box is empty along %c", 'x' + a);
    }
    for (size_t i = 0; i < N; i++) {
        const double c[3] = {p->x[i], p->y[i], p->z[i]};
        for (int a = 0; a < 3; a++)
            if (c[a] < p->lo[a] || c[a] > p->hi[a])
                return core_error_set(err, CORE_EINVAL, "sphere %zu has its centre outside the box",
                                      i + 1);
        if (p->r[i] > rmax)
            rmax = p->r[i];
    }
    if (N == 0)
        return core_error_set(err, CORE_EINVAL, "no spheres");
    grid3 g;
    memset(&g, 0, sizeof g);
    double vol = L[0] * L[1] * L[2];
    g.cs = cbrt(vol / (double)N) * 1.5;
    size_t ncell = 1;
    for (int a = 0; a < 3; a++) {
        g.n[a] = (int)(L[a] / g.cs);
        if (g.n[a] < 1)
            g.n[a] = 1;
        if (g.n[a] > 256)
            g.n[a] = 256;
        g.lo[a] = p->lo[a];
        ncell *= (size_t)g.n[a];
    }
    double csz[3] = {L[0] / g.n[0], L[1] / g.n[1], L[2] / g.n[2]};
    int rc = CORE_OK;
    poly *P = core_malloc(sizeof *P);
    cand *cd = NULL;
    size_t cdcap = 0;
    g.start = core_calloc(ncell + 1, sizeof *g.start);
    g.ids = core_malloc(N * sizeof *g.ids);
    out->volume = core_malloc(N * sizeof *out->volume);
    out->porosity = core_malloc(N * sizeof *out->porosity);
    int32_t *cellof = core_malloc(N * sizeof *cellof);
    if (!P || !g.start || !g.ids || !out->volume || !out->porosity || !cellof) {
        rc = core_error_set(err, CORE_ENOMEM, "no memory for the tessellation of %zu spheres", N);
        goto out;
    }
    for (size_t i = 0; i < N; i++) {
        const double c[3] = {p->x[i], p->y[i], p->z[i]};
        int k[3];
        for (int a = 0; a < 3; a++) {
            k[a] = (int)((c[a] - p->lo[a]) / csz[a]);
            if (k[a] >= g.n[a])
                k[a] = g.n[a] - 1;
        }
        cellof[i] = (k[2] * g.n[1] + k[1]) * g.n[0] + k[0];
        g.start[cellof[i] + 1]++;
    }
    for (size_t c = 0; c < ncell; c++)
        g.start[c + 1] += g.start[c];
    {
        int32_t *fill = core_malloc(ncell * sizeof *fill);
        if (!fill) {
            rc = core_error_set(err, CORE_ENOMEM, "no memory for the neighbour grid");
            goto out;
        }
        memcpy(fill, g.start, ncell * sizeof *fill);
        for (size_t i = 0; i < N; i++)
            g.ids[fill[cellof[i]]++] = (int32_t)i;
        core_free(fill);
    }
    const double eps = 1e-12 * cbrt(vol);
    double total = 0;
    for (size_t i = 0; i < N; i++) {
        const double ci[3] = {p->x[i], p->y[i], p->z[i]}, ri = p->r[i];
        double rho = 2.0 * g.cs;
        for (;;) {
            double lo[3], hi[3];
            for (int a = 0; a < 3; a++) {
                lo[a] = p->periodic[a] ? ci[a] - L[a] / 2 : p->lo[a];
                hi[a] = p->periodic[a] ? ci[a] + L[a] / 2 : p->hi[a];
            }
            poly_box(P, lo, hi);
            /* candidates within rho, periodic images included */
            size_t nc = 0;
            int r0[3], r1[3];
            for (int a = 0; a < 3; a++) {
                r0[a] = (int)floor((ci[a] - rho - p->lo[a]) / csz[a]);
                r1[a] = (int)floor((ci[a] + rho - p->lo[a]) / csz[a]);
                if (!p->periodic[a]) {
                    if (r0[a] < 0)
                        r0[a] = 0;
                    if (r1[a] > g.n[a] - 1)
                        r1[a] = g.n[a] - 1;
                } else if (r1[a] - r0[a] + 1 > 3 * g.n[a]) {
                    r0[a] = -g.n[a];
                    r1[a] = 2 * g.n[a] - 1;
                }
            }
            for (int kz = r0[2]; kz <= r1[2]; kz++)
                for (int ky = r0[1]; ky <= r1[1]; ky++)
                    for (int kx = r0[0]; kx <= r1[0]; kx++) {
                        int k[3] = {kx, ky, kz}, w[3];
                        double shift[3];
                        for (int a = 0; a < 3; a++) {
                            int m = (int)floor((double)k[a] / g.n[a]);
                            w[a] = k[a] - m * g.n[a];
                            shift[a] = m * L[a];
                        }
                        int cell = (w[2] * g.n[1] + w[1]) * g.n[0] + w[0];
                        for (int32_t t = g.start[cell]; t < g.start[cell + 1]; t++) {
                            size_t j = (size_t)g.ids[t];
                            double cj[3] = {p->x[j] + shift[0], p->y[j] + shift[1],
                                            p->z[j] + shift[2]};
                            double dv[3] = {cj[0] - ci[0], cj[1] - ci[1], cj[2] - ci[2]};
                            double D2 = dot3(dv, dv);
                            if (D2 == 0.0 || D2 > rho * rho)
                                continue; /* itself (or a coincident centre) */
                            double D = sqrt(D2);
                            if (nc == cdcap &&
                                core_grow((void **)&cd, &cdcap, nc + 1, sizeof *cd)) {
                                rc = core_error_set(err, CORE_ENOMEM, "no memory for neighbours");
                                goto out;
                            }
                            cd[nc].d = (D2 + ri * ri - p->r[j] * p->r[j]) / (2 * D);
                            for (int a = 0; a < 3; a++)
                                cd[nc].n[a] = dv[a] / D;
                            nc++;
                        }
                    }
            /* cd is still NULL when no sphere was near: qsort must not get NULL,
             * even for 0 elements. */
            if (nc > 0)
                qsort(cd, nc, sizeof *cd, cand_cmp);
            double R = sqrt(poly_rmax2(P, ci));
            for (size_t t = 0; t < nc; t++) {
                if (cd[t].d > R)
                    break;
                if (poly_clip(P, cd[t].n, dot3(cd[t].n, ci) + cd[t].d, eps)) {
                    rc = core_error_set(err, CORE_EFAIL, "cell %zu has too many faces or vertices",
                                        i + 1);
                    goto out;
                }
                R = sqrt(poly_rmax2(P, ci));
            }
            int box_limited = 0;
            for (int a = 0; a < 3; a++)
                if (p->periodic[a] && rho >= 1.5 * L[a])
                    box_limited = 1;
            if (R + sqrt(R * R + rmax * rmax) <= rho || box_limited)
                break;
            rho *= 2;
        }
        if (P->nf < 4) {
            out->volume[i] = 0;
        } else {
            out->volume[i] = poly_volume(P, ci);
        }
        total += out->volume[i];
        double vs = 4.0 / 3.0 * M_PI * ri * ri * ri;
        out->porosity[i] = out->volume[i] > 0 ? 1.0 - vs / out->volume[i] : 0.0;
    }
    out->n = N;
    out->total_volume = total;
    double m = 0, ss = 0;
    for (size_t i = 0; i < N; i++)
        m += out->porosity[i];
    m /= (double)N;
    for (size_t i = 0; i < N; i++)
        ss += (out->porosity[i] - m) * (out->porosity[i] - m);
    out->mean_porosity = m;
    out->cov_porosity = N > 1 && m != 0 ? sqrt(ss / (double)(N - 1)) / fabs(m) * 100.0 : 0.0;
out:
    core_free(P);
    core_free(cd);
    core_free(g.start);
    core_free(g.ids);
    core_free(cellof);
    if (rc)
        an_cells_free(out);
    return rc;
}
