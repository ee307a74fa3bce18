# End-to-end tests of the `suffsim` command (bash scripts; $SUFFSIM_BINARY is the binary).
foreach(script validate validate_table invalid robust criteria usage fidelity forget run_ids)
  suffsim_add_script_test(cli.${script} ${CMAKE_CURRENT_SOURCE_DIR}/${script}.sh TIMEOUT 300)
endforeach()
