# Suffusion-test validation cases of the thesis (section 6.4, Table 6.3,
# appendix A.2): PSD1 as reconstituted with glass beads for the ST (Table
# 6.4, jobs/soils/psd1-st.yaml: 4 layers of 1247 g, 4.988 kg) in the ST
# cylinder of 139 mm (the apparatus of chapter 3, the LIGGGHTS region of
# appendix B.1: +-69.5 mm; 5.1 x D_max), each layer compacted to 20 kPa (the
# constant stress of the ST, 6.4.1; scaled with E as the other jobs), one run
# per case, zipped.  Recorded per run: the C_H of an image of each layer's
# top surface (D_max/2 below the layer's top) and its COV over the 4 layers
# (Table 6.3's measure), next to the thesis's numbers, and the packing
# model's suffusive and mobile fractions of the soil as given (Table 6.5)
# next to the fractions found to have moved (6.4.4).
#
# Truncation (fidelity profiles below): F9 alone (15 %, 1.5 mm beads) would
# be 169,000 particles and F8 another 4,900 (the whole sample 176,000, with
# a time step 5x smaller than at 8 mm): hours per case on 2 cores.  The
# fines are lumped into the finest kept fraction as beads of its diameter,
# as the thesis itself built everything below F9 in as F9 beads of the same
# mass (6.4.2):
#   default  below 6 mm lumped into F6 (8 mm, carrying 25.5 %): ~2,400
#            particles per sample, the 7 cases in minutes on 2 cores
#   fines    below 4 mm lumped into F7 (5 mm, 22.3 %): ~7,500 particles and a
#            1.6x shorter step, about 5x the cost (one pour and compaction of
#            the whole sample took 57 s of CPU)
#   (`fidelity: fines` below selects it)
# The criteria are assessed on the psd before truncation (all 9 fractions).
#
# Measured data (plain data of the thesis, per case):
#   ch_cov        Table 6.3 (COV of the layers' surface C_H, %); ST-D1 has none
#   porosity      appendix A.2, saturation phase n (%): Tables A.6-A.11; ST-D2
#                 has no table; Table A.11 (ST-D1) repeats Table A.10 (ST-C1)
#                 number for number, so D1's value may be a copy
#   permeability  appendix A.2, mean k of the percolation stages (m/s)
#   washout       0 %: "no global washout could be observed" (6.4.4); a fleece
#                 at the bottom kept particles in (6.4.1)
#   moved         6.4.4: "the biggest mobile particle ... 8 mm" (F6 of Table
#                 6.4), F8 and F9 transported from layer 4 to 1 in every test
#                 (Figs. 6.21, 6.22): F6..F9 moved
#   suffusive     6.4.4: "the biggest suffusive particle had a diameter of
#                 5 mm" (F7 of Table 6.4): F7..F9
# Preparations (Table 6.3, Fig. 6.14; docs/packing.md has the details):
#   ST-A1..A3  layers: 4 layers poured one by one, each compacted (the A
#              variants differ in fleece/dough at the contacts, not modelled:
#              the three runs differ in seed only)
#   ST-B1      at_once: the whole sample at once
#   ST-C1      sublayers: 4 layers of 2 sublayers ("8 layers")
#   ST-D1      descending per layer: in each layer the fractions coarsest first
#   ST-D2      descending over the whole sample: one band per fraction
study: st-validation
type: st
description: the seven suffusion-test preparations of Table 6.3 on PSD1 (Table 6.4)
psd:
  file: soils/psd1-st.yaml
  truncate: {below: 6.0, rule: lump}
container: {diameter: 139}
fidelity: default
fidelities:
  default:
    psd.truncate.below: 6.0
  fines:
    psd.truncate.below: 4.0
compaction: {stress: 20}
material: {youngs_modulus: 5.0e+7}
# settle_tmin 0.1 s: a placement's particles start at rest and fall, so the
# settling test cannot pass before they land; 0.3 s per placement would
# triple the cost of the 28 placements of ST-D1.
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
    st.case: [ST-A1, ST-A2, ST-A3, ST-B1, ST-C1, ST-D1, ST-D2]
    st.preparation: [layers, layers, layers, at_once, sublayers, descending, descending]
    st.descending: [per_layer, per_layer, per_layer, per_layer, per_layer, per_layer, whole_sample]
    seed: [1, 2, 3, 1, 1, 1, 1]
    st.measured:
      - {<<: *found, ch_cov: 16.85, porosity: 30.93, permeability: 4.50e-3}  # ST-A1, Tables 6.3, A.6
      - {<<: *found, ch_cov: 15.36, porosity: 33.15, permeability: 4.72e-3}  # ST-A2, Tables 6.3, A.7
      - {<<: *found, ch_cov: 17.17, porosity: 32.10, permeability: 4.20e-3}  # ST-A3, Tables 6.3, A.8
      - {<<: *found, ch_cov: 24.89, porosity: 33.15, permeability: 4.54e-3}  # ST-B1, Tables 6.3, A.9
      - {<<: *found, ch_cov: 13.89, porosity: 27.54, permeability: 2.96e-3}  # ST-C1, Tables 6.3, A.10
      - {<<: *found, porosity: 27.54, permeability: 2.96e-3}                 # ST-D1, Table A.11 (= A.10)
      - {<<: *found, ch_cov: 1.89}                                           # ST-D2, Table 6.3
