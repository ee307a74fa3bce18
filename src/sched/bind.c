/*
 * bind.c - job-file parameters bound into option structs by table: each
 * entry names the job-file path, the kind, where it goes (offsetof) and the
 * factor from the job file's unit to SI.  A value absent from the run's
 * parameters takes the schema's default: the schema is the only place
 * defaults are written (an entry the schema gives no default must say
 * JB_OPTIONAL, and keeps what the struct holds).  A path the schema does
 * not know is an error, so a typo in a table cannot silently read nothing
 * (test `bind_tables_match_the_schema`).
 */
#include "sched_int.h"

#include <string.h>

static io_schema *g_schema;

const io_schema *jb_schema(core_error *err)
{
    if (!g_schema && io_schema_load("job", &g_schema, err))
        return NULL;
    return g_schema;
}

int jb_bind(const io_node *params, const jb_param *t, size_t n, void *out, core_error *err)
{
    const io_schema *schema = jb_schema(err);
    if (!schema)
        return err->code ? err->code : CORE_EIO;
    unsigned char *base = out;
    for (size_t i = 0; i < n; i++) {
        const jb_param *e = &t[i];
        if (!io_schema_node(schema, e->path))
            return core_error_set(err, CORE_EINVAL,
                                  "internal: the parameter table names '%s', which the job "
                                  "schema does not have",
                                  e->path);
        const io_node *v = io_path_get(params, e->path);
        if (!v)
            v = io_schema_default(schema, e->path);
        if (!v) {
            if (e->flags & JB_OPTIONAL)
                continue;
            return core_error_set(err, CORE_EINVAL,
                                  "internal: '%s' has no schema default and is not optional",
                                  e->path);
        }
        void *dst = base + e->offset;
        double scale = e->scale != 0.0 ? e->scale : 1.0;
        switch (e->kind) {
        case JB_NUM:
            *(double *)dst = scale * io_num(v, 0.0);
            break;
        case JB_INT:
            *(int *)dst = (int)io_num(v, 0.0);
            break;
        case JB_U64:
            *(uint64_t *)dst = (uint64_t)io_num(v, 0.0);
            break;
        case JB_BOOL:
            *(int *)dst = v->kind == IO_BOOL ? v->bval != 0 : 0;
            break;
        case JB_NOT:
            *(int *)dst = v->kind == IO_BOOL ? v->bval == 0 : 0;
            break;
        case JB_STR:
            *(const char **)dst = io_str(v, NULL);
            break;
        }
    }
    return CORE_OK;
}
