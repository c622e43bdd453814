/* api/analysis/design/design_job.c — the design-review analyses ucs, frf and design_report
 * (api/analysis/design/design_int.h): request and job dispatch between api/analysis/design/ucs.c
 * and api/analysis/design/frf.c, what both share (component names to nodes), and the design_report
 * job, which renders api/analysis/design/design_report.h on the thread that runs its chunk. */
#include <stdio.h>
#include <string.h>

#include "api/analysis/design/design_int.h"
#include "api/analysis/design/design_report.h"
#include "api/job.h"
#include "api/json_build.h"
#include "api/json_check.h"
#include "api/result.h"
#include "api/units.h"
#include "core/mem.h"

struct api_design_job {
    api_ucs_job *ucs;
    api_frf_job *frf;
    /* design_report: the unit document (owned copy), the request's source, the page */
    char *unit_json;
    size_t unit_len;
    const char *source;
    char *html;
};

/* design_report: "source" only; the unit must have the rated speed the report is built on. */
static int
report_request_parse(const cJSON *root, const api_unit *unit, api_request *req, api_report *rep)
{
    static const char *const allowed[] = {"type", "source"};
    const char *src = NULL;
    api_json_check_members(root, "", allowed, 2, rep);
    if (api_json_get_string(root, "", "source", API_OPTIONAL, API_MAX_REPORT_SOURCE, &src, rep) ==
            API_GOT_OK &&
        src)
        snprintf(req->design->source, sizeof req->design->source, "%s", src);
    const core_unit *cu = api_unit_core(unit); /* NULL: a request checked on its own */
    if (cu && !(cu->rated_speed > 0))
        api_report_add(rep, API_E_SCHEMA, "/rated_speed_rpm",
                       "the design report needs the unit's rated_speed_rpm");
    return 0;
}

int api_design_request_parse(const cJSON *root,
                             const api_unit *unit,
                             api_request *req,
                             api_report *rep)
{
    req->design = core_calloc(1, sizeof *req->design);
    if (!req->design)
        return -1;
    if (req->type == API_ANALYSIS_DESIGN_REPORT)
        return report_request_parse(root, unit, req, rep);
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

core_code api_design_report_job_create(const char *unit_json,
                                       size_t unit_len,
                                       const api_request *req,
                                       api_design_job **out,
                                       api_report *rep)
{
    *out = NULL;
    api_design_job *job = core_calloc(1, sizeof *job);
    if (job)
        job->unit_json = core_malloc(unit_len + 1);
    if (!job || !job->unit_json) {
        core_free(job);
        return api_report_add(rep, CORE_E_NOMEM, "", "out of memory");
    }
    memcpy(job->unit_json, unit_json, unit_len);
    job->unit_json[unit_len] = '\0';
    job->unit_len = unit_len;
    job->source = req->design->source;
    *out = job;
    return CORE_OK;
}

void api_design_job_destroy(api_design_job *job)
{
    if (!job)
        return;
    api_ucs_job_destroy(job->ucs);
    api_frf_job_destroy(job->frf);
    core_free(job->unit_json);
    api_free(job->html);
    core_free(job);
}

static size_t n_items(const api_design_job *job)
{
    if (job->unit_json)
        return 1;
    return job->ucs ? api_ucs_n_items(job->ucs) : api_frf_n_items(job->frf);
}

/* The report (chunk 0); its analyses' errors become err (the first one's pointer and text). */
static core_code
run_report(api_design_job *job, core_progress_fn progress, void *ctx, core_err *err)
{
    if (progress && progress(ctx, 0.0))
        return core_err_set(err, CORE_E_CANCELLED, "job", "the job was cancelled");
    api_report *rep = core_malloc(sizeof *rep); /* 32 errors: off the worker's stack */
    if (!rep)
        return core_err_set(err, CORE_E_NOMEM, "design_report", "out of memory");
    api_free(job->html);
    job->html = NULL;
    core_code rc = api_design_report(job->unit_json, job->unit_len, job->source, &job->html, rep);
    if (rc != CORE_OK)
        core_err_set(err, rc, rep->n ? rep->errors[0].where : "design_report", "%s",
                     rep->n ? rep->errors[0].detail : "the design report failed");
    core_free(rep);
    if (rc != CORE_OK)
        return rc;
    if (progress && progress(ctx, 1.0))
        return core_err_set(err, CORE_E_CANCELLED, "job", "the job was cancelled");
    return CORE_OK;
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
    if (job->unit_json)
        return i0 < i1 ? run_report(job, progress, ctx, err) : CORE_OK;
    return job->ucs ? api_ucs_run_range(job->ucs, i0, i1, progress, ctx, err)
                    : api_frf_run_range(job->frf, i0, i1, progress, ctx, err);
}

core_code api_design_finish(api_design_job *job, cJSON **out, core_err *err)
{
    *out = NULL;
    if (job->unit_json) {
        if (!job->html)
            return core_err_set(err, CORE_E_INTERNAL, "api_job_finish",
                                "the design report has not run");
        cJSON *o = cJSON_CreateObject();
        if (!o || !cJSON_AddStringToObject(o, "type", "design_report") ||
            !cJSON_AddStringToObject(o, "html", job->html)) {
            cJSON_Delete(o);
            return core_err_set(err, CORE_E_NOMEM, "design_report", "out of memory");
        }
        *out = o;
        return CORE_OK;
    }
    return job->ucs ? api_ucs_finish(job->ucs, out, err) : api_frf_finish(job->frf, out, err);
}
