/*
 * spheres.c - a growable set of spheres (structure of arrays).
 */
#include "pack.h"

#include <string.h>

void pack_spheres_init(pack_spheres *s)
{
    memset(s, 0, sizeof *s);
}

static int grow_array(void **p, size_t n, size_t elem)
{
    void *q = core_realloc(*p, n * elem);
    if (!q)
        return CORE_ENOMEM;
    *p = q;
    return CORE_OK;
}

int pack_spheres_reserve(pack_spheres *s, size_t n)
{
    if (n <= s->cap)
        return CORE_OK;
    if (grow_array((void **)&s->x, n, sizeof *s->x) ||
        grow_array((void **)&s->y, n, sizeof *s->y) ||
        grow_array((void **)&s->z, n, sizeof *s->z) ||
        grow_array((void **)&s->r, n, sizeof *s->r) ||
        grow_array((void **)&s->fraction, n, sizeof *s->fraction))
        return CORE_ENOMEM;
    s->cap = n;
    return CORE_OK;
}

int pack_spheres_push(pack_spheres *s, double x, double y, double z, double r, int fraction)
{
    if (s->n == s->cap && pack_spheres_reserve(s, s->cap ? 2 * s->cap : 64))
        return CORE_ENOMEM;
    size_t n = s->n++;
    s->x[n] = x;
    s->y[n] = y;
    s->z[n] = z;
    s->r[n] = r;
    s->fraction[n] = fraction;
    return CORE_OK;
}

void pack_spheres_free(pack_spheres *s)
{
    core_free(s->x);
    core_free(s->y);
    core_free(s->z);
    core_free(s->r);
    core_free(s->fraction);
    memset(s, 0, sizeof *s);
}
