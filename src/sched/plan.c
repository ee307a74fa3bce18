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
    for (size_t i = 0; i < plan->n; i++) {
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

int sched_plan_load(const char *job_path, sched_plan **out, core_errlist *errs)
{
    io_doc_kind kind;
    io_schema *schema = NULL;
    char *job_dir = NULL;
    core_error e;
    core_error_clear(&e);
    *out = NULL;
    sched_plan *plan = core_calloc(1, sizeof *plan);
    if (!plan)
        return CORE_ENOMEM;
    int rc = io_load_document(job_path, &plan->doc, &kind, errs);
    if (rc)
        goto out_free_plan;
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
    sweep sw;
    if ((rc = read_sweep(plan->doc, root, &sw, errs)))
        goto out_free_plan;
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
    if ((rc = apply_fidelity(plan->doc, base, root, errs)))
        goto out_free_plan;
    for (size_t r = 0; r < sw.runs; r++) {
        plan_run *run = &plan->runs[r];
        if (!(run->params = io_doc_copy(plan->doc, base))) {
            rc = CORE_ENOMEM;
            goto out_free_plan;
        }
        copy_marks(run->params, base);
        size_t rest = r;
        for (size_t k = sw.n; k-- > 0;) { /* the last list varies fastest */
            size_t pick = sw.zip ? r : rest % sw.values[k]->count;
            if (!sw.zip)
                rest /= sw.values[k]->count;
            core_error_clear(&e);
            if ((rc =
                     set_path(plan->doc, run->params, sw.path[k], sw.values[k]->items[pick], &e))) {
                io_error_at(&e, plan->doc, sw.values[k], "sweep.parameters");
                core_errlist_push(errs, &e);
                goto out_free_plan;
            }
        }
        if ((rc = inline_psd(plan->doc, run->params, job_dir, errs)))
            goto out_free_plan;
        if ((rc = make_blocks(plan->doc, run->params))) {
            push_err(errs, plan->doc, run->params, "type", rc, "out of memory%s%s", "", "");
            goto out_free_plan;
        }
        if ((rc = sched_material_profile(plan->doc, run->params))) {
            push_err(errs, plan->doc, run->params, "material.profile", rc, "out of memory%s%s", "",
                     "");
            goto out_free_plan;
        }
        if (io_schema_validate(schema, plan->doc, run->params, "", errs) > 0) {
            rc = CORE_EINVAL;
            goto out_free_plan;
        }
        if ((rc = io_schema_apply_defaults(schema, plan->doc, run->params)))
            goto out_free_plan;
        core_error_clear(&e);
        if ((rc = finish_run(plan->doc, run, &e))) {
            core_errlist_push(errs, &e);
            goto out_free_plan;
        }
        plan->n++;
        for (size_t q = 0; q < r; q++)
            if (strcmp(plan->runs[q].id, run->id) == 0) {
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
    }
    io_schema_free(schema);
    core_free(job_dir);
    *out = plan;
    return CORE_OK;
out_free_plan:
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
