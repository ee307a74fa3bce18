# Fuzz targets (issue 8).  Every build links each target with replay_main.c
# and replays the corpus and the kept regression inputs as a ctest test;
# -DSUFFSIM_FUZZ=ON with CC=clang also builds the libFuzzer binaries.
function(suffsim_fuzz_target name source)
  cmake_parse_arguments(F "" "" "LIBS;ENV" ${ARGN})
  add_executable(replay_${name} ${source} replay_main.c)
  target_link_libraries(replay_${name} PRIVATE ${F_LIBS})
  add_test(NAME fuzz.replay_${name}
           COMMAND replay_${name} ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${name}
                   ${CMAKE_CURRENT_SOURCE_DIR}/regressions/${name})
  set_tests_properties(fuzz.replay_${name} PROPERTIES
    ENVIRONMENT "SUFFSIM_SCHEMA_DIR=${CMAKE_SOURCE_DIR}/schemas;${F_ENV}")
  if(SUFFSIM_FUZZ)
    add_executable(fuzz_${name} ${source})
    target_compile_options(fuzz_${name} PRIVATE -fsanitize=fuzzer,address,undefined)
    target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
    target_compile_definitions(fuzz_${name} PRIVATE SUFFSIM_FUZZING=1)
    target_link_libraries(fuzz_${name} PRIVATE ${F_LIBS})
  endif()
endfunction()

suffsim_fuzz_target(yaml fuzz_yaml.c LIBS suffsim_io suffsim_psd suffsim_core)
suffsim_fuzz_target(png fuzz_png.c LIBS suffsim_analysis suffsim_io suffsim_core)
# HDF5 leaks on its own error paths and may ask malloc for absurd sizes
# (it handles NULL): see README.md.
suffsim_fuzz_target(h5run fuzz_h5run.c LIBS suffsim_io suffsim_core
  ENV "LSAN_OPTIONS=suppressions=${CMAKE_CURRENT_SOURCE_DIR}/lsan-hdf5.supp"
      "ASAN_OPTIONS=allocator_may_return_null=1")
suffsim_fuzz_target(archive fuzz_archive.c LIBS suffsim_io suffsim_core)
suffsim_fuzz_target(dump fuzz_dump.c LIBS suffsim_analysis suffsim_core)
