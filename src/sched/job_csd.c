/*
 * job_csd.c - the measure.csd block of the DEM-based job types (issue 17,
 * item 2): the pore network of a run's final packing (src/analysis/csd.c),
 * its constriction size distribution per group and its controlling
 * constriction D_c* per window and for the bed, into the run's tables csd
 * and csd_dc and metrics csd.*.  The same numbers as `suffsim csd --packing`
 * of the run's file (src/cli/cmd_csd.c): the container's cylinder about
 * x = y = 0, or the box of the spheres; D_max the largest sphere.
 */
#include "job_dem.h"

#include "analysis.h"

#include "sched_int.h"

#include <stdio.h>
#include <string.h>

/* A window (or the bed) of the D_c* table csd_dc. */
static void dc_row(sched_sink *sink, long row, const char *layer, const an_dc_window *w,
                   double dmax)
{
    sched_sink_cell(sink, "csd_dc", row, "layer", 0, layer);
    sched_sink_cell(sink, "csd_dc", row, "z_lo_mm", w->z_lo * 1e3, NULL);
    sched_sink_cell(sink, "csd_dc", row, "z_hi_mm", w->z_hi * 1e3, NULL);
    sched_sink_cell(sink, "csd_dc", row, "dc_mm", w->dc * 1e3, NULL);
    sched_sink_cell(sink, "csd_dc", row, "dc_over_dmax", w->dc / dmax, NULL);
}

/* Table csd: per group (only "all" when every sphere is skeleton, as
 * suffsim csd shows it) its count and D5 .. D95 by number (dQ_mm) and by
 * surface (dsQ_mm); a group without constrictions has its count alone.
 * The metrics csd.d50_mm and csd.ds50_mm are the group all's. */
static int csd_rows(const an_pore_network *net, int skeleton, sched_sink *sink, core_error *err)
{
    for (int g = 0; g < (skeleton ? 4 : 1); g++) {
        double q[2][AN_CSD_NQ];
        size_t count = 0;
        for (int s = 0; s < 2; s++) {
            int rc = an_csd_quantiles(net, g - 1, s, an_csd_report_q, AN_CSD_NQ, q[s], &count, err);
            if (rc)
                return rc;
        }
        sched_sink_cell(sink, "csd", g, "group", 0, an_csd_group_name(g - 1));
        sched_sink_cell(sink, "csd", g, "count", (double)count, NULL);
        if (!count)
            continue; /* no sizes: absent, never 0 */
        for (int s = 0; s < 2; s++)
            for (size_t k = 0; k < AN_CSD_NQ; k++) {
                char col[16];
                snprintf(col, sizeof col, "%s%g_mm", s ? "ds" : "d", an_csd_report_q[k]);
                sched_sink_cell(sink, "csd", g, col, q[s][k] * 1e3, NULL);
            }
        if (g == 0) {
            sched_sink_metric(sink, "csd.d50_mm", q[0][3] * 1e3, "mm");
            sched_sink_metric(sink, "csd.ds50_mm", q[1][3] * 1e3, "mm");
        }
    }
    return CORE_OK;
}

int jd_csd(const sched_run_ctx *ctx, const pack_spheres *s, double cyl_r, sched_sink *sink,
           core_error *err)
{
    if (!io_path_get(ctx->params, "measure.csd"))
        return CORE_OK; /* not asked: nothing, and no run id changes */
    jd_sec_params sp;
    int rc = jd_section_params(ctx, &sp, err);
    if (rc)
        return rc;
    an_packing ap;
    an_packing_init(&ap);
    for (size_t i = 0; i < s->n && !rc; i++)
        rc = an_packing_add(&ap, s->x[i], s->y[i], s->z[i], s->r[i],
                            s->fraction ? s->fraction[i] : 0, err);
    an_csd_options o = AN_CSD_OPTIONS_INIT;
    o.skeleton_fractions = sp.csd_skeleton;
    o.window = sp.csd_window_dmax * an_packing_dmax(&ap);
    if (cyl_r > 0) {
        o.cylinder = 1;
        o.radius = cyl_r; /* the axis at x = y = 0, as the run's sections */
    } else {
        for (int a = 0; a < 3; a++) {
            ap.lo[a] = s->box_lo[a];
            ap.hi[a] = s->box_hi[a];
        }
    }
    an_pore_network net;
    memset(&net, 0, sizeof net);
    if (!rc && !(rc = an_pore_network_build(&ap, &o, &net, err)))
        rc = csd_rows(&net, sp.csd_skeleton, sink, err);
    if (!rc) {
        for (size_t w = 0; w < net.nwin; w++)
            dc_row(sink, (long)w, "window", &net.win[w], net.dmax);
        if (net.z_hi > net.z_lo) { /* else no layer to cross: no D_c*, absent */
            dc_row(sink, (long)net.nwin, "bed", &net.bed, net.dmax);
            sched_sink_metric(sink, "csd.dc_bed_mm", net.bed.dc * 1e3, "mm");
            sched_sink_metric(sink, "csd.dc_bed_over_dmax", net.bed.dc / net.dmax, "1");
        }
    }
    if (rc && err && !err->path[0]) /* "measure.csd: a pore network needs at least 4 ..." */
        snprintf(err->path, sizeof err->path, "measure.csd");
    an_pore_network_free(&net);
    an_packing_free(&ap);
    return rc;
}
