/* api/analysis/sweep/sweep.c — the row's operations of "sweep" over api/analysis/sweep/sweep_job.c.
 * Chunks are rows of the grid. */
#include "api/analysis/sweep/sweep.h"
#include "api/analysis/sweep/sweep_int.h"

static int parse(const cJSON *root, const api_unit *unit, api_request *req, api_report *rep)
{
    (void)unit;
    return api_sweep_request_parse(root, req, rep);
}

static core_code create(const api_job_env *env, void **state, api_report *rep)
{
    api_sweep_job *j = NULL;
    core_code rc =
        api_sweep_job_create(env->unit_json, env->unit_len, env->req, env->full, &j, rep);
    *state = j;
    return rc;
}

static size_t max_chunks(const void *s, size_t max)
{
    return api_sweep_max_chunks(s, max);
}

static core_code
run_chunk(void *s, size_t k, size_t n_chunks, core_progress_fn progress, void *ctx, core_err *err)
{
    return api_sweep_run_chunk(s, k, n_chunks, progress, ctx, err);
}

static core_code finish(void *s, cJSON **out, core_err *err)
{
    return api_sweep_finish(s, out, err);
}

static void destroy(void *s)
{
    api_sweep_job_destroy(s);
}

static core_code save_chunk(const void *s, size_t k, size_t n_chunks, api_buf *w, core_err *err)
{
    return api_sweep_save_chunk(s, k, n_chunks, w, err);
}

static core_code
load_chunk(void *s, size_t k, size_t n_chunks, api_blob_reader *r, int commit, core_err *err)
{
    return api_sweep_load_chunk(s, k, n_chunks, r, commit, err);
}

/* frees the family's members of the common request */
static void request_destroy(api_request *req)
{
    api_sweep_request_destroy(req->sweep);
}

static const api_request_shape shape = {API_ANALYSIS_SWEEP, NULL, API_SPEEDS_NONE, 0, parse,
                                        request_destroy,    NULL};

const api_analysis_ops api_sweep_ops = {&shape, create,  max_chunks, run_chunk,
                                        finish, destroy, save_chunk, load_chunk};
