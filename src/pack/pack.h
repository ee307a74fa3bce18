/*
 * pack.h - packing algorithms and test protocols (thesis chapters 3, 4, 6):
 * lattices, overlap-corrected porosity, the sequential fill test's mixtures
 * and its separation-point rules, the REV rule of eqs. 4.3/4.4 and the MFBA
 * growth rule of appendix B.2.
 *
 * Units at this interface: SI (m, kg, Pa) unless a name says otherwise
 * (_mm, _kg).
 */
#ifndef SUFFSIM_PACK_H
#define SUFFSIM_PACK_H

#include "core.h"
#include "psd.h"

#include <stddef.h>

/* A set of spheres in a box (positions and radii in m).  For periodic
 * packings box_lo/box_hi are the period; otherwise the bounding region. */
typedef struct pack_spheres {
    size_t n;
    double *x, *y, *z, *r;
    int *fraction;         /* fraction index (0 = F1), or NULL */
    double box_lo[3], box_hi[3];
    int periodic[3];
    size_t cap;            /* allocated length of the arrays */
} pack_spheres;

void pack_spheres_init(pack_spheres *s);
/* Make room for at least n spheres (never shrinks). */
int pack_spheres_reserve(pack_spheres *s, size_t n);
int pack_spheres_push(pack_spheres *s, double x, double y, double z, double r, int fraction);
void pack_spheres_free(pack_spheres *s);

/* ---- lattices ------------------------------------------------------------ */

typedef enum pack_lattice_kind {
    PACK_LATTICE_SC = 0,   /* simple cubic, 1 sphere per cell, touching: a = 2r */
    PACK_LATTICE_BCC,      /* body-centred cubic, 2 per cell, a = 4r/sqrt(3) */
    PACK_LATTICE_FCC       /* face-centred cubic, 4 per cell, a = 2 sqrt(2) r */
} pack_lattice_kind;

/* Name <-> kind: "sc", "bcc", "fcc" (the thesis's lattice packing of
 * section 5.5 is the simple cubic one of equal spheres). */
int pack_lattice_from_name(const char *name, pack_lattice_kind *kind);
const char *pack_lattice_name(pack_lattice_kind kind);
/* Exact solid fraction of the infinite lattice of touching spheres:
 * SC pi/6, BCC pi sqrt(3)/8, FCC pi/(3 sqrt(2)). */
double pack_lattice_solid_fraction(pack_lattice_kind kind);
/* nx x ny x nz unit cells of touching spheres of radius r, periodic box of
 * exactly those cells (so the porosity of the box is the lattice's). */
int pack_lattice_generate(pack_lattice_kind kind, double r, int nx, int ny, int nz,
                          pack_spheres *out, core_error *err);

/* ---- porosity -------------------------------------------------------------- */

/* Volume of the lens in which two spheres of radii r1, r2 at centre distance
 * d overlap (0 when apart; the smaller sphere when one contains the other). */
double pack_lens_volume(double r1, double r2, double d);
/* Porosity of the spheres in the box: apparent (1 - sum V_i / V_box) and
 * corrected for pair overlaps (sum V_i minus every pairwise lens; triple
 * overlaps, negligible at DEM overlaps, are not added back).  Periodic
 * images are taken into account on periodic axes.  Spheres are clipped to
 * nothing: the box is assumed to contain them (or to be periodic). */
typedef struct pack_porosity {
    double apparent;
    double corrected;
    double overlap_volume;   /* m^3, sum of pairwise lens volumes */
    size_t overlapping_pairs;
} pack_porosity;
int pack_porosity_compute(const pack_spheres *s, pack_porosity *out, core_error *err);

/* Every pair (i < j in no particular order) whose surfaces are closer than
 * gap (d < r_i + r_j + gap, minimum image on periodic axes): fn(ctx, i, j, d).
 * A multilevel grid keeps the cost per sphere independent of the size
 * ratio. */
typedef void (*pack_pair_fn)(void *ctx, size_t i, size_t j, double d);
int pack_pairs(const pack_spheres *s, double gap, pack_pair_fn fn, void *ctx, core_error *err);
/* Per sphere: contacts (overlapping neighbours) and neighbours with a
 * surface gap below gap (the thesis's ANNP counts the latter). Either array
 * may be NULL. */
int pack_neighbours(const pack_spheres *s, double gap, int *contacts, int *neighbours,
                    core_error *err);

/* ---- the sequential fill test (thesis 3.2-3.5, 4.3, appendix B.1) ---------- */

/* The SFT's cumulative mixtures: step k (1-based) holds F1..Fk with the mass
 * each fraction has in the full sample of mass M (appendix B.1: the F1 mass
 * 3.472 kg is the same in every step and frakmass_k = sum_i<=k m_i). */
int pack_sft_step_masses(const psd *p, double total_mass_kg, size_t k, double *mass_kg,
                         double *step_total_kg, core_error *err);

/* Separation point from the height curve h_1..h_n: the skeleton is F1..Fk
 * with k the first step whose height reaches (1 - tol) h_max (thesis 4.3.3:
 * the fill fractions F5, F6 "represent only two percent of the maximum
 * height", so tol = 0.02).  Returns k (1-based), 0 if n == 0. */
size_t pack_sft_separation_plateau(const double *h, size_t n, double tol);
/* Separation point from the ANNP curve: the skeleton is F1..Fk where adding
 * F(k+1) gives the largest rise of ANNP (thesis Fig. 4.12: the jump at F5
 * gives F1..F4).  Returns k (1-based), 0 when no step rises. */
size_t pack_sft_separation_annp(const double *annp, size_t n);

/* The REV rule of thesis eqs. 4.3 and 4.4 for the investigated PSDs:
 * M > 3.2 kg, M > 1.01 (D_cyl/D_max) - 1.66 kg and D_cyl/D_max >= 5. */
typedef struct pack_rev_rule {
    double mass_limit_kg;   /* max(3.2, 1.01 ratio - 1.66) */
    int mass_ok;
    int diameter_ok;
    int satisfied;
} pack_rev_rule;
void pack_rev_rule_eval(double mass_kg, double d_cyl_over_dmax, pack_rev_rule *out);

/* MFBA growth factor of appendix B.2: radii are multiplied by
 * 1.01^((P_t + P_t/1e4 - P) / P_t) per growth cycle (P the current pressure,
 * P_t the target): 1 % per cycle from rest, slowing as P nears P_t and
 * shrinking once P overshoots. */
double pack_mfba_growrate(double pressure, double target);

#endif /* SUFFSIM_PACK_H */
