/*
 * ch3d.c - the coefficient of homogeneity on a voxel volume (issue 17,
 * item 1; the thesis's section 7.2, item 6: "3D homogeneity analysis"):
 * appendix C.3's statistic with j x j x j sub-volumes instead of j x j
 * sub-images, for the voxel volume of a packing (an_slicer_voxelize) or a
 * stack of images (a CT scan).
 *
 * Per sub-volume: the number of particles whose centroid lies in it, its
 * porosity, and the mean volume-equivalent diameter of those particles.  A
 * particle is counted once, in the sub-volume of its centre, at its whole
 * size; the 2D statistic cuts section discs at the window instead, because
 * a section has no notion of a grain's centre (docs/analysis.md, "3D C_H").
 * The normalisation and eq. 5.5 are ch.c's (an_ch_from_values).  Centroids
 * are compared with the sub-volume faces in integers, so a packing and its
 * voxel image give the same counts.
 */
#include "an_internal.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

int an_volume_create(an_volume *v, int nx, int ny, int nz, core_error *err)
{
    memset(v, 0, sizeof *v);
    if (nx < 0 || ny < 0 || nz < 0)
        return core_error_set(err, CORE_EINVAL, "a voxel volume cannot be %d x %d x %d", nx, ny,
                              nz);
    size_t n = (size_t)nx * (size_t)ny * (size_t)nz;
    if (ny && nz && n / (size_t)ny / (size_t)nz != (size_t)nx)
        return core_error_set(err, CORE_ERANGE, "a %d x %d x %d volume is too large", nx, ny, nz);
    v->vx = core_calloc(n + 1, 1);
    if (!v->vx)
        return core_error_set(err, CORE_ENOMEM, "no memory for a %d x %d x %d voxel volume", nx, ny,
                              nz);
    v->nx = nx;
    v->ny = ny;
    v->nz = nz;
    return CORE_OK;
}

void an_volume_destroy(an_volume *v)
{
    core_free(v->vx);
    memset(v, 0, sizeof *v);
}

double an_volume_solid_fraction(const an_volume *v)
{
    size_t n = (size_t)v->nx * (size_t)v->ny * (size_t)v->nz, solid = 0;
    for (size_t i = 0; i < n; i++)
        solid += v->vx[i] != 0;
    return n ? (double)solid / (double)n : 0.0;
}

/* ---- 3D connected components --------------------------------------------------- */

int an_label3d(const an_volume *v, int conn, int32_t *labels, size_t *n, core_error *err)
{
    *n = 0;
    if (conn != 6 && conn != 26) {
        core_error_set(err, CORE_EINVAL, "3D connectivity must be 6 or 26, not %d", conn);
        return CORE_EINVAL;
    }
    const int nx = v->nx, ny = v->ny, nz = v->nz;
    const size_t nvox = (size_t)nx * (size_t)ny * (size_t)nz;
    if (nvox >= (size_t)INT32_MAX)
        return core_error_set(err, CORE_ERANGE, "%zu voxels are too many to label", nvox);
    /* the neighbours visited before a voxel in raster order (x fastest) */
    int off[13][3], noff = 0;
    for (int dz = -1; dz <= 0; dz++)
        for (int dy = -1; dy <= 1; dy++)
            for (int dx = -1; dx <= 1; dx++) {
                if (dz == 0 && (dy > 0 || (dy == 0 && dx >= 0)))
                    continue;
                if (conn == 6 && abs(dx) + abs(dy) + abs(dz) != 1)
                    continue;
                off[noff][0] = dx;
                off[noff][1] = dy;
                off[noff][2] = dz;
                noff++;
            }
    int32_t *parent = NULL;
    size_t cap = 0, next = 1; /* provisional labels 1.. */
    if (core_grow((void **)&parent, &cap, 1024, sizeof *parent))
        return core_error_set(err, CORE_ENOMEM, "no memory to label a volume");
    parent[0] = 0;
    for (int z = 0; z < nz; z++)
        for (int y = 0; y < ny; y++)
            for (int x = 0; x < nx; x++) {
                size_t i = (size_t)x + (size_t)nx * ((size_t)y + (size_t)ny * (size_t)z);
                labels[i] = 0;
                if (!v->vx[i])
                    continue;
                int32_t best = 0;
                for (int k = 0; k < noff; k++) {
                    int xx = x + off[k][0], yy = y + off[k][1], zz = z + off[k][2];
                    if (xx < 0 || xx >= nx || yy < 0 || zz < 0)
                        continue;
                    int32_t l =
                        labels[(size_t)xx + (size_t)nx * ((size_t)yy + (size_t)ny * (size_t)zz)];
                    if (!l)
                        continue;
                    l = uf_find(parent, l);
                    if (!best) {
                        best = l;
                    } else if (l != best) { /* merge: the smaller root wins */
                        if (l < best) {
                            parent[best] = l;
                            best = l;
                        } else {
                            parent[l] = best;
                        }
                    }
                }
                if (!best) {
                    if (next == cap &&
                        core_grow((void **)&parent, &cap, next + 1, sizeof *parent)) {
                        core_free(parent);
                        return core_error_set(err, CORE_ENOMEM, "no memory to label a volume");
                    }
                    parent[next] = (int32_t)next;
                    best = (int32_t)next++;
                }
                labels[i] = best;
            }
    /* final numbers 1..n in raster order of the components' first voxels:
     * a root is always the component's first provisional label */
    int32_t *final = core_calloc(next, sizeof *final);
    if (!final) {
        core_free(parent);
        return core_error_set(err, CORE_ENOMEM, "no memory to label a volume");
    }
    int32_t count = 0;
    for (size_t i = 0; i < nvox; i++) {
        if (!labels[i])
            continue;
        int32_t r = uf_find(parent, labels[i]);
        if (!final[r])
            final[r] = ++count;
        labels[i] = final[r];
    }
    core_free(final);
    core_free(parent);
    *n = (size_t)count;
    return CORE_OK;
}

/* ---- C_H of j x j x j sub-volumes ---------------------------------------------- */

enum { P_NUMBER, P_POROSITY, P_DIAMETER };

int an_ch3d_compute(const an_volume *v, const int32_t *labels, size_t nlabels,
                    const an_ch3d_options *opt, an_ch_result *res, size_t *nparticles,
                    core_error *err)
{
    static const an_ch3d_options defaults = AN_CH3D_OPTIONS_INIT;
    static const char *const names[3] = {"number", "porosity", "diameter"};
    if (!opt)
        opt = &defaults;
    memset(res, 0, sizeof *res);
    res->mode = AN_CH_CORRECTED;
    if (nparticles)
        *nparticles = 0;
    if (opt->max_div < 1 || opt->max_div > AN_CH_MAX_DIV) {
        core_error_set(err, CORE_EINVAL, "the number of divisions u must be 1..%d, not %d",
                       AN_CH_MAX_DIV, opt->max_div);
        return CORE_EINVAL;
    }
    int kind[3];
    if (opt->nparams < 1 || opt->nparams > 3) {
        core_error_set(err, CORE_EINVAL, "3D C_H takes 1..3 parameters, not %d", opt->nparams);
        return CORE_EINVAL;
    }
    for (int p = 0; p < opt->nparams; p++) {
        kind[p] = -1;
        for (int k = 0; k < 3; k++)
            if (opt->params[p] && strcmp(opt->params[p], names[k]) == 0)
                kind[p] = k;
        if (kind[p] < 0) {
            core_error_set(err, CORE_EINVAL,
                           "3D C_H knows the parameters number, porosity and diameter, not \"%s\"",
                           opt->params[p] ? opt->params[p] : "(null)");
            return CORE_EINVAL;
        }
    }
    const int nx = v->nx, ny = v->ny, nz = v->nz;
    int n0 = nx < ny ? nx : ny;
    n0 = nz < n0 ? nz : n0;
    if (n0 < opt->max_div)
        return core_error_set(err, CORE_ERANGE,
                              "a %d x %d x %d volume is too small for %d divisions (a sub-volume "
                              "side would be 0 voxels)",
                              nx, ny, nz, opt->max_div);
    const size_t nvox = (size_t)nx * (size_t)ny * (size_t)nz;
    int32_t *own = NULL;
    int rc = CORE_OK;
    if (!labels) {
        res->conn = opt->conn;
        own = core_malloc(nvox * sizeof *own + 1);
        if (!own)
            return core_error_set(err, CORE_ENOMEM, "no memory for the labels of a volume");
        if ((rc = an_label3d(v, opt->conn, own, &nlabels, err))) {
            core_free(own);
            return rc;
        }
        labels = own;
    }
    /* per particle: voxels and the sums of their indices (exact) */
    int64_t *acc = core_calloc(4 * (nlabels + 1), sizeof *acc);
    double *deq = core_calloc(nlabels + 1, sizeof *deq);
    size_t nsub_max = (size_t)opt->max_div * (size_t)opt->max_div * (size_t)opt->max_div;
    double *vals = core_malloc(3 * nsub_max * sizeof *vals);
    int64_t *solid = core_malloc(nsub_max * sizeof *solid);
    int64_t *count = core_malloc(nsub_max * sizeof *count);
    double *dsum = core_malloc(nsub_max * sizeof *dsum);
    int32_t *bin = core_malloc((size_t)n0 * sizeof *bin);
    if (!acc || !deq || !vals || !solid || !count || !dsum || !bin) {
        rc = core_error_set(err, CORE_ENOMEM, "no memory for 3D C_H");
        goto out;
    }
    for (int z = 0; z < nz; z++)
        for (int y = 0; y < ny; y++)
            for (int x = 0; x < nx; x++) {
                size_t i = (size_t)x + (size_t)nx * ((size_t)y + (size_t)ny * (size_t)z);
                int32_t l = labels[i];
                if (l <= 0 || (size_t)l > nlabels || !v->vx[i])
                    continue;
                int64_t *a = acc + 4 * (size_t)l;
                a[0]++;
                a[1] += x;
                a[2] += y;
                a[3] += z;
            }
    size_t np_real = 0;
    for (size_t l = 1; l <= nlabels; l++)
        if (acc[4 * l] > 0) {
            deq[l] = cbrt(6.0 * (double)acc[4 * l] / M_PI);
            np_real++;
        }
    if (nparticles)
        *nparticles = np_real;
    for (int j = 1; j <= opt->max_div; j++) {
        const int side = n0 / j, crop = side * j, nsub = j * j * j;
        an_ch_division *d = &res->div[j - 1];
        d->j = j;
        d->side_px = side;
        d->crop_px = crop;
        d->defined = 1;
        d->undefined_param = -1;
        for (int x = 0; x < crop; x++)
            bin[x] = x / side;
        memset(solid, 0, (size_t)nsub * sizeof *solid);
        memset(count, 0, (size_t)nsub * sizeof *count);
        memset(dsum, 0, (size_t)nsub * sizeof *dsum);
        for (int z = 0; z < crop; z++)
            for (int y = 0; y < crop; y++) {
                const uint8_t *row = v->vx + (size_t)nx * ((size_t)y + (size_t)ny * (size_t)z);
                int64_t *sb = solid + ((size_t)bin[z] * (size_t)j + (size_t)bin[y]) * (size_t)j;
                for (int x = 0; x < crop; x++)
                    sb[bin[x]] += row[x] != 0;
            }
        /* a centroid s / N + 1/2 (voxel i spans [i, i + 1)) lies in block
         * b = floor((2 s + N) / (2 side N)) */
        for (size_t l = 1; l <= nlabels; l++) {
            const int64_t *a = acc + 4 * l, N = a[0];
            if (N <= 0)
                continue;
            int64_t b[3];
            int inside = 1;
            for (int k = 0; k < 3 && inside; k++) {
                b[k] = (2 * a[1 + k] + N) / (2 * (int64_t)side * N);
                inside = b[k] < j;
            }
            if (!inside)
                continue;
            size_t s = ((size_t)b[2] * (size_t)j + (size_t)b[1]) * (size_t)j + (size_t)b[0];
            count[s]++;
            dsum[s] += deq[l];
        }
        const double vol = (double)side * (double)side * (double)side;
        for (int p = 0; p < opt->nparams; p++)
            for (int s = 0; s < nsub; s++) {
                double x = kind[p] == P_NUMBER     ? (double)count[s]
                           : kind[p] == P_POROSITY ? (vol - (double)solid[s]) / vol
                           : count[s]              ? dsum[s] / (double)count[s]
                                                   : 0.0;
                vals[(size_t)p * (size_t)nsub + (size_t)s] = x;
            }
        an_ch_from_values(vals, opt->nparams, nsub, d);
        res->ndiv = j;
    }
out:
    core_free(own);
    core_free(acc);
    core_free(deq);
    core_free(vals);
    core_free(solid);
    core_free(count);
    core_free(dsum);
    core_free(bin);
    return rc;
}
