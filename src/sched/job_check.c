/*
 * job_check.c - what a poured run (pa, sft, st) would reject for its input,
 * found without running it: the checks its run function makes before the
 * first step, as located errors, for the plan (`suffsim validate`, `run
 * --dry-run`).
 */
#include "job_dem.h"
#include "job_extra.h"

#include <stdio.h>

static void push(core_errlist *errs, const io_doc *doc, const io_node *at, const char *path,
                 const char *fmt, ...) __attribute__((format(printf, 5, 6)));

static void push(core_errlist *errs, const io_doc *doc, const io_node *at, const char *path,
                 const char *fmt, ...)
{
    core_error e;
    core_error_clear(&e);
    va_list ap;
    va_start(ap, fmt);
    core_error_setv(&e, CORE_EINVAL, fmt, ap);
    va_end(ap);
    io_error_at(&e, doc, at, path);
    core_errlist_push(errs, &e);
}

int jx_check_poured(const sched_run_ctx *ctx, const char *what, psd *p, core_errlist *errs)
{
    const io_node *root = ctx->params;
    const io_node *pn = io_map_get(root, "psd");
    size_t before = errs->count;
    io_psd_extra extra;
    if (io_psd_read(ctx->doc, pn, "psd", p, &extra, errs))
        return CORE_EINVAL;
    if (!(extra.total_mass_kg > 0))
        push(errs, ctx->doc, pn ? pn : root, "psd.total_mass",
             "the sample's mass (kg) is needed for %s (psd.mass_scale scales a soil file's "
             "total_mass)",
             what);
    const io_node *cont = io_map_get(root, "container");
    if (!io_map_get(cont, "diameter") && !io_map_get(cont, "diameter_dmax"))
        push(errs, ctx->doc, cont ? cont : root, "container",
             "give diameter (mm) or diameter_dmax (x D_max)");
    if (errs->count > before)
        return CORE_EINVAL;
    /* the options the run binds before its first step */
    sched_result res;
    sched_sink sink;
    sched_sink_init(&sink, &res);
    pack_pour_options o;
    core_error e;
    core_error_clear(&e);
    int rc = jd_pour_options(ctx, p, &o, &sink, &e);
    sched_result_free(&res);
    if (rc == CORE_ENOMEM)
        return rc;
    if (rc) {
        io_error_at(&e, ctx->doc, root, "");
        core_errlist_push(errs, &e);
        return CORE_EINVAL;
    }
    return CORE_OK;
}
