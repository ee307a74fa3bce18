/*
 * world_save.c - dem_world_save and dem_world_load: the world to and from a
 * memory buffer in a versioned, self-describing format (moved out of
 * world.c unchanged).
 */
#include "dem_internal.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* ---- save / load -------------------------------------------------------- */

/*
 * Format 2, self-describing: the magic "SUFFDEM2", a u32 version (2) and a
 * u32 byte-order mark, then named records, each
 *     u16 name length, the name, u32 element size, u64 element count, bytes.
 * The records are the world's scalars ("world"), its options, materials,
 * pair properties and walls (plain structs, their size checked on load),
 * the contact law's name, and every array of DEM_PARTICLE_FIELDS and
 * DEM_PAIR_FIELDS that is not derived, by its field name.  A reader refuses
 * a record of another element size (another build's struct layout) and a
 * missing or truncated record with a message naming it.  Version 3: the
 * DEM_PF_ROLL arrays' records are empty (0 elements) when the world has no
 * rolling friction, as the arrays themselves are not held then.
 */

#define DEM_SAVE_MAGIC "SUFFDEM2"
#define DEM_SAVE_VERSION 3u
#define DEM_SAVE_BOM 0x01020304u

static void put_record(core_buf *b, const char *name, const void *data, uint32_t elem,
                       uint64_t count)
{
    uint16_t nl = (uint16_t)strlen(name);
    core_buf_write(b, &nl, sizeof nl);
    core_buf_write(b, name, nl);
    core_buf_write(b, &elem, sizeof elem);
    core_buf_write(b, &count, sizeof count);
    core_buf_write(b, data, (size_t)(elem * count));
}

/* The scalars of a world, apart from the structs and arrays. */
typedef struct world_scalars {
    uint64_t n, next_id, npairs, rebuilds, step;
    int nthreads, nmat, nwalls, wstride, forces_valid, need_rebuild, ts_dirty, e_ref_set;
    int rolling, pad;
    double skin, dt, dt_user, t_rayleigh, t_hertz, dt_limit, time, overlap_max, e_ref, e_scale;
    double box_lo[3], box_hi[3], box_len[3];
} world_scalars;

int dem_world_save(const dem_world *w, void **buf, size_t *len, core_error *err)
{
    core_buf b;
    core_buf_init(&b);
    uint32_t version = DEM_SAVE_VERSION, bom = DEM_SAVE_BOM;
    core_buf_write(&b, DEM_SAVE_MAGIC, 8);
    core_buf_write(&b, &version, sizeof version);
    core_buf_write(&b, &bom, sizeof bom);
    world_scalars sc;
    memset(&sc, 0, sizeof sc);
    sc.n = w->n;
    sc.next_id = w->next_id;
    sc.npairs = w->npairs;
    sc.rebuilds = w->rebuilds;
    sc.step = w->step;
    sc.nthreads = w->nthreads;
    sc.nmat = w->nmat;
    sc.nwalls = w->nwalls;
    sc.wstride = w->wstride;
    sc.forces_valid = w->forces_valid;
    sc.need_rebuild = w->need_rebuild;
    sc.ts_dirty = w->ts_dirty;
    sc.e_ref_set = w->e_ref_set;
    sc.rolling = w->rolling;
    sc.skin = w->skin;
    sc.dt = w->dt;
    sc.dt_user = w->dt_user;
    sc.t_rayleigh = w->t_rayleigh;
    sc.t_hertz = w->t_hertz;
    sc.dt_limit = w->dt_limit;
    sc.time = w->time;
    sc.overlap_max = w->overlap_max;
    sc.e_ref = w->e_ref;
    sc.e_scale = w->e_scale;
    for (int k = 0; k < 3; k++) {
        sc.box_lo[k] = w->box_lo[k];
        sc.box_hi[k] = w->box_hi[k];
        sc.box_len[k] = w->box_len[k];
    }
    put_record(&b, "world", &sc, sizeof sc, 1);
    put_record(&b, "law", w->law->name, 1, strlen(w->law->name));
    dem_options o = w->opt;
    o.contact_law = NULL;
    put_record(&b, "options", &o, sizeof o, 1);
    put_record(&b, "materials", w->mat, sizeof *w->mat, (uint64_t)w->nmat);
    put_record(&b, "pair_props", w->pp, sizeof w->pp, 1);
    put_record(&b, "pair_set", w->pair_set, sizeof w->pair_set, 1);
    dem_wall walls[DEM_MAX_WALLS];
    for (int k = 0; k < w->nwalls; k++) {
        walls[k] = w->walls[k];
        walls[k].spec.type = NULL; /* the registry gives it back from the index */
    }
    put_record(&b, "walls", walls, sizeof *walls, (uint64_t)w->nwalls);
    const size_t n = w->n, np = w->npairs, ws = (size_t)w->wstride;
#define SAVEP(field, flags)                                                                        \
    if (!((flags)&DEM_PF_DERIVED))                                                                 \
        put_record(&b, #field, w->field, (uint32_t)sizeof *w->field,                               \
                   DEM_PF_HELD(w, flags) ? (uint64_t)(n * ((flags)&DEM_PF_WALLS ? ws : 1)) : 0);
#define SAVEQ(field, flags)                                                                        \
    if (!((flags)&DEM_PF_DERIVED))                                                                 \
        put_record(&b, "pair." #field, w->field, (uint32_t)sizeof *w->field,                       \
                   DEM_PF_HELD(w, flags) ? (uint64_t)np : 0);
    DEM_PARTICLE_FIELDS(SAVEP)
    DEM_PAIR_FIELDS(SAVEQ)
#undef SAVEP
#undef SAVEQ
    if (b.failed) {
        core_buf_free(&b);
        return core_error_set(err, CORE_ENOMEM, "out of memory saving the DEM state");
    }
    *len = b.len;
    *buf = core_buf_take(&b);
    return CORE_OK;
}

typedef struct rbuf {
    const unsigned char *p;
    size_t len, at;
} rbuf;

static int get(rbuf *b, void *dst, size_t n)
{
    if (n > b->len - b->at)
        return -1;
    if (n)
        memcpy(dst, b->p + b->at, n);
    b->at += n;
    return 0;
}

/* The next record, which must be `name` with elements of elem bytes and (when
 * count >= 0) that many of them: its data and count. */
static int get_record(rbuf *b, const char *name, uint32_t elem, int64_t count, const void **data,
                      uint64_t *got, core_error *err)
{
    uint16_t nl;
    char have[128];
    uint32_t e;
    uint64_t c;
    if (get(b, &nl, sizeof nl) || nl >= sizeof have || get(b, have, nl)) {
        core_error_set(err, CORE_EINVAL,
                       "DEM state: truncated before record '%s' (at byte %zu of %zu)", name, b->at,
                       b->len);
        return CORE_EINVAL;
    }
    have[nl] = '\0';
    if (strcmp(have, name) != 0) {
        core_error_set(err, CORE_EINVAL, "DEM state: record '%s' where '%s' was expected", have,
                       name);
        return CORE_EINVAL;
    }
    if (get(b, &e, sizeof e) || get(b, &c, sizeof c)) {
        core_error_set(err, CORE_EINVAL, "DEM state: record '%s' is truncated", name);
        return CORE_EINVAL;
    }
    if (e != elem) {
        core_error_set(err, CORE_EINVAL,
                       "DEM state: record '%s' has %u-byte elements, this build's have %u "
                       "(written by another build of suffsim)",
                       name, e, elem);
        return CORE_EINVAL;
    }
    if (count >= 0 && c != (uint64_t)count) {
        core_error_set(err, CORE_EINVAL, "DEM state: record '%s' has %llu elements, %lld expected",
                       name, (unsigned long long)c, (long long)count);
        return CORE_EINVAL;
    }
    if (e && c > (b->len - b->at) / e) {
        core_error_set(err, CORE_EINVAL, "DEM state: record '%s' is truncated", name);
        return CORE_EINVAL;
    }
    *data = b->p + b->at;
    b->at += (size_t)(e * c);
    if (got)
        *got = c;
    return CORE_OK;
}

int dem_world_load(dem_world **out, const void *buf, size_t len, core_error *err)
{
    rbuf b = {buf, len, 0};
    char magic[8];
    uint32_t version, bom;
    *out = NULL;
    if (get(&b, magic, 8) || memcmp(magic, DEM_SAVE_MAGIC, 8) != 0)
        return core_error_set(err, CORE_EINVAL, "not a suffsim DEM state buffer");
    if (get(&b, &version, sizeof version) || get(&b, &bom, sizeof bom))
        return core_error_set(err, CORE_EINVAL, "DEM state buffer is truncated");
    if (version != DEM_SAVE_VERSION || bom != DEM_SAVE_BOM)
        return core_error_set(err, CORE_EINVAL,
                              "DEM state: format version %u (byte order %08x), this build reads "
                              "version %u",
                              version, bom, DEM_SAVE_VERSION);
    const void *d;
    uint64_t cnt;
    world_scalars sc;
    int rc = get_record(&b, "world", sizeof sc, 1, &d, NULL, err);
    if (rc)
        return rc;
    memcpy(&sc, d, sizeof sc);
    if (sc.nmat < 0 || sc.nmat > DEM_MAX_MATERIALS || sc.nwalls < 0 || sc.nwalls > DEM_MAX_WALLS ||
        sc.wstride < 0 || sc.wstride > 4 * DEM_MAX_WALLS)
        return core_error_set(err, CORE_EINVAL, "DEM state is corrupt (counts)");
    char law[64];
    if ((rc = get_record(&b, "law", 1, -1, &d, &cnt, err)))
        return rc;
    if (cnt >= sizeof law)
        return core_error_set(err, CORE_EINVAL, "DEM state is corrupt (law)");
    memcpy(law, d, (size_t)cnt);
    law[cnt] = '\0';
    const dem_contact_law *cl = dem_contact_law_find(law);
    if (!cl)
        return core_error_set(err, CORE_EINVAL, "saved state uses unknown contact law '%s'", law);
    dem_world *w = core_calloc(1, sizeof *w);
    if (!w)
        return core_error_set(err, CORE_ENOMEM, "out of memory loading the DEM state");
#define TAKE(name, dst, elem, count)                                                               \
    do {                                                                                           \
        if ((rc = get_record(&b, name, (uint32_t)(elem), (int64_t)(count), &d, NULL, err)))        \
            goto fail;                                                                             \
        if (count)                                                                                 \
            memcpy(dst, d, (size_t)(elem) * (size_t)(count));                                      \
    } while (0)
    TAKE("options", &w->opt, sizeof w->opt, 1);
    TAKE("materials", w->mat, sizeof *w->mat, sc.nmat);
    TAKE("pair_props", w->pp, sizeof w->pp, 1);
    TAKE("pair_set", w->pair_set, sizeof w->pair_set, 1);
    TAKE("walls", w->walls, sizeof *w->walls, sc.nwalls);
    w->law = cl;
    w->opt.contact_law = cl->name;
    w->nthreads = sc.nthreads;
    w->nmat = sc.nmat;
    w->nwalls = sc.nwalls;
    w->rolling = sc.rolling;
    for (int k = 0; k < w->nwalls; k++) {
        if (w->walls[k].type < 0 || !dem_wall_type_get(w->walls[k].type)) {
            rc = core_error_set(err, CORE_EINVAL, "DEM state is corrupt (wall type)");
            goto fail;
        }
        w->walls[k].spec.type = dem_wall_type_get(w->walls[k].type)->name;
    }
    w->wstride = sc.wstride;
    size_t n = (size_t)sc.n, np = (size_t)sc.npairs;
    if ((rc = dem_world_reserve(w, n > 0 ? n : 1, err)) ||
        (rc = dem_neighbours_alloc_pairs(w, np, err)))
        goto fail;
    const size_t ws = (size_t)w->wstride;
#define LOADP(field, flags)                                                                        \
    if (!((flags)&DEM_PF_DERIVED))                                                                 \
        TAKE(#field, w->field, sizeof *w->field,                                                   \
             DEM_PF_HELD(w, flags) ? n *((flags)&DEM_PF_WALLS ? ws : 1) : 0);
#define LOADQ(field, flags)                                                                        \
    if (!((flags)&DEM_PF_DERIVED))                                                                 \
        TAKE("pair." #field, w->field, sizeof *w->field, DEM_PF_HELD(w, flags) ? np : 0);
    DEM_PARTICLE_FIELDS(LOADP)
    DEM_PAIR_FIELDS(LOADQ)
#undef LOADP
#undef LOADQ
#undef TAKE
    if (b.at != b.len) {
        rc = core_error_set(err, CORE_EINVAL, "DEM state has %zu bytes after its last record",
                            b.len - b.at);
        goto fail;
    }
    w->n = n;
    w->npairs = np;
    w->next_id = sc.next_id;
    w->rebuilds = sc.rebuilds;
    w->step = sc.step;
    w->forces_valid = sc.forces_valid;
    w->need_rebuild = sc.need_rebuild;
    w->ts_dirty = sc.ts_dirty;
    w->e_ref_set = sc.e_ref_set;
    w->skin = sc.skin;
    w->dt = sc.dt;
    w->dt_user = sc.dt_user;
    w->t_rayleigh = sc.t_rayleigh;
    w->t_hertz = sc.t_hertz;
    w->dt_limit = sc.dt_limit;
    w->time = sc.time;
    w->overlap_max = sc.overlap_max;
    w->e_ref = sc.e_ref;
    w->e_scale = sc.e_scale;
    for (int k = 0; k < 3; k++) {
        w->box_lo[k] = sc.box_lo[k];
        w->box_hi[k] = sc.box_hi[k];
        w->box_len[k] = sc.box_len[k];
    }
    for (size_t i = 0; i < n; i++) {
        if (w->mat_of[i] < 0 || w->mat_of[i] >= w->nmat) {
            rc = core_error_set(err, CORE_EINVAL, "DEM state is corrupt (material)");
            goto fail;
        }
        dem_world_set_mass_at(w, i);
    }
    for (size_t p = 0; p < np; p++)
        if ((size_t)w->pi[p] >= n || (size_t)w->pj[p] >= n) {
            rc = core_error_set(err, CORE_EINVAL, "DEM state is corrupt (pairs)");
            goto fail;
        }
    dem_neighbours_index(w);
    *out = w;
    return CORE_OK;
fail:
    dem_world_destroy(w);
    return rc;
}
