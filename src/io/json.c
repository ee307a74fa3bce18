/*
 * json.c - a streaming JSON writer (RFC 8259) and the canonical JSON form of
 * a YAML node, on which run ids are computed.
 */
#include "io_doc.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

void io_json_init(io_json *j, core_buf *out, int pretty)
{
    memset(j, 0, sizeof *j);
    j->out = out;
    j->pretty = pretty;
    j->first[0] = 1;
}

static void newline(io_json *j)
{
    if (!j->pretty)
        return;
    core_buf_puts(j->out, "\n");
    for (int i = 0; i < j->depth; i++)
        core_buf_puts(j->out, "  ");
}

/* Called before every value or key: writes the separator. */
static void before_item(io_json *j)
{
    if (j->after_key) {
        j->after_key = 0;
        return;
    }
    if (j->depth > 0) {
        if (!j->first[j->depth])
            core_buf_puts(j->out, ",");
        newline(j);
    }
    j->first[j->depth] = 0;
}

static void write_escaped(core_buf *b, const char *s)
{
    core_buf_puts(b, "\"");
    for (const unsigned char *p = (const unsigned char *)s; *p; p++) {
        switch (*p) {
        case '"':
            core_buf_puts(b, "\\\"");
            break;
        case '\\':
            core_buf_puts(b, "\\\\");
            break;
        case '\n':
            core_buf_puts(b, "\\n");
            break;
        case '\r':
            core_buf_puts(b, "\\r");
            break;
        case '\t':
            core_buf_puts(b, "\\t");
            break;
        default:
            if (*p < 0x20)
                core_buf_printf(b, "\\u%04x", *p);
            else
                core_buf_append(b, (const char *)p, 1);
        }
    }
    core_buf_puts(b, "\"");
}

static void open_level(io_json *j, const char *c)
{
    before_item(j);
    core_buf_puts(j->out, c);
    if (j->depth < 63)
        j->depth++;
    j->first[j->depth] = 1;
}

static void close_level(io_json *j, const char *c)
{
    int empty = j->first[j->depth];
    if (j->depth > 0)
        j->depth--;
    if (!empty)
        newline(j);
    core_buf_puts(j->out, c);
}

void io_json_begin_object(io_json *j)
{
    open_level(j, "{");
}

void io_json_end_object(io_json *j)
{
    close_level(j, "}");
}

void io_json_begin_array(io_json *j)
{
    open_level(j, "[");
}

void io_json_end_array(io_json *j)
{
    close_level(j, "]");
}

void io_json_key(io_json *j, const char *key)
{
    before_item(j);
    write_escaped(j->out, key);
    core_buf_puts(j->out, j->pretty ? ": " : ":");
    j->after_key = 1;
}

void io_json_string(io_json *j, const char *s)
{
    before_item(j);
    if (s)
        write_escaped(j->out, s);
    else
        core_buf_puts(j->out, "null");
}

/* Shortest text that reads back to the same double. */
static void shortest_double(char *buf, size_t size, double v)
{
    for (int prec = 15; prec <= 17; prec++) {
        snprintf(buf, size, "%.*g", prec, v);
        if (strtod(buf, NULL) == v)
            return;
    }
}

void io_json_number(io_json *j, double v)
{
    char buf[40];
    before_item(j);
    if (!isfinite(v)) {
        core_buf_puts(j->out, "null");
        return;
    }
    if (v == 0.0)
        v = 0.0; /* no "-0" */
    shortest_double(buf, sizeof buf, v);
    core_buf_puts(j->out, buf);
}

void io_json_int(io_json *j, long long v)
{
    before_item(j);
    core_buf_printf(j->out, "%lld", v);
}

void io_json_bool(io_json *j, int v)
{
    before_item(j);
    core_buf_puts(j->out, v ? "true" : "false");
}

void io_json_null(io_json *j)
{
    before_item(j);
    core_buf_puts(j->out, "null");
}

void io_json_put_string(io_json *j, const char *key, const char *s)
{
    io_json_key(j, key);
    io_json_string(j, s);
}

void io_json_put_number(io_json *j, const char *key, double v)
{
    io_json_key(j, key);
    io_json_number(j, v);
}

void io_json_put_int(io_json *j, const char *key, long long v)
{
    io_json_key(j, key);
    io_json_int(j, v);
}

void io_json_put_bool(io_json *j, const char *key, int v)
{
    io_json_key(j, key);
    io_json_bool(j, v);
}

void io_json_put_number_or_null(io_json *j, const char *key, int defined, double v)
{
    io_json_key(j, key);
    if (defined)
        io_json_number(j, v);
    else
        io_json_null(j);
}

static void node_rec(io_json *j, const io_node *n, int depth)
{
    if (!n || depth > IO_YAML_MAX_DEPTH + 4) {
        io_json_null(j);
        return;
    }
    switch (n->kind) {
    case IO_NULL:
        io_json_null(j);
        break;
    case IO_BOOL:
        io_json_bool(j, n->bval);
        break;
    case IO_INT:
        io_json_int(j, n->ival);
        break;
    case IO_FLOAT:
        io_json_number(j, n->num);
        break;
    case IO_STRING:
        io_json_string(j, n->str);
        break;
    case IO_SEQ:
        io_json_begin_array(j);
        for (size_t i = 0; i < n->count; i++)
            node_rec(j, n->items[i], depth + 1);
        io_json_end_array(j);
        break;
    case IO_MAP:
        io_json_begin_object(j);
        for (size_t i = 0; i < n->count; i++) {
            io_json_key(j, n->pairs[i].key->str);
            node_rec(j, n->pairs[i].value, depth + 1);
        }
        io_json_end_object(j);
        break;
    }
}

void io_json_node(io_json *j, const io_node *node)
{
    node_rec(j, node, 0);
}

static int cmp_pairs(const void *a, const void *b)
{
    const io_pair *pa = *(const io_pair *const *)a, *pb = *(const io_pair *const *)b;
    return strcmp(pa->key->str, pb->key->str);
}

static int canon_rec(const io_node *n, core_buf *out, int depth)
{
    char buf[40];
    if (depth > IO_YAML_MAX_DEPTH + 4)
        return CORE_ERANGE;
    switch (n->kind) {
    case IO_NULL:
        return core_buf_puts(out, "null");
    case IO_BOOL:
        return core_buf_puts(out, n->bval ? "true" : "false");
    case IO_INT:
    case IO_FLOAT:
        /* Integers and integral floats print alike: 1 and 1.0 are one value. */
        if (!isfinite(n->num))
            return core_buf_puts(out, "null");
        shortest_double(buf, sizeof buf, n->num == 0.0 ? 0.0 : n->num);
        return core_buf_puts(out, buf);
    case IO_STRING: {
        io_json j;
        io_json_init(&j, out, 0);
        io_json_string(&j, n->str);
        return out->failed ? CORE_ENOMEM : CORE_OK;
    }
    case IO_SEQ:
        core_buf_puts(out, "[");
        for (size_t i = 0; i < n->count; i++) {
            if (i)
                core_buf_puts(out, ",");
            int rc = canon_rec(n->items[i], out, depth + 1);
            if (rc)
                return rc;
        }
        return core_buf_puts(out, "]");
    case IO_MAP: {
        /* NOLINTNEXTLINE(bugprone-sizeof-expression): the elements are pointers */
        const io_pair **sorted = core_malloc((n->count ? n->count : 1) * sizeof *sorted);
        if (!sorted)
            return CORE_ENOMEM;
        for (size_t i = 0; i < n->count; i++)
            sorted[i] = &n->pairs[i];
        /* NOLINTNEXTLINE(bugprone-sizeof-expression): the elements are pointers */
        qsort(sorted, n->count, sizeof *sorted, cmp_pairs);
        core_buf_puts(out, "{");
        int rc = CORE_OK;
        for (size_t i = 0; i < n->count && !rc; i++) {
            if (i)
                core_buf_puts(out, ",");
            io_json j;
            io_json_init(&j, out, 0);
            io_json_string(&j, sorted[i]->key->str);
            core_buf_puts(out, ":");
            rc = canon_rec(sorted[i]->value, out, depth + 1);
        }
        core_free(sorted);
        if (rc)
            return rc;
        return core_buf_puts(out, "}");
    }
    }
    return CORE_EINVAL;
}

int io_json_canonical(const io_node *node, core_buf *out)
{
    int rc = canon_rec(node, out, 0);
    if (!rc && out->failed)
        rc = CORE_ENOMEM;
    return rc;
}
