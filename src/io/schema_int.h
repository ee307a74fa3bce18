/*
 * schema_int.h - private to the JSON Schema part of io (schema.c, the
 * validator, and schema_load.c, the schema files, defaults and lookups): a
 * loaded schema, the validation context and the two functions both use.
 */
#ifndef SUFFSIM_IO_SCHEMA_INT_H
#define SUFFSIM_IO_SCHEMA_INT_H

#include "io_doc.h"

#define MAX_SCHEMA_FILES 8

typedef struct schema_file {
    char *name; /* "job.schema.json" */
    io_doc *doc;
} schema_file;

struct io_schema {
    schema_file files[MAX_SCHEMA_FILES];
    int nfiles;
};

typedef struct vctx {
    io_schema *s;
    const io_doc *doc;
    core_errlist *errs;
    int depth;
} vctx;

/* Resolve a $ref from the schema file `from`.  Returns the target node and
 * the file that holds it (through *file), or NULL (schema_load.c). */
const io_node *io_schema_resolve_ref(io_schema *s, int from, const char *ref, int *file);
/* Validate node (at key path `path`) against schema, a node of file `file`;
 * every error goes to c->errs.  The number of errors (schema.c). */
int io_schema_validate_rec(vctx *c, int file, const io_node *schema, const io_node *node,
                           const char *path);

#endif
