# A 3 x 4 x 5 sweep (60 runs) of the synthetic job type: about 0.2 s per run,
# no physics.  Used by the run-engine tests and docs/run-engine.md.
#   suffsim run jobs/examples/synthetic.yaml --dry-run
#   suffsim run jobs/examples/synthetic.yaml -j 2
study: synthetic-demo
type: synthetic
description: exercise the run engine (sweeps, scheduler, database, HDF5 files)
seed: 1
synthetic:
  duration: 0.2
  samples: 10000
  particles: 200
  frames: 2
sweep:
  combine: product
  parameters:
    seed: [1, 2, 3]
    synthetic.a: [0.5, 1, 2, 4]
    synthetic.b: [0, 0.25, 0.5, 0.75, 1]
