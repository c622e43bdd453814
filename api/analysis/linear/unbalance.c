/* api/analysis/linear/unbalance.c — "unbalance_response": the steady orbit of every reported
 * point under the unit's unbalances over a speed range (core/unbalance.h; band LU per speed).
 * Chunks are contiguous speed ranges. */
#include <stdio.h>
#include <string.h>

#include "api/analysis/linear/linear.h"
#include "api/result.h"
#include "core/mem.h"
#include "core/unbalance.h"

static const char *const members[] = {"type", "speed_rpm", "nodes", NULL};
static const api_request_shape shape = {API_ANALYSIS_UNBALANCE_RESPONSE,
                                        members,
                                        API_SPEEDS_RANGE,
                                        0,
                                        api_request_parse_nodes,
                                        NULL,
                                        NULL};

typedef struct unbalance_state {
    api_linear_head h; /* first: api/analysis/linear/linear.h */
    core_unbalance *ub;
    size_t n_points;
    api_result_point *points;
} unbalance_state;

static void destroy(void *p)
{
    unbalance_state *s = p;
    if (!s)
        return;
    core_free(s->points);
    core_unbalance_destroy(s->ub);
    core_free(s);
}

static int add_point(unbalance_state *job, const char *name, size_t node, int dedupe)
{
    if (dedupe)
        for (size_t i = 0; i < job->n_points; i++)
            if (job->points[i].node == node)
                return 0;
    api_result_point *p = &job->points[job->n_points++];
    snprintf(p->name, sizeof p->name, "%s", name);
    p->node = node;
    return 1;
}

/* The requested points (names resolved to nodes), or by default every rigid body, the
 * generator hub, the turbine and every bearing, each node once (first name wins). */
static core_code resolve_points(unbalance_state *job, api_report *rep)
{
    const core_unit *u = api_unit_core(job->h.unit);
    const api_request *req = job->h.req;
    size_t cap = req->n_points ? req->n_points : u->n_bodies + u->n_bearings + 2;
    job->points = core_calloc(cap ? cap : 1, sizeof *job->points);
    if (!job->points)
        return api_report_add(rep, CORE_E_NOMEM, "", "out of memory");
    char name[64];
    if (req->n_points == 0) {
        for (size_t i = 0; i < u->n_bodies; i++) {
            api_component_name(name, sizeof name, u->bodies[i].name, "rigid body", i);
            add_point(job, name, core_model_body_node(job->h.model, i), 1);
        }
        if (u->has_generator)
            add_point(job, "generator", core_model_generator_node(job->h.model), 1);
        if (u->has_turbine)
            add_point(job, "turbine", core_model_turbine_node(job->h.model), 1);
        for (size_t i = 0; i < u->n_bearings; i++) {
            api_component_name(name, sizeof name, u->bearings[i].name, "bearing", i);
            add_point(job, name, core_model_bearing_node(job->h.model, i), 1);
        }
        return CORE_OK;
    }
    for (size_t k = 0; k < req->n_points; k++) {
        const api_point *pt = &req->points[k];
        char ptr[32];
        snprintf(ptr, sizeof ptr, "/nodes/%zu", k);
        size_t node = api_point_node(job->h.unit, job->h.model, pt, ptr, rep);
        if (node != (size_t)-1)
            add_point(job, pt->label, node, 0);
    }
    return rep->n || rep->n_dropped ? rep->code : CORE_OK;
}

static core_code create(const api_job_env *env, void **state, api_report *rep)
{
    unbalance_state *s = api_linear_state_new(env, sizeof *s, state, rep);
    if (!s)
        return rep->code;
    core_code rc = resolve_points(s, rep);
    if (rc != CORE_OK || !env->full)
        return rc;
    core_err e;
    core_err_clear(&e);
    rc = core_unbalance_create(env->an_model, env->req->omegas, env->req->n_speeds, &s->ub, &e);
    return rc == CORE_OK ? CORE_OK : api_linear_report_core(rep, &e, "");
}

static core_code
run_chunk(void *p, size_t k, size_t n_chunks, core_progress_fn progress, void *ctx, core_err *err)
{
    unbalance_state *s = p;
    size_t i0, i1;
    api_chunk_range(s->h.req->n_speeds, k, n_chunks, &i0, &i1);
    return core_unbalance_run_range(s->ub, i0, i1, progress, ctx, err);
}

/* A chunk's blob: its speed range and every speed's complex responses of all DOFs (finish
 * derives orbits and bearing forces from them). */
static core_code save_chunk(const void *p, size_t k, size_t n_chunks, api_buf *w, core_err *err)
{
    const unbalance_state *s = p;
    size_t i0, i1, n = core_model_n_dof(s->h.an_model);
    api_blob_range(w, s->h.req->n_speeds, k, n_chunks, &i0, &i1);
    for (size_t i = i0; i < i1; i++) {
        if (!core_unbalance_speed_done(s->ub, i))
            return api_blob_not_run(err, k, "speed", i);
        api_blob_c128s(w, core_unbalance_export_speed(s->ub, i), n);
    }
    return CORE_OK;
}

static core_code
load_chunk(void *p, size_t k, size_t n_chunks, api_blob_reader *r, int commit, core_err *err)
{
    unbalance_state *s = p;
    size_t i0, i1, n = core_model_n_dof(s->h.an_model);
    api_blob_expect_range(r, "speed", s->h.req->n_speeds, k, n_chunks, &i0, &i1);
    double complex *q = core_malloc(n * sizeof *q);
    if (!q)
        return core_err_set(err, CORE_E_NOMEM, "unbalance_response", "out of memory");
    core_code rc = CORE_OK;
    for (size_t i = i0; i < i1 && !r->bad && rc == CORE_OK; i++) {
        api_blob_get_c128s(r, q, n, "a speed's responses");
        if (commit && !r->bad)
            rc = core_unbalance_import_speed(s->ub, i, q, n, err);
    }
    core_free(q);
    return rc;
}

static core_code finish(void *p, cJSON **out, core_err *err)
{
    unbalance_state *s = p;
    *out = NULL;
    for (size_t i = 0; i < s->h.req->n_speeds; i++) /* never a result with a silent gap */
        if (!core_unbalance_speed_done(s->ub, i))
            return core_err_set(err, CORE_E_INTERNAL, "unbalance_response",
                                "speed %zu of %zu has not run", i, s->h.req->n_speeds);
    return api_result_unbalance_tree(s->ub, s->h.model, s->h.req->speeds_rpm, s->n_points,
                                     s->points, out, err);
}

const api_analysis_ops api_unbalance_ops = {
    &shape, create, api_linear_max_chunks, run_chunk, finish, destroy, save_chunk, load_chunk};
