/*
 * profiles.c - named material profiles (the job file's material.profile):
 * the thesis's two contradicting sets of contact parameters, filled into a
 * run's material block where the job does not give the key, when the plan
 * is made (so a run's parameters, and its id, hold the values it ran with).
 *
 *   table-4.1   thesis Table 4.1: E 50 GPa, nu 0.3, e 0.3, mu 0.1 (rho 2500, dt
 *               1e-7 s); no rolling friction or cohesion is named.
 *   b1-scripts  the LIGGGHTS scripts of appendix B.1 (GSD2 and KGV-1 Semar):
 *               youngsModulus 7e10, poissonsRatio 0.2, coefficientRestitution
 *               0.94, coefficientFriction 0.1, cohesionEnergyDensity 3e5 with
 *               `pair_style gran/hertz/history 1 1`.  In LIGGGHTS 1.x/2.x the
 *               first flag is dampflag + 2 rollingflag and the second the
 *               cohesion flag (the 2.x fix wall/gran reads dampflag = arg & 1,
 *               rollingflag = arg & 2): "1 1" is tangential damping and SJKR
 *               cohesion without rolling friction, so the scripts'
 *               coefficientRollingFriction (0.5, then 0.001) was defined but
 *               never used, as the text says ("the coefficient of rolling
 *               friction is neglected, to get the maximum density").  Their
 *               walls (`wall/gran/hertz/history 1 0`) had no cohesion, which
 *               pack_world_open does for every wall.
 * The reference E of each is its own E, so that a job that lowers E keeps the
 * profile's stresses and cohesion in proportion (material.stresses).
 */
#include "sched_int.h"

#include <string.h>

typedef struct profile_kv {
    const char *key;
    double value;
} profile_kv;

static const struct {
    const char *name;
    profile_kv kv[8];
} kProfiles[] = {
    {"table-4.1",
     {{"youngs_modulus", 5e10},
      {"poisson", 0.3},
      {"restitution", 0.3},
      {"friction", 0.1},
      {"rolling_friction", 0.0},
      {"cohesion_energy_density", 0.0},
      {"reference_youngs_modulus", 5e10},
      {NULL, 0}}},
    {"b1-scripts",
     {{"youngs_modulus", 7e10},
      {"poisson", 0.2},
      {"restitution", 0.94},
      {"friction", 0.1},
      {"rolling_friction", 0.0},
      {"cohesion_energy_density", 3e5},
      {"reference_youngs_modulus", 7e10},
      {NULL, 0}}},
};

int sched_material_profile(io_doc *doc, io_node *params)
{
    io_node *mat = io_map_get(params, "material");
    const char *name = io_str(io_map_get(mat, "profile"), NULL);
    if (!name)
        return CORE_OK;
    for (size_t i = 0; i < sizeof kProfiles / sizeof *kProfiles; i++) {
        if (strcmp(kProfiles[i].name, name) != 0)
            continue;
        for (const profile_kv *kv = kProfiles[i].kv; kv->key; kv++) {
            const io_node *own = io_map_get(mat, kv->key);
            if (own && !own->defaulted)
                continue; /* the job's own value wins over the profile, the profile over a
                             schema default */
            io_node *v = io_doc_new_number(doc, kv->value);
            if (!v || io_doc_map_set(doc, mat, kv->key, v))
                return CORE_ENOMEM;
        }
        return CORE_OK;
    }
    return CORE_OK; /* an unknown name is the schema's error */
}
