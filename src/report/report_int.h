/*
 * report_int.h - what the files of `suffsim report` share (report.c, the
 * page; study.c, the runs as read from the database and labelled;
 * common.c, the helpers that query it and draw; a file per section, listed
 * in sections.h): the study's runs and the report being written.
 * Private to src/report.
 */
#ifndef SUFFSIM_REPORT_INT_H
#define SUFFSIM_REPORT_INT_H

#include "report.h"
#include "io_doc.h"
#include "io_image.h"
#include "io_store.h"

#define MAX_VARY 16
#define REPORT_ID_LEN 16 /* hex characters of a run id (SCHED_ID_LEN) */

typedef struct rrun {
    char id[REPORT_ID_LEN + 1];
    long idx; /* position in the job's sweep; -1: a run the job no longer has */
    char status[16];
    double wall_s;
    long long particles, steps;
    io_doc *doc;                  /* the parameters */
    char label[512];              /* the varying parameters, "a=1, b=2" */
    char series[160];             /* the first varying parameter's value */
    char group[400];              /* the other varying parameters */
    char soil[64];                /* psd.name */
    char error[200];              /* first line of runs.error */
    char cell[REPORT_ID_LEN + 1]; /* runs that differ only in their seed share it */
    long long seed;
} rrun;

typedef struct report {
    const report_options *opt;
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
    /* the first database error of a lookup that gives a value (rp_metric,
     * rp_run_value; its message in err): the report fails with it */
    int dberr;
    /* the runs of earlier versions of the job file that did not end done
     * (failed, interrupted, pending): listed apart, in nothing else */
    rrun *old;
    size_t nold, capold;
} report;

typedef struct rows {
    size_t n, cap;
    double (*v)[5];
} rows;

/* The first row's first column of a query. */
typedef struct one_value {
    int found;
    double v;
    char text[256];
} one_value;

/* ---- the study (study.c) */

/* Read the study's runs (opt->study) into R->run, label them by the
 * parameters that vary, and move those of earlier versions of the job file
 * that did not end done into R->old. */
int rp_load_runs(report *R);

/* ---- helpers (common.c) */

/* Write a file under a temporary name and rename it (a killed report leaves
 * the previous file intact). */
int rp_write_atomic(const char *path, const char *data, size_t len, core_error *err);
/* A scalar node as text ("-" when NULL). */
void rp_scalar_text(const io_node *n, char *buf, size_t size);
/* A sample mass as a fraction of the experiment's, "1/5 M". */
void rp_mass_label(double s, char *buf, size_t n);
/* A string parameter of a run (NULL when it has none). */
const char *rp_knob(const rrun *u, const char *key);
/* io_store_query's row callback for one_value. */
int rp_on_value(void *ctx, int ncol, const char *const *names, const io_value *v);
/* A value of a run: the first column of the first row of sql (?1 = the
 * run's id, ?2 = name unless name is NULL), NaN when there is none.  A
 * database error is the report's error ("<db>: run <id>: <what> <name>:
 * <why>"): the value is NaN, the first such error is kept in R->dberr and
 * R->err, and the report fails after the section (report.c), writing no
 * page. */
double rp_run_value(report *R, const char *what, const char *sql, const rrun *u, const char *name);
/* A metric of a run: NaN when the run has none; a database error as
 * rp_run_value. */
double rp_metric(report *R, const rrun *u, const char *name);
/* The rows of sql (?1 = the run's id), up to 5 numeric columns each. */
int rp_query_rows(report *R, const char *sql, const rrun *u, rows *out);
/* Write the chart as figNN-name.svg, inline it in the page with its caption,
 * and destroy it. */
int rp_figure(report *R, io_plot *pl, const char *name, const char *caption);

/* ---- the sections (sections.h: one line each, in page order) */

typedef int (*rp_section_fn)(report *R);
#define REPORT_SECTION(name) int rp_section_##name(report *R);
#include "sections.h"
#undef REPORT_SECTION

#endif
