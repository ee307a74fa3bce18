/*
 * packing.c - sphere packings as the analysis sees them (structure of arrays,
 * metres), their readers (LIGGGHTS/LAMMPS text dumps; "x y z r" text), and
 * the analysed region and voxel grid.
 */
#include "an_internal.h"

#include <ctype.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

void an_packing_init(an_packing *p)
{
    memset(p, 0, sizeof *p);
}

void an_packing_free(an_packing *p)
{
    core_free(p->x);
    core_free(p->y);
    core_free(p->z);
    core_free(p->r);
    core_free(p->fraction);
    memset(p, 0, sizeof *p);
}

int an_packing_add(an_packing *p, double x, double y, double z, double r, int fraction,
                   core_error *err)
{
    if (!(r > 0) || !isfinite(x) || !isfinite(y) || !isfinite(z) || !isfinite(r))
        return core_error_set(err, CORE_EINVAL,
                              "sphere %zu: radius must be positive and "
                              "coordinates finite (x %g y %g z %g r %g)",
                              p->n + 1, x, y, z, r);
    if (fraction < 0 || fraction >= 64)
        return core_error_set(err, CORE_ERANGE, "sphere %zu: fraction index %d is outside 0..63",
                              p->n + 1, fraction);
    if (p->n == p->cap) {
        size_t cap = p->cap ? 2 * p->cap : 256;
        double **arr[] = {&p->x, &p->y, &p->z, &p->r};
        for (int i = 0; i < 4; i++) {
            double *q = core_realloc(*arr[i], cap * sizeof(double));
            if (!q)
                return core_error_set(err, CORE_ENOMEM, "no memory for %zu spheres", cap);
            *arr[i] = q;
        }
        int *f = core_realloc(p->fraction, cap * sizeof(int));
        if (!f)
            return core_error_set(err, CORE_ENOMEM, "no memory for %zu spheres", cap);
        p->fraction = f;
        p->cap = cap;
    }
    p->x[p->n] = x;
    p->y[p->n] = y;
    p->z[p->n] = z;
    p->r[p->n] = r;
    p->fraction[p->n] = fraction;
    p->n++;
    return CORE_OK;
}

double an_packing_dmax(const an_packing *p)
{
    double d = 0.0;
    for (size_t i = 0; i < p->n; i++)
        if (2.0 * p->r[i] > d)
            d = 2.0 * p->r[i];
    return d;
}

static void bounding_box(an_packing *p)
{
    for (int a = 0; a < 3; a++) {
        p->lo[a] = INFINITY;
        p->hi[a] = -INFINITY;
    }
    for (size_t i = 0; i < p->n; i++) {
        const double c[3] = {p->x[i], p->y[i], p->z[i]};
        for (int a = 0; a < 3; a++) {
            if (c[a] - p->r[i] < p->lo[a])
                p->lo[a] = c[a] - p->r[i];
            if (c[a] + p->r[i] > p->hi[a])
                p->hi[a] = c[a] + p->r[i];
        }
    }
    if (p->n == 0)
        for (int a = 0; a < 3; a++)
            p->lo[a] = p->hi[a] = 0.0;
}

/* ---- a line reader over a buffer --------------------------------------------- */

typedef struct lines {
    const char *s, *end;
    int lineno;
    char buf[4096];
} lines;

static const char *next_line(lines *l)
{
    if (l->s >= l->end)
        return NULL;
    const char *e = memchr(l->s, '\n', (size_t)(l->end - l->s));
    if (!e)
        e = l->end;
    size_t n = (size_t)(e - l->s);
    if (n >= sizeof l->buf)
        n = sizeof l->buf - 1;
    memcpy(l->buf, l->s, n);
    l->buf[n] = 0;
    if (n && l->buf[n - 1] == '\r')
        l->buf[n - 1] = 0;
    l->s = e + 1;
    l->lineno++;
    return l->buf;
}

/* Up to max numbers from the start of s into v, read as sscanf's
 * "%lf %lf ..." reads them (blanks before each skipped; reading stops at the
 * first thing that is not a number); the count read. */
static int read_doubles(const char *s, double *v, int max)
{
    int n = 0;
    while (n < max) {
        char *e;
        double x = strtod(s, &e);
        if (e == s)
            break;
        v[n++] = x;
        s = e;
    }
    return n;
}

/* The next line starts an ITEM (the buffer need not be NUL-terminated). */
static int at_item(const lines *l)
{
    return l->end - l->s >= 5 && memcmp(l->s, "ITEM:", 5) == 0;
}

/* A 1-based LIGGGHTS type as a 0-based fraction index; the type is checked
 * before the conversion (a huge or NaN value has no int). */
static int type_to_fraction(double type, int *frac, int lineno, core_error *err)
{
    if (!(type >= 1.0 && type < 65.0)) {
        core_error_set(err, CORE_ERANGE, "line %d: type %g is outside 1..64", lineno, type);
        core_error_locate(err, "", lineno, 0, "");
        return CORE_ERANGE;
    }
    *frac = (int)type - 1;
    return CORE_OK;
}

/* ---- LIGGGHTS / LAMMPS dumps --------------------------------------------------- */

int an_packing_parse_dump(const char *text, size_t len, double scale, an_packing *p,
                          core_error *err)
{
    lines l = {text, text + len, 0, ""};
    const char *line;
    int rc = CORE_OK, snapshots = 0;
    an_packing_init(p);
    while ((line = next_line(&l))) {
        if (strncmp(line, "ITEM: TIMESTEP", 14) == 0) {
            /* a new snapshot: keep only the last one */
            p->n = 0;
            snapshots++;
        } else if (strncmp(line, "ITEM: BOX BOUNDS", 16) == 0) {
            char f[3][8] = {"", "", ""};
            /* The boundary flags may be left out (old dumps): those missing
             * stay "", not periodic, so the count is not needed. */
            (void)sscanf(line + 16, "%7s %7s %7s", f[0], f[1], f[2]);
            for (int a = 0; a < 3; a++) {
                const char *b = next_line(&l);
                double lohi[2];
                if (!b || read_doubles(b, lohi, 2) != 2) {
                    rc = core_error_set(err, CORE_EINVAL,
                                        "dump line %d: expected 'lo hi' box bounds", l.lineno);
                    goto fail;
                }
                p->lo[a] = lohi[0] * scale;
                p->hi[a] = lohi[1] * scale;
                p->periodic[a] = strcmp(f[a], "pp") == 0;
            }
        } else if (strncmp(line, "ITEM: ATOMS", 11) == 0) {
            int col[6] = {-1, -1, -1, -1, -1, -1}, ncol = 0; /* x y z radius type, count */
            char names[4096];
            snprintf(names, sizeof names, "%s", line + 11);
            for (char *t = strtok(names, " \t"); t; t = strtok(NULL, " \t"), ncol++) {
                if (!strcmp(t, "x"))
                    col[0] = ncol;
                else if (!strcmp(t, "y"))
                    col[1] = ncol;
                else if (!strcmp(t, "z"))
                    col[2] = ncol;
                else if (!strcmp(t, "radius"))
                    col[3] = ncol;
                else if (!strcmp(t, "type"))
                    col[4] = ncol;
            }
            for (int c = 0; c < 4; c++)
                if (col[c] < 0) {
                    rc = core_error_set(err, CORE_EINVAL,
                                        "dump line %d: the ATOMS columns need x y "
                                        "z and radius (found \"%s\")",
                                        l.lineno, line + 11);
                    goto fail;
                }
            /* atom lines until the next ITEM */
            while (l.s < l.end && !at_item(&l)) {
                line = next_line(&l);
                double v[64];
                int nv = 0;
                char *s = (char *)line, *e;
                while (nv < 64) {
                    while (isspace((unsigned char)*s))
                        s++;
                    if (!*s)
                        break;
                    v[nv++] = strtod(s, &e);
                    if (e == s) {
                        rc = core_error_set(err, CORE_EINVAL,
                                            "dump line %d: not a number: \"%.40s\"", l.lineno, s);
                        goto fail;
                    }
                    s = e;
                }
                if (nv == 0)
                    continue;
                if (nv < ncol) {
                    rc = core_error_set(err, CORE_EINVAL,
                                        "dump line %d: %d values, the ATOMS "
                                        "header names %d",
                                        l.lineno, nv, ncol);
                    goto fail;
                }
                int frac = 0;
                if (col[4] >= 0 && (rc = type_to_fraction(v[col[4]], &frac, l.lineno, err)))
                    goto fail;
                if ((rc = an_packing_add(p, v[col[0]] * scale, v[col[1]] * scale, v[col[2]] * scale,
                                         v[col[3]] * scale, frac, err))) {
                    core_error_locate(err, "", l.lineno, 0, "");
                    goto fail;
                }
            }
        }
    }
    if (snapshots == 0 || p->n == 0) {
        rc = core_error_set(err, CORE_EINVAL,
                            "not a LIGGGHTS/LAMMPS dump with atoms "
                            "(no ITEM: TIMESTEP / ITEM: ATOMS)");
        goto fail;
    }
    return CORE_OK;
fail:
    an_packing_free(p);
    return rc;
}

int an_packing_parse_xyzr(const char *text, size_t len, double scale, an_packing *p,
                          core_error *err)
{
    lines l = {text, text + len, 0, ""};
    int rc;
    an_packing_init(p);
    while (next_line(&l)) {
        char *hash = strchr(l.buf, '#');
        if (hash)
            *hash = 0;
        double v[5];
        int n = read_doubles(l.buf, v, 5);
        if (n <= 0) {
            const char *s = l.buf;
            while (isspace((unsigned char)*s))
                s++;
            if (!*s)
                continue;
        }
        if (n < 4) {
            rc = core_error_set(err, CORE_EINVAL, "line %d: expected \"x y z r [fraction]\"",
                                l.lineno);
            core_error_locate(err, "", l.lineno, 0, "");
            goto fail;
        }
        int frac = 0;
        if (n == 5 && (rc = type_to_fraction(v[4], &frac, l.lineno, err)))
            goto fail;
        if ((rc = an_packing_add(p, v[0] * scale, v[1] * scale, v[2] * scale, v[3] * scale, frac,
                                 err))) {
            core_error_locate(err, "", l.lineno, 0, "");
            goto fail;
        }
    }
    if (p->n == 0) {
        rc = core_error_set(err, CORE_EINVAL, "no spheres (lines \"x y z r\")");
        goto fail;
    }
    bounding_box(p);
    return CORE_OK;
fail:
    an_packing_free(p);
    return rc;
}

/* ---- region and grid --------------------------------------------------------- */

int an_region_box(const an_packing *p, double lo[3], double hi[3])
{
    for (int a = 0; a < 3; a++) {
        lo[a] = p->lo[a];
        hi[a] = p->hi[a];
    }
    return CORE_OK;
}

/* Largest square inside a circle of radius R: side R sqrt(2); the cube
 * variant also limits the side to the cylinder's height (centred in z). */
int an_region_cylinder(double cx, double cy, double radius, double zlo, double zhi, int cube,
                       double lo[3], double hi[3], core_error *err)
{
    if (!(radius > 0) || !(zhi > zlo))
        return core_error_set(err, CORE_EINVAL, "a cylinder needs a positive radius and height");
    double s = radius * sqrt(2.0);
    lo[0] = cx - s / 2;
    hi[0] = cx + s / 2;
    lo[1] = cy - s / 2;
    hi[1] = cy + s / 2;
    lo[2] = zlo;
    hi[2] = zhi;
    if (cube && zhi - zlo > s) {
        double zc = 0.5 * (zlo + zhi);
        lo[2] = zc - s / 2;
        hi[2] = zc + s / 2;
    } else if (cube) {
        double t = zhi - zlo;
        lo[0] = cx - t / 2;
        hi[0] = cx + t / 2;
        lo[1] = cy - t / 2;
        hi[1] = cy + t / 2;
    }
    return CORE_OK;
}

int an_grid_make(const double lo[3], const double hi[3], double dmax, double px_per_dmax,
                 int px_across, an_grid *g, core_error *err)
{
    memset(g, 0, sizeof *g);
    for (int a = 0; a < 3; a++)
        if (!(hi[a] > lo[a]))
            return core_error_set(err, CORE_EINVAL, "the region is empty along axis %c", 'x' + a);
    if (px_across > 0)
        g->h = (hi[0] - lo[0]) / px_across;
    else if (px_per_dmax > 0 && dmax > 0)
        g->h = dmax / px_per_dmax;
    else
        return core_error_set(err, CORE_EINVAL, "give a resolution: pixels per D_max or across");
    for (int a = 0; a < 3; a++) {
        double n = floor((hi[a] - lo[a]) / g->h + 0.5);
        if (n < 1 || n > 1 << 20)
            return core_error_set(err, CORE_ERANGE, "%g voxels along %c is not supported", n,
                                  'x' + a);
        g->n[a] = (int)n;
        g->lo[a] = lo[a];
    }
    return CORE_OK;
}
