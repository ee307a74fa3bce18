/*
 * error.c - return-code names, the error record and the error list.
 */
#include "core.h"

#include <stdio.h>
#include <string.h>

const char *core_strerror(int code)
{
    switch (code) {
    case CORE_OK:
        return "CORE_OK";
    case CORE_ENOMEM:
        return "CORE_ENOMEM";
    case CORE_EINVAL:
        return "CORE_EINVAL";
    case CORE_EIO:
        return "CORE_EIO";
    case CORE_ERANGE:
        return "CORE_ERANGE";
    case CORE_EFAIL:
        return "CORE_EFAIL";
    case CORE_EUNDEF:
        return "CORE_EUNDEF";
    case CORE_EINTR:
        return "CORE_EINTR";
    case CORE_EEXIST:
        return "CORE_EEXIST";
    default:
        return "CORE_E(unknown)";
    }
}

void core_error_clear(core_error *err)
{
    if (err)
        memset(err, 0, sizeof *err);
}

int core_error_setv(core_error *err, int code, const char *fmt, va_list ap)
{
    if (err) {
        err->code = code;
        vsnprintf(err->msg, sizeof err->msg, fmt, ap);
    }
    return code;
}

int core_error_set(core_error *err, int code, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    core_error_setv(err, code, fmt, ap);
    va_end(ap);
    return code;
}

static void copy_field(char *dst, size_t size, const char *src)
{
    if (!src) {
        dst[0] = '\0';
        return;
    }
    size_t n = strlen(src);
    if (n >= size)
        n = size - 1;
    memcpy(dst, src, n);
    dst[n] = '\0';
}

void core_error_locate(core_error *err, const char *file, int line, int column, const char *path)
{
    if (!err)
        return;
    copy_field(err->file, sizeof err->file, file);
    err->line = line;
    err->column = column;
    copy_field(err->path, sizeof err->path, path);
}

char *core_error_format(const core_error *err, char *buf, size_t size)
{
    size_t n = 0;
    if (size == 0)
        return buf;
    buf[0] = '\0';
#define PUT(...)                                                                                   \
    do {                                                                                           \
        if (n < size) {                                                                            \
            int k_ = snprintf(buf + n, size - n, __VA_ARGS__);                                     \
            if (k_ > 0)                                                                            \
                n += (size_t)k_;                                                                   \
        }                                                                                          \
    } while (0)
    if (err->file[0]) {
        PUT("%s", err->file);
        if (err->line > 0) {
            PUT(":%d", err->line);
            if (err->column > 0)
                PUT(":%d", err->column);
        }
        PUT(": ");
    }
    if (err->path[0])
        PUT("%s: ", err->path);
    PUT("%s", err->msg[0] ? err->msg : core_strerror(err->code));
#undef PUT
    return buf;
}

void core_errlist_init(core_errlist *list)
{
    memset(list, 0, sizeof *list);
}

void core_errlist_free(core_errlist *list)
{
    core_free(list->items);
    memset(list, 0, sizeof *list);
}

int core_errlist_push(core_errlist *list, const core_error *err)
{
    size_t limit = list->limit ? list->limit : 100;
    if (list->count >= limit) {
        list->dropped++;
        return CORE_OK;
    }
    if (core_grow((void **)&list->items, &list->cap, list->count + 1, sizeof *list->items))
        return CORE_ENOMEM;
    list->items[list->count++] = *err;
    return CORE_OK;
}

void core_errlist_pushv(core_errlist *list, int code, const char *file, int line, int column,
                        const char *path, const char *fmt, va_list ap)
{
    core_error e;
    if (!list)
        return;
    core_error_clear(&e);
    core_error_setv(&e, code, fmt, ap);
    core_error_locate(&e, file, line, column, path);
    core_errlist_push(list, &e);
}
