/*
 * cmd_collect.c - `suffsim collect STUDY`: merge the result files a study's
 * Slurm tasks left into the results database (src/sched/collect.c).  Run by
 * the job `suffsim run --backend slurm` submits after the array, and by
 * hand at any time: it is idempotent.
 */
#include "cli.h"
#include "sched.h"

#include <stdlib.h>
#include <string.h>

static void help(FILE *out)
{
    fprintf(out,
            "usage: suffsim collect STUDY [--db PATH] [--results DIR] [--array-done ID]\n"
            "                     [--wait S] [--json]\n\n"
            "Merge the result files of STUDY's submitted runs (`suffsim run JOB --backend\n"
            "slurm`) into the database.  A run whose Slurm task ended without a result file\n"
            "(time limit, scancel, node failure) is recorded interrupted, and the next\n"
            "submission runs it again; a run whose task is still queued or running is left\n"
            "as it is.  Running it twice merges nothing twice.\n\n"
            "  --db PATH       results database (default results/suffsim.db)\n"
            "  --results DIR   run files (default results)\n"
            "  --array-done ID the array job ID has ended (the dependent collect job says so;\n"
            "                  squeue is not asked about its tasks)\n"
            "  --wait S        wait up to S seconds for the database's lock (default 300)\n"
            "  --json          the counts as one JSON object\n\n"
            "Exit status: 0 collected, 1 a merge failed, 2 bad input, 3 the database is locked by\n"
            "another suffsim run (after --wait).\n");
}

static int run(int argc, char **argv)
{
    const char *db = "results/suffsim.db", *results = "results", *study = NULL, *done = NULL;
    double wait_s = 300;
    int json = 0;
    for (int i = 1; i < argc; i++) {
        const char *a = argv[i];
        if (strcmp(a, "--db") == 0 && i + 1 < argc) {
            db = argv[++i];
        } else if (strcmp(a, "--results") == 0 && i + 1 < argc) {
            results = argv[++i];
        } else if (strcmp(a, "--array-done") == 0 && i + 1 < argc) {
            done = argv[++i];
            if (!*done || strspn(done, "0123456789") != strlen(done))
                return cli_usage_error("collect", "--array-done: a Slurm job id, not '%s'", done);
        } else if (strcmp(a, "--wait") == 0 && i + 1 < argc) {
            const char *v = argv[++i];
            char *end;
            wait_s = strtod(v, &end);
            if (!*v || *end || !(wait_s >= 0))
                return cli_usage_error("collect", "--wait: seconds >= 0, not '%s'", v);
        } else if (strcmp(a, "--json") == 0) {
            json = 1;
        } else if (a[0] == '-' && a[1]) {
            return cli_usage_error("collect", "unknown option '%s' (or its value is missing)", a);
        } else if (study) {
            return cli_usage_error("collect", "one STUDY at a time");
        } else {
            study = a;
        }
    }
    if (!study)
        return cli_usage_error("collect", "no STUDY given");
    sched_collect_summary s;
    core_error err;
    core_error_clear(&err);
    int rc = sched_collect(db, results, study, done, wait_s, &s, &err);
    if (rc) {
        cli_print_error(&err);
        return rc == CORE_EINVAL   ? CLI_EXIT_USAGE
               : rc == CORE_EEXIST ? CLI_EXIT_BUSY
                                   : CLI_EXIT_FAIL;
    }
    if (json) {
        printf("{\"study\": \"%s\", \"merged\": %zu, \"done\": %zu, \"failed\": %zu, "
               "\"interrupted\": %zu, \"lost\": %zu, \"queued\": %zu, \"running\": %zu, "
               "\"unknown\": %zu}\n",
               study, s.merged, s.done, s.failed, s.interrupted, s.lost, s.queued, s.running,
               s.unknown);
    } else {
        printf("study %s: %zu result file(s) merged (%zu done, %zu failed, %zu interrupted), "
               "%zu task(s) ended without a result (recorded interrupted); %zu queued, %zu "
               "running in Slurm\n",
               study, s.merged, s.done, s.failed, s.interrupted - s.lost, s.lost, s.queued,
               s.running);
    }
    if (s.unknown)
        fprintf(stderr,
                "suffsim collect: %zu run(s) left as running: Slurm could not be asked (%s)\n",
                s.unknown, s.squeue_error);
    return CLI_EXIT_OK;
}

const cli_command cli_cmd_collect = {
    "collect", "merge a Slurm study's result files into the database (idempotent)", run, help};
