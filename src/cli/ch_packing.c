/*
 * ch_packing.c - the packing path of `suffsim ch --packing FILE`: the
 * packing read (cli_packing_read: a LIGGGHTS/LAMMPS dump, 'x y z r' lines
 * or the last frame of a run's HDF5 file), the region analysed (the file's
 * box, --cylinder-mm, or the container of the run that wrote the dump or the
 * run file, with that run's section parameters), C_H per section and
 * division, the statistics over the sections, printed as a table or as the
 * "suffsim.ch-packing/1" object (docs/analysis.md).  The options are parsed
 * in cmd_ch.c.
 */
#include "analysis.h"
#include "ch.h"
#include "cli.h"
#include "io.h"
#include "psd.h"
#include "suffsim_version.h"

#include <errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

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

/* The name and value of a line "metric\tNAME\tUNIT\tVALUE\tREL_TOL" of a
 * result file (sched/result.c writes VALUE with %a); 0 when it is none. */
static int metric_line(const char *line, char name[128], double *v)
{
    char unit[32];
    int at = 0;
    if (sscanf(line, "metric\t%127[^\t]\t%31[^\t]\t%n", name, unit, &at) != 2 || at == 0)
        return 0;
    char *end;
    *v = strtod(line + at, &end);
    return end != line + at && (*end == '\t' || *end == '\0');
}

/* K of a metric name "stepK.bed_height"; 0 when name is not one. */
static int step_bed_height(const char *name, long *k)
{
    if (strncmp(name, "step", 4) != 0)
        return 0;
    char *end;
    *k = strtol(name + 4, &end, 10);
    return end != name + 4 && strcmp(end, ".bed_height") == 0;
}

/* The length of a run's file name without its suffix (.dump, .h5 or .hdf5:
 * results/STUDY/ID of ID.dump, ID.h5); 0 when it has none of them. */
static size_t run_stem(const char *path)
{
    static const char *const kSuffix[] = {".dump", ".h5", ".hdf5"};
    size_t n = strlen(path);
    for (size_t k = 0; k < sizeof kSuffix / sizeof kSuffix[0]; k++) {
        size_t m = strlen(kSuffix[k]);
        if (n > m && strcmp(path + n - m, kSuffix[k]) == 0)
            return n - m;
    }
    return 0;
}

/* What the result file of the run that wrote a packing says of its
 * container. */
typedef struct run_result {
    double diameter, height; /* m: a cylinder's; height 0 when the file names none */
    double box_side;         /* m: an MFBA run's periodic cube [0, L]^3; 0 when none */
    char path[1200];         /* the result file */
} run_result;

/* The container of the run that wrote a packing (results/STUDY/ID.dump of
 * `output.dump: liggghts`, or its run file ID.h5): neither records it (the
 * dump only its box, the run file none), so it is read from the run's
 * result file ID.result beside it: the metrics container.diameter and
 * bed_height (m; for an SFT the last step's stepK.bed_height, the step the
 * last snapshot shows), and an MFBA run's mfba.box_side.  1 when the file
 * names a cylinder (diameter > 0) or a box (box_side > 0), else 0. */
static int run_result_read(const char *packing, run_result *r)
{
    memset(r, 0, sizeof *r);
    size_t n = run_stem(packing);
    if (n == 0)
        return 0;
    snprintf(r->path, sizeof r->path, "%.*s.result", (int)n, packing);
    char *text = NULL;
    size_t len;
    core_error e;
    if (io_read_file(r->path, (size_t)64 << 20, &text, &len, &e))
        return 0;
    long best = -2; /* -1: the unprefixed bed_height, which wins */
    if (strncmp(text, "suffsim.result/", 15) == 0)
        for (char *line = text; line && *line;) {
            char *nl = strchr(line, '\n');
            if (nl)
                *nl = '\0';
            char name[128];
            double v;
            if (metric_line(line, name, &v)) {
                long k;
                if (strcmp(name, "container.diameter") == 0)
                    r->diameter = v;
                else if (strcmp(name, "mfba.box_side") == 0)
                    r->box_side = v;
                else if (strcmp(name, "bed_height") == 0) {
                    r->height = v;
                    best = -1;
                } else if (best != -1 && step_bed_height(name, &k) && k > best) {
                    r->height = v;
                    best = k;
                }
            }
            line = nl ? nl + 1 : NULL;
        }
    core_free(text);
    if (!(r->diameter > 0))
        r->diameter = 0;
    if (!(r->height > 0))
        r->height = 0;
    if (!(r->box_side > 0))
        r->box_side = 0;
    return r->diameter > 0 || r->box_side > 0;
}

/* The root attribute parameters of a run file, malloc'd (core_free); NULL
 * when the file, the attribute or memory is missing.  Read in a child
 * process (io_h5run_read_frame), so that a damaged file cannot crash this
 * one. */
static char *run_file_parameters(const char *path)
{
    io_h5frame f;
    core_error e;
    core_error_clear(&e);
    char *out = NULL;
    if (io_h5run_read_frame(path, IO_H5RUN_NO_FRAME, &f, &e) == CORE_OK) {
        out = f.parameters;
        f.parameters = NULL;
    }
    io_h5frame_free(&f);
    return out;
}

/* The run's own section parameters for a run's dump (results/STUDY/ID.dump)
 * or run file (ID.h5): from the parameters of the run file (the dump's
 * ID.h5 beside it, or the file itself), the PSD's D_max (the
 * length the run's resolution and spacing refer to, not the largest sphere
 * of the packing) and measure.sections (px_per_dmax, spacing_dmax, max_div,
 * compat, fractions), so that `ch --packing RUN.dump` (or RUN.h5)
 * reproduces the run's C_H.  Options given on the command line win.  1 when
 * read, else 0. */
static int run_parameters(ch_args *a, int is_h5, const char *own)
{
    size_t n = strlen(a->packing);
    char *mine = NULL; /* the dump's ID.h5, read here */
    const char *json = own;
    if (is_h5) {
        /* the run file itself: its parameters came with its frame */
        snprintf(a->run_params_source, sizeof a->run_params_source, "%s", a->packing);
    } else if (n > 5 && strcmp(a->packing + n - 5, ".dump") == 0) {
        snprintf(a->run_params_source, sizeof a->run_params_source, "%.*s.h5", (int)(n - 5),
                 a->packing);
        json = mine = run_file_parameters(a->run_params_source);
    }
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
    core_free(mine);
    return ok;
}

/* "fractions": "all", or the fractions chosen (1-based), from a bit mask. */
void ch_json_fractions(io_json *j, uint64_t fractions)
{
    io_json_key(j, "fractions");
    if (!fractions) {
        io_json_string(j, "all");
        return;
    }
    io_json_begin_array(j);
    for (int f = 0; f < 64; f++)
        if (fractions >> f & 1)
            io_json_int(j, f + 1);
    io_json_end_array(j);
}

static void json_stats(io_json *j, const an_sections *ss, int k)
{
    const an_ch_stats *st = &ss->stats[k];
    io_json_put_int(j, "sections_defined", (long long)st->n);
    io_json_put_int(j, "sections_undefined", (long long)st->undefined);
    int ok = ss->stats_rc[k] == CORE_OK;
    io_json_put_number_or_null(j, "mean_ch_percent", st->n > 0, st->mean);
    io_json_put_number_or_null(j, "sd_ch_percent", ok, st->sd);
    io_json_put_number_or_null(j, "cov_ch_percent", ok, st->cov);
    io_json_put_string(j, "quality", ok ? an_quality_name(st->quality) : NULL);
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
    io_json_put_string(&j, "format", "suffsim.ch-packing/1");
    io_json_put_string(&j, "suffsim_version", SUFFSIM_VERSION);
    io_json_put_string(&j, "packing", a->packing);
    io_json_put_int(&j, "spheres", (long long)p->n);
    io_json_put_number(&j, "d_max_mm", ss->dmax * mm);
    io_json_put_string(&j, "d_max_source", a->run_params ? "run" : "packing");
    io_json_put_string(&j, "run_parameters", a->run_params ? a->run_params_source : NULL);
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
    io_json_put_string(&j, "region_source",
                       a->from_run   ? "run"
                       : a->cylinder ? "cylinder-mm"
                                     : "box");
    if (a->from_run) {
        io_json_key(&j, "container");
        io_json_begin_object(&j);
        io_json_put_string(&j, "shape", "cylinder");
        io_json_put_number(&j, "diameter_mm", a->container_d * mm);
        io_json_put_number_or_null(&j, "bed_height_mm", a->container_h > 0, a->container_h * mm);
        io_json_put_string(&j, "file", a->region_source);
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
    io_json_put_number(&j, "voxel_mm", ss->grid.h * mm);
    io_json_put_number(&j, "px_per_dmax", ss->dmax / ss->grid.h);
    io_json_key(&j, "grid");
    io_json_begin_array(&j);
    for (int k = 0; k < 3; k++)
        io_json_int(&j, ss->grid.n[k]);
    io_json_end_array(&j);
    ch_json_fractions(&j, a->fractions);
    io_json_put_string(&j, "mode", an_ch_mode_name(a->ch.mode));
    io_json_put_int(&j, "connectivity", a->ch.conn);
    io_json_key(&j, "params");
    io_json_begin_array(&j);
    for (int k = 0; k < a->ch.nparams; k++)
        io_json_string(&j, a->ch.params[k]);
    io_json_end_array(&j);
    io_json_put_number(&j, "mean_section_porosity", ss->mean_porosity);
    io_json_key(&j, "divisions");
    io_json_begin_array(&j);
    for (int k = 0; k < ss->ndiv; k++) {
        int side = ss->s[0].ch.div[k].side_px;
        io_json_begin_object(&j);
        io_json_put_int(&j, "j", k + 1);
        io_json_put_int(&j, "side_px", side);
        io_json_put_number(&j, "side_mm", side * ss->grid.h * mm);
        json_stats(&j, ss, k);
        io_json_end_object(&j);
    }
    io_json_end_array(&j);
    io_json_key(&j, "sections");
    io_json_begin_array(&j);
    for (size_t i = 0; i < ss->n; i++) {
        const an_section *s = &ss->s[i];
        io_json_begin_object(&j);
        io_json_put_int(&j, "layer", s->layer);
        io_json_put_number(&j, "coord_mm", s->coord * mm);
        io_json_put_number(&j, "porosity", 1 - s->solid_fraction);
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
        io_json_put_number(&j, "mean_porosity", cells->mean_porosity);
        io_json_put_number(&j, "cov_porosity_percent", cells->cov_porosity);
        io_json_put_number(&j, "total_volume_mm3", cells->total_volume * 1e9);
        io_json_end_object(&j);
    }
    io_json_end_object(&j);
    fputs(b.data ? b.data : "{}", stdout);
    fputc('\n', stdout);
    core_buf_free(&b);
}

/* 1 when path names an HDF5 file: its name ends in .h5 or .hdf5, or it
 * starts with the HDF5 signature. */
static int is_h5_file(const char *path)
{
    static const unsigned char kSig[8] = {0x89, 'H', 'D', 'F', '\r', '\n', 0x1a, '\n'};
    size_t n = strlen(path);
    if ((n > 3 && strcmp(path + n - 3, ".h5") == 0) ||
        (n > 5 && strcmp(path + n - 5, ".hdf5") == 0))
        return 1;
    FILE *f = fopen(path, "rb");
    if (!f)
        return 0;
    unsigned char head[8];
    size_t got = fread(head, 1, sizeof head, f);
    (void)fclose(f); /* read only: nothing to lose */
    return got == sizeof head && memcmp(head, kSig, sizeof kSig) == 0;
}

/* The last frame of a run's HDF5 file as a packing: its spheres (lengths
 * times scale, fractions as stored) in the box of their bounding box; p is
 * initialised here.  *parameters (when not NULL) receives the file's root
 * attribute parameters (malloc'd, NULL when absent), read with the frame. */
static int read_h5_packing(const char *path, double scale, an_packing *p, char **parameters,
                           core_error *err)
{
    io_h5frame f;
    an_packing_init(p);
    if (parameters)
        *parameters = NULL;
    int rc = io_h5run_read_frame(path, -1, &f, err);
    if (rc)
        return rc;
    if (f.n == 0) {
        rc = core_error_set(err, CORE_EINVAL, "no spheres in the run file's last frame");
        core_error_locate(err, path, 0, 0, f.name);
    }
    for (size_t i = 0; !rc && i < f.n; i++) {
        const double *c = f.position + 3 * i;
        if ((rc = an_packing_add(p, c[0] * scale, c[1] * scale, c[2] * scale, f.radius[i] * scale,
                                 f.fraction[i], err)))
            core_error_locate(err, path, 0, 0, f.name);
    }
    if (!rc && parameters) {
        *parameters = f.parameters; /* taken over */
        f.parameters = NULL;
    }
    io_h5frame_free(&f);
    if (rc) {
        an_packing_free(p);
        return rc;
    }
    for (int a = 0; a < 3; a++) {
        p->lo[a] = INFINITY;
        p->hi[a] = -INFINITY;
        p->periodic[a] = 0;
    }
    const double *xyz[3] = {p->x, p->y, p->z};
    for (size_t i = 0; i < p->n; i++)
        for (int a = 0; a < 3; a++) {
            p->lo[a] = fmin(p->lo[a], xyz[a][i] - p->r[i]);
            p->hi[a] = fmax(p->hi[a], xyz[a][i] + p->r[i]);
        }
    return CORE_OK;
}

int cli_packing_read(const char *path, double scale, an_packing *p, core_error *err)
{
    if (is_h5_file(path))
        return read_h5_packing(path, scale, p, NULL, err);
    an_packing_init(p);
    char *text = NULL;
    size_t len;
    int rc = io_read_file(path, (size_t)1 << 30, &text, &len, err);
    if (rc)
        return rc;
    rc = strstr(text, "ITEM:") ? an_packing_parse_dump(text, len, scale, p, err)
                               : an_packing_parse_xyzr(text, len, scale, p, err);
    core_free(text);
    if (rc)
        core_error_locate(err, path, err->line, 0, "");
    return rc;
}

int ch_packing_open(ch_args *a, an_packing *p, double lo[3], double hi[3], an_section_options *so,
                    core_error *err)
{
    /* a run file's parameters come with its frame, read in a child process
     * (io_h5run_read_frame): a damaged file is never opened here */
    int h5 = is_h5_file(a->packing);
    char *own = NULL;
    int rc = h5 ? read_h5_packing(a->packing, a->scale, p, &own, err)
                : cli_packing_read(a->packing, a->scale, p, err);
    if (rc)
        return rc;
    run_result run;
    int have_run = run_result_read(a->packing, &run);
    /* a run file records no box: an MFBA run's periodic cube is its container,
     * as the periodic box of its dump (BOX BOUNDS pp) is */
    if (h5 && have_run && run.box_side > 0 && !(run.diameter > 0))
        for (int k = 0; k < 3; k++) {
            p->lo[k] = 0.0;
            p->hi[k] = run.box_side;
            p->periodic[k] = 1;
        }
    an_region_box(p, lo, hi);
    snprintf(a->region_source, sizeof a->region_source, "the box of %s", a->packing);
    if (a->cylinder) {
        snprintf(a->region_source, sizeof a->region_source, "--cylinder-mm");
        rc = an_region_cylinder(a->cyl[0] * 1e-3, a->cyl[1] * 1e-3, a->cyl[2] * 1e-3, p->lo[2],
                                p->hi[2], a->cube, lo, hi, err);
    } else if (!a->box && have_run && run.diameter > 0) {
        /* as the run's own sections: axis through x = y = 0, from the floor */
        a->container_d = run.diameter;
        a->container_h = run.height;
        snprintf(a->region_source, sizeof a->region_source, "%s", run.path);
        a->from_run = a->cylinder = 1;
        a->cyl[2] = 0.5e3 * a->container_d;
        a->run_params = a->axis == 2 && run_parameters(a, h5, own);
        rc = an_region_cylinder(0.0, 0.0, 0.5 * a->container_d, 0.0,
                                a->container_h > 0 ? a->container_h : p->hi[2], a->cube, lo, hi,
                                err);
    } else if (a->cube) {
        rc = core_error_set(err, CORE_EINVAL,
                            "--cube takes the largest cube inside a cylinder, and %s names none: "
                            "give --cylinder-mm CX,CY,R (or a run's dump or run file whose "
                            ".result names its cylinder container)",
                            a->packing);
    }
    /* a periodic dump's box is its container (an MFBA cube): the run's sections too */
    if (!rc && !a->box && !a->cylinder && a->axis == 2 &&
        (p->periodic[0] || p->periodic[1] || p->periodic[2]))
        a->run_params = run_parameters(a, h5, own);
    core_free(own);
    if (rc)
        return rc;
    /* after the region: a run's dump brings the run's section parameters */
    static const an_section_options so0 = AN_SECTION_OPTIONS_INIT;
    *so = so0;
    so->slice.axis = a->axis;
    so->slice.fractions = a->fractions;
    so->slice.supersample = a->supersample;
    so->spacing = a->spacing_mm * 1e-3;
    so->px_per_dmax = a->px_per_dmax;
    so->px_across = a->px;
    so->ch = a->ch;
    if (a->run_params) {
        so->dmax = a->run_dmax;
        if (!a->given_spacing)
            so->spacing = a->run_spacing_dmax * a->run_dmax;
    }
    return CORE_OK;
}

int ch_run_packing(ch_args *a)
{
    core_error err;
    core_error_clear(&err);
    an_packing p;
    an_sections ss;
    an_cells cells;
    int have_cells = 0;
    an_packing_init(&p);
    memset(&ss, 0, sizeof ss);
    double lo[3], hi[3];
    an_section_options so;
    int rc = ch_packing_open(a, &p, lo, hi, &so, &err);
    if (rc)
        goto out;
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
    return rc;
}
