/*
 * ch_image.c - the image path of `suffsim ch IMAGE`: every page of a PNG,
 * JPEG or TIFF binarised and its C_H computed, printed as a table or as the
 * "suffsim.ch/1" object, a multi-page TIFF as the "suffsim.ch-stack/1"
 * object (docs/analysis.md).  The options are parsed in cmd_ch.c.
 */
#include "analysis.h"
#include "ch.h"
#include "cli.h"
#include "io.h"
#include "suffsim_version.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

/* One image (page) of the input: its size, the binarisation applied and
 * its C_H. */
typedef struct page_result {
    int w, h;
    unsigned maxval;
    double level, solid;
    an_ch_result res;
    an_ch_result *rot; /* --rotate: per angle, the turned image's C_H */
} page_result;

typedef struct pages {
    const ch_args *a;
    page_result *p;
    size_t n, cap;
} pages;

int ch_binarize(const ch_args *a, int w, int h, const uint16_t *px, unsigned maxval, an_image *img,
                double *level, core_error *err)
{
    an_gray g = {w, h, (uint16_t *)px, maxval};
    an_binarize_options bo = a->bin;
    int rc = a->otsu ? an_otsu_level(&g, &bo.level, err) : CORE_OK;
    if (!rc)
        rc = an_binarize(&g, &bo, img, err);
    *level = bo.level;
    return rc;
}

int ch_page_error(core_error *err, int rc, const char *name, int page)
{
    char msg[sizeof err->msg];
    snprintf(msg, sizeof msg, "%s", err->msg);
    if (page > 0)
        return core_error_set(err, rc, "%s, page %d: %s", name, page + 1, msg);
    return core_error_set(err, rc, "%s: %s", name, msg);
}

/* --rotate: C_H of img turned by each angle of a (an_image_rotate). */
static int rotations(const ch_args *a, const an_image *img, an_ch_result **out, core_error *err)
{
    an_ch_result *rot = core_calloc((size_t)a->nrot, sizeof *rot);
    if (!rot)
        return core_error_set(err, CORE_ENOMEM, "out of memory");
    int rc = CORE_OK;
    for (int k = 0; !rc && k < a->nrot; k++) {
        an_image t;
        rc = an_image_rotate(img, a->rot[k], &t, err);
        if (!rc)
            rc = an_ch_compute(&t, &a->ch, &rot[k], err);
        an_image_destroy(&t);
    }
    if (rc)
        core_free(rot);
    else
        *out = rot;
    return rc;
}

static int on_page(void *vctx, int page, int w, int h, const uint16_t *px, unsigned maxval,
                   core_error *err)
{
    pages *c = vctx;
    if (core_grow((void **)&c->p, &c->cap, c->n + 1, sizeof *c->p))
        return core_error_set(err, CORE_ENOMEM, "out of memory for %d pages", page + 1);
    page_result *r = &c->p[c->n];
    an_image img = {0, 0, NULL};
    double level = 0;
    int rc = ch_binarize(c->a, w, h, px, maxval, &img, &level, err);
    if (!rc)
        rc = an_ch_compute(&img, &c->a->ch, &r->res, err);
    r->rot = NULL;
    if (!rc && c->a->nrot)
        rc = rotations(c->a, &img, &r->rot, err);
    if (!rc) {
        r->w = w;
        r->h = h;
        r->maxval = maxval;
        r->level = level;
        r->solid = an_image_solid_fraction(&img);
        c->n++;
    } else {
        ch_page_error(err, rc, c->a->file, page);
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
        io_json_put_int(j, "j", d->j);
        io_json_put_int(j, "subimages", (long long)d->j * d->j);
        io_json_put_int(j, "side_px", d->side_px);
        io_json_put_int(j, "crop_px", d->crop_px);
        io_json_put_bool(j, "defined", d->defined);
        io_json_put_number_or_null(j, "ch_percent", d->defined, d->ch);
        io_json_put_string(j, "undefined_because",
                           !d->defined ? a->ch.params[d->undefined_param] : NULL);
        io_json_end_object(j);
    }
    io_json_end_array(j);
}

/* Bit depth of a page as the image stored it. */
static int bit_depth(const page_result *r)
{
    return r->maxval == 65535 ? 16 : 8;
}

static void json_size(io_json *j, const page_result *r)
{
    io_json_put_int(j, "width_px", r->w);
    io_json_put_int(j, "height_px", r->h);
    io_json_put_int(j, "bit_depth", bit_depth(r));
}

/* Starts the one object the command prints, in b, with the keys every image
 * object starts with: format, version, input.  json_close prints it. */
static void json_open(core_buf *b, io_json *j, const ch_args *a, const char *format,
                      io_image_format fmt)
{
    core_buf_init(b);
    io_json_init(j, b, 1);
    io_json_begin_object(j);
    io_json_put_string(j, "format", format);
    io_json_put_string(j, "suffsim_version", SUFFSIM_VERSION);
    io_json_put_string(j, "image", a->file);
    io_json_put_string(j, "image_format", io_image_format_name(fmt));
}

static void json_binarize(io_json *j, const ch_args *a, double level)
{
    io_json_put_string(j, "particles", a->bin.particles_dark ? "dark" : "bright");
    io_json_put_number(j, "threshold", level);
    io_json_put_string(j, "threshold_method", a->otsu ? "otsu" : "global");
    io_json_put_int(j, "min_area_px", a->bin.min_area);
    io_json_put_bool(j, "fill_holes", a->bin.fill_holes);
}

static void json_method(io_json *j, const ch_args *a, const an_ch_result *res)
{
    io_json_put_string(j, "mode", an_ch_mode_name(res->mode));
    io_json_put_int(j, "connectivity", res->conn);
    io_json_key(j, "params");
    io_json_begin_array(j);
    for (int p = 0; p < a->ch.nparams; p++)
        io_json_string(j, a->ch.params[p]);
    io_json_end_array(j);
}

static void json_close(core_buf *b, io_json *j)
{
    io_json_end_object(j);
    fputs(b->data ? b->data : "{}", stdout);
    fputc('\n', stdout);
    core_buf_free(b);
}

/* The object of one image, up to its C_H: json_open's keys, the size, the
 * binarisation, the solid fraction and the method. */
static void json_image_head(core_buf *b, io_json *j, const ch_args *a, const char *format,
                            io_image_format fmt, const page_result *r)
{
    json_open(b, j, a, format, fmt);
    json_size(j, r);
    json_binarize(j, a, r->level);
    io_json_put_number(j, "solid_fraction", r->solid);
    json_method(j, a, &r->res);
}

static void print_json(const ch_args *a, io_image_format fmt, const page_result *r)
{
    core_buf b;
    io_json j;
    json_image_head(&b, &j, a, "suffsim.ch/1", fmt, r);
    json_divisions(&j, a, &r->res);
    json_close(&b, &j);
}

/* The first line of the table: the image and how it was binarised. */
static void print_image_line(const ch_args *a, io_image_format fmt, const page_result *r)
{
    printf("image: %s (%s), %d x %d px, %d-bit; particles %s, threshold %.4g (%s); solid %.4f\n",
           a->file, io_image_format_name(fmt), r->w, r->h, bit_depth(r),
           a->bin.particles_dark ? "dark" : "bright", r->level, a->otsu ? "otsu" : "global",
           r->solid);
}

static void print_text(const ch_args *a, io_image_format fmt, const page_result *r)
{
    print_image_line(a, fmt, r);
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

/* --rotate: per j, the least, greatest and mean C_H over the angles where
 * it is defined (n of them). */
typedef struct over_angles {
    int n;
    double min, max, mean;
} over_angles;

static void rotation_stats(const ch_args *a, const page_result *r, int k, over_angles *o)
{
    o->n = 0;
    o->min = o->max = o->mean = 0;
    for (int t = 0; t < a->nrot; t++) {
        const an_ch_division *d = &r->rot[t].div[k];
        if (!d->defined)
            continue;
        o->min = o->n ? fmin(o->min, d->ch) : d->ch;
        o->max = o->n ? fmax(o->max, d->ch) : d->ch;
        o->mean += d->ch;
        o->n++;
    }
    if (o->n)
        o->mean /= o->n;
}

static void print_rotations(const ch_args *a, io_image_format fmt, const page_result *r)
{
    int ndiv = r->res.ndiv;
    if (a->json) {
        core_buf b;
        io_json j;
        json_image_head(&b, &j, a, "suffsim.ch-rotate/1", fmt, r);
        io_json_key(&j, "angles");
        io_json_begin_array(&j);
        for (int t = 0; t < a->nrot; t++) {
            io_json_begin_object(&j);
            io_json_put_number(&j, "degrees", a->rot[t]);
            io_json_put_int(&j, "side_px", r->rot[t].div[0].crop_px);
            json_divisions(&j, a, &r->rot[t]);
            io_json_end_object(&j);
        }
        io_json_end_array(&j);
        io_json_key(&j, "over_angles");
        io_json_begin_array(&j);
        for (int k = 0; k < ndiv; k++) {
            over_angles o;
            rotation_stats(a, r, k, &o);
            io_json_begin_object(&j);
            io_json_put_int(&j, "j", k + 1);
            io_json_put_int(&j, "defined_angles", o.n);
            io_json_put_number_or_null(&j, "min_ch_percent", o.n > 0, o.min);
            io_json_put_number_or_null(&j, "max_ch_percent", o.n > 0, o.max);
            io_json_put_number_or_null(&j, "spread_percent", o.n > 0, o.max - o.min);
            io_json_put_number_or_null(&j, "mean_ch_percent", o.n > 0, o.mean);
            io_json_end_object(&j);
        }
        io_json_end_array(&j);
        json_close(&b, &j);
        return;
    }
    print_image_line(a, fmt, r);
    printf("C_H of the image turned by each angle (%s mode, %d-connectivity; the largest square "
           "inside the image at that angle):\n  %9s %9s",
           an_ch_mode_name(r->res.mode), r->res.conn, "angle[deg]", "side[px]");
    for (int k = 0; k < ndiv; k++)
        printf("   j=%d [%%]", k + 1);
    printf("\n");
    for (int t = 0; t < a->nrot; t++) {
        printf("  %10.4g %9d", a->rot[t], r->rot[t].div[0].crop_px);
        for (int k = 0; k < ndiv; k++)
            if (r->rot[t].div[k].defined)
                printf(" %10.4f", r->rot[t].div[k].ch);
            else
                printf(" %10s", "undefined");
        printf("\n");
    }
    printf("over the angles:\n  %3s %8s %12s %12s %12s %12s\n", "j", "defined", "min C_H[%]",
           "max C_H[%]", "spread[%]", "mean C_H[%]");
    for (int k = 0; k < ndiv; k++) {
        over_angles o;
        rotation_stats(a, r, k, &o);
        if (o.n)
            printf("  %3d %8d %12.4f %12.4f %12.4f %12.4f\n", k + 1, o.n, o.min, o.max,
                   o.max - o.min, o.mean);
        else
            printf("  %3d %8d    undefined at every angle\n", k + 1, o.n);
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
               a->file, io_image_format_name(fmt), pg->n, p0->w, p0->h, bit_depth(p0),
               a->bin.particles_dark ? "dark" : "bright", a->otsu ? "otsu per page" : "global");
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
    json_open(&b, &j, a, "suffsim.ch-stack/1", fmt);
    io_json_put_int(&j, "pages", (long long)pg->n);
    json_binarize(&j, a, a->bin.level);
    json_method(&j, a, &p0->res);
    io_json_key(&j, "divisions");
    io_json_begin_array(&j);
    for (int k = 0; k < ndiv; k++) {
        io_json_begin_object(&j);
        io_json_put_int(&j, "j", k + 1);
        io_json_put_int(&j, "pages_defined", (long long)st[k].n);
        io_json_put_int(&j, "pages_undefined", (long long)st[k].undefined);
        const char *keys[3] = {"mean_ch_percent", "sd_ch_percent", "cov_ch_percent"};
        double vals[3] = {st[k].mean, st[k].sd, st[k].cov};
        for (int q = 0; q < 3; q++) {
            io_json_put_number_or_null(&j, keys[q], strc[k] == CORE_OK, vals[q]);
        }
        io_json_put_string(&j, "quality",
                           strc[k] == CORE_OK ? an_quality_name(st[k].quality) : NULL);
        io_json_end_object(&j);
    }
    io_json_end_array(&j);
    io_json_key(&j, "page_results");
    io_json_begin_array(&j);
    for (size_t i = 0; i < pg->n; i++) {
        const page_result *r = &pg->p[i];
        io_json_begin_object(&j);
        io_json_put_int(&j, "page", (long long)i + 1);
        json_size(&j, r);
        io_json_put_number(&j, "threshold", r->level);
        io_json_put_number(&j, "solid_fraction", r->solid);
        json_divisions(&j, a, &r->res);
        io_json_end_object(&j);
    }
    io_json_end_array(&j);
    json_close(&b, &j);
    return CORE_OK;
}

int ch_run_image(ch_args *a)
{
    core_error err;
    core_error_clear(&err);
    pages pg = {a, NULL, 0, 0};
    io_image_format fmt;
    int npages = 0;
    int rc = io_image_read_pages(a->file, on_page, &pg, &fmt, &npages, &err);
    if (!rc && a->nrot && pg.n > 1) {
        rc = core_error_set(&err, CORE_EINVAL,
                            "%s: --rotate turns one image, and this is a stack of %zu pages",
                            a->file, pg.n);
    } else if (!rc && a->nrot && pg.n == 1) {
        print_rotations(a, fmt, &pg.p[0]);
    } else if (!rc && pg.n == 1) {
        if (a->json)
            print_json(a, fmt, &pg.p[0]);
        else
            print_text(a, fmt, &pg.p[0]);
    } else if (!rc && pg.n > 1) {
        rc = print_stack(a, fmt, &pg, &err);
    } else if (!rc) {
        rc = core_error_set(&err, CORE_EINVAL, "%s: no image in the file", a->file);
    }
    if (rc) {
        fprintf(stderr, "suffsim ch: %s\n", err.msg);
        rc = rc == CORE_ENOMEM ? CLI_EXIT_FAIL : CLI_EXIT_USAGE;
    }
    for (size_t i = 0; i < pg.n; i++)
        core_free(pg.p[i].rot);
    core_free(pg.p);
    return rc;
}
