# A tiny SFT for the job-type smoke test (seconds): F1..F3 of PSD2.
study: sft-tiny
type: sft
psd:
  file: ../../../jobs/soils/psd2.yaml
  mass_scale: 0.05
  truncate: {below: 4.0, rule: lump}
container: {diameter_dmax: 3}
measure:
  sections: {enabled: false}
