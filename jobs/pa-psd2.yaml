# PA pour of PSD2 (thesis section 4.3): 1/2 M of the experimental mass in a
# 5 x D_max cylinder, compacted to 20 kPa (at the thesis's E = 50 GPa; scaled
# with E, see docs/FIDELITY.md).  Fractions finer than F4 (< 2 mm) are
# lumped into F4 as extra F4 particles, as the thesis did below F9
# (section 6.4.2), to keep the particle count and the time step practical.
study: pa-psd2
type: pa
description: pour and compaction of PSD2 (F1..F4, fines lumped into F4)
psd:
  file: soils/psd2.yaml
  mass_scale: 0.5
  truncate: {below: 2.0, rule: lump}
container: {diameter_dmax: 5}
compaction: {stress: 20}
measure:
  layers: 4
  sections: {spacing_dmax: 0.5, px_per_dmax: 20}
material: {youngs_modulus: 5.0e+7}
dem: {insertion_fraction: 0.4}
