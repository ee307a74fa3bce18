/*
 * fig_psd.c - the report's soils: the grading curve (percent passing against
 * size) of every soil of the study, the psd as run, before any truncation.
 */
#include "report_int.h"
#include "psd.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

int rp_section_psd(report *R)
{
    io_plot *pl = io_plot_create("Particle size distributions", "particle size d (mm)",
                                 "passing (% by mass)");
    if (!pl)
        return CORE_ENOMEM;
    io_plot_logx(pl, 1);
    io_plot_yrange(pl, 0, 100);
    char seen[16][64];
    int nseen = 0;
    for (size_t r = 0; r < R->nrun && nseen < 16; r++) {
        int dup = 0;
        for (int k = 0; k < nseen; k++)
            dup |= strcmp(seen[k], R->run[r].soil) == 0;
        if (dup)
            continue;
        psd p;
        io_psd_extra extra;
        core_errlist errs;
        core_errlist_init(&errs);
        int rc = io_psd_read(R->run[r].doc, io_map_get(io_doc_root(R->run[r].doc), "psd"), "psd",
                             &p, &extra, &errs);
        core_errlist_free(&errs);
        if (rc)
            continue;
        if (extra.truncated)
            p = extra.full;
        double d[2 * PSD_MAX_FRACTIONS + 2], pass[2 * PSD_MAX_FRACTIONS + 2];
        size_t n = psd_curve(&p, d, pass, sizeof d / sizeof d[0]);
        snprintf(seen[nseen++], sizeof seen[0], "%s", R->run[r].soil);
        io_plot_xy(pl, R->run[r].soil, n, d, pass, IO_PLOT_LINES | IO_PLOT_MARKERS);
    }
    if (!nseen) {
        io_plot_destroy(pl);
        return CORE_OK;
    }
    core_buf_puts(&R->html, "<h2>Soils</h2>\n");
    return rp_figure(R, pl, "psd",
                     "Particle size distributions of the soils in this study (the "
                     "psd as run, before any truncation for the simulation).");
}
