# A tiny suffusion-test case for the job-type smoke test (seconds): PSD1 of
# the ST (Table 6.4) at 1/20 of the sample, F6..F9 lumped into F5, two
# layers poured and compacted one by one (ST-A's preparation).  (A descending
# placement of so few particles can leave a sphere rolling for ever: the
# unit tests in tests/pack/test_layered.c cover it.)
study: st-tiny
type: st
psd:
  file: ../../../jobs/soils/psd1-st.yaml
  mass_scale: 0.05
  truncate: {below: 10.0, rule: lump}
container: {diameter_dmax: 3}
compaction: {stress: 20}
material: {youngs_modulus: 5.0e+7}
dem: {insertion_fraction: 0.4, settle_tmin: 0.1}
measure:
  sections: {px_per_dmax: 10, max_div: 3}
st:
  case: ST-A1
  preparation: layers
  layers: 2
  measured: {porosity: 27.54, washout: 0, moved: [F6, F7, F8, F9]}
