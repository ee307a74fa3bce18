/*
 * dem.h - the public interface of suffsim's discrete element engine.
 *
 * Spheres with translational and rotational degrees of freedom, the contact
 * law of LIGGGHTS `gran model hertz tangential history` (Hertz normal force,
 * Mindlin tangential spring with history and a Coulomb limit, damping from
 * the coefficient of restitution) with optional epsd2 rolling friction,
 * plane / cylinder / moving-plate walls, periodic axes, gravity, and
 * velocity-Verlet integration.  Contact detection is a multilevel hash grid
 * (Ogarko & Luding 2012) feeding Verlet lists with a skin.
 *
 * Object lifecycle (PETSc style):
 *
 *     dem_options o = DEM_OPTIONS_INIT;          // gravity, dt, skin, ...
 *     dem_world_create(&w, &o, &err);
 *     dem_world_add_material(w, &mat, &mid, &err);
 *     dem_world_add_wall(w, &wall, &wid, &err);
 *     dem_world_add_particle(w, pos, r, mid, group, &err);  // or dem_world_insert
 *     dem_world_step(w, nsteps, &err);           // observer called as asked
 *     dem_world_get_energy(w, &e); ...
 *     dem_world_destroy(w);
 *
 * Every function that can fail returns 0 or a negative CORE_E* code and
 * fills the caller's error record.  The engine prints nothing and writes no
 * files: frames go to a dem_observer.  SI units throughout.
 *
 * Particles are re-sorted in space when the neighbour list is rebuilt, so
 * the index of a particle changes; its id (the order of addition, from 0)
 * does not.  dem_world_get_particles returns arrays in the current order
 * together with the ids.
 *
 * Results are bit-for-bit identical for any number of OpenMP threads and for
 * a run continued from dem_world_save / dem_world_load.
 */
#ifndef SUFFSIM_DEM_H
#define SUFFSIM_DEM_H

#include "core.h"

#include <stddef.h>
#include <stdint.h>

typedef struct dem_world dem_world;

/* ---- materials ---------------------------------------------------------- */

typedef struct dem_material {
    double youngs;           /* E, Pa */
    double poisson;          /* nu */
    double density;          /* kg/m^3 (unused for wall materials) */
    double restitution;      /* e in (0, 1] */
    double friction;         /* Coulomb mu >= 0 */
    double rolling_friction; /* epsd2 mu_r >= 0 (0 = no rolling resistance) */
    double cohesion;         /* SJKR cohesion energy density k_c >= 0, J/m^3 (LIGGGHTS
                                `cohesion sjkr`: an attraction k_c A over the area A of the
                                overlap's intersection circle); a pair uses sqrt(k_a k_b), so a
                                wall material without cohesion has none with any particle */
} dem_material;
/* Table 4.1 of the thesis with E reduced to 5e6 Pa (dem-benchmarks.md). */
#define DEM_MATERIAL_INIT                                                                          \
    {                                                                                              \
        .youngs = 5e6, .poisson = 0.3, .density = 2500.0, .restitution = 0.3, .friction = 0.1,     \
        .rolling_friction = 0.0, .cohesion = 0.0                                                   \
    }

/* ---- options ------------------------------------------------------------ */

typedef struct dem_options {
    double gravity[3];           /* m/s^2 */
    double dt;                   /* s; 0 = dt_fraction * Rayleigh time */
    double dt_fraction;          /* default dt as a fraction of t_R (0.2) */
    double skin;                 /* Verlet skin, m; 0 = the smallest radius */
    double skin_steps;           /* adaptive skin: at each list build a particle moving at v
                                    gets the skin 2 v skin_steps dt, so that it may fly
                                    skin_steps steps before it forces the next build (at least
                                    `skin`, at most skin_max times it; pairs use the mean of
                                    their two skins); 0 = one skin for all.  Not for periodic
                                    worlds */
    double skin_max;             /* the adaptive skin's cap, as a multiple of `skin` (8) */
    double v_impact;             /* largest expected impact speed for the Hertz time, m/s (2);
                                    also the "hooke" law's characteristic velocity */
    double overlap_limit;        /* instability: overlap above this fraction of the smaller
                                    radius stops the run (0.4; at most 2: above 1 a small
                                    sphere may be pressed into a big one, as LIGGGHTS,
                                    which has no such check, lets happen) */
    int energy_check;            /* steps between energy-growth checks, 0 = off (1000) */
    int allow_unsafe_dt;         /* accept a dt above the safe limit (for tests) */
    const char *contact_law;     /* registry name (dem_contact_law_name), NULL = "hertz" */
    int periodic[3];             /* periodic axes */
    double box_lo[3], box_hi[3]; /* the periodic box (only the periodic axes are used) */
    int threads;                 /* OpenMP threads, 0 = the OpenMP default */
    int no_rotation;             /* 1: the spheres only translate (their spins stay zero: an
                                    infinite rolling and twisting resistance), a fidelity knob */
} dem_options;
#define DEM_OPTIONS_INIT                                                                           \
    {                                                                                              \
        .gravity = {0.0, 0.0, -9.81}, .dt = 0.0, .dt_fraction = 0.2, .skin = 0.0,                  \
        .skin_steps = 0.0, .skin_max = 8.0, .v_impact = 2.0, .overlap_limit = 0.4,                 \
        .energy_check = 1000, .allow_unsafe_dt = 0, .contact_law = NULL, .periodic = {0, 0, 0},    \
        .box_lo = {0, 0, 0}, .box_hi = {0, 0, 0}, .threads = 0, .no_rotation = 0                   \
    }

/* ---- walls -------------------------------------------------------------- */

typedef enum dem_wall_motion {
    DEM_WALL_FIXED = 0,
    DEM_WALL_VELOCITY = 1, /* moves at a constant velocity */
    DEM_WALL_SERVO = 2     /* moves along its normal to hold a target force */
} dem_wall_motion;

/* Wall types (the registry of wall.c):
 *   "plane"     a plane through point with unit normal into the particles; with
 *               radius > 0 a disc (a plate) that touches only spheres whose centre
 *               projects inside it, from either side (a thin plate: a sphere
 *               behind it touches its back face);
 *   "cylinder"  the inside of a vertical cylinder (axis through point, radius);
 *   "tube"      a thin two-sided vertical tube: the shell of radius `radius` from
 *               point[2] up to point[2] + length, touched from inside and outside
 *               and at its rims (LIGGGHTS: a mesh/gran tube such as the thesis's
 *               insertion_tube.stl, appendix B.1).  */

typedef struct dem_wall_spec {
    const char *type; /* registry name: "plane" (a plane or disc plate), "cylinder" */
    double point[3];  /* plane: a point on it; cylinder: a point on the axis */
    double normal[3]; /* plane: unit normal into the particles; cylinder: axis (0,0,1) */
    double radius;    /* cylinder radius; plane: disc radius (0 = infinite plane) */
    int material;     /* material id */
    dem_wall_motion motion;
    double velocity[3];  /* DEM_WALL_VELOCITY, m/s */
    double target_force; /* DEM_WALL_SERVO: compressive force wanted on the wall, N */
    double servo_gain;   /* m/s per N of force error; the engine uses less when the plate's
                            contacts (damping + stiffness dt) would make the loop oscillate */
    double servo_vmax;   /* servo speed limit, m/s */
    double length;       /* tube: its length along the axis from point, m */
} dem_wall_spec;
#define DEM_WALL_SPEC_INIT                                                                         \
    {                                                                                              \
        .type = "plane", .point = {0, 0, 0}, .normal = {0, 0, 1}, .radius = 0.0, .material = 0,    \
        .motion = DEM_WALL_FIXED, .velocity = {0, 0, 0}, .target_force = 0.0, .servo_gain = 0.0,   \
        .servo_vmax = 0.0, .length = 0.0                                                           \
    }

/* ---- observer ----------------------------------------------------------- */

/* Called every `interval` steps after the step completes (and at step 0 of a
 * dem_world_step call when at_start is set).  A non-zero return stops the run
 * with CORE_EINTR. */
typedef struct dem_observer {
    void *ctx;
    uint64_t interval;
    int (*on_step)(void *ctx, const dem_world *w, uint64_t step);
} dem_observer;

/* ---- insertion ---------------------------------------------------------- */

typedef enum dem_region_kind { DEM_REGION_BOX = 0, DEM_REGION_CYLINDER = 1 } dem_region_kind;

typedef struct dem_insert_spec {
    dem_region_kind region;
    double lo[3], hi[3];   /* box; for the cylinder lo[2]..hi[2] is the z range */
    double center[2];      /* cylinder axis (x, y) */
    double radius;         /* cylinder radius */
    uint64_t seed, stream; /* core_rng key */
    unsigned max_tries;    /* per particle (default 10000 when 0) */
} dem_insert_spec;

/* ---- lifecycle ---------------------------------------------------------- */

int dem_world_create(dem_world **out, const dem_options *opt, core_error *err);
void dem_world_destroy(dem_world *w);
/* The registered contact laws by index, the default first, NULL past the
 * last ("hertz", ...): what dem_options.contact_law accepts. */
const char *dem_contact_law_name(size_t i);

/* Materials get ids 0, 1, ... in the order added.  Pair properties default to
 * the mean of the two materials' e, mu and mu_r; dem_world_set_pair sets them. */
int dem_world_add_material(dem_world *w, const dem_material *m, int *id, core_error *err);
int dem_world_set_pair(dem_world *w, int mat_a, int mat_b, double restitution, double friction,
                       double rolling_friction, core_error *err);
int dem_world_add_wall(dem_world *w, const dem_wall_spec *spec, int *id, core_error *err);
/* A new target force for a servo wall (unloading: 0 lifts the plate until
 * it no longer presses).  CORE_EINVAL for another wall or a negative force. */
int dem_world_set_wall_target(dem_world *w, int id, double target_force, core_error *err);
/* A new constant velocity for a wall that is not servo-driven (m/s; all zero:
 * the wall stops and is fixed): a tube lifted, a plate driven down by
 * displacement and then held.  CORE_EINVAL for a servo wall or no such wall. */
int dem_world_set_wall_velocity(dem_world *w, int id, const double v[3], core_error *err);
/* Switch a servo plate's controller on (it moves to hold its target force)
 * or off (it is held where it is): a plate held while the bed settles under
 * it.  CORE_EINVAL for a wall that was not added as a servo plate. */
int dem_world_set_wall_servo(dem_world *w, int id, int on, core_error *err);
/* Remove wall id; the walls after it move down by one id, and so do their
 * contact histories.  The number of walls is dem_world_wall_count. */
int dem_world_remove_wall(dem_world *w, int id, core_error *err);
int dem_world_wall_count(const dem_world *w);
/* A particle at rest; returns its id in *id (may be NULL).  group is free for
 * the caller (e.g. the PSD fraction), used by the per-group observables. */
int dem_world_add_particle(dem_world *w, const double pos[3], double radius, int material,
                           int group, uint64_t *id, core_error *err);
int dem_world_set_velocity(dem_world *w, uint64_t id, const double v[3], const double omega[3],
                           core_error *err);
/* Random non-overlapping placement (with each other, the walls and the
 * particles already there) in a region, largest first; radii/materials/groups
 * are n entries.  All or nothing: when a sphere finds no place the error
 * says so and the world is left as it was; *inserted (may be NULL) is how
 * many could be placed (n on success). */
int dem_world_insert(dem_world *w, const dem_insert_spec *spec, size_t n, const double *radii,
                     const int *materials, const int *groups, size_t *inserted, core_error *err);

/* The same, placing what fits: a sphere that finds no place after the tries
 * is left out (placed[k] = 0, else 1) and the others go on, as LIGGGHTS
 * pour/dev inserts fewer than asked when its region is full.  *inserted is
 * the number placed.  The ids of the placed spheres follow in the order of
 * their radii, largest first (ties: input order). */
int dem_world_insert_some(dem_world *w, const dem_insert_spec *spec, size_t n, const double *radii,
                          const int *materials, const int *groups, unsigned char *placed,
                          size_t *inserted, core_error *err);

/* ---- time step ---------------------------------------------------------- */

typedef struct dem_timestep_info {
    double rayleigh; /* t_R = pi r sqrt(rho/G)/(0.1631 nu + 0.8766), smallest particle, s */
    double hertz;    /* Hertz contact time of the smallest pair at v_impact, s */
    double limit;    /* the safe limit: min(0.5 t_R, t_H / 8), s */
    double dt;       /* the step in use (0 before particles exist) */
} dem_timestep_info;

/* Compute t_R, t_H and the limit from the particles present; if dt is still
 * unset, set the default.  Called by dem_world_step; callable earlier. */
int dem_world_timestep(dem_world *w, dem_timestep_info *info, core_error *err);
/* The same for a particle of the given radius and material that is not (yet)
 * in the world: the step a deposition that adds its grains over time needs
 * from the start (info->dt is the default step, dt_fraction t_R or the
 * limit). */
int dem_world_timestep_for(const dem_world *w, double radius, int material, dem_timestep_info *info,
                           core_error *err);
/* Set dt explicitly: refused (CORE_ERANGE, message with both numbers) above
 * the safe limit unless allow_unsafe_dt. */
int dem_world_set_dt(dem_world *w, double dt, core_error *err);

/* ---- running ------------------------------------------------------------ */

void dem_world_set_observer(dem_world *w, const dem_observer *obs);
/* Advance nsteps.  An instability (NaN, overlap above overlap_limit, energy
 * growing without input) stops it with CORE_EFAIL naming step, particle, dt. */
int dem_world_step(dem_world *w, uint64_t nsteps, core_error *err);
/* Step until v_eq = sqrt(2 KE / M) < v_eq_max, checked every `every` steps
 * and not before t_min seconds (dem-benchmarks.md's criterion), at most
 * max_steps; *steps = steps taken.  Returns CORE_EFAIL if not settled. */
int dem_world_settle(dem_world *w, double v_eq_max, uint64_t every, double t_min,
                     uint64_t max_steps, uint64_t *steps, core_error *err);
/* Affinely rescale the periodic box (and the particle positions) by factor[k]
 * along each periodic axis (non-periodic axes are left alone). */
int dem_world_scale_box(dem_world *w, const double factor[3], core_error *err);
/* Multiply every radius by factor (mass and inertia follow). */
int dem_world_scale_radii(dem_world *w, double factor, core_error *err);

/* Snapshot to a malloc'd buffer (core_free it) and back: the loaded world
 * continues bit for bit.  The observer is not saved. */
int dem_world_save(const dem_world *w, void **buf, size_t *len, core_error *err);
int dem_world_load(dem_world **out, const void *buf, size_t len, core_error *err);
/* The OpenMP threads from now on (0: the OpenMP default); results do not
 * depend on it. */
void dem_world_set_threads(dem_world *w, int threads);

/* ---- state -------------------------------------------------------------- */

typedef struct dem_particles {
    size_t n;
    const double (*x)[3], (*v)[3], (*omega)[3], (*force)[3];
    const double *radius, *mass;
    const int *material, *group;
    const uint64_t *id;
} dem_particles;

/* Views into the world (valid until the next call that changes it). */
void dem_world_get_particles(const dem_world *w, dem_particles *p);
uint64_t dem_world_get_step(const dem_world *w);
double dem_world_get_time(const dem_world *w);
/* Neighbour-list rebuilds since the world was made (a cost counter). */
uint64_t dem_world_rebuilds(const dem_world *w);
double dem_world_get_dt(const dem_world *w);
/* The box: along a periodic axis the periodic box, along the others the
 * particles' bounding box (spheres included; 0..0 without particles). */
void dem_world_get_box(const dem_world *w, double lo[3], double hi[3], int periodic[3]);
/* SHA-256 of the dynamic state (positions, velocities, spins, contact
 * history) in id order: equal hashes mean bit-identical states. */
void dem_world_state_hash(const dem_world *w, char hex[65]);

/* ---- observables -------------------------------------------------------- */

typedef struct dem_energy {
    double kinetic_trans, kinetic_rot; /* J */
    double potential;                  /* -sum m g.x, J */
    double elastic;                    /* the contact law's springs (Hertz: (8/15) Y* sqrt(R*)
                                          d^(5/2) + tangential) - the work of the SJKR
                                          cohesion, J */
    double wall_work;                  /* work done on the particles by moving walls, J */
} dem_energy;
void dem_world_get_energy(const dem_world *w, dem_energy *e);

typedef struct dem_contact_stats {
    size_t contacts; /* particle-particle contacts */
    size_t wall_contacts;
    size_t rattlers;        /* particles with fewer than 2 contacts */
    double coordination;    /* 2 contacts / particles */
    double coordination_nr; /* over particles with >= 2 contacts */
    size_t pairs;           /* neighbour-list pairs (contacts and near misses) */
} dem_contact_stats;
void dem_world_get_contact_stats(const dem_world *w, dem_contact_stats *s);
/* Per particle (current order) count of particle contacts, and of neighbours
 * with a surface gap below gap (the thesis's ANNP); gap must not exceed the
 * skin (CORE_ERANGE).  Either array may be NULL. */
int dem_world_count_neighbours(const dem_world *w, double gap, int *contacts, int *neighbours,
                               core_error *err);
/* Contact stress sigma_ab = (1/V) sum_c f_a l_b (branch vector l from j to i,
 * force on i), row-major 3x3; V = the periodic box volume when volume <= 0. */
void dem_world_get_stress(const dem_world *w, double volume, double sigma[9]);
/* Total force of the particles on wall id (N), and its position along its
 * normal (plane: point . normal). */
int dem_world_get_wall(const dem_world *w, int id, double force[3], double *position,
                       core_error *err);
/* Bed height (dem-benchmarks.md): mean over square cells of side `cell` whose
 * centres lie inside the circle (cx, cy, R) of the highest z + r in the cell
 * (cells without particles are skipped). */
double dem_world_bed_height(const dem_world *w, double cx, double cy, double R, double cell);
/* The same height of any n spheres, e.g. a subset of the world's or spheres
 * not in a world: sphere(ctx, i, &x, &y, &top) gives sphere i's centre x, y
 * and its top z + r, and returns 0 to leave it out. */
typedef int (*dem_sphere_top_fn)(const void *ctx, size_t i, double *x, double *y, double *top);
double dem_bed_height_of(size_t n, dem_sphere_top_fn sphere, const void *ctx, double cx, double cy,
                         double R, double cell);
/* Solid fraction in nbins horizontal slabs of height dz from z0, for a cross
 * section of the given area (exact spherical-cap volumes). */
void dem_world_solid_fraction_profile(const dem_world *w, double z0, double dz, size_t nbins,
                                      double area, double *out);
double dem_world_solid_volume(const dem_world *w);

/* The largest overlap seen in a contact since the world was made (or the
 * last reset), as a fraction of the smaller radius (a wall: the sphere's):
 * how close a run came to dem_options.overlap_limit. */
double dem_world_overlap_max(const dem_world *w);
void dem_world_reset_overlap_max(dem_world *w);

/* The level of a multilevel grid for a size ratio (>= 1 to the level-0
 * size, < 1 counts as 1): floor(log2(ratio)), at most nlevels - 1.  The
 * engine's contact grid and pack's overlap search sort spheres with it. */
int dem_grid_level(double ratio, int nlevels);

/* ---- verification suite ------------------------------------------------- */

typedef struct dem_verify_result {
    char name[64];     /* "impact.wall.restitution.e0.3" */
    char quantity[64]; /* "restitution", "contact duration (s)" */
    double measured, theory, rel_err, tolerance;
    int pass;
    char note[160]; /* where the theory comes from, or the error */
} dem_verify_result;

typedef int (*dem_verify_sink)(void *ctx, const dem_verify_result *r);

/* Names of the verification groups, NULL-terminated. */
const char *const *dem_verify_groups(void);
/* Run one group (NULL = all); each result goes to sink.  full = the longer
 * variants of `suffsim verify`.  Returns 0 when the checks ran (pass or not);
 * *failed counts the failures. */
int dem_verify_run(const char *group, int full, dem_verify_sink sink, void *ctx, int *failed,
                   core_error *err);

#endif /* SUFFSIM_DEM_H */
