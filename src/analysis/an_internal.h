/*
 * an_internal.h - private to src/analysis: run-length encoded images and the
 * run-based labeller shared by label.c (whole images) and ch.c (sub-images).
 */
#ifndef SUFFSIM_AN_INTERNAL_H
#define SUFFSIM_AN_INTERNAL_H

#include "analysis.h"

/* The solid runs of every row of an image: row y holds runs
 * [row_start[y], row_start[y+1]), run i covering columns [s[i], e[i]). */
typedef struct an_runs {
    int w, h;
    int32_t *row_start; /* h + 1 entries */
    int row_cap;
    int32_t *s, *e;
    size_t n, cap;
} an_runs;

/* Encode img into runs, reusing its buffers: runs must be zeroed before the
 * first use and freed with an_runs_free (also after a failure). */
int an_runs_build(const an_image *img, an_runs *runs, core_error *err);
void an_runs_free(an_runs *runs);

/* Work space of the labeller, reused between windows. */
typedef struct an_labeller {
    size_t cap;
    int32_t *s, *e, *parent, *lab;
    int32_t *wrow; /* window row -> first local run, h + 1 entries */
    int wrow_cap;
    /* per-region integer moment sums (exact) */
    int64_t *acc; /* 6 per region: A, Sx, Sy, Sxx, Syy, Sxy */
    size_t acc_cap;
    int64_t *p1, *p2; /* prefix sums of x and x^2, x = 0..pcap */
    int pcap;
    int area_only; /* set: only the area (and first pixel) of regions is filled,
                    * centroid and moments are 0 (see an_ch_param.needs) */
} an_labeller;

void an_labeller_init(an_labeller *lb);
void an_labeller_free(an_labeller *lb);
/* Label the solid runs inside the window (x0, y0, w, h) of the image the runs
 * come from; components are cut at the window's border.  Moments are in the
 * window's 1-based coordinates.  out is reset and filled. */
int an_label_window(const an_runs *runs, int x0, int y0, int w, int h, int conn, an_labeller *lb,
                    an_regions *out, core_error *err);

/* The root of i's set in a union-find forest (path halving): the 2D
 * labeller (label.c) and the 3D one (ch3d.c). */
static inline int32_t uf_find(int32_t *parent, int32_t i)
{
    while (parent[i] != i) {
        parent[i] = parent[parent[i]];
        i = parent[i];
    }
    return i;
}

/* C_H (eq. 5.5) of one division from its parameters' values over nsub
 * sub-images or sub-volumes, vals[p * nsub + i] (normalised in place): the
 * one implementation behind the 2D (ch.c) and 3D (ch3d.c) statistics. */
void an_ch_from_values(double *vals, int np, int nsub, an_ch_division *d);

#endif
