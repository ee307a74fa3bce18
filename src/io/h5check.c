/*
 * h5check.c - reads a run's HDF5 file back and checks that it has the layout
 * h5run.c writes (docs/run-engine.md): string attributes run_id and
 * parameters on the root group (variable-length UTF-8 since issue 16,
 * fixed-length in older files: both are read), and under /frames one group per frame with
 * position (n x 3), radius (n) and fraction (n) (velocity n x 3 and contacts n
 * when present) and a scalar attribute time.  Every dataset of a frame is
 * read, so a file whose data lies beyond its end is found too.
 *
 * This is the reader of run files that come from outside (a study archive,
 * a results directory on a shared disk): `suffsim archive` checks each file
 * before it archives it and `suffsim replay` each one it extracts.  A file is
 * never trusted for a size: no dataset may claim more bytes than the file
 * has, so a hostile header cannot make us allocate more than the file's size.
 *
 * HDF5 itself is not hardened against hostile files: fuzzing found heap
 * overflows inside libhdf5 1.10's own decoders (tests/fuzz/README.md).  So
 * io_h5run_check reads the file in a child process: whatever the library
 * does there, the caller gets an error naming the file, never a crash or a
 * corrupted heap.  io_h5run_check_image (the fuzz target) reads in-process.
 */
#include "io_store.h"

#include <errno.h>
#include <hdf5.h>
#include <signal.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#define H5CHECK_MAX_FRAMES 1000000u
#define H5CHECK_MAX_ATTR (64u << 20)

typedef struct h5check {
    const char *name; /* for messages */
    unsigned long long file_size;
    size_t nframes;
    core_error *err;
    int rc;
} h5check;

static int bad(h5check *c, const char *what)
{
    if (!c->rc)
        c->rc = core_error_set(c->err, CORE_EINVAL, "%s: corrupt HDF5 run file: %s", c->name, what);
    return c->rc;
}

/* A scalar string attribute of the root group. */
static int check_string_attr(h5check *c, hid_t file, const char *name)
{
    char what[160];
    snprintf(what, sizeof what, "root attribute '%s' is missing or not a string", name);
    if (H5Aexists(file, name) <= 0)
        return bad(c, what);
    hid_t a = H5Aopen(file, name, H5P_DEFAULT);
    hid_t t = a >= 0 ? H5Aget_type(a) : -1;
    hid_t sp = a >= 0 ? H5Aget_space(a) : -1;
    int ok = t >= 0 && sp >= 0 && H5Tget_class(t) == H5T_STRING &&
             H5Sget_simple_extent_type(sp) == H5S_SCALAR;
    int vlen = ok && H5Tis_variable_str(t) > 0;
    size_t size = ok && !vlen ? H5Tget_size(t) : 0;
    ok = ok && (vlen || (size > 0 && size <= H5CHECK_MAX_ATTR && size <= c->file_size));
    if (ok && vlen) {
        /* variable-length UTF-8 (what h5run.c writes since issue 16) */
        char *s = NULL;
        hid_t mt = H5Tcopy(H5T_C_S1);
        ok = mt >= 0 && H5Tset_size(mt, H5T_VARIABLE) >= 0 &&
             H5Tset_cset(mt, H5Tget_cset(t)) >= 0 && H5Aread(a, mt, &s) >= 0 && s &&
             strlen(s) <= c->file_size;
        if (s)
            H5free_memory(s);
        if (mt >= 0)
            H5Tclose(mt);
    } else if (ok) {
        char *buf = core_malloc(size + 1);
        hid_t mt = H5Tcopy(t);
        ok = buf && mt >= 0 && H5Aread(a, mt, buf) >= 0;
        if (mt >= 0)
            H5Tclose(mt);
        core_free(buf);
    }
    if (sp >= 0)
        H5Sclose(sp);
    if (t >= 0)
        H5Tclose(t);
    if (a >= 0)
        H5Aclose(a);
    return ok ? CORE_OK : bad(c, what);
}

/* Dataset grp/name of rank `rank` (second dimension 3 when rank 2) and class
 * cls; *n receives its first dimension, which must equal *n when *n != 0.
 * Its data is read. */
static int check_dataset(h5check *c, hid_t grp, const char *frame, const char *name, int rank,
                         H5T_class_t cls, hsize_t *n)
{
    char what[256];
    snprintf(what, sizeof what, "frame %s: dataset '%s' is missing or has the wrong type or shape",
             frame, name);
    hid_t ds = H5Dopen2(grp, name, H5P_DEFAULT);
    hid_t t = ds >= 0 ? H5Dget_type(ds) : -1;
    hid_t sp = ds >= 0 ? H5Dget_space(ds) : -1;
    hsize_t d[2] = {0, 0};
    int ok = t >= 0 && sp >= 0 && H5Tget_class(t) == cls && H5Tget_size(t) <= 8 &&
             H5Sget_simple_extent_ndims(sp) == rank &&
             H5Sget_simple_extent_dims(sp, d, NULL) == rank && (rank == 1 || d[1] == 3) &&
             (*n == 0 || d[0] == *n) && d[0] > 0;
    /* Never allocate more than the file holds (run files are not compressed). */
    unsigned long long count = ok ? (unsigned long long)d[0] * (rank == 2 ? 3u : 1u) : 0;
    if (ok && (d[0] > c->file_size || count * 8 > c->file_size)) {
        snprintf(what, sizeof what,
                 "frame %s: dataset '%s' claims %llu values, more than the file holds", frame, name,
                 count);
        ok = 0;
    }
    if (ok) {
        void *buf = core_malloc((size_t)count * 8);
        hid_t mt = cls == H5T_FLOAT ? H5T_NATIVE_DOUBLE : H5T_NATIVE_LLONG;
        if (!buf || H5Dread(ds, mt, H5S_ALL, H5S_ALL, H5P_DEFAULT, buf) < 0) {
            snprintf(what, sizeof what, "frame %s: dataset '%s' cannot be read", frame, name);
            ok = 0;
        }
        core_free(buf);
    }
    if (ok)
        *n = d[0];
    if (sp >= 0)
        H5Sclose(sp);
    if (t >= 0)
        H5Tclose(t);
    if (ds >= 0)
        H5Dclose(ds);
    return ok ? CORE_OK : bad(c, what);
}

static herr_t check_frame(hid_t frames, const char *name, const H5L_info_t *info, void *vctx)
{
    h5check *c = vctx;
    char what[160];
    if (++c->nframes > H5CHECK_MAX_FRAMES)
        return bad(c, "more frames than any run writes"), -1;
    snprintf(what, sizeof what, "frame %.60s is not a group with a scalar attribute 'time'", name);
    if (info->type != H5L_TYPE_HARD)
        return bad(c, what), -1;
    hid_t g = H5Gopen2(frames, name, H5P_DEFAULT);
    if (g < 0)
        return bad(c, what), -1;
    hsize_t n = 0;
    int rc = check_dataset(c, g, name, "position", 2, H5T_FLOAT, &n);
    if (!rc)
        rc = check_dataset(c, g, name, "radius", 1, H5T_FLOAT, &n);
    if (!rc)
        rc = check_dataset(c, g, name, "fraction", 1, H5T_INTEGER, &n);
    if (!rc && H5Lexists(g, "velocity", H5P_DEFAULT) > 0)
        rc = check_dataset(c, g, name, "velocity", 2, H5T_FLOAT, &n);
    if (!rc && H5Lexists(g, "contacts", H5P_DEFAULT) > 0)
        rc = check_dataset(c, g, name, "contacts", 1, H5T_INTEGER, &n);
    if (!rc) {
        hid_t a = H5Aexists(g, "time") > 0 ? H5Aopen(g, "time", H5P_DEFAULT) : -1;
        hid_t sp = a >= 0 ? H5Aget_space(a) : -1;
        hid_t t = a >= 0 ? H5Aget_type(a) : -1;
        double time;
        int ok = sp >= 0 && t >= 0 && H5Sget_simple_extent_type(sp) == H5S_SCALAR &&
                 H5Tget_class(t) == H5T_FLOAT && H5Aread(a, H5T_NATIVE_DOUBLE, &time) >= 0;
        if (t >= 0)
            H5Tclose(t);
        if (sp >= 0)
            H5Sclose(sp);
        if (a >= 0)
            H5Aclose(a);
        if (!ok)
            rc = bad(c, what);
    }
    H5Gclose(g);
    return rc ? -1 : 0;
}

static int check_file(h5check *c, hid_t file)
{
    if (check_string_attr(c, file, "run_id") || check_string_attr(c, file, "parameters"))
        return c->rc;
    htri_t has = H5Lexists(file, "frames", H5P_DEFAULT);
    if (has < 0)
        return bad(c, "the root group cannot be read");
    if (has == 0)
        return CORE_OK;
    hid_t frames = H5Gopen2(file, "frames", H5P_DEFAULT);
    if (frames < 0)
        return bad(c, "/frames is not a group");
    if (H5Literate(frames, H5_INDEX_NAME, H5_ITER_INC, NULL, check_frame, c) < 0)
        bad(c, "/frames cannot be read");
    H5Gclose(frames);
    return c->rc;
}

static int check_path(const char *path, core_error *err)
{
    struct stat sb;
    if (stat(path, &sb) != 0)
        return core_error_set(err, CORE_EIO, "cannot read HDF5 run file %s: %s", path,
                              strerror(errno));
    H5Eset_auto2(H5E_DEFAULT, NULL, NULL);
    h5check c = {path, (unsigned long long)sb.st_size, 0, err, CORE_OK};
    hid_t file = H5Fopen(path, H5F_ACC_RDONLY, H5P_DEFAULT);
    if (file < 0)
        return bad(&c, "not an HDF5 file, or truncated");
    check_file(&c, file);
    H5Fclose(file);
    return c.rc;
}

int io_h5run_check_image(const char *name, const void *data, size_t len, core_error *err)
{
    H5Eset_auto2(H5E_DEFAULT, NULL, NULL);
    h5check c = {name, (unsigned long long)len, 0, err, CORE_OK};
    if (len < 8)
        return bad(&c, "not an HDF5 file, or truncated");
    hid_t fapl = H5Pcreate(H5P_FILE_ACCESS);
    if (fapl < 0 || H5Pset_fapl_core(fapl, 1 << 16, 0) < 0 ||
        H5Pset_file_image(fapl, (void *)data, len) < 0) {
        if (fapl >= 0)
            H5Pclose(fapl);
        return core_error_set(err, CORE_ENOMEM, "%s: HDF5 cannot open a file image", name);
    }
    hid_t file = H5Fopen(name, H5F_ACC_RDONLY, fapl);
    H5Pclose(fapl);
    if (file < 0)
        return bad(&c, "not an HDF5 file, or truncated");
    check_file(&c, file);
    H5Fclose(file);
    return c.rc;
}

int io_h5run_check(const char *path, core_error *err)
{
    int fds[2];
    if (pipe(fds) != 0)
        return check_path(path, err);
    fflush(NULL);
    pid_t pid = fork();
    if (pid < 0) {
        close(fds[0]);
        close(fds[1]);
        return check_path(path, err);
    }
    if (pid == 0) {
        close(fds[0]);
        core_error e;
        core_error_clear(&e);
        int rc = check_path(path, &e);
        if (rc) {
            size_t len = strlen(e.msg);
            if (write(fds[1], e.msg, len) != (ssize_t)len)
                rc = CORE_EIO;
        }
        _exit(rc == CORE_OK ? 0 : rc == CORE_EIO ? 3 : 2);
    }
    close(fds[1]);
    char msg[CORE_ERR_MSG];
    size_t n = 0;
    ssize_t got;
    while (n + 1 < sizeof msg && (got = read(fds[0], msg + n, sizeof msg - 1 - n)) != 0) {
        if (got < 0 && errno == EINTR)
            continue;
        if (got < 0)
            break;
        n += (size_t)got;
    }
    msg[n] = '\0';
    close(fds[0]);
    int status;
    while (waitpid(pid, &status, 0) < 0 && errno == EINTR)
        ;
    if (WIFEXITED(status) && WEXITSTATUS(status) == 0)
        return CORE_OK;
    if (WIFEXITED(status) && (WEXITSTATUS(status) == 2 || WEXITSTATUS(status) == 3) && n)
        return core_error_set(err, WEXITSTATUS(status) == 3 ? CORE_EIO : CORE_EINVAL, "%s", msg);
    if (WIFSIGNALED(status))
        return core_error_set(err, CORE_EINVAL,
                              "%s: corrupt HDF5 run file: the HDF5 library crashed reading it "
                              "(signal %d)",
                              path, WTERMSIG(status));
    return core_error_set(err, CORE_EINVAL,
                          "%s: corrupt HDF5 run file: the HDF5 library failed reading it", path);
}
