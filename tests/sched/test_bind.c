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

static const char *const kTables[] = {"material", "stress", "pour", "sections", "mfba"};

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
    "output.dump",                 /* the sink writes the dump */
    "measure.sections.fractions",  /* an array: sec_open */
    "measure.sections.sides_dmax", /* an array: sections_at_sides */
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

TEST(every_key_of_the_mfba_block_is_read_by_its_table)
{
    const io_schema *s = schema();
    if (!s)
        return;
    int missing = 0;
    walk(s, "mfba", &missing);
    CHECK_EQ_INT(missing, 0);
    /* an empty mfba job binds the schema's defaults, in the job file's units
     * where run() converts them (box in D_max, pressure kPa -> Pa) */
    core_errlist errs;
    core_errlist_init(&errs);
    io_doc *doc = NULL;
    const char *text = "study: x\ntype: mfba\n";
    CHECK(io_yaml_load_string("t", text, strlen(text), &doc, &errs) == CORE_OK);
    size_t n;
    const jb_param *t = jd_param_table("mfba", &n);
    pack_mfba_options o = PACK_MFBA_OPTIONS_INIT;
    core_error e;
    CHECK(jb_bind(io_doc_root(doc), t, n, &o, &e) == CORE_OK);
    CHECK_NEAR(o.box_side, 4.0, 0);
    CHECK_NEAR(o.target_pressure, 1e7, 0); /* 10 MPa, the thesis's */
    CHECK_NEAR(o.insertion_fraction, 0.35, 0);
    CHECK_NEAR(o.target_fraction, 0.65, 0);
    CHECK(o.grow_every == 1000);
    CHECK_NEAR(o.relax_time, 5.0, 0);
    CHECK_NEAR(o.settle_speed, 1e-3, 0);
    io_doc_free(doc);
    core_errlist_free(&errs);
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

TEST(the_schema_lists_the_contact_laws_of_the_registry)
{
    const io_schema *s = schema();
    if (!s)
        return;
    const io_node *en = io_map_get(io_schema_node(s, "dem.contact_law"), "enum");
    size_t k = 0;
    for (const char *name; (name = dem_contact_law_name(k)) != NULL; k++)
        CHECK_MSG(en && k < en->count && strcmp(en->items[k]->str, name) == 0,
                  "dem.contact_law's enum lacks the registry's law %zu, %s", k, name);
    CHECK(k >= 2);
    CHECK(en && en->count == k);
}

static sched_plan *plan_of(const char *text)
{
    char path[1200];
    snprintf(path, sizeof path, "%s/job.yaml", th_tmp_dir());
    FILE *f = fopen(path, "w");
    CHECK(f != NULL);
    if (!f)
        return NULL;
    fputs(text, f);
    fclose(f);
    sched_plan *p = NULL;
    core_errlist errs;
    core_errlist_init(&errs);
    int rc = sched_plan_load(path, &p, &errs);
    CHECK_MSG(rc == CORE_OK, "plan: %s", errs.count ? errs.items[0].msg : "?");
    core_errlist_free(&errs);
    return p;
}

TEST(a_material_profile_fills_what_the_job_leaves_out)
{
    if (!schema())
        return;
    sched_plan *p = plan_of("study: p\ntype: pa\npsd: {fractions: [{d: 5, mass: 100}], "
                            "total_mass: 0.1}\ncontainer: {diameter: 50}\n"
                            "material: {profile: b1-scripts, youngs_modulus: 5.0e+7}\n");
    if (!p)
        return;
    const io_node *m = io_map_get(sched_plan_run_params(p, 0), "material");
    CHECK_NEAR(io_num(io_map_get(m, "youngs_modulus"), 0), 5e7, 0); /* the job's own */
    CHECK_NEAR(io_num(io_map_get(m, "restitution"), 0), 0.94, 0);   /* the profile's */
    CHECK_NEAR(io_num(io_map_get(m, "poisson"), 0), 0.2, 0);
    CHECK_NEAR(io_num(io_map_get(m, "cohesion_energy_density"), 0), 3e5, 0);
    CHECK_NEAR(io_num(io_map_get(m, "reference_youngs_modulus"), 0), 7e10, 0);
    CHECK_NEAR(io_num(io_map_get(m, "friction"), 0), 0.1, 0);
    sched_plan_free(p);
}

TEST(writing_a_default_or_leaving_out_its_block_is_the_same_run)
{
    if (!schema())
        return;
    const char *head = "study: p\ntype: pa\npsd: {fractions: [{d: 5, mass: 100}], "
                       "total_mass: 0.1}\ncontainer: {diameter: 50}\n";
    char a[1024], b[1024], c[1024];
    snprintf(a, sizeof a, "%s", head);
    snprintf(b, sizeof b, "%smeasure: {}\ndeposition: {method: cloud}\n", head);
    snprintf(c, sizeof c, "%smaterial: {youngs_modulus: 5.0e+7}\ncompaction: {stress: 0}\n", head);
    sched_plan *pa = plan_of(a), *pb = plan_of(b), *pc = plan_of(c);
    if (pa && pb && pc) {
        CHECK_STR(sched_plan_run_id(pa, 0), sched_plan_run_id(pb, 0));
        CHECK_STR(sched_plan_run_id(pa, 0), sched_plan_run_id(pc, 0));
        /* the defaults are in the parameters: sections on, the pour options */
        const io_node *r = sched_plan_run_params(pa, 0);
        CHECK(io_path_get(r, "measure.sections.enabled") &&
              io_path_get(r, "measure.sections.enabled")->bval);
        CHECK_STR(io_str(io_path_get(r, "deposition.method"), ""), "cloud");
        CHECK_NEAR(io_num(io_path_get(r, "deposition.stream.rate"), 0), 4.2, 0);
    }
    sched_plan_free(pa);
    sched_plan_free(pb);
    sched_plan_free(pc);
}

/* Issue 16: the same for the other poured types and for a measure block
 * written down to its sections: `measure: {}`, `measure: {sections: {}}`,
 * `measure: {sections: {enabled: true}}` and no measure block are one run,
 * with the sections on; switching them off is another run. */
TEST(measure_written_or_left_out_is_one_run_for_every_poured_type)
{
    if (!schema())
        return;
    static const char *const types[] = {"pa", "sft", "st"};
    static const char *const same[] = {"", "measure: {}\n", "measure: {sections: {}}\n",
                                       "measure: {sections: {enabled: true}}\n"};
    for (size_t t = 0; t < sizeof types / sizeof *types; t++) {
        char head[512], text[1024], first[SCHED_ID_LEN + 1] = "";
        snprintf(head, sizeof head,
                 "study: p\ntype: %s\npsd: {fractions: [{d: 5, mass: 60}, {d: 2, mass: 40}], "
                 "total_mass: 0.1}\ncontainer: {diameter: 50}\n%s",
                 types[t], strcmp(types[t], "st") == 0 ? "st: {case: ST-A1}\n" : "");
        for (size_t k = 0; k < sizeof same / sizeof *same; k++) {
            snprintf(text, sizeof text, "%s%s", head, same[k]);
            sched_plan *p = plan_of(text);
            if (!p)
                continue;
            const io_node *en =
                io_path_get(sched_plan_run_params(p, 0), "measure.sections.enabled");
            CHECK_MSG(en && en->bval, "%s, '%s': sections not on", types[t], same[k]);
            if (k == 0)
                snprintf(first, sizeof first, "%s", sched_plan_run_id(p, 0));
            else
                CHECK_MSG(strcmp(first, sched_plan_run_id(p, 0)) == 0,
                          "%s: '%s' changes the run id", types[t], same[k]);
            sched_plan_free(p);
        }
        snprintf(text, sizeof text, "%smeasure: {sections: {enabled: false}}\n", head);
        sched_plan *off = plan_of(text);
        if (off) {
            CHECK_MSG(strcmp(first, sched_plan_run_id(off, 0)) != 0,
                      "%s: sections off is the same run", types[t]);
            sched_plan_free(off);
        }
    }
}
