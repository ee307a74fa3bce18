/*
 * cmd_archive.c - `suffsim archive STUDY -o FILE.tar.gz`: a reproducible
 * study archive (src/sched/archive_study.c; layout in docs/run-engine.md).
 */
#include "cli.h"
#include "sched.h"

#include <string.h>

static void help(FILE *out)
{
    fprintf(out,
            "usage: suffsim archive STUDY -o FILE.tar.gz [--db PATH] [--results DIR]\n\n"
            "Pack a study: the job file, the study's rows of the database (as a SQLite file),\n"
            "its HDF5 and XDMF files, and manifest.json with the SHA-256 of every member, the\n"
            "suffsim version and git commit, compiler and flags, and the machine.\n"
            "`suffsim replay FILE.tar.gz` re-runs it and compares every metric.\n\n"
            "  -o FILE      the archive to write (gzip-compressed POSIX tar)\n"
            "  --db PATH    results database (default results/suffsim.db)\n"
            "  --results DIR  run files (default results)\n");
}

static int run(int argc, char **argv)
{
    const char *study = NULL, *out = NULL, *db = "results/suffsim.db", *results = "results";
    for (int i = 1; i < argc; i++) {
        if (strcmp(argv[i], "-o") == 0 && i + 1 < argc)
            out = argv[++i];
        else if (strcmp(argv[i], "--db") == 0 && i + 1 < argc)
            db = argv[++i];
        else if (strcmp(argv[i], "--results") == 0 && i + 1 < argc)
            results = argv[++i];
        else if (argv[i][0] == '-' && argv[i][1])
            return cli_usage_error("archive", "unknown option '%s' (or its value is missing)",
                                   argv[i]);
        else if (study)
            return cli_usage_error("archive", "one STUDY at a time");
        else
            study = argv[i];
    }
    if (!study || !out)
        return cli_usage_error("archive", "give a STUDY and -o FILE.tar.gz");
    core_error err;
    core_error_clear(&err);
    size_t n = 0;
    int rc = sched_archive(db, results, study, out, &n, &err);
    if (rc) {
        cli_print_error(&err);
        return cli_exit_code(rc);
    }
    printf("%s: study %s, %zu members\n", out, study, n);
    return CLI_EXIT_OK;
}

const cli_command cli_cmd_archive = {"archive", "pack a study into a reproducible archive", run,
                                     help};
