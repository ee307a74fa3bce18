suffsim_add_test_file(test_dem test_dem.c LIBS suffsim_dem suffsim_core TIMEOUT 300)
