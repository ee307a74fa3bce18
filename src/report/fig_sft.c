/*
 * fig_sft.c - the report's sequential fill tests: relative bed height h_r
 * and ANNP against the step F1..Fk, a figure per group of runs (the varying
 * parameters but the first), a series per run, with the laboratory's
 * heights where the job gives them.
 */
#include "report_int.h"
#include "psd.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* The SFT curves: a figure per group of runs (the varying parameters but the
 * first), a series per run. */
int rp_section_sft(report *R)
{
    static const char *const kSql =
        "SELECT h.row, h.value, a.value, c.value, m.value FROM cells h "
        "LEFT JOIN cells m ON m.run_id = h.run_id AND m.tbl = h.tbl AND m.row = h.row AND "
        "m.col = 'measured_height' "
        "LEFT JOIN cells a ON a.run_id = h.run_id AND a.tbl = h.tbl AND a.row = h.row AND "
        "a.col = 'annp' "
        "LEFT JOIN cells c ON c.run_id = h.run_id AND c.tbl = h.tbl AND c.row = h.row AND "
        "c.col = 'height' "
        "WHERE h.run_id = ?1 AND h.tbl = 'sft_steps' AND h.col = 'relative_height' ORDER BY h.row";
    int rc = CORE_OK, any = 0;
    char *done = calloc(R->nrun ? R->nrun : 1, 1);
    rows rw = {0, 0, NULL};
    if (!done)
        return core_error_set(R->err, CORE_ENOMEM, "out of memory");
    for (size_t r0 = 0; r0 < R->nrun && !rc; r0++) {
        if (done[r0])
            continue;
        io_plot *ph = NULL, *pa = NULL;
        int nser = 0;
        for (size_t r = r0; r < R->nrun && !rc; r++) {
            if (done[r] || strcmp(R->run[r].group, R->run[r0].group) != 0)
                continue;
            done[r] = 1;
            if ((rc = rp_query_rows(R, kSql, &R->run[r], &rw)) || rw.n == 0)
                continue;
            if (!ph) {
                char t[512];
                snprintf(t, sizeof t, "SFT relative height%s%s", R->run[r0].group[0] ? ": " : "",
                         R->run[r0].group);
                ph = io_plot_create(t, "step (fractions F1..Fk)", "relative height h_r");
                snprintf(t, sizeof t, "SFT ANNP%s%s", R->run[r0].group[0] ? ": " : "",
                         R->run[r0].group);
                pa = io_plot_create(t, "step (fractions F1..Fk)",
                                    "average number of neighbours per particle");
                if (!ph || !pa) {
                    rc = CORE_ENOMEM;
                    io_plot_destroy(ph);
                    io_plot_destroy(pa);
                    break;
                }
            }
            double x[PSD_MAX_FRACTIONS], hr[PSD_MAX_FRACTIONS], an[PSD_MAX_FRACTIONS];
            size_t n = rw.n < PSD_MAX_FRACTIONS ? rw.n : PSD_MAX_FRACTIONS;
            for (size_t k = 0; k < n; k++) {
                x[k] = rw.v[k][0];
                hr[k] = rw.v[k][1];
                an[k] = rw.v[k][2];
            }
            io_plot_xy(ph, R->run[r].series, n, x, hr, 0);
            /* the laboratory's SFT, when the job gives it: h / its own h_max */
            double hm[PSD_MAX_FRACTIONS], hmax = 0;
            int nm = 0;
            for (size_t k = 0; k < n; k++)
                if (isfinite(rw.v[k][4])) {
                    hmax = fmax(hmax, rw.v[k][4]);
                    nm++;
                }
            if (nm && hmax > 0) {
                for (size_t k = 0; k < n; k++)
                    hm[k] = rw.v[k][4] / hmax;
                char lab[200];
                snprintf(lab, sizeof lab, "%s (laboratory)", R->run[r].series);
                io_plot_xy(ph, lab, n, x, hm, IO_PLOT_MARKERS);
            }
            io_plot_xy(pa, R->run[r].series, n, x, an, 0);
            nser++;
        }
        if (rc || !ph)
            continue;
        if (!any++)
            core_buf_puts(&R->html, "<h2>Sequential fill tests</h2>\n"
                                    "<p>Each step pours F1..Fk with the fractions' masses of the "
                                    "full sample (thesis 3.2, 4.3); the skeleton ends where the "
                                    "height stops rising (the plateau), the fill begins where "
                                    "the ANNP jumps.</p>\n");
        if ((rc =
                 rp_figure(R, ph, "sft-height", "Relative bed height h / h_max against the step.")))
            io_plot_destroy(pa);
        else
            rc = rp_figure(R, pa, "sft-annp", "Average number of neighbouring particles (ANNP).");
    }
    free(rw.v);
    free(done);
    return rc;
}
