/*
 * scheduler.c - `suffsim run`: the study's runs on N worker processes.
 *
 * The scheduler is the database's only writer (a lock file beside the
 * database keeps a second scheduler out).  Per run:
 *   1. delete a stale result file, mark the run running (one commit);
 *   2. have the fork server (forkserver.c) fork a worker, which runs it
 *      (worker.c) and writes its result file;
 *   3. when the worker ends, merge the result file, or, when there is none,
 *      record the crash, in one transaction.
 * A scheduler killed between 1 and 3 leaves runs marked running: the next
 * scheduler (holding the lock, so nobody else can be running them) merges
 * their result files if the workers got that far, and otherwise marks them
 * interrupted and runs them again.
 *
 * Signals: SIGINT/SIGTERM stop the scheduler cleanly (no new runs, SIGTERM
 * to the workers, which stop and report interrupted; a second signal kills
 * them).  Workers ignore SIGINT (a terminal's Ctrl-C reaches the whole
 * process group; the scheduler decides) and die with the fork server, which
 * dies with the scheduler (PR_SET_PDEATHSIG on Linux).
 */
#include "sched_int.h"
#include "suffsim_version.h"

#include <errno.h>
#include <fcntl.h>
#include <glob.h>
#include <math.h>
#include <poll.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/file.h>
#include <sys/statvfs.h>
#include <sys/wait.h>
#include <unistd.h>

static volatile sig_atomic_t g_stop_requests;

static void on_stop_signal(int sig)
{
    (void)sig;
    g_stop_requests++;
}

static void on_worker_term(int sig)
{
    (void)sig;
    sched_worker_stop = 1;
}

typedef struct slot {
    int active; /* launched and not yet ended */
    pid_t pid;  /* 0 until the fork server says it started */
    size_t run; /* plan index */
    double t0;
    double fraction; /* last progress reported (the largest), < 0 none */
    double ps;       /* particle-steps done, < 0 not known */
    double sim_time; /* simulated time, < 0 not known */
    char phase[168]; /* "" none */
} slot;

typedef struct sched_state {
    const sched_plan *plan;
    const sched_options *opt;
    io_store *st;
    char host[256];
    sched_summary *sum;
    sched_progress prog;
    double t0;
    double last_report;
    /* the ETA's record of the runs finished in this session */
    double fin_ps;   /* particle-steps of every finished run that reported them */
    double fin_busy; /* their wall time */
    size_t nfin_ps;  /* how many */
    double done_ps;  /* particle-steps of the done ones among them */
    size_t ndone_ps; /* how many */
    int nslots;
    sched_run_progress runs[256];
    unsigned char *tried; /* per plan index: started before (may have left files) */
    sched_fs fs;          /* forks the workers */
} sched_state;

static int ncores(void)
{
    long n = sysconf(_SC_NPROCESSORS_ONLN);
    return n > 0 ? (int)n : 1;
}

/* Last lines of a log file, for a crashed run's error text. */
static void log_tail(const char *path, core_buf *out)
{
    FILE *f = fopen(path, "r");
    if (!f)
        return;
    char buf[2048];
    /* a file that cannot be measured is read from its start */
    long size = fseek(f, 0, SEEK_END) == 0 ? ftell(f) : 0;
    if (fseek(f, size > (long)sizeof buf - 1 ? size - (long)sizeof buf + 1 : 0, SEEK_SET) != 0) {
        (void)fclose(f); /* read only: nothing to lose */
        return;
    }
    size_t n = fread(buf, 1, sizeof buf - 1, f);
    (void)fclose(f); /* read only: nothing to lose */
    buf[n] = '\0';
    if (n)
        core_buf_printf(out, "\nlog tail (%s):\n%s", path, buf);
}

/* Merge a run's result file into the database (one transaction; shared
 * with `suffsim collect`, slurm.c). */
int sched_result_merge(io_store *st, const char *id, const sched_result *r, const char *res_path,
                       core_error *err)
{
    io_store_metric *m = core_calloc(r->nmetrics + 1, sizeof *m);
    io_store_cell *c = core_calloc(r->ncells + 1, sizeof *c);
    int rc = CORE_ENOMEM;
    if (!m || !c) {
        core_error_set(err, rc, "out of memory");
        goto out_free;
    }
    for (size_t k = 0; k < r->nmetrics; k++)
        m[k] = (io_store_metric){r->metrics[k].name, r->metrics[k].unit, r->metrics[k].value,
                                 r->metrics[k].rel_tol};
    for (size_t k = 0; k < r->ncells; k++)
        c[k] = (io_store_cell){r->cells[k].table, r->cells[k].column, r->cells[k].text,
                               r->cells[k].row, r->cells[k].value};
    io_store_finish f = {
        r->status, r->error,   r->start_epoch, r->end_epoch, r->wall_s, r->cpu_s,  r->particles,
        r->steps,  r->h5_path, res_path,       r->nmetrics,  m,         r->ncells, c};
    rc = io_store_run_finish(st, id, &f, err);
out_free:
    core_free(m);
    core_free(c);
    return rc;
}

static int merge_result(sched_state *s, size_t i, const sched_result *r, const char *res_path,
                        core_error *err)
{
    return sched_result_merge(s->st, s->plan->runs[i].id, r, res_path, err);
}

/* Count a finished run; keep the first line of the first error, so that the
 * command can say why runs did not end done (a disk full, say) without
 * sending the user to the database. */
static void count_status(sched_state *s, const char *status, const char *error)
{
    if (strcmp(status, "done") != 0 && error && !s->sum->first_error[0]) {
        size_t n = strcspn(error, "\n");
        if (n >= sizeof s->sum->first_error)
            n = sizeof s->sum->first_error - 1;
        memcpy(s->sum->first_error, error, n);
        s->sum->first_error[n] = '\0';
    }
    if (strcmp(status, "done") == 0) {
        s->sum->done++;
        s->prog.done++;
    } else if (strcmp(status, "interrupted") == 0) {
        s->sum->interrupted++;
        s->prog.interrupted++;
    } else {
        s->sum->failed++;
        s->sum->invalid += strcmp(status, "invalid") == 0;
        s->prog.failed++;
    }
    s->prog.finished++;
}

/* A worker ended: merge its result file or record what happened to it. */
/* A worker ended (wstatus from waitpid): merge its result file or record
 * what happened to it. */
static int reap(sched_state *s, slot *sl, int wstatus, core_error *err)
{
    const plan_run *run = &s->plan->runs[sl->run];
    char res[1024], logp[1024];
    sched_run_path(s->opt->results_dir, s->plan->study, run->id, ".result", res, sizeof res);
    sched_run_path(s->opt->results_dir, s->plan->study, run->id, ".log", logp, sizeof logp);
    sched_result r;
    core_error e;
    core_error_clear(&e);
    int rc;
    if (sched_result_read(res, &r, &e) == CORE_OK) {
        rc = merge_result(s, sl->run, &r, res, err);
        if (!rc)
            count_status(s, r.status, r.error);
        sched_result_free(&r);
        return rc;
    }
    /* No result: the worker crashed or was killed. */
    core_buf msg;
    core_buf_init(&msg);
    const char *status = "failed";
    if (WIFSIGNALED(wstatus)) {
        int sig = WTERMSIG(wstatus);
        int outside = sig == SIGKILL || sig == SIGTERM || sig == SIGINT || sig == SIGHUP;
        if (outside)
            status = "interrupted";
        core_buf_printf(&msg, "%s: worker %s by signal %d (%s)",
                        outside ? "CORE_EINTR" : "CORE_EFAIL", outside ? "killed" : "crashed", sig,
                        strsignal(sig));
    } else if (WIFEXITED(wstatus) && WEXITSTATUS(wstatus) == SCHED_WORKER_NO_FILES) {
        /* It could not write its result file (disk full, read-only): run
         * it again next time. */
        status = "interrupted";
        core_buf_printf(&msg, "CORE_EIO: the worker could not write its files under %s",
                        s->opt->results_dir);
        struct statvfs vfs;
        if (statvfs(s->opt->results_dir, &vfs) == 0) {
            double avail = (double)vfs.f_bavail * (double)vfs.f_frsize;
            if (vfs.f_flag & ST_RDONLY)
                core_buf_printf(&msg, " (a read-only file system)");
            else if (avail < 1048576.0)
                core_buf_printf(&msg, " (disk full or nearly: %.0f KiB free)", avail / 1024.0);
        }
    } else {
        core_buf_printf(&msg, "CORE_EFAIL: worker exited with status %d and left no result",
                        WIFEXITED(wstatus) ? WEXITSTATUS(wstatus) : -1);
    }
    log_tail(logp, &msg);
    double now = core_time_epoch();
    io_store_finish f = {status,
                         msg.data,
                         now - (core_time_wall() - sl->t0),
                         now,
                         core_time_wall() - sl->t0,
                         0.0,
                         0,
                         0,
                         NULL,
                         NULL,
                         0,
                         NULL,
                         0,
                         NULL};
    rc = io_store_run_finish(s->st, run->id, &f, err);
    if (!rc)
        count_status(s, status, msg.data);
    core_buf_free(&msg);
    return rc;
}

/* The ETA and the session's fraction from particle-steps (sched_progress);
 * from run counts where no run reports particle-steps. */
static void estimate(sched_state *s, sched_progress *p)
{
    double done = s->fin_ps, busy = s->fin_busy, est_sum = 0.0;
    size_t nest = 0, known = s->nfin_ps;
    for (size_t k = 0; k < p->nruns; k++) {
        const sched_run_progress *r = &p->runs[k];
        if (r->particle_steps < 0)
            continue;
        known++;
        done += r->particle_steps;
        busy += r->elapsed_s;
        if (r->fraction >= 0.01 && r->particle_steps > 0) {
            est_sum += r->particle_steps / r->fraction;
            nest++;
        }
    }
    p->particle_steps = done;
    /* a run still to start: the mean of the done ones, else of the estimates */
    double mean = s->ndone_ps ? s->done_ps / (double)s->ndone_ps
                  : nest      ? est_sum / (double)nest
                              : -1.0;
    double rate = busy > 0 ? done / busy : 0.0; /* particle-steps per second per worker */
    if (!known || !(rate > 0) || !(mean >= 0)) {
        p->eta_s = p->finished
                       ? p->elapsed_s / (double)p->finished * (double)(p->queued - p->finished)
                       : -1.0;
        return;
    }
    double left = 0.0, longest = 0.0;
    for (size_t k = 0; k < p->nruns; k++) {
        const sched_run_progress *r = &p->runs[k];
        double ps = r->particle_steps > 0 ? r->particle_steps : 0.0;
        double total = r->fraction >= 0.01 && ps > 0 ? ps / r->fraction : mean;
        double rest = total > ps ? total - ps : 0.0;
        left += rest;
        if (rest > longest)
            longest = rest;
    }
    size_t waiting =
        p->queued > p->finished + p->running ? p->queued - p->finished - p->running : 0;
    left += (double)waiting * mean;
    double workers = (double)(p->running + waiting);
    if (workers > s->nslots)
        workers = s->nslots;
    if (workers < 1)
        workers = 1;
    /* every worker busy while there is work for it; the longest run left last */
    p->eta_s = fmax(left / (rate * workers), longest / rate);
    double f = done + left > 0 ? done / (done + left) : 1.0;
    if (f > p->fraction)
        p->fraction = f;
}

static void report(sched_state *s, slot *slots, int nslots, int final)
{
    double now = core_time_wall();
    if (!s->opt->progress || (!final && now - s->last_report < 0.2))
        return;
    s->last_report = now;
    sched_progress *p = &s->prog;
    p->elapsed_s = now - s->t0;
    p->running = 0;
    p->long_id = NULL;
    p->long_fraction = -1;
    p->long_elapsed_s = 0;
    p->nruns = 0;
    p->runs = s->runs;
    for (int k = 0; k < nslots; k++) {
        if (!slots[k].active)
            continue;
        p->running++;
        double el = now - slots[k].t0;
        if (el > p->long_elapsed_s) {
            p->long_elapsed_s = el;
            p->long_id = s->plan->runs[slots[k].run].id;
            p->long_fraction = slots[k].fraction;
        }
        /* insertion by elapsed time, longest first */
        sched_run_progress r = {s->plan->runs[slots[k].run].id,
                                el,
                                slots[k].fraction,
                                slots[k].phase,
                                slots[k].sim_time,
                                slots[k].ps};
        size_t at = p->nruns++;
        while (at > 0 && s->runs[at - 1].elapsed_s < el) {
            s->runs[at] = s->runs[at - 1];
            at--;
        }
        s->runs[at] = r;
    }
    estimate(s, p);
    p->final = final;
    s->opt->progress(p, s->opt->progress_ctx);
}

/* A worker, forked by the fork server: never returns. */
static void worker_main(void *ctx, size_t i, int event_fd)
{
    const sched_state *s = ctx;
    /* signal fails only for an invalid signal number */
    (void)signal(SIGINT, SIG_IGN);
    (void)signal(SIGPIPE, SIG_IGN);
    struct sigaction sa;
    memset(&sa, 0, sizeof sa);
    sa.sa_handler = on_worker_term;
    sigaction(SIGTERM, &sa, NULL);
    char logp[1024];
    sched_run_path(s->opt->results_dir, s->plan->study, s->plan->runs[i].id, ".log", logp,
                   sizeof logp);
    int lfd = open(logp, O_WRONLY | O_CREAT | O_TRUNC, 0644);
    if (lfd >= 0) {
        dup2(lfd, 1);
        dup2(lfd, 2);
        close(lfd);
    }
    int nul = open("/dev/null", O_RDONLY);
    if (nul >= 0) {
        dup2(nul, 0);
        close(nul);
    }
    sched_worker_progress_fd = event_fd;
    sched_worker_progress_run = (long)i;
    core_error e;
    core_error_clear(&e);
    int rc = sched_run_one(s->plan, i, s->opt->results_dir, &e);
    fflush(NULL);
    _exit(rc == CORE_OK      ? SCHED_WORKER_DONE
          : rc == CORE_EINTR ? SCHED_WORKER_STOPPED
          : rc == CORE_EIO   ? SCHED_WORKER_NO_FILES
                             : SCHED_WORKER_FAILED);
}

static int launch(sched_state *s, slot *sl, size_t i, core_error *err)
{
    const plan_run *run = &s->plan->runs[i];
    char res[1024], logp[1024];
    sched_run_path(s->opt->results_dir, s->plan->study, run->id, ".result", res, sizeof res);
    sched_run_path(s->opt->results_dir, s->plan->study, run->id, ".log", logp, sizeof logp);
    if (unlink(res) != 0 && errno != ENOENT)
        return core_error_set(err, CORE_EIO, "cannot remove the old %s: %s", res, strerror(errno));
    /* Temporary files of an earlier attempt that was killed (its worker is
     * dead: workers die with their scheduler, and we hold the lock). */
    if (s->tried[i]) {
        char pat[1100];
        glob_t g;
        sched_run_path(s->opt->results_dir, s->plan->study, run->id, ".*.tmp.*", pat, sizeof pat);
        if (glob(pat, 0, NULL, &g) == 0)
            for (size_t k = 0; k < g.gl_pathc; k++)
                unlink(g.gl_pathv[k]);
        globfree(&g);
    }
    double now = core_time_epoch();
    int rc = io_store_run_start(s->st, run->id, s->host, SUFFSIM_VERSION, SUFFSIM_GIT_COMMIT, now,
                                logp, err);
    if (rc)
        return rc;
    if ((rc = sched_fs_launch(&s->fs, i, err)))
        return rc;
    *sl = (slot){1, 0, i, core_time_wall(), -1.0, -1.0, -1.0, ""};
    return CORE_OK;
}

/* Decide for each run of the plan whether it runs now; merge leftovers. */
static int triage(sched_state *s, size_t *queue, size_t *nqueue, core_error *err)
{
    const sched_plan *plan = s->plan;
    size_t n = s->opt->only ? s->opt->nonly : plan->n;
    *nqueue = 0;
    for (size_t k = 0; k < n; k++) {
        size_t i = s->opt->only ? s->opt->only[k] : k;
        const plan_run *run = &plan->runs[i];
        char status[16], version[64], commit[64];
        int rc = io_store_run_state(s->st, run->id, status, version, commit, err);
        if (rc)
            return rc;
        if (strcmp(status, "running") == 0) {
            /* Left by a scheduler that died: nobody runs it now (we hold the lock). */
            char res[1024];
            sched_result r;
            core_error e;
            sched_run_path(s->opt->results_dir, plan->study, run->id, ".result", res, sizeof res);
            if (sched_result_read(res, &r, &e) == CORE_OK) {
                rc = merge_result(s, i, &r, res, err);
                snprintf(status, sizeof status, "%s", r.status);
                sched_result_free(&r);
                if (rc)
                    return rc;
                s->sum->merged++;
            } else {
                if ((rc = io_store_run_mark(s->st, run->id, "interrupted",
                                            "CORE_EINTR: the scheduler stopped while the run was "
                                            "running",
                                            err)))
                    return rc;
                snprintf(status, sizeof status, "interrupted");
            }
        }
        int go;
        if (strcmp(status, "done") == 0) {
            int stale =
                strcmp(version, SUFFSIM_VERSION) != 0 || strcmp(commit, SUFFSIM_GIT_COMMIT) != 0;
            s->sum->stale += (size_t)stale;
            go = stale && s->opt->rerun_stale;
        } else if (strcmp(status, "failed") == 0 || strcmp(status, "invalid") == 0) {
            go = s->opt->retry_failed;
        } else {
            go = 1; /* pending, interrupted */
        }
        s->tried[i] = strcmp(status, "pending") != 0;
        if (go)
            queue[(*nqueue)++] = i;
        else
            s->sum->skipped++;
    }
    return CORE_OK;
}

int sched_plan_record(io_store *st, const sched_plan *plan, core_error *err)
{
    int rc = io_store_begin(st, err);
    if (rc)
        return rc;
    rc = io_store_study_put(st, plan->study, plan->job_path ? plan->job_path : "",
                            plan->job_text ? plan->job_text : "", plan->job_hash, err);
    /* the runs the job no longer has (an earlier version's) keep no idx */
    if (!rc)
        rc = io_store_study_unindex(st, plan->study, err);
    for (size_t i = 0; !rc && i < plan->n; i++) {
        const plan_run *r = &plan->runs[i];
        io_store_run run = {r->id,   plan->study,        r->type->name, r->cell,
                            r->json, (long long)r->seed, (long)i};
        rc = io_store_run_put(st, &run, err);
    }
    if (rc) {
        io_store_rollback(st);
        return rc;
    }
    return io_store_commit(st, err);
}

int sched_db_lock(const char *db_path, const char *study, const char *advice, int *fd,
                  core_error *err)
{
    char path[1100];
    snprintf(path, sizeof path, "%s.lock", db_path);
    *fd = open(path, O_RDWR | O_CREAT | O_CLOEXEC, 0644);
    if (*fd < 0)
        return core_error_set(err, CORE_EIO, "cannot open %s: %s", path, strerror(errno));
    if (flock(*fd, LOCK_EX | LOCK_NB) != 0) {
        /* The holder wrote who it is into the lock file. */
        char who[160];
        ssize_t n = pread(*fd, who, sizeof who - 1, 0);
        who[n > 0 ? n : 0] = '\0';
        who[strcspn(who, "\n")] = '\0';
        close(*fd);
        *fd = -1;
        return core_error_set(
            err, CORE_EEXIST, "another `suffsim run` is using %s (lock %s held%s%s); %s", db_path,
            path, who[0] ? " by " : "", who, advice ? advice : "wait for it or use another --db");
    }
    char who[400], host[64] = "";
    gethostname(host, sizeof host - 1);
    int len = snprintf(who, sizeof who, "process %ld on %s\n", (long)getpid(), host);
    if (study && len < (int)sizeof who)
        len += snprintf(who + len, sizeof who - (size_t)len, "study %s\n", study);
    if (len >= (int)sizeof who)
        len = (int)sizeof who - 1;
    if (ftruncate(*fd, 0) != 0 || pwrite(*fd, who, (size_t)len, 0) != len)
        core_log(CORE_LOG_WARN, "cannot write %s: %s", path, strerror(errno));
    return CORE_OK;
}

typedef struct loop_ctx {
    sched_state *s;
    slot *slots;
    int nslots;
    int running;
    int signalled;
    int rc;
    core_error *err;
} loop_ctx;

static slot *slot_of(loop_ctx *c, size_t run)
{
    for (int k = 0; k < c->nslots; k++)
        if (c->slots[k].active && c->slots[k].run == run)
            return &c->slots[k];
    return NULL;
}

static void on_event(void *vctx, char kind, size_t run, const char *arg)
{
    loop_ctx *c = vctx;
    slot *sl = slot_of(c, run);
    if (!sl)
        return;
    if (kind == 'S') {
        sl->pid = (pid_t)strtol(arg, NULL, 10);
        if (c->signalled && sl->pid > 0)
            kill(sl->pid, c->signalled > 1 ? SIGKILL : SIGTERM);
    } else if (kind == 'P') {
        /* "<fraction> [<particle-steps> <simulated time> [<phase>]]" (sink.c) */
        char *end;
        double f = strtod(arg, &end);
        if (f > sl->fraction) /* never backwards (a resumed run starts again from 0) */
            sl->fraction = f;
        double ps = strtod(end, &end);
        if (end != arg && *end) {
            sl->ps = ps;
            sl->sim_time = strtod(end, &end);
            while (*end == ' ')
                end++;
            snprintf(sl->phase, sizeof sl->phase, "%s", strcmp(end, "-") ? end : "");
        }
    } else if (kind == 'X') {
        sched_state *s = c->s;
        size_t done0 = s->sum->done;
        int r2 = reap(c->s, sl, (int)strtol(arg, NULL, 10), c->err);
        if (sl->ps >= 0) {
            s->fin_ps += sl->ps;
            s->fin_busy += core_time_wall() - sl->t0;
            s->nfin_ps++;
            if (s->sum->done > done0) {
                s->done_ps += sl->ps;
                s->ndone_ps++;
            }
        }
        if (r2 && !c->rc)
            c->rc = r2;
        sl->active = 0;
        c->running--;
    }
}

/* The main loop: keep `nslots` workers busy until the queue is empty. */
static int loop(sched_state *s, const size_t *queue, size_t nqueue, int nslots, core_error *err)
{
    slot slots[256];
    memset(slots, 0, sizeof slots);
    loop_ctx c = {s, slots, nslots, 0, 0, CORE_OK, err};
    size_t next = 0;
    while (next < nqueue || c.running > 0) {
        if (g_stop_requests && !s->sum->stopped) {
            s->sum->stopped = 1;
            c.signalled = 1;
            for (int k = 0; k < nslots; k++)
                if (slots[k].active && slots[k].pid > 0)
                    kill(slots[k].pid, SIGTERM);
        }
        if (g_stop_requests > 1 && c.signalled == 1) {
            c.signalled = 2;
            for (int k = 0; k < nslots; k++)
                if (slots[k].active && slots[k].pid > 0)
                    kill(slots[k].pid, SIGKILL);
        }
        while (!s->sum->stopped && !c.rc && next < nqueue && c.running < nslots) {
            int k = 0;
            while (slots[k].active)
                k++;
            if ((c.rc = launch(s, &slots[k], queue[next], err)))
                break;
            next++;
            c.running++;
            report(s, slots, nslots, 0);
        }
        if ((c.rc || s->sum->stopped) && c.running == 0)
            break;
        struct pollfd pfd = {s->fs.ev_fd, POLLIN, 0};
        int pr = poll(&pfd, 1, 200);
        if (pr < 0 && errno != EINTR) {
            c.rc = core_error_set(err, CORE_EIO, "poll: %s", strerror(errno));
            break;
        }
        int eof = pr > 0 ? sched_fs_read(&s->fs, on_event, &c) : 0;
        int fs_status;
        if (eof || waitpid(s->fs.pid, &fs_status, WNOHANG) == s->fs.pid) {
            /* The fork server is gone (killed from outside): its workers died
             * with it.  Record them and stop. */
            sched_fs_read(&s->fs, on_event, &c);
            for (int k = 0; k < nslots; k++)
                if (slots[k].active) {
                    int r2 = reap(s, &slots[k], SIGKILL, err);
                    if (r2 && !c.rc)
                        c.rc = r2;
                    slots[k].active = 0;
                    c.running--;
                }
            s->fs.pid = 0;
            if (!c.rc)
                c.rc = core_error_set(err, CORE_EINTR, "the worker fork server was killed");
            break;
        }
        report(s, slots, nslots, 0);
    }
    return c.rc;
}

int sched_run(const sched_plan *plan, const sched_options *opt, sched_summary *sum, core_error *err)
{
    int lock_fd = -1, rc;
    size_t *queue = NULL;
    memset(sum, 0, sizeof *sum);
    sched_state s;
    memset(&s, 0, sizeof s);
    s.plan = plan;
    s.opt = opt;
    s.sum = sum;
    s.t0 = core_time_wall();
    if (gethostname(s.host, sizeof s.host) != 0)
        snprintf(s.host, sizeof s.host, "unknown");
    if ((rc = sched_mkdirs(opt->db_path, 1, err)) || (rc = sched_mkdirs(opt->results_dir, 0, err)))
        return rc;
    char study_dir[1024];
    snprintf(study_dir, sizeof study_dir, "%s/%s", opt->results_dir, plan->study);
    if ((rc = sched_mkdirs(study_dir, 0, err)))
        return rc;
    if ((rc = sched_db_lock(opt->db_path, plan->study, NULL, &lock_fd, err)))
        return rc;
    if ((rc = io_store_open(opt->db_path, 0, &s.st, err)))
        goto out_unlock;
    if ((rc = sched_plan_record(s.st, plan, err)))
        goto out_close;
    sum->total = opt->only ? opt->nonly : plan->n;
    queue = core_malloc((plan->n + 1) * sizeof *queue);
    s.tried = core_calloc(plan->n + 1, 1);
    if (!queue || !s.tried) {
        rc = core_error_set(err, CORE_ENOMEM, "out of memory");
        goto out_close;
    }
    size_t nqueue;
    if ((rc = triage(&s, queue, &nqueue, err)))
        goto out_close;
    s.prog.total = sum->total;
    s.prog.skipped = sum->skipped;
    s.prog.queued = nqueue;

    int nslots = opt->jobs > 0 ? opt->jobs : ncores();
    if (nslots > 256)
        nslots = 256;
    s.nslots = nslots;
    s.prog.fraction = -1.0;
    struct sigaction sa, old_int, old_term;
    memset(&sa, 0, sizeof sa);
    sa.sa_handler = on_stop_signal; /* no SA_RESTART: poll() returns at once */
    g_stop_requests = 0;
    sigaction(SIGINT, &sa, &old_int);
    sigaction(SIGTERM, &sa, &old_term);
    if (nqueue > 0 && (rc = sched_fs_start(&s.fs, lock_fd, worker_main, &s, err))) {
        sigaction(SIGINT, &old_int, NULL);
        sigaction(SIGTERM, &old_term, NULL);
        goto out_close;
    }
    rc = nqueue > 0 ? loop(&s, queue, nqueue, nslots, err) : CORE_OK;
    if (nqueue > 0)
        sched_fs_stop(&s.fs);
    sigaction(SIGINT, &old_int, NULL);
    sigaction(SIGTERM, &old_term, NULL);
    report(&s, NULL, 0, 1);
    if (!rc && sum->stopped)
        rc = core_error_set(err, CORE_EINTR, "stopped on request: %zu run(s) interrupted",
                            sum->interrupted);
out_close:
    core_free(queue);
    core_free(s.tried);
    io_store_close(s.st);
out_unlock:
    if (lock_fd >= 0)
        close(lock_fd);
    return rc;
}
