/*
 * report.h - `suffsim report`: one study of the results database as a
 * self-contained HTML page (inline SVG charts and CSS, no scripts, nothing
 * fetched) plus each chart as its own SVG file.
 *
 * The report reads the database only (a run's resolved parameters, its
 * metrics and cells): it needs neither the job file nor the soil files, and
 * depends on io, psd, pack and analysis, never on the run engine (sched).
 * What it draws is the table of sections in sections.h, one file each.
 */
#ifndef SUFFSIM_REPORT_H
#define SUFFSIM_REPORT_H

#include "core.h"

#include <stddef.h>

/* The study's runs, read from the database at db_path, as out_dir/index.html
 * and each chart as out_dir/figNN-<name>.svg (sections.h lists the
 * sections, each section's file its charts). */
typedef struct report_options {
    const char *db_path;
    const char *study;
    const char *out_dir;
} report_options;

typedef struct report_summary {
    size_t runs, figures;
    char index[1200]; /* the page's path */
} report_summary;

/* CORE_OK, or an error with its message in err: an unknown study (nothing
 * is written then), a database that cannot be read, a file that cannot be
 * written. */
int report_study(const report_options *opt, report_summary *sum, core_error *err);

#endif
