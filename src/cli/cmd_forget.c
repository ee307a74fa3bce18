/*
 * cmd_forget.c - `suffsim forget STUDY [--failed | --run ID] [--dry-run]`:
 * remove runs from the results database, with their metrics and cells, and
 * their files in the results directory (<id>.h5, .xdmf, .dump, .log,
 * .result and temporary files of killed attempts), so that failed runs of
 * a deterministic input error, or a whole study, stop showing in `status`
 * and `report`.  Without --failed or --run the whole study goes (its row
 * too).  Study archives are self-contained files and keep working; a study
 * that still has runs can be archived again.
 *
 * Like `suffsim run` it takes the database's lock (PATH.lock, with "process
 * PID on HOST" written into it), so it never removes a run a scheduler is
 * running: a held lock is exit 3 (busy).  Runs marked running (a Slurm task,
 * or a scheduler that was killed: `suffsim status` says which) are refused.
 * --dry-run lists what would go and changes nothing (no lock taken).
 */
#include "cli.h"
#include "io.h"
#include "sched.h"

#include <errno.h>
#include <fcntl.h>
#include <glob.h>
#include <stdlib.h>
#include <string.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

static void help(FILE *out)
{
    fprintf(out, "usage: suffsim forget STUDY [--failed | --run ID] [--dry-run] [--db PATH]\n"
                 "                      [--results DIR]\n\n"
                 "Remove runs from the results database (their metrics and cells with them) and\n"
                 "their files from the results directory (ID.h5, .xdmf, .dump, .log, .result).\n"
                 "Without --failed or --run: every run of STUDY and the study itself.\n\n"
                 "  --failed     only the runs whose status is failed or invalid (invalid: their\n"
                 "               input was rejected, which --retry-failed cannot help)\n"
                 "  --run ID     only this run (ID or a unique prefix of at least 6 characters)\n"
                 "  --dry-run    list what would be removed; change nothing\n"
                 "  --db PATH    results database (default results/suffsim.db)\n"
                 "  --results DIR  run files (default results)\n\n"
                 "Runs marked running are refused (a Slurm task, or the runs of a killed\n"
                 "scheduler: `suffsim run JOB` first marks those interrupted).  Study archives\n"
                 "(`suffsim archive`) are self-contained and keep working.  Exit status: 0\n"
                 "removed (or nothing to remove), 2 bad usage or no such study or run, 3 the\n"
                 "database is busy (another suffsim run holds its lock), 1 a file or the\n"
                 "database could not be changed.\n");
}

typedef struct victim {
    char id[64], status[16];
    char *h5, *log, *result, *error;
} victim;

typedef struct victims {
    victim *v;
    size_t n, cap;
} victims;

static char *dup_or_null(const char *s)
{
    if (!s)
        return NULL;
    size_t n = strlen(s);
    char *d = core_malloc(n + 1);
    if (d)
        memcpy(d, s, n + 1);
    return d;
}

static int on_run(void *vctx, int ncol, const char *const *names, const io_value *v)
{
    victims *c = vctx;
    (void)names;
    (void)ncol;
    if (core_grow((void **)&c->v, &c->cap, c->n + 1, sizeof *c->v))
        return CORE_ENOMEM;
    victim *x = &c->v[c->n++];
    memset(x, 0, sizeof *x);
    snprintf(x->id, sizeof x->id, "%s", v[0].s ? v[0].s : "");
    snprintf(x->status, sizeof x->status, "%s", v[1].s ? v[1].s : "");
    x->h5 = dup_or_null(v[2].type == IO_VAL_TEXT ? v[2].s : NULL);
    x->log = dup_or_null(v[3].type == IO_VAL_TEXT ? v[3].s : NULL);
    x->result = dup_or_null(v[4].type == IO_VAL_TEXT ? v[4].s : NULL);
    x->error = dup_or_null(v[5].type == IO_VAL_TEXT ? v[5].s : NULL);
    return 0;
}

static int on_count(void *vctx, int ncol, const char *const *names, const io_value *v)
{
    (void)names;
    (void)ncol;
    *(long *)vctx = (long)v[0].i;
    return 0;
}

static void victims_free(victims *c)
{
    for (size_t i = 0; i < c->n; i++) {
        core_free(c->v[i].h5);
        core_free(c->v[i].log);
        core_free(c->v[i].result);
        core_free(c->v[i].error);
    }
    core_free(c->v);
}

/* Is path a file of run id (its base name "<id>." something)?  The paths
 * come from the database, which may be old or foreign: nothing else is
 * ever removed. */
static int is_run_file(const char *path, const char *id)
{
    const char *b = strrchr(path, '/');
    b = b ? b + 1 : path;
    size_t n = strlen(id);
    return n > 0 && strncmp(b, id, n) == 0 && b[n] == '.';
}

typedef struct files {
    char **p;
    size_t n, cap;
} files;

static int add_file(files *f, const char *path)
{
    struct stat sb;
    if (lstat(path, &sb) != 0 || !S_ISREG(sb.st_mode))
        return CORE_OK;
    for (size_t i = 0; i < f->n; i++)
        if (strcmp(f->p[i], path) == 0)
            return CORE_OK;
    if (core_grow((void **)&f->p, &f->cap, f->n + 1, sizeof *f->p))
        return CORE_ENOMEM;
    if (!(f->p[f->n] = dup_or_null(path)))
        return CORE_ENOMEM;
    f->n++;
    return CORE_OK;
}

/* Every file of run x: the paths the database records (and the .xdmf beside
 * the .h5), and <results>/<study>/<id>.* (dump, temporary files ...). */
static int run_files(const char *results, const char *study, const victim *x, files *f)
{
    int rc = CORE_OK;
    const char *rec[3] = {x->h5, x->log, x->result};
    for (int k = 0; !rc && k < 3; k++)
        if (rec[k] && is_run_file(rec[k], x->id)) {
            rc = add_file(f, rec[k]);
            size_t n = strlen(rec[k]);
            if (!rc && k == 0 && n > 3 && strcmp(rec[k] + n - 3, ".h5") == 0) {
                char xd[4200];
                snprintf(xd, sizeof xd, "%.*s.xdmf", (int)(n - 3), rec[k]);
                rc = add_file(f, xd);
            }
        }
    char pat[1100];
    sched_run_path(results, study, x->id, ".*", pat, sizeof pat);
    glob_t g;
    if (!rc && glob(pat, 0, NULL, &g) == 0) {
        for (size_t k = 0; !rc && k < g.gl_pathc; k++)
            if (is_run_file(g.gl_pathv[k], x->id))
                rc = add_file(f, g.gl_pathv[k]);
        globfree(&g);
    }
    return rc;
}

static int run(int argc, char **argv)
{
    const char *db = "results/suffsim.db", *results = "results", *study = NULL, *one = NULL;
    int failed = 0, dry = 0;
    for (int i = 1; i < argc; i++) {
        const char *a = argv[i];
        if (strcmp(a, "--failed") == 0)
            failed = 1;
        else if (strcmp(a, "--dry-run") == 0)
            dry = 1;
        else if (strcmp(a, "--run") == 0 && i + 1 < argc)
            one = argv[++i];
        else if (strcmp(a, "--db") == 0 && i + 1 < argc)
            db = argv[++i];
        else if (strcmp(a, "--results") == 0 && i + 1 < argc)
            results = argv[++i];
        else if (a[0] == '-' && a[1])
            return cli_usage_error("forget", "unknown option '%s' (or its value is missing)", a);
        else if (study)
            return cli_usage_error("forget", "one STUDY at a time (found '%s' and '%s')", study, a);
        else
            study = a;
    }
    if (!study)
        return cli_usage_error("forget", "no STUDY given");
    if (failed && one)
        return cli_usage_error("forget", "--failed or --run ID, not both");
    if (one &&
        (strlen(one) < 6 || strlen(one) > 32 || strspn(one, "0123456789abcdef") != strlen(one)))
        return cli_usage_error("forget",
                               "--run: a run id or a unique prefix of at least 6 hex digits, not "
                               "'%s'",
                               one);
    core_error err;
    core_error_clear(&err);
    struct stat sb;
    if (stat(db, &sb) != 0)
        return cli_usage_error("forget", "no database %s (--db PATH)", db);
    int lock = -1, rc = CORE_OK;
    io_store *st = NULL;
    victims vs = {NULL, 0, 0};
    files fs = {NULL, 0, 0};
    long nstudy = 0;
    if (!dry && (rc = sched_db_lock(db, study, "wait for it to finish, then forget", &lock, &err)))
        goto out;
    if ((rc = io_store_open(db, dry, &st, &err)))
        goto out;
    const char *p1[1] = {study};
    rc = io_store_query(st, "SELECT count(*) FROM studies WHERE name = ?1", 1, p1, on_count,
                        &nstudy, &err);
    if (!rc && nstudy == 0)
        rc = core_error_set(&err, CORE_EINVAL, "no study '%s' in %s (`suffsim status` lists them)",
                            study, db);
    if (rc)
        goto out;
    char prefix[40];
    snprintf(prefix, sizeof prefix, "%s%%", one ? one : "");
    const char *p3[3] = {study, failed ? "failed" : "", prefix};
    rc = io_store_query(st,
                        "SELECT id, status, h5_path, log_path, result_path,"
                        " substr(error, 1, instr(error || char(10), char(10)) - 1)"
                        " FROM runs WHERE study = ?1"
                        " AND (?2 = '' OR status IN ('failed', 'invalid'))"
                        " AND id LIKE ?3 ORDER BY idx",
                        3, p3, on_run, &vs, &err);
    if (rc)
        goto out;
    if (one && vs.n == 0) {
        rc = core_error_set(&err, CORE_EINVAL, "study %s has no run '%s'", study, one);
        goto out;
    }
    if (one && vs.n > 1) {
        rc = core_error_set(&err, CORE_EINVAL,
                            "'%s' is the prefix of %zu runs of %s (%s, %s, ...): give more digits",
                            one, vs.n, study, vs.v[0].id, vs.v[1].id);
        goto out;
    }
    for (size_t i = 0; i < vs.n; i++)
        if (strcmp(vs.v[i].status, "running") == 0) {
            rc = core_error_set(&err, CORE_EINVAL,
                                "run %s of %s is marked running (a Slurm task, or a scheduler "
                                "that was killed: `suffsim status %s` says which); `suffsim "
                                "collect %s` or `suffsim run JOB` first, then forget",
                                vs.v[i].id, study, study, study);
            goto out;
        }
    for (size_t i = 0; !rc && i < vs.n; i++)
        rc = run_files(results, study, &vs.v[i], &fs);
    if (rc) {
        core_error_set(&err, rc, "out of memory");
        goto out;
    }
    int whole = !failed && !one;
    printf("%s %s: %zu run(s)%s and %zu file(s)%s\n", dry ? "would forget" : "forgetting", study,
           vs.n, whole ? " and the study" : "", fs.n, dry ? " (--dry-run: nothing changed)" : "");
    for (size_t i = 0; i < vs.n; i++)
        printf("  run %s %s%s%s\n", vs.v[i].id, vs.v[i].status, vs.v[i].error ? ": " : "",
               vs.v[i].error ? vs.v[i].error : "");
    for (size_t i = 0; i < fs.n; i++)
        printf("  file %s\n", fs.p[i]);
    if (dry)
        goto out;
    /* the database first, in one transaction: a file left behind by a
     * failure below is only a file, a row without its file would be wrong */
    if ((rc = io_store_begin(st, &err)))
        goto out;
    for (size_t i = 0; !rc && i < vs.n; i++)
        rc = io_store_run_delete(st, vs.v[i].id, &err);
    if (!rc && whole)
        rc = io_store_study_delete(st, study, &err);
    if (rc) {
        io_store_rollback(st);
        goto out;
    }
    if ((rc = io_store_commit(st, &err)))
        goto out;
    size_t left = 0;
    for (size_t i = 0; i < fs.n; i++)
        if (unlink(fs.p[i]) != 0 && errno != ENOENT) {
            fprintf(stderr, "suffsim forget: cannot remove %s: %s\n", fs.p[i], strerror(errno));
            left++;
        }
    if (whole) {
        char dir[1100];
        snprintf(dir, sizeof dir, "%s/%s", results, study);
        rmdir(dir); /* only when empty (a Slurm submission's files stay) */
    }
    if (left)
        rc = core_error_set(&err, CORE_EIO, "%zu file(s) could not be removed (above)", left);
out:
    if (rc) {
        cli_print_error(&err);
        rc = rc == CORE_EEXIST ? CLI_EXIT_BUSY : cli_exit_code(rc);
    }
    for (size_t i = 0; i < fs.n; i++)
        core_free(fs.p[i]);
    core_free(fs.p);
    victims_free(&vs);
    io_store_close(st);
    if (lock >= 0)
        close(lock);
    return rc;
}

const cli_command cli_cmd_forget = {
    "forget", "remove runs (failed ones, one, or a whole study) and their files", run, help};
