suffsim_add_test_file(test_psd test_psd.c LIBS suffsim_io suffsim_psd suffsim_core)
