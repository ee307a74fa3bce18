/*
 * slurm.c - `suffsim run JOB --backend slurm`: a study's runs as one Slurm
 * job array, instead of local worker processes.
 *
 * suffsim does not schedule anything here; Slurm does.  A submission:
 *   1. records the study and its runs in the database (as `suffsim run`),
 *      holding the database's lock, and collects what earlier submissions
 *      left (collect.c), so that finished runs count as finished;
 *   2. picks the runs that are not done (pending, interrupted; failed with
 *      retry_failed; stale with rerun_stale) and not still queued or
 *      running in Slurm;
 *   3. writes <results>/<study>/slurm/<NNN>/runs.tsv (line k: the run id
 *      and its canonical parameters: task k runs exactly these, even if the
 *      job file changes after the submission) and task.sh, whose one command
 *      is `suffsim run-task --study S --runs runs.tsv --index
 *      $SLURM_ARRAY_TASK_ID --results DIR --log`, every path single-quoted;
 *   4. removes the runs' old result files, `sbatch --array=0-(n-1)%K`s the
 *      script (an argument vector, never a shell), writes the array's id to
 *      array_id, marks the runs running, and submits collect.sh (`suffsim
 *      collect S --array-done ID`) with --dependency=afterany:ID (its id in
 *      collect_id; Slurm's output of the tasks in task-<k>.out, of the
 *      collect job in collect.out).
 * A task writes its run's HDF5 file and result file and never opens the
 * database: SQLite's locking is not safe over the network file systems
 * clusters share, and a thousand writers would serialise on it anyway.
 */
#include "sched_int.h"
#include "suffsim_version.h"

#include <errno.h>
#include <glob.h>
#include <limits.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

int sched_plan_load_runs_file(const char *study, const char *path, long index, const char *id,
                              sched_plan **out, core_error *err)
{
    *out = NULL;
    FILE *f = fopen(path, "r");
    if (!f)
        return core_error_set(err, CORE_EINVAL, "cannot read the runs file %s: %s", path,
                              strerror(errno));
    char *line = NULL, *found = NULL;
    size_t cap = 0, idlen = id ? strlen(id) : 0;
    long k = 0, nmatch = 0;
    int rc = CORE_OK;
    ssize_t n;
    while ((n = getline(&line, &cap, f)) > 0) {
        if (line[n - 1] == '\n')
            line[n - 1] = '\0';
        char *tab = strchr(line, '\t');
        int hit =
            id ? tab && (size_t)(tab - line) >= idlen && strncmp(line, id, idlen) == 0 : k == index;
        k++;
        if (!hit)
            continue;
        nmatch++;
        if (!found && !(found = core_strdup(line))) {
            rc = core_error_set(err, CORE_ENOMEM, "out of memory");
            break;
        }
        if (!id)
            break;
    }
    free(line);
    (void)fclose(f); /* read only: nothing to lose */
    if (rc)
        goto out_free;
    if (!found || !strchr(found, '\t')) {
        rc = id ? core_error_set(err, CORE_EINVAL, "no run '%s' in %s", id, path)
                : core_error_set(err, CORE_EINVAL, "%s has no task %ld (%ld line(s))", path, index,
                                 k);
        goto out_free;
    }
    if (id && (idlen < 6 || nmatch > 1)) {
        rc = core_error_set(err, CORE_EINVAL, "run '%s' is ambiguous in %s", id, path);
        goto out_free;
    }
    char *tab = strchr(found, '\t');
    *tab = '\0';
    const char *ids[1] = {found}, *params[1] = {tab + 1};
    rc = sched_plan_from_params(study, 1, ids, params, out, err);
out_free:
    core_free(found);
    return rc;
}

/* Append s to b as one single-quoted shell word. */
static void sh_quote(core_buf *b, const char *s)
{
    core_buf_puts(b, "'");
    for (; *s; s++) {
        if (*s == '\'')
            core_buf_puts(b, "'\\''");
        else
            core_buf_append(b, s, 1);
    }
    core_buf_puts(b, "'");
}

/* An argument vector as a comment line: quoted, control characters shown as '?'. */
static void comment_argv(core_buf *b, char *const *argv)
{
    core_buf q;
    core_buf_init(&q);
    for (int k = 0; argv[k]; k++) {
        if (k)
            core_buf_puts(&q, " ");
        sh_quote(&q, argv[k]);
    }
    core_buf_puts(b, "#   ");
    for (size_t k = 0; q.data && k < q.len; k++) {
        char c = q.data[k];
        core_buf_append(b, (unsigned char)c < 0x20 ? "?" : &c, 1);
    }
    core_buf_puts(b, "\n");
    core_buf_free(&q);
}

static int write_file(const char *path, const char *text, mode_t mode, core_error *err)
{
    char tmp[1100];
    snprintf(tmp, sizeof tmp, "%s.tmp.%ld", path, (long)getpid());
    FILE *f = fopen(tmp, "w");
    if (!f)
        return core_error_set(err, CORE_EIO, "cannot write %s: %s", tmp, strerror(errno));
    fputs(text, f);
    int bad = fflush(f) != 0 || ferror(f);
    bad |= fclose(f) != 0;
    if (bad || chmod(tmp, mode) != 0 || rename(tmp, path) != 0) {
        unlink(tmp);
        return core_error_set(err, CORE_EIO, "cannot write %s: %s", path, strerror(errno));
    }
    return CORE_OK;
}

/* The absolute form of a path whose directory exists. */
static int abs_path(const char *path, int is_dir, char *out, size_t size, core_error *err)
{
    char dir[PATH_MAX], real[PATH_MAX];
    const char *base = NULL;
    snprintf(dir, sizeof dir, "%s", path);
    if (!is_dir) {
        char *slash = strrchr(dir, '/');
        if (slash) {
            *slash = '\0';
            base = slash + 1;
            if (!dir[0])
                snprintf(dir, sizeof dir, "/");
        } else {
            base = path;
            snprintf(dir, sizeof dir, ".");
        }
    }
    if (!realpath(dir, real))
        return core_error_set(err, CORE_EIO, "cannot resolve %s: %s", dir, strerror(errno));
    if (base)
        snprintf(out, size, "%s%s%s", real, strcmp(real, "/") ? "/" : "", base);
    else
        snprintf(out, size, "%s", real);
    return CORE_OK;
}

static const char kNoSbatch[] =
    "sbatch is not on PATH: the Slurm back end needs Slurm's client commands (run it on the "
    "cluster's login node, or use --backend local)";

/* Run sbatch with argv; the job id it prints (--parsable: "ID" or "ID;cluster"). */
static int sbatch(char *const argv[], char *id, size_t size, core_error *err)
{
    core_buf out, eout;
    core_buf_init(&out);
    core_buf_init(&eout);
    int status, rc = sched_spawn_capture(argv, &out, &eout, &status, err);
    if (rc == CORE_EINVAL) {
        rc = core_error_set(err, CORE_EINVAL, "%s", kNoSbatch);
        goto out_free;
    }
    if (rc)
        goto out_free;
    const char *o = out.data ? out.data : "", *e = eout.data ? eout.data : "";
    if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) {
        size_t n = strlen(e);
        while (n && (e[n - 1] == '\n' || e[n - 1] == ' '))
            n--;
        rc = core_error_set(err, CORE_EINVAL, "sbatch refused the job (exit %d): %.*s",
                            WIFEXITED(status) ? WEXITSTATUS(status) : -1, (int)(n > 600 ? 600 : n),
                            n ? e : "(no message)");
        goto out_free;
    }
    size_t n = strspn(o, "0123456789");
    if (n == 0 || n >= size) {
        rc = core_error_set(err, CORE_EIO, "sbatch printed no job id: '%.200s'", o);
        goto out_free;
    }
    memcpy(id, o, n);
    id[n] = '\0';
out_free:
    core_buf_free(&out);
    core_buf_free(&eout);
    return rc;
}

/* Is prog an executable on PATH? (checked first, so a machine without Slurm
 * gets the clear message before anything is written) */
static int on_path(const char *prog)
{
    const char *path = getenv("PATH");
    char buf[PATH_MAX];
    for (const char *p = path ? path : ""; *p;) {
        size_t n = strcspn(p, ":");
        snprintf(buf, sizeof buf, "%.*s/%s", (int)n, n ? p : ".", prog);
        if (access(buf, X_OK) == 0)
            return 1;
        p += n;
        if (*p == ':')
            p++;
    }
    return 0;
}

/* Best effort, after a failure: cancel what was submitted. */
static void scancel(const char *id)
{
    char *argv[] = {"scancel", (char *)id, NULL};
    core_buf o, e;
    core_buf_init(&o);
    core_buf_init(&e);
    core_error er;
    int status;
    sched_spawn_capture(argv, &o, &e, &status, &er);
    core_buf_free(&o);
    core_buf_free(&e);
}

/* A new submission directory <results>/<study>/slurm/<NNN>. */
static int new_sub_dir(const char *study_dir, char *dir, size_t size, core_error *err)
{
    char base[1100];
    snprintf(base, sizeof base, "%s/slurm", study_dir);
    int rc = sched_mkdirs(base, 0, err);
    if (rc)
        return rc;
    for (int num = 1; num < 1000000; num++) {
        snprintf(dir, size, "%s/%03d", base, num);
        if (mkdir(dir, 0777) == 0)
            return CORE_OK;
        if (errno != EEXIST)
            return core_error_set(err, CORE_EIO, "cannot create %s: %s", dir, strerror(errno));
    }
    return core_error_set(err, CORE_ERANGE, "too many submissions under %s", base);
}

/* Which runs to submit: pending, interrupted; failed and stale ones on request. */
static int triage(io_store *st, const sched_plan *plan, const sched_slurm_options *opt,
                  size_t *queue, size_t *nqueue, sched_slurm_summary *sum, core_error *err)
{
    *nqueue = 0;
    for (size_t i = 0; i < plan->n; i++) {
        char status[16], version[64], commit[64];
        int rc = io_store_run_state(st, plan->runs[i].id, status, version, commit, err);
        if (rc)
            return rc;
        int go = 0;
        if (strcmp(status, "running") == 0) {
            sum->active++; /* still in Slurm (collect left it so) */
        } else if (strcmp(status, "done") == 0) {
            int stale =
                strcmp(version, SUFFSIM_VERSION) != 0 || strcmp(commit, SUFFSIM_GIT_COMMIT) != 0;
            sum->stale += (size_t)stale;
            go = stale && opt->rerun_stale;
            if (!go)
                sum->done++;
        } else if (strcmp(status, "failed") == 0 || strcmp(status, "invalid") == 0) {
            go = opt->retry_failed;
            if (!go)
                sum->skipped++;
        } else {
            go = 1; /* pending, interrupted */
        }
        if (go)
            queue[(*nqueue)++] = i;
    }
    return CORE_OK;
}

/* Remove a run's old result file and the temporary files of killed attempts
 * (none of its tasks is alive: it is not running in the database). */
static int clear_run_files(const char *results, const char *study, const char *id, core_error *err)
{
    char res[1024], pat[1100];
    sched_run_path(results, study, id, ".result", res, sizeof res);
    if (unlink(res) != 0 && errno != ENOENT)
        return core_error_set(err, CORE_EIO, "cannot remove the old %s: %s", res, strerror(errno));
    glob_t g;
    sched_run_path(results, study, id, ".*.tmp.*", pat, sizeof pat);
    if (glob(pat, 0, NULL, &g) == 0)
        for (size_t k = 0; k < g.gl_pathc; k++)
            unlink(g.gl_pathv[k]);
    globfree(&g);
    return CORE_OK;
}

typedef struct sub_paths {
    char bin[PATH_MAX], db[PATH_MAX], results[PATH_MAX];
    char study_dir[PATH_MAX], dir[1024];
    char runs[1100], task[1100], collect[1100], task_out[1100], collect_out[1100];
} sub_paths;

static int write_runs_file(const sched_plan *plan, const size_t *queue, size_t n, const char *path,
                           core_error *err)
{
    core_buf b;
    core_buf_init(&b);
    for (size_t k = 0; k < n; k++)
        core_buf_printf(&b, "%s\t%s\n", plan->runs[queue[k]].id, plan->runs[queue[k]].json);
    int rc = b.failed ? core_error_set(err, CORE_ENOMEM, "out of memory")
                      : write_file(path, b.data ? b.data : "", 0644, err);
    core_buf_free(&b);
    return rc;
}

/* A batch script: a header comment and one exec line of the given words
 * (a word "$SLURM_ARRAY_TASK_ID" is left for the shell to expand). */
static int write_script(const char *path, const char *what, char *const *sbatch_argv,
                        char *const *words, core_error *err)
{
    core_buf b;
    core_buf_init(&b);
    core_buf_printf(&b,
                    "#!/bin/sh\n"
                    "# %s\n"
                    "# Written by suffsim %s (%s); submitted with\n",
                    what, SUFFSIM_VERSION, SUFFSIM_GIT_COMMIT);
    comment_argv(&b, sbatch_argv);
    core_buf_puts(&b, "exec");
    for (int k = 0; words[k]; k++) {
        core_buf_puts(&b, " ");
        if (strcmp(words[k], "$SLURM_ARRAY_TASK_ID") == 0)
            core_buf_puts(&b, "\"$SLURM_ARRAY_TASK_ID\"");
        else
            sh_quote(&b, words[k]);
    }
    core_buf_puts(&b, "\n");
    int rc = b.failed ? core_error_set(err, CORE_ENOMEM, "out of memory")
                      : write_file(path, b.data, 0755, err);
    core_buf_free(&b);
    return rc;
}

/* Fill argv (room for 12) with sbatch's options; returns the count. */
static int sbatch_argv(char **argv, const sched_slurm_options *opt, char *partition, size_t psize,
                       char *time_limit, size_t tsize)
{
    int n = 0;
    argv[n++] = "sbatch";
    argv[n++] = "--parsable";
    if (opt->partition) {
        snprintf(partition, psize, "--partition=%s", opt->partition);
        argv[n++] = partition;
    }
    if (opt->time_limit) {
        snprintf(time_limit, tsize, "--time=%s", opt->time_limit);
        argv[n++] = time_limit;
    }
    return n;
}

/* Submit the dependent collect job (after the array, whatever its end). */
static int submit_collect(const sched_plan *plan, const sched_slurm_options *opt,
                          const sub_paths *p, sched_slurm_summary *sum, core_error *err)
{
    char *argv[16], part[300], tl[300], dep[80], name[160], outp[1200];
    int n = sbatch_argv(argv, opt, part, sizeof part, tl, sizeof tl);
    snprintf(dep, sizeof dep, "--dependency=afterany:%s", sum->array_id);
    snprintf(name, sizeof name, "--job-name=suffsim-collect-%s", plan->study);
    snprintf(outp, sizeof outp, "--output=%s", p->collect_out);
    argv[n++] = dep;
    argv[n++] = name;
    argv[n++] = outp;
    argv[n++] = (char *)p->collect;
    argv[n] = NULL;
    char *words[] = {(char *)p->bin, "collect",   plan->study,        "--db",
                     (char *)p->db,  "--results", (char *)p->results, "--array-done",
                     sum->array_id,  NULL};
    int rc = write_script(p->collect,
                          "suffsim: merge the study's result files into its database "
                          "once its array has ended.",
                          argv, words, err);
    if (!rc)
        rc = sbatch(argv, sum->collect_id, sizeof sum->collect_id, err);
    if (!rc) {
        char path[1100], text[40];
        snprintf(path, sizeof path, "%s/collect_id", p->dir);
        snprintf(text, sizeof text, "%s\n", sum->collect_id);
        rc = write_file(path, text, 0644, err);
    }
    return rc;
}

static int resolve_paths(const sched_plan *plan, const sched_slurm_options *opt, sub_paths *p,
                         core_error *err)
{
    int rc;
    if (opt->suffsim) {
        if ((rc = abs_path(opt->suffsim, 0, p->bin, sizeof p->bin, err)))
            return rc;
    } else {
        ssize_t n = readlink("/proc/self/exe", p->bin, sizeof p->bin - 1);
        if (n <= 0)
            return core_error_set(err, CORE_EIO, "cannot find this program's path: %s",
                                  strerror(errno));
        p->bin[n] = '\0';
    }
    if ((rc = abs_path(opt->results_dir, 1, p->results, sizeof p->results, err)) ||
        (rc = abs_path(opt->db_path, 0, p->db, sizeof p->db, err)))
        return rc;
    snprintf(p->study_dir, sizeof p->study_dir, "%s/%s", p->results, plan->study);
    return CORE_OK;
}

int sched_slurm_submit(const sched_plan *plan, const sched_slurm_options *opt,
                       sched_slurm_summary *sum, core_error *err)
{
    int lock_fd = -1, rc;
    io_store *st = NULL;
    size_t *queue = NULL, nqueue = 0;
    sub_paths *p = core_calloc(1, sizeof *p);
    memset(sum, 0, sizeof *sum);
    if (!p)
        return core_error_set(err, CORE_ENOMEM, "out of memory");
    if (!on_path("sbatch")) {
        core_free(p);
        return core_error_set(err, CORE_EINVAL, "%s", kNoSbatch);
    }
    char study_dir[1100];
    snprintf(study_dir, sizeof study_dir, "%s/%s", opt->results_dir, plan->study);
    if ((rc = sched_mkdirs(opt->db_path, 1, err)) || (rc = sched_mkdirs(study_dir, 0, err)) ||
        (rc = resolve_paths(plan, opt, p, err)))
        goto out_free;
    if ((rc = sched_db_lock(opt->db_path, plan->study, NULL, &lock_fd, err)))
        goto out_free;
    if ((rc = io_store_open(opt->db_path, 0, &st, err)) ||
        (rc = sched_plan_record(st, plan, err)) ||
        (rc = sched_collect_locked(st, p->results, plan->study, NULL, &sum->collected, err)))
        goto out_close;
    sum->total = plan->n;
    if (!(queue = core_malloc((plan->n + 1) * sizeof *queue))) {
        rc = core_error_set(err, CORE_ENOMEM, "out of memory");
        goto out_close;
    }
    if ((rc = triage(st, plan, opt, queue, &nqueue, sum, err)) || nqueue == 0)
        goto out_close;

    if ((rc = new_sub_dir(p->study_dir, p->dir, sizeof p->dir, err)))
        goto out_close;
    snprintf(sum->dir, sizeof sum->dir, "%s", p->dir);
    snprintf(p->runs, sizeof p->runs, "%s/runs.tsv", p->dir);
    snprintf(p->task, sizeof p->task, "%s/task.sh", p->dir);
    snprintf(p->collect, sizeof p->collect, "%s/collect.sh", p->dir);
    snprintf(p->task_out, sizeof p->task_out, "%s/task-%%a.out", p->dir);
    snprintf(p->collect_out, sizeof p->collect_out, "%s/collect.out", p->dir);
    if ((rc = write_runs_file(plan, queue, nqueue, p->runs, err)))
        goto out_close;

    char *argv[16], part[300], tl[300], arr[64], name[160], outp[1200];
    int n = sbatch_argv(argv, opt, part, sizeof part, tl, sizeof tl);
    if (opt->max_parallel > 0)
        snprintf(arr, sizeof arr, "--array=0-%zu%%%d", nqueue - 1, opt->max_parallel);
    else
        snprintf(arr, sizeof arr, "--array=0-%zu", nqueue - 1);
    snprintf(name, sizeof name, "--job-name=suffsim-%s", plan->study);
    snprintf(outp, sizeof outp, "--output=%s", p->task_out);
    argv[n++] = arr;
    argv[n++] = name;
    argv[n++] = outp;
    argv[n++] = p->task;
    argv[n] = NULL;
    char *words[] = {p->bin,      "run-task", "--study", plan->study,
                     "--runs",    p->runs,    "--index", "$SLURM_ARRAY_TASK_ID",
                     "--results", p->results, "--log",   NULL};
    if ((rc = write_script(p->task,
                           "suffsim: task k of this array runs line k+1 of runs.tsv; it "
                           "writes the run's files, never the database.",
                           argv, words, err)))
        goto out_close;
    for (size_t k = 0; k < nqueue; k++)
        if ((rc = clear_run_files(p->results, plan->study, plan->runs[queue[k]].id, err)))
            goto out_close;

    if ((rc = sbatch(argv, sum->array_id, sizeof sum->array_id, err)))
        goto out_close;
    char idpath[1100], idtext[40];
    snprintf(idpath, sizeof idpath, "%s/array_id", p->dir);
    snprintf(idtext, sizeof idtext, "%s\n", sum->array_id);
    if ((rc = write_file(idpath, idtext, 0644, err)) || (rc = io_store_begin(st, err)))
        goto out_cancel;
    double now = core_time_epoch();
    for (size_t k = 0; !rc && k < nqueue; k++) {
        char logp[1024];
        const char *id = plan->runs[queue[k]].id;
        sched_run_path(p->results, plan->study, id, ".log", logp, sizeof logp);
        rc = io_store_run_start(st, id, "slurm", SUFFSIM_VERSION, SUFFSIM_GIT_COMMIT, now, logp,
                                err);
    }
    if (rc) {
        io_store_rollback(st);
        goto out_cancel;
    }
    if ((rc = io_store_commit(st, err)))
        goto out_cancel;
    sum->submitted = nqueue;
    if (opt->collect_job) {
        core_error ce;
        core_error_clear(&ce);
        if (submit_collect(plan, opt, p, sum, &ce)) {
            /* The array is in; only the automatic merge is missing. */
            core_log(CORE_LOG_WARN,
                     "the collect job was not submitted (%s); run `suffsim collect "
                     "%s` once the array has ended",
                     ce.msg, plan->study);
            sum->collect_id[0] = '\0';
        }
    }
    goto out_close;
out_cancel:
    scancel(sum->array_id);
    unlink(idpath);
    sum->array_id[0] = '\0';
out_close:
    io_store_close(st);
    if (lock_fd >= 0)
        close(lock_fd);
out_free:
    core_free(queue);
    core_free(p);
    return rc;
}
