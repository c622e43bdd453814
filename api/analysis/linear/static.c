/* api/analysis/linear/static.c — "static": the stationary point at one speed under the magnetic
 * pull and the constant loads, by load continuation (core/static.h); banded beyond 1024 DOFs. */
#include "core/static.h"
#include "api/analysis/linear/linear.h"
#include "api/result.h"
#include "core/mem.h"

static const char *const members[] = {"type", "speed_rpm", "modes", "continuation_steps", NULL};
static const api_request_shape shape = {
    API_ANALYSIS_STATIC, members, API_SPEEDS_ONE, 1, api_request_parse_static, NULL, NULL};

typedef struct static_state {
    api_linear_head h;  /* first: api/analysis/linear/linear.h */
    core_static_ws *ws; /* made by the (single) chunk */
    core_static_result *res;
    int done;
} static_state;

static void destroy(void *p)
{
    static_state *s = p;
    if (!s)
        return;
    core_static_result_destroy(s->res);
    core_static_ws_destroy(s->ws);
    core_free(s);
}

static core_code create(const api_job_env *env, void **state, api_report *rep)
{
    static_state *s = api_linear_state_new(env, sizeof *s, state, rep);
    if (!s || !env->full) /* validation builds nothing to run */
        return s ? CORE_OK : rep->code;
    core_err e;
    core_err_clear(&e);
    s->res = core_static_result_create(env->model, env->req->n_modes, &e);
    return s->res ? CORE_OK : api_linear_report_core(rep, &e, "");
}

/* The stationary point at the requested speed (a single-speed job: chunk 0 does the work).
 * continuation_steps n caps the load step at 1/n (and starts there). */
static core_code
run_chunk(void *p, size_t k, size_t n_chunks, core_progress_fn progress, void *ctx, core_err *err)
{
    static_state *s = p;
    (void)n_chunks;
    if (k != 0)
        return CORE_OK;
    if (!s->ws) {
        s->ws = core_static_ws_create(s->h.model, err);
        if (!s->ws)
            return err && err->code ? err->code : CORE_E_NOMEM;
    }
    core_static_params par;
    core_static_params_default(&par);
    if (s->h.req->continuation_steps > 0) {
        par.step_max = 1.0 / (double)s->h.req->continuation_steps;
        par.step_initial = par.step_max;
    }
    core_code rc = core_static_solve(s->h.model, s->h.req->omegas[0], NULL, &par, s->ws, progress,
                                     ctx, s->res, err);
    if (rc != CORE_OK)
        return rc;
    s->done = 1;
    if (progress && progress(ctx, 1.0))
        return core_err_set(err, CORE_E_CANCELLED, "job", "the job was cancelled");
    return CORE_OK;
}

static core_code finish(void *p, cJSON **out, core_err *err)
{
    static_state *s = p;
    if (!s->done)
        return core_err_set(err, CORE_E_INTERNAL, "api_job_finish",
                            "the static analysis has not run");
    return api_result_static_tree(s->res, s->h.model, s->h.req->speeds_rpm[0], out, err);
}

const api_analysis_ops api_static_ops = {&shape, create,  NULL, run_chunk,
                                         finish, destroy, NULL, NULL};
