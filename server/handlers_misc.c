/* server/handlers_misc.c — /healthz (with a database round trip), /metrics, the OpenAPI
 * document and the static dashboard files. */
#include <stdlib.h>
#include <string.h>

#include "api/catalog.h"
#include "server/auth.h"
#include "server/metrics.h"
#include "server/queue.h"
#include "server/srv.h"
#include "server/static.h"
#include "server/store.h"

void srv_h_healthz(srv_ctx *ctx, srv_req *req, const char *const *params, srv_resp *resp)
{
    core_err err;
    srv_store *db;
    (void)params;
    (void)req;
    core_err_clear(&err);
    resp->cache_control = "no-store";
    char why[96] = "database unavailable";
    if (!(db = srv_ctx_db(ctx, &err)) || srv_store_health(db, why, sizeof why) != CORE_OK) {
        /* full, read-only or corrupt: the service cannot keep what it accepts (db.h) */
        cJSON *o = cJSON_CreateObject();
        cJSON_AddStringToObject(o, "status", "unavailable");
        cJSON_AddStringToObject(o, "database", "error");
        cJSON_AddStringToObject(o, "reason", why);
        srv_resp_json_take(resp, 503, o);
        resp->retry_after = 5;
        return;
    }
    /* the engine and the shared queue's state (server/store.h): what an operator of several
     * machines looks at first */
    srv_queue_stats qs;
    cJSON *o = cJSON_CreateObject();
    cJSON_AddStringToObject(o, "status", "ok");
    cJSON_AddStringToObject(o, "database", "ok");
    cJSON_AddStringToObject(o, "engine", srv_store_engine_name(srv_store_engine(db)));
    if (srv_store_queue_stats(db, &qs, &err) == CORE_OK) {
        if (!ctx->cfg.shared_queue) {
            qs.depth = ctx->queue ? (int64_t)srv_queue_depth(ctx->queue) : 0;
            qs.workers_seen = ctx->pool ? 1 : 0;
        }
        cJSON_AddNumberToObject(o, "queue_depth", (double)qs.depth);
        cJSON_AddNumberToObject(o, "workers_seen", (double)qs.workers_seen);
        cJSON_AddNumberToObject(o, "leases_expired", (double)qs.leases_expired);
    }
    /* --allow-anonymous off loopback without tokens: said on every health check too */
    if (ctx->anonymous_exposed && !srv_auth_active(ctx->auth))
        cJSON_AddStringToObject(o, "warning",
                                "anonymous access on a non-loopback address (--allow-anonymous): "
                                "create a token with hydrorotor token create");
    srv_resp_json_take(resp, 200, o);
}

void srv_h_metrics(srv_ctx *ctx, srv_req *req, const char *const *params, srv_resp *resp)
{
    core_err err;
    srv_store *db;
    char *text = NULL;
    size_t len = 0;
    (void)params;
    core_err_clear(&err);
    if (!(db = srv_ctx_db(ctx, &err)) || srv_metrics_text(ctx, db, &text, &len, &err) != CORE_OK) {
        srv_resp_err(resp, req, &err);
        return;
    }
    resp->status = 200;
    resp->content_type = "text/plain; version=0.0.4; charset=utf-8";
    resp->body = text;
    resp->len = len;
    resp->cache_control = "no-store";
}

void srv_h_openapi(srv_ctx *ctx, srv_req *req, const char *const *params, srv_resp *resp)
{
    (void)params;
    if (!ctx->openapi_json) {
        srv_resp_problem(resp, req, 404, SRV_E_NOT_FOUND, "the OpenAPI document is not installed",
                         NULL);
        return;
    }
    resp->status = 200;
    resp->content_type = "application/json";
    resp->body = ctx->openapi_json;
    resp->len = ctx->openapi_len;
    resp->body_static = 1;
}

/* GET /api/v1/analyses: the table of analyses with their plots (api/catalog.h), so the
 * dashboard and other clients keep no copy of either list. */
void srv_h_analyses(srv_ctx *ctx, srv_req *req, const char *const *params, srv_resp *resp)
{
    (void)ctx;
    (void)params;
    core_err err;
    core_err_clear(&err);
    char *json = NULL;
    if (api_catalog_json(&json, &err) != CORE_OK) {
        srv_resp_err(resp, req, &err);
        return;
    }
    resp->status = 200;
    resp->content_type = "application/json";
    resp->body = json;
    resp->len = strlen(json);
    resp->cache_control = "no-cache";
}

void srv_h_static(srv_ctx *ctx, srv_req *req, const char *const *params, srv_resp *resp)
{
    const char *name = strcmp(srv_req_path(req), "/") == 0 ? "index.html" : params[0];
    const srv_static_file *f = srv_static_find(ctx->web, name);
    if (!f) {
        srv_resp_problem(resp, req, 404, SRV_E_NOT_FOUND, "no such resource", NULL);
        return;
    }
    resp->status = 200;
    resp->content_type = f->content_type;
    resp->body = f->data;
    resp->len = f->len;
    resp->body_static = 1;
    resp->security_headers = 1;
    resp->cache_control = "no-cache";
}
