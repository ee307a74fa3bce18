# PSD3: the second DEM soil of chapter 4.  Table 4.2 gives its sieve classes
# as D/D_max = 1, 0.8, 0.25, 0.15, 0.065, 0.0375; with D_max = 20 mm these are
# 20, 16, 5, 3, 1.3, 0.75 mm, the upper sieves of the six coarse fractions of
# PSD1 (Table 6.1).  Appendix B.1's second input script (`KGV-1 Semar`)
# simulates this soil with constant radii 8.95, 5.0, 2.5, 1.5, 0.57, 0.31 mm
# (diameters below) and the F1..F6 mass shares of template kgv6; density 2500.
# The experimental mass M of F1..F6 is 5.397 kg (B.1 `frakmass`, fraknumber 6).
# Caveats (issue 14): the KGV-1 Semar script is the one the thesis runs for
# its PSD1 material, so these shares are the script's, not read from PSD3's
# own curve (Fig. 4.5, which this file does not digitise); and the coarsest
# beads are 17.9 mm, so a cylinder of k x D_max (container.diameter_dmax) is
# k x 17.9 mm, 10 % narrower than the thesis's k x 20 mm.  jobs/rev-thesis.yaml
# gives its cylinders in mm (k x 20) for both soils; jobs/rev-campaign.yaml
# keeps k x D_max.
name: PSD3
description: widely graded soil of the REV simulations, 6 fractions, D_max 20 mm
source: Salehi Sadaghiani (2016), Table 4.2 and appendix B.1 (KGV-1 Semar, kgv6, frakmass)
density: 2500
total_mass: 5.397
fractions:
  - {name: F1, d: 17.9, mass: 60.3, sieve: [16, 20]}
  - {name: F2, d: 10,   mass: 24.6, sieve: [5, 16]}
  - {name: F3, d: 5,    mass: 5.8,  sieve: [3, 5]}
  - {name: F4, d: 3,    mass: 4.7,  sieve: [1.3, 3]}
  - {name: F5, d: 1.14, mass: 2.3,  sieve: [0.75, 1.3]}
  - {name: F6, d: 0.62, mass: 2.3,  sieve: [0.5, 0.75]}
