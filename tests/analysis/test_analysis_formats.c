/*
 * test_analysis_formats.c - JPEG and TIFF read as images (io/image.c, issue
 * 16): a JPEG photo and a 16-bit TIFF stack of 64 slices give the same C_H
 * as their PNG conversions, and a foreign format is an error naming the
 * formats known.  The inputs are written here with libjpeg, libtiff and
 * libpng directly (not with the readers under test), and the JPEG's PNG
 * conversion is made from libjpeg's own decoding of the file, since JPEG is
 * lossy.  Small and quick, so that tests/valgrind/run-suite.sh picks every
 * case up.
 */
#include "analysis.h"
#include "harness.h"
#include "io.h"

#include <jpeglib.h>
#include <png.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <tiffio.h>

/* A deterministic "photo": w x h samples of `channels` channels, grains
 * (disks) of value on[c] on a ground of off[c], plus noise of +-noise. */
static void grains(uint16_t *s, int w, int h, int channels, const unsigned *on, const unsigned *off,
                   unsigned noise, unsigned maxval, uint32_t seed)
{
    uint32_t st = seed * 2654435761u + 1;
#define RND() (st = st * 1664525u + 1013904223u, st >> 8)
    int nd = w * h / 300 + 3;
    int cx[512], cy[512], r2[512];
    for (int k = 0; k < nd && k < 512; k++) {
        cx[k] = (int)(RND() % (unsigned)w);
        cy[k] = (int)(RND() % (unsigned)h);
        int r = 2 + (int)(RND() % 7);
        r2[k] = r * r;
    }
    for (int y = 0; y < h; y++)
        for (int x = 0; x < w; x++) {
            int in = 0;
            for (int k = 0; k < nd && k < 512 && !in; k++)
                in = (x - cx[k]) * (x - cx[k]) + (y - cy[k]) * (y - cy[k]) <= r2[k];
            for (int c = 0; c < channels; c++) {
                long v =
                    (long)(in ? on[c] : off[c]) + (long)(RND() % (2 * noise + 1)) - (long)noise;
                s[((size_t)y * w + x) * channels + c] = (uint16_t)(v < 0              ? 0
                                                                   : v > (long)maxval ? (long)maxval
                                                                                      : v);
            }
        }
#undef RND
}

/* A PNG written with libpng: 8- or 16-bit grey (channels 1) or RGB (3). */
static int write_png(const char *path, int w, int h, int channels, int depth, const uint16_t *s)
{
    FILE *f = fopen(path, "wb");
    if (!f)
        return -1;
    png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, NULL, NULL, NULL);
    png_infop info = png_create_info_struct(png);
    png_bytep row = malloc((size_t)w * channels * 2);
    if (setjmp(png_jmpbuf(png))) {
        png_destroy_write_struct(&png, &info);
        free(row);
        fclose(f);
        return -1;
    }
    png_init_io(png, f);
    png_set_IHDR(png, info, (png_uint_32)w, (png_uint_32)h, depth,
                 channels == 3 ? PNG_COLOR_TYPE_RGB : PNG_COLOR_TYPE_GRAY, PNG_INTERLACE_NONE,
                 PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
    png_write_info(png, info);
    for (int y = 0; y < h; y++) {
        for (int x = 0; x < w * channels; x++) {
            uint16_t v = s[(size_t)y * w * channels + x];
            if (depth == 16) {
                row[2 * x] = (png_byte)(v >> 8);
                row[2 * x + 1] = (png_byte)(v & 0xff);
            } else {
                row[x] = (png_byte)v;
            }
        }
        png_write_row(png, row);
    }
    png_write_end(png, NULL);
    png_destroy_write_struct(&png, &info);
    free(row);
    return fclose(f);
}

/* A baseline JPEG of 8-bit samples (grey or RGB) at the given quality. */
static int write_jpeg(const char *path, int w, int h, int channels, const uint16_t *s, int quality)
{
    FILE *f = fopen(path, "wb");
    if (!f)
        return -1;
    struct jpeg_compress_struct c;
    struct jpeg_error_mgr e;
    c.err = jpeg_std_error(&e);
    jpeg_create_compress(&c);
    jpeg_stdio_dest(&c, f);
    c.image_width = (JDIMENSION)w;
    c.image_height = (JDIMENSION)h;
    c.input_components = channels;
    c.in_color_space = channels == 3 ? JCS_RGB : JCS_GRAYSCALE;
    jpeg_set_defaults(&c);
    jpeg_set_quality(&c, quality, TRUE);
    jpeg_start_compress(&c, TRUE);
    JSAMPLE *row = malloc((size_t)w * channels);
    while (c.next_scanline < c.image_height) {
        for (int x = 0; x < w * channels; x++)
            row[x] = (JSAMPLE)s[(size_t)c.next_scanline * w * channels + x];
        JSAMPROW rp = row;
        jpeg_write_scanlines(&c, &rp, 1);
    }
    jpeg_finish_compress(&c);
    jpeg_destroy_compress(&c);
    free(row);
    return fclose(f);
}

/* libjpeg's own decoding of a JPEG, in its colour space (grey or RGB):
 * what an image program's "save as PNG" writes.  Samples malloc'd. */
static uint16_t *decode_jpeg(const char *path, int *w, int *h, int *channels)
{
    FILE *f = fopen(path, "rb");
    if (!f)
        return NULL;
    struct jpeg_decompress_struct d;
    struct jpeg_error_mgr e;
    d.err = jpeg_std_error(&e);
    jpeg_create_decompress(&d);
    jpeg_stdio_src(&d, f);
    jpeg_read_header(&d, TRUE);
    d.out_color_space = d.jpeg_color_space == JCS_GRAYSCALE ? JCS_GRAYSCALE : JCS_RGB;
    jpeg_start_decompress(&d);
    *w = (int)d.output_width;
    *h = (int)d.output_height;
    *channels = d.output_components;
    size_t stride = (size_t)*w * *channels;
    uint16_t *s = malloc(sizeof *s * stride * (size_t)*h);
    JSAMPLE *row = malloc(stride);
    while (d.output_scanline < d.output_height) {
        size_t y = d.output_scanline;
        JSAMPROW rp = row;
        jpeg_read_scanlines(&d, &rp, 1);
        for (size_t x = 0; x < stride; x++)
            s[y * stride + x] = row[x];
    }
    jpeg_finish_decompress(&d);
    jpeg_destroy_decompress(&d);
    free(row);
    fclose(f);
    return s;
}

/* C_H of every page of a file read by io_image_read_pages, as `suffsim ch`
 * computes it (threshold 0.5, bright particles, the thesis's parameters). */
typedef struct pages {
    int n;
    unsigned maxval[64];
    an_ch_result res[64];
    double solid[64];
    uint64_t hash[64]; /* FNV-1a of the grey values: the pixels themselves agree */
} pages;

static int on_page(void *vctx, int page, int w, int h, const uint16_t *px, unsigned maxval,
                   core_error *err)
{
    pages *p = vctx;
    if (page >= 64)
        return core_error_set(err, CORE_ERANGE, "more than 64 pages");
    an_gray g = {w, h, (uint16_t *)px, maxval};
    an_binarize_options bo = AN_BINARIZE_OPTIONS_INIT;
    an_ch_options co = AN_CH_OPTIONS_INIT;
    an_image img = {0, 0, NULL};
    uint64_t hv = 1469598103934665603ull;
    for (size_t i = 0; i < (size_t)w * h; i++)
        hv = (hv ^ px[i]) * 1099511628211ull;
    p->hash[page] = hv;
    int rc = an_binarize(&g, &bo, &img, err);
    if (!rc)
        rc = an_ch_compute(&img, &co, &p->res[page], err);
    if (!rc) {
        p->solid[page] = an_image_solid_fraction(&img);
        p->maxval[page] = maxval;
        p->n = page + 1;
    }
    an_image_destroy(&img);
    return rc;
}

/* The C_H of two reads agree exactly, division by division. */
static void same_ch(const an_ch_result *a, const an_ch_result *b, const char *what, int page)
{
    CHECK_EQ_INT(a->ndiv, b->ndiv);
    for (int j = 0; j < a->ndiv && j < b->ndiv; j++) {
        CHECK_MSG(a->div[j].defined == b->div[j].defined && a->div[j].ch == b->div[j].ch,
                  "%s, page %d, j = %d: C_H %.17g (defined %d), its PNG %.17g (defined %d)", what,
                  page + 1, j + 1, a->div[j].ch, a->div[j].defined, b->div[j].ch,
                  b->div[j].defined);
    }
}

static void path_in_tmp(char *buf, size_t cap, const char *name)
{
    snprintf(buf, cap, "%s/%s", th_tmp_dir(), name);
}

TEST(jpeg_photo_has_the_ch_of_its_png_conversion)
{
    const int w = 160, h = 120;
    uint16_t *s = malloc(sizeof *s * w * h * 3);
    /* colours far from grey, so that the RGB to grey weights matter */
    const unsigned on3[3] = {250, 120, 40}, off3[3] = {20, 110, 220};
    const unsigned on1[1] = {190}, off1[1] = {55};
    for (int channels = 3; channels >= 1; channels -= 2) {
        char jpg[1200], png[1200];
        path_in_tmp(jpg, sizeof jpg, channels == 3 ? "photo.jpg" : "grey.jpg");
        path_in_tmp(png, sizeof png, channels == 3 ? "photo.png" : "grey.png");
        grains(s, w, h, channels, channels == 3 ? on3 : on1, channels == 3 ? off3 : off1, 12, 255,
               16u + (uint32_t)channels);
        CHECK(write_jpeg(jpg, w, h, channels, s, 88) == 0);
        int dw = 0, dh = 0, dc = 0;
        uint16_t *dec = decode_jpeg(jpg, &dw, &dh, &dc);
        CHECK(dec && dw == w && dh == h && dc == channels);
        CHECK(dec && write_png(png, dw, dh, dc, 8, dec) == 0);
        free(dec);
        pages *a = calloc(1, sizeof *a), *b = calloc(1, sizeof *b);
        io_image_format fa = IO_IMAGE_UNKNOWN, fb = IO_IMAGE_UNKNOWN;
        int na = 0, nb = 0;
        core_error err;
        CHECK_MSG(io_image_read_pages(jpg, on_page, a, &fa, &na, &err) == CORE_OK, "%s: %s", jpg,
                  err.msg);
        CHECK_MSG(io_image_read_pages(png, on_page, b, &fb, &nb, &err) == CORE_OK, "%s: %s", png,
                  err.msg);
        CHECK_EQ_INT(fa, IO_IMAGE_JPEG);
        CHECK_EQ_INT(fb, IO_IMAGE_PNG);
        CHECK_EQ_INT(na, 1);
        CHECK_EQ_INT(nb, 1);
        CHECK_EQ_INT(a->maxval[0], 255);
        /* a real image, not a trivial one: grains and ground both present */
        CHECK_MSG(a->solid[0] > 0.1 && a->solid[0] < 0.9, "solid fraction %g", a->solid[0]);
        CHECK(a->res[0].ndiv == 5 && a->res[0].div[4].defined);
        CHECK(a->solid[0] == b->solid[0]);
        CHECK(a->hash[0] == b->hash[0]);
        same_ch(&a->res[0], &b->res[0], jpg, 0);
        free(a);
        free(b);
    }
    free(s);
}

TEST(tiff16_stack_of_64_slices_has_the_ch_of_its_png_slices)
{
    const int w = 64, h = 64, n = 64;
    char tif[1200];
    path_in_tmp(tif, sizeof tif, "stack.tif");
    uint16_t *s = malloc(sizeof *s * w * h * n);
    const unsigned on[1] = {40000}, off[1] = {12000};
    for (int k = 0; k < n; k++) /* particles and pores on both sides of 0.5 * 65535 */
        grains(s + (size_t)k * w * h, w, h, 1, on, off, 3000, 65535, 1000u + (uint32_t)k);
    TIFF *t = TIFFOpen(tif, "w");
    CHECK(t != NULL);
    for (int k = 0; t && k < n; k++) {
        TIFFSetField(t, TIFFTAG_IMAGEWIDTH, (uint32_t)w);
        TIFFSetField(t, TIFFTAG_IMAGELENGTH, (uint32_t)h);
        TIFFSetField(t, TIFFTAG_BITSPERSAMPLE, 16);
        TIFFSetField(t, TIFFTAG_SAMPLESPERPIXEL, 1);
        TIFFSetField(t, TIFFTAG_PHOTOMETRIC, PHOTOMETRIC_MINISBLACK);
        TIFFSetField(t, TIFFTAG_PLANARCONFIG, PLANARCONFIG_CONTIG);
        TIFFSetField(t, TIFFTAG_COMPRESSION, k % 2 ? COMPRESSION_ADOBE_DEFLATE : COMPRESSION_NONE);
        TIFFSetField(t, TIFFTAG_ROWSPERSTRIP, 16);
        TIFFSetField(t, TIFFTAG_SUBFILETYPE, FILETYPE_PAGE);
        TIFFSetField(t, TIFFTAG_PAGENUMBER, (uint16_t)k, (uint16_t)n);
        for (int y = 0; y < h; y++)
            CHECK(TIFFWriteScanline(t, s + ((size_t)k * h + y) * w, (uint32_t)y, 0) == 1);
        CHECK(TIFFWriteDirectory(t) == 1);
    }
    if (t)
        TIFFClose(t);
    pages *st = calloc(1, sizeof *st), *one = calloc(1, sizeof *one);
    io_image_format f = IO_IMAGE_UNKNOWN;
    int np = 0;
    core_error err;
    CHECK_MSG(io_image_read_pages(tif, on_page, st, &f, &np, &err) == CORE_OK, "%s: %s", tif,
              err.msg);
    CHECK_EQ_INT(f, IO_IMAGE_TIFF);
    CHECK_EQ_INT(np, n);
    CHECK_EQ_INT(st->n, n);
    int nontrivial = 0;
    for (int k = 0; k < n && k < st->n; k++) {
        char png[1200], name[32];
        snprintf(name, sizeof name, "slice%02d.png", k);
        path_in_tmp(png, sizeof png, name);
        CHECK(write_png(png, w, h, 1, 16, s + (size_t)k * w * h) == 0);
        int n1 = 0;
        memset(one, 0, sizeof *one);
        CHECK_MSG(io_image_read_pages(png, on_page, one, NULL, &n1, &err) == CORE_OK, "%s: %s", png,
                  err.msg);
        CHECK_EQ_INT(n1, 1);
        CHECK_EQ_INT(st->maxval[k], 65535);
        CHECK_EQ_INT(one->maxval[0], 65535);
        CHECK(st->solid[k] == one->solid[0]);
        CHECK_MSG(st->hash[k] == one->hash[0], "page %d: other grey values than its PNG", k + 1);
        nontrivial += st->solid[k] > 0.05 && st->solid[k] < 0.95 && st->res[k].div[4].defined;
        same_ch(&st->res[k], &one->res[0], tif, k);
    }
    CHECK_MSG(nontrivial == n, "%d of %d slices have grains and pores and C_H at j = 5", nontrivial,
              n);
    free(st);
    free(one);
    free(s);
}

TEST(foreign_and_broken_files_name_the_file_and_the_formats_known)
{
    char gif[1200], jpg[1200], half[1200];
    path_in_tmp(gif, sizeof gif, "photo.gif");
    path_in_tmp(jpg, sizeof jpg, "whole.jpg");
    path_in_tmp(half, sizeof half, "half.jpg");
    FILE *f = fopen(gif, "wb");
    CHECK(f && fwrite("GIF89a\x10\0\x10\0\0\0\0", 1, 13, f) == 13);
    if (f)
        fclose(f);
    pages *p = calloc(1, sizeof *p);
    io_image_format fmt = IO_IMAGE_PNG;
    int np = -1;
    core_error err;
    CHECK_EQ_INT(io_image_read_pages(gif, on_page, p, &fmt, &np, &err), CORE_EINVAL);
    CHECK_EQ_INT(fmt, IO_IMAGE_UNKNOWN);
    CHECK_CONTAINS(err.msg, gif);
    CHECK_CONTAINS(err.msg, "GIF");
    CHECK_CONTAINS(err.msg, IO_IMAGE_FORMATS);
    /* a JPEG cut in half: refused, not filled with grey */
    const int w = 64, h = 48;
    uint16_t *s = malloc(sizeof *s * w * h);
    const unsigned on[1] = {220}, off[1] = {30};
    grains(s, w, h, 1, on, off, 5, 255, 7);
    CHECK(write_jpeg(jpg, w, h, 1, s, 90) == 0);
    char *data = NULL;
    size_t len = 0;
    CHECK(io_read_file(jpg, 1 << 20, &data, &len, &err) == CORE_OK);
    f = fopen(half, "wb");
    CHECK(f && fwrite(data, 1, len / 2, f) == len / 2);
    if (f)
        fclose(f);
    core_free(data);
    memset(p, 0, sizeof *p);
    CHECK_EQ_INT(io_image_read_pages(half, on_page, p, &fmt, &np, &err), CORE_EINVAL);
    CHECK_CONTAINS(err.msg, half);
    CHECK_CONTAINS(err.msg, "truncated");
    free(p);
    free(s);
}

TEST(tiff8_stack_pages_and_min_is_white_match_their_png_slices)
{
    const int w = 70, h = 50, n = 4;
    char tif[1200];
    path_in_tmp(tif, sizeof tif, "stack8.tif");
    uint16_t *s = malloc(sizeof *s * w * h * n);
    const unsigned on[1] = {210}, off[1] = {40};
    for (int k = 0; k < n; k++)
        grains(s + (size_t)k * w * h, w, h, 1, on, off, 20, 255, 77u + (uint32_t)k);
    TIFF *t = TIFFOpen(tif, "w");
    CHECK(t != NULL);
    uint8_t row[70];
    for (int k = 0; t && k < n; k++) {
        int white = k == 2; /* page 3 stored min-is-white: 0 is white */
        TIFFSetField(t, TIFFTAG_IMAGEWIDTH, (uint32_t)w);
        TIFFSetField(t, TIFFTAG_IMAGELENGTH, (uint32_t)h);
        TIFFSetField(t, TIFFTAG_BITSPERSAMPLE, 8);
        TIFFSetField(t, TIFFTAG_SAMPLESPERPIXEL, 1);
        TIFFSetField(t, TIFFTAG_PHOTOMETRIC,
                     white ? PHOTOMETRIC_MINISWHITE : PHOTOMETRIC_MINISBLACK);
        TIFFSetField(t, TIFFTAG_PLANARCONFIG, PLANARCONFIG_CONTIG);
        TIFFSetField(t, TIFFTAG_COMPRESSION, COMPRESSION_LZW);
        TIFFSetField(t, TIFFTAG_ROWSPERSTRIP, 8);
        for (int y = 0; y < h; y++) {
            for (int x = 0; x < w; x++) {
                uint16_t v = s[((size_t)k * h + y) * w + x];
                row[x] = (uint8_t)(white ? 255 - v : v);
            }
            CHECK(TIFFWriteScanline(t, row, (uint32_t)y, 0) == 1);
        }
        CHECK(TIFFWriteDirectory(t) == 1);
    }
    if (t)
        TIFFClose(t);
    pages *st = calloc(1, sizeof *st), *one = calloc(1, sizeof *one);
    int np = 0;
    core_error err;
    CHECK_MSG(io_image_read_pages(tif, on_page, st, NULL, &np, &err) == CORE_OK, "%s: %s", tif,
              err.msg);
    CHECK_EQ_INT(np, n);
    for (int k = 0; k < n && k < st->n; k++) {
        char png[1200], name[32];
        snprintf(name, sizeof name, "slice8_%d.png", k);
        path_in_tmp(png, sizeof png, name);
        CHECK(write_png(png, w, h, 1, 8, s + (size_t)k * w * h) == 0);
        memset(one, 0, sizeof *one);
        int n1 = 0;
        CHECK_MSG(io_image_read_pages(png, on_page, one, NULL, &n1, &err) == CORE_OK, "%s: %s", png,
                  err.msg);
        CHECK_EQ_INT(st->maxval[k], 255);
        CHECK_MSG(st->hash[k] == one->hash[0], "page %d: other grey values than its PNG", k + 1);
        CHECK(st->solid[k] > 0.05 && st->solid[k] < 0.95);
        same_ch(&st->res[k], &one->res[0], tif, k);
    }
    free(st);
    free(one);
    free(s);
}
