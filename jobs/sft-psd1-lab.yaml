# The calibration study of issue 12: the SFT of PSD1 (thesis 3.3, Tables
# A.2-A.5) simulated with every deposition x compaction x material profile
# worth trying, 5 seeds each, on the calibration steps F1, F1..2, F1..3.
# The held-out steps F1..4 and F1..5 are jobs/sft-psd1-lab-heldout.yaml, run
# for the protocols this study ranks best (docs/VALIDATION.md says which and
# how each predicted them).
#   suffsim run jobs/sft-psd1-lab.yaml -j 2 && suffsim report sft-psd1-lab
# The apparatus: V_total / h of the tables = 151.7 cm^2, a cylinder of
# 139 mm; the sample: 6.2 kg of glass beads of Table A.1 (density mass-
# weighted over F1..F5: 2517 kg/m^3; psd1.yaml's 2500 is Table 4.1's).
# Every step is a new pour of F1..Fk with the fractions' masses of the
# sample (the laboratory's SRT in four batches is `deposition: layers`).
# Fidelity: E = 5e7 Pa (a thousandth of the beads'), the plate's 20 kPa
# as given (material.stresses: auto: under gravity the plate keeps its
# ratio to the bed's self-weight), the overlap guard at 1.0 of the smaller
# radius: in steps 4 and 5 a coarse bead landing on a 3 mm bead lying on the
# floor overlaps it transiently by up to 0.6 r at this E (the guard never
# trips in steps 1-3, so it changes nothing here).
# The laboratory (plain data): four SFTs; the captions of the extracted
# thesis follow their tables, so Table A.5 (SFT4) is the fourth table, not
# an empty one.  Porosity from the tables' dry density rho_i and the beads'
# 2517 kg/m^3.
study: sft-psd1-lab
type: sft
description: SFT of PSD1 against the laboratory's four SFTs, calibration steps F1..F3
psd:
  file: soils/psd1.yaml
  total_mass: 6.2
  density: 2517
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
sweep:
  parameters:
    material.profile: [table-4.1, b1-scripts]
    deposition:
      - {method: cloud}
      - {method: stream}
      - {method: tube}
      - {method: pluviation}
      - {method: layers, layers: {method: cloud}}
      - {method: layers, layers: {method: tube}}
    compaction:
      - {stress: 20}
      - {method: displacement, distance: 10, speed: 0.01}
    seed: [1, 2, 3, 4, 5]
