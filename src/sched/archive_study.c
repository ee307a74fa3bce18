/*
 * archive_study.c - `suffsim archive` and `suffsim replay`: a study packed
 * with everything needed to check it (job, database rows, HDF5 files, a
 * manifest of SHA-256 sums and of the build and machine that made it), and
 * re-run from the archive's own stored parameters, metric by metric.
 */
#include "sched_int.h"
#include "suffsim_version.h"

#include <assert.h>
#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/utsname.h>
#include <unistd.h>

#ifndef SUFFSIM_C_COMPILER
#define SUFFSIM_C_COMPILER "unknown"
#endif
#ifndef SUFFSIM_C_FLAGS
#define SUFFSIM_C_FLAGS ""
#endif

static int sha256_file(const char *path, char hex[65], unsigned long long *size, core_error *err)
{
    FILE *f = fopen(path, "rb");
    if (!f)
        return core_error_set(err, CORE_EIO, "cannot read %s: %s", path, strerror(errno));
    core_sha256_ctx c;
    core_sha256_init(&c);
    char buf[65536];
    size_t n;
    *size = 0;
    while ((n = fread(buf, 1, sizeof buf, f)) > 0) {
        core_sha256_update(&c, buf, n);
        *size += n;
    }
    int bad = ferror(f);
    (void)fclose(f); /* read only: the read errors are in ferror */
    if (bad)
        return core_error_set(err, CORE_EIO, "cannot read %s", path);
    uint8_t d[32];
    core_sha256_final(&c, d);
    for (int i = 0; i < 32; i++)
        snprintf(hex + 2 * (size_t)i, 3, "%02x", d[i]);
    return CORE_OK;
}

typedef struct member {
    char name[512]; /* in the archive */
    char src[1100]; /* on disk */
    char sha[65];
    unsigned long long size;
} member;

typedef struct members {
    member *m;
    size_t n, cap;
    const char *study;
    const char *results_dir;
    core_error *err;
} members;

static int add_member(members *ms, const char *name, const char *src)
{
    if (core_grow((void **)&ms->m, &ms->cap, ms->n + 1, sizeof *ms->m))
        return core_error_set(ms->err, CORE_ENOMEM, "out of memory");
    member *m = &ms->m[ms->n];
    snprintf(m->name, sizeof m->name, "%s/%s", ms->study, name);
    snprintf(m->src, sizeof m->src, "%s", src);
    int rc = sha256_file(src, m->sha, &m->size, ms->err);
    if (!rc)
        ms->n++;
    return rc;
}

static int on_h5_row(void *ctx, int ncol, const char *const *names, const io_value *v)
{
    members *ms = ctx;
    (void)ncol;
    (void)names;
    char src[1024], name[256];
    const char *exts[2] = {".h5", ".xdmf"};
    for (int k = 0; k < 2; k++) {
        sched_run_path(ms->results_dir, ms->study, v[0].s, exts[k], src, sizeof src);
        if (k == 1 && access(src, R_OK) != 0)
            continue;
        /* A damaged run file is not archived as if it were a result. */
        int rc = k == 0 ? io_h5run_check(src, ms->err) : CORE_OK;
        if (rc)
            return rc;
        snprintf(name, sizeof name, "runs/%s%s", v[0].s, exts[k]);
        rc = add_member(ms, name, src);
        if (rc)
            return rc;
    }
    return 0;
}

static int on_text(void *ctx, int ncol, const char *const *names, const io_value *v)
{
    (void)ncol;
    (void)names;
    char **out = ctx;
    core_free(*out);
    *out = core_strdup(v[0].s ? v[0].s : "");
    return *out ? 0 : CORE_ENOMEM;
}

static void manifest_json(core_buf *b, const char *study, const members *ms)
{
    struct utsname u;
    char host[256] = "unknown", now[32];
    if (uname(&u) != 0)
        memset(&u, 0, sizeof u);
    gethostname(host, sizeof host);
    core_time_iso(core_time_epoch(), now, sizeof now);
    io_json j;
    io_json_init(&j, b, 1);
    io_json_begin_object(&j);
    io_json_put_string(&j, "format", "suffsim.archive/1");
    io_json_put_string(&j, "study", study);
    io_json_put_string(&j, "created", now);
    io_json_put_string(&j, "suffsim_version", SUFFSIM_VERSION);
    io_json_put_string(&j, "git_commit", SUFFSIM_GIT_COMMIT);
    io_json_put_string(&j, "compiler", SUFFSIM_C_COMPILER);
    io_json_put_string(&j, "c_flags", SUFFSIM_C_FLAGS);
    io_json_key(&j, "machine");
    io_json_begin_object(&j);
    io_json_put_string(&j, "hostname", host);
    io_json_put_string(&j, "sysname", u.sysname);
    io_json_put_string(&j, "release", u.release);
    io_json_put_string(&j, "arch", u.machine);
    io_json_put_int(&j, "cores", sysconf(_SC_NPROCESSORS_ONLN));
    io_json_end_object(&j);
    io_json_key(&j, "members");
    io_json_begin_array(&j);
    for (size_t i = 0; i < ms->n; i++) {
        io_json_begin_object(&j);
        io_json_put_string(&j, "name", ms->m[i].name);
        io_json_put_int(&j, "size", (long long)ms->m[i].size);
        io_json_put_string(&j, "sha256", ms->m[i].sha);
        io_json_end_object(&j);
    }
    io_json_end_array(&j);
    io_json_end_object(&j);
    core_buf_puts(b, "\n");
}

int sched_archive(const char *db_path, const char *results_dir, const char *study,
                  const char *out_path, size_t *nmembers, core_error *err)
{
    io_store *st = NULL;
    char *job = NULL;
    members ms = {NULL, 0, 0, study, results_dir, err};
    core_buf man;
    core_buf_init(&man);
    char tmpdir[1100], dbcopy[1200], jobfile[1200];
    snprintf(tmpdir, sizeof tmpdir, "%s.d.XXXXXX", out_path);
    int rc = io_store_open(db_path, 1, &st, err);
    if (rc)
        return rc;
    const char *p[1] = {study};
    if ((rc = io_store_query(st, "SELECT job_text FROM studies WHERE name = ?1", 1, p, on_text,
                             &job, err)))
        goto out_close;
    if (!job) {
        rc = core_error_set(err, CORE_EINVAL, "no study '%s' in %s", study, db_path);
        goto out_close;
    }
    if (!mkdtemp(tmpdir)) {
        rc = core_error_set(err, CORE_EIO, "cannot create a directory beside %s: %s", out_path,
                            strerror(errno));
        goto out_close;
    }
    snprintf(dbcopy, sizeof dbcopy, "%s/study.db", tmpdir);
    snprintf(jobfile, sizeof jobfile, "%s/job.yaml", tmpdir);
    FILE *f = fopen(jobfile, "w");
    if (!f || fputs(job, f) < 0 || fclose(f) != 0) {
        rc = core_error_set(err, CORE_EIO, "cannot write %s", jobfile);
        goto out_rmdir;
    }
    if ((rc = io_store_export_study(st, study, dbcopy, err)) ||
        (rc = add_member(&ms, "job.yaml", jobfile)) || (rc = add_member(&ms, "study.db", dbcopy)) ||
        (rc = io_store_query(st,
                             "SELECT id FROM runs WHERE study = ?1 AND status = 'done'"
                             " AND h5_path IS NOT NULL ORDER BY idx",
                             1, p, on_h5_row, &ms, err)))
        goto out_rmdir;
    manifest_json(&man, study, &ms);
    io_tar *t = NULL;
    char name[256];
    snprintf(name, sizeof name, "%s/manifest.json", study);
    if ((rc = io_tar_create(out_path, &t, err)))
        goto out_rmdir;
    rc = io_tar_add_data(t, name, man.data, man.len, err);
    for (size_t i = 0; !rc && i < ms.n; i++)
        rc = io_tar_add_file(t, ms.m[i].name, ms.m[i].src, err);
    if (rc) {
        core_error keep = *err;
        io_tar_close(t, NULL);
        unlink(out_path);
        *err = keep;
    } else {
        rc = io_tar_close(t, err);
    }
    if (nmembers)
        *nmembers = ms.n + 1;
out_rmdir:
    unlink(jobfile);
    unlink(dbcopy);
    rmdir(tmpdir);
out_close:
    core_buf_free(&man);
    core_free(ms.m);
    core_free(job);
    io_store_close(st);
    return rc;
}

/* ---- replay ------------------------------------------------------------------ */

typedef struct names {
    char **v;
    size_t n, cap;
} names;

static int on_name(void *ctx, const char *name)
{
    names *ns = ctx;
    if (core_grow((void **)&ns->v, &ns->cap, ns->n + 1, sizeof *ns->v))
        return CORE_ENOMEM;
    if (!(ns->v[ns->n] = core_strdup(name)))
        return CORE_ENOMEM;
    ns->n++;
    return 0;
}

static void names_free(names *ns)
{
    for (size_t i = 0; i < ns->n; i++)
        core_free(ns->v[i]);
    core_free(ns->v);
}

/* Every extracted file is listed in the manifest with its hash, and every
 * listed one was extracted. */
static int check_manifest(const char *dir, const names *ns, char *study, size_t study_size,
                          char *top, size_t top_size, core_error *err)
{
    if (ns->n == 0)
        return core_error_set(err, CORE_EINVAL, "the archive is empty");
    const char *slash = strchr(ns->v[0], '/');
    if (!slash)
        return core_error_set(err, CORE_EINVAL, "archive member %s is not in a study directory",
                              ns->v[0]);
    snprintf(top, top_size, "%.*s", (int)(slash - ns->v[0]), ns->v[0]);
    char path[2048];
    snprintf(path, sizeof path, "%s/%s/manifest.json", dir, top);
    core_errlist errs;
    core_errlist_init(&errs);
    io_doc *doc = NULL;
    int rc = io_yaml_load_file(path, &doc, &errs);
    if (rc) {
        core_error_set(err, CORE_EINVAL, "%s: %s", path,
                       errs.count ? errs.items[0].msg : "no manifest in the archive");
        core_errlist_free(&errs);
        return CORE_EINVAL;
    }
    core_errlist_free(&errs);
    const io_node *root = io_doc_root(doc);
    const io_node *mem = io_map_get(root, "members");
    if (strcmp(io_str(io_map_get(root, "format"), ""), "suffsim.archive/1") != 0 || !mem ||
        mem->kind != IO_SEQ) {
        rc = core_error_set(err, CORE_EINVAL, "%s is not a suffsim.archive/1 manifest", path);
        goto out_free;
    }
    snprintf(study, study_size, "%s", io_str(io_map_get(root, "study"), ""));
    if (strcmp(study, top) != 0) {
        rc =
            core_error_set(err, CORE_EINVAL, "manifest: study '%s' but directory '%s'", study, top);
        goto out_free;
    }
    char manifest_name[300];
    snprintf(manifest_name, sizeof manifest_name, "%s/manifest.json", top);
    for (size_t i = 0; i < ns->n; i++) {
        /* (Comparing the tail after strlen(top) read past short names and
         * let <other dir>/manifest.json through unlisted.) */
        int listed = strcmp(ns->v[i], manifest_name) == 0;
        for (size_t k = 0; !listed && k < mem->count; k++)
            listed = strcmp(io_str(io_map_get(mem->items[k], "name"), ""), ns->v[i]) == 0;
        if (!listed) {
            rc = core_error_set(err, CORE_EINVAL, "archive member %s is not in the manifest",
                                ns->v[i]);
            goto out_free;
        }
    }
    for (size_t k = 0; k < mem->count; k++) {
        const char *name = io_str(io_map_get(mem->items[k], "name"), "");
        const char *want = io_str(io_map_get(mem->items[k], "sha256"), "");
        char hex[65];
        unsigned long long size;
        snprintf(path, sizeof path, "%s/%s", dir, name);
        int found = 0;
        for (size_t i = 0; i < ns->n && !found; i++)
            found = strcmp(ns->v[i], name) == 0;
        if (!found) {
            rc = core_error_set(err, CORE_EINVAL, "manifest lists %s, which is not in the archive",
                                name);
            goto out_free;
        }
        if ((rc = sha256_file(path, hex, &size, err)))
            goto out_free;
        if (strcmp(hex, want) != 0) {
            rc = core_error_set(err, CORE_EINVAL, "%s: SHA-256 %s does not match the manifest's %s",
                                name, hex, want);
            goto out_free;
        }
    }
out_free:
    io_doc_free(doc);
    return rc;
}

typedef struct runrows {
    char **ids, **params;
    size_t n, cap, cap2;
} runrows;

static int on_run(void *ctx, int ncol, const char *const *nm, const io_value *v)
{
    runrows *r = ctx;
    (void)ncol;
    (void)nm;
    size_t c1 = r->cap, c2 = r->cap2;
    if (core_grow((void **)&r->ids, &c1, r->n + 1, sizeof *r->ids) ||
        core_grow((void **)&r->params, &c2, r->n + 1, sizeof *r->params))
        return CORE_ENOMEM;
    r->cap = c1;
    r->cap2 = c2;
    r->ids[r->n] = core_strdup(v[0].s ? v[0].s : "");
    r->params[r->n] = core_strdup(v[1].s ? v[1].s : "");
    r->n++;
    return r->ids[r->n - 1] && r->params[r->n - 1] ? 0 : CORE_ENOMEM;
}

typedef struct mrow {
    char name[256], unit[64];
    int has;
    double value, rel_tol;
} mrow;

typedef struct mlist {
    mrow *m;
    size_t n, cap;
} mlist;

static int on_metric(void *ctx, int ncol, const char *const *nm, const io_value *v)
{
    mlist *l = ctx;
    (void)ncol;
    (void)nm;
    if (core_grow((void **)&l->m, &l->cap, l->n + 1, sizeof *l->m))
        return CORE_ENOMEM;
    mrow *m = &l->m[l->n++];
    snprintf(m->name, sizeof m->name, "%s", v[0].s ? v[0].s : "");
    m->has = v[1].type != IO_VAL_NULL;
    m->value = v[1].d;
    m->rel_tol = v[2].d;
    snprintf(m->unit, sizeof m->unit, "%s", v[3].s ? v[3].s : "");
    return 0;
}

static sched_replay_verdict compare(const mrow *a, const mrow *b)
{
    if (!a || !b)
        return SCHED_REPLAY_MISSING;
    if (!a->has || !b->has) /* NULL (NaN) on both sides is equal */
        return a->has == b->has ? SCHED_REPLAY_EQUAL : SCHED_REPLAY_DIFFERENT;
    /* EQUAL means bit-identical (the replay's determinism check): -0.0 and
     * 0.0, or two NaNs of different payloads, are not. */
    // NOLINTNEXTLINE(bugprone-suspicious-memory-comparison,cert-exp42-c,cert-flp37-c): see above
    if (memcmp(&a->value, &b->value, sizeof a->value) == 0)
        return SCHED_REPLAY_EQUAL;
    double d = a->value - b->value;
    if (d < 0)
        d = -d;
    double scale = a->value < 0 ? -a->value : a->value;
    return a->rel_tol > 0 && d <= a->rel_tol * scale ? SCHED_REPLAY_WITHIN_TOL
                                                     : SCHED_REPLAY_DIFFERENT;
}

static int compare_run(io_store *old_db, io_store *new_db, const char *id, sched_replay_fn fn,
                       void *ctx, sched_replay_summary *sum, core_error *err)
{
    const char *sql =
        "SELECT name, value, rel_tol, unit FROM metrics WHERE run_id = ?1 ORDER BY name";
    const char *p[1] = {id};
    mlist a = {NULL, 0, 0}, b = {NULL, 0, 0};
    int rc = io_store_query(old_db, sql, 1, p, on_metric, &a, err);
    if (!rc)
        rc = io_store_query(new_db, sql, 1, p, on_metric, &b, err);
    size_t i = 0, k = 0;
    while (!rc && (i < a.n || k < b.n)) {
        int c = i >= a.n ? 1 : k >= b.n ? -1 : strcmp(a.m[i].name, b.m[k].name);
        const mrow *x = c <= 0 ? &a.m[i] : NULL, *y = c >= 0 ? &b.m[k] : NULL;
        assert(x || y);
        /* The row named: x, or y where the old run lacks the metric (c > 0 only while b
         * has rows left, so y is not NULL where x is). */
        const mrow *named = x ? x : y;
        sched_replay_metric m = {id,
                                 named->name,
                                 named->unit,
                                 x ? x->has : 0,
                                 y ? y->has : 0,
                                 x ? x->value : 0,
                                 y ? y->value : 0,
                                 x ? x->rel_tol : 0,
                                 compare(x, y)};
        sum->count[m.verdict]++;
        sum->metrics++;
        if (fn)
            fn(&m, ctx);
        if (c <= 0)
            i++;
        if (c >= 0)
            k++;
    }
    core_free(a.m);
    core_free(b.m);
    return rc;
}

int sched_replay(const sched_replay_options *opt, sched_replay_fn fn, void *ctx,
                 sched_replay_summary *sum, core_error *err)
{
    names ns = {NULL, 0, 0};
    runrows rr = {NULL, NULL, 0, 0, 0};
    io_store *old_db = NULL, *new_db = NULL;
    sched_plan *plan = NULL;
    size_t *only = NULL;
    char top[256], path[2048], newdb[2048], results[2048];
    int rc;
    memset(sum, 0, sizeof *sum);
    if (opt->into) {
        snprintf(sum->dir, sizeof sum->dir, "%s", opt->into);
        struct stat sb;
        if (stat(sum->dir, &sb) == 0 && rmdir(sum->dir) != 0)
            return core_error_set(err, CORE_EEXIST,
                                  "%s exists and is not empty: replay into a fresh directory",
                                  sum->dir);
    } else {
        snprintf(sum->dir, sizeof sum->dir, "suffsim-replay-XXXXXX");
        if (!mkdtemp(sum->dir) || rmdir(sum->dir) != 0)
            return core_error_set(err, CORE_EIO, "cannot create a replay directory: %s",
                                  strerror(errno));
    }
    if ((rc = io_tar_extract(opt->archive, sum->dir, on_name, &ns, err)) ||
        (rc = check_manifest(sum->dir, &ns, sum->study, sizeof sum->study, top, sizeof top, err)))
        goto out_free;
    /* The manifest proves the members are what was archived, not that they
     * were sound: the run files and the database are checked too. */
    for (size_t i = 0; i < ns.n; i++) {
        size_t len = strlen(ns.v[i]);
        snprintf(path, sizeof path, "%s/%s", sum->dir, ns.v[i]);
        if (len > 3 && strcmp(ns.v[i] + len - 3, ".h5") == 0 && (rc = io_h5run_check(path, err)))
            goto out_free;
    }
    snprintf(path, sizeof path, "%s/%s/study.db", sum->dir, top);
    if ((rc = io_store_open(path, 1, &old_db, err)))
        goto out_free;
    if (io_store_check(old_db, err)) {
        char why[CORE_ERR_MSG];
        snprintf(why, sizeof why, "%s", err->msg);
        rc = core_error_set(err, CORE_EINVAL, "%s: corrupt database: %s", path, why);
        goto out_free;
    }
    const char *p[1] = {sum->study};
    if ((rc = io_store_query(old_db,
                             "SELECT id, params FROM runs WHERE study = ?1 AND"
                             " status = 'done' ORDER BY idx",
                             1, p, on_run, &rr, err)))
        goto out_free;
    if ((rc = sched_plan_from_params(sum->study, rr.n, (const char *const *)rr.ids,
                                     (const char *const *)rr.params, &plan, err)))
        goto out_free;
    size_t n = rr.n;
    if (!(only = core_malloc((n + 1) * sizeof *only))) {
        rc = core_error_set(err, CORE_ENOMEM, "out of memory");
        goto out_free;
    }
    for (size_t i = 0; i < n; i++)
        only[i] = i;
    if (opt->runs >= 0 && (size_t)opt->runs < n) {
        /* A random sample: the first opt->runs of a seeded Fisher-Yates shuffle. */
        core_rng r;
        core_rng_init(&r, opt->sample_seed, 0x5A3B1E);
        for (size_t i = 0; i < (size_t)opt->runs; i++) {
            size_t j = i + (size_t)core_rng_below(&r, n - i), t = only[i];
            only[i] = only[j];
            only[j] = t;
        }
        n = (size_t)opt->runs;
    }
    snprintf(newdb, sizeof newdb, "%s/replay.db", sum->dir);
    snprintf(results, sizeof results, "%s/results", sum->dir);
    sched_options so = SCHED_OPTIONS_INIT;
    so.jobs = opt->jobs;
    so.db_path = newdb;
    so.results_dir = results;
    so.progress = opt->progress;
    so.progress_ctx = opt->progress_ctx;
    so.only = only;
    so.nonly = n;
    sched_summary ss;
    if ((rc = sched_run(plan, &so, &ss, err)))
        goto out_free;
    if ((rc = io_store_open(newdb, 1, &new_db, err)))
        goto out_free;
    sum->runs = n;
    for (size_t i = 0; !rc && i < n; i++)
        rc = compare_run(old_db, new_db, sched_plan_run_id(plan, only[i]), fn, ctx, sum, err);
out_free:
    io_store_close(old_db);
    io_store_close(new_db);
    sched_plan_free(plan);
    core_free(only);
    for (size_t i = 0; i < rr.n; i++) {
        core_free(rr.ids[i]);
        core_free(rr.params[i]);
    }
    core_free(rr.ids);
    core_free(rr.params);
    names_free(&ns);
    return rc;
}
