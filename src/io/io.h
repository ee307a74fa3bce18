/*
 * io.h - the public interface of suffsim's io module: YAML documents with
 * source positions, JSON Schema validation against the files in schemas/,
 * and a JSON writer for the CLI's --json output.
 *
 * Later parts of io (the SQLite store, HDF5 run files, PNG) add their
 * declarations below the marked sections.
 */
#ifndef SUFFSIM_IO_H
#define SUFFSIM_IO_H

#include "core.h"

#include <stdio.h>

/* ---- YAML documents ------------------------------------------------------ */

/* Job and soil files larger than this are refused before parsing. */
#define IO_YAML_MAX_BYTES ((size_t)16 * 1024 * 1024)
/* Nesting deeper than this is refused (no recursion can overflow). */
#define IO_YAML_MAX_DEPTH 64
/* At most this many nodes (after alias expansion is NOT done: aliases share
 * nodes) per document. */
#define IO_YAML_MAX_NODES 4000000u

typedef enum io_kind { IO_NULL = 0, IO_BOOL, IO_INT, IO_FLOAT, IO_STRING, IO_SEQ, IO_MAP } io_kind;

typedef struct io_node io_node;

typedef struct io_pair {
    io_node *key; /* always a scalar */
    io_node *value;
} io_pair;

/* A node of a YAML document.  Scalars keep their source text in str; plain
 * scalars are resolved with the YAML 1.2 core schema (null, bool, int,
 * float), quoted ones are always strings.  Aliases point at the anchored
 * node (the tree is a DAG); merge keys (<<) are expanded into the mapping. */
struct io_node {
    io_kind kind;
    int line;        /* 1-based */
    int column;      /* 1-based */
    char *str;       /* scalar text (NULL for collections) */
    int quoted;      /* scalar was quoted or block literal */
    int defaulted;   /* filled in from a schema default, not written by the user */
    int bval;        /* IO_BOOL */
    long long ival;  /* IO_INT (also set for integral IO_FLOAT) */
    double num;      /* IO_INT and IO_FLOAT: the numeric value */
    size_t count;    /* items (IO_SEQ) or pairs (IO_MAP) */
    io_node **items; /* IO_SEQ */
    io_pair *pairs;  /* IO_MAP */
};

typedef struct io_doc io_doc;

/* Parse a file.  On failure returns CORE_EINVAL/CORE_EIO/CORE_ENOMEM and
 * appends one or more located errors to errs.  An empty document (no
 * content) is an error. */
int io_yaml_load_file(const char *path, io_doc **out, core_errlist *errs);
/* Parse text held in memory; name is used in error messages. */
int io_yaml_load_string(const char *name, const char *text, size_t len, io_doc **out,
                        core_errlist *errs);
void io_doc_free(io_doc *doc);
io_node *io_doc_root(const io_doc *doc);
const char *io_doc_file(const io_doc *doc);
/* The full source text of the document (NUL-terminated). */
const char *io_doc_text(const io_doc *doc, size_t *len);

/* Create nodes owned by doc (used to fill in defaults and build resolved
 * parameter trees).  Return NULL when out of memory. */
io_node *io_doc_new_scalar(io_doc *doc, io_kind kind, const char *text);
io_node *io_doc_new_number(io_doc *doc, double value);
io_node *io_doc_new_int(io_doc *doc, long long value);
io_node *io_doc_new_string(io_doc *doc, const char *s);
io_node *io_doc_new_collection(io_doc *doc, io_kind kind);
int io_doc_seq_push(io_doc *doc, io_node *seq, io_node *item);
int io_doc_map_set(io_doc *doc, io_node *map, const char *key, io_node *value);
/* A deep copy of node (from any document) into doc. */
io_node *io_doc_copy(io_doc *doc, const io_node *node);

/* Lookups.  io_map_get returns NULL when the key is absent or map is not a
 * mapping.  io_path_get follows "a.b[2].c". */
io_node *io_map_get(const io_node *map, const char *key);
io_node *io_path_get(const io_node *root, const char *path);
const char *io_kind_name(io_kind kind);
/* "a string \"abc\"", "the number 3", "a mapping", ... for error messages. */
void io_node_describe(const io_node *node, char *buf, size_t size);
/* Number value of an IO_INT or IO_FLOAT node (def otherwise). */
double io_num(const io_node *node, double def);
const char *io_str(const io_node *node, const char *def);

/* Locate an error at node (file from doc) with key path. */
void io_error_at(core_error *err, const io_doc *doc, const io_node *node, const char *path);

/* ---- JSON Schema ----------------------------------------------------------- */

/* A loaded schema.  Supported keywords: type, properties, required,
 * additionalProperties (false or a schema), enum, const, minimum, maximum,
 * exclusiveMinimum, exclusiveMaximum, minItems, maxItems, items,
 * minLength, maxLength, pattern (prefix/charset subset, see schema.c), oneOf,
 * anyOf, allOf, $ref (within the file, "#/$defs/x", or to a sibling file,
 * "psd.schema.json#/..."), default, description, title, $comment. */
typedef struct io_schema io_schema;

/* Load schemas/<name>.schema.json from the schema directory. */
int io_schema_load(const char *name, io_schema **out, core_error *err);
void io_schema_free(io_schema *schema);
/* The schema directory: $SUFFSIM_SCHEMA_DIR, else the one compiled in. */
const char *io_schema_dir(void);

/* Validate the document rooted at node (prefix = key path of node, "" for the
 * root) against the schema.  Every error is appended to errs, located at the
 * offending node.  Returns the number of errors found (0 = valid). */
int io_schema_validate(const io_schema *schema, const io_doc *doc, const io_node *node,
                       const char *prefix, core_errlist *errs);
/* Validate against a sub-schema reached by a JSON pointer ("#/$defs/psd"). */
int io_schema_validate_at(const io_schema *schema, const char *pointer, const io_doc *doc,
                          const io_node *node, const char *prefix, core_errlist *errs);
/* Fill in every missing property that has a "default" (recursively, through
 * properties, items and the oneOf/anyOf branch the value matches). */
int io_schema_apply_defaults(const io_schema *schema, io_doc *doc, io_node *node);
/* The schema of the property at a dotted path of the root object
 * ("dem.settle_speed", "deposition.stream.rate"), following $ref; NULL when
 * the schema has no such property.  io_schema_default: its `default`, or
 * NULL. */
const io_node *io_schema_node(const io_schema *schema, const char *path);
const io_node *io_schema_default(const io_schema *schema, const char *path);

/* ---- JSON writer ----------------------------------------------------------- */

/* A streaming JSON writer into a core_buf.  Keys and values are escaped;
 * non-finite numbers are written as null.  Nesting is tracked so commas
 * come out right; pretty != 0 indents by two spaces. */
typedef struct io_json {
    core_buf *out;
    int pretty;
    int depth;
    int first[64]; /* per level: nothing written yet at this level */
    int after_key;
} io_json;

void io_json_init(io_json *j, core_buf *out, int pretty);
void io_json_begin_object(io_json *j);
void io_json_end_object(io_json *j);
void io_json_begin_array(io_json *j);
void io_json_end_array(io_json *j);
void io_json_key(io_json *j, const char *key);
void io_json_string(io_json *j, const char *s);
void io_json_number(io_json *j, double v);
void io_json_int(io_json *j, long long v);
void io_json_bool(io_json *j, int v);
void io_json_null(io_json *j);
/* Write a YAML node as JSON (mappings become objects, in document order). */
void io_json_node(io_json *j, const io_node *node);
/* Canonical compact JSON of a node: keys sorted, numbers in shortest
 * round-trip form; the basis of run ids (equal parameters, equal text). */
int io_json_canonical(const io_node *node, core_buf *out);

/* ---- job and soil documents ------------------------------------------------ */

#include "psd.h"

typedef enum io_doc_kind { IO_DOC_UNKNOWN = 0, IO_DOC_JOB, IO_DOC_PSD } io_doc_kind;
const char *io_doc_kind_name(io_doc_kind kind); /* "job", "psd" */

/* Load a job or soil file, tell which it is (a job has `study` or `type`, a
 * soil `fractions` or `curve`), validate it against schemas/<kind>.schema.json,
 * fill in the schema's defaults, and run the semantic checks (a job's soil,
 * inline or included, is checked too).  Every problem found is appended to
 * errs.  *out is set (and must be freed) only when the document is valid. */
int io_load_document(const char *path, io_doc **out, io_doc_kind *kind, core_errlist *errs);

/* Read the PSD described by node (a soil document's root or a job's `psd`
 * block: fractions, curve or `file` include, resolved relative to doc's
 * directory), apply its truncate block, and check it.  Errors are located in
 * whichever file holds the problem.  extra, when non-NULL, receives the job
 * level settings (total_mass x mass_scale in kg, 0 when absent; D_s). */
typedef struct io_psd_extra {
    double total_mass_kg;
    double mass_scale;
    double separation_mm;
    char source_file[512]; /* the soil file read, "" for an inline PSD */
    int truncated;         /* `truncate` applied: full is the psd before it */
    psd full;
} io_psd_extra;
int io_psd_read(const io_doc *doc, const io_node *node, const char *path, psd *out,
                io_psd_extra *extra, core_errlist *errs);
/* The assessment options of a job (criteria.packing_model and
 * experimental_homogeneity under root: a job document's root or a run's
 * parameters; a soil document has neither) over PSD_ASSESS_OPTIONS_INIT,
 * for psd_assess.  D_s (pm.separation_mm) is left to the caller.  Incomplete
 * C_H,Exp inputs are errors located at the block; p is the psd assessed. */
int io_assess_options_read(const io_doc *doc, const io_node *root, const psd *p,
                           psd_assess_options *o, core_errlist *errs);

/* ---- files ------------------------------------------------------------------- */

/* Read a whole file (at most max bytes; larger files are an error naming the
 * size and the limit).  *data is NUL-terminated; free with core_free. */
int io_read_file(const char *path, size_t max, char **data, size_t *len, core_error *err);

/* ---- PNG images (owned by the analysis work, issue 5) ------------------------ */

/* Largest PNG accepted: each side at most this many pixels, and at most
 * IO_PNG_MAX_PIXELS pixels in all (a hostile header cannot make us allocate
 * gigabytes). */
#define IO_PNG_MAX_SIDE 65536u
#define IO_PNG_MAX_PIXELS (1u << 28)

/* Read a PNG of any colour type and bit depth as one grey channel, row-major:
 * grey stays grey (1/2/4-bit expanded to 8), palette and RGB images are
 * converted with MATLAB rgb2gray's weights (0.2989 R + 0.5870 G + 0.1140 B,
 * rounded), alpha and tRNS are ignored.  *maxval is 255 for sources of up to
 * 8 bits per sample and 65535 for 16-bit ones (kept at full depth).  *px is
 * freed with core_free.  A truncated or corrupt file is CORE_EINVAL with
 * libpng's message; an unreadable one CORE_EIO. */
int io_png_read_gray(const char *path, int *w, int *h, uint16_t **px, unsigned *maxval,
                     core_error *err);

/* Write a grey PNG of w x h bytes: bits = 1 writes nonzero as white (1) and
 * zero as black, bits = 8 writes the bytes as they are.  zlevel is the zlib
 * level (0..9, -1 the default). */
int io_png_write_gray(const char *path, int w, int h, const uint8_t *px, int bits, int zlevel,
                      core_error *err);

/* MATLAB rgb2gray of one pixel: 0.2989 R + 0.5870 G + 0.1140 B, rounded
 * (the conversion every reader below uses for colour images). */
uint16_t io_rgb2gray(unsigned r, unsigned g, unsigned b);

/* ---- JPEG and TIFF, and any image by its first bytes (image.c, issue 16) ---- */

#define IO_IMAGE_FORMATS "PNG, JPEG and TIFF (8 or 16 bit, multi-page TIFF stacks)"
typedef enum io_image_format {
    IO_IMAGE_UNKNOWN = 0,
    IO_IMAGE_PNG,
    IO_IMAGE_JPEG,
    IO_IMAGE_TIFF
} io_image_format;
const char *io_image_format_name(io_image_format f); /* "PNG", "JPEG", "TIFF" */
/* The format of a file from its first bytes (at least 8 for PNG). */
io_image_format io_image_sniff(const uint8_t *head, size_t n);
/* Called once per page (image) of a file: px is w x h grey values of at most
 * maxval (255 or 65535), valid during the call only.  A non-zero return
 * stops the reading and is returned. */
typedef int (*io_page_fn)(void *ctx, int page, int w, int h, const uint16_t *px, unsigned maxval,
                          core_error *err);
/* A JPEG as one grey channel (RGB by io_rgb2gray, maxval 255); CMYK JPEGs,
 * and files libjpeg warns about (truncated, corrupt), are CORE_EINVAL. */
int io_jpeg_read_gray(const char *path, int *w, int *h, uint16_t **px, unsigned *maxval,
                      core_error *err);
/* Every page of a TIFF: grey or RGB of 1, 8 or 16 bits (16 kept, maxval
 * 65535; min-is-white inverted), anything else libtiff's RGBA interface
 * reads (palette, YCbCr, 2/4-bit ...) at 8 bits; float samples refused.
 * *npages: the pages read. */
int io_tiff_read_pages(const char *path, io_page_fn fn, void *ctx, int *npages, core_error *err);
/* Write npages pages of w x h bytes (page k at px + k w h) as an
 * uncompressed 8-bit grey multi-page TIFF (min-is-black, one strip per
 * page): a stack of sections, e.g. a voxelised packing (`suffsim ch --3d
 * --write-tiff`).  I/O failures are CORE_EIO with libtiff's message. */
int io_tiff_write_pages(const char *path, int w, int h, int npages, const uint8_t *px,
                        core_error *err);
/* Any image suffsim reads, told by its first bytes (not its name): PNG and
 * JPEG give one page, TIFF one per directory.  Another format is CORE_EINVAL
 * with a message naming the file, what it seems to be and IO_IMAGE_FORMATS.
 * *format (may be NULL) is set to what was found. */
int io_image_read_pages(const char *path, io_page_fn fn, void *ctx, io_image_format *format,
                        int *npages, core_error *err);

/* ---- SVG charts (plot.c), for `suffsim report` ------------------------- */

/* A chart: x-y series (lines and/or markers, optional log x axis, shaded
 * horizontal bands), or bars over named categories, or a category map (a
 * grid of cells coloured by a 0/1 value, NaN = empty).  Non-finite points
 * are not drawn.  io_plot_svg appends a standalone <svg> element. */
typedef struct io_plot io_plot;
enum { IO_PLOT_LINES = 1, IO_PLOT_MARKERS = 2 };
io_plot *io_plot_create(const char *title, const char *xlabel, const char *ylabel);
void io_plot_destroy(io_plot *p);
void io_plot_logx(io_plot *p, int on);
void io_plot_yrange(io_plot *p, double lo, double hi);
int io_plot_xy(io_plot *p, const char *name, size_t n, const double *x, const double *y, int style);
/* A series with error bars: e[k] is the half-length of the bar at point k
 * (NaN or 0: none), e.g. a standard deviation over seeds. */
int io_plot_xy_err(io_plot *p, const char *name, size_t n, const double *x, const double *y,
                   const double *e, int style);
int io_plot_band(io_plot *p, double y0, double y1, const char *label);
int io_plot_bars(io_plot *p, size_t n, const char *const *labels, const double *values);
/* v and text (may be NULL) are ny x nx, row 0 drawn at the bottom; legend0
 * and legend1 name the values 0 and 1. */
int io_plot_map(io_plot *p, size_t nx, const char *const *xlabels, size_t ny,
                const char *const *ylabels, const double *v, const char *const *text,
                const char *legend0, const char *legend1);
int io_plot_svg(const io_plot *p, core_buf *out);

/* ---- SQLite results store and HDF5 run files (owned by the run engine, issue 3) */

/* The results database (store.c; schema and views in docs/database.md).
 * Opened read-write it is created when absent and migrated forward to
 * IO_STORE_SCHEMA_VERSION (PRAGMA user_version); WAL mode, foreign keys on,
 * a busy timeout.  Opened read-only nothing is created or migrated and every
 * statement that could write is refused; an older version is read through
 * TEMP views with this version's definitions. */
#define IO_STORE_SCHEMA_VERSION 4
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

/* Study archives (archive.c): a gzip-compressed POSIX ustar file.  The
 * writer adds regular files under their archive names; the reader extracts
 * into a directory and refuses absolute names, `..` components, links and
 * anything but regular files and directories, and never writes outside dir. */
typedef struct io_tar io_tar;
int io_tar_create(const char *path, io_tar **out, core_error *err);
int io_tar_add_file(io_tar *t, const char *name, const char *src_path, core_error *err);
int io_tar_add_data(io_tar *t, const char *name, const void *data, size_t len, core_error *err);
int io_tar_close(io_tar *t, core_error *err); /* finishes the archive; frees t */
/* Extract every member into dir (created when absent); the names extracted
 * are passed to fn when non-NULL. */
int io_tar_extract(const char *path, const char *dir, int (*fn)(void *ctx, const char *name),
                   void *ctx, core_error *err);

#endif /* SUFFSIM_IO_H */
