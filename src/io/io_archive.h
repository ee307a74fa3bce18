/*
 * io_archive.h - study archives: gzip-compressed ustar files, written and read
 * with libarchive (archive.c).
 */
#ifndef SUFFSIM_IO_ARCHIVE_H
#define SUFFSIM_IO_ARCHIVE_H

#include "core.h"

#include <stddef.h>

/* Study archives (archive.c): a gzip-compressed POSIX ustar file.  The
 * writer adds regular files under their archive names; the reader extracts
 * into a directory and refuses absolute names, `..` components, links and
 * anything but regular files and directories, and never writes outside dir. */
typedef struct io_tar io_tar;
int io_tar_create(const char *path, io_tar **out, core_error *err);
int io_tar_add_file(io_tar *t, const char *name, const char *src_path, core_error *err);
int io_tar_add_data(io_tar *t, const char *name, const void *data, size_t len, core_error *err);
int io_tar_close(io_tar *t, core_error *err); /* finishes the archive; frees t */
/* Extract every member into dir (created when absent); the names extracted
 * are passed to fn when non-NULL. */
int io_tar_extract(const char *path, const char *dir, int (*fn)(void *ctx, const char *name),
                   void *ctx, core_error *err);

#endif /* SUFFSIM_IO_ARCHIVE_H */
