/*
 * ch.h - private to `suffsim ch` (cmd_ch.c, ch_image.c, ch_packing.c): the
 * parsed command line and the two paths it leads to, an image (or a TIFF
 * stack) and a sphere packing's sections.
 */
#ifndef SUFFSIM_CLI_CH_H
#define SUFFSIM_CLI_CH_H

#include "analysis.h"

#include <stdint.h>

#define CH_MAX_ANGLES 361 /* --rotate A:B:STEP at most this many angles */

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
    /* --3d: C_H of j x j x j sub-volumes (ch_3d.c) */
    int three_d, given_conn;
    double voxel_mm, dmax_mm; /* a stack's voxel side and D_max (0: not given) */
    const char *write_tiff;
    /* --rotate: C_H of the image turned by each angle (degrees) */
    int nrot;
    double rot[CH_MAX_ANGLES];
} ch_args;

/* `suffsim ch IMAGE`: C_H of an image, or of every page of a TIFF stack
 * (ch_image.c); an exit code. */
int ch_run_image(ch_args *a);
/* A page of an image binarised as a's options say (Otsu's level of the page,
 * or the global one): img is created here, *level the threshold used
 * (ch_image.c; also for the slices of --3d). */
int ch_binarize(const ch_args *a, int w, int h, const uint16_t *px, unsigned maxval, an_image *img,
                double *level, core_error *err);
/* err's message prefixed with the file and, after the first, the page. */
int ch_page_error(core_error *err, int rc, const char *name, int page);
/* `suffsim ch --packing FILE`: C_H of the sections of a packing
 * (ch_packing.c); an exit code. */
int ch_run_packing(ch_args *a);

/* Any packing file read into p (initialised here; empty on error): a
 * LIGGGHTS/LAMMPS text dump (the last snapshot, its BOX BOUNDS), lines
 * 'x y z r [F]' (F 1-based), or a run's HDF5 file (a name ending in .h5 or
 * .hdf5, or the HDF5 signature: its last frame, io_h5run_read_frame, with
 * the fractions as stored, 0-based), the last two in the spheres' bounding
 * box.  Lengths are multiplied by scale (1 for SI files, run files are).
 * Errors name the file (and the line, or the frame's group or dataset). */
int cli_packing_read(const char *path, double scale, an_packing *p, core_error *err);
/* The packing of --packing FILE read (cli_packing_read), the region
 * analysed and the section options it brings (a run's dump or run file
 * RESULTS/ID.dump, ID.h5: the run's container from ID.result and its
 * parameters from ID.h5), as ch_run_packing uses them; also for --3d. */
int ch_packing_open(ch_args *a, an_packing *p, double lo[3], double hi[3], an_section_options *so,
                    core_error *err);
/* `suffsim ch --3d`: 3D C_H of a packing's voxels or of an image stack (a
 * multi-page TIFF or a directory of PNG slices) (ch_3d.c); an exit code. */
int ch_run_3d(ch_args *a);
/* The --json member "fractions" of --packing and --3d: "all" or the list. */
struct io_json;
void ch_json_fractions(struct io_json *j, uint64_t fractions);

#endif
