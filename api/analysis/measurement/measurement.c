/* api/analysis/measurement/measurement.c — the rows' operations of the measurement analyses
 * over api/analysis/measurement/meas_job.c (single chunk: a record is read in one pass). */
#include "api/analysis/measurement/measurement.h"
#include "api/analysis/measurement/meas_int.h"

static core_code create(const api_job_env *env, void **state, api_report *rep)
{
    api_meas_request *mreq = NULL;
    core_code rc = api_meas_request_parse(env->request, env->unit, env->meas, env->ref, &mreq, rep);
    if (rc != CORE_OK)
        return rc;
    if (!env->full) {
        api_meas_request_destroy(mreq);
        return CORE_OK;
    }
    api_meas_job *j = NULL;
    rc = api_meas_job_create(env->unit, mreq, &j, rep); /* takes mreq */
    *state = j;
    return rc;
}

static core_code
run_chunk(void *s, size_t k, size_t n_chunks, core_progress_fn progress, void *ctx, core_err *err)
{
    (void)n_chunks;
    return api_meas_job_run(s, k, progress, ctx, err);
}

static core_code finish(void *s, cJSON **out, core_err *err)
{
    return api_meas_job_finish(s, out, err);
}

static void destroy(void *s)
{
    api_meas_job_destroy(s);
}

const api_analysis_ops api_measurement_ops = {NULL, create, NULL, run_chunk, finish, destroy};
