/*
 * rtri.cc - the regular (weighted Delaunay) triangulation of a sphere
 * packing, with CGAL's Regular_triangulation_3 (the triangulation Yade's
 * flow engine builds on): the one C++ unit of suffsim, behind the C function
 * an_rtri_build (an_internal.h).  A weighted point is a sphere's centre with
 * weight r^2, so the triangulation is the dual of the Laguerre (radical)
 * tessellation of laguerre.c: four spheres span a tetrahedron when their
 * Laguerre cells share a vertex.
 *
 * The kernel is CGAL's Epick: exact predicates (the orientation and power
 * tests are decided exactly, with symbolic perturbation for degenerate
 * inputs such as lattices, so the triangulation is always valid), inexact
 * constructions (none are used here: the pores and constrictions are
 * computed in C from the sphere indices).
 *
 * Only finite tetrahedra are returned, each as its four sphere indices in
 * ascending order; csd.c sorts them, so the result does not depend on the
 * order in which CGAL stores its cells.  A sphere whose weighted point is
 * hidden (its Laguerre cell is empty: it lies inside the power cells of
 * others, possible only where spheres overlap) belongs to no tetrahedron and
 * is counted.
 */
#include "an_rtri.h"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Regular_triangulation_3.h>
#include <CGAL/Regular_triangulation_cell_base_3.h>
#include <CGAL/Regular_triangulation_vertex_base_3.h>
#include <CGAL/Triangulation_vertex_base_with_info_3.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <new>
#include <utility>
#include <vector>

namespace
{

using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using Vb0 = CGAL::Regular_triangulation_vertex_base_3<K>;
using Vb = CGAL::Triangulation_vertex_base_with_info_3<uint32_t, K, Vb0>;
using Cb = CGAL::Regular_triangulation_cell_base_3<K>;
using Tds = CGAL::Triangulation_data_structure_3<Vb, Cb>;
using Rt = CGAL::Regular_triangulation_3<K, Tds>;
using Wp = K::Weighted_point_3;

int build(size_t n, const double *x, const double *y, const double *z, const double *r,
          uint32_t **tets, size_t *ntets, size_t *nhidden)
{
    std::vector<std::pair<Wp, uint32_t>> pts;
    pts.reserve(n);
    for (size_t i = 0; i < n; i++)
        pts.emplace_back(Wp(K::Point_3(x[i], y[i], z[i]), r[i] * r[i]), static_cast<uint32_t>(i));
    Rt rt(pts.begin(), pts.end());
    *nhidden = n - rt.number_of_vertices();
    size_t nc = rt.number_of_finite_cells();
    auto *out = static_cast<uint32_t *>(std::malloc((nc ? nc : 1) * 4 * sizeof(uint32_t)));
    if (!out)
        return AN_RTRI_ENOMEM;
    size_t k = 0;
    for (auto c = rt.finite_cells_begin(); c != rt.finite_cells_end(); ++c) {
        uint32_t *t = out + 4 * k++;
        for (int v = 0; v < 4; v++)
            t[v] = c->vertex(v)->info();
        std::sort(t, t + 4);
    }
    *tets = out;
    *ntets = k;
    return 0;
}

} // namespace

extern "C" int an_rtri_build(size_t n, const double *x, const double *y, const double *z,
                             const double *r, uint32_t **tets, size_t *ntets, size_t *nhidden,
                             char *msg, size_t msglen)
{
    *tets = nullptr;
    *ntets = 0;
    *nhidden = 0;
    try {
        int rc = build(n, x, y, z, r, tets, ntets, nhidden);
        if (rc == AN_RTRI_ENOMEM)
            std::snprintf(msg, msglen, "out of memory for the tetrahedra");
        return rc;
    } catch (const std::bad_alloc &) {
        std::snprintf(msg, msglen, "out of memory in the regular triangulation");
        return AN_RTRI_ENOMEM;
    } catch (const std::exception &e) {
        std::snprintf(msg, msglen, "CGAL's regular triangulation failed: %s", e.what());
        return AN_RTRI_EFAIL;
    } catch (...) {
        std::snprintf(msg, msglen, "CGAL's regular triangulation failed");
        return AN_RTRI_EFAIL;
    }
}
