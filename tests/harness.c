/*
 * harness.c - registry and runner for the TEST cases of one test file.
 */
#include "harness.h"

#include <stdarg.h>
#include <stdlib.h>
#include <sys/stat.h>
#include <unistd.h>

#define TH_MAX 512

static struct {
    const char *name;
    th_fn fn;
} g_tests[TH_MAX];
static int g_ntests;
static int g_failures;
static const char *g_current;
static char g_tmp[1024];

void th_register(const char *name, th_fn fn)
{
    if (g_ntests < TH_MAX) {
        g_tests[g_ntests].name = name;
        g_tests[g_ntests].fn = fn;
        g_ntests++;
    }
}

void th_fail(const char *file, int line, const char *fmt, ...)
{
    va_list ap;
    fprintf(stderr, "%s:%d: %s: FAILED: ", file, line, g_current ? g_current : "?");
    va_start(ap, fmt);
    vfprintf(stderr, fmt, ap);
    va_end(ap);
    fputc('\n', stderr);
    g_failures++;
}

const char *th_source_dir(void)
{
    const char *s = getenv("SUFFSIM_SOURCE_DIR");
#ifdef SUFFSIM_TEST_SOURCE_DIR
    if (!s)
        s = SUFFSIM_TEST_SOURCE_DIR;
#endif
    return s ? s : ".";
}

const char *th_tmp_dir(void)
{
    if (!g_tmp[0]) {
        const char *base = getenv("TMPDIR");
        snprintf(g_tmp, sizeof g_tmp, "%s/suffsim-test-XXXXXX", base ? base : "/tmp");
        if (!mkdtemp(g_tmp)) {
            perror("mkdtemp");
            exit(2);
        }
    }
    return g_tmp;
}

static int run_one(int i)
{
    int before = g_failures;
    g_current = g_tests[i].name;
    g_tests[i].fn();
    g_current = NULL;
    return g_failures == before;
}

int main(int argc, char **argv)
{
    int ran = 0, passed = 0;
    for (int i = 0; i < g_ntests; i++) {
        int selected = argc < 2;
        for (int a = 1; a < argc; a++)
            if (strcmp(argv[a], g_tests[i].name) == 0)
                selected = 1;
        if (!selected)
            continue;
        ran++;
        int ok = run_one(i);
        passed += ok;
        if (argc < 2)
            fprintf(stderr, "%s %s\n", ok ? "ok  " : "FAIL", g_tests[i].name);
    }
    if (ran == 0) {
        fprintf(stderr, "no test matched\n");
        return 2;
    }
    if (g_tmp[0] && g_failures == 0 && !getenv("SUFFSIM_KEEP_TMP")) {
        char cmd[1100];
        snprintf(cmd, sizeof cmd, "rm -rf '%s'", g_tmp);
        if (system(cmd) != 0)
            fprintf(stderr, "could not remove %s\n", g_tmp);
    }
    if (argc < 2)
        fprintf(stderr, "%d passed, %d failed\n", passed, ran - passed);
    return g_failures ? 1 : 0;
}
