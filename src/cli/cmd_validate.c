/*
 * cmd_validate.c - `suffsim validate FILE...`: check job and soil files
 * against their schemas and the semantic rules, printing every error found
 * (file:line:column: key.path: what was expected, what was found).  A job
 * is checked as `suffsim run` would plan it: every sweep point, with its
 * soil file and what its job type rejects before the first step.
 * A valid file prints nothing on stdout.  Exit 0 when all are valid, 2 else.
 */
#include "cli.h"
#include "io.h"
#include "sched.h"

#include <string.h>

static void help(FILE *out)
{
    fprintf(out, "usage: suffsim validate [--quiet] FILE...\n\n"
                 "Check job and soil files.  Every problem is reported on stderr as\n"
                 "  FILE:LINE:COLUMN: KEY.PATH: what was expected, what was found\n"
                 "A job file is a mapping with 'study' and 'type' (schemas/job.schema.json);\n"
                 "a soil file one with 'fractions' or 'curve' (schemas/psd.schema.json).\n"
                 "A job is checked as `suffsim run` plans it: every point of its sweep (an error\n"
                 "of some points names them), its soil file, and what its job type would reject\n"
                 "before the first step (a pour without a mass, a container without a size);\n"
                 "every error once, all at once.\n"
                 "Nothing is printed on stdout.  Exit status: 0 all valid, 2 otherwise.\n");
}

/* A mapping with study and type: a job, whatever its mistakes. */
static int looks_like_job(const char *path)
{
    core_errlist errs;
    core_errlist_init(&errs);
    io_doc *doc = NULL;
    int job = 0;
    if (io_yaml_load_file(path, &doc, &errs) == CORE_OK) {
        const io_node *root = io_doc_root(doc);
        job = root && root->kind == IO_MAP && io_map_get(root, "study") && io_map_get(root, "type");
    }
    io_doc_free(doc);
    core_errlist_free(&errs);
    return job;
}

static int run(int argc, char **argv)
{
    int bad = 0, nfiles = 0;
    for (int i = 1; i < argc; i++) {
        if (strcmp(argv[i], "--quiet") == 0 || strcmp(argv[i], "-q") == 0)
            continue;
        if (argv[i][0] == '-' && argv[i][1])
            return cli_usage_error("validate", "unknown option '%s'", argv[i]);
        nfiles++;
        core_errlist errs;
        core_errlist_init(&errs);
        io_doc *doc = NULL;
        io_doc_kind kind;
        int rc = io_load_document(argv[i], &doc, &kind, &errs);
        if ((!rc && kind == IO_DOC_JOB) || (rc == CORE_EINVAL && looks_like_job(argv[i]))) {
            /* the job as `suffsim run` plans it: every sweep point, every
             * error once (the plan repeats the document's own errors) */
            sched_plan *plan = NULL;
            errs.count = errs.dropped = 0;
            rc = sched_plan_load(argv[i], &plan, &errs);
            sched_plan_free(plan);
        }
        if (rc || errs.count) {
            cli_print_errors(&errs);
            fprintf(stderr, "%s: %zu error%s\n", argv[i], errs.count + errs.dropped,
                    errs.count + errs.dropped == 1 ? "" : "s");
            bad = 1;
        }
        io_doc_free(doc);
        core_errlist_free(&errs);
    }
    if (nfiles == 0)
        return cli_usage_error("validate", "no file given");
    return bad ? CLI_EXIT_USAGE : CLI_EXIT_OK;
}

const cli_command cli_cmd_validate = {"validate", "check job and soil files, reporting every error",
                                      run, help};
