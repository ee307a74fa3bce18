/*
 * jobtypes.c - the registry of job types: the job file's `type` names one
 * of these.  Adding a job type is one file defining a sched_job_type and one
 * line in each list below (see docs/run-engine.md); a type whose run rejects
 * input the schema lets through adds its check to kChecks.
 */
#include "sched.h"

#include <string.h>

extern const sched_job_type sched_job_synthetic;
extern const sched_job_type sched_job_criteria;
extern const sched_job_type sched_job_pa;
extern const sched_job_type sched_job_sft;
extern const sched_job_type sched_job_mfba;
extern const sched_job_type sched_job_lattice;
extern const sched_job_type sched_job_st;

const sched_job_type *const sched_job_types[] = {
    &sched_job_synthetic, &sched_job_criteria, &sched_job_pa, &sched_job_sft,
    &sched_job_mfba,      &sched_job_lattice,  &sched_job_st, NULL,
};

/* The input checks (sched_check_fn), by job type. */
int sched_check_pa(const sched_run_ctx *ctx, core_errlist *errs);
int sched_check_sft(const sched_run_ctx *ctx, core_errlist *errs);
int sched_check_st(const sched_run_ctx *ctx, core_errlist *errs);

static const struct {
    const char *name;
    sched_check_fn check;
} kChecks[] = {
    {"pa", sched_check_pa},
    {"sft", sched_check_sft},
    {"st", sched_check_st},
};

sched_check_fn sched_job_check_find(const char *name)
{
    for (size_t i = 0; name && i < sizeof kChecks / sizeof *kChecks; i++)
        if (strcmp(kChecks[i].name, name) == 0)
            return kChecks[i].check;
    return NULL;
}

const sched_job_type *sched_job_type_find(const char *name)
{
    for (size_t i = 0; name && sched_job_types[i]; i++)
        if (strcmp(sched_job_types[i]->name, name) == 0)
            return sched_job_types[i];
    return NULL;
}
