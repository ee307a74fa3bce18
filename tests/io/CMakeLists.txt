suffsim_add_test_file(test_io test_io.c LIBS suffsim_io suffsim_psd suffsim_core)
