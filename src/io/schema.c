/*
 * schema.c - JSON Schema validation of YAML documents, against the schema
 * files in schemas/ (the single source of truth, also readable by any JSON
 * Schema tool).  The schema files are JSON, which libyaml reads as YAML, so
 * one loader serves both.
 *
 * Supported keywords (enough for suffsim's schemas; unknown keywords in a
 * schema file are an error at load time, so a typo in a schema cannot
 * silently switch a check off): type, properties, required,
 * additionalProperties, enum, const, minimum, maximum, exclusiveMinimum,
 * exclusiveMaximum, minItems, maxItems, items, minLength, maxLength, pattern
 * (POSIX extended regular expressions: the subset shared with ECMA-262 is
 * what the schemas use), oneOf, anyOf, allOf, $ref ("#/..." within the file,
 * or "<sibling>.schema.json#/..."), and the annotations default, description,
 * title, $comment, $schema, $id, $defs, examples.
 *
 * Error reporting: every error is located at the offending node with its key
 * path.  For oneOf/anyOf, when no branch matches, the branch whose
 * discriminating constants (a "const" or single-value "enum" property, such
 * as type: criteria) match the value is taken as the one meant, and its
 * errors are reported; otherwise one error lists what was expected.
 *
 * This file: the validator; the schema files (loading, $ref, defaults,
 * lookups) are schema_load.c, what both share schema_int.h.
 */
#include "io_doc.h"
#include "schema_int.h"

#include <math.h>
#include <regex.h>
#include <stdlib.h>
#include <string.h>

/* ---- helpers -------------------------------------------------------------------- */

static void join_key(char *out, size_t size, const char *prefix, const char *key)
{
    if (prefix[0])
        snprintf(out, size, "%s.%s", prefix, key);
    else
        snprintf(out, size, "%s", key);
}

static void join_index(char *out, size_t size, const char *prefix, size_t i)
{
    snprintf(out, size, "%s[%zu]", prefix, i);
}

static void report(vctx *c, const io_node *at, const char *path, const char *fmt, ...)
    __attribute__((format(printf, 4, 5)));

static void report(vctx *c, const io_node *at, const char *path, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    io_errlist_pushv(c->errs, c->doc, at, path, CORE_EINVAL, fmt, ap);
    va_end(ap);
}

/* A short description for messages: the schema's description, if short. */
static const char *hint(const io_node *schema)
{
    const char *d = io_str(io_map_get(schema, "description"), NULL);
    if (d && strlen(d) <= 90)
        return d;
    return NULL;
}

static int type_matches(const char *t, const io_node *n)
{
    if (strcmp(t, "object") == 0)
        return n->kind == IO_MAP;
    if (strcmp(t, "array") == 0)
        return n->kind == IO_SEQ;
    if (strcmp(t, "string") == 0)
        return n->kind == IO_STRING;
    if (strcmp(t, "boolean") == 0)
        return n->kind == IO_BOOL;
    if (strcmp(t, "null") == 0)
        return n->kind == IO_NULL;
    if (strcmp(t, "integer") == 0)
        return n->kind == IO_INT ||
               (n->kind == IO_FLOAT && isfinite(n->num) && n->num == floor(n->num));
    if (strcmp(t, "number") == 0)
        return (n->kind == IO_INT || n->kind == IO_FLOAT) && isfinite(n->num);
    return 0;
}

static const char *type_phrase(const char *t)
{
    if (strcmp(t, "object") == 0)
        return "a mapping";
    if (strcmp(t, "array") == 0)
        return "a list";
    if (strcmp(t, "string") == 0)
        return "a string";
    if (strcmp(t, "boolean") == 0)
        return "true or false";
    if (strcmp(t, "null") == 0)
        return "null";
    if (strcmp(t, "integer") == 0)
        return "an integer";
    if (strcmp(t, "number") == 0)
        return "a finite number";
    return t;
}

static int values_equal(const io_node *a, const io_node *b)
{
    if ((a->kind == IO_INT || a->kind == IO_FLOAT) && (b->kind == IO_INT || b->kind == IO_FLOAT))
        return a->num == b->num;
    if (a->kind != b->kind)
        return 0;
    switch (a->kind) {
    case IO_NULL:
        return 1;
    case IO_BOOL:
        return a->bval == b->bval;
    case IO_STRING:
        return strcmp(a->str, b->str) == 0;
    default:
        return 0; /* collections are not used in enum/const here */
    }
}

/* Does the value satisfy the branch's discriminating constants?  Returns 1 if
 * the branch has such constants and they all match, 0 if it has none, -1 if
 * one of them does not match. */
static int discriminator_match(vctx *c, int file, const io_node *branch, const io_node *node,
                               int depth)
{
    if (depth > 8)
        return 0;
    const io_node *ref = io_map_get(branch, "$ref");
    if (ref && ref->kind == IO_STRING) {
        int f2;
        const io_node *t = io_schema_resolve_ref(c->s, file, ref->str, &f2);
        if (t)
            return discriminator_match(c, f2, t, node, depth + 1);
    }
    const io_node *props = io_map_get(branch, "properties");
    int found = 0;
    if (!props || props->kind != IO_MAP || node->kind != IO_MAP)
        return 0;
    for (size_t i = 0; i < props->count; i++) {
        const io_node *ps = props->pairs[i].value;
        const io_node *k = io_map_get(ps, "const");
        const io_node *en = io_map_get(ps, "enum");
        if (!k && en && en->kind == IO_SEQ && en->count == 1)
            k = en->items[0];
        if (!k)
            continue;
        found = 1;
        const io_node *v = io_map_get(node, props->pairs[i].key->str);
        if (!v || !values_equal(v, k))
            return -1;
    }
    return found;
}

/* Non-zero when an error was already reported at one of the branch's
 * discriminating properties (below path). */
static int discriminator_reported(vctx *c, int file, const io_node *branch, const io_node *node,
                                  const char *path)
{
    const io_node *ref = io_map_get(branch, "$ref");
    if (ref && ref->kind == IO_STRING) {
        int f2;
        const io_node *t = io_schema_resolve_ref(c->s, file, ref->str, &f2);
        return t && t != branch ? discriminator_reported(c, f2, t, node, path) : 0;
    }
    const io_node *props = io_map_get(branch, "properties");
    for (size_t i = 0; props && props->kind == IO_MAP && i < props->count; i++) {
        const io_node *ps = props->pairs[i].value;
        if (!io_map_get(ps, "const") && !io_map_get(ps, "enum"))
            continue;
        char sub[CORE_ERR_PATH];
        join_key(sub, sizeof sub, path, props->pairs[i].key->str);
        for (size_t k = 0; k < c->errs->count; k++)
            if (strcmp(c->errs->items[k].path, sub) == 0)
                return 1;
    }
    (void)node;
    return 0;
}

static void branch_label(const io_node *branch, char *buf, size_t size)
{
    const char *t = io_str(io_map_get(branch, "title"), NULL);
    if (!t)
        t = io_str(io_map_get(branch, "description"), NULL);
    if (t) {
        snprintf(buf, size, "%s", t);
        return;
    }
    const io_node *req = io_map_get(branch, "required");
    if (req && req->kind == IO_SEQ && req->count) {
        size_t n = 0;
        n += (size_t)snprintf(buf + n, size - n, "a mapping with ");
        for (size_t i = 0; i < req->count && n < size; i++)
            n += (size_t)snprintf(buf + n, size - n, "%s'%s'", i ? " and " : "",
                                  io_str(req->items[i], "?"));
        return;
    }
    const char *ty = io_str(io_map_get(branch, "type"), NULL);
    snprintf(buf, size, "%s", ty ? type_phrase(ty) : "another form");
}

static int validate_alternatives(vctx *c, int file, const io_node *list, const io_node *node,
                                 const char *path, int exactly_one)
{
    if (list->kind != IO_SEQ || list->count == 0)
        return 0;
    size_t n = list->count, passed = 0;
    core_errlist *saved = c->errs;
    core_errlist *branch_errs = core_calloc(n, sizeof *branch_errs);
    if (!branch_errs)
        return 1;
    for (size_t i = 0; i < n; i++) {
        core_errlist_init(&branch_errs[i]);
        c->errs = &branch_errs[i];
        if (io_schema_validate_rec(c, file, list->items[i], node, path) == 0 &&
            branch_errs[i].count == 0)
            passed++;
    }
    c->errs = saved;
    int nerr = 0;
    if (passed == 0) {
        /* Which branch did the author mean?  The one whose constants match. */
        long meant = -1;
        int nmeant = 0, nmismatch = 0;
        for (size_t i = 0; i < n; i++) {
            int d = discriminator_match(c, file, list->items[i], node, 0);
            if (d == 1) {
                meant = (long)i;
                nmeant++;
            }
            nmismatch += d < 0;
        }
        if (nmismatch == (int)n && discriminator_reported(c, file, list->items[0], node, path)) {
            /* no branch's constant matches (type: pour) and the value was
             * already reported by its own schema (type: expected one of
             * ...): the branches have nothing to add */
            for (size_t i = 0; i < n; i++)
                core_errlist_free(&branch_errs[i]);
            core_free(branch_errs);
            return 0;
        }
        if (nmeant != 1) {
            /* Or the only branch whose errors are all below this node. */
            for (size_t i = 0; i < n && nmeant != 1; i++) {
                int deeper = branch_errs[i].count > 0;
                for (size_t k = 0; k < branch_errs[i].count; k++)
                    if (strcmp(branch_errs[i].items[k].path, path) == 0)
                        deeper = 0;
                if (deeper) {
                    if (meant >= 0 && nmeant == 0)
                        nmeant = 2;
                    meant = (long)i;
                    nmeant = nmeant == 0 ? 1 : nmeant;
                }
            }
        }
        if (nmeant == 1 && meant >= 0) {
            for (size_t k = 0; k < branch_errs[meant].count; k++)
                core_errlist_push(c->errs, &branch_errs[meant].items[k]);
            nerr = (int)branch_errs[meant].count;
        } else {
            char msg[900], lab[200];
            size_t m = 0;
            char found[120];
            io_node_describe(node, found, sizeof found);
            m += (size_t)snprintf(
                msg + m, sizeof msg - m,
                "expected %s: ", exactly_one ? "exactly one of these forms" : "one of these forms");
            for (size_t i = 0; i < n && m < sizeof msg; i++) {
                branch_label(list->items[i], lab, sizeof lab);
                m += (size_t)snprintf(msg + m, sizeof msg - m, "%s(%zu) %s", i ? "; " : "", i + 1,
                                      lab);
            }
            report(c, node, path, "%s; found %s that matches none", msg, found);
            nerr = 1;
        }
    } else if (exactly_one && passed > 1) {
        char lab[200];
        branch_label(list->items[0], lab, sizeof lab);
        report(c, node, path, "matches %zu of the alternatives where exactly one is allowed",
               passed);
        nerr = 1;
    }
    for (size_t i = 0; i < n; i++)
        core_errlist_free(&branch_errs[i]);
    core_free(branch_errs);
    return nerr;
}

static int validate_object(vctx *c, int file, const io_node *schema, const io_node *node,
                           const char *path)
{
    int nerr = 0;
    char sub[CORE_ERR_PATH];
    const io_node *props = io_map_get(schema, "properties");
    const io_node *req = io_map_get(schema, "required");
    const io_node *addl = io_map_get(schema, "additionalProperties");
    if (req && req->kind == IO_SEQ) {
        for (size_t i = 0; i < req->count; i++) {
            const char *k = io_str(req->items[i], NULL);
            if (k && !io_map_get(node, k)) {
                const io_node *ps = io_map_get(props, k);
                const char *h = hint(ps);
                report(c, node, path, "missing required key '%s'%s%s%s", k, h ? " (" : "",
                       h ? h : "", h ? ")" : "");
                nerr++;
            }
        }
    }
    for (size_t i = 0; i < node->count; i++) {
        const char *k = node->pairs[i].key->str;
        const io_node *v = node->pairs[i].value;
        const io_node *ps = io_map_get(props, k);
        join_key(sub, sizeof sub, path, k);
        if (ps) {
            nerr += io_schema_validate_rec(c, file, ps, v, sub);
        } else if (addl && addl->kind == IO_BOOL && !addl->bval) {
            /* An unknown key is usually a typo: suggest the nearest known key. */
            const char *best = NULL;
            int bestd = 1000;
            char allowed[600];
            size_t m = 0;
            allowed[0] = '\0';
            for (size_t j = 0; props && props->kind == IO_MAP && j < props->count; j++) {
                const char *cand = props->pairs[j].key->str;
                int d = core_edit_distance(k, cand);
                if (d < bestd) {
                    bestd = d;
                    best = cand;
                }
                if (m < sizeof allowed)
                    m += (size_t)snprintf(allowed + m, sizeof allowed - m, "%s%s", j ? ", " : "",
                                          cand);
            }
            size_t klen = strlen(k);
            int close = best && bestd <= (klen > 6 ? 3 : 2) && (size_t)bestd < klen;
            core_error e;
            core_error_clear(&e);
            if (close)
                core_error_set(&e, CORE_EINVAL, "unknown key '%s' (did you mean '%s'?)", k, best);
            else
                core_error_set(&e, CORE_EINVAL, "unknown key '%s'; expected one of: %s", k,
                               allowed[0] ? allowed : "(no keys)");
            io_error_at(&e, c->doc, node->pairs[i].key, sub);
            core_errlist_push(c->errs, &e);
            nerr++;
        } else if (addl && addl->kind == IO_MAP) {
            nerr += io_schema_validate_rec(c, file, addl, v, sub);
        }
    }
    return nerr;
}

int io_schema_validate_rec(vctx *c, int file, const io_node *schema, const io_node *node,
                           const char *path)
{
    int nerr = 0;
    char found[160], sub[CORE_ERR_PATH];
    if (!schema || schema->kind != IO_MAP)
        return 0;
    if (c->depth > 2 * IO_YAML_MAX_DEPTH) {
        report(c, node, path, "the document nests too deeply to validate");
        return 1;
    }
    c->depth++;
    io_node_describe(node, found, sizeof found);
    const char *h = hint(schema);

    const io_node *ref = io_map_get(schema, "$ref");
    if (ref && ref->kind == IO_STRING) {
        int f2 = file;
        const io_node *target = io_schema_resolve_ref(c->s, file, ref->str, &f2);
        if (!target) {
            report(c, node, path, "internal error: schema reference '%s' cannot be resolved",
                   ref->str);
            nerr++;
        } else {
            nerr += io_schema_validate_rec(c, f2, target, node, path);
        }
    }

    const io_node *type = io_map_get(schema, "type");
    if (type) {
        int ok = 0;
        char want[200];
        want[0] = '\0';
        if (type->kind == IO_STRING) {
            ok = type_matches(type->str, node);
            snprintf(want, sizeof want, "%s", type_phrase(type->str));
        } else if (type->kind == IO_SEQ) {
            size_t m = 0;
            for (size_t i = 0; i < type->count; i++) {
                const char *t = io_str(type->items[i], "");
                ok |= type_matches(t, node);
                m += (size_t)snprintf(want + m, sizeof want - m, "%s%s", i ? " or " : "",
                                      type_phrase(t));
            }
        }
        if (!ok) {
            report(c, node, path, "expected %s%s%s%s, found %s", want, h ? " (" : "", h ? h : "",
                   h ? ")" : "", found);
            c->depth--;
            return nerr + 1; /* the other keywords would only repeat this */
        }
    }

    const io_node *en = io_map_get(schema, "enum");
    if (en && en->kind == IO_SEQ) {
        int ok = 0;
        for (size_t i = 0; i < en->count; i++)
            ok |= values_equal(node, en->items[i]);
        if (!ok) {
            char list[500];
            size_t m = 0;
            const char *best = NULL;
            int bestd = 1000;
            for (size_t i = 0; i < en->count && m < sizeof list; i++) {
                m += (size_t)snprintf(list + m, sizeof list - m, "%s%s", i ? ", " : "",
                                      en->items[i]->str ? en->items[i]->str : "?");
                if (node->kind == IO_STRING && en->items[i]->kind == IO_STRING) {
                    int d = core_edit_distance(node->str, en->items[i]->str);
                    if (d < bestd) {
                        bestd = d;
                        best = en->items[i]->str;
                    }
                }
            }
            if (best && bestd <= 2 && (size_t)bestd < strlen(node->str))
                report(c, node, path, "expected one of: %s; found %s (did you mean '%s'?)", list,
                       found, best);
            else
                report(c, node, path, "expected one of: %s; found %s", list, found);
            nerr++;
        }
    }
    const io_node *k = io_map_get(schema, "const");
    if (k && !values_equal(node, k)) {
        report(c, node, path, "expected %s, found %s", k->str ? k->str : "a fixed value", found);
        nerr++;
    }

    if (node->kind == IO_INT || node->kind == IO_FLOAT) {
        static const struct {
            const char *kw;
            const char *op;
            int strict, upper;
        } bounds[] = {{"minimum", ">=", 0, 0},
                      {"maximum", "<=", 0, 1},
                      {"exclusiveMinimum", ">", 1, 0},
                      {"exclusiveMaximum", "<", 1, 1}};
        for (int b = 0; b < 4; b++) {
            const io_node *bn = io_map_get(schema, bounds[b].kw);
            if (!bn || (bn->kind != IO_INT && bn->kind != IO_FLOAT))
                continue;
            double lim = bn->num, v = node->num;
            int ok = bounds[b].upper ? (bounds[b].strict ? v < lim : v <= lim)
                                     : (bounds[b].strict ? v > lim : v >= lim);
            if (!ok) {
                report(c, node, path, "expected a value %s %s%s%s%s, found %s", bounds[b].op,
                       bn->str, h ? " (" : "", h ? h : "", h ? ")" : "", node->str);
                nerr++;
            }
        }
    }

    if (node->kind == IO_STRING) {
        const io_node *mn = io_map_get(schema, "minLength");
        const io_node *mx = io_map_get(schema, "maxLength");
        size_t len = strlen(node->str);
        if (mn && (double)len < mn->num) {
            report(c, node, path, "expected a string of at least %s characters, found %s", mn->str,
                   found);
            nerr++;
        }
        if (mx && (double)len > mx->num) {
            report(c, node, path, "expected a string of at most %s characters, found %zu", mx->str,
                   len);
            nerr++;
        }
        const io_node *pat = io_map_get(schema, "pattern");
        if (pat && pat->kind == IO_STRING) {
            regex_t re;
            if (regcomp(&re, pat->str, REG_EXTENDED | REG_NOSUB) == 0) {
                if (regexec(&re, node->str, 0, NULL, 0) != 0) {
                    report(c, node, path, "expected a string matching %s%s%s%s, found %s", pat->str,
                           h ? " (" : "", h ? h : "", h ? ")" : "", found);
                    nerr++;
                }
                regfree(&re);
            }
        }
    }

    if (node->kind == IO_SEQ) {
        const io_node *mn = io_map_get(schema, "minItems");
        const io_node *mx = io_map_get(schema, "maxItems");
        if (mn && (double)node->count < mn->num) {
            report(c, node, path, "expected at least %s item%s, found %zu", mn->str,
                   mn->num == 1 ? "" : "s", node->count);
            nerr++;
        }
        if (mx && (double)node->count > mx->num) {
            report(c, node, path, "expected at most %s items, found %zu", mx->str, node->count);
            nerr++;
        }
        const io_node *items = io_map_get(schema, "items");
        if (items && items->kind == IO_MAP)
            for (size_t i = 0; i < node->count; i++) {
                join_index(sub, sizeof sub, path, i);
                nerr += io_schema_validate_rec(c, file, items, node->items[i], sub);
            }
    }

    if (node->kind == IO_MAP)
        nerr += validate_object(c, file, schema, node, path);

    const io_node *all = io_map_get(schema, "allOf");
    if (all && all->kind == IO_SEQ)
        for (size_t i = 0; i < all->count; i++)
            nerr += io_schema_validate_rec(c, file, all->items[i], node, path);
    const io_node *one = io_map_get(schema, "oneOf");
    if (one)
        nerr += validate_alternatives(c, file, one, node, path, 1);
    const io_node *any = io_map_get(schema, "anyOf");
    if (any)
        nerr += validate_alternatives(c, file, any, node, path, 0);
    c->depth--;
    return nerr;
}

int io_schema_validate_at(const io_schema *schema, const char *pointer, const io_doc *doc,
                          const io_node *node, const char *prefix, core_errlist *errs)
{
    vctx c = {(io_schema *)schema, doc, errs, 0};
    int file = 0;
    const io_node *s = io_doc_root(schema->files[0].doc);
    if (pointer && *pointer) {
        s = io_schema_resolve_ref(c.s, 0, pointer, &file);
        if (!s) {
            core_error e;
            core_error_clear(&e);
            core_error_set(&e, CORE_EINVAL, "internal error: no schema at %s", pointer);
            core_errlist_push(errs, &e);
            return 1;
        }
    }
    size_t before = errs->count + errs->dropped;
    io_schema_validate_rec(&c, file, s, node, prefix ? prefix : "");
    return (int)(errs->count + errs->dropped - before);
}

int io_schema_validate(const io_schema *schema, const io_doc *doc, const io_node *node,
                       const char *prefix, core_errlist *errs)
{
    return io_schema_validate_at(schema, NULL, doc, node, prefix, errs);
}
