/* api/analysis/time/time.c — the rows' operations of reduction, transient and bifurcation: each
 * analysis' own create, chunking, run and finish over the family's one job struct
 * (api/analysis/time/rub_int.h); their requests' own members are read by
 * api_{reduction,transient,bifurcation}_request_parse, which checks the member names itself. */
#include "api/analysis/time/time.h"
#include "api/analysis/time/rub_int.h"

/* frees the family's members of the common request */
static void request_destroy(api_request *req)
{
    api_rub_request_destroy(req->rub);
}

/* Transient and bifurcation work on band storage on the reduced model ("model": "reduced":
 * only the reduction step sees the full matrices, beyond core/reduce.h's
 * CORE_REDUCE_DENSE_MAX_DOF); the full model's time integration is dense. (The reduction itself
 * is always banded: its row's API_AN_BANDED, api/analysis.c.) */
static int banded(const api_request *req)
{
    return req->rub && req->rub->reduced;
}

static void destroy(void *s)
{
    api_rub_job_destroy(s);
}

/* The typed operations as the table's: one adapter per operation and analysis. */
#define TIME_ROW(name)                                                                             \
    static core_code name##_create_op(const api_job_env *env, void **state, api_report *rep)       \
    {                                                                                              \
        api_rub_job *j = NULL;                                                                     \
        core_code rc = api_##name##_create(env, &j, rep);                                          \
        *state = j;                                                                                \
        return rc;                                                                                 \
    }                                                                                              \
    static core_code name##_run_op(void *s, size_t k, size_t n, core_progress_fn progress,         \
                                   void *ctx, core_err *err)                                       \
    {                                                                                              \
        return api_##name##_run(s, k, n, progress, ctx, err);                                      \
    }                                                                                              \
    static core_code name##_finish_op(void *s, cJSON **out, core_err *err)                         \
    {                                                                                              \
        return api_##name##_finish(s, out, err);                                                   \
    }

/* The chunk-blob operations of the chunked rows (api/chunk_blob.h). */
#define TIME_CHUNKS(name)                                                                          \
    static core_code name##_save_op(const void *s, size_t k, size_t n, api_buf *w, core_err *err)  \
    {                                                                                              \
        return api_##name##_save(s, k, n, w, err);                                                 \
    }                                                                                              \
    static core_code name##_load_op(void *s, size_t k, size_t n, api_blob_reader *r, int commit,   \
                                    core_err *err)                                                 \
    {                                                                                              \
        return api_##name##_load(s, k, n, r, commit, err);                                         \
    }

TIME_ROW(reduction)
TIME_ROW(transient)
TIME_ROW(bifurcation)
TIME_CHUNKS(reduction)
TIME_CHUNKS(bifurcation)

static size_t reduction_chunks(const void *s, size_t max)
{
    return api_reduction_max_chunks(s, max);
}

static size_t bifurcation_chunks(const void *s, size_t max)
{
    return api_bifurcation_max_chunks(s, max);
}

static const api_request_shape reduction = {
    API_ANALYSIS_REDUCTION, NULL, API_SPEEDS_RANGE, 1, api_reduction_request_parse,
    request_destroy,        NULL};
static const api_request_shape transient = {
    API_ANALYSIS_TRANSIENT, NULL,  API_SPEEDS_ONE, 1, api_transient_request_parse,
    request_destroy,        banded};
static const api_request_shape bifurcation = {
    API_ANALYSIS_BIFURCATION, NULL,  API_SPEEDS_RANGE, 1, api_bifurcation_request_parse,
    request_destroy,          banded};

const api_analysis_ops api_reduction_ops = {
    &reduction, reduction_create_op, reduction_chunks, reduction_run_op, reduction_finish_op,
    destroy,    reduction_save_op,   reduction_load_op};
const api_analysis_ops api_transient_ops = {
    &transient, transient_create_op, NULL, transient_run_op, transient_finish_op, destroy, NULL,
    NULL};
const api_analysis_ops api_bifurcation_ops = {&bifurcation,          bifurcation_create_op,
                                              bifurcation_chunks,    bifurcation_run_op,
                                              bifurcation_finish_op, destroy,
                                              bifurcation_save_op,   bifurcation_load_op};
