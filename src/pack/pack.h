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
    int *fraction; /* fraction index (0 = F1), or NULL */
    double box_lo[3], box_hi[3];
    int periodic[3];
    size_t cap; /* allocated length of the arrays */
} pack_spheres;

void pack_spheres_init(pack_spheres *s);
/* Make room for at least n spheres (never shrinks). */
int pack_spheres_reserve(pack_spheres *s, size_t n);
int pack_spheres_push(pack_spheres *s, double x, double y, double z, double r, int fraction);
void pack_spheres_free(pack_spheres *s);

/* ---- lattices ------------------------------------------------------------ */

typedef enum pack_lattice_kind {
    PACK_LATTICE_SC = 0, /* simple cubic, 1 sphere per cell, touching: a = 2r */
    PACK_LATTICE_BCC,    /* body-centred cubic, 2 per cell, a = 4r/sqrt(3) */
    PACK_LATTICE_FCC     /* face-centred cubic, 4 per cell, a = 2 sqrt(2) r */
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
    double overlap_volume; /* m^3, sum of pairwise lens volumes */
    size_t overlapping_pairs;
} pack_porosity;
int pack_porosity_compute(const pack_spheres *s, pack_porosity *out, core_error *err);
/* Volume of the spheres inside the cylinder of radius rc about the vertical
 * axis through (cx, cy), between zlo and zhi (each sphere cut exactly by the
 * planes, by quadrature against the cylinder: relative error ~1e-9 a
 * sphere); overlaps are counted twice, as the porosity of pour results
 * counts them.  The porosity of the core, r < R - D_max, against that of the
 * ring along the wall measures the wall effect apart (issue 14). */
double pack_cylinder_solid_volume(const pack_spheres *s, double cx, double cy, double rc,
                                  double zlo, double zhi);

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

/* The thesis's "ANNP > 6" reading (4.3.3: "by ANNP higher than 6 in a SFT
 * process all coarser fractions belong to the soil skeleton"): the
 * skeleton is F1..Fk with k + 1 the first step whose ANNP exceeds 6.
 * Returns k, 0 when no step (or already the first) exceeds 6. */
size_t pack_sft_separation_annp6(const double *annp, size_t n);
/* Is the plateau step k of a run of n steps told?  Only when a later step
 * confirms it (k < n); k == n, or 0, is undetermined. */
int pack_sft_plateau_determined(size_t k, size_t n);

/* The plateau rule over the seeds of a cell: the lift of step k is
 * (h_k - h_k-1) / h_max (h_max over every step of that seed's run); step
 * k + 1 is the first fill step when the one-sided upper confidence bound of
 * its mean lift over the seeds, mean + t_conf(n-1) sd / sqrt(n), is below
 * tol; the skeleton is then F1..Fk.  h is nseeds x nsteps, row by seed. */
typedef struct pack_sft_seed_rule {
    size_t nseeds, nsteps;
    size_t skeleton;                     /* F1..Fk; 0: undetermined (no step is told fill) */
    double lift_mean[PSD_MAX_FRACTIONS]; /* [k]: the lift of step k + 1 over step k */
    double lift_sd[PSD_MAX_FRACTIONS];
    double lift_upper[PSD_MAX_FRACTIONS];
} pack_sft_seed_rule;
int pack_sft_separation_seeds(const double *h, size_t nseeds, size_t nsteps, double tol,
                              double conf, pack_sft_seed_rule *out, core_error *err);

/* The REV rule of thesis eqs. 4.3 and 4.4 for the investigated PSDs:
 * M > 3.2 kg, M > 1.01 (D_cyl/D_max) - 1.66 kg and D_cyl/D_max >= 5. */
typedef struct pack_rev_rule {
    double mass_limit_kg; /* max(3.2, 1.01 ratio - 1.66) */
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

typedef struct pack_cursor pack_cursor; /* a resumable protocol's state (resume.c) */

/* How far a resumable protocol (a pour, an SFT) has got, for people: given
 * to pack_monitor.report at every safe point (every settle_every steps) and
 * when a phase ends.  Reporting only: nothing a run computes depends on it. */
typedef struct pack_progress {
    /* of the whole protocol in [0, 1], never smaller than the one before: a
     * pour's phases (insert by grains placed, settle, compact, unload) in
     * fixed shares; an SFT's steps weighted by their particle counts */
    double fraction;
    /* "insert 120 of 683 grains", "pour", "settle", "compact", "unload";
     * an SFT's prefixed "step 2 of 3: " */
    const char *phase;
    double time;                /* simulated time of the world now (an SFT step's own), s */
    double particle_steps;      /* done so far: steps x particles, an SFT's steps summed */
    size_t sft_step, sft_steps; /* 1-based step and the count; 0, 0 outside an SFT */
} pack_progress;

/* What a long protocol reports while it runs (all members optional). */
typedef struct pack_monitor {
    void *ctx;
    int (*should_stop)(void *ctx); /* non-zero: stop with CORE_EINTR */
    /* in [0, 1]; the resumable protocols call it (with report's fraction)
     * only when report is NULL */
    void (*progress)(void *ctx, double fraction);
    void (*report)(void *ctx, const pack_progress *p);
    /* A time series sample: name is "plate_force", "plate_z", "kinetic",
     * "pressure", "solid_fraction" ... */
    void (*series)(void *ctx, const char *name, double t, double value);
    /* Particle frames while the protocol runs: frame(ctx, w) every
     * frame_every seconds of simulated time, rounded to whole steps (0 or
     * no frame: none), from the engine's observer.  Non-zero stops the
     * run with CORE_EINTR. */
    double frame_every;
    int (*frame)(void *ctx, const dem_world *w);
    /* Checkpoints (pa and sft): at every safe point (between blocks of
     * steps) checkpoint_due is asked; when it says yes, checkpoint gets the
     * protocol's state, len bytes that resume_from (of a later run's
     * options) takes to go on from there bit for bit, and `where`, a line
     * saying how far it got.  A stop request (should_stop) takes one too
     * before the protocol returns CORE_EINTR.  A non-zero return of
     * checkpoint fails the run. */
    int (*checkpoint_due)(void *ctx);
    int (*checkpoint)(void *ctx, const void *state, size_t len, const char *where);
    const void *resume_from;
    size_t resume_len;
} pack_monitor;
#define PACK_MONITOR_INIT                                                                          \
    {                                                                                              \
        .ctx = NULL, .should_stop = NULL, .progress = NULL, .report = NULL, .series = NULL,        \
        .frame_every = 0.0, .frame = NULL, .checkpoint_due = NULL, .checkpoint = NULL,             \
        .resume_from = NULL, .resume_len = 0                                                       \
    }

/* The particles of a PSD for a total mass: per fraction, radii drawn
 * uniformly in [d_min/2, d_max/2] (stream `stream` of seed, sub-stream per
 * fraction) until the fraction's mass is reached to within half a particle.
 * radius_scale multiplies every radius (MFBA inserts shrunk particles).
 * Output arrays are allocated (core_free them). */
int pack_psd_particles(const psd *p, double total_mass_kg, uint64_t seed, uint64_t stream,
                       double **radii, int **fraction, size_t *n, core_error *err);

/* How the grains reach the container (the job file's `deposition` block;
 * each method is one file, deposit_<name>.c, and one line of deposit.c's
 * registry; docs/packing.md gives their sources):
 *   cloud       every grain at once, at random without overlap, largest first, in
 *               the cylinder up to the height that holds them at insertion_fraction
 *               (LIGGGHTS insert/pack, the thesis's fallback "because problems
 *               occurred by pouring the finer fractions", appendix B.1);
 *   stream      LIGGGHTS pour/dev as the GSD2 script ran it: an insertion region of
 *               region_height at region_bottom, a batch of rate x dt_batch kg every
 *               time the last batch has fallen through it, start speed `velocity`
 *               downwards, the grains in random order;
 *   tube        the KGV-1 Semar scripts: the grains inside a coaxial tube of
 *               tube_radius standing on the bed, settled, then the tube lifted at
 *               lift_speed until it clears them;
 *   pluviation  a rain at `rate` from drop_height above the current bed surface,
 *               released at `velocity`: low impact speeds;
 *   layers      `layers` batches, each with 1/layers of every fraction's mass,
 *               each placed by layer_method and settled on the one before (the
 *               SRT/ALS preparations of thesis 3.3), compacted after every batch
 *               when compact_layers. */
typedef struct pack_deposition {
    const char *method; /* registry name; NULL = "cloud" */
    struct {
        double rate;          /* kg/s */
        double velocity;      /* start speed downwards, m/s */
        double region_height; /* m */
        double region_bottom; /* m above the floor; 0: a D_max above the bed the sample
                                 would make at porosity 0.45 */
        double fill;          /* solid fraction a batch may fill of the region at most */
    } stream;
    struct {
        double radius;     /* m */
        double lift_speed; /* m/s */
    } tube;
    struct {
        double rate;        /* kg/s */
        double velocity;    /* release speed downwards, m/s */
        double drop_height; /* m above the bed surface */
        double fill;        /* solid fraction a batch may fill of its slab at most */
    } pluviation;
    struct {
        int count;          /* batches */
        const char *method; /* how each batch is placed (not "layers") */
        int compact;        /* compact every batch (the last always is) */
    } layers;
} pack_deposition;
#define PACK_DEPOSITION_INIT                                                                       \
    {                                                                                              \
        .method = "cloud",                                                                         \
        .stream = {.rate = 4.2,                                                                    \
                   .velocity = 1.1,                                                                \
                   .region_height = 0.09,                                                          \
                   .region_bottom = 0.0,                                                           \
                   .fill = 0.6},                                                                   \
        .tube = {.radius = 0.034, .lift_speed = 0.1},                                              \
        .pluviation = {.rate = 1.0, .velocity = 0.0, .drop_height = 0.05, .fill = 0.3},            \
        .layers = {                                                                                \
            .count = 4,                                                                            \
            .method = "cloud",                                                                     \
            .compact = 0                                                                           \
        }                                                                                          \
    }

/* Names of the deposition methods, NULL-terminated (the registry's order),
 * and their one-line summaries. */
const char *const *pack_deposition_methods(void);
const char *pack_deposition_summary(const char *method);

/* How the bed is compacted (the job file's `compaction` block):
 *   stress        a disc plate servo-held at `stress` Pa (placed on the highest grain),
 *                 until within tolerance and settled (LIGGGHTS
 *                 mesh/surface/stress/servo without its integral term);
 *   displacement  a disc plate from `start` m above the highest grain driven down
 *                 `distance` m at `speed` m/s and then held, the bed settled under
 *                 it (the KGV-1 Semar scripts' move/mesh linear, appendix B.1). */
typedef struct pack_compaction {
    const char *method; /* "stress" (default) or "displacement"; NULL = "stress" */
    double stress;      /* Pa on the plate (as applied: the job's stiffness rule has
                           been applied); stress method: 0 = no compaction */
    double plate_speed; /* stress: the plate's fastest approach, m/s */
    double tolerance;   /* stress: done when |sigma - target| < tol target */
    int unload;         /* lift the plate off afterwards and let the bed settle */
    double start;       /* displacement: m above the highest grain */
    double distance;    /* displacement: m; 0 = no compaction */
    double speed;       /* displacement: m/s */
} pack_compaction;
#define PACK_COMPACTION_INIT                                                                       \
    {                                                                                              \
        .method = "stress", .stress = 0.0, .plate_speed = 0.1, .tolerance = 0.05, .unload = 0,     \
        .start = 0.0, .distance = 0.0, .speed = 0.01                                               \
    }
/* Non-zero when the options compact at all. */
int pack_compaction_active(const pack_compaction *c);

typedef struct pack_pour_options {
    dem_material material;     /* particles and walls (density: the PSD's); the walls get
                                  the same material without cohesion */
    double container_diameter; /* m, vertical cylinder on a floor at z = 0 */
    double insertion_fraction; /* solid fraction of an inserted cloud (cloud, tube) (0.3) */
    double settle_speed;       /* settled when v_eq = sqrt(2 KE / M) < this, m/s (1e-3) */
    double settle_tmin;        /* s, not before (0.3) */
    double settle_exclude;     /* v_eq leaves out the most energetic grains holding at most this
                                  fraction of the mass (0.001; 0: every grain) */
    uint64_t settle_every;     /* steps between checks (1000) */
    double max_time;           /* s of simulated time allowed per phase (30) */
    pack_deposition deposition;
    pack_compaction compaction;
    double dt_fraction;   /* dt / Rayleigh time of the smallest particle (0.2) */
    double overlap_limit; /* the engine stops when an overlap exceeds this fraction of the
                             smaller radius (0.4): soft materials need stiffer E or more */
    int layers;           /* horizontal layers for the porosity COV (4) */
    double annp_gap;      /* m: neighbours of the ANNP have a surface gap below this
                             (0.002, the neighbour skin of the thesis's LIGGGHTS runs) */
    uint64_t seed, stream;
    int threads;
    pack_monitor monitor;
    double dt;               /* s: a fixed time step instead of dt_fraction (0: use dt_fraction);
                                refused above the engine's safe limit */
    int no_rotation;         /* the engine's no_rotation: spheres only translate */
    double skin_steps;       /* the engine's adaptive neighbour skin (dem_options.skin_steps;
                                0: one skin for all); speed only, never the physics */
    const char *contact_law; /* the engine's contact law (dem_options), NULL = hertz */
    pack_cursor *cursor;     /* internal: the running protocol's state (NULL outside one) */
} pack_pour_options;
#define PACK_POUR_OPTIONS_INIT                                                                     \
    {                                                                                              \
        .material = DEM_MATERIAL_INIT, .container_diameter = 0.1, .insertion_fraction = 0.3,       \
        .settle_speed = 1e-3, .settle_tmin = 0.3, .settle_exclude = 0.0, .settle_every = 1000,     \
        .max_time = 30.0, .deposition = PACK_DEPOSITION_INIT, .compaction = PACK_COMPACTION_INIT,  \
        .dt_fraction = 0.2, .overlap_limit = 0.4, .layers = 4, .annp_gap = 0.002, .seed = 1,       \
        .stream = 0, .threads = 0, .monitor = PACK_MONITOR_INIT, .dt = 0.0, .no_rotation = 0,      \
        .skin_steps = 0.0, .cursor = NULL                                                          \
    }

/* What the deposition did (pack_pour_result.deposit). */
typedef struct pack_deposit_stats {
    double impact_speed_max; /* m/s: the fastest grain seen while grains were placed and
                                fell (sampled every 20 steps for stream and pluviation,
                                every settle_every steps otherwise) */
    double speed_bound;      /* pluviation: sqrt(v0^2 + 2 g (drop + slab + D_max)), m/s */
    double placing_time;     /* s of simulated time until the last grain was placed */
    size_t batches;          /* insertion batches (stream, pluviation) or layers */
    double mass_lag_max;     /* stream, pluviation: the largest |inserted - rate t|, kg */
    double grain_mass_max;   /* kg, the heaviest grain */
    double mass_total;       /* kg placed */
    size_t outside_tube;     /* tube: grains outside the tube before the lift (0) */
    double tube_lift;        /* tube: m the tube was lifted */
} pack_deposit_stats;

#define PACK_MAX_LAYERS 32

typedef struct pack_pour_result {
    size_t n;
    size_t count[PSD_MAX_FRACTIONS]; /* particles per fraction */
    double mass_kg;
    double bed_height_poured; /* m, after settling */
    double porosity_poured;
    double bed_height; /* m, after compaction (= poured without) */
    double porosity;   /* 1 - V_s / (pi R^2 H) */
    /* the same between the floor and H, the spheres cut by the planes: in the
     * core r < R - D_max and in the ring R - D_max < r < R (0 when R <= D_max) */
    double porosity_core, porosity_ring;
    int layers;
    double layer_porosity[PACK_MAX_LAYERS];
    double layer_porosity_cov; /* %, sample sd / mean */
    double annp;               /* mean neighbours per particle */
    double annp_fraction[PSD_MAX_FRACTIONS];
    double coordination; /* mean contacts per particle */
    double coordination_fraction[PSD_MAX_FRACTIONS];
    double plate_stress;            /* Pa at the end of compaction (0 without) */
    double plate_travel;            /* m the plate moved down from where it started */
    double overlap_max;             /* the largest contact overlap seen, as a fraction of
                                       the smaller radius (the engine's guard stops a
                                       run above dem overlap_limit) */
    double stress_ratio_selfweight; /* plate stress / (rho_b g H) of the poured bed at its
                                       base (0 without compaction) */
    pack_deposit_stats deposit;
    char state_hash[65];      /* SHA-256 of the final state (dem_world_state_hash):
                                 equal runs have equal hashes */
    double bed_height_loaded; /* m, under the plate before unloading (0 without) */
    double porosity_loaded;
    uint64_t steps;
    double sim_time;       /* s */
    double dt, t_rayleigh; /* s */
    double particle_steps; /* sum over phases of n x steps */
    pack_spheres final;    /* positions at the end (m) */
} pack_pour_result;

void pack_pour_result_free(pack_pour_result *r);
/* Pour the PSD's particles for total_mass_kg into the cylinder, settle, and
 * compact when compaction_stress > 0.  Bed height is dem_world_bed_height
 * with cells of side D_max (dem-benchmarks.md) over the bed's grains: those
 * touching another grain or the floor (a grain in flight or rolling round
 * the wall is left out). */
int pack_pour(const psd *p, double total_mass_kg, const pack_pour_options *opt,
              pack_pour_result *res, core_error *err);

/* The sequential fill test (thesis 3.2, 4.3): for k = 1..steps, a pour of
 * F1..Fk with each fraction's mass in the full sample, compacted alike. */
typedef struct pack_sft_step {
    size_t k; /* F1..Fk */
    double mass_kg;
    size_t n;
    double height;          /* m */
    double relative_height; /* h_k / h_max */
    double porosity;
    double annp;
    double annp_coarse; /* ANNP of the F1 grains */
    double coordination;
    double layer_porosity_cov;
    uint64_t steps;
    double particle_steps;
} pack_sft_step;

typedef struct pack_sft_result {
    size_t nsteps;
    pack_sft_step step[PSD_MAX_FRACTIONS];
    size_t separation_plateau;     /* skeleton F1..Fk by the height plateau (0: none) */
    int plateau_determined;        /* a later step confirms it (pack_sft_plateau_determined) */
    size_t separation_annp;        /* skeleton F1..Fk by the largest rise of the ANNP (0: none) */
    size_t separation_annp_coarse; /* the same on the ANNP of the F1 grains */
    size_t separation_annp6;       /* the "ANNP > 6" reading (0: none) */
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
    double box_side;           /* m, periodic cube */
    double insertion_fraction; /* solid fraction of the random sequential addition (0.35) */
    double target_fraction;    /* the solid fraction the particle count is made for (0.65) */
    double target_pressure;    /* Pa, grow until the mean stress is this */
    double pressure_tolerance; /* growth ends when |P - P_t| <= tol P_t (0.05) */
    uint64_t grow_every;       /* steps between growth cycles (1000, as appendix B.2) */
    int max_grows;             /* failsafe (2000) */
    double settle_speed;       /* relaxation ends when v_eq < this, m/s (1e-3) */
    double relax_time;         /* s of relaxation at most (5) */
    double dt_fraction;
    uint64_t seed, stream;
    int threads;
    pack_monitor monitor;
} pack_mfba_options;
#define PACK_MFBA_OPTIONS_INIT                                                                     \
    {                                                                                              \
        .material = DEM_MATERIAL_INIT, .box_side = 0.08, .insertion_fraction = 0.35,               \
        .target_fraction = 0.65, .target_pressure = 1000.0, .pressure_tolerance = 0.05,            \
        .grow_every = 1000, .max_grows = 2000, .settle_speed = 1e-3, .relax_time = 5.0,            \
        .dt_fraction = 0.2, .seed = 1, .stream = 0, .threads = 0, .monitor = PACK_MONITOR_INIT     \
    }

typedef struct pack_mfba_result {
    size_t n;
    size_t count[PSD_MAX_FRACTIONS];
    int grows;
    double pressure;        /* Pa after relaxation */
    double pressure_grown;  /* Pa when growth stopped */
    double radius_factor;   /* final radii / the PSD's radii */
    pack_porosity porosity; /* apparent and overlap-corrected */
    double coordination;
    double annp;
    uint64_t steps;
    double particle_steps;
    pack_spheres final;
} pack_mfba_result;

void pack_mfba_result_free(pack_mfba_result *r);
int pack_mfba(const psd *p, const pack_mfba_options *opt, pack_mfba_result *res, core_error *err);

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
    pack_pour_options pour; /* container, material, engine, compaction after each layer,
                               seed; pour.layers is not used */
    pack_prep_kind preparation;
    int layers;           /* the sample's layers n, 1..PACK_MAX_LAYERS (Table 6.4: 4) */
    int sublayers;        /* pours per layer for SUBLAYERS (2) */
    int descending_whole; /* DESCENDING: the whole sample as one sequence (ST-D2) */
} pack_layered_options;
#define PACK_LAYERED_OPTIONS_INIT                                                                  \
    {                                                                                              \
        .pour = PACK_POUR_OPTIONS_INIT, .preparation = PACK_PREP_LAYERS, .layers = 4,              \
        .sublayers = 2, .descending_whole = 0                                                      \
    }

typedef struct pack_layered_layer {
    size_t n; /* particles of this layer */
    double mass_kg;
    double z_top;        /* m, in the final sample: the bed height of layers 1..k
                            (mean over D_max cells of the highest z + r); for a sample
                            placed in one go (AT_ONCE, descending_whole) k H / n */
    double z_top_placed; /* m, the bed height right after the layer was placed */
    double porosity;     /* of the slab z_top(k-1)..z_top(k) in the final sample */
    double z_min;        /* m, the lowest particle centre of this layer (final) */
} pack_layered_layer;

typedef struct pack_layered_result {
    pack_pour_result pour; /* the final sample as pack_pour reports one; pour.layers and
                              layer_porosity are the n equal slabs of H / n */
    int layers;
    pack_layered_layer layer[PACK_MAX_LAYERS];
    int *layer_of;     /* per sphere of pour.final: its layer 0..n-1 (core_free'd by
                          pack_layered_result_free) */
    size_t placements; /* pours made */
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
