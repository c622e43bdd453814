/* api/job_design.c — the design-review analyses ucs and frf (api/design_int.h): request and
 * job dispatch between api/job_ucs.c and api/job_frf.c, and what both share (component
 * names to nodes). */
#include <stdio.h>
#include <string.h>

#include "api/design_int.h"
#include "api/result.h"
#include "core/mem.h"

struct api_design_job {
    api_ucs_job *ucs;
    api_frf_job *frf;
};

int api_design_request_parse(const cJSON *root,
                             const api_unit *unit,
                             api_request *req,
                             api_report *rep)
{
    req->design = core_calloc(1, sizeof *req->design);
    if (!req->design)
        return -1;
    return req->type == API_ANALYSIS_UCS ? api_ucs_request_parse(root, unit, req, rep)
                                         : api_frf_request_parse(root, unit, req, rep);
}

void api_design_request_destroy(api_design_request *r)
{
    if (!r)
        return;
    core_free(r->k);
    core_free(r->freq_hz);
    core_free(r);
}

size_t api_design_resolve_node(const api_unit *unit,
                               const core_model *model,
                               const api_point *at,
                               const char *ptr,
                               api_report *rep)
{
    const core_unit *u = api_unit_core(unit);
    size_t n_nodes = core_model_n_nodes(model), node = (size_t)-1;
    if (at->is_node) {
        if (at->node < n_nodes)
            return at->node;
        api_report_add(rep, CORE_E_INVALID, ptr,
                       "node %zu does not exist: the model has nodes 0 to %zu", at->node,
                       n_nodes - 1);
        return (size_t)-1;
    }
    for (size_t i = 0; i < u->n_bodies && node == (size_t)-1; i++)
        if (strcmp(u->bodies[i].name, at->label) == 0)
            node = core_model_body_node(model, i);
    for (size_t i = 0; i < u->n_bearings && node == (size_t)-1; i++)
        if (strcmp(u->bearings[i].name, at->label) == 0)
            node = core_model_bearing_node(model, i);
    if (node == (size_t)-1 && u->has_generator && strcmp(at->label, "generator") == 0)
        node = core_model_generator_node(model);
    if (node == (size_t)-1 && u->has_turbine && strcmp(at->label, "turbine") == 0)
        node = core_model_turbine_node(model);
    if (node == (size_t)-1 || node >= n_nodes)
        api_report_add(rep, CORE_E_INVALID, ptr, "unknown component '%.60s'", at->label);
    return node < n_nodes ? node : (size_t)-1;
}

core_code api_design_job_create(const api_unit *unit,
                                const core_model *model,
                                const api_request *req,
                                api_design_job **out,
                                api_report *rep)
{
    *out = NULL;
    api_design_job *job = core_calloc(1, sizeof *job);
    if (!job)
        return api_report_add(rep, CORE_E_NOMEM, "", "out of memory");
    core_code rc = req->type == API_ANALYSIS_UCS
                       ? api_ucs_job_create(unit, model, req, &job->ucs, rep)
                       : api_frf_job_create(unit, model, req, &job->frf, rep);
    if (rc != CORE_OK) {
        api_design_job_destroy(job);
        return rc;
    }
    *out = job;
    return CORE_OK;
}

void api_design_job_destroy(api_design_job *job)
{
    if (!job)
        return;
    api_ucs_job_destroy(job->ucs);
    api_frf_job_destroy(job->frf);
    core_free(job);
}

static size_t n_items(const api_design_job *job)
{
    return job->ucs ? api_ucs_n_items(job->ucs) : api_frf_n_items(job->frf);
}

size_t api_design_max_chunks(const api_design_job *job, size_t max_chunks)
{
    /* at least two items per chunk: a chunk costs a workspace */
    size_t n = n_items(job) / 2;
    n = n < 1 ? 1 : n;
    return n < max_chunks ? n : (max_chunks ? max_chunks : 1);
}

core_code api_design_run_chunk(api_design_job *job,
                               size_t k,
                               size_t n_chunks,
                               core_progress_fn progress,
                               void *ctx,
                               core_err *err)
{
    /* the one split formula of api/job.c */
    size_t n = n_items(job), i0 = k * n / n_chunks, i1 = (k + 1) * n / n_chunks;
    return job->ucs ? api_ucs_run_range(job->ucs, i0, i1, progress, ctx, err)
                    : api_frf_run_range(job->frf, i0, i1, progress, ctx, err);
}

core_code api_design_finish(api_design_job *job, char **json, core_err *err)
{
    return job->ucs ? api_ucs_finish(job->ucs, json, err) : api_frf_finish(job->frf, json, err);
}
