# A small PA REV sweep (thesis 4.3.3): SFT of PSD2 F1..F3 (finer fractions
# lumped into F3) over sample mass and cylinder diameter; the per-run
# metrics rev.rule_satisfied (eqs. 4.3/4.4) and rev.skeleton_formed (a height
# plateau before the last step) map where the skeleton forms.  Minutes.
study: rev-pa-small
type: sft
description: small REV sweep of SFTs of PSD2 over mass and cylinder diameter
psd:
  file: soils/psd2.yaml
  mass_scale: 0.2
  truncate: {below: 4.0, rule: lump}
container: {diameter_dmax: 3}
compaction: {stress: 20}
measure:
  sections: {enabled: false}
sweep:
  parameters:
    psd.mass_scale: [0.1, 0.2]
    container.diameter_dmax: [3, 5]
