# The run engine: unit tests (C) and end-to-end tests of the CLI (shell).
suffsim_add_test_file(test_sched test_sched.c LIBS suffsim_sched suffsim_io suffsim_psd suffsim_core
                      LABELS sched)
