/*
 * cmd_run_task.c - `suffsim run-task JOB --run ID`: one run of a study in
 * this process, without the database: it writes the run's HDF5 file, log
 * lines (stderr) and result file under --results, for a cluster task (issue
 * 8's Slurm back end) or for debugging one run.  A later `suffsim run JOB`
 * with the same --results merges nothing it did not start; the result file
 * format is in src/sched/result.c.
 */
#include "cli.h"
#include "sched.h"

#include <string.h>

static void help(FILE *out)
{
    fprintf(out, "usage: suffsim run-task JOB --run ID [--results DIR]\n\n"
                 "Run one run of JOB's study (ID: its run id, or a unique prefix of at least 6\n"
                 "characters, as `suffsim run JOB --dry-run` lists them) in this process.  Writes\n"
                 "DIR/<study>/<id>.result (and .h5/.xdmf when the job writes bulk data); does not\n"
                 "touch the database.\n\n"
                 "  --results DIR  default results\n\n"
                 "Exit status: 0 the run is done, 1 it failed or was interrupted, 2 bad input.\n");
}

static int run(int argc, char **argv)
{
    const char *job = NULL, *id = NULL, *results = "results";
    for (int i = 1; i < argc; i++) {
        if (strcmp(argv[i], "--run") == 0 && i + 1 < argc)
            id = argv[++i];
        else if (strcmp(argv[i], "--results") == 0 && i + 1 < argc)
            results = argv[++i];
        else if (argv[i][0] == '-' && argv[i][1])
            return cli_usage_error("run-task", "unknown option '%s' (or its value is missing)",
                                   argv[i]);
        else if (job)
            return cli_usage_error("run-task", "one JOB at a time");
        else
            job = argv[i];
    }
    if (!job || !id)
        return cli_usage_error("run-task", "give a JOB and --run ID");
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
    long i = sched_plan_find(plan, id);
    if (i < 0) {
        sched_plan_free(plan);
        return cli_usage_error("run-task", "no run '%s' in study %s (or the prefix is ambiguous)",
                               id, job);
    }
    core_error err;
    core_error_clear(&err);
    rc = sched_run_one(plan, (size_t)i, results, &err);
    char path[1024];
    sched_run_path(results, sched_plan_study(plan), sched_plan_run_id(plan, (size_t)i), ".result",
                   path, sizeof path);
    if (rc)
        cli_print_error(&err);
    else
        printf("%s\n", path);
    sched_plan_free(plan);
    return rc ? CLI_EXIT_FAIL : CLI_EXIT_OK;
}

const cli_command cli_cmd_run_task = {"run-task", "run one run of a study, without the database",
                                      run, help};
