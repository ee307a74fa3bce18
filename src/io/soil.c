/*
 * soil.c - job and soil documents: kind detection, schema validation with
 * defaults, and reading a PSD (inline, from a gradation curve, or included
 * from a soil file) into the psd model with located semantic errors.
 */
#include "io_doc.h"

#include <libgen.h>
#include <math.h>
#include <string.h>

const char *io_doc_kind_name(io_doc_kind kind)
{
    switch (kind) {
    case IO_DOC_JOB:
        return "job";
    case IO_DOC_PSD:
        return "psd";
    default:
        return "unknown";
    }
}

static void push(core_errlist *errs, const io_doc *doc, const io_node *at, const char *path,
                 int code, const char *fmt, ...) __attribute__((format(printf, 6, 7)));

static void push(core_errlist *errs, const io_doc *doc, const io_node *at, const char *path,
                 int code, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    io_errlist_pushv(errs, doc, at, path, code, fmt, ap);
    va_end(ap);
}

static void join(char *out, size_t size, const char *prefix, const char *key)
{
    if (prefix && prefix[0])
        snprintf(out, size, "%s.%s", prefix, key);
    else
        snprintf(out, size, "%s", key);
}

/* Read fractions or curve of a validated soil node into p. */
static int read_inline(const io_doc *doc, const io_node *node, const char *path, psd *p,
                       core_errlist *errs)
{
    char sub[CORE_ERR_PATH], sub2[CORE_ERR_PATH];
    const io_node *fr = io_map_get(node, "fractions");
    const io_node *cv = io_map_get(node, "curve");
    const char *name = io_str(io_map_get(node, "name"), "");
    snprintf(p->name, sizeof p->name, "%s", name);
    p->density = io_num(io_map_get(node, "density"), 2650.0);
    if (fr) {
        join(sub, sizeof sub, path, "fractions");
        if (fr->count > PSD_MAX_FRACTIONS) {
            push(errs, doc, fr, sub, CORE_EINVAL, "at most %d fractions", PSD_MAX_FRACTIONS);
            return CORE_EINVAL;
        }
        for (size_t i = 0; i < fr->count; i++) {
            const io_node *f = fr->items[i];
            psd_fraction *pf = &p->f[i];
            const io_node *d = io_map_get(f, "d"), *range = io_map_get(f, "range");
            const char *fname = io_str(io_map_get(f, "name"), NULL);
            if (fname)
                snprintf(pf->name, sizeof pf->name, "%s", fname);
            else
                snprintf(pf->name, sizeof pf->name, "F%zu", i + 1);
            if (d) {
                pf->d_min = pf->d_max = d->num;
            } else if (range && range->count == 2) {
                pf->d_min = range->items[0]->num;
                pf->d_max = range->items[1]->num;
                if (pf->d_min > pf->d_max) {
                    snprintf(sub2, sizeof sub2, "%s[%zu].range", sub, i);
                    push(errs, doc, range, sub2, CORE_EINVAL,
                         "expected [d_min, d_max] with d_min <= d_max, found [%g, %g] mm",
                         pf->d_min, pf->d_max);
                }
            }
            pf->d_rep = io_num(io_map_get(f, "d_rep"), pf->d_min);
            pf->mass = io_num(io_map_get(f, "mass"), 0.0);
            const char *draw = io_str(io_map_get(f, "draw"), "radius");
            pf->draw = strcmp(draw, "log_mass") == 0 ? PSD_DRAW_LOG_MASS : PSD_DRAW_RADIUS;
        }
        p->n = fr->count;
    } else if (cv) {
        double s[PSD_MAX_FRACTIONS + 1], q[PSD_MAX_FRACTIONS + 1];
        core_error e;
        join(sub, sizeof sub, path, "curve");
        if (cv->count > PSD_MAX_FRACTIONS + 1) {
            push(errs, doc, cv, sub, CORE_EINVAL, "at most %d curve points", PSD_MAX_FRACTIONS + 1);
            return CORE_EINVAL;
        }
        for (size_t i = 0; i < cv->count; i++) {
            s[i] = io_num(io_map_get(cv->items[i], "size"), 0.0);
            q[i] = io_num(io_map_get(cv->items[i], "passing"), 0.0);
        }
        core_error_clear(&e);
        if (psd_from_curve(p, s, q, cv->count, &e)) {
            io_error_at(&e, doc, cv, sub);
            core_errlist_push(errs, &e);
            return CORE_EINVAL;
        }
    }
    return CORE_OK;
}

/* Report psd_check issues at the nodes they concern. */
static int check_located(const io_doc *doc, const io_node *node, const char *path, const psd *p,
                         double tol, core_errlist *errs)
{
    psd_issue issues[32];
    size_t n = psd_check(p, tol, issues, 32);
    const io_node *fr = io_map_get(node, "fractions");
    const io_node *at_all = fr ? fr : io_map_get(node, "curve");
    char sub[CORE_ERR_PATH];
    for (size_t i = 0; i < n && i < 32; i++) {
        const io_node *at = at_all ? at_all : node;
        if (issues[i].fraction >= 0 && fr && (size_t)issues[i].fraction < fr->count) {
            const io_node *f = fr->items[issues[i].fraction];
            const char *field = issues[i].field;
            const io_node *fn = io_map_get(f, field);
            if (!fn && (strcmp(field, "d_min") == 0 || strcmp(field, "d_max") == 0 ||
                        strcmp(field, "d_rep") == 0))
                fn = io_map_get(f, io_map_get(f, "range") ? "range" : "d");
            if (!fn && strcmp(field, "range") == 0)
                fn = io_map_get(f, "d");
            at = fn ? fn : f;
            char base[CORE_ERR_PATH];
            join(base, sizeof base, path, "fractions");
            snprintf(sub, sizeof sub, "%s[%d].%s", base, issues[i].fraction,
                     fn && fn == io_map_get(f, "range") ? "range"
                     : fn && fn == io_map_get(f, "d")   ? "d"
                                                        : field);
        } else {
            join(sub, sizeof sub, path, issues[i].field);
            const io_node *fn = io_map_get(node, issues[i].field);
            if (fn)
                at = fn;
        }
        push(errs, doc, at, sub, CORE_EINVAL, "%s", issues[i].msg);
    }
    return n ? CORE_EINVAL : CORE_OK;
}

static int load_soil_file(const char *path, io_doc **out, core_errlist *errs)
{
    io_schema *schema = NULL;
    core_error e;
    core_error_clear(&e);
    int rc = io_yaml_load_file(path, out, errs);
    if (rc)
        return rc;
    if ((rc = io_schema_load("psd", &schema, &e))) {
        core_errlist_push(errs, &e);
        goto fail;
    }
    io_node *root = io_doc_root(*out);
    if (io_schema_validate(schema, *out, root, "", errs) > 0) {
        rc = CORE_EINVAL;
        goto fail;
    }
    if (io_map_get(root, "file")) {
        push(errs, *out, io_map_get(root, "file"), "file", CORE_EINVAL,
             "a soil file cannot include another soil file");
        rc = CORE_EINVAL;
        goto fail;
    }
    if ((rc = io_schema_apply_defaults(schema, *out, root)))
        goto fail;
    io_schema_free(schema);
    return CORE_OK;
fail:
    io_schema_free(schema);
    io_doc_free(*out);
    *out = NULL;
    return rc;
}

int io_psd_read(const io_doc *doc, const io_node *node, const char *path, psd *out,
                io_psd_extra *extra, core_errlist *errs)
{
    io_doc *inc = NULL;
    const io_doc *src_doc = doc;
    const io_node *src = node;
    const char *src_path = path;
    int rc = CORE_OK;
    char sub[CORE_ERR_PATH];
    psd_init(out);
    if (extra)
        memset(extra, 0, sizeof *extra);
    const io_node *file = io_map_get(node, "file");
    if (file && file->kind == IO_STRING) {
        char dir[1024], full[2048];
        snprintf(dir, sizeof dir, "%s", io_doc_file(doc));
        const char *d = dirname(dir);
        if (file->str[0] == '/')
            snprintf(full, sizeof full, "%s", file->str);
        else
            snprintf(full, sizeof full, "%s/%s", d, file->str);
        size_t before = errs->count;
        rc = load_soil_file(full, &inc, errs);
        if (rc) {
            if (errs->count == before || rc == CORE_EIO) {
                /* one error, where the job names the file, saying why */
                char why[CORE_ERR_MSG] = "";
                if (rc == CORE_EIO && errs->count > before) {
                    snprintf(why, sizeof why, "%s", errs->items[errs->count - 1].msg);
                    errs->count = before;
                }
                join(sub, sizeof sub, path, "file");
                push(errs, doc, file, sub, CORE_EINVAL, "cannot use the soil file '%s'%s%s", full,
                     why[0] ? ": " : "", why);
            }
            return CORE_EINVAL;
        }
        src_doc = inc;
        src = io_doc_root(inc);
        src_path = "";
        if (extra)
            snprintf(extra->source_file, sizeof extra->source_file, "%s", full);
    }
    if ((rc = read_inline(src_doc, src, src_path, out, errs)))
        goto out;
    /* Job-level settings override the soil file's. */
    const io_node *dens = io_map_get(node, "density");
    if (file && dens && !dens->defaulted)
        out->density = dens->num;
    double tol = io_num(io_map_get(src, "mass_tolerance"), 0.5);
    if ((rc = check_located(src_doc, src, src_path, out, tol, errs)))
        goto out;
    const io_node *tr = io_map_get(node, "truncate");
    if (!tr || (tr->defaulted && io_map_get(src, "truncate")))
        tr = io_map_get(src, "truncate");
    if (tr) {
        core_error e;
        core_error_clear(&e);
        const char *rule = io_str(io_map_get(tr, "rule"), "lump");
        double below = io_num(io_map_get(tr, "below"), 0.0);
        psd cut;
        if (psd_truncate(out, below, strcmp(rule, "drop") == 0 ? PSD_CUT_DROP : PSD_CUT_LUMP, &cut,
                         &e)) {
            join(sub, sizeof sub, path, "truncate");
            io_error_at(&e, doc, tr, sub);
            core_errlist_push(errs, &e);
            rc = CORE_EINVAL;
            goto out;
        }
        if (extra) {
            extra->truncated = 1;
            extra->full = *out;
        }
        *out = cut;
    }
    if (extra) {
        double scale = io_num(io_map_get(node, "mass_scale"), 1.0);
        double total =
            io_num(io_map_get(node, "total_mass"), io_num(io_map_get(src, "total_mass"), 0.0));
        extra->mass_scale = scale;
        extra->total_mass_kg = total * scale;
        extra->separation_mm = io_num(io_map_get(node, "separation_mm"),
                                      io_num(io_map_get(src, "separation_mm"), 0.0));
    }
out:
    io_doc_free(inc);
    return rc;
}

static int read_heights(const io_doc *doc, const io_node *seq, const char *path, double *out,
                        size_t *n, core_errlist *errs)
{
    *n = 0;
    if (!seq)
        return CORE_OK;
    if (seq->count > PSD_MAX_FRACTIONS) {
        push(errs, doc, seq, path, CORE_EINVAL, "at most %d heights (one per step F1..k)",
             PSD_MAX_FRACTIONS);
        return CORE_EINVAL;
    }
    for (size_t i = 0; i < seq->count; i++)
        out[i] = io_num(seq->items[i], 0.0);
    *n = seq->count;
    return CORE_OK;
}

int io_assess_options_read(const io_doc *doc, const io_node *root, const psd *p,
                           psd_assess_options *o, core_errlist *errs)
{
    psd_assess_options def = PSD_ASSESS_OPTIONS_INIT;
    *o = def;
    const io_node *pm = io_path_get(root, "criteria.packing_model");
    o->pm.rev_width_dmax = io_num(io_map_get(pm, "rev_width_dmax"), o->pm.rev_width_dmax);
    o->pm.rows = io_num(io_map_get(pm, "rows"), o->pm.rows);
    o->pm.filter_ratio = io_num(io_map_get(pm, "filter_ratio"), 0.0);
    o->pm.washout_limit = io_num(io_map_get(pm, "washout_limit"), o->pm.washout_limit);
    const io_node *ch = io_map_get(root, "experimental_homogeneity");
    if (!ch)
        return CORE_OK;
    psd_ch_exp_input *in = &o->ch;
    in->h_max_srt = io_num(io_map_get(ch, "h_max_srt"), 0.0);
    in->h_max_asl = io_num(io_map_get(ch, "h_max_asl"), 0.0);
    in->h_field = io_num(io_map_get(ch, "h_field"), 0.0);
    in->field_volume = io_num(io_map_get(ch, "field_volume"), 0.0);
    in->srt_at = (int)io_num(io_map_get(ch, "srt_at"), 0);
    in->asl_at = (int)io_num(io_map_get(ch, "asl_at"), 0);
    int rc =
        read_heights(doc, io_map_get(ch, "srt_heights"), "experimental_homogeneity.srt_heights",
                     in->srt_heights, &in->n_srt, errs);
    if (!rc)
        rc =
            read_heights(doc, io_map_get(ch, "asl_heights"), "experimental_homogeneity.asl_heights",
                         in->asl_heights, &in->n_asl, errs);
    if (rc)
        return rc;
    double ha, hs, hf;
    core_error e;
    core_error_clear(&e);
    if ((rc = psd_ch_exp_heights(in, p, &ha, &hs, &hf, &e))) {
        io_error_at(&e, doc, ch, "experimental_homogeneity");
        core_errlist_push(errs, &e);
        return rc;
    }
    o->has_ch_exp = 1;
    return CORE_OK;
}

static io_doc_kind detect_kind(const io_node *root)
{
    if (!root || root->kind != IO_MAP)
        return IO_DOC_UNKNOWN;
    if (io_map_get(root, "study") || io_map_get(root, "type"))
        return IO_DOC_JOB;
    if (io_map_get(root, "fractions") || io_map_get(root, "curve"))
        return IO_DOC_PSD;
    return IO_DOC_UNKNOWN;
}

int io_load_document(const char *path, io_doc **out, io_doc_kind *kind, core_errlist *errs)
{
    io_doc *doc = NULL;
    io_schema *schema = NULL;
    core_error e;
    core_error_clear(&e);
    *out = NULL;
    *kind = IO_DOC_UNKNOWN;
    int rc = io_yaml_load_file(path, &doc, errs);
    if (rc)
        return rc == CORE_EIO ? CORE_EIO : CORE_EINVAL;
    io_node *root = io_doc_root(doc);
    io_doc_kind k = detect_kind(root);
    if (k == IO_DOC_UNKNOWN) {
        char found[128];
        io_node_describe(root, found, sizeof found);
        push(errs, doc, root, "", CORE_EINVAL,
             "cannot tell what this document is: a job file is a mapping with 'study' and "
             "'type', a soil file a mapping with 'fractions' or 'curve'; found %s",
             found);
        rc = CORE_EINVAL;
        goto fail;
    }
    if ((rc = io_schema_load(k == IO_DOC_JOB ? "job" : "psd", &schema, &e))) {
        core_errlist_push(errs, &e);
        goto fail;
    }
    size_t before = errs->count;
    io_schema_validate(schema, doc, root, "", errs);
    psd p;
    if (errs->count == before) {
        if ((rc = io_schema_apply_defaults(schema, doc, root)))
            goto fail;
        if (k == IO_DOC_PSD) {
            if (io_map_get(root, "file"))
                push(errs, doc, io_map_get(root, "file"), "file", CORE_EINVAL,
                     "a soil file cannot include another soil file");
            else
                io_psd_read(doc, root, "", &p, NULL, errs);
        } else if (io_map_get(root, "psd")) {
            io_psd_read(doc, io_map_get(root, "psd"), "psd", &p, NULL, errs);
        }
    } else if (k == IO_DOC_JOB && io_map_get(root, "psd")) {
        /* A job's mistakes elsewhere do not hide those of its psd (a soil
         * file that does not exist, shares that do not sum to 100 %): read
         * it when the schema found nothing wrong in it. */
        int clean = 1;
        for (size_t i = before; i < errs->count && clean; i++) {
            const char *ep = errs->items[i].path;
            clean =
                !(strncmp(ep, "psd", 3) == 0 && (ep[3] == '\0' || ep[3] == '.' || ep[3] == '['));
        }
        if (clean)
            io_psd_read(doc, io_map_get(root, "psd"), "psd", &p, NULL, errs);
    }
    if (errs->count != before) {
        rc = CORE_EINVAL;
        goto fail;
    }
    io_schema_free(schema);
    *out = doc;
    *kind = k;
    return CORE_OK;
fail:
    io_schema_free(schema);
    io_doc_free(doc);
    return rc;
}

int io_doc_psd_read(const io_doc *doc, io_doc_kind kind, const char *why, psd *out,
                    io_psd_extra *extra, core_errlist *errs)
{
    const io_node *root = io_doc_root(doc);
    const io_node *node = kind == IO_DOC_JOB ? io_map_get(root, "psd") : root;
    if (!node) {
        core_error e;
        core_error_clear(&e);
        core_error_set(&e, CORE_EINVAL, "this job has no psd block: %s", why);
        io_error_at(&e, doc, root, "");
        core_errlist_push(errs, &e);
        return CORE_EINVAL;
    }
    return io_psd_read(doc, node, kind == IO_DOC_JOB ? "psd" : "", out, extra, errs);
}
