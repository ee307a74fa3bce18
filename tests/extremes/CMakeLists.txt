# Issue 7, stability at the extremes: every case prints a one-line verdict
# ("extremes: <case> -> ... (bounded result | clear error)"); docs/EXTREMES.md.
suffsim_add_test_file(test_extremes test_extremes.c
  LIBS suffsim_dem suffsim_analysis suffsim_io suffsim_psd suffsim_core
  LABELS extremes TIMEOUT 300)
# The 10^6-particle case (97,336 under ASan): its own label, so CI can pick it
# (ctest -L extremes-1e6) or leave it out (-LE extremes-1e6).
set_tests_properties(extremes.million_particles_build_and_step PROPERTIES
  LABELS "extremes;extremes-1e6")
# `suffsim criteria` on degenerate soil files.
suffsim_add_script_test(extremes.cli_criteria_degenerate_soils
  ${CMAKE_CURRENT_SOURCE_DIR}/criteria_degenerate.sh LABELS extremes TIMEOUT 120)
