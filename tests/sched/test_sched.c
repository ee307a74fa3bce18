/*
 * test_sched.c - the run engine's unit tests: sweeps and run ids, the
 * result-file format, the results store (read-only refusal, finishing a run
 * twice keeps one set of metrics), and a worker run in-process.
 */
#include "harness.h"
#include "io.h"
#include "sched.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "../../src/sched/sched_int.h"

static const char *example(const char *name, char *buf, size_t n)
{
    snprintf(buf, n, "%s/jobs/examples/%s", th_source_dir(), name);
    return buf;
}

static const char *write_job(const char *name, const char *text)
{
    static char path[1024];
    snprintf(path, sizeof path, "%s/%s", th_tmp_dir(), name);
    FILE *f = fopen(path, "w");
    fputs(text, f);
    fclose(f);
    return path;
}

static sched_plan *load(const char *path)
{
    core_errlist errs;
    core_errlist_init(&errs);
    sched_plan *p = NULL;
    int rc = sched_plan_load(path, &p, &errs);
    for (size_t i = 0; i < errs.count; i++)
        fprintf(stderr, "%s\n", errs.items[i].msg);
    core_errlist_free(&errs);
    CHECK_EQ_INT(rc, CORE_OK);
    return p;
}

TEST(product_sweep_of_3_4_5_gives_60_distinct_runs)
{
    char buf[1024];
    sched_plan *p = load(example("synthetic.yaml", buf, sizeof buf));
    if (!p)
        return;
    CHECK_EQ_INT(sched_plan_count(p), 60);
    CHECK_STR(sched_plan_study(p), "synthetic-demo");
    for (size_t i = 0; i < sched_plan_count(p); i++) {
        CHECK_EQ_INT(strlen(sched_plan_run_id(p, i)), SCHED_ID_LEN);
        for (size_t k = 0; k < i; k++)
            CHECK(strcmp(sched_plan_run_id(p, i), sched_plan_run_id(p, k)) != 0);
    }
    /* The last list varies fastest: run 1 differs from run 0 in synthetic.b only. */
    CHECK_NEAR(io_num(io_path_get(sched_plan_run_params(p, 1), "synthetic.b"), -1), 0.25, 0);
    CHECK_NEAR(io_num(io_path_get(sched_plan_run_params(p, 59), "seed"), -1), 3, 0);
    sched_plan_free(p);
}

TEST(zip_sweep_pairs_the_lists)
{
    char buf[1024];
    sched_plan *p = load(example("synthetic-zip.yaml", buf, sizeof buf));
    if (!p)
        return;
    CHECK_EQ_INT(sched_plan_count(p), 3);
    CHECK_NEAR(io_num(io_path_get(sched_plan_run_params(p, 2), "synthetic.b"), -1), 30, 0);
    CHECK_NEAR(io_num(io_path_get(sched_plan_run_params(p, 2), "seed"), -1), 9, 0);
    sched_plan_free(p);
}

TEST(zip_of_unequal_lists_is_refused)
{
    const char *path = write_job("zip-bad.yaml", "study: z\ntype: synthetic\nsynthetic: {}\n"
                                                 "sweep:\n  combine: zip\n  parameters:\n"
                                                 "    synthetic.a: [1, 2]\n    seed: [1, 2, 3]\n");
    core_errlist errs;
    core_errlist_init(&errs);
    sched_plan *p = NULL;
    CHECK_EQ_INT(sched_plan_load(path, &p, &errs), CORE_EINVAL);
    CHECK(errs.count > 0 && strstr(errs.items[0].msg, "equal length"));
    CHECK(errs.count > 0 && errs.items[0].line == 8);
    core_errlist_free(&errs);
}

TEST(misspelt_sweep_path_is_refused_by_the_schema)
{
    const char *path = write_job("typo.yaml", "study: z\ntype: synthetic\nsynthetic: {}\n"
                                              "sweep:\n  parameters:\n    synthetic.aa: [1, 2]\n");
    core_errlist errs;
    core_errlist_init(&errs);
    sched_plan *p = NULL;
    CHECK_EQ_INT(sched_plan_load(path, &p, &errs), CORE_EINVAL);
    CHECK(errs.count > 0);
    core_errlist_free(&errs);
}

/* A swept fidelity name was taken and recorded, but the profile is applied
 * once before the sweep: the runs all had the first profile's parameters
 * under different names.  It is an error at the sweep's line. */
TEST(a_swept_fidelity_is_refused_not_silently_the_same_profile)
{
    const char *path =
        write_job("fid.yaml", "study: z\ntype: synthetic\nsynthetic: {}\nfidelity: one\n"
                              "fidelities:\n  one: {synthetic.a: 1}\n  two: {synthetic.a: 2}\n"
                              "sweep:\n  parameters:\n    fidelity: [one, two]\n");
    core_errlist errs;
    core_errlist_init(&errs);
    sched_plan *p = NULL;
    CHECK_EQ_INT(sched_plan_load(path, &p, &errs), CORE_EINVAL);
    CHECK(errs.count > 0);
    if (errs.count) {
        CHECK_CONTAINS(errs.items[0].msg, "'fidelity' cannot be swept");
        char buf[1400];
        CHECK_CONTAINS(core_error_format(&errs.items[0], buf, sizeof buf),
                       "fid.yaml:10:5: sweep.parameters");
    }
    core_errlist_free(&errs);
}

TEST(run_id_is_the_hash_of_resolved_parameters_defaults_included)
{
    /* Writing a default explicitly gives the same run; changing it does not. */
    const char *a = write_job("a.yaml", "study: s\ntype: synthetic\nsynthetic: {a: 2}\n");
    sched_plan *pa = load(a);
    const char *b = write_job("b.yaml", "study: s\ntype: synthetic\nseed: 1\n"
                                        "description: other words\n"
                                        "synthetic: {a: 2.0, duration: 0.2}\n");
    sched_plan *pb = load(b);
    const char *c =
        write_job("c.yaml", "study: s\ntype: synthetic\nsynthetic: {a: 2, duration: 0.3}\n");
    sched_plan *pc = load(c);
    if (!pa || !pb || !pc)
        return;
    CHECK_STR(sched_plan_run_id(pa, 0), sched_plan_run_id(pb, 0));
    CHECK(strcmp(sched_plan_run_id(pa, 0), sched_plan_run_id(pc, 0)) != 0);
    char hex[65];
    const char *json = sched_plan_run_json(pa, 0);
    core_sha256_hex(json, strlen(json), hex);
    CHECK(strncmp(hex, sched_plan_run_id(pa, 0), SCHED_ID_LEN) == 0);
    sched_plan_free(pa);
    sched_plan_free(pb);
    sched_plan_free(pc);
}

TEST(replay_plan_from_stored_parameters_keeps_ids)
{
    char buf[1024];
    sched_plan *p = load(example("synthetic-zip.yaml", buf, sizeof buf));
    if (!p)
        return;
    const char *ids[3], *js[3];
    for (int i = 0; i < 3; i++) {
        ids[i] = sched_plan_run_id(p, (size_t)i);
        js[i] = sched_plan_run_json(p, (size_t)i);
    }
    sched_plan *q = NULL;
    core_error e;
    core_error_clear(&e);
    CHECK_EQ_INT(sched_plan_from_params("synthetic-zip", 3, ids, js, &q, &e), CORE_OK);
    const char *bad_js[1] = {
        "{\"seed\":2,\"study\":\"x\",\"type\":\"synthetic\",\"synthetic\":{}}"};
    sched_plan *r = NULL;
    CHECK_EQ_INT(sched_plan_from_params("x", 1, ids, bad_js, &r, &e), CORE_EINVAL);
    CHECK_CONTAINS(e.msg, "hash");
    sched_plan_free(q);
    sched_plan_free(p);
}

TEST(result_file_round_trips_bit_for_bit)
{
    sched_result r, s;
    sched_result_init(&r);
    snprintf(r.status, sizeof r.status, "done");
    r.wall_s = 0.1;
    CHECK_EQ_INT(sched_result_add_metric(&r, "pi\tname", 3.14159265358979311600, "m/s", 1e-9), 0);
    CHECK_EQ_INT(sched_result_add_metric(&r, "pi\tname", 3.0, "m/s", 0), CORE_EEXIST);
    CHECK_EQ_INT(sched_result_add_metric(&r, "tiny", 4.9406564584124654e-324, "", 0), 0);
    CHECK_EQ_INT(sched_result_add_cell(&r, "t", 2, "col", 0, "a\\b\nc"), 0);
    CHECK_EQ_INT(sched_result_add_cell(&r, "t", 3, "col", -1.5, NULL), 0);
    char path[1024];
    snprintf(path, sizeof path, "%s/r.result", th_tmp_dir());
    core_error e;
    core_error_clear(&e);
    CHECK_EQ_INT(sched_result_write(&r, path, &e), 0);
    CHECK_EQ_INT(sched_result_read(path, &s, &e), 0);
    CHECK_STR(s.status, "done");
    CHECK_EQ_INT(s.nmetrics, 2);
    CHECK_STR(s.metrics[0].name, "pi\tname");
    CHECK(s.metrics[0].value == r.metrics[0].value && s.metrics[0].rel_tol == 1e-9);
    CHECK(s.metrics[1].value == 4.9406564584124654e-324);
    CHECK_EQ_INT(s.ncells, 2);
    CHECK_STR(s.cells[0].text, "a\\b\nc");
    CHECK(s.cells[1].text == NULL && s.cells[1].value == -1.5);
    sched_result_free(&s);
    sched_result_free(&r);
    /* A truncated file (no `end`) reads as absent. */
    FILE *f = fopen(path, "w");
    fputs("suffsim.result/1\nstatus\tdone\n", f);
    fclose(f);
    CHECK_EQ_INT(sched_result_read(path, &s, &e), CORE_EINVAL);
}

static int count_row(void *ctx, int ncol, const char *const *names, const io_value *v)
{
    (void)ncol;
    (void)names;
    *(long long *)ctx = v[0].i;
    return 0;
}

TEST(store_refuses_writes_when_read_only_and_replaces_metrics_of_a_rerun)
{
    char db[1024];
    snprintf(db, sizeof db, "%s/s.db", th_tmp_dir());
    io_store *st = NULL;
    core_error e;
    core_error_clear(&e);
    CHECK_EQ_INT(io_store_open(db, 0, &st, &e), 0);
    if (!st)
        return;
    CHECK_EQ_INT(io_store_study_put(st, "s", "job.yaml", "study: s", "h", &e), 0);
    io_store_run run = {"abc", "s", "synthetic", "cell", "{}", 1, 0};
    CHECK_EQ_INT(io_store_run_put(st, &run, &e), 0);
    CHECK_EQ_INT(io_store_run_put(st, &run, &e), 0); /* idempotent */
    io_store_metric m[2] = {{"x", "m", 1.5, 0}, {"y", "1", 2.5, 0}};
    io_store_finish fin = {"done", NULL, 0, 1, 1, 1, 0, 0, NULL, NULL, 2, m, 0, NULL};
    CHECK_EQ_INT(io_store_run_finish(st, "abc", &fin, &e), 0);
    CHECK_EQ_INT(io_store_run_finish(st, "abc", &fin, &e), 0);
    long long n = -1;
    CHECK_EQ_INT(io_store_query(st, "SELECT count(*) FROM metrics", 0, NULL, count_row, &n, &e), 0);
    CHECK_EQ_INT(n, 2);
    /* A duplicated metric name fails the whole transaction. */
    io_store_metric dup[2] = {{"x", "m", 1, 0}, {"x", "m", 2, 0}};
    io_store_finish bad = {"done", NULL, 0, 1, 1, 1, 0, 0, NULL, NULL, 2, dup, 0, NULL};
    CHECK(io_store_run_finish(st, "abc", &bad, &e) != 0);
    CHECK_EQ_INT(io_store_query(st, "SELECT count(*) FROM metrics", 0, NULL, count_row, &n, &e), 0);
    CHECK_EQ_INT(n, 2);
    CHECK(io_store_query(st, "DELETE FROM metrics", 0, NULL, NULL, NULL, &e) != 0);
    CHECK_EQ_INT(io_store_check(st, &e), 0);
    io_store_close(st);

    io_store *ro = NULL;
    CHECK_EQ_INT(io_store_open(db, 1, &ro, &e), 0);
    if (!ro)
        return;
    CHECK_EQ_INT(io_store_query(ro, "UPDATE runs SET status = 'failed'", 0, NULL, NULL, NULL, &e),
                 CORE_EINVAL);
    CHECK_CONTAINS(e.msg, "refused");
    CHECK_EQ_INT(io_store_query(ro, "SELECT 1; DROP TABLE runs", 0, NULL, NULL, NULL, &e),
                 CORE_EINVAL);
    CHECK_EQ_INT(io_store_query(ro, "SELECT count(*) FROM runs", 0, NULL, count_row, &n, &e), 0);
    CHECK_EQ_INT(n, 1);
    io_store_close(ro);
}

/* cell_stats, row by row: cell, n, mean, sd, ci95, ci95_lo, ci95_hi. */
typedef struct stat_rows {
    int n;
    char cell[64][16];
    double v[64][7];
} stat_rows;

static int stat_row(void *ctx, int ncol, const char *const *names, const io_value *v)
{
    (void)names;
    stat_rows *r = ctx;
    if (r->n >= 64 || ncol != 7)
        return 1;
    snprintf(r->cell[r->n], sizeof r->cell[0], "%s", v[0].s ? v[0].s : "");
    for (int k = 1; k < 7; k++)
        r->v[r->n][k] = v[k].type == IO_VAL_NULL ? NAN : v[k].d;
    r->n++;
    return 0;
}

/* The statistics view against numbers computed by hand (issue 14): a cell
 * of three seeds with x = 1, 2, 4 has mean 7/3, sd sqrt(7/3) = 1.527525,
 * and the 95 % interval mean -+ t(0.975, 2) sd / sqrt(3) = -+ 3.794583
 * (t = 4.302653); a cell of one run has no sd and no interval; and cells
 * of 2..60 seeds give t(0.975, n - 1) = ci95 sqrt(n) / sd as
 * core_t_quantile computes it (the view's table to 30, its expansion
 * beyond). */
TEST(cell_stats_gives_the_95_percent_interval_of_the_mean_over_seeds)
{
    char db[1024];
    snprintf(db, sizeof db, "%s/stats.db", th_tmp_dir());
    unlink(db);
    io_store *st = NULL;
    core_error e;
    core_error_clear(&e);
    CHECK_EQ_INT(io_store_open(db, 0, &st, &e), 0);
    if (!st)
        return;
    CHECK_EQ_INT(io_store_study_put(st, "s", "job.yaml", "study: s", "h", &e), 0);
    static const int sizes[] = {2, 5, 10, 30, 31, 40, 60};
    int nrun = 0;
    for (int c = -2; c < (int)(sizeof sizes / sizeof *sizes); c++) {
        int n = c == -2 ? 3 : c == -1 ? 1 : sizes[c];
        char cell[16];
        snprintf(cell, sizeof cell, c == -2 ? "hand" : c == -1 ? "one" : "n%02d", n);
        for (int i = 0; i < n; i++) {
            char id[16];
            snprintf(id, sizeof id, "r%d", nrun++);
            io_store_run run = {id, "s", "synthetic", cell, "{}", i + 1, nrun};
            CHECK_EQ_INT(io_store_run_put(st, &run, &e), 0);
            double x = c == -2 ? (double[]){1, 2, 4}[i] : c == -1 ? 5.0 : sqrt(i + 1.0);
            io_store_metric m[1] = {{"x", "m", x, 0}};
            io_store_finish fin = {"done", NULL, 0, 1, 1, 1, 0, 0, NULL, NULL, 1, m, 0, NULL};
            CHECK_EQ_INT(io_store_run_finish(st, id, &fin, &e), 0);
        }
    }
    stat_rows r = {0};
    CHECK_EQ_INT(io_store_query(st,
                                "SELECT cell, n, mean, sd, ci95, ci95_lo, ci95_hi FROM cell_stats "
                                "WHERE name = 'x' ORDER BY cell",
                                0, NULL, stat_row, &r, &e),
                 0);
    CHECK_EQ_INT(r.n, 9);
    for (int k = 0; k < r.n; k++) {
        const double *v = r.v[k];
        if (strcmp(r.cell[k], "hand") == 0) {
            CHECK_EQ_INT((int)v[1], 3);
            CHECK_NEAR(v[2], 7.0 / 3.0, 1e-12);
            CHECK_NEAR(v[3], 1.527525231651947, 1e-12);
            CHECK_NEAR(v[4], 3.794583033739465, 1e-5);
            CHECK_NEAR(v[5], 7.0 / 3.0 - 3.794583033739465, 1e-5);
            CHECK_NEAR(v[6], 7.0 / 3.0 + 3.794583033739465, 1e-5);
        } else if (strcmp(r.cell[k], "one") == 0) {
            CHECK_EQ_INT((int)v[1], 1);
            CHECK_NEAR(v[2], 5.0, 0);
            CHECK(isnan(v[3]) && isnan(v[4]) && isnan(v[5]) && isnan(v[6]));
        } else {
            double n = v[1];
            double t = v[4] * sqrt(n) / v[3], want = core_t_quantile(0.975, n - 1);
            CHECK_NEAR(t / want, 1.0, 2e-6);
            CHECK_NEAR(v[6] - v[5], 2 * v[4], 1e-12);
        }
    }
    io_store_close(st);
}

TEST(synthetic_run_is_deterministic_and_writes_hdf5_and_result)
{
    const char *path =
        write_job("one.yaml", "study: one\ntype: synthetic\n"
                              "synthetic: {duration: 0, particles: 50, frames: 3}\n");
    sched_plan *p = load(path);
    if (!p)
        return;
    char dir[1024], res[1024], h5[1024], xdmf[1024];
    snprintf(dir, sizeof dir, "%s/results", th_tmp_dir());
    core_error e;
    core_error_clear(&e);
    CHECK_EQ_INT(sched_run_one(p, 0, dir, &e), CORE_OK);
    sched_run_path(dir, "one", sched_plan_run_id(p, 0), ".result", res, sizeof res);
    sched_run_path(dir, "one", sched_plan_run_id(p, 0), ".h5", h5, sizeof h5);
    sched_run_path(dir, "one", sched_plan_run_id(p, 0), ".xdmf", xdmf, sizeof xdmf);
    CHECK(access(h5, R_OK) == 0);
    CHECK(access(xdmf, R_OK) == 0);
    sched_result a, b;
    CHECK_EQ_INT(sched_result_read(res, &a, &e), 0);
    CHECK_EQ_INT(sched_run_one(p, 0, dir, &e), CORE_OK);
    CHECK_EQ_INT(sched_result_read(res, &b, &e), 0);
    CHECK_STR(a.status, "done");
    CHECK(a.nmetrics >= 5 && a.nmetrics == b.nmetrics);
    for (size_t i = 0; i < a.nmetrics && i < b.nmetrics; i++)
        CHECK(memcmp(&a.metrics[i].value, &b.metrics[i].value, sizeof(double)) == 0);
    CHECK_EQ_INT(a.particles, 50);
    sched_result_free(&a);
    sched_result_free(&b);
    sched_plan_free(p);
}

static int metric(const sched_result *r, const char *name, double *v)
{
    for (size_t i = 0; i < r->nmetrics; i++)
        if (strcmp(r->metrics[i].name, name) == 0) {
            *v = r->metrics[i].value;
            return 1;
        }
    return 0;
}

/* The criteria job is psd_assess, as `suffsim criteria` is: Sherard, and
 * C_H,Exp from the SFT columns and a field volume (eqs. 5.6, 5.7), which the
 * job used to skip. */
TEST(criteria_job_records_sherard_and_ch_exp_from_sft_columns_and_volume)
{
    char text[2048];
    snprintf(text, sizeof text,
             "study: cols\ntype: criteria\npsd: {file: %s/jobs/soils/psd1.yaml}\n"
             "experimental_homogeneity:\n"
             "  srt_heights: [15.20, 19.70, 20.55, 21.70, 21.50, 21.90, 21.70]\n"
             "  asl_heights: [15.20, 21.36, 22.28, 24.93, 25.10, 25.14, 26.7]\n"
             "  srt_at: 4\n  asl_at: 5\n  field_volume: 2785.7\n",
             th_source_dir());
    sched_plan *p = load(write_job("cols.yaml", text));
    if (!p)
        return;
    char dir[1024], res[1024];
    snprintf(dir, sizeof dir, "%s/cols", th_tmp_dir());
    core_error e;
    core_error_clear(&e);
    CHECK_EQ_INT(sched_run_one(p, 0, dir, &e), CORE_OK);
    sched_run_path(dir, "cols", sched_plan_run_id(p, 0), ".result", res, sizeof res);
    sched_result r;
    CHECK_EQ_INT(sched_result_read(res, &r, &e), 0);
    /* PSD1: D_max 25 mm = 2.5 cm; h_field = 4 V / (25 pi D_max^2), read
     * heights 21.70 (SRT at F1..4) and 25.10 (ALS at F1..5). */
    double h = 4.0 * 2785.7 / (25.0 * M_PI * 2.5 * 2.5), v = -1.0;
    CHECK(metric(&r, "ch_exp", &v));
    CHECK_NEAR(v, (25.10 - h) / (25.10 - 21.70), 1e-12);
    CHECK(metric(&r, "sherard.verdict", &v));
    CHECK_NEAR(v, PSD_UNSTABLE, 0); /* Table 1.1: PSD1 is U by Sherard */
    char soil[1024];
    snprintf(soil, sizeof soil, "%s/jobs/soils/psd1.yaml", th_source_dir());
    io_doc *doc = NULL;
    io_doc_kind kind;
    core_errlist errs;
    core_errlist_init(&errs);
    CHECK_EQ_INT(io_load_document(soil, &doc, &kind, &errs), CORE_OK);
    psd s;
    psd_sherard_result sh;
    CHECK_EQ_INT(io_psd_read(doc, io_doc_root(doc), "", &s, NULL, &errs), CORE_OK);
    psd_sherard(&s, 1.0, &sh);
    CHECK(metric(&r, "sherard.d15c_over_d85f", &v));
    CHECK_NEAR(v, sh.ratio, 0);
    io_doc_free(doc);
    core_errlist_free(&errs);
    sched_result_free(&r);
    sched_plan_free(p);
}

/* The job reads criteria.packing_model.washout_limit as the command does:
 * PSD3's suffusive F6 is 2.3 % of the mass, marginal under the default 3 %,
 * unstable with the limit off. */
TEST(criteria_job_applies_the_washout_limit_of_the_job)
{
    static const char *limits[2] = {"", "criteria: {packing_model: {washout_limit: 0}}\n"};
    static const double want[2] = {PSD_MARGINAL, PSD_UNSTABLE};
    for (int k = 0; k < 2; k++) {
        char text[1024], name[32], dir[1024], res[1024];
        snprintf(text, sizeof text,
                 "study: w%d\ntype: criteria\npsd: {file: %s/jobs/soils/psd3.yaml}\n%s", k,
                 th_source_dir(), limits[k]);
        snprintf(name, sizeof name, "w%d.yaml", k);
        sched_plan *p = load(write_job(name, text));
        if (!p)
            return;
        snprintf(dir, sizeof dir, "%s/w", th_tmp_dir());
        core_error e;
        core_error_clear(&e);
        CHECK_EQ_INT(sched_run_one(p, 0, dir, &e), CORE_OK);
        sched_run_path(dir, sched_plan_study(p), sched_plan_run_id(p, 0), ".result", res,
                       sizeof res);
        sched_result r;
        double v = -1;
        CHECK_EQ_INT(sched_result_read(res, &r, &e), 0);
        CHECK(metric(&r, "packing_model.verdict", &v));
        CHECK_NEAR(v, want[k], 0);
        CHECK(metric(&r, "packing_model.suffusive_mass", &v));
        CHECK_NEAR(v, 2.3, 1e-9);
        sched_result_free(&r);
        sched_plan_free(p);
    }
}

TEST(criteria_job_records_packing_model_verdict_and_fraction_rows)
{
    char buf[1024];
    sched_plan *p = load(example("criteria-sweep.yaml", buf, sizeof buf));
    if (!p)
        return;
    CHECK_EQ_INT(sched_plan_count(p), 6);
    char dir[1024], res[1024];
    snprintf(dir, sizeof dir, "%s/cres", th_tmp_dir());
    core_error e;
    core_error_clear(&e);
    CHECK_EQ_INT(sched_run_one(p, 3, dir, &e), CORE_OK); /* W = 5 D_max, 3 rows: the thesis's */
    sched_run_path(dir, sched_plan_study(p), sched_plan_run_id(p, 3), ".result", res, sizeof res);
    sched_result r;
    CHECK_EQ_INT(sched_result_read(res, &r, &e), 0);
    int seen = 0;
    for (size_t i = 0; i < r.nmetrics; i++)
        if (strcmp(r.metrics[i].name, "packing_model.verdict") == 0) {
            seen = 1;
            /* PSD1 is unstable by the packing model (thesis Table 6.1). */
            CHECK_NEAR(r.metrics[i].value, 2, 0);
            CHECK_STR(r.metrics[i].unit, "verdict");
        }
    CHECK(seen);
    CHECK_EQ_INT(r.ncells, 8 * 7);
    sched_result_free(&r);
    sched_plan_free(p);
}
