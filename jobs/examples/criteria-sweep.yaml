# The packing-model criterion of PSD1 for several REV widths and row counts:
# the criteria job type run through the run engine (metrics in the database).
study: psd1-criteria
type: criteria
psd:
  file: ../soils/psd1.yaml
  total_mass: 10
sweep:
  parameters:
    criteria.packing_model.rev_width_dmax: [4, 5, 6]
    criteria.packing_model.rows: [2, 3]
