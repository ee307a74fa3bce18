# A job file with exactly three mistakes (tests/io and tests/cli check that
# `suffsim validate` reports all three, each with file:line:column and path).
study: three-mistakes
type: criteria
psd:
  density: 2500
  fractions:
    - {d: 20, mass: 50}
    - {d: 10, mass: 30}
    - {d: 5, mass: 10}
    - {d: 1, mass: ten}
criteria:
  packing_model:
    rev_widht_dmax: 5
seed: -3
