/*
 * test_analysis_cells.c - Laguerre (radical) cells against Debian's voro++
 * (-r) on a 1,000-sphere polydisperse packing, walls and periodic; exact
 * lattice cells.
 */
#include "analysis.h"
#include "harness.h"

#include <stdlib.h>

static void random_packing(an_packing *p, uint64_t seed, size_t n, int periodic)
{
    core_rng rng;
    core_rng_init(&rng, seed, 3);
    core_error err;
    an_packing_init(p);
    for (int a = 0; a < 3; a++) {
        p->lo[a] = 0;
        p->hi[a] = 1;
        p->periodic[a] = periodic;
    }
    /* random sequential addition, radii 0.02..0.05, no overlap (periodic
     * distance when periodic) */
    while (p->n < n) {
        double r = core_rng_range(&rng, 0.01, 0.04), c[3];
        for (int a = 0; a < 3; a++)
            c[a] = periodic ? core_rng_range(&rng, 0, 1) : core_rng_range(&rng, r, 1 - r);
        int ok = 1;
        for (size_t i = 0; i < p->n && ok; i++) {
            double d[3] = {c[0] - p->x[i], c[1] - p->y[i], c[2] - p->z[i]}, d2 = 0;
            for (int a = 0; a < 3; a++) {
                if (periodic)
                    d[a] -= round(d[a]);
                d2 += d[a] * d[a];
            }
            ok = d2 > (r + p->r[i]) * (r + p->r[i]);
        }
        if (ok)
            CHECK(an_packing_add(p, c[0], c[1], c[2], r, 0, &err) == 0);
    }
}

/* p as voro++'s input, "id x y z r" lines, in the test's temporary folder. */
static int write_voro_input(const an_packing *p, const char *name, char *path, size_t size)
{
    snprintf(path, size, "%s/%s", th_tmp_dir(), name);
    FILE *f = fopen(path, "w");
    if (!f)
        return -1;
    for (size_t i = 0; i < p->n; i++)
        fprintf(f, "%zu %.17g %.17g %.17g %.17g\n", i + 1, p->x[i], p->y[i], p->z[i], p->r[i]);
    return fclose(f) == 0 ? 0 : -1;
}

/* Run voro++ -r on p; fills vol[n]; 0 on success. */
static int voro_volumes(const an_packing *p, int periodic, double *vol)
{
    char in[1200], cmd[3000], outp[1300];
    if (write_voro_input(p, periodic ? "pack1.txt" : "pack0.txt", in, sizeof in))
        return -1;
    snprintf(cmd, sizeof cmd, "voro++ -r %s -c '%%i %%v' 0 1 0 1 0 1 '%s'", periodic ? "-p" : "",
             in);
    if (system(cmd) != 0)
        return -1;
    snprintf(outp, sizeof outp, "%s.vol", in);
    FILE *f = fopen(outp, "r");
    if (!f)
        return -1;
    size_t id;
    double v;
    int got = 0;
    while (fscanf(f, "%zu %lf", &id, &v) == 2)
        if (id >= 1 && id <= p->n) {
            vol[id - 1] = v;
            got++;
        }
    fclose(f);
    return got == (int)p->n ? 0 : -1;
}

/* voro++ prints %g: 6 significant digits.  Agreement "to its printed
 * precision": our volume must round to within half a unit of its last
 * printed digit (relative 5e-7 .. 5e-6). */
static void compare_with_voro(int periodic)
{
    if (system("voro++ --version >/dev/null 2>&1") != 0) {
        CHECK_MSG(getenv("CI") == NULL, "CI lacks voro++");
        fprintf(stderr, "SKIPPED: voro++ is not installed\n");
        return;
    }
    an_packing p;
    random_packing(&p, 2016, 1000, periodic);
    an_cells cells;
    core_error err;
    double t0 = core_time_wall();
    CHECK_MSG(an_laguerre_cells(&p, &cells, &err) == 0, "%s", err.msg);
    double t1 = core_time_wall();
    double *vv = malloc(sizeof *vv * p.n);
    CHECK(voro_volumes(&p, periodic, vv) == 0);
    double worst = 0, worst_ulp = 0;
    size_t within_1e6 = 0;
    for (size_t i = 0; i < p.n; i++) {
        double rel = fabs(cells.volume[i] - vv[i]) / vv[i];
        /* half a unit in the 6th significant digit of voro++'s value */
        double half_ulp = 0.5 * pow(10.0, floor(log10(vv[i])) - 5);
        double in_ulps = fabs(cells.volume[i] - vv[i]) / half_ulp;
        if (rel > worst)
            worst = rel;
        if (in_ulps > worst_ulp)
            worst_ulp = in_ulps;
        within_1e6 += rel <= 1e-6;
        CHECK_MSG(in_ulps <= 1.0 + 1e-6, "cell %zu: %.9g vs voro++ %.6g", i + 1, cells.volume[i],
                  vv[i]);
    }
    fprintf(stderr,
            "%s: 1000 cells in %.3f s; max relative difference to voro++ %.3g "
            "(%.2f of its half last digit), %zu of 1000 within 1e-6\n",
            periodic ? "periodic" : "walls", t1 - t0, worst, worst_ulp, within_1e6);
    CHECK_NEAR(cells.total_volume, 1.0, 1e-12);
    an_cells_free(&cells);
    free(vv);
    an_packing_free(&p);
}

TEST(laguerre_volumes_equal_voro_plus_plus_with_walls)
{
    compare_with_voro(0);
}

TEST(laguerre_volumes_equal_voro_plus_plus_periodic)
{
    compare_with_voro(1);
}

/* The same cells from voro++'s library at full precision (voro_exact.cc,
 * built when Debian's voro++-dev is there): every cell volume within 1e-6
 * relative, the criterion, which the command's six printed digits
 * cannot show.  Returns 0 and fills vol[n], 1 when the oracle is not
 * built (skipped; an error under CI), -1 on failure. */
static int voro_exact_volumes(const an_packing *p, int periodic, double *vol)
{
#ifndef SUFFSIM_VORO_EXACT
    (void)p, (void)periodic, (void)vol;
    CHECK_MSG(getenv("CI") == NULL, "CI lacks voro++-dev (the exact voro++ oracle)");
    fprintf(stderr, "SKIPPED: voro_exact not built (voro++-dev missing)\n");
    return 1;
#else
    char in[1200], cmd[3000];
    if (write_voro_input(p, periodic ? "exact1.txt" : "exact0.txt", in, sizeof in))
        return -1;
    snprintf(cmd, sizeof cmd, "'%s' %s '%s'", SUFFSIM_VORO_EXACT, periodic ? "-p" : "", in);
    FILE *o = popen(cmd, "r");
    if (!o)
        return -1;
    size_t id;
    double v;
    size_t got = 0;
    while (fscanf(o, "%zu %lf", &id, &v) == 2)
        if (id >= 1 && id <= p->n && v > 0) {
            vol[id - 1] = v;
            got++;
        }
    return pclose(o) == 0 && got == p->n ? 0 : -1;
#endif
}

static void compare_with_voro_exact(const an_packing *p, int periodic, const char *what)
{
    double *vv = malloc(sizeof *vv * p->n);
    int rc = voro_exact_volumes(p, periodic, vv);
    CHECK(rc >= 0);
    if (rc == 0) {
        an_cells cells;
        core_error err;
        CHECK_MSG(an_laguerre_cells(p, &cells, &err) == 0, "%s", err.msg);
        double worst = 0;
        for (size_t i = 0; i < p->n; i++) {
            double rel = fabs(cells.volume[i] - vv[i]) / vv[i];
            worst = fmax(worst, rel);
            CHECK_MSG(rel <= 1e-6, "cell %zu: %.17g vs voro++ %.17g (relative %.3g)", i + 1,
                      cells.volume[i], vv[i], rel);
        }
        fprintf(stderr, "%s: %zu cells, max relative difference to voro++'s library %.3g\n", what,
                p->n, worst);
        an_cells_free(&cells);
    }
    free(vv);
}

TEST(laguerre_volumes_equal_voro_library_to_1e_6_with_walls)
{
    an_packing p;
    random_packing(&p, 2016, 1000, 0);
    compare_with_voro_exact(&p, 0, "walls");
    an_packing_free(&p);
}

TEST(laguerre_volumes_equal_voro_library_to_1e_6_periodic)
{
    an_packing p;
    random_packing(&p, 2016, 1000, 1);
    compare_with_voro_exact(&p, 1, "periodic");
    an_packing_free(&p);
}

TEST(laguerre_cells_of_a_simple_cubic_lattice_are_cubes)
{
    an_packing p;
    core_error err;
    an_packing_init(&p);
    const int n = 4;
    const double d = 0.25;
    for (int i = 0; i < n; i++)
        for (int j = 0; j < n; j++)
            for (int k = 0; k < n; k++)
                CHECK(an_packing_add(&p, (i + 0.5) * d, (j + 0.5) * d, (k + 0.5) * d, d / 2, 0,
                                     &err) == 0);
    for (int a = 0; a < 3; a++) {
        p.lo[a] = 0;
        p.hi[a] = 1;
        p.periodic[a] = 1;
    }
    an_cells c;
    CHECK(an_laguerre_cells(&p, &c, &err) == 0);
    for (size_t i = 0; i < c.n; i++) {
        CHECK_NEAR(c.volume[i], d * d * d, 1e-15);
        CHECK_NEAR(c.porosity[i], 1 - M_PI / 6, 1e-12);
    }
    CHECK_NEAR(c.cov_porosity, 0, 1e-9);
    an_cells_free(&c);
    /* a big and a small sphere: the radical plane moves towards the small one */
    an_packing q;
    an_packing_init(&q);
    CHECK(an_packing_add(&q, 0.3, 0.5, 0.5, 0.2, 0, &err) == 0);
    CHECK(an_packing_add(&q, 0.7, 0.5, 0.5, 0.1, 0, &err) == 0);
    for (int a = 0; a < 3; a++)
        q.hi[a] = 1;
    CHECK(an_laguerre_cells(&q, &c, &err) == 0);
    /* plane at x with (x-0.3)^2 - 0.04 = (x-0.7)^2 - 0.01: x = 0.5 + 0.03/0.8 */
    CHECK_NEAR(c.volume[0], 0.5 + 0.03 / 0.8, 1e-14);
    CHECK_NEAR(c.volume[1], 0.5 - 0.03 / 0.8, 1e-14);
    an_cells_free(&c);
    q.x[0] = 1.5;
    CHECK(an_laguerre_cells(&q, &c, &err) == CORE_EINVAL);
    an_packing_free(&q);
    an_packing_free(&p);
}

TEST(laguerre_cells_of_a_coarse_grain_among_fines_equal_voro_plus_plus)
{
    /* widely graded: one sphere of radius 0.15 among 1500 of 0.008..0.02;
     * the coarse cell has hundreds of faces */
    if (system("voro++ --version >/dev/null 2>&1") != 0) {
        fprintf(stderr, "SKIPPED: voro++ is not installed\n");
        return;
    }
    an_packing p;
    core_error err;
    core_rng rng;
    core_rng_init(&rng, 7, 7);
    an_packing_init(&p);
    CHECK(an_packing_add(&p, 0.5, 0.5, 0.5, 0.15, 0, &err) == 0);
    for (int a = 0; a < 3; a++)
        p.hi[a] = 1;
    while (p.n < 1500) {
        double r = core_rng_range(&rng, 0.008, 0.02), c[3];
        for (int a = 0; a < 3; a++)
            c[a] = core_rng_range(&rng, r, 1 - r);
        int ok = 1;
        for (size_t i = 0; i < p.n && ok; i++) {
            double dx = c[0] - p.x[i], dy = c[1] - p.y[i], dz = c[2] - p.z[i];
            ok = dx * dx + dy * dy + dz * dz > (r + p.r[i]) * (r + p.r[i]);
        }
        if (ok)
            CHECK(an_packing_add(&p, c[0], c[1], c[2], r, 1, &err) == 0);
    }
    an_cells c;
    CHECK_MSG(an_laguerre_cells(&p, &c, &err) == 0, "%s", err.msg);
    double *vv = malloc(sizeof *vv * p.n);
    CHECK(voro_volumes(&p, 0, vv) == 0);
    for (size_t i = 0; i < p.n; i++) {
        double half_ulp = 0.5 * pow(10.0, floor(log10(vv[i])) - 5);
        CHECK_MSG(fabs(c.volume[i] - vv[i]) <= half_ulp * (1 + 1e-6), "cell %zu: %.9g vs %.6g",
                  i + 1, c.volume[i], vv[i]);
    }
    CHECK_NEAR(c.total_volume, 1.0, 1e-12);
    an_cells_free(&c);
    free(vv);
    an_packing_free(&p);
}
