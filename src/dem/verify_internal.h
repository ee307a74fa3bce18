/*
 * verify_internal.h - the seam between the files of the verification suite
 * (verify.c: registry and impacts; verify_bulk.c: energy, column, pour,
 * extremes).
 */
#ifndef SUFFSIM_DEM_VERIFY_INTERNAL_H
#define SUFFSIM_DEM_VERIFY_INTERNAL_H

#include "dem.h"

typedef struct dem_verify_ctx {
    dem_verify_sink sink;
    void *ctx;
    int full; /* the longer variants of `suffsim verify` */
    int failed;
} dem_verify_ctx;

/* Emit one result: rel_err = |measured - theory| / |theory|, pass when <= tol. */
int dem_verify_emit(dem_verify_ctx *c, const char *name, const char *quantity, double measured,
                    double theory, double tol, const char *note);
/* Emit a result whose rel_err and pass the caller worked out. */
int dem_verify_emit_values(dem_verify_ctx *c, const char *name, const char *quantity,
                           double measured, double theory, double rel_err, double tol, int pass,
                           const char *note);
/* Emit a prepared result (pass already decided). */
int dem_verify_emit_result(dem_verify_ctx *c, dem_verify_result *r);
/* The LIGGGHTS damped Hertz oscillator from d = 0, d' = v0: duration,
 * restitution, integral of |F_n| and largest overlap. */
void dem_verify_oscillator(double Y, double reff, double meff, double e, double v0,
                           double *duration, double *e_out, double *int_abs_fn,
                           double *max_overlap);

int dem_verify_energy(dem_verify_ctx *c, core_error *err);
int dem_verify_column(dem_verify_ctx *c, core_error *err);
int dem_verify_pour(dem_verify_ctx *c, core_error *err);
int dem_verify_extremes(dem_verify_ctx *c, core_error *err);

#endif
