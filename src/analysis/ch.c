/*
 * ch.c - the coefficient of homogeneity C_H (thesis section 5.5, eq. 5.5;
 * the MATLAB program of appendix C.3), and its statistics over sections.
 *
 * For j = 1..u the square crop of the image is divided into j x j
 * sub-images; for every chosen parameter (params.c) the vector of its values
 * over the sub-images is normalised by its maximum; C_H = (1 - sum |cov|) x
 * 100 over the covariance matrix of those vectors (N - 1 normalisation).
 * The two modes differ exactly where docs/analysis.md says:
 *   matlab     n = rows, shrunk cumulatively (n -= n mod j for each j), the
 *              top-left n x n crop (clamped to the image: a tall image gives
 *              truncated or empty sub-images, whose area still counts as
 *              u_width^2), particle number max(size(centroids));
 *   corrected  n = min(rows, columns); every j crops the original image to
 *              its top-left n - (n mod j) square; particle number = number of
 *              components.
 * A parameter whose normalising maximum is 0 makes the division undefined
 * (MATLAB: 0/0 = NaN); it is flagged, never a NaN.
 */
#include "an_internal.h"

#include <math.h>
#include <string.h>

const char *an_ch_mode_name(an_ch_mode mode)
{
    return mode == AN_CH_MATLAB ? "matlab" : "corrected";
}

/* Eq. 5.5 on the values of np parameters over nsub sub-images (or
 * sub-volumes, ch3d.c): vals[p * nsub + i], normalised here in place by each
 * parameter's maximum.  A zero maximum makes d undefined; d->defined == 0 on
 * entry is kept (a parameter was undefined in a sub-image). */
void an_ch_from_values(double *vals, int np, int nsub, an_ch_division *d)
{
    /* Normalise each vector by its maximum. */
    for (int p = 0; p < np && d->defined; p++) {
        double *v = vals + (size_t)p * (size_t)nsub, mx = v[0];
        for (int i = 1; i < nsub; i++)
            if (v[i] > mx)
                mx = v[i];
        if (mx == 0.0) {
            d->defined = 0;
            d->undefined_param = p;
            break;
        }
        for (int i = 0; i < nsub; i++)
            v[i] /= mx;
    }
    if (!d->defined)
        return;
    double sum = 0.0;
    if (nsub == 1) {
        /* MATLAB's cov of a 1 x P row vector is the variance of its P
         * entries (N - 1 = P - 1); each entry is x / x = 1, so it is 0. */
        if (np > 1) {
            double mean = 0.0;
            for (int p = 0; p < np; p++)
                mean += vals[p];
            mean /= np;
            for (int p = 0; p < np; p++)
                sum += (vals[p] - mean) * (vals[p] - mean);
            sum = fabs(sum / (np - 1));
        }
    } else {
        double mean[AN_CH_MAX_PARAMS];
        for (int p = 0; p < np; p++) {
            const double *v = vals + (size_t)p * (size_t)nsub;
            double m = 0.0;
            for (int i = 0; i < nsub; i++)
                m += v[i];
            mean[p] = m / nsub;
        }
        for (int p = 0; p < np; p++)
            for (int q = 0; q < np; q++) {
                const double *a = vals + (size_t)p * (size_t)nsub,
                             *b = vals + (size_t)q * (size_t)nsub;
                double c = 0.0;
                for (int i = 0; i < nsub; i++)
                    c += (a[i] - mean[p]) * (b[i] - mean[q]);
                sum += fabs(c / (nsub - 1));
            }
    }
    d->ch = (1.0 - sum) * 100.0;
}

static int ch_division(const an_image *img, const an_runs *runs, const an_ch_options *opt,
                       const an_ch_param *const *par, int j, int n, int crop_w, int crop_h,
                       an_labeller *lb, an_regions *regs, double *vals, an_ch_division *d,
                       core_error *err)
{
    const int side = n / j, np = opt->nparams, nsub = j * j;
    d->j = j;
    d->side_px = side;
    d->crop_px = side * j;
    d->defined = 1;
    d->undefined_param = -1;
    d->ch = 0.0;
    /* Sub-images in row-major block order (MATLAB visits them column-major:
     * the order changes no sum of squares beyond rounding). */
    for (int bi = 0; bi < j; bi++)
        for (int bj = 0; bj < j; bj++) {
            int x0 = bj * side, y0 = bi * side;
            int ww = crop_w - x0 < side ? crop_w - x0 : side;
            int hh = crop_h - y0 < side ? crop_h - y0 : side;
            if (ww < 0)
                ww = 0;
            if (hh < 0)
                hh = 0;
            int rc = an_label_window(runs, x0, y0, ww, hh, opt->conn, lb, regs, err);
            if (rc)
                return rc;
            an_subimage s = {img, x0, y0, ww, hh, side, regs->r, regs->n, opt->mode};
            for (int p = 0; p < np; p++) {
                double v = 0.0;
                rc = par[p]->value(&s, &v, err);
                if (rc == CORE_EUNDEF) {
                    if (d->defined) {
                        d->defined = 0;
                        d->undefined_param = p;
                    }
                    v = 0.0;
                } else if (rc) {
                    return rc;
                }
                vals[(size_t)p * (size_t)nsub + (size_t)(bi * j + bj)] = v;
            }
        }
    an_ch_from_values(vals, np, nsub, d);
    return CORE_OK;
}

struct an_ch_workspace {
    an_runs runs;
    an_labeller lb;
    an_regions regs;
    double *vals;
    size_t vals_cap;
};

int an_ch_workspace_create(an_ch_workspace **ws, core_error *err)
{
    *ws = core_calloc(1, sizeof **ws);
    if (!*ws)
        return core_error_set(err, CORE_ENOMEM, "no memory for a C_H workspace");
    return CORE_OK;
}

void an_ch_workspace_destroy(an_ch_workspace *ws)
{
    if (!ws)
        return;
    an_runs_free(&ws->runs);
    an_labeller_free(&ws->lb);
    an_regions_free(&ws->regs);
    core_free(ws->vals);
    core_free(ws);
}

int an_ch_compute(const an_image *img, const an_ch_options *opt, an_ch_result *res, core_error *err)
{
    an_ch_workspace *ws;
    int rc = an_ch_workspace_create(&ws, err);
    if (rc)
        return rc;
    rc = an_ch_compute_ws(ws, img, opt, res, err);
    an_ch_workspace_destroy(ws);
    return rc;
}

/* What every way of dividing an image checks and builds: the options, the
 * parameters, the image's runs and room for nsub sub-images' values. */
static int ch_prepare(an_ch_workspace *ws, const an_image *img, const an_ch_options *opt,
                      const an_ch_param **par, size_t nsub, core_error *err)
{
    /* These return the code itself, not core_error_set's result (the same
     * value): the static analyzer cannot see into error.c, and would follow
     * a failed check with par[] unset into ch_division. */
    if (opt->conn != 4 && opt->conn != 8) {
        core_error_set(err, CORE_EINVAL, "connectivity must be 4 or 8, not %d", opt->conn);
        return CORE_EINVAL;
    }
    if (opt->nparams < 1 || opt->nparams > AN_CH_MAX_PARAMS) {
        core_error_set(err, CORE_EINVAL, "C_H needs 1..%d parameters, not %d", AN_CH_MAX_PARAMS,
                       opt->nparams);
        return CORE_EINVAL;
    }
    for (int p = 0; p < opt->nparams; p++) {
        par[p] = opt->params[p] ? an_ch_param_find(opt->params[p]) : NULL;
        if (!par[p]) {
            core_error_set(err, CORE_EINVAL, "unknown C_H parameter \"%s\"",
                           opt->params[p] ? opt->params[p] : "(null)");
            return CORE_EINVAL;
        }
    }
    int rc = an_runs_build(img, &ws->runs, err);
    if (rc)
        return rc;
    ws->lb.area_only = 1;
    for (int p = 0; p < opt->nparams; p++)
        if (par[p]->needs != AN_NEED_AREA)
            ws->lb.area_only = 0;
    size_t need = nsub * (size_t)opt->nparams;
    if (need > ws->vals_cap) {
        double *v = core_realloc(ws->vals, need * sizeof *v);
        if (!v)
            return core_error_set(err, CORE_ENOMEM, "no memory for C_H");
        ws->vals = v;
        ws->vals_cap = need;
    }
    return CORE_OK;
}

int an_ch_compute_ws(an_ch_workspace *ws, const an_image *img, const an_ch_options *opt,
                     an_ch_result *res, core_error *err)
{
    static const an_ch_options defaults = AN_CH_OPTIONS_INIT;
    const an_ch_param *par[AN_CH_MAX_PARAMS];
    if (!opt)
        opt = &defaults;
    memset(res, 0, sizeof *res);
    res->mode = opt->mode;
    res->conn = opt->conn;
    if (opt->max_div < 1 || opt->max_div > AN_CH_MAX_DIV)
        return core_error_set(err, CORE_EINVAL, "the number of divisions u must be 1..%d, not %d",
                              AN_CH_MAX_DIV, opt->max_div);
    int rc = ch_prepare(ws, img, opt, par, (size_t)opt->max_div * (size_t)opt->max_div, err);
    if (rc)
        return rc;
    int n = opt->mode == AN_CH_MATLAB ? img->h : (img->w < img->h ? img->w : img->h);
    if (n < opt->max_div)
        return core_error_set(err, CORE_ERANGE,
                              "a %d x %d image is too small for %d divisions (a sub-image side "
                              "would be 0 px)",
                              img->w, img->h, opt->max_div);
    const int n0 = n;
    for (int j = 1; j <= opt->max_div; j++) {
        int crop_w, crop_h;
        if (opt->mode == AN_CH_MATLAB) {
            n -= n % j; /* quirk (a): cumulative */
            crop_h = n; /* imcrop(wb2, [0 0 n n]), clamped */
            crop_w = n < img->w ? n : img->w;
        } else {
            n = n0 - n0 % j;
            crop_h = crop_w = n;
        }
        rc = ch_division(img, &ws->runs, opt, par, j, n, crop_w, crop_h, &ws->lb, &ws->regs,
                         ws->vals, &res->div[j - 1], err);
        if (rc)
            return rc;
        res->ndiv = j;
    }
    return CORE_OK;
}

int an_ch_at_sides(an_ch_workspace *ws, const an_image *img, const an_ch_options *opt,
                   const int *side_px, int nsides, an_ch_division *div, core_error *err)
{
    static const an_ch_options defaults = AN_CH_OPTIONS_INIT;
    const an_ch_param *par[AN_CH_MAX_PARAMS];
    if (!opt)
        opt = &defaults;
    int n = img->w < img->h ? img->w : img->h, jmax = 0;
    for (int i = 0; i < nsides; i++) {
        memset(&div[i], 0, sizeof div[i]);
        div[i].undefined_param = -1;
        int j = side_px[i] >= 1 ? n / side_px[i] : 0;
        jmax = j > jmax ? j : jmax;
    }
    if (jmax < 2)
        return CORE_OK; /* no side fits 2 x 2 times: every div[i].j is 0 */
    an_ch_workspace *own = NULL;
    int rc = ws ? CORE_OK : an_ch_workspace_create(&own, err);
    if (!ws)
        ws = own;
    /* One runs build of the image for every side. */
    if (!rc)
        rc = ch_prepare(ws, img, opt, par, (size_t)jmax * (size_t)jmax, err);
    for (int i = 0; i < nsides && !rc; i++) {
        int j = side_px[i] >= 1 ? n / side_px[i] : 0, s = j * side_px[i];
        if (j >= 2)
            rc = ch_division(img, &ws->runs, opt, par, j, s, s, s, &ws->lb, &ws->regs, ws->vals,
                             &div[i], err);
    }
    an_ch_workspace_destroy(own);
    return rc;
}

int an_ch_at_side(an_ch_workspace *ws, const an_image *img, const an_ch_options *opt, int side_px,
                  an_ch_division *div, core_error *err)
{
    if (side_px < 1) {
        core_error_set(err, CORE_EINVAL, "a sub-image side must be at least 1 px, not %d", side_px);
        return CORE_EINVAL;
    }
    int rc = an_ch_at_sides(ws, img, opt, &side_px, 1, div, err);
    if (!rc && div->j == 0) {
        core_error_set(err, CORE_ERANGE,
                       "a %d x %d image holds fewer than 2 x 2 sub-images of %d px", img->w, img->h,
                       side_px);
        return CORE_ERANGE;
    }
    return rc;
}

/* ---- statistics over sections ------------------------------------------------- */

const char *an_quality_name(an_quality q)
{
    static const char *const names[] = {"excellent", "good", "satisfactory", "bad"};
    return (unsigned)q < 4 ? names[q] : "?";
}

/* Table 5.1 (Phoon 2008): < 10 excellent, 10-15 good, 15-20 satisfactory,
 * > 20 bad; a boundary value goes to the better class below it (10 is good). */
an_quality an_quality_of_cov(double cov_percent)
{
    if (cov_percent < 10.0)
        return AN_QUALITY_EXCELLENT;
    if (cov_percent < 15.0)
        return AN_QUALITY_GOOD;
    if (cov_percent <= 20.0)
        return AN_QUALITY_SATISFACTORY;
    return AN_QUALITY_BAD;
}

int an_ch_stats_compute(const double *ch, const int *defined, size_t n, an_ch_stats *st,
                        core_error *err)
{
    memset(st, 0, sizeof *st);
    double sum = 0.0;
    for (size_t i = 0; i < n; i++) {
        if (defined && !defined[i]) {
            st->undefined++;
            continue;
        }
        sum += ch[i];
        st->n++;
    }
    if (st->n < 2)
        return core_error_set(err, CORE_EUNDEF,
                              "the COV of C_H needs at least 2 defined values, "
                              "%zu given",
                              st->n);
    st->mean = sum / (double)st->n;
    double ss = 0.0;
    for (size_t i = 0; i < n; i++)
        if (!defined || defined[i])
            ss += (ch[i] - st->mean) * (ch[i] - st->mean);
    st->sd = sqrt(ss / (double)(st->n - 1));
    if (st->mean == 0.0)
        return core_error_set(err, CORE_EUNDEF, "the COV of C_H is undefined: the mean is 0");
    st->cov = st->sd / fabs(st->mean) * 100.0;
    st->quality = an_quality_of_cov(st->cov);
    return CORE_OK;
}
