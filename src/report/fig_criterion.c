/*
 * fig_criterion.c - the report's internal stability: the Delta R_A bars of
 * the packing-model criterion (Fig. 6.10) and its verdict, per soil.
 */
#include "report_int.h"
#include "psd.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

typedef struct pm_rows {
    size_t n;
    char frac[PSD_MAX_FRACTIONS][32];
    double dra[PSD_MAX_FRACTIONS];
    int suff[PSD_MAX_FRACTIONS];
} pm_rows;

static int on_pm(void *ctx, int ncol, const char *const *names, const io_value *v)
{
    (void)names;
    pm_rows *p = ctx;
    if (ncol < 3 || p->n >= PSD_MAX_FRACTIONS)
        return 0;
    snprintf(p->frac[p->n], sizeof p->frac[0], "%s", v[0].s ? v[0].s : "?");
    p->dra[p->n] = v[1].type == IO_VAL_NULL ? NAN : v[1].d;
    p->suff[p->n] = v[2].type != IO_VAL_NULL && v[2].d > 0.5;
    p->n++;
    return 0;
}

int rp_section_criterion(report *R)
{
    static const char *const kSql =
        "SELECT f.text, d.value, s.value FROM cells f "
        "JOIN cells d ON d.run_id = f.run_id AND d.tbl = f.tbl AND d.row = f.row AND "
        "d.col = 'delta_ra_percent' "
        "LEFT JOIN cells s ON s.run_id = f.run_id AND s.tbl = f.tbl AND s.row = f.row AND "
        "s.col = 'suffusive' "
        "WHERE f.run_id = ?1 AND f.tbl = 'packing_model' AND f.col = 'fraction' ORDER BY f.row";
    char seen[16][64];
    int nseen = 0, rc = CORE_OK;
    for (size_t r = 0; r < R->nrun && nseen < 16 && !rc; r++) {
        const rrun *u = &R->run[r];
        int dup = 0;
        for (int k = 0; k < nseen; k++)
            dup |= strcmp(seen[k], u->soil) == 0;
        if (dup)
            continue;
        pm_rows pm;
        pm.n = 0;
        const char *p[1] = {u->id};
        if ((rc = io_store_query(R->st, kSql, 1, p, on_pm, &pm, R->err)))
            break;
        if (!pm.n)
            continue;
        if (!nseen)
            core_buf_puts(&R->html, "<h2>Internal stability</h2>\n");
        snprintf(seen[nseen++], sizeof seen[0], "%s", u->soil);
        const char *lab[PSD_MAX_FRACTIONS];
        char lb[PSD_MAX_FRACTIONS][40];
        for (size_t k = 0; k < pm.n; k++) {
            snprintf(lb[k], sizeof lb[0], "%s%s", pm.frac[k], pm.suff[k] ? "*" : "");
            lab[k] = lb[k];
        }
        char t[160];
        snprintf(t, sizeof t, "Packing-model criterion: %s", u->soil);
        io_plot *pl = io_plot_create(t, "fraction (* suffusive)", "Delta R_A (%)");
        if (!pl || io_plot_bars(pl, pm.n, lab, pm.dra)) {
            io_plot_destroy(pl);
            return core_error_set(R->err, CORE_ENOMEM, "out of memory");
        }
        double v = rp_metric(R, u, "packing_model.verdict");
        double sm = rp_metric(R, u, "packing_model.suffusive_mass");
        core_buf_printf(&R->html, "<p>%s: packing-model verdict <b>%s</b>", u->soil,
                        isfinite(v) ? psd_verdict_name((psd_verdict)(int)v) : "not computed");
        if (isfinite(sm))
            core_buf_printf(&R->html, ", suffusive mass %.1f %%", sm);
        core_buf_puts(&R->html, ".</p>\n");
        rc = rp_figure(R, pl, "criterion",
                       "Delta R_A per fraction (section 6.3, like Fig. 6.10): the difference "
                       "between the soil's and the ideal homogeneous internally stable packing's "
                       "reserved areas; fractions marked * are suffusive.");
    }
    return rc;
}
