/*
 * fig_tradeoff.c - the report's speed against accuracy (jobs/tradeoff.yaml):
 * a table of the runs that cheapen a fidelity knob, their cost and errors
 * against their reference run, and a chart of cost against error.
 */
#include "report_int.h"
#include "psd.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

/* The speed/accuracy trade (jobs/tradeoff.yaml): runs labelled by
 * tradeoff.knob, each compared with the run whose knob is its
 * tradeoff.reference: cost (wall s, particle-steps) against the relative
 * error of bed height, porosity, ANNP of the last step, and the C_H and COV
 * differences (percentage points). */
static double last_step_metric(report *R, const rrun *u, const char *what)
{
    double v = NAN;
    for (int k = 1; k <= PSD_MAX_FRACTIONS; k++) {
        char name[64];
        snprintf(name, sizeof name, "step%d.%s", k, what);
        double x = rp_metric(R, u, name);
        if (!isfinite(x))
            break;
        v = x;
    }
    return v;
}

static double particle_steps(report *R, const rrun *u)
{
    return rp_run_value(R, "particle-steps",
                        "SELECT sum(value) FROM metrics WHERE run_id = ?1 AND name GLOB "
                        "'step*.particle_steps'",
                        u, NULL);
}

enum { NTR = 5 };
static const char *const kTrName[NTR] = {"bed height", "porosity", "ANNP", "C_H", "COV of C_H"};

static void tr_values(report *R, const rrun *u, double v[NTR])
{
    v[0] = last_step_metric(R, u, "bed_height");
    v[1] = rp_metric(R, u, "porosity");
    v[2] = last_step_metric(R, u, "annp");
    v[3] = rp_metric(R, u, "ch");
    v[4] = rp_metric(R, u, "ch_cov");
}

/* Relative error (%) for the first three, difference in points for C_H and
 * its COV (already percentages). */
static double tr_error(int k, double v, double ref)
{
    if (!isfinite(v) || !isfinite(ref))
        return NAN;
    if (k >= 3)
        return v - ref;
    return ref != 0 ? 100.0 * (v - ref) / fabs(ref) : NAN;
}

int rp_section_tradeoff(report *R)
{
    int n = 0;
    for (size_t r = 0; r < R->nrun; r++)
        n += rp_knob(&R->run[r], "tradeoff.knob") != NULL;
    if (!n)
        return CORE_OK;
    core_buf_puts(&R->html,
                  "<h2>Speed against accuracy</h2>\n<p>Each run cheapens one fidelity knob; "
                  "errors are against its reference run: relative (%) for bed height, porosity "
                  "and ANNP of the last step, in percentage points for C_H and its COV. Cost: "
                  "wall seconds (noisy on a shared machine) and particle-steps (particles x time "
                  "steps, summed over the SFT steps; deterministic), the ratio and the chart use "
                  "particle-steps.</p>\n<table><tr><th>knob</th><th>reference</th><th>status</th>"
                  "<th>wall (s)</th><th>particle-steps</th><th>particle-steps / reference</th>");
    for (int k = 0; k < NTR; k++)
        core_buf_printf(&R->html, "<th>%s %s</th>", kTrName[k], k >= 3 ? "(points)" : "(%)");
    core_buf_puts(&R->html, "</tr>\n");
    io_plot *pl = io_plot_create("Cost against error", "particle-steps / reference",
                                 "largest |error| (% or points)");
    if (!pl)
        return core_error_set(R->err, CORE_ENOMEM, "out of memory");
    io_plot_logx(pl, 1);
    int npts = 0;
    for (size_t r = 0; r < R->nrun; r++) {
        const rrun *u = &R->run[r];
        const char *kn = rp_knob(u, "tradeoff.knob"), *rn = rp_knob(u, "tradeoff.reference");
        if (!kn)
            continue;
        const rrun *ref = NULL;
        for (size_t q = 0; q < R->nrun && rn; q++) {
            const char *k2 = rp_knob(&R->run[q], "tradeoff.knob");
            if (k2 && strcmp(k2, rn) == 0)
                ref = &R->run[q];
        }
        double v[NTR], vr[NTR];
        tr_values(R, u, v);
        if (ref)
            tr_values(R, ref, vr);
        double ps = particle_steps(R, u);
        core_buf_puts(&R->html, "<tr><td>");
        core_buf_puts_xml(&R->html, kn);
        core_buf_puts(&R->html, "</td><td>");
        core_buf_puts_xml(&R->html, rn ? rn : "");
        core_buf_printf(&R->html, "</td><td class=\"%s\"", u->status);
        if (u->error[0]) {
            core_buf_puts(&R->html, " title=\"");
            core_buf_puts_xml(&R->html, u->error);
            core_buf_puts(&R->html, "\"");
        }
        core_buf_printf(&R->html, ">%s</td>", u->status);
        /* Cost by particle-steps: deterministic, unlike the wall time of a
         * shared machine. */
        double ps_ref = ref ? particle_steps(R, ref) : NAN;
        double ratio = isfinite(ps) && ps_ref > 0 ? ps / ps_ref : NAN;
        if (isfinite(u->wall_s))
            core_buf_printf(&R->html, "<td>%.1f</td>", u->wall_s);
        else
            core_buf_puts(&R->html, "<td></td>");
        if (isfinite(ps))
            core_buf_printf(&R->html, "<td>%.3g</td>", ps);
        else
            core_buf_puts(&R->html, "<td></td>");
        if (isfinite(ratio))
            core_buf_printf(&R->html, "<td>%.3g</td>", ratio);
        else
            core_buf_puts(&R->html, "<td></td>");
        double worst = 0;
        int any = 0;
        for (int k = 0; k < NTR; k++) {
            double e = ref && strcmp(u->status, "done") == 0 ? tr_error(k, v[k], vr[k]) : NAN;
            if (isfinite(e)) {
                core_buf_printf(&R->html, "<td>%+.2f</td>", e);
                worst = fmax(worst, fabs(e));
                any = 1;
            } else {
                core_buf_puts(&R->html, "<td></td>");
            }
        }
        core_buf_puts(&R->html, "</tr>\n");
        if (any && isfinite(ratio) && ref != u) {
            io_plot_xy(pl, kn, 1, &ratio, &worst, IO_PLOT_MARKERS);
            npts++;
        }
    }
    core_buf_puts(&R->html, "</table>\n");
    if (!npts) {
        io_plot_destroy(pl);
        return CORE_OK;
    }
    return rp_figure(
        R, pl, "tradeoff",
        "The cost of each cheapened run relative to its reference against its largest "
        "error over bed height, porosity, ANNP, C_H and COV of C_H (docs/FIDELITY.md).");
}
