/*
 * job_sections.c - the measure.sections block of the DEM-based job types:
 * sections of a packing rendered into images, their C_H per division (and at
 * the fixed sides the job asks for), the 3D C_H of the packing's voxels, all
 * recorded into the run's metrics and tables.  Split from job_dem.c, which
 * reads and records the rest.
 */
#include "job_dem.h"

#include "analysis.h"

#include "sched_int.h"

#include <math.h>
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* The measure.sections block's scalars and measure.csd's members (defaults:
 * the schema's; the arrays fractions and sides_dmax are read where they are
 * used). */
#define SE(f) offsetof(jd_sec_params, f)
const jb_param jd_section_param_table[] = {
    {"measure.sections.enabled", JB_BOOL, SE(enabled), 1, 0},
    {"measure.sections.every_step", JB_BOOL, SE(every_step), 1, 0},
    {"measure.sections.images", JB_BOOL, SE(images), 1, 0},
    {"measure.sections.spacing_dmax", JB_NUM, SE(spacing_dmax), 1, 0},
    {"measure.sections.px_per_dmax", JB_NUM, SE(px_per_dmax), 1, 0},
    {"measure.sections.max_div", JB_INT, SE(max_div), 1, 0},
    {"measure.sections.compat", JB_STR, SE(compat), 1, 0},
    {"measure.sections.ch3d", JB_BOOL, SE(ch3d), 1, JB_OPTIONAL},
    {"measure.csd.skeleton", JB_INT, SE(csd_skeleton), 1, 0},
    {"measure.csd.window_dmax", JB_NUM, SE(csd_window_dmax), 1, 0},
};
const size_t jd_section_nparams = sizeof jd_section_param_table / sizeof *jd_section_param_table;

int jd_section_params(const sched_run_ctx *ctx, jd_sec_params *sp, core_error *err)
{
    memset(sp, 0, sizeof *sp); /* what an optional key absent leaves */
    return jb_bind(ctx->params, jd_section_param_table, jd_section_nparams, sp, err);
}

/* What rendering the sections of one packing needs (the measure.sections
 * block applied to it). */
typedef struct jd_sec {
    an_packing ap;
    an_slicer *sl;
    an_image img;
    an_grid g;
    an_ch_options co;
    int w, h;
} jd_sec;

static void sec_close(jd_sec *x)
{
    an_image_destroy(&x->img);
    an_slicer_destroy(x->sl);
    an_packing_free(&x->ap);
}

static int sec_open(const io_node *sec, const jd_sec_params *sp, const pack_spheres *s,
                    const psd *p, double cyl_r, double z_top, jd_sec *x, core_error *err)
{
    int rc = CORE_OK;
    memset(x, 0, sizeof *x);
    an_packing_init(&x->ap);
    const io_node *fr = io_map_get(sec, "fractions");
    uint64_t mask = 0;
    for (size_t i = 0; fr && i < fr->count; i++)
        mask |= 1ull << ((int)fr->items[i]->num - 1);
    for (size_t i = 0; i < s->n; i++)
        if ((rc = an_packing_add(&x->ap, s->x[i], s->y[i], s->z[i], s->r[i], s->fraction[i], err)))
            return rc;
    double lo[3], hi[3], dmax = 1e-3 * psd_dmax(p);
    if (cyl_r > 0) {
        if ((rc = an_region_cylinder(0.0, 0.0, cyl_r, 0.0, z_top, 0, lo, hi, err)))
            return rc;
    } else {
        for (int a = 0; a < 3; a++) {
            lo[a] = s->box_lo[a];
            hi[a] = s->box_hi[a];
            x->ap.lo[a] = lo[a];
            x->ap.hi[a] = hi[a];
            x->ap.periodic[a] = s->periodic[a];
        }
    }
    if ((rc = an_grid_make(lo, hi, dmax, sp->px_per_dmax, 0, &x->g, err)))
        return rc;
    an_slice_options so = AN_SLICE_OPTIONS_INIT;
    so.axis = 2;
    so.fractions = mask;
    if ((rc = an_slicer_create(&x->ap, &x->g, &so, &x->sl, err)))
        return rc;
    an_slicer_size(x->sl, &x->w, &x->h);
    if ((rc = an_image_create(&x->img, x->w, x->h, err)))
        return rc;
    an_ch_options co = AN_CH_OPTIONS_INIT;
    co.max_div = sp->max_div;
    co.mode = strcmp(sp->compat, "matlab") == 0 ? AN_CH_MATLAB : AN_CH_CORRECTED;
    x->co = co;
    return CORE_OK;
}

int jd_ch_at(const sched_run_ctx *ctx, const pack_spheres *s, const psd *p, double cyl_r,
             double z_top, const double *z, int nz, double *ch, int *defined, double *solid,
             core_error *err)
{
    const io_node *sec = io_path_get(ctx->params, "measure.sections");
    jd_sec_params sp;
    jd_sec x;
    int rc = jd_section_params(ctx, &sp, err);
    if (rc)
        return rc;
    rc = sec_open(sec, &sp, s, p, cyl_r, z_top, &x, err);
    for (int k = 0; k < nz && !rc; k++) {
        an_ch_result res;
        if ((rc = an_slicer_render_at(x.sl, z[k], &x.img, err)) ||
            (rc = an_ch_compute(&x.img, &x.co, &res, err)))
            break;
        ch[k] = res.ndiv ? res.div[res.ndiv - 1].ch : 0.0;
        defined[k] = res.ndiv ? res.div[res.ndiv - 1].defined : 0;
        if (solid)
            solid[k] = an_image_solid_fraction(&x.img);
    }
    sec_close(&x);
    return rc;
}

/* C_H at the sub-image sides of measure.sections.sides_dmax (in D_max, the
 * same in every cylinder: issue 14, item 3), gathered section by section
 * from the images jd_sections renders anyway: metrics [prefix]ch.side<k>.mean,
 * .cov and .j (sub-images a side).  A side that fits fewer than 2 x 2 times,
 * or whose C_H is undefined in fewer than two sections, gives no metric. */
#define SIDES_MAX 8 /* the schema's maxItems */
typedef struct sec_sides {
    const io_node *sides; /* NULL: none asked, or fewer than two sections */
    int n, px[SIDES_MAX], jn[SIDES_MAX];
    an_ch_workspace *ws;
} sec_sides;
static double side_ch[SIDES_MAX][4096]; /* [side][section], as chv in jd_sections */
static int side_def[SIDES_MAX][4096];

static int sides_open(const io_node *sec, const jd_sec *x, int nl, double dmax, sec_sides *ss,
                      core_error *err)
{
    const io_node *sides = io_map_get(sec, "sides_dmax");
    if (!sides || !sides->count || sides->count > SIDES_MAX || nl < 2)
        return CORE_OK;
    ss->sides = sides;
    ss->n = (int)sides->count;
    for (int i = 0; i < ss->n; i++) {
        ss->px[i] = (int)lround(sides->items[i]->num * dmax / x->g.h);
        memset(side_def[i], 0, sizeof side_def[i]);
    }
    return an_ch_workspace_create(&ss->ws, err);
}

/* Section k: C_H of its image at every side. */
static int sides_add(sec_sides *ss, const jd_sec *x, int k, core_error *err)
{
    an_ch_division d[SIDES_MAX];
    int rc = ss->sides ? an_ch_at_sides(ss->ws, &x->img, &x->co, ss->px, ss->n, d, err) : 0;
    for (int i = 0; ss->sides && !rc && i < ss->n; i++)
        if (d[i].j) { /* else fewer than 2 x 2 sub-images: undefined here */
            side_ch[i][k] = d[i].ch;
            side_def[i][k] = d[i].defined;
            ss->jn[i] = d[i].j;
        }
    return rc;
}

/* The metrics over nl sections (when sink is not NULL); the workspace freed. */
static void sides_close(sec_sides *ss, int nl, const char *prefix, sched_sink *sink)
{
    for (int i = 0; sink && ss->sides && i < ss->n; i++) {
        an_ch_stats st;
        core_error e2;
        core_error_clear(&e2);
        if (!ss->jn[i] || an_ch_stats_compute(side_ch[i], side_def[i], (size_t)nl, &st, &e2))
            continue;
        char name[96];
        double v = ss->sides->items[i]->num;
        snprintf(name, sizeof name, "%sch.side%g.mean", prefix, v);
        sched_sink_metric(sink, name, st.mean, "%");
        snprintf(name, sizeof name, "%sch.side%g.cov", prefix, v);
        sched_sink_metric(sink, name, st.cov, "%");
        snprintf(name, sizeof name, "%sch.side%g.j", prefix, v);
        sched_sink_metric(sink, name, ss->jn[i], "1");
    }
    an_ch_workspace_destroy(ss->ws);
    memset(ss, 0, sizeof *ss);
}

/* 3D C_H (issue 17) of the voxels of the sections' grid, when
 * measure.sections.ch3d is true: the cube at the region's low corner (the
 * floor), the spheres as the particles (an_ch3d_compute).  Table ch3d (row
 * per division: division, side_px, side_dmax, ch or the text undefined,
 * step) and metrics [prefix]ch.3d.jJ (%), [prefix]ch.3d.jJ.side_dmax,
 * [prefix]ch.3d (j = u), [prefix]ch.3d.particles. */
static int sec_ch3d(const jd_sec *x, double dmax, int max_div, const char *prefix, sched_sink *sink,
                    core_error *err)
{
    an_volume v;
    const an_grid *g = &x->g;
    int rc = an_volume_create(&v, g->n[0], g->n[1], g->n[2], err);
    if (rc)
        return rc;
    int32_t *lab =
        core_malloc((size_t)g->n[0] * (size_t)g->n[1] * (size_t)g->n[2] * sizeof *lab + 1);
    an_ch3d_options o = AN_CH3D_OPTIONS_INIT;
    int n0 = g->n[0] < g->n[1] ? g->n[0] : g->n[1];
    n0 = g->n[2] < n0 ? g->n[2] : n0;
    o.max_div = max_div < n0 ? max_div : n0;
    an_ch_result res;
    size_t np = 0;
    if (!lab)
        rc = core_error_set(err, CORE_ENOMEM, "no memory for the labels of the 3D C_H");
    if (!rc && o.max_div >= 1 && !(rc = an_slicer_voxelize(x->sl, &v, lab, err)))
        rc = an_ch3d_compute(&v, lab, an_slicer_images(x->sl), &o, &res, &np, err);
    core_free(lab);
    an_volume_destroy(&v);
    if (rc || o.max_div < 1)
        return rc;
    long step = 0; /* "stepK." of an SFT's every_step, else 0 */
    if (strncmp(prefix, "step", 4) == 0)
        step = strtol(prefix + 4, NULL, 10);
    char name[96];
    for (int j = 0; j < res.ndiv; j++) {
        const an_ch_division *d = &res.div[j];
        long row = step * AN_CH_MAX_DIV + j;
        double side = d->side_px * g->h / dmax;
        sched_sink_cell(sink, "ch3d", row, "division", d->j, NULL);
        sched_sink_cell(sink, "ch3d", row, "side_px", d->side_px, NULL);
        sched_sink_cell(sink, "ch3d", row, "side_dmax", side, NULL);
        sched_sink_cell(sink, "ch3d", row, "ch", d->defined ? d->ch : 0,
                        d->defined ? NULL : "undefined");
        if (prefix[0])
            sched_sink_cell(sink, "ch3d", row, "step", 0, prefix);
        if (!d->defined)
            continue; /* absent, never NaN */
        snprintf(name, sizeof name, "%sch.3d.j%d", prefix, d->j);
        sched_sink_metric(sink, name, d->ch, "%");
        snprintf(name, sizeof name, "%sch.3d.j%d.side_dmax", prefix, d->j);
        sched_sink_metric(sink, name, side, "1");
        if (j + 1 == res.ndiv) {
            snprintf(name, sizeof name, "%sch.3d", prefix);
            sched_sink_metric(sink, name, d->ch, "%");
        }
    }
    snprintf(name, sizeof name, "%sch.3d.particles", prefix);
    sched_sink_metric(sink, name, (double)np, "1");
    return CORE_OK;
}

int jd_sections(const sched_run_ctx *ctx, const pack_spheres *s, const psd *p, double cyl_r,
                double z_top, const char *prefix, long *row0, sched_sink *sink, core_error *err)
{
    const io_node *sec = io_path_get(ctx->params, "measure.sections");
    jd_sec_params sp;
    int rc = jd_section_params(ctx, &sp, err);
    if (rc || !sec || !sp.enabled)
        return rc;
    jd_sec x;
    sec_sides ss;
    memset(&ss, 0, sizeof ss);
    if ((rc = sec_open(sec, &sp, s, p, cyl_r, z_top, &x, err)))
        goto out;
    double dmax = 1e-3 * psd_dmax(p);
    an_grid g = x.g;
    int w = x.w;
    int layers[4096], nl = 0;
    double spacing = dmax * sp.spacing_dmax;
    an_slicer_layers(x.sl, spacing, layers, 4096, &nl);
    if ((rc = sides_open(sec, &x, nl, dmax, &ss, err)))
        goto out;
    an_ch_options co = x.co;
    static double chv[AN_CH_MAX_DIV][4096];
    static int chd[AN_CH_MAX_DIV][4096];
    static double zs[4096];
    int ndiv = 0;
    /* The images go into the run's HDF5 file as /sections/[<step>/]NNNN
     * (rows x columns, 1 solid, 0 pore; row 0 at the region's low y) with
     * their heights in /sections/[<step>/]z (m). */
    int keep_images = sp.images;
    char group[96];
    size_t plen = strlen(prefix);
    snprintf(group, sizeof group, "/sections/%.*s%s", (int)(plen ? plen - 1 : 0), prefix,
             plen ? "/" : "");
    for (int k = 0; k < nl; k++) {
        if ((rc = an_slicer_render(x.sl, layers[k], &x.img, err)))
            goto out;
        zs[k] = g.lo[2] + (layers[k] + 0.5) * g.h;
        if (keep_images) {
            char path[128];
            size_t dims[2] = {(size_t)x.img.h, (size_t)x.img.w};
            snprintf(path, sizeof path, "%s%04d", group, k);
            if ((rc = sched_sink_dataset_u8(sink, path, 2, dims, x.img.px)))
                goto out; /* the sink keeps the HDF5 error's message */
        }
        an_ch_result res;
        if ((rc = an_ch_compute(&x.img, &co, &res, err)) || (rc = sides_add(&ss, &x, k, err)))
            goto out;
        ndiv = res.ndiv;
        double zc = zs[k];
        for (int j = 0; j < res.ndiv; j++) {
            long row = (*row0)++;
            char tbl[64];
            snprintf(tbl, sizeof tbl, "ch_sections");
            sched_sink_cell(sink, tbl, row, "section", zc, NULL);
            sched_sink_cell(sink, tbl, row, "division", res.div[j].j, NULL);
            sched_sink_cell(sink, tbl, row, "side_px", res.div[j].side_px, NULL);
            sched_sink_cell(sink, tbl, row, "solid_fraction", an_image_solid_fraction(&x.img),
                            NULL);
            if (res.div[j].defined)
                sched_sink_cell(sink, tbl, row, "ch", res.div[j].ch, NULL);
            else
                sched_sink_cell(sink, tbl, row, "ch", 0, "undefined");
            if (prefix[0])
                sched_sink_cell(sink, tbl, row, "step", 0, prefix);
            chv[j][k] = res.div[j].ch;
            chd[j][k] = res.div[j].defined;
        }
    }
    if (keep_images && nl > 0) {
        char path[128];
        size_t dims[1] = {(size_t)nl};
        snprintf(path, sizeof path, "%sz", group);
        if ((rc = sched_sink_dataset(sink, path, 1, dims, zs)))
            goto out; /* the sink keeps the HDF5 error's message */
    }
    if (sp.ch3d && (rc = sec_ch3d(&x, dmax, sp.max_div, prefix, sink, err)))
        goto out;
    char name[96];
    snprintf(name, sizeof name, "%ssections", prefix);
    sched_sink_metric(sink, name, nl, "1");
    snprintf(name, sizeof name, "%ssection_px", prefix);
    sched_sink_metric(sink, name, w, "px");
    for (int j = 0; j < ndiv; j++) {
        an_ch_stats st;
        core_error e2;
        core_error_clear(&e2);
        if (an_ch_stats_compute(chv[j], chd[j], (size_t)nl, &st, &e2) != CORE_OK)
            continue; /* undefined: recorded as absent, never NaN */
        snprintf(name, sizeof name, "%sch.j%d.mean", prefix, j + 1);
        sched_sink_metric(sink, name, st.mean, "%");
        snprintf(name, sizeof name, "%sch.j%d.cov", prefix, j + 1);
        sched_sink_metric(sink, name, st.cov, "%");
        if (j + 1 == ndiv) {
            snprintf(name, sizeof name, "%sch", prefix);
            sched_sink_metric(sink, name, st.mean, "%");
            snprintf(name, sizeof name, "%sch_cov", prefix);
            sched_sink_metric(sink, name, st.cov, "%");
            snprintf(name, sizeof name, "%sch_quality", prefix);
            sched_sink_metric(sink, name, st.quality, "class");
        }
    }
    snprintf(name, sizeof name, "%sch_mode", prefix);
    sched_sink_metric(sink, name, co.mode, "mode");
    sides_close(&ss, nl, prefix, sink);
out:
    sides_close(&ss, 0, prefix, NULL);
    sec_close(&x);
    return rc;
}
