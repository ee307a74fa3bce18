# A mistake in the job as written (no container) and one of its sweep.
study: base-and-sweep
type: pa
psd:
  total_mass: 0.1
  fractions:
    - {range: [7, 10], mass: 50}
    - {range: [3, 7], mass: 50}
sweep:
  parameters:
    container.diameter_dmx: [3, 5]
    seed: [1, 2]
