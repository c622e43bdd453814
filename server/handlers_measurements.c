/* server/handlers_measurements.c — measurement records (issue 7): upload as JSON or CSV
 * (validated by api/measurement.c against the unit; nothing stored on refusal), list, get
 * (metadata + decimated preview, or ?format=csv raw data), delete. Job creation resolving
 * measurement_id is in server/jobs.c; the SQL in server/db_measurements.c and
 * server/store_pg_auth.c. */
#include "server/measurements.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>

#include "api/job.h"
#include "api/problem.h"
#include "api/unit.h"
#include "server/auth.h"
#include "server/conventions.h"
#include "server/log.h"
#include "server/multipart.h"
#include "server/quantities.h"
#include "server/store.h"

/* ---- handlers ------------------------------------------------------------------------------ */

int srv_meas_accepts_type(const char *path, const char *ct)
{
    const char *tail = "/measurements";
    size_t n = path ? strlen(path) : 0, t = strlen(tail);
    if (!ct || n <= t || strncmp(path, "/api/v1/units/", 14) != 0 ||
        strcmp(path + n - t, tail) != 0)
        return 0;
    while (*ct == ' ')
        ct++;
    return (strncasecmp(ct, "text/csv", 8) == 0 &&
            (ct[8] == '\0' || ct[8] == ';' || ct[8] == ' ')) ||
           srv_multipart_is(ct);
}

size_t srv_body_max(const srv_ctx *ctx, const char *method, const char *path, const char *ct)
{
    size_t cap = ctx->cfg.body_max;
    if (method && strcmp(method, "POST") == 0 && srv_meas_accepts_type(path, ct) &&
        cap < API_MAX_MEAS_CSV_BYTES)
        cap = API_MAX_MEAS_CSV_BYTES;
    return cap;
}

/* CSV metadata from query parameters: the record's scalar members. NULL when none given;
 * *bad set (and the reply filled) for a malformed number. */
static cJSON *query_meta(srv_req *req, srv_resp *resp, int *bad)
{
    static const char *const str_keys[] = {"title", "time", "notes"};
    static const char *const num_keys[] = {"speed_rpm", "power_mw", "excitation", "sample_rate_hz"};
    cJSON *o = NULL;
    *bad = 0;
    for (size_t i = 0; i < 3 + 4; i++) {
        const char *k = i < 3 ? str_keys[i] : num_keys[i - 3];
        const char *v = srv_req_query(req, k);
        if (!v)
            continue;
        if (!o && !(o = cJSON_CreateObject()))
            break;
        if (i < 3) {
            cJSON_AddStringToObject(o, k, v);
            continue;
        }
        char *end;
        double x = strtod(v, &end);
        if (end == v || *end || !isfinite(x)) {
            api_report rep;
            char ptr[48];
            api_report_init(&rep);
            snprintf(ptr, sizeof ptr, "/%s", k);
            api_report_add(&rep, API_E_SCHEMA, ptr, "query parameter %s must be a number", k);
            srv_resp_problem(resp, req, 422, API_E_SCHEMA, NULL, &rep);
            *bad = 1;
            cJSON_Delete(o);
            return NULL;
        }
        cJSON_AddNumberToObject(o, k, x);
    }
    return o;
}

/* A multipart/form-data upload: part "data" is the CSV (*body, *len point into it), part
 * "meta" (optional when the CSV starts with "# {json}") the record without samples, its
 * quantity strings converted; query parameters (*meta on entry) win over its members. A text/csv
 * body is left as it is. 0 when the reply was filled (a part missing or malformed). */
static int csv_parts(srv_ctx *ctx,
                     srv_req *req,
                     srv_resp *resp,
                     const char *ct,
                     const char **body,
                     size_t *len,
                     cJSON **meta)
{
    const char *d = NULL, *mt = NULL;
    size_t dn = 0, mn = 0;
    char *si = NULL;
    size_t si_len = 0;
    api_report rep;
    int got_d, got_m;
    if (!srv_multipart_is(ct))
        return 1;
    api_report_init(&rep);
    got_d = srv_multipart_part(ct, *body, *len, "data", &d, &dn);
    got_m = srv_multipart_part(ct, *body, *len, "meta", &mt, &mn);
    if (got_d < 0 || got_m < 0) {
        srv_resp_problem(resp, req, 400, API_E_SYNTAX,
                         "malformed multipart/form-data body (a boundary parameter and "
                         "delimited parts are required)",
                         NULL);
        return 0;
    }
    if (!got_d) {
        srv_resp_problem(resp, req, 400, API_E_SYNTAX,
                         "the multipart upload has no part named \"data\": send the logger CSV "
                         "(a header row of channel names, then data rows) as -F data=@log.csv",
                         NULL);
        return 0;
    }
    *body = d;
    *len = dn;
    if (!got_m)
        return 1; /* api/measurement.c names what is missing */
    cJSON *doc = NULL;
    if (srv_units_resolve(ctx->units, API_DOC_MEASUREMENT, mt, mn, &si, &si_len, &rep) != CORE_OK ||
        !cJSON_IsObject(doc = cJSON_ParseWithLength(si ? si : mt, si ? si_len : mn))) {
        if (!rep.n)
            api_report_add(&rep, API_E_SYNTAX, "", "the \"meta\" part must be a JSON object");
        srv_resp_problem(resp, req, api_http_status(rep.code), rep.code, NULL, &rep);
        cJSON_Delete(doc);
        api_free(si);
        return 0;
    }
    api_free(si);
    for (cJSON *q = *meta ? (*meta)->child : NULL; q; q = q->next) {
        cJSON *dup = cJSON_Duplicate(q, 1);
        if (!dup || (cJSON_HasObjectItem(doc, q->string)
                         ? !cJSON_ReplaceItemInObjectCaseSensitive(doc, q->string, dup)
                         : !cJSON_AddItemToObject(doc, q->string, dup))) {
            cJSON_Delete(dup);
            cJSON_Delete(doc);
            srv_resp_json_take(resp, 500, NULL);
            return 0;
        }
    }
    cJSON_Delete(*meta);
    *meta = doc;
    return 1;
}

static void reply_meta(srv_resp *resp,
                       const api_measurement *m,
                       int64_t mid,
                       int64_t unit_id,
                       const char *created,
                       const char *who,
                       int status,
                       int preview)
{
    char *text = NULL;
    core_err e;
    core_err_clear(&e);
    if ((preview ? api_measurement_preview_json(m, API_MEAS_PREVIEW, &text, &e)
                 : api_measurement_meta_json(m, &text, &e)) != CORE_OK) {
        srv_resp_json_take(resp, 500, NULL);
        return;
    }
    cJSON *o = cJSON_Parse(text);
    api_free(text);
    if (o) {
        cJSON_AddNumberToObject(o, "id", (double)mid);
        cJSON_AddNumberToObject(o, "unit_id", (double)unit_id);
        cJSON_AddStringToObject(o, "created_at", created);
        if (who && who[0])
            cJSON_AddStringToObject(o, "created_by", who);
        else
            cJSON_AddNullToObject(o, "created_by");
    }
    srv_resp_json_take(resp, status, o);
}

void srv_h_measurements_create(srv_ctx *ctx,
                               srv_req *req,
                               const char *const *params,
                               srv_resp *resp)
{
    int64_t id = srv_path_id(req, resp, params[0], "unit"), mid = 0;
    size_t len;
    const char *body = srv_req_body(req, &len);
    srv_unit_row unit;
    api_unit *u = NULL;
    api_measurement *m = NULL;
    api_report rep;
    cJSON *meta = NULL;
    char *meta_text = NULL, created[40] = "", *si = NULL;
    size_t si_len = 0;
    const char *ct = srv_req_header(req, "Content-Type");
    core_err err;
    srv_store *db;
    int bad = 0;
    core_err_clear(&err);
    memset(&unit, 0, sizeof unit);
    api_report_init(&rep);
    if (!id)
        return;
    if (!(db = srv_ctx_db(ctx, &err)) || srv_store_unit_get(db, id, 0, &unit, &err) != CORE_OK) {
        srv_resp_err(resp, req, &err);
        return;
    }
    if (api_unit_parse(unit.body, strlen(unit.body), &u, &rep) != CORE_OK) {
        srv_resp_problem(resp, req, 422, rep.code,
                         "the stored unit does not pass validation any more", &rep);
        goto out;
    }
    if (srv_meas_accepts_type(srv_req_path(req), ct)) {
        meta = query_meta(req, resp, &bad);
        if (bad || !csv_parts(ctx, req, resp, ct, &body, &len, &meta))
            goto out;
        if (meta && !(meta_text = cJSON_PrintUnformatted(meta))) {
            srv_resp_json_take(resp, 500, NULL);
            goto out;
        }
        api_measurement_parse_csv(body, len, meta_text, meta_text ? strlen(meta_text) : 0, u, &m,
                                  &rep);
    } else if (srv_units_resolve(ctx->units, API_DOC_MEASUREMENT, body, len, &si, &si_len, &rep) ==
               CORE_OK) {
        api_measurement_parse(si ? si : body, si ? si_len : len, u, &m, &rep);
    }
    if (!m) {
        srv_resp_problem(resp, req, api_http_status(rep.code), rep.code, NULL, &rep);
        goto out;
    }
    if (srv_store_meas_insert(db, id, m, &mid, created, &err) != CORE_OK) {
        srv_resp_err(resp, req, &err);
        goto out;
    }
    srv_auth_stamp(ctx, req, "measurements", mid);
    reply_meta(resp, m, mid, id, created, srv_req_principal(req), 201, 0);
    if (resp->status == 201)
        snprintf(resp->location, sizeof resp->location, "/api/v1/measurements/%lld",
                 (long long)mid);
out:
    cJSON_free(meta_text);
    cJSON_Delete(meta);
    api_free(si);
    api_measurement_destroy(m);
    api_unit_destroy(u);
    srv_unit_row_fini(&unit);
}

void srv_h_measurements_list(srv_ctx *ctx, srv_req *req, const char *const *params, srv_resp *resp)
{
    int64_t id = srv_path_id(req, resp, params[0], "unit"), limit, offset, total;
    cJSON *arr = NULL;
    core_err err;
    srv_store *db;
    core_err_clear(&err);
    if (!id || !srv_conv_page_args(req, resp, &limit, &offset))
        return;
    if (!(db = srv_ctx_db(ctx, &err)) || srv_store_meas_list(db, id, &arr, &err) != CORE_OK) {
        srv_resp_err(resp, req, &err);
        return;
    }
    /* paged like every list (server/conventions.h): a unit's records are few, so the page
     * is cut from the summary list */
    total = cJSON_GetArraySize(arr);
    for (int64_t i = total - 1; i >= 0; i--)
        if (i < offset || i >= offset + limit)
            cJSON_DeleteItemFromArray(arr, (int)i);
    srv_conv_list(req, resp, "measurements", arr, total, limit, offset);
}

/* The raw-data CSV download as a stream: the head, then rows (api_measurement_csv_rows),
 * made a 64 KiB piece at a time and handed out in whatever sizes the socket takes. */
typedef struct raw_stream {
    api_measurement *m;
    char *head;
    size_t head_off, row;
    size_t len, off; /* of piece */
    char piece[1 << 16];
} raw_stream;

static long raw_read(void *cls, char *buf, size_t max)
{
    raw_stream *st = cls;
    if (st->off == st->len) {
        size_t head_len = strlen(st->head);
        st->off = 0;
        if (st->head_off < head_len) {
            st->len = head_len - st->head_off < sizeof st->piece ? head_len - st->head_off
                                                                 : sizeof st->piece;
            memcpy(st->piece, st->head + st->head_off, st->len);
            st->head_off += st->len;
        } else {
            st->len = api_measurement_csv_rows(st->m, &st->row, st->piece, sizeof st->piece);
        }
        if (st->len == 0)
            return 0;
    }
    size_t n = st->len - st->off < max ? st->len - st->off : max;
    memcpy(buf, st->piece + st->off, n);
    st->off += n;
    return (long)n;
}

static void raw_free(void *cls)
{
    raw_stream *st = cls;
    api_measurement_destroy(st->m);
    api_free(st->head);
    free(st);
}

void srv_h_measurement_get(srv_ctx *ctx, srv_req *req, const char *const *params, srv_resp *resp)
{
    int64_t mid = srv_path_id(req, resp, params[0], "measurement"), unit_id = 0;
    const char *format = mid ? srv_conv_format(req, resp) : NULL; /* ?format= or Accept */
    api_measurement *m = NULL;
    char created[40] = "";
    core_err err;
    srv_store *db;
    core_err_clear(&err);
    if (!mid || !format)
        return;
    if (!(db = srv_ctx_db(ctx, &err)) ||
        srv_store_meas_load(db, mid, &m, &unit_id, created, &err) != CORE_OK) {
        srv_resp_err(resp, req, &err);
        return;
    }
    if (format && strcmp(format, "csv") == 0) {
        /* streamed: a 10-minute 18-channel record is ~130 MB of text, which no HTTP thread
         * renders whole; each piece is 64 KiB, a few ms (server/srv.h srv_resp.reader) */
        raw_stream *st = calloc(1, sizeof *st);
        if (!st || !(st->head = api_measurement_csv_head(m, &err))) {
            free(st);
            srv_resp_err(resp, req, &err);
        } else {
            st->m = m;
            m = NULL; /* the stream owns it now */
            resp->status = 200;
            resp->content_type = "text/csv; charset=utf-8";
            resp->reader = raw_read;
            resp->reader_free = raw_free;
            resp->reader_cls = st;
        }
    } else {
        char who[SRV_TOKEN_NAME + 1] = "";
        if (srv_store_created_by(db, "measurements", mid, who, sizeof who, &err) != CORE_OK)
            srv_resp_err(resp, req, &err);
        else
            reply_meta(resp, m, mid, unit_id, created, who, 200, 1);
    }
    api_measurement_destroy(m);
}

void srv_h_measurement_delete(srv_ctx *ctx, srv_req *req, const char *const *params, srv_resp *resp)
{
    int64_t mid = srv_path_id(req, resp, params[0], "measurement");
    core_err err;
    srv_store *db;
    core_err_clear(&err);
    if (!mid)
        return;
    if (!(db = srv_ctx_db(ctx, &err)) || srv_store_meas_delete(db, mid, &err) != CORE_OK) {
        srv_resp_err(resp, req, &err);
        return;
    }
    resp->status = 204;
    resp->len = 0;
}
