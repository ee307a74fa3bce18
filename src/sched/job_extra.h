/*
 * job_extra.h - what the poured job types (pa, sft, st) share beyond
 * job_dem.h: the job-file hints added to an engine error.  Private to
 * src/sched.
 */
#ifndef SUFFSIM_SCHED_JOB_EXTRA_H
#define SUFFSIM_SCHED_JOB_EXTRA_H

#include "pack.h"
#include "sched_int.h"

/* ---- hints (job_hint.c) ------------------------------------------------------ */

/* When rc is the engine's "unstable: ..." error (CORE_EFAIL), append to
 * err's message what the job file can change: material.youngs_modulus with
 * the value at which the overlap seen would have stayed under the limit
 * (Hertz: overlap ~ E^(-2/5) under the same forces, so E (ratio / limit)^(5/2)),
 * dem.dt_fraction, dem.overlap_limit and the deposition.  The engine knows
 * no job file; this is where its error becomes the run's.  Returns rc. */
int jx_unstable_hint(const pack_pour_options *o, int rc, core_error *err);

/* E (Pa) at which an overlap of `ratio` of the smaller radius, seen at
 * youngs, would be `target` (both as fractions of the radius). */
double jx_youngs_for_overlap(double youngs, double ratio, double target);

/* ---- input checks (job_check.c) ------------------------------------------------ */

/* The checks a poured run makes before its first step (psd, its mass, the
 * container, the pour options), as located errors; what names the run for
 * the messages ("a pour").  *p: the run's psd (as simulated). */
int jx_check_poured(const sched_run_ctx *ctx, const char *what, psd *p, core_errlist *errs);

#endif
