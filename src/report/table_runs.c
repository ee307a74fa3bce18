/*
 * table_runs.c - the report's table of the runs: their varying parameters,
 * status, cost and key metrics.
 */
#include "report_int.h"
#include "psd.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static const char *const kKeyMetrics[][2] = {
    {"porosity", "porosity"},
    {"height_max", "h_max (m)"},
    {"separation.plateau", "skeleton F1..Fk"},
    {"separation.annp", "ANNP jump at"},
    {"rev.skeleton_formed", "skeleton formed"},
    {"rev.rule_satisfied", "REV rule"},
    {"ch", "C_H (%)"},
    {"ch_cov", "COV C_H (%)"},
    {"csd.dc_bed_mm", "D_c* (mm)"},
    {"packing_model.verdict", "verdict"},
    {"packing_model.suffusive_mass", "suffusive mass (%)"},
    {"mean", "mean"},
};
enum { NKEY = sizeof kKeyMetrics / sizeof kKeyMetrics[0] };

int rp_section_runs(report *R)
{
    int show[NKEY] = {0};
    double *val = calloc(R->nrun * NKEY + 1, sizeof *val);
    if (!val)
        return CORE_OK;
    for (size_t r = 0; r < R->nrun; r++)
        for (int k = 0; k < NKEY; k++) {
            val[r * NKEY + k] = rp_metric(R, &R->run[r], kKeyMetrics[k][0]);
            show[k] |= isfinite(val[r * NKEY + k]);
        }
    core_buf_puts(&R->html, "<h2>Runs</h2>\n<table><tr><th>#</th><th>run</th><th>parameters</th>"
                            "<th>status</th><th>wall (s)</th><th>particles</th>");
    for (int k = 0; k < NKEY; k++)
        if (show[k])
            core_buf_printf(&R->html, "<th>%s</th>", kKeyMetrics[k][1]);
    core_buf_puts(&R->html, "</tr>\n");
    for (size_t r = 0; r < R->nrun; r++) {
        const rrun *u = &R->run[r];
        if (u->idx >= 0)
            core_buf_printf(&R->html, "<tr><td>%ld</td>", u->idx + 1);
        else
            core_buf_puts(&R->html,
                          "<tr><td title=\"of an earlier version of the job file\">-</td>");
        core_buf_printf(&R->html, "<td><code>%s</code></td><td>", u->id);
        core_buf_puts_xml(&R->html, u->label);
        core_buf_printf(&R->html, "</td><td class=\"%s\">%s</td><td>", u->status, u->status);
        if (isfinite(u->wall_s))
            core_buf_printf(&R->html, "%.1f", u->wall_s);
        core_buf_puts(&R->html, "</td><td>");
        /* a run that did not end done has no packing (its 0 is no count) */
        if (u->particles >= 0 && strcmp(u->status, "done") == 0)
            core_buf_printf(&R->html, "%lld", u->particles);
        core_buf_puts(&R->html, "</td>");
        for (int k = 0; k < NKEY; k++) {
            if (!show[k])
                continue;
            double v = val[r * NKEY + k];
            if (!isfinite(v))
                core_buf_puts(&R->html, "<td></td>");
            else if (strcmp(kKeyMetrics[k][0], "packing_model.verdict") == 0)
                core_buf_printf(&R->html, "<td>%s</td>", psd_verdict_name((psd_verdict)(int)v));
            else if (strncmp(kKeyMetrics[k][0], "rev.", 4) == 0)
                core_buf_printf(&R->html, "<td>%s</td>", v > 0.5 ? "yes" : "no");
            else
                core_buf_printf(&R->html, "<td>%.4g</td>", v);
        }
        core_buf_puts(&R->html, "</tr>\n");
    }
    core_buf_puts(&R->html, "</table>\n");
    free(val);
    return CORE_OK;
}
