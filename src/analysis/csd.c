/*
 * csd.c - the pore network of a sphere packing: pores and constrictions from
 * the regular triangulation (rtri.cc, CGAL), the constriction size
 * distribution (CSD) by number and by surface, and the controlling
 * constriction D_c* of a layer as the widest path through the constriction
 * graph (docs/analysis.md, "Pore network").
 *
 * A constriction is the largest circle in the plane of a face's three sphere
 * centres, centred inside their triangle, overlapping none of the three
 * great circles: maximise g(q) = min_i (|q - p_i| - r_i) over the triangle.
 * g has no interior maximum where fewer than three terms are active (along
 * the bisector of two, both grow away from the segment joining them), so the
 * maximum is a point equidistant (r_i + rho) from all three - the inner
 * Apollonius circle, Fig. 6.7, Silveira 1965 - if it lies in the triangle,
 * else a point of an edge where two terms are equal.  Both are solved in
 * closed form and the best candidate is taken.
 *
 * The graph's widest path (maximise the narrowest constriction along a path)
 * is Kruskal's order: faces widest first joined by union-find until the
 * nodes above the layer meet those below; the last face joined is D_c*.
 */
#include "an_internal.h"
#include "an_rtri.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

/* ---- geometry ------------------------------------------------------------ */

static void sub3(const double a[3], const double b[3], double o[3])
{
    o[0] = a[0] - b[0];
    o[1] = a[1] - b[1];
    o[2] = a[2] - b[2];
}

static double dot3(const double a[3], const double b[3])
{
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}

static void cross3(const double a[3], const double b[3], double o[3])
{
    o[0] = a[1] * b[2] - a[2] * b[1];
    o[1] = a[2] * b[0] - a[0] * b[2];
    o[2] = a[0] * b[1] - a[1] * b[0];
}

/* The roots of a x^2 + 2 b x + c = 0 (a may be 0); returns how many. */
static int quadratic(double a, double b, double c, double x[2])
{
    double scale = fabs(a) + fabs(b) + fabs(c);
    if (scale == 0.0)
        return 0;
    if (fabs(a) <= 1e-14 * scale) {
        if (b == 0.0)
            return 0;
        x[0] = -c / (2.0 * b);
        return 1;
    }
    double disc = b * b - a * c;
    if (disc < 0.0)
        return 0;
    /* the stable form: q = -(b + sign(b) sqrt(disc)), roots q / a and c / q */
    double q = -(b + copysign(sqrt(disc), b));
    if (q == 0.0) {
        x[0] = 0.0;
        return 1;
    }
    x[0] = q / a;
    x[1] = c / q;
    return 2;
}

/* g(q) = min_i |q - p_i| - r_i in the plane. */
static double gap2(const double q[2], const double p[3][2], const double r[3])
{
    double g = INFINITY;
    for (int i = 0; i < 3; i++) {
        double v = hypot(q[0] - p[i][0], q[1] - p[i][1]) - r[i];
        if (v < g)
            g = v;
    }
    return g;
}

static void keep(double v, const double q[2], int tangent3, double *best, double bq[2], int *bt)
{
    if (v > *best) {
        *best = v;
        bq[0] = q[0];
        bq[1] = q[1];
        *bt = tangent3;
    }
}

int an_constriction(const double c0[3], const double c1[3], const double c2[3], const double r[3],
                    double *d, double c[3])
{
    double a1[3], a2[3], n[3], e1[3], e2[3];
    sub3(c1, c0, a1);
    sub3(c2, c0, a2);
    cross3(a1, a2, n);
    double l1 = sqrt(dot3(a1, a1)), nn = sqrt(dot3(n, n));
    *d = 0.0;
    memcpy(c, c0, 3 * sizeof *c);
    if (!(l1 > 0.0) || !(nn > 1e-12 * l1 * sqrt(dot3(a2, a2))))
        return -1;
    for (int k = 0; k < 3; k++)
        e1[k] = a1[k] / l1;
    cross3(n, e1, e2);
    for (int k = 0; k < 3; k++)
        e2[k] /= nn;
    const double p[3][2] = {{0.0, 0.0}, {l1, 0.0}, {dot3(a2, e1), dot3(a2, e2)}};
    double best = -INFINITY, bq[2] = {0.0, 0.0};
    int bt = 0;

    /* the circle tangent to all three: 2 p_i . q = |p_i|^2 - r_i^2 + r_0^2
     * + 2 rho (r_0 - r_i), i = 1, 2, so q = u + rho v, and |q| = r_0 + rho */
    double det = p[1][0] * p[2][1] - p[1][1] * p[2][0];
    double b1 = 0.5 * (p[1][0] * p[1][0] - r[1] * r[1] + r[0] * r[0]), h1 = r[0] - r[1];
    double b2 = 0.5 * (p[2][0] * p[2][0] + p[2][1] * p[2][1] - r[2] * r[2] + r[0] * r[0]);
    double h2 = r[0] - r[2];
    double u[2] = {(b1 * p[2][1] - b2 * p[1][1]) / det, (p[1][0] * b2 - p[2][0] * b1) / det};
    double v[2] = {(h1 * p[2][1] - h2 * p[1][1]) / det, (p[1][0] * h2 - p[2][0] * h1) / det};
    double rho[2];
    int nr = quadratic(v[0] * v[0] + v[1] * v[1] - 1.0, u[0] * v[0] + u[1] * v[1] - r[0],
                       u[0] * u[0] + u[1] * u[1] - r[0] * r[0], rho);
    double rmin = fmin(r[0], fmin(r[1], r[2]));
    for (int k = 0; k < nr; k++) {
        if (!(rho[k] > -rmin))
            continue; /* tangent from inside one of them */
        double q[2] = {u[0] + rho[k] * v[0], u[1] + rho[k] * v[1]};
        /* inside the triangle: barycentric coordinates >= 0 (to rounding) */
        double s = (q[0] * p[2][1] - q[1] * p[2][0]) / det;
        double t = (p[1][0] * q[1] - p[1][1] * q[0]) / det;
        if (s >= -1e-12 && t >= -1e-12 && s + t <= 1.0 + 1e-12)
            keep(gap2(q, p, r), q, 1, &best, bq, &bt);
    }
    /* on each edge i-j (k the third): where the gaps to i and j are equal,
     * and where the gap to k equals that to i or to j */
    for (int i = 0; i < 3; i++) {
        int j = (i + 1) % 3, k = (i + 2) % 3;
        double ex = p[j][0] - p[i][0], ey = p[j][1] - p[i][1], L = hypot(ex, ey);
        ex /= L;
        ey /= L;
        double t = 0.5 * (L + r[i] - r[j]);
        if (t > 0.0 && t < L) {
            double q[2] = {p[i][0] + t * ex, p[i][1] + t * ey};
            keep(gap2(q, p, r), q, 0, &best, bq, &bt);
        }
        for (int side = 0; side < 2; side++) {
            int a = side ? j : i; /* measured from a along the edge */
            double sx = side ? -ex : ex, sy = side ? -ey : ey;
            double w[2] = {p[a][0] - p[k][0], p[a][1] - p[k][1]}, sg = r[k] - r[a];
            double den = 2.0 * (w[0] * sx + w[1] * sy - sg);
            if (den == 0.0)
                continue;
            double ta = (sg * sg - w[0] * w[0] - w[1] * w[1]) / den;
            if (ta > 0.0 && ta < L && ta + sg >= 0.0) {
                double q[2] = {p[a][0] + ta * sx, p[a][1] + ta * sy};
                keep(gap2(q, p, r), q, 0, &best, bq, &bt);
            }
        }
    }
    if (!isfinite(best))
        return 0;
    for (int k = 0; k < 3; k++)
        c[k] = c0[k] + bq[0] * e1[k] + bq[1] * e2[k];
    *d = best > 0.0 ? 2.0 * best : 0.0;
    return bt;
}

/* Solve the 3x3 system m x = b by Cramer's rule; 0, or -1 when singular
 * relative to scale^3. */
static int solve3(const double m[3][3], const double b[3], double scale, double x[3])
{
    double c0[3] = {m[0][0], m[1][0], m[2][0]}, c1[3] = {m[0][1], m[1][1], m[2][1]};
    double c2[3] = {m[0][2], m[1][2], m[2][2]}, t[3];
    cross3(c1, c2, t);
    double det = dot3(c0, t);
    if (!(fabs(det) > 1e-12 * scale * scale * scale))
        return -1;
    x[0] = dot3(b, t) / det;
    cross3(b, c2, t);
    x[1] = dot3(c0, t) / det;
    cross3(c1, b, t);
    x[2] = dot3(c0, t) / det;
    return 0;
}

int an_pore(const double c[4][3], const double r[4], double *d, double centre[3])
{
    double m[3][3], bu[3], bv[3], u[3], v[3], scale = 0.0;
    for (int i = 0; i < 3; i++) {
        double pi[3];
        sub3(c[i + 1], c[0], pi);
        scale = fmax(scale, sqrt(dot3(pi, pi)));
        for (int k = 0; k < 3; k++)
            m[i][k] = pi[k];
        bu[i] = 0.5 * (dot3(pi, pi) - r[i + 1] * r[i + 1] + r[0] * r[0]);
        bv[i] = r[0] - r[i + 1];
    }
    *d = 0.0;
    for (int k = 0; k < 3; k++)
        centre[k] = 0.25 * (c[0][k] + c[1][k] + c[2][k] + c[3][k]);
    if (solve3(m, bu, scale, u) || solve3(m, bv, scale, v))
        return -1;
    double rho[2];
    int nr = quadratic(dot3(v, v) - 1.0, dot3(u, v) - r[0], dot3(u, u) - r[0] * r[0], rho);
    double rmin = fmin(fmin(r[0], r[1]), fmin(r[2], r[3])), best = INFINITY;
    for (int k = 0; k < nr; k++)
        if (rho[k] > -rmin && rho[k] < best)
            best = rho[k];
    if (!isfinite(best))
        return 0;
    for (int k = 0; k < 3; k++)
        centre[k] = c[0][k] + u[k] + best * v[k];
    *d = best > 0.0 ? 2.0 * best : 0.0;
    return 0;
}

/* ---- the network ------------------------------------------------------------ */

void an_pore_network_free(an_pore_network *net)
{
    if (!net)
        return;
    core_free(net->tet);
    core_free(net->tet_z);
    core_free(net->pore_d);
    core_free(net->pore_c);
    core_free(net->node_ok);
    core_free(net->face);
    core_free(net->face_tet);
    core_free(net->cons_d);
    core_free(net->cons_c);
    core_free(net->cons_tangent3);
    core_free(net->cons_group);
    core_free(net->face_ok);
    core_free(net->by_width);
    core_free(net->win);
    memset(net, 0, sizeof *net);
}

static int cmp_tet(const void *a, const void *b)
{
    const uint32_t *x = a, *y = b;
    for (int k = 0; k < 4; k++)
        if (x[k] != y[k])
            return x[k] < y[k] ? -1 : 1;
    return 0;
}

typedef struct face_rec {
    uint32_t v[3];
    uint32_t tet;
} face_rec;

static int cmp_face(const void *a, const void *b)
{
    const face_rec *x = a, *y = b;
    for (int k = 0; k < 3; k++)
        if (x->v[k] != y->v[k])
            return x->v[k] < y->v[k] ? -1 : 1;
    return x->tet < y->tet ? -1 : x->tet > y->tet;
}

typedef struct edge_rec {
    double d;
    int64_t f;
} edge_rec;

static int cmp_width(const void *a, const void *b)
{
    const edge_rec *x = a, *y = b;
    if (x->d != y->d)
        return x->d > y->d ? -1 : 1;
    return x->f < y->f ? -1 : x->f > y->f;
}

static void centre_of(const an_packing *p, uint32_t i, double c[3])
{
    c[0] = p->x[i];
    c[1] = p->y[i];
    c[2] = p->z[i];
}

/* Is the ball (c, rad) inside the container: the cylinder or the box across
 * the flow axis, and zbot .. ztop along it? */
static int inside(const an_packing *p, const an_csd_options *o, const double c[3], double rad,
                  double zbot, double ztop)
{
    if (c[2] - rad < zbot || c[2] + rad > ztop)
        return 0;
    if (o->cylinder)
        return hypot(c[0] - o->cx, c[1] - o->cy) + rad <= o->radius;
    return c[0] - rad >= p->lo[0] && c[0] + rad <= p->hi[0] && c[1] - rad >= p->lo[1] &&
           c[1] + rad <= p->hi[1];
}

static int alloc_all(an_pore_network *net)
{
    size_t t = net->ntets, f = net->nfaces;
    net->tet_z = core_malloc((t ? t : 1) * sizeof *net->tet_z);
    net->pore_d = core_malloc((t ? t : 1) * sizeof *net->pore_d);
    net->pore_c = core_malloc((t ? t : 1) * 3 * sizeof *net->pore_c);
    net->node_ok = core_calloc(t ? t : 1, 1);
    net->face = core_malloc((f ? f : 1) * 3 * sizeof *net->face);
    net->face_tet = core_malloc((f ? f : 1) * 2 * sizeof *net->face_tet);
    net->cons_d = core_malloc((f ? f : 1) * sizeof *net->cons_d);
    net->cons_c = core_malloc((f ? f : 1) * 3 * sizeof *net->cons_c);
    net->cons_tangent3 = core_calloc(f ? f : 1, 1);
    net->cons_group = core_calloc(f ? f : 1, 1);
    net->face_ok = core_calloc(f ? f : 1, 1);
    return net->tet_z && net->pore_d && net->pore_c && net->node_ok && net->face && net->face_tet &&
                   net->cons_d && net->cons_c && net->cons_tangent3 && net->cons_group &&
                   net->face_ok
               ? CORE_OK
               : CORE_ENOMEM;
}

/* The faces from the sorted tetrahedra: each triple once, with the one or
 * two tetrahedra it bounds. */
static int build_faces(an_pore_network *net, core_error *err)
{
    size_t nrec = 4 * net->ntets;
    face_rec *rec = core_malloc((nrec ? nrec : 1) * sizeof *rec);
    if (!rec)
        return core_error_set(err, CORE_ENOMEM, "out of memory for %zu faces", nrec);
    for (size_t t = 0; t < net->ntets; t++)
        for (int k = 0; k < 4; k++) {
            face_rec *r = &rec[4 * t + (size_t)k];
            int m = 0;
            for (int q = 0; q < 4; q++)
                if (q != k)
                    r->v[m++] = net->tet[4 * t + (size_t)q];
            r->tet = (uint32_t)t;
        }
    qsort(rec, nrec, sizeof *rec, cmp_face);
    size_t nf = 0;
    for (size_t i = 0; i < nrec; nf++)
        i += (i + 1 < nrec && !memcmp(rec[i].v, rec[i + 1].v, sizeof rec[i].v)) ? 2 : 1;
    net->nfaces = nf;
    int rc = alloc_all(net);
    if (rc) {
        core_free(rec);
        return core_error_set(err, rc, "out of memory for a network of %zu faces", nf);
    }
    size_t f = 0;
    for (size_t i = 0; i < nrec; f++) {
        memcpy(&net->face[3 * f], rec[i].v, sizeof rec[i].v);
        net->face_tet[2 * f] = rec[i].tet;
        int two = i + 1 < nrec && !memcmp(rec[i].v, rec[i + 1].v, sizeof rec[i].v);
        if (two && i + 2 < nrec && !memcmp(rec[i].v, rec[i + 2].v, sizeof rec[i].v)) {
            core_free(rec);
            return core_error_set(err, CORE_EFAIL,
                                  "the triangulation is not a manifold: spheres %u, %u, %u bound "
                                  "three tetrahedra",
                                  rec[i].v[0], rec[i].v[1], rec[i].v[2]);
        }
        net->face_tet[2 * f + 1] = two ? (int64_t)rec[i + 1].tet : -1;
        i += two ? 2 : 1;
    }
    core_free(rec);
    return CORE_OK;
}

static void geometry(const an_packing *p, const an_csd_options *o, an_pore_network *net,
                     double zbot, double ztop)
{
    /* a tetrahedron on the hull is bounded by the container, not by spheres
     * alone: not a node (node_ok is 2 here until the loop below) */
    for (size_t t = 0; t < net->ntets; t++)
        net->node_ok[t] = 2;
    for (size_t f = 0; f < net->nfaces; f++)
        if (net->face_tet[2 * f + 1] < 0)
            net->node_ok[net->face_tet[2 * f]] = 0;
    for (size_t t = 0; t < net->ntets; t++) {
        double c[4][3], r[4], z = 0.0;
        for (int k = 0; k < 4; k++) {
            uint32_t s = net->tet[4 * t + (size_t)k];
            centre_of(p, s, c[k]);
            r[k] = p->r[s];
            z += 0.25 * c[k][2];
        }
        net->tet_z[t] = z;
        /* a node when its pore lies inside the container: this drops the flat
         * tetrahedra of grains along a wall, whose tangent sphere is large
         * and outside */
        int flat = an_pore(c, r, &net->pore_d[t], &net->pore_c[3 * t]);
        net->node_ok[t] = net->node_ok[t] && !flat &&
                          inside(p, o, &net->pore_c[3 * t], 0.5 * net->pore_d[t], zbot, ztop);
    }
    int k = o->skeleton_fractions;
    net->nfaces_ok = 0;
    for (size_t f = 0; f < net->nfaces; f++) {
        const uint32_t *v = &net->face[3 * f];
        double c[3][3], r[3];
        int nskel = 0;
        for (int q = 0; q < 3; q++) {
            centre_of(p, v[q], c[q]);
            r[q] = p->r[v[q]];
            nskel += k <= 0 || (p->fraction && p->fraction[v[q]] < k);
        }
        net->cons_group[f] = nskel == 3 ? AN_CSD_SKELETON : nskel == 0 ? AN_CSD_FILL : AN_CSD_MIXED;
        double *cc = &net->cons_c[3 * f];
        int rc = an_constriction(c[0], c[1], c[2], r, &net->cons_d[f], cc);
        net->cons_tangent3[f] = rc == 1;
        int64_t t0 = net->face_tet[2 * f], t1 = net->face_tet[2 * f + 1];
        net->face_ok[f] = rc >= 0 && t1 >= 0 && net->node_ok[t0] && net->node_ok[t1] &&
                          inside(p, o, cc, 0.5 * net->cons_d[f], zbot, ztop);
        net->nfaces_ok += net->face_ok[f];
    }
}

int an_pore_network_build(const an_packing *p, const an_csd_options *opt, an_pore_network *net,
                          core_error *err)
{
    static const an_csd_options o0 = AN_CSD_OPTIONS_INIT;
    const an_csd_options *o = opt ? opt : &o0;
    memset(net, 0, sizeof *net);
    if (p->n < 4)
        return core_error_set(err, CORE_EINVAL,
                              "a pore network needs at least 4 spheres, the packing has %zu", p->n);
    if (p->n > UINT32_MAX)
        return core_error_set(err, CORE_ERANGE, "%zu spheres: at most 2^32 - 1", p->n);
    if (o->cylinder && !(o->radius > 0.0))
        return core_error_set(err, CORE_EINVAL, "the region's cylinder needs a radius > 0");
    net->nspheres = p->n;
    char msg[256] = "";
    uint32_t *tets = NULL;
    size_t nt = 0;
    int rc =
        an_rtri_build(p->n, p->x, p->y, p->z, p->r, &tets, &nt, &net->nhidden, msg, sizeof msg);
    if (rc)
        return core_error_set(err, rc == AN_RTRI_ENOMEM ? CORE_ENOMEM : CORE_EFAIL, "%s", msg);
    net->tet = core_malloc((nt ? nt : 1) * 4 * sizeof *net->tet);
    if (!net->tet) {
        free(tets); /* malloc'd by rtri.cc */
        return core_error_set(err, CORE_ENOMEM, "out of memory for %zu tetrahedra", nt);
    }
    memcpy(net->tet, tets, nt * 4 * sizeof *tets);
    free(tets);
    net->ntets = nt;
    qsort(net->tet, nt, 4 * sizeof *net->tet, cmp_tet);
    rc = build_faces(net, err);
    if (rc) {
        an_pore_network_free(net);
        return rc;
    }
    double zbot = INFINITY, ztop = -INFINITY;
    for (size_t i = 0; i < p->n; i++) {
        zbot = fmin(zbot, p->z[i] - p->r[i]);
        ztop = fmax(ztop, p->z[i] + p->r[i]);
    }
    net->dmax = an_packing_dmax(p);
    geometry(p, o, net, zbot, ztop);

    size_t m = net->nfaces_ok ? net->nfaces_ok : 1;
    net->by_width = core_malloc(m * sizeof *net->by_width);
    edge_rec *er = core_malloc(m * sizeof *er);
    if (!net->by_width || !er) {
        core_free(er);
        an_pore_network_free(net);
        return core_error_set(err, CORE_ENOMEM, "out of memory for the graph's edges");
    }
    m = 0;
    for (size_t f = 0; f < net->nfaces; f++)
        if (net->face_ok[f])
            er[m++] = (edge_rec){net->cons_d[f], (int64_t)f};
    qsort(er, m, sizeof *er, cmp_width);
    for (size_t e = 0; e < m; e++)
        net->by_width[e] = er[e].f;
    core_free(er);

    net->z_lo = zbot + net->dmax;
    net->z_hi = ztop - net->dmax;
    double w = o->window > 0.0 ? o->window : 3.0 * net->dmax;
    net->nwin = net->z_hi > net->z_lo ? (size_t)floor((net->z_hi - net->z_lo) / w + 1e-9) : 0;
    net->win = core_calloc(net->nwin ? net->nwin : 1, sizeof *net->win);
    if (!net->win) {
        an_pore_network_free(net);
        return core_error_set(err, CORE_ENOMEM, "out of memory for the windows");
    }
    net->bed = (an_dc_window){net->z_lo, net->z_hi, 0.0, -1};
    rc = net->z_hi > net->z_lo ? an_pore_network_dc(net, net->z_lo, net->z_hi, &net->bed, err) : 0;
    for (size_t i = 0; !rc && i < net->nwin; i++)
        rc = an_pore_network_dc(net, net->z_lo + (double)i * w, net->z_lo + (double)(i + 1) * w,
                                &net->win[i], err);
    if (rc)
        an_pore_network_free(net);
    return rc;
}

static int64_t find(int64_t *parent, int64_t i)
{
    while (parent[i] != i) {
        parent[i] = parent[parent[i]];
        i = parent[i];
    }
    return i;
}

int an_pore_network_dc(const an_pore_network *net, double z_lo, double z_hi, an_dc_window *out,
                       core_error *err)
{
    *out = (an_dc_window){z_lo, z_hi, 0.0, -1};
    size_t nt = net->ntets;
    int64_t src = (int64_t)nt, snk = (int64_t)nt + 1;
    int64_t *parent = core_malloc((nt + 2) * sizeof *parent);
    if (!parent)
        return core_error_set(err, CORE_ENOMEM, "out of memory for the widest path");
    for (size_t t = 0; t < nt; t++) {
        double z = net->tet_z[t];
        parent[t] = !net->node_ok[t] ? -1 : z >= z_hi ? src : z <= z_lo ? snk : (int64_t)t;
    }
    parent[src] = src;
    parent[snk] = snk;
    for (size_t e = 0; e < net->nfaces_ok; e++) {
        int64_t f = net->by_width[e];
        int64_t a = net->face_tet[2 * f], b = net->face_tet[2 * f + 1];
        if (parent[a] < 0 || parent[b] < 0)
            continue;
        a = find(parent, a);
        b = find(parent, b);
        if (a == b)
            continue;
        /* the terminals stay roots, so that the test below is two finds */
        if (a == src || a == snk)
            parent[b] = a;
        else
            parent[a] = b;
        if (find(parent, src) == find(parent, snk)) {
            out->dc = net->cons_d[f];
            out->face = f;
            break;
        }
    }
    core_free(parent);
    return CORE_OK;
}

void an_csd_percent_finer(const an_pore_network *net, int group, int by_surface, const double *d,
                          size_t nd, double *pct)
{
    double total = 0.0;
    for (size_t f = 0; f < net->nfaces; f++)
        if (net->face_ok[f] && (group < 0 || net->cons_group[f] == group))
            total += by_surface ? net->cons_d[f] * net->cons_d[f] : 1.0;
    for (size_t i = 0; i < nd; i++) {
        double s = 0.0;
        for (size_t f = 0; f < net->nfaces; f++)
            if (net->face_ok[f] && (group < 0 || net->cons_group[f] == group) &&
                net->cons_d[f] <= d[i])
                s += by_surface ? net->cons_d[f] * net->cons_d[f] : 1.0;
        pct[i] = total > 0.0 ? 100.0 * s / total : 0.0;
    }
}

static int cmp_double(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return x < y ? -1 : x > y;
}

const double an_csd_report_q[AN_CSD_NQ] = {5, 15, 35, 50, 85, 95};

const char *an_csd_group_name(int group)
{
    static const char *const names[] = {"all", "skeleton", "skeleton+fill", "fill"};
    return group >= -1 && group <= AN_CSD_FILL ? names[group + 1] : NULL;
}

int an_csd_quantiles(const an_pore_network *net, int group, int by_surface, const double *q,
                     size_t nq, double *d, size_t *count, core_error *err)
{
    size_t n = 0;
    for (size_t f = 0; f < net->nfaces; f++)
        n += net->face_ok[f] && (group < 0 || net->cons_group[f] == group);
    *count = n;
    double *w = core_malloc((n ? n : 1) * sizeof *w);
    if (!w)
        return core_error_set(err, CORE_ENOMEM, "out of memory for %zu constrictions", n);
    n = 0;
    for (size_t f = 0; f < net->nfaces; f++)
        if (net->face_ok[f] && (group < 0 || net->cons_group[f] == group))
            w[n++] = net->cons_d[f];
    qsort(w, n, sizeof *w, cmp_double);
    double total = 0.0;
    for (size_t i = 0; i < n; i++)
        total += by_surface ? w[i] * w[i] : 1.0;
    for (size_t k = 0; k < nq; k++) {
        double want = q[k] / 100.0 * total, s = 0.0;
        d[k] = 0.0;
        for (size_t i = 0; i < n; i++) {
            s += by_surface ? w[i] * w[i] : 1.0;
            d[k] = w[i];
            if (s >= want * (1.0 - 1e-12))
                break;
        }
    }
    core_free(w);
    return CORE_OK;
}
