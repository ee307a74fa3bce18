/*
 * plan.c - from a job file to the list of its runs.
 *
 * A run's parameters are the job document with `sweep` and `description`
 * removed, the sweep's values set at their paths, a psd `file:` include
 * inlined, and every schema default filled in.  The run id is the first
 * SCHED_ID_LEN hex characters of the SHA-256 of the canonical JSON of those
 * parameters (io_json_canonical: sorted keys, shortest round-trip numbers),
 * so equal parameters give equal ids on every machine, and any change to a
 * parameter, a default or the soil gives a new run.
 */
#include "sched_int.h"

#include <libgen.h>
#include <stdlib.h>
#include <string.h>

void sched_plan_free(sched_plan *plan)
{
    if (!plan)
        return;
    for (size_t i = 0; plan->runs && i < plan->n; i++) {
        core_free(plan->runs[i].json);
        io_doc_free(plan->runs[i].own_doc);
    }
    core_free(plan->runs);
    io_doc_free(plan->doc);
    core_free(plan->study);
    core_free(plan->job_path);
    core_free(plan->job_text);
    core_free(plan);
}

const char *sched_plan_study(const sched_plan *p)
{
    return p->study;
}
const char *sched_plan_job_path(const sched_plan *p)
{
    return p->job_path ? p->job_path : "";
}
const char *sched_plan_job_text(const sched_plan *p)
{
    return p->job_text ? p->job_text : "";
}
size_t sched_plan_count(const sched_plan *p)
{
    return p->n;
}
const char *sched_plan_run_id(const sched_plan *p, size_t i)
{
    return p->runs[i].id;
}
const io_node *sched_plan_run_params(const sched_plan *p, size_t i)
{
    return p->runs[i].params;
}
const char *sched_plan_run_json(const sched_plan *p, size_t i)
{
    return p->runs[i].json;
}

long sched_plan_find(const sched_plan *p, const char *id)
{
    size_t len = strlen(id);
    long found = -1;
    if (len < 6)
        return -1;
    for (size_t i = 0; i < p->n; i++)
        if (strncmp(p->runs[i].id, id, len) == 0) {
            if (found >= 0)
                return -1; /* ambiguous */
            found = (long)i;
        }
    return found;
}

static void push_err(core_errlist *errs, const io_doc *doc, const io_node *at, const char *path,
                     int code, const char *fmt, const char *a, const char *b)
{
    core_error e;
    core_error_clear(&e);
    core_error_set(&e, code, fmt, a, b);
    if (doc)
        io_error_at(&e, doc, at, path);
    core_errlist_push(errs, &e);
}

/* Remove key from a mapping (the node stays in the document's arena). */
static void map_remove(io_node *map, const char *key)
{
    for (size_t i = 0; map && map->kind == IO_MAP && i < map->count; i++)
        if (strcmp(map->pairs[i].key->str, key) == 0) {
            memmove(&map->pairs[i], &map->pairs[i + 1], (map->count - i - 1) * sizeof *map->pairs);
            map->count--;
            return;
        }
}

/* Set a copy of value at "a.b[2].c" below root.  Missing mapping keys are
 * created (the schema then decides whether they are allowed); list indices
 * must exist. */
static int set_path(io_doc *doc, io_node *root, const char *path, const io_node *value,
                    core_error *err)
{
    io_node *cur = root;
    const char *p = path;
    char key[256];
    while (*p) {
        size_t k = 0;
        while (*p && *p != '.' && *p != '[' && k + 1 < sizeof key)
            key[k++] = *p++;
        key[k] = '\0';
        if (!k || cur->kind != IO_MAP)
            return core_error_set(err, CORE_EINVAL, "sweep path '%s': '%s' is not inside a mapping",
                                  path, k ? key : "(empty)");
        io_node *child = io_map_get(cur, key);
        long idx = -1;
        if (*p == '[') {
            char *end;
            idx = strtol(p + 1, &end, 10);
            if (*end != ']' || idx < 0)
                return core_error_set(err, CORE_EINVAL, "sweep path '%s': bad index", path);
            p = end + 1;
            if (!child || child->kind != IO_SEQ || (size_t)idx >= child->count)
                return core_error_set(err, CORE_EINVAL, "sweep path '%s': '%s' has no item %ld",
                                      path, key, idx);
        }
        int last = (*p == '\0');
        if (*p == '.')
            p++;
        if (last) {
            io_node *v = io_doc_copy(doc, value);
            if (!v)
                return core_error_set(err, CORE_ENOMEM, "out of memory");
            if (idx >= 0)
                child->items[idx] = v;
            else if (io_doc_map_set(doc, cur, key, v))
                return core_error_set(err, CORE_ENOMEM, "out of memory");
            return CORE_OK;
        }
        if (idx >= 0) {
            cur = child->items[idx];
        } else if (child) {
            cur = child;
        } else {
            io_node *m = io_doc_new_collection(doc, IO_MAP);
            if (!m || io_doc_map_set(doc, cur, key, m))
                return core_error_set(err, CORE_ENOMEM, "out of memory");
            cur = m;
        }
    }
    return core_error_set(err, CORE_EINVAL, "empty sweep path");
}

/* The job's chosen fidelity (`fidelity: NAME`): its profile in
 * `fidelities.NAME` maps parameter paths to values, set in every run before
 * the sweep's (so a sweep can still vary them); a null value removes the
 * key (e.g. psd.truncate: null runs every fraction).  `fidelities` is
 * dropped from the runs' parameters, the name stays. */
static int apply_fidelity(io_doc *doc, io_node *base, const io_node *root, core_errlist *errs)
{
    const io_node *name = io_map_get(root, "fidelity");
    const io_node *all = io_map_get(root, "fidelities");
    map_remove(base, "fidelities");
    if (!name || name->defaulted)
        return CORE_OK;
    const io_node *prof = io_map_get(all, name->str);
    if (!prof || prof->kind != IO_MAP) {
        char have[512] = "";
        size_t len = 0;
        for (size_t i = 0; all && all->kind == IO_MAP && i < all->count && len < 400; i++)
            len += (size_t)snprintf(have + len, sizeof have - len, "%s%s", i ? ", " : "",
                                    all->pairs[i].key->str);
        push_err(errs, doc, name, "fidelity", CORE_EINVAL,
                 "no profile '%s' under fidelities (the job defines: %s)", name->str,
                 have[0] ? have : "none");
        return CORE_EINVAL;
    }
    for (size_t i = 0; i < prof->count; i++) {
        const char *path = prof->pairs[i].key->str;
        const io_node *v = prof->pairs[i].value;
        char where[300];
        snprintf(where, sizeof where, "fidelities.%s.%s", name->str, path);
        if (strncmp(path, "fidelit", 7) == 0 || strcmp(path, "study") == 0 ||
            strcmp(path, "type") == 0 || strncmp(path, "sweep", 5) == 0) {
            push_err(errs, doc, prof->pairs[i].key, where, CORE_EINVAL,
                     "'%s' cannot be set by a fidelity profile%s", path, "");
            return CORE_EINVAL;
        }
        if (v->kind == IO_NULL) {
            char parent[256];
            snprintf(parent, sizeof parent, "%s", path);
            char *dot = strrchr(parent, '.');
            if (dot) {
                *dot = 0;
                map_remove(io_path_get(base, parent), dot + 1);
            } else {
                map_remove(base, parent);
            }
            continue;
        }
        core_error e;
        core_error_clear(&e);
        int rc = set_path(doc, base, path, v, &e);
        if (rc) {
            io_error_at(&e, doc, prof->pairs[i].key, where);
            core_errlist_push(errs, &e);
            return rc;
        }
    }
    return CORE_OK;
}

/* Replace psd.file by the soil file's content: the job's own psd keys win
 * over the soil's, except those only filled in as defaults. */
static int inline_psd(io_doc *doc, io_node *run, const char *job_dir, core_errlist *errs)
{
    io_node *psd_node = io_map_get(run, "psd");
    const io_node *file = io_map_get(psd_node, "file");
    if (!file || file->kind != IO_STRING)
        return CORE_OK;
    char path[2048];
    if (file->str[0] == '/')
        snprintf(path, sizeof path, "%s", file->str);
    else
        snprintf(path, sizeof path, "%s/%s", job_dir, file->str);
    io_doc *soil = NULL;
    int rc = io_yaml_load_file(path, &soil, errs);
    if (rc)
        return rc;
    const io_node *sr = io_doc_root(soil);
    if (!sr || sr->kind != IO_MAP) {
        push_err(errs, doc, file, "psd.file", CORE_EINVAL, "soil file '%s' is not a mapping%s",
                 path, "");
        io_doc_free(soil);
        return CORE_EINVAL;
    }
    for (size_t i = 0; i < sr->count; i++) {
        const char *k = sr->pairs[i].key->str;
        const io_node *mine = io_map_get(psd_node, k);
        if (mine && !mine->defaulted)
            continue;
        io_node *v = io_doc_copy(doc, sr->pairs[i].value);
        if (!v || io_doc_map_set(doc, psd_node, k, v)) {
            io_doc_free(soil);
            return CORE_ENOMEM;
        }
    }
    io_doc_free(soil);
    map_remove(psd_node, "file");
    return CORE_OK;
}

/* io_doc_copy does not carry the `defaulted` marks; copy them over (the
 * trees have the same shape). */
static void copy_marks(io_node *dst, const io_node *src)
{
    dst->defaulted = src->defaulted;
    if (dst->kind == IO_SEQ && src->kind == IO_SEQ && dst->count == src->count)
        for (size_t i = 0; i < dst->count; i++)
            copy_marks(dst->items[i], src->items[i]);
    if (dst->kind == IO_MAP && src->kind == IO_MAP && dst->count == src->count)
        for (size_t i = 0; i < dst->count; i++)
            copy_marks(dst->pairs[i].value, src->pairs[i].value);
}

/* The blocks the run's job type reads that the job leaves out, as empty
 * mappings marked defaulted: the schema's defaults then fill them like the
 * blocks the job writes. */
static int make_blocks(io_doc *doc, io_node *params)
{
    const sched_job_type *t = sched_job_type_find(io_str(io_map_get(params, "type"), ""));
    for (size_t i = 0; t && t->blocks && t->blocks[i]; i++) {
        if (io_map_get(params, t->blocks[i]))
            continue;
        io_node *m = io_doc_new_collection(doc, IO_MAP);
        if (!m || io_doc_map_set(doc, params, t->blocks[i], m))
            return CORE_ENOMEM;
        m->line = params->line;
        m->column = params->column;
        m->defaulted = 1;
    }
    return CORE_OK;
}

static void hash_id(const char *text, size_t len, char id[SCHED_ID_LEN + 1])
{
    char hex[65];
    core_sha256_hex(text, len, hex);
    memcpy(id, hex, SCHED_ID_LEN);
    id[SCHED_ID_LEN] = '\0';
}

/* Hash everything, fill seed/type/cell of a resolved run. */
static int finish_run(io_doc *doc, plan_run *r, core_error *err)
{
    core_buf b;
    core_buf_init(&b);
    if (io_json_canonical(r->params, &b)) {
        core_buf_free(&b);
        return core_error_set(err, CORE_ENOMEM, "out of memory");
    }
    hash_id(b.data, b.len, r->id);
    r->json = core_buf_take(&b);
    r->seed = (uint64_t)io_num(io_map_get(r->params, "seed"), 1);
    const char *type = io_str(io_map_get(r->params, "type"), "");
    if (!(r->type = sched_job_type_find(type)))
        return core_error_set(err, CORE_EINVAL, "job type '%s' is not known to this suffsim", type);
    /* The cell: the same parameters without the seed (a shallow map). */
    io_node *m = io_doc_new_collection(doc, IO_MAP);
    if (!m)
        return core_error_set(err, CORE_ENOMEM, "out of memory");
    for (size_t i = 0; i < r->params->count; i++)
        if (strcmp(r->params->pairs[i].key->str, "seed") != 0 &&
            io_doc_map_set(doc, m, r->params->pairs[i].key->str, r->params->pairs[i].value))
            return core_error_set(err, CORE_ENOMEM, "out of memory");
    if (io_json_canonical(m, &b)) {
        core_buf_free(&b);
        return core_error_set(err, CORE_ENOMEM, "out of memory");
    }
    hash_id(b.data, b.len, r->cell);
    core_buf_free(&b);
    return CORE_OK;
}

/* The sweep's lists: paths and value lists, checked. */
typedef struct sweep {
    size_t n;
    const char *path[64];
    const io_node *values[64];
    int zip;
    size_t runs;
} sweep;

static int read_sweep(const io_doc *doc, const io_node *root, sweep *sw, core_errlist *errs)
{
    memset(sw, 0, sizeof *sw);
    sw->runs = 1;
    const io_node *s = io_map_get(root, "sweep");
    if (!s)
        return CORE_OK;
    sw->zip = strcmp(io_str(io_map_get(s, "combine"), "product"), "zip") == 0;
    const io_node *ps = io_map_get(s, "parameters");
    if (!ps || ps->kind != IO_MAP || ps->count == 0)
        return CORE_OK;
    if (ps->count > 64) {
        push_err(errs, doc, ps, "sweep.parameters", CORE_EINVAL, "at most 64 swept parameters%s%s",
                 "", "");
        return CORE_EINVAL;
    }
    for (size_t i = 0; i < ps->count; i++) {
        const char *path = ps->pairs[i].key->str;
        const io_node *v = ps->pairs[i].value;
        if (strcmp(path, "study") == 0 || strcmp(path, "type") == 0 ||
            strncmp(path, "sweep", 5) == 0) {
            push_err(errs, doc, ps->pairs[i].key, "sweep.parameters", CORE_EINVAL,
                     "'%s' cannot be swept (a study has one name, one type and one sweep)%s", path,
                     "");
            return CORE_EINVAL;
        }
        if (strncmp(path, "fidelit", 7) == 0) {
            /* the profile is applied once, before the sweep: a swept name
             * would label runs that are all the same profile's */
            push_err(errs, doc, ps->pairs[i].key, "sweep.parameters", CORE_EINVAL,
                     "'%s' cannot be swept: the fidelity profile is applied once, before the "
                     "sweep; sweep the profiles' parameters themselves (combine: zip), or give "
                     "each profile its own copy of the job (fidelity: NAME)%s",
                     path, "");
            return CORE_EINVAL;
        }
        if (v->kind != IO_SEQ || v->count == 0) {
            push_err(errs, doc, v, "sweep.parameters", CORE_EINVAL,
                     "'%s': expected a non-empty list of values%s", path, "");
            return CORE_EINVAL;
        }
        sw->path[sw->n] = path;
        sw->values[sw->n] = v;
        sw->n++;
        if (sw->zip) {
            if (i == 0)
                sw->runs = v->count;
            else if (v->count != sw->runs) {
                char a[32], b[32];
                snprintf(a, sizeof a, "%zu", v->count);
                snprintf(b, sizeof b, "%zu", sw->runs);
                push_err(errs, doc, v, "sweep.parameters", CORE_EINVAL,
                         "combine: zip needs lists of equal length; this one has %s values, "
                         "the first %s",
                         a, b);
                return CORE_EINVAL;
            }
        } else {
            if (sw->runs > 10000000 / v->count) {
                push_err(errs, doc, ps, "sweep.parameters", CORE_EINVAL,
                         "the sweep has more than 10 million runs%s%s", "", "");
                return CORE_EINVAL;
            }
            sw->runs *= v->count;
        }
    }
    return CORE_OK;
}

static char *dup_dirname(const char *path)
{
    char *tmp = core_strdup(path);
    if (!tmp)
        return NULL;
    char *d = core_strdup(dirname(tmp));
    core_free(tmp);
    return d;
}

/* ---- every error once, with the sweep points it concerns ------------------- */

#define PE_SHOWN 8

typedef struct plan_err {
    core_error e;
    int base;       /* of the job as written: no point to name */
    size_t npoints; /* the sweep points it was found in */
    size_t shown[PE_SHOWN];
} plan_err;

typedef struct err_set {
    plan_err *v;
    size_t n, cap;
    int failed; /* out of memory */
} err_set;

/* One mistake is one (file, key path, message), wherever in the points. */
static int same_err(const core_error *a, const core_error *b)
{
    return strcmp(a->file, b->file) == 0 && strcmp(a->path, b->path) == 0 &&
           strcmp(a->msg, b->msg) == 0;
}

static void err_add(err_set *s, const core_error *e, int base, size_t point)
{
    for (size_t i = 0; i < s->n; i++) {
        plan_err *x = &s->v[i];
        if (!same_err(&x->e, e))
            continue;
        if (x->base || base)
            return;
        size_t last = x->npoints <= PE_SHOWN ? x->shown[x->npoints - 1] : (size_t)-1;
        if (x->npoints > PE_SHOWN || last != point) { /* once per point */
            if (x->npoints < PE_SHOWN)
                x->shown[x->npoints] = point;
            x->npoints++;
        }
        return;
    }
    if (core_grow((void **)&s->v, &s->cap, s->n + 1, sizeof *s->v)) {
        s->failed = 1;
        return;
    }
    plan_err *x = &s->v[s->n++];
    memset(x, 0, sizeof *x);
    x->e = *e;
    x->base = base;
    if (!base) {
        x->npoints = 1;
        x->shown[0] = point;
    }
}

/* Move the errors of list into the set (list emptied). */
static void err_take(err_set *s, core_errlist *list, int base, size_t point)
{
    for (size_t i = 0; i < list->count; i++)
        err_add(s, &list->items[i], base, point);
    list->count = 0;
    list->dropped = 0;
}

/* The sweep's values of point r: "seed = 4, container.diameter = 60". */
static void point_label(const sweep *sw, size_t r, char *buf, size_t size)
{
    size_t rest = r, at = 0;
    size_t pick[64];
    for (size_t k = sw->n; k-- > 0;) {
        pick[k] = sw->zip ? r : rest % sw->values[k]->count;
        if (!sw->zip)
            rest /= sw->values[k]->count;
    }
    buf[0] = '\0';
    for (size_t k = 0; k < sw->n && at < size; k++) {
        /* cppcheck-suppress uninitvar ; the loop above writes pick[0..sw->n), sw->n <= 64 */
        const io_node *v = sw->values[k]->items[pick[k]];
        const char *text = v->str              ? v->str
                           : v->kind == IO_SEQ ? "[...]"
                           : v->kind == IO_MAP ? "{...}"
                                               : "null";
        at += (size_t)snprintf(buf + at, size - at, "%s%s = %s", k ? ", " : "", sw->path[k], text);
    }
}

/* The set into errs, each error once, naming the points of the sweep it
 * concerns when that is not all of them. */
static void err_emit(const err_set *s, const sweep *sw, core_errlist *errs)
{
    for (size_t i = 0; i < s->n; i++) {
        core_error e = s->v[i].e;
        const plan_err *x = &s->v[i];
        char where[600] = "";
        if (!x->base && sw->runs > 1) {
            if (x->npoints == sw->runs) {
                snprintf(where, sizeof where, " (every sweep point)");
            } else if (x->npoints == 1) {
                char label[512];
                point_label(sw, x->shown[0], label, sizeof label);
                snprintf(where, sizeof where, " (sweep point %zu of %zu: %s)", x->shown[0] + 1,
                         sw->runs, label);
            } else {
                size_t at = (size_t)snprintf(where, sizeof where, " (sweep points ");
                for (size_t k = 0; k < x->npoints && k < PE_SHOWN && at < sizeof where; k++)
                    at += (size_t)snprintf(where + at, sizeof where - at, "%s%zu", k ? ", " : "",
                                           x->shown[k] + 1);
                if (at < sizeof where)
                    snprintf(where + at, sizeof where - at, "%s of %zu)",
                             x->npoints > PE_SHOWN ? ", ..." : "", sw->runs);
            }
        }
        size_t n = strnlen(e.msg, sizeof e.msg);
        snprintf(e.msg + n, sizeof e.msg - n, "%s", where);
        core_errlist_push(errs, &e);
    }
}

/* Non-zero when the path is key or below it ("psd", "psd.x", "psd[0]"). */
static int under(const char *path, const char *key)
{
    size_t n = strlen(key);
    return strncmp(path, key, n) == 0 && (path[n] == '\0' || path[n] == '.' || path[n] == '[');
}

static int any_under(const core_errlist *list, size_t from, const char *key)
{
    for (size_t i = from; i < list->count; i++)
        if (under(list->items[i].path, key))
            return 1;
    return 0;
}

static int any_base_under(const err_set *s, const char *key)
{
    for (size_t i = 0; i < s->n; i++)
        if (s->v[i].base && under(s->v[i].e.path, key))
            return 1;
    return 0;
}

/* One sweep point: its parameters resolved and checked; every problem goes
 * to pe.  CORE_OK, CORE_EINVAL (problems in pe) or CORE_ENOMEM. */
static int plan_point(sched_plan *plan, const io_node *base, const sweep *sw, size_t r,
                      const io_schema *schema, const char *job_dir, core_errlist *pe)
{
    plan_run *run = &plan->runs[r];
    core_error e;
    if (!(run->params = io_doc_copy(plan->doc, base)))
        return CORE_ENOMEM;
    copy_marks(run->params, base);
    size_t rest = r;
    for (size_t k = sw->n; k-- > 0;) { /* the last list varies fastest */
        size_t pick = sw->zip ? r : rest % sw->values[k]->count;
        if (!sw->zip)
            rest /= sw->values[k]->count;
        core_error_clear(&e);
        if (set_path(plan->doc, run->params, sw->path[k], sw->values[k]->items[pick], &e)) {
            if (e.code == CORE_ENOMEM)
                return CORE_ENOMEM;
            io_error_at(&e, plan->doc, sw->values[k], "sweep.parameters");
            core_errlist_push(pe, &e);
        }
    }
    if (make_blocks(plan->doc, run->params) || sched_material_profile(plan->doc, run->params))
        return CORE_ENOMEM;
    /* the schema on the point as written (its psd `file:` still a name) */
    io_schema_validate(schema, plan->doc, run->params, "", pe);
    /* the psd, with its soil file, where the schema found it sound: errors
     * located in the file they are in */
    io_node *psd_node = io_map_get(run->params, "psd");
    int psd_ok = 1;
    if (psd_node && !any_under(pe, 0, "psd") && !any_under(pe, 0, "sweep.parameters")) {
        psd p;
        psd_ok = io_psd_read(plan->doc, psd_node, "psd", &p, NULL, pe) == CORE_OK;
    }
    if (!psd_ok || pe->count)
        return CORE_EINVAL;
    /* the soil inlined, and the schema again on the parameters as they run */
    size_t before = pe->count;
    int has_file = io_map_get(psd_node, "file") != NULL;
    int rc = inline_psd(plan->doc, run->params, job_dir, pe);
    if (rc == CORE_ENOMEM)
        return rc;
    if (has_file && !rc)
        io_schema_validate(schema, plan->doc, run->params, "", pe);
    if (rc || pe->count > before)
        return CORE_EINVAL;
    if ((rc = io_schema_apply_defaults(schema, plan->doc, run->params)))
        return rc;
    core_error_clear(&e);
    if ((rc = finish_run(plan->doc, run, &e))) {
        core_errlist_push(pe, &e);
        return rc;
    }
    /* what the job type would reject for its input */
    sched_check_fn check = sched_job_check_find(run->type->name);
    if (check) {
        sched_run_ctx ctx;
        memset(&ctx, 0, sizeof ctx);
        ctx.doc = plan->doc;
        ctx.params = run->params;
        ctx.seed = run->seed;
        ctx.run_id = run->id;
        ctx.study = plan->study;
        if ((rc = check(&ctx, pe)) == CORE_ENOMEM)
            return rc;
    }
    return pe->count ? CORE_EINVAL : CORE_OK;
}

int sched_plan_load(const char *job_path, sched_plan **out, core_errlist *errs)
{
    io_doc_kind kind;
    io_schema *schema = NULL;
    char *job_dir = NULL;
    core_error e;
    core_error_clear(&e);
    core_errlist pe;
    core_errlist_init(&pe);
    err_set es = {NULL, 0, 0, 0};
    sweep sw;
    memset(&sw, 0, sizeof sw);
    sw.runs = 1;
    *out = NULL;
    sched_plan *plan = core_calloc(1, sizeof *plan);
    if (!plan)
        return CORE_ENOMEM;
    size_t before = errs->count;
    int rc = io_load_document(job_path, &plan->doc, &kind, errs);
    if (rc) {
        /* The job as written has mistakes.  When it is a job at all, its
         * sweep points are checked too, so that every mistake shows at once
         * (a missing container and a soil file that does not exist). */
        err_take(&es, errs, 1, 0);
        errs->count = before;
        core_errlist scratch;
        core_errlist_init(&scratch);
        const io_node *root = NULL;
        if (rc == CORE_EINVAL && io_yaml_load_file(job_path, &plan->doc, &scratch) == CORE_OK)
            root = io_doc_root(plan->doc);
        core_errlist_free(&scratch);
        if (!root || root->kind != IO_MAP || !io_map_get(root, "study") ||
            !io_map_get(root, "type") || any_base_under(&es, "type") ||
            any_base_under(&es, "sweep") || any_base_under(&es, "fidelity") ||
            any_base_under(&es, "fidelities"))
            goto out_emit;
        kind = IO_DOC_JOB;
    }
    io_node *root = io_doc_root(plan->doc);
    if (kind != IO_DOC_JOB) {
        push_err(errs, plan->doc, root, "", CORE_EINVAL,
                 "'%s' is a soil file, not a job: `suffsim run` needs a job with study and type%s",
                 job_path, "");
        rc = CORE_EINVAL;
        goto out_free_plan;
    }
    size_t tlen;
    const char *text = io_doc_text(plan->doc, &tlen);
    plan->study = core_strdup(io_str(io_map_get(root, "study"), ""));
    plan->job_path = core_strdup(job_path);
    plan->job_text = core_strdup(text ? text : "");
    job_dir = dup_dirname(job_path);
    if (!plan->study || !plan->job_path || !plan->job_text || !job_dir) {
        rc = CORE_ENOMEM;
        goto out_free_plan;
    }
    core_sha256_hex(plan->job_text, strlen(plan->job_text), plan->job_hash);
    if (read_sweep(plan->doc, root, &sw, &pe)) { /* out_emit sets rc */
        err_take(&es, &pe, 1, 0);
        sw.runs = 1;
        goto out_emit;
    }
    if ((rc = io_schema_load("job", &schema, &e))) {
        core_errlist_push(errs, &e);
        goto out_free_plan;
    }
    plan->runs = core_calloc(sw.runs, sizeof *plan->runs);
    if (!plan->runs) {
        rc = CORE_ENOMEM;
        goto out_free_plan;
    }
    io_node *base = io_doc_copy(plan->doc, root);
    if (!base) {
        rc = CORE_ENOMEM;
        goto out_free_plan;
    }
    copy_marks(base, root);
    map_remove(base, "sweep");
    map_remove(base, "description");
    if (apply_fidelity(plan->doc, base, root, &pe)) { /* out_emit sets rc */
        err_take(&es, &pe, 1, 0);
        sw.runs = 1;
        goto out_emit;
    }
    int bad = es.n > 0;
    for (size_t r = 0; r < sw.runs; r++) {
        rc = plan_point(plan, base, &sw, r, schema, job_dir, &pe);
        plan->n = r + 1; /* what was made is freed with the plan */
        if (rc == CORE_ENOMEM)
            goto out_free_plan;
        bad |= rc != CORE_OK;
        err_take(&es, &pe, 0, r);
    }
    if (es.failed) {
        rc = CORE_ENOMEM;
        goto out_free_plan;
    }
    if (bad)
        goto out_emit;
    for (size_t r = 0; r < plan->n; r++)
        for (size_t q = 0; q < r; q++)
            if (strcmp(plan->runs[q].id, plan->runs[r].id) == 0) {
                char a[32], b[32];
                snprintf(a, sizeof a, "%zu", q + 1);
                snprintf(b, sizeof b, "%zu", r + 1);
                push_err(errs, plan->doc, io_map_get(root, "sweep"), "sweep", CORE_EINVAL,
                         "runs %s and %s of the sweep have identical parameters (a value is "
                         "listed twice?)",
                         a, b);
                rc = CORE_EINVAL;
                goto out_free_plan;
            }
    io_schema_free(schema);
    core_free(job_dir);
    core_errlist_free(&pe);
    *out = plan;
    return CORE_OK;
out_emit:
    err_emit(&es, &sw, errs);
    rc = CORE_EINVAL;
out_free_plan:
    core_free(es.v);
    core_errlist_free(&pe);
    io_schema_free(schema);
    core_free(job_dir);
    sched_plan_free(plan);
    return rc ? rc : CORE_EINVAL;
}

int sched_plan_from_params(const char *study, size_t n, const char *const *ids,
                           const char *const *params_json, sched_plan **out, core_error *err)
{
    int rc = CORE_ENOMEM;
    *out = NULL;
    sched_plan *plan = core_calloc(1, sizeof *plan);
    if (!plan || !(plan->study = core_strdup(study)) ||
        !(plan->runs = core_calloc(n ? n : 1, sizeof *plan->runs))) {
        core_error_set(err, rc, "out of memory");
        goto out_free_plan;
    }
    for (size_t i = 0; i < n; i++) {
        plan_run *run = &plan->runs[i];
        core_errlist errs;
        core_errlist_init(&errs);
        rc = io_yaml_load_string(ids[i], params_json[i], strlen(params_json[i]), &run->own_doc,
                                 &errs);
        if (rc) {
            core_error_set(err, rc, "run %s: stored parameters do not parse: %s", ids[i],
                           errs.count ? errs.items[0].msg : "?");
            core_errlist_free(&errs);
            goto out_free_plan;
        }
        core_errlist_free(&errs);
        plan->n++;
        run->params = io_doc_root(run->own_doc);
        if ((rc = finish_run(run->own_doc, run, err)))
            goto out_free_plan;
        if (strcmp(run->id, ids[i]) != 0) {
            rc = core_error_set(err, CORE_EINVAL,
                                "run %s: its stored parameters hash to %s, not to its id", ids[i],
                                run->id);
            goto out_free_plan;
        }
    }
    *out = plan;
    return CORE_OK;
out_free_plan:
    sched_plan_free(plan);
    return rc;
}
