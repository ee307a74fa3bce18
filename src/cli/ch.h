/*
 * ch.h - private to `suffsim ch` (cmd_ch.c, ch_image.c, ch_packing.c): the
 * parsed command line and the two paths it leads to, an image (or a TIFF
 * stack) and a sphere packing's sections.
 */
#ifndef SUFFSIM_CLI_CH_H
#define SUFFSIM_CLI_CH_H

#include "analysis.h"

#include <stdint.h>

typedef struct ch_args {
    const char *file;
    const char *packing, *sections_dir;
    double scale, spacing_mm, px_per_dmax;
    int px, axis, supersample, cells, cube, cylinder, box;
    double cyl[3]; /* centre x, y and radius, mm */
    /* the region analysed: where it came from, and the run's container */
    char region_source[1200];
    int from_run;
    double container_d, container_h; /* m; h 0 when the run file has none */
    /* the run's measure.sections and PSD D_max, from its ID.h5 (run_params
     * 1 when read); the options given on the command line (given_*) win */
    int run_params, given_ppd, given_div, given_spacing, given_compat, given_fractions;
    double run_dmax, run_spacing_dmax; /* m; in D_max */
    char run_params_source[1200];
    uint64_t fractions;
    int json, otsu;
    an_binarize_options bin;
    an_ch_options ch;
    char params_store[256];
} ch_args;

/* `suffsim ch IMAGE`: C_H of an image, or of every page of a TIFF stack
 * (ch_image.c); an exit code. */
int ch_run_image(ch_args *a);
/* `suffsim ch --packing FILE`: C_H of the sections of a packing
 * (ch_packing.c); an exit code. */
int ch_run_packing(ch_args *a);

#endif
