/*
 * sched.h - the public interface of suffsim's run engine.
 *
 * A job file describes a study; sched expands its `sweep` block into runs
 * (a plan), gives every run a deterministic id (the shortened SHA-256 of the
 * canonical JSON of its fully resolved parameters), runs each one in its own
 * worker process and records the outcome in the SQLite results store and the
 * run's HDF5 file (both in io).
 *
 * Two sides:
 *   - job types (synthetic, criteria; later pa, sft, mfba, lattice) are
 *     entries of a registry, found by the job file's `type`.  A job type is a
 *     run function that gets the resolved parameters, the seed and an RNG,
 *     and a result sink.  It never opens files or prints: what it computes
 *     goes to the sink, what it says goes to core_log (the worker sends the
 *     log to the run's log file).
 *   - the scheduler: sched_plan_load, sched_run, sched_run_one.
 *
 * Crash safety: a worker never touches the database.  It writes the run's
 * HDF5 file (temporary name, renamed when complete) and then a small result
 * file <results>/<study>/<run-id>.result (also renamed into place); the
 * scheduler merges that file into the database in one transaction.  So a
 * `kill -9` of anything at any moment leaves either the old state or the new
 * one, and a result file that was written but not merged is merged by the
 * next `suffsim run` (or by `suffsim run-task`'s caller, for cluster back
 * ends).
 */
#ifndef SUFFSIM_SCHED_H
#define SUFFSIM_SCHED_H

#include "core.h"
#include "io.h"

#include <stddef.h>
#include <stdint.h>

/* ---- the result sink (what a job type writes to) -------------------------- */

typedef struct sched_sink sched_sink;

/* A scalar result (SI unit or "verdict", "%", "1" ...).  rel_tol is the
 * relative difference `suffsim replay` accepts (0: bit for bit).  A metric
 * name may be given once per run (CORE_EEXIST otherwise). */
int sched_sink_metric(sched_sink *s, const char *name, double value, const char *unit);
int sched_sink_metric_tol(sched_sink *s, const char *name, double value, const char *unit,
                          double rel_tol);

/* One cell of a structured result: row `row` of table `table`, column
 * `column`, a number (text NULL) or a text (value ignored).  The tables the
 * database knows by name (docs/database.md: sft_steps, ch_sections, ...) get
 * views over them; any other name is stored the same way. */
int sched_sink_cell(sched_sink *s, const char *table, long row, const char *column, double value,
                    const char *text);

/* Bulk data for the run's HDF5 file (created on the first call).  path is an
 * HDF5 path below the root ("/series/energy"); dims[ndims] row-major. */
int sched_sink_dataset(sched_sink *s, const char *path, int ndims, const size_t *dims,
                       const double *data);
int sched_sink_dataset_u8(sched_sink *s, const char *path, int ndims, const size_t *dims,
                          const uint8_t *data);

/* One saved frame of particles: /frames/<index>/{position (n x 3), radius,
 * fraction, velocity (n x 3), contacts}; velocity and contacts may be NULL.
 * Frames are listed in the XDMF file beside the HDF5 file.  With
 * `output.dump: liggghts` the frame also goes to <id>.dump (io_dump). */
typedef struct sched_frame {
    double time;            /* s */
    size_t n;               /* particles */
    const double *position; /* 3n, m */
    const double *radius;   /* n, m */
    const int *fraction;    /* n, 0-based fraction index */
    const double *velocity; /* 3n, m/s, or NULL */
    const int *contacts;    /* n, or NULL */
    uint64_t step;          /* the engine's step (the dump's TIMESTEP) */
    const uint64_t *id;     /* n, 0-based particle ids, or NULL (0..n-1) */
    const double *box;      /* lo[3] then hi[3], or NULL: the spheres' bounding box */
    const int *periodic;    /* [3], or NULL: none */
} sched_frame;
int sched_sink_frame(sched_sink *s, const sched_frame *frame);

/* Particle count and steps of the run (runs.particles, runs.steps). */
void sched_sink_counts(sched_sink *s, long long particles, long long steps);
/* Progress of the run in [0, 1], shown by the scheduler for long runs. */
void sched_sink_progress(sched_sink *s, double fraction);
/* The same with what people read besides: the phase ("step 2 of 3:
 * settle"; NULL or "" none), the simulated time in s and the particle-steps
 * done (< 0: not known), which the scheduler's ETA is made of. */
void sched_sink_report(sched_sink *s, double fraction, const char *phase, double sim_time,
                       double particle_steps);
/* Non-zero once the run should stop (Ctrl-C, time limit): the job type then
 * returns CORE_EINTR as soon as it can, and the run is recorded interrupted. */
int sched_sink_should_stop(const sched_sink *s);

/* ---- job types ---------------------------------------------------------------- */

/* What a run function is given.  params is the whole resolved job (sweep
 * values set, every default filled in), owned by doc; the seed is
 * params.seed; rng is stream 0 of that seed (derive more streams with
 * core_rng_init(&r, ctx->seed, core_rng_substream(0, label))). */
typedef struct sched_run_ctx {
    const io_doc *doc;
    const io_node *params;
    uint64_t seed;
    core_rng *rng;
    const char *run_id;
    const char *study;
    /* A run that goes on from its checkpoint (job types that take them: pa,
     * sft): the protocol's state for pack_monitor.resume_from, and the job
     * type's own (its time series); NULL otherwise. */
    const void *resume_pack;
    size_t resume_pack_len;
    const void *resume_job;
    size_t resume_job_len;
} sched_run_ctx;

/* Returns CORE_OK (the run is done), CORE_EINTR (stopped on request) or
 * another CORE_E* code with err filled (the run failed). */
typedef int (*sched_run_fn)(const sched_run_ctx *ctx, sched_sink *sink, core_error *err);
/* What the run would reject for its input, found without running it: every
 * problem pushed to errs, located in the job file where it can be (the
 * plan calls it for every run whose parameters pass the schema, so that
 * `suffsim validate` and `run --dry-run` report it).  ctx has doc, params
 * and seed only (no rng, no sink).  Returns CORE_OK or CORE_EINVAL. */
typedef int (*sched_check_fn)(const sched_run_ctx *ctx, core_errlist *errs);

typedef struct sched_job_type {
    const char *name;         /* the job file's `type` */
    const char *summary;      /* one line */
    const char *schema_block; /* the job property holding its parameters, or NULL */
    sched_run_fn run;
    /* The top-level blocks the type reads (NULL-terminated, or NULL): the
     * plan makes the ones a job leaves out, so that every schema default
     * of them is in the run's parameters and its id ("measure: {}" and no
     * measure block are the same run). */
    const char *const *blocks;
} sched_job_type;

/* The registry (jobtypes.c): NULL-terminated, and lookup by name. */
extern const sched_job_type *const sched_job_types[];
const sched_job_type *sched_job_type_find(const char *name);
/* A job type's input check (jobtypes.c lists them), or NULL: the schema
 * and the psd say it all. */
sched_check_fn sched_job_check_find(const char *name);

/* ---- plans: a study's runs ------------------------------------------------------- */

typedef struct sched_plan sched_plan;

/* Load a job file, validate it, expand its sweep, resolve and hash every run.
 * A psd `file:` include is inlined into the parameters, so a run is
 * self-contained (and its id changes when the soil file does).  Every error
 * of every sweep point is reported (the schema, the psd, the job type's
 * check), each once: an error of some points only names them ("sweep point
 * 2 of 4: a = 1, b = 2"), one of every point says so. */
int sched_plan_load(const char *job_path, sched_plan **out, core_errlist *errs);
/* A plan from stored runs (replay): ids and canonical parameter JSON texts.
 * Fails if a text does not hash to its id. */
int sched_plan_from_params(const char *study, size_t n, const char *const *ids,
                           const char *const *params_json, sched_plan **out, core_error *err);
void sched_plan_free(sched_plan *plan);

const char *sched_plan_study(const sched_plan *plan);
const char *sched_plan_job_path(const sched_plan *plan); /* "" for a replay plan */
const char *sched_plan_job_text(const sched_plan *plan); /* "" for a replay plan */
size_t sched_plan_count(const sched_plan *plan);
const char *sched_plan_run_id(const sched_plan *plan, size_t i);
const io_node *sched_plan_run_params(const sched_plan *plan, size_t i);
/* Canonical JSON of run i's parameters (owned by the plan). */
const char *sched_plan_run_json(const sched_plan *plan, size_t i);
/* Index of a run id (a unique prefix of at least 6 characters is enough),
 * or -1. */
long sched_plan_find(const sched_plan *plan, const char *id);

#define SCHED_ID_LEN 16 /* hex characters of a run id */

/* ---- running ---------------------------------------------------------------------- */

/* A running run as its worker last reported it (sched_sink_report). */
typedef struct sched_run_progress {
    const char *id;
    double elapsed_s;      /* wall time since it started */
    double fraction;       /* in [0, 1], never decreasing; < 0 when it reports none */
    const char *phase;     /* "step 2 of 3: settle"; "" when it reports none */
    double sim_time;       /* simulated time, s; < 0 when not known */
    double particle_steps; /* done so far; < 0 when not known */
} sched_run_progress;

/* The scheduler's state, passed to the progress callback whenever a run
 * starts or ends and about every 0.2 s while runs go on; the CLI renders it
 * (a live line on a terminal, periodic plain lines otherwise). */
typedef struct sched_progress {
    size_t total;    /* runs considered */
    size_t skipped;  /* already done */
    size_t queued;   /* to be run in this session */
    size_t finished; /* of the queued ones: done + failed + interrupted */
    size_t done, failed, interrupted, running;
    double elapsed_s;
    /* from particle-steps where the runs report them (DEM runs): the work
     * left (the running runs' by their fractions, each run still to start
     * as the mean of the runs done in this session, else of the running
     * ones' estimates) over the rate per worker; else from run counts */
    double eta_s;          /* < 0: not known yet */
    double fraction;       /* of this session's work by particle-steps, never
                            * decreasing; < 0: not known */
    double particle_steps; /* done in this session, finished and running runs */
    size_t nruns;          /* the running runs, longest-running first */
    const sched_run_progress *runs;
    const char *long_id;  /* the longest-running run now (NULL: none) */
    double long_fraction; /* its progress in [0, 1], < 0 when it reports none */
    double long_elapsed_s;
    int final; /* the last call */
} sched_progress;
typedef void (*sched_progress_fn)(const sched_progress *p, void *ctx);

typedef struct sched_options {
    int jobs;                   /* worker processes; 0 = all cores */
    const char *db_path;        /* results/suffsim.db */
    const char *results_dir;    /* results */
    int retry_failed;           /* re-run failed runs too */
    int rerun_stale;            /* re-run done runs made by another version/commit */
    sched_progress_fn progress; /* NULL: none */
    void *progress_ctx;
    const size_t *only; /* run only these plan indices (NULL: all) */
    size_t nonly;
} sched_options;
#define SCHED_OPTIONS_INIT                                                                         \
    {                                                                                              \
        0, "results/suffsim.db", "results", 0, 0, NULL, NULL, NULL, 0                              \
    }

typedef struct sched_summary {
    size_t total;                     /* runs in the plan (or in `only`) */
    size_t skipped;                   /* already done */
    size_t done, failed, interrupted; /* of the runs started now */
    size_t invalid;                   /* of the failed ones: for their input (status invalid) */
    size_t merged;                    /* result files of an earlier session merged */
    size_t stale;                     /* done runs of another version (skipped or re-run) */
    int stopped;                      /* a stop was requested (SIGINT/SIGTERM) */
    char first_error[1400];           /* first line of the first failed or
                                         interrupted run's error ("" if none) */
} sched_summary;

/* A run that failed for its input (the job type's CORE_EINVAL: what the
 * plan's checks did not see) is recorded with the status "invalid":
 * deterministic, so --retry-failed cannot help it (a fixed job file gives
 * new runs).  sched_summary.failed counts it too (invalid is the part of
 * failed that is for the input), the exit status is 1 as for a failed
 * run, and --retry-failed runs it again (a newer suffsim may accept it). */

/* Run the plan: record the study and its runs, skip finished ones, run the
 * rest on opt->jobs workers.  Returns CORE_OK when the scheduling itself
 * worked (runs may have failed: see sum), CORE_EINTR when stopped,
 * CORE_EEXIST when another scheduler holds the database. */
int sched_run(const sched_plan *plan, const sched_options *opt, sched_summary *sum,
              core_error *err);

/* Run plan index i in this process (the worker body, and `suffsim run-task`):
 * writes <results>/<study>/<id>.h5 (+ .xdmf) when the job writes bulk data,
 * the log <id>.log and the result file <id>.result.  Returns the run's own
 * outcome code (CORE_OK: done). */
int sched_run_one(const sched_plan *plan, size_t i, const char *results_dir, core_error *err);

/* Paths of a run's files (buffers of size >= 1024). */
/* The progress line of a run's checkpoint file <results>/<study>/<id>.ckpt
 * (phase, step, simulated time, particles): 0, or -1 when there is none. */
int sched_checkpoint_progress(const char *path, char *progress, size_t size);
void sched_run_path(const char *results_dir, const char *study, const char *id, const char *ext,
                    char *buf, size_t size);

/* Ask a sched_run_one in progress in this process to stop, as the worker's
 * SIGTERM does: the job type sees sched_sink_should_stop and the run is
 * recorded interrupted.  Async-signal-safe (for `suffsim run-task`'s
 * handler: Slurm sends SIGTERM at a task's time limit). */
void sched_run_one_stop(void);

/* A plan of one run, read from a Slurm submission's runs file (slurm.c:
 * line k = the array's task k, "<run id> TAB <canonical parameters JSON>"):
 * the run at 0-based line `index` (id NULL), or the run `id` (a unique
 * prefix of at least 6 characters; index ignored).  The parameters must
 * hash to the id. */
int sched_plan_load_runs_file(const char *study, const char *path, long index, const char *id,
                              sched_plan **out, core_error *err);

/* ---- the Slurm back end (slurm.c, collect.c; docs/CLUSTER.md) ---------------------- */

/* What `suffsim collect` did (and what the submission's own collect did). */
typedef struct sched_collect_summary {
    size_t merged;                    /* result files merged now */
    size_t done, failed, interrupted; /* their outcomes */
    size_t lost;                      /* tasks that ended without a result: interrupted */
    size_t queued, running;           /* runs whose tasks Slurm still has */
    size_t unknown;                   /* running runs whose task Slurm could not be asked about */
    char squeue_error[256];           /* why, when unknown > 0 */
} sched_collect_summary;

/* Merge the result files of a study's submitted (running) runs into the
 * database, idempotently: a run is merged once, when its result file is
 * there; a run whose Slurm task has ended without one (time limit, scancel,
 * node failure) is recorded interrupted; a run whose task is still queued
 * or running stays running.  array_done (NULL: none) names an array job
 * known to have ended (the dependent collect job's own dependency), so its
 * tasks are not asked about.  Waits up to wait_s seconds for the
 * database's lock. */
int sched_collect(const char *db_path, const char *results_dir, const char *study,
                  const char *array_done, double wait_s, sched_collect_summary *sum,
                  core_error *err);

typedef struct sched_slurm_options {
    const char *db_path;     /* results/suffsim.db */
    const char *results_dir; /* results */
    const char *partition;   /* NULL: the cluster's default */
    const char *time_limit;  /* per task, sbatch --time syntax; NULL: the partition's */
    int max_parallel;        /* the array's %K throttle; 0: none */
    int retry_failed;        /* submit failed runs too */
    int rerun_stale;         /* submit done runs of another version/commit */
    int collect_job;         /* also submit the dependent `suffsim collect` job */
    const char *suffsim;     /* the binary tasks run; NULL: this one (/proc/self/exe) */
} sched_slurm_options;
#define SCHED_SLURM_OPTIONS_INIT                                                                   \
    {                                                                                              \
        "results/suffsim.db", "results", NULL, NULL, 0, 0, 0, 1, NULL                              \
    }

typedef struct sched_slurm_summary {
    size_t total;     /* runs in the plan */
    size_t done;      /* already done (not submitted) */
    size_t skipped;   /* failed (without retry_failed) or stale (without rerun_stale) */
    size_t active;    /* still queued or running from an earlier submission */
    size_t submitted; /* tasks of the new array */
    size_t stale;     /* done runs of another version (skipped or submitted) */
    sched_collect_summary collected; /* what was merged before submitting */
    char array_id[32];               /* "" when nothing was submitted */
    char collect_id[32];             /* the dependent collect job, "" when none */
    char dir[1024]; /* the submission's directory (scripts, runs file, Slurm logs) */
} sched_slurm_summary;

/* Submit the plan's runs that are not done as one Slurm job array: record
 * the study and its runs (as sched_run does), collect what earlier
 * submissions left, write <results>/<study>/slurm/<NNN>/{runs.tsv, task.sh,
 * collect.sh}, mark the runs running and `sbatch` them (argument vectors,
 * never a shell).  Nothing to submit is not an error (sum->submitted 0).
 * CORE_EINVAL when sbatch is missing or refuses the job (its message). */
int sched_slurm_submit(const sched_plan *plan, const sched_slurm_options *opt,
                       sched_slurm_summary *sum, core_error *err);

/* What Slurm says about a study's submitted runs (for `suffsim status`). */
typedef struct sched_slurm_state {
    size_t submissions;     /* submission directories */
    size_t submitted;       /* runs the database has as running (submitted, not collected) */
    size_t queued, running; /* of those, what squeue says */
    size_t ended;           /* of those, tasks that are over (not in squeue) */
    size_t uncollected;     /* of those, with a result file waiting for `suffsim collect` */
    size_t sacct_completed; /* of the ended ones, as sacct reports them (when it can) */
    size_t sacct_timeout, sacct_other;
    int squeue_ok; /* 0: squeue could not be asked (squeue_error says why) */
    char squeue_error[256];
    char last_array[32]; /* the newest submission's array job id */
} sched_slurm_state;

/* Read-only: the database through st (opened read-only is fine), the
 * submissions under results_dir, squeue and sacct. */
int sched_slurm_status(io_store *st, const char *results_dir, const char *study,
                       sched_slurm_state *out, core_error *err);

/* Take the database's lock file PATH.lock (flock, non-blocking) and write
 * "process PID on HOST" and, when study is not NULL, a second line "study
 * NAME" into it (`suffsim status` tells from it whose runs are live): CORE_EEXIST
 * when another process holds it, with its holder and `advice` (NULL: "wait for
 * it or use another --db") in the message.  `suffsim run`, collect and forget
 * take the same lock; *fd is closed to release it. */
int sched_db_lock(const char *db_path, const char *study, const char *advice, int *fd,
                  core_error *err);

/* ---- study archives and replay (archive_study.c) ------------------------------------ */

/* Write a study archive: <study>/manifest.json (SHA-256 and size of every
 * other member, suffsim version, git commit, compiler and flags, machine),
 * <study>/job.yaml (the job text recorded), <study>/study.db (the study's rows
 * of the database, as a SQLite file) and <study>/runs/<id>.{h5,xdmf} from
 * results_dir.  out_path is written under a temporary name and renamed. */
int sched_archive(const char *db_path, const char *results_dir, const char *study,
                  const char *out_path, size_t *nmembers, core_error *err);

typedef struct sched_replay_options {
    const char *archive;
    const char *into;     /* NULL: a new ./suffsim-replay-XXXXXX */
    long runs;            /* < 0: all done runs; else a random sample of this many */
    uint64_t sample_seed; /* of the sample */
    int jobs;             /* workers, 0 = all cores */
    sched_progress_fn progress;
    void *progress_ctx;
} sched_replay_options;
#define SCHED_REPLAY_OPTIONS_INIT                                                                  \
    {                                                                                              \
        NULL, NULL, -1, 1, 0, NULL, NULL                                                           \
    }

typedef enum sched_replay_verdict {
    SCHED_REPLAY_EQUAL = 0,  /* bit for bit */
    SCHED_REPLAY_WITHIN_TOL, /* within the metric's declared rel_tol */
    SCHED_REPLAY_DIFFERENT,
    SCHED_REPLAY_MISSING /* in one of the two only */
} sched_replay_verdict;

typedef struct sched_replay_metric {
    const char *run_id, *name, *unit;
    int has_old, has_new;
    double old_value, new_value, rel_tol;
    sched_replay_verdict verdict;
} sched_replay_metric;
typedef void (*sched_replay_fn)(const sched_replay_metric *m, void *ctx);

typedef struct sched_replay_summary {
    char dir[1024]; /* where it was extracted and re-run */
    char study[128];
    size_t runs, metrics;
    size_t count[4]; /* by verdict */
} sched_replay_summary;

/* Extract (refusing unsafe members), check the manifest, re-run the runs
 * into <dir>/replay.db and <dir>/results, and compare every metric; fn is
 * called for each.  CORE_OK when the replay ran (see the counts). */
int sched_replay(const sched_replay_options *opt, sched_replay_fn fn, void *ctx,
                 sched_replay_summary *sum, core_error *err);

#endif /* SUFFSIM_SCHED_H */
