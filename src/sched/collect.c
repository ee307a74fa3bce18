/*
 * collect.c - `suffsim collect STUDY` and the Slurm part of `suffsim status`:
 * merge what a study's Slurm tasks left into the database, and say where its
 * submitted runs are.
 *
 * A task (`suffsim run-task`, slurm.c writes its script) never touches the
 * database: it leaves <results>/<study>/<id>.result.  Collecting is the
 * scheduler's merge (sched_result_merge, the same code `suffsim run` uses)
 * applied to every run the database has as `running`:
 *   - its result file is there: merged (done, failed or interrupted as the
 *     task recorded it; a task stopped by SIGTERM at its time limit writes
 *     `interrupted`);
 *   - no result file and Slurm no longer has its task (squeue), or its array
 *     is the one the dependent collect job waited for: the task was killed
 *     (SIGKILL after the time limit's grace, scancel, node failure), so the
 *     run is recorded interrupted and the next submission runs it again;
 *   - no result file and the task is queued or running: left as it is.
 * A merged run is no longer `running`, so collecting twice merges nothing
 * twice.  Where a run was submitted comes from the submission directories
 * <results>/<study>/slurm/<NNN>/ (runs.tsv line k = task k, array_id).
 */
#include "sched_int.h"

#include <ctype.h>
#include <dirent.h>
#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/wait.h>
#include <unistd.h>

/* Read a one-line file into buf (trailing whitespace removed); "" if absent. */
static void read_line_file(const char *path, char *buf, size_t size)
{
    buf[0] = '\0';
    FILE *f = fopen(path, "r");
    if (!f)
        return;
    if (!fgets(buf, (int)size, f))
        buf[0] = '\0';
    (void)fclose(f); /* read only: nothing to lose */
    size_t n = strlen(buf);
    while (n && isspace((unsigned char)buf[n - 1]))
        buf[--n] = '\0';
}

static int cmp_sub(const void *a, const void *b)
{
    const sched_slurm_sub *x = a, *y = b;
    return (x->num > y->num) - (x->num < y->num);
}

static int cmp_ref(const void *a, const void *b)
{
    const sched_slurm_ref *x = a, *y = b;
    int c = strcmp(x->id, y->id);
    return c ? c : (x->sub > y->sub) - (x->sub < y->sub);
}

/* The run ids of a runs file, one per line, in task order. */
static int load_refs(sched_slurm_index *ix, size_t sub, size_t *cap, core_error *err)
{
    char path[1100];
    snprintf(path, sizeof path, "%s/runs.tsv", ix->subs[sub].dir);
    FILE *f = fopen(path, "r");
    if (!f)
        return CORE_OK; /* a submission that failed before writing it */
    char *line = NULL;
    size_t lcap = 0;
    long task = 0;
    int rc = CORE_OK;
    while (getline(&line, &lcap, f) > 0) {
        if (core_grow((void **)&ix->refs, cap, ix->nrefs + 1, sizeof *ix->refs)) {
            rc = core_error_set(err, CORE_ENOMEM, "out of memory");
            break;
        }
        sched_slurm_ref *r = &ix->refs[ix->nrefs++];
        size_t n = strcspn(line, "\t\n");
        if (n > SCHED_ID_LEN)
            n = SCHED_ID_LEN;
        memcpy(r->id, line, n);
        r->id[n] = '\0';
        r->sub = sub;
        r->task = task++;
    }
    free(line);
    (void)fclose(f); /* read only: nothing to lose */
    return rc;
}

int sched_slurm_index_load(const char *results_dir, const char *study, sched_slurm_index *ix,
                           core_error *err)
{
    memset(ix, 0, sizeof *ix);
    char base[1024];
    snprintf(base, sizeof base, "%s/%s/slurm", results_dir, study);
    DIR *d = opendir(base);
    if (!d)
        return errno == ENOENT
                   ? CORE_OK
                   : core_error_set(err, CORE_EIO, "cannot read %s: %s", base, strerror(errno));
    size_t cap = 0, rcap = 0;
    int rc = CORE_OK;
    struct dirent *e;
    while ((e = readdir(d))) {
        const char *p = e->d_name;
        if (!*p || strspn(p, "0123456789") != strlen(p) || strlen(p) > 9)
            continue;
        if (core_grow((void **)&ix->subs, &cap, ix->nsubs + 1, sizeof *ix->subs)) {
            rc = core_error_set(err, CORE_ENOMEM, "out of memory");
            break;
        }
        sched_slurm_sub *s = &ix->subs[ix->nsubs++];
        memset(s, 0, sizeof *s);
        s->num = (int)strtol(p, NULL, 10); /* 1 to 9 digits (checked above) */
        snprintf(s->dir, sizeof s->dir, "%s/%s", base, p);
    }
    closedir(d);
    if (rc)
        return rc;
    if (ix->nsubs)
        qsort(ix->subs, ix->nsubs, sizeof *ix->subs, cmp_sub);
    for (size_t k = 0; !rc && k < ix->nsubs; k++) {
        char path[1100];
        snprintf(path, sizeof path, "%s/array_id", ix->subs[k].dir);
        read_line_file(path, ix->subs[k].array_id, sizeof ix->subs[k].array_id);
        if (ix->subs[k].array_id[0])
            rc = load_refs(ix, k, &rcap, err);
    }
    if (rc)
        return rc;
    /* Keep the newest submission of each run. */
    if (ix->nrefs) {
        qsort(ix->refs, ix->nrefs, sizeof *ix->refs, cmp_ref);
        size_t w = 0;
        for (size_t k = 0; k < ix->nrefs; k++) {
            if (k + 1 < ix->nrefs && strcmp(ix->refs[k].id, ix->refs[k + 1].id) == 0)
                continue;
            ix->refs[w++] = ix->refs[k];
        }
        ix->nrefs = w;
    }
    return CORE_OK;
}

const sched_slurm_ref *sched_slurm_index_find(const sched_slurm_index *ix, const char *id)
{
    size_t lo = 0, hi = ix->nrefs;
    while (lo < hi) {
        size_t mid = lo + (hi - lo) / 2;
        int c = strcmp(ix->refs[mid].id, id);
        if (c == 0)
            return &ix->refs[mid];
        if (c < 0)
            lo = mid + 1;
        else
            hi = mid;
    }
    return NULL;
}

/* Ask squeue which tasks of the submission's array Slurm still has. */
static void ask_squeue(sched_slurm_index *ix, sched_slurm_sub *s)
{
    s->asked = 1;
    char jobs[64];
    snprintf(jobs, sizeof jobs, "--jobs=%s", s->array_id);
    char *argv[] = {"squeue", "--noheader", "--array", jobs, "--format=%K|%T", NULL};
    core_buf out, eout;
    core_buf_init(&out);
    core_buf_init(&eout);
    core_error e;
    core_error_clear(&e);
    int status;
    if (sched_spawn_capture(argv, &out, &eout, &status, &e)) {
        snprintf(ix->squeue_error, sizeof ix->squeue_error, "%s", e.msg);
        goto out_free;
    }
    const char *eo = eout.data ? eout.data : "";
    if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) {
        if (strstr(eo, "Invalid job id")) {
            s->ok = 1; /* purged: none of its tasks is left */
        } else {
            size_t n = strcspn(eo, "\n");
            snprintf(ix->squeue_error, sizeof ix->squeue_error, "squeue failed: %.*s",
                     (int)(n < 200 ? n : 200), n ? eo : "(no message)");
        }
        goto out_free;
    }
    s->ok = 1;
    size_t cap = 0, scap = 0;
    for (char *line = out.data, *next; line && *line; line = next) {
        next = strchr(line, '\n');
        if (next)
            *next++ = '\0';
        char *bar = strchr(line, '|'), *end;
        if (!bar)
            continue;
        *bar = '\0';
        long t = strtol(line, &end, 10);
        if (end == line || *end)
            continue; /* N/A or a range: not one task */
        if (core_grow((void **)&s->tasks, &cap, s->ntasks + 1, sizeof *s->tasks) ||
            core_grow((void **)&s->states, &scap, s->ntasks + 1, sizeof *s->states))
            break;
        s->tasks[s->ntasks] = t;
        snprintf(s->states[s->ntasks], sizeof s->states[0], "%.15s", bar + 1);
        s->ntasks++;
    }
out_free:
    core_buf_free(&out);
    core_buf_free(&eout);
}

const char *sched_slurm_task_state(sched_slurm_index *ix, size_t sub, long task)
{
    sched_slurm_sub *s = &ix->subs[sub];
    if (!s->asked)
        ask_squeue(ix, s);
    if (!s->ok)
        return NULL;
    for (size_t k = 0; k < s->ntasks; k++)
        if (s->tasks[k] == task)
            return s->states[k];
    return "";
}

void sched_slurm_index_free(sched_slurm_index *ix)
{
    for (size_t k = 0; k < ix->nsubs; k++) {
        core_free(ix->subs[k].tasks);
        core_free(ix->subs[k].states);
    }
    core_free(ix->subs);
    core_free(ix->refs);
    memset(ix, 0, sizeof *ix);
}

/* sacct's state of one task ("" when accounting cannot tell). */
static void sacct_state(const char *array_id, long task, char *buf, size_t size)
{
    buf[0] = '\0';
    char jobs[80];
    snprintf(jobs, sizeof jobs, "--jobs=%s_%ld", array_id, task);
    char *argv[] = {"sacct", "--noheader",     "--parsable2", "--allocations",
                    jobs,    "--format=State", NULL};
    core_buf out, eout;
    core_buf_init(&out);
    core_buf_init(&eout);
    core_error e;
    int status;
    if (sched_spawn_capture(argv, &out, &eout, &status, &e) == CORE_OK && WIFEXITED(status) &&
        WEXITSTATUS(status) == 0 && out.data) {
        size_t n = strcspn(out.data, "\n");
        snprintf(buf, size, "%.*s", (int)(n < 40 ? n : 40), out.data);
    }
    core_buf_free(&out);
    core_buf_free(&eout);
}

typedef struct idlist {
    char (*ids)[SCHED_ID_LEN + 1];
    size_t n, cap;
} idlist;

static int on_id(void *vctx, int ncol, const char *const *names, const io_value *v)
{
    idlist *l = vctx;
    (void)ncol;
    (void)names;
    if (core_grow((void **)&l->ids, &l->cap, l->n + 1, sizeof *l->ids))
        return CORE_ENOMEM;
    snprintf(l->ids[l->n++], sizeof l->ids[0], "%s", v[0].s ? v[0].s : "");
    return 0;
}

static int running_ids(io_store *st, const char *study, idlist *l, core_error *err)
{
    const char *p[1] = {study};
    memset(l, 0, sizeof *l);
    return io_store_query(
        st, "SELECT id FROM runs WHERE study = ?1 AND status = 'running' ORDER BY idx", 1, p, on_id,
        l, err);
}

static void count_outcome(sched_collect_summary *sum, const char *status)
{
    if (strcmp(status, "done") == 0)
        sum->done++;
    else if (strcmp(status, "interrupted") == 0)
        sum->interrupted++;
    else
        sum->failed++; /* failed, invalid */
}

/* Merge a run's result file when there is one: 1 merged, 0 none, < 0 error. */
static int try_merge(io_store *st, const char *results_dir, const char *study, const char *id,
                     sched_collect_summary *sum, core_error *err)
{
    char res[1024];
    sched_run_path(results_dir, study, id, ".result", res, sizeof res);
    sched_result r;
    core_error e;
    core_error_clear(&e);
    if (sched_result_read(res, &r, &e) != CORE_OK)
        return 0;
    int rc = sched_result_merge(st, id, &r, res, err);
    if (!rc) {
        sum->merged++;
        count_outcome(sum, r.status);
    }
    sched_result_free(&r);
    return rc ? rc : 1;
}

static int is_queued_state(const char *state)
{
    return strcmp(state, "PENDING") == 0 || strcmp(state, "CONFIGURING") == 0 ||
           strncmp(state, "REQUEUE", 7) == 0 || strcmp(state, "RESV_DEL_HOLD") == 0;
}

int sched_collect_locked(io_store *st, const char *results_dir, const char *study,
                         const char *array_done, sched_collect_summary *sum, core_error *err)
{
    memset(sum, 0, sizeof *sum);
    idlist l;
    sched_slurm_index ix;
    int rc = running_ids(st, study, &l, err);
    if (rc) {
        core_free(l.ids);
        return rc;
    }
    if (l.n == 0) {
        core_free(l.ids);
        return CORE_OK;
    }
    if ((rc = sched_slurm_index_load(results_dir, study, &ix, err)))
        goto out_free;
    for (size_t k = 0; k < l.n; k++) {
        const char *id = l.ids[k];
        int m = try_merge(st, results_dir, study, id, sum, err);
        if (m < 0) {
            rc = m;
            break;
        }
        if (m)
            continue;
        const sched_slurm_ref *ref = sched_slurm_index_find(&ix, id);
        char msg[512];
        if (!ref) {
            /* Not a Slurm run: left by a local scheduler that died (we hold
             * the lock, so nobody runs it now), as `suffsim run` sees it. */
            snprintf(msg, sizeof msg,
                     "CORE_EINTR: the scheduler stopped while the run was running");
        } else {
            const sched_slurm_sub *s = &ix.subs[ref->sub];
            int ended = array_done && strcmp(array_done, s->array_id) == 0;
            if (!ended) {
                const char *state = sched_slurm_task_state(&ix, ref->sub, ref->task);
                if (!state) {
                    sum->unknown++;
                    snprintf(sum->squeue_error, sizeof sum->squeue_error, "%s", ix.squeue_error);
                    continue;
                }
                if (*state) {
                    if (is_queued_state(state))
                        sum->queued++;
                    else
                        sum->running++;
                    continue;
                }
                /* Gone from the queue: it may have written its result just now. */
                if ((m = try_merge(st, results_dir, study, id, sum, err))) {
                    if (m < 0) {
                        rc = m;
                        break;
                    }
                    continue;
                }
            }
            char acct[48];
            sacct_state(s->array_id, ref->task, acct, sizeof acct);
            snprintf(msg, sizeof msg,
                     "CORE_EINTR: Slurm task %s_%ld ended without a result file%s%s%s (time "
                     "limit, scancel or node failure); the next submission runs it again",
                     s->array_id, ref->task, acct[0] ? " (sacct: " : "", acct, acct[0] ? ")" : "");
        }
        if ((rc = io_store_run_mark(st, id, "interrupted", msg, err)))
            break;
        sum->lost++;
        sum->interrupted++;
    }
    sched_slurm_index_free(&ix);
out_free:
    core_free(l.ids);
    return rc;
}

static int valid_study_name(const char *s)
{
    if (!isalnum((unsigned char)s[0]) || strlen(s) > 100)
        return 0;
    for (; *s; s++)
        if (!isalnum((unsigned char)*s) && *s != '_' && *s != '.' && *s != '-')
            return 0;
    return 1;
}

static int on_count1(void *vctx, int ncol, const char *const *names, const io_value *v)
{
    (void)ncol;
    (void)names;
    *(long long *)vctx = v[0].i;
    return 0;
}

int sched_collect(const char *db_path, const char *results_dir, const char *study,
                  const char *array_done, double wait_s, sched_collect_summary *sum,
                  core_error *err)
{
    memset(sum, 0, sizeof *sum);
    if (!valid_study_name(study))
        return core_error_set(err, CORE_EINVAL, "'%s' is not a study name (letters, digits, _ . -)",
                              study);
    if (access(db_path, F_OK) != 0)
        return core_error_set(err, CORE_EINVAL, "no database %s: %s", db_path, strerror(errno));
    int fd = -1, rc;
    double t0 = core_time_wall();
    while ((rc = sched_db_lock(db_path, study, NULL, &fd, err)) == CORE_EEXIST &&
           core_time_wall() - t0 < wait_s)
        usleep(200000);
    if (rc)
        return rc;
    io_store *st = NULL;
    if ((rc = io_store_open(db_path, 0, &st, err)))
        goto out_unlock;
    long long n = 0;
    const char *p[1] = {study};
    rc = io_store_query(st, "SELECT count(*) FROM studies WHERE name = ?1", 1, p, on_count1, &n,
                        err);
    if (!rc && n == 0)
        rc = core_error_set(err, CORE_EINVAL, "no study '%s' in %s", study, db_path);
    if (!rc)
        rc = sched_collect_locked(st, results_dir, study, array_done, sum, err);
    io_store_close(st);
out_unlock:
    close(fd);
    return rc;
}

/* sacct's states of an array's tasks: counts added to out (best effort). */
static void sacct_counts(const sched_slurm_sub *s, const long *tasks, size_t n,
                         sched_slurm_state *out)
{
    char jobs[64];
    snprintf(jobs, sizeof jobs, "--jobs=%s", s->array_id);
    char *argv[] = {"sacct", "--noheader",           "--parsable2", "--allocations",
                    jobs,    "--format=JobID,State", NULL};
    core_buf o, eo;
    core_buf_init(&o);
    core_buf_init(&eo);
    core_error e;
    int status;
    if (sched_spawn_capture(argv, &o, &eo, &status, &e) == CORE_OK && WIFEXITED(status) &&
        WEXITSTATUS(status) == 0) {
        for (char *line = o.data, *next; line && *line; line = next) {
            next = strchr(line, '\n');
            if (next)
                *next++ = '\0';
            char *us = strchr(line, '_'), *bar = strchr(line, '|');
            if (!us || !bar || us > bar)
                continue;
            long t = strtol(us + 1, NULL, 10);
            for (size_t k = 0; k < n; k++) {
                if (tasks[k] != t)
                    continue;
                if (strncmp(bar + 1, "COMPLETED", 9) == 0)
                    out->sacct_completed++;
                else if (strncmp(bar + 1, "TIMEOUT", 7) == 0)
                    out->sacct_timeout++;
                else
                    out->sacct_other++;
                break;
            }
        }
    }
    core_buf_free(&o);
    core_buf_free(&eo);
}

int sched_slurm_status(io_store *st, const char *results_dir, const char *study,
                       sched_slurm_state *out, core_error *err)
{
    memset(out, 0, sizeof *out);
    out->squeue_ok = 1;
    sched_slurm_index ix;
    idlist l = {NULL, 0, 0};
    long *ended = NULL;
    size_t *ended_sub = NULL;
    int rc = sched_slurm_index_load(results_dir, study, &ix, err);
    if (rc)
        return rc;
    for (size_t k = 0; k < ix.nsubs; k++)
        if (ix.subs[k].array_id[0]) {
            out->submissions++;
            snprintf(out->last_array, sizeof out->last_array, "%s", ix.subs[k].array_id);
        }
    if (out->submissions == 0 || (rc = running_ids(st, study, &l, err)))
        goto out_free;
    ended = core_calloc(l.n + 1, sizeof *ended);
    ended_sub = core_calloc(l.n + 1, sizeof *ended_sub);
    if (!ended || !ended_sub) {
        rc = core_error_set(err, CORE_ENOMEM, "out of memory");
        goto out_free;
    }
    size_t nended = 0;
    for (size_t k = 0; k < l.n; k++) {
        out->submitted++;
        char res[1024];
        sched_run_path(results_dir, study, l.ids[k], ".result", res, sizeof res);
        if (access(res, F_OK) == 0)
            out->uncollected++;
        const sched_slurm_ref *ref = sched_slurm_index_find(&ix, l.ids[k]);
        if (!ref)
            continue;
        const char *state = sched_slurm_task_state(&ix, ref->sub, ref->task);
        if (!state) {
            out->squeue_ok = 0;
            snprintf(out->squeue_error, sizeof out->squeue_error, "%s", ix.squeue_error);
        } else if (!*state) {
            out->ended++;
            ended[nended] = ref->task;
            ended_sub[nended++] = ref->sub;
        } else if (is_queued_state(state)) {
            out->queued++;
        } else {
            out->running++;
        }
    }
    /* sacct, once per submission with ended tasks. */
    for (size_t s = 0; s < ix.nsubs; s++) {
        long *tasks = core_calloc(nended + 1, sizeof *tasks);
        size_t n = 0;
        if (!tasks)
            break;
        for (size_t k = 0; k < nended; k++)
            if (ended_sub[k] == s)
                tasks[n++] = ended[k];
        if (n)
            sacct_counts(&ix.subs[s], tasks, n, out);
        core_free(tasks);
    }
out_free:
    core_free(ended);
    core_free(ended_sub);
    core_free(l.ids);
    sched_slurm_index_free(&ix);
    return rc;
}
