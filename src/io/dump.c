/*
 * dump.c - LIGGGHTS/LAMMPS-style text dumps of particle frames, so that
 * post-processing written for `dump custom` keeps working:
 *
 *   ITEM: TIMESTEP
 *   <step>
 *   ITEM: NUMBER OF ATOMS
 *   <n>
 *   ITEM: BOX BOUNDS ff ff pp        (pp: a periodic axis)
 *   <xlo> <xhi>
 *   <ylo> <yhi>
 *   <zlo> <zhi>
 *   ITEM: ATOMS id type x y z vx vy vz radius
 *   <one line per particle>
 *
 * as LIGGGHTS writes `dump custom ... id type x y z vx vy vz radius`: id
 * from 1, type = fraction + 1, SI units, %.10g.  All frames go into one
 * file, written as <path>.tmp.<pid> and renamed into place by
 * io_dump_commit, like the HDF5 run file: a file with the final name is
 * complete.
 */
#include "io_store.h"

#include <errno.h>
#include <stdio.h>
#include <string.h>
#include <unistd.h>

struct io_dump {
    FILE *f;
    char path[1100], tmp[1200];
    int bad;
};

int io_dump_create(const char *path, io_dump **out, core_error *err)
{
    *out = NULL;
    io_dump *d = core_calloc(1, sizeof *d);
    if (!d)
        return core_error_set(err, CORE_ENOMEM, "out of memory");
    snprintf(d->path, sizeof d->path, "%s", path);
    snprintf(d->tmp, sizeof d->tmp, "%s.tmp.%ld", path, (long)getpid());
    if (!(d->f = fopen(d->tmp, "w"))) {
        int rc = core_error_set(err, CORE_EIO, "cannot write %s: %s", d->tmp, strerror(errno));
        core_free(d);
        return rc;
    }
    *out = d;
    return CORE_OK;
}

int io_dump_frame(io_dump *d, const io_dump_frame_data *fr, core_error *err)
{
    FILE *f = d->f;
    fprintf(f, "ITEM: TIMESTEP\n%llu\nITEM: NUMBER OF ATOMS\n%zu\nITEM: BOX BOUNDS %s %s %s\n",
            (unsigned long long)fr->step, fr->n, fr->periodic[0] ? "pp" : "ff",
            fr->periodic[1] ? "pp" : "ff", fr->periodic[2] ? "pp" : "ff");
    for (int a = 0; a < 3; a++)
        fprintf(f, "%.10g %.10g\n", fr->lo[a], fr->hi[a]);
    fprintf(f, "ITEM: ATOMS id type x y z vx vy vz radius\n");
    for (size_t i = 0; i < fr->n; i++) {
        const double *x = fr->position + 3 * i;
        static const double zero[3] = {0, 0, 0};
        const double *v = fr->velocity ? fr->velocity + 3 * i : zero;
        fprintf(f, "%llu %d %.10g %.10g %.10g %.10g %.10g %.10g %.10g\n",
                (unsigned long long)(fr->id ? fr->id[i] + 1 : i + 1),
                (fr->fraction ? fr->fraction[i] : 0) + 1, x[0], x[1], x[2], v[0], v[1], v[2],
                fr->radius[i]);
    }
    if (ferror(f)) {
        d->bad = 1;
        return core_error_set(err, CORE_EIO, "cannot write %s: %s", d->tmp, strerror(errno));
    }
    return CORE_OK;
}

int io_dump_commit(io_dump *d, core_error *err)
{
    int rc = CORE_OK;
    int bad = d->bad || fflush(d->f) != 0 || ferror(d->f) || fsync(fileno(d->f)) != 0;
    int e = errno;
    if (fclose(d->f) != 0 && !bad) {
        bad = 1;
        e = errno;
    }
    if (bad)
        rc = core_error_set(err, CORE_EIO, "cannot write %s: %s", d->tmp, strerror(e));
    else if (rename(d->tmp, d->path) != 0)
        rc = core_error_set(err, CORE_EIO, "cannot rename %s: %s", d->tmp, strerror(errno));
    if (rc)
        unlink(d->tmp);
    core_free(d);
    return rc;
}

void io_dump_abort(io_dump *d)
{
    if (!d)
        return;
    (void)fclose(d->f); /* the file is removed next: nothing to lose */
    unlink(d->tmp);
    core_free(d);
}

int io_dump_snapshot(io_dump *d, const char *dst, core_error *err)
{
    if (fflush(d->f) != 0)
        return core_error_set(err, CORE_EIO, "cannot write %s: %s", d->tmp, strerror(errno));
    return io_copy_file(d->tmp, dst, err);
}

int io_dump_resume(const char *path, const char *snapshot, io_dump **out, core_error *err)
{
    *out = NULL;
    io_dump *d = core_calloc(1, sizeof *d);
    if (!d)
        return core_error_set(err, CORE_ENOMEM, "out of memory");
    snprintf(d->path, sizeof d->path, "%s", path);
    snprintf(d->tmp, sizeof d->tmp, "%s.tmp.%ld", path, (long)getpid());
    int rc = io_copy_file(snapshot, d->tmp, err);
    if (!rc && !(d->f = fopen(d->tmp, "a")))
        rc = core_error_set(err, CORE_EIO, "cannot write %s: %s", d->tmp, strerror(errno));
    if (rc) {
        unlink(d->tmp);
        core_free(d);
        return rc;
    }
    *out = d;
    return CORE_OK;
}
