/* server/handlers_measurements.c — measurement records (issue 7): upload as JSON or CSV
 * (validated by api/measurement.c against the unit; nothing stored on refusal), list, get
 * (metadata + decimated preview, or ?format=csv raw data), delete; job creation resolving
 * measurement_id under the FFTW mutex. The SQL is in server/db_measurements.c. */
#include "server/measurements.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>

#include "api/job.h"
#include "api/problem.h"
#include "api/unit.h"
#include "core/mem.h"
#include "server/auth.h"
#include "server/conventions.h"
#include "server/log.h"
#include "server/multipart.h"
#include "server/quantities.h"
#include "server/store.h"

/* ---- jobs on stored records --------------------------------------------------------------- */

/* Load the record named by member key of the request, if any, into *out. */
static core_code resolve(srv_store *db,
                         const cJSON *req,
                         const char *key,
                         int64_t unit_id,
                         api_measurement **out,
                         api_report *rep)
{
    const cJSON *v = cJSON_GetObjectItemCaseSensitive(req, key);
    char ptr[64];
    core_err e;
    core_err_clear(&e);
    snprintf(ptr, sizeof ptr, "/%s", key);
    if (!cJSON_IsNumber(v) || !(v->valuedouble >= 1) || v->valuedouble > 9e15 ||
        v->valuedouble != floor(v->valuedouble))
        return CORE_OK; /* absent or malformed: api reports it */
    int64_t mid = (int64_t)v->valuedouble, owner = 0;
    core_code rc = srv_store_meas_load(db, mid, out, &owner, NULL, &e);
    if (rc == SRV_E_NOT_FOUND || (rc == CORE_OK && owner != unit_id)) {
        api_measurement_destroy(*out);
        *out = NULL;
        return api_report_add(rep, API_E_SCHEMA, ptr, "unit %lld has no stored measurement %lld",
                              (long long)unit_id, (long long)mid);
    }
    if (rc != CORE_OK)
        return api_report_add_err(rep, &e);
    return CORE_OK;
}

/* The records of "measurement_ids" (pull_separation) into hold->set. An array of the wrong
 * size is left to api, which reports it; a malformed or foreign id is reported here. */
static void
resolve_set(srv_store *db, const cJSON *req, int64_t unit_id, srv_meas_hold *hold, api_report *rep)
{
    const cJSON *ids = cJSON_GetObjectItemCaseSensitive(req, "measurement_ids"), *v;
    int n = cJSON_IsArray(ids) ? cJSON_GetArraySize(ids) : 0;
    if (n < 2 || n > 64)
        return;
    hold->set = core_calloc((size_t)n, sizeof *hold->set);
    if (!hold->set) {
        api_report_add(rep, CORE_E_NOMEM, "", "out of memory");
        return;
    }
    hold->n_set = (size_t)n;
    int i = 0;
    cJSON_ArrayForEach(v, ids)
    {
        char ptr[64];
        snprintf(ptr, sizeof ptr, "/measurement_ids/%d", i);
        if (!cJSON_IsNumber(v) || !(v->valuedouble >= 1) || v->valuedouble > 9e15 ||
            v->valuedouble != floor(v->valuedouble)) {
            api_report_add(rep, API_E_SCHEMA, ptr, "must be a measurement id (a positive integer)");
        } else {
            /* resolve() reads a member: wrap the id in a one-member object */
            cJSON *one = cJSON_CreateObject();
            if (!one || !cJSON_AddNumberToObject(one, "id", v->valuedouble))
                api_report_add(rep, CORE_E_NOMEM, "", "out of memory");
            else if (resolve(db, one, "id", unit_id, &hold->set[i], rep) != CORE_OK && rep->n &&
                     strcmp(rep->errors[rep->n - 1].where, "/id") == 0)
                snprintf(rep->errors[rep->n - 1].where, sizeof rep->errors[0].where, "%s", ptr);
            cJSON_Delete(one);
        }
        i++;
    }
}

core_code srv_job_create(srv_ctx *ctx,
                         srv_store *db,
                         int64_t unit_id,
                         int64_t job_id,
                         const char *unit_json,
                         size_t unit_len,
                         const char *request_json,
                         size_t request_len,
                         api_job **out,
                         srv_meas_hold *hold,
                         api_report *rep,
                         int *unit_failed)
{
    const int check = unit_id != 0; /* decided before unit_id is looked up for the worker */
    hold->meas = hold->ref = NULL;
    hold->set = NULL;
    hold->n_set = 0;
    *out = NULL;
    cJSON *req = cJSON_ParseWithLengthOpts(request_json, request_len, NULL, 0);
    const cJSON *type = cJSON_GetObjectItemCaseSensitive(req, "type");
    /* only spectrum jobs plan FFTW (api/job_meas.c); other jobs are made without the lock */
    int fft = cJSON_IsString(type) && strcmp(type->valuestring, "spectrum") == 0;
    if (cJSON_IsObject(req) && (cJSON_HasObjectItem(req, "measurement_id") ||
                                cJSON_HasObjectItem(req, "reference_measurement_id") ||
                                cJSON_HasObjectItem(req, "measurement_ids"))) {
        core_err e;
        core_err_clear(&e);
        if (unit_id == 0) {
            srv_job_row row;
            if (srv_store_job_get(db, job_id, &row, &e) != CORE_OK) {
                cJSON_Delete(req);
                api_report_init(rep);
                return api_report_add_err(rep, &e);
            }
            unit_id = row.unit_id;
            srv_job_row_fini(&row);
        }
        api_report_init(rep);
        resolve(db, req, "measurement_id", unit_id, &hold->meas, rep);
        resolve(db, req, "reference_measurement_id", unit_id, &hold->ref, rep);
        resolve_set(db, req, unit_id, hold, rep);
        if (rep->n) {
            cJSON_Delete(req);
            srv_job_destroy(ctx, NULL, hold);
            return rep->code;
        }
    }
    cJSON_Delete(req);
    /* The analyses handler (unit_id given) only validates — api_job_check_with_data computes
     * nothing and plans no FFT (STYLE T3); the worker (job_id given) makes the job it runs.
     * FFTW planning happens in the creation of a spectrum job: one thread at a time. */
    core_code rc;
    if (hold->set) {
        /* pull_separation over stored records (no FFTW plan) */
        rc = api_job_create_with_set(unit_json, unit_len, request_json, request_len,
                                     (const api_measurement *const *)hold->set, hold->n_set,
                                     hold->ref, check, out, rep, unit_failed);
    } else if (check) {
        rc = api_job_check_with_data(unit_json, unit_len, request_json, request_len, hold->meas,
                                     hold->ref, out, rep, unit_failed);
    } else {
        if (fft)
            pthread_mutex_lock(&ctx->fft_mu);
        rc = api_job_create_with_data(unit_json, unit_len, request_json, request_len, hold->meas,
                                      hold->ref, out, rep, unit_failed);
        if (fft)
            pthread_mutex_unlock(&ctx->fft_mu);
    }
    if (rc != CORE_OK)
        srv_job_destroy(ctx, NULL, hold);
    return rc;
}

void srv_job_destroy(srv_ctx *ctx, api_job *job, srv_meas_hold *hold)
{
    if (job && strcmp(api_job_type(job), "spectrum") == 0) {
        /* frees the FFTW plan (core/spectrum.h) */
        pthread_mutex_lock(&ctx->fft_mu);
        api_job_destroy(job);
        pthread_mutex_unlock(&ctx->fft_mu);
    } else {
        api_job_destroy(job);
    }
    if (hold) {
        api_measurement_destroy(hold->meas);
        api_measurement_destroy(hold->ref);
        hold->meas = hold->ref = NULL;
        for (size_t i = 0; i < hold->n_set; i++)
            api_measurement_destroy(hold->set[i]);
        core_free(hold->set);
        hold->set = NULL;
        hold->n_set = 0;
    }
}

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

static int64_t path_id(srv_req *req, srv_resp *resp, const char *s, const char *what)
{
    int64_t id = srv_parse_id(s);
    if (!id) {
        char detail[64];
        snprintf(detail, sizeof detail, "no such %s", what);
        srv_resp_problem(resp, req, 404, SRV_E_NOT_FOUND, detail, NULL);
    }
    return id;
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
    int64_t id = path_id(req, resp, params[0], "unit"), mid = 0;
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
    int64_t id = path_id(req, resp, params[0], "unit"), limit, offset, total;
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
    int64_t mid = path_id(req, resp, params[0], "measurement"), unit_id = 0;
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
    int64_t mid = path_id(req, resp, params[0], "measurement");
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
