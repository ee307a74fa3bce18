/*
 * observe.c - observables: energies, contact statistics and the thesis's
 * ANNP (neighbours within a gap), the contact stress tensor, bed height and
 * solid-fraction profiles.  All sums run serially in index order (they are
 * called between steps, not in the hot loop), so they are reproducible.
 */
#include "dem_internal.h"

#include <stdlib.h>
#include <string.h>

/* The work of the SJKR attraction over an overlap delta, k_c times the
 * integral of the intersection area from 0 to delta (Simpson's rule: the
 * area is a cubic in delta for a plane and nearly one for a pair). */
static double cohesion_energy(const dem_pair_props *pp, double ri, double rj, double delta)
{
    if (!(pp->coh > 0.0))
        return 0.0;
    return pp->coh * delta / 6.0 *
           (4.0 * dem_sjkr_area(ri, rj, 0.5 * delta) + dem_sjkr_area(ri, rj, delta));
}

void dem_world_get_energy(const dem_world *w, dem_energy *e)
{
    memset(e, 0, sizeof *e);
    for (size_t i = 0; i < w->n; i++) {
        double I = 0.4 * w->m[i] * w->r[i] * w->r[i];
        e->kinetic_trans += 0.5 * w->m[i] * dem_dot(w->v[i], w->v[i]);
        e->kinetic_rot += 0.5 * I * dem_dot(w->w[i], w->w[i]);
        e->potential -= w->m[i] * dem_dot(w->opt.gravity, w->x[i]);
    }
    /* elastic: the contact law's springs (Hertz: (8/15) Y* sqrt(R*) d^(5/2)
     * and 1/2 k_t xi^2, k_t = 8 G* sqrt(R* d)), from the current geometry */
    for (size_t p = 0; p < w->npairs; p++) {
        size_t i, j;
        double d[3];
        if (!dem_contact_pair(w, p, &i, &j, d))
            continue;
        double cut = w->r[i] + w->r[j], delta = cut - sqrt(dem_dot(d, d));
        if (delta <= 0.0)
            continue;
        const dem_pair_props *pp = &w->pp[w->mat_of[i]][w->mat_of[j]];
        double reff = w->r[i] * w->r[j] / cut;
        double meff = w->m[i] * w->m[j] / (w->m[i] + w->m[j]);
        e->elastic += w->law->elastic(pp, reff, meff, delta, w->hist[p], w->opt.v_impact) -
                      cohesion_energy(pp, w->r[i], w->r[j], delta);
    }
    for (size_t i = 0; i < w->n; i++)
        for (int k = 0; k < w->nwalls; k++) {
            const dem_wall *wl = &w->walls[k];
            double delta, nrm[3];
            if (!dem_wall_type_get(wl->type)->overlap(wl, w->x[i], w->r[i], &delta, nrm) ||
                delta <= 0.0)
                continue;
            const dem_pair_props *pp = &w->pp[w->mat_of[i]][wl->spec.material];
            const double *h = w->whist[i * (size_t)w->wstride + k];
            e->elastic += w->law->elastic(pp, w->r[i], w->m[i], delta, h, w->opt.v_impact) -
                          cohesion_energy(pp, w->r[i], 0.0, delta);
        }
    for (int k = 0; k < w->nwalls; k++)
        e->wall_work += w->walls[k].work;
}

void dem_world_get_contact_stats(const dem_world *w, dem_contact_stats *s)
{
    memset(s, 0, sizeof *s);
    s->pairs = w->npairs;
    int *c = core_calloc(w->n ? w->n : 1, sizeof *c);
    if (!c)
        return;
    for (size_t p = 0; p < w->npairs; p++)
        if (w->pcontact[p]) {
            s->contacts++;
            c[w->pi[p]]++;
            c[w->pj[p]]++;
        }
    size_t nr = 0, cnr = 0;
    for (size_t i = 0; i < w->n; i++) {
        if (c[i] < 2)
            s->rattlers++;
        else {
            nr++;
            cnr += (size_t)c[i];
        }
        for (int k = 0; k < w->nwalls; k++) {
            double delta, nrm[3];
            const dem_wall *wl = &w->walls[k];
            if (dem_wall_type_get(wl->type)->overlap(wl, w->x[i], w->r[i], &delta, nrm) &&
                delta > 0.0)
                s->wall_contacts++;
        }
    }
    s->coordination = w->n ? 2.0 * (double)s->contacts / (double)w->n : 0.0;
    s->coordination_nr = nr ? (double)cnr / (double)nr : 0.0;
    core_free(c);
}

int dem_world_count_neighbours(const dem_world *w, double gap, int *contacts, int *neighbours,
                               core_error *err)
{
    if (gap < 0.0 || (neighbours && gap > w->skin))
        return core_error_set(err, CORE_ERANGE,
                              "neighbour gap %.4g m must be between 0 and the Verlet skin %.4g m",
                              gap, w->skin);
    if (contacts)
        memset(contacts, 0, w->n * sizeof *contacts);
    if (neighbours)
        memset(neighbours, 0, w->n * sizeof *neighbours);
    for (size_t p = 0; p < w->npairs; p++) {
        size_t i = (size_t)w->pi[p], j = (size_t)w->pj[p];
        if (contacts && w->pcontact[p]) {
            contacts[i]++;
            contacts[j]++;
        }
        if (neighbours) {
            double d[3];
            dem_separation(w, i, j, d);
            if (sqrt(dem_dot(d, d)) - w->r[i] - w->r[j] < gap) {
                neighbours[i]++;
                neighbours[j]++;
            }
        }
    }
    return CORE_OK;
}

/* Love-Weber contact stress (Christoffersen et al. 1981):
 * sigma_ab = (1/V) sum_c f_a^c l_b^c with l the branch vector j -> i. */
void dem_world_get_stress(const dem_world *w, double volume, double sigma[9])
{
    memset(sigma, 0, 9 * sizeof *sigma);
    if (volume <= 0.0)
        volume = w->box_len[0] * w->box_len[1] * w->box_len[2];
    if (!(volume > 0.0))
        return;
    for (size_t p = 0; p < w->npairs; p++) {
        size_t i, j;
        double l[3];
        if (!dem_contact_pair(w, p, &i, &j, l))
            continue;
        for (int a = 0; a < 3; a++)
            for (int b = 0; b < 3; b++)
                sigma[3 * a + b] += w->pf[p][a] * l[b];
    }
    for (int k = 0; k < 9; k++)
        sigma[k] /= volume;
}

double dem_bed_height_of(size_t n, dem_sphere_top_fn sphere, const void *ctx, double cx, double cy,
                         double R, double cell)
{
    if (!(cell > 0.0) || !(R > 0.0))
        return 0.0;
    int nc = (int)ceil(2.0 * R / cell);
    double *top = core_malloc((size_t)nc * (size_t)nc * sizeof *top);
    if (!top)
        return 0.0;
    for (int k = 0; k < nc * nc; k++)
        top[k] = -INFINITY;
    double x0 = cx - 0.5 * nc * cell, y0 = cy - 0.5 * nc * cell;
    for (size_t i = 0; i < n; i++) {
        double x, y, z;
        if (!sphere(ctx, i, &x, &y, &z))
            continue;
        int a = (int)floor((x - x0) / cell), b = (int)floor((y - y0) / cell);
        if (a < 0 || b < 0 || a >= nc || b >= nc)
            continue;
        if (z > top[a * nc + b])
            top[a * nc + b] = z;
    }
    double sum = 0.0;
    size_t cnt = 0;
    for (int a = 0; a < nc; a++)
        for (int b = 0; b < nc; b++) {
            double xc = x0 + (a + 0.5) * cell - cx, yc = y0 + (b + 0.5) * cell - cy;
            if (xc * xc + yc * yc > R * R || !isfinite(top[a * nc + b]))
                continue;
            sum += top[a * nc + b];
            cnt++;
        }
    core_free(top);
    return cnt ? sum / (double)cnt : 0.0;
}

static int world_sphere_top(const void *ctx, size_t i, double *x, double *y, double *top)
{
    const dem_world *w = ctx;
    *x = w->x[i][0];
    *y = w->x[i][1];
    *top = w->x[i][2] + w->r[i];
    return 1;
}

double dem_world_bed_height(const dem_world *w, double cx, double cy, double R, double cell)
{
    return dem_bed_height_of(w->n, world_sphere_top, w, cx, cy, R, cell);
}

/* Volume of a sphere of radius r (centre at 0) below height h: the cap
 * pi (r + h)^2 (2 r - h) / 3 for -r <= h <= r. */
static double below(double r, double h)
{
    if (h <= -r)
        return 0.0;
    if (h >= r)
        return (4.0 / 3.0) * M_PI * r * r * r;
    double c = r + h;
    return M_PI * c * c * (3.0 * r - c) / 3.0;
}

void dem_world_solid_fraction_profile(const dem_world *w, double z0, double dz, size_t nbins,
                                      double area, double *out)
{
    for (size_t b = 0; b < nbins; b++)
        out[b] = 0.0;
    if (!(dz > 0.0) || !(area > 0.0))
        return;
    for (size_t i = 0; i < w->n; i++) {
        double z = w->x[i][2], r = w->r[i];
        long b0 = (long)floor((z - r - z0) / dz), b1 = (long)floor((z + r - z0) / dz);
        if (b0 < 0)
            b0 = 0;
        if (b1 >= (long)nbins)
            b1 = (long)nbins - 1;
        for (long b = b0; b <= b1; b++) {
            double lo = z0 + (double)b * dz - z, hi = lo + dz;
            out[b] += below(r, hi) - below(r, lo);
        }
    }
    for (size_t b = 0; b < nbins; b++)
        out[b] /= area * dz;
}

double dem_world_solid_volume(const dem_world *w)
{
    double v = 0.0;
    for (size_t i = 0; i < w->n; i++)
        v += (4.0 / 3.0) * M_PI * w->r[i] * w->r[i] * w->r[i];
    return v;
}

double dem_world_overlap_max(const dem_world *w)
{
    return w->overlap_max;
}

void dem_world_reset_overlap_max(dem_world *w)
{
    w->overlap_max = 0.0;
}
