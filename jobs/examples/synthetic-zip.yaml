# Zipped sweep: the i-th values of every list go together (3 runs, not 9).
study: synthetic-zip
type: synthetic
synthetic:
  duration: 0.01
sweep:
  combine: zip
  parameters:
    synthetic.a: [1, 2, 3]
    synthetic.b: [10, 20, 30]
    seed: [7, 8, 9]
