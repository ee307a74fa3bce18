/*
 * h5run.c - a run's HDF5 file and the XDMF file beside it.
 *
 * Layout (docs/run-engine.md): root attributes (parameters as JSON, run id,
 * suffsim version and commit), /frames/NNNNNN/{position, radius, fraction,
 * velocity, contacts} with attribute `time`, and whatever datasets the job
 * type writes (/series/..., /sections/...).  The file is self-describing:
 * every string attribute is a variable-length UTF-8 string (h5py reads str,
 * not bytes), every dataset carries a `units` attribute, and an n x 2 series
 * (/series/<name>: time, value) carries `columns` ["time", <name>] and
 * `units` ["s", <unit>] (one per column; a 1-D series [<name>] and
 * [<unit>]).  The units of the job types' datasets come from the table
 * below, by path, so that a job type only names its series.  The file is
 * written under a temporary name and renamed when closed, so a file with
 * the final name is always complete; only then does the database point to
 * it.  The XDMF file lists the frames as a temporal collection of
 * polyvertex grids, so ParaView opens the particles with radius, fraction,
 * velocity and contacts as point attributes.
 */
#include "io_store.h"

#include <hdf5.h>
#include <ctype.h>
#include <errno.h>
#include <limits.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

typedef struct h5frame {
    double time;
    size_t n;
    int has_velocity, has_contacts;
} h5frame;

struct io_h5run {
    hid_t file;
    char final_path[1024];
    char tmp_path[1100];
    h5frame *frames;
    size_t nframes, capframes;
};

int io_h5run_create(const char *final_path, io_h5run **out, core_error *err)
{
    *out = NULL;
    io_h5run *h = core_calloc(1, sizeof *h);
    if (!h)
        return core_error_set(err, CORE_ENOMEM, "out of memory");
    H5Eset_auto2(H5E_DEFAULT, NULL, NULL); /* errors come back as return codes */
    snprintf(h->final_path, sizeof h->final_path, "%s", final_path);
    snprintf(h->tmp_path, sizeof h->tmp_path, "%s.tmp.%ld", final_path, (long)getpid());
    h->file = H5Fcreate(h->tmp_path, H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
    if (h->file < 0) {
        core_free(h);
        return core_error_set(err, CORE_EIO, "cannot create HDF5 file %s", final_path);
    }
    *out = h;
    return CORE_OK;
}

/* A scalar or 1-D (n > 0) attribute of variable-length UTF-8 strings. */
static int string_attr(hid_t obj, const char *name, size_t n, const char *const *values)
{
    hsize_t d[1] = {n};
    hid_t t = H5Tcopy(H5T_C_S1), sp = n ? H5Screate_simple(1, d, NULL) : H5Screate(H5S_SCALAR),
          a = -1;
    int ok = t >= 0 && sp >= 0 && H5Tset_size(t, H5T_VARIABLE) >= 0 &&
             H5Tset_cset(t, H5T_CSET_UTF8) >= 0;
    if (ok && H5Aexists(obj, name) > 0)
        ok = H5Adelete(obj, name) >= 0;
    if (ok)
        a = H5Acreate2(obj, name, t, sp, H5P_DEFAULT, H5P_DEFAULT);
    ok = ok && a >= 0 && H5Awrite(a, t, values) >= 0;
    if (a >= 0)
        H5Aclose(a);
    if (sp >= 0)
        H5Sclose(sp);
    if (t >= 0)
        H5Tclose(t);
    return ok ? 0 : -1;
}

int io_h5run_attr(io_h5run *h, const char *name, const char *value, core_error *err)
{
    const char *v[1] = {value};
    if (string_attr(h->file, name, 0, v))
        return core_error_set(err, CORE_EIO, "HDF5: cannot write attribute %s", name);
    return CORE_OK;
}

/* The unit of a series' value, by the series' name (the last component of
 * /series/<prefix><name>, after any "stepK." prefix): what the packing
 * protocols (pack_monitor.series) and the synthetic job type write. */
static const struct {
    const char *name, *unit;
} kSeriesUnits[] = {
    {"plate_force", "N"},  /* the compaction plate's force */
    {"plate_z", "m"},      /* its position */
    {"v_eq", "m/s"},       /* equivalent (rms) particle speed */
    {"layer_veq", "m/s"},  /* the same after each layer */
    {"layer_height", "m"}, /* bed height after each layer */
    {"inserted_mass", "kg"},
    {"pressure", "Pa"}, /* MFBA: the packing's pressure */
    {"kinetic", "J"},
    {"kinetic_energy", "J/kg"}, /* synthetic: sum of v^2 / 2 per unit mass */
    {"solid_fraction", "1"},
};

const char *io_h5run_units(const char *path)
{
    static const struct {
        const char *suffix, *unit;
    } kFrame[] = {{"/position", "m"},
                  {"/radius", "m"},
                  {"/fraction", "1"},
                  {"/velocity", "m/s"},
                  {"/contacts", "1"}};
    if (strncmp(path, "/frames/", 8) == 0)
        for (size_t k = 0; k < sizeof kFrame / sizeof kFrame[0]; k++) {
            size_t n = strlen(path), m = strlen(kFrame[k].suffix);
            if (n > m && strcmp(path + n - m, kFrame[k].suffix) == 0)
                return kFrame[k].unit;
        }
    if (strncmp(path, "/sections/", 10) == 0) {
        const char *last = strrchr(path, '/') + 1;
        /* heights of the sections, and the 0/1 (pore/solid) images */
        return strcmp(last, "z") == 0 ? "m" : "1";
    }
    if (strncmp(path, "/images/", 8) == 0)
        return "1";
    if (strncmp(path, "/series/", 8) == 0) {
        const char *name = strrchr(path, '/') + 1, *dot = strrchr(name, '.');
        if (dot)
            name = dot + 1;
        for (size_t k = 0; k < sizeof kSeriesUnits / sizeof kSeriesUnits[0]; k++)
            if (strcmp(name, kSeriesUnits[k].name) == 0)
                return kSeriesUnits[k].unit;
    }
    return "unknown";
}

/* units (and, for a series, its columns) of the dataset just written: an
 * n x 2 series is (time, value), a 1-D series one value per sample; either
 * way `columns` and `units` have one entry per column. */
static int describe(hid_t loc, const char *path, int ndims, const size_t *dims)
{
    hid_t ds = H5Dopen2(loc, path, H5P_DEFAULT);
    if (ds < 0)
        return -1;
    const char *unit = io_h5run_units(path);
    const char *name = strrchr(path, '/') + 1;
    int series = strncmp(path, "/series/", 8) == 0, bad;
    if (series && ndims == 2 && dims[1] == 2) {
        const char *cols[2] = {"time", name}, *units[2] = {"s", unit};
        bad = string_attr(ds, "columns", 2, cols) || string_attr(ds, "units", 2, units);
    } else if (series && ndims == 1) {
        const char *cols[1] = {name}, *units[1] = {unit};
        bad = string_attr(ds, "columns", 1, cols) || string_attr(ds, "units", 1, units);
    } else {
        const char *v[1] = {unit};
        bad = string_attr(ds, "units", 0, v);
    }
    H5Dclose(ds);
    return bad ? -1 : 0;
}

static hid_t mem_type(io_h5_type type)
{
    return type == IO_H5_F64   ? H5T_NATIVE_DOUBLE
           : type == IO_H5_I32 ? H5T_NATIVE_INT
                               : H5T_NATIVE_UINT8;
}

static hid_t file_type(io_h5_type type)
{
    return type == IO_H5_F64 ? H5T_IEEE_F64LE : type == IO_H5_I32 ? H5T_STD_I32LE : H5T_STD_U8LE;
}

static int write_dataset(hid_t loc, const char *path, int ndims, const size_t *dims,
                         io_h5_type type, const void *data)
{
    hsize_t d[8];
    if (ndims < 1 || ndims > 8)
        return -1;
    for (int i = 0; i < ndims; i++)
        d[i] = dims[i];
    hid_t lcpl = H5Pcreate(H5P_LINK_CREATE), sp = H5Screate_simple(ndims, d, NULL), ds = -1;
    int ok = lcpl >= 0 && sp >= 0 && H5Pset_create_intermediate_group(lcpl, 1) >= 0;
    if (ok)
        ds = H5Dcreate2(loc, path, file_type(type), sp, lcpl, H5P_DEFAULT, H5P_DEFAULT);
    ok = ok && ds >= 0 && H5Dwrite(ds, mem_type(type), H5S_ALL, H5S_ALL, H5P_DEFAULT, data) >= 0;
    if (ds >= 0)
        H5Dclose(ds);
    if (sp >= 0)
        H5Sclose(sp);
    if (lcpl >= 0)
        H5Pclose(lcpl);
    return ok ? describe(loc, path, ndims, dims) : -1;
}

int io_h5run_dataset(io_h5run *h, const char *path, int ndims, const size_t *dims, io_h5_type type,
                     const void *data, core_error *err)
{
    if (!path || path[0] != '/')
        return core_error_set(err, CORE_EINVAL, "HDF5 dataset path must be absolute: '%s'",
                              path ? path : "");
    if (write_dataset(h->file, path, ndims, dims, type, data))
        return core_error_set(err, CORE_EIO, "HDF5: cannot write dataset %s", path);
    return CORE_OK;
}

int io_h5run_frame(io_h5run *h, double time, size_t n, const double *position, const double *radius,
                   const int *fraction, const double *velocity, const int *contacts,
                   core_error *err)
{
    char base[64], path[96];
    size_t k = h->nframes;
    if (core_grow((void **)&h->frames, &h->capframes, k + 1, sizeof *h->frames))
        return core_error_set(err, CORE_ENOMEM, "out of memory");
    snprintf(base, sizeof base, "/frames/%06zu", k);
    size_t d2[2] = {n, 3}, d1[1] = {n};
    int bad = 0;
    snprintf(path, sizeof path, "%s/position", base);
    bad |= write_dataset(h->file, path, 2, d2, IO_H5_F64, position);
    snprintf(path, sizeof path, "%s/radius", base);
    bad |= write_dataset(h->file, path, 1, d1, IO_H5_F64, radius);
    snprintf(path, sizeof path, "%s/fraction", base);
    bad |= write_dataset(h->file, path, 1, d1, IO_H5_I32, fraction);
    if (velocity) {
        snprintf(path, sizeof path, "%s/velocity", base);
        bad |= write_dataset(h->file, path, 2, d2, IO_H5_F64, velocity);
    }
    if (contacts) {
        snprintf(path, sizeof path, "%s/contacts", base);
        bad |= write_dataset(h->file, path, 1, d1, IO_H5_I32, contacts);
    }
    if (!bad) {
        hid_t g = H5Gopen2(h->file, base, H5P_DEFAULT), sp = H5Screate(H5S_SCALAR), a = -1;
        if (g >= 0 && sp >= 0)
            a = H5Acreate2(g, "time", H5T_IEEE_F64LE, sp, H5P_DEFAULT, H5P_DEFAULT);
        bad |= !(a >= 0 && H5Awrite(a, H5T_NATIVE_DOUBLE, &time) >= 0);
        if (a >= 0)
            H5Aclose(a);
        if (sp >= 0)
            H5Sclose(sp);
        if (g >= 0)
            H5Gclose(g);
    }
    if (bad)
        return core_error_set(err, CORE_EIO, "HDF5: cannot write frame %zu", k);
    h->frames[k] = (h5frame){time, n, velocity != NULL, contacts != NULL};
    h->nframes++;
    return CORE_OK;
}

static void xdmf_item(FILE *f, const char *h5name, size_t k, const char *what, size_t n, int vec,
                      int is_int)
{
    if (vec)
        fprintf(f, "          <DataItem Dimensions=\"%zu 3\"", n);
    else
        fprintf(f, "          <DataItem Dimensions=\"%zu\"", n);
    fprintf(f,
            " NumberType=\"%s\" Precision=\"%d\" Format=\"HDF\">%s:/frames/%06zu/%s</DataItem>\n",
            is_int ? "Int" : "Float", is_int ? 4 : 8, h5name, k, what);
}

static int write_xdmf(const io_h5run *h, core_error *err)
{
    char path[1100], tmp[1200]; /* path: final_path (< 1024) without ".h5", then ".xdmf" */
    size_t len = strlen(h->final_path);
    if (len > 3 && strcmp(h->final_path + len - 3, ".h5") == 0)
        len -= 3;
    snprintf(path, sizeof path, "%.*s.xdmf", (int)len, h->final_path);
    snprintf(tmp, sizeof tmp, "%s.tmp.%ld", path, (long)getpid());
    const char *h5name = strrchr(h->final_path, '/');
    h5name = h5name ? h5name + 1 : h->final_path;
    FILE *f = fopen(tmp, "w");
    if (!f)
        return core_error_set(err, CORE_EIO, "cannot write %s: %s", tmp, strerror(errno));
    fprintf(f,
            "<?xml version=\"1.0\" ?>\n<Xdmf Version=\"3.0\">\n  <Domain>\n"
            "    <Grid Name=\"particles\" GridType=\"Collection\" CollectionType=\"Temporal\">\n");
    for (size_t k = 0; k < h->nframes; k++) {
        const h5frame *fr = &h->frames[k];
        fprintf(f, "      <Grid Name=\"frame_%06zu\" GridType=\"Uniform\">\n", k);
        fprintf(f, "        <Time Value=\"%.17g\"/>\n", fr->time);
        fprintf(f,
                "        <Topology TopologyType=\"Polyvertex\" NumberOfElements=\"%zu\" "
                "NodesPerElement=\"1\"/>\n        <Geometry GeometryType=\"XYZ\">\n",
                fr->n);
        xdmf_item(f, h5name, k, "position", fr->n, 1, 0);
        fprintf(f, "        </Geometry>\n");
        const char *names[4] = {"radius", "fraction", "velocity", "contacts"};
        int have[4] = {1, 1, fr->has_velocity, fr->has_contacts};
        for (int a = 0; a < 4; a++) {
            if (!have[a])
                continue;
            fprintf(f, "        <Attribute Name=\"%s\" AttributeType=\"%s\" Center=\"Node\">\n",
                    names[a], a == 2 ? "Vector" : "Scalar");
            xdmf_item(f, h5name, k, names[a], fr->n, a == 2, a == 1 || a == 3);
            fprintf(f, "        </Attribute>\n");
        }
        fprintf(f, "      </Grid>\n");
    }
    fprintf(f, "    </Grid>\n  </Domain>\n</Xdmf>\n");
    int bad = fclose(f) != 0;
    if (bad || rename(tmp, path) != 0) {
        unlink(tmp);
        return core_error_set(err, CORE_EIO, "cannot write %s", path);
    }
    return CORE_OK;
}

int io_h5run_commit(io_h5run *h, core_error *err)
{
    int rc = CORE_OK;
    if (H5Fflush(h->file, H5F_SCOPE_GLOBAL) < 0 || H5Fclose(h->file) < 0) {
        rc = core_error_set(err, CORE_EIO, "HDF5: cannot close %s", h->tmp_path);
        unlink(h->tmp_path);
    } else if (rename(h->tmp_path, h->final_path) != 0) {
        rc = core_error_set(err, CORE_EIO, "cannot rename %s: %s", h->tmp_path, strerror(errno));
        unlink(h->tmp_path);
    } else if (h->nframes) {
        rc = write_xdmf(h, err);
    }
    core_free(h->frames);
    core_free(h);
    return rc;
}

void io_h5run_abort(io_h5run *h)
{
    if (!h)
        return;
    H5Fclose(h->file);
    unlink(h->tmp_path);
    core_free(h->frames);
    core_free(h);
}

/* ---- checkpoints ------------------------------------------------------------------ */

int io_copy_file(const char *src, const char *dst, core_error *err)
{
    char tmp[1200];
    snprintf(tmp, sizeof tmp, "%s.tmp.%ld", dst, (long)getpid());
    FILE *in = fopen(src, "rb");
    if (!in)
        return core_error_set(err, CORE_EIO, "cannot read %s: %s", src, strerror(errno));
    FILE *out = fopen(tmp, "wb");
    if (!out) {
        int e = errno;
        (void)fclose(in); /* read only: nothing to lose */
        return core_error_set(err, CORE_EIO, "cannot write %s: %s", tmp, strerror(e));
    }
    char buf[65536];
    size_t n;
    int bad = 0;
    while ((n = fread(buf, 1, sizeof buf, in)) > 0)
        if (fwrite(buf, 1, n, out) != n) {
            bad = 1;
            break;
        }
    bad |= ferror(in) != 0;
    (void)fclose(in); /* read only: a read error was caught by ferror */
    bad |= fflush(out) != 0 || fsync(fileno(out)) != 0;
    int e = errno;
    bad |= fclose(out) != 0;
    if (bad || rename(tmp, dst) != 0) {
        if (!bad)
            e = errno;
        unlink(tmp);
        return core_error_set(err, CORE_EIO, "cannot write %s: %s", dst, strerror(e));
    }
    return CORE_OK;
}

int io_h5run_snapshot(io_h5run *h, const char *dst, core_buf *meta, core_error *err)
{
    if (H5Fflush(h->file, H5F_SCOPE_GLOBAL) < 0)
        return core_error_set(err, CORE_EIO, "HDF5: cannot flush %s", h->tmp_path);
    for (size_t k = 0; k < h->nframes; k++)
        core_buf_printf(meta, "%a %zu %d %d\n", h->frames[k].time, h->frames[k].n,
                        h->frames[k].has_velocity, h->frames[k].has_contacts);
    return io_copy_file(h->tmp_path, dst, err);
}

/* A line of the frame list of a snapshot, "TIME N VELOCITY CONTACTS" as
 * io_h5run_snapshot writes it: the characters it takes (and the white space
 * after it), 0 when p does not start with one. */
static size_t parse_frame(const char *p, h5frame *fr)
{
    const char *q = p;
    char *end;
    fr->time = strtod(q, &end);
    if (end == q)
        return 0;
    q = end;
    unsigned long long n = strtoull(q, &end, 10);
    if (end == q)
        return 0;
    q = end;
    long flag[2];
    for (int k = 0; k < 2; k++) {
        flag[k] = strtol(q, &end, 10);
        if (end == q || flag[k] < INT_MIN || flag[k] > INT_MAX)
            return 0;
        q = end;
    }
    while (isspace((unsigned char)*q))
        q++;
    fr->n = (size_t)n;
    fr->has_velocity = (int)flag[0];
    fr->has_contacts = (int)flag[1];
    return (size_t)(q - p);
}

int io_h5run_resume(const char *final_path, const char *snapshot, const char *meta, io_h5run **out,
                    core_error *err)
{
    *out = NULL;
    io_h5run *h = core_calloc(1, sizeof *h);
    if (!h)
        return core_error_set(err, CORE_ENOMEM, "out of memory");
    H5Eset_auto2(H5E_DEFAULT, NULL, NULL);
    snprintf(h->final_path, sizeof h->final_path, "%s", final_path);
    snprintf(h->tmp_path, sizeof h->tmp_path, "%s.tmp.%ld", final_path, (long)getpid());
    int rc = io_copy_file(snapshot, h->tmp_path, err);
    if (rc) {
        core_free(h);
        return rc;
    }
    for (const char *p = meta; p && *p;) {
        h5frame fr;
        size_t used = parse_frame(p, &fr);
        if (used == 0)
            break;
        if (core_grow((void **)&h->frames, &h->capframes, h->nframes + 1, sizeof *h->frames)) {
            unlink(h->tmp_path);
            core_free(h->frames);
            core_free(h);
            return core_error_set(err, CORE_ENOMEM, "out of memory");
        }
        h->frames[h->nframes++] = fr;
        p += used;
    }
    h->file = H5Fopen(h->tmp_path, H5F_ACC_RDWR, H5P_DEFAULT);
    if (h->file < 0) {
        unlink(h->tmp_path);
        core_free(h->frames);
        core_free(h);
        return core_error_set(err, CORE_EIO, "cannot open the HDF5 snapshot %s", snapshot);
    }
    *out = h;
    return CORE_OK;
}
