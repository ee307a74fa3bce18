/*
 * spawn.c - run an external program (sbatch, squeue, sacct) with an argument
 * vector, never through a shell, and capture what it prints.  The Slurm back
 * end (slurm.c) is its user: every path and option it passes is one argv
 * element, so nothing in a path or a study name is ever interpreted.
 */
#include "sched_int.h"

#include <errno.h>
#include <fcntl.h>
#include <poll.h>
#include <string.h>
#include <sys/wait.h>
#include <unistd.h>

/* fork and exec rather than posix_spawn: <spawn.h> needs the system's
 * <sched.h>, which this directory's sched.h shadows on the include path. */

#define CAPTURE_MAX ((size_t)64 * 1024)

/* Read what is available on fd into b (up to CAPTURE_MAX); 1 at EOF. */
static int drain(int fd, core_buf *b)
{
    char chunk[4096];
    ssize_t n = read(fd, chunk, sizeof chunk);
    if (n < 0)
        return errno == EINTR || errno == EAGAIN ? 0 : 1;
    if (n == 0)
        return 1;
    if (b->len < CAPTURE_MAX) {
        size_t keep = (size_t)n;
        if (b->len + keep > CAPTURE_MAX)
            keep = CAPTURE_MAX - b->len;
        core_buf_append(b, chunk, keep);
    }
    return 0;
}

int sched_spawn_capture(char *const argv[], core_buf *out, core_buf *errout, int *status,
                        core_error *err)
{
    int po[2] = {-1, -1}, pe[2] = {-1, -1}, ex[2] = {-1, -1};
    int rc = CORE_OK;
    *status = -1;
    /* ex: the child's exec errno; a successful exec closes it (CLOEXEC) */
    if (pipe(po) != 0 || pipe(pe) != 0 || pipe(ex) != 0) {
        rc = core_error_set(err, CORE_EIO, "pipe: %s", strerror(errno));
        goto out_close;
    }
    fcntl(po[0], F_SETFD, FD_CLOEXEC);
    fcntl(pe[0], F_SETFD, FD_CLOEXEC);
    fcntl(ex[0], F_SETFD, FD_CLOEXEC);
    fcntl(ex[1], F_SETFD, FD_CLOEXEC);
    fflush(NULL);
    pid_t pid = fork();
    if (pid == 0) {
        int nul = open("/dev/null", O_RDONLY);
        if (nul >= 0)
            dup2(nul, 0);
        dup2(po[1], 1);
        dup2(pe[1], 2);
        execvp(argv[0], argv);
        int e = errno;
        ssize_t w = write(ex[1], &e, sizeof e);
        (void)w;
        _exit(127);
    }
    close(ex[1]);
    close(po[1]);
    close(pe[1]);
    ex[1] = po[1] = pe[1] = -1;
    if (pid < 0) {
        rc = core_error_set(err, CORE_EIO, "cannot start %s: %s", argv[0], strerror(errno));
        goto out_close;
    }
    int open_o = 1, open_e = 1;
    while (open_o || open_e) {
        struct pollfd p[2] = {{open_o ? po[0] : -1, POLLIN, 0}, {open_e ? pe[0] : -1, POLLIN, 0}};
        if (poll(p, 2, -1) < 0) {
            if (errno == EINTR)
                continue;
            break;
        }
        if (open_o && p[0].revents && drain(po[0], out))
            open_o = 0;
        if (open_e && p[1].revents && drain(pe[0], errout))
            open_e = 0;
    }
    while (waitpid(pid, status, 0) < 0 && errno == EINTR)
        ;
    int e = 0;
    ssize_t got;
    while ((got = read(ex[0], &e, sizeof e)) < 0 && errno == EINTR)
        ;
    if (got == (ssize_t)sizeof e)
        rc = core_error_set(err, e == ENOENT ? CORE_EINVAL : CORE_EIO, "cannot run %s: %s", argv[0],
                            e == ENOENT ? "not found on PATH" : strerror(e));
out_close:
    for (int k = 0; k < 2; k++) {
        if (po[k] >= 0)
            close(po[k]);
        if (pe[k] >= 0)
            close(pe[k]);
        if (ex[k] >= 0)
            close(ex[k]);
    }
    return rc;
}
