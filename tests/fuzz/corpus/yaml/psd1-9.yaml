# PSD1 in the 9-fraction discretisation of the suffusion tests: glass beads of
# one diameter per fraction, mass per layer of the sample (thesis Table 6.4;
# 1247 g per layer).  Fractions finer than F9 (< 1.5 mm) were placed as extra
# F9 beads of the same mass (section 6.4.2), so F9 holds them here.
name: PSD1-9
description: PSD1 as placed in the suffusion tests ST-A1..D2, 9 fractions
source: Salehi Sadaghiani (2016), Table 6.4 (diameters, mass shares) and Table 6.5
density: 2500
fractions:
  - {name: F1, d: 27,  mass: 15.5, note: "194 g per layer"}
  - {name: F2, d: 22,  mass: 44.1, note: "550 g per layer"}
  - {name: F3, d: 16,  mass: 7.6,  note: "94 g per layer"}
  - {name: F4, d: 12,  mass: 3.9,  note: "49 g per layer"}
  - {name: F5, d: 10,  mass: 3.4,  note: "43 g per layer"}
  - {name: F6, d: 8,   mass: 3.2,  note: "40 g per layer"}
  - {name: F7, d: 5,   mass: 3.8,  note: "47 g per layer"}
  - {name: F8, d: 3,   mass: 3.5,  note: "44 g per layer"}
  - {name: F9, d: 1.5, mass: 15,   note: "186 g per layer, incl. the mass finer than 1.5 mm"}
