/*
 * archive.c - gzip-compressed POSIX ustar archives, written and read here
 * (zlib's gz* stream functions do the compression; the tar format is ours).
 *
 * The writer emits regular files only, with mode 0644, owner 0 and mtime 0,
 * so equal inputs give equal archives.  The reader is the security boundary
 * of `suffsim replay`: it accepts regular files and directories only
 * (links, devices, FIFOs, pax and GNU extension headers are refused), and
 * refuses any name that is absolute, contains a `..` component, or would
 * pass through an existing symbolic link; files are opened with O_EXCL and
 * O_NOFOLLOW, so nothing is ever written outside the target directory.
 */
#include "io.h"

#include <errno.h>
#include <fcntl.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>
#include <zlib.h>

#define TAR_BLOCK 512
#define TAR_MAX_MEMBER (64ull << 30)

struct io_tar {
    gzFile gz;
    char path[1024];
    char tmp[1100];
};

int io_tar_create(const char *path, io_tar **out, core_error *err)
{
    *out = NULL;
    io_tar *t = core_calloc(1, sizeof *t);
    if (!t)
        return core_error_set(err, CORE_ENOMEM, "out of memory");
    snprintf(t->path, sizeof t->path, "%s", path);
    snprintf(t->tmp, sizeof t->tmp, "%s.tmp.%ld", path, (long)getpid());
    if (!(t->gz = gzopen(t->tmp, "wb6"))) {
        core_free(t);
        return core_error_set(err, CORE_EIO, "cannot create %s: %s", path, strerror(errno));
    }
    *out = t;
    return CORE_OK;
}

static void octal(char *field, size_t width, unsigned long long v)
{
    /* width - 1 digits and a NUL */
    snprintf(field, width, "%0*llo", (int)(width - 1), v);
}

static int header(io_tar *t, const char *name, unsigned long long size, core_error *err)
{
    unsigned char h[TAR_BLOCK];
    memset(h, 0, sizeof h);
    size_t len = strlen(name);
    if (len <= 100) {
        /* NOLINTNEXTLINE(bugprone-not-null-terminated-result): a 100-byte field, NUL if shorter */
        memcpy(h, name, len);
    } else {
        /* ustar: prefix (155) "/" name (100), split at a slash */
        const char *split = NULL;
        for (const char *p = name; *p; p++)
            if (*p == '/' && (size_t)(p - name) <= 155 && len - (size_t)(p - name) - 1 <= 100)
                split = p;
        if (!split || split == name)
            return core_error_set(err, CORE_EINVAL, "archive member name too long: %s", name);
        memcpy(h, split + 1, len - (size_t)(split - name) - 1);
        memcpy(h + 345, name, (size_t)(split - name));
    }
    octal((char *)h + 100, 8, 0644);
    octal((char *)h + 108, 8, 0);
    octal((char *)h + 116, 8, 0);
    octal((char *)h + 124, 12, size);
    octal((char *)h + 136, 12, 0);
    h[156] = '0';
    memcpy(h + 257, "ustar", 6);
    /* NOLINTNEXTLINE(bugprone-not-null-terminated-result): ustar's version: "00", no NUL */
    memcpy(h + 263, "00", 2);
    memset(h + 148, ' ', 8);
    unsigned sum = 0;
    for (size_t i = 0; i < TAR_BLOCK; i++)
        sum += h[i];
    snprintf((char *)h + 148, 8, "%06o", sum);
    if (gzwrite(t->gz, h, TAR_BLOCK) != TAR_BLOCK)
        return core_error_set(err, CORE_EIO, "writing %s failed", t->path);
    return CORE_OK;
}

static int pad(io_tar *t, unsigned long long size, core_error *err)
{
    static const unsigned char zero[TAR_BLOCK];
    unsigned rest = (unsigned)(size % TAR_BLOCK);
    if (rest && gzwrite(t->gz, zero, TAR_BLOCK - rest) != (int)(TAR_BLOCK - rest))
        return core_error_set(err, CORE_EIO, "writing %s failed", t->path);
    return CORE_OK;
}

int io_tar_add_data(io_tar *t, const char *name, const void *data, size_t len, core_error *err)
{
    int rc = header(t, name, len, err);
    if (rc)
        return rc;
    if (len && gzwrite(t->gz, data, (unsigned)len) != (int)len)
        return core_error_set(err, CORE_EIO, "writing %s failed", t->path);
    return pad(t, len, err);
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
    int rc = header(t, name, (unsigned long long)sb.st_size, err);
    unsigned long long left = (unsigned long long)sb.st_size;
    char buf[65536];
    while (!rc && left > 0) {
        size_t n = fread(buf, 1, left < sizeof buf ? (size_t)left : sizeof buf, f);
        if (n == 0) {
            rc = core_error_set(err, CORE_EIO, "%s changed while it was archived", src_path);
            break;
        }
        if (gzwrite(t->gz, buf, (unsigned)n) != (int)n)
            rc = core_error_set(err, CORE_EIO, "writing %s failed", t->path);
        left -= n;
    }
    (void)fclose(f); /* read only: a short read was caught above */
    return rc ? rc : pad(t, (unsigned long long)sb.st_size, err);
}

int io_tar_close(io_tar *t, core_error *err)
{
    static const unsigned char zero[2 * TAR_BLOCK];
    int rc = CORE_OK;
    if (gzwrite(t->gz, zero, sizeof zero) != (int)sizeof zero)
        rc = core_error_set(err, CORE_EIO, "writing %s failed", t->path);
    if (gzclose(t->gz) != Z_OK && !rc)
        rc = core_error_set(err, CORE_EIO, "writing %s failed", t->path);
    if (!rc && rename(t->tmp, t->path) != 0)
        rc = core_error_set(err, CORE_EIO, "cannot rename to %s: %s", t->path, strerror(errno));
    if (rc)
        unlink(t->tmp);
    core_free(t);
    return rc;
}

/* ---- reading ---------------------------------------------------------------- */

static unsigned long long parse_octal(const unsigned char *p, size_t n, int *bad)
{
    unsigned long long v = 0;
    size_t i = 0;
    while (i < n && p[i] == ' ')
        i++;
    for (; i < n && p[i] >= '0' && p[i] <= '7'; i++)
        v = v * 8 + (unsigned)(p[i] - '0');
    for (; i < n; i++)
        if (p[i] != ' ' && p[i] != '\0')
            *bad = 1;
    return v;
}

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

int io_tar_extract(const char *path, const char *dir, int (*fn)(void *ctx, const char *name),
                   void *ctx, core_error *err)
{
    int rc = CORE_OK;
    if (mkdir(dir, 0755) != 0 && errno != EEXIST)
        return core_error_set(err, CORE_EIO, "cannot create %s: %s", dir, strerror(errno));
    gzFile gz = gzopen(path, "rb");
    if (!gz)
        return core_error_set(err, CORE_EIO, "cannot open %s: %s", path, strerror(errno));
    unsigned char h[TAR_BLOCK];
    char buf[65536];
    int ended = 0;
    for (;;) {
        int got = gzread(gz, h, TAR_BLOCK);
        if (got == 0)
            break;
        if (got != TAR_BLOCK) {
            rc = core_error_set(err, CORE_EINVAL, "%s: truncated or not a gzip-compressed tar file",
                                path);
            break;
        }
        int zero = 1;
        for (int i = 0; i < TAR_BLOCK && zero; i++)
            zero = h[i] == 0;
        if (zero) {
            ended = 1;
            break;
        }
        int bad = 0;
        unsigned long long sum = parse_octal(h + 148, 8, &bad);
        unsigned long long mine = 0;
        for (int i = 0; i < TAR_BLOCK; i++)
            mine += (i >= 148 && i < 156) ? ' ' : h[i];
        unsigned long long size = parse_octal(h + 124, 12, &bad);
        if (bad || sum != mine || size > TAR_MAX_MEMBER) {
            rc = core_error_set(err, CORE_EINVAL, "%s: a damaged tar header", path);
            break;
        }
        char name[260];
        char nm[101], pfx[156];
        memcpy(nm, h, 100);
        nm[100] = '\0';
        memcpy(pfx, h + 345, 155);
        pfx[155] = '\0';
        if (memcmp(h + 257, "ustar", 5) == 0 && pfx[0])
            snprintf(name, sizeof name, "%s/%s", pfx, nm);
        else
            snprintf(name, sizeof name, "%s", nm);
        char type = (char)h[156];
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
        if (type == '5') {
            if ((rc = make_parents(dir, name, 1, err)))
                break;
            if (size) {
                rc = core_error_set(err, CORE_EINVAL, "%s: directory %s with data", path, name);
                break;
            }
            continue;
        }
        if (type != '0' && type != '\0') {
            rc = core_error_set(err, CORE_EINVAL,
                                "%s: member '%s' refused: type '%c' (only regular files and "
                                "directories are extracted; links are not)",
                                path, name, type >= 32 && type < 127 ? type : '?');
            break;
        }
        if ((rc = make_parents(dir, name, 0, err)))
            break;
        char out[4096];
        snprintf(out, sizeof out, "%s/%s", dir, name);
        int fd = open(out, O_WRONLY | O_CREAT | O_EXCL | O_NOFOLLOW | O_CLOEXEC, 0644);
        if (fd < 0) {
            rc = core_error_set(err, errno == EEXIST ? CORE_EEXIST : CORE_EIO,
                                "cannot create %s: %s", out, strerror(errno));
            break;
        }
        unsigned long long left = size + (TAR_BLOCK - size % TAR_BLOCK) % TAR_BLOCK;
        unsigned long long data = size;
        while (!rc && left > 0) {
            unsigned want = left < sizeof buf ? (unsigned)left : (unsigned)sizeof buf;
            int n = gzread(gz, buf, want);
            if (n <= 0) {
                rc = core_error_set(err, CORE_EINVAL, "%s: truncated in member %s", path, name);
                break;
            }
            size_t w = data < (unsigned long long)n ? (size_t)data : (size_t)n;
            if (w && write(fd, buf, w) != (ssize_t)w)
                rc = core_error_set(err, CORE_EIO, "writing %s: %s", out, strerror(errno));
            data -= w;
            left -= (unsigned long long)n;
        }
        if (close(fd) != 0 && !rc)
            rc = core_error_set(err, CORE_EIO, "writing %s: %s", out, strerror(errno));
        if (rc)
            break;
        if (fn && (rc = fn(ctx, name)))
            break;
    }
    if (!rc && !ended)
        rc = core_error_set(err, CORE_EINVAL, "%s: the archive ends without its end marker", path);
    gzclose(gz);
    return rc;
}
