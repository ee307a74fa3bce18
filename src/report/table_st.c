/*
 * table_st.c - the report's suffusion tests (jobs/st-validation.yaml):
 * predicted against measured, per case.
 */
#include "report_int.h"
#include "psd.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* The suffusion-test cases (jobs/st-validation.yaml, thesis 6.4): per case
 * the measured COV of C_H over the layers (Table 6.3) beside the simulated
 * one, both ranked (1 = most homogeneous), and the fractions the packing
 * model calls suffusive / mobile beside those seen to move. */
typedef struct st_frac {
    size_t n;
    char name[PSD_MAX_FRACTIONS][32];
    double suff[PSD_MAX_FRACTIONS], mob[PSD_MAX_FRACTIONS], moved[PSD_MAX_FRACTIONS];
} st_frac;

static int on_st_frac(void *ctx, int ncol, const char *const *names, const io_value *v)
{
    (void)names;
    st_frac *f = ctx;
    if (ncol < 4 || f->n >= PSD_MAX_FRACTIONS)
        return 0;
    snprintf(f->name[f->n], sizeof f->name[0], "%s", v[0].s ? v[0].s : "?");
    f->suff[f->n] = v[1].type == IO_VAL_NULL ? NAN : v[1].d;
    f->mob[f->n] = v[2].type == IO_VAL_NULL ? NAN : v[2].d;
    f->moved[f->n] = v[3].type == IO_VAL_NULL ? NAN : v[3].d;
    f->n++;
    return 0;
}

static void frac_list(core_buf *b, const st_frac *f, const double *flag)
{
    int any = 0;
    for (size_t k = 0; k < f->n; k++)
        if (isfinite(flag[k]) && flag[k] > 0.5) {
            core_buf_printf(b, "%s%s", any ? ", " : "", f->name[k]);
            any = 1;
        }
    if (!any)
        core_buf_puts(b, "none");
}

static int rank_of(const double *v, size_t n, size_t i)
{
    if (!isfinite(v[i]))
        return 0;
    int r = 1;
    for (size_t k = 0; k < n; k++)
        r += isfinite(v[k]) && v[k] < v[i];
    return r;
}

/* Over the seeds: per case (in the order the runs first give it) the number
 * of runs with a simulated COV, their mean and its 95 % interval (Student t),
 * and the ranks of the means and of the measured values among the cases.
 * Written only when some case has two or more such runs (jobs/st-seeds.yaml):
 * one seed is no ranking (issue 14). */
#define ST_MAX_CASES 32
static void seeds_table(report *R, const double *meas, const double *sim)
{
    const char *name[ST_MAX_CASES], *prep[ST_MAX_CASES];
    double sum[ST_MAX_CASES] = {0}, sq[ST_MAX_CASES] = {0}, lab[ST_MAX_CASES];
    double mean[ST_MAX_CASES], half[ST_MAX_CASES];
    int n[ST_MAX_CASES] = {0}, nc = 0, many = 0;
    for (size_t r = 0; r < R->nrun; r++) {
        const char *cs = rp_knob(&R->run[r], "st.case");
        if (!cs)
            continue;
        int c = 0;
        while (c < nc && strcmp(name[c], cs) != 0)
            c++;
        if (c == nc) {
            if (nc == ST_MAX_CASES)
                continue;
            name[nc] = cs;
            prep[nc] = rp_knob(&R->run[r], "st.preparation");
            lab[nc] = meas[r];
            nc++;
        }
        if (isfinite(sim[r])) {
            sum[c] += sim[r];
            sq[c] += sim[r] * sim[r];
            n[c]++;
        }
        many |= n[c] > 1;
    }
    if (!many)
        return;
    for (int c = 0; c < nc; c++) {
        mean[c] = n[c] ? sum[c] / n[c] : NAN;
        double var = n[c] > 1 ? (sq[c] - sum[c] * sum[c] / n[c]) / (n[c] - 1) : NAN;
        half[c] = n[c] > 1 ? core_t_quantile(0.975, (double)(n[c] - 1)) * sqrt(var > 0 ? var : 0) /
                                 sqrt((double)n[c])
                           : NAN;
    }
    core_buf_puts(&R->html,
                  "<p>Over the seeds, per case: the mean COV of C_H of the simulated samples "
                  "with its 95 % interval (Student t) and the rank of the means, beside the "
                  "laboratory's value and its rank. Two cases whose intervals overlap are not "
                  "told apart by these seeds (scripts/st-seeds.py gives Welch's test per "
                  "pair).</p>\n<table><tr><th>case</th><th>preparation</th><th>seeds</th>"
                  "<th>COV C_H measured (%)</th><th>rank</th><th>COV C_H simulated, mean "
                  "(%)</th><th>95 % interval</th><th>rank</th></tr>\n");
    for (int c = 0; c < nc; c++) {
        core_buf_puts(&R->html, "<tr><td>");
        core_buf_puts_xml(&R->html, name[c]);
        core_buf_puts(&R->html, "</td><td>");
        core_buf_puts_xml(&R->html, prep[c] ? prep[c] : "");
        core_buf_printf(&R->html, "</td><td>%d</td>", n[c]);
        if (isfinite(lab[c]))
            core_buf_printf(&R->html, "<td>%.2f</td><td>%d</td>", lab[c],
                            rank_of(lab, (size_t)nc, (size_t)c));
        else
            core_buf_puts(&R->html, "<td></td><td></td>");
        if (isfinite(mean[c]))
            core_buf_printf(&R->html, "<td>%.2f</td>", mean[c]);
        else
            core_buf_puts(&R->html, "<td></td>");
        if (isfinite(half[c]))
            core_buf_printf(&R->html, "<td>%.2f - %.2f</td>", mean[c] - half[c], mean[c] + half[c]);
        else
            core_buf_puts(&R->html, "<td></td>");
        if (isfinite(mean[c]))
            core_buf_printf(&R->html, "<td>%d</td></tr>\n", rank_of(mean, (size_t)nc, (size_t)c));
        else
            core_buf_puts(&R->html, "<td></td></tr>\n");
    }
    core_buf_puts(&R->html, "</table>\n");
}

int rp_section_st(report *R)
{
    static const char *const kFracSql =
        "SELECT f.text, s.value, m.value, v.value FROM cells f "
        "LEFT JOIN cells s ON s.run_id = f.run_id AND s.tbl = f.tbl AND s.row = f.row AND "
        "s.col = 'predicted_suffusive' "
        "LEFT JOIN cells m ON m.run_id = f.run_id AND m.tbl = f.tbl AND m.row = f.row AND "
        "m.col = 'predicted_mobile' "
        "LEFT JOIN cells v ON v.run_id = f.run_id AND v.tbl = f.tbl AND v.row = f.row AND "
        "v.col = 'measured_moved' "
        "WHERE f.run_id = ?1 AND f.tbl = 'st_fractions' AND f.col = 'fraction' ORDER BY f.row";
    size_t n = 0;
    for (size_t r = 0; r < R->nrun; r++)
        n += rp_knob(&R->run[r], "st.case") != NULL;
    if (!n)
        return CORE_OK;
    double *meas = calloc(R->nrun, sizeof *meas), *sim = calloc(R->nrun, sizeof *sim);
    if (!meas || !sim) {
        free(meas);
        free(sim);
        return core_error_set(R->err, CORE_ENOMEM, "out of memory");
    }
    for (size_t r = 0; r < R->nrun; r++) {
        int is = rp_knob(&R->run[r], "st.case") != NULL;
        meas[r] = is ? rp_metric(R, &R->run[r], "st.ch_cov_measured") : NAN;
        sim[r] = is ? rp_metric(R, &R->run[r], "st.ch_cov_simulated") : NAN;
    }
    core_buf_puts(&R->html,
                  "<h2>Suffusion tests: predicted against measured</h2>\n<p>Per suffusion test "
                  "(thesis 6.4, Tables 6.3-6.5): the COV of C_H over the layers measured on the "
                  "laboratory sample beside that of a simulated sample made with the same "
                  "preparation, each ranked (1 = most homogeneous); and the fractions the "
                  "packing model calls suffusive and mobile beside those seen to move "
                  "(Figs. 6.21-6.22).</p>\n<table><tr><th>case</th><th>preparation</th>"
                  "<th>status</th><th>COV C_H measured (%)</th><th>rank</th>"
                  "<th>COV C_H simulated (%)</th><th>rank</th><th>verdict</th>"
                  "<th>predicted suffusive</th><th>predicted mobile</th><th>moved in the test</th>"
                  "<th>washout measured (%)</th></tr>\n");
    int rc = CORE_OK;
    for (size_t r = 0; r < R->nrun && !rc; r++) {
        const rrun *u = &R->run[r];
        const char *cs = rp_knob(u, "st.case");
        if (!cs)
            continue;
        st_frac f;
        f.n = 0;
        const char *p[1] = {u->id};
        if ((rc = io_store_query(R->st, kFracSql, 1, p, on_st_frac, &f, R->err)))
            break;
        core_buf_puts(&R->html, "<tr><td>");
        core_buf_puts_xml(&R->html, cs);
        core_buf_puts(&R->html, "</td><td>");
        core_buf_puts_xml(&R->html,
                          rp_knob(u, "st.preparation") ? rp_knob(u, "st.preparation") : "");
        core_buf_printf(&R->html, "</td><td class=\"%s\">%s</td>", u->status, u->status);
        if (isfinite(meas[r]))
            core_buf_printf(&R->html, "<td>%.2f</td><td>%d</td>", meas[r],
                            rank_of(meas, R->nrun, r));
        else
            core_buf_puts(&R->html, "<td></td><td></td>");
        if (isfinite(sim[r]))
            core_buf_printf(&R->html, "<td>%.2f</td><td>%d</td>", sim[r], rank_of(sim, R->nrun, r));
        else
            core_buf_puts(&R->html, "<td></td><td></td>");
        double v = rp_metric(R, u, "packing_model.verdict");
        core_buf_printf(&R->html, "<td>%s</td><td>",
                        isfinite(v) ? psd_verdict_name((psd_verdict)(int)v) : "");
        frac_list(&R->html, &f, f.suff);
        core_buf_puts(&R->html, "</td><td>");
        frac_list(&R->html, &f, f.mob);
        core_buf_puts(&R->html, "</td><td>");
        int known = 0;
        for (size_t k = 0; k < f.n; k++)
            known |= isfinite(f.moved[k]);
        if (known)
            frac_list(&R->html, &f, f.moved);
        double w = rp_metric(R, u, "st.washout_measured");
        core_buf_puts(&R->html, "</td><td>");
        if (isfinite(w))
            core_buf_printf(&R->html, "%.2f", w);
        core_buf_puts(&R->html, "</td></tr>\n");
    }
    core_buf_puts(&R->html, "</table>\n");
    if (!rc)
        seeds_table(R, meas, sim);
    free(meas);
    free(sim);
    return rc;
}
