# A valid pour sweep: nothing to say.
study: valid-sweep
type: pa
psd:
  total_mass: 0.1
  fractions:
    - {range: [7, 10], mass: 50}
    - {range: [3, 7], mass: 50}
container: {diameter: 60}
sweep:
  parameters:
    psd.fractions[1].mass: [50]
    seed: [1, 2, 3]
