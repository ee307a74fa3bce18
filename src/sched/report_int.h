/*
 * report_int.h - what the files of `suffsim report` share (report.c, the
 * page and its figures; report_*.c, a figure each): the study's runs as
 * read from the database, and the helpers that query it and draw.
 * Private to src/sched.
 */
#ifndef SUFFSIM_SCHED_REPORT_INT_H
#define SUFFSIM_SCHED_REPORT_INT_H

#include "sched.h"
#include "sched_int.h"

#define MAX_VARY 16

typedef struct rrun {
    char id[SCHED_ID_LEN + 1];
    long idx; /* position in the job's sweep; -1: a run the job no longer has */
    char status[16];
    double wall_s;
    long long particles, steps;
    io_doc *doc;                 /* the parameters */
    char label[512];             /* the varying parameters, "a=1, b=2" */
    char series[160];            /* the first varying parameter's value */
    char group[400];             /* the other varying parameters */
    char soil[64];               /* psd.name */
    char error[200];             /* first line of runs.error */
    char cell[SCHED_ID_LEN + 1]; /* runs that differ only in their seed share it */
    long long seed;
} rrun;

typedef struct report {
    const sched_report_options *opt;
    io_store *st;
    rrun *run;
    size_t nrun, cap;
    char vary[MAX_VARY][128];
    int nvary;
    core_buf html;
    int nfig;
    size_t files;
    char written[100][64]; /* the chart files of this report (the first 100) */
    size_t nwritten;
    core_error *err;
    /* the runs of earlier versions of the job file that did not end done
     * (failed, interrupted, pending): listed apart, in nothing else */
    rrun *old;
    size_t nold, capold;
} report;

typedef struct rows {
    size_t n, cap;
    double (*v)[5];
} rows;

/* Write a file under a temporary name and rename it (a killed report leaves
 * the previous file intact). */
int rp_write_atomic(const char *path, const char *data, size_t len, core_error *err);
/* HTML-escape s into b. */
void rp_esc(core_buf *b, const char *s);
/* A scalar node as text ("-" when NULL). */
void rp_scalar_text(const io_node *n, char *buf, size_t size);
/* A metric of a run: NaN when absent. */
double rp_metric(report *R, const rrun *u, const char *name);
/* The rows of sql (?1 = the run's id), up to 5 numeric columns each. */
int rp_query_rows(report *R, const char *sql, const rrun *u, rows *out);
/* Write the chart as figNN-name.svg, inline it in the page with its caption,
 * and destroy it. */
int rp_figure(report *R, io_plot *pl, const char *name, const char *caption);

/* Figures in files of their own (one line each in report.c's list). */
int rp_sft_lab(report *R);

#endif
