/*
 * fuzz_common.h - helpers shared by the fuzz targets whose readers take a
 * path, not a buffer: the input is written to an anonymous memory file
 * (memfd) and read back through /proc/self/fd/N, so no file is left behind.
 */
#ifndef SUFFSIM_FUZZ_COMMON_H
#define SUFFSIM_FUZZ_COMMON_H

#define _GNU_SOURCE
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <sys/mman.h>
#include <unistd.h>

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

/* The input as a file: returns its fd (close it when done) and fills path. */
static inline int fuzz_memfile(const uint8_t *data, size_t size, char *path, size_t psize)
{
    int fd = memfd_create("fuzz-input", MFD_CLOEXEC);
    if (fd < 0)
        abort();
    size_t done = 0;
    while (done < size) {
        ssize_t n = write(fd, data + done, size - done);
        if (n <= 0)
            abort();
        done += (size_t)n;
    }
    snprintf(path, psize, "/proc/self/fd/%d", fd);
    return fd;
}

#endif
