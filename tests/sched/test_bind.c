/*
 * test_bind.c - the parameter tables of the DEM job types against the job
 * schema: every path a table names is in the schema with a default (or is
 * marked optional), every key of the blocks a poured job reads is bound by
 * a table or named as read elsewhere, binding an empty job gives the
 * schema's defaults in SI units, and the deposition methods of the schema
 * are those of pack's registry.
 */
#include "harness.h"
#include "io.h"
#include "job_dem.h"
#include "pack.h"
#include "sched_int.h"

#include <stdlib.h>

static const io_schema *schema(void)
{
    static char dir[1024];
    snprintf(dir, sizeof dir, "%s/schemas", th_source_dir());
    setenv("SUFFSIM_SCHEMA_DIR", dir, 1);
    core_error e;
    const io_schema *s = jb_schema(&e);
    CHECK_MSG(s != NULL, "schema: %s", e.msg);
    return s;
}

static const char *const kTables[] = {"material", "stress", "pour"};

static int bound(const char *path)
{
    for (size_t t = 0; t < sizeof kTables / sizeof *kTables; t++) {
        size_t n;
        const jb_param *p = jd_param_table(kTables[t], &n);
        for (size_t i = 0; i < n; i++)
            if (strcmp(p[i].path, path) == 0)
                return 1;
    }
    return 0;
}

TEST(bind_tables_name_schema_keys_with_defaults)
{
    const io_schema *s = schema();
    if (!s)
        return;
    for (size_t t = 0; t < sizeof kTables / sizeof *kTables; t++) {
        size_t n;
        const jb_param *p = jd_param_table(kTables[t], &n);
        CHECK(n > 0);
        for (size_t i = 0; i < n; i++) {
            CHECK_MSG(io_schema_node(s, p[i].path) != NULL, "%s: not in the schema", p[i].path);
            if (!(p[i].flags & JB_OPTIONAL))
                CHECK_MSG(io_schema_default(s, p[i].path) != NULL, "%s: no default", p[i].path);
        }
    }
}

/* Every key of the blocks pa, sft and st read: bound by a table, or read
 * elsewhere (said where). */
static const char *const kElsewhere[] = {
    "material.profile",   /* expanded into the material keys by the plan (profiles.c) */
    "container.diameter", /* jd_pour_options: one of the two */
    "container.diameter_dmax",
    "output.dump",      /* the sink writes the dump */
    "measure.sections", /* jd_sections */
    NULL,
};

static void walk(const io_schema *s, const char *prefix, int *missing)
{
    const io_node *node = io_schema_node(s, prefix);
    const io_node *props = io_map_get(node, "properties");
    for (size_t i = 0; props && i < props->count; i++) {
        char path[256];
        snprintf(path, sizeof path, "%s.%s", prefix, props->pairs[i].key->str);
        int other = 0;
        for (int k = 0; kElsewhere[k]; k++)
            other |= strcmp(kElsewhere[k], path) == 0;
        if (other)
            continue;
        if (io_map_get(io_schema_node(s, path), "properties")) {
            walk(s, path, missing);
            continue;
        }
        if (!bound(path)) {
            fprintf(stderr, "%s is read by no table\n", path);
            (*missing)++;
        }
    }
}

TEST(every_key_of_a_poured_job_is_read)
{
    const io_schema *s = schema();
    if (!s)
        return;
    static const char *const blocks[] = {"material",   "dem",     "container", "deposition",
                                         "compaction", "measure", "output"};
    int missing = 0;
    for (size_t b = 0; b < sizeof blocks / sizeof *blocks; b++) {
        CHECK_MSG(io_schema_node(s, blocks[b]) != NULL, "%s: no such block", blocks[b]);
        walk(s, blocks[b], &missing);
    }
    CHECK_EQ_INT(missing, 0);
}

TEST(an_empty_job_binds_to_the_schema_defaults_in_si_units)
{
    if (!schema())
        return;
    core_errlist errs;
    core_errlist_init(&errs);
    io_doc *doc = NULL;
    const char *text = "study: x\ntype: pa\n";
    CHECK(io_yaml_load_string("t", text, strlen(text), &doc, &errs) == CORE_OK);
    size_t n;
    const jb_param *t = jd_param_table("pour", &n);
    pack_pour_options o = PACK_POUR_OPTIONS_INIT;
    o.deposition.method = NULL;
    o.dt = 0.0;
    core_error e;
    CHECK(jb_bind(io_doc_root(doc), t, n, &o, &e) == CORE_OK);
    CHECK_STR(o.deposition.method, "cloud");
    CHECK_NEAR(o.deposition.stream.rate, 4.2, 1e-15);
    CHECK_NEAR(o.deposition.stream.region_height, 0.09, 1e-15); /* 90 mm */
    CHECK_NEAR(o.deposition.tube.radius, 0.034, 1e-15);
    CHECK_NEAR(o.deposition.pluviation.drop_height, 0.05, 1e-15);
    CHECK_EQ_INT(o.deposition.layers.count, 4);
    CHECK_STR(o.compaction.method, "stress");
    CHECK_NEAR(o.compaction.distance, 0.01, 1e-15);
    CHECK_NEAR(o.annp_gap, 0.002, 1e-15);
    CHECK_NEAR(o.settle_speed, 1e-3, 1e-15);
    CHECK(o.dt == 0.0);             /* optional: absent keeps "use dt_fraction" */
    CHECK_EQ_INT(o.no_rotation, 0); /* optional: absent is rotation on */
    io_doc_free(doc);
    core_errlist_free(&errs);
}

TEST(the_schema_lists_the_deposition_methods_of_the_registry)
{
    const io_schema *s = schema();
    if (!s)
        return;
    const io_node *en = io_map_get(io_schema_node(s, "deposition.method"), "enum");
    const io_node *el = io_map_get(io_schema_node(s, "deposition.layers.method"), "enum");
    const char *const *m = pack_deposition_methods();
    size_t k = 0, kl = 0;
    for (; m[k]; k++) {
        CHECK(en && k < en->count && strcmp(en->items[k]->str, m[k]) == 0);
        if (strcmp(m[k], "layers") == 0)
            continue;
        CHECK(el && kl < el->count && strcmp(el->items[kl]->str, m[k]) == 0);
        kl++;
    }
    CHECK(en && en->count == k);
    CHECK(el && el->count == kl);
}
