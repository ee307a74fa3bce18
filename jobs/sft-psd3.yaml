# Sequential fill test of PSD3 (thesis 4.3, Figs. 4.6-4.12): 1/2 M in a
# 7 x D_max cylinder, each step F1..Fk poured with the fractions' masses of
# the full sample and compacted to 20 kPa, with the protocol calibrated on
# PSD1's laboratory SFTs (docs/VALIDATION.md): b1-scripts material, a stream
# (the GSD2 script's pour/dev), the plate stress as given under gravity.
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
material: {profile: b1-scripts, youngs_modulus: 5.0e+7}
deposition: {method: stream}
dem: {overlap_limit: 1.0}
compaction: {stress: 20}
sft: {plateau_tolerance: 0.02}
measure:
  sections: {spacing_dmax: 0.5, px_per_dmax: 20}
