/*
 * pack_internal.h - helpers shared by the DEM-driven protocols of src/pack.
 */
#ifndef SUFFSIM_PACK_INTERNAL_H
#define SUFFSIM_PACK_INTERNAL_H

#include "pack.h"

/* The settling speed v_eq = sqrt(2 KE_trans / M).  Rotational energy is
 * left out: the Hertz-Mindlin law has no twisting resistance, so a sphere
 * resting on a wall can spin about the contact normal for ever and keep a
 * packing from ever "settling" by the rotational part alone. */
/* sqrt(2 KE_trans / M), leaving out the most energetic grains that hold
 * at most `exclude` of the mass (dem.settle_exclude; 0: every grain). */
double pack_veq(const dem_world *w, double exclude);

/* Non-zero when the monitor asks to stop. */
int pack_stop_requested(const pack_monitor *m);
/* Install m's frame callback as the world's observer (every frame_every s
 * of simulated time; nothing without one).  m must outlive the run. */
int pack_watch(dem_world *w, const pack_monitor *m, core_error *err);
/* The highest z + r of the bed's grains: those touching another grain or
 * the floor, so that a grain in flight or rolling round the wall is left
 * out (all grains when none touches; 0 without any). */
double pack_top_of_bed(const dem_world *w);
/* The bed height (dem_world_bed_height: the mean over cells of side `cell`
 * inside the container of the highest z + r) of the same grains. */
double pack_bed_height(const dem_world *w, double R, double cell);
/* Copy the world's particles into s (fraction = group, box = bounds). */
int pack_spheres_of_world(const dem_world *w, pack_spheres *s, core_error *err);
/* A world for the pour options: their engine settings, one material of the
 * given density for the grains (id in *mid) and the same without cohesion
 * for the walls, the floor z = 0 and the container cylinder. */
int pack_world_open(const pack_pour_options *o, double density, dem_world **w, int *mid,
                    core_error *err);
/* The time step: the engine's default, or o->dt when set. */
int pack_world_dt(dem_world *w, const pack_pour_options *o, dem_timestep_info *ti, core_error *err);
/* The step of a sample whose smallest grain has radius rmin (material
 * mid), set before its grains are placed: the engine's default for it, or
 * o->dt when set (refused above the safe limit); then the monitor's
 * frames are installed. */
int pack_world_dt_for(dem_world *w, const pack_pour_options *o, double rmin, int mid,
                      dem_timestep_info *ti, core_error *err);
/* One block of settle_every steps between the checks of the settling and
 * compaction loops, after a stop request is honoured. */
int pack_step_block(dem_world *w, const pack_pour_options *o, uint64_t *steps, core_error *err);
/* Step until settled (v_eq < settle_speed after settle_tmin more seconds);
 * fails after max_time simulated seconds.  *steps is increased. */
int pack_settle(dem_world *w, const pack_pour_options *o, uint64_t *steps, core_error *err);
/* pack_settle, raising *speed_max to the fastest grain's speed (m/s) at
 * every check; NULL: pack_settle. */
int pack_settle_tracking(dem_world *w, const pack_pour_options *o, uint64_t *steps,
                         double *speed_max, core_error *err);
/* ---- resumable protocols (resume.c) -------------------------------------- */

#define PACK_MAX_FRAMES 16

/* A resumable function's state on the cursor's stack. */
typedef struct pack_frame {
    int kind;  /* PACK_FRAME_* of its owner */
    int phase; /* how far it got; 0: it has just begun */
    double t0; /* simulated time its current phase began */
    double d[6];
    int64_t i[6];
    uint64_t u[6]; /* counters; u[0] often a running step count */
    size_t nbytes; /* variable data */
    unsigned char *bytes;
} pack_frame;

enum {
    PACK_FRAME_SFT = 1,
    PACK_FRAME_POUR,
    PACK_FRAME_SETTLE,
    PACK_FRAME_CLOUD,
    PACK_FRAME_RAIN,
    PACK_FRAME_TUBE,
    PACK_FRAME_LAYERS,
    PACK_FRAME_COMPACT,
    PACK_FRAME_HOLD,
    PACK_FRAME_DRIVE,
    PACK_FRAME_UNLOAD,
    PACK_FRAME_STEPS,
    PACK_FRAME_METHOD
};

/* The pour's phases (its frame's phase, pour.c): 1 depositing, 2 deposited
 * (compacting), 3 compacted (unloading), 4 unloaded. */
enum { POUR_DEPOSIT = 1, POUR_DEPOSITED, POUR_COMPACTED, POUR_UNLOADED };

struct pack_cursor {
    pack_frame fr[PACK_MAX_FRAMES];
    int depth;        /* frames in use */
    int restored;     /* frames that came from a checkpoint and are not yet entered */
    dem_world *world; /* the checkpoint's world, until the pour takes it */
    /* For pack_report only (never saved in a checkpoint, never read by a
     * protocol): set by pack_sft and pack_pour as they begin. */
    size_t sft_steps;                     /* 0 outside an SFT */
    double sft_weight[PSD_MAX_FRACTIONS]; /* step k + 1's share of the SFT, summing to 1 */
    size_t pour_n;                        /* grains of the pour now */
    int pour_compacts, pour_unloads;      /* its compaction and unloading are on */
    double settle_vmax, settle_progress;  /* of the settling loop now (pack_note_settle) */
    int settle_phase;                     /* the pour's phase it belongs to */
    double reported;                      /* the last fraction reported */
};

pack_cursor *pack_cursor_create(void);
void pack_cursor_destroy(pack_cursor *c);
/* Enter a frame of this kind: the restored one at this depth while resuming
 * (an error when its kind differs: the checkpoint is not this run's), else a
 * fresh one.  NULL with err set on failure. */
pack_frame *pack_enter(pack_cursor *c, int kind, core_error *err);
void pack_leave(pack_cursor *c);
/* Make the frame's variable data at least n bytes (new bytes zero). */
int pack_frame_bytes(pack_frame *f, size_t n, core_error *err);
/* Non-zero while frames below the current depth are still to be entered
 * from a checkpoint. */
int pack_resuming(const pack_cursor *c);
/* The world the checkpoint restored (the caller owns it), or NULL. */
dem_world *pack_cursor_take_world(pack_cursor *c);
/* A safe point: when the monitor says a checkpoint is due, the frames in use
 * and the world go to its checkpoint callback. */
int pack_safe_point(pack_cursor *c, const pack_monitor *m, const dem_world *w, int force,
                    core_error *err);
/* Report how far the protocol has got (pack_progress) to the monitor's
 * report callback, or its fraction to progress when report is NULL; called
 * by pack_safe_point and when a pour's phase ends.  Reads the cursor and the
 * world, changes neither (but the cursor's reporting fields). */
void pack_report(pack_cursor *c, const pack_monitor *m, const dem_world *w);
/* For pack_report: a settling loop (settle, hold or drive the plate) has
 * begun (begin) or measured v_eq against its target speed; its progress is
 * log(v_max / v_eq) / log(v_max / target), v_max the largest v_eq since it
 * began.  Reporting only. */
void pack_note_settle(pack_cursor *c, int begin, double veq, double target);
/* The stop request honoured at a safe point: a checkpoint (when the monitor
 * takes them), then CORE_EINTR. */
int pack_stop_here(pack_cursor *c, const pack_monitor *m, const dem_world *w, core_error *err);
/* Restore a cursor from a checkpoint's buffer (frames, and the world for
 * pack_cursor_take_world). */
int pack_cursor_load(pack_cursor *c, const void *buf, size_t len, core_error *err);

/* A frame for a function that may run without a cursor (layered.c): on
 * the cursor, or the caller's local one; pack_frame_done gives it back. */
pack_frame *pack_frame_of(pack_cursor *c, pack_frame *local, int kind, core_error *err);
void pack_frame_done(pack_cursor *c, pack_frame *f);

/* Append " (hint)" to the message err already holds (what helps), keeping
 * its code; returns rc. */
int pack_hint(core_error *err, int rc, const char *fmt, ...) __attribute__((format(printf, 3, 4)));

/* ---- deposition methods (deposit.c's registry, one file each) ------------ */

/* What a deposition method works on: a world with its floor and container
 * (and whatever bed is in it already), the grains to place and the options.
 * The method leaves them settled in the container (pack_settle). */
typedef struct pack_deposit_ctx {
    dem_world *w;
    const pack_pour_options *o;
    const pack_deposition *d; /* o->deposition, or a layer's own copy */
    int mid;                  /* material of the grains */
    size_t n;                 /* the grains: radii (m) and fractions */
    const double *r;
    const int *frac;
    uint64_t stream; /* RNG sub-stream of this deposition */
    double dmax;     /* m, D_max of the sample (cells of the bed height) */
    double rmax;     /* m, the largest radius in the whole sample */
    double density;  /* kg/m^3 */
    uint64_t *steps; /* increased by the steps taken */
    pack_deposit_stats *stats;
} pack_deposit_ctx;

typedef struct pack_deposit_method {
    const char *name;
    const char *summary; /* one line, for the docs and messages */
    int (*run)(pack_deposit_ctx *c, core_error *err);
} pack_deposit_method;

const pack_deposit_method *pack_deposit_find(const char *name);
/* Place and settle the context's grains with its method (c->d->method). */
int pack_deposit_run(pack_deposit_ctx *c, core_error *err);

/* Helpers of the methods (deposit.c). */
/* The grains' indices in a random order (stream of c): a stream or a rain of
 * the mixture, as LIGGGHTS pour/dev draws from its distribution template. */
int pack_deposit_shuffled(const pack_deposit_ctx *c, uint64_t sub, size_t **order, core_error *err);
/* Insert grains idx[0..m) (idx NULL: 0..m) in the region (the engine's
 * random placement without overlap, largest first), every one moving down
 * at v0 m/s; *mass is increased by the mass placed.  placed NULL: all or
 * an error; else what fits is placed and placed[k] says which. */
int pack_deposit_batch(pack_deposit_ctx *c, const dem_insert_spec *region, const size_t *idx,
                       size_t m, double v0, unsigned char *placed, double *mass, core_error *err);
/* A rain of the grains in random order (stream and pluviation): a batch
 * every `interval` s into the region (above_surface: its bottom that far
 * above the bed surface at each batch), so that the mass placed follows
 * rate x t to within half a grain while the region has room; grains that
 * find none wait for the next batch (a warning in the run's log, and
 * stats->mass_lag_max records the largest lag). */
typedef struct pack_rain {
    dem_insert_spec region;
    double rate;     /* kg/s */
    double interval; /* s between batches */
    double velocity; /* start speed downwards, m/s */
    int above_surface;
    double above_surface_by; /* m */
    uint64_t sub;            /* sub-stream of the grain order */
} pack_rain;
int pack_deposit_rain(pack_deposit_ctx *c, const pack_rain *rain, core_error *err);
/* A method's frame for a rain: phase 0 the rain; 1, with fall >= 0 only,
 * fall s more (in blocks of 20 steps) for the last grains to land; then the
 * bed settles (pack_deposit_settle). */
int pack_deposit_rain_settle(pack_deposit_ctx *c, const pack_rain *rain, double fall,
                             core_error *err);
/* A rain's batches must fit its region: rate kg/s every dtb s into volume
 * m^3 at the grains' density must stay within the solid fraction fill, else
 * CORE_EINVAL: "deposition.<method>: ... into <into> ...: <helps> helps". */
int pack_rain_fits(const pack_deposit_ctx *c, const char *method, double rate, double dtb,
                   double volume, double fill, const char *into, const char *helps,
                   core_error *err);
/* The total volume (m^3) of the context's grains and, in *rmax, the largest
 * radius among them. */
double pack_deposit_volume(const pack_deposit_ctx *c, double *rmax);
/* An insertion region for the context's grains: the coaxial cylinder of
 * radius R from z = lo to hi, the job's seed and c's stream. */
void pack_deposit_cylinder(const pack_deposit_ctx *c, double R, double lo, double hi,
                           dem_insert_spec *ins);
/* The surface of the bed: mean over D_max cells inside the container of the
 * highest z + r among grains slower than v_rest m/s (0 without any, or
 * unless R, cell > 0), so that grains still falling do not count: the
 * dem_bed_height_of of those grains. */
double pack_bed_surface(const dem_world *w, double R, double cell, double v_rest);
/* The fastest grain's speed, m/s. */
double pack_speed_max(const dem_world *w);
/* Why a bed does not settle, for an error message: the most energetic grain
 * (id, size, speed, where) and the job-file knobs that help. */
const char *pack_unsettled_why(const dem_world *w, double settle_speed, char *buf, size_t size);
/* Step nsteps in blocks of `block`, keeping stats->impact_speed_max. */
int pack_deposit_step(pack_deposit_ctx *c, uint64_t nsteps, uint64_t block, core_error *err);
/* pack_settle for a deposition, keeping stats->impact_speed_max at every
 * check. */
int pack_deposit_settle(pack_deposit_ctx *c, core_error *err);
/* Steps for a stretch of simulated time (at least 1). */
uint64_t pack_steps_for(const dem_world *w, double seconds);
/* The time for a grain starting at v0 downwards to fall h under gravity g. */
double pack_fall_time(double h, double v0, double g);

/* ---- compaction (compact.c) ------------------------------------------------ */

/* Compaction by o->compaction's method: a disc plate placed on the highest
 * particle (displacement: `start` above it).  The plate stays in the
 * world; *plate_id (may be NULL) is its wall id, *plate_stress the stress on
 * it at the end and *travel (may be NULL) how far it moved down (m). */
int pack_compact(dem_world *w, const pack_pour_options *o, int mid, double rmax, double density,
                 double *plate_stress, int *plate_id, double *travel, uint64_t *steps,
                 core_error *err);
/* Unloading: the plate lifted off (stress: its servo target set to 0, so it
 * rises until it no longer presses; displacement: removed) and the bed
 * settled (plate stress below the tolerance times the compaction stress,
 * v_eq below settle_speed); fails after max_time simulated seconds. */
int pack_unload(dem_world *w, const pack_pour_options *o, int plate_id, uint64_t *steps,
                core_error *err);

/* The end of a pour: sim_time, bed height, porosity, layer porosities and
 * their COV, the final spheres, ANNP and coordination into res. */
int pack_pour_measure(dem_world *w, const psd *p, const pack_pour_options *o, pack_pour_result *res,
                      core_error *err);

#endif
