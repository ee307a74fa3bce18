# The speed/accuracy trade, measured (issue 7; results in docs/FIDELITY.md).
# One small SFT of PSD2 (1/20 M in a 3 x D_max cylinder, 20 kPa scaled with
# E) made by a reference run and by variants that each cheapen one knob:
#   Young's modulus E / 10, / 100, / 1000  (dt grows as E^-1/2, Hertz overlaps as E^-2/3)
#   time step 0.2, 0.35 of the Rayleigh time (reference 0.1)
#   PSD cut after F3 or F2: the finer fractions' mass lumped into the last kept
#   fraction as extra particles of it (reference: cut after F4, F5..F6 lumped)
#   section images at 40, 20, 10 px per D_max (reference 80)
#   sections every D_max/4, /2 (reference D_max/8)
#   no rotation: the spheres only translate (dem.rotation: false)
# The analysis knobs are compared on the default packing (E = 5e7, dt 0.2,
# cut after F3) analysed at 80 px and D_max/8, so that each costs only its
# analysis; the DEM knobs against the high-fidelity reference (E = 5e8, dt 0.1,
# cut after F4).  `suffsim report tradeoff` tabulates cost (wall s,
# particle-steps) against the error of bed height, porosity, ANNP, C_H and its
# COV, and plots them.
study: tradeoff
type: sft
description: speed/accuracy trade of the fidelity knobs, one small SFT of PSD2
psd:
  file: soils/psd2.yaml
  mass_scale: 0.05
  truncate: {below: 2.0, rule: lump}
container: {diameter_dmax: 3}
compaction: {stress: 20}
material: {youngs_modulus: 5.0e+8}
dem: {dt_fraction: 0.1}
measure:
  sections: {spacing_dmax: 0.125, px_per_dmax: 80}
sweep:
  combine: zip
  parameters:
    tradeoff.knob:      [reference, E/10, E/100, E/1000, dt 0.2, dt 0.35, cut after F3, cut after F2,
                         default packing, 40 px, 20 px, 10 px, D_max/4, D_max/2, no rotation]
    tradeoff.reference: [reference, reference, reference, reference, reference, reference, reference, reference,
                         default packing, default packing, default packing, default packing, default packing, default packing,
                         reference]
    material.youngs_modulus: [5.0e+8, 5.0e+7, 5.0e+6, 5.0e+5, 5.0e+8, 5.0e+8, 5.0e+8, 5.0e+8,
                              5.0e+7, 5.0e+7, 5.0e+7, 5.0e+7, 5.0e+7, 5.0e+7, 5.0e+8]
    dem.dt_fraction: [0.1, 0.1, 0.1, 0.1, 0.2, 0.35, 0.1, 0.1,
                      0.2, 0.2, 0.2, 0.2, 0.2, 0.2, 0.1]
    psd.truncate.below: [2.0, 2.0, 2.0, 2.0, 2.0, 2.0, 4.0, 6.3,
                         4.0, 4.0, 4.0, 4.0, 4.0, 4.0, 2.0]
    measure.sections.px_per_dmax: [80, 80, 80, 80, 80, 80, 80, 80,
                                   80, 40, 20, 10, 80, 80, 80]
    measure.sections.spacing_dmax: [0.125, 0.125, 0.125, 0.125, 0.125, 0.125, 0.125, 0.125,
                                    0.125, 0.125, 0.125, 0.125, 0.25, 0.5, 0.125]
    dem.rotation: [true, true, true, true, true, true, true, true,
                   true, true, true, true, true, true, false]
