/* api/analysis/linear/linear.c — what the linear analyses share (api/analysis/linear/linear.h). */
#include "api/analysis/linear/linear.h"

#include "core/mem.h"

void api_linear_chunk_range(size_t n, size_t k, size_t n_chunks, size_t *i0, size_t *i1)
{
    *i0 = k * n / n_chunks;
    *i1 = (k + 1) * n / n_chunks;
}

void *api_linear_state_new(const api_job_env *env, size_t size, void **state, api_report *rep)
{
    api_linear_head *h = core_calloc(1, size);
    *state = h;
    if (!h) {
        api_report_add(rep, CORE_E_NOMEM, "", "out of memory");
        return NULL;
    }
    h->req = env->req;
    h->unit = env->unit;
    h->model = env->model;
    h->an_model = env->an_model;
    return h;
}

size_t api_linear_max_chunks(const void *state, size_t max_chunks)
{
    const api_linear_head *h = state;
    return api_linear_speed_chunks(h->req->n_speeds, max_chunks);
}

size_t api_linear_speed_chunks(size_t n_speeds, size_t max_chunks)
{
    size_t n = n_speeds / 2;
    if (n < 1)
        n = 1;
    return n < max_chunks ? n : max_chunks;
}

core_code api_linear_report_core(api_report *rep, const core_err *e, const char *pointer)
{
    return api_report_add(rep, e->code ? e->code : CORE_E_INTERNAL, pointer, "%s",
                          e->detail[0] ? e->detail : "the analysis could not be set up");
}
