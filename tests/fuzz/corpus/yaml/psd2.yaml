# PSD2: the DEM soil of chapter 4 (D_max = 20 mm).  Fraction sizes as
# simulated in LIGGGHTS (appendix B.1, `GSD2` particle templates, radii
# uniform within the range), mass shares of the full mixture (template kgv6),
# densities per fraction 2476..2554 kg/m3 there (2520 here, the mass-weighted
# mean of F1..F6 is 2521).  Table 4.2 gives the sieve classes as D/D_max:
# 1, 0.8, 0.315, 0.2, 0.1, 0.05 (upper sieve of each fraction), kept in `sieve`.
# The experimental mass M of the full mixture is 5.405 kg (B.1 `frakmass`).
name: PSD2
description: widely graded soil of the REV simulations, 6 fractions, D_max 20 mm
source: Salehi Sadaghiani (2016), Table 4.2 and appendix B.1 (GSD2, kgv6, frakmass)
density: 2520
total_mass: 5.405
fractions:
  - {name: F1, range: [16, 20],    mass: 64.24, sieve: [16, 20]}
  - {name: F2, range: [6.3, 16],   mass: 17.82, sieve: [6.3, 16]}
  - {name: F3, d: 5,               mass: 3.81,  sieve: [4, 6.3]}
  - {name: F4, d: 3,               mass: 7.53,  sieve: [2, 4]}
  - {name: F5, range: [1.0, 1.3],  mass: 2.85,  sieve: [1, 2]}
  - {name: F6, range: [0.5, 0.75], mass: 3.75,  sieve: [0.5, 1]}
