/*
 * io_image.h - images and figures: PNG written and read, JPEG and TIFF read (any
 * image told by its first bytes), and the SVG charts of `suffsim report`.
 */
#ifndef SUFFSIM_IO_IMAGE_H
#define SUFFSIM_IO_IMAGE_H

#include "core.h"

#include <stddef.h>
#include <stdint.h>

/* ---- PNG images (owned by the analysis work, issue 5) ------------------------ */

/* Largest PNG accepted: each side at most this many pixels, and at most
 * IO_PNG_MAX_PIXELS pixels in all (a hostile header cannot make us allocate
 * gigabytes). */
#define IO_PNG_MAX_SIDE 65536u
#define IO_PNG_MAX_PIXELS (1u << 28)

/* Read a PNG of any colour type and bit depth as one grey channel, row-major:
 * grey stays grey (1/2/4-bit expanded to 8), palette and RGB images are
 * converted with MATLAB rgb2gray's weights (0.2989 R + 0.5870 G + 0.1140 B,
 * rounded), alpha and tRNS are ignored.  *maxval is 255 for sources of up to
 * 8 bits per sample and 65535 for 16-bit ones (kept at full depth).  *px is
 * freed with core_free.  A truncated or corrupt file is CORE_EINVAL with
 * libpng's message; an unreadable one CORE_EIO. */
int io_png_read_gray(const char *path, int *w, int *h, uint16_t **px, unsigned *maxval,
                     core_error *err);

/* Write a grey PNG of w x h bytes: bits = 1 writes nonzero as white (1) and
 * zero as black, bits = 8 writes the bytes as they are.  zlevel is the zlib
 * level (0..9, -1 the default). */
int io_png_write_gray(const char *path, int w, int h, const uint8_t *px, int bits, int zlevel,
                      core_error *err);

/* MATLAB rgb2gray of one pixel: 0.2989 R + 0.5870 G + 0.1140 B, rounded
 * (the conversion every reader below uses for colour images). */
uint16_t io_rgb2gray(unsigned r, unsigned g, unsigned b);

/* ---- JPEG and TIFF, and any image by its first bytes (image.c, issue 16) ---- */

#define IO_IMAGE_FORMATS "PNG, JPEG and TIFF (8 or 16 bit, multi-page TIFF stacks)"
typedef enum io_image_format {
    IO_IMAGE_UNKNOWN = 0,
    IO_IMAGE_PNG,
    IO_IMAGE_JPEG,
    IO_IMAGE_TIFF
} io_image_format;
const char *io_image_format_name(io_image_format f); /* "PNG", "JPEG", "TIFF" */
/* The format of a file from its first bytes (at least 8 for PNG). */
io_image_format io_image_sniff(const uint8_t *head, size_t n);
/* Called once per page (image) of a file: px is w x h grey values of at most
 * maxval (255 or 65535), valid during the call only.  A non-zero return
 * stops the reading and is returned. */
typedef int (*io_page_fn)(void *ctx, int page, int w, int h, const uint16_t *px, unsigned maxval,
                          core_error *err);
/* A JPEG as one grey channel (RGB by io_rgb2gray, maxval 255); CMYK JPEGs,
 * and files libjpeg warns about (truncated, corrupt), are CORE_EINVAL. */
int io_jpeg_read_gray(const char *path, int *w, int *h, uint16_t **px, unsigned *maxval,
                      core_error *err);
/* Every page of a TIFF: grey or RGB of 1, 8 or 16 bits (16 kept, maxval
 * 65535; min-is-white inverted), anything else libtiff's RGBA interface
 * reads (palette, YCbCr, 2/4-bit ...) at 8 bits; float samples refused.
 * *npages: the pages read. */
int io_tiff_read_pages(const char *path, io_page_fn fn, void *ctx, int *npages, core_error *err);
/* Write npages pages of w x h bytes (page k at px + k w h) as an
 * uncompressed 8-bit grey multi-page TIFF (min-is-black, one strip per
 * page): a stack of sections, e.g. a voxelised packing (`suffsim ch --3d
 * --write-tiff`).  I/O failures are CORE_EIO with libtiff's message. */
int io_tiff_write_pages(const char *path, int w, int h, int npages, const uint8_t *px,
                        core_error *err);
/* Any image suffsim reads, told by its first bytes (not its name): PNG and
 * JPEG give one page, TIFF one per directory.  Another format is CORE_EINVAL
 * with a message naming the file, what it seems to be and IO_IMAGE_FORMATS.
 * *format (may be NULL) is set to what was found. */
int io_image_read_pages(const char *path, io_page_fn fn, void *ctx, io_image_format *format,
                        int *npages, core_error *err);

/* ---- SVG charts (plot.c), for `suffsim report` ------------------------- */

/* A chart: x-y series (lines and/or markers, optional log x axis, shaded
 * horizontal bands), or bars over named categories, or a category map (a
 * grid of cells coloured by a 0/1 value, NaN = empty).  Non-finite points
 * are not drawn.  io_plot_svg appends a standalone <svg> element. */
typedef struct io_plot io_plot;
enum { IO_PLOT_LINES = 1, IO_PLOT_MARKERS = 2 };
io_plot *io_plot_create(const char *title, const char *xlabel, const char *ylabel);
void io_plot_destroy(io_plot *p);
void io_plot_logx(io_plot *p, int on);
void io_plot_yrange(io_plot *p, double lo, double hi);
int io_plot_xy(io_plot *p, const char *name, size_t n, const double *x, const double *y, int style);
/* A series with error bars: e[k] is the half-length of the bar at point k
 * (NaN or 0: none), e.g. a standard deviation over seeds. */
int io_plot_xy_err(io_plot *p, const char *name, size_t n, const double *x, const double *y,
                   const double *e, int style);
int io_plot_band(io_plot *p, double y0, double y1, const char *label);
int io_plot_bars(io_plot *p, size_t n, const char *const *labels, const double *values);
/* v and text (may be NULL) are ny x nx, row 0 drawn at the bottom; legend0
 * and legend1 name the values 0 and 1. */
int io_plot_map(io_plot *p, size_t nx, const char *const *xlabels, size_t ny,
                const char *const *ylabels, const double *v, const char *const *text,
                const char *legend0, const char *legend1);
int io_plot_svg(const io_plot *p, core_buf *out);

#endif /* SUFFSIM_IO_IMAGE_H */
