/* api/analysis/linear/campbell.c — "campbell": damped eigenvalues over a speed range with
 * mode tracking (core/campbell.h), and the separation margins of its criticals against the
 * unit's operating range (api/margins.c). Chunks are contiguous speed ranges. */
#include <string.h>

#include "api/analysis/linear/linear.h"
#include "api/limits.h"
#include "api/margins.h"
#include "api/result.h"
#include "core/campbell.h"
#include "core/mem.h"

static const char *const members[] = {"type", "speed_rpm", "modes", "orders", "solver", NULL};
static const api_request_shape shape = {
    API_ANALYSIS_CAMPBELL, members, API_SPEEDS_RANGE, 1, api_request_parse_campbell, NULL, NULL};

typedef struct campbell_state {
    api_linear_head h; /* first: api/analysis/linear/linear.h */
    core_campbell *cb;
    int finished;
} campbell_state;

static void destroy(void *p)
{
    campbell_state *s = p;
    if (!s)
        return;
    core_campbell_destroy(s->cb);
    core_free(s);
}

/* The sweep's shape store: n_speeds x (n_modes + 4) complex vectors of n_dof. */
static core_code check_storage(const api_job_env *env, api_report *rep)
{
    const api_request *req = env->req;
    size_t n_dof = core_model_n_dof(env->model);
    if ((double)req->n_speeds * (double)(req->n_modes + 4) * (double)n_dof * 16.0 >
        (double)API_MAX_CAMPBELL_BYTES)
        return api_report_add(rep, CORE_E_LIMIT, "/speed_rpm",
                              "%zu speeds x %zu modes of %zu DOFs exceed the sweep's storage cap "
                              "of %u MiB (API_MAX_CAMPBELL_BYTES): fewer speeds or modes",
                              req->n_speeds, req->n_modes, n_dof,
                              API_MAX_CAMPBELL_BYTES / (1024u * 1024u));
    return CORE_OK;
}

static core_code create(const api_job_env *env, void **state, api_report *rep)
{
    core_code rc = check_storage(env, rep);
    if (rc != CORE_OK)
        return rc;
    campbell_state *s = api_linear_state_new(env, sizeof *s, state, rep);
    if (!s || !env->full) /* validation builds nothing to run */
        return s ? CORE_OK : rep->code;
    const api_request *req = env->req;
    core_err e;
    core_err_clear(&e);
    core_campbell_opts opts = {req->n_modes, req->n_orders, req->orders, 0, 0};
    rc = core_campbell_create(env->an_model, req->omegas, req->n_speeds, &opts, &s->cb, &e);
    if (rc == CORE_OK)
        rc = core_campbell_set_solver(s->cb, req->solver, &e);
    if (rc != CORE_OK)
        return api_linear_report_core(rep, &e, strcmp(e.where, "n_modes") == 0 ? "/modes" : "");
    return CORE_OK;
}

static core_code
run_chunk(void *p, size_t k, size_t n_chunks, core_progress_fn progress, void *ctx, core_err *err)
{
    campbell_state *s = p;
    size_t i0, i1;
    api_chunk_range(s->h.req->n_speeds, k, n_chunks, &i0, &i1);
    return core_campbell_run_range(s->cb, i0, i1, progress, ctx, err);
}

/* A chunk's blob: its speed range, then every speed's stored modes (with shapes: finish tracks
 * them by MAC and refines critical speeds between them). */
static core_code save_chunk(const void *p, size_t k, size_t n_chunks, api_buf *w, core_err *err)
{
    const campbell_state *s = p;
    size_t i0, i1;
    api_blob_range(w, s->h.req->n_speeds, k, n_chunks, &i0, &i1);
    for (size_t i = i0; i < i1; i++) {
        if (!core_campbell_speed_done(s->cb, i))
            return api_blob_not_run(err, k, "speed", i);
        api_blob_modes(w, core_campbell_modes_at(s->cb, i));
    }
    return CORE_OK;
}

static core_code
load_chunk(void *p, size_t k, size_t n_chunks, api_blob_reader *r, int commit, core_err *err)
{
    campbell_state *s = p;
    size_t i0, i1;
    api_blob_expect_range(r, "speed", s->h.req->n_speeds, k, n_chunks, &i0, &i1);
    const core_modes *slot = core_campbell_modes_at(s->cb, 0);
    core_modes *tmp = core_modes_create(slot->n_dof, slot->n_nodes, slot->max_modes, err);
    if (!tmp)
        return CORE_E_NOMEM;
    core_code rc = CORE_OK;
    for (size_t i = i0; i < i1 && !r->bad && rc == CORE_OK; i++) {
        api_blob_get_modes(r, tmp, "a speed's modes");
        if (commit && !r->bad)
            rc = core_campbell_import_speed(s->cb, i, tmp, err);
    }
    core_modes_destroy(tmp);
    return rc;
}

static core_code finish(void *p, cJSON **out, core_err *err)
{
    campbell_state *s = p;
    const api_request *req = s->h.req;
    *out = NULL;
    if (!s->finished) {
        core_code rc = core_campbell_finish(s->cb, err);
        if (rc != CORE_OK)
            return rc;
        s->finished = 1;
    }
    core_code rc = api_result_campbell_tree(s->cb, s->h.model, req->speeds_rpm, req->n_orders,
                                            req->orders, out, err);
    if (rc == CORE_OK) /* api/margins.c: the criticals against the operating range */
        rc = api_margins_add(s->h.unit, req->speeds_rpm[req->n_speeds - 1], *out, err);
    if (rc != CORE_OK) {
        cJSON_Delete(*out);
        *out = NULL;
    }
    return rc;
}

const api_analysis_ops api_campbell_ops = {
    &shape, create, api_linear_max_chunks, run_chunk, finish, destroy, save_chunk, load_chunk};
