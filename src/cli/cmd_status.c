/*
 * cmd_status.c - `suffsim status [STUDY]`: what the results database holds
 * about a study (or every study): runs by status, time spent, runs made by
 * another suffsim version or commit (stale), and failures with the first
 * line of their error; for a study submitted to Slurm (`suffsim run
 * --backend slurm`), where its submitted runs are: queued or running (squeue),
 * ended (sacct, when accounting is on) and result files not yet collected.
 *
 * A run marked running is only running while the `suffsim run` that started
 * it lives: status asks the kernel whether the database's lock (PATH.lock)
 * is held (/proc/locks; else whether the pid the holder wrote there is
 * alive) and since when (the holder rewrites the file when it takes it), so
 * the runs of a scheduler that was killed (kill -9, a crash, a reboot) are
 * reported orphaned, not running.
 */
#include "cli.h"
#include "io.h"
#include "sched.h"
#include "suffsim_version.h"

#include <errno.h>
#include <fcntl.h>
#include <signal.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/sysmacros.h>
#include <unistd.h>

static void help(FILE *out)
{
    fprintf(
        out,
        "usage: suffsim status [STUDY] [--db PATH] [--results DIR] [--json] [--failures N]\n\n"
        "Summarise a study (default: every study in the database): runs by status\n"
        "(pending, running, done, failed, invalid, interrupted), wall and CPU time spent,\n"
        "runs done by another suffsim version or commit than this one (stale: re-run\n"
        "them with `suffsim run JOB --rerun-stale`), and the failed and invalid runs\n"
        "(failed for their input: fix the job file) with the first line of their error\n"
        "(at most N, default 10).  For a study submitted to Slurm: its runs\n"
        "queued and running (squeue), ended (sacct, where accounting is on), and the\n"
        "result files waiting for `suffsim collect`.\n\n"
        "Runs marked running whose `suffsim run` is gone (killed, crashed: the database's\n"
        "lock PATH.lock is free, is held for another study, or was taken since by another\n"
        "run) are shown as orphaned,\n"
        "not running; the next `suffsim run JOB` marks them interrupted and runs them.\n\n"
        "  --db PATH   results database (default results/suffsim.db)\n"
        "  --results DIR  run files and Slurm submissions (default results)\n"
        "  --json      one JSON object: {\"lock\": {\"path\", \"held\", \"holder\", \"pid\",\n"
        "              \"host\", \"pid_alive\", \"since\", \"study\"}, \"studies\": [{\"study\", "
        "\"counts\":\n"
        "              {status: n}, \"orphaned\", \"wall_s\", \"cpu_s\", \"stale\", \"failures\":\n"
        "              [{\"id\", \"error\", \"log\", \"status\"}],\n"
        "              \"slurm\" (submitted studies only): {\"array_id\", \"submitted\",\n"
        "              \"queued\", \"running\", \"ended\", \"uncollected\"}}]}\n");
}

#define NSTATUS 6

typedef struct study_info {
    char name[128];
    long counts[NSTATUS];
    double wall, cpu;
    long stale;
    long orphaned; /* marked running, but the scheduler that started them is gone */
} study_info;

/* The database's lock file PATH.lock, as `suffsim run` holds it (flock,
 * with "process PID on HOST" written into it when taken). */
typedef struct lock_info {
    char path[1100];
    int exists;    /* the file is there (a suffsim run wrote to this database) */
    int held;      /* a live process holds the lock */
    int known;     /* held was read from the kernel's lock table */
    char who[160]; /* what the last holder wrote, "" when nothing */
    long pid;      /* its pid, 0 when unknown */
    char host[64];
    char study[256]; /* the study its holder runs ("study NAME", line 2), "" when not said */
    int same_host, pid_alive; /* pid_alive only meaningful on the same host */
    double since;             /* epoch seconds the last holder took it (the file's mtime) */
} lock_info;

/* Is a line of /proc/locks, "1: FLOCK  ADVISORY  WRITE 1234 08:01:5678 0 EOF"
 * (blocked waiters: "1: -> FLOCK ..."), an flock lock on (dev, ino)? */
static int proc_locks_line_is(const char *line, dev_t dev, ino_t ino)
{
    char buf[256], *tok[6], *save = NULL, *end;
    snprintf(buf, sizeof buf, "%s", line);
    int n = 0;
    for (char *t = strtok_r(buf, " \t\n", &save); t && n < 6; t = strtok_r(NULL, " \t\n", &save))
        tok[n++] = t;
    if (n < 6 || strcmp(tok[1], "FLOCK") != 0)
        return 0;
    (void)strtol(tok[0], &end, 10); /* the lock's number: only that it is one */
    if (end == tok[0] || *end != ':')
        return 0;
    (void)strtol(tok[4], &end, 10); /* the holder's pid: likewise */
    if (end == tok[4] || *end)
        return 0;
    /* MAJOR:MINOR:INODE, the first two in hex */
    const char *p = tok[5];
    unsigned long maj = strtoul(p, &end, 16);
    if (end == p || *end != ':')
        return 0;
    p = end + 1;
    unsigned long min = strtoul(p, &end, 16);
    if (end == p || *end != ':')
        return 0;
    p = end + 1;
    unsigned long long i = strtoull(p, &end, 10);
    return end != p && !*end && i == (unsigned long long)ino && maj == major(dev) &&
           min == minor(dev);
}

/* Is an flock lock on (dev, ino) in /proc/locks?  -1 when that cannot be
 * read (not Linux, no /proc). */
static int proc_locks_has(dev_t dev, ino_t ino)
{
    FILE *f = fopen("/proc/locks", "r");
    if (!f)
        return -1;
    char line[256];
    int found = 0;
    while (!found && fgets(line, sizeof line, f))
        found = proc_locks_line_is(line, dev, ino);
    (void)fclose(f); /* read only: nothing to lose */
    return found;
}

static void read_lock(const char *db, lock_info *li)
{
    memset(li, 0, sizeof *li);
    snprintf(li->path, sizeof li->path, "%s.lock", db);
    int fd = open(li->path, O_RDONLY | O_CLOEXEC);
    if (fd < 0)
        return;
    li->exists = 1;
    struct stat sb;
    if (fstat(fd, &sb) == 0)
        li->since = (double)sb.st_mtime;
    char text[512];
    ssize_t n = pread(fd, text, sizeof text - 1, 0);
    text[n > 0 ? n : 0] = '\0';
    size_t eol = strcspn(text, "\n");
    snprintf(li->who, sizeof li->who, "%.*s", (int)eol, text);
    if (text[eol] == '\n' && strncmp(text + eol + 1, "study ", 6) == 0) {
        const char *name = text + eol + 7;
        snprintf(li->study, sizeof li->study, "%.*s", (int)strcspn(name, "\n"), name);
    }
    char myhost[64] = "";
    gethostname(myhost, sizeof myhost - 1);
    /* "process PID on HOST" */
    const char *num = li->who + 7;
    char *end = NULL;
    if (strncmp(li->who, "process", 7) == 0)
        li->pid = strtol(num, &end, 10);
    if (end && end != num && sscanf(end, " on %63s", li->host) == 1) {
        li->same_host = strcmp(li->host, myhost) == 0;
        li->pid_alive =
            li->same_host && li->pid > 0 && (kill((pid_t)li->pid, 0) == 0 || errno == EPERM);
    }
    int k = fstat(fd, &sb) == 0 ? proc_locks_has(sb.st_dev, sb.st_ino) : -1;
    close(fd);
    if (k >= 0) {
        li->known = 1;
        li->held = k;
    } else {
        /* no lock table: trust the pid on this host; elsewhere assume held */
        li->held = li->same_host ? li->pid_alive : li->pid > 0;
    }
}

static int on_orphans(void *vctx, int ncol, const char *const *names, const io_value *v)
{
    study_info *s = vctx;
    (void)names;
    (void)ncol;
    s->orphaned = (long)v[0].i;
    return 0;
}

/* counts[k] is of kStatus[k]; invalid: failed for its input */
static const char *const kStatus[NSTATUS] = {"pending", "running",     "done",
                                             "failed",  "interrupted", "invalid"};

typedef struct ckctx {
    io_json *j; /* NULL: text */
    const char *results, *study;
} ckctx;

static int on_checkpoint(void *ctx, int ncol, const char *const *names, const io_value *v)
{
    (void)names;
    ckctx *c = ctx;
    if (ncol < 2 || !v[0].s)
        return 0;
    char path[1200], progress[300];
    sched_run_path(c->results, c->study, v[0].s, ".ckpt", path, sizeof path);
    if (sched_checkpoint_progress(path, progress, sizeof progress))
        return 0;
    if (c->j) {
        io_json_begin_object(c->j);
        io_json_put_string(c->j, "id", v[0].s);
        io_json_put_string(c->j, "status", v[1].s ? v[1].s : "");
        io_json_put_string(c->j, "progress", progress);
        io_json_end_object(c->j);
    } else {
        printf("  %s (%s) goes on from its checkpoint: %s\n", v[0].s, v[1].s ? v[1].s : "",
               progress);
    }
    return 0;
}

typedef struct sctx {
    study_info *studies;
    size_t n, cap;
} sctx;

static int on_study(void *vctx, int ncol, const char *const *names, const io_value *v)
{
    sctx *c = vctx;
    (void)names;
    (void)ncol;
    if (core_grow((void **)&c->studies, &c->cap, c->n + 1, sizeof *c->studies))
        return CORE_ENOMEM;
    study_info *s = &c->studies[c->n++];
    memset(s, 0, sizeof *s);
    snprintf(s->name, sizeof s->name, "%s", v[0].s ? v[0].s : "");
    return 0;
}

static int on_count(void *vctx, int ncol, const char *const *names, const io_value *v)
{
    study_info *s = vctx;
    (void)names;
    (void)ncol;
    for (int k = 0; k < NSTATUS; k++)
        if (v[0].s && strcmp(v[0].s, kStatus[k]) == 0)
            s->counts[k] = (long)v[1].i;
    s->wall += v[2].d;
    s->cpu += v[3].d;
    s->stale += (long)v[4].i;
    return 0;
}

typedef struct fctx {
    io_json *j; /* NULL: text */
} fctx;

static int on_failure(void *vctx, int ncol, const char *const *names, const io_value *v)
{
    fctx *f = vctx;
    (void)names;
    (void)ncol;
    const char *id = v[0].s ? v[0].s : "", *e = v[1].s ? v[1].s : "";
    if (f->j) {
        io_json_begin_object(f->j);
        io_json_put_string(f->j, "id", id);
        io_json_put_string(f->j, "error", e);
        io_json_put_string(f->j, "log", v[2].s);
        io_json_put_string(f->j, "status", v[3].s ? v[3].s : "failed");
        io_json_end_object(f->j);
    } else {
        printf("  %s %s: %s\n", v[3].s ? v[3].s : "failed", id, e);
    }
    return 0;
}

static void print_slurm(const sched_slurm_state *ss, const char *study)
{
    printf("  slurm: array job %s (%zu submission(s)): %zu run(s) submitted and not yet "
           "collected: %zu queued, %zu running, %zu ended",
           ss->last_array[0] ? ss->last_array : "-", ss->submissions, ss->submitted, ss->queued,
           ss->running, ss->ended);
    if (ss->sacct_completed + ss->sacct_timeout + ss->sacct_other)
        printf(" (sacct: %zu completed, %zu timeout, %zu other)", ss->sacct_completed,
               ss->sacct_timeout, ss->sacct_other);
    printf("\n");
    if (ss->uncollected)
        printf("  %zu result file(s) wait for `suffsim collect %s`\n", ss->uncollected, study);
    if (!ss->squeue_ok)
        printf("  squeue could not be asked: %s\n", ss->squeue_error);
}

static int run(int argc, char **argv)
{
    const char *db = "results/suffsim.db", *study = NULL, *results = "results";
    int json = 0;
    long nfail = 10;
    for (int i = 1; i < argc; i++) {
        if (strcmp(argv[i], "--json") == 0)
            json = 1;
        else if (strcmp(argv[i], "--db") == 0 && i + 1 < argc)
            db = argv[++i];
        else if (strcmp(argv[i], "--results") == 0 && i + 1 < argc)
            results = argv[++i];
        else if (strcmp(argv[i], "--failures") == 0 && i + 1 < argc) {
            const char *v = argv[++i];
            char *end;
            nfail = strtol(v, &end, 10);
            if (end == v || *end || nfail < 0)
                return cli_usage_error("status", "--failures: a count, not '%s'", v);
        } else if (argv[i][0] == '-' && argv[i][1])
            return cli_usage_error("status", "unknown option '%s' (or its value is missing)",
                                   argv[i]);
        else if (study)
            return cli_usage_error("status", "one STUDY at a time");
        else
            study = argv[i];
    }
    io_store *st = cli_store_open_ro(db);
    if (!st)
        return CLI_EXIT_USAGE;
    core_error err;
    core_error_clear(&err);
    sctx c = {NULL, 0, 0};
    const char *p1[1] = {study};
    int rc = study ? io_store_query(st, "SELECT name FROM studies WHERE name = ?1", 1, p1, on_study,
                                    &c, &err)
                   : io_store_query(st, "SELECT name FROM studies ORDER BY name", 0, NULL, on_study,
                                    &c, &err);
    if (!rc && study && c.n == 0)
        rc = core_error_set(&err, CORE_EINVAL, "no study '%s' in %s", study, db);
    char lim[32];
    snprintf(lim, sizeof lim, "%ld", nfail < 0 ? 0 : nfail);
    lock_info li;
    read_lock(db, &li);
    char since[32] = "";
    if (li.exists)
        core_time_iso(li.since, since, sizeof since);
    for (size_t k = 0; !rc && k < c.n; k++) {
        const char *p[3] = {c.studies[k].name, SUFFSIM_VERSION, SUFFSIM_GIT_COMMIT};
        rc = io_store_query(st,
                            "SELECT status, count(*), total(wall_s), total(cpu_s),"
                            " sum(status = 'done' AND (version IS NOT ?2 OR git_commit IS NOT ?3))"
                            " FROM runs WHERE study = ?1 GROUP BY status",
                            3, p, on_count, &c.studies[k], &err);
        /* Runs marked running that no live scheduler runs: the lock is free,
         * its holder runs another study (it says which in the lock file), or
         * it took the lock after they started (start_time has whole seconds,
         * so a run started in the holder's first second counts as its). */
        const char *po[4] = {c.studies[k].name, li.held ? "1" : "0", since, li.study};
        if (!rc && c.studies[k].counts[1] > 0)
            rc = io_store_query(st,
                                "SELECT count(*) FROM runs WHERE study = ?1 AND status = 'running'"
                                " AND (?2 = '0' OR (?4 <> '' AND ?4 <> ?1) OR start_time IS NULL"
                                " OR start_time < ?3)",
                                4, po, on_orphans, &c.studies[k], &err);
    }
    core_buf out;
    core_buf_init(&out);
    io_json j;
    io_json_init(&j, &out, 1);
    if (!rc && json) {
        io_json_begin_object(&j);
        io_json_key(&j, "lock");
        io_json_begin_object(&j);
        io_json_put_string(&j, "path", li.path);
        io_json_put_bool(&j, "held", li.held);
        io_json_put_string(&j, "holder", li.who[0] ? li.who : NULL);
        io_json_key(&j, "pid");
        if (li.pid > 0)
            io_json_int(&j, li.pid);
        else
            io_json_null(&j);
        io_json_put_string(&j, "host", li.host[0] ? li.host : NULL);
        io_json_key(&j, "pid_alive");
        if (li.same_host)
            io_json_bool(&j, li.pid_alive);
        else
            io_json_null(&j);
        io_json_put_string(&j, "since", li.exists ? since : NULL);
        io_json_put_string(&j, "study", li.study[0] ? li.study : NULL);
        io_json_end_object(&j);
        io_json_key(&j, "studies");
        io_json_begin_array(&j);
    }
    for (size_t k = 0; !rc && k < c.n; k++) {
        study_info *s = &c.studies[k];
        long total = 0;
        for (int q = 0; q < NSTATUS; q++)
            total += s->counts[q];
        const char *p[2] = {s->name, lim};
        sched_slurm_state ss;
        if ((rc = sched_slurm_status(st, results, s->name, &ss, &err)))
            break;
        /* runs submitted to Slurm are running without the lock */
        long in_slurm = (long)ss.submitted;
        if (s->orphaned > s->counts[1] - in_slurm)
            s->orphaned = s->counts[1] - in_slurm > 0 ? s->counts[1] - in_slurm : 0;
        if (json) {
            io_json_begin_object(&j);
            io_json_put_string(&j, "study", s->name);
            io_json_put_int(&j, "runs", total);
            io_json_key(&j, "counts");
            io_json_begin_object(&j);
            for (int q = 0; q < NSTATUS; q++) {
                io_json_put_int(&j, kStatus[q], s->counts[q]);
            }
            io_json_end_object(&j);
            io_json_put_int(&j, "orphaned", s->orphaned);
            io_json_put_number(&j, "wall_s", s->wall);
            io_json_put_number(&j, "cpu_s", s->cpu);
            io_json_put_int(&j, "stale", s->stale);
            io_json_key(&j, "failures");
            io_json_begin_array(&j);
        } else {
            printf("study %s: %ld run(s): %ld done, %ld failed, ", s->name, total, s->counts[2],
                   s->counts[3]);
            if (s->counts[5])
                printf("%ld invalid, ", s->counts[5]);
            printf("%ld interrupted, %ld running, ", s->counts[4], s->counts[1] - s->orphaned);
            if (s->orphaned)
                printf("%ld orphaned, ", s->orphaned);
            printf("%ld pending; %.1f s wall, %.1f s CPU\n", s->counts[0], s->wall, s->cpu);
            if (s->orphaned)
                printf("  %ld run(s) marked running are not running: the suffsim run that "
                       "started them is gone (killed or crashed; %s%s%s); `suffsim run JOB` "
                       "marks them interrupted and runs them again\n",
                       s->orphaned, li.held ? "the lock is held by " : "its lock is free",
                       li.held ? li.who : "",
                       !li.held ? ""
                       : li.study[0] && strcmp(li.study, s->name) != 0
                           ? ", which runs another study"
                           : ", which took it after they started");
            else if (s->counts[1] - in_slurm > 0 && li.held && li.who[0])
                printf("  running under %s (it holds %s)\n", li.who, li.path);
            if (s->stale)
                printf("  %ld done run(s) are stale (made by another suffsim version or commit "
                       "than %s %s); `suffsim run JOB --rerun-stale` re-runs them\n",
                       s->stale, SUFFSIM_VERSION, SUFFSIM_GIT_COMMIT);
            if (ss.submissions)
                print_slurm(&ss, s->name);
        }
        fctx f = {json ? &j : NULL};
        rc = io_store_query(st,
                            "SELECT id, substr(error, 1, instr(error || char(10), char(10)) - 1),"
                            " log_path, status FROM runs"
                            " WHERE study = ?1 AND status IN ('failed', 'invalid')"
                            " ORDER BY idx LIMIT CAST(?2 AS INTEGER)",
                            2, p, on_failure, &f, &err);
        if (json) {
            io_json_end_array(&j);
            io_json_key(&j, "checkpoints");
            io_json_begin_array(&j);
        }
        /* runs that will go on from a checkpoint, and how far they got */
        ckctx ck = {json ? &j : NULL, results, s->name};
        if (!rc)
            rc = io_store_query(st,
                                "SELECT id, status FROM runs WHERE study = ?1 AND status IN "
                                "('running', 'interrupted', 'pending') ORDER BY idx",
                                1, p, on_checkpoint, &ck, &err);
        if (json) {
            io_json_end_array(&j);
            if (ss.submissions) {
                io_json_key(&j, "slurm");
                io_json_begin_object(&j);
                io_json_put_string(&j, "array_id", ss.last_array);
                const char *keys[5] = {"submitted", "queued", "running", "ended", "uncollected"};
                size_t vals[5] = {ss.submitted, ss.queued, ss.running, ss.ended, ss.uncollected};
                for (int q = 0; q < 5; q++) {
                    io_json_put_int(&j, keys[q], (long long)vals[q]);
                }
                io_json_end_object(&j);
            }
            io_json_end_object(&j);
        }
    }
    if (!rc && json) {
        io_json_end_array(&j);
        io_json_end_object(&j);
        core_buf_puts(&out, "\n");
        fputs(out.data, stdout);
    }
    core_buf_free(&out);
    core_free(c.studies);
    io_store_close(st);
    if (rc) {
        cli_print_error(&err);
        return cli_exit_code(rc);
    }
    return CLI_EXIT_OK;
}

const cli_command cli_cmd_status = {"status", "summarise a study's runs in the results database",
                                    run, help};
