/*
 * report.c - `suffsim report`: one study of the results database as a
 * self-contained HTML page (inline SVG charts and CSS, no scripts, nothing
 * fetched) plus each chart as its own SVG file.
 *
 * Everything comes from the database: a run's resolved parameters (the psd
 * inlined, so the report needs neither the job file nor the soil files),
 * its metrics and its cells.  What a study has decides what is drawn:
 *   - PSD curves (percent passing against size) of every soil in the study;
 *   - SFT curves (relative height h_r and ANNP against the step F1..Fk) per
 *     run cell, grouped by the parameters the sweep varies;
 *   - the REV map (mass x cylinder diameter: skeleton formed or not, and
 *     whether eqs. 4.3/4.4 hold) when a study sweeps both;
 *   - C_H against the REV size (sub-image side in D_max) and the COV of C_H
 *     over the sections with the quality bands of Table 5.1 (Phoon 2008);
 *   - the Delta R_A bars of the packing-model criterion (Fig. 6.10);
 *   - a table of the runs with their varying parameters and key metrics.
 * The files are written under temporary names and renamed, so a killed
 * report leaves the previous one intact.
 */
#include "report_int.h"
#include "suffsim_version.h"
#include "analysis.h"

#include <dirent.h>
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* ---- small helpers */

int rp_write_atomic(const char *path, const char *data, size_t len, core_error *err)
{
    char tmp[1200];
    snprintf(tmp, sizeof tmp, "%s.tmp", path);
    FILE *f = fopen(tmp, "wb");
    if (!f)
        return core_error_set(err, CORE_EIO, "%s: cannot create: %s", tmp, strerror(errno));
    int bad = fwrite(data, 1, len, f) != len;
    bad |= fflush(f) != 0;
    bad |= fclose(f) != 0;
    if (bad || rename(tmp, path) != 0) {
        int e = errno;
        remove(tmp);
        return core_error_set(err, CORE_EIO, "%s: cannot write: %s", path, strerror(e));
    }
    return CORE_OK;
}

void rp_esc(core_buf *b, const char *s)
{
    for (; s && *s; s++)
        switch (*s) {
        case '<': core_buf_puts(b, "&lt;"); break;
        case '>': core_buf_puts(b, "&gt;"); break;
        case '&': core_buf_puts(b, "&amp;"); break;
        case '"': core_buf_puts(b, "&quot;"); break;
        default: core_buf_append(b, s, 1);
        }
}

void rp_scalar_text(const io_node *n, char *buf, size_t size)
{
    if (!n)
        snprintf(buf, size, "-");
    else if (n->kind == IO_INT || n->kind == IO_FLOAT)
        snprintf(buf, size, "%.6g", n->num);
    else if (n->str)
        snprintf(buf, size, "%s", n->str);
    else
        snprintf(buf, size, "(%s)", io_kind_name(n->kind));
}

/* Parameters that label runs: scalars whose value is not the same in every
 * run.  The fraction table of an inlined soil is summarised by psd.name. */
static int skip_path(const char *path)
{
    return strncmp(path, "psd.fractions", 13) == 0 || strcmp(path, "psd.description") == 0 ||
           strcmp(path, "psd.source") == 0 || strcmp(path, "description") == 0;
}

static void collect_vary(report *R, const io_node *n, char *path, size_t len)
{
    if (!n || R->nvary >= MAX_VARY)
        return;
    if (n->kind == IO_MAP) {
        for (size_t i = 0; i < n->count; i++) {
            size_t l = len;
            int w = snprintf(path + len, 256 - len, "%s%s", len ? "." : "", n->pairs[i].key->str);
            if (w < 0 || (size_t)w >= 256 - len)
                continue;
            collect_vary(R, n->pairs[i].value, path, l + (size_t)w);
            path[l] = 0;
        }
        return;
    }
    if (n->kind == IO_SEQ || skip_path(path))
        return;
    char a[160], b[160];
    rp_scalar_text(n, a, sizeof a);
    for (size_t r = 1; r < R->nrun; r++) {
        rp_scalar_text(io_path_get(io_doc_root(R->run[r].doc), path), b, sizeof b);
        if (strcmp(a, b) != 0) {
            snprintf(R->vary[R->nvary++], sizeof R->vary[0], "%s", path);
            return;
        }
    }
}

static const char *short_name(const char *path)
{
    if (strcmp(path, "psd.mass_scale") == 0)
        return "mass";
    if (strcmp(path, "container.diameter_dmax") == 0)
        return "D/Dmax";
    if (strcmp(path, "psd.name") == 0)
        return "soil";
    return path;
}

static void mass_label(double s, char *buf, size_t n)
{
    static const struct { double v; const char *t; } kNamed[] = {
        {1, "M"}, {0.5, "1/2 M"}, {0.4, "2/5 M"}, {0.25, "1/4 M"}, {0.2, "1/5 M"},
        {0.1, "1/10 M"}, {0.05, "1/20 M"}};
    for (size_t i = 0; i < sizeof kNamed / sizeof kNamed[0]; i++)
        if (fabs(s - kNamed[i].v) < 1e-9) {
            snprintf(buf, n, "%s", kNamed[i].t);
            return;
        }
    snprintf(buf, n, "%.3g M", s);
}

static void value_label(const char *path, const io_node *v, char *buf, size_t n)
{
    if (strcmp(path, "psd.mass_scale") == 0 && v && (v->kind == IO_FLOAT || v->kind == IO_INT))
        mass_label(v->num, buf, n);
    else
        rp_scalar_text(v, buf, n);
}

/* Is the parameter at path decided by the soil (the same in all runs of
 * the same psd.name)?  Then psd.name says it: density, total_mass, ... */
static int decided_by_soil(const report *R, const char *path)
{
    for (size_t a = 0; a < R->nrun; a++)
        for (size_t b = a + 1; b < R->nrun; b++) {
            const io_node *ra = io_doc_root(R->run[a].doc), *rb = io_doc_root(R->run[b].doc);
            char na[160], nb[160], va[160], vb[160];
            rp_scalar_text(io_path_get(ra, "psd.name"), na, sizeof na);
            rp_scalar_text(io_path_get(rb, "psd.name"), nb, sizeof nb);
            if (strcmp(na, nb) != 0)
                continue;
            rp_scalar_text(io_path_get(ra, path), va, sizeof va);
            rp_scalar_text(io_path_get(rb, path), vb, sizeof vb);
            if (strcmp(va, vb) != 0)
                return 0;
        }
    return 1;
}

static void make_labels(report *R)
{
    char path[256] = "";
    if (R->nrun > 1)
        collect_vary(R, io_doc_root(R->run[0].doc), path, 0);
    int soil_varies = 0;
    for (int k = 0; k < R->nvary; k++)
        soil_varies |= strcmp(R->vary[k], "psd.name") == 0;
    if (soil_varies && R->nrun <= 2000) {
        int m = 0;
        for (int k = 0; k < R->nvary; k++)
            if (strcmp(R->vary[k], "psd.name") == 0 || strcmp(R->vary[k], "psd.file") == 0 ||
                strncmp(R->vary[k], "psd.", 4) != 0 || !decided_by_soil(R, R->vary[k]))
                memmove(R->vary[m++], R->vary[k], sizeof R->vary[0]);
        R->nvary = m;
    }
    for (size_t r = 0; r < R->nrun; r++) {
        rrun *u = &R->run[r];
        const io_node *root = io_doc_root(u->doc);
        snprintf(u->soil, sizeof u->soil, "%s", io_str(io_path_get(root, "psd.name"), "soil"));
        core_buf b, g;
        core_buf_init(&b);
        core_buf_init(&g);
        u->series[0] = 0;
        for (int k = 0; k < R->nvary; k++) {
            char v[160];
            value_label(R->vary[k], io_path_get(root, R->vary[k]), v, sizeof v);
            core_buf_printf(&b, "%s%s=%s", k ? ", " : "", short_name(R->vary[k]), v);
            if (k == 0)
                snprintf(u->series, sizeof u->series, "%s=%s", short_name(R->vary[k]), v);
            else
                core_buf_printf(&g, "%s%s=%s", k > 1 ? ", " : "", short_name(R->vary[k]), v);
        }
        snprintf(u->label, sizeof u->label, "%s", b.data ? b.data : "");
        snprintf(u->group, sizeof u->group, "%s", g.data ? g.data : "");
        if (!u->series[0])
            snprintf(u->series, sizeof u->series, "run %s", u->id);
        core_buf_free(&b);
        core_buf_free(&g);
    }
}

/* ---- database */

static int on_run(void *ctx, int ncol, const char *const *names, const io_value *v)
{
    (void)names;
    report *R = ctx;
    if (ncol < 8)
        return CORE_EINVAL;
    if (core_grow((void **)&R->run, &R->cap, R->nrun + 1, sizeof *R->run))
        return CORE_ENOMEM;
    rrun *u = &R->run[R->nrun];
    memset(u, 0, sizeof *u);
    snprintf(u->id, sizeof u->id, "%s", v[0].s ? v[0].s : "");
    u->idx = v[1].type == IO_VAL_NULL ? -1 : (long)v[1].i;
    snprintf(u->status, sizeof u->status, "%s", v[2].s ? v[2].s : "");
    u->wall_s = v[3].type == IO_VAL_NULL ? NAN : v[3].d;
    u->particles = v[4].type == IO_VAL_NULL ? -1 : v[4].i;
    u->steps = v[5].type == IO_VAL_NULL ? -1 : v[5].i;
    const char *params = v[6].s ? v[6].s : "{}";
    snprintf(u->error, sizeof u->error, "%s", v[7].s ? v[7].s : "");
    snprintf(u->cell, sizeof u->cell, "%s", ncol > 8 && v[8].s ? v[8].s : "");
    u->seed = ncol > 9 && v[9].type == IO_VAL_INT ? v[9].i : 0;
    u->error[strcspn(u->error, "\n")] = 0;
    core_errlist errs;
    core_errlist_init(&errs);
    int rc = io_yaml_load_string(u->id, params, strlen(params), &u->doc, &errs);
    if (rc)
        core_error_set(R->err, rc, "run %s: its stored parameters do not parse: %s", u->id,
                       errs.count ? errs.items[0].msg : "?");
    core_errlist_free(&errs);
    if (rc)
        return rc;
    R->nrun++;
    return 0;
}

typedef struct one_value {
    int found;
    double v;
    char text[256];
} one_value;

static int on_value(void *ctx, int ncol, const char *const *names, const io_value *v)
{
    (void)names;
    one_value *o = ctx;
    if (ncol < 1 || o->found)
        return 0;
    o->found = 1;
    o->v = v[0].type == IO_VAL_NULL ? NAN : v[0].type == IO_VAL_TEXT ? NAN : v[0].d;
    if (v[0].type == IO_VAL_INT)
        o->v = (double)v[0].i;
    snprintf(o->text, sizeof o->text, "%s", v[0].s ? v[0].s : "");
    return 0;
}

/* A metric of a run: NaN when absent. */
double rp_metric(report *R, const rrun *u, const char *name)
{
    const char *p[2] = {u->id, name};
    one_value o = {0, NAN, ""};
    core_error e;
    core_error_clear(&e);
    io_store_query(R->st, "SELECT value FROM metrics WHERE run_id = ?1 AND name = ?2", 2, p,
                   on_value, &o, &e);
    return o.found ? o.v : NAN;
}

static int on_rows(void *ctx, int ncol, const char *const *names, const io_value *v)
{
    (void)names;
    rows *r = ctx;
    if (core_grow((void **)&r->v, &r->cap, r->n + 1, sizeof *r->v))
        return CORE_ENOMEM;
    for (int k = 0; k < 5; k++)
        r->v[r->n][k] = k < ncol && (v[k].type == IO_VAL_REAL || v[k].type == IO_VAL_INT)
                            ? (v[k].type == IO_VAL_INT ? (double)v[k].i : v[k].d)
                            : NAN;
    r->n++;
    return 0;
}

int rp_query_rows(report *R, const char *sql, const rrun *u, rows *out)
{
    const char *p[1] = {u->id};
    out->n = 0;
    return io_store_query(R->st, sql, 1, p, on_rows, out, R->err);
}

/* ---- figures */

int rp_figure(report *R, io_plot *pl, const char *name, const char *caption)
{
    int rc = CORE_ENOMEM;
    if (!pl)
        return core_error_set(R->err, CORE_ENOMEM, "out of memory");
    core_buf svg;
    core_buf_init(&svg);
    if ((rc = io_plot_svg(pl, &svg)))
        goto out;
    char path[1200];
    R->nfig++;
    snprintf(path, sizeof path, "%s/fig%02d-%s.svg", R->opt->out_dir, R->nfig, name);
    if ((rc = rp_write_atomic(path, svg.data, svg.len, R->err)))
        goto out;
    R->files++;
    if (R->nwritten < 100)
        snprintf(R->written[R->nwritten++], sizeof R->written[0], "fig%02d-%s.svg", R->nfig, name);
    core_buf_printf(&R->html, "<figure id=\"fig%02d-%s\">\n", R->nfig, name);
    core_buf_append(&R->html, svg.data, svg.len);
    core_buf_printf(&R->html, "<figcaption>Figure %d. ", R->nfig);
    rp_esc(&R->html, caption);
    core_buf_printf(&R->html, " <a href=\"fig%02d-%s.svg\">SVG</a></figcaption></figure>\n",
                    R->nfig, name);
out:
    if (rc == CORE_ENOMEM && !R->err->code)
        core_error_set(R->err, rc, "out of memory");
    core_buf_free(&svg);
    io_plot_destroy(pl);
    return rc;
}

static int fig_psd(report *R)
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
    return rp_figure(R, pl, "psd", "Particle size distributions of the soils in this study (the "
                                "psd as run, before any truncation for the simulation).");
}

/* The SFT curves: a figure per group of runs (the varying parameters but the
 * first), a series per run. */
static int fig_sft(report *R)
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
        if ((rc = rp_figure(R, ph, "sft-height", "Relative bed height h / h_max against the step.")))
            io_plot_destroy(pa);
        else
            rc = rp_figure(R, pa, "sft-annp", "Average number of neighbouring particles (ANNP).");
    }
    free(rw.v);
    free(done);
    return rc;
}

/* The REV map, per soil: x the cylinder diameter, y the mass. */
static int fig_rev_map(report *R)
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
            mass_label(mv[j], yl[j], sizeof yl[0]);
            ylp[j] = yl[j];
        }
        for (size_t c = 0; c < nd * nm; c++) {
            v[c] = cnt[c] > 0 ? (sum[c] / cnt[c] >= 0.5 ? 1 : 0) : NAN;
            snprintf(text[c], sizeof text[0], "%s",
                     cnt[c] == 0 ? "" : isfinite(rule[c]) && rule[c] > 0.5 ? "rule holds" : "-");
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
        rc = rp_figure(R, pl, "rev-map", "REV map: skeleton formation over sample mass and "
                                      "cylinder diameter (thesis 4.3.3, Figs. 4.8-4.13).");
    }
    return rc;
}

/* C_H figures of the runs of one group (group NULL: all runs). */
static int fig_ch_group(report *R, const char *group, int *header)
{
    static const char *const kSql =
        "SELECT a.value, avg(s.value), avg(c.value), count(c.value) FROM cells a "
        "JOIN cells s ON s.run_id = a.run_id AND s.tbl = a.tbl AND s.row = a.row AND "
        "s.col = 'side_px' "
        "LEFT JOIN cells c ON c.run_id = a.run_id AND c.tbl = a.tbl AND c.row = a.row AND "
        "c.col = 'ch' AND c.text IS NULL "
        "WHERE a.run_id = ?1 AND a.tbl = 'ch_sections' AND a.col = 'division' AND a.value > 1 "
        "AND NOT EXISTS "
        "(SELECT 1 FROM cells t WHERE t.run_id = a.run_id AND t.tbl = a.tbl AND t.row = a.row "
        "AND t.col = 'step') GROUP BY a.value ORDER BY a.value";
    char t1[512], t2[512];
    snprintf(t1, sizeof t1, "C_H against REV size%s%s", group && *group ? ": " : "",
             group ? group : "");
    snprintf(t2, sizeof t2, "COV of C_H%s%s", group && *group ? ": " : "", group ? group : "");
    io_plot *pc = io_plot_create(t1, "REV size (sub-image side / D_max)",
                                 "mean C_H over the sections (%)");
    io_plot *pv = io_plot_create(t2, "REV size (sub-image side / D_max)", "COV of C_H (%)");
    rows rw = {0, 0, NULL};
    int rc = CORE_OK, n = 0;
    if (!pc || !pv) {
        rc = core_error_set(R->err, CORE_ENOMEM, "out of memory");
        goto out;
    }
    io_plot_band(pv, 0, 10, "excellent");
    io_plot_band(pv, 10, 15, "good");
    io_plot_band(pv, 15, 20, "satisfactory");
    io_plot_band(pv, 20, 1e300, "bad");
    for (size_t r = 0; r < R->nrun && n < 24; r++) {
        const rrun *u = &R->run[r];
        if (group && strcmp(u->group, group) != 0)
            continue;
        if ((rc = rp_query_rows(R, kSql, u, &rw)))
            goto out;
        if (!rw.n)
            continue;
        const io_node *sec = io_path_get(io_doc_root(u->doc), "measure.sections");
        double ppd = io_num(io_map_get(sec, "px_per_dmax"), 20);
        double x[AN_CH_MAX_DIV], y[AN_CH_MAX_DIV], cv[AN_CH_MAX_DIV];
        size_t k = 0;
        for (; k < rw.n && k < AN_CH_MAX_DIV; k++) {
            x[k] = rw.v[k][1] / ppd;
            y[k] = rw.v[k][2];
            char name[64];
            snprintf(name, sizeof name, "ch.j%d.cov", (int)rw.v[k][0]);
            cv[k] = rp_metric(R, u, name);
        }
        io_plot_xy(pc, u->series, k, x, y, 0);
        io_plot_xy(pv, u->series, k, x, cv, 0);
        n++;
    }
    if (!n)
        goto out;
    if (!(*header)++)
        core_buf_puts(&R->html,
                      "<h2>Homogeneity</h2>\n<p>C_H of section images perpendicular to z (thesis "
                      "5.5, eq. 5.5), each image divided into j x j sub-images; the REV size is "
                      "the sub-image side in D_max (j = 1, the whole image, is left out: one "
                      "sub-image is trivially homogeneous, C_H 100 %). The COV of C_H over the "
                      "sections is classed after Table 5.1 (Phoon 2008).</p>\n");
    rc = rp_figure(R, pc, "ch-rev", "Mean C_H over the sections against the REV size.");
    pc = NULL;
    if (!rc)
        rc = rp_figure(R, pv, "ch-cov", "COV of C_H over the sections, with the quality bands "
                                     "of Table 5.1: < 10 % excellent, 10-15 good, 15-20 "
                                     "satisfactory, > 20 bad.");
    pv = NULL;
out:
    io_plot_destroy(pc);
    io_plot_destroy(pv);
    free(rw.v);
    return rc;
}

/* One pair of figures for a small study, one per group of runs (as the SFT
 * curves) for a sweep. */
static int fig_ch(report *R)
{
    int header = 0;
    if (R->nrun <= 10)
        return fig_ch_group(R, NULL, &header);
    int rc = CORE_OK;
    for (size_t r0 = 0; r0 < R->nrun && !rc; r0++) {
        size_t q = 0;
        while (q < r0 && strcmp(R->run[q].group, R->run[r0].group) != 0)
            q++;
        if (q == r0) /* the first run of its group */
            rc = fig_ch_group(R, R->run[r0].group, &header);
    }
    return rc;
}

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

static int fig_criterion(report *R)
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

/* The speed/accuracy trade (jobs/tradeoff.yaml): runs labelled by
 * tradeoff.knob, each compared with the run whose knob is its
 * tradeoff.reference: cost (wall s, particle-steps) against the relative
 * error of bed height, porosity, ANNP of the last step, and the C_H and COV
 * differences (percentage points). */
static const char *knob(const rrun *u, const char *key)
{
    return io_str(io_path_get(io_doc_root(u->doc), key), NULL);
}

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
    const char *p[1] = {u->id};
    one_value o = {0, NAN, ""};
    core_error e;
    core_error_clear(&e);
    io_store_query(R->st,
                   "SELECT sum(value) FROM metrics WHERE run_id = ?1 AND name GLOB "
                   "'step*.particle_steps'",
                   1, p, on_value, &o, &e);
    return o.found ? o.v : NAN;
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

static int fig_tradeoff(report *R)
{
    int n = 0;
    for (size_t r = 0; r < R->nrun; r++)
        n += knob(&R->run[r], "tradeoff.knob") != NULL;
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
        const char *kn = knob(u, "tradeoff.knob"), *rn = knob(u, "tradeoff.reference");
        if (!kn)
            continue;
        const rrun *ref = NULL;
        for (size_t q = 0; q < R->nrun && rn; q++) {
            const char *k2 = knob(&R->run[q], "tradeoff.knob");
            if (k2 && strcmp(k2, rn) == 0)
                ref = &R->run[q];
        }
        double v[NTR], vr[NTR];
        tr_values(R, u, v);
        if (ref)
            tr_values(R, ref, vr);
        double ps = particle_steps(R, u);
        core_buf_puts(&R->html, "<tr><td>");
        rp_esc(&R->html, kn);
        core_buf_puts(&R->html, "</td><td>");
        rp_esc(&R->html, rn ? rn : "");
        core_buf_printf(&R->html, "</td><td class=\"%s\"", u->status);
        if (u->error[0]) {
            core_buf_puts(&R->html, " title=\"");
            rp_esc(&R->html, u->error);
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
    return rp_figure(R, pl, "tradeoff",
                  "The cost of each cheapened run relative to its reference against its largest "
                  "error over bed height, porosity, ANNP, C_H and COV of C_H (docs/FIDELITY.md).");
}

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

static int table_st(report *R)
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
        n += knob(&R->run[r], "st.case") != NULL;
    if (!n)
        return CORE_OK;
    double *meas = calloc(R->nrun, sizeof *meas), *sim = calloc(R->nrun, sizeof *sim);
    if (!meas || !sim) {
        free(meas);
        free(sim);
        return core_error_set(R->err, CORE_ENOMEM, "out of memory");
    }
    for (size_t r = 0; r < R->nrun; r++) {
        int is = knob(&R->run[r], "st.case") != NULL;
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
        const char *cs = knob(u, "st.case");
        if (!cs)
            continue;
        st_frac f;
        f.n = 0;
        const char *p[1] = {u->id};
        if ((rc = io_store_query(R->st, kFracSql, 1, p, on_st_frac, &f, R->err)))
            break;
        core_buf_puts(&R->html, "<tr><td>");
        rp_esc(&R->html, cs);
        core_buf_puts(&R->html, "</td><td>");
        rp_esc(&R->html, knob(u, "st.preparation") ? knob(u, "st.preparation") : "");
        core_buf_printf(&R->html, "</td><td class=\"%s\">%s</td>", u->status, u->status);
        if (isfinite(meas[r]))
            core_buf_printf(&R->html, "<td>%.2f</td><td>%d</td>", meas[r],
                            rank_of(meas, R->nrun, r));
        else
            core_buf_puts(&R->html, "<td></td><td></td>");
        if (isfinite(sim[r]))
            core_buf_printf(&R->html, "<td>%.2f</td><td>%d</td>", sim[r],
                            rank_of(sim, R->nrun, r));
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
    free(meas);
    free(sim);
    return rc;
}

/* ---- tables */

static const char *const kKeyMetrics[][2] = {
    {"porosity", "porosity"},
    {"height_max", "h_max (m)"},
    {"separation.plateau", "skeleton F1..Fk"},
    {"separation.annp", "ANNP jump at"},
    {"rev.skeleton_formed", "skeleton formed"},
    {"rev.rule_satisfied", "REV rule"},
    {"ch", "C_H (%)"},
    {"ch_cov", "COV C_H (%)"},
    {"packing_model.verdict", "verdict"},
    {"packing_model.suffusive_mass", "suffusive mass (%)"},
    {"mean", "mean"},
};
enum { NKEY = sizeof kKeyMetrics / sizeof kKeyMetrics[0] };

static void table_runs(report *R)
{
    int show[NKEY] = {0};
    double *val = calloc(R->nrun * NKEY + 1, sizeof *val);
    if (!val)
        return;
    for (size_t r = 0; r < R->nrun; r++)
        for (int k = 0; k < NKEY; k++) {
            val[r * NKEY + k] = rp_metric(R, &R->run[r], kKeyMetrics[k][0]);
            show[k] |= isfinite(val[r * NKEY + k]);
        }
    core_buf_puts(&R->html, "<h2>Runs</h2>\n<table><tr><th>#</th><th>run</th><th>parameters</th>"
                            "<th>status</th><th>wall (s)</th><th>particles</th>");
    for (int k = 0; k < NKEY; k++)
        if (show[k])
            core_buf_printf(&R->html, "<th>%s</th>", kKeyMetrics[k][1]);
    core_buf_puts(&R->html, "</tr>\n");
    for (size_t r = 0; r < R->nrun; r++) {
        const rrun *u = &R->run[r];
        if (u->idx >= 0)
            core_buf_printf(&R->html, "<tr><td>%ld</td>", u->idx + 1);
        else
            core_buf_puts(&R->html, "<tr><td title=\"of an earlier version of the job file\">-</td>");
        core_buf_printf(&R->html, "<td><code>%s</code></td><td>", u->id);
        rp_esc(&R->html, u->label);
        core_buf_printf(&R->html, "</td><td class=\"%s\">%s</td><td>", u->status, u->status);
        if (isfinite(u->wall_s))
            core_buf_printf(&R->html, "%.1f", u->wall_s);
        core_buf_puts(&R->html, "</td><td>");
        /* a run that did not end done has no packing (its 0 is no count) */
        if (u->particles >= 0 && strcmp(u->status, "done") == 0)
            core_buf_printf(&R->html, "%lld", u->particles);
        core_buf_puts(&R->html, "</td>");
        for (int k = 0; k < NKEY; k++) {
            if (!show[k])
                continue;
            double v = val[r * NKEY + k];
            if (!isfinite(v))
                core_buf_puts(&R->html, "<td></td>");
            else if (strcmp(kKeyMetrics[k][0], "packing_model.verdict") == 0)
                core_buf_printf(&R->html, "<td>%s</td>", psd_verdict_name((psd_verdict)(int)v));
            else if (strncmp(kKeyMetrics[k][0], "rev.", 4) == 0)
                core_buf_printf(&R->html, "<td>%s</td>", v > 0.5 ? "yes" : "no");
            else
                core_buf_printf(&R->html, "<td>%.4g</td>", v);
        }
        core_buf_puts(&R->html, "</tr>\n");
    }
    core_buf_puts(&R->html, "</table>\n");
    free(val);
}

/* The runs of earlier versions of the job file that did not end done: what
 * they were and why they ended, apart from the job's own runs. */
static void table_old(report *R)
{
    if (!R->nold)
        return;
    core_buf_printf(&R->html,
                    "<h2>Runs of earlier versions of the job file</h2>\n<p>%zu run(s) of this "
                    "study that its job file no longer has (its parameters were changed since) "
                    "and that did not end done; they are in no figure or table above. "
                    "<code>suffsim forget %s --failed</code> removes the failed ones.</p>\n"
                    "<table><tr><th>run</th><th>status</th><th>parameters</th><th>error</th>"
                    "</tr>\n",
                    R->nold, R->opt->study);
    for (size_t r = 0; r < R->nold; r++) {
        const rrun *u = &R->old[r];
        core_buf_printf(&R->html, "<tr><td><code>%s</code></td><td class=\"%s\">%s</td><td>",
                        u->id, u->status, u->status);
        rp_esc(&R->html, u->label);
        core_buf_puts(&R->html, "</td><td style=\"text-align:left\">");
        rp_esc(&R->html, u->error);
        core_buf_puts(&R->html, "</td></tr>\n");
    }
    core_buf_puts(&R->html, "</table>\n");
}

/* Move the runs of earlier versions of the job that did not end done out
 * of R->run into R->old. */
static int split_old(report *R)
{
    size_t keep = 0;
    for (size_t r = 0; r < R->nrun; r++) {
        rrun *u = &R->run[r];
        if (u->idx >= 0 || strcmp(u->status, "done") == 0) {
            if (keep != r)
                R->run[keep] = *u;
            keep++;
            continue;
        }
        if (core_grow((void **)&R->old, &R->capold, R->nold + 1, sizeof *R->old))
            return core_error_set(R->err, CORE_ENOMEM, "out of memory");
        R->old[R->nold++] = *u;
    }
    R->nrun = keep;
    return CORE_OK;
}

static int on_status(void *ctx, int ncol, const char *const *names, const io_value *v)
{
    (void)names;
    report *R = ctx;
    if (ncol < 4)
        return 0;
    core_buf_printf(&R->html, "<tr><td class=\"%s\">%s</td><td>%lld</td><td>%.1f</td><td>%.1f"
                              "</td></tr>\n",
                    v[0].s ? v[0].s : "", v[0].s ? v[0].s : "", v[1].i,
                    v[2].type == IO_VAL_NULL ? 0.0 : v[2].d,
                    v[3].type == IO_VAL_NULL ? 0.0 : v[3].d);
    return 0;
}

static int on_text(void *ctx, int ncol, const char *const *names, const io_value *v)
{
    (void)names;
    if (ncol >= 1 && v[0].s)
        rp_esc(ctx, v[0].s);
    return 0;
}

static const char kStyle[] =
    "body{font-family:sans-serif;max-width:1100px;margin:2em auto;padding:0 1em;color:#222}"
    "h1{font-size:1.6em}h2{border-bottom:1px solid #ccc;padding-bottom:.2em;margin-top:2em}"
    "table{border-collapse:collapse;font-size:.85em}td,th{border:1px solid #ccc;padding:2px 6px;"
    "text-align:right}th{background:#f2f2f2}td:nth-child(3){text-align:left}"
    "figure{display:inline-block;margin:.5em}figcaption{font-size:.85em;max-width:680px}"
    "pre{background:#f7f7f7;padding:.5em;overflow:auto;font-size:.8em;max-height:30em}"
    ".failed,.interrupted,.invalid{color:#b00}.done{color:#070}";

/* Remove the charts of an earlier report that this one did not write
 * (figNN-*.svg with NN above the new count, or of another name). */
static void remove_stale(const report *R)
{
    DIR *d = opendir(R->opt->out_dir);
    if (!d)
        return;
    struct dirent *e;
    while ((e = readdir(d))) {
        int nn = 0, len = (int)strlen(e->d_name);
        if (strncmp(e->d_name, "fig", 3) != 0 || len < 9 || strcmp(e->d_name + len - 4, ".svg") ||
            sscanf(e->d_name, "fig%2d-", &nn) != 1)
            continue;
        int keep = 0;
        for (size_t k = 0; k < R->nwritten && !keep; k++)
            keep = strcmp(R->written[k], e->d_name) == 0;
        if (!keep) {
            char path[1400];
            snprintf(path, sizeof path, "%s/%s", R->opt->out_dir, e->d_name);
            remove(path);
        }
    }
    closedir(d);
}

int sched_report(const sched_report_options *opt, sched_report_summary *sum, core_error *err)
{
    report R;
    memset(&R, 0, sizeof R);
    R.opt = opt;
    R.err = err;
    core_buf_init(&R.html);
    memset(sum, 0, sizeof *sum);
    int rc = io_store_open(opt->db_path, 1, &R.st, err);
    if (rc)
        goto out;
    const char *p[1] = {opt->study};
    one_value job = {0, NAN, ""};
    if ((rc = io_store_query(R.st, "SELECT name FROM studies WHERE name = ?1", 1, p, on_value, &job,
                             err)))
        goto out;
    if (!job.found) {
        rc = core_error_set(err, CORE_EINVAL, "%s: no study '%s' in this database", opt->db_path,
                            opt->study);
        goto out;
    }
    if ((rc = io_store_query(R.st,
                             "SELECT id, idx, status, wall_s, particles, steps, params, error, cell, seed "
                             "FROM runs "
                             "WHERE study = ?1 ORDER BY idx, id",
                             1, p, on_run, &R, err)))
        goto out;
    make_labels(&R);
    if ((rc = split_old(&R)) || (rc = sched_mkdirs(opt->out_dir, 0, err)))
        goto out;

    core_buf_puts(&R.html, "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">"
                           "<title>suffsim report: ");
    rp_esc(&R.html, opt->study);
    core_buf_printf(&R.html, "</title><style>%s</style></head><body>\n<h1>Study ", kStyle);
    rp_esc(&R.html, opt->study);
    core_buf_printf(&R.html, "</h1>\n<p>%zu run(s), from <code>", R.nrun);
    rp_esc(&R.html, opt->db_path);
    core_buf_printf(&R.html, "</code>; made by suffsim %s.</p>\n", SUFFSIM_VERSION);
    core_buf_puts(&R.html, "<table><tr><th>status</th><th>runs</th><th>wall (s)</th>"
                           "<th>CPU (s)</th></tr>\n");
    if ((rc = io_store_query(R.st,
                             "SELECT status, runs, wall_s, cpu_s FROM study_status WHERE study = ?1 "
                             "ORDER BY status",
                             1, p, on_status, &R, err)))
        goto out;
    core_buf_puts(&R.html, "</table>\n");
    if (R.nvary) {
        core_buf_puts(&R.html, "<p>Parameters varied:");
        for (int k = 0; k < R.nvary; k++) {
            core_buf_puts(&R.html, k ? ", <code>" : " <code>");
            rp_esc(&R.html, R.vary[k]);
            core_buf_puts(&R.html, "</code>");
        }
        core_buf_puts(&R.html, ".</p>\n");
    }
    if ((rc = fig_psd(&R)) || (rc = fig_criterion(&R)) || (rc = fig_sft(&R)) ||
        (rc = fig_rev_map(&R)) || (rc = fig_ch(&R)) || (rc = fig_tradeoff(&R)) || (rc = table_st(&R)) || (rc = rp_sft_lab(&R)))
        goto out;
    table_runs(&R);
    table_old(&R);
    core_buf_puts(&R.html, "<h2>Job file</h2>\n<pre>");
    if ((rc = io_store_query(R.st, "SELECT job_text FROM studies WHERE name = ?1", 1, p, on_text,
                             &R.html, err)))
        goto out;
    core_buf_puts(&R.html, "</pre>\n</body></html>\n");
    if (R.html.failed) {
        rc = core_error_set(err, CORE_ENOMEM, "out of memory");
        goto out;
    }
    char path[1200];
    snprintf(path, sizeof path, "%s/index.html", opt->out_dir);
    if ((rc = rp_write_atomic(path, R.html.data, R.html.len, err)))
        goto out;
    if (R.nfig <= 100)
        remove_stale(&R);
    sum->runs = R.nrun;
    sum->figures = (size_t)R.nfig;
    snprintf(sum->index, sizeof sum->index, "%s", path);
out:
    for (size_t r = 0; r < R.nrun; r++)
        io_doc_free(R.run[r].doc);
    for (size_t r = 0; r < R.nold; r++)
        io_doc_free(R.old[r].doc);
    free(R.run);
    core_free(R.old);
    core_buf_free(&R.html);
    io_store_close(R.st);
    return rc;
}
