# The first five steps of the full SFT of PSD2 (jobs/sft-psd2-full.yaml),
# F1 .. F1..F5, every fraction poured and nothing lumped, at 1/5 M and 1/2 M
# in a 5 x D_max cylinder, with the same protocol, material and guard.  Each
# SFT step k draws its grains and its pour from the run seed's substream k
# alone (src/pack/sft_run.c), so these five steps are the six-step job's
# first five.  One run of this job fits a working session on the 2-core
# machine (about 11 G particle-steps at 1/5 M, 28 G at 1/2 M), one of F1..F6
# does not (about 2e11 particle-steps at 1/5 M, 6 h), and these answer the
# thesis's question at F4/F5: does the skeleton end at F4 and the fill
# start at F5?  Seeds 1..3 at each mass, for the spread: seed 1
# is the six-step job's seed.  Run it in the background:
#   nohup suffsim run jobs/sft-psd2-f1f5.yaml -j 1 --results R --db R/suffsim.db &
study: sft-psd2-f1f5
type: sft
description: SFT of PSD2, its first five steps (F1..F5), at 1/5 M and 1/2 M in a 5 x D_max cylinder
psd:
  file: soils/psd2.yaml
  mass_scale: 0.2
container: {diameter_dmax: 5}
material: {profile: b1-scripts, youngs_modulus: 5.0e+7}
deposition: {method: stream}
dem: {overlap_limit: 2.0, threads: 2}
compaction: {stress: 20}
sft: {steps: 5, plateau_tolerance: 0.02}
measure:
  sections: {spacing_dmax: 0.5, px_per_dmax: 20}
sweep:
  parameters:
    psd.mass_scale: [0.2, 0.5]
    seed: [1, 2, 3]
