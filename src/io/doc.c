/*
 * doc.c - the YAML document API: a document's root, file and text, nodes
 * built by hand, copies, lookups by key and by path, and the descriptions
 * and error positions the schema validator prints.  The parser that builds
 * documents from text is yaml.c; the document's layout is yaml_int.h.
 */
#include "io_doc.h"
#include "yaml_int.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

io_node *io_doc_node_new(io_doc *doc, io_kind kind)
{
    if (doc->nnodes >= IO_YAML_MAX_NODES)
        return NULL;
    /* NOLINTNEXTLINE(bugprone-sizeof-expression): the elements are pointers */
    if (core_grow((void **)&doc->nodes, &doc->capnodes, doc->nnodes + 1, sizeof *doc->nodes))
        return NULL;
    io_node *n = core_calloc(1, sizeof *n);
    if (!n)
        return NULL;
    n->kind = kind;
    doc->nodes[doc->nnodes++] = n;
    return n;
}

void io_doc_free(io_doc *doc)
{
    if (!doc)
        return;
    for (size_t i = 0; i < doc->nnodes; i++) {
        io_node *n = doc->nodes[i];
        core_free(n->str);
        core_free(n->items);
        core_free(n->pairs);
        core_free(n);
    }
    core_free(doc->nodes);
    core_free(doc->file);
    core_free(doc->text);
    core_free(doc);
}

io_node *io_doc_root(const io_doc *doc)
{
    return doc ? doc->root : NULL;
}

const char *io_doc_file(const io_doc *doc)
{
    return doc ? doc->file : "";
}

const char *io_doc_text(const io_doc *doc, size_t *len)
{
    if (len)
        *len = doc->text_len;
    return doc->text;
}

/* ---- building nodes by hand ------------------------------------------------- */

io_node *io_doc_new_scalar(io_doc *doc, io_kind kind, const char *text)
{
    io_node *n = io_doc_node_new(doc, kind);
    if (!n)
        return NULL;
    n->str = core_strdup(text ? text : "");
    if (!n->str)
        return NULL;
    if (kind == IO_STRING)
        n->quoted = 1;
    else if (kind == IO_INT || kind == IO_FLOAT || kind == IO_BOOL || kind == IO_NULL) {
        io_yaml_resolve_scalar(n, NULL);
        if (n->kind != kind) /* text did not match the kind asked for */
            n->kind = kind;
    }
    return n;
}

io_node *io_doc_new_number(io_doc *doc, double value)
{
    char buf[40];
    snprintf(buf, sizeof buf, "%.17g", value);
    io_node *n = io_doc_node_new(doc, IO_FLOAT);
    if (!n || !(n->str = core_strdup(buf)))
        return NULL;
    n->num = value;
    if (isfinite(value) && value == floor(value) && fabs(value) < 9e15)
        n->ival = (long long)value;
    return n;
}

io_node *io_doc_new_int(io_doc *doc, long long value)
{
    char buf[32];
    snprintf(buf, sizeof buf, "%lld", value);
    io_node *n = io_doc_node_new(doc, IO_INT);
    if (!n || !(n->str = core_strdup(buf)))
        return NULL;
    n->ival = value;
    n->num = (double)value;
    return n;
}

io_node *io_doc_new_string(io_doc *doc, const char *s)
{
    return io_doc_new_scalar(doc, IO_STRING, s);
}

io_node *io_doc_new_collection(io_doc *doc, io_kind kind)
{
    return io_doc_node_new(doc, kind);
}

int io_doc_seq_push(io_doc *doc, io_node *seq, io_node *item)
{
    (void)doc;
    size_t cap = seq->count; /* grow by doubling from the exact size */
    /* NOLINTNEXTLINE(bugprone-sizeof-expression): the elements are pointers */
    io_node **p = core_realloc(seq->items, (cap + 1) * sizeof *p);
    if (!p)
        return CORE_ENOMEM;
    seq->items = p;
    seq->items[seq->count++] = item;
    return CORE_OK;
}

int io_doc_map_set(io_doc *doc, io_node *map, const char *key, io_node *value)
{
    for (size_t i = 0; i < map->count; i++)
        if (strcmp(map->pairs[i].key->str, key) == 0) {
            map->pairs[i].value = value;
            return CORE_OK;
        }
    io_node *k = io_doc_new_string(doc, key);
    if (!k)
        return CORE_ENOMEM;
    k->line = value ? value->line : 0;
    k->column = value ? value->column : 0;
    io_pair *p = core_realloc(map->pairs, (map->count + 1) * sizeof *p);
    if (!p)
        return CORE_ENOMEM;
    map->pairs = p;
    map->pairs[map->count].key = k;
    map->pairs[map->count].value = value;
    map->count++;
    return CORE_OK;
}

static io_node *copy_rec(io_doc *doc, const io_node *src, int depth)
{
    if (depth > IO_YAML_MAX_DEPTH + 4)
        return NULL;
    io_node *n = io_doc_node_new(doc, src->kind);
    if (!n)
        return NULL;
    n->line = src->line;
    n->column = src->column;
    n->quoted = src->quoted;
    n->bval = src->bval;
    n->ival = src->ival;
    n->num = src->num;
    if (src->str && !(n->str = core_strdup(src->str)))
        return NULL;
    if (src->kind == IO_SEQ && src->count) {
        /* NOLINTNEXTLINE(bugprone-sizeof-expression): the elements are pointers */
        n->items = core_calloc(src->count, sizeof *n->items);
        if (!n->items)
            return NULL;
        for (size_t i = 0; i < src->count; i++)
            if (!(n->items[i] = copy_rec(doc, src->items[i], depth + 1)))
                return NULL;
        n->count = src->count;
    } else if (src->kind == IO_MAP && src->count) {
        n->pairs = core_calloc(src->count, sizeof *n->pairs);
        if (!n->pairs)
            return NULL;
        for (size_t i = 0; i < src->count; i++) {
            n->pairs[i].key = copy_rec(doc, src->pairs[i].key, depth + 1);
            n->pairs[i].value = copy_rec(doc, src->pairs[i].value, depth + 1);
            if (!n->pairs[i].key || !n->pairs[i].value)
                return NULL;
        }
        n->count = src->count;
    }
    return n;
}

io_node *io_doc_copy(io_doc *doc, const io_node *node)
{
    return node ? copy_rec(doc, node, 0) : NULL;
}

/* ---- lookups ---------------------------------------------------------------- */

io_node *io_map_get(const io_node *map, const char *key)
{
    if (!map || map->kind != IO_MAP)
        return NULL;
    for (size_t i = 0; i < map->count; i++)
        if (strcmp(map->pairs[i].key->str, key) == 0)
            return map->pairs[i].value;
    return NULL;
}

io_node *io_path_get(const io_node *root, const char *path)
{
    const io_node *n = root;
    const char *p = path;
    char key[256];
    while (n && *p) {
        if (*p == '.') {
            p++;
            continue;
        }
        if (*p == '[') {
            char *end;
            long idx = strtol(p + 1, &end, 10);
            if (*end != ']' || n->kind != IO_SEQ || idx < 0 || (size_t)idx >= n->count)
                return NULL;
            n = n->items[idx];
            p = end + 1;
            continue;
        }
        size_t k = 0;
        while (*p && *p != '.' && *p != '[' && k + 1 < sizeof key)
            key[k++] = *p++;
        key[k] = '\0';
        n = io_map_get(n, key);
    }
    return (io_node *)n;
}

const char *io_kind_name(io_kind kind)
{
    switch (kind) {
    case IO_NULL:
        return "null";
    case IO_BOOL:
        return "a boolean";
    case IO_INT:
        return "an integer";
    case IO_FLOAT:
        return "a number";
    case IO_STRING:
        return "a string";
    case IO_SEQ:
        return "a list";
    case IO_MAP:
        return "a mapping";
    }
    return "?";
}

void io_node_describe(const io_node *node, char *buf, size_t size)
{
    if (!node) {
        snprintf(buf, size, "nothing");
        return;
    }
    switch (node->kind) {
    case IO_STRING:
        snprintf(buf, size, "the string \"%.60s%s\"", node->str,
                 strlen(node->str) > 60 ? "..." : "");
        break;
    case IO_INT:
    case IO_FLOAT:
        snprintf(buf, size, "the number %.40s", node->str ? node->str : "?");
        break;
    case IO_BOOL:
        snprintf(buf, size, "the boolean %s", node->bval ? "true" : "false");
        break;
    case IO_NULL:
        snprintf(buf, size, "null (an empty value)");
        break;
    case IO_SEQ:
        snprintf(buf, size, "a list of %zu item%s", node->count, node->count == 1 ? "" : "s");
        break;
    case IO_MAP:
        snprintf(buf, size, "a mapping");
        break;
    }
}

double io_num(const io_node *node, double def)
{
    if (node && (node->kind == IO_INT || node->kind == IO_FLOAT))
        return node->num;
    return def;
}

const char *io_str(const io_node *node, const char *def)
{
    if (node && node->kind == IO_STRING)
        return node->str;
    return def;
}

void io_error_at(core_error *err, const io_doc *doc, const io_node *node, const char *path)
{
    core_error_locate(err, io_doc_file(doc), node ? node->line : 0, node ? node->column : 0, path);
}

void io_errlist_pushv(core_errlist *errs, const io_doc *doc, const io_node *node, const char *path,
                      int code, const char *fmt, va_list ap)
{
    core_errlist_pushv(errs, code, io_doc_file(doc), node ? node->line : 0, node ? node->column : 0,
                       path, fmt, ap);
}
