/* api/analysis/design/design.c — the design family's shared parts
 * (api/analysis/design/design_int.h: the design request's storage, the split of a job's items into
 * chunks) and the design_report analysis, which renders api/analysis/design/design_report.h on the
 * thread that runs its one chunk (its analyses are jobs of their own). ucs and frf have their
 * files. */
#include <stdio.h>
#include <string.h>

#include "api/analysis/design/design.h"
#include "api/analysis/design/design_int.h"
#include "api/analysis/design/design_report.h"
#include "api/job.h"
#include "api/json_check.h"
#include "core/mem.h"

int api_design_request_new(api_request *req)
{
    req->design = core_calloc(1, sizeof *req->design);
    return req->design ? 0 : -1;
}

void api_design_request_free(api_request *req)
{
    api_design_request_destroy(req->design);
    req->design = NULL;
}

void api_design_request_destroy(api_design_request *r)
{
    if (!r)
        return;
    core_free(r->k);
    core_free(r->freq_hz);
    core_free(r);
}

/* ---- design_report ------------------------------------------------------------------------ */

typedef struct report_job {
    char *unit_json; /* the unit document (owned copy) */
    size_t unit_len;
    const char *source; /* the request's "source" */
    char *html;         /* the page, once run */
} report_job;

/* design_report: "source" only; the unit must have the rated speed the report is built on. */
static int report_parse(const cJSON *root, const api_unit *unit, api_request *req, api_report *rep)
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

static int
report_parse_new(const cJSON *root, const api_unit *unit, api_request *req, api_report *rep)
{
    return api_design_request_new(req) < 0 ? -1 : report_parse(root, unit, req, rep);
}

static core_code report_job_create(const char *unit_json,
                                   size_t unit_len,
                                   const api_request *req,
                                   report_job **out,
                                   api_report *rep)
{
    *out = NULL;
    report_job *job = core_calloc(1, sizeof *job);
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

/* The report (chunk 0); its analyses' errors become err (the first one's pointer and text). */
static core_code run_report(report_job *job, core_progress_fn progress, void *ctx, core_err *err)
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

static core_code create(const api_job_env *env, void **state, api_report *rep)
{
    report_job *j = NULL;
    if (!env->full) /* the report's analyses are jobs of their own: validation is the request */
        return CORE_OK;
    core_code rc = report_job_create(env->unit_json, env->unit_len, env->req, &j, rep);
    *state = j;
    return rc;
}

static core_code
run_chunk(void *s, size_t k, size_t n_chunks, core_progress_fn progress, void *ctx, core_err *err)
{
    (void)n_chunks;
    return k == 0 ? run_report(s, progress, ctx, err) : CORE_OK;
}

static core_code finish(void *s, cJSON **out, core_err *err)
{
    report_job *job = s;
    *out = NULL;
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

static void destroy(void *s)
{
    report_job *job = s;
    if (!job)
        return;
    core_free(job->unit_json);
    api_free(job->html);
    core_free(job);
}

static const api_request_shape shape = {
    API_ANALYSIS_DESIGN_REPORT, NULL, API_SPEEDS_NONE, 0, report_parse_new,
    api_design_request_free,    NULL};

const api_analysis_ops api_design_report_ops = {&shape, create,  NULL, run_chunk,
                                                finish, destroy, NULL, NULL};
