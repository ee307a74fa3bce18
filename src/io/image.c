/*
 * image.c - photographs and section stacks in the formats they come in, for
 * `suffsim ch` (issue 16): JPEG (libjpeg-turbo's libjpeg API) and TIFF
 * (libtiff), every page of a multi-page TIFF read as one image, and the
 * dispatch by the file's first bytes that also sends PNG files to png.c.
 *
 * Every reader gives one grey channel per page, row-major, as
 * io_png_read_gray does: RGB converted with MATLAB rgb2gray's weights
 * (io_rgb2gray), 8-bit samples with maxval 255, 16-bit ones kept at 16 bits
 * (maxval 65535), alpha ignored.  Hostile headers cannot make us allocate
 * more than IO_PNG_MAX_PIXELS pixels per page; a truncated or corrupt file is
 * CORE_EINVAL naming the file and the library's message.
 *
 * libjpeg reports errors by longjmp: every call that can jump is made
 * between setjmp and the cleanup, and what the cleanup frees is volatile.
 * libtiff reports through per-file handlers (TIFFOpenExt), so nothing
 * global is touched.
 */
#include "io_image.h"

#include <errno.h>
#include <stdio.h> /* before jpeglib.h, which uses FILE */
#include <jpeglib.h>
#include <setjmp.h>
#include <stdarg.h>
#include <string.h>
#include <tiffio.h>

/* At most this many pages in one TIFF file. */
#define IO_TIFF_MAX_PAGES 100000

const char *io_image_format_name(io_image_format f)
{
    switch (f) {
    case IO_IMAGE_PNG:
        return "PNG";
    case IO_IMAGE_JPEG:
        return "JPEG";
    case IO_IMAGE_TIFF:
        return "TIFF";
    default:
        return "unknown";
    }
}

/* ---- JPEG ------------------------------------------------------------------- */

typedef struct jpeg_err {
    struct jpeg_error_mgr pub;
    jmp_buf jump;
    char msg[JMSG_LENGTH_MAX];
    char warning[JMSG_LENGTH_MAX];
} jpeg_err;

static void jpeg_on_error(j_common_ptr c)
{
    jpeg_err *e = (jpeg_err *)c->err;
    (*c->err->format_message)(c, e->msg);
    longjmp(e->jump, 1);
}

/* Warnings (level -1) are kept: libjpeg fills a truncated file with grey and
 * only warns ("Premature end of JPEG file"); we refuse such a file. */
static void jpeg_on_message(j_common_ptr c, int level)
{
    jpeg_err *e = (jpeg_err *)c->err;
    if (level < 0) {
        c->err->num_warnings++;
        if (!e->warning[0])
            (*c->err->format_message)(c, e->warning);
    }
}

int io_jpeg_read_gray(const char *path, int *w, int *h, uint16_t **px, unsigned *maxval,
                      core_error *err)
{
    struct jpeg_decompress_struct ci;
    jpeg_err je;
    uint16_t *volatile out = NULL;
    JSAMPLE *volatile row = NULL;
    volatile int rc = CORE_OK, created = 0;
    *px = NULL;
    *w = *h = 0;
    *maxval = 0;
    FILE *f = fopen(path, "rb");
    if (!f)
        return core_error_set(err, CORE_EIO, "cannot open %s: %s", path, strerror(errno));
    memset(&je, 0, sizeof je);
    ci.err = jpeg_std_error(&je.pub);
    je.pub.error_exit = jpeg_on_error;
    je.pub.emit_message = jpeg_on_message;
    if (setjmp(je.jump)) {
        rc = core_error_set(err, CORE_EINVAL, "%s: corrupt or truncated JPEG: %s", path, je.msg);
        goto out;
    }
    jpeg_create_decompress(&ci);
    created = 1;
    jpeg_stdio_src(&ci, f);
    jpeg_read_header(&ci, TRUE);
    if ((uint64_t)ci.image_width * ci.image_height > IO_PNG_MAX_PIXELS) {
        rc = core_error_set(err, CORE_ERANGE, "%s: %u x %u pixels is more than the %u supported",
                            path, (unsigned)ci.image_width, (unsigned)ci.image_height,
                            IO_PNG_MAX_PIXELS);
        goto out;
    }
    if (ci.jpeg_color_space == JCS_CMYK || ci.jpeg_color_space == JCS_YCCK) {
        rc = core_error_set(err, CORE_EINVAL,
                            "%s: a CMYK JPEG; convert it to RGB or grey first (e.g. "
                            "`convert %s -colorspace sRGB out.png`)",
                            path, path);
        goto out;
    }
    ci.out_color_space = ci.jpeg_color_space == JCS_GRAYSCALE ? JCS_GRAYSCALE : JCS_RGB;
    jpeg_start_decompress(&ci);
    size_t width = ci.output_width, height = ci.output_height;
    int channels = ci.output_components;
    out = core_malloc(width * height * sizeof(uint16_t) + 1);
    row = core_malloc(width * (size_t)channels + 1);
    if (!out || !row) {
        rc = core_error_set(err, CORE_ENOMEM, "no memory for a %zu x %zu image", width, height);
        goto out;
    }
    while (ci.output_scanline < ci.output_height) {
        size_t y = ci.output_scanline;
        JSAMPROW rows[1] = {row};
        if (jpeg_read_scanlines(&ci, rows, 1) != 1)
            break;
        uint16_t *o = out + y * width;
        if (channels == 1)
            for (size_t x = 0; x < width; x++)
                o[x] = row[x];
        else
            for (size_t x = 0; x < width; x++)
                o[x] = io_rgb2gray(row[3 * x], row[3 * x + 1], row[3 * x + 2]);
    }
    jpeg_finish_decompress(&ci);
    if (je.pub.num_warnings) {
        rc =
            core_error_set(err, CORE_EINVAL, "%s: corrupt or truncated JPEG: %s", path, je.warning);
        goto out;
    }
    *px = out;
    out = NULL;
    *w = (int)width;
    *h = (int)height;
    *maxval = 255;
out:
    if (created)
        jpeg_destroy_decompress(&ci);
    core_free(out);
    core_free(row);
    (void)fclose(f); /* read only: nothing to lose */
    return rc;
}

/* ---- TIFF ------------------------------------------------------------------- */

typedef struct tiff_msg {
    char msg[256];
} tiff_msg;

static int tiff_on_error(TIFF *tif, void *user, const char *module, const char *fmt, va_list ap)
{
    (void)tif;
    (void)module;
    tiff_msg *m = user;
    if (m && !m->msg[0])
        vsnprintf(m->msg, sizeof m->msg, fmt, ap);
    return 1; /* handled: libtiff's global handler (stderr) is not called */
}

static int tiff_on_warning(TIFF *tif, void *user, const char *module, const char *fmt, va_list ap)
{
    (void)tif;
    (void)user;
    (void)module;
    (void)fmt;
    (void)ap;
    return 1;
}

/* One grey or RGB sample row of spp samples of bps bits into grey values. */
static void tiff_row_to_gray(const uint8_t *src, uint32_t n, int spp, int bps, int photometric,
                             uint16_t *o)
{
    for (uint32_t x = 0; x < n; x++) {
        unsigned v[3] = {0, 0, 0};
        int nc = photometric == PHOTOMETRIC_RGB ? 3 : 1;
        for (int c = 0; c < nc; c++) {
            size_t k = (size_t)x * spp + c;
            if (bps == 16) {
                uint16_t s;
                memcpy(&s, src + 2 * k, 2); /* libtiff gives host order */
                v[c] = s;
            } else if (bps == 8) {
                v[c] = src[k];
            } else { /* 1 bit */
                v[c] = (src[k >> 3] >> (7 - (k & 7)) & 1) ? 255 : 0;
            }
        }
        unsigned g = nc == 3 ? io_rgb2gray(v[0], v[1], v[2]) : v[0];
        if (photometric == PHOTOMETRIC_MINISWHITE)
            g = (bps == 16 ? 65535u : 255u) - g;
        o[x] = (uint16_t)g;
    }
}

/* The current page of tif into a new grey image. */
static int tiff_page(TIFF *tif, const char *path, int page, tiff_msg *m, uint32_t *pw, uint32_t *ph,
                     uint16_t **pout, unsigned *maxval, core_error *err)
{
    uint32_t w = 0, h = 0;
    uint16_t bps = 1, spp = 1, photometric = PHOTOMETRIC_MINISBLACK, planar = PLANARCONFIG_CONTIG,
             sfmt = SAMPLEFORMAT_UINT;
    TIFFGetField(tif, TIFFTAG_IMAGEWIDTH, &w);
    TIFFGetField(tif, TIFFTAG_IMAGELENGTH, &h);
    TIFFGetFieldDefaulted(tif, TIFFTAG_BITSPERSAMPLE, &bps);
    TIFFGetFieldDefaulted(tif, TIFFTAG_SAMPLESPERPIXEL, &spp);
    TIFFGetFieldDefaulted(tif, TIFFTAG_PLANARCONFIG, &planar);
    TIFFGetFieldDefaulted(tif, TIFFTAG_SAMPLEFORMAT, &sfmt);
    if (!TIFFGetField(tif, TIFFTAG_PHOTOMETRIC, &photometric))
        photometric = spp >= 3 ? PHOTOMETRIC_RGB : PHOTOMETRIC_MINISBLACK;
    if (w == 0 || h == 0)
        return core_error_set(err, CORE_EINVAL, "%s: page %d: an empty %u x %u TIFF image", path,
                              page + 1, (unsigned)w, (unsigned)h);
    if ((uint64_t)w * h > IO_PNG_MAX_PIXELS)
        return core_error_set(err, CORE_ERANGE,
                              "%s: page %d: %u x %u pixels is more than the %u supported", path,
                              page + 1, (unsigned)w, (unsigned)h, IO_PNG_MAX_PIXELS);
    if (sfmt != SAMPLEFORMAT_UINT && sfmt != SAMPLEFORMAT_VOID)
        return core_error_set(err, CORE_EINVAL,
                              "%s: page %d: %s samples are not supported (unsigned integer "
                              "samples of 1, 8 or 16 bits are)",
                              path, page + 1,
                              sfmt == SAMPLEFORMAT_IEEEFP ? "floating-point" : "signed integer");
    uint16_t *out = core_malloc((size_t)w * h * sizeof *out + 1);
    if (!out)
        return core_error_set(err, CORE_ENOMEM, "no memory for a %u x %u image", (unsigned)w,
                              (unsigned)h);
    int grey = photometric == PHOTOMETRIC_MINISBLACK || photometric == PHOTOMETRIC_MINISWHITE;
    int direct = planar == PLANARCONFIG_CONTIG && (bps == 8 || bps == 16 || (bps == 1 && grey)) &&
                 ((grey && spp <= 2) || (photometric == PHOTOMETRIC_RGB && spp >= 3 && spp <= 4));
    int rc = CORE_OK;
    if (direct && !TIFFIsTiled(tif)) {
        tmsize_t line = TIFFScanlineSize(tif);
        uint8_t *buf = line > 0 ? core_malloc((size_t)line + 8) : NULL;
        if (!buf)
            rc = core_error_set(err, line > 0 ? CORE_ENOMEM : CORE_EINVAL,
                                "%s: page %d: cannot read the TIFF rows: %s", path, page + 1,
                                m->msg[0] ? m->msg : "bad row size");
        for (uint32_t y = 0; buf && !rc && y < h; y++) {
            if (TIFFReadScanline(tif, buf, y, 0) < 0)
                rc = core_error_set(err, CORE_EINVAL,
                                    "%s: page %d: corrupt or truncated TIFF (row %u): %s", path,
                                    page + 1, (unsigned)y, m->msg[0] ? m->msg : "read error");
            else
                tiff_row_to_gray(buf, w, spp, bps, photometric, out + (size_t)y * w);
        }
        core_free(buf);
    } else if (direct) {
        uint32_t tw = 0, th = 0;
        TIFFGetField(tif, TIFFTAG_TILEWIDTH, &tw);
        TIFFGetField(tif, TIFFTAG_TILELENGTH, &th);
        tmsize_t tsize = TIFFTileSize(tif);
        uint8_t *buf = tw && th && tsize > 0 ? core_malloc((size_t)tsize + 8) : NULL;
        uint16_t *g = tw ? core_malloc((size_t)tw * sizeof *g) : NULL;
        if (!buf || !g)
            rc = core_error_set(err, CORE_EINVAL, "%s: page %d: cannot read the TIFF tiles: %s",
                                path, page + 1, m->msg[0] ? m->msg : "bad tile size");
        size_t rowbytes = tw && th ? (size_t)tsize / th : 0;
        for (uint32_t y0 = 0; buf && g && !rc && y0 < h; y0 += th)
            for (uint32_t x0 = 0; !rc && x0 < w; x0 += tw) {
                if (TIFFReadTile(tif, buf, x0, y0, 0, 0) < 0) {
                    rc = core_error_set(
                        err, CORE_EINVAL,
                        "%s: page %d: corrupt or truncated TIFF (tile at %u,%u): %s", path,
                        page + 1, (unsigned)x0, (unsigned)y0, m->msg[0] ? m->msg : "read error");
                    break;
                }
                for (uint32_t y = 0; y < th && y0 + y < h; y++) {
                    uint32_t n = w - x0 < tw ? w - x0 : tw;
                    tiff_row_to_gray(buf + y * rowbytes, n, spp, bps, photometric, g);
                    memcpy(out + (size_t)(y0 + y) * w + x0, g, n * sizeof *g);
                }
            }
        core_free(buf);
        core_free(g);
    } else {
        /* palette, YCbCr, CMYK, planar, 2/4-bit ...: libtiff's RGBA
         * interface (8 bits per channel) */
        char emsg[1024] = "";
        uint32_t *rgba = NULL;
        if (!TIFFRGBAImageOK(tif, emsg))
            rc = core_error_set(err, CORE_EINVAL,
                                "%s: page %d: this kind of TIFF is not supported: %s", path,
                                page + 1, emsg);
        else if (!(rgba = core_malloc((size_t)w * h * sizeof *rgba + 4)))
            rc = core_error_set(err, CORE_ENOMEM, "no memory for a %u x %u image", (unsigned)w,
                                (unsigned)h);
        else if (!TIFFReadRGBAImageOriented(tif, w, h, rgba, ORIENTATION_TOPLEFT, 0))
            rc = core_error_set(err, CORE_EINVAL, "%s: page %d: corrupt or truncated TIFF: %s",
                                path, page + 1, m->msg[0] ? m->msg : "read error");
        else
            for (size_t k = 0; k < (size_t)w * h; k++)
                out[k] = io_rgb2gray(TIFFGetR(rgba[k]), TIFFGetG(rgba[k]), TIFFGetB(rgba[k]));
        core_free(rgba);
        bps = 8;
    }
    if (rc) {
        core_free(out);
        return rc;
    }
    *pw = w;
    *ph = h;
    *pout = out;
    *maxval = bps == 16 ? 65535u : 255u;
    return CORE_OK;
}

int io_tiff_read_pages(const char *path, io_page_fn fn, void *ctx, int *npages, core_error *err)
{
    tiff_msg m = {""};
    *npages = 0;
    FILE *probe = fopen(path, "rb");
    if (!probe)
        return core_error_set(err, CORE_EIO, "cannot open %s: %s", path, strerror(errno));
    (void)fclose(probe); /* only a probe: can it be opened */
    TIFFOpenOptions *opts = TIFFOpenOptionsAlloc();
    if (!opts)
        return core_error_set(err, CORE_ENOMEM, "no memory for libtiff");
    TIFFOpenOptionsSetErrorHandlerExtR(opts, tiff_on_error, &m);
    TIFFOpenOptionsSetWarningHandlerExtR(opts, tiff_on_warning, NULL);
    /* no single buffer larger than a page of 16-bit RGBA samples may be */
    TIFFOpenOptionsSetMaxSingleMemAlloc(opts, (tmsize_t)IO_PNG_MAX_PIXELS * 8);
    TIFF *tif = TIFFOpenExt(path, "r", opts);
    TIFFOpenOptionsFree(opts);
    if (!tif)
        return core_error_set(err, CORE_EINVAL, "%s: corrupt or truncated TIFF: %s", path,
                              m.msg[0] ? m.msg : "libtiff cannot open it");
    int rc = CORE_OK, page = 0;
    do {
        if (page >= IO_TIFF_MAX_PAGES) {
            rc =
                core_error_set(err, CORE_ERANGE, "%s: more than %d pages", path, IO_TIFF_MAX_PAGES);
            break;
        }
        uint32_t w = 0, h = 0;
        uint16_t *px = NULL;
        unsigned maxval = 0;
        m.msg[0] = '\0';
        if ((rc = tiff_page(tif, path, page, &m, &w, &h, &px, &maxval, err)))
            break;
        rc = fn(ctx, page, (int)w, (int)h, px, maxval, err);
        core_free(px);
        if (rc)
            break;
        page++;
        m.msg[0] = '\0';
    } while (TIFFReadDirectory(tif));
    if (!rc && m.msg[0])
        rc = core_error_set(err, CORE_EINVAL, "%s: corrupt TIFF after page %d: %s", path, page,
                            m.msg);
    TIFFClose(tif);
    if (!rc)
        *npages = page;
    return rc;
}

int io_tiff_write_pages(const char *path, int w, int h, int npages, const uint8_t *px,
                        core_error *err)
{
    if (w < 1 || h < 1 || npages < 1 || npages > IO_TIFF_MAX_PAGES ||
        (uint64_t)w * (uint64_t)h > IO_PNG_MAX_PIXELS)
        return core_error_set(err, CORE_EINVAL, "%s: cannot write %d pages of %d x %d pixels", path,
                              npages, w, h);
    tiff_msg m = {""};
    TIFFOpenOptions *opts = TIFFOpenOptionsAlloc();
    if (!opts)
        return core_error_set(err, CORE_ENOMEM, "no memory for libtiff");
    TIFFOpenOptionsSetErrorHandlerExtR(opts, tiff_on_error, &m);
    TIFFOpenOptionsSetWarningHandlerExtR(opts, tiff_on_warning, NULL);
    /* "w8" would be BigTIFF; a stack over 4 GiB is refused by libtiff */
    TIFF *tif = TIFFOpenExt(path, "w", opts);
    TIFFOpenOptionsFree(opts);
    if (!tif)
        return core_error_set(err, CORE_EIO, "cannot write %s: %s", path,
                              m.msg[0] ? m.msg : strerror(errno));
    int rc = CORE_OK;
    const size_t page = (size_t)w * (size_t)h;
    for (int k = 0; k < npages && !rc; k++) {
        TIFFSetField(tif, TIFFTAG_IMAGEWIDTH, (uint32_t)w);
        TIFFSetField(tif, TIFFTAG_IMAGELENGTH, (uint32_t)h);
        TIFFSetField(tif, TIFFTAG_BITSPERSAMPLE, 8);
        TIFFSetField(tif, TIFFTAG_SAMPLESPERPIXEL, 1);
        TIFFSetField(tif, TIFFTAG_PHOTOMETRIC, PHOTOMETRIC_MINISBLACK);
        TIFFSetField(tif, TIFFTAG_PLANARCONFIG, PLANARCONFIG_CONTIG);
        TIFFSetField(tif, TIFFTAG_COMPRESSION, COMPRESSION_NONE);
        TIFFSetField(tif, TIFFTAG_ROWSPERSTRIP, (uint32_t)h);
        TIFFSetField(tif, TIFFTAG_SUBFILETYPE, FILETYPE_PAGE);
        TIFFSetField(tif, TIFFTAG_PAGENUMBER, (uint16_t)(k < 65535 ? k : 65535),
                     (uint16_t)(npages < 65535 ? npages : 65535));
        /* libtiff takes a non-const buffer but does not write to it
         * without compression */
        if (TIFFWriteEncodedStrip(tif, 0, (void *)(uintptr_t)(px + (size_t)k * page),
                                  (tmsize_t)page) < 0 ||
            !TIFFWriteDirectory(tif))
            rc = core_error_set(err, CORE_EIO, "cannot write %s (page %d): %s", path, k + 1,
                                m.msg[0] ? m.msg : "write error");
    }
    TIFFClose(tif);
    return rc;
}

/* ---- any image --------------------------------------------------------------- */

io_image_format io_image_sniff(const uint8_t *head, size_t n)
{
    static const uint8_t png[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
    if (n >= 8 && memcmp(head, png, 8) == 0)
        return IO_IMAGE_PNG;
    if (n >= 3 && head[0] == 0xff && head[1] == 0xd8 && head[2] == 0xff)
        return IO_IMAGE_JPEG;
    if (n >= 4 &&
        ((head[0] == 'I' && head[1] == 'I' && (head[2] == 42 || head[2] == 43) && head[3] == 0) ||
         (head[0] == 'M' && head[1] == 'M' && head[2] == 0 && (head[3] == 42 || head[3] == 43))))
        return IO_IMAGE_TIFF;
    return IO_IMAGE_UNKNOWN;
}

/* What a file that is none of ours looks like, for the message. */
static const char *foreign_name(const uint8_t *h, size_t n)
{
    if (n >= 4 && memcmp(h, "GIF8", 4) == 0)
        return "a GIF image";
    if (n >= 2 && h[0] == 'B' && h[1] == 'M')
        return "a BMP image";
    if (n >= 12 && memcmp(h, "RIFF", 4) == 0 && memcmp(h + 8, "WEBP", 4) == 0)
        return "a WebP image";
    if (n >= 2 && h[0] == 'P' && h[1] >= '1' && h[1] <= '7')
        return "a Netpbm (PBM/PGM/PPM) image";
    if (n >= 12 && memcmp(h + 4, "ftyp", 4) == 0)
        return "an HEIF/AVIF image or a video";
    if (n >= 4 && memcmp(h, "\x89HDF", 4) == 0)
        return "an HDF5 file";
    if (n >= 5 && memcmp(h, "ITEM:", 5) == 0)
        return "a LIGGGHTS dump (use --packing FILE)";
    return "of an unknown format";
}

int io_image_read_pages(const char *path, io_page_fn fn, void *ctx, io_image_format *format,
                        int *npages, core_error *err)
{
    uint8_t head[16];
    *npages = 0;
    if (format)
        *format = IO_IMAGE_UNKNOWN;
    FILE *f = fopen(path, "rb");
    if (!f)
        return core_error_set(err, CORE_EIO, "cannot open %s: %s", path, strerror(errno));
    size_t n = fread(head, 1, sizeof head, f);
    (void)fclose(f); /* read only: nothing to lose */
    io_image_format fmt = io_image_sniff(head, n);
    if (format)
        *format = fmt;
    if (fmt == IO_IMAGE_TIFF)
        return io_tiff_read_pages(path, fn, ctx, npages, err);
    if (fmt == IO_IMAGE_UNKNOWN)
        return core_error_set(err, CORE_EINVAL,
                              "%s is not an image suffsim can read: it is %s (the formats known "
                              "are %s)",
                              path, n == 0 ? "empty" : foreign_name(head, n), IO_IMAGE_FORMATS);
    int w = 0, h = 0;
    uint16_t *px = NULL;
    unsigned maxval = 0;
    int rc = fmt == IO_IMAGE_PNG ? io_png_read_gray(path, &w, &h, &px, &maxval, err)
                                 : io_jpeg_read_gray(path, &w, &h, &px, &maxval, err);
    if (rc)
        return rc;
    rc = fn(ctx, 0, w, h, px, maxval, err);
    core_free(px);
    if (!rc)
        *npages = 1;
    return rc;
}
