/*
 * cmd_report.c - `suffsim report STUDY [--db PATH] -o DIR`: the study as a
 * self-contained HTML page with SVG charts (src/report/, report.h).
 */
#include "cli.h"
#include "report.h"

#include <string.h>

static void help(FILE *out)
{
    fprintf(out, "usage: suffsim report STUDY [--db PATH] [--results DIR] [-o DIR]\n\n"
                 "Write DIR/index.html: the study's soils (PSD curves), SFT curves (h_r and ANNP\n"
                 "per step), the REV map (mass x cylinder diameter), C_H against REV size and the\n"
                 "COV of C_H with the quality bands of Table 5.1, the Delta R_A bars of the\n"
                 "packing-model criterion, and a table of the runs; each chart also as\n"
                 "DIR/figNN-<name>.svg.  Everything is read from the database; the page needs no\n"
                 "network and no scripts.\n\n"
                 "  --db PATH      results database (default DIR/suffsim.db of --results)\n"
                 "  --results DIR  results directory (default results)\n"
                 "  -o DIR         where to write (default <results>/<study>/report)\n");
}

static int run(int argc, char **argv)
{
    const char *study = NULL, *db = NULL, *results = "results", *out = NULL;
    for (int i = 1; i < argc; i++) {
        if (strcmp(argv[i], "--db") == 0 && i + 1 < argc)
            db = argv[++i];
        else if (strcmp(argv[i], "--results") == 0 && i + 1 < argc)
            results = argv[++i];
        else if ((strcmp(argv[i], "-o") == 0 || strcmp(argv[i], "--output") == 0) && i + 1 < argc)
            out = argv[++i];
        else if (argv[i][0] == '-' && argv[i][1])
            return cli_usage_error("report", "unknown option '%s' (or its value is missing)",
                                   argv[i]);
        else if (study)
            return cli_usage_error("report", "one STUDY at a time");
        else
            study = argv[i];
    }
    if (!study)
        return cli_usage_error("report", "give a STUDY (the `study:` name of its job file)");
    char dbbuf[1100], outbuf[1100];
    if (!db) {
        snprintf(dbbuf, sizeof dbbuf, "%s/suffsim.db", results);
        db = dbbuf;
    }
    if (!out) {
        snprintf(outbuf, sizeof outbuf, "%s/%s/report", results, study);
        out = outbuf;
    }
    report_options o = {db, study, out};
    report_summary sum;
    core_error err;
    core_error_clear(&err);
    int rc = report_study(&o, &sum, &err);
    if (rc) {
        cli_print_error(&err);
        return rc == CORE_EINVAL ? CLI_EXIT_USAGE : CLI_EXIT_FAIL;
    }
    printf("%s\n", sum.index);
    fprintf(stderr, "suffsim report: study %s: %zu run(s), %zu figure(s)\n", study, sum.runs,
            sum.figures);
    return CLI_EXIT_OK;
}

const cli_command cli_cmd_report = {"report", "write a study's HTML report with SVG charts", run,
                                    help};
