/*
 * fig_rev_map.c - the report's REV map (mass x cylinder diameter: skeleton
 * formed or not, and whether eqs. 4.3/4.4 hold) when a study sweeps both,
 * as a grid (the factorial campaign) or as series (the thesis's mass series
 * at one diameter and diameter series at one mass: the cells it did not run
 * stay empty).
 *
 * A cell's verdict is taken over its seeds: with two or more, the plateau
 * rule over seeds (pack_sft_separation_seeds, 95 % one-sided: the skeleton
 * is F1..Fk when the lift of step k + 1 lies below the tolerance with 95 %
 * confidence, and it formed when k is before the last step); with one seed,
 * that run's own plateau (rev.skeleton_formed).  Each cell says its D_s and
 * its number of seeds.  Below the map, per diameter, the REV decision: the
 * smallest mass from which on every larger mass run formed the skeleton.
 */
#include "report_int.h"

#include "pack.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define MAP_MAX 32       /* diameters, masses */
#define MAP_MAX_SEEDS 32 /* seeds of a cell taken into its verdict */
#define MAP_MAX_STEPS 16

typedef struct map_cell {
    size_t nseeds, nsteps, formed1;
    double h[MAP_MAX_SEEDS][MAP_MAX_STEPS];
    double rule; /* eqs. 4.3/4.4 hold (NaN: no run) */
} map_cell;

/* The x of a run: the cylinder diameter in D_max or in mm. */
static double run_x(const rrun *u, const char *xkey)
{
    return io_num(io_path_get(io_doc_root(u->doc), xkey), NAN);
}

static void add_value(double *v, size_t *n, double x)
{
    size_t i = 0;
    while (i < *n && v[i] != x)
        i++;
    if (i == *n && *n < MAP_MAX)
        v[(*n)++] = x;
}

static void sort_up(double *v, size_t n)
{
    for (size_t i = 1; i < n; i++)
        for (size_t j = i; j > 0 && v[j] < v[j - 1]; j--) {
            double t = v[j];
            v[j] = v[j - 1];
            v[j - 1] = t;
        }
}

static size_t index_of(const double *v, size_t n, double x)
{
    size_t i = 0;
    while (i < n && v[i] != x)
        i++;
    return i;
}

/* The verdict of a cell: 1 skeleton formed, 0 not, NaN no run; ds the
 * skeleton's last fraction (0: undetermined). */
static double cell_verdict(const map_cell *c, double tol, size_t *ds)
{
    *ds = 0;
    if (c->nseeds == 0)
        return NAN;
    if (c->nseeds == 1)
        return c->formed1 ? 1 : 0;
    double hh[MAP_MAX_SEEDS * MAP_MAX_STEPS];
    for (size_t s = 0; s < c->nseeds; s++)
        for (size_t k = 0; k < c->nsteps; k++)
            hh[s * c->nsteps + k] = c->h[s][k];
    pack_sft_seed_rule sr;
    core_error e;
    core_error_clear(&e);
    if (pack_sft_separation_seeds(hh, c->nseeds, c->nsteps, tol, 0.95, &sr, &e) != CORE_OK)
        return NAN;
    *ds = sr.skeleton;
    return sr.skeleton > 0 && sr.skeleton < c->nsteps ? 1 : 0;
}

static int map_soil(report *R, const char *soil, const char *xkey, int *any)
{
    static const char *const kSql = "SELECT row, value FROM cells WHERE run_id = ?1 AND "
                                    "tbl = 'sft_steps' AND col = 'height' ORDER BY row";
    double dv[MAP_MAX], mv[MAP_MAX];
    size_t nd = 0, nm = 0;
    for (size_t r = 0; r < R->nrun; r++) {
        if (strcmp(R->run[r].soil, soil) != 0)
            continue;
        add_value(dv, &nd, run_x(&R->run[r], xkey));
        add_value(mv, &nm, io_num(io_path_get(io_doc_root(R->run[r].doc), "psd.mass_scale"), NAN));
    }
    sort_up(dv, nd);
    sort_up(mv, nm);
    map_cell *cell = calloc(nd * nm > 0 ? nd * nm : 1, sizeof *cell);
    if (!cell)
        return core_error_set(R->err, CORE_ENOMEM, "out of memory");
    for (size_t c = 0; c < nd * nm; c++)
        cell[c].rule = NAN;
    double tol = 0.02;
    rows rw = {0, 0, NULL};
    int rc = CORE_OK;
    for (size_t r = 0; r < R->nrun && !rc; r++) {
        const rrun *u = &R->run[r];
        if (strcmp(u->soil, soil) != 0 || strcmp(u->status, "done") != 0)
            continue;
        const io_node *root = io_doc_root(u->doc);
        size_t i = index_of(dv, nd, run_x(u, xkey));
        size_t j = index_of(mv, nm, io_num(io_path_get(root, "psd.mass_scale"), NAN));
        if (i == nd || j == nm)
            continue;
        tol = io_num(io_path_get(root, "sft.plateau_tolerance"), tol);
        map_cell *c = &cell[j * nd + i];
        c->rule = rp_metric(R, u, "rev.rule_satisfied");
        if (c->nseeds >= MAP_MAX_SEEDS || (rc = rp_query_rows(R, kSql, u, &rw)))
            continue;
        size_t n = rw.n < MAP_MAX_STEPS ? rw.n : MAP_MAX_STEPS;
        if (n < 2)
            continue;
        if (c->nseeds == 0 || n < c->nsteps)
            c->nsteps = n;
        for (size_t k = 0; k < n; k++)
            c->h[c->nseeds][k] = rw.v[k][1];
        if (c->nseeds == 0)
            c->formed1 = rp_metric(R, u, "rev.skeleton_formed") > 0.5;
        c->nseeds++;
    }
    free(rw.v);
    if (rc) {
        free(cell);
        return rc;
    }
    double v[MAP_MAX * MAP_MAX];
    size_t ds[MAP_MAX * MAP_MAX];
    char xl[MAP_MAX][32], yl[MAP_MAX][32], text[MAP_MAX * MAP_MAX][48];
    const char *xlp[MAP_MAX], *ylp[MAP_MAX], *tp[MAP_MAX * MAP_MAX];
    int in_mm = strcmp(xkey, "container.diameter") == 0;
    for (size_t i = 0; i < nd; i++) {
        snprintf(xl[i], sizeof xl[0], "%g", dv[i]);
        xlp[i] = xl[i];
    }
    for (size_t j = 0; j < nm; j++) {
        rp_mass_label(mv[j], yl[j], sizeof yl[0]);
        ylp[j] = yl[j];
    }
    for (size_t c = 0; c < nd * nm; c++) {
        v[c] = cell_verdict(&cell[c], tol, &ds[c]);
        char d[16] = "u";
        if (ds[c])
            snprintf(d, sizeof d, "F%zu", ds[c]);
        if (cell[c].nseeds == 0)
            text[c][0] = 0;
        else
            snprintf(text[c], sizeof text[0], "%s%sn=%zu%s", cell[c].nseeds > 1 ? d : "",
                     cell[c].nseeds > 1 ? " " : "", cell[c].nseeds,
                     isfinite(cell[c].rule) && cell[c].rule > 0.5 ? ", rule holds" : "");
        tp[c] = text[c];
    }
    char t[160];
    snprintf(t, sizeof t, "REV map: %s", soil);
    io_plot *pl = io_plot_create(t, in_mm ? "cylinder diameter (mm)" : "cylinder diameter / D_max",
                                 "sample mass");
    if (!pl || io_plot_map(pl, nd, xlp, nm, ylp, v, tp, "no skeleton", "skeleton formed")) {
        io_plot_destroy(pl);
        free(cell);
        return core_error_set(R->err, CORE_ENOMEM, "out of memory");
    }
    if (!(*any)++)
        core_buf_puts(&R->html,
                      "<h2>Representative elementary volume</h2>\n<p>A cell is green when "
                      "the SFT's height reached a plateau before the last step (the "
                      "skeleton formed): over the cell's seeds when it has two or more (the "
                      "skeleton is F1..Fk when the next step's lift lies below the plateau "
                      "tolerance with 95 % confidence; Fk is printed, u: undetermined), "
                      "else by its one run. n is the number of seeds; \"rule holds\" marks "
                      "the cells where the mass and diameter satisfy the REV rule of eqs. "
                      "4.3/4.4.</p>\n");
    /* the decision per diameter: the smallest mass from which on every run
     * mass formed the skeleton */
    core_buf_printf(&R->html, "<p>%s, REV by the skeleton over seeds:", soil);
    for (size_t i = 0; i < nd; i++) {
        size_t from = nm;
        for (size_t j = nm; j-- > 0;) {
            double x = v[j * nd + i];
            if (isnan(x))
                continue;
            if (x < 0.5)
                break;
            from = j;
        }
        int ran = 0;
        for (size_t j = 0; j < nm; j++)
            ran |= !isnan(v[j * nd + i]);
        char m[32];
        snprintf(m, sizeof m, "%s", ran ? "not within the masses run" : "no run done");
        if (from < nm)
            rp_mass_label(mv[from], m, sizeof m);
        core_buf_printf(&R->html, "%s %g%s: %s%s", i ? ";" : "", dv[i], in_mm ? " mm" : " D_max",
                        from < nm ? "from " : "", m);
    }
    core_buf_puts(&R->html, ".</p>\n");
    free(cell);
    return rp_figure(R, pl, "rev-map",
                     "REV map: skeleton formation over sample mass and "
                     "cylinder diameter (thesis 4.3.3, Figs. 4.8-4.13), with the seeds per cell.");
}

int rp_section_rev_map(report *R)
{
    int has_m = 0, has_dd = 0, has_mm = 0;
    for (int k = 0; k < R->nvary; k++) {
        has_m |= strcmp(R->vary[k], "psd.mass_scale") == 0;
        has_dd |= strcmp(R->vary[k], "container.diameter_dmax") == 0;
        has_mm |= strcmp(R->vary[k], "container.diameter") == 0;
    }
    if (!has_m || !(has_dd || has_mm))
        return CORE_OK;
    const char *xkey = has_dd ? "container.diameter_dmax" : "container.diameter";
    char soils[8][64];
    size_t nsoil = 0;
    for (size_t r = 0; r < R->nrun; r++) {
        size_t k = 0;
        while (k < nsoil && strcmp(soils[k], R->run[r].soil) != 0)
            k++;
        if (k == nsoil && nsoil < 8)
            snprintf(soils[nsoil++], sizeof soils[0], "%s", R->run[r].soil);
    }
    int rc = CORE_OK, any = 0;
    for (size_t s = 0; s < nsoil && !rc; s++)
        rc = map_soil(R, soils[s], xkey, &any);
    return rc;
}
