/*
 * common.c - the helpers the report's files share: writing a file safely,
 * escaping HTML, a parameter or a metric of a run, the rows of a query, and
 * a chart written and inlined in the page.
 */
#include "report_int.h"

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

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
        (void)remove(tmp); /* the write failed already: that error is the one to report */
        return core_error_set(err, CORE_EIO, "%s: cannot write: %s", path, strerror(e));
    }
    return CORE_OK;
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

void rp_mass_label(double s, char *buf, size_t n)
{
    static const struct {
        double v;
        const char *t;
    } kNamed[] = {{1, "M"},       {0.5, "1/2 M"},  {0.4, "2/5 M"},  {0.25, "1/4 M"},
                  {0.2, "1/5 M"}, {0.1, "1/10 M"}, {0.05, "1/20 M"}};
    for (size_t i = 0; i < sizeof kNamed / sizeof kNamed[0]; i++)
        if (fabs(s - kNamed[i].v) < 1e-9) {
            snprintf(buf, n, "%s", kNamed[i].t);
            return;
        }
    snprintf(buf, n, "%.3g M", s);
}

int rp_on_value(void *ctx, int ncol, const char *const *names, const io_value *v)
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

double rp_run_value(report *R, const char *what, const char *sql, const rrun *u, const char *name)
{
    const char *p[2] = {u->id, name};
    one_value o = {0, NAN, ""};
    core_error e;
    core_error_clear(&e);
    int rc = io_store_query(R->st, sql, name ? 2 : 1, p, rp_on_value, &o, &e);
    if (rc) {
        /* the SQL is the report's own: a statement that does not compile
         * (CORE_EINVAL, "no such table") is the database's fault, not the
         * user's */
        if (!R->dberr) {
            R->dberr = rc == CORE_EINVAL ? CORE_EIO : rc;
            core_error_set(R->err, R->dberr, "%s: run %s: %s%s%s: %s", R->opt->db_path, u->id, what,
                           name ? " " : "", name ? name : "", e.msg);
        }
        return NAN;
    }
    return o.found ? o.v : NAN;
}

double rp_metric(report *R, const rrun *u, const char *name)
{
    return rp_run_value(R, "metric", "SELECT value FROM metrics WHERE run_id = ?1 AND name = ?2", u,
                        name);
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
    core_buf_puts_xml(&R->html, caption);
    core_buf_printf(&R->html, " <a href=\"fig%02d-%s.svg\">SVG</a></figcaption></figure>\n",
                    R->nfig, name);
out:
    if (rc == CORE_ENOMEM && !R->err->code)
        core_error_set(R->err, rc, "out of memory");
    core_buf_free(&svg);
    io_plot_destroy(pl);
    return rc;
}

const char *rp_knob(const rrun *u, const char *key)
{
    return io_str(io_path_get(io_doc_root(u->doc), key), NULL);
}
