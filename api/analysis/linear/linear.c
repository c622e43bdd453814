/* api/analysis/linear/linear.c — what the linear analyses share (api/analysis/linear/linear.h). */
#include "api/analysis/linear/linear.h"

#include "core/mem.h"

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
    /* at least two speeds per chunk: a chunk costs a workspace, worth it only with work */
    return api_chunks_clamp(h->req->n_speeds / 2, max_chunks);
}

core_code api_linear_report_core(api_report *rep, const core_err *e, const char *pointer)
{
    return api_report_add(rep, e->code ? e->code : CORE_E_INTERNAL, pointer, "%s",
                          e->detail[0] ? e->detail : "the analysis could not be set up");
}
