/*
 * report_sft_lab.c - the report's section on sequential fill tests with
 * laboratory data (sft.lab, e.g. PSD1's Tables A.2-A.5): per cell of runs
 * that differ only in their seed, the simulated height of every step as
 * mean +- sd over the seeds against the laboratory's tests, its error, the
 * calibration and held-out RMS (sft.calibrate_steps), whether the mean lies
 * in the laboratory's range widened by 3 % of its mean, the separation
 * point by the plateau rule per seed and over the seeds (95 % one-sided,
 * pack_sft_separation_seeds), and the porosity of each step; and a figure
 * per cell, the simulated mean +- sd with the laboratory's curves.
 */
#include "report_int.h"

#include "pack.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define LAB_MAX_STEPS PSD_MAX_FRACTIONS
#define LAB_MAX_SEEDS 64

typedef struct lab_cell {
    size_t first; /* a run of the cell, for its parameters */
    char label[512];
    size_t nseeds, nsteps;
    double h[LAB_MAX_SEEDS][LAB_MAX_STEPS]; /* m */
    double n[LAB_MAX_SEEDS][LAB_MAX_STEPS]; /* porosity */
    size_t plateau[LAB_MAX_SEEDS];          /* 0: undetermined */
    double lab_min[LAB_MAX_STEPS], lab_max[LAB_MAX_STEPS], lab_mean[LAB_MAX_STEPS];
    double lab_n[LAB_MAX_STEPS];
} lab_cell;

static void cell_label(const char *label, char *out, size_t size)
{
    /* the run's label without its seed */
    char tmp[512];
    snprintf(tmp, sizeof tmp, "%s", label);
    out[0] = 0;
    size_t at = 0;
    for (char *tok = strtok(tmp, ","); tok; tok = strtok(NULL, ",")) {
        while (*tok == ' ')
            tok++;
        if (strncmp(tok, "seed=", 5) == 0)
            continue;
        at += (size_t)snprintf(out + at, at < size ? size - at : 0, "%s%s", at ? ", " : "", tok);
    }
    if (!out[0])
        snprintf(out, size, "all runs");
}

static double mean_of(const double *v, size_t n, double *sd)
{
    double s = 0, q = 0;
    size_t m = 0;
    for (size_t i = 0; i < n; i++)
        if (isfinite(v[i])) {
            s += v[i];
            m++;
        }
    double mu = m ? s / (double)m : NAN;
    for (size_t i = 0; i < n; i++)
        if (isfinite(v[i]))
            q += (v[i] - mu) * (v[i] - mu);
    *sd = m > 1 ? sqrt(q / (double)(m - 1)) : NAN;
    return mu;
}

int rp_sft_lab(report *R)
{
    static const char *const kSql =
        "SELECT h.row, h.value, n.value, lo.value, hi.value FROM cells h "
        "LEFT JOIN cells n ON n.run_id = h.run_id AND n.tbl = h.tbl AND n.row = h.row AND "
        "n.col = 'porosity' "
        "LEFT JOIN cells lo ON lo.run_id = h.run_id AND lo.tbl = h.tbl AND lo.row = h.row AND "
        "lo.col = 'lab_min' "
        "LEFT JOIN cells hi ON hi.run_id = h.run_id AND hi.tbl = h.tbl AND hi.row = h.row AND "
        "hi.col = 'lab_max' "
        "WHERE h.run_id = ?1 AND h.tbl = 'sft_steps' AND h.col = 'height' ORDER BY h.row";
    static const char *const kSqlLab =
        "SELECT h.row, m.value, p.value FROM cells h "
        "LEFT JOIN cells m ON m.run_id = h.run_id AND m.tbl = h.tbl AND m.row = h.row AND "
        "m.col = 'measured_height' "
        "LEFT JOIN cells p ON p.run_id = h.run_id AND p.tbl = h.tbl AND p.row = h.row AND "
        "p.col = 'porosity_lab' "
        "WHERE h.run_id = ?1 AND h.tbl = 'sft_steps' AND h.col = 'height' ORDER BY h.row";
    int rc = CORE_OK;
    lab_cell *cells = NULL;
    size_t ncell = 0;
    rows rw = {0, 0, NULL}, rl = {0, 0, NULL};
    for (size_t r = 0; r < R->nrun && !rc; r++) {
        const rrun *u = &R->run[r];
        if (strcmp(u->status, "done") != 0 || !io_path_get(io_doc_root(u->doc), "sft.lab"))
            continue;
        if ((rc = rp_query_rows(R, kSql, u, &rw)))
            break;
        if (rw.n == 0 || !isfinite(rw.v[0][3]))
            continue;
        size_t c = 0;
        while (c < ncell && strcmp(R->run[cells[c].first].cell, u->cell) != 0)
            c++;
        if (c == ncell) {
            lab_cell *nc = realloc(cells, (ncell + 1) * sizeof *nc);
            if (!nc) {
                rc = core_error_set(R->err, CORE_ENOMEM, "out of memory");
                break;
            }
            cells = nc;
            memset(&cells[c], 0, sizeof cells[c]);
            cells[c].first = r;
            cell_label(u->label, cells[c].label, sizeof cells[c].label);
            ncell++;
            if ((rc = rp_query_rows(R, kSqlLab, u, &rl)))
                break;
            for (size_t k = 0; k < rl.n && k < LAB_MAX_STEPS; k++) {
                cells[c].lab_mean[k] = rl.v[k][1];
                cells[c].lab_n[k] = rl.v[k][2];
                cells[c].lab_min[k] = rw.n > k ? rw.v[k][3] : NAN;
                cells[c].lab_max[k] = rw.n > k ? rw.v[k][4] : NAN;
            }
        }
        lab_cell *L = &cells[c];
        if (L->nseeds >= LAB_MAX_SEEDS)
            continue;
        size_t s = L->nseeds++;
        size_t n = rw.n < LAB_MAX_STEPS ? rw.n : LAB_MAX_STEPS;
        if (s == 0 || n < L->nsteps)
            L->nsteps = n;
        for (size_t k = 0; k < n; k++) {
            L->h[s][k] = rw.v[k][1];
            L->n[s][k] = rw.v[k][2];
        }
        double pl = rp_metric(R, u, "separation.plateau");
        L->plateau[s] = isfinite(pl) ? (size_t)pl : 0;
    }
    if (rc || ncell == 0)
        goto out;

    const io_node *p0 = io_doc_root(R->run[cells[0].first].doc);
    size_t ncal = (size_t)io_num(io_path_get(p0, "sft.calibrate_steps"), 0);
    core_buf *b = &R->html;
    core_buf_puts(b, "<h2>Sequential fill tests against the laboratory</h2>\n<p>Per cell of runs "
                     "that differ only in their seed: the height of every step as mean &plusmn; sd "
                     "over the seeds (cm) and its error against the laboratory's mean (%); ");
    if (ncal)
        core_buf_printf(b, "steps 1..%zu are the calibration set, the later ones held out; ", ncal);
    core_buf_puts(b, "&#10003; where the mean lies in the laboratory's range widened by 3 % of its "
                     "mean. D<sub>s</sub>: the plateau rule per seed (how many seeds give each "
                     "skeleton, u: undetermined) and over the seeds (a step is fill when the upper "
                     "95 % bound of its mean lift is below the tolerance).</p>\n<table><tr><th>cell"
                     "</th><th>seeds</th>");
    size_t nst = 0;
    for (size_t c = 0; c < ncell; c++)
        nst = cells[c].nsteps > nst ? cells[c].nsteps : nst;
    for (size_t k = 0; k < nst; k++)
        core_buf_printf(b, "<th>F1..F%zu</th>", k + 1);
    core_buf_puts(b, "<th>RMS all (%)</th>");
    if (ncal)
        core_buf_puts(b, "<th>RMS calibration (%)</th><th>RMS held out (%)</th>");
    core_buf_puts(b, "<th>D<sub>s</sub> per seed</th><th>D<sub>s</sub> over seeds</th>"
                     "<th>porosity F1..F2 (lab)</th></tr>\n");
    /* the laboratory row */
    core_buf_puts(b, "<tr><td>laboratory (mean, range)</td><td></td>");
    for (size_t k = 0; k < nst; k++)
        core_buf_printf(b, "<td>%.2f (%.2f&ndash;%.2f)</td>", 100 * cells[0].lab_mean[k],
                        100 * cells[0].lab_min[k], 100 * cells[0].lab_max[k]);
    core_buf_printf(b, "<td></td>%s<td></td><td></td><td>%.3f</td></tr>\n",
                    ncal ? "<td></td><td></td>" : "", cells[0].lab_n[1]);
    for (size_t c = 0; c < ncell && !rc; c++) {
        lab_cell *L = &cells[c];
        core_buf_puts(b, "<tr><td>");
        rp_esc(b, L->label);
        core_buf_printf(b, "</td><td>%zu</td>", L->nseeds);
        double sq = 0, sqc = 0, sqh = 0;
        size_t na = 0, nc = 0, nh = 0;
        for (size_t k = 0; k < nst; k++) {
            if (k >= L->nsteps) {
                core_buf_puts(b, "<td>-</td>");
                continue;
            }
            double v[LAB_MAX_SEEDS], sd;
            for (size_t s = 0; s < L->nseeds; s++)
                v[s] = L->h[s][k];
            double mu = mean_of(v, L->nseeds, &sd), lm = L->lab_mean[k];
            double e = (mu - lm) / lm;
            int in = mu >= L->lab_min[k] - 0.03 * lm && mu <= L->lab_max[k] + 0.03 * lm;
            core_buf_printf(b, "<td>%.2f &plusmn; %.2f (%+.1f)%s</td>", 100 * mu, 100 * sd, 100 * e,
                            in ? " &#10003;" : "");
            sq += e * e;
            na++;
            if (ncal && k < ncal) {
                sqc += e * e;
                nc++;
            } else if (ncal) {
                sqh += e * e;
                nh++;
            }
        }
        core_buf_printf(b, "<td>%.2f</td>", na ? 100 * sqrt(sq / (double)na) : NAN);
        if (ncal)
            core_buf_printf(b, "<td>%.2f</td><td>%.2f</td>",
                            nc ? 100 * sqrt(sqc / (double)nc) : NAN,
                            nh ? 100 * sqrt(sqh / (double)nh) : NAN);
        /* D_s per seed */
        size_t count[LAB_MAX_STEPS + 1] = {0};
        for (size_t s = 0; s < L->nseeds; s++)
            count[L->plateau[s] <= LAB_MAX_STEPS ? L->plateau[s] : 0]++;
        core_buf_puts(b, "<td>");
        int first = 1;
        for (size_t k = 1; k <= LAB_MAX_STEPS; k++)
            if (count[k]) {
                core_buf_printf(b, "%sF%zu: %zu", first ? "" : ", ", k, count[k]);
                first = 0;
            }
        if (count[0])
            core_buf_printf(b, "%su: %zu", first ? "" : ", ", count[0]);
        core_buf_puts(b, "</td>");
        /* over the seeds */
        double tol =
            io_num(io_path_get(io_doc_root(R->run[L->first].doc), "sft.plateau_tolerance"), 0.02);
        pack_sft_seed_rule sr;
        core_error e2;
        core_error_clear(&e2);
        double hh[LAB_MAX_SEEDS * LAB_MAX_STEPS];
        for (size_t s = 0; s < L->nseeds; s++)
            for (size_t k = 0; k < L->nsteps; k++)
                hh[s * L->nsteps + k] = L->h[s][k];
        if (pack_sft_separation_seeds(hh, L->nseeds, L->nsteps, tol, 0.95, &sr, &e2) == CORE_OK &&
            sr.skeleton)
            core_buf_printf(b, "<td>F1..F%zu</td>", sr.skeleton);
        else
            core_buf_puts(b, "<td>undetermined</td>");
        double v2[LAB_MAX_SEEDS], sd2;
        for (size_t s = 0; s < L->nseeds; s++)
            v2[s] = L->nsteps > 1 ? L->n[s][1] : NAN;
        double m2 = mean_of(v2, L->nseeds, &sd2);
        core_buf_printf(b, "<td>%.3f &plusmn; %.3f</td></tr>\n", m2, sd2);
    }
    core_buf_puts(b, "</table>\n");
    /* a figure per cell */
    for (size_t c = 0; c < ncell && !rc; c++) {
        lab_cell *L = &cells[c];
        char title[600];
        snprintf(title, sizeof title, "SFT against the laboratory: %s", L->label);
        io_plot *pl = io_plot_create(title, "step (fractions F1..Fk)", "height (cm)");
        if (!pl) {
            rc = core_error_set(R->err, CORE_ENOMEM, "out of memory");
            break;
        }
        double x[LAB_MAX_STEPS], y[LAB_MAX_STEPS], e[LAB_MAX_STEPS];
        for (size_t k = 0; k < L->nsteps; k++) {
            double v[LAB_MAX_SEEDS];
            for (size_t s = 0; s < L->nseeds; s++)
                v[s] = 100 * L->h[s][k];
            x[k] = (double)(k + 1);
            y[k] = mean_of(v, L->nseeds, &e[k]);
        }
        char name[64];
        snprintf(name, sizeof name, "simulated, mean +- sd of %zu seeds", L->nseeds);
        io_plot_xy_err(pl, name, L->nsteps, x, y, e, IO_PLOT_LINES | IO_PLOT_MARKERS);
        const io_node *lab = io_path_get(io_doc_root(R->run[L->first].doc), "sft.lab");
        for (size_t t = 0; lab && t < lab->count; t++) {
            const io_node *hc = io_map_get(lab->items[t], "height_cm");
            if (!hc || hc->kind != IO_SEQ)
                continue;
            size_t n = hc->count < L->nsteps ? hc->count : L->nsteps;
            for (size_t k = 0; k < n; k++)
                y[k] = io_num(hc->items[k], NAN);
            char ln[128];
            snprintf(ln, sizeof ln, "laboratory %s", io_str(io_map_get(lab->items[t], "name"), ""));
            io_plot_xy(pl, ln, n, x, y, IO_PLOT_MARKERS);
        }
        rc = rp_figure(R, pl, "sft-lab",
                       "Simulated height per step (mean and standard deviation over the seeds) "
                       "against the laboratory's tests.");
    }
out:
    free(rw.v);
    free(rl.v);
    free(cells);
    return rc;
}
