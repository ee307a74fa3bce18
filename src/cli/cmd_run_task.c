/*
 * cmd_run_task.c - `suffsim run-task`: one run of a study in this process,
 * without the database: it writes the run's HDF5 file, log lines and result
 * file under --results.  Two forms:
 *   - `run-task JOB --run ID`: the run of a job file (debugging one run);
 *   - `run-task --study S --runs FILE --index K|--run ID`: the run of a
 *     Slurm submission's runs file (src/sched/slurm.c), which is what each
 *     array task calls; its parameters are the ones submitted, whatever
 *     happened to the job file since.
 * SIGTERM (Slurm's time limit, scancel) and SIGINT stop the run cleanly: it
 * is recorded interrupted in the result file.  `suffsim collect` (or a
 * later `suffsim run JOB` for runs it started) merges the result file; the
 * format is in src/sched/result.c.
 */
#include "cli.h"
#include "sched.h"

#include <fcntl.h>
#include <signal.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

static void help(FILE *out)
{
    fprintf(out,
            "usage: suffsim run-task JOB --run ID [--results DIR] [--log]\n"
            "       suffsim run-task --study S --runs FILE (--index K | --run ID)\n"
            "                        [--results DIR] [--log]\n\n"
            "Run one run of JOB's study (ID: its run id, or a unique prefix of at least 6\n"
            "characters, as `suffsim run JOB --dry-run` lists them) in this process.  Writes\n"
            "DIR/<study>/<id>.result (and .h5/.xdmf when the job writes bulk data); does not\n"
            "touch the database.  The second form runs line K (0-based) of a Slurm\n"
            "submission's runs file (what `suffsim run --backend slurm` writes and each\n"
            "array task calls with K = $SLURM_ARRAY_TASK_ID).  SIGTERM or SIGINT stops the\n"
            "run; it is then recorded interrupted.\n\n"
            "  --results DIR  default results\n"
            "  --log          write log lines to DIR/<study>/<id>.log, not stderr\n"
            "  --checkpoint-every S  a checkpoint every S s of wall time (default 600, or\n"
            "                 $SUFFSIM_CHECKPOINT_EVERY); the run goes on from its last one\n\n"
            "Exit status: 0 the run is done, 1 it failed or was interrupted, 2 bad input.\n");
}

static void on_stop(int sig)
{
    (void)sig;
    sched_run_one_stop();
}

static int redirect_log(const char *path)
{
    int fd = open(path, O_WRONLY | O_CREAT | O_TRUNC, 0644);
    if (fd < 0)
        return -1;
    fflush(stdout);
    fflush(stderr);
    dup2(fd, 1);
    dup2(fd, 2);
    close(fd);
    return 0;
}

static int run(int argc, char **argv)
{
    const char *job = NULL, *id = NULL, *results = "results", *study = NULL, *runs = NULL;
    long index = -1;
    int log = 0;
    for (int i = 1; i < argc; i++) {
        if (strcmp(argv[i], "--run") == 0 && i + 1 < argc) {
            id = argv[++i];
        } else if (strcmp(argv[i], "--results") == 0 && i + 1 < argc) {
            results = argv[++i];
        } else if (strcmp(argv[i], "--study") == 0 && i + 1 < argc) {
            study = argv[++i];
        } else if (strcmp(argv[i], "--runs") == 0 && i + 1 < argc) {
            runs = argv[++i];
        } else if (strcmp(argv[i], "--index") == 0 && i + 1 < argc) {
            const char *v = argv[++i];
            char *end;
            index = strtol(v, &end, 10);
            if (!*v || *end || index < 0)
                return cli_usage_error("run-task",
                                       "--index: expected a task index >= 0, found "
                                       "'%s' (is SLURM_ARRAY_TASK_ID set?)",
                                       v);
        } else if (strcmp(argv[i], "--checkpoint-every") == 0 && i + 1 < argc) {
            const char *v = argv[++i];
            char *end;
            double sec = strtod(v, &end);
            if (!*v || *end || !(sec >= 0))
                return cli_usage_error("run-task",
                                       "--checkpoint-every: expected seconds >= 0, found '%s'", v);
            setenv("SUFFSIM_CHECKPOINT_EVERY", v, 1);
        } else if (strcmp(argv[i], "--log") == 0) {
            log = 1;
        } else if (argv[i][0] == '-' && argv[i][1]) {
            return cli_usage_error("run-task", "unknown option '%s' (or its value is missing)",
                                   argv[i]);
        } else if (job) {
            return cli_usage_error("run-task", "one JOB at a time");
        } else {
            job = argv[i];
        }
    }
    if (job && (study || runs || index >= 0))
        return cli_usage_error("run-task", "give either JOB --run ID or --study S --runs FILE "
                                           "--index K, not both");
    if (!job && !(study && runs && (id || index >= 0)))
        return cli_usage_error("run-task", "give a JOB and --run ID (or --study S --runs FILE "
                                           "--index K)");
    if (!job && id && index >= 0)
        return cli_usage_error("run-task", "--run and --index: one of the two");
    if (job && !id)
        return cli_usage_error("run-task", "give a JOB and --run ID");
    sched_plan *plan = NULL;
    long i = 0;
    core_error err;
    core_error_clear(&err);
    int rc;
    if (job) {
        core_errlist errs;
        core_errlist_init(&errs);
        rc = sched_plan_load(job, &plan, &errs);
        if (rc) {
            cli_print_errors(&errs);
            core_errlist_free(&errs);
            return cli_exit_code(rc == CORE_EIO ? CORE_EINVAL : rc);
        }
        core_errlist_free(&errs);
        i = sched_plan_find(plan, id);
        if (i < 0) {
            sched_plan_free(plan);
            return cli_usage_error("run-task",
                                   "no run '%s' in study %s (or the prefix is ambiguous)", id, job);
        }
    } else if (sched_plan_load_runs_file(study, runs, index, id, &plan, &err)) {
        cli_print_error(&err);
        return CLI_EXIT_USAGE;
    }
    char path[1024];
    const char *rid = sched_plan_run_id(plan, (size_t)i);
    if (log) {
        char dir[1024];
        snprintf(dir, sizeof dir, "%s/%s", results, sched_plan_study(plan));
        /* the run writes its files here anyway; the log needs it first */
        for (char *c = dir + 1;; c++) {
            if (*c == '/' || !*c) {
                char keep = *c;
                *c = '\0';
                mkdir(dir, 0777);
                if (!keep)
                    break;
                *c = keep;
            }
        }
        sched_run_path(results, sched_plan_study(plan), rid, ".log", path, sizeof path);
        if (redirect_log(path) != 0)
            fprintf(stderr, "suffsim run-task: cannot write %s; logging to stderr\n", path);
    }
    struct sigaction sa;
    memset(&sa, 0, sizeof sa);
    sa.sa_handler = on_stop;
    sigaction(SIGTERM, &sa, NULL);
    sigaction(SIGINT, &sa, NULL);
    rc = sched_run_one(plan, (size_t)i, results, &err);
    sched_run_path(results, sched_plan_study(plan), rid, ".result", path, sizeof path);
    if (rc)
        cli_print_error(&err);
    else
        printf("%s\n", path);
    sched_plan_free(plan);
    return rc ? CLI_EXIT_FAIL : CLI_EXIT_OK;
}

const cli_command cli_cmd_run_task = {"run-task", "run one run of a study, without the database",
                                      run, help};
