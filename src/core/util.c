/*
 * util.c - small helpers shared by every module.
 */
#include "core.h"

#include <errno.h>
#include <stdio.h>
#include <string.h>
#include <sys/stat.h>

int core_edit_distance(const char *a, const char *b)
{
    size_t la = strlen(a), lb = strlen(b);
    int row[65];
    if (la > 64 || lb > 64)
        return 1000;
    for (size_t j = 0; j <= lb; j++)
        row[j] = (int)j;
    for (size_t i = 1; i <= la; i++) {
        int diag = row[0];
        row[0] = (int)i;
        for (size_t j = 1; j <= lb; j++) {
            int up = row[j];
            int cost = a[i - 1] == b[j - 1] ? 0 : 1;
            int best = diag + cost;
            if (up + 1 < best)
                best = up + 1;
            if (row[j - 1] + 1 < best)
                best = row[j - 1] + 1;
            row[j] = best;
            diag = up;
        }
    }
    return row[lb];
}

int core_mkdirs(const char *path, int is_file, core_error *err)
{
    char buf[2048];
    snprintf(buf, sizeof buf, "%s", path);
    if (is_file) {
        char *slash = strrchr(buf, '/');
        if (!slash)
            return CORE_OK;
        *slash = '\0';
    }
    for (char *p = buf + 1;; p++) {
        if (*p == '/' || *p == '\0') {
            char c = *p;
            *p = '\0';
            if (mkdir(buf, 0777) != 0 && errno != EEXIST)
                return core_error_set(err, CORE_EIO, "cannot create directory %s: %s", buf,
                                      strerror(errno));
            if (!c)
                break;
            *p = c;
        }
    }
    return CORE_OK;
}
