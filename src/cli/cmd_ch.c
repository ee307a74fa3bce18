/*
 * cmd_ch.c - `suffsim ch IMAGE ...`: the coefficient of homogeneity C_H of a
 * photograph or section image (thesis chapter 5, appendix C.2/C.3): grey
 * conversion, global or Otsu threshold, polarity, speck removal and hole
 * filling, then C_H per division j = 1..u.  PNG, JPEG and TIFF are read
 * (io_image_read_pages); a multi-page TIFF is a stack: C_H per page, then
 * mean and COV over the pages.  With --packing, the sections of a sphere
 * packing, in the region of the run's container when the file is a run's
 * dump or run file (ID.h5).  The --json objects are documented in docs/analysis.md ("format":
 * "suffsim.ch/1", "suffsim.ch-stack/1", "suffsim.ch-packing/1"), only ever
 * extended.
 *
 * This file: the help and the options; the image path is ch_image.c, the
 * packing path ch_packing.c, their shared declarations ch.h.
 */
#include "analysis.h"
#include "ch.h"
#include "cli.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

static void help(FILE *out)
{
    fprintf(
        out,
        "usage: suffsim ch IMAGE [--particles bright|dark] [--threshold T|otsu]\n"
        "                  [--max-div N] [--params LIST] [--compat matlab] [--conn 4|8]\n"
        "                  [--min-area PX] [--fill-holes] [--rotate DEG|A,B,..|FROM:TO:STEP]\n"
        "                  [--json]\n\n"
        "Coefficient of homogeneity C_H of an image (Salehi Sadaghiani 2016, sec. 5.5,\n"
        "appendix C.3), for j x j sub-images, j = 1..N.  IMAGE: PNG, JPEG or TIFF (8 or\n"
        "16 bit, told by the file's first bytes); a multi-page TIFF is a stack of\n"
        "sections: C_H of every page, then per j the mean and COV over the pages.\n\n"
        "  --particles P    bright (default; suffsim's own sections) or dark (the MATLAB\n"
        "                   program's polarity: particles dark on a bright background)\n"
        "  --threshold T    grey level in [0,1] (default 0.5, im2bw) or 'otsu' (per page)\n"
        "  --max-div N      largest division u (default 5)\n"
        "  --params LIST    comma-separated C_H parameters (default number,porosity,diameter);\n"
        "                   known: number porosity diameter distance orientation\n"
        "                   eccentricity fractal\n"
        "  --compat matlab  reproduce the MATLAB program's quirks (docs/analysis.md)\n"
        "  --conn 4|8       pixel connectivity (default 8)\n"
        "  --min-area PX    remove particles of fewer pixels (bwareaopen; C.2 used 140/400)\n"
        "  --fill-holes     fill pores enclosed by a particle (imfill 'holes')\n"
        "  --rotate ANGLES  C_H of the image turned by each angle (degrees, counter-\n"
        "                   clockwise; the largest square inside it at that angle), and\n"
        "                   per j the least, greatest, spread and mean over the angles\n"
        "  --json           one JSON object (docs/analysis.md) instead of a table\n\n"
        "usage: suffsim ch --packing FILE [--scale S] [--axis x|y|z] [--px-per-dmax N | --px N]\n"
        "                  [--spacing-mm MM] [--fractions LIST] [--supersample S]\n"
        "                  [--box | --cylinder-mm CX,CY,R] [--cube] [--sections-dir DIR]\n"
        "                  [--cells] [C_H options] [--json]\n\n"
        "C_H of the sections of a sphere packing (thesis sec. 5.5): sections every\n"
        "D_max/2 (or --spacing-mm), C_H per section and division, mean and COV of C_H over\n"
        "the sections with the quality class of Table 5.1 (Phoon 2008).\n\n"
        "  --packing FILE   a LIGGGHTS/LAMMPS dump (ITEM: ATOMS ... x y z ... radius; the\n"
        "                   last snapshot, BOX BOUNDS pp = periodic), lines 'x y z r [F]',\n"
        "                   or a run's HDF5 file RESULTS/ID.h5 (a name ending in .h5 or\n"
        "                   the HDF5 signature): its last frame (metres; fraction 0 = F1)\n"
        "  --scale S        multiply the file's lengths by S to get metres (default 1;\n"
        "                   0.001 for mm)\n"
        "  --axis A         sections perpendicular to x, y or z (default z)\n"
        "  --px-per-dmax N  resolution in pixels per D_max (default 20); --px N instead\n"
        "                   gives N pixels across the box (the thesis used 100)\n"
        "  --spacing-mm MM  distance between sections (default D_max/2)\n"
        "  --fractions LIST only these fractions (1-based, e.g. 1,2,3 = skeleton F1..3)\n"
        "  --supersample S  S x S samples per pixel, solid by majority\n"
        "  --sections-dir D write every section as D/section_<axis><layer>.png (1-bit);\n"
        "                   D is created when missing\n"
        "  --cells          add the Laguerre (radical) cell porosity and its COV\n\n"
        "The region analysed (default: the run's container):\n"
        "  a run's dump (results/STUDY/ID.dump of `output.dump: liggghts`) or run file\n"
        "                   (ID.h5) whose result file ID.result names a cylinder\n"
        "                   container: the largest square prism inside that cylinder (axis\n"
        "                   z through x = y = 0), from the floor z = 0 to the bed height, as\n"
        "                   the run's own sections; and the run file ID.h5 gives the run's\n"
        "                   section parameters (D_max of its PSD, px_per_dmax,\n"
        "                   spacing_dmax, max_div, compat and fractions of\n"
        "                   measure.sections; options given here win), so that the C_H is\n"
        "                   the run's own (axis z)\n"
        "                   a run's periodic dump (MFBA): its box, the run's container,\n"
        "                   with the run's section parameters of ID.h5 likewise; an MFBA\n"
        "                   run file: the periodic cube of ID.result's mfba.box_side\n"
        "                   any other file: its BOX BOUNDS (the spheres' bounding box for\n"
        "                   'x y z r' lines and run files)\n"
        "  --box            the file's BOX BOUNDS even for a run's dump\n"
        "  --cylinder-mm CX,CY,R  the largest square prism inside this z-axis cylinder\n"
        "                   (centre and radius in mm, z over the packing's height)\n"
        "  --cube           the largest cube (side min(R sqrt 2, height), centred) instead\n"
        "                   of the square prism; needs a cylinder: --cylinder-mm or a run's\n"
        "                   cylinder container (an error otherwise)\n\n"
        "usage: suffsim ch --3d --packing FILE [packing options] [--write-tiff FILE]\n"
        "       suffsim ch --3d STACK --voxel-mm MM [--dmax-mm MM] [--particles P]\n"
        "                  [--threshold T|otsu]   (both: [--max-div N] [--params LIST]\n"
        "                  [--conn 6|26] [--json])\n\n"
        "3D C_H (issue 17): the cube at the volume's corner divided into j x j x j\n"
        "sub-volumes; per sub-volume the particles whose centroid lies in it, its\n"
        "porosity and their mean volume-equivalent diameter (docs/analysis.md).\n"
        "  --packing FILE   the packing's voxels (z layers at the 2D sections' grid; the\n"
        "                   region, --px-per-dmax, --px, --fractions as above); the\n"
        "                   particles are its spheres\n"
        "  STACK            a multi-page TIFF or a directory of PNG slices (by name),\n"
        "                   page = z, binarised as an IMAGE; the particles are the\n"
        "                   connected components of the solid voxels\n"
        "  --voxel-mm MM    a stack's voxel side (required)\n"
        "  --dmax-mm MM     a stack's D_max: sides also in D_max\n"
        "  --conn 6|26      voxel connectivity of a stack's labelling (default 26)\n"
        "  --write-tiff F   also write the packing's voxels as a multi-page 8-bit TIFF\n");
}

static int parse_int(const char *s, long lo, long hi, long *out)
{
    char *end;
    long v = strtol(s, &end, 10);
    if (!*s || *end || v < lo || v > hi)
        return -1;
    *out = v;
    return 0;
}

/* n numbers separated by commas ("CX,CY,R"), nothing after the last. */
static int parse_doubles(const char *s, double *out, int n)
{
    for (int k = 0; k < n; k++) {
        char *end;
        out[k] = strtod(s, &end);
        if (end == s || *end != (k + 1 < n ? ',' : '\0'))
            return -1;
        s = end + 1;
    }
    return 0;
}

/* The options of the packing mode; 1 if o was one of them (ex = exit code). */
static int parse_packing_opt(ch_args *a, const char *o, const char *v, int *i, int *ex)
{
    char *end;
    long n = 0;
    *ex = CLI_EXIT_OK;
    if (strcmp(o, "--packing") == 0) {
        a->packing = v;
    } else if (strcmp(o, "--sections-dir") == 0) {
        a->sections_dir = v;
    } else if (strcmp(o, "--cylinder-mm") == 0) {
        if (parse_doubles(v, a->cyl, 3) || !(a->cyl[2] > 0))
            *ex = cli_usage_error("ch", "--cylinder-mm: CX,CY,R in mm, not '%s'", v);
        a->cylinder = 1;
    } else if (strcmp(o, "--scale") == 0) {
        a->scale = strtod(v, &end);
        if (*end || !(a->scale > 0))
            *ex = cli_usage_error("ch", "--scale: a positive factor, not '%s'", v);
    } else if (strcmp(o, "--spacing-mm") == 0) {
        a->spacing_mm = strtod(v, &end);
        a->given_spacing = 1;
        if (*end || !(a->spacing_mm > 0))
            *ex = cli_usage_error("ch", "--spacing-mm: a positive length, not '%s'", v);
    } else if (strcmp(o, "--px-per-dmax") == 0) {
        a->px_per_dmax = strtod(v, &end);
        a->given_ppd = 1;
        if (*end || !(a->px_per_dmax >= 1 && a->px_per_dmax <= 10000))
            *ex = cli_usage_error("ch", "--px-per-dmax: 1..10000, not '%s'", v);
    } else if (strcmp(o, "--px") == 0) {
        if (parse_int(v, 1, 100000, &n))
            *ex = cli_usage_error("ch", "--px: pixels across the box, not '%s'", v);
        a->px = (int)n;
        a->given_ppd = 1;
    } else if (strcmp(o, "--supersample") == 0) {
        if (parse_int(v, 1, 16, &n))
            *ex = cli_usage_error("ch", "--supersample: 1..16, not '%s'", v);
        a->supersample = (int)n;
    } else if (strcmp(o, "--axis") == 0) {
        if (strlen(v) != 1 || v[0] < 'x' || v[0] > 'z')
            *ex = cli_usage_error("ch", "--axis: x, y or z, not '%s'", v);
        a->axis = v[0] - 'x';
    } else if (strcmp(o, "--fractions") == 0) {
        char buf[256];
        snprintf(buf, sizeof buf, "%s", v);
        a->given_fractions = 1;
        for (char *t = strtok(buf, ","); t; t = strtok(NULL, ",")) {
            if (parse_int(t, 1, 64, &n)) {
                *ex = cli_usage_error("ch", "--fractions: 1-based fraction numbers, not '%s'", t);
                break;
            }
            a->fractions |= 1ull << (n - 1);
        }
    } else {
        return 0;
    }
    (*i)++;
    return 1;
}

/* --rotate's angles: "DEG", "A,B,..." or "FROM:TO:STEP" (FROM, FROM + STEP,
 * ... up to TO, TO itself included when the steps reach it). */
static int parse_angles(const char *v, ch_args *a)
{
    char *end;
    a->nrot = 0;
    if (strchr(v, ':')) {
        double from = strtod(v, &end), to, step;
        if (*end != ':')
            return 1;
        to = strtod(end + 1, &end);
        if (*end != ':')
            return 1;
        step = strtod(end + 1, &end);
        if (*end || !isfinite(from) || !isfinite(to) || !(step > 0) || to < from)
            return 1;
        double n = floor((to - from) / step + 1e-9) + 1;
        if (n > CH_MAX_ANGLES)
            return 1;
        for (int k = 0; k < (int)n; k++)
            a->rot[a->nrot++] = from + step * k;
        return 0;
    }
    for (const char *p = v;;) {
        double x = strtod(p, &end);
        if (end == p || !isfinite(x) || a->nrot == CH_MAX_ANGLES)
            return 1;
        a->rot[a->nrot++] = x;
        if (*end == '\0')
            return 0;
        if (*end != ',')
            return 1;
        p = end + 1;
    }
}

/* What --3d takes and what only it takes. */
static int check_3d(ch_args *a)
{
    const char *only3d = a->voxel_mm > 0  ? "--voxel-mm"
                         : a->dmax_mm > 0 ? "--dmax-mm"
                         : a->write_tiff  ? "--write-tiff"
                                          : NULL;
    if (!a->three_d) {
        if (only3d)
            return cli_usage_error("ch", "%s is an option of --3d", only3d);
        if (a->ch.conn != 4 && a->ch.conn != 8)
            return cli_usage_error(
                "ch", "--conn %d is a 3D connectivity (--3d); images take 4 or 8", a->ch.conn);
        return CLI_EXIT_OK;
    }
    if (!a->given_conn)
        a->ch.conn = 26;
    if (a->ch.conn != 6 && a->ch.conn != 26)
        return cli_usage_error("ch", "--3d labels voxels with --conn 6 or 26, not %d", a->ch.conn);
    const char *not3d = a->ch.mode == AN_CH_MATLAB ? "--compat matlab"
                        : a->sections_dir          ? "--sections-dir"
                        : a->cells                 ? "--cells"
                        : a->spacing_mm > 0        ? "--spacing-mm"
                        : a->supersample > 1       ? "--supersample"
                        : a->axis != 2             ? "--axis"
                        : a->bin.min_area > 0      ? "--min-area"
                        : a->bin.fill_holes        ? "--fill-holes"
                                                   : NULL;
    if (not3d)
        return cli_usage_error("ch", "%s is not an option of --3d (docs/analysis.md, \"3D C_H\")",
                               not3d);
    if (a->file && !(a->voxel_mm > 0))
        return cli_usage_error("ch", "--3d of an image stack needs its voxel size: --voxel-mm MM");
    if (a->file && a->write_tiff)
        return cli_usage_error("ch", "--write-tiff writes a packing's voxels: not with a stack");
    if (a->packing && a->voxel_mm > 0)
        return cli_usage_error("ch", "--3d --packing takes its voxel size from --px-per-dmax or "
                                     "--px, not --voxel-mm");
    if (a->packing && a->dmax_mm > 0)
        return cli_usage_error("ch", "--dmax-mm is a stack's D_max; a packing has its own");
    return CLI_EXIT_OK;
}

static int parse_args(int argc, char **argv, ch_args *a)
{
    static const an_binarize_options bin0 = AN_BINARIZE_OPTIONS_INIT;
    static const an_ch_options ch0 = AN_CH_OPTIONS_INIT;
    memset(a, 0, sizeof *a);
    a->bin = bin0;
    a->ch = ch0;
    a->scale = 1.0;
    a->px_per_dmax = 20.0;
    a->axis = 2;
    a->supersample = 1;
    int ex;
    for (int i = 1; i < argc; i++) {
        const char *o = argv[i], *v = i + 1 < argc ? argv[i + 1] : NULL;
        long n;
        if (strcmp(o, "--json") == 0) {
            a->json = 1;
        } else if (strcmp(o, "--fill-holes") == 0) {
            a->bin.fill_holes = 1;
        } else if (strcmp(o, "--cells") == 0) {
            a->cells = 1;
        } else if (strcmp(o, "--cube") == 0) {
            a->cube = 1;
        } else if (strcmp(o, "--box") == 0) {
            a->box = 1;
        } else if (strcmp(o, "--3d") == 0) {
            a->three_d = 1;
        } else if (o[0] != '-' || !o[1]) {
            if (a->file)
                return cli_usage_error("ch", "one IMAGE at a time (found '%s' and '%s')", a->file,
                                       o);
            a->file = o;
        } else if (!v) {
            return cli_usage_error("ch", "%s needs a value", o);
        } else if (parse_packing_opt(a, o, v, &i, &ex)) {
            if (ex != CLI_EXIT_OK)
                return ex;
        } else if (strcmp(o, "--particles") == 0) {
            if (strcmp(v, "bright") != 0 && strcmp(v, "dark") != 0)
                return cli_usage_error("ch", "--particles: bright or dark, not '%s'", v);
            a->bin.particles_dark = strcmp(v, "dark") == 0;
            i++;
        } else if (strcmp(o, "--threshold") == 0) {
            char *end;
            if (strcmp(v, "otsu") == 0) {
                a->otsu = 1;
            } else {
                a->bin.level = strtod(v, &end);
                if (*end || !(a->bin.level >= 0 && a->bin.level <= 1))
                    return cli_usage_error("ch",
                                           "--threshold: a level in [0,1] or 'otsu', not '%s'", v);
            }
            i++;
        } else if (strcmp(o, "--max-div") == 0) {
            if (parse_int(v, 1, AN_CH_MAX_DIV, &n))
                return cli_usage_error("ch", "--max-div: an integer 1..%d, not '%s'", AN_CH_MAX_DIV,
                                       v);
            a->ch.max_div = (int)n;
            a->given_div = 1;
            i++;
        } else if (strcmp(o, "--conn") == 0) {
            if (parse_int(v, 4, 26, &n) || (n != 4 && n != 8 && n != 6 && n != 26))
                return cli_usage_error("ch", "--conn: 4 or 8 (--3d: 6 or 26), not '%s'", v);
            a->ch.conn = (int)n;
            a->given_conn = 1;
            i++;
        } else if (strcmp(o, "--voxel-mm") == 0 || strcmp(o, "--dmax-mm") == 0) {
            char *end;
            double x = strtod(v, &end);
            if (*end || !(x > 0))
                return cli_usage_error("ch", "%s: a positive length in mm, not '%s'", o, v);
            *(o[2] == 'v' ? &a->voxel_mm : &a->dmax_mm) = x;
            i++;
        } else if (strcmp(o, "--rotate") == 0) {
            if (parse_angles(v, a))
                return cli_usage_error("ch",
                                       "--rotate: an angle in degrees, a list A,B,... or a sweep "
                                       "FROM:TO:STEP (STEP > 0, at most %d angles), not '%s'",
                                       CH_MAX_ANGLES, v);
            i++;
        } else if (strcmp(o, "--write-tiff") == 0) {
            a->write_tiff = v;
            i++;
        } else if (strcmp(o, "--min-area") == 0) {
            if (parse_int(v, 0, 1L << 30, &n))
                return cli_usage_error("ch", "--min-area: a number of pixels, not '%s'", v);
            a->bin.min_area = n;
            i++;
        } else if (strcmp(o, "--compat") == 0) {
            if (strcmp(v, "matlab") != 0)
                return cli_usage_error("ch", "--compat: only 'matlab' is known, not '%s'", v);
            a->ch.mode = AN_CH_MATLAB;
            a->given_compat = 1;
            i++;
        } else if (strcmp(o, "--params") == 0) {
            snprintf(a->params_store, sizeof a->params_store, "%s", v);
            a->ch.nparams = 0;
            for (char *t = strtok(a->params_store, ","); t; t = strtok(NULL, ",")) {
                if (!an_ch_param_find(t)) {
                    fprintf(stderr, "suffsim ch: unknown C_H parameter '%s'; known:", t);
                    for (int k = 0; an_ch_params[k]; k++)
                        fprintf(stderr, " %s", an_ch_params[k]->name);
                    fprintf(stderr, "\n");
                    return CLI_EXIT_USAGE;
                }
                if (a->ch.nparams == AN_CH_MAX_PARAMS)
                    return cli_usage_error("ch", "at most %d parameters", AN_CH_MAX_PARAMS);
                a->ch.params[a->ch.nparams++] = t;
            }
            if (a->ch.nparams == 0)
                return cli_usage_error("ch", "--params: an empty list");
            i++;
        } else {
            return cli_usage_error("ch", "unknown option '%s'", o);
        }
    }
    if (!a->file && !a->packing)
        return cli_usage_error("ch", "no IMAGE (or --packing FILE) given");
    if (a->file && a->packing)
        return cli_usage_error("ch", "give an IMAGE or --packing FILE, not both");
    const char *packing_only = a->cube             ? "--cube"
                               : a->box            ? "--box"
                               : a->cylinder       ? "--cylinder-mm"
                               : a->sections_dir   ? "--sections-dir"
                               : a->cells          ? "--cells"
                               : a->fractions      ? "--fractions"
                               : a->px             ? "--px"
                               : a->spacing_mm > 0 ? "--spacing-mm"
                                                   : NULL;
    if (a->file && packing_only)
        return cli_usage_error("ch", "%s is an option of --packing FILE, not of an IMAGE",
                               packing_only);
    if (a->nrot && (a->packing || a->three_d))
        return cli_usage_error("ch", "--rotate turns an IMAGE: not with %s",
                               a->three_d ? "--3d" : "--packing");
    if (a->box && (a->cylinder || a->cube))
        return cli_usage_error("ch", "--box analyses the file's box: not with %s",
                               a->cylinder ? "--cylinder-mm" : "--cube");
    return check_3d(a);
}

static int run(int argc, char **argv)
{
    ch_args a;
    int ex = parse_args(argc, argv, &a);
    if (ex != CLI_EXIT_OK)
        return ex;
    if (a.three_d)
        return ch_run_3d(&a);
    if (a.packing)
        return ch_run_packing(&a);
    return ch_run_image(&a);
}

const cli_command cli_cmd_ch = {
    "ch",
    "coefficient of homogeneity C_H of an image (thesis ch. 5)",
    run,
    help,
};
