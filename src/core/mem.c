/*
 * mem.c - checked allocation with fault injection, and the string buffer.
 */
#include "core.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* Allocations left before injected failure; negative = never fail.  Only
 * tests set it; it is not thread-safe and need not be. */
static long g_fail_after = -1;

void core_mem_fail_after(long n)
{
    g_fail_after = n;
}

static int injected_failure(void)
{
    if (g_fail_after < 0)
        return 0;
    if (g_fail_after == 0)
        return 1;
    g_fail_after--;
    return 0;
}

void *core_malloc(size_t size)
{
    if (injected_failure())
        return NULL;
    return malloc(size ? size : 1);
}

void *core_calloc(size_t count, size_t size)
{
    if (injected_failure())
        return NULL;
    if (count == 0 || size == 0)
        return calloc(1, 1);
    return calloc(count, size);
}

void *core_realloc(void *ptr, size_t size)
{
    if (injected_failure())
        return NULL;
    return realloc(ptr, size ? size : 1);
}

void core_free(void *ptr)
{
    free(ptr);
}

char *core_strndup(const char *s, size_t n)
{
    char *p = core_malloc(n + 1);
    if (!p)
        return NULL;
    memcpy(p, s, n);
    p[n] = '\0';
    return p;
}

char *core_strdup(const char *s)
{
    return core_strndup(s, strlen(s));
}

int core_grow(void **items, size_t *cap, size_t need, size_t elem)
{
    if (need <= *cap)
        return CORE_OK;
    size_t ncap = *cap ? *cap : 8;
    while (ncap < need) {
        if (ncap > SIZE_MAX / 2)
            return CORE_ENOMEM;
        ncap *= 2;
    }
    if (elem && ncap > SIZE_MAX / elem)
        return CORE_ENOMEM;
    void *p = core_realloc(*items, ncap * elem);
    if (!p)
        return CORE_ENOMEM;
    *items = p;
    *cap = ncap;
    return CORE_OK;
}

void core_buf_init(core_buf *b)
{
    memset(b, 0, sizeof *b);
}

void core_buf_free(core_buf *b)
{
    core_free(b->data);
    memset(b, 0, sizeof *b);
}

void core_buf_reset(core_buf *b)
{
    b->len = 0;
    if (b->data)
        b->data[0] = '\0';
}

int core_buf_append(core_buf *b, const char *s, size_t n)
{
    if (b->failed)
        return CORE_ENOMEM;
    if (core_grow((void **)&b->data, &b->cap, b->len + n + 1, 1)) {
        b->failed = 1;
        return CORE_ENOMEM;
    }
    memcpy(b->data + b->len, s, n);
    b->len += n;
    b->data[b->len] = '\0';
    return CORE_OK;
}

int core_buf_puts(core_buf *b, const char *s)
{
    return core_buf_append(b, s, strlen(s));
}

int core_buf_write(core_buf *b, const void *src, size_t n)
{
    return n ? core_buf_append(b, src, n) : CORE_OK;
}

int core_buf_printf(core_buf *b, const char *fmt, ...)
{
    char small[256];
    va_list ap;
    va_start(ap, fmt);
    int n = vsnprintf(small, sizeof small, fmt, ap);
    va_end(ap);
    if (n < 0)
        return CORE_EINVAL;
    if ((size_t)n < sizeof small)
        return core_buf_append(b, small, (size_t)n);
    char *big = core_malloc((size_t)n + 1);
    if (!big) {
        b->failed = 1;
        return CORE_ENOMEM;
    }
    va_start(ap, fmt);
    vsnprintf(big, (size_t)n + 1, fmt, ap);
    va_end(ap);
    int rc = core_buf_append(b, big, (size_t)n);
    core_free(big);
    return rc;
}

char *core_buf_take(core_buf *b)
{
    char *s = b->data;
    if (!s)
        s = core_strdup("");
    memset(b, 0, sizeof *b);
    return s;
}

int core_buf_puts_xml(core_buf *b, const char *s)
{
    int rc = 0;
    for (; s && *s && !rc; s++)
        switch (*s) {
        case '<':
            rc = core_buf_puts(b, "&lt;");
            break;
        case '>':
            rc = core_buf_puts(b, "&gt;");
            break;
        case '&':
            rc = core_buf_puts(b, "&amp;");
            break;
        case '"':
            rc = core_buf_puts(b, "&quot;");
            break;
        default:
            if ((unsigned char)*s >= 0x20 || *s == '\t' || *s == '\n' || *s == '\r')
                rc = core_buf_append(b, s, 1);
        }
    return rc;
}
