# The SFT of PSD1 (thesis 3.2-3.5) against the laboratory: SFT1 of Table A.2
# (the other three, Tables A.3-A.5, differ from it by at most 0.5 cm; their
# heights are in the comments), simulated step by step F1, F1..2, ..., each
# with the fractions' masses of the sample, compacted to 20 kPa (scaled
# with E).  The apparatus: V_total / h of Table A.2 = 151.7 cm^2, a cylinder
# of 139 mm (5.56 D_max); the sample: rho_1 V_1 / 52.4 % = 6.2 kg.
# Per step the database gets the simulated and the measured height and
# their difference (metrics stepK.height_error, sft.height_error_rms).
# Fidelity: E = 5e7 Pa, and F5..F8 (below 5 mm: 17.1 % of the mass; 10^7
# particles at full size) lumped into F4 as extra 5 mm particles, so the
# simulation has 4 steps; the laboratory's 8 steps are kept as data.
#   Table A.3 (SFT2): 15.5 19.6 20.6 21.1 21.2 21.3 20.6 21.4
#   Table A.4 (SFT3): 15.3 20.1 20.6 21.1 21.2 21.3 20.6 21.4
#   Table A.5 (SFT4): 15.5 20.1 20.6 21.1 21.2 21.3 20.6 21.4
study: sft-psd1
type: sft
description: SFT of PSD1 against the laboratory SFT1 (Table A.2)
psd:
  file: soils/psd1.yaml
  total_mass: 6.2
  truncate: {below: 5.0, rule: lump}
container: {diameter: 139}
material: {youngs_modulus: 5.0e+7}
compaction: {stress: 20}
sft:
  plateau_tolerance: 0.02
  measured_height_cm: [15.2, 19.7, 20.5, 21.7, 21.5, 21.9, 20.9, 21.4]
measure:
  sections: {spacing_dmax: 0.5, px_per_dmax: 20}
criteria: {}
