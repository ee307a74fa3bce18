/*
 * layered.c - layered sample preparations of the suffusion tests (thesis
 * 6.4.1, Table 6.3, Fig. 6.14): the sample built in the cylinder at once,
 * in layers, in layers of sublayers, or with the fractions placed in
 * descending size from the bottom to the top of each layer (or of the whole
 * sample).  Every placement is a pour (pour.c's insertion, settling and
 * compaction helpers, pack_internal.h) onto the bed of the placements before
 * it; the plate of a layer's compaction is lifted off before the next
 * placement by carrying the particles at rest into a new world.
 */
#include "pack_internal.h"

#include <math.h>
#include <string.h>

static const char *const prep_names[] = {"at_once", "layers", "sublayers", "descending"};

int pack_prep_from_name(const char *name, pack_prep_kind *kind)
{
    for (int k = 0; name && k < 4; k++)
        if (strcmp(name, prep_names[k]) == 0) {
            *kind = (pack_prep_kind)k;
            return CORE_OK;
        }
    return CORE_EINVAL;
}

const char *pack_prep_name(pack_prep_kind kind)
{
    return (unsigned)kind < 4 ? prep_names[kind] : "?";
}

void pack_layered_result_free(pack_layered_result *r)
{
    pack_pour_result_free(&r->pour);
    core_free(r->layer_of);
    r->layer_of = NULL;
}

/* One placement: the particles with place[i] == its index, poured onto the
 * bed, then (compact) compacted. */
typedef struct placement {
    int layer; /* -1: the sample is placed in one go, layers are cut by height */
    int compact;
    int one_fraction; /* particles of one size range only */
} placement;

/* Every particle of the sample with the placement it belongs to. */
typedef struct sample {
    size_t n;
    double *r;
    int *frac, *place;
    placement pl[PACK_MAX_LAYERS * PSD_MAX_FRACTIONS];
    int npl;
} sample;

static void sample_free(sample *s)
{
    core_free(s->r);
    core_free(s->frac);
    core_free(s->place);
}

/* Append the particles of mass_kg of the PSD (stream sub) to s; with
 * by_fraction each fraction becomes its own placement, coarsest first. */
static int sample_draw(sample *s, const psd *p, double mass_kg, const pack_layered_options *o,
                       uint64_t sub, int layer, int by_fraction, int compact_last, core_error *err)
{
    double *r = NULL;
    int *f = NULL;
    size_t n = 0;
    int rc = pack_psd_particles(p, mass_kg, o->pour.seed, core_rng_substream(o->pour.stream, sub),
                                &r, &f, &n, err);
    if (rc)
        return rc;
    double *nr = core_realloc(s->r, (s->n + n + 1) * sizeof *nr);
    if (nr)
        s->r = nr;
    int *nf = core_realloc(s->frac, (s->n + n + 1) * sizeof *nf);
    if (nf)
        s->frac = nf;
    int *np = core_realloc(s->place, (s->n + n + 1) * sizeof *np);
    if (np)
        s->place = np;
    if (!nr || !nf || !np) {
        rc = core_error_set(err, CORE_ENOMEM, "out of memory for %zu particles", s->n + n);
        goto out;
    }
    int first = s->npl;
    int nfr = by_fraction ? (int)p->n : 1;
    if (s->npl + nfr > (int)(sizeof s->pl / sizeof s->pl[0])) {
        rc = core_error_set(err, CORE_ERANGE, "more than %d placements",
                            (int)(sizeof s->pl / sizeof s->pl[0]));
        goto out;
    }
    for (int k = 0; k < nfr; k++) {
        placement *pl = &s->pl[s->npl];
        pl->layer = layer;
        pl->compact = compact_last && k == nfr - 1;
        pl->one_fraction = by_fraction;
        size_t before = s->n;
        for (size_t i = 0; i < n; i++)
            if (!by_fraction || f[i] == k) {
                s->r[s->n] = r[i];
                s->frac[s->n] = f[i];
                s->place[s->n] = s->npl;
                s->n++;
            }
        if (s->n > before)
            s->npl++; /* a fraction without particles in this layer is no placement */
    }
    /* The last placement of the draw carries the compaction even when the
     * finest fraction had no particle. */
    if (s->npl > first)
        s->pl[s->npl - 1].compact = compact_last;
out:
    core_free(r);
    core_free(f);
    return rc;
}

static int sample_plan(sample *s, const psd *p, double mass, const pack_layered_options *o,
                       core_error *err)
{
    int n = o->layers, rc = CORE_OK;
    switch (o->preparation) {
    case PACK_PREP_AT_ONCE:
        return sample_draw(s, p, mass, o, 100, -1, 0, 1, err);
    case PACK_PREP_LAYERS:
        for (int k = 0; k < n && !rc; k++)
            rc = sample_draw(s, p, mass / n, o, 100 + (uint64_t)k, k, 0, 1, err);
        return rc;
    case PACK_PREP_SUBLAYERS:
        for (int k = 0; k < n && !rc; k++)
            for (int j = 0; j < o->sublayers && !rc; j++)
                rc = sample_draw(s, p, mass / (n * o->sublayers), o,
                                 100 + (uint64_t)(k * o->sublayers + j), k, 0,
                                 j == o->sublayers - 1, err);
        return rc;
    case PACK_PREP_DESCENDING:
        if (o->descending_whole)
            return sample_draw(s, p, mass, o, 100, -1, 1, 1, err);
        for (int k = 0; k < n && !rc; k++)
            rc = sample_draw(s, p, mass / n, o, 100 + (uint64_t)k, k, 1, 1, err);
        return rc;
    }
    return core_error_set(err, CORE_EINVAL, "unknown preparation %d", (int)o->preparation);
}

/* The spheres of layers 0..k, for dem_bed_height_of. */
typedef struct layers_upto {
    const pack_spheres *s;
    const int *layer_of;
    int k;
} layers_upto;

static int layer_sphere_top(const void *ctx, size_t i, double *x, double *y, double *top)
{
    const layers_upto *L = ctx;
    *x = L->s->x[i];
    *y = L->s->y[i];
    *top = L->s->z[i] + L->s->r[i];
    return L->layer_of[i] <= L->k;
}

/* Bed height of the spheres of layers 0..k, as dem_world_bed_height
 * measures a world's. */
static double layers_top(const pack_spheres *s, const int *layer_of, int k, double R, double cell)
{
    layers_upto L = {s, layer_of, k};
    return dem_bed_height_of(s->n, layer_sphere_top, &L, 0.0, 0.0, R, cell);
}

/* The particles carried from one world to the next. */
typedef struct carried {
    size_t n;
    double (*x)[3];
    double *r;
    int *frac, *layer;
} carried;

static void carry_out(const dem_world *w, const carried *in, int layer, carried *out)
{
    dem_particles p;
    dem_world_get_particles(w, &p);
    out->n = 0;
    for (size_t i = 0; i < p.n; i++) {
        memcpy(out->x[i], p.x[i], sizeof out->x[i]);
        out->r[i] = p.radius[i];
        out->frac[i] = p.group[i];
        if (p.id[i] < in->n)
            out->layer[i] = in->layer[p.id[i]];
        else
            out->layer[i] = layer;
        out->n++;
    }
}

int pack_layered(const psd *p, double total_mass_kg, const pack_layered_options *opt,
                 pack_layered_result *res, core_error *err)
{
    pack_layered_options o = opt ? *opt : (pack_layered_options)PACK_LAYERED_OPTIONS_INIT;
    sample s;
    carried a, b;
    dem_world *w = NULL;
    int *mats = NULL, rc = CORE_OK;
    double *nr = NULL;
    int *nf = NULL;
    memset(res, 0, sizeof *res);
    memset(&s, 0, sizeof s);
    memset(&a, 0, sizeof a);
    memset(&b, 0, sizeof b);
    pack_spheres_init(&res->pour.final);
    const double R = 0.5 * o.pour.container_diameter;
    const int n = o.layers;
    if (!(R > 0))
        return core_error_set(err, CORE_EINVAL, "the container diameter must be positive");
    if (n < 1 || n > PACK_MAX_LAYERS)
        return core_error_set(err, CORE_EINVAL, "layers must be 1..%d, found %d", PACK_MAX_LAYERS,
                              n);
    if (o.preparation == PACK_PREP_SUBLAYERS &&
        (o.sublayers < 1 || n * o.sublayers > PACK_MAX_LAYERS))
        return core_error_set(err, CORE_EINVAL, "sublayers must be 1..%d for %d layers, found %d",
                              PACK_MAX_LAYERS / n, n, o.sublayers);
    if ((rc = sample_plan(&s, p, total_mass_kg, &o, err)))
        goto out;
    if (s.n == 0) {
        rc = core_error_set(err, CORE_EINVAL,
                            "%g kg of this PSD makes no particle: the mass is below one particle "
                            "of F1",
                            total_mass_kg);
        goto out;
    }
    double rmax = 0;
    for (size_t i = 0; i < s.n; i++)
        rmax = fmax(rmax, s.r[i]);
    if (2.0 * rmax >= o.pour.container_diameter) {
        rc = core_error_set(err, CORE_EINVAL,
                            "the container (%g mm) is not wider than the largest particle (%g mm)",
                            1e3 * o.pour.container_diameter, 2e3 * rmax);
        goto out;
    }
    a.x = core_malloc(s.n * sizeof *a.x);
    b.x = core_malloc(s.n * sizeof *b.x);
    a.r = core_malloc(s.n * sizeof *a.r);
    b.r = core_malloc(s.n * sizeof *b.r);
    a.frac = core_malloc(s.n * sizeof *a.frac);
    b.frac = core_malloc(s.n * sizeof *b.frac);
    a.layer = core_malloc(s.n * sizeof *a.layer);
    b.layer = core_malloc(s.n * sizeof *b.layer);
    mats = core_calloc(s.n, sizeof *mats);
    nr = core_malloc(s.n * sizeof *nr);
    nf = core_malloc(s.n * sizeof *nf);
    if (!a.x || !b.x || !a.r || !b.r || !a.frac || !b.frac || !a.layer || !b.layer || !mats ||
        !nr || !nf) {
        rc = core_error_set(err, CORE_ENOMEM, "out of memory for %zu particles", s.n);
        goto out;
    }

    const double dmax = 1e-3 * psd_dmax(p), area = M_PI * R * R;
    double sim_time = 0.0;
    uint64_t steps = 0;
    res->pour.dt = INFINITY;
    for (int i = 0; i < s.npl; i++) {
        const placement *pl = &s.pl[i];
        int mid;
        dem_world_destroy(w);
        w = NULL;
        if ((rc = pack_world_open(&o.pour, p->density, &w, &mid, err)))
            goto out;
        for (size_t j = 0; j < a.n; j++)
            if ((rc = dem_world_add_particle(w, a.x[j], a.r[j], mid, a.frac[j], NULL, err)))
                goto out;
        size_t m = 0;
        double vs = 0, rm = 0;
        for (size_t j = 0; j < s.n; j++)
            if (s.place[j] == i) {
                nr[m] = s.r[j];
                nf[m] = s.frac[j];
                vs += 4.0 / 3.0 * M_PI * s.r[j] * s.r[j] * s.r[j];
                rm = fmax(rm, s.r[j]);
                m++;
            }
        /* Above the bed: from its mean height up to the height that holds
         * the new particles at the insertion solid fraction. */
        double z0 = a.n ? dem_world_bed_height(w, 0.0, 0.0, R, dmax) : 0.0;
        dem_insert_spec ins;
        memset(&ins, 0, sizeof ins);
        ins.region = DEM_REGION_CYLINDER;
        ins.radius = R;
        ins.lo[2] = z0;
        /* Equal spheres by random sequential addition jam near a solid
         * fraction of 0.38 in a cylinder (less against its wall): a
         * placement of one fraction gets half the insertion fraction. */
        double fi = o.pour.insertion_fraction * (pl->one_fraction ? 0.5 : 1.0);
        ins.hi[2] = z0 + vs / (fi * area) + 4.0 * rm;
        ins.seed = o.pour.seed;
        ins.stream = core_rng_substream(o.pour.stream, 1000 + (uint64_t)i);
        if ((rc = dem_world_insert(w, &ins, m, nr, mats, nf, NULL, err)))
            goto out;
        dem_timestep_info ti;
        if ((rc = pack_world_dt(w, &o.pour, &ti, err)))
            goto out;
        res->pour.dt = fmin(res->pour.dt, ti.dt);
        res->pour.t_rayleigh = i ? fmin(res->pour.t_rayleigh, ti.rayleigh) : ti.rayleigh;
        uint64_t st = 0;
        if ((rc = pack_settle(w, &o.pour, &st, err)))
            goto out;
        res->placements++;
        if (i == s.npl - 1) {
            res->pour.bed_height_poured = pack_bed_height(w, R, dmax);
            res->pour.porosity_poured =
                1.0 - dem_world_solid_volume(w) / (area * res->pour.bed_height_poured);
        }
        if (pl->compact && pack_compaction_active(&o.pour.compaction)) {
            if ((rc = pack_compact(w, &o.pour, mid, rmax, p->density, &res->pour.plate_stress, NULL,
                                   NULL, &st, err)))
                goto out;
            res->compactions++;
        }
        if (pl->layer >= 0 && pl->compact)
            res->layer[pl->layer].z_top_placed = pack_bed_height(w, R, dmax);
        steps += st;
        res->pour.particle_steps += (double)st * (double)(a.n + m);
        sim_time += dem_world_get_time(w);
        carry_out(w, &a, pl->layer, &b);
        carried t = a;
        a = b;
        b = t;
        if (o.pour.monitor.progress)
            o.pour.monitor.progress(o.pour.monitor.ctx, (double)(i + 1) / s.npl);
    }

    /* The final sample (the last plate still on it, as in the test). */
    o.pour.layers = n;
    if ((rc = pack_pour_measure(w, p, &o.pour, &res->pour, err)))
        goto out;
    res->pour.sim_time = sim_time;
    res->pour.steps = steps;
    const pack_spheres *f = &res->pour.final;
    if (!(res->layer_of = core_malloc((f->n ? f->n : 1) * sizeof *res->layer_of))) {
        rc = core_error_set(err, CORE_ENOMEM, "out of memory");
        goto out;
    }
    /* pack_pour_measure copied the world's particles in their current
     * order, which carry_out recorded in a. */
    int one_go = s.pl[0].layer < 0;
    double H = res->pour.bed_height;
    for (size_t i = 0; i < f->n; i++) {
        int k = a.layer[i];
        if (one_go) {
            k = (int)floor(f->z[i] / (H / n));
            k = k < 0 ? 0 : k >= n ? n - 1 : k;
        }
        res->layer_of[i] = k;
        double mi = p->density * 4.0 / 3.0 * M_PI * f->r[i] * f->r[i] * f->r[i];
        res->pour.n++;
        res->pour.count[f->fraction[i]]++;
        res->pour.mass_kg += mi;
        res->layer[k].n++;
        res->layer[k].mass_kg += mi;
    }
    res->layers = n;
    double zlo = 0.0;
    for (int k = 0; k < n; k++) {
        pack_layered_layer *L = &res->layer[k];
        L->z_top = one_go ? H * (k + 1) / n : layers_top(f, res->layer_of, k, R, dmax);
        if (one_go)
            L->z_top_placed = L->z_top;
        L->z_min = INFINITY;
        for (size_t i = 0; i < f->n; i++)
            if (res->layer_of[i] == k && f->z[i] < L->z_min)
                L->z_min = f->z[i];
        double sf = 0;
        if (L->z_top > zlo)
            dem_world_solid_fraction_profile(w, zlo, L->z_top - zlo, 1, area, &sf);
        L->porosity = 1.0 - sf;
        zlo = L->z_top;
    }
out:
    dem_world_destroy(w);
    sample_free(&s);
    core_free(a.x);
    core_free(b.x);
    core_free(a.r);
    core_free(b.r);
    core_free(a.frac);
    core_free(b.frac);
    core_free(a.layer);
    core_free(b.layer);
    core_free(mats);
    core_free(nr);
    core_free(nf);
    if (rc)
        pack_layered_result_free(res);
    return rc;
}
