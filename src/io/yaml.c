/*
 * yaml.c - YAML documents with source positions, built from libyaml's event
 * stream.
 *
 * Why a tree of our own: validation errors must name file:line:column and a
 * key path, so every node keeps the mark libyaml gives its start.  Anchors
 * and aliases are resolved by pointing the alias at the anchored node (no
 * copy, so "billion laughs" inputs stay small); merge keys (<<) copy the
 * merged pairs' pointers into the mapping after its explicit keys, which win.
 *
 * Limits that keep hostile input harmless: file size (IO_YAML_MAX_BYTES),
 * nesting depth (IO_YAML_MAX_DEPTH), node count (IO_YAML_MAX_NODES), one
 * document per stream.  All nodes live in the document's arena list and are
 * freed together.
 *
 * This file: the parser (scalar resolution, the tree built from the events,
 * loading files and strings); the document API is doc.c, the document's
 * layout yaml_int.h.
 */
#include "io_doc.h"
#include "yaml_int.h"

#include <errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <yaml.h>

typedef struct anchor {
    char *name;
    io_node *node;
} anchor;

typedef struct builder {
    io_doc *doc;
    yaml_parser_t parser;
    anchor *anchors;
    size_t nanchors, capanchors;
    core_errlist *errs;
    int depth;
} builder;

static void push_error(core_errlist *errs, const char *file, int line, int col, int code,
                       const char *fmt, ...) __attribute__((format(printf, 6, 7)));

static void push_error(core_errlist *errs, const char *file, int line, int col, int code,
                       const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    core_errlist_pushv(errs, code, file, line, col, NULL, fmt, ap);
    va_end(ap);
}

/* ---- scalar resolution (YAML 1.2 core schema) ---------------------------- */

static int is_one_of(const char *s, const char *const *words)
{
    for (; *words; words++)
        if (strcmp(s, *words) == 0)
            return 1;
    return 0;
}

static int parse_int(const char *s, long long *out)
{
    const char *p = s;
    int base = 10;
    if (*p == '+' || *p == '-')
        p++;
    if (p[0] == '0' && (p[1] == 'x' || p[1] == 'o')) {
        if (p != s)
            return 0; /* no sign on 0x / 0o in the core schema */
        base = p[1] == 'x' ? 16 : 8;
        p += 2;
        s = p;
    }
    if (!*p)
        return 0;
    for (const char *q = p; *q; q++) {
        int ok = base == 16  ? (strchr("0123456789abcdefABCDEF", *q) != NULL)
                 : base == 8 ? (*q >= '0' && *q <= '7')
                             : (*q >= '0' && *q <= '9');
        if (!ok)
            return 0;
    }
    errno = 0;
    long long v = strtoll(s, NULL, base);
    if (errno == ERANGE)
        return 0;
    *out = v;
    return 1;
}

static int parse_float(const char *s, double *out)
{
    static const char *const pinf[] = {".inf", ".Inf", ".INF", "+.inf", "+.Inf", "+.INF", NULL};
    static const char *const ninf[] = {"-.inf", "-.Inf", "-.INF", NULL};
    static const char *const nan_[] = {".nan", ".NaN", ".NAN", NULL};
    if (is_one_of(s, pinf)) {
        *out = INFINITY;
        return 1;
    }
    if (is_one_of(s, ninf)) {
        *out = -INFINITY;
        return 1;
    }
    if (is_one_of(s, nan_)) {
        *out = NAN;
        return 1;
    }
    /* [-+]? ( \. [0-9]+ | [0-9]+ ( \. [0-9]* )? ) ( [eE] [-+]? [0-9]+ )? */
    const char *p = s;
    int digits = 0;
    if (*p == '+' || *p == '-')
        p++;
    while (*p >= '0' && *p <= '9') {
        p++;
        digits++;
    }
    if (*p == '.') {
        p++;
        while (*p >= '0' && *p <= '9') {
            p++;
            digits++;
        }
    }
    if (!digits)
        return 0;
    if (*p == 'e' || *p == 'E') {
        p++;
        if (*p == '+' || *p == '-')
            p++;
        if (!(*p >= '0' && *p <= '9'))
            return 0;
        while (*p >= '0' && *p <= '9')
            p++;
    }
    if (*p)
        return 0;
    *out = strtod(s, NULL);
    return 1;
}

void io_yaml_resolve_scalar(io_node *n, const char *tag)
{
    static const char *const nulls[] = {"", "~", "null", "Null", "NULL", NULL};
    static const char *const trues[] = {"true", "True", "TRUE", NULL};
    static const char *const falses[] = {"false", "False", "FALSE", NULL};
    const char *s = n->str;
    n->kind = IO_STRING;
    if (tag) {
        if (strcmp(tag, YAML_STR_TAG) == 0)
            return;
        if (strcmp(tag, YAML_INT_TAG) == 0 && parse_int(s, &n->ival)) {
            n->kind = IO_INT;
            n->num = (double)n->ival;
            return;
        }
        if (strcmp(tag, YAML_FLOAT_TAG) == 0 && parse_float(s, &n->num)) {
            n->kind = IO_FLOAT;
            return;
        }
        if (strcmp(tag, YAML_NULL_TAG) == 0) {
            n->kind = IO_NULL;
            return;
        }
        if (strcmp(tag, YAML_BOOL_TAG) == 0) {
            if (is_one_of(s, trues) || is_one_of(s, falses)) {
                n->kind = IO_BOOL;
                n->bval = is_one_of(s, trues);
            }
            return;
        }
        if (strcmp(tag, "!") != 0)
            return; /* unknown tags: keep as string */
    }
    if (n->quoted)
        return;
    if (is_one_of(s, nulls)) {
        n->kind = IO_NULL;
    } else if (is_one_of(s, trues)) {
        n->kind = IO_BOOL;
        n->bval = 1;
    } else if (is_one_of(s, falses)) {
        n->kind = IO_BOOL;
        n->bval = 0;
    } else if (parse_int(s, &n->ival)) {
        n->kind = IO_INT;
        n->num = (double)n->ival;
    } else if (parse_float(s, &n->num)) {
        n->kind = IO_FLOAT;
        if (isfinite(n->num) && n->num == floor(n->num) && fabs(n->num) < 9e15)
            n->ival = (long long)n->num;
    }
}

/* ---- building the tree ------------------------------------------------------ */

static int add_anchor(builder *b, const char *name, io_node *node)
{
    /* A later anchor of the same name replaces the earlier one (YAML spec). */
    for (size_t i = 0; i < b->nanchors; i++)
        if (strcmp(b->anchors[i].name, name) == 0) {
            b->anchors[i].node = node;
            return CORE_OK;
        }
    if (core_grow((void **)&b->anchors, &b->capanchors, b->nanchors + 1, sizeof *b->anchors))
        return CORE_ENOMEM;
    char *copy = core_strdup(name);
    if (!copy)
        return CORE_ENOMEM;
    b->anchors[b->nanchors].name = copy;
    b->anchors[b->nanchors].node = node;
    b->nanchors++;
    return CORE_OK;
}

static int next_event(builder *b, yaml_event_t *ev)
{
    if (!yaml_parser_parse(&b->parser, ev)) {
        const char *what = b->parser.problem ? b->parser.problem : "malformed YAML";
        const char *ctx = b->parser.context;
        int line = (int)b->parser.problem_mark.line + 1;
        int col = (int)b->parser.problem_mark.column + 1;
        if (b->parser.error == YAML_READER_ERROR) {
            push_error(b->errs, b->doc->file, 0, 0, CORE_EINVAL,
                       "not a valid YAML text: %s at byte offset %zu (job files must be UTF-8)",
                       what, b->parser.problem_offset);
        } else if (ctx) {
            push_error(b->errs, b->doc->file, line, col, CORE_EINVAL,
                       "not valid YAML: %s %s (started at line %d, column %d)", what, ctx,
                       (int)b->parser.context_mark.line + 1,
                       (int)b->parser.context_mark.column + 1);
        } else {
            push_error(b->errs, b->doc->file, line, col, CORE_EINVAL, "not valid YAML: %s", what);
        }
        return CORE_EINVAL;
    }
    return CORE_OK;
}

static int build_node(builder *b, yaml_event_t *ev, io_node **out);

static int map_has_key(const io_node *map, const char *key, size_t upto)
{
    for (size_t i = 0; i < upto; i++)
        if (map->pairs[i].key->str && strcmp(map->pairs[i].key->str, key) == 0)
            return 1;
    return 0;
}

static int map_push(io_node *map, size_t *cap, io_node *key, io_node *value)
{
    if (core_grow((void **)&map->pairs, cap, map->count + 1, sizeof *map->pairs))
        return CORE_ENOMEM;
    map->pairs[map->count].key = key;
    map->pairs[map->count].value = value;
    map->count++;
    return CORE_OK;
}

/* Merge key: add the pairs of src (a mapping) whose keys are not yet in map. */
static int merge_into(builder *b, io_node *map, size_t *cap, const io_node *src, const io_node *at)
{
    if (src->kind != IO_MAP) {
        push_error(b->errs, b->doc->file, at->line, at->column, CORE_EINVAL,
                   "a merge key (<<) takes a mapping or a list of mappings, found %s",
                   io_kind_name(src->kind));
        return CORE_EINVAL;
    }
    for (size_t i = 0; i < src->count; i++) {
        if (map_has_key(map, src->pairs[i].key->str, map->count))
            continue;
        if (map_push(map, cap, src->pairs[i].key, src->pairs[i].value))
            return CORE_ENOMEM;
    }
    return CORE_OK;
}

static int build_mapping(builder *b, io_node *map)
{
    size_t cap = 0;
    io_node **merges = NULL;
    size_t nmerges = 0, capmerges = 0;
    int rc = CORE_OK;
    for (;;) {
        yaml_event_t ev;
        if ((rc = next_event(b, &ev)))
            goto out;
        if (ev.type == YAML_MAPPING_END_EVENT) {
            yaml_event_delete(&ev);
            break;
        }
        io_node *key = NULL, *value = NULL;
        rc = build_node(b, &ev, &key);
        yaml_event_delete(&ev);
        if (rc)
            goto out;
        if (key->kind == IO_SEQ || key->kind == IO_MAP) {
            push_error(b->errs, b->doc->file, key->line, key->column, CORE_EINVAL,
                       "mapping keys must be plain scalars, found %s", io_kind_name(key->kind));
            rc = CORE_EINVAL;
            goto out;
        }
        if ((rc = next_event(b, &ev)))
            goto out;
        rc = build_node(b, &ev, &value);
        yaml_event_delete(&ev);
        if (rc)
            goto out;
        if (!key->quoted && strcmp(key->str, "<<") == 0) {
            /* Merges are applied after the explicit keys, which take precedence. */
            if (value->kind == IO_SEQ) {
                for (size_t i = 0; i < value->count; i++) {
                    /* NOLINTNEXTLINE(bugprone-sizeof-expression): the elements are pointers */
                    if (core_grow((void **)&merges, &capmerges, nmerges + 1, sizeof *merges)) {
                        rc = CORE_ENOMEM;
                        goto out;
                    }
                    merges[nmerges++] = value->items[i];
                }
            } else {
                /* NOLINTNEXTLINE(bugprone-sizeof-expression): the elements are pointers */
                if (core_grow((void **)&merges, &capmerges, nmerges + 1, sizeof *merges)) {
                    rc = CORE_ENOMEM;
                    goto out;
                }
                merges[nmerges++] = value;
            }
            continue;
        }
        if (map_has_key(map, key->str, map->count)) {
            push_error(b->errs, b->doc->file, key->line, key->column, CORE_EINVAL,
                       "duplicate key '%s' in this mapping", key->str);
            rc = CORE_EINVAL;
            goto out;
        }
        if ((rc = map_push(map, &cap, key, value)))
            goto out;
    }
    for (size_t i = 0; i < nmerges; i++)
        if ((rc = merge_into(b, map, &cap, merges[i], merges[i])))
            goto out;
out:
    core_free(merges);
    return rc;
}

static int build_sequence(builder *b, io_node *seq)
{
    size_t cap = 0;
    for (;;) {
        yaml_event_t ev;
        int rc = next_event(b, &ev);
        if (rc)
            return rc;
        if (ev.type == YAML_SEQUENCE_END_EVENT) {
            yaml_event_delete(&ev);
            return CORE_OK;
        }
        io_node *item = NULL;
        rc = build_node(b, &ev, &item);
        yaml_event_delete(&ev);
        if (rc)
            return rc;
        /* NOLINTNEXTLINE(bugprone-sizeof-expression): the elements are pointers */
        if (core_grow((void **)&seq->items, &cap, seq->count + 1, sizeof *seq->items))
            return CORE_ENOMEM;
        seq->items[seq->count++] = item;
    }
}

static int oom(builder *b)
{
    push_error(b->errs, b->doc->file, 0, 0, CORE_ENOMEM,
               "out of memory (or more than %u nodes) while reading the document",
               IO_YAML_MAX_NODES);
    return CORE_ENOMEM;
}

static int build_node(builder *b, yaml_event_t *ev, io_node **out)
{
    int line = (int)ev->start_mark.line + 1, col = (int)ev->start_mark.column + 1;
    io_node *n = NULL;
    int rc = CORE_OK;
    switch (ev->type) {
    case YAML_ALIAS_EVENT: {
        const char *name = (const char *)ev->data.alias.anchor;
        for (size_t i = b->nanchors; i-- > 0;)
            if (strcmp(b->anchors[i].name, name) == 0) {
                *out = b->anchors[i].node;
                return CORE_OK;
            }
        push_error(b->errs, b->doc->file, line, col, CORE_EINVAL,
                   "alias *%s refers to no anchor defined before it", name);
        return CORE_EINVAL;
    }
    case YAML_SCALAR_EVENT:
        n = io_doc_node_new(b->doc, IO_STRING);
        if (!n)
            return oom(b);
        n->str = core_strndup((const char *)ev->data.scalar.value, ev->data.scalar.length);
        if (!n->str)
            return oom(b);
        if (strlen(n->str) != ev->data.scalar.length) {
            push_error(b->errs, b->doc->file, line, col, CORE_EINVAL,
                       "a scalar contains a NUL character");
            return CORE_EINVAL;
        }
        n->quoted = ev->data.scalar.style != YAML_PLAIN_SCALAR_STYLE;
        io_yaml_resolve_scalar(n, (const char *)ev->data.scalar.tag);
        if (ev->data.scalar.anchor)
            rc = add_anchor(b, (const char *)ev->data.scalar.anchor, n);
        break;
    case YAML_SEQUENCE_START_EVENT:
    case YAML_MAPPING_START_EVENT: {
        int is_map = ev->type == YAML_MAPPING_START_EVENT;
        const yaml_char_t *anchor_name =
            is_map ? ev->data.mapping_start.anchor : ev->data.sequence_start.anchor;
        if (b->depth >= IO_YAML_MAX_DEPTH) {
            push_error(b->errs, b->doc->file, line, col, CORE_EINVAL,
                       "nesting deeper than %d levels (job files are never this deep)",
                       IO_YAML_MAX_DEPTH);
            return CORE_EINVAL;
        }
        n = io_doc_node_new(b->doc, is_map ? IO_MAP : IO_SEQ);
        if (!n)
            return oom(b);
        /* The anchor names the collection only once it is complete; an alias
         * inside itself is an error (libyaml would accept it). */
        b->depth++;
        rc = is_map ? build_mapping(b, n) : build_sequence(b, n);
        b->depth--;
        if (rc == CORE_ENOMEM)
            return oom(b);
        if (rc == CORE_OK && anchor_name)
            rc = add_anchor(b, (const char *)anchor_name, n);
        break;
    }
    default:
        push_error(b->errs, b->doc->file, line, col, CORE_EINVAL, "unexpected YAML event");
        return CORE_EINVAL;
    }
    n->line = line;
    n->column = col;
    *out = n;
    return rc;
}

static int check_utf8(const char *file, const char *s, size_t len, core_errlist *errs)
{
    /* libyaml checks too, but its message names no line: find the line. */
    int line = 1, col = 1;
    for (size_t i = 0; i < len;) {
        unsigned char c = (unsigned char)s[i];
        size_t n = c < 0x80 ? 1 : (c >> 5) == 6 ? 2 : (c >> 4) == 14 ? 3 : (c >> 3) == 30 ? 4 : 0;
        int ok = n > 0 && i + n <= len;
        for (size_t k = 1; ok && k < n; k++)
            ok = ((unsigned char)s[i + k] >> 6) == 2;
        if (ok && n == 2 && c < 0xc2)
            ok = 0; /* overlong */
        if (ok && n == 3) {
            unsigned cp = ((c & 0x0fu) << 12) | (((unsigned char)s[i + 1] & 0x3fu) << 6) |
                          ((unsigned char)s[i + 2] & 0x3fu);
            ok = cp >= 0x800 && !(cp >= 0xd800 && cp <= 0xdfff);
        }
        if (ok && n == 4) {
            unsigned cp = ((c & 0x07u) << 18) | (((unsigned char)s[i + 1] & 0x3fu) << 12) |
                          (((unsigned char)s[i + 2] & 0x3fu) << 6) |
                          ((unsigned char)s[i + 3] & 0x3fu);
            ok = cp >= 0x10000 && cp <= 0x10ffff;
        }
        if (!ok) {
            push_error(errs, file, line, col, CORE_EINVAL,
                       "invalid UTF-8 byte 0x%02x: job and soil files must be UTF-8 text", c);
            return CORE_EINVAL;
        }
        if (c == 0) {
            push_error(errs, file, line, col, CORE_EINVAL, "a NUL byte: this is not a text file");
            return CORE_EINVAL;
        }
        if (c == '\n') {
            line++;
            col = 1;
        } else {
            col++;
        }
        i += n;
    }
    return CORE_OK;
}

int io_yaml_load_string(const char *name, const char *text, size_t len, io_doc **out,
                        core_errlist *errs)
{
    builder b;
    int rc = CORE_OK;
    *out = NULL;
    memset(&b, 0, sizeof b);
    b.errs = errs;
    if (len > IO_YAML_MAX_BYTES) {
        push_error(errs, name, 0, 0, CORE_EINVAL,
                   "the file is %zu bytes; job and soil files are limited to %zu MiB", len,
                   IO_YAML_MAX_BYTES / ((size_t)1024 * 1024));
        return CORE_EINVAL;
    }
    if ((rc = check_utf8(name, text, len, errs)))
        return rc;
    b.doc = core_calloc(1, sizeof *b.doc);
    if (!b.doc)
        return CORE_ENOMEM;
    b.doc->file = core_strdup(name ? name : "<input>");
    b.doc->text = core_strndup(text, len);
    b.doc->text_len = len;
    if (!b.doc->file || !b.doc->text) {
        io_doc_free(b.doc);
        return CORE_ENOMEM;
    }
    if (!yaml_parser_initialize(&b.parser)) {
        io_doc_free(b.doc);
        return CORE_ENOMEM;
    }
    yaml_parser_set_input_string(&b.parser, (const unsigned char *)b.doc->text, len);

    yaml_event_t ev;
    int ndocs = 0;
    for (;;) {
        if ((rc = next_event(&b, &ev)))
            goto out;
        yaml_event_type_t t = ev.type;
        if (t == YAML_STREAM_END_EVENT) {
            yaml_event_delete(&ev);
            break;
        }
        if (t == YAML_DOCUMENT_START_EVENT) {
            ndocs++;
            if (ndocs > 1) {
                push_error(errs, b.doc->file, (int)ev.start_mark.line + 1,
                           (int)ev.start_mark.column + 1, CORE_EINVAL,
                           "a second YAML document in the file: a job or soil file holds one");
                yaml_event_delete(&ev);
                rc = CORE_EINVAL;
                goto out;
            }
        } else if (t == YAML_SCALAR_EVENT || t == YAML_SEQUENCE_START_EVENT ||
                   t == YAML_MAPPING_START_EVENT || t == YAML_ALIAS_EVENT) {
            rc = build_node(&b, &ev, &b.doc->root);
            yaml_event_delete(&ev);
            if (rc)
                goto out;
            continue;
        }
        yaml_event_delete(&ev);
    }
    if (!b.doc->root || (b.doc->root->kind == IO_NULL && ndocs <= 1 && len == 0) ||
        (b.doc->root->kind == IO_NULL && b.doc->root->str && b.doc->root->str[0] == '\0')) {
        push_error(errs, b.doc->file, 0, 0, CORE_EINVAL,
                   "the file is empty: expected a job or soil document (a YAML mapping)");
        rc = CORE_EINVAL;
    }
out:
    yaml_parser_delete(&b.parser);
    for (size_t i = 0; i < b.nanchors; i++)
        core_free(b.anchors[i].name);
    core_free(b.anchors);
    if (rc) {
        io_doc_free(b.doc);
        return rc;
    }
    *out = b.doc;
    return CORE_OK;
}

int io_read_file(const char *path, size_t max, char **data, size_t *len, core_error *err)
{
    struct stat st;
    FILE *f = NULL;
    char *buf = NULL;
    *data = NULL;
    *len = 0;
    if (stat(path, &st) != 0) {
        core_error_locate(err, path, 0, 0, NULL);
        return core_error_set(err, CORE_EIO, "cannot open: %s", strerror(errno));
    }
    if (S_ISDIR(st.st_mode)) {
        core_error_locate(err, path, 0, 0, NULL);
        return core_error_set(err, CORE_EINVAL, "is a directory, expected a file");
    }
    if (S_ISREG(st.st_mode) && (unsigned long long)st.st_size > max) {
        core_error_locate(err, path, 0, 0, NULL);
        return core_error_set(err, CORE_EINVAL, "the file is %lld bytes; the limit is %zu bytes",
                              (long long)st.st_size, max);
    }
    f = fopen(path, "rb");
    if (!f) {
        core_error_locate(err, path, 0, 0, NULL);
        return core_error_set(err, CORE_EIO, "cannot open: %s", strerror(errno));
    }
    size_t cap = S_ISREG(st.st_mode) ? (size_t)st.st_size + 1 : 4096, n = 0;
    buf = core_malloc(cap);
    if (!buf)
        goto nomem;
    for (;;) {
        if (n + 1 >= cap) {
            if (cap > max + 1) {
                (void)fclose(f); /* read only: nothing to lose */
                core_free(buf);
                core_error_locate(err, path, 0, 0, NULL);
                return core_error_set(err, CORE_EINVAL, "the input is larger than %zu bytes", max);
            }
            char *nb = core_realloc(buf, cap * 2);
            if (!nb)
                goto nomem;
            buf = nb;
            cap *= 2;
        }
        size_t got = fread(buf + n, 1, cap - n - 1, f);
        n += got;
        if (got == 0)
            break;
    }
    if (ferror(f)) {
        (void)fclose(f); /* read only: the read error is the one to report */
        core_free(buf);
        core_error_locate(err, path, 0, 0, NULL);
        return core_error_set(err, CORE_EIO, "read error: %s", strerror(errno));
    }
    (void)fclose(f); /* read only: a read error was caught by ferror */
    if (n > max) {
        core_free(buf);
        core_error_locate(err, path, 0, 0, NULL);
        return core_error_set(err, CORE_EINVAL, "the input is larger than %zu bytes", max);
    }
    buf[n] = '\0';
    *data = buf;
    *len = n;
    return CORE_OK;
nomem:
    if (f)
        (void)fclose(f); /* read only: nothing to lose */
    core_free(buf);
    return core_error_set(err, CORE_ENOMEM, "out of memory reading %s", path);
}

int io_yaml_load_file(const char *path, io_doc **out, core_errlist *errs)
{
    char *text;
    size_t len;
    core_error e;
    core_error_clear(&e);
    *out = NULL;
    int rc = io_read_file(path, IO_YAML_MAX_BYTES, &text, &len, &e);
    if (rc) {
        if (e.code == CORE_EINVAL && strstr(e.msg, "limit"))
            core_error_set(&e, CORE_EINVAL,
                           "the file is larger than %zu MiB, the limit for job and soil files",
                           IO_YAML_MAX_BYTES / ((size_t)1024 * 1024));
        core_errlist_push(errs, &e);
        return rc;
    }
    rc = io_yaml_load_string(path, text, len, out, errs);
    core_free(text);
    return rc;
}
