/*
 * cmd_ch.c - `suffsim ch IMAGE ...`: the coefficient of homogeneity C_H of a
 * photograph or section image (thesis chapter 5, appendix C.2/C.3): grey
 * conversion, global or Otsu threshold, polarity, speck removal and hole
 * filling, then C_H per division j = 1..u.  The --json object is documented
 * in docs/analysis.md ("format": "suffsim.ch/1"), only ever extended.
 */
#include "analysis.h"
#include "cli.h"
#include "io.h"
#include "suffsim_version.h"

#include <stdlib.h>
#include <string.h>

static void help(FILE *out)
{
    fprintf(out,
            "usage: suffsim ch IMAGE [--particles bright|dark] [--threshold T|otsu]\n"
            "                  [--max-div N] [--params LIST] [--compat matlab] [--conn 4|8]\n"
            "                  [--min-area PX] [--fill-holes] [--json]\n\n"
            "Coefficient of homogeneity C_H of a PNG image (Salehi Sadaghiani 2016, sec. 5.5,\n"
            "appendix C.3), for j x j sub-images, j = 1..N.\n\n"
            "  --particles P    bright (default; suffsim's own sections) or dark (the MATLAB\n"
            "                   program's polarity: particles dark on a bright background)\n"
            "  --threshold T    grey level in [0,1] (default 0.5, im2bw) or 'otsu'\n"
            "  --max-div N      largest division u (default 5)\n"
            "  --params LIST    comma-separated C_H parameters (default number,porosity,diameter);\n"
            "                   known: number porosity diameter distance orientation\n"
            "                   eccentricity fractal\n"
            "  --compat matlab  reproduce the MATLAB program's quirks (docs/analysis.md)\n"
            "  --conn 4|8       pixel connectivity (default 8)\n"
            "  --min-area PX    remove particles of fewer pixels (bwareaopen; C.2 used 140/400)\n"
            "  --fill-holes     fill pores enclosed by a particle (imfill 'holes')\n"
            "  --json           one JSON object (docs/analysis.md) instead of a table\n");
}

typedef struct ch_args {
    const char *file;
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

static int parse_args(int argc, char **argv, ch_args *a)
{
    static const an_binarize_options bin0 = AN_BINARIZE_OPTIONS_INIT;
    static const an_ch_options ch0 = AN_CH_OPTIONS_INIT;
    memset(a, 0, sizeof *a);
    a->bin = bin0;
    a->ch = ch0;
    for (int i = 1; i < argc; i++) {
        const char *o = argv[i], *v = i + 1 < argc ? argv[i + 1] : NULL;
        long n;
        if (strcmp(o, "--json") == 0) {
            a->json = 1;
        } else if (strcmp(o, "--fill-holes") == 0) {
            a->bin.fill_holes = 1;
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
                    return cli_usage_error("ch", "--threshold: a level in [0,1] or 'otsu', not '%s'", v);
            }
            i++;
        } else if (strcmp(o, "--max-div") == 0) {
            if (parse_int(v, 1, AN_CH_MAX_DIV, &n))
                return cli_usage_error("ch", "--max-div: an integer 1..%d, not '%s'", AN_CH_MAX_DIV, v);
            a->ch.max_div = (int)n;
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
    if (!a->file)
        return cli_usage_error("ch", "no IMAGE given");
    return CLI_EXIT_OK;
}

static void print_json(const ch_args *a, const an_gray *g, const an_image *img,
                       const an_ch_result *res)
{
    core_buf b;
    io_json j;
    core_buf_init(&b);
    io_json_init(&j, &b, 1);
    io_json_begin_object(&j);
    io_json_key(&j, "format");
    io_json_string(&j, "suffsim.ch/1");
    io_json_key(&j, "suffsim_version");
    io_json_string(&j, SUFFSIM_VERSION);
    io_json_key(&j, "image");
    io_json_string(&j, a->file);
    io_json_key(&j, "width_px");
    io_json_int(&j, g->w);
    io_json_key(&j, "height_px");
    io_json_int(&j, g->h);
    io_json_key(&j, "bit_depth");
    io_json_int(&j, g->maxval == 65535 ? 16 : 8);
    io_json_key(&j, "particles");
    io_json_string(&j, a->bin.particles_dark ? "dark" : "bright");
    io_json_key(&j, "threshold");
    io_json_number(&j, a->bin.level);
    io_json_key(&j, "threshold_method");
    io_json_string(&j, a->otsu ? "otsu" : "global");
    io_json_key(&j, "min_area_px");
    io_json_int(&j, a->bin.min_area);
    io_json_key(&j, "fill_holes");
    io_json_bool(&j, a->bin.fill_holes);
    io_json_key(&j, "solid_fraction");
    io_json_number(&j, an_image_solid_fraction(img));
    io_json_key(&j, "mode");
    io_json_string(&j, an_ch_mode_name(res->mode));
    io_json_key(&j, "connectivity");
    io_json_int(&j, res->conn);
    io_json_key(&j, "params");
    io_json_begin_array(&j);
    for (int p = 0; p < a->ch.nparams; p++)
        io_json_string(&j, a->ch.params[p]);
    io_json_end_array(&j);
    io_json_key(&j, "divisions");
    io_json_begin_array(&j);
    for (int k = 0; k < res->ndiv; k++) {
        const an_ch_division *d = &res->div[k];
        io_json_begin_object(&j);
        io_json_key(&j, "j");
        io_json_int(&j, d->j);
        io_json_key(&j, "subimages");
        io_json_int(&j, (long long)d->j * d->j);
        io_json_key(&j, "side_px");
        io_json_int(&j, d->side_px);
        io_json_key(&j, "crop_px");
        io_json_int(&j, d->crop_px);
        io_json_key(&j, "defined");
        io_json_bool(&j, d->defined);
        io_json_key(&j, "ch_percent");
        if (d->defined)
            io_json_number(&j, d->ch);
        else
            io_json_null(&j);
        io_json_key(&j, "undefined_because");
        if (d->defined)
            io_json_null(&j);
        else
            io_json_string(&j, a->ch.params[d->undefined_param]);
        io_json_end_object(&j);
    }
    io_json_end_array(&j);
    io_json_end_object(&j);
    fputs(b.data ? b.data : "{}", stdout);
    fputc('\n', stdout);
    core_buf_free(&b);
}

static void print_text(const ch_args *a, const an_gray *g, const an_image *img,
                       const an_ch_result *res)
{
    printf("image: %s, %d x %d px, %d-bit; particles %s, threshold %.4g (%s); solid %.4f\n",
           a->file, g->w, g->h, g->maxval == 65535 ? 16 : 8, a->bin.particles_dark ? "dark" : "bright",
           a->bin.level, a->otsu ? "otsu" : "global", an_image_solid_fraction(img));
    printf("C_H (%s mode, %d-connectivity, parameters:", an_ch_mode_name(res->mode), res->conn);
    for (int p = 0; p < a->ch.nparams; p++)
        printf(" %s", a->ch.params[p]);
    printf(")\n  %3s %10s %10s %12s\n", "j", "sub-images", "side [px]", "C_H [%]");
    for (int k = 0; k < res->ndiv; k++) {
        const an_ch_division *d = &res->div[k];
        if (d->defined)
            printf("  %3d %10d %10d %12.4f\n", d->j, d->j * d->j, d->side_px, d->ch);
        else
            printf("  %3d %10d %10d    undefined (%s is 0 in every sub-image)\n", d->j,
                   d->j * d->j, d->side_px, a->ch.params[d->undefined_param]);
    }
}

static int run(int argc, char **argv)
{
    ch_args a;
    int ex = parse_args(argc, argv, &a);
    if (ex != CLI_EXIT_OK)
        return ex;
    core_error err;
    core_error_clear(&err);
    an_gray g = {0, 0, NULL, 0};
    an_image img = {0, 0, NULL};
    an_ch_result res;
    int rc = io_png_read_gray(a.file, &g.w, &g.h, &g.px, &g.maxval, &err);
    if (rc)
        goto out;
    if (a.otsu && (rc = an_otsu_level(&g, &a.bin.level, &err)))
        goto out;
    if ((rc = an_binarize(&g, &a.bin, &img, &err)))
        goto out;
    if ((rc = an_ch_compute(&img, &a.ch, &res, &err)))
        goto out;
    if (a.json)
        print_json(&a, &g, &img, &res);
    else
        print_text(&a, &g, &img, &res);
out:
    if (rc) {
        fprintf(stderr, "suffsim ch: %s\n", err.msg);
        rc = rc == CORE_ENOMEM ? CLI_EXIT_FAIL : CLI_EXIT_USAGE;
    }
    an_image_destroy(&img);
    an_gray_destroy(&g);
    return rc;
}

const cli_command cli_cmd_ch = {
    "ch",
    "coefficient of homogeneity C_H of an image (thesis ch. 5)",
    run,
    help,
};
