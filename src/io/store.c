/*
 * store.c - the SQLite results database of the run engine.
 *
 * One writer (the scheduler, which holds a lock file beside the database)
 * and any number of readers.  WAL mode, so readers never block the writer;
 * foreign keys on; every change of a run happens in one transaction, so the
 * database is always either before or after it, whatever gets killed.
 * The schema is versioned in PRAGMA user_version; kMigrations[k] takes
 * version k to k + 1 and is only ever appended to.  docs/database.md
 * documents tables and views.
 */
#include "io_store.h"

#include <sqlite3.h>
#include <stdio.h>
#include <string.h>
#include <unistd.h>

struct io_store {
    sqlite3 *db;
    int readonly;
};

/* The views that changed after version 1 (docs/database.md).
 *
 * cell_stats: per study, cell and metric over the cell's done runs (its
 * seeds): n, mean, sd, COV in %, min, max, and the 95 % confidence
 * interval of the mean, mean -+ t(0.975, n - 1) sd / sqrt(n) (ci95 is the
 * half-width; NULL for one run).  SQLite has no t quantile: T975 spells it
 * out, exact to 1e-6 for n - 1 <= 30 (the values of core_t_quantile) and
 * beyond by the Cornish-Fisher expansion to 1/df^3 around z = 1.959964
 * (relative error below 1e-6), so the view works in any sqlite3. */
#define T975(df)                                                                                   \
    "(CASE " df " WHEN 1 THEN 12.706205 WHEN 2 THEN 4.302653 WHEN 3 THEN 3.182446"                 \
    " WHEN 4 THEN 2.776445 WHEN 5 THEN 2.570582 WHEN 6 THEN 2.446912 WHEN 7 THEN 2.364624"         \
    " WHEN 8 THEN 2.306004 WHEN 9 THEN 2.262157 WHEN 10 THEN 2.228139 WHEN 11 THEN 2.200985"       \
    " WHEN 12 THEN 2.178813 WHEN 13 THEN 2.160369 WHEN 14 THEN 2.144787 WHEN 15 THEN 2.131450"     \
    " WHEN 16 THEN 2.119905 WHEN 17 THEN 2.109816 WHEN 18 THEN 2.100922 WHEN 19 THEN 2.093024"     \
    " WHEN 20 THEN 2.085963 WHEN 21 THEN 2.079614 WHEN 22 THEN 2.073873 WHEN 23 THEN 2.068658"     \
    " WHEN 24 THEN 2.063899 WHEN 25 THEN 2.059539 WHEN 26 THEN 2.055529 WHEN 27 THEN 2.051831"     \
    " WHEN 28 THEN 2.048407 WHEN 29 THEN 2.045230 WHEN 30 THEN 2.042272"                           \
    " ELSE 1.959964 + 2.372271 / (" df ") + 2.822499 / ((" df ") * (" df "))"                      \
    " + 2.555850 / ((" df ") * (" df ") * (" df ")) END)"
/* cell_stats as versions 1 (cov a fraction: cov_scale "") and 2 (cov in %:
 * "100.0 * ") define it, kept for the migrations as it was */
#define CELL_STATS_OF(cov_scale)                                                                   \
    "SELECT r.study, r.cell, m.name, m.unit, count(*) AS n, avg(m.value) AS mean,"                 \
    "  CASE WHEN count(*) > 1 THEN sqrt(max(0.0, (sum(m.value * m.value)"                          \
    "       - sum(m.value) * sum(m.value) / count(*)) / (count(*) - 1))) END AS sd,"               \
    "  CASE WHEN count(*) > 1 AND avg(m.value) <> 0 THEN " cov_scale "sqrt(max(0.0,"               \
    "       (sum(m.value * m.value) - sum(m.value) * sum(m.value) / count(*))"                     \
    "       / (count(*) - 1))) / abs(avg(m.value)) END AS cov,"                                    \
    "  min(m.value) AS min, max(m.value) AS max"                                                   \
    " FROM runs r JOIN metrics m ON m.run_id = r.id"                                               \
    " WHERE r.status = 'done' GROUP BY r.study, r.cell, m.name"
#define CELL_STATS_BASE CELL_STATS_OF("100.0 * ")
#define CELL_STATS_SELECT                                                                          \
    "SELECT c.*, c.mean - c.ci95 AS ci95_lo, c.mean + c.ci95 AS ci95_hi FROM"                      \
    " (SELECT s.*, CASE WHEN s.n > 1 THEN " T975("s.n - 1") " * s.sd / sqrt(s.n) END AS ci95"      \
                                                            "  FROM (" CELL_STATS_BASE ") s) c"
#define CH_SUMMARY_WHERE "name = 'ch' OR name LIKE 'ch.%' OR name LIKE 'ch_%'"
/* csd_summary (version 5): the pore network's metrics (measure.csd) */
#define CSD_SUMMARY_WHERE "name LIKE 'csd.%'"

/* The columns of `runs`, as versions 1 and 3 create them (3 only adds a
 * status); the statement text is what it always was. */
#define RUNS_COLUMNS(statuses)                                                                     \
    "  id TEXT PRIMARY KEY,"                                                                       \
    "  study TEXT NOT NULL REFERENCES studies(name) ON DELETE CASCADE,"                            \
    "  job_type TEXT NOT NULL,"                                                                    \
    "  idx INTEGER,"                                                                               \
    "  cell TEXT NOT NULL,"                                                                        \
    "  status TEXT NOT NULL DEFAULT 'pending'"                                                     \
    "    CHECK (status IN (" statuses ")),"                                                        \
    "  params TEXT NOT NULL,"                                                                      \
    "  seed INTEGER,"                                                                              \
    "  version TEXT, git_commit TEXT, host TEXT,"                                                  \
    "  attempts INTEGER NOT NULL DEFAULT 0,"                                                       \
    "  start_time TEXT, end_time TEXT,"                                                            \
    "  wall_s REAL, cpu_s REAL,"                                                                   \
    "  particles INTEGER, steps INTEGER,"                                                          \
    "  error TEXT, log_path TEXT, h5_path TEXT, result_path TEXT);"

/* One statement line a source line (clang-format would reflow the strings
 * around the macros). */
// clang-format off
static const char *const kMigrations[] = {
    /* 0 -> 1 */
    "CREATE TABLE studies ("
    "  name TEXT PRIMARY KEY,"
    "  job_path TEXT,"
    "  job_text TEXT NOT NULL,"
    "  job_hash TEXT NOT NULL,"
    "  created TEXT NOT NULL,"
    "  updated TEXT NOT NULL);"
    "CREATE TABLE runs ("
    RUNS_COLUMNS("'pending','running','done','failed','interrupted'")
    "CREATE INDEX runs_study_status ON runs(study, status);"
    "CREATE INDEX runs_cell ON runs(study, cell);"
    "CREATE TABLE metrics ("
    "  run_id TEXT NOT NULL REFERENCES runs(id) ON DELETE CASCADE,"
    "  name TEXT NOT NULL,"
    "  value REAL,"
    "  unit TEXT NOT NULL DEFAULT '',"
    "  rel_tol REAL NOT NULL DEFAULT 0,"
    "  PRIMARY KEY (run_id, name)) WITHOUT ROWID;"
    "CREATE INDEX metrics_name ON metrics(name);"
    "CREATE TABLE cells ("
    "  run_id TEXT NOT NULL REFERENCES runs(id) ON DELETE CASCADE,"
    "  tbl TEXT NOT NULL,"
    "  row INTEGER NOT NULL,"
    "  col TEXT NOT NULL,"
    "  value REAL,"
    "  text TEXT,"
    "  PRIMARY KEY (run_id, tbl, row, col)) WITHOUT ROWID;"
    "CREATE INDEX cells_tbl ON cells(tbl, col);"
    /* Views: docs/database.md */
    "CREATE VIEW run_summary AS"
    "  SELECT id, study, job_type, status, seed, cell, version, git_commit, host, attempts,"
    "         start_time, end_time, wall_s, cpu_s, particles, steps, h5_path,"
    "         substr(error, 1, instr(error || char(10), char(10)) - 1) AS first_error"
    "  FROM runs;"
    "CREATE VIEW latest_metrics AS"
    "  SELECT r.study, r.cell, r.seed, r.id AS run_id, m.name, m.value, m.unit,"
    "         r.version, r.git_commit, r.end_time"
    "  FROM runs r JOIN metrics m ON m.run_id = r.id"
    "  WHERE r.status = 'done' AND r.end_time = (SELECT max(r2.end_time) FROM runs r2"
    "        WHERE r2.study = r.study AND r2.cell = r.cell AND r2.seed IS r.seed"
    "          AND r2.status = 'done');"
    "CREATE VIEW cell_stats AS " CELL_STATS_OF("") ";"
    "CREATE VIEW ch_summary AS"
    "  SELECT * FROM cell_stats WHERE name = 'ch' OR name LIKE 'ch.%' OR name LIKE 'ch_%';"
    "CREATE VIEW sft_curve AS"
    "  SELECT c.run_id, r.study, c.row AS step,"
    "    max(CASE WHEN c.col = 'fractions' THEN c.text END) AS fractions,"
    "    max(CASE WHEN c.col = 'height' THEN c.value END) AS height,"
    "    max(CASE WHEN c.col = 'mass' THEN c.value END) AS mass,"
    "    max(CASE WHEN c.col = 'porosity' THEN c.value END) AS porosity"
    "  FROM cells c JOIN runs r ON r.id = c.run_id"
    "  WHERE c.tbl = 'sft_steps' GROUP BY c.run_id, c.row;"
    "CREATE VIEW ch_sections AS"
    "  SELECT c.run_id, r.study, c.row,"
    "    max(CASE WHEN c.col = 'section' THEN c.value END) AS section,"
    "    max(CASE WHEN c.col = 'division' THEN c.value END) AS division,"
    "    max(CASE WHEN c.col = 'ch' THEN c.value END) AS ch"
    "  FROM cells c JOIN runs r ON r.id = c.run_id"
    "  WHERE c.tbl = 'ch_sections' GROUP BY c.run_id, c.row;"
    "CREATE VIEW study_status AS"
    "  SELECT study, status, count(*) AS runs, sum(wall_s) AS wall_s, sum(cpu_s) AS cpu_s"
    "  FROM runs GROUP BY study, status;",
    /* 1 -> 2: cell_stats.cov in %, like every other COV (issue 16) */
    "DROP VIEW ch_summary;"
    "DROP VIEW cell_stats;"
    "CREATE VIEW cell_stats AS " CELL_STATS_BASE ";"
    "CREATE VIEW ch_summary AS SELECT * FROM cell_stats WHERE " CH_SUMMARY_WHERE ";",
    /* 2 -> 3: the status 'invalid', a run that failed for its input (issue
     * 16).  SQLite cannot change a CHECK constraint: the table is rebuilt
     * (migrate() runs with foreign keys off, so that dropping the old table
     * deletes no metrics or cells; legacy_alter_table, so that the rename
     * leaves the views, which name `runs`, as they are). */
    "PRAGMA legacy_alter_table = ON;"
    "CREATE TABLE runs_v3 ("
    RUNS_COLUMNS("'pending','running','done','failed','interrupted','invalid'")
    "INSERT INTO runs_v3 SELECT id, study, job_type, idx, cell, status, params, seed, version,"
    "  git_commit, host, attempts, start_time, end_time, wall_s, cpu_s, particles, steps, error,"
    "  log_path, h5_path, result_path FROM runs;"
    "DROP TABLE runs;"
    "ALTER TABLE runs_v3 RENAME TO runs;"
    "CREATE INDEX runs_study_status ON runs(study, status);"
    "CREATE INDEX runs_cell ON runs(study, cell);"
    "PRAGMA legacy_alter_table = OFF;",
    /* 3 -> 4: cell_stats gains the 95 % interval of the mean (issue 14) */
    "DROP VIEW ch_summary;"
    "DROP VIEW cell_stats;"
    "CREATE VIEW cell_stats AS " CELL_STATS_SELECT ";"
    "CREATE VIEW ch_summary AS SELECT * FROM cell_stats WHERE " CH_SUMMARY_WHERE ";",
    /* 4 -> 5: csd_summary, the pore network's metrics over the seeds (issue 17) */
    "CREATE VIEW csd_summary AS SELECT * FROM cell_stats WHERE " CSD_SUMMARY_WHERE ";",
};
// clang-format on

/* A read-only open of an older database (an archive's study.db, say) sees
 * the views as this version defines them: TEMP views of the same names,
 * which the connection finds before the file's own (kTempViews[v]: what
 * version v lacks; the file is not changed). */
static const char *const kTempViews[] = {
    NULL,
    /* 1: cell_stats.cov was a fraction */
    "CREATE TEMP VIEW cell_stats AS " CELL_STATS_BASE ";"
    "CREATE TEMP VIEW ch_summary AS SELECT * FROM temp.cell_stats WHERE " CH_SUMMARY_WHERE ";",
    /* 2: no view changed (the status 'invalid' is new; a read needs nothing) */
    NULL,
    /* 3: cell_stats had no interval (a file of version 1 got its TEMP views
     * above already: they are replaced) */
    "DROP VIEW IF EXISTS temp.ch_summary;"
    "DROP VIEW IF EXISTS temp.cell_stats;"
    "CREATE TEMP VIEW cell_stats AS " CELL_STATS_SELECT ";"
    "CREATE TEMP VIEW ch_summary AS SELECT * FROM temp.cell_stats WHERE " CH_SUMMARY_WHERE ";",
    /* 4: no csd_summary (its cell_stats: the file's own, or the TEMP one
     * above for an older file, which a TEMP view's name finds first) */
    "CREATE TEMP VIEW csd_summary AS SELECT * FROM cell_stats WHERE " CSD_SUMMARY_WHERE ";",
};
#define N_MIGRATIONS ((int)(sizeof kMigrations / sizeof *kMigrations))

/* The database's file, for messages ("" when not known). */
static const char *db_name(io_store *st)
{
    const char *f = st && st->db ? sqlite3_db_filename(st->db, "main") : NULL;
    return f ? f : "";
}

static int sql_err(io_store *st, core_error *err, int rc, const char *what)
{
    int code = (rc == SQLITE_BUSY || rc == SQLITE_LOCKED) ? CORE_EEXIST
               : rc == SQLITE_NOMEM                       ? CORE_ENOMEM
               : rc == SQLITE_CONSTRAINT                  ? CORE_EINVAL
                                                          : CORE_EIO;
    return core_error_set(err, code, "database %s: %s: %s", db_name(st), what,
                          st && st->db ? sqlite3_errmsg(st->db) : sqlite3_errstr(rc));
}

static int exec(io_store *st, const char *sql, core_error *err)
{
    char *msg = NULL;
    int rc = sqlite3_exec(st->db, sql, NULL, NULL, &msg);
    if (rc != SQLITE_OK) {
        core_error_set(err, rc == SQLITE_BUSY ? CORE_EEXIST : CORE_EIO, "database %s: %s",
                       db_name(st), msg ? msg : sqlite3_errstr(rc));
        sqlite3_free(msg);
        return err ? err->code : CORE_EIO;
    }
    return CORE_OK;
}

static int user_version(io_store *st, int *v, core_error *err)
{
    sqlite3_stmt *s;
    *v = 0;
    int rc = sqlite3_prepare_v2(st->db, "PRAGMA user_version", -1, &s, NULL);
    if (rc)
        return sql_err(st, err, rc, "reading the schema version");
    rc = sqlite3_step(s);
    *v = rc == SQLITE_ROW ? sqlite3_column_int(s, 0) : 0;
    sqlite3_finalize(s);
    return rc == SQLITE_ROW ? CORE_OK : sql_err(st, err, rc, "reading the schema version");
}

static int migrate(io_store *st, core_error *err)
{
    int v, rc;
    if ((rc = exec(st, "BEGIN IMMEDIATE", err)))
        return rc;
    if ((rc = user_version(st, &v, err)))
        goto out_rollback;
    if (v > N_MIGRATIONS) {
        rc = core_error_set(err, CORE_EINVAL,
                            "the database has schema version %d, newer than this suffsim knows "
                            "(%d): use a newer suffsim",
                            v, N_MIGRATIONS);
        goto out_rollback;
    }
    for (; v < N_MIGRATIONS; v++) {
        char pragma[64];
        if ((rc = exec(st, kMigrations[v], err)))
            goto out_rollback;
        snprintf(pragma, sizeof pragma, "PRAGMA user_version = %d", v + 1);
        if ((rc = exec(st, pragma, err)))
            goto out_rollback;
    }
    /* migrations run with foreign keys off (a table rebuilt): none may
     * leave a row dangling */
    sqlite3_stmt *fk;
    if ((rc = sqlite3_prepare_v2(st->db, "PRAGMA foreign_key_check", -1, &fk, NULL))) {
        rc = sql_err(st, err, rc, "checking the foreign keys");
        goto out_rollback;
    }
    int dangling = sqlite3_step(fk) == SQLITE_ROW;
    sqlite3_finalize(fk);
    if (dangling) {
        rc = core_error_set(err, CORE_EIO, "database %s: the migration left dangling rows",
                            db_name(st));
        goto out_rollback;
    }
    return exec(st, "COMMIT", err);
out_rollback:
    sqlite3_exec(st->db, "ROLLBACK", NULL, NULL, NULL);
    return rc;
}

int io_store_open(const char *path, int readonly, io_store **out, core_error *err)
{
    *out = NULL;
    io_store *st = core_calloc(1, sizeof *st);
    if (!st) {
        core_error_set(err, CORE_ENOMEM, "out of memory");
        return CORE_ENOMEM; /* the code itself: never 0 with *out NULL, to the analyzer too */
    }
    st->readonly = readonly;
    if (readonly && access(path, R_OK) != 0) {
        core_free(st);
        core_error_set(err, CORE_EINVAL,
                       "no database at %s (run `suffsim run` first, or "
                       "give --db PATH)",
                       path);
        return CORE_EINVAL;
    }
    int flags = readonly ? SQLITE_OPEN_READONLY : SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE;
    int rc = sqlite3_open_v2(path, &st->db, flags | SQLITE_OPEN_NOMUTEX, NULL);
    if (rc != SQLITE_OK) {
        core_error_set(err, CORE_EIO, "cannot open database %s: %s", path,
                       st->db ? sqlite3_errmsg(st->db) : sqlite3_errstr(rc));
        goto out_close;
    }
    sqlite3_busy_timeout(st->db, 30000);
    sqlite3_extended_result_codes(st->db, 0);
    if (!readonly) {
        /* WAL + NORMAL: a commit survives the death of any process (not
         * necessarily a power cut, which costs at most the last commits).
         * Foreign keys on after the migrations (a rebuilt table). */
        if (exec(st, "PRAGMA journal_mode = WAL; PRAGMA synchronous = NORMAL", err) ||
            exec(st, "PRAGMA foreign_keys = OFF", err) || migrate(st, err) ||
            exec(st, "PRAGMA foreign_keys = ON", err))
            goto out_close;
    } else {
        if (exec(st, "PRAGMA foreign_keys = ON", err))
            goto out_close;
        /* Read-only means no other file either: no ATTACH, and the schema
         * cannot be made writable (SQLITE_DBCONFIG_DEFENSIVE). */
        sqlite3_limit(st->db, SQLITE_LIMIT_ATTACHED, 0);
        sqlite3_db_config(st->db, SQLITE_DBCONFIG_DEFENSIVE, 1, (int *)NULL);
        int v;
        if (user_version(st, &v, err))
            goto out_close;
        if (v < 1 || v > IO_STORE_SCHEMA_VERSION) {
            core_error_set(err, CORE_EINVAL, "%s: schema version %d, this suffsim reads %d%s", path,
                           v, IO_STORE_SCHEMA_VERSION,
                           v < IO_STORE_SCHEMA_VERSION ? " (a `suffsim run` migrates it)" : "");
            goto out_close;
        }
        /* an older file: the views as this version defines them */
        for (; v < IO_STORE_SCHEMA_VERSION; v++)
            if (kTempViews[v] && exec(st, kTempViews[v], err))
                goto out_close;
    }
    *out = st;
    return CORE_OK;
out_close:
    sqlite3_close(st->db);
    core_free(st);
    return err && err->code ? err->code : CORE_EIO;
}

void io_store_close(io_store *st)
{
    if (!st)
        return;
    sqlite3_close(st->db);
    core_free(st);
}

int io_store_begin(io_store *st, core_error *err)
{
    return exec(st, "BEGIN IMMEDIATE", err);
}
int io_store_commit(io_store *st, core_error *err)
{
    return exec(st, "COMMIT", err);
}
void io_store_rollback(io_store *st)
{
    if (!sqlite3_get_autocommit(st->db))
        sqlite3_exec(st->db, "ROLLBACK", NULL, NULL, NULL);
}

/* Prepare, bind (text, int64, double by a format string), step once. */
static int run_stmt(io_store *st, core_error *err, const char *what, const char *sql,
                    const char *fmt, ...)
{
    sqlite3_stmt *s;
    int rc = sqlite3_prepare_v2(st->db, sql, -1, &s, NULL);
    if (rc)
        return sql_err(st, err, rc, what);
    va_list ap;
    va_start(ap, fmt);
    for (int i = 0; fmt[i]; i++) {
        switch (fmt[i]) {
        case 's': {
            const char *v = va_arg(ap, const char *);
            if (v)
                sqlite3_bind_text(s, i + 1, v, -1, SQLITE_TRANSIENT);
            else
                sqlite3_bind_null(s, i + 1);
            break;
        }
        case 'i':
            sqlite3_bind_int64(s, i + 1, va_arg(ap, long long));
            break;
        case 'd':
            sqlite3_bind_double(s, i + 1, va_arg(ap, double));
            break;
        }
    }
    va_end(ap);
    rc = sqlite3_step(s);
    sqlite3_finalize(s);
    if (rc != SQLITE_DONE && rc != SQLITE_ROW)
        return sql_err(st, err, rc, what);
    return CORE_OK;
}

static char *iso(double epoch, char *buf, size_t n)
{
    return core_time_iso(epoch, buf, n);
}

int io_store_study_put(io_store *st, const char *name, const char *job_path, const char *job_text,
                       const char *job_hash, core_error *err)
{
    char now[32];
    iso(core_time_epoch(), now, sizeof now);
    return run_stmt(st, err, "recording the study",
                    "INSERT INTO studies(name, job_path, job_text, job_hash, created, updated)"
                    " VALUES (?1, ?2, ?3, ?4, ?5, ?5) ON CONFLICT(name) DO UPDATE SET"
                    " job_path = excluded.job_path, job_text = excluded.job_text,"
                    " job_hash = excluded.job_hash, updated = excluded.updated",
                    "sssss", name, job_path, job_text, job_hash, now);
}

int io_store_study_unindex(io_store *st, const char *name, core_error *err)
{
    return run_stmt(st, err, "recording the study", "UPDATE runs SET idx = NULL WHERE study = ?1",
                    "s", name);
}

int io_store_run_put(io_store *st, const io_store_run *r, core_error *err)
{
    return run_stmt(st, err, "recording a run",
                    "INSERT INTO runs(id, study, job_type, idx, cell, params, seed)"
                    " VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?7)"
                    " ON CONFLICT(id) DO UPDATE SET idx = excluded.idx",
                    "sssissi", r->id, r->study, r->job_type, (long long)r->idx, r->cell,
                    r->params_json, r->seed);
}

int io_store_run_state(io_store *st, const char *id, char status[16], char version[64],
                       char commit[64], core_error *err)
{
    sqlite3_stmt *s;
    status[0] = version[0] = commit[0] = '\0';
    int rc = sqlite3_prepare_v2(
        st->db, "SELECT status, version, git_commit FROM runs WHERE id = ?1", -1, &s, NULL);
    if (rc)
        return sql_err(st, err, rc, "reading a run");
    sqlite3_bind_text(s, 1, id, -1, SQLITE_TRANSIENT);
    rc = sqlite3_step(s);
    if (rc == SQLITE_ROW) {
        const unsigned char *a = sqlite3_column_text(s, 0), *b = sqlite3_column_text(s, 1);
        const unsigned char *c = sqlite3_column_text(s, 2);
        snprintf(status, 16, "%s", a ? (const char *)a : "");
        snprintf(version, 64, "%s", b ? (const char *)b : "");
        snprintf(commit, 64, "%s", c ? (const char *)c : "");
    }
    sqlite3_finalize(s);
    return rc == SQLITE_ROW || rc == SQLITE_DONE ? CORE_OK : sql_err(st, err, rc, "reading a run");
}

int io_store_run_start(io_store *st, const char *id, const char *host, const char *version,
                       const char *commit, double start_epoch, const char *log_path,
                       core_error *err)
{
    char t[32];
    iso(start_epoch, t, sizeof t);
    return run_stmt(st, err, "marking a run running",
                    "UPDATE runs SET status = 'running', attempts = attempts + 1, host = ?2,"
                    " version = ?3, git_commit = ?4, start_time = ?5, end_time = NULL,"
                    " error = NULL, log_path = ?6 WHERE id = ?1",
                    "ssssss", id, host, version, commit, t, log_path);
}

int io_store_run_mark(io_store *st, const char *id, const char *status, const char *error,
                      core_error *err)
{
    return run_stmt(st, err, "setting a run's status",
                    "UPDATE runs SET status = ?2, error = coalesce(?3, error) WHERE id = ?1", "sss",
                    id, status, error);
}

int io_store_run_delete(io_store *st, const char *id, core_error *err)
{
    /* metrics and cells go with it: foreign keys ON DELETE CASCADE */
    return run_stmt(st, err, "removing a run", "DELETE FROM runs WHERE id = ?1", "s", id);
}

int io_store_study_delete(io_store *st, const char *name, core_error *err)
{
    return run_stmt(st, err, "removing a study", "DELETE FROM studies WHERE name = ?1", "s", name);
}

int io_store_run_finish(io_store *st, const char *id, const io_store_finish *f, core_error *err)
{
    sqlite3_stmt *m = NULL, *c = NULL;
    char t0[32], t1[32];
    int rc;
    if ((rc = io_store_begin(st, err)))
        return rc;
    iso(f->start_epoch, t0, sizeof t0);
    iso(f->end_epoch, t1, sizeof t1);
    if ((rc = run_stmt(st, err, "replacing a run's results",
                       "DELETE FROM metrics WHERE run_id = ?1", "s", id)) ||
        (rc = run_stmt(st, err, "replacing a run's results", "DELETE FROM cells WHERE run_id = ?1",
                       "s", id)))
        goto out_rollback;
    if ((rc = sqlite3_prepare_v2(st->db,
                                 "INSERT INTO metrics(run_id, name, value, unit, rel_tol)"
                                 " VALUES (?1, ?2, ?3, ?4, ?5)",
                                 -1, &m, NULL)) ||
        (rc = sqlite3_prepare_v2(st->db,
                                 "INSERT INTO cells(run_id, tbl, row, col, value, text)"
                                 " VALUES (?1, ?2, ?3, ?4, ?5, ?6)",
                                 -1, &c, NULL))) {
        rc = sql_err(st, err, rc, "recording results");
        goto out_rollback;
    }
    for (size_t i = 0; i < f->nmetrics; i++) {
        const io_store_metric *x = &f->metrics[i];
        sqlite3_reset(m);
        sqlite3_bind_text(m, 1, id, -1, SQLITE_STATIC);
        sqlite3_bind_text(m, 2, x->name, -1, SQLITE_STATIC);
        sqlite3_bind_double(m, 3, x->value); /* NaN is stored as NULL */
        sqlite3_bind_text(m, 4, x->unit ? x->unit : "", -1, SQLITE_STATIC);
        sqlite3_bind_double(m, 5, x->rel_tol);
        if ((rc = sqlite3_step(m)) != SQLITE_DONE) {
            rc = sql_err(st, err, rc, "recording a metric");
            goto out_rollback;
        }
    }
    for (size_t i = 0; i < f->ncells; i++) {
        const io_store_cell *x = &f->cells[i];
        sqlite3_reset(c);
        sqlite3_bind_text(c, 1, id, -1, SQLITE_STATIC);
        sqlite3_bind_text(c, 2, x->table, -1, SQLITE_STATIC);
        sqlite3_bind_int64(c, 3, x->row);
        sqlite3_bind_text(c, 4, x->column, -1, SQLITE_STATIC);
        if (x->text) {
            sqlite3_bind_null(c, 5);
            sqlite3_bind_text(c, 6, x->text, -1, SQLITE_STATIC);
        } else {
            sqlite3_bind_double(c, 5, x->value);
            sqlite3_bind_null(c, 6);
        }
        if ((rc = sqlite3_step(c)) != SQLITE_DONE) {
            rc = sql_err(st, err, rc, "recording a result cell");
            goto out_rollback;
        }
    }
    if ((rc = run_stmt(st, err, "finishing a run",
                       "UPDATE runs SET status = ?2, error = ?3, start_time = ?4, end_time = ?5,"
                       " wall_s = ?6, cpu_s = ?7, particles = ?8, steps = ?9, h5_path = ?10,"
                       " result_path = ?11 WHERE id = ?1",
                       "sssssddiiss", id, f->status, f->error, t0, t1, f->wall_s, f->cpu_s,
                       f->particles, f->steps, f->h5_path, f->result_path)))
        goto out_rollback;
    sqlite3_finalize(m);
    sqlite3_finalize(c);
    return io_store_commit(st, err);
out_rollback:
    sqlite3_finalize(m);
    sqlite3_finalize(c);
    io_store_rollback(st);
    return rc;
}

int io_store_query(io_store *st, const char *sql, int nparams, const char *const *params,
                   io_store_row_fn fn, void *ctx, core_error *err)
{
    sqlite3_stmt *s = NULL;
    const char *tail = NULL;
    int rc = sqlite3_prepare_v2(st->db, sql, -1, &s, &tail);
    if (rc == SQLITE_ERROR) /* SQL that does not compile: the caller's input */
        return core_error_set(err, CORE_EINVAL, "query: %s", sqlite3_errmsg(st->db));
    if (rc)
        return sql_err(st, err, rc, "query");
    if (!s)
        return core_error_set(err, CORE_EINVAL, "query: no SQL statement given");
    while (tail &&
           (*tail == ' ' || *tail == '\n' || *tail == '\t' || *tail == ';' || *tail == '\r'))
        tail++;
    if (tail && *tail) {
        sqlite3_finalize(s);
        return core_error_set(err, CORE_EINVAL,
                              "query: one statement at a time (found more "
                              "after the first)");
    }
    if (!sqlite3_stmt_readonly(s)) {
        sqlite3_finalize(s);
        return core_error_set(err, CORE_EINVAL,
                              "query: refused, the statement would modify the database (only "
                              "reading statements are allowed)");
    }
    for (int i = 0; i < nparams; i++)
        sqlite3_bind_text(s, i + 1, params[i], -1, SQLITE_TRANSIENT);
    int ncol = sqlite3_column_count(s);
    const char *names[256];
    io_value vals[256];
    if (ncol > 256)
        ncol = 256;
    for (int i = 0; i < ncol; i++)
        names[i] = sqlite3_column_name(s, i);
    while ((rc = sqlite3_step(s)) == SQLITE_ROW) {
        for (int i = 0; i < ncol; i++) {
            io_value *v = &vals[i];
            memset(v, 0, sizeof *v);
            switch (sqlite3_column_type(s, i)) {
            case SQLITE_INTEGER:
                v->type = IO_VAL_INT;
                v->i = sqlite3_column_int64(s, i);
                v->d = (double)v->i;
                break;
            case SQLITE_FLOAT:
                v->type = IO_VAL_REAL;
                v->d = sqlite3_column_double(s, i);
                break;
            case SQLITE_NULL:
                v->type = IO_VAL_NULL;
                break;
            default:
                v->type = IO_VAL_TEXT;
                break;
            }
            if (v->type != IO_VAL_NULL)
                v->s = (const char *)sqlite3_column_text(s, i);
        }
        int stop = fn ? fn(ctx, ncol, names, vals) : 0;
        if (stop) {
            sqlite3_finalize(s);
            return stop;
        }
    }
    sqlite3_finalize(s);
    if (rc != SQLITE_DONE)
        return sql_err(st, err, rc, "query");
    return CORE_OK;
}

int io_store_export_study(io_store *st, const char *study, const char *dst_path, core_error *err)
{
    if (access(dst_path, F_OK) == 0)
        return core_error_set(err, CORE_EEXIST, "%s exists already", dst_path);
    io_store *dst = NULL;
    int rc = io_store_open(dst_path, 0, &dst, err);
    if (rc)
        return rc;
    /* The copy is a self-contained file: no WAL beside it. */
    if ((rc = run_stmt(dst, err, "attaching", "ATTACH DATABASE ?1 AS src", "s",
                       sqlite3_db_filename(st->db, "main"))))
        goto out_close;
    if ((rc = io_store_begin(dst, err)))
        goto out_close;
    if ((rc = run_stmt(dst, err, "copying the study",
                       "INSERT INTO main.studies SELECT * FROM src.studies WHERE name = ?1", "s",
                       study)) ||
        (rc = run_stmt(dst, err, "copying runs",
                       "INSERT INTO main.runs SELECT * FROM src.runs WHERE study = ?1", "s",
                       study)) ||
        (rc = run_stmt(dst, err, "copying metrics",
                       "INSERT INTO main.metrics SELECT m.* FROM src.metrics m"
                       " JOIN src.runs r ON r.id = m.run_id WHERE r.study = ?1",
                       "s", study)) ||
        (rc = run_stmt(dst, err, "copying cells",
                       "INSERT INTO main.cells SELECT c.* FROM src.cells c"
                       " JOIN src.runs r ON r.id = c.run_id WHERE r.study = ?1",
                       "s", study))) {
        io_store_rollback(dst);
        goto out_close;
    }
    if ((rc = io_store_commit(dst, err)) || (rc = exec(dst, "DETACH DATABASE src", err)) ||
        (rc = exec(dst, "PRAGMA journal_mode = DELETE", err)))
        goto out_close;
out_close:
    io_store_close(dst);
    return rc;
}

static int check_row(void *ctx, int ncol, const char *const *names, const io_value *v)
{
    core_buf *b = ctx;
    (void)names;
    if (ncol > 0 && v[0].s)
        core_buf_printf(b, "%s%s", b->len ? "; " : "", v[0].s);
    return 0;
}

int io_store_check(io_store *st, core_error *err)
{
    core_buf b;
    core_buf_init(&b);
    int rc = io_store_query(st, "PRAGMA integrity_check", 0, NULL, check_row, &b, err);
    if (!rc && (!b.data || strcmp(b.data, "ok") != 0))
        rc = core_error_set(err, CORE_EFAIL, "database %s: integrity_check: %s", db_name(st),
                            b.data ? b.data : "no answer");
    core_buf_free(&b);
    return rc;
}
