# A small MFBA REV sweep (thesis 4.5): porosity of PSD2's F1..F3 MFBA packings
# against the cube size (k x D_max) and seeds; the REV is the smallest size
# from which the porosity is constant within the seed scatter
# (docs/VALIDATION.md states the rule).  Minutes.
study: rev-mfba-small
type: mfba
description: porosity against MFBA cube size, a few seeds
psd:
  file: soils/psd2.yaml
  truncate: {below: 4.0, rule: lump}
mfba: {box_dmax: 3}
measure:
  sections: {enabled: false}
sweep:
  parameters:
    mfba.box_dmax: [2.5, 3, 4]
    seed: [1, 2]
