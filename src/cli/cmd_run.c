/*
 * cmd_run.c - `suffsim run JOB`: expand a job's sweep into runs and run them
 * (src/sched) on local workers or, with --backend slurm, as a Slurm job
 * array (src/sched/slurm.c), or list them with --dry-run.
 */
#include "cli.h"
#include "io.h"
#include "sched.h"

#include <stdlib.h>
#include <string.h>
#include <sys/ioctl.h>
#include <unistd.h>

static void help(FILE *out)
{
    fprintf(
        out,
        "usage: suffsim run JOB [-j N] [--db PATH] [--results DIR] [--retry-failed]\n"
        "                   [--rerun-stale] [--progress auto|live|plain|off] [--json]\n"
        "                   [--progress-every S] [--checkpoint-every S]\n"
        "       suffsim run JOB --backend slurm [--partition P] [--time T]\n"
        "                   [--max-parallel K] [--no-collect-job] [--db PATH] [--results DIR]\n"
        "                   [--retry-failed] [--rerun-stale] [--json]\n"
        "       suffsim run JOB --dry-run [--json]\n\n"
        "Run every run of the study JOB describes (its sweep: docs/run-engine.md), each in\n"
        "its own worker process, and record them in the results database.  Runs already\n"
        "done are skipped; interrupted ones are run again; failed ones only with\n"
        "--retry-failed; runs done by another suffsim version or commit only with\n"
        "--rerun-stale.  Ctrl-C stops cleanly (running runs are recorded interrupted).\n"
        "The job is checked first as `suffsim validate` checks it (exit 2, nothing run);\n"
        "a run whose input its job type still rejects is recorded invalid, not failed:\n"
        "fix the job file (--retry-failed cannot help; `suffsim forget` removes it).\n\n"
        "  -j N             worker processes (default: all cores)\n"
        "  --db PATH        results database (default results/suffsim.db)\n"
        "  --results DIR    run files: DIR/<study>/<run-id>.{h5,xdmf,log,result}\n"
        "                   (default results)\n"
        "  --dry-run        list the runs (id and parameters) without running anything\n"
        "  --json           with --dry-run: a JSON array of {\"id\", \"parameters\"};\n"
        "                   otherwise the summary as one JSON object\n"
        "  --progress MODE  live line (terminal), plain periodic lines, or off\n"
        "                   (default auto: live on a terminal, plain otherwise), on\n"
        "                   stderr: runs finished, the work done by particle-steps (a\n"
        "                   fraction that never goes back), elapsed, ETA; per running\n"
        "                   run its fraction, phase (insert, pour, settle, compact,\n"
        "                   unload; an SFT's \"step k of n: \" before it), simulated time\n"
        "                   and particle-steps (the live line: the longest-running run)\n"
        "  --progress-every S  plain: a block of lines every S seconds (default 10; 0:\n"
        "                   about every 0.2 s), and one at the end\n"
        "  --checkpoint-every S  a DEM run (pa, sft) writes a checkpoint every S seconds\n"
        "                   of wall time (default 600; 0: only when it is stopped); a run\n"
        "                   that was killed or stopped goes on from its last checkpoint the\n"
        "                   next time, to the same bits (docs/run-engine.md)\n\n"
        "  --backend local|slurm  where runs run (default local).  slurm: one sbatch job\n"
        "                   array of the runs that are not done (one task per run, each\n"
        "                   `suffsim run-task`), and a dependent job running `suffsim\n"
        "                   collect`; --results must be on a file system the nodes share\n"
        "                   (docs/CLUSTER.md)\n"
        "  --partition P    slurm: the partition (default: the cluster's)\n"
        "  --time T         slurm: each task's time limit, sbatch syntax (e.g. 2:00:00); a\n"
        "                   task stopped by it is recorded interrupted and submitted again\n"
        "  --max-parallel K slurm: at most K tasks at once (the array's %%K)\n"
        "  --no-collect-job slurm: no dependent collect job (run `suffsim collect` yourself)\n\n"
        "Exit status: 0 every run done (slurm: submitted, or nothing to submit), 1 a run\n"
        "failed or was interrupted (slurm: sbatch refused), 2 bad input, 3 the database is\n"
        "busy: another suffsim run holds its lock (nothing was run; try again later).\n");
}

typedef struct progress_ctx {
    int live;
    double interval; /* plain: seconds between lines (--progress-every) */
    double last;
    int printed_live;
} progress_ctx;

static void fmt_time(double s, char *buf, size_t n)
{
    if (s < 0)
        snprintf(buf, n, "?");
    else if (s < 100)
        snprintf(buf, n, "%.1f s", s);
    else if (s < 6000)
        snprintf(buf, n, "%d min %02d s", (int)(s / 60), (int)s % 60);
    else
        snprintf(buf, n, "%.1f h", s / 3600);
}

/* A count of particle-steps, 4.2 M */
static void fmt_count(double x, char *buf, size_t n)
{
    const char *unit[] = {"", " k", " M", " G", " T", " P"};
    int u = 0;
    while (x >= 999.95 && u < 5) {
        x /= 1000.0;
        u++;
    }
    snprintf(buf, n, u ? "%.1f%s" : "%.0f%s", x, unit[u]);
}

/* One running run: "0123abcd 41.0 %, step 2 of 3: settle, t = 0.84 s, 2.3 M
 * particle-steps, 11.8 s" (what it reports of it); brief: up to t. */
static void fmt_run(const sched_run_progress *r, int brief, char *buf, size_t n)
{
    char el[32], cnt[32];
    size_t at = (size_t)snprintf(buf, n, "%.8s", r->id);
    if (r->fraction >= 0 && at < n)
        at += (size_t)snprintf(buf + at, n - at, " %.1f %%", 100 * r->fraction);
    if (r->phase && r->phase[0] && at < n)
        at += (size_t)snprintf(buf + at, n - at, "%s %s", r->fraction >= 0 ? "," : "", r->phase);
    if (r->sim_time >= 0 && at < n)
        at += (size_t)snprintf(buf + at, n - at, ", t = %.3g s", r->sim_time);
    if (brief)
        return;
    if (r->particle_steps >= 0 && at < n) {
        fmt_count(r->particle_steps, cnt, sizeof cnt);
        at += (size_t)snprintf(buf + at, n - at, ", %s particle-steps", cnt);
    }
    fmt_time(r->elapsed_s, el, sizeof el);
    if (at < n)
        snprintf(buf + at, n - at, "%s%s", at > 8 ? ", " : " ", el);
}

static void on_progress(const sched_progress *p, void *vctx)
{
    progress_ctx *c = vctx;
    char el[32], eta[32], work[96] = "", run[320];
    if (!c->live && !p->final && p->elapsed_s - c->last < c->interval)
        return;
    c->last = p->elapsed_s;
    fmt_time(p->elapsed_s, el, sizeof el);
    fmt_time(p->eta_s, eta, sizeof eta);
    if (p->fraction >= 0) {
        char cnt[32];
        fmt_count(p->particle_steps, cnt, sizeof cnt);
        snprintf(work, sizeof work, "%.1f %% (%s particle-steps), ", 100 * p->fraction, cnt);
    }
    if (c->live) {
        char line[512], bad[64] = "";
        if (p->failed || p->interrupted)
            snprintf(bad, sizeof bad, ", failed %zu, interrupted %zu", p->failed, p->interrupted);
        int at = snprintf(line, sizeof line, "[%zu/%zu] done %zu, running %zu%s | %s%s, ETA %s",
                          p->finished, p->queued, p->done, p->running, bad, work, el, eta);
        if (p->nruns && p->runs[0].elapsed_s > 2.0 && at > 0 && at < (int)sizeof line) {
            fmt_run(&p->runs[0], 1, run, sizeof run);
            snprintf(line + at, sizeof line - (size_t)at, " | %s", run);
        }
        /* one terminal line: a wrapped one would not be redrawn in place */
        struct winsize ws;
        size_t cols = ioctl(2, TIOCGWINSZ, &ws) == 0 && ws.ws_col > 20 ? ws.ws_col : 100;
        if (strlen(line) > cols - 1)
            line[cols - 1] = '\0';
        fprintf(stderr, "\r\033[K%s", line);
        if (p->final)
            fputc('\n', stderr);
        c->printed_live = 1;
    } else {
        fprintf(stderr,
                "suffsim run: %zu/%zu finished (done %zu, failed %zu, interrupted %zu), "
                "%zu running, %s%s elapsed, ETA %s\n",
                p->finished, p->queued, p->done, p->failed, p->interrupted, p->running, work, el,
                eta);
        for (size_t k = 0; k < p->nruns; k++) {
            fmt_run(&p->runs[k], 0, run, sizeof run);
            fprintf(stderr, "suffsim run:   run %s\n", run);
        }
    }
    fflush(stderr);
}

static void dry_run(const sched_plan *plan, int json)
{
    size_t n = sched_plan_count(plan);
    if (json) {
        fputs("[", stdout);
        for (size_t i = 0; i < n; i++) {
            core_buf b;
            core_buf_init(&b);
            io_json j;
            io_json_init(&j, &b, 0);
            io_json_string(&j, sched_plan_run_id(plan, i));
            printf("%s\n  {\"id\": %s, \"parameters\": %s}", i ? "," : "", b.data,
                   sched_plan_run_json(plan, i));
            core_buf_free(&b);
        }
        fputs(n ? "\n]\n" : "]\n", stdout);
        return;
    }
    printf("study %s: %zu run(s)\n", sched_plan_study(plan), n);
    for (size_t i = 0; i < n; i++)
        printf("%s  %s\n", sched_plan_run_id(plan, i), sched_plan_run_json(plan, i));
}

static void print_summary(const sched_plan *plan, const sched_summary *s, double wall, int json)
{
    if (json) {
        printf(
            "{\"study\": \"%s\", \"runs\": %zu, \"skipped\": %zu, \"done\": %zu, \"failed\": %zu, "
            "\"invalid\": %zu, \"interrupted\": %zu, \"merged\": %zu, \"stale\": %zu, "
            "\"stopped\": %s, \"wall_s\": %.3f}\n",
            sched_plan_study(plan), s->total, s->skipped, s->done, s->failed - s->invalid,
            s->invalid, s->interrupted, s->merged, s->stale, s->stopped ? "true" : "false", wall);
        return;
    }
    printf("study %s: %zu run(s): %zu already done, %zu done now, %zu failed, ",
           sched_plan_study(plan), s->total, s->skipped, s->done, s->failed - s->invalid);
    if (s->invalid)
        printf("%zu invalid, ", s->invalid);
    printf("%zu interrupted", s->interrupted);
    if (s->merged)
        printf(", %zu merged from an earlier session", s->merged);
    if (s->stale)
        printf(", %zu by another suffsim version (--rerun-stale)", s->stale);
    printf(" (%.1f s)\n", wall);
}

static int submit_slurm(const sched_plan *plan, sched_slurm_options *so, int json)
{
    sched_slurm_summary sum;
    core_error err;
    core_error_clear(&err);
    int rc = sched_slurm_submit(plan, so, &sum, &err);
    if (rc) {
        cli_print_error(&err);
        return rc == CORE_EEXIST   ? CLI_EXIT_BUSY
               : rc == CORE_EINVAL ? CLI_EXIT_FAIL
                                   : cli_exit_code(rc);
    }
    const sched_collect_summary *c = &sum.collected;
    if (json) {
        core_buf b;
        core_buf_init(&b);
        io_json j;
        io_json_init(&j, &b, 0);
        io_json_begin_object(&j);
        io_json_put_string(&j, "study", sched_plan_study(plan));
        io_json_put_string(&j, "backend", "slurm");
        const char *keys[7] = {"runs",      "done",  "skipped",  "active",
                               "submitted", "stale", "collected"};
        size_t vals[7] = {sum.total,     sum.done,  sum.skipped, sum.active,
                          sum.submitted, sum.stale, c->merged};
        for (int k = 0; k < 7; k++) {
            io_json_put_int(&j, keys[k], (long long)vals[k]);
        }
        io_json_put_string(&j, "array_id", sum.array_id);
        io_json_put_string(&j, "collect_id", sum.collect_id);
        io_json_put_string(&j, "dir", sum.dir);
        io_json_end_object(&j);
        printf("%s\n", b.data ? b.data : "{}");
        core_buf_free(&b);
        return CLI_EXIT_OK;
    }
    if (c->merged || c->lost)
        printf("collected first: %zu result file(s) merged (%zu done, %zu failed, %zu "
               "interrupted), %zu task(s) ended without a result (interrupted)\n",
               c->merged, c->done, c->failed, c->interrupted - c->lost, c->lost);
    if (c->unknown)
        fprintf(stderr, "suffsim run: %zu run(s) left as running: %s\n", c->unknown,
                c->squeue_error);
    printf("study %s: %zu run(s): %zu done, %zu still queued or running in Slurm, %zu failed "
           "or stale left out, %zu submitted",
           sched_plan_study(plan), sum.total, sum.done, sum.active, sum.skipped, sum.submitted);
    if (sum.submitted)
        printf(" as array job %s%s%s\n  scripts, runs file and Slurm logs: %s\n", sum.array_id,
               sum.collect_id[0] ? ", collected by job " : "", sum.collect_id, sum.dir);
    else
        printf(" (nothing to submit)\n");
    if (sum.skipped)
        fprintf(stderr, "suffsim run: failed runs are submitted with --retry-failed, stale ones "
                        "with --rerun-stale\n");
    return CLI_EXIT_OK;
}

static int run(int argc, char **argv)
{
    const char *job = NULL, *mode = "auto", *backend = "local", *slurm_only = NULL,
               *local_only = NULL;
    int dry = 0, json = 0;
    double every = 10.0;
    sched_options opt = SCHED_OPTIONS_INIT;
    sched_slurm_options so = SCHED_SLURM_OPTIONS_INIT;
    for (int i = 1; i < argc; i++) {
        const char *a = argv[i];
        if (strcmp(a, "--backend") == 0 && i + 1 < argc) {
            backend = argv[++i];
            if (strcmp(backend, "local") != 0 && strcmp(backend, "slurm") != 0)
                return cli_usage_error("run", "--backend: local or slurm, not '%s'", backend);
        } else if (strcmp(a, "--partition") == 0 && i + 1 < argc) {
            so.partition = argv[++i];
            slurm_only = a;
            if (!*so.partition)
                return cli_usage_error("run", "--partition: empty partition name");
        } else if (strcmp(a, "--time") == 0 && i + 1 < argc) {
            so.time_limit = argv[++i];
            slurm_only = a;
            int word =
                strcmp(so.time_limit, "UNLIMITED") == 0 || strcmp(so.time_limit, "INFINITE") == 0;
            if (!word &&
                (!*so.time_limit || strspn(so.time_limit, "0123456789:-") != strlen(so.time_limit)))
                return cli_usage_error("run",
                                       "--time: a Slurm time limit (MM, HH:MM:SS, D-HH:MM ...), "
                                       "not '%s'",
                                       so.time_limit);
        } else if (strcmp(a, "--max-parallel") == 0 && i + 1 < argc) {
            const char *v = argv[++i];
            char *end;
            long n = strtol(v, &end, 10);
            slurm_only = a;
            if (!*v || *end || n < 1 || n > 1000000)
                return cli_usage_error("run",
                                       "--max-parallel: expected a positive count, found "
                                       "'%s'",
                                       v);
            so.max_parallel = (int)n;
        } else if (strcmp(a, "--no-collect-job") == 0) {
            so.collect_job = 0;
            slurm_only = a;
        } else if (strcmp(a, "--dry-run") == 0) {
            dry = 1;
        } else if (strcmp(a, "--json") == 0) {
            json = 1;
        } else if (strcmp(a, "--retry-failed") == 0) {
            opt.retry_failed = 1;
        } else if (strcmp(a, "--rerun-stale") == 0) {
            opt.rerun_stale = 1;
        } else if (((strcmp(a, "-j") == 0 || strcmp(a, "--jobs") == 0) && i + 1 < argc) ||
                   (strncmp(a, "-j", 2) == 0 && a[2])) {
            const char *v = a[2] && a[1] == 'j' ? a + 2 : argv[++i];
            local_only = "-j";
            char *end;
            long n = strtol(v, &end, 10);
            if (*end || n < 1 || n > 256)
                return cli_usage_error("run", "-j: expected 1..256 workers, found '%s'", v);
            opt.jobs = (int)n;
        } else if (strcmp(a, "--db") == 0 && i + 1 < argc) {
            opt.db_path = argv[++i];
        } else if (strcmp(a, "--results") == 0 && i + 1 < argc) {
            opt.results_dir = argv[++i];
        } else if (strcmp(a, "--checkpoint-every") == 0 && i + 1 < argc) {
            const char *v = argv[++i];
            char *end;
            double sec = strtod(v, &end);
            if (!*v || *end || !(sec >= 0) || sec > 1e9)
                return cli_usage_error("run",
                                       "--checkpoint-every: expected seconds >= 0, found '%s'", v);
            /* the workers (and Slurm tasks, which inherit the environment) read it */
            setenv("SUFFSIM_CHECKPOINT_EVERY", v, 1);
        } else if (strcmp(a, "--progress-every") == 0 && i + 1 < argc) {
            const char *v = argv[++i];
            char *end;
            every = strtod(v, &end);
            if (!*v || *end || !(every >= 0) || every > 1e9)
                return cli_usage_error("run", "--progress-every: expected seconds >= 0, found '%s'",
                                       v);
        } else if (strcmp(a, "--progress") == 0 && i + 1 < argc) {
            mode = argv[++i];
            if (strcmp(mode, "auto") != 0 && strcmp(mode, "live") != 0 &&
                strcmp(mode, "plain") != 0 && strcmp(mode, "off") != 0)
                return cli_usage_error("run", "--progress: auto, live, plain or off, not '%s'",
                                       mode);
        } else if (a[0] == '-' && a[1]) {
            return cli_usage_error("run", "unknown option '%s' (or its value is missing)", a);
        } else if (job) {
            return cli_usage_error("run", "one JOB at a time (found '%s' and '%s')", job, a);
        } else {
            job = a;
        }
    }
    if (!job)
        return cli_usage_error("run", "no JOB given");
    int slurm = strcmp(backend, "slurm") == 0;
    if (slurm_only && !slurm)
        return cli_usage_error("run", "%s needs --backend slurm", slurm_only);
    if (slurm && local_only)
        return cli_usage_error("run",
                               "%s is for --backend local (--max-parallel limits the Slurm "
                               "tasks running at once)",
                               local_only);
    core_errlist errs;
    core_errlist_init(&errs);
    sched_plan *plan = NULL;
    int rc = sched_plan_load(job, &plan, &errs);
    if (rc) {
        cli_print_errors(&errs);
        core_errlist_free(&errs);
        return cli_exit_code(rc == CORE_EIO ? CORE_EINVAL : rc);
    }
    core_errlist_free(&errs);
    if (dry) {
        dry_run(plan, json);
        sched_plan_free(plan);
        return CLI_EXIT_OK;
    }
    if (slurm) {
        so.db_path = opt.db_path;
        so.results_dir = opt.results_dir;
        so.retry_failed = opt.retry_failed;
        so.rerun_stale = opt.rerun_stale;
        rc = submit_slurm(plan, &so, json);
        sched_plan_free(plan);
        return rc;
    }
    progress_ctx pc = {0, every, -1e9, 0};
    if (strcmp(mode, "off") != 0) {
        pc.live = strcmp(mode, "live") == 0 || (strcmp(mode, "auto") == 0 && isatty(2));
        opt.progress = on_progress;
        opt.progress_ctx = &pc;
    }
    sched_summary sum;
    core_error err;
    core_error_clear(&err);
    double t0 = core_time_wall();
    rc = sched_run(plan, &opt, &sum, &err);
    if (rc && rc != CORE_EINTR) {
        cli_print_error(&err);
        sched_plan_free(plan);
        return rc == CORE_EEXIST ? CLI_EXIT_BUSY : cli_exit_code(rc);
    }
    print_summary(plan, &sum, core_time_wall() - t0, json);
    if (sum.invalid)
        fprintf(stderr,
                "suffsim run: %zu run(s) invalid (their input was rejected): `suffsim status %s` "
                "shows why; fix the job file, which gives new runs (--retry-failed cannot help; "
                "`suffsim forget %s --failed` removes these)\n",
                sum.invalid, sched_plan_study(plan), sched_plan_study(plan));
    if (sum.failed > sum.invalid)
        fprintf(stderr,
                "suffsim run: %zu run(s) failed: `suffsim status %s` shows why; "
                "--retry-failed runs them again\n",
                sum.failed - sum.invalid, sched_plan_study(plan));
    if (sum.interrupted && rc != CORE_EINTR)
        fprintf(stderr,
                "suffsim run: %zu run(s) interrupted: run the same command again to continue\n",
                sum.interrupted);
    if (sum.first_error[0] && (sum.failed || rc != CORE_EINTR))
        fprintf(stderr, "suffsim run: the first of them: %s\n", sum.first_error);
    if (rc == CORE_EINTR)
        fprintf(stderr, "suffsim run: stopped; run the same command again to continue\n");
    sched_plan_free(plan);
    return rc || sum.failed || sum.interrupted ? CLI_EXIT_FAIL : CLI_EXIT_OK;
}

const cli_command cli_cmd_run = {
    "run", "run a study: every run of a job's sweep, in parallel, recorded", run, help};
