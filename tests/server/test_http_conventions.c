/* tests/server/test_http_conventions.c — the HTTP conventions other systems rely on (issue 11),
 * with the real binary: ETag from the unit revision, If-None-Match -> 304, a stale If-Match
 * -> 412 that writes nothing, --require-if-match -> 428; CORS for allowed and refused origins
 * and the preflight; Retry-After on 202; Accept: text/csv = ?format=csv and 406; unknown query
 * arguments -> 400 naming them; paging with total and Link rel="next"; security headers. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include <cjson/cJSON.h>

#include "tests/server/auth_client.h"
#include "tests/t.h"

static cJSON *doc_of(const tc_resp *r)
{
    return r->body ? cJSON_ParseWithLengthOpts(r->body, r->len, NULL, 0) : NULL;
}

static long num_of(const cJSON *o, const char *key)
{
    const cJSON *v = cJSON_GetObjectItemCaseSensitive(o, key);
    return cJSON_IsNumber(v) ? (long)v->valuedouble : -1;
}

static int started(tc_server *s, const char *const *extra)
{
    if (tc_server_init(s) == 0 && tc_server_start(s, extra) == 0)
        return 1;
    printf("cannot start %s\n", tc_bin());
    tc_server_dump_log(s);
    T_CHECK(0);
    tc_server_cleanup(s);
    return 0;
}

/* POST the test unit: its id. */
static long new_unit(unsigned port)
{
    tc_resp r;
    long id = 0;
    if (tc_json(port, "POST", "/api/v1/units", ta_unit_json, &r) == 0 && r.status == 201) {
        cJSON *o = doc_of(&r);
        id = num_of(o, "id");
        cJSON_Delete(o);
    }
    tc_resp_fini(&r);
    return id;
}

T_TEST(conv_etag_if_match)
{
    tc_server s;
    char path[64], etag[40], hdr[96];
    tc_resp r;
    long id;
    if (!started(&s, NULL))
        return;
    id = new_unit(s.port);
    T_CHECK(id > 0);
    snprintf(path, sizeof path, "/api/v1/units/%ld", id);
    T_CHECK_EQ(tc_get(s.port, path, &r), 0);
    T_CHECK(tc_header(&r, "ETag", etag, sizeof etag) && strcmp(etag, "\"1\"") == 0);
    tc_resp_fini(&r);
    /* If-None-Match with the current tag: 304 and no body; a weak form matches too */
    T_CHECK_EQ(ta_request(s.port, "GET", path, NULL, "If-None-Match: \"1\"\r\n", NULL, &r), 0);
    T_CHECK_EQ(r.status, 304);
    T_CHECK_EQ(r.len, 0);
    T_CHECK(tc_header(&r, "ETag", hdr, sizeof hdr) && strcmp(hdr, "\"1\"") == 0);
    tc_resp_fini(&r);
    T_CHECK_EQ(ta_request(s.port, "GET", path, NULL, "If-None-Match: \"7\", W/\"1\"\r\n", NULL, &r),
               0);
    T_CHECK_EQ(r.status, 304);
    tc_resp_fini(&r);
    T_CHECK_EQ(ta_request(s.port, "GET", path, NULL, "If-None-Match: \"2\"\r\n", NULL, &r), 0);
    T_CHECK_EQ(r.status, 200);
    tc_resp_fini(&r);
    /* PUT on the tag read: revision 2 and its tag */
    T_CHECK_EQ(ta_request(s.port, "PUT", path, NULL, "If-Match: \"1\"\r\n", ta_unit_json, &r), 0);
    T_CHECK_EQ(r.status, 200);
    T_CHECK(tc_header(&r, "ETag", hdr, sizeof hdr) && strcmp(hdr, "\"2\"") == 0);
    tc_resp_fini(&r);
    /* a second system still holding "1": 412, a problem document, nothing written */
    T_CHECK_EQ(ta_request(s.port, "PUT", path, NULL, "If-Match: \"1\"\r\n", ta_unit_json, &r), 0);
    T_CHECK(ta_is_problem(&r, 412));
    T_CHECK(tc_header(&r, "ETag", hdr, sizeof hdr) && strcmp(hdr, "\"2\"") == 0);
    tc_resp_fini(&r);
    T_CHECK_EQ(tc_get(s.port, path, &r), 0);
    {
        cJSON *o = doc_of(&r);
        T_CHECK_EQ(num_of(o, "revision"), 2);
        T_CHECK_EQ(num_of(o, "latest_revision"), 2);
        cJSON_Delete(o);
    }
    tc_resp_fini(&r);
    T_CHECK_EQ(ta_request(s.port, "PUT", path, NULL, "If-Match: *\r\n", ta_unit_json, &r), 0);
    T_CHECK_EQ(r.status, 200);
    tc_resp_fini(&r);
    /* without If-Match and without --require-if-match: accepted as before */
    T_CHECK_EQ(tc_json(s.port, "PUT", path, ta_unit_json, &r), 0);
    T_CHECK_EQ(r.status, 200);
    T_CHECK(tc_header(&r, "ETag", hdr, sizeof hdr) && strcmp(hdr, "\"4\"") == 0);
    tc_resp_fini(&r);
    T_CHECK_EQ(tc_server_stop(&s), 0);
    tc_server_cleanup(&s);

    const char *strict[] = {"--require-if-match", NULL};
    if (!started(&s, strict))
        return;
    id = new_unit(s.port);
    snprintf(path, sizeof path, "/api/v1/units/%ld", id);
    T_CHECK_EQ(tc_json(s.port, "PUT", path, ta_unit_json, &r), 0);
    T_CHECK(ta_is_problem(&r, 428));
    tc_resp_fini(&r);
    T_CHECK_EQ(ta_request(s.port, "PUT", path, NULL, "If-Match: \"1\"\r\n", ta_unit_json, &r), 0);
    T_CHECK_EQ(r.status, 200);
    tc_resp_fini(&r);
    T_CHECK_EQ(tc_server_stop(&s), 0);
    tc_server_cleanup(&s);
}

T_TEST(conv_cors_allowed_and_refused)
{
    tc_server s;
    const char *extra[] = {"--cors-origin", "https://plant.example", "--cors-origin",
                           "http://scada.local:8000", NULL};
    char hdr[256];
    tc_resp r;
    if (!started(&s, extra))
        return;
    /* the preflight of a PUT with a token and If-Match from an allowed origin */
    T_CHECK_EQ(ta_request(s.port, "OPTIONS", "/api/v1/units/1", NULL,
                          "Origin: https://plant.example\r\nAccess-Control-Request-Method: PUT\r\n"
                          "Access-Control-Request-Headers: authorization, if-match, "
                          "content-type\r\n",
                          NULL, &r),
               0);
    T_CHECK_EQ(r.status, 204);
    T_CHECK(tc_header(&r, "Access-Control-Allow-Origin", hdr, sizeof hdr) &&
            strcmp(hdr, "https://plant.example") == 0);
    T_CHECK(tc_header(&r, "Access-Control-Allow-Methods", hdr, sizeof hdr) && strstr(hdr, "PUT") &&
            strstr(hdr, "DELETE"));
    T_CHECK(tc_header(&r, "Access-Control-Allow-Headers", hdr, sizeof hdr) &&
            strstr(hdr, "Authorization") && strstr(hdr, "Content-Type") && strstr(hdr, "If-Match"));
    T_CHECK(tc_header(&r, "Vary", hdr, sizeof hdr) && strstr(hdr, "Origin"));
    tc_resp_fini(&r);
    /* a real request from the second allowed origin: echoed, never "*" */
    T_CHECK_EQ(ta_request(s.port, "GET", "/api/v1/units", NULL,
                          "Origin: http://scada.local:8000\r\n", NULL, &r),
               0);
    T_CHECK_EQ(r.status, 200);
    T_CHECK(tc_header(&r, "Access-Control-Allow-Origin", hdr, sizeof hdr) &&
            strcmp(hdr, "http://scada.local:8000") == 0);
    T_CHECK(tc_header(&r, "Access-Control-Expose-Headers", hdr, sizeof hdr) &&
            strstr(hdr, "ETag") && strstr(hdr, "Link"));
    tc_resp_fini(&r);
    /* other origins (a look-alike too) get no CORS headers at all */
    const char *refused[] = {"Origin: https://evil.example\r\n",
                             "Origin: https://plant.example.evil\r\n", "Origin: null\r\n"};
    for (size_t i = 0; i < 3; i++) {
        T_CHECK_EQ(ta_request(s.port, "OPTIONS", "/api/v1/units", NULL, refused[i], NULL, &r), 0);
        T_CHECK_EQ(r.status, 204);
        T_CHECK(!tc_header(&r, "Access-Control-Allow-Origin", hdr, sizeof hdr));
        T_CHECK(!tc_header(&r, "Access-Control-Allow-Methods", hdr, sizeof hdr));
        tc_resp_fini(&r);
        T_CHECK_EQ(ta_request(s.port, "GET", "/api/v1/units", NULL, refused[i], NULL, &r), 0);
        T_CHECK(!tc_header(&r, "Access-Control-Allow-Origin", hdr, sizeof hdr));
        tc_resp_fini(&r);
    }
    /* a preflight of a path without routes stays 404 */
    T_CHECK_EQ(ta_status(s.port, "OPTIONS", "/api/v1/nothing", NULL, NULL), 404);
    /* with access control on: preflights carry no token and still pass; the 401 of the real
     * request carries the CORS headers, so the page can read why */
    {
        char tok[128];
        T_CHECK_EQ(ta_token_create(s.db, "viewer", "cors", NULL, tok, sizeof tok), 0);
        T_CHECK_EQ(ta_request(s.port, "OPTIONS", "/api/v1/units", NULL,
                              "Origin: https://plant.example\r\n", NULL, &r),
                   0);
        T_CHECK_EQ(r.status, 204);
        T_CHECK(tc_header(&r, "Access-Control-Allow-Origin", hdr, sizeof hdr));
        tc_resp_fini(&r);
        T_CHECK_EQ(ta_request(s.port, "GET", "/api/v1/units", NULL,
                              "Origin: https://plant.example\r\n", NULL, &r),
                   0);
        T_CHECK(ta_is_problem(&r, 401));
        T_CHECK(tc_header(&r, "Access-Control-Allow-Origin", hdr, sizeof hdr) &&
                strcmp(hdr, "https://plant.example") == 0);
        tc_resp_fini(&r);
        T_CHECK_EQ(ta_request(s.port, "GET", "/api/v1/units", tok,
                              "Origin: https://plant.example\r\n", NULL, &r),
                   0);
        T_CHECK_EQ(r.status, 200);
        tc_resp_fini(&r);
    }
    T_CHECK_EQ(tc_server_stop(&s), 0);
    tc_server_cleanup(&s);
    /* "*" is refused at start: with credentials it would be unsafe */
    const char *star[] = {"--cors-origin", "*", NULL};
    T_CHECK(tc_server_init(&s) == 0);
    T_CHECK(tc_server_start(&s, star) != 0);
    tc_server_cleanup(&s);
}

/* Wait for job jid to succeed (30 s). */
static int job_done(unsigned port, long jid)
{
    char path[64];
    for (int i = 0; i < 300; i++) {
        tc_resp r;
        int ok = 0;
        snprintf(path, sizeof path, "/api/v1/jobs/%ld", jid);
        if (tc_get(port, path, &r) == 0 && r.body)
            ok = strstr(r.body, "\"status\":\"succeeded\"") != NULL;
        tc_resp_fini(&r);
        if (ok)
            return 1;
        struct timespec ts = {0, 100000000L};
        nanosleep(&ts, NULL);
    }
    return 0;
}

/* A job status string of jid ("" when unreadable) into buf. */
static const char *status_of(unsigned port, long jid, char *buf, size_t size)
{
    char path[64];
    tc_resp r;
    cJSON *o;
    const cJSON *st;
    snprintf(path, sizeof path, "/api/v1/jobs/%ld", jid);
    buf[0] = '\0';
    if (tc_get(port, path, &r) == 0 && (o = doc_of(&r)) != NULL) {
        st = cJSON_GetObjectItemCaseSensitive(o, "status");
        snprintf(buf, size, "%s", cJSON_IsString(st) ? st->valuestring : "");
        cJSON_Delete(o);
    }
    tc_resp_fini(&r);
    return buf;
}

/* The polling hint is 1 + (jobs waiting) / workers (server/conventions.c): with one worker
 * busy on a long Campbell diagram, the k-th job queued behind it is told 1 + k seconds. */
T_TEST(conv_retry_after_from_queue)
{
    static const char big_unit[] =
        "{\"name\":\"long shaft\",\"materials\":{\"s\":{\"E\":2.06e11,\"nu\":0.29,\"rho\":7850}},"
        "\"shaft\":{\"sections\":[{\"length\":6.0,\"outer_diameter\":0.4,\"material\":\"s\","
        "\"elements\":90}]},\"bearings\":[{\"name\":\"upper\",\"z\":0,\"k\":[[1e9,0],[0,1e9]],"
        "\"c\":[[0,0],[0,0]]},{\"name\":\"lower\",\"z\":6,\"k\":[[1e9,0],[0,1e9]],\"c\":"
        "[[0,0],[0,0]]}]}";
    static const char long_req[] =
        "{\"type\":\"campbell\",\"speed_rpm\":{\"from\":0,\"to\":3000,\"steps\":1001},"
        "\"modes\":4}";
    const char *extra[] = {"--workers", "1", NULL};
    char path[96], hdr[32], st[32];
    long unit, jobs[4] = {0};
    tc_server s;
    tc_resp r;
    if (!started(&s, extra))
        return;
    T_CHECK_EQ(tc_json(s.port, "POST", "/api/v1/units", big_unit, &r), 0);
    {
        cJSON *o = doc_of(&r);
        unit = num_of(o, "id");
        cJSON_Delete(o);
    }
    tc_resp_fini(&r);
    snprintf(path, sizeof path, "/api/v1/units/%ld/analyses", unit);
    for (int k = 0; k < 4; k++) {
        T_CHECK_EQ(tc_json(s.port, "POST", path, k == 0 ? long_req : ta_modal_json, &r), 0);
        T_CHECK_EQ(r.status, 202);
        cJSON *o = doc_of(&r);
        jobs[k] = num_of(o, "id");
        cJSON_Delete(o);
        if (k > 0) /* queued behind the running one: k waiting, one worker */
            T_CHECK_EQ(tc_header(&r, "Retry-After", hdr, sizeof hdr) ? atol(hdr) : 0, 1 + k);
        tc_resp_fini(&r);
        for (int i = 0;
             k == 0 && i < 600 && strcmp(status_of(s.port, jobs[0], st, sizeof st), "running") != 0;
             i++) {
            struct timespec ts = {0, 50000000L};
            nanosleep(&ts, NULL);
        }
        if (k == 0)
            T_CHECK_STR(st, "running");
    }
    T_CHECK_STR(status_of(s.port, jobs[0], st, sizeof st), "running"); /* still: the hints held */
    for (int k = 3; k >= 0; k--) {
        snprintf(path, sizeof path, "/api/v1/jobs/%ld", jobs[k]);
        T_CHECK_EQ(tc_request(s.port, "DELETE", path, NULL, NULL, 0, &r), 0);
        tc_resp_fini(&r);
    }
    T_CHECK_EQ(tc_server_stop(&s), 0);
    tc_server_cleanup(&s);
}

T_TEST(conv_negotiation_paging_headers)
{
    tc_server s;
    const char *extra[] = {"--workers", "1", NULL};
    char path[96], hdr[512], *csv_query = NULL;
    tc_resp r;
    long id, jid = 0;
    if (!started(&s, extra))
        return;
    id = new_unit(s.port);
    T_CHECK(new_unit(s.port) > 0 && new_unit(s.port) > 0);
    /* 202 carries the polling hint (1 + queued jobs per worker, at most 30 s) */
    snprintf(path, sizeof path, "/api/v1/units/%ld/analyses", id);
    T_CHECK_EQ(tc_json(s.port, "POST", path, ta_modal_json, &r), 0);
    T_CHECK_EQ(r.status, 202);
    {
        long ra = tc_header(&r, "Retry-After", hdr, sizeof hdr) ? atol(hdr) : 0;
        cJSON *o = doc_of(&r);
        T_CHECK(ra >= 1 && ra <= 30);
        jid = num_of(o, "id");
        cJSON_Delete(o);
    }
    tc_resp_fini(&r);
    T_CHECK(job_done(s.port, jid));
    /* Accept: text/csv gives what ?format=csv gives */
    snprintf(path, sizeof path, "/api/v1/jobs/%ld/result?format=csv", jid);
    T_CHECK_EQ(tc_get(s.port, path, &r), 0);
    T_CHECK_EQ(r.status, 200);
    csv_query = r.body ? strdup(r.body) : NULL;
    tc_resp_fini(&r);
    snprintf(path, sizeof path, "/api/v1/jobs/%ld/result", jid);
    T_CHECK_EQ(ta_request(s.port, "GET", path, NULL, "Accept: text/csv\r\n", NULL, &r), 0);
    T_CHECK_EQ(r.status, 200);
    T_CHECK(tc_header(&r, "Content-Type", hdr, sizeof hdr) && strncmp(hdr, "text/csv", 8) == 0);
    T_CHECK(csv_query && r.body && strcmp(csv_query, r.body) == 0);
    tc_resp_fini(&r);
    free(csv_query);
    /* JSON preferred by q: JSON; a browser's any-type range too */
    T_CHECK_EQ(ta_request(s.port, "GET", path, NULL, "Accept: text/csv;q=0.5, application/json\r\n",
                          NULL, &r),
               0);
    T_CHECK(tc_header(&r, "Content-Type", hdr, sizeof hdr) && strcmp(hdr, "application/json") == 0);
    tc_resp_fini(&r);
    T_CHECK_EQ(ta_request(s.port, "GET", path, NULL,
                          "Accept: text/html,application/xhtml+xml,*/*;q=0.8\r\n", NULL, &r),
               0);
    T_CHECK_EQ(r.status, 200);
    tc_resp_fini(&r);
    /* nothing we have: 406 as a problem document */
    T_CHECK_EQ(ta_request(s.port, "GET", path, NULL, "Accept: application/xml\r\n", NULL, &r), 0);
    T_CHECK(ta_is_problem(&r, 406));
    tc_resp_fini(&r);
    T_CHECK_EQ(ta_request(s.port, "GET", "/api/v1/units", NULL, "Accept: text/csv\r\n", NULL, &r),
               0);
    T_CHECK(ta_is_problem(&r, 406));
    tc_resp_fini(&r);
    /* unknown query arguments: 400 naming each */
    T_CHECK_EQ(tc_get(s.port, "/api/v1/units?limit=2&colour=red&sort=id", &r), 0);
    T_CHECK(ta_is_problem(&r, 400));
    T_CHECK(r.body && strstr(r.body, "colour") && strstr(r.body, "sort") &&
            !strstr(r.body, "limit,"));
    tc_resp_fini(&r);
    snprintf(path, sizeof path, "/api/v1/jobs/%ld?verbose=1", jid);
    T_CHECK_EQ(tc_get(s.port, path, &r), 0);
    T_CHECK(ta_is_problem(&r, 400) && strstr(r.body, "verbose"));
    tc_resp_fini(&r);
    /* paging: 3 units by 2 */
    T_CHECK_EQ(tc_get(s.port, "/api/v1/units?limit=2", &r), 0);
    {
        cJSON *o = doc_of(&r);
        T_CHECK_EQ(num_of(o, "total"), 3);
        T_CHECK_EQ(cJSON_GetArraySize(cJSON_GetObjectItemCaseSensitive(o, "units")), 2);
        cJSON_Delete(o);
    }
    T_CHECK(tc_header(&r, "Link", hdr, sizeof hdr) &&
            strcmp(hdr, "</api/v1/units?limit=2&offset=2>; rel=\"next\"") == 0);
    tc_resp_fini(&r);
    T_CHECK_EQ(tc_get(s.port, "/api/v1/units?limit=2&offset=2", &r), 0);
    {
        cJSON *o = doc_of(&r);
        T_CHECK_EQ(cJSON_GetArraySize(cJSON_GetObjectItemCaseSensitive(o, "units")), 1);
        cJSON_Delete(o);
    }
    T_CHECK(!tc_header(&r, "Link", hdr, sizeof hdr));
    tc_resp_fini(&r);
    /* jobs: the same envelope, other arguments kept in the link */
    snprintf(path, sizeof path, "/api/v1/units/%ld/analyses", id);
    T_CHECK_EQ(tc_json(s.port, "POST", path, ta_modal_json, &r), 0);
    tc_resp_fini(&r);
    snprintf(path, sizeof path, "/api/v1/jobs?unit=%ld&limit=1", id);
    T_CHECK_EQ(tc_get(s.port, path, &r), 0);
    {
        cJSON *o = doc_of(&r);
        char want[160];
        T_CHECK_EQ(num_of(o, "total"), 2);
        T_CHECK_EQ(num_of(o, "limit"), 1);
        snprintf(want, sizeof want, "</api/v1/jobs?unit=%ld&limit=1&offset=1>; rel=\"next\"", id);
        T_CHECK(tc_header(&r, "Link", hdr, sizeof hdr) && strcmp(hdr, want) == 0);
        cJSON_Delete(o);
    }
    tc_resp_fini(&r);
    snprintf(path, sizeof path, "/api/v1/units/%ld/measurements", id);
    T_CHECK_EQ(tc_get(s.port, path, &r), 0);
    {
        cJSON *o = doc_of(&r);
        T_CHECK_EQ(num_of(o, "total"), 0);
        T_CHECK_EQ(num_of(o, "limit"), 100);
        cJSON_Delete(o);
    }
    tc_resp_fini(&r);
    T_CHECK_EQ(tc_get(s.port, "/api/v1/units?limit=0", &r), 0);
    T_CHECK(ta_is_problem(&r, 400) && strstr(r.body, "limit"));
    tc_resp_fini(&r);
    /* security headers: every reply; the dashboard's CSP forbids framing */
    T_CHECK_EQ(tc_get(s.port, "/api/v1/units", &r), 0);
    T_CHECK(tc_header(&r, "X-Content-Type-Options", hdr, sizeof hdr) &&
            strcmp(hdr, "nosniff") == 0);
    T_CHECK(tc_header(&r, "Referrer-Policy", hdr, sizeof hdr) && strcmp(hdr, "no-referrer") == 0);
    T_CHECK(tc_header(&r, "Content-Security-Policy", hdr, sizeof hdr) &&
            strstr(hdr, "default-src 'none'") && strstr(hdr, "frame-ancestors 'none'"));
    T_CHECK(!tc_header(&r, "Strict-Transport-Security", hdr, sizeof hdr)); /* plain HTTP */
    tc_resp_fini(&r);
    T_CHECK_EQ(tc_get(s.port, "/", &r), 0);
    T_CHECK(tc_header(&r, "Content-Security-Policy", hdr, sizeof hdr) &&
            strstr(hdr, "default-src 'self'") && strstr(hdr, "frame-ancestors 'none'") &&
            strstr(hdr, "object-src 'none'") && !strstr(hdr, "unsafe"));
    T_CHECK(tc_header(&r, "Referrer-Policy", hdr, sizeof hdr) && strcmp(hdr, "no-referrer") == 0);
    T_CHECK(tc_header(&r, "X-Frame-Options", hdr, sizeof hdr) && strcmp(hdr, "DENY") == 0);
    tc_resp_fini(&r);
    T_CHECK_EQ(tc_server_stop(&s), 0);
    tc_server_cleanup(&s);
}
