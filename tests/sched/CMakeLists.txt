# The run engine: unit tests (C) and end-to-end tests of the CLI (shell).
suffsim_add_test_file(test_sched test_sched.c LIBS suffsim_sched suffsim_io suffsim_psd suffsim_core
                      LABELS sched)
suffsim_add_script_test(sched.kill_resume ${CMAKE_CURRENT_SOURCE_DIR}/kill_resume.sh LABELS sched TIMEOUT 180)
suffsim_add_script_test(sched.crash ${CMAKE_CURRENT_SOURCE_DIR}/crash.sh LABELS sched TIMEOUT 120)
suffsim_add_script_test(sched.archive_replay ${CMAKE_CURRENT_SOURCE_DIR}/archive_replay.sh LABELS sched TIMEOUT 120)
suffsim_add_script_test(sched.query ${CMAKE_CURRENT_SOURCE_DIR}/query.sh LABELS sched TIMEOUT 60)
# The scheduler benchmark's smoke mode (100 no-op runs, no timing asserted);
# the full benchmark is bench/sched/scheduler_bench.sh (not a timed test).
add_test(NAME bench.scheduler_smoke COMMAND bash ${CMAKE_SOURCE_DIR}/bench/sched/scheduler_bench.sh --smoke)
set_tests_properties(bench.scheduler_smoke PROPERTIES LABELS bench-smoke TIMEOUT 120
  ENVIRONMENT "SUFFSIM_BINARY=$<TARGET_FILE:suffsim>")
suffsim_add_script_test(sched.stale_lock_task ${CMAKE_CURRENT_SOURCE_DIR}/stale.sh LABELS sched TIMEOUT 60)
suffsim_add_script_test(sched.h5files ${CMAKE_CURRENT_SOURCE_DIR}/h5files.sh LABELS sched TIMEOUT 60)
# Progress lines off a terminal: phase, SFT step, fractions that never go back.
suffsim_add_script_test(sched.progress ${CMAKE_CURRENT_SOURCE_DIR}/progress.sh LABELS sched TIMEOUT 180)
# The Slurm back end against a real single-node Slurm it starts itself
# (root, slurm-wlm and munge); exit 77 (skipped) where Slurm cannot start.
suffsim_add_script_test(sched.slurm ${CMAKE_CURRENT_SOURCE_DIR}/slurm.sh LABELS "sched;slurm" TIMEOUT 2400)
set_tests_properties(sched.slurm PROPERTIES SKIP_RETURN_CODE 77 RUN_SERIAL TRUE)
suffsim_add_script_test(sched.slurm_cli ${CMAKE_CURRENT_SOURCE_DIR}/slurm_cli.sh LABELS sched TIMEOUT 60)
suffsim_add_test_file(test_bind test_bind.c LIBS suffsim_sched suffsim_io suffsim_pack suffsim_psd suffsim_core
                      LABELS sched)
target_include_directories(test_bind PRIVATE ${CMAKE_SOURCE_DIR}/src/sched)
suffsim_add_script_test(sched.checkpoint ${CMAKE_CURRENT_SOURCE_DIR}/checkpoint.sh LABELS sched TIMEOUT 600)
# The job layer between the engine and the run: error hints, run progress.
suffsim_add_test_file(test_joblayer test_joblayer.c LIBS suffsim_sched suffsim_io suffsim_pack suffsim_psd suffsim_core
                      LABELS sched)
target_include_directories(test_joblayer PRIVATE ${CMAKE_SOURCE_DIR}/src/sched)
