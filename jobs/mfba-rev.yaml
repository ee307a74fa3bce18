# The MFBA REV of thesis 4.5: porosity of MFBA packings of PSD2 (F1..F3, the
# fines lumped into F3) against the cube size k x D_max, with enough seeds
# to separate the sizes (docs/VALIDATION.md states the rule: the smallest
# size from which the mean porosity of every larger size is not significantly
# different, Welch's t-test at 95 %, from that of the largest), and beside it
# the tolerance rule (the smallest size from which the COV of the porosity
# over the seeds stays at or below 1 %, the thesis's maximum-likelihood
# reading; scripts/mfba-rev.py prints both).  The thesis found 4 x D_max.
# Grows at the thesis's p/E = 2e-4 (10 MPa at 50 GPa -> 10 kPa at the
# default E = 5e7 Pa, scaled as keep_ratio without gravity); 10 seeds per size (issue 14), 60 runs, about 10
# minutes of CPU.
study: mfba-rev
type: mfba
description: MFBA REV, porosity against cube size, 10 seeds per size
psd:
  file: soils/psd2.yaml
  truncate: {below: 4.0, rule: lump}
mfba: {box_dmax: 4}
measure:
  sections: {enabled: false}
sweep:
  parameters:
    mfba.box_dmax: [2.5, 3, 4, 5, 6, 8]
    seed: [1, 2, 3, 4, 5, 6, 7, 8, 9, 10]
