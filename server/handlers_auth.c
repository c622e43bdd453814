/* server/handlers_auth.c — /api/v1/whoami, /api/v1/tokens (admins: list, create, revoke) and
 * /api/v1/audit (admins, read only: the API never updates or deletes an audit row). */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <sodium.h>

#include "api/problem.h"
#include "server/auth.h"
#include "server/conventions.h"
#include "server/store.h"

void srv_h_whoami(srv_ctx *ctx, srv_req *req, const char *const *params, srv_resp *resp)
{
    const char *who = srv_req_principal(req);
    cJSON *o = cJSON_CreateObject();
    (void)ctx;
    (void)params;
    if (o) {
        /* anonymous (no token exists): every right, as the dashboard must show */
        cJSON_AddBoolToObject(o, "authenticated", who != NULL);
        if (who)
            cJSON_AddStringToObject(o, "name", who);
        else
            cJSON_AddNullToObject(o, "name");
        cJSON_AddStringToObject(o, "role", srv_role_name((srv_role)srv_req_role(req)));
    }
    srv_resp_json_take(resp, 200, o);
}

void srv_h_tokens_list(srv_ctx *ctx, srv_req *req, const char *const *params, srv_resp *resp)
{
    (void)params;
    srv_conv_list_all(ctx, req, resp, "tokens", srv_store_token_list);
}

void srv_h_tokens_create(srv_ctx *ctx, srv_req *req, const char *const *params, srv_resp *resp)
{
    size_t len;
    const char *body = srv_req_body(req, &len);
    cJSON *doc = cJSON_ParseWithLengthOpts(body, len, NULL, 0), *o;
    const cJSON *name, *role, *days;
    char secret[SRV_TOKEN_TEXT];
    int64_t nd = 0;
    core_err err;
    srv_store *db;
    (void)params;
    core_err_clear(&err);
    if (!cJSON_IsObject(doc)) {
        cJSON_Delete(doc);
        core_err_set(&err, API_E_SYNTAX, "", "the body must be a JSON object");
        srv_resp_err(resp, req, &err);
        return;
    }
    name = cJSON_GetObjectItemCaseSensitive(doc, "name");
    role = cJSON_GetObjectItemCaseSensitive(doc, "role");
    days = cJSON_GetObjectItemCaseSensitive(doc, "expires_days");
    if (!cJSON_IsString(name))
        core_err_set(&err, API_E_SCHEMA, "/name", "name must be a string");
    else if (!cJSON_IsString(role))
        core_err_set(&err, API_E_SCHEMA, "/role", "role must be viewer, engineer or admin");
    else if (days && !cJSON_IsNull(days) &&
             (!cJSON_IsNumber(days) || days->valuedouble < 1 ||
              days->valuedouble > SRV_AUTH_EXPIRES_DAYS_MAX ||
              days->valuedouble != (double)(int64_t)days->valuedouble))
        core_err_set(&err, API_E_SCHEMA, "/expires_days",
                     "expires_days must be an integer in [1, %d]", SRV_AUTH_EXPIRES_DAYS_MAX);
    if (err.code != CORE_OK) {
        cJSON_Delete(doc);
        srv_resp_err(resp, req, &err);
        return;
    }
    if (cJSON_IsNumber(days))
        nd = (int64_t)days->valuedouble;
    if (!(db = srv_ctx_db(ctx, &err)) ||
        srv_store_token_create(db, name->valuestring, role->valuestring, nd, srv_req_principal(req),
                               secret, &err) != CORE_OK) {
        cJSON_Delete(doc);
        if (err.code == CORE_E_INVALID)
            err.code = API_E_SCHEMA;
        srv_resp_err(resp, req, &err);
        return;
    }
    o = cJSON_CreateObject();
    if (o) {
        cJSON_AddStringToObject(o, "name", name->valuestring);
        cJSON_AddStringToObject(o, "role", role->valuestring);
        cJSON_AddNumberToObject(o, "expires_days", (double)nd);
        cJSON_AddStringToObject(o, "token", secret); /* shown this once, never again */
    }
    sodium_memzero(secret, sizeof secret);
    snprintf(resp->location, sizeof resp->location, "/api/v1/tokens/%.64s", name->valuestring);
    cJSON_Delete(doc);
    srv_resp_json_take(resp, 201, o);
    resp->cache_control = "no-store";
}

void srv_h_tokens_revoke(srv_ctx *ctx, srv_req *req, const char *const *params, srv_resp *resp)
{
    core_err err;
    srv_store *db;
    core_err_clear(&err);
    if (!(db = srv_ctx_db(ctx, &err)) || srv_store_token_revoke(db, params[0], &err) != CORE_OK) {
        srv_resp_err(resp, req, &err);
        return;
    }
    resp->status = 204;
}

/* RFC 3339 date or date-time text (compared as text with the stored UTC times). */
static int time_ok(const char *s)
{
    size_t n = strlen(s);
    if (n < 10 || n > 35)
        return 0;
    for (size_t i = 0; i < n; i++) {
        char c = s[i];
        int digit = c >= '0' && c <= '9';
        if ((i < 10 && (i == 4 || i == 7) ? c != '-' : (i < 10 && !digit)) ||
            !(digit || c == '-' || c == ':' || c == 'T' || c == 'Z' || c == '.' || c == '+'))
            return 0;
    }
    return 1;
}

void srv_h_audit_list(srv_ctx *ctx, srv_req *req, const char *const *params, srv_resp *resp)
{
    const char *since = srv_req_query(req, "since");
    int64_t limit, offset, total = 0;
    cJSON *arr = NULL;
    core_err err;
    srv_store *db;
    (void)params;
    core_err_clear(&err);
    if (since && !time_ok(since)) {
        core_err_set(&err, API_E_SYNTAX, "",
                     "query argument since must be an RFC 3339 time, e.g. 2026-12-24T14:00:00Z");
        srv_resp_err(resp, req, &err);
        return;
    }
    if (!srv_conv_page_args(req, resp, &limit, &offset))
        return;
    if (!(db = srv_ctx_db(ctx, &err)) ||
        srv_store_audit_list(db, since, limit, offset, &arr, &total, &err) != CORE_OK) {
        srv_resp_err(resp, req, &err);
        return;
    }
    srv_conv_list(req, resp, "audit", arr, total, limit, offset);
}
