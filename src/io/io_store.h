/*
 * io_store.h - stores: the SQLite results database, the HDF5/XDMF run files
 * (dumps, their checkpoints and their checks).
 */
#ifndef SUFFSIM_IO_STORE_H
#define SUFFSIM_IO_STORE_H

#include "core.h"

#include <limits.h>
#include <stddef.h>
#include <stdint.h>

/* ---- SQLite results store and HDF5 run files (owned by the run engine, issue 3) */

/* The results database (store.c; schema and views in docs/database.md).
 * Opened read-write it is created when absent and migrated forward to
 * IO_STORE_SCHEMA_VERSION (PRAGMA user_version); WAL mode, foreign keys on,
 * a busy timeout.  Opened read-only nothing is created or migrated and every
 * statement that could write is refused; an older version is read through
 * TEMP views with this version's definitions. */
#define IO_STORE_SCHEMA_VERSION 5
typedef struct io_store io_store;
int io_store_open(const char *path, int readonly, io_store **out, core_error *err);
void io_store_close(io_store *st);
int io_store_begin(io_store *st, core_error *err);
int io_store_commit(io_store *st, core_error *err);
void io_store_rollback(io_store *st);

/* A study: created or its job text and hash updated. */
int io_store_study_put(io_store *st, const char *name, const char *job_path, const char *job_text,
                       const char *job_hash, core_error *err);
/* Before the runs of the study's job are put: every run of the study loses
 * its position in the sweep (runs.idx NULL), so that the runs the job no
 * longer has (an earlier version's) are told from its own. */
int io_store_study_unindex(io_store *st, const char *name, core_error *err);
/* A planned run: inserted as pending unless the id is already there; its
 * idx set either way. */
typedef struct io_store_run {
    const char *id, *study, *job_type, *cell, *params_json;
    long long seed;
    long idx; /* position in the sweep */
} io_store_run;
int io_store_run_put(io_store *st, const io_store_run *run, core_error *err);
/* The state of a run: status ("" when absent), version and commit. */
int io_store_run_state(io_store *st, const char *id, char status[16], char version[64],
                       char commit[64], core_error *err);
/* Mark a run running (attempts + 1), with host, version, commit, start time
 * and the log path. */
int io_store_run_start(io_store *st, const char *id, const char *host, const char *version,
                       const char *commit, double start_epoch, const char *log_path,
                       core_error *err);
/* Set a run's status (and error text, NULL to keep none) without results. */
int io_store_run_mark(io_store *st, const char *id, const char *status, const char *error,
                      core_error *err);

/* Remove a run with its metrics and cells (`suffsim forget`); a study with
 * every run of it.  Nothing happens for an id or name that is not there. */
int io_store_run_delete(io_store *st, const char *id, core_error *err);
int io_store_study_delete(io_store *st, const char *name, core_error *err);

/* A finished run, merged in one transaction: its earlier metrics and cells
 * replaced, status and times set, the HDF5 path recorded. */
typedef struct io_store_metric {
    const char *name, *unit;
    double value, rel_tol;
} io_store_metric;
typedef struct io_store_cell {
    const char *table, *column, *text; /* text NULL: a number */
    long row;
    double value;
} io_store_cell;
typedef struct io_store_finish {
    const char *status; /* done, failed or interrupted */
    const char *error;  /* NULL when none */
    double start_epoch, end_epoch, wall_s, cpu_s;
    long long particles, steps;
    const char *h5_path, *result_path;
    size_t nmetrics;
    const io_store_metric *metrics;
    size_t ncells;
    const io_store_cell *cells;
} io_store_finish;
int io_store_run_finish(io_store *st, const char *id, const io_store_finish *fin, core_error *err);

/* One value of a result row. */
typedef enum io_value_type { IO_VAL_NULL = 0, IO_VAL_INT, IO_VAL_REAL, IO_VAL_TEXT } io_value_type;
typedef struct io_value {
    io_value_type type;
    long long i;
    double d;
    const char *s; /* IO_VAL_TEXT (also set for numbers: their text) */
} io_value;
/* Called once per row; a non-zero return stops the query and is returned. */
typedef int (*io_store_row_fn)(void *ctx, int ncol, const char *const *names,
                               const io_value *values);
/* Run one SQL statement that only reads (sqlite3_stmt_readonly), with text
 * parameters ?1..?n bound to params.  A statement that would write, or more
 * than one statement, is refused with CORE_EINVAL. */
int io_store_query(io_store *st, const char *sql, int nparams, const char *const *params,
                   io_store_row_fn fn, void *ctx, core_error *err);
/* Copy one study (its row, runs, metrics and cells) into a new database
 * file at dst_path (which must not exist). */
int io_store_export_study(io_store *st, const char *study, const char *dst_path, core_error *err);
/* PRAGMA integrity_check: CORE_OK when "ok", else CORE_EFAIL with its text. */
int io_store_check(io_store *st, core_error *err);

/* HDF5 run files (h5run.c; layout in docs/run-engine.md).  The file is
 * written as <final>.tmp.<pid> and renamed to final_path by commit, which
 * also writes the XDMF file (<final without .h5>.xdmf) listing the frames. */
typedef struct io_h5run io_h5run;
typedef enum io_h5_type { IO_H5_F64 = 0, IO_H5_I32, IO_H5_U8 } io_h5_type;
int io_h5run_create(const char *final_path, io_h5run **out, core_error *err);
/* A string attribute of the root group ("parameters", "suffsim_version"):
 * a variable-length UTF-8 string. */
int io_h5run_attr(io_h5run *h, const char *name, const char *value, core_error *err);
/* A dataset at an absolute path; groups on the way are created. */
int io_h5run_dataset(io_h5run *h, const char *path, int ndims, const size_t *dims, io_h5_type type,
                     const void *data, core_error *err);
/* The next frame /frames/<k>: position (n x 3), radius, fraction,
 * velocity (n x 3, may be NULL), contacts (may be NULL); attribute time. */
int io_h5run_frame(io_h5run *h, double time, size_t n, const double *position, const double *radius,
                   const int *fraction, const double *velocity, const int *contacts,
                   core_error *err);
/* The `units` attribute io_h5run_dataset gives a dataset at path: frames'
 * position and radius "m", velocity "m/s", fraction and contacts "1",
 * /sections/z "m", section images "1", /series/<name> by the series' name
 * (plate_force "N", v_eq "m/s", ...); "unknown" for a path it does not know. */
const char *io_h5run_units(const char *path);
/* Close, rename into place and write the XDMF file; frees h either way. */
int io_h5run_commit(io_h5run *h, core_error *err);
/* Close and delete the temporary file; frees h. */
void io_h5run_abort(io_h5run *h);
/* Checkpoints: the file as written so far copied to dst (flushed first),
 * and the frames' list (for the XDMF file) appended to meta as text; a
 * later process goes on writing from such a copy with io_h5run_resume. */
int io_h5run_snapshot(io_h5run *h, const char *dst, core_buf *meta, core_error *err);
int io_h5run_resume(const char *final_path, const char *snapshot, const char *meta, io_h5run **out,
                    core_error *err);
/* Copy a file to dst through dst.tmp.<pid>, fsync and rename. */
int io_copy_file(const char *src, const char *dst, core_error *err);
/* LIGGGHTS-style text dumps (dump.c): `dump custom` with the columns
 * id type x y z vx vy vz radius, every frame in one file, written as
 * <path>.tmp.<pid> and renamed into place by commit. */
typedef struct io_dump io_dump;
typedef struct io_dump_frame_data {
    uint64_t step;
    size_t n;
    const double *position; /* 3n, m */
    const double *velocity; /* 3n, m/s, or NULL (written as 0) */
    const double *radius;   /* n, m */
    const int *fraction;    /* n, 0-based (type = fraction + 1), or NULL */
    const uint64_t *id;     /* n, 0-based (id = id + 1), or NULL (1..n) */
    double lo[3], hi[3];    /* box bounds */
    int periodic[3];        /* pp, else ff */
} io_dump_frame_data;
int io_dump_create(const char *path, io_dump **out, core_error *err);
int io_dump_frame(io_dump *d, const io_dump_frame_data *frame, core_error *err);
/* Flush, fsync, close and rename into place; frees d either way. */
int io_dump_commit(io_dump *d, core_error *err);
/* Close and delete the temporary file; frees d (NULL: nothing). */
void io_dump_abort(io_dump *d);
/* Checkpoints: the dump so far copied to dst; and a dump that goes on from
 * such a copy. */
int io_dump_snapshot(io_dump *d, const char *dst, core_error *err);
int io_dump_resume(const char *path, const char *snapshot, io_dump **out, core_error *err);
/* Read a run file back (h5check.c) and check its layout: root string
 * attributes run_id and parameters, and every /frames/<k> with position
 * (n x 3), radius, fraction (and velocity, contacts when present) and time,
 * each dataset read.  CORE_EINVAL "<file>: corrupt HDF5 run file: <what>"
 * for a damaged, truncated or foreign file; CORE_EIO when unreadable.
 * _image reads a file held in memory (name is used in messages). */
int io_h5run_check(const char *path, core_error *err);
int io_h5run_check_image(const char *name, const void *data, size_t len, core_error *err);
/* One frame of a run file read back (h5read.c): /frames/<k>/position
 * (n x 3), radius (n), fraction (n, optional) and the attribute time, the
 * frames taken in the order of their names (k = 0 the first, -1 the last),
 * with the root attribute parameters when the file has it (so that the
 * caller need not open the file again).
 * The file is read in a child process, as io_h5run_check reads it, so a
 * damaged file is an error, never a crash.  Errors name the file (err.file)
 * and the group or dataset (err.path, "/frames/000002/radius"): CORE_EIO
 * for a file that cannot be read (missing); CORE_EINVAL for one that is no
 * HDF5 file, is truncated, has no frames, or a dataset of the wrong type or
 * shape; CORE_ERANGE for a frame index out of range.  out is empty on
 * error; free it with io_h5frame_free. */
typedef struct io_h5frame {
    size_t n;         /* spheres */
    double *position; /* 3n, m, x y z per sphere */
    double *radius;   /* n, m */
    int *fraction;    /* n, 0-based as stored; 0 when the frame has none */
    int has_fraction; /* 1 when the frame has a fraction dataset */
    double time;      /* the frame's attribute time (s); 0 when absent */
    long index;       /* the frame read, 0-based */
    long nframes;     /* frames in the file */
    char name[96];    /* its group, "/frames/000003" */
    char *parameters; /* the root attribute parameters (the run's JSON), or NULL */
} io_h5frame;
void io_h5frame_init(io_h5frame *f);
void io_h5frame_free(io_h5frame *f);
/* frame IO_H5RUN_NO_FRAME reads no frame, only the parameters (n = 0; a file
 * without frames is no error then, and parameters is NULL without them). */
#define IO_H5RUN_NO_FRAME LONG_MIN
int io_h5run_read_frame(const char *path, long frame, io_h5frame *out, core_error *err);

#endif /* SUFFSIM_IO_STORE_H */
