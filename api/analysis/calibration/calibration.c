/* api/analysis/calibration/calibration.c — the rows' operations of the calibration analyses:
 * one object per analysis over the job they share, api/analysis/calibration/calib_job.c (single
 * chunk); each runs its own file's run function. Validation builds the job (it checks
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

static core_code finish(void *s, cJSON **out, core_err *err)
{
    return api_calib_job_finish(s, out, err);
}

static void destroy(void *s)
{
    api_calib_job_destroy(s);
}

static core_code
comparison(void *s, size_t k, size_t n_chunks, core_progress_fn progress, void *ctx, core_err *err)
{
    (void)n_chunks;
    return k ? CORE_OK : api_calib_job_run(s, api_calib_run_model_comparison, progress, ctx, err);
}

static core_code
calibrate(void *s, size_t k, size_t n_chunks, core_progress_fn progress, void *ctx, core_err *err)
{
    (void)n_chunks;
    return k ? CORE_OK : api_calib_job_run(s, api_calib_run_calibrate, progress, ctx, err);
}

static core_code
pull(void *s, size_t k, size_t n_chunks, core_progress_fn progress, void *ctx, core_err *err)
{
    (void)n_chunks;
    return k ? CORE_OK : api_calib_job_run(s, api_calib_run_pull_separation, progress, ctx, err);
}

const api_analysis_ops api_model_comparison_ops = {NULL,   create,  NULL, comparison,
                                                   finish, destroy, NULL, NULL};
const api_analysis_ops api_calibrate_ops = {NULL,   create,  NULL, calibrate,
                                            finish, destroy, NULL, NULL};
const api_analysis_ops api_pull_separation_ops = {NULL,   create,  NULL, pull,
                                                  finish, destroy, NULL, NULL};
