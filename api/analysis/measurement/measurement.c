/* api/analysis/measurement/measurement.c — the rows' operations of the measurement analyses:
 * one object per analysis over the job they share, api/analysis/measurement/meas_job.c (single
 * chunk: a record is read in one pass); each runs its own file's run function. */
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

static core_code finish(void *s, cJSON **out, core_err *err)
{
    return api_meas_job_finish(s, out, err);
}

static void destroy(void *s)
{
    api_meas_job_destroy(s);
}

static core_code bearing_load(
    void *s, size_t k, size_t n_chunks, core_progress_fn progress, void *ctx, core_err *err)
{
    (void)n_chunks;
    return api_meas_job_run(s, k, api_meas_run_bearing_load, progress, ctx, err);
}

static core_code
spectrum(void *s, size_t k, size_t n_chunks, core_progress_fn progress, void *ctx, core_err *err)
{
    (void)n_chunks;
    return api_meas_job_run(s, k, api_meas_run_spectrum, progress, ctx, err);
}

static core_code
shaft_loads(void *s, size_t k, size_t n_chunks, core_progress_fn progress, void *ctx, core_err *err)
{
    (void)n_chunks;
    return api_meas_job_run(s, k, api_meas_run_shaft_loads, progress, ctx, err);
}

static core_code identification(
    void *s, size_t k, size_t n_chunks, core_progress_fn progress, void *ctx, core_err *err)
{
    (void)n_chunks;
    return api_meas_job_run(s, k, api_meas_run_bearing_identification, progress, ctx, err);
}

const api_analysis_ops api_bearing_load_ops = {NULL,   create,  NULL, bearing_load,
                                               finish, destroy, NULL, NULL};
const api_analysis_ops api_spectrum_ops = {NULL,   create,  NULL, spectrum,
                                           finish, destroy, NULL, NULL};
const api_analysis_ops api_shaft_loads_ops = {NULL,   create,  NULL, shaft_loads,
                                              finish, destroy, NULL, NULL};
const api_analysis_ops api_bearing_identification_ops = {NULL,   create,  NULL, identification,
                                                         finish, destroy, NULL, NULL};
