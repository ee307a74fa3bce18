/*
 * bench_analysis.c - throughput of the homogeneity analysis (issue 5):
 *   1. labelling + C_H (u = 5, number/porosity/diameter) of a 2048 x 2048
 *      section-like image, one core: images per second (target >= 100);
 *   2. voxelising 100k spheres into 512^3 voxels and writing every z section
 *      as a 1-bit PNG: seconds (target < 2);
 *   3. the pore network (issue 17) of 10^5 spheres - the regular
 *      triangulation, every pore and constriction, D_c* of every window -
 *      one core: seconds (target < 30).  The spheres sit on a face-centred
 *      cubic lattice moved at random by up to a tenth of the spacing, radii
 *      uniform over 0.5..1 of what keeps neighbours apart: no two overlap,
 *      no four are co-spherical, solid fraction about 0.3.
 * Prints medians over repetitions.  --smoke runs tiny sizes (a CI check that
 * the code paths work, not a measurement).
 *
 *   bench_analysis [--smoke] [--reps N] [--out DIR]
 */
#include "analysis.h"
#include "io.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

static int cmp_double(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return x < y ? -1 : x > y;
}

static double median(double *v, int n)
{
    qsort(v, (size_t)n, sizeof *v, cmp_double);
    return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

/* Overlapping random disks, radii 4..40 px, to about half the area: a
 * section-like image with ~1-2 thousand components. */
static void section_like(an_image *img, uint64_t seed)
{
    core_rng rng;
    core_rng_init(&rng, seed, 9);
    double area = 0, target = 0.5 * img->w * img->h;
    while (area < target) {
        double r = core_rng_range(&rng, 4, 40), cx = core_rng_range(&rng, 0, img->w),
               cy = core_rng_range(&rng, 0, img->h);
        for (int y = (int)fmax(0, cy - r); y <= (int)fmin(img->h - 1, cy + r); y++) {
            double hw = r * r - (y - cy) * (y - cy);
            if (hw < 0)
                continue;
            hw = sqrt(hw);
            int x0 = (int)fmax(0, ceil(cx - hw)), x1 = (int)fmin(img->w - 1, floor(cx + hw));
            if (x1 >= x0)
                memset(img->px + (size_t)y * img->w + x0, 1, (size_t)(x1 - x0 + 1));
        }
        area += M_PI * r * r * 0.8;
    }
}

static int bench_ch(int side, int reps, double *per_s)
{
    an_image img;
    core_error err;
    if (an_image_create(&img, side, side, &err))
        return 1;
    section_like(&img, 1);
    an_regions rs;
    an_regions_init(&rs);
    an_label(&img, 8, NULL, &rs, &err);
    an_ch_result res;
    an_ch_workspace *ws;
    if (an_ch_workspace_create(&ws, &err))
        return 1;
    double *t = malloc(sizeof *t * (size_t)reps), *c = malloc(sizeof *c * (size_t)reps);
    if (!t || !c) {
        fprintf(stderr, "out of memory\n");
        free(t);
        free(c);
        an_ch_workspace_destroy(ws);
        return 1;
    }
    for (int r = 0; r < reps; r++) {
        double t0 = core_time_wall(), c0 = core_time_cpu();
        if (an_ch_compute_ws(ws, &img, NULL, &res, &err)) {
            fprintf(stderr, "C_H failed: %s\n", err.msg);
            free(t);
            free(c);
            an_ch_workspace_destroy(ws);
            return 1;
        }
        t[r] = core_time_wall() - t0;
        c[r] = core_time_cpu() - c0;
    }
    double m = median(t, reps), mc = median(c, reps);
    *per_s = 1.0 / m;
    printf("ch: %d x %d px, solid %.3f, %zu components, u = 5: median %.3f ms wall (%.3f ms CPU) "
           "per image = %.1f images/s wall, %.1f by CPU time (C_H j=5: %.4f %%)\n",
           side, side, an_image_solid_fraction(&img), rs.n, m * 1e3, mc * 1e3, *per_s, 1.0 / mc,
           res.div[4].ch);
    an_ch_workspace_destroy(ws);
    free(t);
    free(c);
    an_regions_free(&rs);
    an_image_destroy(&img);
    return 0;
}

static int bench_voxels(size_t nsph, int nvox, int reps, const char *dir, double *sec)
{
    an_packing p;
    core_error err;
    core_rng rng;
    core_rng_init(&rng, 5, 5);
    an_packing_init(&p);
    double rm = cbrt(0.6 / (nsph * 4.0 / 3.0 * M_PI));
    for (size_t i = 0; i < nsph; i++)
        if (an_packing_add(&p, core_rng_uniform(&rng), core_rng_uniform(&rng),
                           core_rng_uniform(&rng), rm * core_rng_range(&rng, 0.6, 1.4),
                           (int)(i % 3), &err))
            return 1;
    for (int a = 0; a < 3; a++) {
        p.lo[a] = 0;
        p.hi[a] = 1;
    }
    double *t = malloc(sizeof *t * (size_t)reps), *tw = malloc(sizeof *tw * (size_t)reps);
    double *tc = malloc(sizeof *tc * (size_t)reps);
    double solid = 0;
    for (int r = 0; r < reps; r++) {
        double t0 = core_time_wall(), c0 = core_time_cpu(), wsum = 0;
        an_grid g;
        an_slicer *s;
        an_image img;
        if (an_grid_make(p.lo, p.hi, 0, 0, nvox, &g, &err) ||
            an_slicer_create(&p, &g, NULL, &s, &err) ||
            an_image_create(&img, g.n[0], g.n[1], &err)) {
            fprintf(stderr, "voxels: %s\n", err.msg);
            return 1;
        }
        for (int k = 0; k < an_slicer_count(s); k++) {
            char path[1200];
            an_slicer_render(s, k, &img, &err);
            if (r == 0 && k == an_slicer_count(s) / 2) /* one layer, outside the hot path */
                solid = an_image_solid_fraction(&img);
            snprintf(path, sizeof path, "%s/z%04d.png", dir, k);
            double w0 = core_time_wall();
            if (io_png_write_gray(path, img.w, img.h, img.px, 1, 1, &err)) {
                fprintf(stderr, "%s\n", err.msg);
                return 1;
            }
            wsum += core_time_wall() - w0;
        }
        an_image_destroy(&img);
        an_slicer_destroy(s);
        t[r] = core_time_wall() - t0;
        tc[r] = core_time_cpu() - c0;
        tw[r] = wsum;
    }
    *sec = median(t, reps);
    double cpu = median(tc, reps);
    printf("voxels: %zu spheres -> %d^3 voxels, %d z sections written as 1-bit PNG: median %.3f s "
           "wall (%.3f s CPU), of which PNG writing %.3f s wall (mid-layer solid fraction %.3f)\n",
           nsph, nvox, nvox, *sec, cpu, median(tw, reps), solid);
    free(tc);
    free(t);
    free(tw);
    an_packing_free(&p);
    return 0;
}

static int bench_csd(int cells, int reps, double *sec)
{
    an_packing p;
    core_error err;
    core_rng rng;
    core_rng_init(&rng, 7, 7);
    an_packing_init(&p);
    static const double basis[4][3] = {{0, 0, 0}, {0.5, 0.5, 0}, {0.5, 0, 0.5}, {0, 0.5, 0.5}};
    double a = 1.0 / cells, jit = 0.1 * a, rmax = 0.5 * (a / sqrt(2.0) - 2 * jit);
    for (int i = 0; i < cells; i++)
        for (int j = 0; j < cells; j++)
            for (int k = 0; k < cells; k++)
                for (int b = 0; b < 4; b++) {
                    double c[3] = {i + basis[b][0] + 0.25, j + basis[b][1] + 0.25,
                                   k + basis[b][2] + 0.25};
                    if (an_packing_add(&p, c[0] * a + core_rng_range(&rng, -jit, jit),
                                       c[1] * a + core_rng_range(&rng, -jit, jit),
                                       c[2] * a + core_rng_range(&rng, -jit, jit),
                                       rmax * core_rng_range(&rng, 0.5, 1.0), 0, &err))
                        return 1;
                }
    for (int q = 0; q < 3; q++) {
        p.lo[q] = 0;
        p.hi[q] = 1;
    }
    double *t = malloc(sizeof *t * (size_t)reps);
    an_pore_network net;
    memset(&net, 0, sizeof net);
    for (int r = 0; r < reps; r++) {
        double c0 = core_time_cpu();
        if (an_pore_network_build(&p, NULL, &net, &err)) {
            fprintf(stderr, "csd: %s\n", err.msg);
            return 1;
        }
        t[r] = core_time_cpu() - c0;
        if (r + 1 < reps)
            an_pore_network_free(&net);
    }
    *sec = median(t, reps);
    printf("csd: %zu spheres -> %zu tetrahedra, %zu faces (%zu in the graph), %zu windows, "
           "bed D_c* / D_max %.4f: median %.3f s CPU\n",
           p.n, net.ntets, net.nfaces, net.nfaces_ok, net.nwin, net.bed.dc / net.dmax, *sec);
    an_pore_network_free(&net);
    free(t);
    an_packing_free(&p);
    return 0;
}

int main(int argc, char **argv)
{
    int smoke = 0, reps = 0;
    const char *dir = NULL;
    for (int i = 1; i < argc; i++) {
        if (!strcmp(argv[i], "--smoke"))
            smoke = 1;
        else if (!strcmp(argv[i], "--reps") && i + 1 < argc)
            reps = atoi(argv[++i]);
        else if (!strcmp(argv[i], "--out") && i + 1 < argc)
            dir = argv[++i];
        else {
            fprintf(stderr, "usage: bench_analysis [--smoke] [--reps N] [--out DIR]\n");
            return 2;
        }
    }
    char tmp[512];
    if (!dir) {
        snprintf(tmp, sizeof tmp, "%s/suffsim-bench-XXXXXX",
                 getenv("TMPDIR") ? getenv("TMPDIR") : "/tmp");
        if (!mkdtemp(tmp)) {
            perror("mkdtemp");
            return 1;
        }
        dir = tmp;
    }
    double per_s, sec;
    if (bench_ch(smoke ? 256 : 2048, reps ? reps : smoke ? 3 : 31, &per_s))
        return 1;
    if (bench_voxels(smoke ? 2000 : 100000, smoke ? 64 : 512,
                     reps    ? reps
                     : smoke ? 1
                             : 5,
                     dir, &sec))
        return 1;
    double csd_s;
    if (bench_csd(smoke ? 6 : 30, reps ? reps : smoke ? 1 : 3, &csd_s)) /* 4 * 30^3 = 108,000 */
        return 1;
    if (dir == tmp) {
        char cmd[600];
        snprintf(cmd, sizeof cmd, "rm -rf '%s'", tmp);
        if (system(cmd) != 0)
            fprintf(stderr, "could not remove %s\n", tmp);
    }
    if (!smoke)
        printf("targets: >= 100 images/s (%s), < 2 s (%s), csd < 30 s (%s)\n",
               per_s >= 100 ? "met" : "NOT met", sec < 2 ? "met" : "NOT met",
               csd_s < 30 ? "met" : "NOT met");
    return 0;
}
