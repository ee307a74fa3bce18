/*
 * cmd_validate.c - `suffsim validate FILE...`: check job and soil files
 * against their schemas and the semantic rules, printing every error found
 * (file:line:column: key.path: what was expected, what was found).
 * A valid file prints nothing on stdout.  Exit 0 when all are valid, 2 else.
 */
#include "cli.h"
#include "io.h"

#include <string.h>

static void help(FILE *out)
{
    fprintf(out,
            "usage: suffsim validate [--quiet] FILE...\n\n"
            "Check job and soil files.  Every problem is reported on stderr as\n"
            "  FILE:LINE:COLUMN: KEY.PATH: what was expected, what was found\n"
            "A job file is a mapping with 'study' and 'type' (schemas/job.schema.json);\n"
            "a soil file one with 'fractions' or 'curve' (schemas/psd.schema.json).\n"
            "Nothing is printed on stdout.  Exit status: 0 all valid, 2 otherwise.\n");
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
