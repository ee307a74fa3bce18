/*
 * test_analysis_png.c - PNG reading and writing (io/png.c) and `suffsim ch`
 * on awkward images: blank, all solid, 1 x 1, non-square, 16-bit, palette,
 * grey+alpha, 1-bit, truncated, not a PNG; under valgrind when present.
 * Packings: a lattice, and a run file (HDF5) against the same spheres as text.
 */
#include "analysis.h"
#include "harness.h"
#include "io.h"

#include <png.h>
#include <stdlib.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#ifndef SUFFSIM_BINARY
#define SUFFSIM_BINARY "suffsim"
#endif

/* Write a PNG of any type with libpng directly; samples are given as 16-bit
 * values per channel (scaled down for 8-bit). */
static int write_png(const char *path, int w, int h, int type, int depth, const uint16_t *s,
                     int channels)
{
    FILE *f = fopen(path, "wb");
    if (!f)
        return -1;
    png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, NULL, NULL, NULL);
    png_infop info = png_create_info_struct(png);
    if (setjmp(png_jmpbuf(png))) {
        fclose(f);
        return -1;
    }
    png_init_io(png, f);
    png_set_IHDR(png, info, w, h, depth, type, PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_DEFAULT,
                 PNG_FILTER_TYPE_DEFAULT);
    if (type == PNG_COLOR_TYPE_PALETTE) {
        png_color pal[2] = {{10, 20, 30}, {250, 240, 230}};
        png_set_PLTE(png, info, pal, 2);
    }
    png_write_info(png, info);
    png_bytep row = malloc((size_t)w * channels * 2 + 8);
    for (int y = 0; y < h; y++) {
        for (int x = 0; x < w * channels; x++) {
            uint16_t v = s[(size_t)y * w * channels + x];
            if (depth == 16) {
                row[2 * x] = v >> 8;
                row[2 * x + 1] = v & 0xff;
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

static void disks(uint16_t *s, int w, int h, int channels, uint16_t on, uint16_t off)
{
    for (int y = 0; y < h; y++)
        for (int x = 0; x < w; x++) {
            int in = 0;
            for (int cy = 6; cy < h + 6; cy += 14)
                for (int cx = 6 + (cy / 14 % 2) * 5; cx < w + 6; cx += 13)
                    in |= (x - cx) * (x - cx) + (y - cy) * (y - cy) <= 20;
            for (int c = 0; c < channels; c++)
                s[((size_t)y * w + x) * channels + c] = in ? on : off;
        }
}

static char g_path[16][1200];

/* Build the test images; returns how many. */
static int make_images(void)
{
    const char *d = th_tmp_dir();
    uint16_t *s = malloc(sizeof *s * 120 * 80 * 4);
    int k = 0;
    snprintf(g_path[k], sizeof g_path[k], "%s/blank.png", d);
    disks(s, 50, 50, 1, 0, 0);
    CHECK(write_png(g_path[k++], 50, 50, PNG_COLOR_TYPE_GRAY, 8, s, 1) == 0);
    snprintf(g_path[k], sizeof g_path[k], "%s/solid.png", d);
    disks(s, 50, 50, 1, 255, 255);
    CHECK(write_png(g_path[k++], 50, 50, PNG_COLOR_TYPE_GRAY, 8, s, 1) == 0);
    snprintf(g_path[k], sizeof g_path[k], "%s/one.png", d);
    s[0] = 255;
    CHECK(write_png(g_path[k++], 1, 1, PNG_COLOR_TYPE_GRAY, 8, s, 1) == 0);
    snprintf(g_path[k], sizeof g_path[k], "%s/rgb_120x80.png", d);
    disks(s, 120, 80, 3, 230, 20);
    CHECK(write_png(g_path[k++], 120, 80, PNG_COLOR_TYPE_RGB, 8, s, 3) == 0);
    snprintf(g_path[k], sizeof g_path[k], "%s/gray16.png", d);
    disks(s, 120, 80, 1, 40000, 30000); /* both sides of 0.5 * 65535 */
    CHECK(write_png(g_path[k++], 120, 80, PNG_COLOR_TYPE_GRAY, 16, s, 1) == 0);
    snprintf(g_path[k], sizeof g_path[k], "%s/palette.png", d);
    disks(s, 120, 80, 1, 1, 0);
    CHECK(write_png(g_path[k++], 120, 80, PNG_COLOR_TYPE_PALETTE, 8, s, 1) == 0);
    snprintf(g_path[k], sizeof g_path[k], "%s/gray_alpha.png", d);
    disks(s, 120, 80, 2, 200, 60);
    CHECK(write_png(g_path[k++], 120, 80, PNG_COLOR_TYPE_GRAY_ALPHA, 8, s, 2) == 0);
    /* truncated: the RGB file cut in the middle of its IDAT */
    snprintf(g_path[k], sizeof g_path[k], "%s/truncated.png", d);
    {
        char *data;
        size_t len;
        core_error err;
        CHECK(io_read_file(g_path[3], 1 << 20, &data, &len, &err) == 0);
        FILE *f = fopen(g_path[k], "wb");
        fwrite(data, 1, len / 2, f);
        fclose(f);
        core_free(data);
    }
    k++;
    snprintf(g_path[k], sizeof g_path[k], "%s/not_a_png.png", d);
    FILE *f = fopen(g_path[k++], "w");
    fputs("P1\n1 1\n1\n", f);
    fclose(f);
    free(s);
    return k;
}

TEST(png_read_converts_every_colour_type_to_the_same_binary_image)
{
    make_images();
    core_error err;
    an_image ref = {0, 0, NULL};
    for (int i = 3; i <= 6; i++) {
        an_gray g = {0, 0, NULL, 0};
        CHECK_MSG(io_png_read_gray(g_path[i], &g.w, &g.h, &g.px, &g.maxval, &err) == 0, "%s",
                  err.msg);
        CHECK_EQ_INT(g.w, 120);
        CHECK_EQ_INT(g.h, 80);
        CHECK_EQ_INT(g.maxval, i == 4 ? 65535 : 255);
        an_binarize_options bo = AN_BINARIZE_OPTIONS_INIT;
        an_image img;
        CHECK(an_binarize(&g, &bo, &img, &err) == 0);
        if (i == 3) {
            ref = img;
            CHECK(an_image_solid_fraction(&ref) > 0.05);
        } else {
            CHECK_MSG(memcmp(ref.px, img.px, 120 * 80) == 0, "%s differs from the RGB image",
                      g_path[i]);
            an_image_destroy(&img);
        }
        an_gray_destroy(&g);
    }
    an_image_destroy(&ref);
}

TEST(png_rgb2gray_uses_matlab_weights)
{
    const char *path = "rgb1.png";
    char full[1200];
    snprintf(full, sizeof full, "%s/%s", th_tmp_dir(), path);
    uint16_t s[3] = {200, 100, 50};
    CHECK(write_png(full, 1, 1, PNG_COLOR_TYPE_RGB, 8, s, 3) == 0);
    an_gray g;
    core_error err;
    CHECK(io_png_read_gray(full, &g.w, &g.h, &g.px, &g.maxval, &err) == 0);
    /* round(0.298936*200 + 0.587043*100 + 0.114021*50) = round(124.19) */
    CHECK_EQ_INT(g.px[0], 124);
    an_gray_destroy(&g);
}

TEST(png_write_1_and_8_bit_round_trip)
{
    an_image img;
    core_error err;
    CHECK(an_image_create(&img, 13, 7, &err) == 0);
    for (int i = 0; i < 13 * 7; i++)
        img.px[i] = (i * 7 % 5) == 0;
    char p1[1200], p8[1200];
    snprintf(p1, sizeof p1, "%s/b1.png", th_tmp_dir());
    snprintf(p8, sizeof p8, "%s/b8.png", th_tmp_dir());
    CHECK(io_png_write_gray(p1, 13, 7, img.px, 1, 1, &err) == 0);
    uint8_t *v8 = malloc(13 * 7);
    for (int i = 0; i < 13 * 7; i++)
        v8[i] = img.px[i] ? 255 : 0;
    CHECK(io_png_write_gray(p8, 13, 7, v8, 8, -1, &err) == 0);
    for (int k = 0; k < 2; k++) {
        an_gray g;
        CHECK(io_png_read_gray(k ? p8 : p1, &g.w, &g.h, &g.px, &g.maxval, &err) == 0);
        for (int i = 0; i < 13 * 7; i++)
            CHECK_EQ_INT(g.px[i] != 0, img.px[i]);
        an_gray_destroy(&g);
    }
    CHECK(io_png_write_gray(p1, 13, 7, img.px, 4, 1, &err) == CORE_EINVAL);
    free(v8);
    an_image_destroy(&img);
}

TEST(png_truncated_and_foreign_files_are_clear_errors)
{
    int n = make_images();
    core_error err;
    an_gray g;
    CHECK(io_png_read_gray(g_path[n - 2], &g.w, &g.h, &g.px, &g.maxval, &err) == CORE_EINVAL);
    CHECK_CONTAINS(err.msg, "truncated");
    CHECK(g.px == NULL);
    CHECK(io_png_read_gray(g_path[n - 1], &g.w, &g.h, &g.px, &g.maxval, &err) == CORE_EINVAL);
    CHECK_CONTAINS(err.msg, "not a PNG");
    CHECK(io_png_read_gray("/nonexistent/x.png", &g.w, &g.h, &g.px, &g.maxval, &err) == CORE_EIO);
}

/* Run `suffsim ch FILE --json` (under valgrind when asked); returns the exit
 * status, stdout in out. */
static int run_ch(const char *file, const char *extra, int valgrind, char *out, size_t cap)
{
    char cmd[4000], outp[1300];
    snprintf(outp, sizeof outp, "%s/ch_out.txt", th_tmp_dir());
    const char *bin = getenv("SUFFSIM_BINARY") ? getenv("SUFFSIM_BINARY") : SUFFSIM_BINARY;
    snprintf(cmd, sizeof cmd, "%s '%s' ch '%s' --json %s > '%s' 2>&1",
             valgrind ? "valgrind -q --error-exitcode=99 --leak-check=full "
                        "--errors-for-leak-kinds=definite,indirect"
                      : "",
             bin, file, extra, outp);
    int st = system(cmd);
    FILE *f = fopen(outp, "r");
    size_t len = f ? fread(out, 1, cap - 1, f) : 0;
    out[len] = 0;
    if (f)
        fclose(f);
    return WIFEXITED(st) ? WEXITSTATUS(st) : -1;
}

static void check_cli_on_images(int valgrind)
{
    int n = make_images();
    static char out[20000];
    /* expected exit codes: blank/solid run (undefined divisions), 1 x 1 is
     * too small, the others run, truncated / foreign are input errors */
    const int want[9] = {0, 0, 2, 0, 0, 0, 0, 2, 2};
    for (int i = 0; i < n; i++) {
        int rc = run_ch(g_path[i], "", valgrind, out, sizeof out);
        CHECK_MSG(rc == want[i], "%s: exit %d, wanted %d:\n%s", g_path[i], rc, want[i], out);
        if (i == 0 || i == 1) {
            CHECK_CONTAINS(out, "\"defined\": false");
            CHECK_CONTAINS(out, i == 0 ? "\"undefined_because\": \"number\""
                                       : "\"undefined_because\": \"porosity\"");
            CHECK(strstr(out, "nan") == NULL);
        }
        if (i == 2)
            CHECK_CONTAINS(out, "too small");
        if (i >= 3 && i <= 6) {
            CHECK_CONTAINS(out, "\"side_px\": 16"); /* 80 px / 5 */
            CHECK_CONTAINS(out, "\"mode\": \"corrected\"");
        }
        if (i == 7)
            CHECK_CONTAINS(out, "truncated");
    }
}

TEST(cli_ch_handles_awkward_pngs)
{
    check_cli_on_images(0);
    static char out[20000];
    CHECK(run_ch(g_path[3], "--compat matlab --params number,porosity,fractal --threshold otsu", 0,
                 out, sizeof out) == 0);
    CHECK_CONTAINS(out, "\"mode\": \"matlab\"");
    CHECK_CONTAINS(out, "\"threshold_method\": \"otsu\"");
    CHECK_CONTAINS(out, "\"fractal\"");
    CHECK(run_ch(g_path[3], "--params numbr", 0, out, sizeof out) == 2);
    CHECK_CONTAINS(out, "unknown C_H parameter");
    CHECK(run_ch(g_path[3], "--threshold 1.5", 0, out, sizeof out) == 2);
}

/* The first n "ch_percent" values of the JSON text from `from` on are the
 * library's C_H of res, to 1e-12. */
static void check_ch_percents(const char *from, const an_ch_result *res, int n)
{
    const char *p = from;
    for (int k = 0; k < n; k++) {
        p = strstr(p, "\"ch_percent\": ");
        CHECK(p != NULL);
        if (!p)
            return;
        p += strlen("\"ch_percent\": ");
        CHECK_NEAR(strtod(p, NULL), res->div[k].ch, 1e-12 * fabs(res->div[k].ch) + 1e-12);
    }
}

TEST(cli_ch_json_matches_the_library)
{
    make_images();
    static char out[20000];
    CHECK(run_ch(g_path[3], "--max-div 4", 0, out, sizeof out) == 0);
    core_error err;
    an_gray g;
    CHECK(io_png_read_gray(g_path[3], &g.w, &g.h, &g.px, &g.maxval, &err) == 0);
    an_image img;
    CHECK(an_binarize(&g, NULL, &img, &err) == 0);
    an_ch_options opt = AN_CH_OPTIONS_INIT;
    opt.max_div = 4;
    an_ch_result res;
    CHECK(an_ch_compute(&img, &opt, &res, &err) == 0);
    check_ch_percents(out, &res, 4);
    an_image_destroy(&img);
    an_gray_destroy(&g);
}

TEST(cli_ch_awkward_pngs_under_valgrind)
{
#ifdef __SANITIZE_ADDRESS__
    fprintf(stderr, "SKIPPED: an AddressSanitizer build cannot run under valgrind\n");
    return;
#endif
    if (system("valgrind --version >/dev/null 2>&1") != 0) {
        fprintf(stderr, "SKIPPED: valgrind is not installed\n");
        return;
    }
    check_cli_on_images(1);
}

TEST(cli_ch_packing_sections_a_lattice_and_writes_pngs)
{
    /* 5 x 5 x 5 simple-cubic lattice, D = 10 mm, as "x y z r F" in mm */
    char file[1200], dir[1200], cmd[4000];
    snprintf(file, sizeof file, "%s/sc5.txt", th_tmp_dir());
    snprintf(dir, sizeof dir, "%s/sections", th_tmp_dir());
    FILE *f = fopen(file, "w");
    CHECK(f != NULL);
    if (!f)
        return; /* CHECK records the failure and goes on: the lines below write f */
    fprintf(f, "# SC lattice, mm\n");
    for (int i = 0; i < 5; i++)
        for (int j = 0; j < 5; j++)
            for (int k = 0; k < 5; k++)
                fprintf(f, "%g %g %g 5 %d\n", (i + 0.5) * 10, (j + 0.5) * 10, (k + 0.5) * 10,
                        1 + (i + j + k) % 3);
    fclose(f);
    CHECK(mkdir(dir, 0755) == 0);
    static char out[200000];
    char extra[1400];
    snprintf(extra, sizeof extra,
             "--scale 0.001 --px 100 --compat matlab --cells --sections-dir '%s'", dir);
    const char *bin = getenv("SUFFSIM_BINARY") ? getenv("SUFFSIM_BINARY") : SUFFSIM_BINARY;
    snprintf(cmd, sizeof cmd, "%s ch --packing '%s' --json %s > '%s/pk.json' 2>&1", bin, file,
             extra, th_tmp_dir());
    CHECK(system(cmd) == 0);
    snprintf(cmd, sizeof cmd, "%s/pk.json", th_tmp_dir());
    f = fopen(cmd, "r");
    CHECK(f != NULL);
    if (!f)
        return; /* CHECK records the failure and goes on: the lines below read f */
    size_t len = fread(out, 1, sizeof out - 1, f);
    out[len] = 0;
    fclose(f);
    CHECK_CONTAINS(out, "\"format\": \"suffsim.ch-packing/1\"");
    CHECK_CONTAINS(out, "\"side_px\": 24"); /* the thesis's 24 px sub-images */
    CHECK_CONTAINS(out, "\"quality\": \"excellent\"");
    CHECK_CONTAINS(out, "\"mode\": \"matlab\"");
    const char *c = strstr(out, "\"laguerre_cells\"");
    CHECK(c != NULL);
    if (c) {
        c = strstr(c, "\"mean_porosity\": ");
        CHECK(c != NULL);
        if (c)
            CHECK_NEAR(strtod(c + strlen("\"mean_porosity\": "), NULL), 1 - M_PI / 6, 1e-9);
    }
    /* ten sections every D/2 = 10 px, each a readable 100 x 100 PNG */
    char png[1400];
    snprintf(png, sizeof png, "%s/section_z00005.png", dir);
    an_gray g;
    core_error err;
    CHECK_MSG(io_png_read_gray(png, &g.w, &g.h, &g.px, &g.maxval, &err) == 0, "%s", err.msg);
    CHECK_EQ_INT(g.w, 100);
    an_gray_destroy(&g);
    snprintf(cmd, sizeof cmd, "test $(ls '%s' | wc -l) -eq 10", dir);
    CHECK(system(cmd) == 0);
    /* the largest cube in a cylinder of radius 20 mm: side 28.28 mm = 28 px at 1 mm */
    snprintf(cmd, sizeof cmd,
             "%s ch --packing '%s' --scale 0.001 --px-per-dmax 10 --cylinder-mm 25,25,20 --cube "
             "--json > '%s/cyl.json' 2>&1",
             bin, file, th_tmp_dir());
    CHECK(system(cmd) == 0);
    snprintf(cmd, sizeof cmd, "%s/cyl.json", th_tmp_dir());
    f = fopen(cmd, "r");
    CHECK(f != NULL);
    if (f) {
        len = fread(out, 1, sizeof out - 1, f);
        out[len] = 0;
        fclose(f);
    }
    CHECK_CONTAINS(out, "\"region\": \"cube in cylinder\"");
    CHECK_CONTAINS(out, "\"grid\": [\n    28,\n    28,\n    28\n  ]");
    /* a missing file is an I/O failure (exit 1); IMAGE and --packing together
     * are a usage error (exit 2) */
    snprintf(cmd, sizeof cmd, "%s ch --packing /nonexistent/p.txt 2>/dev/null", bin);
    int st = system(cmd);
    CHECK(WIFEXITED(st) && WEXITSTATUS(st) == 1);
    snprintf(cmd, sizeof cmd, "%s ch x.png --packing '%s' 2>/dev/null", bin, file);
    st = system(cmd);
    CHECK(WIFEXITED(st) && WEXITSTATUS(st) == 2);
}

/* `suffsim ch --packing FILE --json EXTRA`: stdout into out, stderr into
 * errbuf; the exit status, -1 when it did not exit (a crash). */
static int run_packing(const char *file, const char *extra, char *out, size_t cap, char *errbuf,
                       size_t ecap)
{
    char cmd[4000], outp[1300], errp[1300];
    snprintf(outp, sizeof outp, "%s/pk_out.txt", th_tmp_dir());
    snprintf(errp, sizeof errp, "%s/pk_err.txt", th_tmp_dir());
    const char *bin = getenv("SUFFSIM_BINARY") ? getenv("SUFFSIM_BINARY") : SUFFSIM_BINARY;
    snprintf(cmd, sizeof cmd, "%s ch --packing '%s' --json %s > '%s' 2> '%s'", bin, file, extra,
             outp, errp);
    int st = system(cmd);
    const char *paths[2] = {outp, errp};
    char *bufs[2] = {out, errbuf};
    size_t caps[2] = {cap, ecap};
    for (int k = 0; k < 2; k++) {
        FILE *f = fopen(paths[k], "r");
        size_t len = f ? fread(bufs[k], 1, caps[k] - 1, f) : 0;
        bufs[k][len] = 0;
        if (f)
            fclose(f);
    }
    return WIFEXITED(st) ? WEXITSTATUS(st) : -1;
}

/* The JSON without its line "packing": the file's name. */
static void drop_packing_line(char *json)
{
    char *p = strstr(json, "\n  \"packing\": ");
    char *nl = p ? strchr(p + 1, '\n') : NULL;
    if (nl)
        memmove(p, nl, strlen(nl) + 1);
}

TEST(cli_ch_packing_reads_a_run_file_as_its_spheres)
{
    /* 400 random spheres, D 4..10 mm in a 60 mm cube, three fractions: an
     * 'x y z r F' file (metres, every digit) and a run file written by io's
     * writer (the last of two frames; the first elsewhere) give the same
     * C_H, with all fractions and with some (fractions 0-based in the run
     * file, 1-based in the text file) */
    enum { N = 400 };
    static double pos[3 * N], rad[N];
    static int frac[N];
    srand(11);
    for (int i = 0; i < N; i++) {
        for (int a = 0; a < 3; a++)
            pos[3 * i + a] = 0.06 * rand() / (double)RAND_MAX;
        rad[i] = 0.002 + 0.003 * rand() / (double)RAND_MAX;
        frac[i] = i % 3;
    }
    char txt[1200], h5[1200];
    snprintf(txt, sizeof txt, "%s/rand.txt", th_tmp_dir());
    snprintf(h5, sizeof h5, "%s/rand.h5", th_tmp_dir());
    FILE *f = fopen(txt, "w");
    CHECK(f != NULL);
    if (!f)
        return;
    for (int i = 0; i < N; i++)
        fprintf(f, "%.17g %.17g %.17g %.17g %d\n", pos[3 * i], pos[3 * i + 1], pos[3 * i + 2],
                rad[i], frac[i] + 1);
    CHECK(fclose(f) == 0);
    core_error err;
    io_h5run *h = NULL;
    static double decoy[3 * N];
    for (int i = 0; i < 3 * N; i++)
        decoy[i] = pos[i] + 0.5;
    CHECK_MSG(io_h5run_create(h5, &h, &err) == CORE_OK, "%s", err.msg);
    if (!h)
        return;
    CHECK(io_h5run_attr(h, "run_id", "00000000000000aa", &err) == CORE_OK);
    CHECK(io_h5run_attr(h, "parameters", "{\"type\":\"synthetic\"}", &err) == CORE_OK);
    CHECK(io_h5run_frame(h, 0.0, N, decoy, rad, frac, NULL, NULL, &err) == CORE_OK);
    CHECK(io_h5run_frame(h, 1.0, N, pos, rad, frac, NULL, NULL, &err) == CORE_OK);
    CHECK_MSG(io_h5run_commit(h, &err) == CORE_OK, "%s", err.msg);
    static char a[400000], b[400000];
    char ea[4000], eb[4000];
    const char *extras[2] = {"--max-div 4", "--fractions 2,3 --px-per-dmax 12 --cells"};
    for (int k = 0; k < 2; k++) {
        CHECK_MSG(run_packing(txt, extras[k], a, sizeof a, ea, sizeof ea) == 0, "%s", ea);
        CHECK_MSG(run_packing(h5, extras[k], b, sizeof b, eb, sizeof eb) == 0, "%s", eb);
        CHECK_CONTAINS(b, "\"spheres\": 400,");
        CHECK_CONTAINS(b, "\"region_source\": \"box\""); /* no RUN.result beside it */
        CHECK_CONTAINS(b, "\"mean_ch_percent\": ");
        drop_packing_line(a);
        drop_packing_line(b);
        CHECK_MSG(strcmp(a, b) == 0, "%s: the run file's JSON differs from the text file's",
                  extras[k]);
    }
    /* the text output names the file and its spheres too */
    char cmd[4000];
    const char *bin = getenv("SUFFSIM_BINARY") ? getenv("SUFFSIM_BINARY") : SUFFSIM_BINARY;
    snprintf(cmd, sizeof cmd, "%s ch --packing '%s' | grep -q 'rand.h5, 400 spheres'", bin, h5);
    CHECK(system(cmd) == 0);
    /* errors: a missing run file is an I/O failure (exit 1); a text file
     * named .h5 and the run file cut short are input errors (exit 2) that
     * name the file, never a crash */
    char bad[1300];
    snprintf(bad, sizeof bad, "%s/missing.h5", th_tmp_dir());
    CHECK_EQ_INT(run_packing(bad, "", a, sizeof a, ea, sizeof ea), 1);
    CHECK_CONTAINS(ea, "missing.h5: cannot read the HDF5 run file");
    snprintf(bad, sizeof bad, "%s/text.h5", th_tmp_dir());
    snprintf(cmd, sizeof cmd, "cp '%s' '%s'", txt, bad);
    CHECK(system(cmd) == 0);
    CHECK_EQ_INT(run_packing(bad, "", a, sizeof a, ea, sizeof ea), 2);
    CHECK_CONTAINS(ea, "text.h5: not an HDF5 file, or truncated");
    snprintf(bad, sizeof bad, "%s/cut.h5", th_tmp_dir());
    for (int k = 1; k < 4; k++) {
        snprintf(cmd, sizeof cmd, "head -c $(( $(stat -c %%s '%s') * %d / 4 )) '%s' > '%s'", h5, k,
                 h5, bad);
        CHECK(system(cmd) == 0);
        CHECK_MSG(run_packing(bad, "", a, sizeof a, ea, sizeof ea) == 2, "cut at %d/4: %s", k, ea);
        CHECK_CONTAINS(ea, "cut.h5: ");
        CHECK(a[0] == '\0'); /* no JSON on stdout */
    }
}

/* ---- --rotate (an_image_rotate) ------------------------------------------------ */

/* A w x h image of random discs (seeded), 1 = solid. */
static void random_discs(an_image *img, int w, int h, unsigned seed)
{
    core_error err;
    CHECK(an_image_create(img, w, h, &err) == 0);
    srand(seed);
    for (int k = 0; k < w * h / 60; k++) {
        double cx = rand() % w, cy = rand() % h, r = 2 + rand() % 5;
        for (int y = 0; y < h; y++)
            for (int x = 0; x < w; x++)
                if ((x - cx) * (x - cx) + (y - cy) * (y - cy) <= r * r)
                    img->px[(size_t)y * (size_t)w + (size_t)x] = 1;
    }
}

static int same_image(const an_image *a, const an_image *b)
{
    return a->w == b->w && a->h == b->h && memcmp(a->px, b->px, (size_t)a->w * (size_t)a->h) == 0;
}

TEST(image_rotate_quarter_turns_are_exact)
{
    core_error err;
    an_image in, t, u;
    random_discs(&in, 37, 37, 7);
    /* 90 degrees counterclockwise: out(i, j) = in(x = m-1-j, y = i) */
    CHECK(an_image_rotate(&in, 90, &t, &err) == 0);
    CHECK_EQ_INT(t.w, 37);
    int bad = 0;
    for (int j = 0; j < 37; j++)
        for (int i = 0; i < 37; i++)
            bad += t.px[j * 37 + i] != in.px[i * 37 + (36 - j)];
    CHECK_EQ_INT(bad, 0);
    an_image_destroy(&t);
    /* four quarter turns, a full turn and 0: the image itself; -90 = 270 */
    an_image cur = in, next;
    for (int q = 0; q < 4; q++) {
        CHECK(an_image_rotate(&cur, 90, &next, &err) == 0);
        if (q)
            an_image_destroy(&cur);
        cur = next;
    }
    CHECK(same_image(&cur, &in));
    an_image_destroy(&cur);
    CHECK(an_image_rotate(&in, 360, &t, &err) == 0);
    CHECK(same_image(&t, &in));
    an_image_destroy(&t);
    CHECK(an_image_rotate(&in, -90, &t, &err) == 0);
    CHECK(an_image_rotate(&in, 270, &u, &err) == 0);
    CHECK(same_image(&t, &u));
    an_image_destroy(&t);
    an_image_destroy(&u);
    an_image_destroy(&in);
}

TEST(image_rotate_samples_only_the_centred_square)
{
    /* 100 x 80, solid exactly on the centred 80 x 80 square: at every angle
     * the turned image is all solid, of side floor(80 / (|cos| + |sin|)) */
    core_error err;
    an_image in, t;
    CHECK(an_image_create(&in, 100, 80, &err) == 0);
    for (int y = 0; y < 80; y++)
        for (int x = 10; x < 90; x++)
            in.px[y * 100 + x] = 1;
    for (int deg = -30; deg <= 180; deg += 5) {
        CHECK(an_image_rotate(&in, deg, &t, &err) == 0);
        double a = deg * M_PI / 180.0;
        int want = (int)floor(80.0 / (fabs(cos(a)) + fabs(sin(a))) + 1e-9);
        CHECK_MSG(t.w == want && t.h == want, "%d degrees: side %d, want %d", deg, t.w, want);
        CHECK_MSG(an_image_solid_fraction(&t) == 1.0, "%d degrees: a pixel from outside", deg);
        an_image_destroy(&t);
    }
    CHECK(an_image_rotate(&in, NAN, &t, &err) == CORE_EINVAL);
    an_image_destroy(&in);
}

TEST(cli_ch_rotate_sweeps_the_angles)
{
    an_image img;
    core_error err;
    random_discs(&img, 120, 120, 11);
    char path[1200];
    snprintf(path, sizeof path, "%s/rotate.png", th_tmp_dir());
    for (size_t k = 0; k < (size_t)img.w * (size_t)img.h; k++)
        img.px[k] = img.px[k] ? 255 : 0;
    CHECK(io_png_write_gray(path, img.w, img.h, img.px, 8, 6, &err) == 0);
    for (size_t k = 0; k < (size_t)img.w * (size_t)img.h; k++)
        img.px[k] = img.px[k] != 0;
    static char out[60000];
    CHECK(run_ch(path, "--rotate 0:90:30 --max-div 4", 0, out, sizeof out) == 0);
    CHECK_CONTAINS(out, "\"format\": \"suffsim.ch-rotate/1\"");
    CHECK_CONTAINS(out, "\"over_angles\"");
    /* four angles, and 0 degrees is the square image itself */
    int n = 0;
    for (const char *p = out; (p = strstr(p, "\"degrees\": ")); p++)
        n++;
    CHECK_EQ_INT(n, 4);
    an_ch_options opt = AN_CH_OPTIONS_INIT;
    opt.max_div = 4;
    an_ch_result res;
    CHECK(an_ch_compute(&img, &opt, &res, &err) == 0);
    const char *at0 = strstr(out, "\"degrees\": 0");
    CHECK(at0 != NULL);
    if (at0)
        check_ch_percents(at0, &res, 4);
    /* the least over the angles is at most the 0-degree value */
    const char *q = strstr(out, "\"over_angles\"");
    q = q ? strstr(q, "\"j\": 2") : NULL;
    q = q ? strstr(q, "\"min_ch_percent\": ") : NULL;
    CHECK(q != NULL);
    if (q)
        CHECK(strtod(q + strlen("\"min_ch_percent\": "), NULL) <= res.div[1].ch + 1e-12);
    /* what --rotate refuses */
    CHECK(run_ch(path, "--rotate 0:90:0", 0, out, sizeof out) == 2);
    CHECK_CONTAINS(out, "--rotate:");
    CHECK(run_ch(path, "--rotate 10,x", 0, out, sizeof out) == 2);
    CHECK(run_ch(path, "--rotate 90:0:10", 0, out, sizeof out) == 2);
    an_image_destroy(&img);
}
