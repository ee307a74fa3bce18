/*
 * fuzz_yaml.c - libFuzzer target for the job-file front end: YAML parsing,
 * kind detection, JSON Schema validation, defaults, canonical JSON and the
 * PSD reader with its semantic checks.  Built as a fuzzer with
 * -DSUFFSIM_FUZZ=ON and clang; in every build it is also linked with
 * replay_main.c so that ctest replays the corpus and the kept regressions.
 */
#include "io.h"

#include <stdint.h>
#include <stdlib.h>

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

static io_schema *g_job, *g_psd;

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    core_error e;
    core_errlist errs;
    io_doc *doc = NULL;
    if (!g_job) {
        core_error_clear(&e);
        if (io_schema_load("job", &g_job, &e) || io_schema_load("psd", &g_psd, &e))
            abort(); /* the schemas must load: SUFFSIM_SCHEMA_DIR */
    }
    core_errlist_init(&errs);
    if (io_yaml_load_string("fuzz.yaml", (const char *)data, size, &doc, &errs) == CORE_OK) {
        io_node *root = io_doc_root(doc);
        int is_job = io_map_get(root, "study") || io_map_get(root, "type");
        io_schema *s = is_job ? g_job : g_psd;
        core_buf canon;
        core_buf_init(&canon);
        io_json_canonical(root, &canon);
        core_buf_free(&canon);
        if (io_schema_validate(s, doc, root, "", &errs) == 0 &&
            io_schema_apply_defaults(s, doc, root) == CORE_OK) {
            psd p;
            const io_node *pn = is_job ? io_map_get(root, "psd") : root;
            /* Includes would read arbitrary files: the reader of inline PSDs only. */
            if (pn && !io_map_get(pn, "file"))
                io_psd_read(doc, pn, "psd", &p, NULL, &errs);
        }
        io_doc_free(doc);
    }
    for (size_t i = 0; i < errs.count; i++) {
        char buf[2048];
        core_error_format(&errs.items[i], buf, sizeof buf);
    }
    core_errlist_free(&errs);
    return 0;
}
