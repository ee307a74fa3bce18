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

#endif
