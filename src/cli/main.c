/*
 * main.c - the `suffsim` program: dispatches to the command named by the
 * first argument.  Messages go to stderr, results to stdout.
 */
#include "cli.h"
#include "io.h"
#include "suffsim_version.h"

#include <stdarg.h>
#include <string.h>

static void print_usage(FILE *out)
{
    fprintf(out, "usage: suffsim <command> [options]\n"
                 "       suffsim --help | --version\n\n"
                 "Reproducible granular-packing studies of widely graded soils.\n\n"
                 "commands:\n");
    for (int i = 0; cli_commands[i]; i++)
        fprintf(out, "  %-10s %s\n", cli_commands[i]->name, cli_commands[i]->summary);
    fprintf(out, "\n`suffsim <command> --help` describes a command.\n"
                 "exit codes: 0 success, 1 a run failed, 2 bad usage or invalid input\n");
}

int cli_exit_code(int rc)
{
    switch (rc) {
    case CORE_OK:
        return CLI_EXIT_OK;
    case CORE_EINVAL:
        return CLI_EXIT_USAGE;
    default:
        return CLI_EXIT_FAIL;
    }
}

void cli_print_error(const core_error *err)
{
    char buf[CORE_ERR_MSG + CORE_ERR_FILE + CORE_ERR_PATH + 64];
    fprintf(stderr, "%s\n", core_error_format(err, buf, sizeof buf));
}

void cli_print_errors(const core_errlist *errs)
{
    for (size_t i = 0; i < errs->count; i++)
        cli_print_error(&errs->items[i]);
    if (errs->dropped)
        fprintf(stderr, "(%zu more errors not shown)\n", errs->dropped);
}

int cli_usage_error(const char *cmd, const char *fmt, ...)
{
    va_list ap;
    fprintf(stderr, "suffsim %s: ", cmd);
    va_start(ap, fmt);
    vfprintf(stderr, fmt, ap);
    va_end(ap);
    fprintf(stderr, "\n(see `suffsim %s --help`)\n", cmd);
    return CLI_EXIT_USAGE;
}

int cli_wants_help(int argc, char **argv)
{
    for (int i = 1; i < argc; i++) {
        if (strcmp(argv[i], "--") == 0)
            return 0;
        if (strcmp(argv[i], "--help") == 0 || strcmp(argv[i], "-h") == 0)
            return 1;
    }
    return 0;
}

io_store *cli_store_open_ro(const char *db)
{
    io_store *st = NULL;
    core_error err;
    core_error_clear(&err);
    if (io_store_open(db, 1, &st, &err)) {
        cli_print_error(&err);
        return NULL;
    }
    return st;
}

int main(int argc, char **argv)
{
    if (argc < 2) {
        print_usage(stderr);
        return CLI_EXIT_USAGE;
    }
    const char *cmd = argv[1];
    if (strcmp(cmd, "--help") == 0 || strcmp(cmd, "-h") == 0 || strcmp(cmd, "help") == 0) {
        if (argc > 2 && strcmp(cmd, "help") == 0) {
            for (int i = 0; cli_commands[i]; i++)
                if (strcmp(cli_commands[i]->name, argv[2]) == 0) {
                    cli_commands[i]->help(stdout);
                    return CLI_EXIT_OK;
                }
        }
        print_usage(stdout);
        return CLI_EXIT_OK;
    }
    if (strcmp(cmd, "--version") == 0 || strcmp(cmd, "version") == 0) {
        printf("suffsim %s (commit %s)\n", SUFFSIM_VERSION, SUFFSIM_GIT_COMMIT);
        return CLI_EXIT_OK;
    }
    for (int i = 0; cli_commands[i]; i++) {
        if (strcmp(cli_commands[i]->name, cmd) == 0) {
            if (cli_wants_help(argc - 1, argv + 1)) {
                cli_commands[i]->help(stdout);
                return CLI_EXIT_OK;
            }
            return cli_commands[i]->run(argc - 1, argv + 1);
        }
    }
    const char *best = NULL;
    int bestd = 100;
    for (int i = 0; cli_commands[i]; i++) {
        int d = core_edit_distance(cmd, cli_commands[i]->name);
        if (d < bestd) {
            bestd = d;
            best = cli_commands[i]->name;
        }
    }
    fprintf(stderr, "suffsim: unknown command '%s'", cmd);
    if (best && bestd <= 2)
        fprintf(stderr, " (did you mean '%s'?)", best);
    fprintf(stderr, "\n");
    print_usage(stderr);
    return CLI_EXIT_USAGE;
}
