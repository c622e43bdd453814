/* server/handlers_jobs.c — analyses (validate, insert, enqueue, 202), jobs (list, get,
 * cancel), results (JSON, CSV) and plots (SVG). Measurement records: handlers_measurements.c.
 * Handlers never compute beyond validation (STYLE T3): api_job_create checks the request and is
 * destroyed again. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "api/cost.h"
#include "api/job.h"
#include "api/limits.h"
#include "api/plot.h"
#include "api/problem.h"
#include "api/unit.h"
#include "server/admission.h"
#include "server/auth.h"
#include "server/conventions.h"
#include "server/log.h"
#include "server/measurements.h"
#include "server/quantities.h"
#include "server/queue.h"
#include "server/srv.h"
#include "server/store.h"
#include "server/version.h"
#include "server/worker.h"

/* The job object with who created it; a 202 also gets the polling hint (Retry-After). */
static void
reply_job(srv_ctx *ctx, srv_store *db, srv_req *req, srv_resp *resp, int64_t jid, int status)
{
    srv_job_row row;
    core_err err;
    char who[SRV_TOKEN_NAME + 1] = "";
    cJSON *o;
    core_err_clear(&err);
    memset(&row, 0, sizeof row);
    if (srv_store_job_get(db, jid, &row, &err) != CORE_OK ||
        srv_store_created_by(db, "jobs", jid, who, sizeof who, &err) != CORE_OK) {
        srv_job_row_fini(&row);
        srv_resp_err(resp, req, &err);
        return;
    }
    o = srv_job_row_json(&row);
    if (o && who[0])
        cJSON_AddStringToObject(o, "created_by", who);
    else if (o)
        cJSON_AddNullToObject(o, "created_by");
    srv_resp_json_take(resp, status, o);
    srv_job_row_fini(&row);
    if (status == 202)
        resp->retry_after = srv_conv_poll_hint(ctx);
}

/* The caps of the shared queue (PostgreSQL), counted in the database since the jobs end in
 * other processes: *full = 2 when the client has cfg.jobs_per_client jobs queued or running,
 * 1 when cfg.queue_max jobs are queued, else 0. Both are read before the insert, so requests
 * racing each other may pass a cap by a few jobs. 0 with the reply filled when the database
 * failed. */
static int shared_admit(srv_ctx *ctx, srv_store *db, srv_req *req, srv_resp *resp, int *full)
{
    int64_t n = 0;
    core_err err;
    core_err_clear(&err);
    *full = 0;
    if (ctx->cfg.jobs_per_client > 0) {
        if (srv_store_client_jobs(db, srv_req_job_client(req), &n, &err) != CORE_OK) {
            srv_resp_err(resp, req, &err);
            return 0;
        }
        if (n >= (int64_t)ctx->cfg.jobs_per_client) {
            *full = 2;
            return 1;
        }
    }
    if (srv_store_job_total(db, 0, "queued", &n, &err) != CORE_OK) {
        srv_resp_err(resp, req, &err);
        return 0;
    }
    *full = n >= (int64_t)ctx->cfg.queue_max;
    return 1;
}

/* Insert a queued job of type (request: its stored JSON) on revision rev of unit id and answer
 * 202 with the job and its Location; 429 / 503 when the client's share or the queue is full. */
static void enqueue(srv_ctx *ctx,
                    srv_store *db,
                    srv_req *req,
                    srv_resp *resp,
                    int64_t id,
                    int64_t rev,
                    const char *type,
                    const char *request)
{
    int64_t jid = 0;
    core_err err;
    core_err_clear(&err);
    /* one client's share of the queue first (429), then the queue itself (503). The shared
     * queue's jobs end in other processes, which cannot release this process's count
     * (srv_adm): there both are counted in the database (shared_admit) */
    srv_adm *adm = ctx->cfg.shared_queue ? NULL : ctx->adm;
    int full = 0;
    if (ctx->cfg.shared_queue && !shared_admit(ctx, db, req, resp, &full))
        return; /* the database failed: the reply says so */
    if (full == 2 || !srv_adm_job_admit(adm, srv_req_job_client(req))) {
        char detail[160];
        snprintf(detail, sizeof detail,
                 "client %.60s already has %zu jobs queued or running; wait for some to finish",
                 srv_req_job_client(req), ctx->cfg.jobs_per_client);
        srv_resp_problem(resp, req, 429, SRV_E_QUEUE_FULL, detail, NULL);
        resp->retry_after = SRV_RETRY_AFTER_S;
        return;
    }
    /* reserve the queue slot first: a committed job always gets enqueued. The shared queue
     * (PostgreSQL) is the jobs table itself: the committed row is the enqueued job */
    int local = !ctx->cfg.shared_queue;
    if (full == 1) {
        srv_resp_problem(resp, req, 503, SRV_E_QUEUE_FULL, "the job queue is full", NULL);
        resp->retry_after = SRV_RETRY_AFTER_S;
        return;
    }
    if (local && srv_queue_reserve(ctx->queue, &err) != CORE_OK) {
        srv_adm_job_unadmit(adm, srv_req_job_client(req));
        srv_resp_err(resp, req, &err);
        return;
    }
    if (srv_store_job_insert(db, id, rev, type, request, &jid, &err) != CORE_OK) {
        if (local)
            srv_queue_release_reserved(ctx->queue);
        srv_adm_job_unadmit(adm, srv_req_job_client(req));
        srv_resp_err(resp, req, &err);
        return;
    }
    /* bind before the worker can see the job, so its srv_adm_job_done finds the slot */
    srv_adm_job_bind(adm, srv_req_job_client(req), jid);
    if (local)
        srv_queue_fill_reserved(ctx->queue, jid);
    if (!local && srv_store_job_client(db, jid, srv_req_job_client(req), &err) != CORE_OK)
        srv_log_msg("warn", "job %lld: client not recorded: %s", (long long)jid, err.detail);
    srv_auth_stamp(ctx, req, "jobs", jid);
    reply_job(ctx, db, req, resp, jid, 202);
    if (resp->status == 202)
        snprintf(resp->location, sizeof resp->location, "/api/v1/jobs/%lld", (long long)jid);
}

void srv_h_analyses_create(srv_ctx *ctx, srv_req *req, const char *const *params, srv_resp *resp)
{
    int64_t id = srv_path_id(req, resp, params[0], "unit");
    size_t len;
    const char *body = srv_req_body(req, &len);
    srv_unit_row unit;
    api_job *job = NULL;
    api_report rep;
    int unit_failed = 0;
    char type[48];
    cJSON *doc = NULL;
    char *request = NULL, *si = NULL;
    size_t si_len = 0;
    core_err err;
    srv_store *db;
    srv_meas_hold hold = {NULL, NULL, NULL, 0};
    core_err_clear(&err);
    memset(&unit, 0, sizeof unit);
    if (!id)
        return;
    if (!(db = srv_ctx_db(ctx, &err)) || srv_store_unit_get(db, id, 0, &unit, &err) != CORE_OK) {
        srv_resp_err(resp, req, &err);
        return;
    }
    api_report_init(&rep);
    /* quantity strings ("300 rpm") become numbers: the stored request is plain (api/quantity.h) */
    if (srv_units_resolve(ctx->units, API_DOC_REQUEST, body, len, &si, &si_len, &rep) != CORE_OK) {
        srv_resp_problem(resp, req, api_http_status(rep.code), rep.code, NULL, &rep);
        goto out;
    }
    if (si) {
        body = si;
        len = si_len;
    }
    /* measurement_id / reference_measurement_id are resolved (and checked) here too */
    if (srv_job_create(ctx, db, id, 0, unit.body, strlen(unit.body), body, len, &job, &hold, &rep,
                       &unit_failed) != CORE_OK) {
        /* a numeric failure while the job is set up (e.g. speed_rpm 1e308: a non-finite
         * system) is the request's fault: 422, as it would be from the worker */
        srv_resp_problem(resp, req, srv_job_error_status(rep.code), rep.code,
                         unit_failed ? "the stored unit does not pass validation any more" : NULL,
                         &rep);
        goto out;
    }
    snprintf(type, sizeof type, "%s", api_job_type(job));
    srv_job_destroy(ctx, job, &hold);
    job = NULL;
    {
        /* valid members whose product is too much work: 422 naming them (api/cost.h) */
        api_unit *u = NULL;
        api_report urep;
        double work = 0;
        int over = api_unit_parse(unit.body, strlen(unit.body), &u, &urep) == CORE_OK &&
                   api_request_cost(body, len, api_unit_core(u), &work, &rep) != CORE_OK;
        api_unit_destroy(u);
        if (over) {
            srv_resp_problem(resp, req, 422, API_E_SCHEMA, NULL, &rep);
            goto out;
        }
    }
    doc = cJSON_ParseWithLengthOpts(body, len, NULL, 0);
    if (!doc || !(request = cJSON_PrintUnformatted(doc))) {
        srv_resp_json_take(resp, 500, NULL);
        goto out;
    }
    enqueue(ctx, db, req, resp, id, unit.revision, type, request);
out:
    cJSON_free(request);
    cJSON_Delete(doc);
    api_free(si);
    srv_job_destroy(ctx, job, &hold);
    srv_unit_row_fini(&unit);
}

void srv_h_jobs_list(srv_ctx *ctx, srv_req *req, const char *const *params, srv_resp *resp)
{
    const char *unit = srv_req_query(req, "unit"), *status = srv_req_query(req, "status");
    int64_t unit_id = 0, limit, offset, total = 0;
    cJSON *arr = NULL;
    core_err err;
    srv_store *db;
    (void)params;
    core_err_clear(&err);
    if (unit && !(unit_id = srv_parse_id(unit))) {
        srv_resp_problem(resp, req, 400, API_E_SYNTAX, "query argument unit must be a unit id",
                         NULL);
        return;
    }
    if (status) {
        int ok = 0;
        for (int i = 0; i < 5; i++)
            ok |= strcmp(status, srv_job_states[i]) == 0;
        if (!ok) {
            srv_resp_problem(resp, req, 400, API_E_SYNTAX,
                             "query argument status must be one of queued, running, succeeded, "
                             "failed, cancelled",
                             NULL);
            return;
        }
    }
    if (!srv_conv_page_args(req, resp, &limit, &offset))
        return;
    if (!(db = srv_ctx_db(ctx, &err)) ||
        srv_store_job_list(db, unit_id, status, limit, offset, &arr, &err) != CORE_OK ||
        srv_store_job_total(db, unit_id, status, &total, &err) != CORE_OK) {
        cJSON_Delete(arr);
        srv_resp_err(resp, req, &err);
        return;
    }
    srv_conv_list(req, resp, "jobs", arr, total, limit, offset);
}

void srv_h_jobs_get(srv_ctx *ctx, srv_req *req, const char *const *params, srv_resp *resp)
{
    int64_t jid = srv_path_id(req, resp, params[0], "job");
    core_err err;
    srv_store *db;
    core_err_clear(&err);
    if (!jid)
        return;
    if (!(db = srv_ctx_db(ctx, &err))) {
        srv_resp_err(resp, req, &err);
        return;
    }
    reply_job(ctx, db, req, resp, jid, 200);
}

void srv_h_jobs_delete(srv_ctx *ctx, srv_req *req, const char *const *params, srv_resp *resp)
{
    int64_t jid = srv_path_id(req, resp, params[0], "job");
    int outcome = 0;
    core_err err;
    srv_store *db;
    core_err_clear(&err);
    if (!jid)
        return;
    if (!(db = srv_ctx_db(ctx, &err)) || srv_store_job_cancel(db, jid, &outcome, &err) != CORE_OK) {
        srv_resp_err(resp, req, &err);
        return;
    }
    if (outcome == 1) {
        srv_adm_job_done(ctx->adm, jid); /* cancelled while queued: no worker will end it */
        resp->status = 204;
        return;
    }
    if (outcome == 2) {
        srv_pool_cancel(ctx->pool, jid);
        reply_job(ctx, db, req, resp, jid, 202);
        return;
    }
    srv_resp_problem(resp, req, 409, SRV_E_CONFLICT, "the job has already finished", NULL);
}

/* The job row and its result text for a finished job (result NULL: the row only); else the
 * reply is filled (404/409). */
static int finished_job(srv_ctx *ctx,
                        srv_req *req,
                        srv_resp *resp,
                        const char *id_text,
                        srv_store **db,
                        srv_job_row *row,
                        char **result,
                        size_t *len)
{
    int64_t jid = srv_path_id(req, resp, id_text, "job");
    core_err err;
    core_err_clear(&err);
    if (result)
        *result = NULL;
    if (!jid)
        return 0;
    if (!(*db = srv_ctx_db(ctx, &err)) || srv_store_job_get(*db, jid, row, &err) != CORE_OK) {
        srv_resp_err(resp, req, &err);
        return 0;
    }
    if (strcmp(row->status, "succeeded") != 0) {
        char detail[96];
        snprintf(detail, sizeof detail, "job %lld is %s: no result", (long long)jid, row->status);
        srv_resp_problem(resp, req, 409, SRV_E_CONFLICT, detail, NULL);
        srv_job_row_fini(row);
        return 0;
    }
    if (result && srv_store_result_get(*db, jid, result, len, &err) != CORE_OK) {
        srv_resp_err(resp, req, &err);
        srv_job_row_fini(row);
        return 0;
    }
    return 1;
}

void srv_h_jobs_result(srv_ctx *ctx, srv_req *req, const char *const *params, srv_resp *resp)
{
    srv_job_row row;
    char *result = NULL, *csv = NULL;
    size_t len = 0;
    core_err err;
    srv_store *db = NULL;
    /* ?format=csv or Accept: text/csv (server/conventions.h) */
    const char *format = srv_conv_format(req, resp);
    core_err_clear(&err);
    if (!format)
        return;
    int want_csv = format && strcmp(format, "csv") == 0;
    if (!finished_job(ctx, req, resp, params[0], &db, &row, want_csv ? NULL : &result, &len))
        return;
    if (want_csv && srv_store_result_csv(db, row.id, &result, &len, &err) == CORE_OK) {
        /* made by the worker (server/worker.c make_table): the table, or why there is none */
        cJSON *doc = strchr(result, '\n') ? NULL : cJSON_Parse(result);
        const cJSON *st = cJSON_GetObjectItemCaseSensitive(doc, "status");
        resp->status = doc ? (cJSON_IsNumber(st) ? (int)st->valuedouble : 500) : 200;
        resp->content_type = doc ? "application/problem+json" : "text/csv; charset=utf-8";
        resp->body = result;
        resp->len = len;
        result = NULL;
        cJSON_Delete(doc);
    } else if (want_csv) {
        /* a result stored before the worker made tables: rendered here, bounded by the
         * document cap (api/buf.h) */
        core_err_clear(&err);
        if (srv_store_result_get(db, row.id, &result, &len, &err) != CORE_OK ||
            api_result_csv(row.type, result, len, &csv, &err) != CORE_OK)
            srv_resp_err(resp, req, &err);
        else
            srv_resp_text(resp, 200, "text/csv; charset=utf-8", csv, strlen(csv));
        api_free(csv);
    } else {
        /* hand the buffer over instead of copying a result of several MiB */
        resp->status = 200;
        resp->content_type = "application/json";
        resp->body = result;
        resp->len = len;
        result = NULL;
    }
    free(result);
    srv_job_row_fini(&row);
}

void srv_h_jobs_plot(srv_ctx *ctx, srv_req *req, const char *const *params, srv_resp *resp)
{
    const char *plot = params[1];
    const char *const *names;
    const char *const *qn = api_plot_query_names();
    api_plot_opts opts;
    srv_job_row row;
    srv_unit_row unit;
    char *result = NULL, *svg = NULL;
    size_t len = 0;
    int known = 0;
    core_err err;
    srv_store *db = NULL;
    core_err_clear(&err);
    memset(&unit, 0, sizeof unit);
    api_plot_opts_init(&opts);
    for (size_t i = 0; qn[i]; i++) { /* ?mode=, ?fmax_hz=, ...: api/plot.h checks each */
        const char *v = srv_req_query(req, qn[i]);
        if (v && api_plot_opt_set(&opts, qn[i], v, &err) != CORE_OK) {
            srv_resp_problem(resp, req, 400, API_E_SYNTAX, err.detail, NULL);
            return;
        }
    }
    if (!finished_job(ctx, req, resp, params[0], &db, &row, &result, &len))
        return;
    names = api_plot_names(row.type);
    for (size_t i = 0; names && names[i]; i++)
        known |= strcmp(names[i], plot) == 0;
    if (!known) {
        char detail[160];
        snprintf(detail, sizeof detail, "a %s result has no plot called '%.64s'", row.type, plot);
        srv_resp_problem(resp, req, 404, SRV_E_NOT_FOUND, detail, NULL);
        goto out;
    }
    if (api_plot_opts_check(row.type, plot, &opts, &err) !=
        CORE_OK) { /* ?fmax_hz= on a stability plot */
        srv_resp_problem(resp, req, 400, API_E_SYNTAX, err.detail, NULL);
        goto out;
    }
    if (srv_store_unit_get(db, row.unit_id, row.unit_revision, &unit, &err) != CORE_OK) {
        srv_resp_err(resp, req, &err);
        goto out;
    }
    if (strcmp(row.type, "sweep") == 0 && !api_plot_offered(row.type, plot, result, len)) {
        /* a one-parameter sweep has no stability map */
        char detail[160];
        snprintf(detail, sizeof detail, "this %s result has no plot '%.64s'", row.type, plot);
        srv_resp_problem(resp, req, 404, SRV_E_NOT_FOUND, detail, NULL);
        goto out;
    }
    if (api_plot_svg_opts(row.type, result, len, unit.body, strlen(unit.body), plot, &opts, &svg,
                          &err) != CORE_OK) {
        if (err.code == CORE_E_INVALID && strcmp(err.where, "plot") == 0)
            err.code = SRV_E_NOT_FOUND;
        srv_resp_err(resp, req, &err);
        goto out;
    }
    srv_resp_text(resp, 200, "image/svg+xml", svg, strlen(svg));
    resp->security_headers = 1;
out:
    api_free(svg);
    free(result);
    srv_unit_row_fini(&unit);
    srv_job_row_fini(&row);
}

/* The design report of the unit's current revision (docs/API.md "HTTP API"): the HTML of
 * the newest finished design_report job on that revision (200), else the queued or running
 * one, else a new one (202 with its Location and Retry-After): the page is rendered by a
 * worker, never here (STYLE T3). A failed report answers with its problem document; ?refresh=1
 * (engineers: it spends worker time however often it is asked) renders a new one. A viewer's
 * plain GET may enqueue: at most one report per revision is ever queued that way, the cost of
 * reading what the unit's data already implies. */
void srv_h_units_report(srv_ctx *ctx, srv_req *req, const char *const *params, srv_resp *resp)
{
    int64_t id = srv_path_id(req, resp, params[0], "unit");
    const char *refresh = srv_req_query(req, "refresh");
    srv_unit_row unit;
    srv_job_row row;
    api_job *job = NULL;
    api_report rep;
    srv_meas_hold hold = {NULL, NULL, NULL, 0};
    char *result = NULL, request[API_MAX_REPORT_SOURCE + 96];
    size_t len = 0;
    int unit_failed = 0;
    core_err err;
    srv_store *db;
    core_err_clear(&err);
    memset(&unit, 0, sizeof unit);
    memset(&row, 0, sizeof row);
    if (!id)
        return;
    if (refresh && strcmp(refresh, "0") != 0 && strcmp(refresh, "1") != 0) {
        srv_resp_problem(resp, req, 400, API_E_SYNTAX, "query argument refresh must be 0 or 1",
                         NULL);
        return;
    }
    int force = refresh && strcmp(refresh, "1") == 0;
    if (force && srv_req_role(req) < SRV_ROLE_ENGINEER) {
        srv_resp_problem(resp, req, 403, SRV_E_FORBIDDEN,
                         "?refresh=1 renders a new report: it needs the engineer role", NULL);
        return;
    }
    if (!(db = srv_ctx_db(ctx, &err)) || srv_store_unit_get(db, id, 0, &unit, &err) != CORE_OK) {
        srv_resp_err(resp, req, &err);
        return;
    }
    core_code rc = force ? SRV_E_NOT_FOUND
                         : srv_store_job_latest(db, id, unit.revision, "design_report", &row, &err);
    if (rc == CORE_OK && strcmp(row.status, "succeeded") == 0) {
        cJSON *doc = NULL;
        const cJSON *html = NULL;
        if (srv_store_result_get(db, row.id, &result, &len, &err) != CORE_OK) {
            srv_resp_err(resp, req, &err);
            goto out;
        }
        doc = cJSON_ParseWithLength(result, len);
        html = cJSON_GetObjectItemCaseSensitive(doc, "html");
        if (cJSON_IsString(html)) {
            srv_resp_text(resp, 200, "text/html; charset=utf-8", html->valuestring,
                          strlen(html->valuestring));
            resp->security_headers = SRV_CSP_REPORT;
        } else {
            srv_resp_problem(resp, req, 500, CORE_E_INTERNAL, "the stored report has no html",
                             NULL);
        }
        cJSON_Delete(doc);
        goto out;
    }
    if (rc == CORE_OK && strcmp(row.status, "failed") == 0) {
        cJSON *doc = row.error ? cJSON_Parse(row.error) : NULL;
        const cJSON *st = cJSON_GetObjectItemCaseSensitive(doc, "status");
        srv_resp_text(resp, cJSON_IsNumber(st) ? (int)st->valuedouble : 500,
                      "application/problem+json", row.error ? row.error : "{}",
                      row.error ? strlen(row.error) : 2);
        cJSON_Delete(doc);
    } else if (rc == CORE_OK) {
        reply_job(ctx, db, req, resp, row.id, 202);
    }
    if (rc == CORE_OK) {
        snprintf(resp->location, sizeof resp->location, "/api/v1/jobs/%lld", (long long)row.id);
        goto out;
    }
    if (rc != SRV_E_NOT_FOUND) {
        srv_resp_err(resp, req, &err);
        goto out;
    }
    snprintf(request, sizeof request,
             "{\"type\":\"design_report\",\"source\":\"unit %lld revision %lld (hydrorotor %s)\"}",
             (long long)id, (long long)unit.revision, SRV_VERSION);
    /* validated as a POSTed analysis is: a unit without rated_speed_rpm is a 422 here */
    if (srv_job_create(ctx, db, id, 0, unit.body, strlen(unit.body), request, strlen(request), &job,
                       &hold, &rep, &unit_failed) != CORE_OK) {
        srv_resp_problem(resp, req, srv_job_error_status(rep.code), rep.code,
                         unit_failed ? "the stored unit does not pass validation any more" : NULL,
                         &rep);
        goto out;
    }
    enqueue(ctx, db, req, resp, id, unit.revision, "design_report", request);
out:
    srv_job_destroy(ctx, job, &hold);
    free(result);
    srv_job_row_fini(&row);
    srv_unit_row_fini(&unit);
}
