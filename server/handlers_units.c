/* server/handlers_units.c — /api/v1/units: validate with api_unit_parse (nothing stored on
 * refusal), store revisions, list, get, put, delete (cascading). */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "api/job.h"
#include "api/plausible.h"
#include "api/problem.h"
#include "api/ross.h"
#include "api/unit.h"
#include "server/auth.h"
#include "server/conventions.h"
#include "server/quantities.h"
#include "server/srv.h"
#include "server/store.h"
#include "server/worker.h"

/* Members a client may echo back; never stored in the body (the row holds them). */
static const char *const read_only[] = {"id",         "revision",        "created_at",
                                        "updated_at", "latest_revision", "created_by"};

int64_t srv_parse_id(const char *s)
{
    int64_t v = 0;
    if (!s || !*s || *s == '0')
        return 0;
    for (; *s; s++) {
        if (*s < '0' || *s > '9' || v > (INT64_MAX - 9) / 10)
            return 0;
        v = v * 10 + (*s - '0');
    }
    return v;
}

int64_t srv_path_id(srv_req *req, srv_resp *resp, const char *s, const char *what)
{
    int64_t id = srv_parse_id(s);
    if (!id) {
        char detail[64];
        snprintf(detail, sizeof detail, "no such %s", what);
        srv_resp_problem(resp, req, 404, SRV_E_NOT_FOUND, detail, NULL);
    }
    return id;
}

/* POST/PUT ?from=ross: the body is a ROSS rotor file, converted to a unit (api/ross.h) into
 * *conv (api_free) with its warnings[] into *conv_warn; *body, *len then point at the unit.
 * 1 to go on (also without ?from), 0 with the response filled (400 for another ?from, the
 * conversion's problem document). */
static int from_ross(
    srv_req *req, srv_resp *resp, const char **body, size_t *len, char **conv, char **conv_warn)
{
    const char *from = srv_req_query(req, "from");
    api_report rep;
    if (!from)
        return 1;
    if (strcmp(from, "ross") != 0) {
        srv_resp_problem(resp, req, 400, API_E_SCHEMA, "query argument from must be ross", NULL);
        return 0;
    }
    if (api_ross_import(*body, *len, conv, conv_warn, &rep) != CORE_OK) {
        srv_resp_problem(resp, req, api_http_status(rep.code), rep.code, NULL, &rep);
        return 0;
    }
    *body = *conv;
    *len = strlen(*conv);
    return 1;
}

/* Validate the request body as a unit, its quantity strings converted to numbers
 * (api/quantity.h); on success *stored is the text to store (malloc'd, in SI), *name its name
 * and *warnings its plausibility warnings (api/plausible.h; core_malloc'd, NULL: none). On
 * refusal the response is filled and 0 returned. */
static int validated_unit(
    srv_ctx *ctx, srv_req *req, srv_resp *resp, char **stored, char **name, char **warnings)
{
    size_t len;
    const char *body = srv_req_body(req, &len);
    api_unit *u = NULL;
    api_report rep;
    cJSON *doc = NULL;
    char *text = NULL, *si = NULL, *ross = NULL, *ross_warn = NULL;
    size_t si_len = 0;
    *stored = *name = *warnings = NULL;
    api_report_init(&rep);
    if (!from_ross(req, resp, &body, &len, &ross, &ross_warn))
        return 0;
    if (srv_units_resolve(ctx->units, API_DOC_UNIT, body, len, &si, &si_len, &rep) != CORE_OK) {
        srv_resp_problem(resp, req, api_http_status(rep.code), rep.code, NULL, &rep);
        goto out;
    }
    if (si) {
        body = si;
        len = si_len;
    }
    if (api_unit_parse(body, len, &u, &rep) != CORE_OK) {
        srv_resp_problem(resp, req, api_http_status(rep.code), rep.code, NULL, &rep);
        goto out;
    }
    doc = cJSON_ParseWithLengthOpts(body, len, NULL, 0);
    if (!doc || !cJSON_IsObject(doc)) {
        /* api_unit_parse accepted it, so this is OOM */
        srv_resp_problem(resp, req, 500, CORE_E_NOMEM, "out of memory", NULL);
        goto out;
    }
    for (size_t i = 0; i < sizeof read_only / sizeof read_only[0]; i++)
        cJSON_DeleteItemFromObjectCaseSensitive(doc, read_only[i]);
    text = cJSON_PrintUnformatted(doc);
    *name = strdup(api_unit_name(u));
    if (!text || !*name) {
        srv_resp_problem(resp, req, 500, CORE_E_NOMEM, "out of memory", NULL);
        goto out;
    }
    *stored = strdup(text);
    if (!*stored)
        srv_resp_problem(resp, req, 500, CORE_E_NOMEM, "out of memory", NULL);
    else if (api_plausible_warnings_text(text, strlen(text), NULL, 0, warnings) != CORE_OK) {
        srv_resp_problem(resp, req, 500, CORE_E_NOMEM, "out of memory", NULL);
        free(*stored);
        *stored = NULL;
    }
    if (*stored && ross_warn && api_ross_merge_warnings(warnings, ross_warn) != CORE_OK) {
        srv_resp_problem(resp, req, 500, CORE_E_NOMEM, "out of memory", NULL);
        free(*stored);
        *stored = NULL;
    }
out:
    api_free(ross);
    api_free(ross_warn);
    if (!*stored) {
        free(*name);
        *name = NULL;
        api_free(*warnings);
        *warnings = NULL;
    }
    cJSON_free(text);
    cJSON_Delete(doc);
    api_unit_destroy(u);
    api_free(si);
    return *stored != NULL;
}

/* The stored unit as returned by the API: body plus id, revision and timestamps. The stored
 * body is our own compact cJSON print of an object, so the members are spliced in before its
 * closing brace instead of parsing and printing the whole document again (GET is the hot
 * path). Timestamps are our own RFC 3339 text: no escaping needed. malloc'd; NULL on OOM. */
static char *unit_text(const srv_unit_row *row, const char *created_by, size_t *len)
{
    size_t n = strlen(row->body);
    char tail[384], who[SRV_TOKEN_NAME + 3], *out;
    int k;
    while (n > 0 && row->body[n - 1] != '}')
        n--;
    if (n == 0)
        return NULL;
    /* token names are [A-Za-z0-9._-] (server/db_auth.c): no escaping needed either */
    if (created_by[0])
        snprintf(who, sizeof who, "\"%s\"", created_by);
    else
        snprintf(who, sizeof who, "null");
    k = snprintf(tail, sizeof tail,
                 "%s\"id\":%lld,\"revision\":%lld,\"latest_revision\":%lld,\"created_at\":\"%s\","
                 "\"updated_at\":\"%s\",\"created_by\":%s}",
                 n > 2 ? "," : "", (long long)row->id, (long long)row->revision,
                 (long long)row->latest, row->created_at, row->updated_at, who);
    if (k < 0 || (size_t)k >= sizeof tail)
        return NULL;
    out = malloc(n - 1 + (size_t)k + 1);
    if (!out)
        return NULL;
    memcpy(out, row->body, n - 1);
    memcpy(out + n - 1, tail, (size_t)k + 1);
    *len = n - 1 + (size_t)k;
    return out;
}

/* warnings: the unit's warnings[] (JSON array text, or NULL for none) for the replies to
 * POST and PUT, which then carry the member; GET passes no_warnings and gets none. */
static const char no_warnings[] = "";

static void reply_unit(srv_ctx *ctx,
                       srv_req *req,
                       srv_resp *resp,
                       int64_t id,
                       int64_t revision,
                       int status,
                       const char *warnings)
{
    core_err err;
    srv_unit_row row;
    srv_store *db;
    char *text, who[SRV_TOKEN_NAME + 1] = "";
    size_t len = 0;
    core_err_clear(&err);
    if (!(db = srv_ctx_db(ctx, &err)) ||
        srv_store_unit_get(db, id, revision, &row, &err) != CORE_OK) {
        srv_resp_err(resp, req, &err);
        return;
    }
    if (srv_store_created_by(db, "units", id, who, sizeof who, &err) != CORE_OK) {
        srv_unit_row_fini(&row);
        srv_resp_err(resp, req, &err);
        return;
    }
    /* the ETag names the latest revision; an older one (?revision=N) is immutable but its
     * latest_revision member is not, so it gets none */
    if (row.revision == row.latest) {
        if (status == 200 && strcmp(srv_req_method(req), "PUT") != 0 &&
            srv_conv_not_modified(req, resp, row.revision)) {
            srv_unit_row_fini(&row);
            return;
        }
        srv_conv_etag(resp, row.revision);
    }
    text = unit_text(&row, who, &len);
    srv_unit_row_fini(&row);
    if (!text) {
        srv_resp_json_take(resp, 500, NULL);
        return;
    }
    if (warnings != no_warnings) {
        cJSON *o = cJSON_ParseWithLength(text, len);
        cJSON *w = cJSON_Parse(warnings ? warnings : "[]");
        free(text);
        if (!o || !w || !cJSON_AddItemToObject(o, "warnings", w)) {
            cJSON_Delete(w);
            cJSON_Delete(o);
            o = NULL;
        }
        srv_resp_json_take(resp, o ? status : 500, o);
        return;
    }
    resp->status = status;
    resp->content_type = "application/json";
    resp->body = text;
    resp->len = len;
}

void srv_h_units_create(srv_ctx *ctx, srv_req *req, const char *const *params, srv_resp *resp)
{
    char *stored = NULL, *name = NULL, *warnings = NULL;
    int64_t id = 0;
    core_err err;
    srv_store *db;
    (void)params;
    core_err_clear(&err);
    if (!validated_unit(ctx, req, resp, &stored, &name, &warnings))
        return;
    if (!(db = srv_ctx_db(ctx, &err)) ||
        srv_store_unit_insert(db, name, stored, &id, &err) != CORE_OK)
        srv_resp_err(resp, req, &err);
    else {
        srv_auth_stamp(ctx, req, "units", id);
        reply_unit(ctx, req, resp, id, 0, 201, warnings);
        if (resp->status == 201)
            snprintf(resp->location, sizeof resp->location, "/api/v1/units/%lld", (long long)id);
    }
    free(stored);
    free(name);
    api_free(warnings);
}

/* Parse an optional non-negative integer query argument into *v; 0 and a 400 reply when it
 * is malformed or outside [lo, hi]. */
static int
query_int(srv_req *req, srv_resp *resp, const char *key, int64_t lo, int64_t hi, int64_t *v)
{
    const char *s = srv_req_query(req, key);
    char *end;
    long long x;
    api_report rep;
    if (!s)
        return 1;
    x = strtoll(s, &end, 10);
    if (end == s || *end || x < lo || x > hi) {
        char detail[128];
        api_report_init(&rep);
        api_report_add(&rep, API_E_SYNTAX, "",
                       "query argument %s must be an integer in [%lld, %lld]", key, (long long)lo,
                       (long long)hi);
        snprintf(detail, sizeof detail, "query argument %s must be an integer in [%lld, %lld]", key,
                 (long long)lo, (long long)hi);
        srv_resp_problem(resp, req, 400, API_E_SYNTAX, detail, &rep);
        return 0;
    }
    *v = x;
    return 1;
}

void srv_h_units_list(srv_ctx *ctx, srv_req *req, const char *const *params, srv_resp *resp)
{
    (void)params;
    srv_conv_list_all(ctx, req, resp, "units", srv_store_unit_list);
}

void srv_h_units_get(srv_ctx *ctx, srv_req *req, const char *const *params, srv_resp *resp)
{
    int64_t id = srv_path_id(req, resp, params[0], "unit"), rev = 0;
    if (!id)
        return;
    if (!query_int(req, resp, "revision", 1, INT64_MAX / 2, &rev))
        return;
    reply_unit(ctx, req, resp, id, rev, 200, no_warnings);
}

/* The unit's latest revision into *rev; 0 and a 404 when it does not exist. */
static int current_revision(srv_store *db, srv_req *req, srv_resp *resp, int64_t id, int64_t *rev)
{
    srv_unit_row row;
    core_err err;
    core_err_clear(&err);
    memset(&row, 0, sizeof row);
    if (srv_store_unit_get(db, id, 0, &row, &err) != CORE_OK) {
        srv_resp_err(resp, req, &err);
        return 0;
    }
    *rev = row.latest;
    srv_unit_row_fini(&row);
    return 1;
}

void srv_h_units_put(srv_ctx *ctx, srv_req *req, const char *const *params, srv_resp *resp)
{
    int64_t id = srv_path_id(req, resp, params[0], "unit"), rev = 0;
    char *stored = NULL, *name = NULL, *warnings = NULL;
    core_err err;
    srv_store *db;
    core_err_clear(&err);
    if (!id)
        return;
    if (!validated_unit(ctx, req, resp, &stored, &name, &warnings))
        return;
    /* If-Match is checked against the revision the write replaces, under one lock with the
     * write, so two systems editing a unit cannot both win (server/conventions.h) */
    srv_conv_put_lock(ctx);
    if (!(db = srv_ctx_db(ctx, &err)) || !current_revision(db, req, resp, id, &rev) ||
        !srv_conv_if_match(ctx, req, resp, rev)) {
        srv_conv_put_unlock(ctx);
        if (!resp->status)
            srv_resp_err(resp, req, &err);
    } else if (srv_store_unit_update(db, id, name, stored, &rev, &err) != CORE_OK) {
        srv_conv_put_unlock(ctx);
        srv_resp_err(resp, req, &err);
    } else {
        srv_conv_put_unlock(ctx);
        /* created_by of a unit stays its creator; the revision's author is in the audit */
        reply_unit(ctx, req, resp, id, 0, 200, warnings);
    }
    free(stored);
    free(name);
    api_free(warnings);
}

void srv_h_units_delete(srv_ctx *ctx, srv_req *req, const char *const *params, srv_resp *resp)
{
    int64_t id = srv_path_id(req, resp, params[0], "unit"), *running = NULL;
    size_t n_running = 0;
    core_err err;
    srv_store *db;
    core_err_clear(&err);
    if (!id)
        return;
    if (!(db = srv_ctx_db(ctx, &err)) ||
        srv_store_unit_running_jobs(db, id, &running, &n_running, &err) != CORE_OK ||
        srv_store_unit_delete(db, id, &err) != CORE_OK) {
        free(running);
        srv_resp_err(resp, req, &err);
        return;
    }
    /* their rows are gone: stop the computations at the next step too */
    for (size_t i = 0; i < n_running; i++)
        srv_pool_cancel(ctx->pool, running[i]);
    free(running);
    resp->status = 204;
    resp->len = 0;
}
