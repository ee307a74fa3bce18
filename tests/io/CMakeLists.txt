suffsim_add_test_file(test_io test_io.c LIBS suffsim_io suffsim_psd suffsim_core)
# Self-describing HDF5 run files, read by h5py (issue 16).
suffsim_add_script_test(io.h5_self_describing ${CMAKE_CURRENT_SOURCE_DIR}/h5_self_describing.sh TIMEOUT 300)
set_tests_properties(io.h5_self_describing PROPERTIES SKIP_RETURN_CODE 77)
