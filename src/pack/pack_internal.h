/*
 * pack_internal.h - helpers shared by the DEM-driven protocols of src/pack.
 */
#ifndef SUFFSIM_PACK_INTERNAL_H
#define SUFFSIM_PACK_INTERNAL_H

#include "pack.h"

/* The settling speed v_eq = sqrt(2 KE_trans / M).  Rotational energy is
 * left out: the Hertz-Mindlin law has no twisting resistance, so a sphere
 * resting on a wall can spin about the contact normal for ever and keep a
 * packing from ever "settling" by the rotational part alone. */
double pack_veq(const dem_world *w);

/* Non-zero when the monitor asks to stop. */
int pack_stop_requested(const pack_monitor *m);
/* Install m's frame callback as the world's observer (every frame_every s
 * of simulated time; nothing without one).  m must outlive the run. */
int pack_watch(dem_world *w, const pack_monitor *m, core_error *err);
/* The highest z + r of the world's particles (0 without any). */
double pack_top_of_bed(const dem_world *w);
/* Copy the world's particles into s (fraction = group, box = bounds). */
int pack_spheres_of_world(const dem_world *w, pack_spheres *s, core_error *err);
/* A world for the pour options: their engine settings, one material of the
 * given density (id in *mid), the floor z = 0 and the container cylinder. */
int pack_world_open(const pack_pour_options *o, double density, dem_world **w, int *mid,
                    core_error *err);
/* The time step: the engine's default, or o->dt when set. */
int pack_world_dt(dem_world *w, const pack_pour_options *o, dem_timestep_info *ti,
                  core_error *err);
/* Step until settled (v_eq < settle_speed after settle_tmin more seconds);
 * fails after max_time simulated seconds.  *steps is increased. */
int pack_settle(dem_world *w, const pack_pour_options *o, uint64_t *steps, core_error *err);
/* Compaction: a disc plate placed on the highest particle, servo-held at
 * o->compaction_stress until the stress is within the tolerance and the bed
 * settled (pack_pour's step 4).  The plate stays in the world; *plate_id
 * (may be NULL) is its wall id. */
int pack_compact(dem_world *w, const pack_pour_options *o, int mid, double rmax, double density,
                 double *plate_stress, int *plate_id, uint64_t *steps, core_error *err);
/* Unloading: the plate's servo target set to 0, so it rises until it no
 * longer presses, and the bed settles (plate stress below the tolerance
 * times the compaction stress, v_eq below settle_speed); fails after
 * max_time simulated seconds. */
int pack_unload(dem_world *w, const pack_pour_options *o, int plate_id, uint64_t *steps,
                core_error *err);
/* The end of a pour: sim_time, bed height, porosity, layer porosities and
 * their COV, the final spheres, ANNP and coordination into res. */
int pack_pour_measure(dem_world *w, const psd *p, const pack_pour_options *o,
                      pack_pour_result *res, core_error *err);

#endif
