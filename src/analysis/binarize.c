/*
 * binarize.c - from a grey image to the binary image C_H is computed on: the
 * pipeline of appendix C.2 (im2bw with a global level or Otsu's, polarity,
 * bwareaopen, imfill 'holes'; C.2's imclose with strel('arbitrary', 2) is a
 * 1 x 1 structuring element, i.e. the identity, and is left out).
 */
#include "an_internal.h"

#include <math.h>
#include <string.h>

void an_gray_destroy(an_gray *g)
{
    if (!g)
        return;
    core_free(g->px);
    memset(g, 0, sizeof *g);
}

/* Bin of a grey value on MATLAB's 256-bin scale. */
static int gray_bin(const an_gray *g, unsigned v)
{
    if (g->maxval == 255)
        return (int)v;
    return (int)floor((double)v * 255.0 / (double)g->maxval + 0.5);
}

int an_otsu_level(const an_gray *g, double *level, core_error *err)
{
    double hist[256] = {0};
    size_t n = (size_t)g->w * (size_t)g->h;
    *level = 0.0;
    if (n == 0 || g->maxval == 0)
        return core_error_set(err, CORE_EUNDEF, "Otsu's threshold of an empty image is undefined");
    for (size_t i = 0; i < n; i++)
        hist[gray_bin(g, g->px[i])] += 1.0;
    /* graythresh: maximise the between-class variance over k = 0..254 */
    double total_mu = 0.0;
    for (int k = 0; k < 256; k++)
        total_mu += k * hist[k] / (double)n;
    double omega = 0.0, mu = 0.0, best = -1.0;
    int bestk = -1, nbest = 0;
    double ksum = 0.0;
    for (int k = 0; k < 256; k++) {
        omega += hist[k] / (double)n;
        mu += k * hist[k] / (double)n;
        if (omega <= 0.0 || omega >= 1.0)
            continue;
        double s = (total_mu * omega - mu) * (total_mu * omega - mu) / (omega * (1.0 - omega));
        if (s > best + 1e-12 * fabs(best)) {
            best = s;
            bestk = k;
            ksum = k;
            nbest = 1;
        } else if (fabs(s - best) <= 1e-12 * fabs(best)) {
            ksum += k; /* graythresh averages the maxima */
            nbest++;
        }
    }
    if (bestk < 0)
        return core_error_set(err, CORE_EUNDEF,
                              "Otsu's threshold is undefined: the image has a single grey value");
    *level = (ksum / nbest) / 255.0;
    return CORE_OK;
}

int an_binarize(const an_gray *g, const an_binarize_options *opt, an_image *out, core_error *err)
{
    static const an_binarize_options defaults = AN_BINARIZE_OPTIONS_INIT;
    if (!opt)
        opt = &defaults;
    if (!(opt->level >= 0.0 && opt->level <= 1.0))
        return core_error_set(err, CORE_EINVAL, "the threshold must be in [0, 1], not %g",
                              opt->level);
    int rc = an_image_create(out, g->w, g->h, err);
    if (rc)
        return rc;
    double t = opt->level * (double)g->maxval;
    size_t n = (size_t)g->w * (size_t)g->h;
    for (size_t i = 0; i < n; i++) {
        int bright = (double)g->px[i] > t;
        out->px[i] = (uint8_t)(opt->particles_dark ? !bright : bright);
    }
    if (opt->min_area > 0 && (rc = an_remove_specks(out, opt->min_area, err)))
        goto fail;
    if (opt->fill_holes && (rc = an_fill_holes(out, err)))
        goto fail;
    return CORE_OK;
fail:
    an_image_destroy(out);
    return rc;
}

int an_remove_specks(an_image *img, long min_area, core_error *err)
{
    size_t n = (size_t)img->w * (size_t)img->h;
    if (min_area <= 0 || n == 0)
        return CORE_OK;
    int32_t *lab = core_malloc(n * sizeof *lab);
    an_regions rs;
    an_regions_init(&rs);
    if (!lab)
        return core_error_set(err, CORE_ENOMEM, "no memory for speck removal");
    int rc = an_label(img, 8, lab, &rs, err);
    if (!rc)
        for (size_t i = 0; i < n; i++)
            if (lab[i] && rs.r[lab[i] - 1].area < (double)min_area)
                img->px[i] = 0;
    an_regions_free(&rs);
    core_free(lab);
    return rc;
}

/* Pores 4-connected to the border stay pores; every other pore is a hole. */
int an_fill_holes(an_image *img, core_error *err)
{
    const int w = img->w, h = img->h;
    size_t n = (size_t)w * (size_t)h;
    if (n == 0)
        return CORE_OK;
    uint8_t *seen = core_calloc(n, 1);
    int32_t *stack = core_malloc(n * sizeof *stack);
    if (!seen || !stack) {
        core_free(seen);
        core_free(stack);
        return core_error_set(err, CORE_ENOMEM, "no memory for hole filling");
    }
    size_t top = 0;
#define PUSH(i)                                                                                    \
    do {                                                                                           \
        size_t i_ = (i);                                                                           \
        if (!img->px[i_] && !seen[i_]) {                                                           \
            seen[i_] = 1;                                                                          \
            stack[top++] = (int32_t)i_;                                                            \
        }                                                                                          \
    } while (0)
    for (int x = 0; x < w; x++) {
        PUSH((size_t)x);
        PUSH((size_t)(h - 1) * (size_t)w + (size_t)x);
    }
    for (int y = 0; y < h; y++) {
        PUSH((size_t)y * (size_t)w);
        PUSH((size_t)y * (size_t)w + (size_t)(w - 1));
    }
    while (top) {
        size_t i = (size_t)stack[--top];
        int x = (int)(i % (size_t)w), y = (int)(i / (size_t)w);
        if (x > 0)
            PUSH(i - 1);
        if (x + 1 < w)
            PUSH(i + 1);
        if (y > 0)
            PUSH(i - (size_t)w);
        if (y + 1 < h)
            PUSH(i + (size_t)w);
    }
#undef PUSH
    for (size_t i = 0; i < n; i++)
        if (!img->px[i] && !seen[i])
            img->px[i] = 1;
    core_free(seen);
    core_free(stack);
    return CORE_OK;
}
