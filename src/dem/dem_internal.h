/*
 * dem_internal.h - the world structure and the seams between the files of
 * src/dem (world.c lifecycle, grid.c contact detection, contact_*.c laws,
 * wall.c walls, step.c integration, observe.c observables, insert.c
 * placement, verify*.c the verification suite).  Not installed.
 *
 * Layout: structure of arrays, one array per quantity, indexed by the
 * current (spatially sorted) particle index.  Pairs live in a half list
 * (each pair once, owner = the particle whose grid search found it), stored
 * row by row (CSR) by owner; rev lists, per particle, the pairs where it is
 * the partner.  Forces are computed per pair into pair-owned slots and
 * summed per particle in list order: no atomics, so the sums do not depend
 * on the number of threads.
 */
#ifndef SUFFSIM_DEM_INTERNAL_H
#define SUFFSIM_DEM_INTERNAL_H

#include "dem.h"

#include <math.h>
#include <stdint.h>

#define DEM_MAX_MATERIALS 16
#define DEM_MAX_WALLS 16
#define DEM_MAX_LEVELS 16
#define DEM_MAX_THREADS 64
#define DEM_BLOCK 2048
/* dem_world.shared: a particle whose pairs lie in several thread ranges */
#define DEM_SHARED 0xFE
#define DEM_PAR_MIN                                                                                \
    2048 /* loops shorter than this run on one thread */ /* particles per block of the fixed-order \
                                                            reductions */

/* Properties of a material pair (LIGGGHTS normal_model_hertz.h,
 * mixing rules of its property/global peratomtype). */
typedef struct dem_pair_props {
    double Y;          /* Y* = 1 / ((1-nu_i^2)/E_i + (1-nu_j^2)/E_j) */
    double G;          /* G* = 1 / (2(2-nu_i)(1+nu_i)/E_i + 2(2-nu_j)(1+nu_j)/E_j) */
    double beta;       /* ln e / sqrt(ln^2 e + pi^2) */
    double mu;         /* Coulomb friction */
    double mu_r;       /* epsd2 rolling friction */
    double e;          /* restitution */
    double sqrt_st_sn; /* sqrt(S_t / S_n) = sqrt(4 G* / Y*) */
    double coh;        /* SJKR cohesion energy density sqrt(k_a k_b), J/m^3 (0: none) */
} dem_pair_props;

typedef struct dem_wall {
    int type; /* index in the wall registry */
    dem_wall_spec spec;
    double p[3], n[3];  /* current point and unit normal / axis */
    double v[3];        /* current velocity */
    double force[3];    /* force of the particles on the wall, last step */
    double work;        /* cumulative work of the wall on the particles, J */
    double stiff, damp; /* sums over its contacts, last step: dF_n/d delta (N/m) and the
                           normal damping coefficient (N s/m), for the servo's gain */
} dem_wall;
/* Per wall and block of the force loop: force[3], power, stiff, damp. */
#define DEM_WACC 6

/* A contact law: a loop over a pair range and a particle-wall evaluation. */
typedef struct dem_contact_in {
    double delta;    /* overlap > 0 */
    double n[3];     /* unit normal, from partner to i */
    double vr[3];    /* relative velocity of i's centre to partner's */
    double wr[3];    /* r_i w_i + r_j w_j (wall: r_i w_i) */
    double wroll[3]; /* w_i - w_j (wall: w_i) */
    double reff, meff;
    double ri, rj; /* the radii (wall: rj = 0), for the cohesion's contact area */
    const dem_pair_props *pp;
    double dt;
} dem_contact_in;

typedef struct dem_contact_out {
    double f[3];      /* force on i */
    double t_arm[3];  /* n x F_t: torque on i is -r_i t_arm, on j -r_j t_arm */
    double t_roll[3]; /* rolling torque on i (on j: minus) */
    double fn;        /* normal force (signed) */
    double stiff;     /* dF_n/d delta of the elastic part (Hertz: S_n = 2 Y* a), N/m */
    double damp;      /* normal damping coefficient gamma_n >= 0, N s/m */
} dem_contact_out;

typedef struct dem_world dem_world;
/* A contact law (contact_<name>.c defines `const dem_contact_law
 * dem_law_<name>`; the registry is contact.c's list).  Its file defines the
 * evaluation of one contact and includes forces_impl.h for `forces`. */
typedef struct dem_contact_law {
    const char *name;                             /* the job file's dem.contact_law */
    int (*forces)(dem_world *w, core_error *err); /* all forces of a step (forces_impl.h) */
    /* the elastic energy of a contact's normal and tangential springs (no
     * cohesion), J, for dem_world_get_energy and the energy check; meff and
     * v_char (opt.v_impact) for laws whose stiffness depends on them */
    double (*elastic)(const dem_pair_props *pp, double reff, double meff, double delta,
                      const double hist[3], double v_char);
} dem_contact_law;
/* By name; NULL gives the default, "hertz".  NULL when unknown. */
const dem_contact_law *dem_contact_law_find(const char *name);
/* The registry's names, ", "-separated, for messages ("hertz, ..."). */
const char *dem_contact_law_list(char *buf, size_t size);

/* A wall type: gap and normal of a sphere against the wall. */
typedef struct dem_wall_type {
    const char *name;
    int (*check)(const dem_wall_spec *spec, core_error *err);
    /* overlap (negative: gap) of sphere (x, r) and the unit normal from the
     * wall to the sphere; returns 0 when the sphere cannot touch it (disc edge). */
    int (*overlap)(const dem_wall *wl, const double x[3], double r, double *delta, double n[3]);
} dem_wall_type;
const dem_wall_type *dem_wall_type_find(const char *name, int *index);
const dem_wall_type *dem_wall_type_get(int index);

/* The multilevel grid (grid.c). */
typedef struct dem_cell_slot {
    uint32_t key; /* level and coordinates (grid.c's cell_key) */
    int32_t head; /* first particle of the cell; -1: the slot is empty */
} dem_cell_slot;
typedef struct dem_grid {
    int nlevels;
    double cell[DEM_MAX_LEVELS][3]; /* cell side per level and axis */
    int ncell[DEM_MAX_LEVELS][3];   /* periodic axes: cells across the box */
    double rmax[DEM_MAX_LEVELS];    /* largest enlarged radius in the level */
    uint8_t *level;                 /* per particle (< DEM_MAX_LEVELS) */
    int32_t *next;                  /* linked list within a cell; the spatial
                                       sort's permutation until grid_fill */
    dem_cell_slot *slots;           /* hash table of the cells */
    size_t hcap;                    /* power of two */
    size_t cap;                     /* particles allocated */
    int32_t *tbuf[DEM_MAX_THREADS]; /* per-thread partner buffers of the build */
    size_t tcap[DEM_MAX_THREADS];
    uint32_t *at; /* id -> index */
    size_t atcap;
} dem_grid;

/* The per-particle arrays, in one list (X-macro): allocation and growth
 * (world.c), the spatial sort's permutation (grid.c), save and load.  An
 * array holds sizeof *field bytes per particle, times the wall-history
 * stride for DEM_PF_WALLS.  DEM_PF_DERIVED: recomputed from the others on
 * load (set_mass), not saved; DEM_PF_NOSORT: not permuted by the sort (reset
 * at every list build); DEM_PF_ROLL: held only while some material pair has
 * rolling friction (w->rolling), NULL otherwise - 24 B per particle and
 * wall slot, 48 B per pair that a bed without rolling resistance (the B.1
 * scripts' material) never reads. */
#define DEM_PF_WALLS 1u
#define DEM_PF_DERIVED 2u
#define DEM_PF_NOSORT 4u
#define DEM_PF_ROLL 8u
#define DEM_PF_HELD(w, flags) (!((flags)&DEM_PF_ROLL) || (w)->rolling)
#define DEM_PARTICLE_FIELDS(X)                                                                     \
    X(x, 0)                                                                                        \
    X(v, 0)                                                                                        \
    X(w, 0)                                                                                        \
    X(f, 0)                                                                                        \
    X(t, 0)                                                                                        \
    X(xref, DEM_PF_NOSORT)                                                                         \
    X(sk, 0)                                                                                       \
    X(r, 0)                                                                                        \
    X(m, DEM_PF_DERIVED)                                                                           \
    X(inv_m, DEM_PF_DERIVED)                                                                       \
    X(inv_I, DEM_PF_DERIVED)                                                                       \
    X(mat_of, 0)                                                                                   \
    X(group, 0)                                                                                    \
    X(id, 0)                                                                                       \
    X(whist, DEM_PF_WALLS)                                                                         \
    X(wrhist, DEM_PF_WALLS | DEM_PF_ROLL)

/* The per-pair arrays, likewise (grid.c's growth; save and load).
 * (The threaded force merge's scratch is not among them: dem_world.sta.) */
#define DEM_PAIR_FIELDS(X)                                                                         \
    X(pi, 0)                                                                                       \
    X(pj, 0)                                                                                       \
    X(hist, 0)                                                                                     \
    X(rhist, DEM_PF_ROLL)                                                                          \
    X(pf, 0)                                                                                       \
    X(pfn, 0)                                                                                      \
    X(pcontact, 0)

struct dem_world {
    dem_options opt;
    const dem_contact_law *law;
    int nthreads;

    /* materials and pairs */
    int nmat;
    dem_material mat[DEM_MAX_MATERIALS];
    dem_pair_props pp[DEM_MAX_MATERIALS][DEM_MAX_MATERIALS];
    int pair_set[DEM_MAX_MATERIALS][DEM_MAX_MATERIALS];
    int rolling; /* any mu_r > 0 */

    /* walls */
    int nwalls;
    dem_wall walls[DEM_MAX_WALLS];

    /* particles (SoA) */
    size_t n, cap;
    double (*x)[3], (*v)[3], (*w)[3], (*f)[3], (*t)[3];
    double (*xref)[3]; /* positions at the last list build */
    double *sk;        /* per-particle Verlet skin of the last list build, m */
    double *r, *m, *inv_m, *inv_I;
    int *mat_of, *group;
    uint64_t *id;
    uint64_t next_id;
    double (*whist)[3];  /* wall tangential history, n * wstride */
    int wstride;         /* wall history slots per particle (>= nwalls) */
    double (*wrhist)[3]; /* wall rolling history */

    /* pairs (half list, CSR by owner) */
    size_t npairs, pcap;
    int32_t *pi, *pj;
    double (*hist)[3], (*rhist)[3];
    double (*pf)[3];         /* per-pair force */
    double *pfn;             /* normal force */
    unsigned char *pcontact; /* in contact this step */
    size_t *row;             /* n + 1 */
    /* the threaded merge's index (dem_neighbours_merge_index), built on
     * the first threaded force evaluation after a list build or load, never
     * held by a one-thread run.  The pair list is cut into merge_nt ranges,
     * range t = pairs [pcut[t], pcut[t + 1]); shared[i] is the one range
     * that holds all of particle i's pairs (0xFF: it has none) or
     * DEM_SHARED where they lie in several.  Only the nshared shared
     * particles (`shared_list`, in order) are merged after the pair loop:
     * for the k-th, the pairs it is the partner of are
     * srev[srev_start[k] .. srev_start[k + 1]), in pair order.  The pairs
     * of shared particles keep their torque arms (and rolling torques) for
     * the merge in slots, numbered in pair order: range t's first is
     * slot_start[t], the k-th shared particle's own pairs are the slots
     * from own_slot[k] on, and srev_slot[q] is srev[q]'s. */
    unsigned char *shared; /* sh_cap */
    int32_t *shared_list;  /* sh_cap */
    size_t sh_cap, nshared;
    size_t *srev_start; /* nshared + 1 */
    size_t *srev, *srev_slot;
    size_t srs_cap, srev_cap;
    size_t *own_slot; /* srs_cap */
    size_t slot_start[DEM_MAX_THREADS + 1];
    double (*sta)[3], (*str)[3]; /* the slots: torque arm, rolling torque */
    size_t sta_cap, str_cap, nslots;
    int merge_nt;
    int merge_valid;
    /* the threads' load balance: where the pair list's ranges (pcut) and
     * the wall loop's runs of blocks (forces_impl.h) are cut, as fractions
     * (cut_pair, cut_blk), moved towards equal measured times at each merge
     * index (time_pair, time_blk: seconds per range since).  Where a loop
     * is cut changes no result, only its speed. */
    double cut_pair[DEM_MAX_THREADS + 1], cut_blk[DEM_MAX_THREADS + 1];
    double time_pair[DEM_MAX_THREADS], time_blk[DEM_MAX_THREADS];
    size_t pcut[DEM_MAX_THREADS + 1];
    int cut_nt;         /* the thread count the cuts are for, 0: none yet */
    unsigned bal_steps; /* threaded force evaluations since the merge index */

    dem_grid grid;
    double *wblk; /* per block x wall: force, power */
    size_t wblk_cap;
    int forces_valid;
    int need_rebuild;
    double skin;
    uint64_t rebuilds;

    /* time */
    double dt;
    double dt_user; /* the dt asked for, 0 = default */
    int ts_dirty;   /* particles changed: recompute t_R, t_H */
    double t_rayleigh, t_hertz, dt_limit;
    uint64_t step;
    double time;
    double box_lo[3], box_hi[3], box_len[3];

    /* instability */
    double overlap_max; /* the largest overlap / smaller radius since the last reset */
    double e_ref;       /* total energy at the last reference */
    double e_scale;     /* largest kinetic + elastic seen */
    int e_ref_set;

    dem_observer obs;
    int has_obs;
};

/* world.c */
int dem_world_reserve(dem_world *w, size_t n, core_error *err);
/* Make room for `slots` walls' history per particle. */
int dem_world_wall_slots(dem_world *w, int slots, core_error *err);
/* The mixed pair properties from the materials; allocates (zeroed) or frees
 * the DEM_PF_ROLL arrays when rolling friction comes in or goes out. */
int dem_pair_props_update(dem_world *w, core_error *err);
/* Particle i's mass, inverse mass and inverse inertia from its radius and
 * material (world.c; world_save.c on load). */
void dem_world_set_mass_at(dem_world *w, size_t i);
int dem_world_ensure_timestep(dem_world *w, core_error *err);

/* grid.c */
void dem_grid_free(dem_grid *g);
int dem_neighbours_build(dem_world *w, core_error *err);
int dem_neighbours_alloc_pairs(dem_world *w, size_t np, core_error *err);
/* Rebuild row from pi (pairs grouped by owner in owner order). */
void dem_neighbours_index(dem_world *w);
/* The particles shared between nt thread ranges of the pair list and the
 * pairs they are the partner of, for the threaded force evaluation; a no-op
 * while valid for nt. */
int dem_neighbours_merge_index(dem_world *w, int nt, core_error *err);

/* Threads for a parallel region. */
#ifdef _OPENMP
#include <omp.h>
#define DEM_NT(w) ((w)->nthreads > 0 ? (w)->nthreads : omp_get_max_threads())
#define DEM_WTIME() omp_get_wtime()
#else
#define DEM_NT(w) 1
#define DEM_WTIME() 0.0
#endif
/* Threaded force evaluations between two load-balance updates (the merge
 * index is also rebuilt with every neighbour list). */
#define DEM_BALANCE_EVERY 200u
/* Minimum image of a separation vector on the periodic axes. */
static inline void dem_min_image(const dem_world *w, double d[3])
{
    for (int k = 0; k < 3; k++)
        if (w->opt.periodic[k]) {
            double L = w->box_len[k];
            d[k] -= L * nearbyint(d[k] / L);
        }
}

/* d = x_i - x_j, the minimum image on the periodic axes. */
static inline void dem_separation(const dem_world *w, size_t i, size_t j, double d[3])
{
    d[0] = w->x[i][0] - w->x[j][0];
    d[1] = w->x[i][1] - w->x[j][1];
    d[2] = w->x[i][2] - w->x[j][2];
    dem_min_image(w, d);
}

/* Pair p's spheres i, j and their separation d = x_i - x_j (minimum
 * image); 0, leaving them unset, when the pair is not in contact. */
static inline int dem_contact_pair(const dem_world *w, size_t p, size_t *i, size_t *j, double d[3])
{
    if (!w->pcontact[p])
        return 0;
    *i = (size_t)w->pi[p];
    *j = (size_t)w->pj[p];
    dem_separation(w, *i, *j, d);
    return 1;
}

/* Overlap of a sphere with a wall, for the hot loop: the built-in types
 * (wall.c's table: 0 plane, 1 cylinder) inline with an early exit when far
 * from the wall; any other type through the registry.  Returns 1 and fills
 * delta > 0 and n only when in contact. */
static inline int dem_wall_contact(const dem_wall *wl, const double x[3], double r, double *delta,
                                   double n[3])
{
    if (wl->type == 0) {
        double d[3] = {x[0] - wl->p[0], x[1] - wl->p[1], x[2] - wl->p[2]};
        double h = d[0] * wl->n[0] + d[1] * wl->n[1] + d[2] * wl->n[2];
        if (h >= r || (wl->spec.radius > 0.0 && h <= -r)) /* a disc is two-sided */
            return 0;
    } else if (wl->type == 1) {
        double dx = x[0] - wl->p[0], dy = x[1] - wl->p[1], R = wl->spec.radius - r;
        if (R > 0.0 && dx * dx + dy * dy <= R * R)
            return 0;
    }
    return dem_wall_type_get(wl->type)->overlap(wl, x, r, delta, n) && *delta > 0.0;
}

/* step.c */
int dem_forces(dem_world *w, core_error *err);

/* wall.c */
void dem_walls_move(dem_world *w, double dt);

/* Pair properties of two materials (mixing rules above). */
static inline const dem_pair_props *dem_pp(const dem_world *w, int a, int b)
{
    return &w->pp[a][b];
}

/* The area of the circle in which two overlapping spheres' surfaces cut
 * (rj > 0) or in which a plane cuts a sphere (rj = 0), for an overlap
 * delta: LIGGGHTS cohesion_model_sjkr.h, A = -pi/4 (r-ri-rj)(r+ri-rj)
 * (r-ri+rj)(r+ri+rj) / r^2 at centre distance r = ri + rj - delta, written
 * with delta as a factor so that it has no cancellation; the plane's
 * pi (ri^2 - h^2) = pi delta (2 ri - delta). */
static inline double dem_sjkr_area(double ri, double rj, double delta)
{
    if (!(delta > 0.0))
        return 0.0;
    if (rj > 0.0) {
        const double r = ri + rj - delta;
        return 0.25 * M_PI * delta * (r + ri - rj) * (r - ri + rj) * (r + ri + rj) / (r * r);
    }
    return M_PI * delta * (2.0 * ri - delta);
}

/* Hertz energy of an overlap d: integral of (4/3) Y* sqrt(R*) d^(3/2) */
static inline double dem_hertz_energy(double Y, double reff, double d)
{
    return d > 0 ? (8.0 / 15.0) * Y * sqrt(reff) * d * d * sqrt(d) : 0.0;
}

static inline double dem_dot(const double a[3], const double b[3])
{
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}
static inline void dem_cross(const double a[3], const double b[3], double c[3])
{
    c[0] = a[1] * b[2] - a[2] * b[1];
    c[1] = a[2] * b[0] - a[0] * b[2];
    c[2] = a[0] * b[1] - a[1] * b[0];
}

#endif
