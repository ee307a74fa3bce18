/*
 * params.c - the registry of C_H parameters (thesis section 5.2.3): per
 * sub-image values that ch.c normalises and correlates.  Adding a parameter
 * is one function (here or in its own file) and one line in the table.
 *
 * An empty sub-image gives 0 for every mean (the MATLAB code replaces the
 * NaN of mean([]) by 0 for distances and diameters; orientation,
 * eccentricity and fractal dimension follow the same rule here, see
 * docs/analysis.md).
 */
#include "an_internal.h"

#include <math.h>
#include <string.h>

/* quirk (b): MATLAB's max(size(centroids)) is 0, 2, k for 0, 1, k >= 2. */
static int p_number(const an_subimage *s, double *out, core_error *err)
{
    if (s->mode == AN_CH_MATLAB)
        *out = s->n == 0 ? 0.0 : s->n == 1 ? 2.0 : (double)s->n;
    else
        *out = (double)s->n;
    return CORE_OK;
}

/* (u_width^2 - solid area) / u_width^2 (the nominal sub-image area). */
static int p_porosity(const an_subimage *s, double *out, core_error *err)
{
    double solid = 0.0, total = (double)s->side * (double)s->side;
    for (size_t i = 0; i < s->n; i++)
        solid += s->r[i].area;
    *out = (total - solid) / total;
    return CORE_OK;
}

static int p_diameter(const an_subimage *s, double *out, core_error *err)
{
    double sum = 0.0;
    for (size_t i = 0; i < s->n; i++)
        sum += an_region_equiv_diameter(&s->r[i]);
    *out = s->n ? sum / (double)s->n : 0.0;
    return CORE_OK;
}

/* mean(pdist(centroids)): all pairs once; 0 for fewer than two particles. */
static int p_distance(const an_subimage *s, double *out, core_error *err)
{
    double sum = 0.0;
    size_t pairs = 0;
    for (size_t i = 0; i < s->n; i++)
        for (size_t k = i + 1; k < s->n; k++) {
            double dx = s->r[i].cx - s->r[k].cx, dy = s->r[i].cy - s->r[k].cy;
            sum += sqrt(dx * dx + dy * dy);
            pairs++;
        }
    *out = pairs ? sum / (double)pairs : 0.0;
    return CORE_OK;
}

static int p_orientation(const an_subimage *s, double *out, core_error *err)
{
    double sum = 0.0;
    for (size_t i = 0; i < s->n; i++)
        sum += an_region_orientation(&s->r[i]);
    *out = s->n ? sum / (double)s->n : 0.0;
    return CORE_OK;
}

static int p_eccentricity(const an_subimage *s, double *out, core_error *err)
{
    double sum = 0.0;
    for (size_t i = 0; i < s->n; i++)
        sum += an_region_eccentricity(&s->r[i]);
    *out = s->n ? sum / (double)s->n : 0.0;
    return CORE_OK;
}

/* Appendix C.4 on the sub-image; 0 where it is undefined (empty, 1 x 1). */
static int p_fractal(const an_subimage *s, double *out, core_error *err)
{
    int rc = an_fractal_dimension(s->img, s->x0, s->y0, s->w, s->h, out, err);
    if (rc == CORE_EUNDEF) {
        core_error_clear(err);
        *out = 0.0;
        return CORE_OK;
    }
    return rc;
}

static const an_ch_param k_number = {"number", "particle number (PND)", p_number, AN_NEED_AREA};
static const an_ch_param k_porosity = {"porosity", "pore area / sub-image area", p_porosity,
                                       AN_NEED_AREA};
static const an_ch_param k_diameter = {"diameter", "mean equivalent diameter sqrt(4A/pi)",
                                       p_diameter, AN_NEED_AREA};
static const an_ch_param k_distance = {"distance", "mean centroid distance (Dist_p, eq. 5.3)",
                                       p_distance, AN_NEED_MOMENTS};
static const an_ch_param k_orientation = {"orientation", "mean orientation (deg, regionprops)",
                                          p_orientation, AN_NEED_MOMENTS};
static const an_ch_param k_eccentricity = {"eccentricity", "mean eccentricity (regionprops)",
                                           p_eccentricity, AN_NEED_MOMENTS};
static const an_ch_param k_fractal = {"fractal", "box-counting dimension (appendix C.4)", p_fractal,
                                      AN_NEED_AREA};

const an_ch_param *const an_ch_params[] = {
    &k_number,      &k_porosity,     &k_diameter, &k_distance,
    &k_orientation, &k_eccentricity, &k_fractal,  NULL,
};

const an_ch_param *an_ch_param_find(const char *name)
{
    for (size_t i = 0; an_ch_params[i]; i++)
        if (strcmp(an_ch_params[i]->name, name) == 0)
            return an_ch_params[i];
    return NULL;
}
