# The segregation question of the held-out study (docs/VALIDATION.md, the
# PSD1 laboratory section): simulated, F4 (5 mm) does not lift the bed as
# it does in the laboratory (+0.1 % against +3.3 %), and the fines of every
# one-pour protocol sink (the bottom quarter holds a third of F4).  The
# laboratory placed each step in four batches through a pipe and a funnel
# (SRT, thesis 3.3); the layers-of-tubes model of it failed at F1..4.  This
# study places each step as four batches of the GSD2 stream (deposition
# layers of stream), with and without rolling friction 0.1, 5 seeds, all
# five steps: does F4 lift the bed then, and is D_s = F4?
# 5 of the 10 runs done on 2026-12-17 (docs/VALIDATION.md: F4 still does not
# lift the bed); about 25 min per run on one core of this machine:
#   suffsim run jobs/sft-psd1-lab-layers.yaml -j 2 && suffsim report sft-psd1-lab-layers
#   /usr/bin/python3 scripts/sft-fines-by-height.py DB RESULTS/sft-psd1-lab-layers
study: sft-psd1-lab-layers
type: sft
description: SFT of PSD1, all five steps, each step in four batches of stream (the SRT), against the laboratory
psd:                   # jobs/soils/psd1.yaml, F3 drawn with its mass even in log d
  name: PSD1
  total_mass: 6.2
  density: 2517
  fractions:
    - {name: F1, range: [20, 25],      d_rep: 20,   mass: 52.4}
    - {name: F2, range: [16, 20],      d_rep: 16,   mass: 21.4}
    - {name: F3, range: [6.3, 16],     d_rep: 5,    mass: 5.1, draw: log_mass}
    - {name: F4, d: 5,                 d_rep: 3,    mass: 4.0}
    - {name: F5, d: 3,                 d_rep: 1.3,  mass: 2.0}
    - {name: F6, range: [1.0, 1.3],    d_rep: 0.75, mass: 2.0}
    - {name: F7, range: [0.25, 0.75],  d_rep: 0.5,  mass: 7.1}
    - {name: F8, range: [0.125, 0.25], d_rep: 0.25, mass: 6.0}
container: {diameter: 139}
material: {profile: b1-scripts, youngs_modulus: 5.0e+7}
dem: {overlap_limit: 1.0}
sft:
  steps: 5
  calibrate_steps: 3
  plateau_tolerance: 0.02
  lab:
    - {name: SFT1, source: Table A.2, height_cm: [15.2, 19.7, 20.5, 21.7, 21.5, 21.9, 20.9, 21.4],
       bulk_density: [1.41, 1.53, 1.57, 1.57, 1.62, 1.62, 1.84, 1.91]}
    - {name: SFT2, source: Table A.3, height_cm: [15.5, 19.6, 20.6, 21.1, 21.2, 21.3, 20.6, 21.4],
       bulk_density: [1.38, 1.54, 1.57, 1.61, 1.64, 1.67, 1.87, 1.91]}
    - {name: SFT3, source: Table A.4, height_cm: [15.3, 20.1, 20.6, 21.1, 21.2, 21.3, 20.6, 21.4],
       bulk_density: [1.43, 1.54, 1.57, 1.61, 1.64, 1.67, 1.87, 1.91]}
    - {name: SFT4, source: Table A.5, height_cm: [15.5, 20.1, 20.6, 21.1, 21.2, 21.3, 20.6, 21.4],
       bulk_density: [1.45, 1.54, 1.57, 1.61, 1.64, 1.67, 1.87, 1.91]}
measure:
  sections: {enabled: false}
compaction: {stress: 20}
deposition: {method: layers, layers: {method: stream, count: 4}}
sweep:
  parameters:
    seed: [1, 2, 3, 4, 5]               # seed by seed: seed 1 of both cells first
    material.rolling_friction: [0.0, 0.1]
