/*
 * checkpoint.c - a run's checkpoint, <results>/<study>/<id>.ckpt: what a
 * killed or stopped DEM run needs to go on from where it was (issue 13).
 *
 * The file is written whole under a temporary name, fsync'ed and renamed,
 * so it is always the last complete checkpoint:
 *
 *   suffsim.checkpoint/1
 *   build   <version> <git commit>      (only this build resumes from it)
 *   run     <run id>
 *   serial  <n>
 *   progress <phase, step, simulated time, particles>   (for `suffsim status`)
 *   h5      <the HDF5 snapshot's file name, or ->
 *   dump    <the text dump snapshot's file name, or ->
 *   blob    <name> <length>\n<bytes>    (h5meta, result, job, pack)
 *   end
 *
 * The snapshots are copies of the run's HDF5 file and dump as written so
 * far (<id>.ckpt.<serial>.h5, .dump): each checkpoint writes its own before
 * the file that names them, and removes the previous ones after.  The
 * result record holds the metrics and cells recorded so far; "job" is the
 * job type's own state (its time series); "pack" is the protocol's cursor
 * and the world (pack_monitor.checkpoint).
 */
#include "sched_int.h"
#include "suffsim_version.h"

#include <dirent.h>
#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#define CKPT_MAGIC "suffsim.checkpoint/1"

static void snap_path(const sched_sink *s, unsigned serial, const char *ext, char *out, size_t size)
{
    snprintf(out, size, "%s.%u%s", s->ckpt_path, serial, ext);
}

static const char *base(const char *path)
{
    const char *b = strrchr(path, '/');
    return b ? b + 1 : path;
}

/* The directory of the checkpoint, for the snapshots' names in it. */
static void in_dir(const sched_sink *s, const char *name, char *out, size_t size)
{
    const char *b = strrchr(s->ckpt_path, '/');
    if (!b)
        snprintf(out, size, "%s", name);
    else
        snprintf(out, size, "%.*s/%s", (int)(b - s->ckpt_path), s->ckpt_path, name);
}

int sched_sink_checkpoint_due(const sched_sink *s)
{
    if (!s->ckpt_path || !(s->ckpt_every > 0.0))
        return 0;
    return core_time_wall() - s->ckpt_last >= s->ckpt_every;
}

static void put_blob(FILE *f, const char *name, const void *data, size_t len)
{
    fprintf(f, "blob\t%s\t%zu\n", name, len);
    if (len) /* a short write shows in the ferror after the last blob */
        (void)fwrite(data, 1, len, f);
    fputc('\n', f);
}

int sched_sink_checkpoint(sched_sink *s, const void *pack, size_t plen, const void *job,
                          size_t jlen, const char *progress, core_error *err)
{
    if (!s->ckpt_path)
        return CORE_OK;
    unsigned serial = s->ckpt_serial + 1;
    char h5snap[1200] = "", dumpsnap[1200] = "", tmp[1200];
    core_buf meta;
    core_buf_init(&meta);
    char *result = NULL;
    size_t rlen = 0;
    int rc = CORE_OK;
    if (s->h5) {
        snap_path(s, serial, ".h5", h5snap, sizeof h5snap);
        if ((rc = io_h5run_snapshot(s->h5, h5snap, &meta, err)))
            goto out;
    }
    if (s->dump) {
        snap_path(s, serial, ".dump", dumpsnap, sizeof dumpsnap);
        if ((rc = io_dump_snapshot(s->dump, dumpsnap, err)))
            goto out;
    }
    if (sched_result_to_text(s->result, &result, &rlen) || meta.failed) {
        rc = core_error_set(err, CORE_ENOMEM, "out of memory writing a checkpoint");
        goto out;
    }
    snprintf(tmp, sizeof tmp, "%s.tmp.%ld", s->ckpt_path, (long)getpid());
    FILE *f = fopen(tmp, "wb");
    if (!f) {
        rc = core_error_set(err, CORE_EIO, "cannot write %s: %s", tmp, strerror(errno));
        goto out;
    }
    fprintf(f, "%s\nbuild\t%s\t%s\nrun\t%s\nserial\t%u\nprogress\t%s\nh5\t%s\ndump\t%s\n",
            CKPT_MAGIC, SUFFSIM_VERSION, SUFFSIM_GIT_COMMIT, s->run_id, serial,
            progress ? progress : "", h5snap[0] ? base(h5snap) : "-",
            dumpsnap[0] ? base(dumpsnap) : "-");
    put_blob(f, "h5meta", meta.data, meta.len);
    put_blob(f, "result", result, rlen);
    put_blob(f, "job", job, jlen);
    put_blob(f, "pack", pack, plen);
    fputs("end\n", f);
    int bad = fflush(f) != 0 || ferror(f) || fsync(fileno(f)) != 0;
    int e = errno;
    bad |= fclose(f) != 0;
    if (bad || rename(tmp, s->ckpt_path) != 0) {
        if (!bad)
            e = errno;
        unlink(tmp);
        rc = core_error_set(err, CORE_EIO, "cannot write the checkpoint %s: %s", s->ckpt_path,
                            strerror(e));
        goto out;
    }
    /* the previous checkpoint's snapshots are not needed any more */
    if (s->ckpt_serial) {
        char old[1200];
        snap_path(s, s->ckpt_serial, ".h5", old, sizeof old);
        unlink(old);
        snap_path(s, s->ckpt_serial, ".dump", old, sizeof old);
        unlink(old);
    }
    s->ckpt_serial = serial;
    s->ckpt_last = core_time_wall();
    s->ckpts++;
out:
    if (rc) {
        if (h5snap[0])
            unlink(h5snap);
        if (dumpsnap[0])
            unlink(dumpsnap);
    }
    core_buf_free(&meta);
    free(result);
    return rc;
}

/* Remove the run's files whose names start with one of the prefixes (a
 * checkpoint's snapshots, temporary files of killed processes), but not the
 * temporary files of this process. */
static void remove_run_files(const sched_sink *s, const char *const *suffixes)
{
    char dir[1200], mine[64];
    const char *b = strrchr(s->ckpt_path, '/');
    snprintf(dir, sizeof dir, "%.*s", b ? (int)(b - s->ckpt_path) : 1, b ? s->ckpt_path : ".");
    snprintf(mine, sizeof mine, ".tmp.%ld", (long)getpid());
    DIR *d = opendir(dir);
    struct dirent *ent;
    while (d && (ent = readdir(d))) {
        const char *nm = ent->d_name;
        size_t il = strlen(s->run_id);
        if (strncmp(nm, s->run_id, il) != 0)
            continue;
        int hit = 0;
        for (int k = 0; suffixes[k] && !hit; k++)
            hit = strncmp(nm + il, suffixes[k], strlen(suffixes[k])) == 0;
        size_t nl = strlen(nm), ml = strlen(mine);
        if (!hit || (nl > ml && strcmp(nm + nl - ml, mine) == 0))
            continue;
        char path[1600];
        snprintf(path, sizeof path, "%s/%s", dir, nm);
        unlink(path);
    }
    if (d)
        closedir(d);
}

void sched_sink_checkpoint_clear(sched_sink *s)
{
    if (!s->ckpt_path)
        return;
    static const char *const kAll[] = {".ckpt.", ".h5.tmp.", ".dump.tmp.", NULL};
    remove_run_files(s, kAll);
    unlink(s->ckpt_path);
}

/* A parsed checkpoint (views into the file's bytes). */
typedef struct ckpt {
    char build[256], run[64], progress[256], h5[256], dump[256];
    unsigned serial;
    const char *blob[4];
    size_t blen[4];
} ckpt;

static const char *const kBlobs[4] = {"h5meta", "result", "job", "pack"};

static int parse(const char *data, size_t len, ckpt *c)
{
    memset(c, 0, sizeof *c);
    const char *p = data, *end = data + len;
    int have_end = 0;
    while (p < end) {
        const char *nl = memchr(p, '\n', (size_t)(end - p));
        if (!nl)
            return -1;
        char line[600];
        size_t n = (size_t)(nl - p);
        if (n >= sizeof line)
            return -1;
        memcpy(line, p, n);
        line[n] = '\0';
        p = nl + 1;
        char *tab = strchr(line, '\t'), *val = tab ? tab + 1 : NULL;
        if (tab)
            *tab = '\0';
        if (strcmp(line, CKPT_MAGIC) == 0)
            continue;
        if (strcmp(line, "end") == 0) {
            have_end = 1;
            break;
        }
        if (!val) /* every other line is a key, a tab and a value */
            return -1;
        if (strcmp(line, "build") == 0) {
            snprintf(c->build, sizeof c->build, "%s", val);
        } else if (strcmp(line, "run") == 0) {
            snprintf(c->run, sizeof c->run, "%s", val);
        } else if (strcmp(line, "serial") == 0) {
            c->serial = (unsigned)strtoul(val, NULL, 10);
        } else if (strcmp(line, "progress") == 0) {
            snprintf(c->progress, sizeof c->progress, "%s", val);
        } else if (strcmp(line, "h5") == 0) {
            snprintf(c->h5, sizeof c->h5, "%s", val);
        } else if (strcmp(line, "dump") == 0) {
            snprintf(c->dump, sizeof c->dump, "%s", val);
        } else if (strcmp(line, "blob") == 0) {
            char *t2 = strchr(val, '\t');
            if (!t2)
                return -1;
            *t2 = '\0';
            size_t bl = (size_t)strtoull(t2 + 1, NULL, 10);
            if (bl + 1 > (size_t)(end - p) || p[bl] != '\n')
                return -1;
            for (int k = 0; k < 4; k++)
                if (strcmp(val, kBlobs[k]) == 0) {
                    c->blob[k] = p;
                    c->blen[k] = bl;
                }
            p += bl + 1;
        } else {
            return -1;
        }
    }
    if (!have_end || strncmp(data, CKPT_MAGIC "\n", strlen(CKPT_MAGIC) + 1) != 0)
        return -1;
    return 0;
}

int sched_checkpoint_progress(const char *path, char *progress, size_t size)
{
    char *data = NULL;
    size_t len = 0;
    core_error e;
    if (access(path, R_OK) != 0 || io_read_file(path, 1u << 30, &data, &len, &e))
        return -1;
    ckpt c;
    int rc = parse(data, len, &c);
    if (!rc)
        snprintf(progress, size, "%s", c.progress);
    core_free(data);
    return rc;
}

int sched_sink_resume(sched_sink *s, void **pack, size_t *plen, void **job, size_t *jlen,
                      core_error *err)
{
    *pack = *job = NULL;
    *plen = *jlen = 0;
    if (!s->ckpt_path || access(s->ckpt_path, F_OK) != 0)
        return CORE_OK;
    char *data = NULL;
    size_t len = 0;
    core_error e;
    core_error_clear(&e);
    const char *why = NULL;
    char reason[400] = "";
    ckpt c;
    char build[300];
    snprintf(build, sizeof build, "%s\t%s", SUFFSIM_VERSION, SUFFSIM_GIT_COMMIT);
    if (io_read_file(s->ckpt_path, 1u << 30, &data, &len, &e)) {
        snprintf(reason, sizeof reason, "%s", e.msg);
        why = reason;
    } else if (parse(data, len, &c)) {
        why = "it is truncated or not a checkpoint";
    } else if (strcmp(c.build, build) != 0) {
        snprintf(reason, sizeof reason, "it was written by another build (%s)", c.build);
        why = reason;
    } else if (strcmp(c.run, s->run_id) != 0) {
        why = "it is another run's";
    } else if (!c.blob[3] || !c.blob[1]) {
        why = "it lacks the protocol's state";
    }
    if (!why) {
        /* the result record, the snapshots, the job's and the protocol's state */
        sched_result r;
        if (sched_result_from_text(c.blob[1], c.blen[1], s->ckpt_path, &r, &e)) {
            snprintf(reason, sizeof reason, "its result record: %s", e.msg);
            why = reason;
        } else {
            sched_result_free(s->result);
            *s->result = r;
        }
    }
    if (!why && strcmp(c.h5, "-") != 0) {
        char snap[1200], *meta = core_malloc(c.blen[0] + 1);
        in_dir(s, c.h5, snap, sizeof snap);
        if (!meta) {
            why = "out of memory";
        } else {
            memcpy(meta, c.blob[0] ? c.blob[0] : "", c.blen[0]);
            meta[c.blen[0]] = '\0';
            if (io_h5run_resume(s->h5_path, snap, meta, &s->h5, &e)) {
                snprintf(reason, sizeof reason, "its HDF5 snapshot: %s", e.msg);
                why = reason;
            }
            core_free(meta);
        }
    }
    if (!why && strcmp(c.dump, "-") != 0 && s->dump_path) {
        char snap[1200];
        in_dir(s, c.dump, snap, sizeof snap);
        if (io_dump_resume(s->dump_path, snap, &s->dump, &e)) {
            snprintf(reason, sizeof reason, "its dump snapshot: %s", e.msg);
            why = reason;
        }
    }
    if (!why) {
        *pack = core_malloc(c.blen[3] ? c.blen[3] : 1);
        *job = core_malloc(c.blen[2] ? c.blen[2] : 1);
        if (!*pack || !*job) {
            why = "out of memory";
        } else {
            memcpy(*pack, c.blob[3], c.blen[3]);
            *plen = c.blen[3];
            if (c.blen[2])
                memcpy(*job, c.blob[2], c.blen[2]);
            *jlen = c.blen[2];
        }
    }
    if (why) {
        /* a checkpoint that cannot be used is reported and the run starts over */
        core_log(CORE_LOG_WARN,
                 "run %s: the checkpoint %s cannot be used (%s); the run starts over", s->run_id,
                 s->ckpt_path, why);
        if (s->h5) {
            io_h5run_abort(s->h5);
            s->h5 = NULL;
        }
        io_dump_abort(s->dump);
        s->dump = NULL;
        sched_result_free(s->result);
        core_free(*pack);
        core_free(*job);
        *pack = *job = NULL;
        *plen = *jlen = 0;
        core_free(data);
        unlink(s->ckpt_path);
        (void)err;
        return CORE_OK;
    }
    s->ckpt_serial = c.serial;
    s->ckpt_last = core_time_wall();
    s->resumed = 1;
    /* what killed processes left: their temporary HDF5 and dump files */
    static const char *const kTmp[] = {".h5.tmp.", ".dump.tmp.", ".ckpt.tmp.", NULL};
    remove_run_files(s, kTmp);
    core_log(CORE_LOG_INFO, "run %s: resumed from its checkpoint (%s)", s->run_id, c.progress);
    core_free(data);
    return CORE_OK;
}
