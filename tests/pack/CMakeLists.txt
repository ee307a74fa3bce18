suffsim_add_test_file(test_pack test_pack.c LIBS suffsim_pack suffsim_io suffsim_psd suffsim_core)
suffsim_add_test_file(test_layered test_layered.c LIBS suffsim_pack suffsim_psd suffsim_core)
suffsim_add_script_test(pack.jobs ${CMAKE_CURRENT_SOURCE_DIR}/jobs.sh TIMEOUT 600)
suffsim_add_script_test(pack.frames ${CMAKE_CURRENT_SOURCE_DIR}/frames.sh TIMEOUT 300)
