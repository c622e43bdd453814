/* api/analysis/calibration/calibration.c — the rows' operations of the calibration analyses
 * over api/analysis/calibration/calib_job.c (single chunk). Validation builds the job (it checks
 * the records against the model) and drops it. */
#include "api/analysis/calibration/calibration.h"
#include "api/analysis/calibration/calib_int.h"

static core_code create(const api_job_env *env, void **state, api_report *rep)
{
    api_calib_request *creq = NULL;
    core_code rc = api_calib_request_parse(env->request, env->unit, env->meas, env->ref, env->set,
                                           env->n_set, &creq, rep);
    api_calib_job *j = NULL;
    if (rc == CORE_OK)
        rc = api_calib_job_create(env->unit, creq, &j, rep); /* takes creq */
    if (rc == CORE_OK && !env->full) {
        api_calib_job_destroy(j);
        j = NULL;
    }
    *state = j;
    return rc;
}

static core_code
run_chunk(void *s, size_t k, size_t n_chunks, core_progress_fn progress, void *ctx, core_err *err)
{
    (void)n_chunks;
    return k ? CORE_OK : api_calib_job_run(s, progress, ctx, err);
}

static core_code finish(void *s, cJSON **out, core_err *err)
{
    return api_calib_job_finish(s, out, err);
}

static void destroy(void *s)
{
    api_calib_job_destroy(s);
}

const api_analysis_ops api_calibration_ops = {NULL, create, NULL, run_chunk, finish, destroy};
