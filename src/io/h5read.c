/*
 * h5read.c - one frame of a run's HDF5 file read back (io_h5run_read_frame):
 * /frames/<k>/position (n x 3, m), radius (n, m), fraction (n, 0-based,
 * optional) and the frame's attribute time, as h5run.c writes them
 * (docs/run-engine.md).  `suffsim ch --packing RUN.h5` reads the last frame.
 *
 * Like io_h5run_check (h5check.c), the file is read in a child process:
 * libhdf5 is not hardened against damaged files (tests/fuzz/README.md), so
 * whatever the library does with one, the caller gets an error naming the
 * file, never a crash.  The child sends the frame back through a pipe.  No
 * dataset may claim more values than the file has bytes (run files are not
 * compressed), so a damaged header cannot make either process allocate more
 * than the file's size.
 */
#include "io_store.h"

#include <errno.h>
#include <hdf5.h>
#include <limits.h>
#include <stdint.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

void io_h5frame_init(io_h5frame *f)
{
    memset(f, 0, sizeof *f);
}

void io_h5frame_free(io_h5frame *f)
{
    if (!f)
        return;
    core_free(f->position);
    core_free(f->radius);
    core_free(f->fraction);
    core_free(f->parameters);
    io_h5frame_init(f);
}

/* An error located at the file and the object in it (dataset or group). */
static int fail(core_error *err, int code, const char *file, const char *object, const char *fmt,
                const char *what)
{
    core_error_set(err, code, fmt, what);
    core_error_locate(err, file, 0, 0, object);
    return code;
}

typedef struct reader {
    const char *path;
    unsigned long long file_size;
    core_error *err;
} reader;

/* The frame's dataset name (rank 1: n values; rank 2: n x 3) of class cls,
 * read into buf (malloc'd) as mtype of size elem; *n is its first
 * dimension, which must equal *n when have_n. */
static int read_dataset(reader *r, hid_t grp, const char *object, const char *name, int rank,
                        H5T_class_t cls, hid_t mtype, size_t elem, size_t *n, int have_n,
                        void **buf)
{
    char obj[128];
    snprintf(obj, sizeof obj, "%s/%s", object, name);
    *buf = NULL;
    htri_t there = H5Lexists(grp, name, H5P_DEFAULT);
    if (there <= 0)
        return fail(r->err, CORE_EINVAL, r->path, obj, "%s", "no such dataset");
    hid_t ds = H5Dopen2(grp, name, H5P_DEFAULT);
    if (ds < 0)
        return fail(r->err, CORE_EINVAL, r->path, obj, "%s", "not a dataset, or unreadable");
    hid_t t = H5Dget_type(ds), sp = H5Dget_space(ds);
    hsize_t d[2] = {0, 0};
    char what[256] = "";
    int code = CORE_EINVAL;
    int got = sp >= 0 ? H5Sget_simple_extent_ndims(sp) : -1;
    if (t < 0 || sp < 0 || got < 0)
        snprintf(what, sizeof what, "its type or shape cannot be read");
    else if (H5Tget_class(t) != cls || H5Tget_size(t) > 8)
        snprintf(what, sizeof what, "not %s dataset",
                 cls == H5T_FLOAT ? "a floating-point" : "an integer");
    else if ((got >= 1 && got <= 2 && H5Sget_simple_extent_dims(sp, d, NULL) != got) ||
             got != rank || (rank == 2 && d[1] != 3)) {
        char shape[64];
        if (got == 1)
            snprintf(shape, sizeof shape, "(%llu)", (unsigned long long)d[0]);
        else if (got == 2)
            snprintf(shape, sizeof shape, "(%llu, %llu)", (unsigned long long)d[0],
                     (unsigned long long)d[1]);
        else
            snprintf(shape, sizeof shape, "of %d dimensions", got);
        snprintf(what, sizeof what, "shape %s, expected %s", shape, rank == 2 ? "(n, 3)" : "(n)");
    } else if (have_n && d[0] != *n)
        snprintf(what, sizeof what, "has %llu values, the frame's position has %zu spheres",
                 (unsigned long long)d[0], *n);
    unsigned long long count = (unsigned long long)d[0] * (rank == 2 ? 3u : 1u);
    if (!what[0] && (d[0] > r->file_size || count * 8 > r->file_size || count > SIZE_MAX / elem)) {
        hid_t dcpl = H5Dget_create_plist(ds);
        int filtered = dcpl >= 0 && H5Pget_nfilters(dcpl) > 0;
        if (dcpl >= 0)
            H5Pclose(dcpl);
        snprintf(what, sizeof what, "claims %llu values, more than the file holds%s", count,
                 filtered ? " (it is compressed, which run files never are)" : "");
    }
    if (!what[0]) {
        /* at least one element: malloc(0) may be NULL */
        *buf = core_malloc(count ? (size_t)count * elem : elem);
        if (!*buf) {
            snprintf(what, sizeof what, "no memory for %llu values", count);
            code = CORE_ENOMEM;
        } else if (count && H5Dread(ds, mtype, H5S_ALL, H5S_ALL, H5P_DEFAULT, *buf) < 0) {
            snprintf(what, sizeof what, "its data cannot be read (corrupt or truncated file)");
        }
    }
    if (sp >= 0)
        H5Sclose(sp);
    if (t >= 0)
        H5Tclose(t);
    H5Dclose(ds);
    if (what[0]) {
        core_free(*buf);
        *buf = NULL;
        return fail(r->err, code, r->path, obj, "%s", what);
    }
    *n = (size_t)d[0];
    return CORE_OK;
}

/* The scalar attribute time of a frame; 0 when it has none. */
static int read_time(reader *r, hid_t g, const char *object, double *time)
{
    *time = 0;
    if (H5Aexists(g, "time") <= 0)
        return CORE_OK;
    hid_t a = H5Aopen(g, "time", H5P_DEFAULT);
    hid_t sp = a >= 0 ? H5Aget_space(a) : -1, t = a >= 0 ? H5Aget_type(a) : -1;
    int ok = sp >= 0 && t >= 0 && H5Sget_simple_extent_type(sp) == H5S_SCALAR &&
             (H5Tget_class(t) == H5T_FLOAT || H5Tget_class(t) == H5T_INTEGER) &&
             H5Aread(a, H5T_NATIVE_DOUBLE, time) >= 0;
    if (t >= 0)
        H5Tclose(t);
    if (sp >= 0)
        H5Sclose(sp);
    if (a >= 0)
        H5Aclose(a);
    if (!ok) {
        char obj[128];
        snprintf(obj, sizeof obj, "%s.time", object);
        return fail(r->err, CORE_EINVAL, r->path, obj, "%s", "not a scalar number");
    }
    return CORE_OK;
}

static int read_group(reader *r, hid_t file, long frame, io_h5frame *out)
{
    htri_t has = H5Lexists(file, "frames", H5P_DEFAULT);
    if (has < 0)
        return fail(r->err, CORE_EINVAL, r->path, "", "%s",
                    "the root group cannot be read (corrupt HDF5 run file)");
    if (has == 0)
        return fail(r->err, CORE_EINVAL, r->path, "",
                    "no frames: the file has no group %s (a run that saved no packing)", "/frames");
    hid_t frames = H5Gopen2(file, "frames", H5P_DEFAULT);
    if (frames < 0)
        return fail(r->err, CORE_EINVAL, r->path, "/frames", "%s", "not a group");
    H5G_info_t info;
    int rc = CORE_OK;
    char name[64] = "", object[96];
    if (H5Gget_info(frames, &info) < 0) {
        rc = fail(r->err, CORE_EINVAL, r->path, "/frames", "%s", "cannot be read");
    } else if (info.nlinks == 0) {
        rc = fail(r->err, CORE_EINVAL, r->path, "/frames", "%s", "no frames: the group is empty");
    } else if (info.nlinks > (hsize_t)LONG_MAX || frame < -1 || frame >= (long)info.nlinks) {
        char what[160];
        snprintf(what, sizeof what,
                 "frame %ld is out of range: the file has %llu frame%s (0..%llu)", frame,
                 (unsigned long long)info.nlinks, info.nlinks == 1 ? "" : "s",
                 (unsigned long long)info.nlinks - 1);
        rc = fail(r->err, CORE_ERANGE, r->path, "/frames", "%s", what);
    }
    long k = frame < 0 ? (long)info.nlinks - 1 : frame;
    /* the frames in the order of their names, /frames/000000, 000001, ... */
    if (!rc && H5Lget_name_by_idx(frames, ".", H5_INDEX_NAME, H5_ITER_INC, (hsize_t)k, name,
                                  sizeof name, H5P_DEFAULT) <= 0)
        rc = fail(r->err, CORE_EINVAL, r->path, "/frames", "%s", "the frame's name cannot be read");
    snprintf(object, sizeof object, "/frames/%s", name);
    hid_t g = -1;
    if (!rc && (g = H5Gopen2(frames, name, H5P_DEFAULT)) < 0)
        rc = fail(r->err, CORE_EINVAL, r->path, object, "%s", "not a group");
    size_t n = 0;
    void *buf = NULL;
    if (!rc && !(rc = read_dataset(r, g, object, "position", 2, H5T_FLOAT, H5T_NATIVE_DOUBLE,
                                   sizeof(double), &n, 0, &buf)))
        out->position = buf;
    if (!rc && !(rc = read_dataset(r, g, object, "radius", 1, H5T_FLOAT, H5T_NATIVE_DOUBLE,
                                   sizeof(double), &n, 1, &buf)))
        out->radius = buf;
    if (!rc && H5Lexists(g, "fraction", H5P_DEFAULT) > 0) {
        if (!(rc = read_dataset(r, g, object, "fraction", 1, H5T_INTEGER, H5T_NATIVE_INT,
                                sizeof(int), &n, 1, &buf))) {
            out->fraction = buf;
            out->has_fraction = 1;
        }
    } else if (!rc) {
        if (!(out->fraction = core_calloc(n ? n : 1, sizeof(int))))
            rc = fail(r->err, CORE_ENOMEM, r->path, object, "%s", "out of memory");
    }
    if (!rc)
        rc = read_time(r, g, object, &out->time);
    if (g >= 0)
        H5Gclose(g);
    H5Gclose(frames);
    if (!rc) {
        out->n = n;
        out->index = k;
        out->nframes = (long)info.nlinks;
        snprintf(out->name, sizeof out->name, "%s", object);
    }
    return rc;
}

/* The root string attribute name (variable- or fixed-length), malloc'd;
 * NULL when it is absent, not a scalar string, longer than the file or
 * unreadable: an optional part of the frame, never an error. */
static char *read_root_string(hid_t file, const char *name, unsigned long long file_size)
{
    if (H5Aexists(file, name) <= 0)
        return NULL;
    char *out = NULL;
    hid_t a = H5Aopen(file, name, H5P_DEFAULT);
    hid_t t = a >= 0 ? H5Aget_type(a) : -1, sp = a >= 0 ? H5Aget_space(a) : -1;
    hid_t mt = H5Tcopy(H5T_C_S1);
    if (t >= 0 && sp >= 0 && mt >= 0 && H5Tget_class(t) == H5T_STRING &&
        H5Sget_simple_extent_type(sp) == H5S_SCALAR) {
        if (H5Tis_variable_str(t) > 0) {
            char *v = NULL;
            if (H5Tset_size(mt, H5T_VARIABLE) >= 0 && H5Tset_cset(mt, H5Tget_cset(t)) >= 0 &&
                H5Aread(a, mt, &v) >= 0 && v) {
                size_t len = strnlen(v, (size_t)file_size + 1);
                if (len <= file_size && (out = core_malloc(len + 1)))
                    memcpy(out, v, len + 1);
            }
            if (v)
                H5free_memory(v);
        } else {
            size_t size = H5Tget_size(t);
            if (size > 0 && size <= file_size && H5Tset_size(mt, size + 1) >= 0 &&
                (out = core_calloc(1, size + 2)) && H5Aread(a, mt, out) < 0) {
                core_free(out);
                out = NULL;
            }
        }
    }
    if (mt >= 0)
        H5Tclose(mt);
    if (sp >= 0)
        H5Sclose(sp);
    if (t >= 0)
        H5Tclose(t);
    if (a >= 0)
        H5Aclose(a);
    return out;
}

/* The frame read in this process. */
static int read_frame_here(const char *path, long frame, io_h5frame *out, core_error *err)
{
    io_h5frame_init(out);
    struct stat sb;
    if (stat(path, &sb) != 0)
        return fail(err, CORE_EIO, path, "", "cannot read the HDF5 run file: %s", strerror(errno));
    if (!S_ISREG(sb.st_mode))
        return fail(err, CORE_EIO, path, "", "%s", "not a regular file");
    H5Eset_auto2(H5E_DEFAULT, NULL, NULL); /* errors come back as return codes */
    reader r = {path, (unsigned long long)sb.st_size, err};
    hid_t file = H5Fopen(path, H5F_ACC_RDONLY, H5P_DEFAULT);
    if (file < 0)
        return fail(err, CORE_EINVAL, path, "", "%s", "not an HDF5 file, or truncated");
    int rc = frame == IO_H5RUN_NO_FRAME ? CORE_OK : read_group(&r, file, frame, out);
    if (!rc)
        out->parameters = read_root_string(file, "parameters", r.file_size);
    H5Fclose(file);
    if (rc)
        io_h5frame_free(out);
    return rc;
}

/* What the child sends first: the result, and the frame's sizes. */
typedef struct wire {
    int rc;
    core_error err;
    uint64_t n;
    double time;
    long index, nframes;
    int has_fraction;
    uint64_t parameters; /* strlen + 1 of the string sent after the arrays; 0: none */
    char name[sizeof(((io_h5frame *)0)->name)];
} wire;

static int write_all(int fd, const void *data, size_t len)
{
    const char *p = data;
    while (len) {
        ssize_t k = write(fd, p, len);
        if (k < 0 && errno == EINTR)
            continue;
        if (k <= 0)
            return -1;
        p += k;
        len -= (size_t)k;
    }
    return 0;
}

/* 0 when len bytes were read, -1 at an early end or an error. */
static int read_all(int fd, void *data, size_t len)
{
    char *p = data;
    while (len) {
        ssize_t k = read(fd, p, len);
        if (k < 0 && errno == EINTR)
            continue;
        if (k <= 0)
            return -1;
        p += k;
        len -= (size_t)k;
    }
    return 0;
}

_Noreturn static void child(int fd, const char *path, long frame)
{
    io_h5frame f;
    wire w;
    memset(&w, 0, sizeof w);
    core_error_clear(&w.err);
    w.rc = read_frame_here(path, frame, &f, &w.err);
    int bad = 0;
    if (!w.rc) {
        w.n = f.n;
        w.time = f.time;
        w.index = f.index;
        w.nframes = f.nframes;
        w.has_fraction = f.has_fraction;
        memcpy(w.name, f.name, sizeof w.name);
        w.parameters = f.parameters ? strlen(f.parameters) + 1 : 0;
    }
    bad = write_all(fd, &w, sizeof w) != 0;
    if (!w.rc && !bad && f.n)
        bad = write_all(fd, f.position, 3 * f.n * sizeof(double)) ||
              write_all(fd, f.radius, f.n * sizeof(double)) ||
              write_all(fd, f.fraction, f.n * sizeof(int));
    if (!w.rc && !bad && w.parameters)
        bad = write_all(fd, f.parameters, (size_t)w.parameters);
    io_h5frame_free(&f);
    _exit(bad ? 3 : 0);
}

int io_h5run_read_frame(const char *path, long frame, io_h5frame *out, core_error *err)
{
    io_h5frame_init(out);
    struct stat sb;
    if (stat(path, &sb) != 0)
        return fail(err, CORE_EIO, path, "", "cannot read the HDF5 run file: %s", strerror(errno));
    int fds[2];
    if (pipe(fds) != 0)
        return read_frame_here(path, frame, out, err);
    fflush(NULL);
    pid_t pid = fork();
    if (pid < 0) {
        close(fds[0]);
        close(fds[1]);
        return read_frame_here(path, frame, out, err);
    }
    if (pid == 0) {
        close(fds[0]);
        child(fds[1], path, frame);
    }
    close(fds[1]);
    wire w;
    int rc = CORE_OK, got = read_all(fds[0], &w, sizeof w) == 0;
    if (got && w.rc) {
        *err = w.err;
        rc = w.rc;
    } else if (got) {
        /* the child bounded n by the file's size; so does this process */
        size_t n = w.n <= (uint64_t)sb.st_size ? (size_t)w.n : 0;
        if (n != w.n) {
            rc = fail(err, CORE_EINVAL, path, "", "%s",
                      "corrupt HDF5 run file: the reader sent more spheres than the file holds");
        } else {
            out->position = core_malloc(n ? 3 * n * sizeof(double) : 1);
            out->radius = core_malloc(n ? n * sizeof(double) : 1);
            out->fraction = core_calloc(n ? n : 1, sizeof(int));
            if (!out->position || !out->radius || !out->fraction)
                rc = fail(err, CORE_ENOMEM, path, "", "no memory for %s spheres", "the frame's");
            else if (n && (read_all(fds[0], out->position, 3 * n * sizeof(double)) ||
                           read_all(fds[0], out->radius, n * sizeof(double)) ||
                           read_all(fds[0], out->fraction, n * sizeof(int))))
                got = 0;
            out->n = n;
            out->time = w.time;
            out->index = w.index;
            out->nframes = w.nframes;
            out->has_fraction = w.has_fraction;
            memcpy(out->name, w.name, sizeof out->name);
            out->name[sizeof out->name - 1] = '\0';
            /* the child bounded the string by the file's size too */
            if (!rc && got && w.parameters && w.parameters <= (uint64_t)sb.st_size + 1) {
                if (!(out->parameters = core_malloc((size_t)w.parameters)))
                    rc = fail(err, CORE_ENOMEM, path, "", "%s", "out of memory");
                else if (read_all(fds[0], out->parameters, (size_t)w.parameters))
                    got = 0;
                else
                    out->parameters[w.parameters - 1] = '\0';
            } else if (w.parameters) {
                got = 0;
            }
        }
    }
    close(fds[0]);
    int status;
    while (waitpid(pid, &status, 0) < 0 && errno == EINTR)
        ;
    if (!rc && (!got || !WIFEXITED(status) || WEXITSTATUS(status) != 0)) {
        char what[160];
        if (WIFSIGNALED(status))
            snprintf(what, sizeof what,
                     "corrupt HDF5 run file: the HDF5 library crashed reading it (signal %d)",
                     WTERMSIG(status));
        else
            snprintf(what, sizeof what,
                     "corrupt HDF5 run file: the HDF5 library failed reading it");
        rc = fail(err, CORE_EINVAL, path, "", "%s", what);
    }
    if (rc)
        io_h5frame_free(out);
    return rc;
}
