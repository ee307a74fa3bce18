# PSD1: the widely graded Rhine-dike soil reconstituted with glass beads, in
# the 8-fraction discretisation of the packing-model example.
#   representative diameters d_rep and mass shares: thesis Table 6.1
#   particle ranges: thesis Table A.1 (10 sieve classes merged into the 8
#   chosen fractions: rows 7+8 form F7, rows 9+10 form F8)
# Note: Table 6.1's D_Fi is the diameter the fraction is characterised by in
# the criterion, which for F3..F5 lies outside the bead range of Table A.1
# (e.g. F3: beads 6.3-16 mm, D_F3 = 5 mm).  Both are kept as printed.
name: PSD1
description: widely graded gravel-sand of a Rhine dike (glass-bead reconstitution), 8 fractions
source: Salehi Sadaghiani (2016), Table 6.1 (d_rep, mass) and Table A.1 (ranges, density)
density: 2500
fractions:
  - {name: F1, range: [20, 25],     d_rep: 20,   mass: 52.4}
  - {name: F2, range: [16, 20],     d_rep: 16,   mass: 21.4}
  - {name: F3, range: [6.3, 16],    d_rep: 5,    mass: 5.1}
  - {name: F4, d: 5,                d_rep: 3,    mass: 4.0}
  - {name: F5, d: 3,                d_rep: 1.3,  mass: 2.0}
  - {name: F6, range: [1.0, 1.3],   d_rep: 0.75, mass: 2.0}
  - {name: F7, range: [0.25, 0.75], d_rep: 0.5,  mass: 7.1}
  - {name: F8, range: [0.125, 0.25], d_rep: 0.25, mass: 6.0}
