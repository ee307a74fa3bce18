suffsim_add_test_file(test_dem test_dem.c LIBS suffsim_dem suffsim_core TIMEOUT 300)

# bench/dem-vs-liggghts --smoke: tiny A/B/C/D problems through both codes (not timed).
add_test(NAME dem.bench_smoke COMMAND bash ${CMAKE_SOURCE_DIR}/bench/dem-vs-liggghts --smoke --cases "A B C D")
set_tests_properties(dem.bench_smoke PROPERTIES LABELS bench-smoke TIMEOUT 300
  ENVIRONMENT "SUFFSIM_DEM_BENCH=$<TARGET_FILE:suffsim_dem_bench>"
  PASS_REGULAR_EXPRESSION "case=C particles=[0-9]+ steps=[0-9]+ suffsim_pps=[0-9.e+]+.*case=D particles=[0-9]+ suffsim_bed_steps=[0-9]+ liggghts_bed_steps=")
