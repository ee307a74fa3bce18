/*
 * fig_ch.c - the report's homogeneity: C_H against the REV size (sub-image
 * side in D_max) and the COV of C_H over the sections with the quality
 * bands of Table 5.1 (Phoon 2008).  Runs that differ only in their seed
 * (one cell) are drawn as one series: the mean over the seeds with the
 * 95 % interval of that mean as error bars (t(0.975, n - 1) sd / sqrt(n)),
 * "(n seeds)" in its name; a cell of one run is drawn as that run.
 */
#include "report_int.h"
#include "analysis.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* A cell's series: per division j, the sums over its seeds. */
typedef struct ch_cell {
    size_t first, nseeds, nk;
    double x[AN_CH_MAX_DIV], s[AN_CH_MAX_DIV], q[AN_CH_MAX_DIV], cs[AN_CH_MAX_DIV],
        cq[AN_CH_MAX_DIV];
} ch_cell;

#define CH_MAX_SERIES 24

/* The group of a run with its seed left out ("" when only the seed varies
 * besides the series): the runs of one cell share it. */
static void group_key(const rrun *u, char *buf, size_t n)
{
    const char *g = u->group;
    size_t at = 0;
    buf[0] = 0;
    while (*g) {
        const char *end = strstr(g, ", ");
        size_t len = end ? (size_t)(end - g) : strlen(g);
        if (strncmp(g, "seed=", 5) != 0 && at + len + 3 < n) {
            if (at)
                at += (size_t)snprintf(buf + at, n - at, ", ");
            at += (size_t)snprintf(buf + at, n - at, "%.*s", (int)len, g);
        }
        g += len + (end ? 2 : 0);
    }
}

/* mean and the 95 % half-interval of n values from their sum and sum of
 * squares (0 for one value) */
static double mean_ci(double sum, double sq, size_t n, double *half)
{
    double m = sum / (double)n;
    *half = 0;
    if (n > 1) {
        double var = (sq - (double)n * m * m) / (double)(n - 1);
        *half = core_t_quantile(0.975, (double)(n - 1)) * sqrt(var > 0 ? var : 0) / sqrt((double)n);
    }
    return m;
}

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
    ch_cell *cell = calloc(CH_MAX_SERIES, sizeof *cell);
    int rc = CORE_OK, n = 0;
    size_t ncell = 0;
    if (!pc || !pv || !cell) {
        rc = core_error_set(R->err, CORE_ENOMEM, "out of memory");
        goto out;
    }
    io_plot_band(pv, 0, 10, "excellent");
    io_plot_band(pv, 10, 15, "good");
    io_plot_band(pv, 15, 20, "satisfactory");
    io_plot_band(pv, 20, 1e300, "bad");
    for (size_t r = 0; r < R->nrun; r++) {
        const rrun *u = &R->run[r];
        char key[400];
        group_key(u, key, sizeof key);
        if (group && strcmp(key, group) != 0)
            continue;
        size_t c = 0;
        while (c < ncell && strcmp(R->run[cell[c].first].cell, u->cell) != 0)
            c++;
        if (c == ncell && ncell == CH_MAX_SERIES)
            continue;
        if ((rc = rp_query_rows(R, kSql, u, &rw)))
            goto out;
        if (!rw.n)
            continue;
        ch_cell *C = &cell[c];
        if (c == ncell) {
            ncell++;
            C->first = r;
            C->nk = rw.n < AN_CH_MAX_DIV ? rw.n : AN_CH_MAX_DIV;
        }
        const io_node *sec = io_path_get(io_doc_root(u->doc), "measure.sections");
        double ppd = io_num(io_map_get(sec, "px_per_dmax"), 20);
        size_t k = 0;
        for (; k < rw.n && k < C->nk; k++) {
            char name[64];
            snprintf(name, sizeof name, "ch.j%d.cov", (int)rw.v[k][0]);
            double cv = rp_metric(R, u, name);
            C->x[k] = rw.v[k][1] / ppd;
            C->s[k] += rw.v[k][2];
            C->q[k] += rw.v[k][2] * rw.v[k][2];
            C->cs[k] += cv;
            C->cq[k] += cv * cv;
        }
        C->nk = k; /* the divisions every seed has */
        C->nseeds++;
    }
    for (size_t c = 0; c < ncell; c++) {
        ch_cell *C = &cell[c];
        const rrun *u = &R->run[C->first];
        double y[AN_CH_MAX_DIV], ey[AN_CH_MAX_DIV], cv[AN_CH_MAX_DIV], ec[AN_CH_MAX_DIV];
        for (size_t k = 0; k < C->nk; k++) {
            y[k] = mean_ci(C->s[k], C->q[k], C->nseeds, &ey[k]);
            cv[k] = mean_ci(C->cs[k], C->cq[k], C->nseeds, &ec[k]);
        }
        if (C->nseeds == 1) {
            io_plot_xy(pc, u->series, C->nk, C->x, y, 0);
            io_plot_xy(pv, u->series, C->nk, C->x, cv, 0);
        } else {
            char name[200];
            snprintf(name, sizeof name, "%s (%zu seeds)",
                     strncmp(u->series, "seed=", 5) == 0 ? "mean" : u->series, C->nseeds);
            io_plot_xy_err(pc, name, C->nk, C->x, y, ey, 0);
            io_plot_xy_err(pv, name, C->nk, C->x, cv, ec, 0);
        }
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
    free(cell);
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
        char k0[400], kq[400];
        group_key(&R->run[r0], k0, sizeof k0);
        size_t q = 0;
        for (; q < r0; q++) {
            group_key(&R->run[q], kq, sizeof kq);
            if (strcmp(kq, k0) == 0)
                break;
        }
        if (q == r0) /* the first run of its group */
            rc = fig_ch_group(R, k0, &header);
    }
    return rc;
}
