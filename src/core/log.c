/*
 * log.c - the logger.  Code below src/cli says anything only through here;
 * the CLI installs a sink (stderr by default) and a threshold.
 */
#include "core.h"

#include <stdio.h>

static core_log_sink g_sink;
static void *g_ctx;
static core_log_level g_level = CORE_LOG_INFO;

static void default_sink(core_log_level level, const char *msg, void *ctx)
{
    static const char *names[] = {"debug", "info", "warning", "error"};
    (void)ctx;
    fprintf(stderr, "suffsim: %s: %s\n", names[level], msg);
}

void core_log_set_sink(core_log_sink sink, void *ctx)
{
    g_sink = sink;
    g_ctx = ctx;
}

void core_log_set_level(core_log_level level)
{
    g_level = level;
}

core_log_level core_log_get_level(void)
{
    return g_level;
}

void core_log(core_log_level level, const char *fmt, ...)
{
    char msg[2048];
    va_list ap;
    if (level < g_level)
        return;
    va_start(ap, fmt);
    vsnprintf(msg, sizeof msg, fmt, ap);
    va_end(ap);
    if (g_sink)
        g_sink(level, msg, g_ctx);
    else
        default_sink(level, msg, NULL);
}
