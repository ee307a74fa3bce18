/*
 * result.c - a run's outcome in memory and in its result file.
 *
 * The result file <results>/<study>/<run-id>.result is what a worker hands
 * to the scheduler (and, on a cluster, what a task leaves for `collect`).
 * Text, one record per line, fields separated by tabs, \t \n \\ escaped,
 * numbers as C99 hexadecimal floats (%a) so they read back bit for bit:
 *
 *   suffsim.result/1
 *   status  done|failed|invalid|interrupted
 *   error   <text>                       (failed/invalid/interrupted only)
 *   time    <start epoch> <end epoch> <wall s> <cpu s>
 *   counts  <particles> <steps>
 *   h5      <path>                       (only when the run wrote one)
 *   metric  <name> <unit> <value> <rel_tol>
 *   cell    <table> <row> <column> <value> <text or \0 for none>
 *   end
 *
 * A file without its final `end` line is treated as absent.
 */
#include "sched_int.h"

#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

void sched_result_init(sched_result *r)
{
    memset(r, 0, sizeof *r);
    snprintf(r->status, sizeof r->status, "failed");
}

void sched_result_free(sched_result *r)
{
    for (size_t i = 0; i < r->nmetrics; i++) {
        core_free(r->metrics[i].name);
        core_free(r->metrics[i].unit);
    }
    for (size_t i = 0; i < r->ncells; i++) {
        core_free(r->cells[i].table);
        core_free(r->cells[i].column);
        core_free(r->cells[i].text);
    }
    core_free(r->metrics);
    core_free(r->cells);
    core_free(r->error);
    core_free(r->h5_path);
    sched_result_init(r);
}

int sched_result_add_metric(sched_result *r, const char *name, double value, const char *unit,
                            double rel_tol)
{
    if (!name || !*name)
        return CORE_EINVAL;
    for (size_t i = 0; i < r->nmetrics; i++)
        if (strcmp(r->metrics[i].name, name) == 0)
            return CORE_EEXIST;
    if (core_grow((void **)&r->metrics, &r->capmetrics, r->nmetrics + 1, sizeof *r->metrics))
        return CORE_ENOMEM;
    sched_metric *m = &r->metrics[r->nmetrics];
    m->name = core_strdup(name);
    m->unit = core_strdup(unit ? unit : "");
    m->value = value;
    m->rel_tol = rel_tol;
    if (!m->name || !m->unit) {
        core_free(m->name);
        core_free(m->unit);
        return CORE_ENOMEM;
    }
    r->nmetrics++;
    return CORE_OK;
}

int sched_result_add_cell(sched_result *r, const char *table, long row, const char *column,
                          double value, const char *text)
{
    if (!table || !*table || !column || !*column)
        return CORE_EINVAL;
    if (core_grow((void **)&r->cells, &r->capcells, r->ncells + 1, sizeof *r->cells))
        return CORE_ENOMEM;
    sched_cellrec *c = &r->cells[r->ncells];
    c->table = core_strdup(table);
    c->column = core_strdup(column);
    c->text = text ? core_strdup(text) : NULL;
    c->row = row;
    c->value = value;
    if (!c->table || !c->column || (text && !c->text)) {
        core_free(c->table);
        core_free(c->column);
        core_free(c->text);
        return CORE_ENOMEM;
    }
    r->ncells++;
    return CORE_OK;
}

static void put_esc(FILE *f, const char *s)
{
    for (; *s; s++) {
        if (*s == '\t')
            fputs("\\t", f);
        else if (*s == '\n')
            fputs("\\n", f);
        else if (*s == '\\')
            fputs("\\\\", f);
        else
            fputc(*s, f);
    }
}

static void write_to(const sched_result *r, FILE *f)
{
    fprintf(f, "suffsim.result/1\nstatus\t%s\n", r->status);
    if (r->error) {
        fputs("error\t", f);
        put_esc(f, r->error);
        fputc('\n', f);
    }
    fprintf(f, "time\t%a\t%a\t%a\t%a\ncounts\t%lld\t%lld\n", r->start_epoch, r->end_epoch,
            r->wall_s, r->cpu_s, r->particles, r->steps);
    if (r->h5_path) {
        fputs("h5\t", f);
        put_esc(f, r->h5_path);
        fputc('\n', f);
    }
    for (size_t i = 0; i < r->nmetrics; i++) {
        fputs("metric\t", f);
        put_esc(f, r->metrics[i].name);
        fputc('\t', f);
        put_esc(f, r->metrics[i].unit);
        fprintf(f, "\t%a\t%a\n", r->metrics[i].value, r->metrics[i].rel_tol);
    }
    for (size_t i = 0; i < r->ncells; i++) {
        const sched_cellrec *c = &r->cells[i];
        fputs("cell\t", f);
        put_esc(f, c->table);
        fprintf(f, "\t%ld\t", c->row);
        put_esc(f, c->column);
        fprintf(f, "\t%a\t", c->value);
        if (c->text)
            put_esc(f, c->text);
        else
            fputs("\\0", f);
        fputc('\n', f);
    }
    fputs("end\n", f);
}

int sched_result_write(const sched_result *r, const char *path, core_error *err)
{
    char tmp[1100];
    snprintf(tmp, sizeof tmp, "%s.tmp.%ld", path, (long)getpid());
    FILE *f = fopen(tmp, "w");
    if (!f)
        return core_error_set(err, CORE_EIO, "cannot write %s: %s", tmp, strerror(errno));
    write_to(r, f);
    int bad = fflush(f) != 0 || ferror(f);
    bad |= fclose(f) != 0;
    if (bad || rename(tmp, path) != 0) {
        unlink(tmp);
        return core_error_set(err, CORE_EIO, "cannot write %s: %s", path, strerror(errno));
    }
    return CORE_OK;
}

int sched_result_to_text(const sched_result *r, char **text, size_t *len)
{
    FILE *f = open_memstream(text, len);
    if (!f)
        return CORE_ENOMEM;
    write_to(r, f);
    int bad = ferror(f);
    if (fclose(f) != 0 || bad) {
        free(*text);
        *text = NULL;
        return CORE_ENOMEM;
    }
    return CORE_OK;
}

/* Split a line into at most max tab-separated fields, unescaping in place.
 * Returns the count; a field that is exactly "\0" becomes NULL. */
static int split(char *line, char **fields, int max)
{
    int n = 0;
    char *w = line, *start = line;
    for (char *p = line;; p++) {
        if (*p == '\t' || *p == '\0') {
            int last = (*p == '\0');
            *w = '\0';
            if (n < max)
                fields[n++] = start;
            if (last)
                break;
            start = w = p + 1;
            continue;
        }
        if (*p == '\\' && p[1]) {
            p++;
            if (*p == '0' && p - 1 == start && (p[1] == '\t' || p[1] == '\0')) {
                *w++ = '\x01'; /* marks the NULL text */
                continue;
            }
            *w++ = (char)(*p == 't' ? '\t' : *p == 'n' ? '\n' : *p);
            continue;
        }
        *w++ = *p;
    }
    for (int i = 0; i < n; i++)
        if (fields[i][0] == '\x01' && fields[i][1] == '\0')
            fields[i] = NULL;
    return n;
}

/* Parse a result's text (consumed: data is modified and freed). */
static int parse(char *data, const char *path, sched_result *r, core_error *err)
{
    int rc = CORE_EINVAL;
    int complete = 0;
    char *save = NULL;
    char *line = strtok_r(data, "\n", &save);
    if (!line || strcmp(line, "suffsim.result/1") != 0)
        goto bad;
    while ((line = strtok_r(NULL, "\n", &save))) {
        char *f[8];
        int n = split(line, f, 8);
        if (n < 1 || !f[0])
            goto bad;
        if (strcmp(f[0], "end") == 0) {
            complete = 1;
            break;
        } else if (strcmp(f[0], "status") == 0 && n == 2 && f[1]) {
            snprintf(r->status, sizeof r->status, "%s", f[1]);
        } else if (strcmp(f[0], "error") == 0 && n == 2 && f[1]) {
            core_free(r->error);
            if (!(r->error = core_strdup(f[1])))
                goto nomem;
        } else if (strcmp(f[0], "time") == 0 && n == 5) {
            r->start_epoch = strtod(f[1], NULL);
            r->end_epoch = strtod(f[2], NULL);
            r->wall_s = strtod(f[3], NULL);
            r->cpu_s = strtod(f[4], NULL);
        } else if (strcmp(f[0], "counts") == 0 && n == 3) {
            r->particles = strtoll(f[1], NULL, 10);
            r->steps = strtoll(f[2], NULL, 10);
        } else if (strcmp(f[0], "h5") == 0 && n == 2 && f[1]) {
            core_free(r->h5_path);
            if (!(r->h5_path = core_strdup(f[1])))
                goto nomem;
        } else if (strcmp(f[0], "metric") == 0 && n == 5 && f[1] && f[2]) {
            int m = sched_result_add_metric(r, f[1], strtod(f[3], NULL), f[2], strtod(f[4], NULL));
            if (m == CORE_ENOMEM)
                goto nomem;
            if (m)
                goto bad;
        } else if (strcmp(f[0], "cell") == 0 && n == 6 && f[1] && f[3]) {
            if (sched_result_add_cell(r, f[1], strtol(f[2], NULL, 10), f[3], strtod(f[4], NULL),
                                      f[5]))
                goto nomem;
        } else {
            goto bad;
        }
    }
    if (!complete)
        goto bad;
    core_free(data);
    return CORE_OK;
nomem:
    rc = CORE_ENOMEM;
bad:
    core_free(data);
    sched_result_free(r);
    return core_error_set(err, rc, "%s: %s", path,
                          rc == CORE_ENOMEM ? "out of memory" : "not a complete result file");
}

int sched_result_read(const char *path, sched_result *r, core_error *err)
{
    char *data = NULL;
    size_t len = 0;
    sched_result_init(r);
    int rc = io_read_file(path, (size_t)256 * 1024 * 1024, &data, &len, err);
    if (rc)
        return rc;
    return parse(data, path, r, err);
}

int sched_result_from_text(const char *text, size_t len, const char *name, sched_result *r,
                           core_error *err)
{
    sched_result_init(r);
    char *data = core_malloc(len + 1);
    if (!data)
        return core_error_set(err, CORE_ENOMEM, "out of memory");
    memcpy(data, text, len);
    data[len] = '\0';
    return parse(data, name, r, err);
}

int sched_mkdirs(const char *path, int is_file, core_error *err)
{
    return core_mkdirs(path, is_file, err);
}
