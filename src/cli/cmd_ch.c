/*
 * cmd_ch.c - `suffsim ch IMAGE ...`: the coefficient of homogeneity C_H of a
 * photograph or section image (thesis chapter 5, appendix C.2/C.3): grey
 * conversion, global or Otsu threshold, polarity, speck removal and hole
 * filling, then C_H per division j = 1..u.  PNG, JPEG and TIFF are read
 * (io_image_read_pages); a multi-page TIFF is a stack: C_H per page, then
 * mean and COV over the pages.  With --packing, the sections of a sphere
 * packing, in the region of the run's container when the file is a run's
 * dump.  The --json objects are documented in docs/analysis.md ("format":
 * "suffsim.ch/1", "suffsim.ch-stack/1", "suffsim.ch-packing/1"), only ever
 * extended.
 */
#include "analysis.h"
#include "cli.h"
#include "io.h"
#include "psd.h"
#include "suffsim_version.h"

#include <errno.h>
#include <hdf5.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

static void help(FILE *out)
{
    fprintf(
        out,
        "usage: suffsim ch IMAGE [--particles bright|dark] [--threshold T|otsu]\n"
        "                  [--max-div N] [--params LIST] [--compat matlab] [--conn 4|8]\n"
        "                  [--min-area PX] [--fill-holes] [--json]\n\n"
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
        "  --json           one JSON object (docs/analysis.md) instead of a table\n\n"
        "usage: suffsim ch --packing FILE [--scale S] [--axis x|y|z] [--px-per-dmax N | --px N]\n"
        "                  [--spacing-mm MM] [--fractions LIST] [--supersample S]\n"
        "                  [--box | --cylinder-mm CX,CY,R] [--cube] [--sections-dir DIR]\n"
        "                  [--cells] [C_H options] [--json]\n\n"
        "C_H of the sections of a sphere packing (thesis sec. 5.5): sections every\n"
        "D_max/2 (or --spacing-mm), C_H per section and division, mean and COV of C_H over\n"
        "the sections with the quality class of Table 5.1 (Phoon 2008).\n\n"
        "  --packing FILE   a LIGGGHTS/LAMMPS dump (ITEM: ATOMS ... x y z ... radius; the\n"
        "                   last snapshot, BOX BOUNDS pp = periodic) or lines 'x y z r [F]'\n"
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
        "  a run's dump (results/STUDY/ID.dump of `output.dump: liggghts`) whose run\n"
        "                   file ID.result names a cylinder container: the largest square\n"
        "                   prism inside that cylinder (axis z through x = y = 0), from the\n"
        "                   floor z = 0 to the bed height, as the run's own sections;\n"
        "                   and its run file ID.h5 gives the run's section parameters\n"
        "                   (D_max of its PSD, px_per_dmax, spacing_dmax, max_div, compat\n"
        "                   and fractions of measure.sections; options given here win),\n"
        "                   so that the C_H is the run's own (axis z)\n"
        "                   a run's periodic dump (MFBA): its box, the run's container,\n"
        "                   with the run's section parameters of ID.h5 likewise\n"
        "                   any other file: its BOX BOUNDS (the spheres' bounding box for\n"
        "                   'x y z r' lines)\n"
        "  --box            the file's BOX BOUNDS even for a run's dump\n"
        "  --cylinder-mm CX,CY,R  the largest square prism inside this z-axis cylinder\n"
        "                   (centre and radius in mm, z over the packing's height)\n"
        "  --cube           the largest cube (side min(R sqrt 2, height), centred) instead\n"
        "                   of the square prism; needs a cylinder: --cylinder-mm or a run's\n"
        "                   cylinder container (an error otherwise)\n");
}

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

static int parse_int(const char *s, long lo, long hi, long *out)
{
    char *end;
    long v = strtol(s, &end, 10);
    if (!*s || *end || v < lo || v > hi)
        return -1;
    *out = v;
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
        if (sscanf(v, "%lf,%lf,%lf", &a->cyl[0], &a->cyl[1], &a->cyl[2]) != 3 || !(a->cyl[2] > 0))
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
        } else if (o[0] == '-' && o[1] && v && parse_packing_opt(a, o, v, &i, &ex)) {
            if (ex != CLI_EXIT_OK)
                return ex;
        } else if (o[0] == '-' && o[1] && !v) {
            return cli_usage_error("ch", "%s needs a value", o);
        } else if (strcmp(o, "--particles") == 0) {
            if (strcmp(v, "bright") && strcmp(v, "dark"))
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
            if (parse_int(v, 4, 8, &n) || (n != 4 && n != 8))
                return cli_usage_error("ch", "--conn: 4 or 8, not '%s'", v);
            a->ch.conn = (int)n;
            i++;
        } else if (strcmp(o, "--min-area") == 0) {
            if (parse_int(v, 0, 1L << 30, &n))
                return cli_usage_error("ch", "--min-area: a number of pixels, not '%s'", v);
            a->bin.min_area = n;
            i++;
        } else if (strcmp(o, "--compat") == 0) {
            if (strcmp(v, "matlab"))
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
        } else if (o[0] == '-' && o[1]) {
            return cli_usage_error("ch", "unknown option '%s'", o);
        } else if (a->file) {
            return cli_usage_error("ch", "one IMAGE at a time (found '%s' and '%s')", a->file, o);
        } else {
            a->file = o;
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
    if (a->box && (a->cylinder || a->cube))
        return cli_usage_error("ch", "--box analyses the file's box: not with %s",
                               a->cylinder ? "--cylinder-mm" : "--cube");
    return CLI_EXIT_OK;
}

/* One image (page) of the input: its size, the binarisation applied and
 * its C_H. */
typedef struct page_result {
    int w, h;
    unsigned maxval;
    double level, solid;
    an_ch_result res;
} page_result;

typedef struct pages {
    const ch_args *a;
    page_result *p;
    size_t n, cap;
} pages;

static int on_page(void *vctx, int page, int w, int h, const uint16_t *px, unsigned maxval,
                   core_error *err)
{
    pages *c = vctx;
    if (core_grow((void **)&c->p, &c->cap, c->n + 1, sizeof *c->p))
        return core_error_set(err, CORE_ENOMEM, "out of memory for %d pages", page + 1);
    page_result *r = &c->p[c->n];
    an_gray g = {w, h, (uint16_t *)px, maxval};
    an_binarize_options bo = c->a->bin;
    an_image img = {0, 0, NULL};
    int rc = c->a->otsu ? an_otsu_level(&g, &bo.level, err) : CORE_OK;
    if (!rc)
        rc = an_binarize(&g, &bo, &img, err);
    if (!rc)
        rc = an_ch_compute(&img, &c->a->ch, &r->res, err);
    if (!rc) {
        r->w = w;
        r->h = h;
        r->maxval = maxval;
        r->level = bo.level;
        r->solid = an_image_solid_fraction(&img);
        c->n++;
    } else {
        char msg[sizeof err->msg];
        snprintf(msg, sizeof msg, "%s", err->msg);
        if (page > 0)
            core_error_set(err, rc, "%s, page %d: %s", c->a->file, page + 1, msg);
        else
            core_error_set(err, rc, "%s: %s", c->a->file, msg);
    }
    an_image_destroy(&img);
    return rc;
}

static void json_divisions(io_json *j, const ch_args *a, const an_ch_result *res)
{
    io_json_key(j, "divisions");
    io_json_begin_array(j);
    for (int k = 0; k < res->ndiv; k++) {
        const an_ch_division *d = &res->div[k];
        io_json_begin_object(j);
        io_json_key(j, "j");
        io_json_int(j, d->j);
        io_json_key(j, "subimages");
        io_json_int(j, (long long)d->j * d->j);
        io_json_key(j, "side_px");
        io_json_int(j, d->side_px);
        io_json_key(j, "crop_px");
        io_json_int(j, d->crop_px);
        io_json_key(j, "defined");
        io_json_bool(j, d->defined);
        io_json_key(j, "ch_percent");
        if (d->defined)
            io_json_number(j, d->ch);
        else
            io_json_null(j);
        io_json_key(j, "undefined_because");
        if (d->defined)
            io_json_null(j);
        else
            io_json_string(j, a->ch.params[d->undefined_param]);
        io_json_end_object(j);
    }
    io_json_end_array(j);
}

/* The keys every image object starts with: format, version, input,
 * binarisation. */
static void json_head(io_json *j, const ch_args *a, const char *format, io_image_format fmt)
{
    io_json_key(j, "format");
    io_json_string(j, format);
    io_json_key(j, "suffsim_version");
    io_json_string(j, SUFFSIM_VERSION);
    io_json_key(j, "image");
    io_json_string(j, a->file);
    io_json_key(j, "image_format");
    io_json_string(j, io_image_format_name(fmt));
}

static void json_binarize(io_json *j, const ch_args *a, double level)
{
    io_json_key(j, "particles");
    io_json_string(j, a->bin.particles_dark ? "dark" : "bright");
    io_json_key(j, "threshold");
    io_json_number(j, level);
    io_json_key(j, "threshold_method");
    io_json_string(j, a->otsu ? "otsu" : "global");
    io_json_key(j, "min_area_px");
    io_json_int(j, a->bin.min_area);
    io_json_key(j, "fill_holes");
    io_json_bool(j, a->bin.fill_holes);
}

static void json_method(io_json *j, const ch_args *a, const an_ch_result *res)
{
    io_json_key(j, "mode");
    io_json_string(j, an_ch_mode_name(res->mode));
    io_json_key(j, "connectivity");
    io_json_int(j, res->conn);
    io_json_key(j, "params");
    io_json_begin_array(j);
    for (int p = 0; p < a->ch.nparams; p++)
        io_json_string(j, a->ch.params[p]);
    io_json_end_array(j);
}

static void json_flush(core_buf *b)
{
    fputs(b->data ? b->data : "{}", stdout);
    fputc('\n', stdout);
    core_buf_free(b);
}

static void print_json(const ch_args *a, io_image_format fmt, const page_result *r)
{
    core_buf b;
    io_json j;
    core_buf_init(&b);
    io_json_init(&j, &b, 1);
    io_json_begin_object(&j);
    json_head(&j, a, "suffsim.ch/1", fmt);
    io_json_key(&j, "width_px");
    io_json_int(&j, r->w);
    io_json_key(&j, "height_px");
    io_json_int(&j, r->h);
    io_json_key(&j, "bit_depth");
    io_json_int(&j, r->maxval == 65535 ? 16 : 8);
    json_binarize(&j, a, r->level);
    io_json_key(&j, "solid_fraction");
    io_json_number(&j, r->solid);
    json_method(&j, a, &r->res);
    json_divisions(&j, a, &r->res);
    io_json_end_object(&j);
    json_flush(&b);
}

static void print_text(const ch_args *a, io_image_format fmt, const page_result *r)
{
    printf("image: %s (%s), %d x %d px, %d-bit; particles %s, threshold %.4g (%s); solid %.4f\n",
           a->file, io_image_format_name(fmt), r->w, r->h, r->maxval == 65535 ? 16 : 8,
           a->bin.particles_dark ? "dark" : "bright", r->level, a->otsu ? "otsu" : "global",
           r->solid);
    const an_ch_result *res = &r->res;
    printf("C_H (%s mode, %d-connectivity, parameters:", an_ch_mode_name(res->mode), res->conn);
    for (int p = 0; p < a->ch.nparams; p++)
        printf(" %s", a->ch.params[p]);
    printf(")\n  %3s %10s %10s %12s\n", "j", "sub-images", "side [px]", "C_H [%]");
    for (int k = 0; k < res->ndiv; k++) {
        const an_ch_division *d = &res->div[k];
        if (d->defined)
            printf("  %3d %10d %10d %12.4f\n", d->j, d->j * d->j, d->side_px, d->ch);
        else
            printf("  %3d %10d %10d    undefined (%s is 0 in every sub-image)\n", d->j, d->j * d->j,
                   d->side_px, a->ch.params[d->undefined_param]);
    }
}

/* A stack (multi-page TIFF): C_H per page, then per j the statistics over
 * the pages, as over the sections of a packing. */
static int print_stack(const ch_args *a, io_image_format fmt, const pages *pg, core_error *err)
{
    int ndiv = pg->p[0].res.ndiv;
    an_ch_stats st[AN_CH_MAX_DIV];
    int strc[AN_CH_MAX_DIV];
    double *ch = core_malloc(pg->n * sizeof *ch);
    int *def = core_malloc(pg->n * sizeof *def);
    if (!ch || !def) {
        core_free(ch);
        core_free(def);
        return core_error_set(err, CORE_ENOMEM, "out of memory");
    }
    for (int k = 0; k < ndiv; k++) {
        for (size_t i = 0; i < pg->n; i++) {
            ch[i] = pg->p[i].res.div[k].ch;
            def[i] = pg->p[i].res.div[k].defined;
        }
        core_error e;
        memset(&st[k], 0, sizeof st[k]);
        strc[k] = an_ch_stats_compute(ch, def, pg->n, &st[k], &e);
        if (strc[k] != CORE_OK) {
            st[k].n = st[k].undefined = 0;
            for (size_t i = 0; i < pg->n; i++)
                st[k].n += def[i] != 0, st[k].undefined += def[i] == 0;
        }
    }
    core_free(ch);
    core_free(def);
    const page_result *p0 = &pg->p[0];
    if (!a->json) {
        printf("image: %s (%s stack of %zu pages), %d x %d px, %d-bit; particles %s, threshold "
               "%s\n",
               a->file, io_image_format_name(fmt), pg->n, p0->w, p0->h,
               p0->maxval == 65535 ? 16 : 8, a->bin.particles_dark ? "dark" : "bright",
               a->otsu ? "otsu per page" : "global");
        printf("C_H per page (%s mode, %d-connectivity):\n  %5s %8s", an_ch_mode_name(p0->res.mode),
               p0->res.conn, "page", "solid");
        for (int k = 0; k < ndiv; k++)
            printf("   j=%d [%%]", k + 1);
        printf("\n");
        for (size_t i = 0; i < pg->n; i++) {
            printf("  %5zu %8.4f", i + 1, pg->p[i].solid);
            for (int k = 0; k < ndiv; k++)
                if (pg->p[i].res.div[k].defined)
                    printf(" %10.4f", pg->p[i].res.div[k].ch);
                else
                    printf(" %10s", "undefined");
            printf("\n");
        }
        printf("over the pages:\n  %3s %9s %12s %10s  %s\n", "j", "side[px]", "mean C_H[%]",
               "COV[%]", "quality");
        for (int k = 0; k < ndiv; k++) {
            if (strc[k] == CORE_OK)
                printf("  %3d %9d %12.4f %10.4f  %s\n", k + 1, p0->res.div[k].side_px, st[k].mean,
                       st[k].cov, an_quality_name(st[k].quality));
            else
                printf("  %3d %9d    undefined (%zu of %zu pages defined)\n", k + 1,
                       p0->res.div[k].side_px, st[k].n, pg->n);
        }
        return CORE_OK;
    }
    core_buf b;
    io_json j;
    core_buf_init(&b);
    io_json_init(&j, &b, 1);
    io_json_begin_object(&j);
    json_head(&j, a, "suffsim.ch-stack/1", fmt);
    io_json_key(&j, "pages");
    io_json_int(&j, (long long)pg->n);
    json_binarize(&j, a, a->bin.level);
    json_method(&j, a, &p0->res);
    io_json_key(&j, "divisions");
    io_json_begin_array(&j);
    for (int k = 0; k < ndiv; k++) {
        io_json_begin_object(&j);
        io_json_key(&j, "j");
        io_json_int(&j, k + 1);
        io_json_key(&j, "pages_defined");
        io_json_int(&j, (long long)st[k].n);
        io_json_key(&j, "pages_undefined");
        io_json_int(&j, (long long)st[k].undefined);
        const char *keys[3] = {"mean_ch_percent", "sd_ch_percent", "cov_ch_percent"};
        double vals[3] = {st[k].mean, st[k].sd, st[k].cov};
        for (int q = 0; q < 3; q++) {
            io_json_key(&j, keys[q]);
            if (strc[k] == CORE_OK)
                io_json_number(&j, vals[q]);
            else
                io_json_null(&j);
        }
        io_json_key(&j, "quality");
        if (strc[k] == CORE_OK)
            io_json_string(&j, an_quality_name(st[k].quality));
        else
            io_json_null(&j);
        io_json_end_object(&j);
    }
    io_json_end_array(&j);
    io_json_key(&j, "page_results");
    io_json_begin_array(&j);
    for (size_t i = 0; i < pg->n; i++) {
        const page_result *r = &pg->p[i];
        io_json_begin_object(&j);
        io_json_key(&j, "page");
        io_json_int(&j, (long long)i + 1);
        io_json_key(&j, "width_px");
        io_json_int(&j, r->w);
        io_json_key(&j, "height_px");
        io_json_int(&j, r->h);
        io_json_key(&j, "bit_depth");
        io_json_int(&j, r->maxval == 65535 ? 16 : 8);
        io_json_key(&j, "threshold");
        io_json_number(&j, r->level);
        io_json_key(&j, "solid_fraction");
        io_json_number(&j, r->solid);
        json_divisions(&j, a, &r->res);
        io_json_end_object(&j);
    }
    io_json_end_array(&j);
    io_json_end_object(&j);
    json_flush(&b);
    return CORE_OK;
}

static int write_section(void *ctx, size_t index, int layer, const an_image *img, core_error *err)
{
    const ch_args *a = ctx;
    char path[4096];
    snprintf(path, sizeof path, "%s/section_%c%05d.png", a->sections_dir, 'x' + a->axis, layer);
    return io_png_write_gray(path, img->w, img->h, img->px, 1, 1, err);
}

/* mkdir -p: dir and its missing parents. */
static int make_dirs(const char *dir, core_error *err)
{
    char path[4096];
    snprintf(path, sizeof path, "%s", dir);
    size_t n = strlen(path);
    while (n > 1 && path[n - 1] == '/')
        path[--n] = '\0';
    for (char *q = path + 1;; q++) {
        int last = *q == '\0';
        if (*q == '/' || last) {
            char c = *q;
            *q = '\0';
            struct stat sb;
            if (mkdir(path, 0777) != 0 && errno != EEXIST)
                return core_error_set(err, CORE_EIO, "--sections-dir: cannot create %s: %s", path,
                                      strerror(errno));
            if (stat(path, &sb) != 0 || !S_ISDIR(sb.st_mode))
                return core_error_set(err, CORE_EINVAL,
                                      "--sections-dir: %s exists and is not a directory", path);
            *q = c;
        }
        if (last)
            break;
    }
    return CORE_OK;
}

/* The container of the run that wrote a dump (results/STUDY/ID.dump, of
 * `output.dump: liggghts`): the dump itself records only the box, so it is
 * read from the run's result file ID.result beside it: the metrics
 * container.diameter and bed_height (m; for an SFT the last step's
 * stepK.bed_height, the step the dump's last snapshot shows).  1 when found
 * (*height 0 when the file names no bed height), 0 when there is no such
 * file or it names no cylinder. */
static int run_container(const char *dump, double *diameter, double *height, char *src, size_t cap)
{
    size_t n = strlen(dump);
    *diameter = *height = 0;
    if (n < 6 || strcmp(dump + n - 5, ".dump") != 0)
        return 0;
    char path[1200];
    snprintf(path, sizeof path, "%.*s.result", (int)(n - 5), dump);
    char *text = NULL;
    size_t len;
    core_error e;
    if (io_read_file(path, (size_t)64 << 20, &text, &len, &e))
        return 0;
    long best = -2; /* -1: the unprefixed bed_height, which wins */
    if (strncmp(text, "suffsim.result/", 15) == 0)
        for (char *line = text; line && *line;) {
            char *nl = strchr(line, '\n');
            if (nl)
                *nl = '\0';
            char name[128], unit[32];
            double v;
            if (sscanf(line, "metric\t%127[^\t]\t%31[^\t]\t%lf", name, unit, &v) == 3) {
                long k;
                int used = 0;
                if (strcmp(name, "container.diameter") == 0)
                    *diameter = v;
                else if (strcmp(name, "bed_height") == 0) {
                    *height = v;
                    best = -1;
                } else if (best != -1 && sscanf(name, "step%ld.bed_height%n", &k, &used) == 1 &&
                           name[used] == '\0' && k > best) {
                    *height = v;
                    best = k;
                }
            }
            line = nl ? nl + 1 : NULL;
        }
    core_free(text);
    if (!(*diameter > 0))
        return 0;
    if (!(*height > 0))
        *height = 0;
    snprintf(src, cap, "%s", path); /* only now: otherwise the caller's text stays */
    return 1;
}

/* The root string attribute name of an HDF5 file (variable- or fixed-length),
 * malloc'd; NULL when the file, the attribute or memory is missing. */
static char *h5_root_string(const char *path, const char *name)
{
    H5E_auto2_t fn;
    void *fd;
    H5Eget_auto2(H5E_DEFAULT, &fn, &fd);
    H5Eset_auto2(H5E_DEFAULT, NULL, NULL); /* an absent run file is no error here */
    char *out = NULL;
    hid_t f = H5Fopen(path, H5F_ACC_RDONLY, H5P_DEFAULT);
    hid_t at = f >= 0 ? H5Aopen(f, name, H5P_DEFAULT) : -1;
    hid_t ty = at >= 0 ? H5Aget_type(at) : -1;
    if (ty >= 0 && H5Tget_class(ty) == H5T_STRING) {
        hid_t mt = H5Tcopy(H5T_C_S1);
        if (H5Tis_variable_str(ty) > 0) {
            char *v = NULL;
            H5Tset_size(mt, H5T_VARIABLE);
            H5Tset_cset(mt, H5Tget_cset(ty));
            if (H5Aread(at, mt, &v) >= 0 && v) {
                out = strdup(v);
                H5free_memory(v);
            }
        } else {
            size_t n = H5Tget_size(ty);
            H5Tset_size(mt, n + 1);
            out = calloc(1, n + 2);
            if (out && H5Aread(at, mt, out) < 0) {
                free(out);
                out = NULL;
            }
        }
        H5Tclose(mt);
    }
    if (ty >= 0)
        H5Tclose(ty);
    if (at >= 0)
        H5Aclose(at);
    if (f >= 0)
        H5Fclose(f);
    H5Eset_auto2(H5E_DEFAULT, fn, fd);
    return out;
}

/* The run's own section parameters for a run's dump (results/STUDY/ID.dump):
 * from the parameters of its run file ID.h5 beside it, the PSD's D_max (the
 * length the run's resolution and spacing refer to, not the largest sphere
 * of the packing) and measure.sections (px_per_dmax, spacing_dmax, max_div,
 * compat, fractions), so that `ch --packing RUN.dump` reproduces the run's
 * C_H.  Options given on the command line win.  1 when read, else 0. */
static int run_parameters(ch_args *a)
{
    size_t n = strlen(a->packing);
    if (n < 6 || strcmp(a->packing + n - 5, ".dump") != 0)
        return 0;
    snprintf(a->run_params_source, sizeof a->run_params_source, "%.*s.h5", (int)(n - 5),
             a->packing);
    char *json = h5_root_string(a->run_params_source, "parameters");
    if (!json)
        return 0;
    io_doc *doc = NULL;
    core_errlist errs;
    core_errlist_init(&errs);
    int ok = 0;
    if (io_yaml_load_string(a->run_params_source, json, strlen(json), &doc, &errs) == CORE_OK) {
        const io_node *root = io_doc_root(doc);
        psd p;
        if (io_psd_read(doc, io_map_get(root, "psd"), "psd", &p, NULL, &errs) == CORE_OK &&
            psd_dmax(&p) > 0) {
            a->run_dmax = 1e-3 * psd_dmax(&p);
            const io_node *sec = io_path_get(root, "measure.sections");
            a->run_spacing_dmax = io_num(io_map_get(sec, "spacing_dmax"), 0.5);
            if (!a->given_ppd)
                a->px_per_dmax = io_num(io_map_get(sec, "px_per_dmax"), 20);
            if (!a->given_div)
                a->ch.max_div = (int)io_num(io_map_get(sec, "max_div"), 5);
            if (!a->given_compat)
                a->ch.mode = strcmp(io_str(io_map_get(sec, "compat"), "corrected"), "matlab") == 0
                                 ? AN_CH_MATLAB
                                 : AN_CH_CORRECTED;
            const io_node *fr = io_map_get(sec, "fractions");
            if (!a->given_fractions)
                for (size_t i = 0; fr && i < fr->count; i++)
                    if (fr->items[i]->num >= 1 && fr->items[i]->num <= 64)
                        a->fractions |= 1ull << ((int)fr->items[i]->num - 1);
            ok = 1;
        }
    }
    io_doc_free(doc);
    core_errlist_free(&errs);
    free(json);
    return ok;
}

static void json_stats(io_json *j, const an_sections *ss, int k)
{
    const an_ch_stats *st = &ss->stats[k];
    io_json_key(j, "sections_defined");
    io_json_int(j, (long long)st->n);
    io_json_key(j, "sections_undefined");
    io_json_int(j, (long long)st->undefined);
    int ok = ss->stats_rc[k] == CORE_OK;
    io_json_key(j, "mean_ch_percent");
    if (st->n > 0)
        io_json_number(j, st->mean);
    else
        io_json_null(j);
    io_json_key(j, "sd_ch_percent");
    if (ok)
        io_json_number(j, st->sd);
    else
        io_json_null(j);
    io_json_key(j, "cov_ch_percent");
    if (ok)
        io_json_number(j, st->cov);
    else
        io_json_null(j);
    io_json_key(j, "quality");
    if (ok)
        io_json_string(j, an_quality_name(st->quality));
    else
        io_json_null(j);
}

static void print_packing(const ch_args *a, const an_packing *p, const an_sections *ss,
                          const an_cells *cells)
{
    const double mm = 1e3;
    if (!a->json) {
        printf("packing: %s, %zu spheres, D_max %.6g mm, box %.6g x %.6g x %.6g mm%s\n", a->packing,
               p->n, ss->dmax * mm, (p->hi[0] - p->lo[0]) * mm, (p->hi[1] - p->lo[1]) * mm,
               (p->hi[2] - p->lo[2]) * mm,
               p->periodic[0] || p->periodic[1] || p->periodic[2] ? " (periodic)" : "");
        if (a->run_params)
            printf("sections as the run's own: D_max of its PSD, measure.sections of %s (options "
                   "given here win)\n",
                   a->run_params_source);
        if (a->from_run)
            printf("region: %s inside the run's cylinder container (diameter %.6g mm, %s %.6g "
                   "mm; from %s)\n",
                   a->cube ? "the largest cube" : "the largest square prism", a->container_d * mm,
                   a->container_h > 0 ? "bed height" : "no bed height in the run file: packing top",
                   (a->container_h > 0 ? a->container_h : p->hi[2]) * mm, a->region_source);
        else if (a->cylinder)
            printf("region: %s inside the cylinder of --cylinder-mm\n",
                   a->cube ? "the largest cube" : "the largest square prism");
        else
            printf("region: %s\n", a->region_source);
        printf(
            "grid: %d x %d x %d voxels of %.6g mm (%.4g px per D_max); %zu sections perpendicular "
            "to %c, mean section porosity %.4f\n",
            ss->grid.n[0], ss->grid.n[1], ss->grid.n[2], ss->grid.h * mm, ss->dmax / ss->grid.h,
            ss->n, 'x' + ss->axis, ss->mean_porosity);
        printf("C_H over sections (%s mode):\n  %3s %9s %10s %12s %10s  %s\n",
               an_ch_mode_name(a->ch.mode), "j", "side[px]", "side[mm]", "mean C_H[%]", "COV[%]",
               "quality");
        for (int k = 0; k < ss->ndiv; k++) {
            int side = ss->s[0].ch.div[k].side_px;
            if (ss->stats_rc[k] == CORE_OK)
                printf("  %3d %9d %10.4g %12.4f %10.4f  %s\n", k + 1, side, side * ss->grid.h * mm,
                       ss->stats[k].mean, ss->stats[k].cov, an_quality_name(ss->stats[k].quality));
            else
                printf("  %3d %9d %10.4g    undefined (%zu of %zu sections defined)\n", k + 1, side,
                       side * ss->grid.h * mm, ss->stats[k].n, ss->n);
        }
        if (cells)
            printf("Laguerre cells: mean cell porosity %.4f, COV %.4f %% (1 - COV = %.2f %%)\n",
                   cells->mean_porosity, cells->cov_porosity, 100 - cells->cov_porosity);
        return;
    }
    core_buf b;
    io_json j;
    core_buf_init(&b);
    io_json_init(&j, &b, 1);
    io_json_begin_object(&j);
    io_json_key(&j, "format");
    io_json_string(&j, "suffsim.ch-packing/1");
    io_json_key(&j, "suffsim_version");
    io_json_string(&j, SUFFSIM_VERSION);
    io_json_key(&j, "packing");
    io_json_string(&j, a->packing);
    io_json_key(&j, "spheres");
    io_json_int(&j, (long long)p->n);
    io_json_key(&j, "d_max_mm");
    io_json_number(&j, ss->dmax * mm);
    io_json_key(&j, "d_max_source");
    io_json_string(&j, a->run_params ? "run" : "packing");
    io_json_key(&j, "run_parameters");
    if (a->run_params)
        io_json_string(&j, a->run_params_source);
    else
        io_json_null(&j);
    io_json_key(&j, "box_mm");
    io_json_begin_array(&j);
    for (int k = 0; k < 3; k++) {
        io_json_begin_array(&j);
        io_json_number(&j, p->lo[k] * mm);
        io_json_number(&j, p->hi[k] * mm);
        io_json_end_array(&j);
    }
    io_json_end_array(&j);
    io_json_key(&j, "periodic");
    io_json_begin_array(&j);
    for (int k = 0; k < 3; k++)
        io_json_bool(&j, p->periodic[k]);
    io_json_end_array(&j);
    io_json_key(&j, "region");
    io_json_string(&j, !a->cylinder ? "box"
                       : a->cube    ? "cube in cylinder"
                                    : "square prism in cylinder");
    io_json_key(&j, "region_source");
    io_json_string(&j, a->from_run ? "run" : a->cylinder ? "cylinder-mm" : "box");
    if (a->from_run) {
        io_json_key(&j, "container");
        io_json_begin_object(&j);
        io_json_key(&j, "shape");
        io_json_string(&j, "cylinder");
        io_json_key(&j, "diameter_mm");
        io_json_number(&j, a->container_d * mm);
        io_json_key(&j, "bed_height_mm");
        if (a->container_h > 0)
            io_json_number(&j, a->container_h * mm);
        else
            io_json_null(&j);
        io_json_key(&j, "file");
        io_json_string(&j, a->region_source);
        io_json_end_object(&j);
    }
    io_json_key(&j, "region_lo_mm");
    io_json_begin_array(&j);
    for (int k = 0; k < 3; k++)
        io_json_number(&j, ss->grid.lo[k] * mm);
    io_json_end_array(&j);
    io_json_key(&j, "axis");
    char ax[2] = {(char)('x' + ss->axis), 0};
    io_json_string(&j, ax);
    io_json_key(&j, "voxel_mm");
    io_json_number(&j, ss->grid.h * mm);
    io_json_key(&j, "px_per_dmax");
    io_json_number(&j, ss->dmax / ss->grid.h);
    io_json_key(&j, "grid");
    io_json_begin_array(&j);
    for (int k = 0; k < 3; k++)
        io_json_int(&j, ss->grid.n[k]);
    io_json_end_array(&j);
    io_json_key(&j, "fractions");
    if (!a->fractions) {
        io_json_string(&j, "all");
    } else {
        io_json_begin_array(&j);
        for (int f = 0; f < 64; f++)
            if (a->fractions >> f & 1)
                io_json_int(&j, f + 1);
        io_json_end_array(&j);
    }
    io_json_key(&j, "mode");
    io_json_string(&j, an_ch_mode_name(a->ch.mode));
    io_json_key(&j, "connectivity");
    io_json_int(&j, a->ch.conn);
    io_json_key(&j, "params");
    io_json_begin_array(&j);
    for (int k = 0; k < a->ch.nparams; k++)
        io_json_string(&j, a->ch.params[k]);
    io_json_end_array(&j);
    io_json_key(&j, "mean_section_porosity");
    io_json_number(&j, ss->mean_porosity);
    io_json_key(&j, "divisions");
    io_json_begin_array(&j);
    for (int k = 0; k < ss->ndiv; k++) {
        int side = ss->s[0].ch.div[k].side_px;
        io_json_begin_object(&j);
        io_json_key(&j, "j");
        io_json_int(&j, k + 1);
        io_json_key(&j, "side_px");
        io_json_int(&j, side);
        io_json_key(&j, "side_mm");
        io_json_number(&j, side * ss->grid.h * mm);
        json_stats(&j, ss, k);
        io_json_end_object(&j);
    }
    io_json_end_array(&j);
    io_json_key(&j, "sections");
    io_json_begin_array(&j);
    for (size_t i = 0; i < ss->n; i++) {
        const an_section *s = &ss->s[i];
        io_json_begin_object(&j);
        io_json_key(&j, "layer");
        io_json_int(&j, s->layer);
        io_json_key(&j, "coord_mm");
        io_json_number(&j, s->coord * mm);
        io_json_key(&j, "porosity");
        io_json_number(&j, 1 - s->solid_fraction);
        io_json_key(&j, "ch_percent");
        io_json_begin_array(&j);
        for (int k = 0; k < s->ch.ndiv; k++)
            if (s->ch.div[k].defined)
                io_json_number(&j, s->ch.div[k].ch);
            else
                io_json_null(&j);
        io_json_end_array(&j);
        io_json_end_object(&j);
    }
    io_json_end_array(&j);
    if (cells) {
        io_json_key(&j, "laguerre_cells");
        io_json_begin_object(&j);
        io_json_key(&j, "mean_porosity");
        io_json_number(&j, cells->mean_porosity);
        io_json_key(&j, "cov_porosity_percent");
        io_json_number(&j, cells->cov_porosity);
        io_json_key(&j, "total_volume_mm3");
        io_json_number(&j, cells->total_volume * 1e9);
        io_json_end_object(&j);
    }
    io_json_end_object(&j);
    fputs(b.data ? b.data : "{}", stdout);
    fputc('\n', stdout);
    core_buf_free(&b);
}

static int run_packing(ch_args *a)
{
    core_error err;
    core_error_clear(&err);
    char *text = NULL;
    size_t len;
    an_packing p;
    an_sections ss;
    an_cells cells;
    int have_cells = 0;
    an_packing_init(&p);
    memset(&ss, 0, sizeof ss);
    int rc = io_read_file(a->packing, (size_t)1 << 30, &text, &len, &err);
    if (rc)
        goto out;
    rc = strstr(text, "ITEM:") ? an_packing_parse_dump(text, len, a->scale, &p, &err)
                               : an_packing_parse_xyzr(text, len, a->scale, &p, &err);
    if (rc) {
        core_error_locate(&err, a->packing, err.line, 0, "");
        goto out;
    }
    double lo[3], hi[3];
    an_region_box(&p, lo, hi);
    snprintf(a->region_source, sizeof a->region_source, "the box of %s", a->packing);
    if (a->cylinder) {
        snprintf(a->region_source, sizeof a->region_source, "--cylinder-mm");
        rc = an_region_cylinder(a->cyl[0] * 1e-3, a->cyl[1] * 1e-3, a->cyl[2] * 1e-3, p.lo[2],
                                p.hi[2], a->cube, lo, hi, &err);
    } else if (!a->box && run_container(a->packing, &a->container_d, &a->container_h,
                                        a->region_source, sizeof a->region_source)) {
        /* as the run's own sections: axis through x = y = 0, from the floor */
        a->from_run = a->cylinder = 1;
        a->cyl[2] = 0.5e3 * a->container_d;
        a->run_params = a->axis == 2 && run_parameters(a);
        rc = an_region_cylinder(0.0, 0.0, 0.5 * a->container_d, 0.0,
                                a->container_h > 0 ? a->container_h : p.hi[2], a->cube, lo, hi,
                                &err);
    } else if (a->cube) {
        rc = core_error_set(&err, CORE_EINVAL,
                            "--cube takes the largest cube inside a cylinder, and %s names none: "
                            "give --cylinder-mm CX,CY,R (or a run's dump whose .result names its "
                            "cylinder container)",
                            a->packing);
    }
    /* a periodic dump's box is its container (an MFBA cube): the run's sections too */
    if (!rc && !a->box && !a->cylinder && a->axis == 2 &&
        (p.periodic[0] || p.periodic[1] || p.periodic[2]))
        a->run_params = run_parameters(a);
    if (rc)
        goto out;
    /* after the region: a run's dump brings the run's section parameters */
    an_section_options so = AN_SECTION_OPTIONS_INIT;
    so.slice.axis = a->axis;
    so.slice.fractions = a->fractions;
    so.slice.supersample = a->supersample;
    so.spacing = a->spacing_mm * 1e-3;
    so.px_per_dmax = a->px_per_dmax;
    so.px_across = a->px;
    so.ch = a->ch;
    if (a->run_params) {
        so.dmax = a->run_dmax;
        if (!a->given_spacing)
            so.spacing = a->run_spacing_dmax * a->run_dmax;
    }
    if (a->sections_dir) {
        if ((rc = make_dirs(a->sections_dir, &err)))
            goto out;
        so.on_section = write_section;
        so.ctx = a;
    }
    if ((rc = an_sections_ch(&p, lo, hi, &so, &ss, &err)))
        goto out;
    if (a->cells) {
        if ((rc = an_laguerre_cells(&p, &cells, &err)))
            goto out;
        have_cells = 1;
    }
    print_packing(a, &p, &ss, have_cells ? &cells : NULL);
out:
    if (rc) {
        char buf[2048];
        fprintf(stderr, "suffsim ch: %s\n", core_error_format(&err, buf, sizeof buf));
        rc = rc == CORE_ENOMEM || rc == CORE_EIO ? CLI_EXIT_FAIL : CLI_EXIT_USAGE;
    }
    if (have_cells)
        an_cells_free(&cells);
    an_sections_free(&ss);
    an_packing_free(&p);
    core_free(text);
    return rc;
}

static int run(int argc, char **argv)
{
    ch_args a;
    int ex = parse_args(argc, argv, &a);
    if (ex != CLI_EXIT_OK)
        return ex;
    if (a.packing)
        return run_packing(&a);
    core_error err;
    core_error_clear(&err);
    pages pg = {&a, NULL, 0, 0};
    io_image_format fmt;
    int npages = 0;
    int rc = io_image_read_pages(a.file, on_page, &pg, &fmt, &npages, &err);
    if (!rc && pg.n == 1) {
        if (a.json)
            print_json(&a, fmt, &pg.p[0]);
        else
            print_text(&a, fmt, &pg.p[0]);
    } else if (!rc && pg.n > 1) {
        rc = print_stack(&a, fmt, &pg, &err);
    } else if (!rc) {
        rc = core_error_set(&err, CORE_EINVAL, "%s: no image in the file", a.file);
    }
    if (rc) {
        fprintf(stderr, "suffsim ch: %s\n", err.msg);
        rc = rc == CORE_ENOMEM ? CLI_EXIT_FAIL : CLI_EXIT_USAGE;
    }
    core_free(pg.p);
    return rc;
}

const cli_command cli_cmd_ch = {
    "ch",
    "coefficient of homogeneity C_H of an image (thesis ch. 5)",
    run,
    help,
};
