/*
 * job_dem.h - what the DEM-based job types (pa, sft, mfba, lattice) share:
 * reading the material, engine, container and compaction blocks of a job
 * into pack options (with the stiffness scaling of stresses), sections and
 * C_H of a final packing into the sink (job_sections.c), its pore network
 * (job_csd.c), frames and time series (job_dem.c).  Private to src/sched.
 */
#ifndef SUFFSIM_SCHED_JOB_DEM_H
#define SUFFSIM_SCHED_JOB_DEM_H

#include "pack.h"
#include "sched.h"
#include "sched_int.h"

/* The job's psd block, and its total mass (kg: total_mass x mass_scale). */
int jd_read_psd(const sched_run_ctx *ctx, psd *p, double *mass_kg, core_error *err);
/* The material (the PSD's density; the SJKR energy density scaled by
 * (E / E_ref)^(2/3)) and the factor stresses are multiplied by: E / E_ref
 * for material.stresses keep_ratio, and for auto without gravity; 1 for
 * absolute and for auto under gravity (jd_pour_options may still scale a
 * plate stress whose overlap would be too large).  The metrics record both
 * the stress asked for and the one applied. */
int jd_read_material(const io_node *root, const psd *p, int gravity, dem_material *m,
                     double *stress_factor, core_error *err);
/* measure.sections' scalars and measure.csd's members, bound by one table
 * (jd_section_params).  measure.csd itself has no default (run ids): its
 * members take the schema's defaults whether or not it is there, and jd_csd
 * looks for the block. */
typedef struct jd_sec_params {
    int enabled, every_step, images, max_div;
    double spacing_dmax, px_per_dmax;
    const char *compat;
    int ch3d;               /* optional, no default (run ids): 0 when absent */
    int csd_skeleton;       /* measure.csd.skeleton: F1..Fk the skeleton, 0 every sphere */
    double csd_window_dmax; /* measure.csd.window_dmax */
} jd_sec_params;
int jd_section_params(const sched_run_ctx *ctx, jd_sec_params *sp, core_error *err);
/* The parameter tables ("material", "stress", "pour", "sections", "mfba"), for tests. */
const jb_param *jd_param_table(const char *name, size_t *n);
/* job_mfba.c's table, pack_mfba_options from the mfba, dem and output blocks. */
extern const jb_param jd_mfba_params[];
extern const jb_param jd_section_param_table[]; /* job_sections.c */
extern const size_t jd_section_nparams;
extern const size_t jd_mfba_nparams;
/* The sample of a poured job (pa, sft, st): its psd, its mass (which it
 * must have: "psd.total_mass (kg) is needed for <what>") and the pour
 * options (jd_pour_options). */
int jd_read_sample(const sched_run_ctx *ctx, const char *what, psd *p, double *mass_kg,
                   pack_pour_options *o, sched_sink *sink, core_error *err);
/* Pour options from material, dem, container, compaction and measure. */
int jd_pour_options(const sched_run_ctx *ctx, const psd *p, pack_pour_options *o, sched_sink *sink,
                    core_error *err);
/* The monitor m of a run: stop requests and progress go to the sink; series
 * samples are collected in *out and written as /series/<name> (n x 2: t,
 * value) by jd_series_flush.  With resume, a run going on from its
 * checkpoint gets its series as they were and the protocol's state for the
 * monitor (nothing without a checkpoint).  On failure *out is NULL and
 * there is nothing to destroy. */
typedef struct jd_series jd_series;
int jd_series_open(const sched_run_ctx *ctx, sched_sink *sink, pack_monitor *m, int resume,
                   jd_series **out, core_error *err);
int jd_series_restore(jd_series *s, const void *buf, size_t len, core_error *err);
int jd_series_flush(jd_series *s, const char *prefix);
void jd_series_destroy(jd_series *s);

/* Sections perpendicular to z (the `measure.sections` block) of a packing,
 * C_H per section and division into the table ch_sections and per-division
 * mean / COV metrics; region: the largest square inside the cylinder of
 * radius cyl_r (> 0), or the box of the spheres.  row0 numbers the rows. */
int jd_sections(const sched_run_ctx *ctx, const pack_spheres *s, const psd *p, double cyl_r,
                double z_top, const char *prefix, long *row0, sched_sink *sink, core_error *err);
/* C_H (j = u of measure.sections) of the sections at heights z[0..nz-1] (m)
 * over the same region as jd_sections; defined[k] 0 where undefined;
 * solid (may be NULL) the sections' solid fractions. */
int jd_ch_at(const sched_run_ctx *ctx, const pack_spheres *s, const psd *p, double cyl_r,
             double z_top, const double *z, int nz, double *ch, int *defined, double *solid,
             core_error *err);
/* The pore network of a final packing (measure.csd; nothing when the job
 * has no such block; job_csd.c): region the cylinder of radius cyl_r about
 * x = y = 0 (cyl_r > 0), or the box of the spheres; table csd (row per
 * group: group, count, dQ_mm and dsQ_mm by number and by surface), table
 * csd_dc (row per window, the bed last: layer, z_lo_mm, z_hi_mm, dc_mm,
 * dc_over_dmax) and metrics csd.dc_bed_mm, csd.dc_bed_over_dmax, csd.d50_mm,
 * csd.ds50_mm, as `suffsim csd --packing` gives them. */
int jd_csd(const sched_run_ctx *ctx, const pack_spheres *s, double cyl_r, sched_sink *sink,
           core_error *err);
/* A frame of the final packing (step: the engine's steps, the dump's
 * TIMESTEP). */
int jd_frame(sched_sink *sink, const pack_spheres *s, double time, uint64_t step);
/* Record pour results as metrics with the given prefix ("" or "step3."). */
void jd_pour_metrics(sched_sink *sink, const char *prefix, const psd *p, const pack_pour_result *r);

#endif
