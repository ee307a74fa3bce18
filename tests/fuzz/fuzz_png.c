/*
 * fuzz_png.c - libFuzzer target for the PNG reader (src/io/png.c,
 * io_png_read_gray), the loader of every image `suffsim ch` analyses, and
 * the Otsu threshold and binarisation that follow it there.  The input is
 * read from a memory file.  Before that the harness rewrites every chunk's
 * CRC to match its data: otherwise nearly every mutation is refused by the
 * CRC check and libpng's chunk parsers, and our code after them, are never
 * reached (the CRC check itself is covered by the seeds' own CRCs, kept
 * when they are right already).
 */
#include "fuzz_common.h"

#include "analysis.h"
#include "io.h"

#include <string.h>
#include <zlib.h>

static uint32_t be32(const uint8_t *p)
{
    return (uint32_t)p[0] << 24 | (uint32_t)p[1] << 16 | (uint32_t)p[2] << 8 | p[3];
}

static void fix_crcs(uint8_t *d, size_t size)
{
    size_t at = 8;
    while (at + 12 <= size) {
        uint32_t len = be32(d + at);
        if (len > size - at - 12)
            break;
        uint32_t crc = (uint32_t)crc32(0, d + at + 4, len + 4);
        uint8_t *c = d + at + 8 + len;
        c[0] = (uint8_t)(crc >> 24);
        c[1] = (uint8_t)(crc >> 16);
        c[2] = (uint8_t)(crc >> 8);
        c[3] = (uint8_t)crc;
        at += 12 + (size_t)len;
    }
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    char path[64];
    uint8_t *copy = malloc(size ? size : 1);
    if (!copy)
        return 0;
    memcpy(copy, data, size);
    fix_crcs(copy, size);
    int fd = fuzz_memfile(copy, size, path, sizeof path);
    free(copy);
    core_error e;
    core_error_clear(&e);
    an_gray g = {0, 0, NULL, 0};
    if (io_png_read_gray(path, &g.w, &g.h, &g.px, &g.maxval, &e) == CORE_OK) {
        if (g.w <= 0 || g.h <= 0 || !g.px || (g.maxval != 255 && g.maxval != 65535))
            abort(); /* a successful read gives an image */
        unsigned long long sum = 0;
        for (long i = 0; i < (long)g.w * g.h; i++) {
            if (g.px[i] > g.maxval)
                abort();
            sum += g.px[i];
        }
        an_binarize_options opt = AN_BINARIZE_OPTIONS_INIT;
        an_image img = {0, 0, NULL};
        if ((long)g.w * g.h <= 1 << 20) {
            if (an_otsu_level(&g, &opt.level, &e) != CORE_OK)
                opt.level = 0.5;
            opt.fill_holes = (int)(sum & 1);
            opt.min_area = (long)(sum % 5);
            if (an_binarize(&g, &opt, &img, &e) == CORE_OK)
                an_image_destroy(&img);
        }
    } else if (!e.msg[0]) {
        abort(); /* every failure says why */
    }
    an_gray_destroy(&g);
    close(fd);
    return 0;
}
