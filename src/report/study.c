/*
 * study.c - the study's runs as the report reads them from the database:
 * each run's row and its resolved parameters (the psd inlined), the
 * parameters that vary over the runs and the labels they give each run
 * (its label, its series, its group), and the runs of earlier versions of
 * the job file that did not end done, set apart.
 */
#include "report_int.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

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

static void value_label(const char *path, const io_node *v, char *buf, size_t n)
{
    if (strcmp(path, "psd.mass_scale") == 0 && v && (v->kind == IO_FLOAT || v->kind == IO_INT))
        rp_mass_label(v->num, buf, n);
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

int rp_load_runs(report *R)
{
    const char *p[1] = {R->opt->study};
    int rc = io_store_query(
        R->st,
        "SELECT id, idx, status, wall_s, particles, steps, params, error, cell, seed "
        "FROM runs "
        "WHERE study = ?1 ORDER BY idx, id",
        1, p, on_run, R, R->err);
    if (rc)
        return rc;
    make_labels(R);
    return split_old(R);
}
