# A variant of jobs/sft-psd1-lab.yaml (read its comments first): the same
# calibration steps and laboratory data, for the protocols that study ranked
# best, with PSD1's F3 (beads 6.3-16 mm, Table A.1) drawn with its mass spread
# evenly over log d (draw: log_mass) instead of LIGGGHTS's radius uniform:
# the tables do not say how the laboratory's beads filled that wide class,
# and every protocol of the first study lifts the bed with F3 by half as much
# again as the laboratory (+1.0 cm against +0.7 cm).
#   suffsim run jobs/sft-psd1-lab-f3.yaml -j 2 && suffsim report sft-psd1-lab-f3
study: sft-psd1-lab-f3
type: sft
description: the calibration study with F3 (6.3-16 mm) drawn with its mass even in log d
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
material: {youngs_modulus: 5.0e+7}
dem: {overlap_limit: 1.0}
sft:
  steps: 3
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
sweep:
  combine: zip
  parameters:
    material.profile: [b1-scripts, b1-scripts, b1-scripts, b1-scripts, b1-scripts,
                       b1-scripts, b1-scripts, b1-scripts, b1-scripts, b1-scripts,
                       table-4.1, table-4.1, table-4.1, table-4.1, table-4.1,
                       table-4.1, table-4.1, table-4.1, table-4.1, table-4.1]
    deposition: [{method: stream}, {method: stream}, {method: stream}, {method: stream}, {method: stream},
                 {method: tube}, {method: tube}, {method: tube}, {method: tube}, {method: tube},
                 &srt {method: layers, layers: {method: tube}}, *srt, *srt, *srt, *srt,
                 {method: cloud}, {method: cloud}, {method: cloud}, {method: cloud}, {method: cloud}]
    seed: [1, 2, 3, 4, 5, 1, 2, 3, 4, 5, 1, 2, 3, 4, 5, 1, 2, 3, 4, 5]
