/*
 * sft_lab.c - the report's section on sequential fill tests with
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

static int on_raw_text(void *ctx, int ncol, const char *const *names, const io_value *v)
{
    (void)names;
    if (ncol >= 1 && v[0].s)
        core_buf_puts(ctx, v[0].s);
    return 0;
}

/* A node in a line: a scalar as text, a mapping as its leaves, path=value
 * (prefix: the path so far, "" at the top). */
static size_t compact_at(const io_node *n, const char *prefix, char *out, size_t size)
{
    size_t at = 0;
    if (!n)
        return (size_t)snprintf(out, size, "-");
    if (n->kind == IO_MAP) {
        for (size_t i = 0; i < n->count; i++) {
            char p[200];
            snprintf(p, sizeof p, "%s%s%s", prefix, prefix[0] ? "." : "", n->pairs[i].key->str);
            if (at)
                at += (size_t)snprintf(out + at, at < size ? size - at : 0, " ");
            if (n->pairs[i].value->kind == IO_MAP)
                at += compact_at(n->pairs[i].value, p, out + at, at < size ? size - at : 0);
            else {
                at += (size_t)snprintf(out + at, at < size ? size - at : 0, "%s=", p);
                at += compact_at(n->pairs[i].value, "", out + at, at < size ? size - at : 0);
            }
        }
        return at;
    }
    char v[160];
    rp_scalar_text(n, v, sizeof v);
    return (size_t)snprintf(out, size, "%s", v);
}

static size_t compact(const io_node *n, char *out, size_t size)
{
    return compact_at(n, "", out, size);
}

/* Does the run's value b hold everything the sweep's value a sets? */
static int subset(const io_node *a, const io_node *b)
{
    if (!a || !b)
        return 0;
    if (a->kind == IO_MAP) {
        if (b->kind != IO_MAP)
            return 0;
        for (size_t q = 0; q < a->count; q++)
            if (!subset(a->pairs[q].value, io_map_get(b, a->pairs[q].key->str)))
                return 0;
        return 1;
    }
    char x[160], y[160];
    compact(a, x, sizeof x);
    compact(b, y, sizeof y);
    return strcmp(x, y) == 0;
}

/* The cell's label: the values of the study's swept parameters but the seed
 * (the job text in the database says which), else the run's label without
 * its seed. */
static void cell_label(report *R, const rrun *u, const io_node *sweep, char *out, size_t size)
{
    size_t at = 0;
    out[0] = 0;
    for (size_t i = 0; sweep && sweep->kind == IO_MAP && i < sweep->count; i++) {
        const char *path = sweep->pairs[i].key->str;
        if (strcmp(path, "seed") == 0)
            continue;
        const io_node *v = io_path_get(io_doc_root(u->doc), path);
        if (v && v->kind == IO_MAP) {
            const char *last = strrchr(path, '.');
            at += (size_t)snprintf(out + at, at < size ? size - at : 0, "%s%s: ", at ? "; " : "",
                                   last ? last + 1 : path);
        } else {
            at += (size_t)snprintf(out + at, at < size ? size - at : 0, "%s%s=", at ? "; " : "",
                                   path);
        }
        /* a swept mapping shows the keys it sets, from the sweep's value */
        const io_node *list = sweep->pairs[i].value;
        const io_node *shown = v;
        if (v && v->kind == IO_MAP && list && list->kind == IO_SEQ)
            for (size_t k = 0; k < list->count; k++)
                if (list->items[k]->kind == IO_MAP && subset(list->items[k], v)) {
                    shown = list->items[k];
                    break;
                }
        at += compact(shown, out + at, at < size ? size - at : 0);
    }
    (void)R;
    if (at)
        return;
    /* no sweep: the run's label without its seed */
    char tmp[512];
    snprintf(tmp, sizeof tmp, "%s", u->label);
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

/* " +- sd" as sym and precision give it, "" for one seed (sd NaN): a cell
 * of one run has no spread to print. */
static const char *pm(char *buf, size_t n, const char *sym, int prec, double sd)
{
    if (isfinite(sd))
        snprintf(buf, n, " %s %.*f", sym, prec, sd);
    else
        buf[0] = 0;
    return buf;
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

int rp_section_sft_lab(report *R)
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
    /* the study's sweep, for the cells' labels */
    io_doc *job = NULL;
    const io_node *sweep = NULL;
    {
        const char *p[1] = {R->opt->study};
        core_buf text;
        core_buf_init(&text);
        if ((rc = io_store_query(R->st, "SELECT job_text FROM studies WHERE name = ?1", 1, p,
                                 on_raw_text, &text, R->err))) {
            core_buf_free(&text);
            return rc;
        }
        if (text.data) {
            core_errlist errs;
            core_errlist_init(&errs);
            if (io_yaml_load_string("job", text.data, text.len, &job, &errs) == CORE_OK)
                sweep = io_path_get(io_doc_root(job), "sweep.parameters");
            core_errlist_free(&errs);
        }
        core_buf_free(&text);
    }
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
            cell_label(R, u, sweep, cells[c].label, sizeof cells[c].label);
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
    size_t nst = 0;
    for (size_t c = 0; c < ncell; c++)
        nst = cells[c].nsteps > nst ? cells[c].nsteps : nst;
    /* The same table twice: in the page, and as sft-lab.md for the docs. */
    core_buf *b = &R->html, md;
    core_buf_init(&md);
    core_buf_puts(b, "<h2>Sequential fill tests against the laboratory</h2>\n<p>Per cell of runs "
                     "that differ only in their seed: the height of every step as mean &plusmn; sd "
                     "over the seeds (cm) and its error against the laboratory's mean (%); ");
    if (ncal)
        core_buf_printf(b, "steps 1..%zu are the calibration set, the later ones held out; ", ncal);
    core_buf_puts(b, "&#10003; where the mean lies in the laboratory's range widened by 3 % of its "
                     "mean. D<sub>s</sub>: the plateau rule per seed (how many seeds give each "
                     "skeleton, u: undetermined) and over the seeds (a step is fill when the upper "
                     "95 % bound of its mean lift is below the tolerance); also in "
                     "<a href=\"sft-lab.md\">sft-lab.md</a>.</p>\n<table><tr><th>cell"
                     "</th><th>seeds</th>");
    core_buf_puts(&md, "| cell | seeds |");
    for (size_t k = 0; k < nst; k++) {
        core_buf_printf(b, "<th>F1..F%zu</th>", k + 1);
        core_buf_printf(&md, " F1..F%zu (cm, error %%) |", k + 1);
    }
    core_buf_puts(b, "<th>RMS all (%)</th>");
    core_buf_puts(&md, " RMS all (%) |");
    if (ncal) {
        core_buf_puts(b, "<th>RMS calibration (%)</th><th>RMS held out (%)</th>");
        core_buf_puts(&md, " RMS calibration (%) | RMS held out (%) |");
    }
    core_buf_puts(b, "<th>D<sub>s</sub> per seed</th><th>D<sub>s</sub> over seeds</th>"
                     "<th>porosity F1..F2</th></tr>\n");
    core_buf_puts(&md, " D_s per seed | D_s over seeds | porosity F1..F2 |\n|");
    for (size_t k = 0; k < nst + 7 + (ncal ? 2 : 0); k++)
        core_buf_puts(&md, " --- |");
    core_buf_puts(&md, "\n");
    /* the laboratory row */
    core_buf_puts(b, "<tr><td>laboratory (mean, range)</td><td></td>");
    core_buf_printf(&md, "| laboratory (mean, range) | %zu tests |",
                    (size_t)(io_path_get(p0, "sft.lab") ? io_path_get(p0, "sft.lab")->count : 0));
    for (size_t k = 0; k < nst; k++) {
        core_buf_printf(b, "<td>%.2f (%.2f&ndash;%.2f)</td>", 100 * cells[0].lab_mean[k],
                        100 * cells[0].lab_min[k], 100 * cells[0].lab_max[k]);
        core_buf_printf(&md, " %.2f (%.2f–%.2f) |", 100 * cells[0].lab_mean[k],
                        100 * cells[0].lab_min[k], 100 * cells[0].lab_max[k]);
    }
    core_buf_printf(b, "<td></td>%s<td></td><td></td><td>%.3f</td></tr>\n",
                    ncal ? "<td></td><td></td>" : "", cells[0].lab_n[1]);
    core_buf_printf(&md, "  |%s | | %.3f |\n", ncal ? " | |" : "", cells[0].lab_n[1]);
    for (size_t c = 0; c < ncell && !rc; c++) {
        lab_cell *L = &cells[c];
        core_buf_printf(b, "<tr><td>%zu. ", c + 1);
        core_buf_puts_xml(b, L->label);
        core_buf_printf(b, "</td><td>%zu</td>", L->nseeds);
        core_buf_printf(&md, "| %zu. %s | %zu |", c + 1, L->label, L->nseeds);
        double sq = 0, sqc = 0, sqh = 0;
        size_t na = 0, nc = 0, nh = 0;
        for (size_t k = 0; k < nst; k++) {
            if (k >= L->nsteps) {
                core_buf_puts(b, "<td>-</td>");
                core_buf_puts(&md, " - |");
                continue;
            }
            double v[LAB_MAX_SEEDS], sd;
            for (size_t s = 0; s < L->nseeds; s++)
                v[s] = L->h[s][k];
            double mu = mean_of(v, L->nseeds, &sd), lm = L->lab_mean[k];
            double e = (mu - lm) / lm;
            int in = mu >= L->lab_min[k] - 0.03 * lm && mu <= L->lab_max[k] + 0.03 * lm;
            char p1[48], p2[48];
            core_buf_printf(b, "<td>%.2f%s (%+.1f)%s</td>", 100 * mu,
                            pm(p1, sizeof p1, "&plusmn;", 2, 100 * sd), 100 * e,
                            in ? " &#10003;" : "");
            core_buf_printf(&md, " %.2f%s (%+.1f)%s |", 100 * mu,
                            pm(p2, sizeof p2, "±", 2, 100 * sd), 100 * e, in ? " ✓" : "");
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
        double ra = na ? 100 * sqrt(sq / (double)na) : NAN;
        double rca = nc ? 100 * sqrt(sqc / (double)nc) : NAN;
        double rhe = nh ? 100 * sqrt(sqh / (double)nh) : NAN;
        core_buf_printf(b, "<td>%.2f</td>", ra);
        core_buf_printf(&md, " %.2f |", ra);
        if (ncal) {
            core_buf_printf(b, "<td>%.2f</td><td>%.2f</td>", rca, rhe);
            if (nh)
                core_buf_printf(&md, " %.2f | %.2f |", rca, rhe);
            else
                core_buf_printf(&md, " %.2f | - |", rca);
        }
        /* D_s per seed */
        size_t count[LAB_MAX_STEPS + 1] = {0};
        for (size_t s = 0; s < L->nseeds; s++)
            count[L->plateau[s] <= LAB_MAX_STEPS ? L->plateau[s] : 0]++;
        char ds[256] = "";
        size_t at = 0;
        for (size_t k = 1; k <= LAB_MAX_STEPS; k++)
            if (count[k])
                at += (size_t)snprintf(ds + at, at < sizeof ds ? sizeof ds - at : 0, "%sF%zu: %zu",
                                       at ? ", " : "", k, count[k]);
        if (count[0])
            snprintf(ds + at, at < sizeof ds ? sizeof ds - at : 0, "%su: %zu", at ? ", " : "",
                     count[0]);
        core_buf_printf(b, "<td>%s</td>", ds);
        core_buf_printf(&md, " %s |", ds);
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
        char over[64] = "undetermined";
        if (pack_sft_separation_seeds(hh, L->nseeds, L->nsteps, tol, 0.95, &sr, &e2) == CORE_OK &&
            sr.skeleton)
            snprintf(over, sizeof over, "F1..F%zu", sr.skeleton);
        core_buf_printf(b, "<td>%s</td>", over);
        core_buf_printf(&md, " %s |", over);
        double v2[LAB_MAX_SEEDS], sd2;
        for (size_t s = 0; s < L->nseeds; s++)
            v2[s] = L->nsteps > 1 ? L->n[s][1] : NAN;
        double m2 = mean_of(v2, L->nseeds, &sd2);
        char p3[48], p4[48];
        core_buf_printf(b, "<td>%.3f%s</td></tr>\n", m2, pm(p3, sizeof p3, "&plusmn;", 3, sd2));
        core_buf_printf(&md, " %.3f%s |\n", m2, pm(p4, sizeof p4, "±", 3, sd2));
    }
    core_buf_puts(b, "</table>\n");
    if (md.failed) {
        rc = core_error_set(R->err, CORE_ENOMEM, "out of memory");
    } else {
        char path[1200];
        snprintf(path, sizeof path, "%s/sft-lab.md", R->opt->out_dir);
        rc = rp_write_atomic(path, md.data, md.len, R->err);
        if (!rc)
            R->files++;
    }
    core_buf_free(&md);
    /* a figure per cell */
    for (size_t c = 0; c < ncell && !rc; c++) {
        lab_cell *L = &cells[c];
        char title[64];
        snprintf(title, sizeof title, "SFT against the laboratory (cell %zu)", c + 1);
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
        snprintf(name, sizeof name, "mean +- sd, %zu seeds", L->nseeds);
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
            snprintf(ln, sizeof ln, "lab %s", io_str(io_map_get(lab->items[t], "name"), ""));
            io_plot_xy(pl, ln, n, x, y, IO_PLOT_MARKERS);
        }
        char cap[800];
        snprintf(cap, sizeof cap,
                 "Cell %zu (%s): simulated height per step, mean and standard deviation over the "
                 "seeds, against the laboratory's tests.",
                 c + 1, L->label);
        rc = rp_figure(R, pl, "sft-lab", cap);
    }
out:
    free(rw.v);
    free(rl.v);
    free(cells);
    io_doc_free(job);
    return rc;
}
