# MFBA packing of the skeleton of PSD1 (thesis 4.4, Fig. 5.8: the skeletal
# fabric F1..3): the fractions F1..F3 of psd1.yaml (finer ones dropped, shares
# renormalised), grown in a periodic cube of 4 x D_max to 10 MPa at the
# thesis's E (scaled to the E used, p/E = 2e-4), then relaxed; apparent and
# overlap-corrected porosity, and the C_H of z sections with periodic images.
study: mfba-psd1-skeleton
type: mfba
description: MFBA packing of PSD1's skeleton F1..F3 in a 4 x D_max periodic cube
psd:
  file: soils/psd1.yaml
  truncate: {below: 5.0, rule: drop}
mfba: {box_dmax: 4, pressure: 10000}
measure:
  sections: {spacing_dmax: 0.5, px_per_dmax: 20, max_div: 5}
