/*
 * fig_ch.c - the report's homogeneity: C_H against the REV size (sub-image
 * side in D_max) and the COV of C_H over the sections with the quality
 * bands of Table 5.1 (Phoon 2008).
 */
#include "report_int.h"
#include "analysis.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* C_H figures of the runs of one group (group NULL: all runs). */
static int fig_ch_group(report *R, const char *group, int *header)
{
    static const char *const kSql =
        "SELECT a.value, avg(s.value), avg(c.value), count(c.value) FROM cells a "
        "JOIN cells s ON s.run_id = a.run_id AND s.tbl = a.tbl AND s.row = a.row AND "
        "s.col = 'side_px' "
        "LEFT JOIN cells c ON c.run_id = a.run_id AND c.tbl = a.tbl AND c.row = a.row AND "
        "c.col = 'ch' AND c.text IS NULL "
        "WHERE a.run_id = ?1 AND a.tbl = 'ch_sections' AND a.col = 'division' AND a.value > 1 "
        "AND NOT EXISTS "
        "(SELECT 1 FROM cells t WHERE t.run_id = a.run_id AND t.tbl = a.tbl AND t.row = a.row "
        "AND t.col = 'step') GROUP BY a.value ORDER BY a.value";
    char t1[512], t2[512];
    snprintf(t1, sizeof t1, "C_H against REV size%s%s", group && *group ? ": " : "",
             group ? group : "");
    snprintf(t2, sizeof t2, "COV of C_H%s%s", group && *group ? ": " : "", group ? group : "");
    io_plot *pc =
        io_plot_create(t1, "REV size (sub-image side / D_max)", "mean C_H over the sections (%)");
    io_plot *pv = io_plot_create(t2, "REV size (sub-image side / D_max)", "COV of C_H (%)");
    rows rw = {0, 0, NULL};
    int rc = CORE_OK, n = 0;
    if (!pc || !pv) {
        rc = core_error_set(R->err, CORE_ENOMEM, "out of memory");
        goto out;
    }
    io_plot_band(pv, 0, 10, "excellent");
    io_plot_band(pv, 10, 15, "good");
    io_plot_band(pv, 15, 20, "satisfactory");
    io_plot_band(pv, 20, 1e300, "bad");
    for (size_t r = 0; r < R->nrun && n < 24; r++) {
        const rrun *u = &R->run[r];
        if (group && strcmp(u->group, group) != 0)
            continue;
        if ((rc = rp_query_rows(R, kSql, u, &rw)))
            goto out;
        if (!rw.n)
            continue;
        const io_node *sec = io_path_get(io_doc_root(u->doc), "measure.sections");
        double ppd = io_num(io_map_get(sec, "px_per_dmax"), 20);
        double x[AN_CH_MAX_DIV], y[AN_CH_MAX_DIV], cv[AN_CH_MAX_DIV];
        size_t k = 0;
        for (; k < rw.n && k < AN_CH_MAX_DIV; k++) {
            x[k] = rw.v[k][1] / ppd;
            y[k] = rw.v[k][2];
            char name[64];
            snprintf(name, sizeof name, "ch.j%d.cov", (int)rw.v[k][0]);
            cv[k] = rp_metric(R, u, name);
        }
        io_plot_xy(pc, u->series, k, x, y, 0);
        io_plot_xy(pv, u->series, k, x, cv, 0);
        n++;
    }
    if (!n)
        goto out;
    if (!(*header)++)
        core_buf_puts(&R->html,
                      "<h2>Homogeneity</h2>\n<p>C_H of section images perpendicular to z (thesis "
                      "5.5, eq. 5.5), each image divided into j x j sub-images; the REV size is "
                      "the sub-image side in D_max (j = 1, the whole image, is left out: one "
                      "sub-image is trivially homogeneous, C_H 100 %). The COV of C_H over the "
                      "sections is classed after Table 5.1 (Phoon 2008).</p>\n");
    rc = rp_figure(R, pc, "ch-rev", "Mean C_H over the sections against the REV size.");
    pc = NULL;
    if (!rc)
        rc = rp_figure(R, pv, "ch-cov",
                       "COV of C_H over the sections, with the quality bands "
                       "of Table 5.1: < 10 % excellent, 10-15 good, 15-20 "
                       "satisfactory, > 20 bad.");
    pv = NULL;
out:
    io_plot_destroy(pc);
    io_plot_destroy(pv);
    free(rw.v);
    return rc;
}

/* One pair of figures for a small study, one per group of runs (as the SFT
 * curves) for a sweep. */
int rp_section_ch(report *R)
{
    int header = 0;
    if (R->nrun <= 10)
        return fig_ch_group(R, NULL, &header);
    int rc = CORE_OK;
    for (size_t r0 = 0; r0 < R->nrun && !rc; r0++) {
        size_t q = 0;
        while (q < r0 && strcmp(R->run[q].group, R->run[r0].group) != 0)
            q++;
        if (q == r0) /* the first run of its group */
            rc = fig_ch_group(R, R->run[r0].group, &header);
    }
    return rc;
}
