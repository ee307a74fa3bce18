/*
 * cli.h - the command registry of the `suffsim` program and helpers shared by
 * the commands.  Each command lives in its own cmd_<name>.c and is one line
 * of the table in commands.c.
 *
 * Exit codes (documented in the README and docs/run-engine.md): 0 success,
 * 1 a run failed, 2 bad usage or invalid input, 3 the database is busy:
 * another suffsim run holds its lock (try again when it has finished).
 */
#ifndef SUFFSIM_CLI_H
#define SUFFSIM_CLI_H

#include "core.h"

#include <stdio.h>

enum { CLI_EXIT_OK = 0, CLI_EXIT_FAIL = 1, CLI_EXIT_USAGE = 2, CLI_EXIT_BUSY = 3 };

typedef struct cli_command {
    const char *name;
    const char *summary;               /* one line for `suffsim --help` */
    int (*run)(int argc, char **argv); /* argv[0] is the command name */
    void (*help)(FILE *out);           /* full help for `suffsim CMD --help` */
} cli_command;

/* The table, NULL-terminated, in the order `suffsim --help` lists them. */
extern const cli_command *const cli_commands[];

/* Map a CORE_E* code to an exit code. */
int cli_exit_code(int rc);
/* Print every error of a list to stderr, one per line, "file:line:col: path: msg". */
void cli_print_errors(const core_errlist *errs);
/* Print one error to stderr. */
void cli_print_error(const core_error *err);
/* Report a usage error for a command (to stderr) and return CLI_EXIT_USAGE. */
int cli_usage_error(const char *cmd, const char *fmt, ...) __attribute__((format(printf, 2, 3)));
/* Is argv[i] "--help" or "-h"? (scans all args) */
int cli_wants_help(int argc, char **argv);

/* The results database db opened read-only, or NULL when it cannot be (the
 * error printed to stderr; the command then exits CLI_EXIT_USAGE). */
struct io_store;
struct io_store *cli_store_open_ro(const char *db);

#endif
