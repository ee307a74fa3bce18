# Fault tests (issue 8): a full disk, damaged run files and databases, a
# read-only results directory, two runs of one study at once, hostile
# archives, and writes through `suffsim query`.  Each is a bash script; a
# test that needs root (mount) and cannot have it exits 77 (skipped).
foreach(t disk_full corrupt_files readonly_results concurrent_runs archives query_readonly busy_orphans)
  suffsim_add_script_test(faults.${t} ${CMAKE_CURRENT_SOURCE_DIR}/${t}.sh LABELS faults TIMEOUT 90)
  set_tests_properties(faults.${t} PROPERTIES SKIP_RETURN_CODE 77)
endforeach()
