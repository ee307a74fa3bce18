/*
 * fuzz_h5run.c - libFuzzer target for the reader of HDF5 run files
 * (src/io/h5check.c, io_h5run_check_image: the check `suffsim archive` and
 * `suffsim replay` make of every run file).  The input is opened as an
 * in-memory file image (HDF5's core driver), so nothing touches the disk.
 * Replayed by ctest (no SUFFSIM_FUZZING), the input goes through
 * io_h5run_check, the child-process reader the commands use.
 * HDF5 leaks on some of its own error paths: run with
 * LSAN_OPTIONS=suppressions=tests/fuzz/lsan-hdf5.supp (README).
 */
#include "fuzz_common.h"

#include "io.h"

#include <hdf5.h>
#include <string.h>

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    core_error e;
    core_error_clear(&e);
#ifdef SUFFSIM_FUZZING
    /* In-process, so that libFuzzer sees the coverage. */
    const char *name = "fuzz.h5";
    int rc = io_h5run_check_image(name, data, size, &e);
#else
    /* Replays (ctest): the checker the commands use, which reads in a child
     * process, so an input that crashes libhdf5 itself must give an error. */
    char name[64];
    int fd = fuzz_memfile(data, size, name, sizeof name);
    int rc = io_h5run_check(name, &e);
    close(fd);
#endif
    if (rc != CORE_OK && !strstr(e.msg, name))
        abort(); /* every failure names the file */
    if (H5Fget_obj_count(H5F_OBJ_ALL, H5F_OBJ_ALL) != 0)
        abort(); /* an HDF5 object left open: a leak of ours */
    return 0;
}
