# The Fuller curve of the packing-model example (thesis Table 6.2).
# Table 6.2 prints the PDF column rounded to whole percent (9, 19, 18, 10, 14,
# 7, 5, 19: they sum to 101); its Delta R_A column follows from the unrounded
# shares below, which sum to 100 and are used here.
name: Fuller
description: Fuller curve discretised into 8 fractions, D_max 25 mm
source: Salehi Sadaghiani (2016), Table 6.2 (unrounded shares reconstructed from its Delta R_A column)
density: 2650
fractions:
  - {name: F1, d: 25,   mass: 8.5}
  - {name: F2, d: 20,   mass: 18.9}
  - {name: F3, d: 16,   mass: 17.7}
  - {name: F4, d: 5,    mass: 10.2}
  - {name: F5, d: 3,    mass: 14.4}
  - {name: F6, d: 1.3,  mass: 6.7}
  - {name: F7, d: 0.75, mass: 4.6}
  - {name: F8, d: 0.5,  mass: 19.0}
