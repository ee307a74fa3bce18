/*
 * lattice.c - regular packings of equal touching spheres, generated
 * directly (no DEM), for C_H reference studies (thesis section 5.5).
 */
#include "pack.h"

#include <math.h>
#include <string.h>

static const struct {
    const char *name;
    pack_lattice_kind kind;
    int per_cell;
} kLattices[] = {
    {"sc", PACK_LATTICE_SC, 1},
    {"bcc", PACK_LATTICE_BCC, 2},
    {"fcc", PACK_LATTICE_FCC, 4},
};

int pack_lattice_from_name(const char *name, pack_lattice_kind *kind)
{
    for (size_t i = 0; i < sizeof kLattices / sizeof *kLattices; i++)
        if (strcmp(kLattices[i].name, name) == 0) {
            *kind = kLattices[i].kind;
            return CORE_OK;
        }
    return CORE_EINVAL;
}

const char *pack_lattice_name(pack_lattice_kind kind)
{
    return kLattices[kind].name;
}

double pack_lattice_solid_fraction(pack_lattice_kind kind)
{
    switch (kind) {
    case PACK_LATTICE_SC:
        return M_PI / 6.0;
    case PACK_LATTICE_BCC:
        return M_PI * sqrt(3.0) / 8.0;
    case PACK_LATTICE_FCC:
        return M_PI / (3.0 * sqrt(2.0));
    }
    return NAN;
}

/* Cell edge for touching spheres of radius r. */
static double cell_edge(pack_lattice_kind kind, double r)
{
    switch (kind) {
    case PACK_LATTICE_SC:
        return 2.0 * r;
    case PACK_LATTICE_BCC:
        return 4.0 * r / sqrt(3.0); /* touch along the body diagonal */
    case PACK_LATTICE_FCC:
        return 2.0 * sqrt(2.0) * r; /* touch along the face diagonal */
    }
    return NAN;
}

int pack_lattice_generate(pack_lattice_kind kind, double r, int nx, int ny, int nz,
                          pack_spheres *out, core_error *err)
{
    static const double basis[3][4][3] = {
        {{0.5, 0.5, 0.5}},
        {{0.25, 0.25, 0.25}, {0.75, 0.75, 0.75}},
        {{0.25, 0.25, 0.25}, {0.75, 0.75, 0.25}, {0.75, 0.25, 0.75}, {0.25, 0.75, 0.75}},
    };
    if (!(r > 0) || nx < 1 || ny < 1 || nz < 1)
        return core_error_set(err, CORE_EINVAL,
                              "a lattice needs a positive radius and at least one cell per axis");
    double a = cell_edge(kind, r);
    int per = kLattices[kind].per_cell;
    size_t n = (size_t)nx * (size_t)ny * (size_t)nz * (size_t)per;
    if (n > 50000000u)
        return core_error_set(err, CORE_ERANGE, "%zu spheres is more than a lattice may hold", n);
    if (pack_spheres_reserve(out, out->n + n))
        return core_error_set(err, CORE_ENOMEM, "out of memory for %zu spheres", n);
    for (int k = 0; k < nz; k++)
        for (int j = 0; j < ny; j++)
            for (int i = 0; i < nx; i++)
                for (int b = 0; b < per; b++)
                    pack_spheres_push(out, (i + basis[kind][b][0]) * a, (j + basis[kind][b][1]) * a,
                                      (k + basis[kind][b][2]) * a, r, 0);
    out->box_lo[0] = out->box_lo[1] = out->box_lo[2] = 0.0;
    out->box_hi[0] = nx * a;
    out->box_hi[1] = ny * a;
    out->box_hi[2] = nz * a;
    out->periodic[0] = out->periodic[1] = out->periodic[2] = 1;
    return CORE_OK;
}
