/*
 * forkserver.c - the process that forks the workers.
 *
 * The scheduler does not fork its workers itself: after every fork, each page
 * the scheduler then writes (SQLite's cache, malloc's arenas) would be copied
 * and its TLB entries shot down on every CPU, which on a virtual machine made
 * the scheduler's own page faults the bottleneck of short runs (half the time
 * of 1,000 no-op runs).  So the scheduler forks one small process up front,
 * which writes almost nothing and forks a worker per run on request.
 *
 * Protocol: the scheduler writes 8-byte commands (op, run index) to cmd_fd;
 * the fork server and the workers write text lines, each shorter than
 * PIPE_BUF so that they never interleave, to the event pipe:
 *   S <run> <pid>       the worker of run started
 *   P <run> <fraction> [<particle-steps> <sim. time> [<phase>]]
 *                       the worker reports progress (sink.c)
 *   X <run> <wstatus>   the worker ended (waitpid status)
 * The fork server dies with the scheduler, the workers with the fork server
 * (PR_SET_PDEATHSIG).
 */
#include "sched_int.h"

#include <ctype.h>
#include <errno.h>
#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/wait.h>
#include <unistd.h>
#ifdef __linux__
#include <sys/prctl.h>
#endif

enum { FS_LAUNCH = 1, FS_QUIT = 2, FS_MAX_CHILDREN = 1024 };

static int g_chld_fd = -1;

static void on_sigchld(int sig)
{
    (void)sig;
    int saved = errno;
    if (g_chld_fd >= 0 && write(g_chld_fd, "c", 1) < 0) {
        /* the pipe is full: a wake-up is pending anyway */
    }
    errno = saved;
}

static void put_event(int fd, const char *line, size_t n)
{
    while (write(fd, line, n) < 0 && errno == EINTR)
        ;
}

/* The fork server's main loop; never returns. */
static void server(int cmd_fd, int ev_fd, pid_t parent, sched_fs_child_fn child, void *ctx)
{
    /* signal fails only for an invalid signal number */
    (void)signal(SIGINT, SIG_IGN);
    (void)signal(SIGPIPE, SIG_IGN);
#ifdef __linux__
    prctl(PR_SET_PDEATHSIG, SIGKILL);
#endif
    if (getppid() != parent)
        _exit(3);
    int sp[2];
    if (pipe(sp) != 0)
        _exit(3);
    fcntl(sp[0], F_SETFL, O_NONBLOCK);
    fcntl(sp[1], F_SETFL, O_NONBLOCK);
    g_chld_fd = sp[1];
    struct sigaction sa;
    memset(&sa, 0, sizeof sa);
    sa.sa_handler = on_sigchld;
    sa.sa_flags = SA_NOCLDSTOP;
    sigaction(SIGCHLD, &sa, NULL);
    static pid_t pids[FS_MAX_CHILDREN];
    static uint32_t runs[FS_MAX_CHILDREN];
    int nkids = 0, quitting = 0;
    for (;;) {
        struct pollfd pfd[2] = {{sp[0], POLLIN, 0}, {cmd_fd, POLLIN, 0}};
        int np = quitting ? 1 : 2;
        if (quitting && nkids == 0)
            _exit(0);
        if (poll(pfd, (nfds_t)np, -1) < 0 && errno != EINTR)
            _exit(3);
        if (pfd[0].revents & POLLIN) {
            char drain[64];
            while (read(sp[0], drain, sizeof drain) > 0)
                ;
        }
        int status;
        pid_t pid;
        while ((pid = waitpid(-1, &status, WNOHANG)) > 0) {
            for (int k = 0; k < nkids; k++)
                if (pids[k] == pid) {
                    char line[64];
                    int n = snprintf(line, sizeof line, "X %u %d\n", runs[k], status);
                    put_event(ev_fd, line, (size_t)n);
                    pids[k] = pids[--nkids];
                    runs[k] = runs[nkids];
                    break;
                }
        }
        if (np == 2 && (pfd[1].revents & (POLLIN | POLLHUP))) {
            uint32_t cmd[2];
            ssize_t got = read(cmd_fd, cmd, sizeof cmd);
            if (got <= 0 || cmd[0] == FS_QUIT) {
                quitting = 1;
                continue;
            }
            if (got != (ssize_t)sizeof cmd || nkids >= FS_MAX_CHILDREN)
                _exit(3);
            pid_t me = getpid();
            pid = fork();
            if (pid == 0) {
                close(cmd_fd);
                close(sp[0]);
                close(sp[1]);
                (void)signal(SIGCHLD, SIG_DFL); /* fails only for an invalid number */
#ifdef __linux__
                prctl(PR_SET_PDEATHSIG, SIGKILL);
#endif
                if (getppid() != me)
                    _exit(3);
                child(ctx, cmd[1], ev_fd);
                _exit(3);
            }
            char line[64];
            int n = snprintf(line, sizeof line, "S %u %ld\n", cmd[1], (long)(pid > 0 ? pid : 0));
            if (pid > 0) {
                pids[nkids] = pid;
                runs[nkids++] = cmd[1];
                put_event(ev_fd, line, (size_t)n);
            } else {
                n = snprintf(line, sizeof line, "X %u %d\n", cmd[1], 3 << 8);
                put_event(ev_fd, line, (size_t)n);
            }
        }
    }
}

int sched_fs_start(sched_fs *fs, int close_fd, sched_fs_child_fn child, void *ctx, core_error *err)
{
    int cp[2], ep[2];
    memset(fs, 0, sizeof *fs);
    if (pipe(cp) != 0)
        return core_error_set(err, CORE_EIO, "pipe: %s", strerror(errno));
    if (pipe(ep) != 0) {
        close(cp[0]);
        close(cp[1]);
        return core_error_set(err, CORE_EIO, "pipe: %s", strerror(errno));
    }
    fflush(NULL);
    pid_t parent = getpid();
    pid_t pid = fork();
    if (pid < 0) {
        close(cp[0]);
        close(cp[1]);
        close(ep[0]);
        close(ep[1]);
        return core_error_set(err, CORE_EIO, "fork: %s", strerror(errno));
    }
    if (pid == 0) {
        close(cp[1]);
        close(ep[0]);
        if (close_fd >= 0)
            close(close_fd); /* the scheduler's lock stays the scheduler's */
        server(cp[0], ep[1], parent, child, ctx);
    }
    close(cp[0]);
    close(ep[1]);
    fcntl(ep[0], F_SETFL, O_NONBLOCK);
    fs->pid = pid;
    fs->cmd_fd = cp[1];
    fs->ev_fd = ep[0];
    return CORE_OK;
}

int sched_fs_launch(sched_fs *fs, size_t run, core_error *err)
{
    uint32_t cmd[2] = {FS_LAUNCH, (uint32_t)run};
    ssize_t n;
    while ((n = write(fs->cmd_fd, cmd, sizeof cmd)) < 0 && errno == EINTR)
        ;
    if (n != (ssize_t)sizeof cmd)
        return core_error_set(err, CORE_EIO, "the fork server is gone: %s", strerror(errno));
    return CORE_OK;
}

int sched_fs_read(sched_fs *fs, sched_fs_event_fn fn, void *ctx)
{
    for (;;) {
        ssize_t n = read(fs->ev_fd, fs->buf + fs->blen, sizeof fs->buf - 1 - fs->blen);
        if (n < 0 && errno == EINTR)
            continue;
        if (n <= 0)
            return n == 0 ? -1 : 0; /* EOF: everyone is gone; EAGAIN: nothing more */
        fs->blen += (size_t)n;
        fs->buf[fs->blen] = '\0';
        char *line = fs->buf, *nl;
        while ((nl = strchr(line, '\n'))) {
            *nl = '\0';
            char kind = line[0];
            /* "K run argument": the kind, the run's number and the argument,
             * the rest of the line (a progress line has several words) */
            if (kind) {
                const char *num = line + 1, *arg;
                char *e;
                unsigned long run = strtoul(num, &e, 10);
                for (arg = e; isspace((unsigned char)*arg); arg++)
                    ;
                if (e != num && *arg)
                    fn(ctx, kind, (size_t)run, arg);
            }
            line = nl + 1;
        }
        fs->blen = strlen(line);
        memmove(fs->buf, line, fs->blen);
    }
}

void sched_fs_stop(sched_fs *fs)
{
    uint32_t cmd[2] = {FS_QUIT, 0};
    if (fs->cmd_fd > 0) {
        if (write(fs->cmd_fd, cmd, sizeof cmd) < 0) {
            /* gone already */
        }
        close(fs->cmd_fd);
    }
    if (fs->pid > 0)
        while (waitpid(fs->pid, NULL, 0) < 0 && errno == EINTR)
            ;
    if (fs->ev_fd > 0)
        close(fs->ev_fd);
    memset(fs, 0, sizeof *fs);
}
