# Lattice packings of equal spheres and the C_H of their z sections (thesis
# section 5.5: the lattice packing, C_H = 92.58 % at 24 x 24 px sub-images,
# COV < 1 %).  Generated directly, no DEM: seconds.
study: lattice-ch
type: lattice
description: simple-cubic, body-centred and face-centred lattices, porosity and section C_H
lattice:
  kind: sc
  diameter: 10
  cells: [10, 10, 10]
measure:
  sections:
    spacing_dmax: 0.1      # 10 sections per sphere layer
    px_per_dmax: 10        # 100 px across the 10-sphere box, as the thesis's images
    max_div: 5
    compat: matlab         # the thesis's own numbers (cumulative crop: 100, 50, 33, 24, 19 px)
sweep:
  parameters:
    lattice.kind: [sc, bcc, fcc]
