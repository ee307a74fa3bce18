/*
 * sched_int.h - what the files of src/sched share and nobody else sees: the
 * plan's layout, the sink's layout, the result-file format, and the worker.
 */
#ifndef SUFFSIM_SCHED_INT_H
#define SUFFSIM_SCHED_INT_H

#include "sched.h"

#include <sys/types.h>

typedef struct plan_run {
    char id[SCHED_ID_LEN + 1];   /* shortened SHA-256 of json */
    char cell[SCHED_ID_LEN + 1]; /* the same without `seed`: runs that differ only in seed */
    io_node *params;             /* owned by the plan's doc (or own_doc) */
    io_doc *own_doc;             /* replay plans: one document per run */
    char *json;                  /* canonical JSON of params */
    uint64_t seed;
    const sched_job_type *type;
} plan_run;

struct sched_plan {
    io_doc *doc; /* the job document (NULL for a replay plan) */
    char *study;
    char *job_path;
    char *job_text;
    char job_hash[65]; /* SHA-256 of job_text */
    plan_run *runs;
    size_t n;
};

/* One metric or cell as the worker recorded it (result.c). */
typedef struct sched_metric {
    char *name;
    char *unit;
    double value;
    double rel_tol;
} sched_metric;

typedef struct sched_cellrec {
    char *table;
    long row;
    char *column;
    double value;
    char *text; /* NULL: a number */
} sched_cellrec;

/* A run's outcome as written to <id>.result and merged into the store. */
typedef struct sched_result {
    char status[16]; /* done, failed, interrupted */
    char *error;     /* NULL when done */
    double wall_s, cpu_s;
    double start_epoch, end_epoch;
    long long particles, steps;
    char *h5_path; /* NULL: no HDF5 file */
    sched_metric *metrics;
    size_t nmetrics, capmetrics;
    sched_cellrec *cells;
    size_t ncells, capcells;
} sched_result;

void sched_result_init(sched_result *r);
void sched_result_free(sched_result *r);
int sched_result_add_metric(sched_result *r, const char *name, double value, const char *unit,
                            double rel_tol);
int sched_result_add_cell(sched_result *r, const char *table, long row, const char *column,
                          double value, const char *text);
/* Write to path via path.tmp.<pid> and rename; read back. */
int sched_result_write(const sched_result *r, const char *path, core_error *err);
int sched_result_read(const char *path, sched_result *r, core_error *err);
/* The same in memory: the text (malloc'd, free it) and back. */
int sched_result_to_text(const sched_result *r, char **text, size_t *len);
int sched_result_from_text(const char *text, size_t len, const char *name, sched_result *r,
                           core_error *err);

/* Merge a result file's content into the store as run id's outcome (one
 * transaction: its earlier metrics and cells replaced); res_path is
 * recorded as runs.result_path (scheduler.c). */
int sched_result_merge(io_store *st, const char *id, const sched_result *r, const char *res_path,
                       core_error *err);
/* Record the plan's study and runs (new runs pending), one transaction. */
int sched_plan_record(io_store *st, const sched_plan *plan, core_error *err);

/* Run argv (argv[0] looked up on PATH) with stdin from /dev/null, its
 * stdout and stderr captured (NUL-terminated, each cut at about 64 KiB);
 * *status is its waitpid status.  CORE_EINVAL when argv[0] is not found,
 * CORE_EIO when it could not be started (spawn.c). */
int sched_spawn_capture(char *const argv[], core_buf *out, core_buf *errout, int *status,
                        core_error *err);

/* ---- the Slurm back end's submissions (collect.c) ---- */

/* One submission: <results>/<study>/slurm/<NNN>/ with runs.tsv (line k:
 * the run of task k), array_id (written once sbatch accepted the array). */
typedef struct sched_slurm_sub {
    int num;
    char array_id[32]; /* "" when it never reached Slurm */
    char dir[1024];
    /* squeue's answer, asked once per collect/status */
    int asked, ok;
    long *tasks;        /* task indices Slurm still has */
    char (*states)[16]; /* their states (PENDING, RUNNING, ...) */
    size_t ntasks;
} sched_slurm_sub;

/* Where a run was last submitted. */
typedef struct sched_slurm_ref {
    char id[SCHED_ID_LEN + 1];
    size_t sub; /* index into subs */
    long task;
} sched_slurm_ref;

typedef struct sched_slurm_index {
    sched_slurm_sub *subs; /* ascending num */
    size_t nsubs;
    sched_slurm_ref *refs; /* sorted by id; the newest submission per id */
    size_t nrefs;
    char squeue_error[256];
} sched_slurm_index;

int sched_slurm_index_load(const char *results_dir, const char *study, sched_slurm_index *ix,
                           core_error *err);
const sched_slurm_ref *sched_slurm_index_find(const sched_slurm_index *ix, const char *id);
/* State of a task as squeue tells it: "" when Slurm no longer has it, NULL
 * when squeue could not be asked (ix->squeue_error says why). */
const char *sched_slurm_task_state(sched_slurm_index *ix, size_t sub, long task);
void sched_slurm_index_free(sched_slurm_index *ix);
/* sched_collect with the lock held and the store open. */
int sched_collect_locked(io_store *st, const char *results_dir, const char *study,
                         const char *array_done, sched_collect_summary *sum, core_error *err);

/* The sink a worker hands to the job type. */
struct sched_sink {
    sched_result *result;
    const char *h5_path; /* final path of the run's HDF5 file */
    struct io_h5run *h5; /* opened on first bulk write */
    const char *run_id;
    const char *study;
    const char *params_json;
    int progress_fd;      /* -1: none */
    double last_progress; /* wall time of the last progress message */
    volatile int *stop;   /* set by the worker's signal handler */
    int error;            /* first bulk-write failure, reported at the end */
    core_error h5err;
    const char *dump_path; /* final path of the text dump, NULL: none wanted */
    struct io_dump *dump;  /* opened on the first frame */
    /* checkpoints (checkpoint.c) */
    const char *ckpt_path; /* <id>.ckpt, NULL: none */
    double ckpt_every;     /* s of wall time between checkpoints; 0: only when stopped */
    double ckpt_last;      /* wall time of the last one (or of the start) */
    unsigned ckpt_serial;  /* of the last one written or read */
    unsigned ckpts;        /* written by this process */
    int resumed;           /* the run went on from a checkpoint */
};

/* An empty sink collecting into r (initialised here): no files, no progress
 * messages (progress_fd -1), no stop flag, no checkpoints. */
void sched_sink_init(sched_sink *s, sched_result *r);

/* Is a checkpoint due (ckpt_every elapsed)? */
int sched_sink_checkpoint_due(const sched_sink *s);
/* Write the run's checkpoint: the sink's records and snapshots, the job
 * type's state (job) and the protocol's (pack); progress is a line for
 * `suffsim status`. */
int sched_sink_checkpoint(sched_sink *s, const void *pack, size_t plen, const void *job,
                          size_t jlen, const char *progress, core_error *err);
/* Before a run: restore the sink from the run's checkpoint, if there is one
 * that this build wrote for this run; *pack and *job (malloc'd, NULL when
 * there is none) are the states to go on from.  A checkpoint that cannot be
 * used is reported in the log, removed, and the run starts over. */
int sched_sink_resume(sched_sink *s, void **pack, size_t *plen, void **job, size_t *jlen,
                      core_error *err);
/* Remove the run's checkpoint and its snapshots (a run that ended). */
void sched_sink_checkpoint_clear(sched_sink *s);

/* The fork server (forkserver.c): forks one worker per run on request. */
typedef void (*sched_fs_child_fn)(void *ctx, size_t run, int event_fd); /* never returns */
typedef void (*sched_fs_event_fn)(void *ctx, char kind, size_t run, const char *arg);
typedef struct sched_fs {
    pid_t pid;
    int cmd_fd; /* commands to the server */
    int ev_fd;  /* events from the server and the workers (non-blocking) */
    char buf[4096];
    size_t blen;
} sched_fs;
/* close_fd (>= 0) is closed in the server: the scheduler's lock file. */
int sched_fs_start(sched_fs *fs, int close_fd, sched_fs_child_fn child, void *ctx, core_error *err);
int sched_fs_launch(sched_fs *fs, size_t run, core_error *err);
/* Handle every complete event line available; -1 when the pipe is at EOF. */
int sched_fs_read(sched_fs *fs, sched_fs_event_fn fn, void *ctx);
void sched_fs_stop(sched_fs *fs);
/* The run index the worker's progress lines carry (worker.c). */
extern long sched_worker_progress_run;
/* Set by the worker's signal handler: the run stops at its next check and
 * writes a checkpoint (worker.c). */
extern volatile int sched_worker_stop;
/* Where the worker writes its progress lines, -1 for none (worker.c). */
extern int sched_worker_progress_fd;

/* Exit statuses of a worker process; the scheduler reads them when a worker
 * left no result file. */
enum {
    SCHED_WORKER_DONE = 0,    /* the run finished (its result says how) */
    SCHED_WORKER_FAILED = 1,  /* an error the result file could not hold */
    SCHED_WORKER_STOPPED = 4, /* stopped by a signal (CORE_EINTR): interrupted */
    SCHED_WORKER_NO_FILES = 5 /* could not write its files (CORE_EIO): interrupted */
};

/* Create the directories of a path (mkdir -p of its dirname when file):
 * core_mkdirs. */
int sched_mkdirs(const char *path, int is_file, core_error *err);

/* The criteria job's assessment of the run's psd as given (before any
 * truncation for a simulation): metrics and the packing_model table
 * (job_criteria.c).  The DEM job types call it when the job has a
 * `criteria` block. */
int sched_criteria_record(const sched_run_ctx *ctx, sched_sink *sink, core_error *err);
/* The packing model (section 6.3) of the run's psd as given, before any
 * truncation: *p the psd assessed (job_criteria.c). */
int sched_soil_model(const sched_run_ctx *ctx, psd *p, psd_pm_result *r, core_error *err);

/* ---- parameter tables (bind.c) ------------------------------------------------- */

typedef enum jb_kind {
    JB_NUM,  /* double, times scale */
    JB_INT,  /* int */
    JB_U64,  /* uint64_t */
    JB_BOOL, /* int 0/1 */
    JB_NOT,  /* int: 1 when the boolean is false (dem.rotation -> no_rotation) */
    JB_STR   /* const char *, owned by the run's parameters or the schema */
} jb_kind;

#define JB_OPTIONAL 1u /* no schema default: absent keeps the struct's value */

typedef struct jb_param {
    const char *path; /* job-file path, "dem.settle_speed" */
    jb_kind kind;
    size_t offset; /* offsetof in the options struct */
    double scale;  /* job-file unit to SI (0 = 1) */
    unsigned flags;
} jb_param;

/* The job schema (loaded once per process). */
const io_schema *jb_schema(core_error *err);
/* Fill the struct at out from the run's parameters by the table: each
 * value, or the schema's default where the job does not give it. */
int jb_bind(const io_node *params, const jb_param *table, size_t n, void *out, core_error *err);

/* material.profile (profiles.c): the profile's material keys filled into
 * the run's material block where it lacks them. */
int sched_material_profile(io_doc *doc, io_node *params);

#endif
