# A container without a size, and a mass swept to 0 in one point of three.
study: empty-container
type: pa
psd:
  total_mass: 0.1
  fractions:
    - {range: [7, 10], mass: 50}
    - {range: [3, 7], mass: 50}
container: {}
sweep:
  parameters:
    psd.mass_scale: [1, 0, 2]
