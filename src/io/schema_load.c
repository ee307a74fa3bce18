/*
 * schema_load.c - the schema files of io's JSON Schema validation: finding
 * (SUFFSIM_SCHEMA_DIR) and loading them with their keywords checked, $ref
 * resolution across files, the defaults a schema gives a document, and the
 * lookups of a property's schema and default by key path.  The validator is
 * schema.c; what both share is schema_int.h.
 */
#include "io_doc.h"
#include "schema_int.h"

#include <regex.h>
#include <stdlib.h>
#include <string.h>

#ifndef SUFFSIM_SCHEMA_DIR_DEFAULT
#define SUFFSIM_SCHEMA_DIR_DEFAULT "schemas"
#endif

const char *io_schema_dir(void)
{
    const char *d = getenv("SUFFSIM_SCHEMA_DIR");
    return d && *d ? d : SUFFSIM_SCHEMA_DIR_DEFAULT;
}

/* ---- loading ------------------------------------------------------------------ */

static const char *const known_keywords[] = {"type",
                                             "properties",
                                             "required",
                                             "additionalProperties",
                                             "enum",
                                             "const",
                                             "minimum",
                                             "maximum",
                                             "exclusiveMinimum",
                                             "exclusiveMaximum",
                                             "minItems",
                                             "maxItems",
                                             "items",
                                             "minLength",
                                             "maxLength",
                                             "pattern",
                                             "oneOf",
                                             "anyOf",
                                             "allOf",
                                             "$ref",
                                             "default",
                                             "description",
                                             "title",
                                             "$comment",
                                             "$schema",
                                             "$id",
                                             "$defs",
                                             "examples",
                                             NULL};

static int is_known_keyword(const char *k)
{
    for (int i = 0; known_keywords[i]; i++)
        if (strcmp(known_keywords[i], k) == 0)
            return 1;
    return strncmp(k, "x-", 2) == 0; /* extension annotations */
}

/* Check that a schema node uses only supported keywords (recursively). */
static int check_keywords(const io_doc *doc, const io_node *s, const char *where, core_error *err,
                          int depth)
{
    if (depth > 40 || !s || s->kind != IO_MAP)
        return CORE_OK;
    for (size_t i = 0; i < s->count; i++) {
        const char *k = s->pairs[i].key->str;
        const io_node *v = s->pairs[i].value;
        if (!is_known_keyword(k)) {
            io_error_at(err, doc, s->pairs[i].key, where);
            return core_error_set(err, CORE_EINVAL,
                                  "schema keyword '%s' is not supported by suffsim's validator", k);
        }
        if (strcmp(k, "properties") == 0 || strcmp(k, "$defs") == 0) {
            if (v->kind != IO_MAP)
                continue;
            for (size_t j = 0; j < v->count; j++)
                if (check_keywords(doc, v->pairs[j].value, where, err, depth + 1))
                    return err->code;
        } else if (strcmp(k, "items") == 0 || strcmp(k, "additionalProperties") == 0) {
            if (check_keywords(doc, v, where, err, depth + 1))
                return err->code;
        } else if (strcmp(k, "oneOf") == 0 || strcmp(k, "anyOf") == 0 || strcmp(k, "allOf") == 0) {
            if (v->kind != IO_SEQ)
                continue;
            for (size_t j = 0; j < v->count; j++)
                if (check_keywords(doc, v->items[j], where, err, depth + 1))
                    return err->code;
        } else if (strcmp(k, "pattern") == 0 && v->kind == IO_STRING) {
            regex_t re;
            if (regcomp(&re, v->str, REG_EXTENDED | REG_NOSUB) != 0) {
                io_error_at(err, doc, v, where);
                return core_error_set(err, CORE_EINVAL, "invalid pattern '%s'", v->str);
            }
            regfree(&re);
        }
    }
    return CORE_OK;
}

static int load_file(io_schema *s, const char *name, core_error *err)
{
    char path[1024];
    core_errlist errs;
    io_doc *doc = NULL;
    if (s->nfiles >= MAX_SCHEMA_FILES)
        return core_error_set(err, CORE_ERANGE, "too many schema files referenced");
    snprintf(path, sizeof path, "%s/%s", io_schema_dir(), name);
    core_errlist_init(&errs);
    int rc = io_yaml_load_file(path, &doc, &errs);
    if (rc) {
        if (errs.count)
            *err = errs.items[0];
        else
            core_error_set(err, rc, "cannot read schema %s", path);
        core_errlist_free(&errs);
        return rc;
    }
    core_errlist_free(&errs);
    rc = check_keywords(doc, io_doc_root(doc), "", err, 0);
    if (rc) {
        io_doc_free(doc);
        return rc;
    }
    s->files[s->nfiles].name = core_strdup(name);
    s->files[s->nfiles].doc = doc;
    if (!s->files[s->nfiles].name) {
        io_doc_free(doc);
        return core_error_set(err, CORE_ENOMEM, "out of memory");
    }
    s->nfiles++;
    return CORE_OK;
}

int io_schema_load(const char *name, io_schema **out, core_error *err)
{
    char file[256];
    *out = NULL;
    io_schema *s = core_calloc(1, sizeof *s);
    if (!s)
        return core_error_set(err, CORE_ENOMEM, "out of memory");
    snprintf(file, sizeof file, "%s.schema.json", name);
    int rc = load_file(s, file, err);
    if (rc) {
        io_schema_free(s);
        return rc;
    }
    *out = s;
    return CORE_OK;
}

void io_schema_free(io_schema *s)
{
    if (!s)
        return;
    for (int i = 0; i < s->nfiles; i++) {
        core_free(s->files[i].name);
        io_doc_free(s->files[i].doc);
    }
    core_free(s);
}

/* Resolve a $ref from the schema file `from`.  Returns the target node and
 * the file that holds it (through *file), or NULL. */
const io_node *io_schema_resolve_ref(io_schema *s, int from, const char *ref, int *file)
{
    const char *hash = strchr(ref, '#');
    int target = from;
    if (hash != ref) {
        size_t n = hash ? (size_t)(hash - ref) : strlen(ref);
        char name[256];
        if (n >= sizeof name)
            return NULL;
        memcpy(name, ref, n);
        name[n] = '\0';
        target = -1;
        for (int i = 0; i < s->nfiles; i++)
            if (strcmp(s->files[i].name, name) == 0)
                target = i;
        if (target < 0) {
            core_error e;
            core_error_clear(&e);
            if (load_file(s, name, &e))
                return NULL;
            target = s->nfiles - 1;
        }
    }
    const io_node *n = io_doc_root(s->files[target].doc);
    const char *p = hash ? hash + 1 : "";
    while (n && *p == '/') {
        char key[128];
        size_t k = 0;
        p++;
        while (*p && *p != '/' && k + 1 < sizeof key)
            key[k++] = *p++;
        key[k] = '\0';
        n = io_map_get(n, key);
    }
    *file = target;
    return n;
}

/* ---- defaults ---------------------------------------------------------------------- */

static int defaults_rec(io_schema *s, int file, const io_node *schema, io_doc *doc, io_node *node,
                        int depth)
{
    if (!schema || schema->kind != IO_MAP || !node || depth > 2 * IO_YAML_MAX_DEPTH)
        return CORE_OK;
    const io_node *ref = io_map_get(schema, "$ref");
    if (ref && ref->kind == IO_STRING) {
        int f2;
        const io_node *t = io_schema_resolve_ref(s, file, ref->str, &f2);
        int rc = defaults_rec(s, f2, t, doc, node, depth + 1);
        if (rc)
            return rc;
    }
    if (node->kind == IO_MAP) {
        const io_node *props = io_map_get(schema, "properties");
        for (size_t i = 0; props && props->kind == IO_MAP && i < props->count; i++) {
            const char *k = props->pairs[i].key->str;
            const io_node *ps = props->pairs[i].value;
            io_node *v = io_map_get(node, k);
            if (!v) {
                const io_node *def = io_map_get(ps, "default");
                if (!def)
                    continue;
                v = io_doc_copy(doc, def);
                if (!v || io_doc_map_set(doc, node, k, v))
                    return CORE_ENOMEM;
                v->line = node->line;
                v->column = node->column;
                v->defaulted = 1;
            }
            int rc = defaults_rec(s, file, ps, doc, v, depth + 1);
            if (rc)
                return rc;
        }
    }
    if (node->kind == IO_SEQ) {
        const io_node *items = io_map_get(schema, "items");
        for (size_t i = 0; items && i < node->count; i++) {
            int rc = defaults_rec(s, file, items, doc, node->items[i], depth + 1);
            if (rc)
                return rc;
        }
    }
    static const char *const alts[] = {"oneOf", "anyOf", NULL};
    for (int a = 0; alts[a]; a++) {
        const io_node *list = io_map_get(schema, alts[a]);
        if (!list || list->kind != IO_SEQ)
            continue;
        for (size_t i = 0; i < list->count; i++) {
            core_errlist tmp;
            core_errlist_init(&tmp);
            vctx c = {s, doc, &tmp, 0};
            int bad = io_schema_validate_rec(&c, file, list->items[i], node, "");
            core_errlist_free(&tmp);
            if (bad == 0) {
                int rc = defaults_rec(s, file, list->items[i], doc, node, depth + 1);
                if (rc)
                    return rc;
                break;
            }
        }
    }
    const io_node *all = io_map_get(schema, "allOf");
    for (size_t i = 0; all && all->kind == IO_SEQ && i < all->count; i++) {
        int rc = defaults_rec(s, file, all->items[i], doc, node, depth + 1);
        if (rc)
            return rc;
    }
    return CORE_OK;
}

int io_schema_apply_defaults(const io_schema *schema, io_doc *doc, io_node *node)
{
    return defaults_rec((io_schema *)schema, 0, io_doc_root(schema->files[0].doc), doc, node, 0);
}

/* ---- lookups ----------------------------------------------------------------------- */

/* The schema of property `key` of an object schema (following $ref). */
static const io_node *prop_schema(io_schema *s, int *file, const io_node *schema, const char *key)
{
    for (int hop = 0; schema && hop < 16; hop++) {
        const io_node *props = io_map_get(schema, "properties");
        const io_node *ps = io_map_get(props, key);
        if (ps)
            return ps;
        const io_node *ref = io_map_get(schema, "$ref");
        if (!ref || ref->kind != IO_STRING)
            return NULL;
        int f2;
        schema = io_schema_resolve_ref(s, *file, ref->str, &f2);
        if (schema) /* f2 is set only when the $ref resolves */
            *file = f2;
    }
    return NULL;
}

const io_node *io_schema_node(const io_schema *schema, const char *path)
{
    io_schema *s = (io_schema *)schema;
    int file = 0;
    const io_node *n = io_doc_root(s->files[0].doc);
    const char *p = path;
    while (n && *p) {
        char key[128];
        size_t k = 0;
        while (*p && *p != '.' && k + 1 < sizeof key)
            key[k++] = *p++;
        key[k] = '\0';
        if (*p == '.')
            p++;
        n = prop_schema(s, &file, n, key);
    }
    /* the property's own schema may be a $ref to a definition */
    for (int hop = 0; n && hop < 16; hop++) {
        const io_node *ref = io_map_get(n, "$ref");
        if (!ref || ref->kind != IO_STRING || io_map_get(n, "default"))
            break;
        int f2;
        const io_node *t = io_schema_resolve_ref(s, file, ref->str, &f2);
        if (!t)
            break;
        n = t;
        file = f2;
    }
    return n;
}

const io_node *io_schema_default(const io_schema *schema, const char *path)
{
    return io_map_get(io_schema_node(schema, path), "default");
}
