# A sweep over a key that does not exist: one error, not one per point.
study: sweep-unknown-key
type: pa
psd:
  total_mass: 0.1
  fractions:
    - {range: [7, 10], mass: 50}
    - {range: [3, 7], mass: 50}
container: {diameter: 60}
sweep:
  parameters:
    container.diameter_dmx: [3, 5]
