/*
 * fuzz_archive.c - libFuzzer target for the study-archive extractor
 * (src/io/archive.c, io_tar_extract: the security boundary of `suffsim
 * replay`).  Each input is extracted into a fresh directory inside a fresh
 * parent; afterwards the parent must hold nothing but that directory and
 * the tree nothing but regular files and directories (no link, nothing
 * outside).  Both are then removed.  zlib reads an input that is not gzip
 * as it is, so the corpus holds plain tar files as well as .tar.gz ones.
 */
#include "fuzz_common.h"

#include "io.h"

#include <dirent.h>
#include <ftw.h>
#include <string.h>
#include <sys/stat.h>

static int g_bad;

static int inspect(const char *path, const struct stat *sb, int type, struct FTW *ftw)
{
    (void)path;
    (void)ftw;
    if (type == FTW_SL || type == FTW_SLN || !(S_ISREG(sb->st_mode) || S_ISDIR(sb->st_mode)))
        g_bad = 1; /* a link or something else was made */
    return 0;
}

static int rm(const char *path, const struct stat *sb, int type, struct FTW *ftw)
{
    (void)sb;
    (void)type;
    (void)ftw;
    return remove(path);
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    char path[64];
    int fd = fuzz_memfile(data, size, path, sizeof path);
    /* TMPDIR=/dev/shm keeps the disk out of it (several times faster). */
    char parent[512];
    const char *tmp = getenv("TMPDIR");
    snprintf(parent, sizeof parent, "%s/suffsim-fuzz-tar-XXXXXX", tmp && *tmp ? tmp : "/tmp");
    if (!mkdtemp(parent))
        abort();
    char dir[600];
    snprintf(dir, sizeof dir, "%s/x", parent);
    core_error e;
    core_error_clear(&e);
    if (io_tar_extract(path, dir, NULL, NULL, &e) != CORE_OK && !e.msg[0])
        abort(); /* every failure says why */
    /* Nothing beside the target directory, no link inside it. */
    DIR *d = opendir(parent);
    struct dirent *de;
    int others = 0;
    while (d && (de = readdir(d)))
        if (strcmp(de->d_name, ".") && strcmp(de->d_name, "..") && strcmp(de->d_name, "x"))
            others++;
    if (d)
        closedir(d);
    g_bad = 0;
    nftw(dir, inspect, 16, FTW_PHYS);
    if (others || g_bad)
        abort();
    nftw(parent, rm, 16, FTW_DEPTH | FTW_PHYS);
    close(fd);
    return 0;
}
