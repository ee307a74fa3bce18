/*
 * job_synthetic.c - the `synthetic` job type: a cheap deterministic
 * computation with a configurable run time, failure, invalid-input and crash
 * rates, for testing the run engine (and as a template for real job types).
 *
 * Every number comes from the run's Philox streams: stream 0 of the seed for
 * the samples, a stream keyed by the run id for the run's fate (fail, crash,
 * reject its input, or succeed), so the same runs fail on every machine and in every order.
 */
#include "sched.h"

#include <math.h>
#include <signal.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

enum { FATE_STREAM = 0x5E7E };

static void nap(double s)
{
    struct timespec ts = {(time_t)s, (long)((s - (double)(time_t)s) * 1e9)};
    nanosleep(&ts, NULL);
}

/* Spend `duration` seconds (sleeping or busy), reporting progress and
 * honouring a stop request.  Returns CORE_EINTR when stopped. */
static int spend(double duration, int busy, sched_sink *sink)
{
    double t0 = core_time_wall(), sink_acc = 0.0;
    for (;;) {
        double t = core_time_wall() - t0;
        if (t >= duration)
            return CORE_OK;
        if (sched_sink_should_stop(sink))
            return CORE_EINTR;
        sched_sink_progress(sink, t / duration);
        double left = duration - t;
        if (busy) {
            for (int i = 0; i < 100000; i++)
                sink_acc += sqrt((double)i);
        } else {
            nap(left < 0.01 ? left : 0.01);
        }
        if (sink_acc < 0) /* keeps the busy loop from being optimised away */
            return CORE_EFAIL;
    }
}

static int particles(const sched_run_ctx *ctx, const io_node *p, sched_sink *sink, core_error *err)
{
    size_t n = (size_t)io_num(io_map_get(p, "particles"), 0);
    int frames = (int)io_num(io_map_get(p, "frames"), 1);
    double a = io_num(io_map_get(p, "a"), 1);
    if (n == 0)
        return CORE_OK;
    double *pos = core_malloc(3 * n * sizeof *pos), *vel = core_malloc(3 * n * sizeof *vel);
    double *rad = core_malloc(n * sizeof *rad);
    int *frac = core_malloc(n * sizeof *frac), *cn = core_malloc(n * sizeof *cn);
    double *energy = core_malloc((size_t)frames * sizeof *energy);
    int rc = CORE_ENOMEM;
    if (!pos || !vel || !rad || !frac || !cn || !energy) {
        core_error_set(err, rc, "out of memory for %zu particles", n);
        goto out_free;
    }
    core_rng r;
    core_rng_init(&r, ctx->seed, core_rng_substream(0, 1));
    double rsum = 0.0;
    for (size_t i = 0; i < n; i++) {
        rad[i] = core_rng_range(&r, 0.5e-3, 2.5e-3);
        frac[i] = (int)core_rng_below(&r, 3);
        for (int k = 0; k < 3; k++)
            pos[3 * i + k] = core_rng_range(&r, 0.0, 0.1 * a);
        rsum += rad[i];
    }
    for (int f = 0; f < frames; f++) {
        double ek = 0.0;
        for (size_t i = 0; i < n; i++) {
            for (int k = 0; k < 3; k++) {
                vel[3 * i + k] = core_rng_normal(&r) * 0.01;
                pos[3 * i + k] += vel[3 * i + k] * 0.01;
                ek += 0.5 * vel[3 * i + k] * vel[3 * i + k];
            }
            cn[i] = (int)core_rng_below(&r, 7);
        }
        energy[f] = ek;
        sched_frame fr = {0.01 * f, n, pos, rad, frac, vel, cn, (uint64_t)f, NULL, NULL, NULL};
        if ((rc = sched_sink_frame(sink, &fr))) {
            core_error_set(err, rc, "writing frame %d failed", f);
            goto out_free;
        }
    }
    size_t dims[1] = {(size_t)frames};
    if ((rc = sched_sink_dataset(sink, "/series/kinetic_energy", 1, dims, energy))) {
        core_error_set(err, rc, "writing the energy series failed");
        goto out_free;
    }
    sched_sink_metric(sink, "mean_radius", rsum / (double)n, "m");
    sched_sink_metric(sink, "final_kinetic_energy", energy[frames - 1], "J/kg");
    sched_sink_counts(sink, (long long)n, frames);
    rc = CORE_OK;
out_free:
    core_free(pos);
    core_free(vel);
    core_free(rad);
    core_free(frac);
    core_free(cn);
    core_free(energy);
    return rc;
}

static int run(const sched_run_ctx *ctx, sched_sink *sink, core_error *err)
{
    const io_node *p = io_map_get(ctx->params, "synthetic");
    double a = io_num(io_map_get(p, "a"), 1), b = io_num(io_map_get(p, "b"), 0);
    double c = io_num(io_map_get(p, "c"), 0);
    double duration = io_num(io_map_get(p, "duration"), 0.2);
    const io_node *busy = io_map_get(p, "busy");
    long samples = (long)io_num(io_map_get(p, "samples"), 1000);

    /* The run's fate, from a stream keyed by its id. */
    core_rng fate;
    core_rng_init(&fate, strtoull(ctx->run_id, NULL, 16), FATE_STREAM);
    double u_fail = core_rng_uniform(&fate), u_crash = core_rng_uniform(&fate);
    double u_invalid = core_rng_uniform(&fate);

    core_log(CORE_LOG_INFO, "synthetic run %s: a=%g b=%g c=%g seed=%llu, %ld samples, %g s",
             ctx->run_id, a, b, c, (unsigned long long)ctx->seed, samples, duration);
    double sum = 0.0, sum2 = 0.0, mx = 0.0;
    for (long i = 0; i < samples; i++) {
        double u = core_rng_uniform(ctx->rng);
        sum += u;
        sum2 += u * u;
        if (u > mx)
            mx = u;
    }
    double mean = sum / (double)samples;
    int rc = spend(duration, busy && busy->bval, sink);
    if (rc)
        return rc;
    if (u_crash < io_num(io_map_get(p, "crash_rate"), 0)) {
        core_log(CORE_LOG_ERROR, "synthetic run %s crashes on purpose (crash_rate)", ctx->run_id);
        /* a real crash even under a sanitizer's handler; neither call fails
         * for a valid signal number */
        (void)signal(SIGSEGV, SIG_DFL);
        (void)raise(SIGSEGV);
    }
    if (u_invalid < io_num(io_map_get(p, "invalid_rate"), 0))
        return core_error_set(err, CORE_EINVAL,
                              "synthetic input rejected on purpose (draw %.4f < invalid_rate %g)",
                              u_invalid, io_num(io_map_get(p, "invalid_rate"), 0));
    if (u_fail < io_num(io_map_get(p, "failure_rate"), 0))
        return core_error_set(err, CORE_EFAIL,
                              "synthetic failure on purpose (draw %.4f < failure_rate %g)", u_fail,
                              io_num(io_map_get(p, "failure_rate"), 0));
    sched_sink_metric(sink, "mean", a * mean + b, "1");
    sched_sink_metric(sink, "variance", sum2 / (double)samples - mean * mean, "1");
    sched_sink_metric(sink, "max", mx, "1");
    sched_sink_metric(sink, "abc", a * b + c, "1");
    sched_sink_metric_tol(sink, "wobble", sin(a * (double)ctx->seed) + b, "1", 1e-12);
    for (int k = 0; k < 3; k++) {
        sched_sink_cell(sink, "synthetic_table", k, "k", k, NULL);
        sched_sink_cell(sink, "synthetic_table", k, "value", a * k + b, NULL);
    }
    return particles(ctx, p, sink, err);
}

const sched_job_type sched_job_synthetic = {
    "synthetic", "a cheap deterministic computation for testing the run engine", "synthetic", run,
    NULL};
