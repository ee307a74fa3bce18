# A tiny pour for the job-type smoke test (seconds).
study: pa-tiny
type: pa
psd:
  file: ../../../jobs/soils/psd2.yaml
  mass_scale: 0.05
  truncate: {below: 4.0, rule: lump}
container: {diameter_dmax: 3}
compaction: {stress: 20}
measure:
  sections: {spacing_dmax: 0.5, px_per_dmax: 10, max_div: 3}
