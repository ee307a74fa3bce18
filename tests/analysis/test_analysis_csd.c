/*
 * test_analysis_csd.c - the pore network (issue 17, items 2 and 3): the
 * analytic constrictions and pores (Silveira's three touching spheres, the
 * square of four, Descartes' inner circle, the regular tetrahedron and the
 * cube's corner), the property test on a dense random packing (every
 * constriction inside its triangle, overlapping none of its spheres,
 * tangent to three or to two on an edge, and no point of the triangle
 * wider), the triangulation's faces against voro++'s Laguerre neighbours,
 * the widest path against a brute-force threshold search, and D_c* of the
 * simple-cubic and face-centred-cubic lattices.
 */
#include "analysis.h"
#include "harness.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

static double urand(uint64_t *s)
{
    *s = *s * 6364136223846793005ULL + 1442695040888963407ULL;
    return (double)(*s >> 11) / 9007199254740992.0;
}

/* n spheres of radii uniform in [rmin, rmax] in the cube [0, L]^3 at solid
 * fraction phi, made dense and free of overlaps by pushing overlapping pairs
 * apart (a geometric relaxation on a cell grid) until no overlap exceeds
 * 1e-9 of rmax. */
static void dense_packing(an_packing *p, int n, double rmin, double rmax, double phi, uint64_t seed)
{
    core_error err;
    double vol = 0.0, *r = malloc((size_t)n * sizeof *r), (*x)[3] = malloc((size_t)n * sizeof *x);
    CHECK(r && x);
    for (int i = 0; i < n; i++) {
        r[i] = rmin + (rmax - rmin) * urand(&seed);
        vol += 4.0 / 3.0 * M_PI * r[i] * r[i] * r[i];
    }
    double L = cbrt(vol / phi);
    for (int i = 0; i < n; i++)
        for (int k = 0; k < 3; k++)
            x[i][k] = r[i] + (L - 2 * r[i]) * urand(&seed);
    int nc = (int)(L / (2 * rmax));
    if (nc < 1)
        nc = 1;
    double h = L / nc;
    int *head = malloc((size_t)nc * nc * nc * sizeof *head),
        *next = malloc((size_t)n * sizeof *next);
    CHECK(head && next);
    double worst = INFINITY;
    for (int it = 0; it < 20000 && worst > 1e-9 * rmax; it++) {
        for (int c = 0; c < nc * nc * nc; c++)
            head[c] = -1;
        for (int i = 0; i < n; i++) {
            int c[3];
            for (int k = 0; k < 3; k++) {
                c[k] = (int)(x[i][k] / h);
                c[k] = c[k] < 0 ? 0 : c[k] >= nc ? nc - 1 : c[k];
            }
            int id = (c[2] * nc + c[1]) * nc + c[0];
            next[i] = head[id];
            head[id] = i;
        }
        worst = 0.0;
        for (int i = 0; i < n; i++) {
            int c[3];
            for (int k = 0; k < 3; k++) {
                c[k] = (int)(x[i][k] / h);
                c[k] = c[k] < 0 ? 0 : c[k] >= nc ? nc - 1 : c[k];
            }
            for (int dz = -1; dz <= 1; dz++)
                for (int dy = -1; dy <= 1; dy++)
                    for (int dx = -1; dx <= 1; dx++) {
                        int a = c[0] + dx, b = c[1] + dy, e = c[2] + dz;
                        if (a < 0 || b < 0 || e < 0 || a >= nc || b >= nc || e >= nc)
                            continue;
                        for (int j = head[(e * nc + b) * nc + a]; j >= 0; j = next[j]) {
                            if (j <= i)
                                continue;
                            double d[3] = {x[j][0] - x[i][0], x[j][1] - x[i][1], x[j][2] - x[i][2]};
                            double D = sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
                            double ov = r[i] + r[j] - D;
                            if (ov <= 0 || D == 0)
                                continue;
                            worst = fmax(worst, ov);
                            double s = 0.5 * 1.0001 * ov / D;
                            for (int k = 0; k < 3; k++) {
                                x[i][k] -= s * d[k];
                                x[j][k] += s * d[k];
                            }
                        }
                    }
        }
        for (int i = 0; i < n; i++)
            for (int k = 0; k < 3; k++) {
                if (x[i][k] < r[i]) {
                    worst = fmax(worst, r[i] - x[i][k]);
                    x[i][k] = r[i];
                }
                if (x[i][k] > L - r[i]) {
                    worst = fmax(worst, x[i][k] - (L - r[i]));
                    x[i][k] = L - r[i];
                }
            }
    }
    CHECK_MSG(worst <= 1e-9 * rmax, "the relaxation left an overlap of %g", worst);
    an_packing_init(p);
    for (int i = 0; i < n; i++)
        CHECK(an_packing_add(p, x[i][0], x[i][1], x[i][2], r[i], 0, &err) == 0);
    for (int k = 0; k < 3; k++) {
        p->lo[k] = 0.0;
        p->hi[k] = L;
    }
    free(head);
    free(next);
    free(r);
    free(x);
}

TEST(constriction_of_three_touching_equal_spheres_is_silveiras)
{
    /* Fig. 6.7, densest state: (2 / sqrt 3 - 1) d = 0.1547 d */
    double d = 2.0, r[3] = {1, 1, 1}, c[3], w;
    double a[3] = {0, 0, 0}, b[3] = {2, 0, 0}, e[3] = {1, sqrt(3.0), 0};
    CHECK_EQ_INT(an_constriction(a, b, e, r, &w, c), 1);
    CHECK_NEAR(w, (2 / sqrt(3.0) - 1) * d, 1e-9);
    CHECK_NEAR(c[0], 1.0, 1e-12);
    CHECK_NEAR(c[1], 1 / sqrt(3.0), 1e-12);
    /* tilted in space: the same circle */
    double a2[3] = {0.3, 0.1, 0.2}, b2[3] = {0.3, 2.1, 0.2}, e2[3] = {0.3, 1.1, 0.2 + sqrt(3.0)};
    CHECK_EQ_INT(an_constriction(a2, b2, e2, r, &w, c), 1);
    CHECK_NEAR(w, (2 / sqrt(3.0) - 1) * d, 1e-9);
}

TEST(constriction_of_four_in_a_square_is_sqrt2_minus_1)
{
    /* the loosest state, four spheres in a square: either triangle of it
     * gives the circle at the square's centre, (sqrt 2 - 1) d = 0.4142 d */
    double d = 1.0, r[3] = {0.5, 0.5, 0.5}, c[3], w;
    double p0[3] = {0, 0, 0}, p1[3] = {1, 0, 0}, p2[3] = {1, 1, 0}, p3[3] = {0, 1, 0};
    CHECK_EQ_INT(an_constriction(p0, p1, p2, r, &w, c), 1);
    CHECK_NEAR(w, (sqrt(2.0) - 1) * d, 1e-9);
    CHECK_NEAR(c[0], 0.5, 1e-12);
    CHECK_NEAR(c[1], 0.5, 1e-12);
    CHECK_EQ_INT(an_constriction(p0, p2, p3, r, &w, c), 1);
    CHECK_NEAR(w, (sqrt(2.0) - 1) * d, 1e-9);
}

TEST(constriction_of_unequal_touching_spheres_is_descartes_inner_circle)
{
    /* three mutually touching circles of radii 1, 2, 3: the inner Soddy
     * circle's curvature k4 = k1 + k2 + k3 + 2 sqrt(k1 k2 + k2 k3 + k3 k1) */
    double r[3] = {1, 2, 3}, c[3], w;
    double a[3] = {0, 0, 0}, b[3] = {3, 0, 0};
    /* third centre at distance 4 from a and 5 from b */
    double ex = (16.0 - 25.0 + 9.0) / 6.0, e[3] = {ex, sqrt(16.0 - ex * ex), 0};
    CHECK_EQ_INT(an_constriction(a, b, e, r, &w, c), 1);
    double k4 = 1 + 0.5 + 1.0 / 3 + 2 * sqrt(0.5 + 1.0 / 6 + 1.0 / 3);
    CHECK_NEAR(w, 2 / k4, 1e-9);
}

TEST(constriction_closed_and_collinear)
{
    double r[3] = {1, 1, 1}, c[3], w;
    double a[3] = {0, 0, 0}, b[3] = {1.5, 0, 0}, e[3] = {0.75, 1.2, 0};
    CHECK(an_constriction(a, b, e, r, &w, c) >= 0);
    CHECK(w == 0.0); /* overlapping spheres close the face */
    double f[3] = {3, 0, 0};
    CHECK_EQ_INT(an_constriction(a, b, f, r, &w, c), -1);
}

TEST(pore_of_regular_tetrahedron_and_cube_corner)
{
    /* four touching equal spheres: (sqrt(3/2) - 1) d = 0.2247 d */
    double c[4][3] = {{1, 1, 1}, {1, -1, -1}, {-1, 1, -1}, {-1, -1, 1}}, r[4], d, x[3];
    double edge = sqrt(8.0);
    for (int i = 0; i < 4; i++)
        r[i] = edge / 2;
    CHECK_EQ_INT(an_pore(c, r, &d, x), 0);
    CHECK_NEAR(d, (sqrt(1.5) - 1) * edge, 1e-9);
    CHECK_NEAR(x[0], 0.0, 1e-12);
    /* a corner tetrahedron of the simple-cubic cell: the cube's own pore,
     * (sqrt 3 - 1) d = 0.732 d, at the cube's centre */
    double q[4][3] = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}}, s[4] = {0.5, 0.5, 0.5, 0.5};
    CHECK_EQ_INT(an_pore(q, s, &d, x), 0);
    CHECK_NEAR(d, sqrt(3.0) - 1, 1e-9);
    CHECK_NEAR(x[2], 0.5, 1e-12);
    double flat[4][3] = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {1, 1, 0}};
    CHECK_EQ_INT(an_pore(flat, s, &d, x), -1);
}

/* g at q: the gap of the nearest of the face's three spheres. */
static double gap(const an_packing *p, const uint32_t *v, const double q[3])
{
    double g = INFINITY;
    for (int k = 0; k < 3; k++) {
        double dx = q[0] - p->x[v[k]], dy = q[1] - p->y[v[k]], dz = q[2] - p->z[v[k]];
        g = fmin(g, sqrt(dx * dx + dy * dy + dz * dz) - p->r[v[k]]);
    }
    return g;
}

TEST(every_constriction_of_a_dense_random_packing_is_the_widest_circle_of_its_face)
{
    an_packing p;
    dense_packing(&p, 1000, 0.5, 1.0, 0.55, 11);
    an_pore_network net0;
    core_error err;
    an_csd_options o = AN_CSD_OPTIONS_INIT;
    CHECK(an_pore_network_build(&p, &o, &net0, &err) == 0);
    const an_pore_network *net = &net0;
    CHECK_EQ_INT(net->nhidden, 0);
    size_t n3 = 0, n2 = 0, bad = 0;
    uint64_t seed = 5;
    for (size_t f = 0; f < net->nfaces; f++) {
        if (!net->face_ok[f])
            continue;
        const uint32_t *v = net->face + 3 * f;
        const double *c = &net->cons_c[3 * f];
        double rho = 0.5 * net->cons_d[f], a[3][3];
        for (int k = 0; k < 3; k++) {
            a[k][0] = p.x[v[k]];
            a[k][1] = p.y[v[k]];
            a[k][2] = p.z[v[k]];
        }
        /* in the plane, inside the triangle: barycentric coordinates */
        double e1[3], e2[3], w[3], n[3];
        for (int k = 0; k < 3; k++) {
            e1[k] = a[1][k] - a[0][k];
            e2[k] = a[2][k] - a[0][k];
            w[k] = c[k] - a[0][k];
        }
        n[0] = e1[1] * e2[2] - e1[2] * e2[1];
        n[1] = e1[2] * e2[0] - e1[0] * e2[2];
        n[2] = e1[0] * e2[1] - e1[1] * e2[0];
        double nn = n[0] * n[0] + n[1] * n[1] + n[2] * n[2];
        double off = (w[0] * n[0] + w[1] * n[1] + w[2] * n[2]) / sqrt(nn);
        double c1[3] = {w[1] * e2[2] - w[2] * e2[1], w[2] * e2[0] - w[0] * e2[2],
                        w[0] * e2[1] - w[1] * e2[0]};
        double c2[3] = {e1[1] * w[2] - e1[2] * w[1], e1[2] * w[0] - e1[0] * w[2],
                        e1[0] * w[1] - e1[1] * w[0]};
        double s = (c1[0] * n[0] + c1[1] * n[1] + c1[2] * n[2]) / nn;
        double t = (c2[0] * n[0] + c2[1] * n[1] + c2[2] * n[2]) / nn;
        int ok = fabs(off) < 1e-9 && s >= -1e-9 && t >= -1e-9 && s + t <= 1 + 1e-9;
        /* overlapping none, touching three (or two) to 1e-9 */
        int touch = 0;
        for (int k = 0; k < 3; k++) {
            double dx = c[0] - a[k][0], dy = c[1] - a[k][1], dz = c[2] - a[k][2];
            double gk = sqrt(dx * dx + dy * dy + dz * dz) - p.r[v[k]];
            ok &= gk >= rho - 1e-9;
            touch += fabs(gk - rho) <= 1e-9;
        }
        ok &= net->cons_tangent3[f] ? touch == 3 : touch >= 2;
        /* no point of the triangle is wider (300 random points) */
        for (int q = 0; q < 300 && ok; q++) {
            double u1 = urand(&seed), u2 = urand(&seed);
            if (u1 + u2 > 1) {
                u1 = 1 - u1;
                u2 = 1 - u2;
            }
            double x[3];
            for (int k = 0; k < 3; k++)
                x[k] = a[0][k] + u1 * e1[k] + u2 * e2[k];
            ok &= gap(&p, v, x) <= rho + 1e-12 || net->cons_d[f] == 0;
        }
        bad += !ok;
        n3 += net->cons_tangent3[f];
        n2 += !net->cons_tangent3[f];
    }
    printf("faces in the region %zu: %zu tangent to three spheres, %zu to two on an edge, "
           "%zu wrong\n",
           net->nfaces_ok, n3, n2, bad);
    CHECK(net->nfaces_ok > 5000);
    CHECK_EQ_INT(bad, 0);
    CHECK(n3 > 4 * n2); /* a dense packing: most faces are Fig. 6.7's */
    /* the CSD: percent finer grows to 100 */
    double d[3] = {0.0, 0.1, 10.0}, pct[3], pcs[3];
    an_csd_percent_finer(net, -1, 0, d, 3, pct);
    an_csd_percent_finer(net, -1, 1, d, 3, pcs);
    CHECK(pct[0] <= pct[1] && pct[1] <= pct[2]);
    CHECK_NEAR(pct[2], 100.0, 1e-12);
    CHECK(pcs[1] <= pct[1]); /* by surface, the fine constrictions weigh less */
    an_pore_network_free(&net0);
    an_packing_free(&p);
}

TEST(faces_are_triples_of_laguerre_neighbours_in_voro)
{
    if (system("voro++ --version >/dev/null 2>&1") != 0) {
        printf("voro++ not installed (scripts/install-deps.sh --test)\n");
        CHECK(0);
        return;
    }
    an_packing p;
    dense_packing(&p, 400, 0.5, 1.0, 0.55, 3);
    char in[1024], cmd[3000], outp[1100];
    snprintf(in, sizeof in, "%s/csd.txt", th_tmp_dir());
    FILE *f = fopen(in, "w");
    CHECK(f != NULL);
    if (!f) {
        an_packing_free(&p);
        return;
    }
    for (size_t i = 0; i < p.n; i++)
        fprintf(f, "%zu %.17g %.17g %.17g %.17g\n", i, p.x[i], p.y[i], p.z[i], p.r[i]);
    CHECK(fclose(f) == 0);
    snprintf(cmd, sizeof cmd, "voro++ -r -c '%%i %%n' 0 %.17g 0 %.17g 0 %.17g '%s'", p.hi[0],
             p.hi[1], p.hi[2], in);
    CHECK(system(cmd) == 0);
    snprintf(outp, sizeof outp, "%s.vol", in);
    /* neighbour matrix, n x n bits */
    size_t n = p.n;
    unsigned char *nb = calloc(n * n, 1);
    CHECK(nb != NULL);
    f = nb ? fopen(outp, "r") : NULL;
    CHECK(f != NULL);
    if (!f) {
        free(nb);
        an_packing_free(&p);
        return;
    }
    char line[8192];
    while (fgets(line, sizeof line, f)) {
        char *s = line, *e;
        long id = strtol(s, &e, 10);
        if (e == s || id < 0 || (size_t)id >= n)
            continue;
        for (s = e;; s = e) {
            long j = strtol(s, &e, 10);
            if (e == s)
                break;
            if (j >= 0 && (size_t)j < n)
                nb[(size_t)id * n + (size_t)j] = 1;
        }
    }
    CHECK(fclose(f) == 0);
    an_pore_network net0;
    core_error err;
    CHECK(an_pore_network_build(&p, NULL, &net0, &err) == 0);
    const an_pore_network *net = &net0;
    /* a face whose two tetrahedra have their power centre (the Laguerre
     * vertex) inside the box is a Laguerre edge inside the box: each pair
     * of its spheres shares a cell face there */
    size_t checked = 0, missing = 0;
    for (size_t fi = 0; fi < net->nfaces; fi++) {
        int in_box = net->face_tet[2 * fi + 1] >= 0;
        for (int s = 0; s < 2 && in_box; s++) {
            const uint32_t *t = &net->tet[4 * net->face_tet[2 * fi + s]];
            /* power centre: 2 (c_i - c_0) . x = |c_i|^2 - |c_0|^2 - r_i^2 + r_0^2 */
            double m[3][3], b[3];
            for (int i = 0; i < 3; i++) {
                uint32_t a = t[0], q = t[i + 1];
                m[i][0] = 2 * (p.x[q] - p.x[a]);
                m[i][1] = 2 * (p.y[q] - p.y[a]);
                m[i][2] = 2 * (p.z[q] - p.z[a]);
                b[i] = p.x[q] * p.x[q] + p.y[q] * p.y[q] + p.z[q] * p.z[q] - p.x[a] * p.x[a] -
                       p.y[a] * p.y[a] - p.z[a] * p.z[a] - p.r[q] * p.r[q] + p.r[a] * p.r[a];
            }
            double det = m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1]) -
                         m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0]) +
                         m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0]);
            double x[3];
            for (int k = 0; k < 3; k++) {
                double mk[3][3];
                memcpy(mk, m, sizeof mk);
                for (int i = 0; i < 3; i++)
                    mk[i][k] = b[i];
                x[k] = (mk[0][0] * (mk[1][1] * mk[2][2] - mk[1][2] * mk[2][1]) -
                        mk[0][1] * (mk[1][0] * mk[2][2] - mk[1][2] * mk[2][0]) +
                        mk[0][2] * (mk[1][0] * mk[2][1] - mk[1][1] * mk[2][0])) /
                       det;
                in_box &= x[k] > 0.01 * p.hi[k] && x[k] < 0.99 * p.hi[k];
            }
        }
        if (!in_box)
            continue;
        const uint32_t *v = &net->face[3 * fi];
        checked++;
        for (int a = 0; a < 3; a++)
            for (int b = a + 1; b < 3; b++)
                missing += !nb[(size_t)v[a] * n + v[b]] || !nb[(size_t)v[b] * n + v[a]];
    }
    printf("%zu faces inside the box checked, %zu sphere pairs not voro++ neighbours\n", checked,
           missing);
    CHECK(checked > 1000);
    CHECK_EQ_INT(missing, 0);
    free(nb);
    an_pore_network_free(&net0);
    an_packing_free(&p);
}

/* Does a path of faces at least w wide join the nodes above the layer
 * (cls 1) to those below (cls 3) through nodes inside it (cls 2)?  A
 * breadth-first search over adjacency lists adj[off[t] .. off[t+1]). */
static int connects(const an_pore_network *net, const int *cls, const size_t *off,
                    const size_t *adj, double w, int *seen, size_t *queue)
{
    size_t qh = 0, qt = 0;
    for (size_t t = 0; t < net->ntets; t++) {
        seen[t] = cls[t] == 1;
        if (seen[t])
            queue[qt++] = t;
    }
    while (qh < qt) {
        size_t t = queue[qh++];
        for (size_t k = off[t]; k < off[t + 1]; k++) {
            size_t f = adj[k];
            if (net->cons_d[f] < w)
                continue;
            int64_t a = net->face_tet[2 * f], b = net->face_tet[2 * f + 1];
            size_t o = (size_t)(a == (int64_t)t ? b : a);
            if (seen[o] || !cls[o])
                continue;
            if (cls[o] == 3)
                return 1;
            seen[o] = 1;
            queue[qt++] = o;
        }
    }
    return 0;
}

/* D_c* by brute force: the largest face width for which a search over the
 * faces at least that wide connects (every width tried). */
static double brute_dc(const an_pore_network *net, double lo, double hi)
{
    size_t nt = net->ntets;
    int *cls = malloc(nt * sizeof *cls), *seen = malloc(nt * sizeof *seen);
    size_t *queue = malloc(nt * sizeof *queue), *off = calloc(nt + 1, sizeof *off);
    size_t *adj = malloc((2 * net->nfaces + 1) * sizeof *adj), *fill = calloc(nt, sizeof *fill);
    CHECK(cls && seen && queue && off && adj && fill);
    for (size_t t = 0; t < nt; t++)
        cls[t] = !net->node_ok[t] ? 0 : net->tet_z[t] >= hi ? 1 : net->tet_z[t] <= lo ? 3 : 2;
    for (size_t f = 0; f < net->nfaces; f++)
        if (net->face_ok[f])
            for (int s = 0; s < 2; s++)
                off[net->face_tet[2 * f + s] + 1]++;
    for (size_t t = 0; t < nt; t++)
        off[t + 1] += off[t];
    for (size_t f = 0; f < net->nfaces; f++)
        if (net->face_ok[f])
            for (int s = 0; s < 2; s++) {
                size_t t = (size_t)net->face_tet[2 * f + s];
                adj[off[t] + fill[t]++] = f;
            }
    double best = 0.0;
    for (size_t f = 0; f < net->nfaces; f++)
        if (net->face_ok[f] && net->cons_d[f] > best &&
            connects(net, cls, off, adj, net->cons_d[f], seen, queue))
            best = net->cons_d[f];
    free(cls);
    free(seen);
    free(queue);
    free(off);
    free(adj);
    free(fill);
    return best;
}

TEST(widest_path_equals_brute_force)
{
    an_packing p;
    dense_packing(&p, 250, 0.4, 1.0, 0.55, 7);
    an_pore_network net;
    core_error err;
    CHECK(an_pore_network_build(&p, NULL, &net, &err) == 0);
    double lo = net.z_lo, hi = net.z_hi;
    for (int k = 0; k < 4; k++) {
        double a = lo + (hi - lo) * 0.1 * k, b = hi - (hi - lo) * 0.1 * k;
        an_dc_window dw;
        CHECK(an_pore_network_dc(&net, a, b, &dw, &err) == 0);
        double bf = brute_dc(&net, a, b);
        printf("layer %.3f..%.3f: D_c* %.6f, brute force %.6f\n", a, b, dw.dc, bf);
        CHECK(dw.dc > 0.0);
        CHECK(dw.dc == bf);
        CHECK(dw.face >= 0 && net.cons_d[dw.face] == dw.dc);
    }
    an_pore_network_free(&net);
    an_packing_free(&p);
}

static void lattice(an_packing *p, int fcc, int n, double d)
{
    core_error err;
    an_packing_init(p);
    double a = fcc ? d * sqrt(2.0) : d; /* touching spheres */
    static const double basis[4][3] = {{0, 0, 0}, {0.5, 0.5, 0}, {0.5, 0, 0.5}, {0, 0.5, 0.5}};
    for (int i = 0; i < n; i++)
        for (int j = 0; j < n; j++)
            for (int k = 0; k < n; k++)
                for (int b = 0; b < (fcc ? 4 : 1); b++)
                    CHECK(an_packing_add(p, (i + basis[b][0] + 0.5) * a,
                                         (j + basis[b][1] + 0.5) * a, (k + basis[b][2] + 0.5) * a,
                                         d / 2, 0, &err) == 0);
    for (int q = 0; q < 3; q++) {
        p->lo[q] = 0;
        p->hi[q] = n * a;
    }
}

TEST(dc_of_lattices_is_their_analytic_constriction)
{
    /* simple cubic: a layer is crossed through the square faces of the
     * cells, (sqrt 2 - 1) d; face-centred cubic: through the triangles of
     * three touching spheres, (2 / sqrt 3 - 1) d */
    for (int fcc = 0; fcc <= 1; fcc++) {
        an_packing p;
        double d = 1.0; /* the default layer's bounds fall on lattice planes: exact in binary */
        lattice(&p, fcc, fcc ? 5 : 8, d);
        an_pore_network net;
        core_error err;
        CHECK(an_pore_network_build(&p, NULL, &net, &err) == 0);
        double want = fcc ? (2 / sqrt(3.0) - 1) * d : (sqrt(2.0) - 1) * d;
        printf("%s: %zu windows, bed D_c* / d = %.12f (want %.12f)\n", fcc ? "fcc" : "sc", net.nwin,
               net.bed.dc / d, want / d);
        CHECK(net.nwin >= 1);
        CHECK_NEAR(net.bed.dc, want, 1e-9 * d);
        for (size_t w = 0; w < net.nwin; w++)
            CHECK_NEAR(net.win[w].dc, want, 1e-9 * d);
        an_dc_window dw; /* a layer off the lattice planes */
        CHECK(an_pore_network_dc(&net, 2.3 * d, 4.7 * d, &dw, &err) == 0);
        CHECK_NEAR(dw.dc, want, 1e-9 * d);
        an_pore_network_free(&net);
        an_packing_free(&p);
    }
}

TEST(network_is_deterministic_and_refuses_bad_input)
{
    an_packing p;
    dense_packing(&p, 300, 0.5, 1.0, 0.5, 9);
    an_pore_network a, b;
    core_error err;
    CHECK(an_pore_network_build(&p, NULL, &a, &err) == 0);
    CHECK(an_pore_network_build(&p, NULL, &b, &err) == 0);
    CHECK(a.ntets == b.ntets && a.nfaces == b.nfaces);
    CHECK(!memcmp(a.tet, b.tet, a.ntets * 4 * sizeof *a.tet));
    CHECK(!memcmp(a.cons_d, b.cons_d, a.nfaces * sizeof *a.cons_d));
    CHECK(a.bed.dc == b.bed.dc);
    an_pore_network_free(&a);
    an_pore_network_free(&b);
    an_csd_options o = AN_CSD_OPTIONS_INIT;
    o.cylinder = 1;
    CHECK(an_pore_network_build(&p, &o, &a, &err) == CORE_EINVAL);
    CHECK_CONTAINS(err.msg, "radius");
    p.n = 3;
    CHECK(an_pore_network_build(&p, NULL, &a, &err) == CORE_EINVAL);
    CHECK_CONTAINS(err.msg, "at least 4");
    p.n = 300;
    an_packing_free(&p);
}
