# The REV study of thesis chapter 4 as the thesis ran it (4.3.3, Figs. 4.8-4.13;
# issue 14), beside the 5 x 5 factorial jobs/rev-campaign.yaml (the extended
# study):
#   - the mass series at 7 x D_max (a 140 mm cylinder) with the factors of the
#     appendix B.1 scripts' `variable i` lines, 0.494, 0.370, 0.247, 0.185
#     (8, 6, 4, 3 kg of the 16.2 kg lab sample), and M itself (factor 1);
#   - the diameter series 3..7 x D_max (60, 80, 100, 120, 140 mm) at 1/2 M
#     (factor 0.494),
# for PSD2 and PSD3.  The cylinders are k x 20 mm for both soils, as the
# thesis's are (container.diameter in mm): PSD3's coarsest beads are 17.9 mm,
# and k x 17.9 mm would make its cylinders 10 % narrower than the thesis's.
# 18 cells; 3 seeds in every cell and 5 in the ten that decide the REV
# (2/5 M - 1/2 M at 7 x D_max, and 4-6 x D_max at 1/2 M): 74 runs, seed by
# seed, so that a study stopped early has every cell at the same seeds.
#
# Protocol: the one calibrated on PSD1's laboratory SFTs (docs/VALIDATION.md):
# the appendix B.1 scripts' material (b1-scripts), a stream (pour/dev of the
# GSD2 script), 20 kPa as given under gravity, E = 5e7 Pa.
# Steps: the thesis ran all six.  `default` runs four (F1..F4, the skeleton:
# about 10^4 grains of 3 mm at M), which fits a workstation in hours; F5 and F6
# (0.5-1.3 mm, up to 6*10^5 grains at M and a time step 3-6x shorter) are the
# `full` profile, for a cluster (docs/CLUSTER.md).  With four steps the fill's
# start at F5 cannot be seen, only whether F4 still lifts the bed.  `steps3`
# stops after F1..F3 (the factorial campaign's depth, about 10^3 grains at M):
# the whole study in about an hour of CPU, the REV of the coarse skeleton only.
#
#   suffsim run jobs/rev-thesis.yaml -j 2 && suffsim report rev-thesis
study: rev-thesis
type: sft
description: the REV study of chapter 4 as the thesis ran it, mass and diameter series, PSD2 and PSD3, 3-5 seeds per cell
psd:
  file: soils/psd2.yaml
  mass_scale: 0.494
container: {diameter: 140}
material: {profile: b1-scripts, youngs_modulus: 5.0e+7}
deposition: {method: stream}
dem: {overlap_limit: 1.0}
compaction: {stress: 20}
sft: {plateau_tolerance: 0.02}
measure:
  sections: {spacing_dmax: 0.5, px_per_dmax: 20}
fidelity: default
fidelities:
  default:
    sft.steps: 4
  full:
    sft.steps: 6
  steps3:
    sft.steps: 3
sweep:
  combine: zip
  parameters:
    psd.file: [soils/psd2.yaml, soils/psd2.yaml, soils/psd2.yaml, soils/psd2.yaml, soils/psd2.yaml,
               soils/psd2.yaml, soils/psd2.yaml, soils/psd2.yaml, soils/psd2.yaml, soils/psd3.yaml,
               soils/psd3.yaml, soils/psd3.yaml, soils/psd3.yaml, soils/psd3.yaml, soils/psd3.yaml,
               soils/psd3.yaml, soils/psd3.yaml, soils/psd3.yaml, soils/psd2.yaml, soils/psd2.yaml,
               soils/psd2.yaml, soils/psd2.yaml, soils/psd2.yaml, soils/psd2.yaml, soils/psd2.yaml,
               soils/psd2.yaml, soils/psd2.yaml, soils/psd3.yaml, soils/psd3.yaml, soils/psd3.yaml,
               soils/psd3.yaml, soils/psd3.yaml, soils/psd3.yaml, soils/psd3.yaml, soils/psd3.yaml,
               soils/psd3.yaml, soils/psd2.yaml, soils/psd2.yaml, soils/psd2.yaml, soils/psd2.yaml,
               soils/psd2.yaml, soils/psd2.yaml, soils/psd2.yaml, soils/psd2.yaml, soils/psd2.yaml,
               soils/psd3.yaml, soils/psd3.yaml, soils/psd3.yaml, soils/psd3.yaml, soils/psd3.yaml,
               soils/psd3.yaml, soils/psd3.yaml, soils/psd3.yaml, soils/psd3.yaml, soils/psd2.yaml,
               soils/psd2.yaml, soils/psd2.yaml, soils/psd2.yaml, soils/psd2.yaml, soils/psd3.yaml,
               soils/psd3.yaml, soils/psd3.yaml, soils/psd3.yaml, soils/psd3.yaml, soils/psd2.yaml,
               soils/psd2.yaml, soils/psd2.yaml, soils/psd2.yaml, soils/psd2.yaml, soils/psd3.yaml,
               soils/psd3.yaml, soils/psd3.yaml, soils/psd3.yaml, soils/psd3.yaml]
    psd.mass_scale: [1.0, 0.494, 0.37, 0.247, 0.185, 0.494, 0.494, 0.494, 0.494, 1.0, 0.494, 0.37,
                     0.247, 0.185, 0.494, 0.494, 0.494, 0.494, 1.0, 0.494, 0.37, 0.247, 0.185,
                     0.494, 0.494, 0.494, 0.494, 1.0, 0.494, 0.37, 0.247, 0.185, 0.494, 0.494,
                     0.494, 0.494, 1.0, 0.494, 0.37, 0.247, 0.185, 0.494, 0.494, 0.494, 0.494, 1.0,
                     0.494, 0.37, 0.247, 0.185, 0.494, 0.494, 0.494, 0.494, 0.494, 0.37, 0.494,
                     0.494, 0.494, 0.494, 0.37, 0.494, 0.494, 0.494, 0.494, 0.37, 0.494, 0.494,
                     0.494, 0.494, 0.37, 0.494, 0.494, 0.494]
    container.diameter: [140, 140, 140, 140, 140, 60, 80, 100, 120, 140, 140, 140, 140, 140, 60,
                         80, 100, 120, 140, 140, 140, 140, 140, 60, 80, 100, 120, 140, 140, 140,
                         140, 140, 60, 80, 100, 120, 140, 140, 140, 140, 140, 60, 80, 100, 120,
                         140, 140, 140, 140, 140, 60, 80, 100, 120, 140, 140, 80, 100, 120, 140,
                         140, 80, 100, 120, 140, 140, 80, 100, 120, 140, 140, 80, 100, 120]
    seed: [1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 2, 2, 2, 2, 2, 2, 2, 2, 2, 2, 2,
           2, 2, 2, 2, 2, 2, 2, 3, 3, 3, 3, 3, 3, 3, 3, 3, 3, 3, 3, 3, 3, 3, 3, 3, 3, 4, 4, 4, 4,
           4, 4, 4, 4, 4, 4, 5, 5, 5, 5, 5, 5, 5, 5, 5, 5]
