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
/* The same rule with another base: b^((P_t + P_t/1e4 - P) / P_t), the
 * exponent clamped to [-1, 1] (pack_mfba halves log b at every overshoot). */
double pack_mfba_growrate_base(double pressure, double target, double log_base);

/* ---- DEM-driven packings: pouring (PA) and MFBA growth ------------------------ */

#include "dem.h"

/* What a long protocol reports while it runs (all members optional). */
typedef struct pack_monitor {
    void *ctx;
    int (*should_stop)(void *ctx);                 /* non-zero: stop with CORE_EINTR */
    void (*progress)(void *ctx, double fraction);  /* in [0, 1] */
    /* A time series sample: name is "plate_force", "plate_z", "kinetic",
     * "pressure", "solid_fraction" ... */
    void (*series)(void *ctx, const char *name, double t, double value);
    /* Particle frames while the protocol runs: frame(ctx, w) every
     * frame_every seconds of simulated time, rounded to whole steps (0 or
     * no frame: none), from the engine's observer.  Non-zero stops the
     * run with CORE_EINTR. */
    double frame_every;
    int (*frame)(void *ctx, const dem_world *w);
} pack_monitor;
#define PACK_MONITOR_INIT {NULL, NULL, NULL, NULL, 0.0, NULL}

/* The particles of a PSD for a total mass: per fraction, radii drawn
 * uniformly in [d_min/2, d_max/2] (stream `stream` of seed, sub-stream per
 * fraction) until the fraction's mass is reached to within half a particle.
 * radius_scale multiplies every radius (MFBA inserts shrunk particles).
 * Output arrays are allocated (core_free them). */
int pack_psd_particles(const psd *p, double total_mass_kg, uint64_t seed, uint64_t stream,
                       double **radii, int **fraction, size_t *n, core_error *err);

typedef struct pack_pour_options {
    dem_material material;      /* particles and walls (density: the PSD's) */
    double container_diameter;  /* m, vertical cylinder on a floor at z = 0 */
    double insertion_fraction;  /* solid fraction of the inserted cloud (0.3) */
    double settle_speed;        /* settled when v_eq = sqrt(2 KE / M) < this, m/s (1e-3) */
    double settle_tmin;         /* s, not before (0.3) */
    uint64_t settle_every;      /* steps between checks (1000) */
    double max_time;            /* s of simulated time allowed per phase (30) */
    double compaction_stress;   /* Pa on a disc plate after the pour; 0 = none */
    double plate_speed;         /* m/s, the plate's fastest approach (0.1) */
    double stress_tolerance;    /* compaction done when |sigma - target| < tol * target (0.05) */
    double dt_fraction;         /* dt / Rayleigh time of the smallest particle (0.2) */
    double overlap_limit;       /* the engine stops when an overlap exceeds this fraction of the
                                   smaller radius (0.4): soft materials need stiffer E or more */
    int layers;                 /* horizontal layers for the porosity COV (4) */
    double annp_gap;            /* m: neighbours of the ANNP have a surface gap below this
                                   (0.002, the neighbour skin of the thesis's LIGGGHTS runs) */
    uint64_t seed, stream;
    int threads;
    pack_monitor monitor;
    double dt;                  /* s: a fixed time step instead of dt_fraction (0: use dt_fraction);
                                   refused above the engine's safe limit */
    int unload;                 /* after compaction, lift the plate (servo target 0) and let the
                                   bed settle: the results are those of the unloaded bed */
    int no_rotation;            /* the engine's no_rotation: spheres only translate */
} pack_pour_options;
#define PACK_POUR_OPTIONS_INIT                                                                     \
    {DEM_MATERIAL_INIT, 0.1, 0.3, 1e-3, 0.3, 1000, 30.0, 0.0, 0.1, 0.05, 0.2, 0.4, 4, 0.002, 1, 0, \
     0, PACK_MONITOR_INIT, 0.0, 0, 0}

#define PACK_MAX_LAYERS 32

typedef struct pack_pour_result {
    size_t n;
    size_t count[PSD_MAX_FRACTIONS];      /* particles per fraction */
    double mass_kg;
    double bed_height_poured;             /* m, after settling */
    double porosity_poured;
    double bed_height;                    /* m, after compaction (= poured without) */
    double porosity;                      /* 1 - V_s / (pi R^2 H) */
    int layers;
    double layer_porosity[PACK_MAX_LAYERS];
    double layer_porosity_cov;            /* %, sample sd / mean */
    double annp;                          /* mean neighbours per particle */
    double annp_fraction[PSD_MAX_FRACTIONS];
    double coordination;                  /* mean contacts per particle */
    double coordination_fraction[PSD_MAX_FRACTIONS];
    double plate_stress;                  /* Pa at the end of compaction (0 without) */
    double bed_height_loaded;             /* m, under the plate before unloading (0 without) */
    double porosity_loaded;
    uint64_t steps;
    double sim_time;                      /* s */
    double dt, t_rayleigh;                /* s */
    double particle_steps;                /* sum over phases of n x steps */
    pack_spheres final;                   /* positions at the end (m) */
} pack_pour_result;

void pack_pour_result_free(pack_pour_result *r);
/* Pour the PSD's particles for total_mass_kg into the cylinder, settle, and
 * compact when compaction_stress > 0.  Bed height is dem_world_bed_height
 * with cells of side D_max (dem-benchmarks.md). */
int pack_pour(const psd *p, double total_mass_kg, const pack_pour_options *opt,
              pack_pour_result *res, core_error *err);

/* The sequential fill test (thesis 3.2, 4.3): for k = 1..steps, a pour of
 * F1..Fk with each fraction's mass in the full sample, compacted alike. */
typedef struct pack_sft_step {
    size_t k;                 /* F1..Fk */
    double mass_kg;
    size_t n;
    double height;            /* m */
    double relative_height;   /* h_k / h_max */
    double porosity;
    double annp;
    double coordination;
    double layer_porosity_cov;
    uint64_t steps;
    double particle_steps;
} pack_sft_step;

typedef struct pack_sft_result {
    size_t nsteps;
    pack_sft_step step[PSD_MAX_FRACTIONS];
    size_t separation_plateau;  /* skeleton F1..Fk by the height plateau (0: none) */
    size_t separation_annp;     /* skeleton F1..Fk by the ANNP jump (0: none) */
    double plateau_tol;
} pack_sft_result;

/* Run the SFT for steps 1..nsteps (nsteps <= p->n) with the pour options;
 * step k uses stream substream(opt->stream, k).  on_step, when not NULL, is
 * called after each step with its pour result (to save frames/images). */
typedef int (*pack_sft_step_fn)(void *ctx, const pack_sft_step *step, const pack_pour_result *pour);
int pack_sft(const psd *p, double total_mass_kg, size_t nsteps, const pack_pour_options *opt,
             double plateau_tol, pack_sft_step_fn on_step, void *ctx, pack_sft_result *res,
             core_error *err);

typedef struct pack_mfba_options {
    dem_material material;
    double box_side;            /* m, periodic cube */
    double insertion_fraction;  /* solid fraction of the random sequential addition (0.35) */
    double target_fraction;     /* the solid fraction the particle count is made for (0.65) */
    double target_pressure;     /* Pa, grow until the mean stress is this */
    double pressure_tolerance;  /* growth ends when |P - P_t| <= tol P_t (0.05) */
    uint64_t grow_every;        /* steps between growth cycles (1000, as appendix B.2) */
    int max_grows;              /* failsafe (2000) */
    double settle_speed;        /* relaxation ends when v_eq < this, m/s (1e-3) */
    double relax_time;          /* s of relaxation at most (5) */
    double dt_fraction;
    uint64_t seed, stream;
    int threads;
    pack_monitor monitor;
} pack_mfba_options;
#define PACK_MFBA_OPTIONS_INIT                                                                     \
    {DEM_MATERIAL_INIT, 0.08, 0.35, 0.65, 1000.0, 0.05, 1000, 2000, 1e-3, 5.0, 0.2, 1, 0, 0,      \
     PACK_MONITOR_INIT}

typedef struct pack_mfba_result {
    size_t n;
    size_t count[PSD_MAX_FRACTIONS];
    int grows;
    double pressure;            /* Pa after relaxation */
    double pressure_grown;      /* Pa when growth stopped */
    double radius_factor;       /* final radii / the PSD's radii */
    pack_porosity porosity;     /* apparent and overlap-corrected */
    double coordination;
    double annp;
    uint64_t steps;
    double particle_steps;
    pack_spheres final;
} pack_mfba_result;

void pack_mfba_result_free(pack_mfba_result *r);
int pack_mfba(const psd *p, const pack_mfba_options *opt, pack_mfba_result *res,
              core_error *err);

/* ---- layered sample preparations (the suffusion tests, thesis 6.4, Table 6.3) ---- */

/* How a sample is built in the cylinder (Table 6.3, Fig. 6.14):
 *  AT_ONCE     the whole sample poured in one go and compacted (ST-B1);
 *  LAYERS      n layers of the full PSD, each of 1/n of the mass, each
 *              poured onto the previous one and compacted (ST-A1..A3);
 *  SUBLAYERS   as LAYERS, each layer poured as `sublayers` pours (2 for
 *              ST-C1: "divided in 2 sublayers", 8 placements in all),
 *              compacted once per layer;
 *  DESCENDING  in each layer the fractions are placed one after the other,
 *              coarsest first, so that the sizes descend from the bottom of
 *              the layer to its top (ST-D1, Fig. 6.14-a; the thesis's
 *              images of ST-D1 show "fines on the top of each layer",
 *              Figs. 6.17/6.18); with descending_whole the whole sample is
 *              one such sequence, every fraction's full mass at once, one
 *              band per fraction ("each of layers represents one fraction",
 *              6.4.1, Fig. 6.9; our reading of ST-D2, Fig. 6.14-b).
 * Between placements the plate (if any) is lifted off: the particles are
 * carried at rest into a new world (no plate, no contact history) and the
 * next placement is inserted above the bed, between its top and the height
 * that holds the new particles at the insertion solid fraction. */
typedef enum pack_prep_kind {
    PACK_PREP_AT_ONCE = 0,
    PACK_PREP_LAYERS,
    PACK_PREP_SUBLAYERS,
    PACK_PREP_DESCENDING
} pack_prep_kind;

/* Name <-> kind: "at_once", "layers", "sublayers", "descending". */
int pack_prep_from_name(const char *name, pack_prep_kind *kind);
const char *pack_prep_name(pack_prep_kind kind);

typedef struct pack_layered_options {
    pack_pour_options pour;     /* container, material, engine, compaction after each layer,
                                   seed; pour.layers is not used */
    pack_prep_kind preparation;
    int layers;                 /* the sample's layers n, 1..PACK_MAX_LAYERS (Table 6.4: 4) */
    int sublayers;              /* pours per layer for SUBLAYERS (2) */
    int descending_whole;       /* DESCENDING: the whole sample as one sequence (ST-D2) */
} pack_layered_options;
#define PACK_LAYERED_OPTIONS_INIT {PACK_POUR_OPTIONS_INIT, PACK_PREP_LAYERS, 4, 2, 0}

typedef struct pack_layered_layer {
    size_t n;            /* particles of this layer */
    double mass_kg;
    double z_top;        /* m, in the final sample: the bed height of layers 1..k
                            (mean over D_max cells of the highest z + r); for a sample
                            placed in one go (AT_ONCE, descending_whole) k H / n */
    double z_top_placed; /* m, the bed height right after the layer was placed */
    double porosity;     /* of the slab z_top(k-1)..z_top(k) in the final sample */
    double z_min;        /* m, the lowest particle centre of this layer (final) */
} pack_layered_layer;

typedef struct pack_layered_result {
    pack_pour_result pour;   /* the final sample as pack_pour reports one; pour.layers and
                                layer_porosity are the n equal slabs of H / n */
    int layers;
    pack_layered_layer layer[PACK_MAX_LAYERS];
    int *layer_of;           /* per sphere of pour.final: its layer 0..n-1 (core_free'd by
                                pack_layered_result_free) */
    size_t placements;       /* pours made */
    size_t compactions;
} pack_layered_result;

void pack_layered_result_free(pack_layered_result *r);
/* Build the sample of the PSD for total_mass_kg by the preparation; every
 * layer's fractions have their share of the layer's mass (drawn as
 * pack_psd_particles with the layer's own sub-stream).  Deterministic for a
 * seed. */
int pack_layered(const psd *p, double total_mass_kg, const pack_layered_options *opt,
                 pack_layered_result *res, core_error *err);

#endif /* SUFFSIM_PACK_H */
