# The quickstart: every layer of suffsim once, in about a minute on 2 cores.
#   suffsim run jobs/quickstart.yaml -j 2 && suffsim report quickstart
# A small sequential fill test (thesis 4.3) of PSD2 in two cylinders: F1, F1..2
# and F1..3 poured with the fractions' masses of 1/5 of the experimental
# sample (1.08 kg) and compacted to 20 kPa (scaled with E, see FIDELITY.md);
# the SFT stops after step 3 (F4..F6 are never poured) to keep it fast.  After the last
# step: section images every D_max/2, C_H of each and its COV over the
# sections (chapter 5); and the suffusion criteria of the full PSD2
# (section 6.3), all recorded in results/suffsim.db.  `suffsim report
# quickstart` writes results/quickstart/report/index.html.
study: quickstart
type: sft
description: a small SFT of PSD2 with section images, C_H and the suffusion criteria
psd:
  file: soils/psd2.yaml
  mass_scale: 0.2
sft: {steps: 3}
material: {youngs_modulus: 5.0e+7}
container: {diameter_dmax: 4}
compaction: {stress: 20}
measure:
  sections: {spacing_dmax: 0.5, px_per_dmax: 20}
criteria: {}
sweep:
  parameters:
    container.diameter_dmax: [3, 5]
