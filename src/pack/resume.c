/*
 * resume.c - resumable protocols: the cursor that lets a pour, an SFT and
 * every deposition, settling and compaction loop under them stop at a safe
 * point and go on from there in another process, bit for bit.
 *
 * Each resumable function owns a frame on the cursor's stack (pack_enter /
 * pack_leave): its phase, the simulated time a phase began, counters and
 * any variable data (a rain's waiting grains, the SFT's finished steps).  At
 * a safe point - between two blocks of steps, where the world is whole - the
 * monitor may ask for a checkpoint: the frames in use and the world's saved
 * state become one buffer.  Resuming, the call chain starts again from the
 * top; each function finds its frame as it was, skips the phases it had
 * finished, and the deepest one continues its loop with the restored world.
 * Everything else a function needs is recomputed from the options and the
 * seed (the particles, a rain's order), which is why the same job, seed and
 * version resume to the same bits.
 *
 * The buffer: "SFSMPAK1", the suffsim build's frame layout size, the frame
 * count, the frames (fixed part and their bytes), the world's state
 * (dem_world_save).  It is only read back by the build that wrote it.
 */
#include "pack_internal.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

#define PACK_RESUME_MAGIC "SFSMPAK1"

pack_cursor *pack_cursor_create(void)
{
    return core_calloc(1, sizeof(pack_cursor));
}

static void frame_clear(pack_frame *f)
{
    core_free(f->bytes);
    memset(f, 0, sizeof *f);
}

void pack_cursor_destroy(pack_cursor *c)
{
    if (!c)
        return;
    for (int k = 0; k < PACK_MAX_FRAMES; k++)
        frame_clear(&c->fr[k]);
    dem_world_destroy(c->world);
    core_free(c);
}

pack_frame *pack_enter(pack_cursor *c, int kind, core_error *err)
{
    if (c->depth >= PACK_MAX_FRAMES) {
        core_error_set(err, CORE_ERANGE, "internal: protocols nested deeper than %d",
                       PACK_MAX_FRAMES);
        return NULL;
    }
    pack_frame *f = &c->fr[c->depth];
    if (c->depth < c->restored) {
        if (f->kind != kind) {
            core_error_set(err, CORE_EINVAL,
                           "the checkpoint does not fit this run (frame %d is of kind %d, the "
                           "protocol expects %d)",
                           c->depth, f->kind, kind);
            return NULL;
        }
    } else {
        frame_clear(f);
        f->kind = kind;
    }
    c->depth++;
    if (c->depth >= c->restored)
        c->restored = 0; /* the deepest restored frame is entered: from here on, fresh */
    return f;
}

void pack_leave(pack_cursor *c)
{
    if (c->depth > 0)
        frame_clear(&c->fr[--c->depth]);
}

int pack_frame_bytes(pack_frame *f, size_t n, core_error *err)
{
    if (f->nbytes >= n)
        return CORE_OK;
    unsigned char *b = core_realloc(f->bytes, n);
    if (!b) {
        /* the code itself, not core_error_set's result (the same value):
         * the static analyzer does not see into error.c */
        core_error_set(err, CORE_ENOMEM, "out of memory for the protocol's state");
        return CORE_ENOMEM;
    }
    memset(b + f->nbytes, 0, n - f->nbytes);
    f->bytes = b;
    f->nbytes = n;
    return CORE_OK;
}

int pack_resuming(const pack_cursor *c)
{
    return c && c->restored > c->depth;
}

dem_world *pack_cursor_take_world(pack_cursor *c)
{
    dem_world *w = c->world;
    c->world = NULL;
    return w;
}

static const char *const kFrameNames[] = {
    "",       "SFT",        "pour",       "settling",     "cloud",     "rain",     "tube",
    "layers", "compaction", "plate held", "plate driven", "unloading", "stepping", "deposition"};

/* A pour's own fraction in [0, 1] from its frame's phase and the frames
 * under it: without compaction the deposition is 0.9 of it (grains placed
 * up to 0.8 of that, its settling the rest), with compaction 0.5, the
 * compaction up to 0.9 (1 without unloading), the unloading the rest. */
static double pour_fraction(const pack_cursor *c, const pack_frame *pour, size_t placed,
                            int settling)
{
    double dep = c->pour_compacts ? 0.5 : 0.9, comp = c->pour_unloads ? 0.9 : 1.0;
    double sp = c->settle_phase == pour->phase ? c->settle_progress : 0.0;
    if (pour->phase >= POUR_UNLOADED)
        return 1.0;
    if (pour->phase == POUR_COMPACTED)
        return c->pour_unloads ? comp + (1.0 - comp) * sp : 1.0;
    if (pour->phase == POUR_DEPOSITED)
        return c->pour_compacts ? dep + (comp - dep) * sp : 1.0;
    size_t n = c->pour_n ? c->pour_n : 1;
    double share = 0.5 * (double)(placed < n ? placed : n) / (double)n;
    if (settling && placed >= n)
        share += 0.5 * sp;
    return dep * share;
}

void pack_note_settle(pack_cursor *c, int begin, double veq, double target)
{
    if (!c)
        return;
    int phase = 0;
    for (int k = 0; k < c->depth; k++)
        if (c->fr[k].kind == PACK_FRAME_POUR)
            phase = c->fr[k].phase;
    if (begin || phase != c->settle_phase) {
        c->settle_vmax = 0.0;
        c->settle_progress = 0.0;
        c->settle_phase = phase;
    }
    if (begin || !(veq >= 0) || !(target > 0))
        return;
    if (veq > c->settle_vmax)
        c->settle_vmax = veq;
    double p = veq <= target             ? 1.0
               : c->settle_vmax > target ? log(c->settle_vmax / veq) / log(c->settle_vmax / target)
                                         : 1.0;
    if (p > c->settle_progress)
        c->settle_progress = p < 1.0 ? p : 1.0;
}

void pack_report(pack_cursor *c, const pack_monitor *m, const dem_world *w)
{
    if (!c || (!m->report && !m->progress))
        return;
    const pack_frame *sft = NULL, *pour = NULL;
    int settling = 0, deposit = 0;
    for (int k = 0; k < c->depth; k++) {
        const pack_frame *f = &c->fr[k];
        if (f->kind == PACK_FRAME_SFT)
            sft = f;
        else if (f->kind == PACK_FRAME_POUR)
            pour = f;
        else if (f->kind == PACK_FRAME_SETTLE)
            settling = 1;
        else if (f->kind != PACK_FRAME_COMPACT && f->kind != PACK_FRAME_HOLD &&
                 f->kind != PACK_FRAME_DRIVE && f->kind != PACK_FRAME_UNLOAD)
            deposit = 1;
    }
    if (!pour)
        return;
    dem_particles p;
    dem_world_get_particles(w, &p);
    size_t placed = p.n;
    pack_progress pr = {0};
    pr.time = dem_world_get_time(w);
    pr.particle_steps = (double)pour->u[0] * (double)c->pour_n;
    double f = pour_fraction(c, pour, placed, settling);
    char phase[160];
    size_t at = 0;
    if (sft && c->sft_steps) {
        size_t done = (size_t)sft->u[0];
        pr.sft_step = done + 1 <= c->sft_steps ? done + 1 : c->sft_steps;
        pr.sft_steps = c->sft_steps;
        const pack_sft_result *r =
            sft->nbytes >= sizeof *r ? (const pack_sft_result *)sft->bytes : NULL;
        double before = 0.0;
        for (size_t j = 0; j < done && j < c->sft_steps; j++) {
            before += c->sft_weight[j];
            if (r)
                pr.particle_steps += r->step[j].particle_steps;
        }
        f = before + c->sft_weight[pr.sft_step - 1] * f;
        at = (size_t)snprintf(phase, sizeof phase, "step %zu of %zu: ", pr.sft_step, pr.sft_steps);
    }
    const char *what = pour->phase >= POUR_UNLOADED    ? "done"
                       : pour->phase == POUR_COMPACTED ? "unload"
                       : pour->phase == POUR_DEPOSITED ? (c->pour_compacts ? "compact" : "done")
                       : settling                      ? "settle"
                       : deposit && placed < c->pour_n ? NULL
                                                       : "pour";
    if (what)
        snprintf(phase + at, sizeof phase - at, "%s", what);
    else
        snprintf(phase + at, sizeof phase - at, "insert %zu of %zu grains", placed, c->pour_n);
    pr.phase = phase;
    if (f > 1.0)
        f = 1.0;
    if (f < c->reported)
        f = c->reported;
    c->reported = f;
    pr.fraction = f;
    if (m->report)
        m->report(m->ctx, &pr);
    else
        m->progress(m->ctx, f);
}

int pack_safe_point(pack_cursor *c, const pack_monitor *m, const dem_world *w, int force,
                    core_error *err)
{
    pack_report(c, m, w);
    if (!c || !m->checkpoint || !(force || (m->checkpoint_due && m->checkpoint_due(m->ctx))))
        return CORE_OK;
    /* where: the frames' names (the SFT's step), the world's step, time and size */
    char where[256];
    size_t at = 0;
    for (int k = 0; k < c->depth && at < sizeof where; k++) {
        int kind = c->fr[k].kind;
        const char *nm = kind > 0 && kind < (int)(sizeof kFrameNames / sizeof *kFrameNames)
                             ? kFrameNames[kind]
                             : "?";
        if (kind == PACK_FRAME_SFT)
            at += (size_t)snprintf(where + at, sizeof where - at, "%sSFT step %llu", at ? ", " : "",
                                   (unsigned long long)c->fr[k].u[0] + 1);
        else
            at += (size_t)snprintf(where + at, sizeof where - at, "%s%s", at ? ", " : "", nm);
    }
    dem_particles p;
    dem_world_get_particles(w, &p);
    if (at < sizeof where)
        snprintf(where + at, sizeof where - at, "; step %llu, t = %.4g s, %zu particles",
                 (unsigned long long)dem_world_get_step(w), dem_world_get_time(w), p.n);
    void *ws = NULL;
    size_t wl = 0;
    int rc = dem_world_save(w, &ws, &wl, err);
    if (rc)
        return rc;
    core_buf b;
    core_buf_init(&b);
    uint64_t fsz = sizeof(pack_frame), nf = (uint64_t)c->depth, wlen = wl;
    core_buf_write(&b, PACK_RESUME_MAGIC, 8);
    core_buf_write(&b, &fsz, sizeof fsz);
    core_buf_write(&b, &nf, sizeof nf);
    for (int k = 0; k < c->depth; k++) {
        pack_frame f = c->fr[k];
        uint64_t nb = f.nbytes;
        f.bytes = NULL;
        core_buf_write(&b, &f, sizeof f);
        core_buf_write(&b, &nb, sizeof nb);
        core_buf_write(&b, c->fr[k].bytes, c->fr[k].nbytes);
    }
    core_buf_write(&b, &wlen, sizeof wlen);
    core_buf_write(&b, ws, wl);
    core_free(ws);
    if (b.failed) {
        core_buf_free(&b);
        return core_error_set(err, CORE_ENOMEM, "out of memory writing a checkpoint");
    }
    rc = m->checkpoint(m->ctx, b.data, b.len, where);
    core_buf_free(&b);
    if (rc)
        return core_error_set(err, rc, "the checkpoint could not be written");
    return CORE_OK;
}

int pack_cursor_load(pack_cursor *c, const void *buf, size_t len, core_error *err)
{
    const unsigned char *p = buf, *end = p + len;
    uint64_t fsz, nf, wlen;
#define TAKE(dst, n)                                                                               \
    do {                                                                                           \
        if ((size_t)(end - p) < (size_t)(n))                                                       \
            goto truncated;                                                                        \
        memcpy(dst, p, n);                                                                         \
        p += (n);                                                                                  \
    } while (0)
    char magic[8];
    TAKE(magic, 8);
    if (memcmp(magic, PACK_RESUME_MAGIC, 8) != 0)
        return core_error_set(err, CORE_EINVAL, "not a protocol checkpoint");
    TAKE(&fsz, sizeof fsz);
    TAKE(&nf, sizeof nf);
    if (fsz != sizeof(pack_frame) || nf > PACK_MAX_FRAMES)
        return core_error_set(err, CORE_EINVAL,
                              "the protocol checkpoint was written by another build (frames of "
                              "%llu bytes, %llu of them)",
                              (unsigned long long)fsz, (unsigned long long)nf);
    for (uint64_t k = 0; k < nf; k++) {
        pack_frame *f = &c->fr[k];
        uint64_t nb;
        frame_clear(f);
        TAKE(f, sizeof *f);
        f->bytes = NULL;
        f->nbytes = 0;
        TAKE(&nb, sizeof nb);
        if ((size_t)(end - p) < nb)
            goto truncated;
        if (nb) {
            int rc = pack_frame_bytes(f, (size_t)nb, err);
            if (rc)
                return rc;
            memcpy(f->bytes, p, (size_t)nb);
            p += nb;
        }
    }
    TAKE(&wlen, sizeof wlen);
    if ((size_t)(end - p) != wlen)
        goto truncated;
#undef TAKE
    dem_world_destroy(c->world);
    c->world = NULL;
    int rc = dem_world_load(&c->world, p, (size_t)wlen, err);
    if (rc)
        return rc;
    c->depth = 0;
    c->restored = (int)nf;
    return CORE_OK;
truncated:
    return core_error_set(err, CORE_EINVAL, "the protocol checkpoint is truncated");
}

int pack_stop_here(pack_cursor *c, const pack_monitor *m, const dem_world *w, core_error *err)
{
    int rc = pack_safe_point(c, m, w, 1, err);
    if (rc)
        return rc;
    return core_error_set(err, CORE_EINTR, "stopped on request");
}
