/*
 * fig_rev_map.c - the report's REV map (mass x cylinder diameter: skeleton
 * formed or not, and whether eqs. 4.3/4.4 hold) when a study sweeps both.
 */
#include "report_int.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

/* The REV map, per soil: x the cylinder diameter, y the mass. */
int rp_section_rev_map(report *R)
{
    int has_m = 0, has_d = 0;
    for (int k = 0; k < R->nvary; k++) {
        has_m |= strcmp(R->vary[k], "psd.mass_scale") == 0;
        has_d |= strcmp(R->vary[k], "container.diameter_dmax") == 0;
    }
    if (!has_m || !has_d)
        return CORE_OK;
    int rc = CORE_OK, any = 0;
    char soils[8][64];
    size_t nsoil = 0;
    for (size_t r = 0; r < R->nrun; r++) {
        size_t k = 0;
        while (k < nsoil && strcmp(soils[k], R->run[r].soil) != 0)
            k++;
        if (k == nsoil && nsoil < 8)
            snprintf(soils[nsoil++], sizeof soils[0], "%s", R->run[r].soil);
    }
    for (size_t s = 0; s < nsoil && !rc; s++) {
        double dv[32], mv[32];
        size_t nd = 0, nm = 0;
        for (size_t r = 0; r < R->nrun; r++) {
            if (strcmp(R->run[r].soil, soils[s]) != 0)
                continue;
            const io_node *root = io_doc_root(R->run[r].doc);
            double d = io_num(io_path_get(root, "container.diameter_dmax"), NAN);
            double m = io_num(io_path_get(root, "psd.mass_scale"), NAN);
            size_t i;
            for (i = 0; i < nd && dv[i] != d; i++)
                ;
            if (i == nd && nd < 32)
                dv[nd++] = d;
            for (i = 0; i < nm && mv[i] != m; i++)
                ;
            if (i == nm && nm < 32)
                mv[nm++] = m;
        }
        /* ascending */
        for (size_t i = 1; i < nd; i++)
            for (size_t j = i; j > 0 && dv[j] < dv[j - 1]; j--) {
                double t = dv[j];
                dv[j] = dv[j - 1];
                dv[j - 1] = t;
            }
        for (size_t i = 1; i < nm; i++)
            for (size_t j = i; j > 0 && mv[j] < mv[j - 1]; j--) {
                double t = mv[j];
                mv[j] = mv[j - 1];
                mv[j - 1] = t;
            }
        double v[32 * 32], sum[32 * 32], cnt[32 * 32], rule[32 * 32];
        char xl[32][32], yl[32][32], text[32 * 32][32];
        const char *xlp[32], *ylp[32], *tp[32 * 32];
        for (size_t i = 0; i < nd * nm; i++) {
            sum[i] = cnt[i] = 0;
            rule[i] = NAN;
        }
        for (size_t r = 0; r < R->nrun; r++) {
            const rrun *u = &R->run[r];
            if (strcmp(u->soil, soils[s]) != 0 || strcmp(u->status, "done") != 0)
                continue;
            const io_node *root = io_doc_root(u->doc);
            double d = io_num(io_path_get(root, "container.diameter_dmax"), NAN);
            double m = io_num(io_path_get(root, "psd.mass_scale"), NAN);
            size_t i = 0, j = 0;
            while (i < nd && dv[i] != d)
                i++;
            while (j < nm && mv[j] != m)
                j++;
            if (i == nd || j == nm)
                continue;
            double f = rp_metric(R, u, "rev.skeleton_formed");
            if (isfinite(f)) {
                sum[j * nd + i] += f;
                cnt[j * nd + i] += 1;
            }
            rule[j * nd + i] = rp_metric(R, u, "rev.rule_satisfied");
        }
        for (size_t i = 0; i < nd; i++) {
            snprintf(xl[i], sizeof xl[0], "%g", dv[i]);
            xlp[i] = xl[i];
        }
        for (size_t j = 0; j < nm; j++) {
            rp_mass_label(mv[j], yl[j], sizeof yl[0]);
            ylp[j] = yl[j];
        }
        for (size_t c = 0; c < nd * nm; c++) {
            v[c] = cnt[c] > 0 ? (sum[c] / cnt[c] >= 0.5 ? 1 : 0) : NAN;
            snprintf(text[c], sizeof text[0], "%s",
                     cnt[c] == 0                          ? ""
                     : isfinite(rule[c]) && rule[c] > 0.5 ? "rule holds"
                                                          : "-");
            tp[c] = text[c];
        }
        char t[160];
        snprintf(t, sizeof t, "REV map: %s", soils[s]);
        io_plot *pl = io_plot_create(t, "cylinder diameter / D_max", "sample mass");
        if (!pl || io_plot_map(pl, nd, xlp, nm, ylp, v, tp, "no skeleton", "skeleton formed")) {
            io_plot_destroy(pl);
            return core_error_set(R->err, CORE_ENOMEM, "out of memory");
        }
        if (!any++)
            core_buf_puts(&R->html,
                          "<h2>Representative elementary volume</h2>\n<p>A cell is green when "
                          "the SFT's height reached a plateau before the last step (the "
                          "skeleton formed); \"rule holds\" marks the cells where the mass and "
                          "diameter satisfy the REV rule of eqs. 4.3/4.4.</p>\n");
        rc = rp_figure(R, pl, "rev-map",
                       "REV map: skeleton formation over sample mass and "
                       "cylinder diameter (thesis 4.3.3, Figs. 4.8-4.13).");
    }
    return rc;
}
