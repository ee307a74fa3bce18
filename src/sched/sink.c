/*
 * sink.c - the result sink a job type writes to, wired to the run's result
 * record (metrics, cells) and its HDF5 file (opened on the first bulk write,
 * with the run's parameters and the suffsim version as root attributes).
 */
#include "sched_int.h"
#include "suffsim_version.h"

#include <math.h>
#include <stdio.h>
#include <string.h>
#include <unistd.h>

void sched_sink_init(sched_sink *s, sched_result *r)
{
    sched_result_init(r);
    memset(s, 0, sizeof *s);
    s->result = r;
    s->progress_fd = -1;
}

int sched_sink_metric(sched_sink *s, const char *name, double value, const char *unit)
{
    return sched_sink_metric_tol(s, name, value, unit, 0.0);
}

int sched_sink_metric_tol(sched_sink *s, const char *name, double value, const char *unit,
                          double rel_tol)
{
    int rc = sched_result_add_metric(s->result, name, value, unit, rel_tol);
    if (rc == CORE_EEXIST && s->resumed) {
        /* a resumed run records again what it recorded before its
         * checkpoint: the same value is no news.  The same means
         * bit-identical (a resumed run is deterministic), so the comparison
         * of the bytes is meant. */
        for (size_t i = 0; i < s->result->nmetrics; i++)
            if (strcmp(s->result->metrics[i].name, name) == 0 &&
                // NOLINTNEXTLINE(bugprone-suspicious-memory-comparison,cert-exp42-c,cert-flp37-c)
                memcmp(&s->result->metrics[i].value, &value, sizeof value) == 0)
                return CORE_OK;
    }
    if (rc == CORE_EEXIST)
        core_log(CORE_LOG_WARN, "metric '%s' given twice; the first value is kept", name);
    return rc;
}

int sched_sink_cell(sched_sink *s, const char *table, long row, const char *column, double value,
                    const char *text)
{
    return sched_result_add_cell(s->result, table, row, column, value, text);
}

static int open_h5(sched_sink *s)
{
    if (s->h5)
        return CORE_OK;
    if (s->error)
        return s->error;
    core_error *e = &s->h5err;
    int rc = io_h5run_create(s->h5_path, &s->h5, e);
    if (!rc && !(rc = io_h5run_attr(s->h5, "run_id", s->run_id, e)) &&
        !(rc = io_h5run_attr(s->h5, "study", s->study, e)) &&
        !(rc = io_h5run_attr(s->h5, "parameters", s->params_json, e)) &&
        !(rc = io_h5run_attr(s->h5, "suffsim_version", SUFFSIM_VERSION, e)))
        rc = io_h5run_attr(s->h5, "suffsim_git_commit", SUFFSIM_GIT_COMMIT, e);
    if (rc) {
        if (s->h5)
            io_h5run_abort(s->h5);
        s->h5 = NULL;
        s->error = rc;
    }
    return rc;
}

static int bulk(sched_sink *s, const char *path, int ndims, const size_t *dims, io_h5_type t,
                const void *data)
{
    int rc = open_h5(s);
    if (!rc && (rc = io_h5run_dataset(s->h5, path, ndims, dims, t, data, &s->h5err)))
        s->error = rc;
    return rc;
}

int sched_sink_dataset(sched_sink *s, const char *path, int ndims, const size_t *dims,
                       const double *data)
{
    return bulk(s, path, ndims, dims, IO_H5_F64, data);
}

int sched_sink_dataset_u8(sched_sink *s, const char *path, int ndims, const size_t *dims,
                          const uint8_t *data)
{
    return bulk(s, path, ndims, dims, IO_H5_U8, data);
}

static int dump_frame(sched_sink *s, const sched_frame *f)
{
    int rc = CORE_OK;
    if (!s->dump && (rc = io_dump_create(s->dump_path, &s->dump, &s->h5err)))
        return rc;
    io_dump_frame_data d = {f->step,     f->n,  f->position, f->velocity, f->radius,
                            f->fraction, f->id, {0, 0, 0},   {0, 0, 0},   {0, 0, 0}};
    for (int a = 0; a < 3; a++) {
        d.periodic[a] = f->periodic && f->periodic[a];
        if (f->box) {
            d.lo[a] = f->box[a];
            d.hi[a] = f->box[3 + a];
        } else {
            double lo = INFINITY, hi = -INFINITY;
            for (size_t i = 0; i < f->n; i++) {
                lo = fmin(lo, f->position[3 * i + a] - f->radius[i]);
                hi = fmax(hi, f->position[3 * i + a] + f->radius[i]);
            }
            d.lo[a] = f->n ? lo : 0.0;
            d.hi[a] = f->n ? hi : 0.0;
        }
    }
    return io_dump_frame(s->dump, &d, &s->h5err);
}

int sched_sink_frame(sched_sink *s, const sched_frame *f)
{
    int rc = open_h5(s);
    if (!rc && (rc = io_h5run_frame(s->h5, f->time, f->n, f->position, f->radius, f->fraction,
                                    f->velocity, f->contacts, &s->h5err)))
        s->error = rc;
    if (!rc && s->dump_path && (rc = dump_frame(s, f)))
        s->error = rc;
    return rc;
}

void sched_sink_counts(sched_sink *s, long long particles, long long steps)
{
    s->result->particles = particles;
    s->result->steps = steps;
}

void sched_sink_progress(sched_sink *s, double fraction)
{
    sched_sink_report(s, fraction, NULL, -1.0, -1.0);
}

void sched_sink_report(sched_sink *s, double fraction, const char *phase, double sim_time,
                       double particle_steps)
{
    if (s->progress_fd < 0)
        return;
    double now = core_time_wall();
    if (now - s->last_progress < 0.25 && fraction < 1.0)
        return;
    s->last_progress = now;
    /* "P <run> <fraction> [<particle-steps> <simulated time> [<phase>]]", one
     * line shorter than PIPE_BUF (forkserver.c); the phase has no newline */
    char line[256];
    double f = fraction < 0 ? 0 : fraction > 1 ? 1 : fraction;
    int n;
    if (particle_steps < 0 && !(phase && *phase))
        n = snprintf(line, sizeof line, "P %ld %.6f\n", sched_worker_progress_run, f);
    else
        n = snprintf(line, sizeof line, "P %ld %.6f %.17g %.17g %.160s\n",
                     sched_worker_progress_run, f, particle_steps, sim_time,
                     phase && *phase ? phase : "-");
    if (n >= (int)sizeof line)
        n = (int)sizeof line - 1;
    for (int k = 0; k < n - 1; k++)
        if (line[k] == '\n' || line[k] == '\r')
            line[k] = ' ';
    line[n - 1] = '\n';
    if (write(s->progress_fd, line, (size_t)n) < 0) {
        /* the scheduler is gone or slow: progress is best effort */
    }
}

int sched_sink_should_stop(const sched_sink *s)
{
    return s->stop && *s->stop;
}
