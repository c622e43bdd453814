/* api/analysis/design/design.c — the rows' operations of ucs, frf and design_report over their
 * engine (api/analysis/design/design_int.h). Their own members are read by
 * api_design_request_parse, which checks the member names itself. */
#include "api/analysis/design/design.h"
#include "api/analysis/design/design_int.h"

static core_code create(const api_job_env *env, void **state, api_report *rep)
{
    api_design_job *j = NULL;
    core_code rc = api_design_job_create(env->unit, env->an_model, env->req, &j, rep);
    *state = j;
    return rc;
}

/* The report's analyses are jobs of their own, made when it runs: validation is the request. */
static core_code create_report(const api_job_env *env, void **state, api_report *rep)
{
    api_design_job *j = NULL;
    if (!env->full)
        return CORE_OK;
    core_code rc = api_design_report_job_create(env->unit_json, env->unit_len, env->req, &j, rep);
    *state = j;
    return rc;
}

static size_t max_chunks(const void *s, size_t max)
{
    return api_design_max_chunks(s, max);
}

static core_code
run_chunk(void *s, size_t k, size_t n_chunks, core_progress_fn progress, void *ctx, core_err *err)
{
    return api_design_run_chunk(s, k, n_chunks, progress, ctx, err);
}

static core_code finish(void *s, cJSON **out, core_err *err)
{
    return api_design_finish(s, out, err);
}

static void destroy(void *s)
{
    api_design_job_destroy(s);
}

/* frees the family's members of the common request */
static void request_destroy(api_request *req)
{
    api_design_request_destroy(req->design);
}

static const api_request_shape ucs = {
    API_ANALYSIS_UCS, NULL, API_SPEEDS_NONE, 0, api_design_request_parse, request_destroy, NULL};
static const api_request_shape frf = {
    API_ANALYSIS_FRF, NULL, API_SPEEDS_ONE, 0, api_design_request_parse, request_destroy, NULL};
static const api_request_shape report = {API_ANALYSIS_DESIGN_REPORT,
                                         NULL,
                                         API_SPEEDS_NONE,
                                         0,
                                         api_design_request_parse,
                                         request_destroy,
                                         NULL};

const api_analysis_ops api_ucs_ops = {&ucs, create, max_chunks, run_chunk, finish, destroy};
const api_analysis_ops api_frf_ops = {&frf, create, max_chunks, run_chunk, finish, destroy};
const api_analysis_ops api_design_report_ops = {&report,   create_report, max_chunks,
                                                run_chunk, finish,        destroy};
