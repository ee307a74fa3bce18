/*
 * sections.c - C_H of a packing (thesis section 5.5): sections every
 * spacing (D_max / 2 by default, the thesis's maximum) perpendicular to one
 * axis, C_H of each for j = 1..u, and per j the mean, the COV of C_H over
 * the sections and its quality class after Phoon (Table 5.1).
 */
#include "an_internal.h"

#include <string.h>

void an_sections_free(an_sections *s)
{
    core_free(s->s);
    memset(s, 0, sizeof *s);
}

int an_sections_ch(const an_packing *p, const double *lo, const double *hi,
                   const an_section_options *opt, an_sections *out, core_error *err)
{
    static const an_section_options defaults = AN_SECTION_OPTIONS_INIT;
    if (!opt)
        opt = &defaults;
    memset(out, 0, sizeof *out);
    double blo[3], bhi[3];
    an_region_box(p, blo, bhi);
    if (!lo)
        lo = blo;
    if (!hi)
        hi = bhi;
    out->dmax = opt->dmax > 0 ? opt->dmax : an_packing_dmax(p);
    out->axis = opt->slice.axis;
    int rc = an_grid_make(lo, hi, out->dmax, opt->px_per_dmax, opt->px_across, &out->grid, err);
    if (rc)
        return rc;
    an_slicer *sl = NULL;
    an_ch_workspace *ws = NULL;
    an_image img = {0, 0, NULL};
    int *layers = NULL;
    double *ch = NULL;
    int *def = NULL;
    if ((rc = an_slicer_create(p, &out->grid, &opt->slice, &sl, err)) ||
        (rc = an_ch_workspace_create(&ws, err)))
        goto out;
    int w, h, nl;
    an_slicer_size(sl, &w, &h);
    if ((rc = an_image_create(&img, w, h, err)))
        goto out;
    int count = an_slicer_count(sl);
    layers = core_malloc(sizeof *layers * (size_t)(count + 1));
    if (!layers) {
        rc = core_error_set(err, CORE_ENOMEM, "no memory for the section list");
        goto out;
    }
    an_slicer_layers(sl, opt->spacing > 0 ? opt->spacing : 0.5 * out->dmax, layers, count, &nl);
    out->s = core_calloc((size_t)nl + 1, sizeof *out->s);
    ch = core_malloc(sizeof *ch * ((size_t)nl + 1));
    def = core_malloc(sizeof *def * ((size_t)nl + 1));
    if (!out->s || !ch || !def) {
        rc = core_error_set(err, CORE_ENOMEM, "no memory for %d sections", nl);
        goto out;
    }
    double solid = 0;
    for (int i = 0; i < nl; i++) {
        an_section *s = &out->s[i];
        s->layer = layers[i];
        s->coord = out->grid.lo[out->axis] + (layers[i] + 0.5) * out->grid.h;
        if ((rc = an_slicer_render(sl, layers[i], &img, err)))
            goto out;
        s->solid_fraction = an_image_solid_fraction(&img);
        solid += s->solid_fraction;
        if (opt->on_section && (rc = opt->on_section(opt->ctx, (size_t)i, layers[i], &img, err)))
            goto out;
        if ((rc = an_ch_compute_ws(ws, &img, &opt->ch, &s->ch, err)))
            goto out;
        out->n = (size_t)i + 1;
    }
    out->mean_porosity = nl ? 1.0 - solid / nl : 0.0;
    out->ndiv = nl ? out->s[0].ch.ndiv : 0;
    for (int j = 0; j < out->ndiv; j++) {
        for (int i = 0; i < nl; i++) {
            ch[i] = out->s[i].ch.div[j].ch;
            def[i] = out->s[i].ch.div[j].defined;
        }
        core_error e2;
        core_error_clear(&e2);
        out->stats_rc[j] = an_ch_stats_compute(ch, def, (size_t)nl, &out->stats[j], &e2);
    }
out:
    core_free(layers);
    core_free(ch);
    core_free(def);
    an_image_destroy(&img);
    an_ch_workspace_destroy(ws);
    an_slicer_destroy(sl);
    if (rc)
        an_sections_free(out);
    return rc;
}
