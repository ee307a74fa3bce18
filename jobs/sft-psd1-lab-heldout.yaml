# The held-out test of the calibration (issue 12): all five SFT steps of
# PSD1 for the protocols jobs/sft-psd1-lab.yaml and jobs/sft-psd1-lab-f3.yaml
# ranked best on the calibration steps F1..F3, 5 seeds each; steps F1..4 and
# F1..5 were not looked at when they were chosen.  F3 is drawn with its mass
# even in log d (the F3 study's finding; F4 and F5 are single sizes).
#   1. b1-scripts, stream, 20 kPa   - the best calibration RMS: the default
#   2. table-4.1, layers of tubes   - the SRT-like preparation
#   3. table-4.1, cloud             - the old default, for comparison
#   4. as 1 with friction 0.3       - glass on glass is 0.2-0.3 (Table 4.1: 0.1);
#   5. as 1 with rolling friction 0.1   both loosen step 1, which every
#                                       protocol packs 3-5 % too low
# Cells 4 and 5 are calibration candidates too: they are judged on F1..F3
# like the others, and their F4, F5 reported as held out.
#   suffsim run jobs/sft-psd1-lab-heldout.yaml -j 2 && suffsim report sft-psd1-lab-heldout
study: sft-psd1-lab-heldout
type: sft
description: SFT of PSD1, all five steps, the calibrated protocols against the laboratory (F4, F5 held out)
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
sweep:
  # seed by seed, so that a study stopped early has every cell at the same
  # seeds.  Cell 2 (layers of tubes) has seed 1 only: its tubes could not be
  # lifted clear of the grains once F4 (5 mm) was in them ("the tube did not
  # clear the grains within 30 s of lifting at 0.1 m/s", step F1..F4, seed 1),
  # and each such run costs a quarter of an hour before it fails.
  combine: zip
  parameters:
    material.profile: [b1-scripts, b1-scripts, b1-scripts, table-4.1, table-4.1, b1-scripts,
                       b1-scripts, b1-scripts, table-4.1, b1-scripts, b1-scripts, b1-scripts,
                       table-4.1, b1-scripts, b1-scripts, b1-scripts, table-4.1, b1-scripts,
                       b1-scripts, b1-scripts, table-4.1]
    deposition: [&stream {method: stream}, *stream, *stream, &cloud {method: cloud},
                 &srt {method: layers, layers: {method: tube}}, *stream, *stream, *stream, *cloud,
                 *stream, *stream, *stream, *cloud, *stream, *stream, *stream, *cloud, *stream,
                 *stream, *stream, *cloud]
    material.friction: [0.1, 0.3, 0.1, 0.1, 0.1, 0.1, 0.3, 0.1, 0.1, 0.1, 0.3, 0.1, 0.1, 0.1, 0.3,
                        0.1, 0.1, 0.1, 0.3, 0.1, 0.1]
    material.rolling_friction: [0.0, 0.0, 0.1, 0.0, 0.0, 0.0, 0.0, 0.1, 0.0, 0.0, 0.0, 0.1, 0.0,
                                0.0, 0.0, 0.1, 0.0, 0.0, 0.0, 0.1, 0.0]
    seed: [1, 1, 1, 1, 1, 2, 2, 2, 2, 3, 3, 3, 3, 4, 4, 4, 4, 5, 5, 5, 5]
