/*
 * cmd_query.c - `suffsim query [--db PATH] [--csv|--json] "SQL"`: one
 * reading SQL statement against the results database, opened read-only
 * (SQLITE_OPEN_READONLY, and a statement that would write is refused before
 * it runs).  Tables and views: docs/database.md.
 */
#include "cli.h"
#include "io.h"

#include <stdlib.h>
#include <string.h>

static void help(FILE *out)
{
    fprintf(out,
            "usage: suffsim query [--db PATH] [--csv|--json] \"SQL\"\n\n"
            "Run one SQL statement that only reads (SELECT, WITH, read-only PRAGMA) against\n"
            "the results database and print its rows: tab-separated with a header line\n"
            "(default), CSV (RFC 4180), or a JSON array of objects (column name -> value;\n"
            "integers and reals as numbers, reals in shortest round-trip form, NULL as null).\n"
            "The database is opened read-only; a statement that would write is refused.\n"
            "Tables and views: docs/database.md.\n\n"
            "  --db PATH   results database (default results/suffsim.db)\n");
}

enum { FMT_TEXT, FMT_CSV, FMT_JSON };

typedef struct qctx {
    int fmt;
    long rows;
    core_buf out;
} qctx;

/* A value as text; reals in shortest round-trip form. */
static const char *value_text(const io_value *v, char *buf, size_t n)
{
    if (v->type == IO_VAL_NULL)
        return "";
    if (v->type == IO_VAL_REAL) {
        for (int prec = 15; prec <= 17; prec++) {
            snprintf(buf, n, "%.*g", prec, v->d);
            if (strtod(buf, NULL) == v->d)
                break;
        }
        return buf;
    }
    return v->s ? v->s : "";
}

static void csv_field(core_buf *b, const char *s)
{
    if (!strpbrk(s, ",\"\n\r")) {
        core_buf_puts(b, s);
        return;
    }
    core_buf_puts(b, "\"");
    for (; *s; s++) {
        if (*s == '"')
            core_buf_puts(b, "\"");
        core_buf_append(b, s, 1);
    }
    core_buf_puts(b, "\"");
}

static int on_row(void *vctx, int ncol, const char *const *names, const io_value *vals)
{
    qctx *q = vctx;
    char buf[64];
    if (q->fmt != FMT_JSON && q->rows == 0) {
        for (int i = 0; i < ncol; i++) {
            core_buf_puts(&q->out, i ? (q->fmt == FMT_CSV ? "," : "\t") : "");
            if (q->fmt == FMT_CSV)
                csv_field(&q->out, names[i]);
            else
                core_buf_puts(&q->out, names[i]);
        }
        core_buf_puts(&q->out, "\n");
    }
    if (q->fmt == FMT_JSON) {
        io_json j;
        io_json_init(&j, &q->out, 0);
        core_buf_puts(&q->out, q->rows ? ",\n  " : "\n  ");
        io_json_begin_object(&j);
        for (int i = 0; i < ncol; i++) {
            io_json_key(&j, names[i]);
            switch (vals[i].type) {
            case IO_VAL_NULL:
                io_json_null(&j);
                break;
            case IO_VAL_INT:
                io_json_int(&j, vals[i].i);
                break;
            case IO_VAL_REAL:
                io_json_number(&j, vals[i].d);
                break;
            case IO_VAL_TEXT:
                io_json_string(&j, vals[i].s);
                break;
            }
        }
        io_json_end_object(&j);
    } else {
        for (int i = 0; i < ncol; i++) {
            core_buf_puts(&q->out, i ? (q->fmt == FMT_CSV ? "," : "\t") : "");
            const char *t = value_text(&vals[i], buf, sizeof buf);
            if (q->fmt == FMT_CSV)
                csv_field(&q->out, t);
            else
                core_buf_puts(&q->out, t);
        }
        core_buf_puts(&q->out, "\n");
    }
    q->rows++;
    if (q->out.len > 1 << 16) {
        fputs(q->out.data, stdout);
        core_buf_reset(&q->out);
    }
    return q->out.failed ? CORE_ENOMEM : 0;
}

static int run(int argc, char **argv)
{
    const char *db = "results/suffsim.db", *sql = NULL;
    qctx q = {FMT_TEXT, 0, {0}};
    for (int i = 1; i < argc; i++) {
        if (strcmp(argv[i], "--csv") == 0)
            q.fmt = FMT_CSV;
        else if (strcmp(argv[i], "--json") == 0)
            q.fmt = FMT_JSON;
        else if (strcmp(argv[i], "--db") == 0 && i + 1 < argc)
            db = argv[++i];
        else if (argv[i][0] == '-' && argv[i][1])
            return cli_usage_error("query", "unknown option '%s' (or its value is missing)",
                                   argv[i]);
        else if (sql)
            return cli_usage_error("query", "one SQL statement, as one argument (quote it)");
        else
            sql = argv[i];
    }
    if (!sql)
        return cli_usage_error("query", "no SQL given");
    io_store *st = cli_store_open_ro(db);
    if (!st)
        return CLI_EXIT_USAGE;
    core_error err;
    core_error_clear(&err);
    core_buf_init(&q.out);
    if (q.fmt == FMT_JSON)
        core_buf_puts(&q.out, "[");
    int rc = io_store_query(st, sql, 0, NULL, on_row, &q, &err);
    io_store_close(st);
    if (rc) {
        core_buf_free(&q.out);
        cli_print_error(&err);
        return rc == CORE_EINVAL ? CLI_EXIT_USAGE : CLI_EXIT_FAIL;
    }
    if (q.fmt == FMT_JSON)
        core_buf_puts(&q.out, q.rows ? "\n]\n" : "]\n");
    fputs(q.out.data ? q.out.data : "", stdout);
    core_buf_free(&q.out);
    return CLI_EXIT_OK;
}

const cli_command cli_cmd_query = {"query", "run a read-only SQL query on the results database",
                                   run, help};
