/*
 * job_dem.c - shared reading and recording of the DEM-based job types.
 */
#include "job_dem.h"

#include "analysis.h"

#include "sched_int.h"

#include <math.h>
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* ---- parameter tables: the job file's paths into the pack options ------------ */

#define MO(f) offsetof(dem_material, f)
static const jb_param kMaterialParams[] = {
    {"material.youngs_modulus", JB_NUM, MO(youngs), 1, 0},
    {"material.poisson", JB_NUM, MO(poisson), 1, 0},
    {"material.restitution", JB_NUM, MO(restitution), 1, 0},
    {"material.friction", JB_NUM, MO(friction), 1, 0},
    {"material.rolling_friction", JB_NUM, MO(rolling_friction), 1, 0},
    {"material.cohesion_energy_density", JB_NUM, MO(cohesion), 1, 0},
};

/* The stiffness rule's own keys. */
typedef struct stress_rule {
    double eref;
    const char *mode;
} stress_rule;
#define SO(f) offsetof(stress_rule, f)
static const jb_param kStressParams[] = {
    {"material.reference_youngs_modulus", JB_NUM, SO(eref), 1, 0},
    {"material.stresses", JB_STR, SO(mode), 1, 0},
};

#define PO(f) offsetof(pack_pour_options, f)
static const jb_param kPourParams[] = {
    {"dem.insertion_fraction", JB_NUM, PO(insertion_fraction), 1, 0},
    {"dem.settle_speed", JB_NUM, PO(settle_speed), 1, 0},
    {"dem.settle_tmin", JB_NUM, PO(settle_tmin), 1, 0},
    {"dem.settle_exclude", JB_NUM, PO(settle_exclude), 1, 0},
    {"dem.max_time", JB_NUM, PO(max_time), 1, 0},
    {"dem.dt_fraction", JB_NUM, PO(dt_fraction), 1, 0},
    {"dem.dt", JB_NUM, PO(dt), 1, JB_OPTIONAL},
    {"dem.overlap_limit", JB_NUM, PO(overlap_limit), 1, 0},
    {"dem.threads", JB_INT, PO(threads), 1, 0},
    {"dem.skin_steps", JB_NUM, PO(skin_steps), 1, 0},
    {"dem.rotation", JB_NOT, PO(no_rotation), 1, JB_OPTIONAL},
    {"dem.contact_law", JB_STR, PO(contact_law), 1, JB_OPTIONAL},
    {"output.frame_every", JB_NUM, PO(monitor.frame_every), 1, 0},
    {"deposition.method", JB_STR, PO(deposition.method), 1, 0},
    {"deposition.stream.rate", JB_NUM, PO(deposition.stream.rate), 1, 0},
    {"deposition.stream.velocity", JB_NUM, PO(deposition.stream.velocity), 1, 0},
    {"deposition.stream.region_height", JB_NUM, PO(deposition.stream.region_height), 1e-3, 0},
    {"deposition.stream.region_bottom", JB_NUM, PO(deposition.stream.region_bottom), 1e-3, 0},
    {"deposition.stream.fill", JB_NUM, PO(deposition.stream.fill), 1, 0},
    {"deposition.tube.radius", JB_NUM, PO(deposition.tube.radius), 1e-3, 0},
    {"deposition.tube.lift_speed", JB_NUM, PO(deposition.tube.lift_speed), 1, 0},
    {"deposition.pluviation.rate", JB_NUM, PO(deposition.pluviation.rate), 1, 0},
    {"deposition.pluviation.drop_height", JB_NUM, PO(deposition.pluviation.drop_height), 1e-3, 0},
    {"deposition.pluviation.velocity", JB_NUM, PO(deposition.pluviation.velocity), 1, 0},
    {"deposition.pluviation.fill", JB_NUM, PO(deposition.pluviation.fill), 1, 0},
    {"deposition.layers.count", JB_INT, PO(deposition.layers.count), 1, 0},
    {"deposition.layers.method", JB_STR, PO(deposition.layers.method), 1, 0},
    {"deposition.layers.compact", JB_BOOL, PO(deposition.layers.compact), 1, 0},
    {"compaction.method", JB_STR, PO(compaction.method), 1, 0},
    {"compaction.stress", JB_NUM, PO(compaction.stress), 1e3, 0}, /* kPa; the rule below */
    {"compaction.plate_speed", JB_NUM, PO(compaction.plate_speed), 1, 0},
    {"compaction.tolerance", JB_NUM, PO(compaction.tolerance), 1, 0},
    {"compaction.unload", JB_BOOL, PO(compaction.unload), 1, 0},
    {"compaction.start", JB_NUM, PO(compaction.start), 1e-3, 0},
    {"compaction.distance", JB_NUM, PO(compaction.distance), 1e-3, 0},
    {"compaction.speed", JB_NUM, PO(compaction.speed), 1, 0},
    {"measure.layers", JB_INT, PO(layers), 1, 0},
    {"measure.annp_gap", JB_NUM, PO(annp_gap), 1e-3, 0},
};
#define NELEM(a) (sizeof(a) / sizeof *(a))

const jb_param *jd_param_table(const char *name, size_t *n)
{
    if (strcmp(name, "material") == 0) {
        *n = NELEM(kMaterialParams);
        return kMaterialParams;
    }
    if (strcmp(name, "stress") == 0) {
        *n = NELEM(kStressParams);
        return kStressParams;
    }
    if (strcmp(name, "pour") == 0) {
        *n = NELEM(kPourParams);
        return kPourParams;
    }
    if (strcmp(name, "sections") == 0) {
        *n = jd_section_nparams;
        return jd_section_param_table;
    }
    if (strcmp(name, "mfba") == 0) {
        *n = jd_mfba_nparams;
        return jd_mfba_params;
    }
    *n = 0;
    return NULL;
}

int jd_read_psd(const sched_run_ctx *ctx, psd *p, double *mass_kg, core_error *err)
{
    io_psd_extra extra;
    core_errlist errs;
    core_errlist_init(&errs);
    int rc = io_psd_read(ctx->doc, io_map_get(ctx->params, "psd"), "psd", p, &extra, &errs);
    if (rc) {
        char buf[1400];
        core_error_set(err, rc, "%s",
                       errs.count ? core_error_format(&errs.items[0], buf, sizeof buf) : "bad psd");
        core_errlist_free(&errs);
        return rc;
    }
    core_errlist_free(&errs);
    *mass_kg = extra.total_mass_kg;
    return CORE_OK;
}

int jd_read_material(const io_node *root, const psd *p, int gravity, dem_material *m,
                     double *stress_factor, core_error *err)
{
    dem_material d = DEM_MATERIAL_INIT;
    stress_rule sr;
    int rc = jb_bind(root, kMaterialParams, NELEM(kMaterialParams), &d, err);
    if (!rc)
        rc = jb_bind(root, kStressParams, NELEM(kStressParams), &sr, err);
    if (rc)
        return rc;
    d.density = p->density;
    /* SJKR at a reduced E: the overlaps grow as E^(-2/3) under the same
     * forces, and with them the intersection area, so k_c is scaled by
     * (E / E_ref)^(2/3) to keep the attraction's ratio to the contact force
     * the reference material's. */
    d.cohesion *= pow(d.youngs / sr.eref, 2.0 / 3.0);
    *m = d;
    /* keep_ratio always scales; auto only without gravity (mfba) here, and
     * under gravity where the overlap asks for it (jd_pour_options) */
    int scale = strcmp(sr.mode, "keep_ratio") == 0 || (strcmp(sr.mode, "auto") == 0 && !gravity);
    *stress_factor = scale ? d.youngs / sr.eref : 1.0;
    return CORE_OK;
}

int jd_pour_options(const sched_run_ctx *ctx, const psd *p, pack_pour_options *o, sched_sink *sink,
                    core_error *err)
{
    const io_node *root = ctx->params;
    pack_pour_options d = PACK_POUR_OPTIONS_INIT;
    double sf;
    int rc = jd_read_material(root, p, 1, &d.material, &sf, err);
    if (!rc)
        rc = jb_bind(root, kPourParams, NELEM(kPourParams), &d, err);
    if (rc)
        return rc;
    const io_node *dia = io_path_get(root, "container.diameter");
    const io_node *diad = io_path_get(root, "container.diameter_dmax");
    if (dia)
        d.container_diameter = 1e-3 * dia->num;
    else if (diad)
        d.container_diameter = 1e-3 * diad->num * psd_dmax(p);
    else
        return core_error_set(err, CORE_EINVAL,
                              "container: give diameter (mm) or diameter_dmax (x D_max)");
    /* The plate stress under gravity (material.stresses: auto): as given,
     * unless its Hertz overlap on the largest grain at this E would pass half
     * the overlap limit: a grain of radius r under the plate carries about
     * sigma (2r)^2, so delta / r = (3 sigma (2r)^2 / (4 E* sqrt(r)))^(2/3) / r
     * with E* = E / (2 (1 - nu^2)) (the plate has the grains' material). */
    const double asked = d.compaction.stress;
    const char *mode = io_str(io_path_get(root, "material.stresses"), "auto");
    if (strcmp(mode, "auto") == 0 && asked > 0) {
        double r = 0.5e-3 * psd_dmax(p), nu = d.material.poisson;
        double estar = d.material.youngs / (2.0 * (1.0 - nu * nu));
        double delta = pow(3.0 * asked * 4.0 * r * r / (4.0 * estar * sqrt(r)), 2.0 / 3.0) / r;
        if (delta > 0.5 * d.overlap_limit) {
            stress_rule sr;
            if ((rc = jb_bind(root, kStressParams, NELEM(kStressParams), &sr, err)))
                return rc;
            sf = d.material.youngs / sr.eref;
            core_log(CORE_LOG_WARN,
                     "compaction: %g kPa at E = %g Pa would overlap the largest grains by %.3g of "
                     "their radius (more than half of dem.overlap_limit %g): the plate stress is "
                     "scaled by E / reference E to %g Pa",
                     1e-3 * asked, d.material.youngs, delta, d.overlap_limit, asked * sf);
        }
    }
    d.compaction.stress = asked * sf;
    d.seed = ctx->seed;
    d.stream = 1;
    sched_sink_metric(sink, "compaction.stress_asked", asked, "Pa");
    sched_sink_metric(sink, "compaction.stress_applied", d.compaction.stress, "Pa");
    sched_sink_metric(sink, "compaction.p_over_e", d.compaction.stress / d.material.youngs, "1");
    sched_sink_metric(sink, "material.youngs_modulus", d.material.youngs, "Pa");
    sched_sink_metric(sink, "material.cohesion_applied", d.material.cohesion, "J/m3");
    sched_sink_metric(sink, "container.diameter", d.container_diameter, "m");
    *o = d;
    return CORE_OK;
}

int jd_read_sample(const sched_run_ctx *ctx, const char *what, psd *p, double *mass_kg,
                   pack_pour_options *o, sched_sink *sink, core_error *err)
{
    int rc = jd_read_psd(ctx, p, mass_kg, err);
    if (rc)
        return rc;
    if (!(*mass_kg > 0))
        return core_error_set(err, CORE_EINVAL, "psd.total_mass (kg) is needed for %s", what);
    return jd_pour_options(ctx, p, o, sink, err);
}

/* ---- series --------------------------------------------------------------- */

#define JD_MAX_SERIES 8

struct jd_series {
    sched_sink *sink;
    int n;
    struct {
        char name[32];
        double *tv;
        size_t len, cap;
    } s[JD_MAX_SERIES];
    int failed;
};

static int mon_stop(void *ctx)
{
    jd_series *s = ctx;
    return sched_sink_should_stop(s->sink);
}

static void mon_progress(void *ctx, double f)
{
    jd_series *s = ctx;
    sched_sink_progress(s->sink, f);
}

static void mon_report(void *ctx, const pack_progress *p)
{
    jd_series *s = ctx;
    sched_sink_report(s->sink, p->fraction, p->phase, p->time, p->particle_steps);
}

static void mon_series(void *ctx, const char *name, double t, double v)
{
    jd_series *s = ctx;
    int k;
    for (k = 0; k < s->n; k++)
        if (strcmp(s->s[k].name, name) == 0)
            break;
    if (k == s->n) {
        if (s->n == JD_MAX_SERIES)
            return;
        snprintf(s->s[k].name, sizeof s->s[k].name, "%s", name);
        s->n++;
    }
    if (core_grow((void **)&s->s[k].tv, &s->s[k].cap, 2 * (s->s[k].len + 1), sizeof(double))) {
        s->failed = 1;
        return;
    }
    s->s[k].tv[2 * s->s[k].len] = t;
    s->s[k].tv[2 * s->s[k].len + 1] = v;
    s->s[k].len++;
}

/* A frame while the engine runs (output.frame_every): the particles in the
 * engine's current order, with their ids, velocities and the box. */
static int mon_frame(void *ctx, const dem_world *w)
{
    jd_series *s = ctx;
    dem_particles p;
    dem_world_get_particles(w, &p);
    double box[6];
    int periodic[3];
    dem_world_get_box(w, box, box + 3, periodic);
    sched_frame f = {dem_world_get_time(w),
                     p.n,
                     p.n ? &p.x[0][0] : NULL,
                     p.radius,
                     p.group,
                     p.n ? &p.v[0][0] : NULL,
                     NULL,
                     dem_world_get_step(w),
                     p.id,
                     box,
                     periodic};
    return sched_sink_frame(s->sink, &f);
}

/* The series kept so far, as bytes: a count, then per series its name,
 * its length and its (t, value) pairs. */
static int series_save(const jd_series *s, core_buf *b)
{
    uint32_t n = (uint32_t)s->n;
    core_buf_append(b, (const char *)&n, sizeof n);
    for (int k = 0; k < s->n; k++) {
        uint64_t len = s->s[k].len;
        core_buf_append(b, s->s[k].name, sizeof s->s[k].name);
        core_buf_append(b, (const char *)&len, sizeof len);
        if (len)
            core_buf_append(b, (const char *)s->s[k].tv, (size_t)(2 * len * sizeof(double)));
    }
    return b->failed ? CORE_ENOMEM : CORE_OK;
}

int jd_series_restore(jd_series *s, const void *buf, size_t len, core_error *err)
{
    const unsigned char *p = buf, *end = p + len;
    uint32_t n;
    if (len < sizeof n)
        return core_error_set(err, CORE_EINVAL, "the checkpoint's series are truncated");
    memcpy(&n, p, sizeof n);
    p += sizeof n;
    if (n > JD_MAX_SERIES)
        return core_error_set(err, CORE_EINVAL, "the checkpoint's series are corrupt");
    for (uint32_t k = 0; k < n; k++) {
        uint64_t m;
        if ((size_t)(end - p) < sizeof s->s[k].name + sizeof m)
            return core_error_set(err, CORE_EINVAL, "the checkpoint's series are truncated");
        memcpy(s->s[k].name, p, sizeof s->s[k].name);
        s->s[k].name[sizeof s->s[k].name - 1] = '\0';
        p += sizeof s->s[k].name;
        memcpy(&m, p, sizeof m);
        p += sizeof m;
        if ((size_t)(end - p) / (2 * sizeof(double)) < m)
            return core_error_set(err, CORE_EINVAL, "the checkpoint's series are truncated");
        if (core_grow((void **)&s->s[k].tv, &s->s[k].cap, 2 * (size_t)m + 2, sizeof(double)))
            return core_error_set(err, CORE_ENOMEM, "out of memory");
        memcpy(s->s[k].tv, p, (size_t)(2 * m * sizeof(double)));
        p += 2 * m * sizeof(double);
        s->s[k].len = (size_t)m;
    }
    s->n = (int)n;
    return CORE_OK;
}

static int mon_checkpoint_due(void *ctx)
{
    jd_series *s = ctx;
    return sched_sink_checkpoint_due(s->sink);
}

static int mon_checkpoint(void *ctx, const void *state, size_t len, const char *where)
{
    jd_series *s = ctx;
    core_buf b;
    core_buf_init(&b);
    core_error e;
    core_error_clear(&e);
    int rc = series_save(s, &b);
    if (!rc)
        rc = sched_sink_checkpoint(s->sink, state, len, b.data, b.len, where, &e);
    if (rc)
        core_log(CORE_LOG_ERROR, "checkpoint: %s", e.msg[0] ? e.msg : "out of memory");
    core_buf_free(&b);
    return rc;
}

int jd_series_open(const sched_run_ctx *ctx, sched_sink *sink, pack_monitor *m, int resume,
                   jd_series **out, core_error *err)
{
    *out = NULL;
    jd_series *s = core_calloc(1, sizeof *s);
    if (!s)
        return core_error_set(err, CORE_ENOMEM, "out of memory");
    s->sink = sink;
    m->ctx = s;
    m->should_stop = mon_stop;
    m->progress = mon_progress;
    m->report = mon_report;
    m->series = mon_series;
    m->frame = mon_frame; /* used when m->frame_every > 0 */
    m->checkpoint_due = mon_checkpoint_due;
    m->checkpoint = mon_checkpoint;
    if (resume && ctx->resume_pack) {
        int rc = jd_series_restore(s, ctx->resume_job, ctx->resume_job_len, err);
        if (rc) {
            jd_series_destroy(s);
            return rc;
        }
        m->resume_from = ctx->resume_pack;
        m->resume_len = ctx->resume_pack_len;
    }
    *out = s;
    return CORE_OK;
}

int jd_series_flush(jd_series *s, const char *prefix)
{
    for (int k = 0; k < s->n; k++) {
        char path[128];
        size_t dims[2] = {s->s[k].len, 2};
        snprintf(path, sizeof path, "/series/%s%s", prefix, s->s[k].name);
        int rc = sched_sink_dataset(s->sink, path, 2, dims, s->s[k].tv);
        if (rc)
            return rc;
        s->s[k].len = 0;
    }
    return CORE_OK;
}

void jd_series_destroy(jd_series *s)
{
    if (!s)
        return;
    for (int k = 0; k < s->n; k++)
        core_free(s->s[k].tv);
    core_free(s);
}

/* ---- recording ---------------------------------------------------------------- */

int jd_frame(sched_sink *sink, const pack_spheres *s, double time, uint64_t step)
{
    double *pos = core_malloc((s->n ? s->n : 1) * 3 * sizeof *pos);
    if (!pos)
        return CORE_ENOMEM;
    for (size_t i = 0; i < s->n; i++) {
        pos[3 * i] = s->x[i];
        pos[3 * i + 1] = s->y[i];
        pos[3 * i + 2] = s->z[i];
    }
    /* the packing's box: periodic, or the spheres' bounding box that
     * pack_spheres_of_world (or the lattice) already holds */
    double box[6] = {s->box_lo[0], s->box_lo[1], s->box_lo[2],
                     s->box_hi[0], s->box_hi[1], s->box_hi[2]};
    int has_box =
        s->box_hi[0] > s->box_lo[0] && s->box_hi[1] > s->box_lo[1] && s->box_hi[2] > s->box_lo[2];
    sched_frame f = {time,       s->n, pos,  s->r, s->fraction,
                     NULL,       NULL, step, NULL, has_box ? box : NULL,
                     s->periodic};
    int rc = sched_sink_frame(sink, &f);
    core_free(pos);
    return rc;
}

void jd_pour_metrics(sched_sink *sink, const char *prefix, const psd *p, const pack_pour_result *r)
{
    char name[96];
#define M(key, value, unit)                                                                        \
    do {                                                                                           \
        snprintf(name, sizeof name, "%s%s", prefix, key);                                          \
        sched_sink_metric(sink, name, value, unit);                                                \
    } while (0)
    M("porosity", r->porosity, "1");
    M("bed_height", r->bed_height, "m");
    if (r->porosity_core > 0) {
        M("porosity_core", r->porosity_core, "1");
        M("porosity_ring", r->porosity_ring, "1");
    }
    M("porosity_poured", r->porosity_poured, "1");
    M("bed_height_poured", r->bed_height_poured, "m");
    M("layer_porosity_cov", r->layer_porosity_cov, "%");
    M("annp", r->annp, "1");
    M("coordination", r->coordination, "1");
    M("plate_stress", r->plate_stress, "Pa");
    if (r->plate_stress != 0.0 || r->plate_travel != 0.0) {
        M("plate_travel", r->plate_travel, "m");
        M("compaction.stress_ratio_selfweight", r->stress_ratio_selfweight, "1");
        if (r->stress_ratio_selfweight < 1.0)
            core_log(CORE_LOG_WARN,
                     "%scompaction: the plate presses with %.3g Pa, %.3g of the self-weight at the "
                     "base of the bed (rho_b g H): it hardly compacts it (material.stresses: "
                     "absolute or auto applies the stress as given)",
                     prefix, r->plate_stress, r->stress_ratio_selfweight);
    }
    M("deposition.impact_speed_max", r->deposit.impact_speed_max, "m/s");
    M("deposition.placing_time", r->deposit.placing_time, "s");
    M("deposition.batches", (double)r->deposit.batches, "1");
    if (r->deposit.speed_bound > 0)
        M("deposition.speed_bound", r->deposit.speed_bound, "m/s");
    if (r->deposit.mass_lag_max > 0)
        M("deposition.mass_lag_max", r->deposit.mass_lag_max, "kg");
    if (r->deposit.tube_lift > 0) {
        M("deposition.tube_lift", r->deposit.tube_lift, "m");
        M("deposition.outside_tube", (double)r->deposit.outside_tube, "1");
    }
    if (r->bed_height_loaded > 0) {
        M("bed_height_loaded", r->bed_height_loaded, "m");
        M("porosity_loaded", r->porosity_loaded, "1");
        M("rebound", 100.0 * (r->bed_height - r->bed_height_loaded) / r->bed_height_loaded, "%");
    }
    M("overlap_max", r->overlap_max, "1");
    /* the final state's SHA-256: a resumed run must end with the same */
    snprintf(name, sizeof name, "%ssha256", prefix);
    sched_sink_cell(sink, "world_state", 0, name, 0, r->state_hash);
    M("particles", (double)r->n, "1");
    M("mass", r->mass_kg, "kg");
    M("steps", (double)r->steps, "1");
    M("dt", r->dt, "s");
    M("rayleigh_time", r->t_rayleigh, "s");
    M("particle_steps", r->particle_steps, "1");
    for (size_t f = 0; f < p->n; f++) {
        char key[64];
        snprintf(key, sizeof key, "annp.%s", p->f[f].name);
        M(key, r->annp_fraction[f], "1");
        snprintf(key, sizeof key, "coordination.%s", p->f[f].name);
        M(key, r->coordination_fraction[f], "1");
        snprintf(key, sizeof key, "count.%s", p->f[f].name);
        M(key, (double)r->count[f], "1");
    }
    for (int k = 0; k < r->layers; k++) {
        char key[64];
        snprintf(key, sizeof key, "layer%d.porosity", k + 1);
        M(key, r->layer_porosity[k], "1");
    }
#undef M
}
