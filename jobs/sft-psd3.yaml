# Sequential fill test of PSD3 (thesis 4.3, Figs. 4.6-4.12): 1/2 M in a
# 7 x D_max cylinder, each step F1..Fk poured with the fractions' masses of
# the full sample and compacted to 20 kPa (at the thesis's E, scaled).
# Fines: F5 and F6 (1.14 and 0.62 mm) are lumped into F4 as extra F4 particles by
# default; to simulate F5 too, set truncate.below to 1.0 (about 100,000 more
# particles and a 2.6x smaller time step: hours on 2 cores).
study: sft-psd3
type: sft
description: SFT of PSD3 at 1/2 M in a 7 x D_max cylinder
psd:
  file: soils/psd3.yaml
  mass_scale: 0.5
  truncate: {below: 2.0, rule: lump}
container: {diameter_dmax: 7}
material: {youngs_modulus: 5.0e+7}
dem: {insertion_fraction: 0.4}
compaction: {stress: 20}
sft: {plateau_tolerance: 0.02}
measure:
  sections: {spacing_dmax: 0.5, px_per_dmax: 20}
