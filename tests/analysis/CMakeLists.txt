# Tests of the homogeneity analysis (issue 5).
suffsim_add_test_file(test_analysis test_analysis.c LIBS suffsim_analysis suffsim_io suffsim_core TIMEOUT 120)
suffsim_add_test_file(test_analysis_png test_analysis_png.c LIBS suffsim_analysis suffsim_io suffsim_core TIMEOUT 180)
suffsim_add_test_file(test_analysis_formats test_analysis_formats.c LIBS suffsim_analysis suffsim_io suffsim_core TIMEOUT 120)
suffsim_add_test_file(test_analysis_sections test_analysis_sections.c LIBS suffsim_analysis suffsim_core TIMEOUT 120)
suffsim_add_test_file(test_analysis_cells test_analysis_cells.c LIBS suffsim_analysis suffsim_core TIMEOUT 120)
suffsim_add_test_file(test_analysis_ch3d test_analysis_ch3d.c LIBS suffsim_analysis suffsim_core TIMEOUT 120)

# The analysis benchmark (bench/analysis): built with the tests; its --smoke
# run is a ctest case labelled bench-smoke (a code-path check, not a timing).
add_executable(bench_analysis ${CMAKE_SOURCE_DIR}/bench/analysis/bench_analysis.c)
target_link_libraries(bench_analysis PRIVATE suffsim_analysis suffsim_io suffsim_core)
add_test(NAME bench.analysis_smoke COMMAND bench_analysis --smoke)
set_tests_properties(bench.analysis_smoke PROPERTIES LABELS bench-smoke TIMEOUT 60)

# The exact voro++ oracle of the Laguerre cell test: voro++'s library
# (Debian voro++-dev, a test dependency) prints the cell volumes at full
# precision.  Without it the test compares with the `voro++` command's six
# printed digits only.
find_path(SUFFSIM_VORO_INCLUDE voro++/voro++.hh)
find_library(SUFFSIM_VORO_LIB voro++)
include(CheckLanguage)
check_language(CXX)
if(SUFFSIM_VORO_INCLUDE AND SUFFSIM_VORO_LIB AND CMAKE_CXX_COMPILER)
  enable_language(CXX)
  add_executable(voro_exact voro_exact.cc)
  # C-only warning flags and the sanitizers of the C build are not for it.
  set_target_properties(voro_exact PROPERTIES COMPILE_OPTIONS "-O2;-Wall" LINK_OPTIONS "")
  target_include_directories(voro_exact PRIVATE ${SUFFSIM_VORO_INCLUDE}/voro++)
  target_link_libraries(voro_exact PRIVATE ${SUFFSIM_VORO_LIB})
  target_compile_definitions(test_analysis_cells PRIVATE SUFFSIM_VORO_EXACT="$<TARGET_FILE:voro_exact>")
  add_dependencies(test_analysis_cells voro_exact)
else()
  message(STATUS "voro++-dev or a C++ compiler not found: the Laguerre cell test compares with voro++'s printed digits only")
endif()

# `suffsim ch` on JPEG, TIFF (16-bit stacks) and a run's dump (issue 16); the
# images are made at test time by /usr/bin/python3 (numpy, PIL, tifffile).
suffsim_add_script_test(analysis.ch_formats ${CMAKE_CURRENT_SOURCE_DIR}/ch_formats.sh TIMEOUT 600)
set_tests_properties(analysis.ch_formats PROPERTIES SKIP_RETURN_CODE 77)

# `suffsim ch --3d` (issue 17): the lattice, the TIFF and PNG-slice round
# trips of a voxelised packing, the usage errors.
suffsim_add_script_test(analysis.ch3d ${CMAKE_CURRENT_SOURCE_DIR}/ch3d.sh TIMEOUT 300)

# The pore network (issue 17, items 2 and 3): constrictions, pores, the
# regular triangulation against voro++'s neighbours, D_c* against brute force.
# Not under valgrind (label no-valgrind, tests/valgrind/run-suite.sh): CGAL's
# interval filters set the FPU's rounding mode, which valgrind ignores, so its
# predicates go wrong there (the lattice case never ends); the ASan/UBSan pass
# runs these cases.
suffsim_add_test_file(test_analysis_csd test_analysis_csd.c LIBS suffsim_analysis suffsim_core TIMEOUT 300
                      LABELS no-valgrind)

# `suffsim csd` (issue 17): lattices, --soil, --fractions, the errors.
suffsim_add_script_test(analysis.csd ${CMAKE_CURRENT_SOURCE_DIR}/csd.sh TIMEOUT 120)

# measure.csd in a job (issue 17, item 2): a lattice's and a tiny pour's pore
# network in the database (tables csd, csd_dc, metrics csd.*, csd_summary),
# none without the key, the report's csd figure, the schema's refusals.
suffsim_add_script_test(analysis.csd_job ${CMAKE_CURRENT_SOURCE_DIR}/csd_job.sh TIMEOUT 300)
