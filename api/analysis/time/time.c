/* api/analysis/time/time.c — the rows' operations of reduction, transient and bifurcation over
 * their one engine (api/analysis/time/rub_int.h): the request's own members are read by
 * api_rub_request_parse, which checks the member names itself. */
#include "api/analysis/time/time.h"
#include "api/analysis/time/rub_int.h"

static core_code create(const api_job_env *env, void **state, api_report *rep)
{
    api_rub_job *j = NULL;
    core_code rc = api_rub_job_create(env->model, env->an_model, env->unit, env->req, &j, rep);
    *state = j;
    return rc;
}

static size_t max_chunks(const void *s, size_t max)
{
    return api_rub_max_chunks(s, max);
}

static core_code
run_chunk(void *s, size_t k, size_t n_chunks, core_progress_fn progress, void *ctx, core_err *err)
{
    return api_rub_run_chunk(s, k, n_chunks, progress, ctx, err);
}

static core_code finish(void *s, cJSON **out, core_err *err)
{
    return api_rub_finish(s, out, err);
}

static void destroy(void *s)
{
    api_rub_job_destroy(s);
}

/* frees the family's members of the common request */
static void request_destroy(api_request *req)
{
    api_rub_request_destroy(req->rub);
}

/* The reduction always works on band storage beyond core/reduce.h's CORE_REDUCE_DENSE_MAX_DOF
 * (only the reduction step sees the full matrices); transient and bifurcation do so on the
 * reduced model ("model": "reduced"), the full model's time integration is dense. */
static int banded(const api_request *req)
{
    return req->type == API_ANALYSIS_REDUCTION || (req->rub && req->rub->reduced);
}

static const api_request_shape reduction = {
    API_ANALYSIS_REDUCTION, NULL,  API_SPEEDS_RANGE, 1, api_rub_request_parse,
    request_destroy,        banded};
static const api_request_shape transient = {
    API_ANALYSIS_TRANSIENT, NULL,  API_SPEEDS_ONE, 1, api_rub_request_parse,
    request_destroy,        banded};
static const api_request_shape bifurcation = {
    API_ANALYSIS_BIFURCATION, NULL,  API_SPEEDS_RANGE, 1, api_rub_request_parse,
    request_destroy,          banded};

const api_analysis_ops api_reduction_ops = {&reduction, create, max_chunks,
                                            run_chunk,  finish, destroy};
const api_analysis_ops api_transient_ops = {&transient, create, max_chunks,
                                            run_chunk,  finish, destroy};
const api_analysis_ops api_bifurcation_ops = {&bifurcation, create, max_chunks,
                                              run_chunk,    finish, destroy};
