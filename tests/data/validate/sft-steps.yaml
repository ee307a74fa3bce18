# More SFT steps than the psd has fractions.
study: sft-steps
type: sft
psd:
  total_mass: 0.1
  fractions:
    - {range: [7, 10], mass: 50}
    - {range: [3, 7], mass: 50}
container: {diameter: 60}
sft: {steps: 3}
