# A sweep whose second point makes the mass shares sum to 95 %.
study: sweep-95
type: pa
psd:
  total_mass: 0.1
  fractions:
    - {range: [7, 10], mass: 50}
    - {range: [3, 7], mass: 50}
container: {diameter: 60}
sweep:
  parameters:
    psd.fractions[1].mass: [50, 45]
