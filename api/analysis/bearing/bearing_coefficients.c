/* api/analysis/bearing/bearing_coefficients.c — the row's operations of "bearing_coefficients".
 * The work is the geometry-bearing tables the generic job builds for every API_AN_REQUEST row
 * (env->brg, owned by the job): this analysis runs and reports exactly them. */
#include "api/analysis/bearing/bearing.h"
#include "api/bearing_int.h"

static core_code create(const api_job_env *env, void **state, api_report *rep)
{
    (void)rep;
    *state = env->brg;
    return CORE_OK;
}

static core_code
run_chunk(void *s, size_t k, size_t n_chunks, core_progress_fn progress, void *ctx, core_err *err)
{
    (void)n_chunks;
    return api_bearing_job_run(s, k, progress, ctx, err);
}

static core_code finish(void *s, cJSON **out, core_err *err)
{
    return api_bearing_job_finish(s, out, err);
}

/* "bearing", "frequency_dependent": api_bearing_request_parse checks the member names */
static const api_request_shape shape = {API_ANALYSIS_BEARING_COEFFICIENTS,
                                        NULL,
                                        API_SPEEDS_ONE_OR_RANGE,
                                        1,
                                        api_bearing_request_parse,
                                        NULL,
                                        NULL};

/* destroy NULL: the tables are the job's */
const api_analysis_ops api_bearing_coefficients_ops = {&shape, create, NULL, run_chunk,
                                                       finish, NULL,   NULL, NULL};
