/*
 * cmd_replay.c - `suffsim replay FILE.tar.gz [--runs N|all] [--into DIR]`:
 * check a study archive's manifest, re-run its runs from their stored
 * parameters and compare every metric with the archived value.
 */
#include "cli.h"
#include "io.h"
#include "sched.h"

#include <limits.h>
#include <stdlib.h>
#include <string.h>

static void help(FILE *out)
{
    fprintf(out, "usage: suffsim replay FILE.tar.gz [--runs N|all] [--into DIR] [--seed S] [-j N]\n"
                 "                      [--differences]\n\n"
                 "Extract a study archive into a fresh directory (refusing absolute paths, '..'\n"
                 "and links), check every member against the manifest's SHA-256, re-run the\n"
                 "study's done runs (all, or a random sample of N drawn with seed S) and print,\n"
                 "per metric (only those not bit-for-bit equal with --differences), the run, the\n"
                 "metric, the old value, the new value, the difference and the verdict.\n\n"
                 "  --into DIR   where to extract and re-run (default ./suffsim-replay-XXXXXX)\n\n"
                 "Exit status: 0 when every metric matches (bit for bit, or within the relative\n"
                 "tolerance the metric declares), 1 otherwise, 2 for a bad or unsafe archive.\n");
}

typedef struct rctx {
    int only_differences;
} rctx;

static const char *kVerdict[4] = {"equal", "within-tol", "DIFFERENT", "MISSING"};

static void on_metric(const sched_replay_metric *m, void *vctx)
{
    rctx *c = vctx;
    if (c->only_differences && m->verdict == SCHED_REPLAY_EQUAL)
        return;
    printf("%s\t%s\t", m->run_id, m->name);
    if (m->has_old)
        printf("%.17g\t", m->old_value);
    else
        printf("-\t");
    if (m->has_new)
        printf("%.17g\t", m->new_value);
    else
        printf("-\t");
    if (m->has_old && m->has_new)
        printf("%.3g\t", m->new_value - m->old_value);
    else
        printf("-\t");
    printf("%s\n", kVerdict[m->verdict]);
}

static int run(int argc, char **argv)
{
    sched_replay_options opt = SCHED_REPLAY_OPTIONS_INIT;
    rctx c = {0};
    for (int i = 1; i < argc; i++) {
        const char *a = argv[i];
        if (strcmp(a, "--runs") == 0 && i + 1 < argc) {
            const char *v = argv[++i];
            char *end;
            if (strcmp(v, "all") == 0) {
                opt.runs = -1;
            } else {
                opt.runs = strtol(v, &end, 10);
                if (*end || opt.runs < 0)
                    return cli_usage_error("replay", "--runs: a count or 'all', not '%s'", v);
            }
        } else if (strcmp(a, "--into") == 0 && i + 1 < argc) {
            opt.into = argv[++i];
        } else if (strcmp(a, "--seed") == 0 && i + 1 < argc) {
            const char *v = argv[++i];
            char *end;
            opt.sample_seed = strtoull(v, &end, 10);
            if (end == v || *end || v[0] == '-')
                return cli_usage_error("replay", "--seed: a non-negative integer, not '%s'", v);
        } else if (strcmp(a, "-j") == 0 && i + 1 < argc) {
            const char *v = argv[++i];
            char *end;
            long n = strtol(v, &end, 10);
            if (end == v || *end || n < INT_MIN || n > INT_MAX)
                return cli_usage_error("replay", "-j: a number of workers, not '%s'", v);
            opt.jobs = (int)n; /* 0 (or less): every core */
        } else if (strcmp(a, "--differences") == 0) {
            c.only_differences = 1;
        } else if (a[0] == '-' && a[1]) {
            return cli_usage_error("replay", "unknown option '%s' (or its value is missing)", a);
        } else if (opt.archive) {
            return cli_usage_error("replay", "one archive at a time");
        } else {
            opt.archive = a;
        }
    }
    if (!opt.archive)
        return cli_usage_error("replay", "no archive given");
    core_error err;
    core_error_clear(&err);
    sched_replay_summary sum;
    printf("run\tmetric\told\tnew\tdifference\tverdict\n");
    int rc = sched_replay(&opt, on_metric, &c, &sum, &err);
    if (rc) {
        cli_print_error(&err);
        return rc == CORE_EINVAL || rc == CORE_EEXIST ? CLI_EXIT_USAGE : CLI_EXIT_FAIL;
    }
    fprintf(stderr,
            "replay of study %s in %s: %zu run(s), %zu metric(s): %zu bit-for-bit equal, %zu "
            "within tolerance, %zu different, %zu missing\n",
            sum.study, sum.dir, sum.runs, sum.metrics, sum.count[0], sum.count[1], sum.count[2],
            sum.count[3]);
    return sum.count[2] || sum.count[3] ? CLI_EXIT_FAIL : CLI_EXIT_OK;
}

const cli_command cli_cmd_replay = {"replay", "re-run a study archive and compare every metric",
                                    run, help};
