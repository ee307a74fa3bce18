/*
 * fractal.c - box-counting dimension of a binary image, as hausDim.m of
 * appendix C.4: zero-pad to a square of side 2^ceil(log2(max side)), count
 * the boxes of side e = 2^k (k from the full size down to 1 px) holding at
 * least one solid pixel, and fit log N(e) against log(1/e) by least squares;
 * the slope is the dimension.  Counting uses an OR-pyramid (each level halves
 * the side), so the cost is linear in the padded area.
 */
#include "an_internal.h"

#include <math.h>
#include <string.h>

int an_fractal_dimension(const an_image *img, int x0, int y0, int w, int h, double *d,
                         core_error *err)
{
    *d = 0.0;
    if (w <= 0 || h <= 0)
        return core_error_set(err, CORE_EUNDEF,
                              "the box-counting dimension of an empty window "
                              "is undefined");
    int maxdim = w > h ? w : h, levels = 0, side = 1;
    while (side < maxdim) {
        side *= 2;
        levels++;
    }
    if (levels == 0)
        return core_error_set(err, CORE_EUNDEF,
                              "the box-counting dimension of a 1 x 1 image is "
                              "undefined (one box size)");
    uint8_t *g = core_calloc((size_t)side * (size_t)side, 1);
    if (!g)
        return core_error_set(err, CORE_ENOMEM, "no memory for box counting");
    double xs[40], ys[40];
    int npts = 0;
    long count = 0;
    for (int y = 0; y < h; y++)
        for (int x = 0; x < w; x++) {
            uint8_t v = img->px[(size_t)(y0 + y) * (size_t)img->w + (size_t)(x0 + x)] != 0;
            g[(size_t)y * (size_t)side + (size_t)x] = v;
            count += v;
        }
    if (count == 0) {
        core_free(g);
        return core_error_set(err, CORE_EUNDEF,
                              "the box-counting dimension of a window without "
                              "solid pixels is undefined (log 0)");
    }
    /* level with box size e = 2^k: g holds side_k x side_k occupancy */
    int s = side;
    for (int k = 0;; k++) {
        xs[npts] = log(1.0 / (double)(1 << k));
        ys[npts] = log((double)count);
        npts++;
        if (s == 1)
            break;
        int t = s / 2;
        count = 0;
        for (int y = 0; y < t; y++)
            for (int x = 0; x < t; x++) {
                const uint8_t *a = g + (size_t)(2 * y) * (size_t)s + (size_t)(2 * x);
                uint8_t v = a[0] | a[1] | a[s] | a[s + 1];
                g[(size_t)y * (size_t)t + (size_t)x] = v;
                count += v;
            }
        s = t;
    }
    core_free(g);
    double mx = 0, my = 0;
    for (int i = 0; i < npts; i++) {
        mx += xs[i];
        my += ys[i];
    }
    mx /= npts;
    my /= npts;
    double sxy = 0, sxx = 0;
    for (int i = 0; i < npts; i++) {
        sxy += (xs[i] - mx) * (ys[i] - my);
        sxx += (xs[i] - mx) * (xs[i] - mx);
    }
    *d = sxy / sxx;
    return CORE_OK;
}
