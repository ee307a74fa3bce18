/*
 * test_analysis.c - labelling, regionprops, C_H (against a Python
 * transcription of appendix C.3), its statistics, fractal dimension.
 */
#include "analysis.h"
#include "harness.h"

#include <stdint.h>
#include <stdlib.h>
#include <unistd.h>

/* ---- image helpers ------------------------------------------------------------ */

static void draw_ellipse(an_image *img, double cx, double cy, double a, double b, double ang)
{
    double c = cos(ang), s = sin(ang), rr = a > b ? a : b;
    for (int y = (int)floor(cy - rr); y <= (int)ceil(cy + rr); y++)
        for (int x = (int)floor(cx - rr); x <= (int)ceil(cx + rr); x++) {
            if (x < 0 || y < 0 || x >= img->w || y >= img->h)
                continue;
            double dx = x - cx, dy = y - cy, u = c * dx + s * dy, v = -s * dx + c * dy;
            if ((u * u) / (a * a) + (v * v) / (b * b) <= 1.0)
                img->px[(size_t)y * img->w + x] = 1;
        }
}

/* Random disks (or ellipses when elong > 1) covering about `fill` of the area. */
static void random_particles(an_image *img, uint64_t seed, double rmin, double rmax, double fill,
                             double elong)
{
    core_rng rng;
    core_rng_init(&rng, seed, 1);
    double area = 0, target = fill * img->w * img->h;
    while (area < target) {
        double r = core_rng_range(&rng, rmin, rmax);
        double x = core_rng_range(&rng, -r, img->w + r), y = core_rng_range(&rng, -r, img->h + r);
        double e = elong > 1 ? core_rng_range(&rng, 1, elong) : 1;
        draw_ellipse(img, x, y, r * e, r / e, core_rng_range(&rng, 0, M_PI));
        area += M_PI * r * r;
    }
}

static void random_noise(an_image *img, uint64_t seed, double p)
{
    core_rng rng;
    core_rng_init(&rng, seed, 2);
    for (int i = 0; i < img->w * img->h; i++)
        img->px[i] = core_rng_uniform(&rng) < p;
}

static int write_raw(const an_image *img, const char *path)
{
    FILE *f = fopen(path, "wb");
    if (!f)
        return -1;
    fprintf(f, "%d %d\n", img->w, img->h);
    fwrite(img->px, 1, (size_t)img->w * img->h, f);
    return fclose(f);
}

static int have_oracle_python(void)
{
    return system("/usr/bin/python3 -c 'import numpy, skimage.measure' >/dev/null 2>&1") == 0;
}

/* ---- labelling ------------------------------------------------------------------ */

TEST(label_counts_components_with_8_and_4_connectivity)
{
    /* two diagonal pixels: one component with 8-connectivity, two with 4 */
    an_image img;
    core_error err;
    CHECK(an_image_create(&img, 4, 3, &err) == 0);
    img.px[0 * 4 + 0] = 1;
    img.px[1 * 4 + 1] = 1;
    img.px[2 * 4 + 3] = 1;
    an_regions rs;
    an_regions_init(&rs);
    int32_t lab[12];
    CHECK(an_label(&img, 8, lab, &rs, &err) == 0);
    CHECK_EQ_INT(rs.n, 2);
    CHECK_EQ_INT(lab[0], 1);
    CHECK_EQ_INT(lab[5], 1);
    CHECK_EQ_INT(lab[11], 2);
    CHECK(an_label(&img, 4, NULL, &rs, &err) == 0);
    CHECK_EQ_INT(rs.n, 3);
    CHECK(an_label(&img, 6, NULL, &rs, &err) == CORE_EINVAL);
    an_regions_free(&rs);
    an_image_destroy(&img);
}

TEST(label_u_shape_merges_late)
{
    /* a U: the two arms only meet in the last row (union-find must merge) */
    an_image img;
    core_error err;
    CHECK(an_image_create(&img, 5, 4, &err) == 0);
    for (int y = 0; y < 4; y++)
        img.px[y * 5] = img.px[y * 5 + 4] = 1;
    for (int x = 0; x < 5; x++)
        img.px[3 * 5 + x] = 1;
    an_regions rs;
    an_regions_init(&rs);
    CHECK(an_label(&img, 4, NULL, &rs, &err) == 0);
    CHECK_EQ_INT(rs.n, 1);
    CHECK_NEAR(rs.r[0].area, 11, 0);
    /* centroid in MATLAB's 1-based (x = column, y = row) */
    CHECK_NEAR(rs.r[0].cx, 3.0, 1e-12);
    CHECK_NEAR(rs.r[0].cy, (1 + 2 + 3 + 4 + 1 + 2 + 3 + 4 + 4 * 3) / 11.0, 1e-12);
    an_regions_free(&rs);
    an_image_destroy(&img);
}

TEST(regionprops_of_a_horizontal_bar_match_matlab)
{
    /* 1 x 10 bar: MATLAB gives MajorAxisLength 10.0167 (sqrt(12*(99/12+1/12))*2... ),
     * Orientation 0, Eccentricity 0.99...; closed forms: uxx = 99/12 + 1/12,
     * uyy = 1/12, major = 4 sqrt(uxx), minor = 4 sqrt(uyy). */
    an_image img;
    core_error err;
    CHECK(an_image_create(&img, 12, 3, &err) == 0);
    for (int x = 1; x <= 10; x++)
        img.px[12 + x] = 1;
    an_regions rs;
    an_regions_init(&rs);
    CHECK(an_label(&img, 8, NULL, &rs, &err) == 0);
    CHECK_EQ_INT(rs.n, 1);
    double major, minor;
    an_region_axes(&rs.r[0], &major, &minor);
    CHECK_NEAR(major, 4 * sqrt(100.0 / 12.0), 1e-12);
    CHECK_NEAR(minor, 4 * sqrt(1.0 / 12.0), 1e-12);
    CHECK_NEAR(an_region_orientation(&rs.r[0]), 0.0, 1e-12);
    CHECK_NEAR(an_region_eccentricity(&rs.r[0]), sqrt(1 - 1.0 / 100.0), 1e-12);
    CHECK_NEAR(an_region_equiv_diameter(&rs.r[0]), sqrt(40 / M_PI), 1e-12);
    an_regions_free(&rs);
    an_image_destroy(&img);
}

TEST(regionprops_orientation_of_a_rising_diagonal_is_plus_45)
{
    /* pixels (row, col) = (3,0) (2,1) (1,2) (0,3): rising to the right in a
     * y-up frame, so MATLAB's Orientation is +45 degrees */
    an_image img;
    core_error err;
    CHECK(an_image_create(&img, 4, 4, &err) == 0);
    for (int k = 0; k < 4; k++)
        img.px[(3 - k) * 4 + k] = 1;
    an_regions rs;
    an_regions_init(&rs);
    CHECK(an_label(&img, 8, NULL, &rs, &err) == 0);
    CHECK_EQ_INT(rs.n, 1);
    CHECK_NEAR(an_region_orientation(&rs.r[0]), 45.0, 1e-9);
    an_regions_free(&rs);
    an_image_destroy(&img);
}

TEST(label_agrees_with_flood_fill_on_random_noise)
{
    /* property: the run-based labeller and a naive flood fill agree on the
     * component count and areas, for both connectivities, on many images */
    for (int t = 0; t < 40; t++) {
        an_image img;
        core_error err;
        int w = 1 + (t * 7) % 37, h = 1 + (t * 13) % 29;
        CHECK(an_image_create(&img, w, h, &err) == 0);
        random_noise(&img, 100 + t, 0.2 + 0.015 * t);
        for (int conn = 4; conn <= 8; conn += 4) {
            an_regions rs;
            an_regions_init(&rs);
            int32_t *lab = malloc(sizeof(int32_t) * w * h);
            CHECK(an_label(&img, conn, lab, &rs, &err) == 0);
            /* flood fill */
            int32_t *ff = calloc((size_t)w * h, sizeof *ff), *st = malloc(sizeof(int32_t) * w * h);
            int ncomp = 0;
            for (int i = 0; i < w * h; i++) {
                if (!img.px[i] || ff[i])
                    continue;
                ncomp++;
                int top = 0;
                st[top++] = i;
                ff[i] = ncomp;
                long area = 0;
                while (top) {
                    int p = st[--top], px = p % w, py = p / w;
                    area++;
                    for (int dy = -1; dy <= 1; dy++)
                        for (int dx = -1; dx <= 1; dx++) {
                            if ((!dx && !dy) || (conn == 4 && dx && dy))
                                continue;
                            int qx = px + dx, qy = py + dy;
                            if (qx < 0 || qy < 0 || qx >= w || qy >= h)
                                continue;
                            int q = qy * w + qx;
                            if (img.px[q] && !ff[q]) {
                                ff[q] = ncomp;
                                st[top++] = q;
                            }
                        }
                }
                CHECK_MSG(lab[i] == ncomp, "raster order of labels");
                CHECK_NEAR(rs.r[lab[i] - 1].area, area, 0);
            }
            CHECK_EQ_INT(rs.n, ncomp);
            free(ff);
            free(st);
            free(lab);
            an_regions_free(&rs);
        }
        an_image_destroy(&img);
    }
}

/* ---- C_H against the Python transcription of appendix C.3 ---------------------- */

typedef struct oracle_case {
    an_image img;
    an_ch_mode mode;
    int u;
    const char *params;
} oracle_case;

static void parse_params(const char *list, an_ch_options *opt, char *store)
{
    strcpy(store, list);
    opt->nparams = 0;
    for (char *tok = strtok(store, ","); tok; tok = strtok(NULL, ","))
        opt->params[opt->nparams++] = tok;
}

TEST(ch_equals_python_transcription_of_appendix_c3)
{
    if (!have_oracle_python()) {
        /* CI installs python3-numpy and python3-skimage: fail loudly there */
        CHECK_MSG(getenv("CI") == NULL, "CI lacks /usr/bin/python3 with numpy+skimage");
        fprintf(stderr, "SKIPPED: /usr/bin/python3 lacks numpy or scikit-image\n");
        return;
    }
    enum { NIMG = 17 };
    an_image imgs[NIMG];
    core_error err;
    /* the last six: random sizes 20..150 and fills (a property sweep) */
    int size[NIMG][2] = {{100, 100}, {131, 97}, {97, 131},  {64, 64}, {100, 100}, {100, 100},
                         {60, 60},   {60, 60},  {200, 200}, {73, 73}, {100, 100}};
    core_rng srng;
    core_rng_init(&srng, 55, 5);
    for (int i = 11; i < NIMG; i++) {
        size[i][0] = 20 + (int)core_rng_below(&srng, 131);
        size[i][1] = 20 + (int)core_rng_below(&srng, 131);
    }
    for (int i = 0; i < NIMG; i++)
        CHECK(an_image_create(&imgs[i], size[i][0], size[i][1], &err) == 0);
    random_particles(&imgs[0], 1, 2, 9, 0.5, 1); /* the thesis's 100 px sections */
    random_particles(&imgs[1], 2, 2, 7, 0.4, 1); /* wide */
    random_particles(&imgs[2], 3, 2, 7, 0.4, 1); /* tall: matlab gets truncated sub-images */
    random_noise(&imgs[3], 4, 0.45);             /* many tiny 8-connected components */
    draw_ellipse(&imgs[4], 30, 60, 6, 6, 0);     /* one particle: quirk (b) */
    draw_ellipse(&imgs[5], 10, 10, 5, 5, 0);     /* a few particles, empty sub-images */
    draw_ellipse(&imgs[5], 80, 75, 7, 3, 0.5);
    draw_ellipse(&imgs[5], 50, 12, 4, 4, 0);
    /* imgs[6] blank: 0/0 everywhere (quirk f) */
    memset(imgs[7].px, 1, 60 * 60);                  /* all solid: porosity 0/0 */
    random_particles(&imgs[8], 5, 3, 12, 0.55, 2.5); /* elongated, for orientation */
    random_particles(&imgs[9], 6, 1, 4, 0.3, 1);
    random_particles(&imgs[10], 7, 8, 20, 0.2, 1); /* sparse skeleton-like */
    for (int i = 11; i < NIMG; i++)
        random_particles(&imgs[i], 100 + i, 1 + core_rng_uniform(&srng) * 3,
                         4 + core_rng_uniform(&srng) * 10, core_rng_range(&srng, 0.05, 0.8),
                         1 + core_rng_uniform(&srng) * 2);
    const char *psets[] = {"number,porosity,diameter",
                           "number,porosity,diameter,distance,orientation,eccentricity,fractal",
                           "porosity",
                           "fractal,number",
                           "distance",
                           "orientation",
                           "eccentricity"};
    char manifest[1200], path[1200];
    snprintf(manifest, sizeof manifest, "%s/manifest.txt", th_tmp_dir());
    FILE *mf = fopen(manifest, "w");
    CHECK(mf != NULL);
    oracle_case cases[7 * 2 * NIMG + 8];
    int ncase = 0;
    for (int i = 0; i < NIMG; i++) {
        snprintf(path, sizeof path, "%s/img%d.raw", th_tmp_dir(), i);
        CHECK(write_raw(&imgs[i], path) == 0);
        for (int m = 0; m < 2; m++)
            for (int p = 0; p < 7; p++) {
                int u = (i == 0 && p == 0) ? 9 : 5;
                cases[ncase] =
                    (oracle_case){imgs[i], m ? AN_CH_MATLAB : AN_CH_CORRECTED, u, psets[p]};
                fprintf(mf, "%s %s %d %s\n", path, m ? "matlab" : "corrected", u, psets[p]);
                ncase++;
            }
    }
    fclose(mf);
    char cmd[2600], outp[1300];
    snprintf(outp, sizeof outp, "%s/oracle.txt", th_tmp_dir());
    snprintf(cmd, sizeof cmd, "/usr/bin/python3 %s/tests/analysis/ch_oracle.py %s > %s",
             th_source_dir(), manifest, outp);
    CHECK_MSG(system(cmd) == 0, "oracle failed: %s", cmd);
    FILE *f = fopen(outp, "r");
    CHECK(f != NULL);
    if (!f)
        return;
    char line[256];
    int k = -1, compared = 0, undefined_seen = 0;
    an_ch_result res;
    while (fgets(line, sizeof line, f)) {
        if (sscanf(line, "case %d", &k) == 1) {
            an_ch_options opt = AN_CH_OPTIONS_INIT;
            char store[200];
            parse_params(cases[k].params, &opt, store);
            opt.mode = cases[k].mode;
            opt.max_div = cases[k].u;
            CHECK_MSG(an_ch_compute(&cases[k].img, &opt, &res, &err) == 0, "%s", err.msg);
            continue;
        }
        int j, side;
        char val[64];
        CHECK(sscanf(line, "%d %d %63s", &j, &side, val) == 3);
        const an_ch_division *d = &res.div[j - 1];
        CHECK_EQ_INT(d->side_px, side);
        if (strcmp(val, "undefined") == 0) {
            CHECK_MSG(!d->defined, "case %d j %d: python undefined, C gives %.17g", k, j, d->ch);
            undefined_seen++;
        } else {
            double want = strtod(val, NULL);
            CHECK_MSG(d->defined, "case %d j %d: C undefined, python %s", k, j, val);
            CHECK_MSG(fabs(d->ch - want) <= 1e-9, "case %d (%s %s) j %d: %.17g vs %.17g", k,
                      an_ch_mode_name(cases[k].mode), cases[k].params, j, d->ch, want);
        }
        compared++;
    }
    fclose(f);
    CHECK_MSG(compared == 7 * 5 * 2 * NIMG + 2 * 4, "compared %d divisions", compared);
    CHECK(undefined_seen > 0);
    for (int i = 0; i < NIMG; i++)
        an_image_destroy(&imgs[i]);
}

TEST(ch_matlab_crop_shrinks_cumulatively)
{
    /* quirk (a): a 100 px image gives sub-image sides 100, 50, 33, 24, 19 in
     * matlab mode (the thesis's "24 x 24 px") and 100, 50, 33, 25, 20 corrected */
    an_image img;
    core_error err;
    CHECK(an_image_create(&img, 100, 100, &err) == 0);
    random_particles(&img, 9, 2, 6, 0.5, 1);
    an_ch_options opt = AN_CH_OPTIONS_INIT;
    an_ch_result res;
    opt.mode = AN_CH_MATLAB;
    CHECK(an_ch_compute(&img, &opt, &res, &err) == 0);
    const int want_m[5] = {100, 50, 33, 24, 19}, want_c[5] = {100, 50, 33, 25, 20};
    for (int j = 0; j < 5; j++)
        CHECK_EQ_INT(res.div[j].side_px, want_m[j]);
    CHECK_NEAR(res.div[0].ch, 100.0, 0); /* quirk (e) */
    CHECK_EQ_INT(res.mode, AN_CH_MATLAB);
    opt.mode = AN_CH_CORRECTED;
    CHECK(an_ch_compute(&img, &opt, &res, &err) == 0);
    for (int j = 0; j < 5; j++)
        CHECK_EQ_INT(res.div[j].side_px, want_c[j]);
    an_image_destroy(&img);
}

TEST(ch_blank_image_is_undefined_not_nan)
{
    an_image img;
    core_error err;
    CHECK(an_image_create(&img, 50, 50, &err) == 0);
    an_ch_result res;
    CHECK(an_ch_compute(&img, NULL, &res, &err) == 0);
    for (int j = 0; j < res.ndiv; j++) {
        CHECK(!res.div[j].defined);
        CHECK_EQ_INT(res.div[j].undefined_param, 0); /* number: max 0 */
        CHECK(res.div[j].ch == 0.0);
    }
    an_image_destroy(&img);
}

TEST(ch_can_be_negative_for_sparse_images)
{
    /* one large particle in one corner: the sub-image vectors are (1,0,0,0...) */
    an_image img;
    core_error err;
    CHECK(an_image_create(&img, 100, 100, &err) == 0);
    draw_ellipse(&img, 10, 10, 8, 8, 0);
    an_ch_result res;
    CHECK(an_ch_compute(&img, NULL, &res, &err) == 0);
    CHECK(res.div[1].defined);
    CHECK_MSG(res.div[1].ch < 0, "C_H = %g", res.div[1].ch);
    an_image_destroy(&img);
}

TEST(ch_rejects_bad_options)
{
    an_image img;
    core_error err;
    CHECK(an_image_create(&img, 4, 4, &err) == 0);
    an_ch_options opt = AN_CH_OPTIONS_INIT;
    an_ch_result res;
    CHECK(an_ch_compute(&img, &opt, &res, &err) == CORE_ERANGE); /* 4 px < 5 divisions */
    CHECK_CONTAINS(err.msg, "too small");
    opt.max_div = 2;
    opt.params[1] = "porocity";
    CHECK(an_ch_compute(&img, &opt, &res, &err) == CORE_EINVAL);
    CHECK_CONTAINS(err.msg, "porocity");
    opt.params[1] = "porosity";
    opt.conn = 6;
    CHECK(an_ch_compute(&img, &opt, &res, &err) == CORE_EINVAL);
    an_image_destroy(&img);
}

/* Issue 14, item 3: C_H at a fixed sub-image side. */
TEST(ch_at_a_side_is_the_division_whose_side_that_is)
{
    /* a 100 px image: the corrected mode's division j = 4 has 25 px sides,
     * so C_H at 25 px (and at 24, which also fits 4 a side) is that division's */
    an_image img;
    core_error err;
    CHECK(an_image_create(&img, 100, 100, &err) == 0);
    random_particles(&img, 11, 2, 6, 0.5, 1);
    an_ch_result res;
    CHECK(an_ch_compute(&img, NULL, &res, &err) == 0);
    an_ch_division d;
    CHECK(an_ch_at_side(NULL, &img, NULL, 25, &d, &err) == 0);
    CHECK_EQ_INT(d.j, 4);
    CHECK_EQ_INT(d.side_px, 25);
    CHECK(d.defined && res.div[3].defined);
    CHECK_NEAR(d.ch, res.div[3].ch, 0);
    /* 24 px: 4 a side over the top-left 96 px, not the same crop, another value */
    CHECK(an_ch_at_side(NULL, &img, NULL, 24, &d, &err) == 0);
    CHECK_EQ_INT(d.j, 4);
    CHECK_EQ_INT(d.crop_px, 96);
    CHECK(d.ch != res.div[3].ch);
    /* 51 px: one sub-image a side, no C_H */
    CHECK(an_ch_at_side(NULL, &img, NULL, 51, &d, &err) == CORE_ERANGE);
    CHECK_CONTAINS(err.msg, "fewer than 2 x 2");
    CHECK(an_ch_at_side(NULL, &img, NULL, 0, &d, &err) == CORE_EINVAL);
    an_image_destroy(&img);
}

TEST(ch_at_a_side_of_a_square_lattice_is_100_at_every_multiple_of_its_period)
{
    /* discs on a 10 px square lattice: every sub-image whose side is a
     * multiple of the period holds the same discs, so C_H = 100 %, in images
     * of any width; at a side that is not a multiple it is not */
    core_error err;
    for (int w = 60; w <= 120; w += 30) {
        an_image img;
        CHECK(an_image_create(&img, w, w, &err) == 0);
        for (int y = 5; y < w; y += 10)
            for (int x = 5; x < w; x += 10)
                draw_ellipse(&img, x, y, 3, 3, 0);
        an_ch_division d;
        for (int side = 10; side <= w / 2; side += 10) {
            CHECK(an_ch_at_side(NULL, &img, NULL, side, &d, &err) == 0);
            CHECK_MSG(d.defined && fabs(d.ch - 100.0) < 1e-9, "w %d side %d: C_H %g", w, side,
                      d.ch);
        }
        CHECK(an_ch_at_side(NULL, &img, NULL, 15, &d, &err) == 0);
        CHECK_MSG(d.ch < 99.0, "side 15 in %d px: C_H %g", w, d.ch);
        an_image_destroy(&img);
    }
}

TEST(ch_stats_cov_and_phoon_classes)
{
    const double ch[4] = {90, 92, 94, 0};
    const int def[4] = {1, 1, 1, 0};
    an_ch_stats st;
    core_error err;
    CHECK(an_ch_stats_compute(ch, def, 4, &st, &err) == 0);
    CHECK_EQ_INT(st.n, 3);
    CHECK_EQ_INT(st.undefined, 1);
    CHECK_NEAR(st.mean, 92, 1e-12);
    CHECK_NEAR(st.sd, 2, 1e-12);
    CHECK_NEAR(st.cov, 200.0 / 92.0, 1e-12);
    CHECK_EQ_INT(st.quality, AN_QUALITY_EXCELLENT);
    /* Table 5.1 */
    CHECK_EQ_INT(an_quality_of_cov(9.99), AN_QUALITY_EXCELLENT);
    CHECK_EQ_INT(an_quality_of_cov(12), AN_QUALITY_GOOD);
    CHECK_EQ_INT(an_quality_of_cov(17), AN_QUALITY_SATISFACTORY);
    CHECK_EQ_INT(an_quality_of_cov(20.5), AN_QUALITY_BAD);
    CHECK_STR(an_quality_name(AN_QUALITY_SATISFACTORY), "satisfactory");
    CHECK(an_ch_stats_compute(ch, def, 1, &st, &err) == CORE_EUNDEF);
}

TEST(fractal_dimension_of_line_plane_and_point)
{
    an_image img;
    core_error err;
    double d;
    CHECK(an_image_create(&img, 64, 64, &err) == 0);
    memset(img.px, 1, 64 * 64);
    CHECK(an_fractal_dimension(&img, 0, 0, 64, 64, &d, &err) == 0);
    CHECK_NEAR(d, 2.0, 1e-12); /* a filled square */
    memset(img.px, 0, 64 * 64);
    for (int x = 0; x < 64; x++)
        img.px[5 * 64 + x] = 1;
    CHECK(an_fractal_dimension(&img, 0, 0, 64, 64, &d, &err) == 0);
    CHECK_NEAR(d, 1.0, 1e-12); /* a line */
    memset(img.px, 0, 64 * 64);
    CHECK(an_fractal_dimension(&img, 0, 0, 64, 64, &d, &err) == CORE_EUNDEF);
    img.px[0] = 1;
    CHECK(an_fractal_dimension(&img, 0, 0, 1, 1, &d, &err) == CORE_EUNDEF);
    CHECK(an_fractal_dimension(&img, 0, 0, 64, 64, &d, &err) == 0);
    CHECK_NEAR(d, 0.0, 1e-12); /* a point */
    an_image_destroy(&img);
}

TEST(binarize_otsu_specks_and_holes)
{
    an_gray g = {8, 8, NULL, 255};
    g.px = calloc(64, sizeof *g.px);
    for (int i = 0; i < 64; i++)
        g.px[i] = (i % 8) < 4 ? 40 : 200;
    double level;
    core_error err;
    CHECK(an_otsu_level(&g, &level, &err) == 0);
    CHECK(level * 255 >= 40 && level * 255 < 200);
    an_binarize_options bo = AN_BINARIZE_OPTIONS_INIT;
    an_image img;
    CHECK(an_binarize(&g, &bo, &img, &err) == 0);
    CHECK_EQ_INT(img.px[0], 0);
    CHECK_EQ_INT(img.px[7], 1);
    an_image_destroy(&img);
    bo.particles_dark = 1;
    CHECK(an_binarize(&g, &bo, &img, &err) == 0);
    CHECK_EQ_INT(img.px[0], 1);
    an_image_destroy(&img);
    /* a ring with a hole and a 1-pixel speck */
    an_image r;
    CHECK(an_image_create(&r, 9, 9, &err) == 0);
    for (int y = 1; y <= 5; y++)
        for (int x = 1; x <= 5; x++)
            r.px[y * 9 + x] = (y == 1 || y == 5 || x == 1 || x == 5);
    r.px[8 * 9 + 8] = 1;
    CHECK(an_fill_holes(&r, &err) == 0);
    CHECK_EQ_INT(r.px[3 * 9 + 3], 1);
    CHECK_EQ_INT(r.px[0], 0);
    CHECK(an_remove_specks(&r, 2, &err) == 0);
    CHECK_EQ_INT(r.px[8 * 9 + 8], 0);
    CHECK_EQ_INT(r.px[1 * 9 + 1], 1);
    an_image_destroy(&r);
    for (int i = 0; i < 64; i++)
        g.px[i] = 7;
    CHECK(an_otsu_level(&g, &level, &err) == CORE_EUNDEF);
    free(g.px);
}

TEST(allocation_failures_are_reported_not_crashed)
{
    /* fault injection: the k-th allocation from now fails; every entry point
     * must return CORE_ENOMEM (or succeed) and free what it took */
    an_image img;
    core_error err;
    CHECK(an_image_create(&img, 120, 90, &err) == 0);
    random_particles(&img, 11, 2, 9, 0.5, 1.5);
    an_packing p;
    an_packing_init(&p);
    core_rng rng;
    core_rng_init(&rng, 3, 3);
    for (int i = 0; i < 60; i++)
        CHECK(an_packing_add(&p, core_rng_uniform(&rng), core_rng_uniform(&rng),
                             core_rng_uniform(&rng), 0.05, i % 2, &err) == 0);
    for (int a = 0; a < 3; a++)
        p.hi[a] = 1;
    int ok_seen[4] = {0, 0, 0, 0};
    for (long k = 0; k < 150; k++) {
        an_ch_options opt = AN_CH_OPTIONS_INIT;
        opt.nparams = 4;
        opt.params[3] = "fractal";
        an_ch_result res;
        core_mem_fail_after(k);
        int rc = an_ch_compute(&img, &opt, &res, &err);
        core_mem_fail_after(-1);
        CHECK_MSG(rc == 0 || rc == CORE_ENOMEM, "an_ch_compute: %d after %ld", rc, k);
        ok_seen[0] |= rc == 0;

        an_regions rs;
        an_regions_init(&rs);
        core_mem_fail_after(k);
        rc = an_label(&img, 8, NULL, &rs, &err);
        core_mem_fail_after(-1);
        CHECK(rc == 0 || rc == CORE_ENOMEM);
        ok_seen[1] |= rc == 0;
        an_regions_free(&rs);

        an_sections ss;
        an_section_options so = AN_SECTION_OPTIONS_INIT;
        so.slice.supersample = 2;
        core_mem_fail_after(k);
        rc = an_sections_ch(&p, NULL, NULL, &so, &ss, &err);
        core_mem_fail_after(-1);
        CHECK_MSG(rc == 0 || rc == CORE_ENOMEM, "an_sections_ch: %d after %ld", rc, k);
        ok_seen[2] |= rc == 0;
        if (rc == 0)
            an_sections_free(&ss);

        an_cells cells;
        core_mem_fail_after(k);
        rc = an_laguerre_cells(&p, &cells, &err);
        core_mem_fail_after(-1);
        CHECK(rc == 0 || rc == CORE_ENOMEM);
        ok_seen[3] |= rc == 0;
        if (rc == 0)
            an_cells_free(&cells);
    }
    for (int i = 0; i < 4; i++)
        CHECK_MSG(ok_seen[i], "entry point %d never succeeded within 150 allocations", i);
    an_packing_free(&p);
    an_image_destroy(&img);
}
