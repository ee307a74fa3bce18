/*
 * rotate.c - a binary image turned by an angle, for C_H against the
 * orientation of the sub-image grid (thesis section 7.2, item 3: "C_H of
 * rotated images").  The turned image is the largest axis-aligned square
 * that lies inside the image's centred min(w, h) square at every angle of
 * that turn, side floor(m / (|cos a| + |sin a|)), so no pixel of it comes
 * from outside the image; each of its pixels takes the value of the
 * nearest source pixel (no interpolation: the image stays binary and a
 * quarter turn is exact).
 */
#include "an_internal.h"

#include <math.h>

/* cos and sin of deg, exact at multiples of 90 degrees (a quarter turn must
 * move pixels, not round them). */
static void cos_sin(double deg, double *c, double *s)
{
    double r = fmod(deg, 360.0);
    if (r < 0)
        r += 360.0;
    if (r == 0.0 || r == 90.0 || r == 180.0 || r == 270.0) {
        int q = (int)(r / 90.0);
        static const int kc[4] = {1, 0, -1, 0}, ks[4] = {0, 1, 0, -1};
        *c = kc[q];
        *s = ks[q];
        return;
    }
    *c = cos(r * M_PI / 180.0);
    *s = sin(r * M_PI / 180.0);
}

int an_image_rotate(const an_image *in, double deg, an_image *out, core_error *err)
{
    out->w = out->h = 0;
    out->px = NULL;
    if (!isfinite(deg))
        return core_error_set(err, CORE_EINVAL, "rotation angle is not a number");
    double c, s;
    cos_sin(deg, &c, &s);
    int m = in->w < in->h ? in->w : in->h;
    int side = (int)floor((double)m / (fabs(c) + fabs(s)) + 1e-9);
    if (side > m)
        side = m;
    int rc = an_image_create(out, side, side, err);
    if (rc)
        return rc;
    /* centres in pixel coordinates (x right, y down); a positive angle turns
     * the content counterclockwise as the image is shown */
    double cx = 0.5 * (in->w - 1), cy = 0.5 * (in->h - 1), oc = 0.5 * (side - 1);
    for (int j = 0; j < side; j++) {
        double v = j - oc;
        for (int i = 0; i < side; i++) {
            double u = i - oc;
            double x = cx + u * c - v * s, y = cy + u * s + v * c;
            long xi = lround(x), yi = lround(y);
            if (xi < 0)
                xi = 0;
            if (xi >= in->w)
                xi = in->w - 1;
            if (yi < 0)
                yi = 0;
            if (yi >= in->h)
                yi = in->h - 1;
            out->px[(size_t)j * (size_t)side + (size_t)i] =
                in->px[(size_t)yi * (size_t)in->w + (size_t)xi];
        }
    }
    return CORE_OK;
}
