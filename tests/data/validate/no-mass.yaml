# A pour without the sample's mass: the schema lets it through, the pour
# cannot run.
study: no-mass
type: pa
psd:
  fractions:
    - {range: [7, 10], mass: 50}
    - {range: [3, 7], mass: 50}
container: {diameter: 60}
