suffsim_add_test_file(test_core test_core.c LIBS suffsim_core)
