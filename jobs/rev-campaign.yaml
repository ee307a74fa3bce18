# The REV campaign of thesis chapter 4 (4.3.3, Figs. 4.8-4.14): a sequential
# fill test (SFT) of PSD2 and of PSD3 in every cell of
#   sample mass {M, 1/2 M, 2/5 M, 1/4 M, 1/5 M} x cylinder diameter {3..7} x D_max
# = 50 runs.  M is the experimental mass of the full mixture (5.405 kg PSD2,
# 5.397 kg PSD3).  Each step F1, F1..2, ... is poured with the fractions'
# masses of the sample and compacted to 20 kPa.  Placement and material are
# the protocol calibrated on PSD1's laboratory SFTs (docs/VALIDATION.md, issue
# 12): the appendix B.1 scripts' material (b1-scripts), poured as a stream
# (the GSD2 script's pour/dev), the plate stress applied as given under
# gravity (material.stresses: auto; at E = 5e7 Pa 20 kPa overlaps a grain by
# about 0.5 % of its radius).  Per run the database
# gets the SFT curve (table sft_steps), the separation point, whether the
# skeleton formed (a height plateau before the last step) and whether the
# sample satisfies the REV rule of eqs. 4.3/4.4; `suffsim report rev-campaign`
# draws the REV map, the curves and C_H against REV size.
#
#   suffsim run jobs/rev-campaign.yaml -j 2      # default fidelity
#   suffsim report rev-campaign
#
# Fidelity.  `default` makes the campaign fit one workstation: E = 5e7 Pa
# (1/1000 of the thesis's 50 GPa, time step 32x longer) and the first three
# steps of the SFT, F1, F1..2, F1..3, each with exactly the fractions' masses
# of the sample (the finer fractions are never poured: an SFT step does not
# contain them, so nothing is lumped or rescaled).  `skeleton` adds step 4
# (F1..F4, the thesis's skeleton, ~10^4 particles of 3 mm at M) at E = 5e8:
# at 5e7 the 3 mm grains overlap by 0.4 r when they land (jobs/rev-diameter).  `paper` runs the thesis's own settings (E = 50 GPa, dt = 1e-7 s,
# every step; appendix B.1): days of CPU per run, for a cluster
# (docs/CLUSTER.md).  What each knob costs in accuracy: docs/FIDELITY.md.
study: rev-campaign
type: sft
description: the REV campaign of chapter 4, SFT over mass x cylinder diameter, PSD2 and PSD3
psd:
  file: soils/psd2.yaml
  mass_scale: 0.5
container: {diameter_dmax: 5}
material: {profile: b1-scripts}
deposition: {method: stream}
dem: {overlap_limit: 1.0}
compaction: {stress: 20}
sft: {plateau_tolerance: 0.02}
measure:
  sections: {spacing_dmax: 0.5, px_per_dmax: 20}
fidelity: default
fidelities:
  default:
    material.youngs_modulus: 5.0e+7
    sft.steps: 3
  skeleton:
    material.youngs_modulus: 5.0e+8
    sft.steps: 4
  paper:
    material.youngs_modulus: 5.0e+10
    dem.dt: 1.0e-7
sweep:
  parameters:
    psd.file: [soils/psd2.yaml, soils/psd3.yaml]
    psd.mass_scale: [1.0, 0.5, 0.4, 0.25, 0.2]
    container.diameter_dmax: [3, 4, 5, 6, 7]
