/*
 * archive.c - study archives: gzip-compressed POSIX ustar files, written and
 * read with libarchive (fuzzed by its maintainers; suffsim keeps only the
 * policy of what it accepts).
 *
 * The writer emits regular files only, with mode 0644, owner 0 and mtime 0
 * and no time in the gzip header, so equal inputs give equal archives.  The
 * reader is the security boundary of `suffsim replay`: it accepts regular
 * files and directories of plain tar headers only (hard and symbolic links,
 * devices, FIFOs, sparse files and pax extended headers are refused), and
 * refuses any name that is absolute, contains a `..` component, or would
 * pass through an existing symbolic link; files are opened with O_EXCL and
 * O_NOFOLLOW, so nothing is ever written outside the target directory
 * (libarchive reads; suffsim writes the files, so the policy is in one place).
 */
#include "io_archive.h"

#include <archive.h>
#include <archive_entry.h>
#include <errno.h>
#include <fcntl.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#define TAR_MAX_MEMBER (64ll << 30)

struct io_tar {
    struct archive *a;
    char path[1024];
    char tmp[1100];
};

static int write_failed(io_tar *t, core_error *err)
{
    return core_error_set(err, CORE_EIO, "writing %s failed: %s", t->path,
                          archive_error_string(t->a) ? archive_error_string(t->a) : "unknown");
}

int io_tar_create(const char *path, io_tar **out, core_error *err)
{
    *out = NULL;
    io_tar *t = core_calloc(1, sizeof *t);
    if (!t)
        return core_error_set(err, CORE_ENOMEM, "out of memory");
    snprintf(t->path, sizeof t->path, "%s", path);
    snprintf(t->tmp, sizeof t->tmp, "%s.tmp.%ld", path, (long)getpid());
    t->a = archive_write_new();
    if (!t->a || archive_write_add_filter_gzip(t->a) != ARCHIVE_OK ||
        archive_write_set_filter_option(t->a, "gzip", "compression-level", "6") != ARCHIVE_OK ||
        archive_write_set_filter_option(t->a, "gzip", "timestamp", NULL) != ARCHIVE_OK ||
        archive_write_set_format_ustar(t->a) != ARCHIVE_OK) {
        if (t->a)
            archive_write_free(t->a);
        core_free(t);
        return core_error_set(err, CORE_EIO, "cannot set up the archive writer for %s", path);
    }
    if (archive_write_open_filename(t->a, t->tmp) != ARCHIVE_OK) {
        core_error_set(err, CORE_EIO, "cannot create %s: %s", path, archive_error_string(t->a));
        archive_write_free(t->a);
        unlink(t->tmp);
        core_free(t);
        return err ? err->code : CORE_EIO;
    }
    *out = t;
    return CORE_OK;
}

/* The header of a regular file: mode 0644, owner 0, mtime 0. */
static int header(io_tar *t, const char *name, long long size, core_error *err)
{
    struct archive_entry *e = archive_entry_new();
    if (!e)
        return core_error_set(err, CORE_ENOMEM, "out of memory");
    archive_entry_set_pathname(e, name);
    archive_entry_set_filetype(e, AE_IFREG);
    archive_entry_set_perm(e, 0644);
    archive_entry_set_size(e, size);
    archive_entry_set_mtime(e, 0, 0);
    archive_entry_set_uid(e, 0);
    archive_entry_set_gid(e, 0);
    int r = archive_write_header(t->a, e);
    archive_entry_free(e);
    if (r == ARCHIVE_OK)
        return CORE_OK;
    if (strlen(name) > 100)
        return core_error_set(err, CORE_EINVAL, "archive member name too long: %s", name);
    return write_failed(t, err);
}

static int put(io_tar *t, const void *data, size_t len, core_error *err)
{
    if (len && archive_write_data(t->a, data, len) != (la_ssize_t)len)
        return write_failed(t, err);
    return CORE_OK;
}

int io_tar_add_data(io_tar *t, const char *name, const void *data, size_t len, core_error *err)
{
    int rc = header(t, name, (long long)len, err);
    return rc ? rc : put(t, data, len, err);
}

int io_tar_add_file(io_tar *t, const char *name, const char *src_path, core_error *err)
{
    FILE *f = fopen(src_path, "rb");
    if (!f)
        return core_error_set(err, CORE_EIO, "cannot read %s: %s", src_path, strerror(errno));
    struct stat sb;
    if (fstat(fileno(f), &sb) != 0 || !S_ISREG(sb.st_mode)) {
        (void)fclose(f); /* read only: nothing to lose */
        return core_error_set(err, CORE_EINVAL, "%s is not a regular file", src_path);
    }
    int rc = header(t, name, (long long)sb.st_size, err);
    unsigned long long left = (unsigned long long)sb.st_size;
    char buf[65536];
    while (!rc && left > 0) {
        size_t n = fread(buf, 1, left < sizeof buf ? (size_t)left : sizeof buf, f);
        if (n == 0) {
            rc = core_error_set(err, CORE_EIO, "%s changed while it was archived", src_path);
            break;
        }
        rc = put(t, buf, n, err);
        left -= n;
    }
    (void)fclose(f); /* read only: a short read was caught above */
    return rc;
}

int io_tar_close(io_tar *t, core_error *err)
{
    int rc = CORE_OK;
    if (archive_write_close(t->a) != ARCHIVE_OK)
        rc = write_failed(t, err);
    archive_write_free(t->a);
    if (!rc && rename(t->tmp, t->path) != 0)
        rc = core_error_set(err, CORE_EIO, "cannot rename to %s: %s", t->path, strerror(errno));
    if (rc)
        unlink(t->tmp);
    core_free(t);
    return rc;
}

/* ---- reading ---------------------------------------------------------------- */

/* A member name is acceptable when relative, without `..`, and not empty. */
static int name_ok(const char *name)
{
    if (!name[0] || name[0] == '/')
        return 0;
    const char *p = name;
    while (*p) {
        const char *e = strchr(p, '/');
        size_t len = e ? (size_t)(e - p) : strlen(p);
        if (len == 2 && p[0] == '.' && p[1] == '.')
            return 0;
        p += len;
        if (*p == '/')
            p++;
    }
    return 1;
}

/* Create the directories of rel below dir (all of rel when is_dir), never
 * following a symbolic link. */
static int make_parents(const char *dir, const char *rel, int is_dir, core_error *err)
{
    char path[4096];
    int n = snprintf(path, sizeof path, "%s/%s", dir, rel);
    if (n < 0 || (size_t)n >= sizeof path)
        return core_error_set(err, CORE_EINVAL, "archive member name too long: %s", rel);
    size_t base = strlen(dir) + 1;
    for (size_t i = base;; i++) {
        char c = path[i];
        if (c != '/' && c != '\0')
            continue;
        if (c == '\0' && !is_dir)
            break;
        path[i] = '\0';
        struct stat sb;
        if (lstat(path, &sb) == 0) {
            if (!S_ISDIR(sb.st_mode)) {
                return core_error_set(err, CORE_EINVAL,
                                      "archive member %s: %s exists and is not a directory "
                                      "(refused: extraction never follows links)",
                                      rel, path);
            }
        } else if (mkdir(path, 0755) != 0) {
            return core_error_set(err, CORE_EIO, "cannot create %s: %s", path, strerror(errno));
        }
        if (c == '\0')
            break;
        path[i] = '/';
    }
    return CORE_OK;
}

/* Why the member just read may not be extracted, or NULL: only regular files
 * and directories of plain tar headers. */
static const char *refusal(struct archive *a, struct archive_entry *e)
{
    int fmt = archive_format(a);
    if (fmt == ARCHIVE_FORMAT_TAR_PAX_INTERCHANGE || fmt == ARCHIVE_FORMAT_TAR_PAX_RESTRICTED)
        return "a pax extended header (only plain ustar headers are extracted)";
    if ((fmt & ARCHIVE_FORMAT_BASE_MASK) != ARCHIVE_FORMAT_TAR)
        return "not a tar member";
    if (archive_entry_hardlink(e))
        return "a hard link (links are not extracted)";
    if (archive_entry_sparse_count(e) > 0)
        return "a sparse file";
    switch (archive_entry_filetype(e)) {
    case AE_IFREG:
    case AE_IFDIR:
        return NULL;
    case AE_IFLNK:
        return "a symbolic link (links are not extracted)";
    default:
        return "not a regular file or directory (only those are extracted)";
    }
}

/* Copy the member's data into a new file at out (never an existing one,
 * never through a link). */
static int extract_file(struct archive *a, const char *path, const char *name, const char *out,
                        long long size, core_error *err)
{
    int fd = open(out, O_WRONLY | O_CREAT | O_EXCL | O_NOFOLLOW | O_CLOEXEC, 0644);
    if (fd < 0)
        return core_error_set(err, errno == EEXIST ? CORE_EEXIST : CORE_EIO, "cannot create %s: %s",
                              out, strerror(errno));
    int rc = CORE_OK;
    char buf[65536];
    long long got = 0;
    for (;;) {
        la_ssize_t n = archive_read_data(a, buf, sizeof buf);
        if (n == 0)
            break;
        if (n < 0) {
            rc = core_error_set(err, CORE_EINVAL, "%s: truncated or damaged in member %s: %s", path,
                                name, archive_error_string(a));
            break;
        }
        if (write(fd, buf, (size_t)n) != (ssize_t)n) {
            rc = core_error_set(err, CORE_EIO, "writing %s: %s", out, strerror(errno));
            break;
        }
        got += n;
    }
    if (!rc && got != size)
        rc = core_error_set(err, CORE_EINVAL, "%s: truncated in member %s", path, name);
    if (close(fd) != 0 && !rc)
        rc = core_error_set(err, CORE_EIO, "writing %s: %s", out, strerror(errno));
    return rc;
}

int io_tar_extract(const char *path, const char *dir, int (*fn)(void *ctx, const char *name),
                   void *ctx, core_error *err)
{
    int rc = CORE_OK;
    if (mkdir(dir, 0755) != 0 && errno != EEXIST)
        return core_error_set(err, CORE_EIO, "cannot create %s: %s", dir, strerror(errno));
    int fd = open(path, O_RDONLY | O_CLOEXEC);
    if (fd < 0)
        return core_error_set(err, CORE_EIO, "cannot open %s: %s", path, strerror(errno));
    struct archive *a = archive_read_new();
    if (!a) {
        close(fd);
        return core_error_set(err, CORE_ENOMEM, "out of memory");
    }
    archive_read_support_filter_gzip(a);
    archive_read_support_format_tar(a);
    if (archive_read_open_fd(a, fd, 65536) != ARCHIVE_OK) {
        rc = core_error_set(err, CORE_EINVAL,
                            "%s: truncated, damaged or not a gzip-compressed tar file: %s", path,
                            archive_error_string(a));
        close(fd);
        archive_read_free(a);
        return rc;
    }
    for (;;) {
        struct archive_entry *e;
        int r = archive_read_next_header(a, &e);
        if (r == ARCHIVE_EOF)
            break;
        if (r != ARCHIVE_OK) {
            rc = core_error_set(err, CORE_EINVAL,
                                "%s: truncated, damaged or not a gzip-compressed tar file: %s",
                                path, archive_error_string(a));
            break;
        }
        const char *pn = archive_entry_pathname(e);
        char name[4096];
        int nn = snprintf(name, sizeof name, "%s", pn ? pn : "");
        if (nn < 0 || (size_t)nn >= sizeof name) {
            rc = core_error_set(err, CORE_EINVAL, "%s: a member name too long", path);
            break;
        }
        size_t nl = strlen(name);
        while (nl > 1 && name[nl - 1] == '/')
            name[--nl] = '\0';
        if (!name_ok(name)) {
            rc = core_error_set(err, CORE_EINVAL,
                                "%s: member '%s' refused: absolute names and '..' are not "
                                "extracted",
                                path, name);
            break;
        }
        const char *why = refusal(a, e);
        if (why) {
            rc = core_error_set(err, CORE_EINVAL, "%s: member '%s' refused: %s", path, name, why);
            break;
        }
        long long size = archive_entry_size(e);
        if (size < 0 || size > TAR_MAX_MEMBER) {
            rc = core_error_set(err, CORE_EINVAL, "%s: member '%s' refused: size %lld", path, name,
                                size);
            break;
        }
        if (archive_entry_filetype(e) == AE_IFDIR) {
            if ((rc = make_parents(dir, name, 1, err)))
                break;
            if (size) {
                rc = core_error_set(err, CORE_EINVAL, "%s: directory %s with data", path, name);
                break;
            }
            continue;
        }
        if ((rc = make_parents(dir, name, 0, err)))
            break;
        char out[8200];
        snprintf(out, sizeof out, "%s/%s", dir, name);
        if ((rc = extract_file(a, path, name, out, size, err)))
            break;
        if (fn && (rc = fn(ctx, name)))
            break;
    }
    archive_read_free(a);
    close(fd);
    return rc;
}
