# A tiny MFBA packing for the job-type smoke test (seconds).
study: mfba-tiny
type: mfba
psd:
  file: ../../../jobs/soils/psd2.yaml
  truncate: {below: 6.0, rule: lump}
mfba: {box_dmax: 2.5}
measure:
  sections: {spacing_dmax: 0.5, px_per_dmax: 10, max_div: 2}
