/*
 * io_doc.h - documents: YAML with source positions, JSON Schema validation
 * against the files in schemas/, the JSON writer of the CLI's --json
 * output, job and soil documents (a soil is read into psd's type: io is
 * beside psd and uses it, never the reverse), and whole-file reads.
 */
#ifndef SUFFSIM_IO_DOC_H
#define SUFFSIM_IO_DOC_H

#include "core.h"
#include "psd.h"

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
/* Record an error at node (and path) of doc in errs (core_errlist_pushv). */
void io_errlist_pushv(core_errlist *errs, const io_doc *doc, const io_node *node, const char *path,
                      int code, const char *fmt, va_list ap);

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
/* One member "key": value of the object being written (io_json_key, then the
 * value); _number_or_null writes null where !defined, _string null for NULL. */
void io_json_put_string(io_json *j, const char *key, const char *s);
void io_json_put_number(io_json *j, const char *key, double v);
void io_json_put_int(io_json *j, const char *key, long long v);
void io_json_put_bool(io_json *j, const char *key, int v);
void io_json_put_number_or_null(io_json *j, const char *key, int defined, double v);
/* Write a YAML node as JSON (mappings become objects, in document order). */
void io_json_node(io_json *j, const io_node *node);
/* Canonical compact JSON of a node: keys sorted, numbers in shortest
 * round-trip form; the basis of run ids (equal parameters, equal text). */
int io_json_canonical(const io_node *node, core_buf *out);

/* ---- job and soil documents ------------------------------------------------ */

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
/* The PSD of a loaded document of either kind: a soil's root or a job's
 * `psd` block, by io_psd_read.  A job without one is an error located at
 * its root: "this job has no psd block: <why>". */
int io_doc_psd_read(const io_doc *doc, io_doc_kind kind, const char *why, psd *out,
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

#endif /* SUFFSIM_IO_DOC_H */
