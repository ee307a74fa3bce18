/*
 * worker.c - one run, start to end, in the calling process: the body of a
 * worker process and of `suffsim run-task`.
 *
 * Order of writes (what makes a kill at any moment harmless): the HDF5 file
 * under a temporary name, renamed; then the result file, renamed.  The
 * scheduler merges only a complete result file, and points the database to
 * the HDF5 file only then.
 */
#include "sched_int.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

void sched_run_path(const char *results_dir, const char *study, const char *id, const char *ext,
                    char *buf, size_t size)
{
    snprintf(buf, size, "%s/%s/%s%s", results_dir, study, id, ext);
}

/* The worker's stop flag, set by its SIGTERM handler (scheduler.c). */
volatile int sched_worker_stop;
/* The write end of the worker's progress pipe, -1 in run-task. */
int sched_worker_progress_fd = -1;
long sched_worker_progress_run = -1;

int sched_run_one(const sched_plan *plan, size_t i, const char *results_dir, core_error *err)
{
    const plan_run *run = &plan->runs[i];
    char h5[1024], res[1024], dump[1024], ckpt[1024];
    sched_run_path(results_dir, plan->study, run->id, ".h5", h5, sizeof h5);
    sched_run_path(results_dir, plan->study, run->id, ".dump", dump, sizeof dump);
    sched_run_path(results_dir, plan->study, run->id, ".result", res, sizeof res);
    sched_run_path(results_dir, plan->study, run->id, ".ckpt", ckpt, sizeof ckpt);
    int rc = sched_mkdirs(res, 1, err);
    if (rc)
        return rc;

    sched_result r;
    sched_sink sink;
    sched_sink_init(&sink, &r);
    sink.h5_path = h5;
    /* output.dump: liggghts (the only format) also writes the frames as a
     * LIGGGHTS-style text dump <id>.dump */
    const char *dump_fmt = io_str(io_path_get(run->params, "output.dump"), NULL);
    sink.dump_path = dump_fmt && strcmp(dump_fmt, "liggghts") == 0 ? dump : NULL;
    sink.run_id = run->id;
    sink.study = plan->study;
    sink.params_json = run->json;
    sink.progress_fd = sched_worker_progress_fd;
    sink.stop = &sched_worker_stop;
    core_error_clear(&sink.h5err);
    /* Checkpoints every SUFFSIM_CHECKPOINT_EVERY seconds of wall time
     * (`suffsim run --checkpoint-every`; 600 by default, 0: only when the
     * run is stopped), and the run's last checkpoint to go on from. */
    const char *every = getenv("SUFFSIM_CHECKPOINT_EVERY");
    sink.ckpt_path = ckpt;
    sink.ckpt_every = every && *every ? strtod(every, NULL) : 600.0;
    sink.ckpt_last = core_time_wall();
    void *resume_pack = NULL, *resume_job = NULL;
    size_t resume_pack_len = 0, resume_job_len = 0;
    sched_sink_resume(&sink, &resume_pack, &resume_pack_len, &resume_job, &resume_job_len, err);

    core_rng rng;
    core_rng_init(&rng, run->seed, 0);
    sched_run_ctx ctx = {run->own_doc ? run->own_doc : plan->doc,
                         run->params,
                         run->seed,
                         &rng,
                         run->id,
                         plan->study,
                         resume_pack,
                         resume_pack_len,
                         resume_job,
                         resume_job_len};
    core_error e;
    core_error_clear(&e);
    r.start_epoch = core_time_epoch();
    double w0 = core_time_wall(), c0 = core_time_cpu();
    int run_rc = run->type->run(&ctx, &sink, &e);
    /* CORE_EINVAL from the job type is its input (what the plan's checks
     * did not see): deterministic, recorded invalid.  Not so for a run that
     * went on from a checkpoint (the checkpoint may be what it rejected). */
    int invalid = run_rc == CORE_EINVAL && !resume_pack && !sink.error;
    core_free(resume_pack);
    core_free(resume_job);
    if ((!run_rc || !e.msg[0]) && sink.error) {
        /* a bulk write failed: its message, whether or not the job type
         * stopped at it */
        if (!run_rc)
            run_rc = sink.error;
        e = sink.h5err;
    }
    if (!run_rc && sink.dump) {
        run_rc = io_dump_commit(sink.dump, &e);
        sink.dump = NULL;
    }
    if (!run_rc && sink.h5) {
        run_rc = io_h5run_commit(sink.h5, &e);
        sink.h5 = NULL;
        if (!run_rc && !(r.h5_path = core_strdup(h5)))
            run_rc = core_error_set(&e, CORE_ENOMEM, "out of memory");
    }
    if (sink.h5)
        io_h5run_abort(sink.h5);
    io_dump_abort(sink.dump);
    /* A run that ended (done, or failed for good) needs its checkpoint no
     * more; a stopped one (or one whose files could not be written) keeps it
     * for the next attempt. */
    if (run_rc != CORE_EINTR && run_rc != CORE_EIO)
        sched_sink_checkpoint_clear(&sink);
    r.wall_s = core_time_wall() - w0;
    r.cpu_s = core_time_cpu() - c0;
    r.end_epoch = core_time_epoch();
    if (run_rc == CORE_OK) {
        snprintf(r.status, sizeof r.status, "done");
    } else {
        /* Job types open no files: CORE_EIO is the run's files that could
         * not be written (disk full, read-only), not the run's fault, so
         * the run is re-run next time like a stopped one. */
        snprintf(r.status, sizeof r.status, "%s",
                 run_rc == CORE_EINTR || run_rc == CORE_EIO ? "interrupted"
                 : invalid                                  ? "invalid"
                                                            : "failed");
        char msg[1400];
        if (!e.msg[0])
            snprintf(e.msg, sizeof e.msg, "%s",
                     run_rc == CORE_EINTR ? "stopped on request" : "failed without a message");
        snprintf(msg, sizeof msg, "%s: %s", core_strerror(run_rc), e.msg);
        r.error = core_strdup(msg);
        core_log(run_rc == CORE_EINTR ? CORE_LOG_WARN : CORE_LOG_ERROR, "run %s %s: %s", run->id,
                 r.status, msg);
        /* Results of a run that did not finish are not kept. */
        for (size_t k = 0; k < r.nmetrics; k++) {
            core_free(r.metrics[k].name);
            core_free(r.metrics[k].unit);
        }
        r.nmetrics = 0;
        for (size_t k = 0; k < r.ncells; k++) {
            core_free(r.cells[k].table);
            core_free(r.cells[k].column);
            core_free(r.cells[k].text);
        }
        r.ncells = 0;
    }
    rc = sched_result_write(&r, res, err);
    sched_result_free(&r);
    if (rc)
        return rc;
    if (run_rc)
        core_error_set(err, run_rc, "%s", e.msg);
    return run_rc;
}

void sched_run_one_stop(void)
{
    sched_worker_stop = 1;
}
