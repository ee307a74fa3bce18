# A valid criteria job: PSD1 from the soil library, with an anchor, an alias
# and a merge key, and the SFT heights of thesis Table 5.3 (C_H,Exp = 70.6 %).
study: psd1-assessment
type: criteria
description: internal stability of PSD1 and its experimental homogeneity (Table 5.3)
anchors:
  table_5_3: &table_5_3
    srt_heights: [15.20, 19.70, 20.55, 21.70, 21.50, 21.90, 21.70]
    asl_heights: [15.20, 21.36, 22.28, 24.93, 25.10, 25.14, 26.7]
psd:
  file: ../../jobs/soils/psd1.yaml
experimental_homogeneity:
  <<: *table_5_3
  srt_at: 4      # h_max,SRT is read at F1..4 (D_s = F4), not the column maximum
  asl_at: 5      # h_max,S,ASL is read at F1..5, as Table 5.3 does
  h_field: 22.70
