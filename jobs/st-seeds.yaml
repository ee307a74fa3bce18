# Table 6.3's preparations with ten seeds each (issue 14, item 6): the
# suffusion-test packings of jobs/st-validation.yaml (PSD1 of Table 6.4 in
# glass beads, the 139 mm ST cylinder, four layers, 20 kPa, below 6 mm lumped
# into F6), but one case per preparation with seeds 1..10, because A1, A2 and
# A3 are one preparation (layers) that differs only in the seed: their COV of
# C_H (5.3 / 17.7 / 9.6 % with one seed each) shows that a seed scatters more
# than most gaps of Table 6.3, so no ranking can be read from one seed.
#   ST-A   layers poured and compacted one by one (A1..A3: 16.85, 15.36,
#          17.17 %, mean 16.46 %)
#   ST-B1  the whole sample at once (24.89 %)
#   ST-C1  layers of two sublayers (13.89 %)
#   ST-D1  each layer coarsest fraction first (not in Table 6.3's C_H column)
#   ST-D2  the whole sample coarsest first (1.89 %)
#   ST-D1-s10  ST-D1 with the settle check at v_eq < 10 mm/s instead of 1:
#          in 4 of its first 7 seeds a layer's few F1 beads (7 of 27 mm per
#          layer, placed first) were still rolling at 1-8 mm/s after 30 s, as
#          a sphere without rolling resistance does on a flat bed, and the run
#          stopped (CORE_EFAIL, "the bed did not settle")
# 60 runs, the first 50 seed by seed (a study stopped early has every case at the same
# seeds); scripts/st-seeds.py DB gives per case the mean COV of C_H with its
# 95 % interval and, per pair of cases, Welch's t and its two-sided p.
#   suffsim run jobs/st-seeds.yaml -j 2 && /usr/bin/python3 scripts/st-seeds.py suffsim.db
study: st-seeds
type: st
description: the suffusion-test preparations of Table 6.3, ten seeds each
psd:
  file: soils/psd1-st.yaml
  truncate: {below: 6.0, rule: lump}
container: {diameter: 139}
compaction: {stress: 20}
material: {youngs_modulus: 5.0e+7}
dem: {insertion_fraction: 0.4, settle_tmin: 0.1}
measure:
  layers: 4
  sections: {px_per_dmax: 20, max_div: 5}
anchors:
  found: &found
    washout: 0
    moved: [F6, F7, F8, F9]
    suffusive: [F7, F8, F9]
st:
  layers: 4
sweep:
  combine: zip
  parameters:
    st.case: [
      ST-A, ST-B1, ST-C1, ST-D1, ST-D2, ST-A, ST-B1, ST-C1, ST-D1, ST-D2, ST-A, ST-B1, ST-C1,
      ST-D1, ST-D2, ST-A, ST-B1, ST-C1, ST-D1, ST-D2, ST-A, ST-B1, ST-C1, ST-D1, ST-D2, ST-A,
      ST-B1, ST-C1, ST-D1, ST-D2, ST-A, ST-B1, ST-C1, ST-D1, ST-D2, ST-A, ST-B1, ST-C1, ST-D1,
      ST-D2, ST-A, ST-B1, ST-C1, ST-D1, ST-D2, ST-A, ST-B1, ST-C1, ST-D1, ST-D2, ST-D1-s10,
      ST-D1-s10, ST-D1-s10, ST-D1-s10, ST-D1-s10, ST-D1-s10, ST-D1-s10, ST-D1-s10, ST-D1-s10,
      ST-D1-s10]
    st.preparation: [
      layers, at_once, sublayers, descending, descending, layers, at_once, sublayers,
      descending, descending, layers, at_once, sublayers, descending, descending, layers,
      at_once, sublayers, descending, descending, layers, at_once, sublayers, descending,
      descending, layers, at_once, sublayers, descending, descending, layers, at_once,
      sublayers, descending, descending, layers, at_once, sublayers, descending, descending,
      layers, at_once, sublayers, descending, descending, layers, at_once, sublayers,
      descending, descending, descending, descending, descending, descending, descending,
      descending, descending, descending, descending, descending]
    st.descending: [
      per_layer, per_layer, per_layer, per_layer, whole_sample, per_layer, per_layer,
      per_layer, per_layer, whole_sample, per_layer, per_layer, per_layer, per_layer,
      whole_sample, per_layer, per_layer, per_layer, per_layer, whole_sample, per_layer,
      per_layer, per_layer, per_layer, whole_sample, per_layer, per_layer, per_layer,
      per_layer, whole_sample, per_layer, per_layer, per_layer, per_layer, whole_sample,
      per_layer, per_layer, per_layer, per_layer, whole_sample, per_layer, per_layer,
      per_layer, per_layer, whole_sample, per_layer, per_layer, per_layer, per_layer,
      whole_sample, per_layer, per_layer, per_layer, per_layer, per_layer, per_layer,
      per_layer, per_layer, per_layer, per_layer]
    seed: [
      1, 1, 1, 1, 1, 2, 2, 2, 2, 2, 3, 3, 3, 3, 3, 4, 4, 4, 4, 4, 5, 5, 5, 5, 5, 6, 6, 6, 6, 6,
      7, 7, 7, 7, 7, 8, 8, 8, 8, 8, 9, 9, 9, 9, 9, 10, 10, 10, 10, 10, 1, 2, 3, 4, 5, 6, 7, 8,
      9, 10]
    dem.settle_speed: [
      0.001, 0.001, 0.001, 0.001, 0.001, 0.001, 0.001, 0.001, 0.001, 0.001, 0.001, 0.001,
      0.001, 0.001, 0.001, 0.001, 0.001, 0.001, 0.001, 0.001, 0.001, 0.001, 0.001, 0.001,
      0.001, 0.001, 0.001, 0.001, 0.001, 0.001, 0.001, 0.001, 0.001, 0.001, 0.001, 0.001,
      0.001, 0.001, 0.001, 0.001, 0.001, 0.001, 0.001, 0.001, 0.001, 0.001, 0.001, 0.001,
      0.001, 0.001, 0.01, 0.01, 0.01, 0.01, 0.01, 0.01, 0.01, 0.01, 0.01, 0.01]
    st.measured:
      - {<<: *found, ch_cov: 16.46}
      - {<<: *found, ch_cov: 24.89}
      - {<<: *found, ch_cov: 13.89}
      - *found
      - {<<: *found, ch_cov: 1.89}
      - {<<: *found, ch_cov: 16.46}
      - {<<: *found, ch_cov: 24.89}
      - {<<: *found, ch_cov: 13.89}
      - *found
      - {<<: *found, ch_cov: 1.89}
      - {<<: *found, ch_cov: 16.46}
      - {<<: *found, ch_cov: 24.89}
      - {<<: *found, ch_cov: 13.89}
      - *found
      - {<<: *found, ch_cov: 1.89}
      - {<<: *found, ch_cov: 16.46}
      - {<<: *found, ch_cov: 24.89}
      - {<<: *found, ch_cov: 13.89}
      - *found
      - {<<: *found, ch_cov: 1.89}
      - {<<: *found, ch_cov: 16.46}
      - {<<: *found, ch_cov: 24.89}
      - {<<: *found, ch_cov: 13.89}
      - *found
      - {<<: *found, ch_cov: 1.89}
      - {<<: *found, ch_cov: 16.46}
      - {<<: *found, ch_cov: 24.89}
      - {<<: *found, ch_cov: 13.89}
      - *found
      - {<<: *found, ch_cov: 1.89}
      - {<<: *found, ch_cov: 16.46}
      - {<<: *found, ch_cov: 24.89}
      - {<<: *found, ch_cov: 13.89}
      - *found
      - {<<: *found, ch_cov: 1.89}
      - {<<: *found, ch_cov: 16.46}
      - {<<: *found, ch_cov: 24.89}
      - {<<: *found, ch_cov: 13.89}
      - *found
      - {<<: *found, ch_cov: 1.89}
      - {<<: *found, ch_cov: 16.46}
      - {<<: *found, ch_cov: 24.89}
      - {<<: *found, ch_cov: 13.89}
      - *found
      - {<<: *found, ch_cov: 1.89}
      - {<<: *found, ch_cov: 16.46}
      - {<<: *found, ch_cov: 24.89}
      - {<<: *found, ch_cov: 13.89}
      - *found
      - {<<: *found, ch_cov: 1.89}
      - *found
      - *found
      - *found
      - *found
      - *found
      - *found
      - *found
      - *found
      - *found
      - *found
