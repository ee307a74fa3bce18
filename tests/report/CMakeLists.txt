# The study report (issue 7): the SVG chart writer (unit tests) and
# `suffsim report` end to end, rendered by headless Chromium when installed.
suffsim_add_test_file(test_report test_plot.c LIBS suffsim_io suffsim_core)
suffsim_add_script_test(report.cli ${CMAKE_CURRENT_SOURCE_DIR}/report.sh TIMEOUT 300)
set_tests_properties(report.cli PROPERTIES SKIP_RETURN_CODE 77)
suffsim_add_script_test(report.sft_lab ${CMAKE_CURRENT_SOURCE_DIR}/sft_lab.sh TIMEOUT 300)
suffsim_add_script_test(report.first_week ${CMAKE_CURRENT_SOURCE_DIR}/first_week.sh TIMEOUT 300)
suffsim_add_script_test(report.st_seeds ${CMAKE_CURRENT_SOURCE_DIR}/st_seeds.sh TIMEOUT 300)
