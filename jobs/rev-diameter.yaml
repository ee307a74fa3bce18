# Thesis Fig. 4.11: the SFT of PSD2 at 1/2 M in cylinders of 3..7 x D_max,
# the first four steps (F1, F1..2, F1..3, F1..4: the skeleton of the thesis,
# D_s = F4) each with exactly its fractions' masses; F5 and F6 are never
# poured.  The thesis found the laboratory's height growth only from
# 5 x D_max on.  The protocol calibrated on PSD1's laboratory SFTs
# (docs/VALIDATION.md): b1-scripts material, a stream (the GSD2 script's
# pour/dev) that releases the grains one D_max above the bed's expected top,
# 20 kPa as given under gravity, E = 5e7 Pa with the overlap limit at 1.0.
# (Before it, with one insertion cloud up to 2 m above the floor, the 3 mm
# grains of F4 overlapped by 0.4 of their radius at 5e7 on landing, and the
# job ran at E = 5e8.)
study: rev-diameter
type: sft
description: SFT of PSD2 at 1/2 M, steps F1..F4, cylinder diameter 3..7 x D_max (Fig. 4.11)
psd:
  file: soils/psd2.yaml
  mass_scale: 0.5
container: {diameter_dmax: 5}
material: {profile: b1-scripts, youngs_modulus: 5.0e+7}
deposition: {method: stream}
dem: {overlap_limit: 1.0}
compaction: {stress: 20}
sft: {steps: 4, plateau_tolerance: 0.02}
measure:
  sections: {spacing_dmax: 0.5, px_per_dmax: 20}
sweep:
  parameters:
    container.diameter_dmax: [3, 4, 5, 6, 7]
