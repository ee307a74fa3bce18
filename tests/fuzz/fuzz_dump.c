/*
 * fuzz_dump.c - libFuzzer target for the packing readers of the analysis
 * (src/analysis/packing.c): LIGGGHTS/LAMMPS text dumps and "x y z r
 * [fraction]" lists.  The input is handed over as the exact buffer, not
 * NUL-terminated, so a reader that looks past its length is caught.
 */
#include "fuzz_common.h"

#include "analysis.h"

#include <math.h>
#include <string.h>

static void check(const an_packing *p)
{
    if (p->n == 0)
        abort(); /* a successful read has spheres */
    for (size_t i = 0; i < p->n; i++)
        if (!(p->r[i] > 0) || !isfinite(p->x[i]) || p->fraction[i] < 0 || p->fraction[i] >= 64)
            abort();
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    char *buf = malloc(size ? size : 1); /* exactly size bytes, no terminator */
    if (!buf)
        return 0;
    memcpy(buf, data, size);
    core_error e;
    an_packing p;
    core_error_clear(&e);
    if (an_packing_parse_dump(buf, size, 1e-3, &p, &e) == CORE_OK) {
        check(&p);
        an_packing_free(&p);
    } else if (!e.msg[0]) {
        abort();
    }
    core_error_clear(&e);
    if (an_packing_parse_xyzr(buf, size, 1.0, &p, &e) == CORE_OK) {
        check(&p);
        an_packing_free(&p);
    } else if (!e.msg[0]) {
        abort();
    }
    free(buf);
    return 0;
}
