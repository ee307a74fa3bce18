/*
 * report.c - `suffsim report`: one study of the results database as a
 * self-contained HTML page (inline SVG charts and CSS, no scripts, nothing
 * fetched) plus each chart as its own SVG file.
 *
 * Everything comes from the database: a run's resolved parameters (the psd
 * inlined, so the report needs neither the job file nor the soil files),
 * its metrics and its cells.  This file writes the page: its head (the
 * study, its runs by status, the parameters varied), then each section of
 * sections.h in turn (what a study has decides what each draws: PSD curves,
 * the criterion, SFT curves, the REV map, C_H, the trade-off, the
 * suffusion tests, SFTs against laboratory data, the runs), then the job
 * file.  The files are written under temporary names and renamed, so a
 * killed report leaves the previous one intact.
 */
#include "report_int.h"
#include "suffsim_version.h"

#include <dirent.h>
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static int on_status(void *ctx, int ncol, const char *const *names, const io_value *v)
{
    (void)names;
    report *R = ctx;
    if (ncol < 4)
        return 0;
    core_buf_printf(&R->html,
                    "<tr><td class=\"%s\">%s</td><td>%lld</td><td>%.1f</td><td>%.1f"
                    "</td></tr>\n",
                    v[0].s ? v[0].s : "", v[0].s ? v[0].s : "", v[1].i,
                    v[2].type == IO_VAL_NULL ? 0.0 : v[2].d,
                    v[3].type == IO_VAL_NULL ? 0.0 : v[3].d);
    return 0;
}

static int on_text(void *ctx, int ncol, const char *const *names, const io_value *v)
{
    (void)names;
    if (ncol >= 1 && v[0].s)
        core_buf_puts_xml(ctx, v[0].s);
    return 0;
}

static const char kStyle[] =
    "body{font-family:sans-serif;max-width:1100px;margin:2em auto;padding:0 1em;color:#222}"
    "h1{font-size:1.6em}h2{border-bottom:1px solid #ccc;padding-bottom:.2em;margin-top:2em}"
    "table{border-collapse:collapse;font-size:.85em}td,th{border:1px solid #ccc;padding:2px 6px;"
    "text-align:right}th{background:#f2f2f2}td:nth-child(3){text-align:left}"
    "figure{display:inline-block;margin:.5em}figcaption{font-size:.85em;max-width:680px}"
    "pre{background:#f7f7f7;padding:.5em;overflow:auto;font-size:.8em;max-height:30em}"
    ".failed,.interrupted,.invalid{color:#b00}.done{color:#070}";

/* Remove the charts of an earlier report that this one did not write
 * (figNN-*.svg with NN above the new count, or of another name). */
static void remove_stale(const report *R)
{
    DIR *d = opendir(R->opt->out_dir);
    if (!d)
        return;
    struct dirent *e;
    while ((e = readdir(d))) {
        int len = (int)strlen(e->d_name);
        if (strncmp(e->d_name, "fig", 3) != 0 || len < 9 ||
            strcmp(e->d_name + len - 4, ".svg") != 0)
            continue;
        char *end;
        (void)strtol(e->d_name + 3, &end, 10); /* figNN-: only whether a number follows */
        if (end == e->d_name + 3)
            continue;
        int keep = 0;
        for (size_t k = 0; k < R->nwritten && !keep; k++)
            keep = strcmp(R->written[k], e->d_name) == 0;
        if (!keep) {
            char path[1400];
            snprintf(path, sizeof path, "%s/%s", R->opt->out_dir, e->d_name);
            (void)remove(path); /* a stale chart left behind does not spoil the report */
        }
    }
    closedir(d);
}

static const struct {
    const char *name;
    rp_section_fn fn;
} kSections[] = {
#define REPORT_SECTION(name) {#name, rp_section_##name},
#include "sections.h"
#undef REPORT_SECTION
};

int report_study(const report_options *opt, report_summary *sum, core_error *err)
{
    report R;
    memset(&R, 0, sizeof R);
    R.opt = opt;
    R.err = err;
    core_buf_init(&R.html);
    memset(sum, 0, sizeof *sum);
    int rc = io_store_open(opt->db_path, 1, &R.st, err);
    if (rc)
        goto out;
    const char *p[1] = {opt->study};
    one_value job = {0, NAN, ""};
    if ((rc = io_store_query(R.st, "SELECT name FROM studies WHERE name = ?1", 1, p, rp_on_value,
                             &job, err)))
        goto out;
    if (!job.found) {
        rc = core_error_set(err, CORE_EINVAL, "%s: no study '%s' in this database", opt->db_path,
                            opt->study);
        goto out;
    }
    if ((rc = rp_load_runs(&R)) || (rc = core_mkdirs(opt->out_dir, 0, err)))
        goto out;

    core_buf_puts(&R.html, "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">"
                           "<title>suffsim report: ");
    core_buf_puts_xml(&R.html, opt->study);
    core_buf_printf(&R.html, "</title><style>%s</style></head><body>\n<h1>Study ", kStyle);
    core_buf_puts_xml(&R.html, opt->study);
    core_buf_printf(&R.html, "</h1>\n<p>%zu run(s), from <code>", R.nrun);
    core_buf_puts_xml(&R.html, opt->db_path);
    core_buf_printf(&R.html, "</code>; made by suffsim %s.</p>\n", SUFFSIM_VERSION);
    core_buf_puts(&R.html, "<table><tr><th>status</th><th>runs</th><th>wall (s)</th>"
                           "<th>CPU (s)</th></tr>\n");
    if ((rc =
             io_store_query(R.st,
                            "SELECT status, runs, wall_s, cpu_s FROM study_status WHERE study = ?1 "
                            "ORDER BY status",
                            1, p, on_status, &R, err)))
        goto out;
    core_buf_puts(&R.html, "</table>\n");
    if (R.nvary) {
        core_buf_puts(&R.html, "<p>Parameters varied:");
        for (int k = 0; k < R.nvary; k++) {
            core_buf_puts(&R.html, k ? ", <code>" : " <code>");
            core_buf_puts_xml(&R.html, R.vary[k]);
            core_buf_puts(&R.html, "</code>");
        }
        core_buf_puts(&R.html, ".</p>\n");
    }
    for (size_t k = 0; k < sizeof kSections / sizeof kSections[0]; k++)
        if ((rc = kSections[k].fn(&R)) || (rc = R.dberr))
            goto out;
    core_buf_puts(&R.html, "<h2>Job file</h2>\n<pre>");
    if ((rc = io_store_query(R.st, "SELECT job_text FROM studies WHERE name = ?1", 1, p, on_text,
                             &R.html, err)))
        goto out;
    core_buf_puts(&R.html, "</pre>\n</body></html>\n");
    if (R.html.failed) {
        rc = core_error_set(err, CORE_ENOMEM, "out of memory");
        goto out;
    }
    char path[1200];
    snprintf(path, sizeof path, "%s/index.html", opt->out_dir);
    if ((rc = rp_write_atomic(path, R.html.data, R.html.len, err)))
        goto out;
    if (R.nfig <= 100)
        remove_stale(&R);
    sum->runs = R.nrun;
    sum->figures = (size_t)R.nfig;
    snprintf(sum->index, sizeof sum->index, "%s", path);
out:
    for (size_t r = 0; r < R.nrun; r++)
        io_doc_free(R.run[r].doc);
    for (size_t r = 0; r < R.nold; r++)
        io_doc_free(R.old[r].doc);
    free(R.run);
    core_free(R.old);
    core_buf_free(&R.html);
    io_store_close(R.st);
    return rc;
}
