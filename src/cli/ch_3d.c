/*
 * ch_3d.c - `suffsim ch --3d`: 3D C_H (issue 17, item 1) of the voxels of a
 * sphere packing (--packing FILE, the region and grid of its 2D sections,
 * the spheres as the particles; --write-tiff writes the voxels as a
 * multi-page TIFF) or of an image stack (a multi-page TIFF or a directory
 * of PNG slices, each binarised as an IMAGE; the particles are the
 * connected components of the solid voxels).  Printed as a table or as the
 * "suffsim.ch3d/1" object (docs/analysis.md, "3D C_H").  The options are
 * parsed in cmd_ch.c.
 */
#include "analysis.h"
#include "ch.h"
#include "cli.h"
#include "io.h"
#include "suffsim_version.h"

#include <dirent.h>
#include <errno.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>
#include <sys/stat.h>

/* What the table and the JSON show. */
typedef struct ch3d_out {
    const char *source;       /* "packing" or "stack" */
    const char *input_format; /* "packing", "TIFF", "PNG" */
    const char *dmax_source;  /* "run", "packing", "given" or NULL (unknown) */
    an_volume v;
    double voxel_mm, dmax_mm; /* dmax_mm 0: unknown */
    double lo_mm[3];          /* packing: the grid's corner */
    size_t spheres, particles;
    int slices;
    an_ch_result res;
} ch3d_out;

/* ---- an image stack ------------------------------------------------------------- */

typedef struct stack {
    const ch_args *a;
    const char *name; /* the file being read, for messages */
    uint8_t *buf;
    size_t cap, len;
    int w, h, n;
    double level; /* the last page's threshold */
} stack;

static int on_slice(void *vctx, int page, int w, int h, const uint16_t *px, unsigned maxval,
                    core_error *err)
{
    stack *c = vctx;
    if (c->n > 0 && (w != c->w || h != c->h))
        return core_error_set(err, CORE_EINVAL,
                              "%s, page %d: %d x %d px, but the stack's slices are %d x %d",
                              c->name, page + 1, w, h, c->w, c->h);
    size_t layer = (size_t)w * (size_t)h;
    if (c->len + layer > c->cap && core_grow((void **)&c->buf, &c->cap, c->len + layer, 1))
        return core_error_set(err, CORE_ENOMEM, "no memory for %d slices of %d x %d px", c->n + 1,
                              w, h);
    an_image img = {0, 0, NULL};
    double level = 0;
    int rc = ch_binarize(c->a, w, h, px, maxval, &img, &level, err);
    if (!rc) {
        memcpy(c->buf + c->len, img.px, layer);
        c->len += layer;
        c->w = w;
        c->h = h;
        c->n++;
        c->level = level;
    } else {
        ch_page_error(err, rc, c->name, page);
    }
    an_image_destroy(&img);
    return rc;
}

static int by_name(const void *x, const void *y)
{
    return strcmp(*(char *const *)x, *(char *const *)y);
}

/* The *.png files of dir, in the order of their names. */
static int read_png_dir(const char *dir, stack *c, core_error *err)
{
    DIR *d = opendir(dir);
    if (!d)
        return core_error_set(err, CORE_EIO, "cannot read the directory %s: %s", dir,
                              strerror(errno));
    char **names = NULL;
    size_t n = 0, cap = 0;
    int rc = CORE_OK;
    for (const struct dirent *e; !rc && (e = readdir(d));) {
        size_t len = strlen(e->d_name);
        if (len < 5 || strcasecmp(e->d_name + len - 4, ".png") != 0)
            continue;
        char *copy = NULL;
        if ((n == cap && core_grow((void **)&names, &cap, n + 1, sizeof *names)) ||
            !(copy = strdup(e->d_name)))
            rc = core_error_set(err, CORE_ENOMEM, "no memory for the file list");
        else
            names[n++] = copy;
    }
    (void)closedir(d); /* read only */
    if (!rc && n == 0)
        rc = core_error_set(err, CORE_EINVAL, "%s holds no PNG slice (*.png)", dir);
    if (!rc && names)
        qsort(names, n, sizeof *names, by_name);
    for (size_t i = 0; !rc && names && i < n; i++) {
        char path[4096];
        snprintf(path, sizeof path, "%s/%s", dir, names[i]);
        c->name = path;
        int pages = 0;
        rc = io_image_read_pages(path, on_slice, c, NULL, &pages, err);
    }
    c->name = dir;
    for (size_t i = 0; names && i < n; i++)
        free(names[i]);
    core_free(names);
    return rc;
}

static int read_stack(const ch_args *a, stack *c, ch3d_out *o, core_error *err)
{
    struct stat sb;
    c->a = a;
    c->name = a->file;
    if (stat(a->file, &sb) == 0 && S_ISDIR(sb.st_mode)) {
        o->input_format = "PNG";
        return read_png_dir(a->file, c, err);
    }
    io_image_format fmt = IO_IMAGE_UNKNOWN;
    int pages = 0;
    int rc = io_image_read_pages(a->file, on_slice, c, &fmt, &pages, err);
    o->input_format = io_image_format_name(fmt);
    return rc;
}

/* ---- output ------------------------------------------------------------------------ */

static void print_text(const ch_args *a, const ch3d_out *o)
{
    const an_volume *v = &o->v;
    if (strcmp(o->source, "packing") == 0)
        printf("packing: %s, %zu spheres, D_max %.6g mm (%s); region: %s\n", a->packing, o->spheres,
               o->dmax_mm, o->dmax_source, a->region_source);
    else
        printf("stack: %s (%d %s slices), particles %s, threshold %s\n", a->file, o->slices,
               o->input_format, a->bin.particles_dark ? "dark" : "bright",
               a->otsu ? "otsu per slice" : "global");
    printf("voxels: %d x %d x %d of %.6g mm", v->nx, v->ny, v->nz, o->voxel_mm);
    if (o->dmax_mm > 0)
        printf(" (%.4g per D_max)", o->dmax_mm / o->voxel_mm);
    printf(", solid fraction %.4f; %zu particles (%s)\n", an_volume_solid_fraction(v), o->particles,
           o->res.conn ? (o->res.conn == 26 ? "26-connected components" : "6-connected components")
                       : "the spheres");
    printf("3D C_H (parameters:");
    for (int p = 0; p < a->ch.nparams; p++)
        printf(" %s", a->ch.params[p]);
    printf("); the REV size is the sub-volume side\n  %3s %11s %9s %10s %11s %12s\n", "j",
           "sub-volumes", "side[vx]", "side[mm]", "side[D_max]", "C_H[%]");
    for (int k = 0; k < o->res.ndiv; k++) {
        const an_ch_division *d = &o->res.div[k];
        double mm = d->side_px * o->voxel_mm;
        printf("  %3d %11lld %9d %10.4g", d->j, (long long)d->j * d->j * d->j, d->side_px, mm);
        if (o->dmax_mm > 0)
            printf(" %11.4g", mm / o->dmax_mm);
        else
            printf(" %11s", "-");
        if (d->defined)
            printf(" %12.4f\n", d->ch);
        else
            printf("    undefined (%s is 0 in every sub-volume)\n",
                   a->ch.params[d->undefined_param]);
    }
}

static void json_num_or_null(io_json *j, const char *key, double v, int ok)
{
    io_json_key(j, key);
    if (ok)
        io_json_number(j, v);
    else
        io_json_null(j);
}

static void print_json(const ch_args *a, const ch3d_out *o)
{
    const int packing = strcmp(o->source, "packing") == 0;
    core_buf b;
    io_json j;
    core_buf_init(&b);
    io_json_init(&j, &b, 1);
    io_json_begin_object(&j);
    io_json_put_string(&j, "format", "suffsim.ch3d/1");
    io_json_put_string(&j, "suffsim_version", SUFFSIM_VERSION);
    io_json_put_string(&j, "source", o->source);
    io_json_put_string(&j, "input", packing ? a->packing : a->file);
    io_json_put_string(&j, "input_format", o->input_format);
    io_json_put_int(&j, "slices", o->slices);
    io_json_key(&j, "voxels");
    io_json_begin_array(&j);
    io_json_int(&j, o->v.nx);
    io_json_int(&j, o->v.ny);
    io_json_int(&j, o->v.nz);
    io_json_end_array(&j);
    io_json_put_number(&j, "voxel_mm", o->voxel_mm);
    json_num_or_null(&j, "d_max_mm", o->dmax_mm, o->dmax_mm > 0);
    io_json_key(&j, "d_max_source");
    if (o->dmax_source)
        io_json_string(&j, o->dmax_source);
    else
        io_json_null(&j);
    if (packing) {
        io_json_put_int(&j, "spheres", (long long)o->spheres);
        io_json_put_string(&j, "region_source",
                           a->from_run   ? "run"
                           : a->cylinder ? "cylinder-mm"
                                         : "box");
        io_json_key(&j, "region_lo_mm");
        io_json_begin_array(&j);
        for (int k = 0; k < 3; k++)
            io_json_number(&j, o->lo_mm[k]);
        io_json_end_array(&j);
        ch_json_fractions(&j, a->fractions);
        io_json_key(&j, "tiff_written");
        if (a->write_tiff)
            io_json_string(&j, a->write_tiff);
        else
            io_json_null(&j);
    } else {
        io_json_put_string(&j, "particles", a->bin.particles_dark ? "dark" : "bright");
        io_json_put_string(&j, "threshold_method", a->otsu ? "otsu" : "global");
        json_num_or_null(&j, "threshold", a->bin.level, !a->otsu);
    }
    io_json_put_number(&j, "solid_fraction", an_volume_solid_fraction(&o->v));
    io_json_put_int(&j, "particles_found", (long long)o->particles);
    io_json_put_string(&j, "particle_source", o->res.conn ? "components" : "spheres");
    io_json_key(&j, "connectivity");
    if (o->res.conn)
        io_json_int(&j, o->res.conn);
    else
        io_json_null(&j);
    io_json_key(&j, "params");
    io_json_begin_array(&j);
    for (int p = 0; p < a->ch.nparams; p++)
        io_json_string(&j, a->ch.params[p]);
    io_json_end_array(&j);
    io_json_key(&j, "divisions");
    io_json_begin_array(&j);
    for (int k = 0; k < o->res.ndiv; k++) {
        const an_ch_division *d = &o->res.div[k];
        double mm = d->side_px * o->voxel_mm;
        io_json_begin_object(&j);
        io_json_put_int(&j, "j", d->j);
        io_json_put_int(&j, "subvolumes", (long long)d->j * d->j * d->j);
        io_json_put_int(&j, "side_vx", d->side_px);
        io_json_put_number(&j, "side_mm", mm);
        json_num_or_null(&j, "side_dmax", o->dmax_mm > 0 ? mm / o->dmax_mm : 0, o->dmax_mm > 0);
        io_json_put_int(&j, "crop_vx", d->crop_px);
        io_json_put_bool(&j, "defined", d->defined);
        json_num_or_null(&j, "ch_percent", d->ch, d->defined);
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

/* ---- the two inputs ----------------------------------------------------------------- */

static int write_tiff(const char *path, const an_volume *v, core_error *err)
{
    size_t n = (size_t)v->nx * (size_t)v->ny * (size_t)v->nz;
    uint8_t *grey = core_malloc(n + 1);
    if (!grey)
        return core_error_set(err, CORE_ENOMEM, "no memory for the TIFF stack");
    for (size_t i = 0; i < n; i++)
        grey[i] = v->vx[i] ? 255 : 0;
    int rc = io_tiff_write_pages(path, v->nx, v->ny, v->nz, grey, err);
    core_free(grey);
    return rc;
}

static int run_packing(ch_args *a, an_ch3d_options *co, ch3d_out *o, core_error *err)
{
    an_packing p;
    an_packing_init(&p);
    an_slicer *sl = NULL;
    int32_t *lab = NULL;
    double lo[3], hi[3];
    an_section_options so;
    int rc = ch_packing_open(a, &p, lo, hi, &so, err);
    if (rc)
        goto out;
    co->max_div = a->ch.max_div; /* a run's dump may bring its own (ch_packing_open) */
    double dmax = so.dmax > 0 ? so.dmax : an_packing_dmax(&p);
    an_grid g;
    an_slice_options sopt = so.slice;
    sopt.axis = 2;
    sopt.supersample = 1;
    if ((rc = an_grid_make(lo, hi, dmax, so.px_per_dmax, so.px_across, &g, err)) ||
        (rc = an_slicer_create(&p, &g, &sopt, &sl, err)) ||
        (rc = an_volume_create(&o->v, g.n[0], g.n[1], g.n[2], err)))
        goto out;
    lab = core_malloc((size_t)g.n[0] * (size_t)g.n[1] * (size_t)g.n[2] * sizeof *lab + 1);
    if (!lab) {
        rc = core_error_set(err, CORE_ENOMEM, "no memory for the labels of %d x %d x %d voxels",
                            g.n[0], g.n[1], g.n[2]);
        goto out;
    }
    if ((rc = an_slicer_voxelize(sl, &o->v, lab, err)) ||
        (rc = an_ch3d_compute(&o->v, lab, an_slicer_images(sl), co, &o->res, &o->particles, err)))
        goto out;
    if (a->write_tiff && (rc = write_tiff(a->write_tiff, &o->v, err)))
        goto out;
    o->source = "packing";
    o->input_format = "packing";
    o->voxel_mm = g.h * 1e3;
    o->dmax_mm = dmax * 1e3;
    o->dmax_source = so.dmax > 0 ? "run" : "packing";
    o->spheres = p.n;
    o->slices = g.n[2];
    for (int k = 0; k < 3; k++)
        o->lo_mm[k] = g.lo[k] * 1e3;
out:
    core_free(lab);
    an_slicer_destroy(sl);
    an_packing_free(&p);
    return rc;
}

static int run_stack(ch_args *a, an_ch3d_options *co, ch3d_out *o, core_error *err)
{
    stack c;
    memset(&c, 0, sizeof c);
    int rc = read_stack(a, &c, o, err);
    if (!rc && c.n == 0)
        rc = core_error_set(err, CORE_EINVAL, "%s: no slice in it", a->file);
    if (!rc) {
        o->v.nx = c.w;
        o->v.ny = c.h;
        o->v.nz = c.n;
        o->v.vx = c.buf; /* the volume owns the slices now */
        c.buf = NULL;
        co->max_div = a->ch.max_div;
        rc = an_ch3d_compute(&o->v, NULL, 0, co, &o->res, &o->particles, err);
    }
    core_free(c.buf);
    o->source = "stack";
    o->voxel_mm = a->voxel_mm;
    o->dmax_mm = a->dmax_mm;
    o->dmax_source = a->dmax_mm > 0 ? "given" : NULL;
    o->slices = c.n;
    return rc;
}

int ch_run_3d(ch_args *a)
{
    core_error err;
    core_error_clear(&err);
    ch3d_out o;
    memset(&o, 0, sizeof o);
    an_ch3d_options co = AN_CH3D_OPTIONS_INIT;
    co.conn = a->ch.conn;
    int rc = CORE_OK;
    if (a->ch.nparams > 3)
        rc = core_error_set(&err, CORE_EINVAL,
                            "3D C_H takes at most the 3 parameters number, porosity, diameter");
    co.nparams = a->ch.nparams;
    for (int p = 0; p < a->ch.nparams && p < 3; p++)
        co.params[p] = a->ch.params[p];
    if (!rc)
        rc = a->packing ? run_packing(a, &co, &o, &err) : run_stack(a, &co, &o, &err);
    if (rc == CORE_OK) {
        if (a->json)
            print_json(a, &o);
        else
            print_text(a, &o);
    }
    if (rc) {
        char buf[2048];
        fprintf(stderr, "suffsim ch: %s\n", core_error_format(&err, buf, sizeof buf));
        rc = rc == CORE_ENOMEM || rc == CORE_EIO ? CLI_EXIT_FAIL : CLI_EXIT_USAGE;
    }
    an_volume_destroy(&o.v);
    return rc;
}
