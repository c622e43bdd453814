/* tests/api/test_problem.c — problem documents (RFC 9457, STYLE E6, docs/API.md "Errors"):
 * shape parsed back with cJSON, titles = HTTP reason phrases (RFC 9110 §15), the code map. */
#include <string.h>

#include <cjson/cJSON.h>

#include "api/job.h"
#include "api/json_check.h"
#include "api/problem.h"
#include "core/mem.h"
#include "tests/t.h"

static const char *str_member(const cJSON *o, const char *key)
{
    const cJSON *m = cJSON_GetObjectItemCaseSensitive(o, key);
    return cJSON_IsString(m) ? m->valuestring : NULL;
}

T_TEST(apiprob_shape)
{
    api_report rep;
    api_report_init(&rep);
    api_report_add(&rep, API_E_SCHEMA, "/bearings/0/z",
                   "must be within [0, 9]" API_DETAIL_SEP
                   "bearing 'upper guide' lies outside the shaft (z = 12 m, shaft length 9 m)");
    api_report_add(&rep, API_E_SCHEMA, "/bearings/1/k/0/0", "must be a number");
    char *text = api_problem_json(422, rep.code, NULL, "/api/v1/units", &rep);
    T_CHECK(text != NULL);
    cJSON *doc = text ? cJSON_Parse(text) : NULL;
    T_CHECK(doc != NULL);
    if (doc) {
        T_CHECK_STR(str_member(doc, "type"), "about:blank");
        T_CHECK_STR(str_member(doc, "title"), "Unprocessable Content");
        const cJSON *st = cJSON_GetObjectItemCaseSensitive(doc, "status");
        T_CHECK(cJSON_IsNumber(st) && st->valuedouble == 422);
        T_CHECK_STR(str_member(doc, "detail"), "bearing 'upper guide' lies outside the shaft "
                                               "(z = 12 m, shaft length 9 m) (and 1 more error)");
        T_CHECK_STR(str_member(doc, "instance"), "/api/v1/units");
        T_CHECK_STR(str_member(doc, "code"), "API_E_SCHEMA");
        const cJSON *errs = cJSON_GetObjectItemCaseSensitive(doc, "errors");
        T_CHECK(cJSON_IsArray(errs) && cJSON_GetArraySize(errs) == 2);
        const cJSON *e0 = cJSON_GetArrayItem(errs, 0), *e1 = cJSON_GetArrayItem(errs, 1);
        T_CHECK_STR(str_member(e0, "pointer"), "/bearings/0/z");
        T_CHECK_STR(str_member(e0, "message"), "must be within [0, 9]");
        T_CHECK_STR(str_member(e1, "pointer"), "/bearings/1/k/0/0");
        T_CHECK_STR(str_member(e1, "message"), "must be a number");
    }
    cJSON_Delete(doc);
    api_free(text);

    /* detail from the first error without a sentence: pointer and message */
    api_report_init(&rep);
    api_report_add(&rep, API_E_SCHEMA, "/rigid_bodies/0/mas", "unknown member 'mas'");
    text = api_problem_json(422, rep.code, NULL, NULL, &rep);
    doc = text ? cJSON_Parse(text) : NULL;
    T_CHECK(doc != NULL);
    T_CHECK_STR(str_member(doc, "detail"), "/rigid_bodies/0/mas: unknown member 'mas'");
    T_CHECK(cJSON_GetObjectItemCaseSensitive(doc, "instance") == NULL);
    cJSON_Delete(doc);
    api_free(text);

    /* no report: no errors[]; explicit detail */
    text = api_problem_json(404, SRV_E_NOT_FOUND, "no unit with id 17", NULL, NULL);
    doc = text ? cJSON_Parse(text) : NULL;
    T_CHECK(doc != NULL);
    T_CHECK_STR(str_member(doc, "title"), "Not Found");
    T_CHECK_STR(str_member(doc, "detail"), "no unit with id 17");
    T_CHECK_STR(str_member(doc, "code"), "SRV_E_NOT_FOUND");
    T_CHECK(cJSON_GetObjectItemCaseSensitive(doc, "errors") == NULL);
    cJSON_Delete(doc);
    api_free(text);
    api_free(NULL);
}

T_TEST(apiprob_dropped_and_sanitized)
{
    api_report rep;
    api_report_init(&rep);
    for (int i = 0; i < API_MAX_ERRORS + 7; i++)
        api_report_add(&rep, API_E_SCHEMA, "/x", "bad\nvalue %d", i);
    char *text = api_problem_json(422, rep.code, NULL, NULL, &rep);
    cJSON *doc = text ? cJSON_Parse(text) : NULL;
    T_CHECK(doc != NULL);
    const char *detail = str_member(doc, "detail");
    T_CHECK_STR(detail, "/x: bad value 0 (and 38 more errors, 7 of them not listed)");
    T_CHECK(detail && !strchr(detail, '\n'));
    T_CHECK_EQ(cJSON_GetArraySize(cJSON_GetObjectItemCaseSensitive(doc, "errors")), API_MAX_ERRORS);
    cJSON_Delete(doc);
    api_free(text);

    /* explicit detail with a newline; a message with broken UTF-8: output stays valid */
    api_report_init(&rep);
    api_report_add(&rep, API_E_SCHEMA, "/n\xff", "unknown member '\xc3'");
    text = api_problem_json(422, rep.code, "two\r\nlines", NULL, &rep);
    doc = text ? cJSON_Parse(text) : NULL;
    T_CHECK(doc != NULL);
    T_CHECK_STR(str_member(doc, "detail"), "two  lines");
    /* explicit detail: only the dropped errors are noted */
    cJSON_Delete(doc);
    api_free(text);
    api_report_init(&rep);
    for (int i = 0; i < API_MAX_ERRORS + 2; i++)
        api_report_add(&rep, API_E_SCHEMA, "/y", "bad");
    text = api_problem_json(422, rep.code, "the unit is invalid", NULL, &rep);
    doc = text ? cJSON_Parse(text) : NULL;
    T_CHECK_STR(str_member(doc, "detail"), "the unit is invalid (2 further errors not listed)");
    cJSON_Delete(doc);
    api_free(text);
    api_report_init(&rep);
    api_report_add(&rep, API_E_SCHEMA, "/n\xff", "unknown member '\xc3'");
    text = api_problem_json(422, rep.code, NULL, NULL, &rep);
    doc = text ? cJSON_Parse(text) : NULL;
    T_CHECK(doc != NULL);
    const cJSON *e0 = cJSON_GetArrayItem(cJSON_GetObjectItemCaseSensitive(doc, "errors"), 0);
    T_CHECK_STR(str_member(e0, "pointer"), "/n?");
    T_CHECK_STR(str_member(e0, "message"), "unknown member '?'");
    T_CHECK(text && api_utf8_valid(text));
    cJSON_Delete(doc);
    api_free(text);

    /* 500: the real text stays out of the document (E6) */
    api_report_init(&rep);
    api_report_add(&rep, SRV_E_DB, "", "sqlite: disk I/O error at /var/lib/x.db");
    text = api_problem_json(500, SRV_E_DB, NULL, "req-4711", &rep);
    T_CHECK(text && !strstr(text, "\"detail\":\"sqlite"));
    doc = text ? cJSON_Parse(text) : NULL;
    T_CHECK_STR(str_member(doc, "title"), "Internal Server Error");
    T_CHECK_STR(str_member(doc, "instance"), "req-4711");
    cJSON_Delete(doc);
    api_free(text);
}

T_TEST(apiprob_status_map)
{
    T_CHECK_EQ(api_http_status(API_E_SYNTAX), 400);
    T_CHECK_EQ(api_http_status(API_E_SCHEMA), 422);
    T_CHECK_EQ(api_http_status(CORE_E_INVALID), 422);
    T_CHECK_EQ(api_http_status(CORE_E_LIMIT), 422);
    T_CHECK_EQ(api_http_status(API_E_TOO_LARGE), 413);
    T_CHECK_EQ(api_http_status(API_E_MEDIA_TYPE), 415);
    T_CHECK_EQ(api_http_status(SRV_E_NOT_FOUND), 404);
    T_CHECK_EQ(api_http_status(SRV_E_METHOD), 405);
    T_CHECK_EQ(api_http_status(SRV_E_CONFLICT), 409);
    T_CHECK_EQ(api_http_status(SRV_E_QUEUE_FULL), 503);
    T_CHECK_EQ(api_http_status(CORE_E_NOMEM), 500);
    T_CHECK_EQ(api_http_status(SRV_E_DB), 500);
    T_CHECK_EQ(api_http_status(CORE_E_SINGULAR), 500);
    /* RFC 9110 §15 reason phrases */
    T_CHECK_STR(api_status_title(400), "Bad Request");
    T_CHECK_STR(api_status_title(404), "Not Found");
    T_CHECK_STR(api_status_title(405), "Method Not Allowed");
    T_CHECK_STR(api_status_title(409), "Conflict");
    T_CHECK_STR(api_status_title(413), "Content Too Large");
    T_CHECK_STR(api_status_title(415), "Unsupported Media Type");
    T_CHECK_STR(api_status_title(422), "Unprocessable Content");
    T_CHECK_STR(api_status_title(500), "Internal Server Error");
    T_CHECK_STR(api_status_title(503), "Service Unavailable");
}

T_TEST(apiprob_oom)
{
    /* the one core allocation is the copy of cJSON's text: NULL, nothing leaked */
    core_fault_arm(1);
    char *text = api_problem_json(409, SRV_E_CONFLICT, "job not finished", NULL, NULL);
    T_CHECK(core_fault_hit());
    core_fault_arm(0);
    T_CHECK(text == NULL);
    api_free(text);
}
