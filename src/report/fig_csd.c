/*
 * fig_csd.c - the report's pore network (measure.csd, issue 17 item 2):
 * D_c* / D_max of the bed per case, a point per cell of runs (those that
 * differ only in their seed) at the mean over its seeds with the standard
 * deviation as error bars, and a table of the cells: seeds, mean, sd, min
 * and max of D_c* / D_max, mean D_c* (mm) and the CSD's D50 by number.
 */
#include "report_int.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define CSD_MAX_CASES 64

typedef struct csd_case {
    size_t first, n;
    double s, q, lo, hi, dc_mm, d50_mm;
} csd_case;

/* A run's label with its seed left out ("all runs" when only the seed
 * varies). */
static void case_label(const rrun *u, char *buf, size_t n)
{
    const char *g = u->label;
    size_t at = 0;
    buf[0] = 0;
    while (*g) {
        const char *end = strstr(g, ", ");
        size_t len = end ? (size_t)(end - g) : strlen(g);
        if (strncmp(g, "seed=", 5) != 0 && at + len + 3 < n)
            at += (size_t)snprintf(buf + at, n - at, "%s%.*s", at ? ", " : "", (int)len, g);
        g += len + (end ? 2 : 0);
    }
    if (!buf[0])
        snprintf(buf, n, "all runs");
}

/* A number of the table, empty where a run lacks the metric. */
static void td(core_buf *b, double v)
{
    if (isfinite(v))
        core_buf_printf(b, "<td>%.4g</td>", v);
    else
        core_buf_puts(b, "<td></td>");
}

int rp_section_csd(report *R)
{
    csd_case *c = calloc(CSD_MAX_CASES, sizeof *c);
    if (!c)
        return core_error_set(R->err, CORE_ENOMEM, "out of memory");
    size_t nc = 0;
    for (size_t r = 0; r < R->nrun; r++) {
        const rrun *u = &R->run[r];
        double v = rp_metric(R, u, "csd.dc_bed_over_dmax"); /* NaN: none */
        if (!isfinite(v))
            continue;
        size_t k = 0;
        while (k < nc && strcmp(R->run[c[k].first].cell, u->cell) != 0)
            k++;
        if (k == nc) {
            if (nc == CSD_MAX_CASES)
                continue;
            c[nc++] = (csd_case){r, 0, 0, 0, INFINITY, -INFINITY, 0, 0};
        }
        c[k].n++;
        c[k].s += v;
        c[k].q += v * v;
        c[k].lo = fmin(c[k].lo, v);
        c[k].hi = fmax(c[k].hi, v);
        c[k].dc_mm += rp_metric(R, u, "csd.dc_bed_mm");
        c[k].d50_mm += rp_metric(R, u, "csd.d50_mm");
    }
    int rc = R->dberr;
    if (!nc || rc) {
        free(c);
        return rc;
    }
    io_plot *pl = io_plot_create("Controlling constriction of the bed", "case",
                                 "D_c* / D_max (mean over the seeds, +- sd)");
    if (!pl) {
        free(c);
        return core_error_set(R->err, CORE_ENOMEM, "out of memory");
    }
    core_buf_puts(&R->html,
                  "<h2>Pore network</h2>\n<p>The controlling constriction D_c* of the bed "
                  "(the largest grain that can cross it: the widest path through the "
                  "constrictions of the spheres' regular triangulation, Kenney et al. 1985; "
                  "docs/analysis.md) between D_max above the floor and D_max below the top, "
                  "over D_max, the largest sphere; and the CSD's D50 by number.</p>\n"
                  "<table><tr><th>case</th><th>seeds</th><th>D_c*/D_max mean</th>"
                  "<th>sd</th><th>min</th><th>max</th><th>D_c* (mm)</th><th>D50 (mm)</th>"
                  "</tr>\n");
    for (size_t k = 0; k < nc; k++) {
        csd_case *C = &c[k];
        double m = C->s / (double)C->n, x = (double)(k + 1);
        double var = C->n > 1 ? (C->q - (double)C->n * m * m) / (double)(C->n - 1) : 0;
        double sd = sqrt(var > 0 ? var : 0);
        char name[300], lab[256];
        case_label(&R->run[C->first], lab, sizeof lab);
        snprintf(name, sizeof name, "%zu: %s (%zu seed%s)", k + 1, lab, C->n, C->n > 1 ? "s" : "");
        io_plot_xy_err(pl, name, 1, &x, &m, &sd, IO_PLOT_MARKERS);
        core_buf_printf(&R->html, "<tr><td>%zu: ", k + 1);
        core_buf_puts_xml(&R->html, lab);
        core_buf_printf(&R->html, "</td><td>%zu</td>", C->n);
        td(&R->html, m);
        td(&R->html, C->n > 1 ? sd : NAN);
        td(&R->html, C->lo);
        td(&R->html, C->hi);
        td(&R->html, C->dc_mm / (double)C->n);
        td(&R->html, C->d50_mm / (double)C->n);
        core_buf_puts(&R->html, "</tr>\n");
    }
    core_buf_puts(&R->html, "</table>\n");
    free(c);
    return rp_figure(R, pl, "csd",
                     "D_c* / D_max of the bed per case (measure.csd): the mean over the "
                     "case's seeds, the standard deviation as error bars.");
}
