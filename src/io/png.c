/*
 * png.c - PNG images for the homogeneity analysis (issue 5): read any PNG as
 * one grey channel (photographs for `suffsim ch`), write 1-bit or 8-bit grey
 * section images.  libpng reports errors by longjmp; every call that can
 * jump is made between setjmp and the cleanup label, and everything the
 * cleanup frees is volatile-qualified or set before the setjmp.
 */
#include "io_image.h"

#include <errno.h>
#include <png.h>
#include <setjmp.h>
#include <string.h>
#include <sys/stat.h>

typedef struct png_ctx {
    char msg[256];
} png_ctx;

static void on_error(png_structp png, png_const_charp msg)
{
    png_ctx *c = png_get_error_ptr(png);
    snprintf(c->msg, sizeof c->msg, "%s", msg);
    png_longjmp(png, 1);
}

static void on_warning(png_structp png, png_const_charp msg)
{
    (void)png;
    (void)msg;
}

/* MATLAB rgb2gray weights (rgb2gray.m: the NTSC luma coefficients). */
uint16_t io_rgb2gray(unsigned r, unsigned g, unsigned b)
{
    double v = 0.298936021293775 * r + 0.587043074451121 * g + 0.114020904255103 * b;
    return (uint16_t)(v + 0.5);
}

/* Read all rows into buf; 1 on a libpng error (its own setjmp frame, so
 * nothing of the caller is live across the jump).  After this returns no
 * libpng call that can fail may be made by the caller. */
static int read_rows(png_structp png, png_bytep buf, size_t rowbytes, png_uint_32 height)
{
    png_bytep *volatile rows = core_malloc(sizeof(png_bytep) * (height ? height : 1));
    if (!rows) {
        png_ctx *c = png_get_error_ptr(png);
        snprintf(c->msg, sizeof c->msg, "!no memory for PNG rows");
        return 1;
    }
    if (setjmp(png_jmpbuf(png))) {
        core_free(rows);
        return 1;
    }
    for (png_uint_32 y = 0; y < height; y++)
        rows[y] = buf + (size_t)y * rowbytes;
    png_read_image(png, rows);
    png_read_end(png, NULL);
    core_free(rows);
    return 0;
}

int io_png_read_gray(const char *path, int *w, int *h, uint16_t **px, unsigned *maxval,
                     core_error *err)
{
    png_ctx ctx = {""};
    png_structp png = NULL;
    png_infop info = NULL;
    uint16_t *volatile out = NULL;
    png_bytep volatile row = NULL;
    volatile int rc = CORE_OK;
    *px = NULL;
    *w = *h = 0;
    *maxval = 0;
    FILE *f = fopen(path, "rb");
    if (!f)
        return core_error_set(err, CORE_EIO, "cannot open %s: %s", path, strerror(errno));
    uint8_t sig[8];
    if (fread(sig, 1, 8, f) != 8 || png_sig_cmp(sig, 0, 8)) {
        (void)fclose(f); /* read only: nothing to lose */
        return core_error_set(err, CORE_EINVAL, "%s is not a PNG file", path);
    }
    png = png_create_read_struct(PNG_LIBPNG_VER_STRING, &ctx, on_error, on_warning);
    if (png)
        info = png_create_info_struct(png);
    if (!png || !info) {
        rc = core_error_set(err, CORE_ENOMEM, "no memory for libpng");
        goto out;
    }
    if (setjmp(png_jmpbuf(png))) {
        rc = core_error_set(err, CORE_EINVAL, "%s: corrupt or truncated PNG: %s", path,
                            ctx.msg[0] ? ctx.msg : "libpng error");
        goto out;
    }
    png_set_user_limits(png, IO_PNG_MAX_SIDE, IO_PNG_MAX_SIDE);
    /* Ancillary chunks are buffered whole: a header that declares a 1 GB
     * zTXt chunk made libpng allocate and clear 1 GB (found by fuzzing).
     * The metadata chunks are never used here, so they are skipped unread,
     * and any other chunk buffer is capped. */
    static const png_byte kSkip[] = "tEXt\0zTXt\0iTXt\0iCCP\0sPLT\0eXIf\0tIME\0pCAL\0sCAL\0hIST\0"
                                    "oFFs\0pHYs\0";
    png_set_keep_unknown_chunks(png, PNG_HANDLE_CHUNK_NEVER, kSkip, (int)(sizeof kSkip / 5));
    png_set_chunk_malloc_max(png, 8u << 20);
    png_init_io(png, f);
    png_set_sig_bytes(png, 8);
    png_read_info(png, info);
    png_uint_32 width = png_get_image_width(png, info), height = png_get_image_height(png, info);
    int depth = png_get_bit_depth(png, info), type = png_get_color_type(png, info);
    if ((uint64_t)width * height > IO_PNG_MAX_PIXELS) {
        rc = core_error_set(err, CORE_ERANGE, "%s: %u x %u pixels is more than the %u supported",
                            path, (unsigned)width, (unsigned)height, IO_PNG_MAX_PIXELS);
        goto out;
    }
    /* deflate expands at most 1032:1, so a header that declares more raw
     * data (rows with their filter bytes) than the file could hold is
     * corrupt: refused before anything of that size is allocated. */
    struct stat sb;
    unsigned long long raw = (unsigned long long)height * (png_get_rowbytes(png, info) + 1);
    if (fstat(fileno(f), &sb) == 0 && raw > 1032ull * (unsigned long long)sb.st_size + 65536) {
        rc = core_error_set(err, CORE_EINVAL,
                            "%s: corrupt or truncated PNG: its header declares %u x %u pixels, "
                            "more than its %lld bytes can hold",
                            path, (unsigned)width, (unsigned)height, (long long)sb.st_size);
        goto out;
    }
    if (type == PNG_COLOR_TYPE_PALETTE)
        png_set_palette_to_rgb(png);
    if (type == PNG_COLOR_TYPE_GRAY && depth < 8)
        png_set_expand_gray_1_2_4_to_8(png);
    if (depth == 16)
        png_set_swap(png); /* host order on little-endian hosts; see below */
    png_set_strip_alpha(png);
    png_set_interlace_handling(png);
    png_read_update_info(png, info);
    int channels = png_get_channels(png, info), bytes = png_get_bit_depth(png, info) == 16 ? 2 : 1;
    size_t rowbytes = png_get_rowbytes(png, info);
    out = core_malloc((size_t)width * height * sizeof(uint16_t) + 1);
    row = core_malloc(rowbytes * (height ? height : 1) + 1);
    if (!out || !row) {
        rc = core_error_set(err, CORE_ENOMEM, "no memory for a %u x %u image", (unsigned)width,
                            (unsigned)height);
        goto out;
    }
    if (read_rows(png, row, rowbytes, height)) {
        rc = core_error_set(err, ctx.msg[0] == '!' ? CORE_ENOMEM : CORE_EINVAL,
                            "%s: corrupt or truncated PNG: %s", path,
                            ctx.msg[0] ? ctx.msg : "libpng error");
        goto out;
    }
    for (png_uint_32 y = 0; y < height; y++) {
        const png_bytep r = row + (size_t)y * rowbytes;
        for (png_uint_32 x = 0; x < width; x++) {
            unsigned v[3] = {0, 0, 0};
            for (int c = 0; c < channels && c < 3; c++) {
                const png_bytep p = r + ((size_t)x * channels + c) * bytes;
                if (bytes == 2) {
                    uint16_t s;
                    memcpy(&s, p, 2); /* png_set_swap gave little-endian */
                    v[c] = s;
                } else {
                    v[c] = p[0];
                }
            }
            out[(size_t)y * width + x] =
                channels >= 3 ? io_rgb2gray(v[0], v[1], v[2]) : (uint16_t)v[0];
        }
    }
    *px = out;
    out = NULL;
    *w = (int)width;
    *h = (int)height;
    *maxval = bytes == 2 ? 65535u : 255u;
out:
    png_destroy_read_struct(png ? &png : NULL, info ? &info : NULL, NULL);
    core_free(out);
    core_free(row);
    (void)fclose(f); /* read only: nothing to lose */
    return rc;
}

/* Pack w bytes (nonzero = 1) into bits, most significant first.  Eight at a
 * time: the high bit of each byte becomes "nonzero", then one multiply
 * gathers the eight bits (bytes in little-endian order). */
static void pack_bits(const uint8_t *src, int w, png_bytep out)
{
    int x = 0;
#if defined(__BYTE_ORDER__) && __BYTE_ORDER__ == __ORDER_LITTLE_ENDIAN__
    const uint64_t lo7 = 0x7f7f7f7f7f7f7f7full, hi = 0x8080808080808080ull;
    for (; x + 8 <= w; x += 8) {
        uint64_t v;
        memcpy(&v, src + x, 8);
        uint64_t nz = (((v & lo7) + lo7) | v) & hi; /* 0x80 where nonzero */
        out[x >> 3] = (png_byte)(((nz >> 7) * 0x8040201008040201ull) >> 56);
    }
#endif
    if (x < w) {
        out[x >> 3] = 0;
        for (; x < w; x++)
            if (src[x])
                out[x >> 3] |= (png_byte)(0x80u >> (x & 7));
    }
}

int io_png_write_gray(const char *path, int w, int h, const uint8_t *px, int bits, int zlevel,
                      core_error *err)
{
    png_ctx ctx = {""};
    png_structp png = NULL;
    png_infop info = NULL;
    png_bytep volatile row = NULL;
    volatile int rc = CORE_OK;
    if (bits != 1 && bits != 8)
        return core_error_set(err, CORE_EINVAL, "PNG sections are 1 or 8 bits, not %d", bits);
    if (w <= 0 || h <= 0)
        return core_error_set(err, CORE_EINVAL, "cannot write an empty %d x %d PNG", w, h);
    FILE *f = fopen(path, "wb");
    if (!f)
        return core_error_set(err, CORE_EIO, "cannot create %s: %s", path, strerror(errno));
    png = png_create_write_struct(PNG_LIBPNG_VER_STRING, &ctx, on_error, on_warning);
    if (png)
        info = png_create_info_struct(png);
    row = core_malloc((size_t)w + 8);
    if (!png || !info || !row) {
        rc = core_error_set(err, CORE_ENOMEM, "no memory for libpng");
        goto out;
    }
    if (setjmp(png_jmpbuf(png))) {
        rc = core_error_set(err, CORE_EIO, "%s: writing the PNG failed: %s", path, ctx.msg);
        goto out;
    }
    png_init_io(png, f);
    if (zlevel >= 0 && zlevel <= 9)
        png_set_compression_level(png, zlevel);
    if (bits == 1)
        png_set_filter(png, 0, PNG_FILTER_NONE);
    png_set_IHDR(png, info, (png_uint_32)w, (png_uint_32)h, bits, PNG_COLOR_TYPE_GRAY,
                 PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
    png_write_info(png, info);
    for (int y = 0; y < h; y++) {
        const uint8_t *src = px + (size_t)y * (size_t)w;
        if (bits == 8) {
            png_write_row(png, (png_const_bytep)src);
            continue;
        }
        pack_bits(src, w, row);
        png_write_row(png, row);
    }
    png_write_end(png, NULL);
out:
    png_destroy_write_struct(png ? &png : NULL, info ? &info : NULL);
    core_free(row);
    if (fclose(f) != 0 && rc == CORE_OK)
        rc = core_error_set(err, CORE_EIO, "%s: %s", path, strerror(errno));
    return rc;
}
