# Tests of the homogeneity analysis (issue 5).
suffsim_add_test_file(test_analysis test_analysis.c LIBS suffsim_analysis suffsim_io suffsim_core TIMEOUT 120)
suffsim_add_test_file(test_analysis_png test_analysis_png.c LIBS suffsim_analysis suffsim_io suffsim_core TIMEOUT 180)
suffsim_add_test_file(test_analysis_sections test_analysis_sections.c LIBS suffsim_analysis suffsim_core TIMEOUT 120)
suffsim_add_test_file(test_analysis_cells test_analysis_cells.c LIBS suffsim_analysis suffsim_core TIMEOUT 120)

# The analysis benchmark (bench/analysis): built with the tests; its --smoke
# run is a ctest case labelled bench-smoke (a code-path check, not a timing).
add_executable(bench_analysis ${CMAKE_SOURCE_DIR}/bench/analysis/bench_analysis.c)
target_link_libraries(bench_analysis PRIVATE suffsim_analysis suffsim_io suffsim_core)
add_test(NAME bench.analysis_smoke COMMAND bench_analysis --smoke)
set_tests_properties(bench.analysis_smoke PROPERTIES LABELS bench-smoke TIMEOUT 60)
