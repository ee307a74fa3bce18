/*
 * commands.c - the table of `suffsim` commands.  Adding a command is one file
 * (cmd_<name>.c defining `const cli_command cli_cmd_<name>`) and one line in
 * each of the two lists below.
 */
#include "cli.h"

extern const cli_command cli_cmd_validate;
extern const cli_command cli_cmd_criteria;
/* run engine (sched), issue 3: */
extern const cli_command cli_cmd_run, cli_cmd_status, cli_cmd_query, cli_cmd_archive,
    cli_cmd_replay, cli_cmd_run_task;
/* forgetting runs, issue 16: */
extern const cli_command cli_cmd_forget;
/* Slurm back end, issue 8: */
extern const cli_command cli_cmd_collect;
/* dem, issue 4: */
extern const cli_command cli_cmd_verify;
/* analysis, issue 5: */
extern const cli_command cli_cmd_ch;
/* the pore network, issue 17: */
extern const cli_command cli_cmd_csd;
/* campaigns, issue 7: */
extern const cli_command cli_cmd_report;

const cli_command *const cli_commands[] = {
    &cli_cmd_validate,
    &cli_cmd_criteria,
    /* run engine (sched), issue 3: */
    &cli_cmd_run,
    &cli_cmd_status,
    &cli_cmd_query,
    &cli_cmd_archive,
    &cli_cmd_replay,
    &cli_cmd_run_task,
    /* forgetting runs, issue 16: */
    &cli_cmd_forget,
    /* Slurm back end, issue 8: */
    &cli_cmd_collect,
    /* dem, issue 4: */
    &cli_cmd_verify,
    /* analysis, issue 5: */
    &cli_cmd_ch,
    /* the pore network, issue 17: */
    &cli_cmd_csd,
    /* campaigns, issue 7: */
    &cli_cmd_report,
    NULL,
};
