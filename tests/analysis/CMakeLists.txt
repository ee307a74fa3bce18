# Tests of the homogeneity analysis (issue 5).
suffsim_add_test_file(test_analysis test_analysis.c LIBS suffsim_analysis suffsim_io suffsim_core TIMEOUT 120)
suffsim_add_test_file(test_analysis_png test_analysis_png.c LIBS suffsim_analysis suffsim_io suffsim_core TIMEOUT 180)
suffsim_add_test_file(test_analysis_sections test_analysis_sections.c LIBS suffsim_analysis suffsim_core TIMEOUT 120)
suffsim_add_test_file(test_analysis_cells test_analysis_cells.c LIBS suffsim_analysis suffsim_core TIMEOUT 120)
