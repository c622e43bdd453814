/* api/analysis/linear/modal.c — "modal": damped eigenvalues and mode shapes at one speed
 * (core/eig.h; dense or banded shift-invert by "solver", issue 12). */
#include <string.h>

#include "api/analysis/linear/linear.h"
#include "api/result.h"
#include "core/eig.h"
#include "core/mem.h"

static const char *const members[] = {"type", "speed_rpm", "modes", "solver", NULL};
static const api_request_shape shape = {
    API_ANALYSIS_MODAL, members, API_SPEEDS_ONE, 1, api_request_parse_modal, NULL, NULL};

typedef struct modal_state {
    api_linear_head h; /* first: api/analysis/linear/linear.h */
    core_eig_ws *ws;   /* made by the (single) chunk */
    core_modes *modes;
    int done;
} modal_state;

static void destroy(void *p)
{
    modal_state *s = p;
    if (!s)
        return;
    core_modes_destroy(s->modes);
    core_eig_ws_destroy(s->ws);
    core_free(s);
}

static core_code create(const api_job_env *env, void **state, api_report *rep)
{
    modal_state *s = api_linear_state_new(env, sizeof *s, state, rep);
    if (!s || !env->full) /* validation builds nothing to run */
        return s ? CORE_OK : rep->code;
    core_err e;
    core_err_clear(&e);
    s->modes = core_modes_create(core_model_n_dof(env->model), core_model_n_nodes(env->model),
                                 env->req->n_modes, &e);
    return s->modes ? CORE_OK : api_linear_report_core(rep, &e, "");
}

static core_code
run_chunk(void *p, size_t k, size_t n_chunks, core_progress_fn progress, void *ctx, core_err *err)
{
    modal_state *s = p;
    (void)n_chunks;
    if (k != 0) /* a single-speed job: chunk 0 does the work */
        return CORE_OK;
    if (progress && progress(ctx, 0.0))
        return core_err_set(err, CORE_E_CANCELLED, "job", "the job was cancelled");
    if (!s->ws) {
        s->ws = core_eig_ws_create_solver(s->h.an_model, s->h.req->solver, err);
        if (!s->ws)
            return err && err->code ? err->code : CORE_E_NOMEM;
    }
    core_code rc = core_eig_modes(s->h.an_model, s->h.req->omegas[0], s->ws, s->modes, err);
    if (rc != CORE_OK)
        return rc;
    s->done = 1;
    if (progress && progress(ctx, 1.0))
        return core_err_set(err, CORE_E_CANCELLED, "job", "the job was cancelled");
    return CORE_OK;
}

static core_code finish(void *p, cJSON **out, core_err *err)
{
    modal_state *s = p;
    if (!s->done)
        return core_err_set(err, CORE_E_INTERNAL, "api_job_finish",
                            "the modal analysis has not run");
    return api_result_modal_tree(s->modes, s->h.model, s->h.req->speeds_rpm[0], out, err);
}

const api_analysis_ops api_modal_ops = {&shape, create,  NULL, run_chunk,
                                        finish, destroy, NULL, NULL};
