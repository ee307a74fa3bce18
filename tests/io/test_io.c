/*
 * test_io.c - YAML documents (positions, scalars, anchors, merge keys,
 * limits), JSON Schema validation (every error located, unknown keys,
 * alternatives, defaults), the JSON writer and run files read back
 * (io_h5run_read_frame).
 */
#include "harness.h"
#include "io.h"

#include <stdlib.h>

static io_doc *parse(const char *text, core_errlist *errs)
{
    io_doc *doc = NULL;
    core_errlist_init(errs);
    io_yaml_load_string("t.yaml", text, strlen(text), &doc, errs);
    return doc;
}

TEST(nodes_carry_line_and_column)
{
    core_errlist errs;
    io_doc *doc = parse("a: 1\nb:\n  - x\n  - {c: 2.5}\n", &errs);
    CHECK(doc != NULL);
    io_node *c = io_path_get(io_doc_root(doc), "b[1].c");
    CHECK(c && c->kind == IO_FLOAT && c->num == 2.5);
    if (!c)
        return; /* CHECK records the failure and goes on: the checks below read c */
    CHECK_EQ_INT(c->line, 4);
    CHECK_EQ_INT(c->column, 9);
    io_node *x = io_path_get(io_doc_root(doc), "b[0]");
    CHECK(x && x->kind == IO_STRING && x->line == 3 && x->column == 5);
    io_doc_free(doc);
    core_errlist_free(&errs);
}

TEST(plain_scalars_follow_the_yaml_1_2_core_schema)
{
    core_errlist errs;
    io_doc *doc = parse("i: 42\nh: 0x1f\nf: 1.5e3\nn: ~\nt: true\ns: '42'\nw: yes\ninf: .inf\n"
                        "neg: -7\ne: \n",
                        &errs);
    io_node *r = io_doc_root(doc);
    CHECK(io_map_get(r, "i")->kind == IO_INT && io_map_get(r, "i")->ival == 42);
    CHECK(io_map_get(r, "h")->kind == IO_INT && io_map_get(r, "h")->ival == 31);
    CHECK(io_map_get(r, "f")->kind == IO_FLOAT && io_map_get(r, "f")->num == 1500.0);
    CHECK(io_map_get(r, "n")->kind == IO_NULL);
    CHECK(io_map_get(r, "e")->kind == IO_NULL);
    CHECK(io_map_get(r, "t")->kind == IO_BOOL && io_map_get(r, "t")->bval);
    CHECK(io_map_get(r, "s")->kind == IO_STRING); /* quoted: always a string */
    CHECK(io_map_get(r, "w")->kind == IO_STRING); /* YAML 1.1's yes is not a bool in 1.2 */
    CHECK(io_map_get(r, "inf")->kind == IO_FLOAT && isinf(io_map_get(r, "inf")->num));
    CHECK(io_map_get(r, "neg")->ival == -7);
    io_doc_free(doc);
    core_errlist_free(&errs);
}

TEST(anchors_aliases_and_merge_keys_work)
{
    core_errlist errs;
    io_doc *doc = parse("base: &b {x: 1, y: 2}\n"
                        "list: &l [1, 2, 3]\n"
                        "m:\n  <<: *b\n  y: 5\n  z: *l\n"
                        "n:\n  <<: [*b, {w: 9, x: 7}]\n",
                        &errs);
    CHECK(doc != NULL);
    io_node *r = io_doc_root(doc);
    CHECK_EQ_INT(io_num(io_path_get(r, "m.x"), 0), 1);
    CHECK_EQ_INT(io_num(io_path_get(r, "m.y"), 0), 5); /* explicit key wins */
    CHECK_EQ_INT(io_num(io_path_get(r, "m.z[2]"), 0), 3);
    CHECK_EQ_INT(io_num(io_path_get(r, "n.x"), 0), 1); /* first merged mapping wins */
    CHECK_EQ_INT(io_num(io_path_get(r, "n.w"), 0), 9);
    CHECK_EQ_INT(io_map_get(r, "m")->count, 3);
    io_doc_free(doc);
    core_errlist_free(&errs);
}

TEST(bad_documents_give_located_errors)
{
    static const struct {
        const char *text;
        const char *msg;
        int line;
    } cases[] = {
        {"a: 1\na: 2\n", "duplicate key 'a'", 2},
        {"a: *nope\n", "refers to no anchor", 1},
        {"a: [1, 2\n", "not valid YAML", 2},
        {"a: 1\n---\nb: 2\n", "second YAML document", 2},
        {"", "empty", 0},
        {"# only a comment\n", "empty", 0},
        {"a: \xc3\x28\n", "invalid UTF-8", 1},
        {"<<: 5\n", "merge key", 1},
    };
    for (size_t i = 0; i < sizeof cases / sizeof *cases; i++) {
        core_errlist errs;
        io_doc *doc = parse(cases[i].text, &errs);
        CHECK_MSG(doc == NULL, "case %zu parsed", i);
        CHECK_MSG(errs.count == 1, "case %zu: %zu errors", i, errs.count);
        if (errs.count) {
            CHECK_CONTAINS(errs.items[0].msg, cases[i].msg);
            CHECK_EQ_INT(errs.items[0].line, cases[i].line);
            CHECK_STR(errs.items[0].file, "t.yaml");
        }
        core_errlist_free(&errs);
    }
}

TEST(deep_nesting_and_alias_bombs_stay_bounded)
{
    core_buf b;
    core_buf_init(&b);
    core_buf_puts(&b, "a: ");
    for (int i = 0; i < 5000; i++)
        core_buf_puts(&b, "[");
    for (int i = 0; i < 5000; i++)
        core_buf_puts(&b, "]");
    core_errlist errs;
    io_doc *doc = parse(b.data, &errs);
    CHECK(doc == NULL);
    CHECK(errs.count == 1 && strstr(errs.items[0].msg, "nesting deeper"));
    core_errlist_free(&errs);
    core_buf_free(&b);
    /* "Billion laughs": aliases share nodes, so this stays tiny. */
    doc = parse("a: &a [x, x, x, x, x, x, x, x, x, x]\nb: &b [*a, *a, *a, *a, *a, *a, *a, *a]\n"
                "c: &c [*b, *b, *b, *b, *b, *b, *b, *b]\nd: &d [*c, *c, *c, *c, *c, *c, *c, *c]\n",
                &errs);
    CHECK(doc != NULL);
    io_doc_free(doc);
    core_errlist_free(&errs);
}

static int validate_file(const char *rel, core_errlist *errs)
{
    char path[1024];
    io_doc *doc = NULL;
    io_doc_kind kind;
    snprintf(path, sizeof path, "%s/%s", th_source_dir(), rel);
    core_errlist_init(errs);
    int rc = io_load_document(path, &doc, &kind, errs);
    io_doc_free(doc);
    return rc;
}

TEST(three_mistakes_give_three_located_errors)
{
    core_errlist errs;
    CHECK(validate_file("tests/data/three-mistakes.yaml", &errs) == CORE_EINVAL);
    CHECK_EQ_INT(errs.count, 3);
    if (errs.count == 3) {
        CHECK_STR(errs.items[0].path, "psd.fractions[3].mass");
        CHECK_EQ_INT(errs.items[0].line, 11);
        CHECK_EQ_INT(errs.items[0].column, 20);
        CHECK_CONTAINS(errs.items[0].msg, "expected a finite number");
        CHECK_CONTAINS(errs.items[0].msg, "found the string \"ten\"");
        CHECK_STR(errs.items[1].path, "criteria.packing_model.rev_widht_dmax");
        CHECK_EQ_INT(errs.items[1].line, 14);
        CHECK_EQ_INT(errs.items[1].column, 5);
        CHECK_CONTAINS(errs.items[1].msg, "did you mean 'rev_width_dmax'");
        CHECK_STR(errs.items[2].path, "seed");
        CHECK_EQ_INT(errs.items[2].line, 15);
        CHECK_CONTAINS(errs.items[2].msg, ">= 0");
        CHECK_CONTAINS(errs.items[2].msg, "found -3");
        CHECK_CONTAINS(errs.items[0].file, "three-mistakes.yaml");
    }
    core_errlist_free(&errs);
}

TEST(every_soil_of_the_library_and_the_valid_job_validate)
{
    static const char *files[] = {"jobs/soils/psd1.yaml",   "jobs/soils/psd1-9.yaml",
                                  "jobs/soils/psd2.yaml",   "jobs/soils/psd3.yaml",
                                  "jobs/soils/fuller.yaml", "tests/data/valid-job.yaml"};
    for (size_t i = 0; i < sizeof files / sizeof *files; i++) {
        core_errlist errs;
        int rc = validate_file(files[i], &errs);
        CHECK_MSG(rc == CORE_OK && errs.count == 0, "%s: %s", files[i],
                  errs.count ? errs.items[0].msg : "");
        core_errlist_free(&errs);
    }
}

static int validate_text(const char *schema_name, const char *text, core_errlist *errs)
{
    io_schema *s = NULL;
    core_error e;
    core_errlist pe;
    io_doc *doc = parse(text, &pe);
    core_errlist_free(&pe);
    core_errlist_init(errs);
    CHECK(io_schema_load(schema_name, &s, &e) == CORE_OK);
    int n = io_schema_validate(s, doc, io_doc_root(doc), "", errs);
    io_schema_free(s);
    io_doc_free(doc);
    return n;
}

TEST(alternatives_report_the_branch_the_author_meant)
{
    core_errlist errs;
    /* A fraction with both d and range matches both branches of its oneOf. */
    int n = validate_text("psd", "fractions:\n  - {d: 2, range: [1, 2], mass: 100}\n", &errs);
    CHECK_EQ_INT(n, 1);
    if (errs.count)
        CHECK_CONTAINS(errs.items[0].msg, "exactly one");
    core_errlist_free(&errs);
    /* Neither fractions nor curve nor file: the message lists the forms. */
    n = validate_text("psd", "name: x\n", &errs);
    CHECK_EQ_INT(n, 1);
    if (errs.count) {
        CHECK_CONTAINS(errs.items[0].msg, "fractions");
        CHECK_CONTAINS(errs.items[0].msg, "curve");
    }
    core_errlist_free(&errs);
    /* An enum typo gets a suggestion. */
    n = validate_text("job", "study: s\ntype: critera\npsd: {file: x.yaml}\n", &errs);
    CHECK(n >= 1);
    int saw = 0;
    for (size_t i = 0; i < errs.count; i++)
        saw |= strstr(errs.items[i].msg, "did you mean 'criteria'") != NULL;
    CHECK(saw);
    core_errlist_free(&errs);
}

TEST(missing_required_keys_are_named)
{
    core_errlist errs;
    int n = validate_text("psd", "fractions:\n  - {d: 2}\n", &errs);
    CHECK_EQ_INT(n, 1);
    if (errs.count) {
        CHECK_CONTAINS(errs.items[0].msg, "missing required key 'mass'");
        CHECK_STR(errs.items[0].path, "fractions[0]");
        CHECK_EQ_INT(errs.items[0].line, 2);
    }
    core_errlist_free(&errs);
}

TEST(defaults_are_filled_in_and_marked)
{
    core_errlist errs;
    io_schema *s = NULL;
    core_error e;
    io_doc *doc = parse("study: s\ntype: criteria\npsd:\n  fractions: [{d: 1, mass: 100}]\n"
                        "criteria: {packing_model: {}}\n",
                        &errs);
    CHECK(io_schema_load("job", &s, &e) == CORE_OK);
    CHECK(io_schema_apply_defaults(s, doc, io_doc_root(doc)) == CORE_OK);
    io_node *r = io_doc_root(doc);
    io_node *seed = io_map_get(r, "seed");
    CHECK(seed && seed->kind == IO_INT && seed->ival == 1 && seed->defaulted);
    CHECK_NEAR(io_num(io_path_get(r, "criteria.packing_model.rows"), 0), 3, 0);
    CHECK_NEAR(io_num(io_path_get(r, "psd.density"), 0), 2650, 0);
    CHECK_EQ_INT(io_schema_validate(s, doc, r, "", &errs), 0);
    io_schema_free(s);
    io_doc_free(doc);
    core_errlist_free(&errs);
}

TEST(semantic_psd_errors_point_at_the_fraction)
{
    core_errlist errs;
    io_doc *doc =
        parse("fractions:\n  - {d: 10, mass: 60}\n  - {range: [5, 12], mass: 30}\n", &errs);
    psd p;
    CHECK(io_psd_read(doc, io_doc_root(doc), "", &p, NULL, &errs) == CORE_EINVAL);
    int saw_overlap = 0, saw_sum = 0;
    for (size_t i = 0; i < errs.count; i++) {
        if (strcmp(errs.items[i].path, "fractions[1].range") == 0 && errs.items[i].line == 3)
            saw_overlap = 1;
        if (strstr(errs.items[i].msg, "sum to 90"))
            saw_sum = 1;
    }
    CHECK(saw_overlap);
    CHECK(saw_sum);
    io_doc_free(doc);
    core_errlist_free(&errs);
}

TEST(json_writer_escapes_and_nests)
{
    core_buf b;
    io_json j;
    core_buf_init(&b);
    io_json_init(&j, &b, 0);
    io_json_begin_object(&j);
    io_json_key(&j, "s");
    io_json_string(&j, "a\"b\\c\n\x01");
    io_json_key(&j, "a");
    io_json_begin_array(&j);
    io_json_number(&j, 0.1);
    io_json_number(&j, NAN);
    io_json_int(&j, -3);
    io_json_bool(&j, 1);
    io_json_end_array(&j);
    io_json_key(&j, "e");
    io_json_begin_object(&j);
    io_json_end_object(&j);
    io_json_end_object(&j);
    CHECK_STR(b.data, "{\"s\":\"a\\\"b\\\\c\\n\\u0001\",\"a\":[0.1,null,-3,true],\"e\":{}}");
    core_buf_free(&b);
}

TEST(canonical_json_ignores_key_order_and_number_spelling)
{
    core_errlist e1, e2;
    io_doc *a = parse("b: 1.0\na: {y: [1, 2], x: 'q'}\n", &e1);
    io_doc *b = parse("a: {x: q, y: [1.0, 2e0]}\nb: 1\n", &e2);
    core_buf ca, cb;
    core_buf_init(&ca);
    core_buf_init(&cb);
    CHECK(io_json_canonical(io_doc_root(a), &ca) == CORE_OK);
    CHECK(io_json_canonical(io_doc_root(b), &cb) == CORE_OK);
    CHECK_STR(ca.data, cb.data);
    CHECK_STR(ca.data, "{\"a\":{\"x\":\"q\",\"y\":[1,2]},\"b\":1}");
    core_buf_free(&ca);
    core_buf_free(&cb);
    io_doc_free(a);
    io_doc_free(b);
    core_errlist_free(&e1);
    core_errlist_free(&e2);
}

TEST(schemas_use_only_supported_keywords_and_load)
{
    static const char *names[] = {"job", "psd"};
    for (size_t i = 0; i < 2; i++) {
        io_schema *s = NULL;
        core_error e;
        core_error_clear(&e);
        CHECK_MSG(io_schema_load(names[i], &s, &e) == CORE_OK, "%s: %s", names[i], e.msg);
        io_schema_free(s);
    }
}

TEST(allocation_failures_while_parsing_are_clean)
{
    /* Fail every allocation in turn: each must end in an error, never a
     * crash or a leak (valgrind/ASan runs check the latter). */
    const char *text = "study: s\ntype: criteria\nm: &m {a: 1}\nn: {<<: *m, b: [1, 2]}\n";
    for (long k = 0; k < 400; k++) {
        core_errlist errs;
        io_doc *doc = NULL;
        core_errlist_init(&errs);
        core_mem_fail_after(k);
        int rc = io_yaml_load_string("t.yaml", text, strlen(text), &doc, &errs);
        core_mem_fail_after(-1);
        if (rc == CORE_OK) {
            CHECK(doc != NULL);
            io_doc_free(doc);
            core_errlist_free(&errs);
            break;
        }
        CHECK(doc == NULL);
        core_errlist_free(&errs);
    }
}

/* ---- run files read back (h5read.c) -------------------------------------------- */

/* A run file of two frames of n spheres (the second moved by 1 m in x), with
 * the run's parameters; 0 when written. */
static int write_run_file(const char *path, size_t n)
{
    double *pos = calloc(3 * n, sizeof *pos), *r = calloc(n, sizeof *r);
    int *frac = calloc(n, sizeof *frac);
    core_error e;
    io_h5run *h = NULL;
    int rc = pos && r && frac ? io_h5run_create(path, &h, &e) : CORE_ENOMEM;
    for (size_t i = 0; i < n; i++) {
        pos[3 * i] = 0.01 * (double)i;
        pos[3 * i + 1] = 0.02;
        pos[3 * i + 2] = 0.03 + 1e-3 * (double)i;
        r[i] = 0.004 + 1e-4 * (double)i;
        frac[i] = (int)(i % 3);
    }
    if (!rc)
        rc = io_h5run_attr(h, "run_id", "0123456789abcdef", &e);
    if (!rc)
        rc = io_h5run_attr(h, "parameters", "{\"type\":\"synthetic\",\"seed\":3}", &e);
    if (!rc)
        rc = io_h5run_frame(h, 0.5, n, pos, r, frac, NULL, NULL, &e);
    for (size_t i = 0; i < n; i++)
        pos[3 * i] += 1.0;
    if (!rc)
        rc = io_h5run_frame(h, 1.5, n, pos, r, frac, NULL, NULL, &e);
    if (!rc)
        rc = io_h5run_commit(h, &e);
    else if (h)
        io_h5run_abort(h);
    free(pos);
    free(r);
    free(frac);
    return rc;
}

static int write_bytes(const char *path, const void *data, size_t len)
{
    FILE *f = fopen(path, "wb");
    if (!f)
        return -1;
    size_t put = fwrite(data, 1, len, f);
    return (fclose(f) != 0 || put != len) ? -1 : 0;
}

TEST(h5run_read_frame_reads_the_frames_the_writer_wrote)
{
    char path[1200];
    snprintf(path, sizeof path, "%s/run.h5", th_tmp_dir());
    CHECK(write_run_file(path, 5) == CORE_OK);
    io_h5frame f;
    core_error e;
    core_error_clear(&e);
    /* -1 is the last frame */
    CHECK_MSG(io_h5run_read_frame(path, -1, &f, &e) == CORE_OK, "%s", e.msg);
    CHECK(f.n == 5);
    CHECK_EQ_INT((int)f.index, 1);
    CHECK_EQ_INT((int)f.nframes, 2);
    CHECK_STR(f.name, "/frames/000001");
    CHECK(f.time == 1.5);
    CHECK(f.has_fraction);
    for (size_t i = 0; f.position && i < f.n; i++) {
        CHECK(f.position[3 * i] == 0.01 * (double)i + 1.0);
        CHECK(f.position[3 * i + 2] == 0.03 + 1e-3 * (double)i);
        CHECK(f.radius[i] == 0.004 + 1e-4 * (double)i);
        CHECK_EQ_INT(f.fraction[i], (int)(i % 3)); /* 0-based, as stored */
    }
    CHECK(f.parameters && strcmp(f.parameters, "{\"type\":\"synthetic\",\"seed\":3}") == 0);
    io_h5frame_free(&f);
    CHECK(f.position == NULL && f.parameters == NULL && f.n == 0);
    CHECK_MSG(io_h5run_read_frame(path, 0, &f, &e) == CORE_OK, "%s", e.msg);
    CHECK(f.n == 5 && f.time == 0.5 && f.position && f.position[3] == 0.01);
    io_h5frame_free(&f);
    /* out of range: the file and /frames named, the frames it has said */
    CHECK_EQ_INT(io_h5run_read_frame(path, 2, &f, &e), CORE_ERANGE);
    char buf[2048];
    core_error_format(&e, buf, sizeof buf);
    CHECK_CONTAINS(buf, "run.h5: /frames: frame 2 is out of range: the file has 2 frames (0..1)");
    CHECK(f.position == NULL && f.n == 0);
    CHECK_EQ_INT(io_h5run_read_frame(path, -2, &f, &e), CORE_ERANGE);
}

TEST(h5run_read_frame_refuses_missing_foreign_and_truncated_files)
{
    char path[1200], bad[1300], buf[2048];
    snprintf(path, sizeof path, "%s/run.h5", th_tmp_dir());
    CHECK(write_run_file(path, 40) == CORE_OK);
    io_h5frame f;
    core_error e;
    core_error_clear(&e);
    snprintf(bad, sizeof bad, "%s/missing.h5", th_tmp_dir());
    CHECK_EQ_INT(io_h5run_read_frame(bad, -1, &f, &e), CORE_EIO);
    CHECK_CONTAINS(core_error_format(&e, buf, sizeof buf), "missing.h5: cannot read");
    /* not an HDF5 file */
    snprintf(bad, sizeof bad, "%s/text.h5", th_tmp_dir());
    CHECK(write_bytes(bad, "0 0 0 1\n", 8) == 0);
    CHECK_EQ_INT(io_h5run_read_frame(bad, -1, &f, &e), CORE_EINVAL);
    CHECK_CONTAINS(core_error_format(&e, buf, sizeof buf), "text.h5: not an HDF5 file");
    /* the run file cut at every 1/16 of its length, and bytes of its body
     * overwritten: each an error naming the file (or, where the damage
     * missed what is read, the frame), never a crash or a leak */
    char *data = NULL;
    size_t len = 0;
    CHECK(io_read_file(path, (size_t)1 << 24, &data, &len, &e) == CORE_OK);
    snprintf(bad, sizeof bad, "%s/cut.h5", th_tmp_dir());
    for (int k = 0; data && k < 16; k++) {
        CHECK(write_bytes(bad, data, len * (size_t)k / 16) == 0);
        int rc = io_h5run_read_frame(bad, -1, &f, &e);
        CHECK_MSG(rc == CORE_EINVAL, "cut at %d/16: rc %d", k, rc);
        core_error_format(&e, buf, sizeof buf);
        CHECK_MSG(strncmp(buf, bad, strlen(bad)) == 0, "%s", buf); /* the file named first */
        CHECK(f.position == NULL);
    }
    snprintf(bad, sizeof bad, "%s/damaged.h5", th_tmp_dir());
    srand(7);
    for (int k = 0; data && k < 40; k++) {
        char *copy = malloc(len);
        CHECK(copy != NULL);
        if (!copy)
            break;
        memcpy(copy, data, len);
        for (int b = 0; b < 8; b++)
            copy[(size_t)rand() % len] = (char)(rand() & 0xff);
        CHECK(write_bytes(bad, copy, len) == 0);
        free(copy);
        int rc = io_h5run_read_frame(bad, -1, &f, &e);
        if (rc == CORE_OK) {
            CHECK(f.n == 40 && f.position && f.radius && f.fraction);
            io_h5frame_free(&f);
        } else {
            CHECK_MSG(rc == CORE_EINVAL || rc == CORE_ERANGE, "damage %d: rc %d", k, rc);
            core_error_format(&e, buf, sizeof buf);
            CHECK_MSG(strncmp(buf, bad, strlen(bad)) == 0, "%s", buf);
        }
    }
    core_free(data);
}
