# The full six-step SFT of PSD2 (thesis 4.3, Figs. 4.6-4.12), issue 13:
# every fraction poured, F5 (1.0-1.3 mm) and F6 (0.5-0.75 mm) included,
# nothing lumped, at 1/5 M and 1/2 M in a 5 x D_max cylinder.  The protocol
# is the one the PSD1 laboratory calibration chose (jobs/sft-psd1-lab*.yaml,
# docs/VALIDATION.md): the appendix B.1 scripts' material at E = 5e7 with
# the GSD2 script's stream deposition, 20 kPa.  The question: does the
# skeleton end at F4 and the fill start at F5?
# The overlap guard is at 2.0 of the smaller radius here, the engine's
# largest (1.0 in the calibration): at E = 5e7 a coarse grain (r 9 mm)
# landing at ~1.8 m/s on a pinned fine one (r 0.5 mm) overlaps it by about
# its radius (Hertz, delta ~ (m v^2 / E* sqrt(R*))^(2/5)), and the first
# try at 1.0 stopped in F1..F5 at both masses on exactly that (1.004 and
# 1.002 radii).  The thesis's LIGGGHTS runs have no such guard.  A guard
# changes no trajectory while it holds, so steps F1..F4 are bit for bit the
# calibrated protocol's; `overlap_max` in each step's metrics says how deep
# the fines were squeezed.  A stiffer E (8.8e7 for a 20 % margin at F5,
# ~1e9 at F6) would cost 1.3-4.5x the steps and leave the calibration.
# Size: about 1.4e5 spheres at 1/5 M (F6 alone 1.3e5) and 3.5e5 at 1/2 M;
# the time step is set by the 0.5 mm grains.  Hours on 2 cores: run it in
# the background, resumable (checkpoints every 10 minutes):
#   nohup suffsim run jobs/sft-psd2-full.yaml -j 1 --results R --db R/suffsim.db &
study: sft-psd2-full
type: sft
description: SFT of PSD2, all six steps, at 1/5 M and 1/2 M in a 5 x D_max cylinder
psd:
  file: soils/psd2.yaml
  mass_scale: 0.2
container: {diameter_dmax: 5}
material: {profile: b1-scripts, youngs_modulus: 5.0e+7}
deposition: {method: stream}
dem: {overlap_limit: 2.0, threads: 2}
compaction: {stress: 20}
sft: {steps: 6, plateau_tolerance: 0.02}
measure:
  sections: {spacing_dmax: 0.5, px_per_dmax: 20}
sweep:
  parameters:
    psd.mass_scale: [0.2, 0.5]
