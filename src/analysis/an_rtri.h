/*
 * an_rtri.h - private to src/analysis: the regular triangulation of rtri.cc
 * (CGAL), the one C++ unit, behind a C function.  Plain C and C++ both read
 * this header, so it includes nothing of the project's.
 */
#ifndef SUFFSIM_AN_RTRI_H
#define SUFFSIM_AN_RTRI_H

#include <stddef.h>
#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

enum { AN_RTRI_ENOMEM = 1, AN_RTRI_EFAIL = 2 };

/* The finite tetrahedra of the regular triangulation of the n spheres
 * (centres x, y, z, radii r, weights r^2): *tets (malloc'd, free() it) holds
 * 4 * *ntets sphere indices, ascending within each tetrahedron, in CGAL's
 * order; *nhidden counts the spheres in no tetrahedron.  Returns 0, or
 * AN_RTRI_ENOMEM / AN_RTRI_EFAIL with a message in msg (nothing allocated). */
int an_rtri_build(size_t n, const double *x, const double *y, const double *z, const double *r,
                  uint32_t **tets, size_t *ntets, size_t *nhidden, char *msg, size_t msglen);

#ifdef __cplusplus
}
#endif

#endif
