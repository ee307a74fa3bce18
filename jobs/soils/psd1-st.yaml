# PSD1 as reconstituted for the suffusion tests ST (thesis 6.4.2, Table 6.4):
# glass beads of one diameter per fraction, 9 fractions, the mass of each of
# the 4 sample layers (1247 g per layer; the masses of a layer deviate by
# +-2 g as the bead densities vary).  Everything finer than F9 (< 1.5 mm)
# was built in as F9 beads of the same total mass (thesis 6.4.2), so F9
# carries 15 %.  This is not jobs/soils/psd1.yaml (Table 6.1's 8 fractions,
# D_max 25 mm): Table 6.4 is a new discretisation with D_max 27 mm, and
# Table 6.5 is its packing-model calculation (d_rep = D).
# total_mass: 4 layers x 1247 g (Table 6.4's "layers 1 to 4").
name: PSD1-ST
description: PSD1 of the suffusion tests (glass beads, Table 6.4), 9 fractions, D_max 27 mm
source: Salehi Sadaghiani (2016), Table 6.4 (D, mass per layer), Table 6.5 (D_Fi)
density: 2500
total_mass: 4.988
fractions:
  - {name: F1, d: 27,  mass: 15.5}
  - {name: F2, d: 22,  mass: 44.1}
  - {name: F3, d: 16,  mass: 7.6}
  - {name: F4, d: 12,  mass: 3.9}
  - {name: F5, d: 10,  mass: 3.4}
  - {name: F6, d: 8,   mass: 3.2}
  - {name: F7, d: 5,   mass: 3.8}
  - {name: F8, d: 3,   mass: 3.5}
  - {name: F9, d: 1.5, mass: 15.0}
