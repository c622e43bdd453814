/* tests/server/test_http.c — integration tests of the real binary over loopback HTTP
 * (STYLE X5): every route and error case of docs/API.md, unit revisions, the job lifecycle with a
 * closed-form check, cancel, restart recovery after SIGKILL, a full queue under 200
 * concurrent submissions, chunked = one-chunk results, and the pool's bit-identical results
 * (the "tsan" test, also run by `make tsan`). The binary is HYDROROTOR_BIN. */
#include <math.h>
#include <pthread.h>
#include <sqlite3.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

#include <cjson/cJSON.h>

#include "server/srv.h"
#include "tests/server/http_client.h"
#include "tests/t.h"

/* Jeffcott rotor (docs/benchmarks.md §3.1): massless E-B shaft L = 0.6 m, d = 0.02 m, disk
 * m = 5 kg at midspan, E = 211 GPa; here on two equal end springs k_b = 2.385e9 N/m, so
 * k_eff = [1/k + 1/(2 k_b)]^-1 with k = 48 E I / L^3 (docs/benchmarks.md §3.1, flexible supports).
 */
static const char jeffcott[] =
    "{\"name\":\"Jeffcott 2.385\",\"materials\":{\"steel\":{\"E\":2.11e11,\"G\":8.12e10,"
    "\"rho\":0}},\"shaft\":{\"theory\":\"euler-bernoulli\",\"sections\":[{\"length\":0.3,"
    "\"outer_diameter\":0.02,\"material\":\"steel\",\"elements\":1},{\"length\":0.3,"
    "\"outer_diameter\":0.02,\"material\":\"steel\",\"elements\":1}]},\"rigid_bodies\":[{"
    "\"name\":\"disk\",\"z\":0.3,\"mass\":5,\"Jp\":0.02,\"Jt\":0.01}],\"bearings\":[{\"name\":"
    "\"top\",\"z\":0,\"k\":[[2.385e9,0],[0,2.385e9]],\"c\":[[0,0],[0,0]]},{\"name\":\"bottom\","
    "\"z\":0.6,\"k\":[[2.385e9,0],[0,2.385e9]],\"c\":[[0,0],[0,0]]}]}";

/* A flexible steel rotor with two bodies and cross-coupled, damped bearings: a Campbell
 * diagram with crossing, damped lines (any values; compared only against itself). */
static const char rich[] =
    "{\"name\":\"Test rotor 3 sections\",\"rated_speed_rpm\":600,\"materials\":{\"steel\":{"
    "\"E\":2.11e11,\"G\":8.12e10,\"rho\":7810}},\"shaft\":{\"theory\":\"timoshenko\","
    "\"sections\":[{\"length\":0.75,\"outer_diameter\":0.12,\"material\":\"steel\","
    "\"elements\":3},{\"length\":1.1,\"outer_diameter\":0.16,\"inner_diameter\":0.03,"
    "\"material\":\"steel\",\"elements\":4},{\"length\":0.65,\"outer_diameter\":0.12,"
    "\"material\":\"steel\",\"elements\":3}]},\"rigid_bodies\":[{\"name\":\"runner\",\"z\":1.3,"
    "\"mass\":385.5,\"Jp\":27.3,\"Jt\":14.1},{\"name\":\"exciter\",\"z\":2.5,\"mass\":61.2,"
    "\"Jp\":2.9,\"Jt\":1.7}],\"bearings\":[{\"name\":\"upper\",\"z\":0.0,\"k\":[[2.385e7,3.1e5],"
    "[-3.1e5,2.1e7]],\"c\":[[4.2e3,0],[0,3.9e3]]},{\"name\":\"lower\",\"z\":1.85,\"k\":[[3.7e7,"
    "0],[0,3.3e7]],\"c\":[[6.1e3,0],[0,5.7e3]]}]}";

static const char campbell_short[] =
    "{\"type\":\"campbell\",\"speed_rpm\":{\"from\":0,\"to\":3000,\"steps\":31},\"modes\":4,"
    "\"orders\":[1,2]}";
static const char campbell_mid[] =
    "{\"type\":\"campbell\",\"speed_rpm\":{\"from\":0,\"to\":3000,\"steps\":241},\"modes\":4}";
static const char campbell_long[] =
    "{\"type\":\"campbell\",\"speed_rpm\":{\"from\":0,\"to\":3000,\"steps\":1001},\"modes\":4}";
#define T_PI 3.14159265358979323846

static const char modal_req[] = "{\"type\":\"modal\",\"speed_rpm\":150,\"modes\":4}";

static void sleep_ms(long ms)
{
    struct timespec ts = {ms / 1000, (ms % 1000) * 1000000L};
    nanosleep(&ts, NULL);
}

static cJSON *body_json(const tc_resp *r)
{
    return r->body ? cJSON_ParseWithLengthOpts(r->body, r->len, NULL, 0) : NULL;
}

static double num(const cJSON *o, const char *key)
{
    const cJSON *v = cJSON_GetObjectItemCaseSensitive(o, key);
    return cJSON_IsNumber(v) ? v->valuedouble : NAN;
}

static const char *str(const cJSON *o, const char *key)
{
    const cJSON *v = cJSON_GetObjectItemCaseSensitive(o, key);
    return cJSON_IsString(v) ? v->valuestring : NULL;
}

static int start(tc_server *s, const char *const *extra)
{
    if (tc_server_init(s) != 0 || tc_server_start(s, extra) != 0) {
        printf("cannot start %s\n", tc_bin());
        tc_server_dump_log(s);
        return -1;
    }
    return 0;
}

static void finish(tc_server *s, int expect_clean)
{
    int rc = tc_server_stop(s);
    if (expect_clean) {
        T_CHECK_EQ(rc, 0);
        if (rc != 0)
            tc_server_dump_log(s);
    }
    tc_server_cleanup(s);
}

/* POST a unit; returns its id (0 on failure). */
static long post_unit(unsigned port, const char *json)
{
    tc_resp r;
    long id = 0;
    if (tc_json(port, "POST", "/api/v1/units", json, &r) == 0 && r.status == 201) {
        cJSON *o = body_json(&r);
        id = (long)num(o, "id");
        cJSON_Delete(o);
    }
    tc_resp_fini(&r);
    return id;
}

/* POST an analysis; returns the job id, 0 on refusal (*status gets the HTTP status). */
static long post_job(unsigned port, long unit, const char *req, int *status)
{
    char path[96];
    tc_resp r;
    long jid = 0;
    snprintf(path, sizeof path, "/api/v1/units/%ld/analyses", unit);
    if (tc_json(port, "POST", path, req, &r) == 0 && r.status == 202) {
        cJSON *o = body_json(&r);
        jid = (long)num(o, "id");
        cJSON_Delete(o);
    }
    if (status)
        *status = r.status;
    tc_resp_fini(&r);
    return jid;
}

/* Job status string into buf ("" when unreadable). */
static const char *job_status(unsigned port, long jid, char *buf, size_t size, double *progress)
{
    char path[64];
    tc_resp r;
    buf[0] = '\0';
    snprintf(path, sizeof path, "/api/v1/jobs/%ld", jid);
    if (tc_get(port, path, &r) == 0 && r.status == 200) {
        cJSON *o = body_json(&r);
        snprintf(buf, size, "%s", str(o, "status") ? str(o, "status") : "");
        if (progress)
            *progress = num(o, "progress");
        cJSON_Delete(o);
    }
    tc_resp_fini(&r);
    return buf;
}

/* Poll until the job is in a final state or timeout_s passes; returns the final status. */
static const char *wait_job(unsigned port, long jid, double timeout_s, char *buf, size_t size)
{
    for (double t = 0; t < timeout_s; t += 0.05) {
        job_status(port, jid, buf, size, NULL);
        if (strcmp(buf, "succeeded") == 0 || strcmp(buf, "failed") == 0 ||
            strcmp(buf, "cancelled") == 0)
            return buf;
        sleep_ms(50);
    }
    return buf;
}

static char *get_result(unsigned port, long jid)
{
    char path[64];
    tc_resp r;
    char *body = NULL;
    snprintf(path, sizeof path, "/api/v1/jobs/%ld/result", jid);
    if (tc_get(port, path, &r) == 0 && r.status == 200) {
        body = r.body;
        r.body = NULL;
    }
    tc_resp_fini(&r);
    return body;
}

/* 1 when a and b are the same document with numbers equal to rtol relative. */
static int json_close(const cJSON *a, const cJSON *b, double rtol)
{
    if (!a || !b)
        return a == b;
    if (cJSON_IsNumber(a) && cJSON_IsNumber(b)) {
        double x = a->valuedouble, y = b->valuedouble;
        return x == y || fabs(x - y) <= rtol * fmax(fabs(x), fabs(y));
    }
    if ((a->type & 0xff) != (b->type & 0xff))
        return 0;
    if (cJSON_IsString(a))
        return strcmp(a->valuestring, b->valuestring) == 0;
    if (cJSON_IsArray(a) || cJSON_IsObject(a)) {
        const cJSON *x = a->child, *y = b->child;
        for (; x && y; x = x->next, y = y->next) {
            if (cJSON_IsObject(a) && strcmp(x->string, y->string) != 0)
                return 0;
            if (!json_close(x, y, rtol))
                return 0;
        }
        return x == NULL && y == NULL;
    }
    return 1;
}

/* Does the problem document list an error at pointer p? */
static int has_pointer(const cJSON *problem, const char *p)
{
    const cJSON *e;
    cJSON_ArrayForEach(e, cJSON_GetObjectItemCaseSensitive(problem, "errors"))
    {
        const char *q = str(e, "pointer");
        if (q && strcmp(q, p) == 0)
            return 1;
    }
    return 0;
}

static void check_problem(const tc_resp *r, int status)
{
    char ct[96];
    cJSON *o = body_json(r);
    T_CHECK_EQ(r->status, status);
    T_CHECK(tc_header(r, "Content-Type", ct, sizeof ct) &&
            strcmp(ct, "application/problem+json") == 0);
    T_CHECK_EQ((long)num(o, "status"), status);
    T_CHECK(str(o, "title") != NULL);
    cJSON_Delete(o);
}

static long units_total(unsigned port)
{
    tc_resp r;
    long n = -1;
    if (tc_get(port, "/api/v1/units?limit=1000", &r) == 0 && r.status == 200) {
        cJSON *o = body_json(&r);
        n = (long)num(o, "total");
        cJSON_Delete(o);
    }
    tc_resp_fini(&r);
    return n;
}

static long jobs_count(unsigned port, long unit, const char *status)
{
    char path[128];
    tc_resp r;
    long n = -1;
    snprintf(path, sizeof path, "/api/v1/jobs?unit=%ld&limit=1000%s%s", unit,
             status ? "&status=" : "", status ? status : "");
    if (tc_get(port, path, &r) == 0 && r.status == 200) {
        cJSON *o = body_json(&r);
        n = cJSON_GetArraySize(cJSON_GetObjectItemCaseSensitive(o, "jobs"));
        cJSON_Delete(o);
    }
    tc_resp_fini(&r);
    return n;
}

/* Poll /metrics until it contains needle (counters are bumped when a request or job has
 * completed, which may be just after the client saw the outcome). */
static int metrics_has(unsigned port, const char *needle)
{
    for (int i = 0; i < 100; i++) {
        tc_resp r;
        int found = tc_get(port, "/metrics", &r) == 0 && r.status == 200 && r.body &&
                    strstr(r.body, needle) != NULL;
        tc_resp_fini(&r);
        if (found)
            return 1;
        sleep_ms(20);
    }
    return 0;
}

/* ---- units ---------------------------------------------------------------------------- */

T_TEST(srv_http_units_revisions)
{
    tc_server s;
    tc_resp r;
    char hdr[128], path[96];
    cJSON *o;
    const char *extra[] = {"--workers", "1", NULL};
    if (start(&s, extra) != 0) {
        T_CHECK(0);
        tc_server_cleanup(&s);
        return;
    }
    T_CHECK_EQ(tc_json(s.port, "POST", "/api/v1/units", jeffcott, &r), 0);
    T_CHECK_EQ(r.status, 201);
    o = body_json(&r);
    long id = (long)num(o, "id");
    T_CHECK(id > 0);
    T_CHECK_EQ((long)num(o, "revision"), 1);
    T_CHECK_STR(str(o, "name"), "Jeffcott 2.385");
    T_CHECK(str(o, "created_at") && strlen(str(o, "created_at")) >= 20 &&
            str(o, "created_at")[strlen(str(o, "created_at")) - 1] == 'Z');
    snprintf(path, sizeof path, "/api/v1/units/%ld", id);
    T_CHECK(tc_header(&r, "Location", hdr, sizeof hdr) && strcmp(hdr, path) == 0);
    T_CHECK(tc_header(&r, "X-Request-Id", hdr, sizeof hdr) != NULL);
    cJSON_Delete(o);
    tc_resp_fini(&r);

    /* PUT: a new revision with another name; id/revision echoed back are ignored */
    {
        cJSON *u = cJSON_Parse(jeffcott);
        cJSON_ReplaceItemInObjectCaseSensitive(u, "name", cJSON_CreateString("Jeffcott rev 2"));
        cJSON_AddNumberToObject(u, "revision", 77);
        char *text = cJSON_PrintUnformatted(u);
        T_CHECK_EQ(tc_json(s.port, "PUT", path, text, &r), 0);
        T_CHECK_EQ(r.status, 200);
        o = body_json(&r);
        T_CHECK_EQ((long)num(o, "revision"), 2);
        T_CHECK_STR(str(o, "name"), "Jeffcott rev 2");
        cJSON_Delete(o);
        tc_resp_fini(&r);
        cJSON_free(text);
        cJSON_Delete(u);
    }
    T_CHECK_EQ(tc_get(s.port, path, &r), 0);
    o = body_json(&r);
    T_CHECK_EQ(r.status, 200);
    T_CHECK_EQ((long)num(o, "revision"), 2);
    cJSON_Delete(o);
    tc_resp_fini(&r);
    snprintf(path, sizeof path, "/api/v1/units/%ld?revision=1", id);
    T_CHECK_EQ(tc_get(s.port, path, &r), 0);
    o = body_json(&r);
    T_CHECK_EQ(r.status, 200);
    T_CHECK_STR(str(o, "name"), "Jeffcott 2.385");
    T_CHECK_EQ((long)num(o, "revision"), 1);
    cJSON_Delete(o);
    tc_resp_fini(&r);
    snprintf(path, sizeof path, "/api/v1/units/%ld?revision=3", id);
    T_CHECK_EQ(tc_get(s.port, path, &r), 0);
    check_problem(&r, 404);
    tc_resp_fini(&r);
    snprintf(path, sizeof path, "/api/v1/units/%ld?revision=x", id);
    T_CHECK_EQ(tc_get(s.port, path, &r), 0);
    check_problem(&r, 400);
    tc_resp_fini(&r);

    /* list with limit/offset */
    long id2 = post_unit(s.port, rich);
    T_CHECK(id2 > id);
    T_CHECK_EQ(tc_get(s.port, "/api/v1/units?limit=1&offset=1", &r), 0);
    o = body_json(&r);
    T_CHECK_EQ(r.status, 200);
    T_CHECK_EQ((long)num(o, "total"), 2);
    {
        cJSON *units = cJSON_GetObjectItemCaseSensitive(o, "units");
        T_CHECK_EQ(cJSON_GetArraySize(units), 1);
        cJSON *u0 = cJSON_GetArrayItem(units, 0);
        T_CHECK_EQ((long)num(u0, "id"), id2);
        T_CHECK_STR(str(u0, "name"), "Test rotor 3 sections");
        T_CHECK(str(u0, "updated_at") != NULL);
        T_CHECK_EQ((long)num(u0, "revision"), 1);
    }
    cJSON_Delete(o);
    tc_resp_fini(&r);
    T_CHECK_EQ(tc_get(s.port, "/api/v1/units?limit=0", &r), 0);
    check_problem(&r, 400);
    tc_resp_fini(&r);

    /* a job on the unit, then DELETE cascades to it */
    long jid = post_job(s.port, id, modal_req, NULL);
    T_CHECK(jid > 0);
    char st[32];
    wait_job(s.port, jid, 60, st, sizeof st);
    snprintf(path, sizeof path, "/api/v1/units/%ld", id);
    T_CHECK_EQ(tc_request(s.port, "DELETE", path, NULL, NULL, 0, &r), 0);
    T_CHECK_EQ(r.status, 204);
    T_CHECK_EQ(r.len, 0);
    tc_resp_fini(&r);
    T_CHECK_EQ(tc_get(s.port, path, &r), 0);
    check_problem(&r, 404);
    tc_resp_fini(&r);
    T_CHECK_EQ(tc_request(s.port, "DELETE", path, NULL, NULL, 0, &r), 0);
    check_problem(&r, 404);
    tc_resp_fini(&r);
    snprintf(path, sizeof path, "/api/v1/jobs/%ld", jid);
    T_CHECK_EQ(tc_get(s.port, path, &r), 0);
    check_problem(&r, 404);
    tc_resp_fini(&r);
    T_CHECK_EQ(units_total(s.port), 1);
    finish(&s, 1);
}

/* ---- error cases ---------------------------------------------------------------------- */

T_TEST(srv_http_errors)
{
    tc_server s;
    tc_resp r;
    char hdr[256];
    cJSON *o;
    const char *extra[] = {"--workers", "1", NULL};
    if (start(&s, extra) != 0) {
        T_CHECK(0);
        tc_server_cleanup(&s);
        return;
    }
    long id = post_unit(s.port, jeffcott);
    T_CHECK(id > 0);

    /* 404: unknown routes and resources, as problem documents */
    T_CHECK_EQ(tc_get(s.port, "/api/v1/nope", &r), 0);
    check_problem(&r, 404);
    tc_resp_fini(&r);
    T_CHECK_EQ(tc_get(s.port, "/api/v1/units/99999", &r), 0);
    check_problem(&r, 404);
    tc_resp_fini(&r);
    T_CHECK_EQ(tc_get(s.port, "/api/v1/units/abc", &r), 0);
    check_problem(&r, 404);
    tc_resp_fini(&r);
    T_CHECK_EQ(tc_get(s.port, "/api/v1/jobs/4242", &r), 0);
    check_problem(&r, 404);
    tc_resp_fini(&r);
    T_CHECK_EQ(tc_get(s.port, "/api/v1/jobs/4242/result", &r), 0);
    check_problem(&r, 404);
    tc_resp_fini(&r);
    T_CHECK_EQ(tc_json(s.port, "POST", "/api/v1/units/99999/analyses", modal_req, &r), 0);
    check_problem(&r, 404);
    tc_resp_fini(&r);
    T_CHECK_EQ(tc_json(s.port, "POST", "/api/v1/nope", "{}", &r), 0);
    check_problem(&r, 404);
    tc_resp_fini(&r);

    /* 405 with Allow */
    T_CHECK_EQ(tc_request(s.port, "PATCH", "/api/v1/units", NULL, NULL, 0, &r), 0);
    check_problem(&r, 405);
    T_CHECK(tc_header(&r, "Allow", hdr, sizeof hdr) && strstr(hdr, "POST") && strstr(hdr, "GET"));
    tc_resp_fini(&r);
    T_CHECK_EQ(tc_request(s.port, "DELETE", "/api/v1/jobs", NULL, NULL, 0, &r), 0);
    check_problem(&r, 405);
    T_CHECK(tc_header(&r, "Allow", hdr, sizeof hdr) && strcmp(hdr, "GET") == 0);
    tc_resp_fini(&r);
    T_CHECK_EQ(tc_json(s.port, "POST", "/healthz", "{}", &r), 0);
    check_problem(&r, 405);
    tc_resp_fini(&r);

    /* OPTIONS is a (CORS) preflight since issue 11: 204 with the path's methods */
    T_CHECK_EQ(tc_request(s.port, "OPTIONS", "/api/v1/jobs/1", NULL, NULL, 0, &r), 0);
    T_CHECK_EQ(r.status, 204);
    T_CHECK(tc_header(&r, "Allow", hdr, sizeof hdr) && strcmp(hdr, "GET, DELETE") == 0);
    tc_resp_fini(&r);
    /* HEAD is GET without the body (counted as GET /healthz in the metrics) */
    T_CHECK_EQ(tc_request(s.port, "HEAD", "/healthz", NULL, NULL, 0, &r), 0);
    T_CHECK_EQ(r.status, 200);
    T_CHECK_EQ(r.len, 0);
    tc_resp_fini(&r);

    /* 400: malformed JSON */
    T_CHECK_EQ(tc_json(s.port, "POST", "/api/v1/units", "{\"name\": \"x\", ", &r), 0);
    check_problem(&r, 400);
    tc_resp_fini(&r);

    /* 415: POST and PUT need application/json */
    T_CHECK_EQ(
        tc_request(s.port, "POST", "/api/v1/units", "text/plain", jeffcott, strlen(jeffcott), &r),
        0);
    check_problem(&r, 415);
    tc_resp_fini(&r);
    T_CHECK_EQ(tc_request(s.port, "PUT", "/api/v1/units/1", NULL, jeffcott, strlen(jeffcott), &r),
               0);
    check_problem(&r, 415);
    tc_resp_fini(&r);
    T_CHECK_EQ(tc_request(s.port, "POST", "/api/v1/units", "application/json; charset=utf-8",
                          jeffcott, strlen(jeffcott), &r),
               0);
    T_CHECK_EQ(r.status, 201);
    tc_resp_fini(&r);

    /* 413: refused from Content-Length before the upload, and while streaming (chunked) */
    T_CHECK_EQ(tc_raw_stream(s.port,
                             "POST /api/v1/units HTTP/1.1\r\nHost: x\r\nConnection: close\r\n"
                             "Content-Type: application/json\r\nContent-Length: 9437184\r\n\r\n",
                             0, 0, &r),
               0);
    check_problem(&r, 413);
    tc_resp_fini(&r);
    T_CHECK_EQ(tc_raw_stream(s.port,
                             "POST /api/v1/units HTTP/1.1\r\nHost: x\r\nConnection: close\r\n"
                             "Content-Type: application/json\r\nTransfer-Encoding: chunked\r\n\r\n",
                             8u * 1024u * 1024u + 65536u, 1, &r),
               0);
    check_problem(&r, 413);
    tc_resp_fini(&r);

    /* 422 with a JSON Pointer per offending field; nothing stored */
    long before = units_total(s.port);
    {
        cJSON *u = cJSON_Parse(jeffcott);
        cJSON *b1 = cJSON_GetArrayItem(cJSON_GetObjectItemCaseSensitive(u, "bearings"), 1);
        cJSON_ReplaceItemInObjectCaseSensitive(b1, "z", cJSON_CreateNumber(12.0));
        cJSON *d0 = cJSON_GetArrayItem(cJSON_GetObjectItemCaseSensitive(u, "rigid_bodies"), 0);
        cJSON_ReplaceItemInObjectCaseSensitive(d0, "mass", cJSON_CreateNumber(-5.0));
        char *text = cJSON_PrintUnformatted(u);
        T_CHECK_EQ(tc_json(s.port, "POST", "/api/v1/units", text, &r), 0);
        check_problem(&r, 422);
        o = body_json(&r);
        T_CHECK(has_pointer(o, "/bearings/1/z"));
        T_CHECK(has_pointer(o, "/rigid_bodies/0/mass"));
        cJSON_Delete(o);
        tc_resp_fini(&r);
        /* the same refusal on PUT leaves the unit at revision 1 */
        char path[64];
        snprintf(path, sizeof path, "/api/v1/units/%ld", id);
        T_CHECK_EQ(tc_json(s.port, "PUT", path, text, &r), 0);
        check_problem(&r, 422);
        tc_resp_fini(&r);
        T_CHECK_EQ(tc_get(s.port, path, &r), 0);
        o = body_json(&r);
        T_CHECK_EQ((long)num(o, "revision"), 1);
        cJSON_Delete(o);
        tc_resp_fini(&r);
        cJSON_free(text);
        cJSON_Delete(u);
    }
    T_CHECK_EQ(units_total(s.port), before);

    /* invalid analysis requests: 422 / 400, no job row */
    {
        char path[64];
        snprintf(path, sizeof path, "/api/v1/units/%ld/analyses", id);
        T_CHECK_EQ(tc_json(s.port, "POST", path,
                           "{\"type\":\"campbell\",\"speed_rpm\":{\"from\":0,\"to\":500,"
                           "\"steps\":0}}",
                           &r),
                   0);
        check_problem(&r, 422);
        o = body_json(&r);
        T_CHECK(has_pointer(o, "/speed_rpm/steps"));
        cJSON_Delete(o);
        tc_resp_fini(&r);
        T_CHECK_EQ(tc_json(s.port, "POST", path, "{\"type\":\"levitation\"}", &r), 0);
        check_problem(&r, 422);
        o = body_json(&r);
        T_CHECK(has_pointer(o, "/type"));
        cJSON_Delete(o);
        tc_resp_fini(&r);
        T_CHECK_EQ(tc_json(s.port, "POST", path, "[1, 2", &r), 0);
        check_problem(&r, 400);
        tc_resp_fini(&r);
        T_CHECK_EQ(jobs_count(s.port, id, NULL), 0);
        T_CHECK_EQ(tc_get(s.port, "/api/v1/jobs?status=flying", &r), 0);
        check_problem(&r, 400);
        tc_resp_fini(&r);
    }

    /* measurements: stored, and validated */
    {
        char path[96];
        snprintf(path, sizeof path, "/api/v1/units/%ld/measurements", id);
        T_CHECK_EQ(tc_json(s.port, "POST", path,
                           "{\"title\":\"run-up 3\",\"time\":\"2026-12-01T10:00:00Z\","
                           "\"speed_rpm\":150,\"sample_rate_hz\":2048,\"channels\":[{\"name\":"
                           "\"kp\",\"kind\":\"keyphasor\",\"samples\":[0,1,0]}]}",
                           &r),
                   0);
        T_CHECK_EQ(r.status, 201);
        T_CHECK(tc_header(&r, "Location", hdr, sizeof hdr) != NULL);
        tc_resp_fini(&r);
        T_CHECK_EQ(tc_json(s.port, "POST", path, "{\"time\":4}", &r), 0);
        check_problem(&r, 422);
        o = body_json(&r);
        T_CHECK(has_pointer(o, "/title"));
        cJSON_Delete(o);
        tc_resp_fini(&r);
    }

    /* health, metrics, static files with their headers */
    T_CHECK_EQ(tc_get(s.port, "/healthz", &r), 0);
    T_CHECK_EQ(r.status, 200);
    o = body_json(&r);
    T_CHECK_STR(str(o, "status"), "ok");
    cJSON_Delete(o);
    tc_resp_fini(&r);
    T_CHECK(metrics_has(s.port, "hydrorotor_http_requests_total{route=\"GET /healthz\","
                                "status=\"200\"} 2"));
    T_CHECK(metrics_has(s.port, "status=\"405\""));
    T_CHECK_EQ(tc_get(s.port, "/metrics", &r), 0);
    T_CHECK_EQ(r.status, 200);
    T_CHECK(r.body && strstr(r.body, "hydrorotor_jobs{state=\"queued\"}"));
    T_CHECK(r.body && strstr(r.body, "hydrorotor_queue_depth "));
    T_CHECK(r.body && strstr(r.body, "hydrorotor_job_run_seconds_count "));
    tc_resp_fini(&r);
    T_CHECK_EQ(tc_get(s.port, "/", &r), 0);
    T_CHECK_EQ(r.status, 200);
    T_CHECK(tc_header(&r, "Content-Type", hdr, sizeof hdr) && strstr(hdr, "text/html"));
    /* own resources only, never framed (issue 11; server/conventions.c) */
    T_CHECK(tc_header(&r, "Content-Security-Policy", hdr, sizeof hdr) &&
            strncmp(hdr, "default-src 'self'", 18) == 0 && strstr(hdr, "frame-ancestors 'none'"));
    T_CHECK(tc_header(&r, "X-Content-Type-Options", hdr, sizeof hdr) &&
            strcmp(hdr, "nosniff") == 0);
    tc_resp_fini(&r);
    T_CHECK_EQ(tc_get(s.port, "/app.js", &r), 0);
    T_CHECK_EQ(r.status, 200);
    T_CHECK(tc_header(&r, "Content-Type", hdr, sizeof hdr) && strstr(hdr, "javascript"));
    tc_resp_fini(&r);
    T_CHECK_EQ(tc_get(s.port, "/../server/main.c", &r), 0);
    T_CHECK_EQ(r.status, 404);
    tc_resp_fini(&r);
    T_CHECK_EQ(tc_get(s.port, "/nosuch.js", &r), 0);
    check_problem(&r, 404);
    tc_resp_fini(&r);
    T_CHECK_EQ(tc_get(s.port, "/node_modules", &r), 0);
    check_problem(&r, 404);
    tc_resp_fini(&r);
    finish(&s, 1);
}

/* The served OpenAPI document (api/openapi.json, the JSON twin of api/openapi.yaml) names
 * every route of server/routes.c with its method, and so does the YAML source. */
T_TEST(srv_http_openapi_covers_routes)
{
    tc_server s;
    tc_resp r;
    char path[1024], *yaml = NULL;
    FILE *f;
    const char *extra[] = {"--workers", "1", NULL};
    if (start(&s, extra) != 0) {
        T_CHECK(0);
        tc_server_cleanup(&s);
        return;
    }
    T_CHECK_EQ(tc_get(s.port, "/api/v1/openapi.json", &r), 0);
    T_CHECK_EQ(r.status, 200);
    cJSON *doc = body_json(&r);
    T_CHECK_STR(str(doc, "openapi"), "3.1.0");
    cJSON *paths = cJSON_GetObjectItemCaseSensitive(doc, "paths");
    snprintf(path, sizeof path, "%s/api/openapi.yaml", t_srcdir());
    f = fopen(path, "r");
    if (f) {
        yaml = calloc(1, 1 << 20);
        if (yaml && fread(yaml, 1, (1 << 20) - 1, f) == 0)
            yaml[0] = '\0';
        fclose(f);
    }
    T_CHECK(yaml != NULL);
    for (size_t i = 0; i < srv_routes_count(); i++) {
        const char *pat = srv_routes_pattern(i);
        char method[16], key[300];
        size_t k;
        for (k = 0; srv_routes_method(i)[k] && k < sizeof method - 1; k++)
            method[k] = (char)(srv_routes_method(i)[k] - 'A' + 'a');
        method[k] = '\0';
        cJSON *item = cJSON_GetObjectItemCaseSensitive(paths, pat);
        if (!item || !cJSON_GetObjectItemCaseSensitive(item, method))
            printf("openapi.json lacks %s %s\n", method, pat);
        T_CHECK(item && cJSON_GetObjectItemCaseSensitive(item, method));
        snprintf(key, sizeof key, "\n  %s:\n", pat);
        T_CHECK(yaml && strstr(yaml, key));
    }
    /* the twin is in step with its source: the same number of operations */
    {
        int n_yaml = 0, n_json = 0;
        const cJSON *item, *op;
        for (const char *q = yaml; q && (q = strstr(q, "operationId:")) != NULL; q++)
            n_yaml++;
        cJSON_ArrayForEach(item, paths)
        {
            cJSON_ArrayForEach(op, item)
            {
                n_json += cJSON_GetObjectItemCaseSensitive(op, "operationId") != NULL;
            }
        }
        T_CHECK_EQ(n_json, n_yaml);
        T_CHECK(n_yaml >= (int)srv_routes_count() - 1);
    }
    free(yaml);
    cJSON_Delete(doc);
    tc_resp_fini(&r);
    finish(&s, 1);
}

/* ---- jobs ------------------------------------------------------------------------------- */

T_TEST(srv_http_jeffcott_job_lifecycle)
{
    tc_server s;
    tc_resp r;
    char path[128], st[32], hdr[128];
    cJSON *o;
    const char *extra[] = {"--workers", "2", NULL};
    if (start(&s, extra) != 0) {
        T_CHECK(0);
        tc_server_cleanup(&s);
        return;
    }
    long id = post_unit(s.port, jeffcott);
    snprintf(path, sizeof path, "/api/v1/units/%ld/analyses", id);
    T_CHECK_EQ(tc_json(s.port, "POST", path, modal_req, &r), 0);
    T_CHECK_EQ(r.status, 202);
    o = body_json(&r);
    long jid = (long)num(o, "id");
    T_CHECK_EQ((long)num(o, "unit_id"), id);
    T_CHECK_EQ((long)num(o, "unit_revision"), 1);
    T_CHECK_STR(str(o, "type"), "modal");
    /* a 3 ms job may already be running or even done when the 202 is written */
    T_CHECK(str(o, "status") && strcmp(str(o, "status"), "failed") != 0 &&
            strcmp(str(o, "status"), "cancelled") != 0);
    T_CHECK(cJSON_IsNull(cJSON_GetObjectItemCaseSensitive(o, "error")));
    snprintf(path, sizeof path, "/api/v1/jobs/%ld", jid);
    T_CHECK(tc_header(&r, "Location", hdr, sizeof hdr) && strcmp(hdr, path) == 0);
    cJSON_Delete(o);
    tc_resp_fini(&r);
    T_CHECK_STR(wait_job(s.port, jid, 60, st, sizeof st), "succeeded");

    T_CHECK_EQ(tc_get(s.port, path, &r), 0);
    o = body_json(&r);
    T_CHECK_REL(num(o, "progress"), 1.0, 0);
    T_CHECK(str(o, "started_at") != NULL && str(o, "finished_at") != NULL);
    cJSON_Delete(o);
    tc_resp_fini(&r);

    /* closed form: omega = sqrt(k_eff / m), k = 48 E I / L^3, k_eff = [1/k + 1/(2 k_b)]^-1 */
    {
        const double E = 2.11e11, d = 0.02, L = 0.6, m = 5.0, kb = 2.385e9;
        const double I = T_PI * pow(d, 4) / 64.0, k = 48.0 * E * I / pow(L, 3);
        const double keff = 1.0 / (1.0 / k + 1.0 / (2.0 * kb));
        const double f_hz = sqrt(keff / m) / (2.0 * T_PI);
        char *res = get_result(s.port, jid);
        cJSON *doc = res ? cJSON_Parse(res) : NULL;
        cJSON *m0 = cJSON_GetArrayItem(cJSON_GetObjectItemCaseSensitive(doc, "modes"), 0);
        T_CHECK_REL(num(m0, "freq_hz"), f_hz, 1e-6);
        T_CHECK_REL(num(m0, "freq_rpm"), 60.0 * f_hz, 1e-6);
        T_CHECK_REL(num(doc, "speed_rpm"), 150.0, 0);
        cJSON_Delete(doc);
        free(res);
    }
    snprintf(path, sizeof path, "/api/v1/jobs/%ld/result?format=csv", jid);
    T_CHECK_EQ(tc_get(s.port, path, &r), 0);
    T_CHECK_EQ(r.status, 200);
    T_CHECK(tc_header(&r, "Content-Type", hdr, sizeof hdr) && strstr(hdr, "text/csv"));
    T_CHECK(r.len > 10 && strchr(r.body, '\n'));
    tc_resp_fini(&r);
    snprintf(path, sizeof path, "/api/v1/jobs/%ld/result?format=xml", jid);
    T_CHECK_EQ(tc_get(s.port, path, &r), 0);
    check_problem(&r, 400);
    tc_resp_fini(&r);
    snprintf(path, sizeof path, "/api/v1/jobs/%ld/plots/mode-shape.svg?mode=1", jid);
    T_CHECK_EQ(tc_get(s.port, path, &r), 0);
    T_CHECK_EQ(r.status, 200);
    T_CHECK(tc_header(&r, "Content-Type", hdr, sizeof hdr) && strcmp(hdr, "image/svg+xml") == 0);
    T_CHECK(r.body && strstr(r.body, "<svg"));
    tc_resp_fini(&r);
    snprintf(path, sizeof path, "/api/v1/jobs/%ld/plots/horoscope.svg", jid);
    T_CHECK_EQ(tc_get(s.port, path, &r), 0);
    check_problem(&r, 404);
    tc_resp_fini(&r);
    snprintf(path, sizeof path, "/api/v1/jobs/%ld/plots/mode-shape.svg?mode=zero", jid);
    T_CHECK_EQ(tc_get(s.port, path, &r), 0);
    check_problem(&r, 400);
    tc_resp_fini(&r);

    /* list filters */
    T_CHECK_EQ(jobs_count(s.port, id, "succeeded"), 1);
    T_CHECK_EQ(jobs_count(s.port, id, "queued"), 0);
    /* a finished job cannot be cancelled */
    snprintf(path, sizeof path, "/api/v1/jobs/%ld", jid);
    T_CHECK_EQ(tc_request(s.port, "DELETE", path, NULL, NULL, 0, &r), 0);
    check_problem(&r, 409);
    tc_resp_fini(&r);

    /* a Campbell job offers its plots */
    long cj = post_job(s.port, post_unit(s.port, rich), campbell_short, NULL);
    T_CHECK_STR(wait_job(s.port, cj, 60, st, sizeof st), "succeeded");
    snprintf(path, sizeof path, "/api/v1/jobs/%ld/plots/campbell.svg", cj);
    T_CHECK_EQ(tc_get(s.port, path, &r), 0);
    T_CHECK_EQ(r.status, 200);
    T_CHECK(r.body && strstr(r.body, "<svg"));
    tc_resp_fini(&r);
    T_CHECK(metrics_has(s.port, "hydrorotor_jobs{state=\"succeeded\"} 2"));
    T_CHECK(metrics_has(s.port, "hydrorotor_job_run_seconds_count 2"));
    finish(&s, 1);
}

T_TEST(srv_http_cancel_and_conflict)
{
    tc_server s;
    tc_resp r;
    char path[96], st[32];
    double progress = 0;
    const char *extra[] = {"--workers", "1", NULL};
    if (start(&s, extra) != 0) {
        T_CHECK(0);
        tc_server_cleanup(&s);
        return;
    }
    long id = post_unit(s.port, rich);
    long a = post_job(s.port, id, campbell_long, NULL);
    long b = post_job(s.port, id, campbell_long, NULL);
    T_CHECK(a > 0 && b > a);
    /* b waits behind a on the single worker: no result yet */
    snprintf(path, sizeof path, "/api/v1/jobs/%ld/result", b);
    T_CHECK_EQ(tc_get(s.port, path, &r), 0);
    check_problem(&r, 409);
    tc_resp_fini(&r);
    snprintf(path, sizeof path, "/api/v1/jobs/%ld/plots/campbell.svg", b);
    T_CHECK_EQ(tc_get(s.port, path, &r), 0);
    check_problem(&r, 409);
    tc_resp_fini(&r);
    /* cancel the queued one: 204 at once */
    snprintf(path, sizeof path, "/api/v1/jobs/%ld", b);
    T_CHECK_EQ(tc_request(s.port, "DELETE", path, NULL, NULL, 0, &r), 0);
    T_CHECK_EQ(r.status, 204);
    tc_resp_fini(&r);
    T_CHECK_STR(job_status(s.port, b, st, sizeof st, NULL), "cancelled");
    /* the running one: 202, then 'cancelled' at the next step, its progress having risen */
    for (int i = 0; i < 1200; i++) {
        job_status(s.port, a, st, sizeof st, &progress);
        if (strcmp(st, "running") == 0 && progress > 0)
            break;
        sleep_ms(25);
    }
    T_CHECK_STR(st, "running");
    T_CHECK(progress > 0 && progress < 1);
    snprintf(path, sizeof path, "/api/v1/jobs/%ld", a);
    T_CHECK_EQ(tc_request(s.port, "DELETE", path, NULL, NULL, 0, &r), 0);
    T_CHECK_EQ(r.status, 202);
    tc_resp_fini(&r);
    T_CHECK_STR(wait_job(s.port, a, 30, st, sizeof st), "cancelled");
    snprintf(path, sizeof path, "/api/v1/jobs/%ld/result", a);
    T_CHECK_EQ(tc_get(s.port, path, &r), 0);
    check_problem(&r, 409);
    tc_resp_fini(&r);
    T_CHECK_EQ(jobs_count(s.port, id, "cancelled"), 2);
    finish(&s, 1);
}

static int integrity_ok(const char *db_path)
{
    sqlite3 *db = NULL;
    sqlite3_stmt *st = NULL;
    int ok = 0;
    if (sqlite3_open_v2(db_path, &db, SQLITE_OPEN_READONLY, NULL) == SQLITE_OK &&
        sqlite3_prepare_v2(db, "PRAGMA integrity_check", -1, &st, NULL) == SQLITE_OK &&
        sqlite3_step(st) == SQLITE_ROW)
        ok = strcmp((const char *)sqlite3_column_text(st, 0), "ok") == 0;
    sqlite3_finalize(st);
    sqlite3_close(db);
    return ok;
}

static int db_job_status(const char *db_path, long jid, char *buf, size_t size)
{
    sqlite3 *db = NULL;
    sqlite3_stmt *st = NULL;
    int ok = 0;
    buf[0] = '\0';
    if (sqlite3_open_v2(db_path, &db, SQLITE_OPEN_READONLY, NULL) == SQLITE_OK &&
        sqlite3_prepare_v2(db, "SELECT status FROM jobs WHERE id = ?1", -1, &st, NULL) ==
            SQLITE_OK &&
        sqlite3_bind_int64(st, 1, jid) == SQLITE_OK && sqlite3_step(st) == SQLITE_ROW) {
        snprintf(buf, size, "%s", (const char *)sqlite3_column_text(st, 0));
        ok = 1;
    }
    sqlite3_finalize(st);
    sqlite3_close(db);
    return ok;
}

T_TEST(srv_http_restart_recovery)
{
    if (tc_sqlite_only("srv_http_restart_recovery"))
        return;
    tc_server s;
    char st[32];
    double progress = 0;
    long jobs[4];
    const char *extra[] = {"--workers", "1", NULL};
    if (start(&s, extra) != 0) {
        T_CHECK(0);
        tc_server_cleanup(&s);
        return;
    }
    long id = post_unit(s.port, rich);
    long jid = post_unit(s.port, jeffcott);
    jobs[0] = post_job(s.port, id, campbell_mid, NULL);
    jobs[1] = post_job(s.port, jid, modal_req, NULL);
    jobs[2] = post_job(s.port, id, campbell_short, NULL);
    jobs[3] = post_job(s.port, jid, modal_req, NULL);
    for (int i = 0; i < 4; i++)
        T_CHECK(jobs[i] > 0);
    for (int i = 0; i < 1200; i++) {
        job_status(s.port, jobs[0], st, sizeof st, &progress);
        if (strcmp(st, "running") == 0)
            break;
        sleep_ms(25);
    }
    T_CHECK_STR(st, "running");
    /* crash while the first job runs and the rest wait */
    tc_server_kill(&s);
    T_CHECK(integrity_ok(s.db));
    T_CHECK(db_job_status(s.db, jobs[0], st, sizeof st));
    T_CHECK_STR(st, "running");
    if (tc_server_start(&s, extra) != 0) {
        T_CHECK(0);
        tc_server_dump_log(&s);
        tc_server_cleanup(&s);
        return;
    }
    for (int i = 0; i < 4; i++)
        T_CHECK_STR(wait_job(s.port, jobs[i], 120, st, sizeof st), "succeeded");
    /* SIGTERM while a job runs: it stops at a step boundary and goes back to queued */
    long late = post_job(s.port, id, campbell_long, NULL);
    for (int i = 0; i < 1200; i++) {
        job_status(s.port, late, st, sizeof st, &progress);
        if (strcmp(st, "running") == 0)
            break;
        sleep_ms(25);
    }
    T_CHECK_STR(st, "running");
    T_CHECK_EQ(tc_server_stop(&s), 0);
    T_CHECK(db_job_status(s.db, late, st, sizeof st));
    T_CHECK_STR(st, "queued");
    T_CHECK(integrity_ok(s.db));
    tc_server_cleanup(&s);
}

typedef struct burst {
    unsigned port;
    long unit;
    int n, accepted, refused, other, retry_after_ok;
} burst;

static void *burst_main(void *arg)
{
    burst *b = arg;
    char path[96], hdr[32];
    snprintf(path, sizeof path, "/api/v1/units/%ld/analyses", b->unit);
    for (int i = 0; i < b->n; i++) {
        tc_resp r;
        if (tc_json(b->port, "POST", path, campbell_short, &r) != 0)
            b->other++;
        else if (r.status == 202)
            b->accepted++;
        else if (r.status == 503) {
            b->refused++;
            if (tc_header(&r, "Retry-After", hdr, sizeof hdr) && atoi(hdr) > 0)
                b->retry_after_ok++;
        } else
            b->other++;
        tc_resp_fini(&r);
    }
    return NULL;
}

T_TEST(srv_http_concurrent_submissions_queue_full)
{
    enum { THREADS = 8, PER_THREAD = 25 };
    tc_server s;
    burst b[THREADS];
    pthread_t th[THREADS];
    int accepted = 0, refused = 0, other = 0, retry_ok = 0;
    const char *extra[] = {"--workers", "1", "--queue-max", "3", NULL};
    if (start(&s, extra) != 0) {
        T_CHECK(0);
        tc_server_cleanup(&s);
        return;
    }
    long id = post_unit(s.port, rich);
    for (int i = 0; i < THREADS; i++) {
        b[i] = (burst){s.port, id, PER_THREAD, 0, 0, 0, 0};
        pthread_create(&th[i], NULL, burst_main, &b[i]);
    }
    for (int i = 0; i < THREADS; i++) {
        pthread_join(th[i], NULL);
        accepted += b[i].accepted;
        refused += b[i].refused;
        other += b[i].other;
        retry_ok += b[i].retry_after_ok;
    }
    printf("accepted %d, refused %d, other %d\n", accepted, refused, other);
    T_CHECK_EQ(accepted + refused, THREADS * PER_THREAD);
    T_CHECK_EQ(other, 0);
    T_CHECK(accepted >= 3);
    T_CHECK(refused > 0);
    T_CHECK_EQ(retry_ok, refused);
    /* no accepted job lost, no refused one stored */
    T_CHECK_EQ(jobs_count(s.port, id, NULL), accepted);
    for (int t = 0; t < 2400 && jobs_count(s.port, id, "succeeded") < accepted; t++)
        sleep_ms(50);
    T_CHECK_EQ(jobs_count(s.port, id, "succeeded"), accepted);
    finish(&s, 1);
}

/* The CLI's one-chunk result for unit + request (caller frees); NULL on failure. */
static char *cli_result(const char *dir, const char *unit, const char *req, const char *chunks)
{
    char up[300], rp[300], *out = NULL;
    snprintf(up, sizeof up, "%s/unit.json", dir);
    snprintf(rp, sizeof rp, "%s/request.json", dir);
    if (tc_write_file(up, unit) != 0 || tc_write_file(rp, req) != 0)
        return NULL;
    const char *args[] = {"analyze", up, rp, "--chunks", chunks, NULL};
    if (tc_run(args, &out, NULL) != 0) {
        free(out);
        return NULL;
    }
    size_t n = strlen(out);
    while (n && (out[n - 1] == '\n'))
        out[--n] = '\0';
    return out;
}

T_TEST(srv_http_chunked_campbell_equals_cli)
{
    tc_server s;
    char st[32];
    const char *extra[] = {"--workers", "2", NULL};
    if (start(&s, extra) != 0) {
        T_CHECK(0);
        tc_server_cleanup(&s);
        return;
    }
    char *one = cli_result(s.dir, rich, campbell_short, "1");
    char *three = cli_result(s.dir, rich, campbell_short, "3");
    T_CHECK(one != NULL && three != NULL);
    long jid = post_job(s.port, post_unit(s.port, rich), campbell_short, NULL);
    T_CHECK_STR(wait_job(s.port, jid, 60, st, sizeof st), "succeeded");
    char *served = get_result(s.port, jid);
    cJSON *a = one ? cJSON_Parse(one) : NULL, *b = served ? cJSON_Parse(served) : NULL;
    cJSON *c = three ? cJSON_Parse(three) : NULL;
    T_CHECK(a && cJSON_GetArraySize(cJSON_GetObjectItemCaseSensitive(a, "speed_rpm")) == 31);
    T_CHECK(json_close(a, b, 1e-12)); /* the 1e-12 relative */
    T_CHECK(json_close(a, c, 1e-12));
    cJSON_Delete(a);
    cJSON_Delete(b);
    cJSON_Delete(c);
    free(one);
    free(three);
    free(served);
    finish(&s, 1);
}

/* K concurrent Campbell jobs on the pool (2 workers, so chunks run side by side) give results
 * bit-identical to a serial one-chunk run. `make tsan` runs this against the TSan binary. */
T_TEST(srv_tsan_pool_bit_identical)
{
    enum { K = 3 };
    tc_server s;
    char st[32];
    long jobs[K];
    const char *extra[] = {"--workers", "2", NULL};
    if (start(&s, extra) != 0) {
        T_CHECK(0);
        tc_server_cleanup(&s);
        return;
    }
    char *serial = cli_result(s.dir, rich, campbell_short, "1");
    T_CHECK(serial != NULL);
    long id = post_unit(s.port, rich);
    for (int k = 0; k < K; k++)
        jobs[k] = post_job(s.port, id, campbell_short, NULL);
    for (int k = 0; k < K; k++) {
        T_CHECK_STR(wait_job(s.port, jobs[k], 300, st, sizeof st), "succeeded");
        char *res = get_result(s.port, jobs[k]);
        T_CHECK(res && serial && strcmp(res, serial) == 0);
        free(res);
    }
    free(serial);
    finish(&s, 1);
}

T_TEST(srv_http_cli_validate_analyze)
{
    tc_server s;
    char up[300], rp[300], bad[300], svg[300], f1[340], *out = NULL;
    if (tc_server_init(&s) != 0) {
        T_CHECK(0);
        return;
    }
    snprintf(up, sizeof up, "%s/unit.json", s.dir);
    snprintf(rp, sizeof rp, "%s/request.json", s.dir);
    snprintf(bad, sizeof bad, "%s/bad.json", s.dir);
    snprintf(svg, sizeof svg, "%s/svg", s.dir);
    T_CHECK_EQ(tc_write_file(up, jeffcott), 0);
    T_CHECK_EQ(tc_write_file(rp, modal_req), 0);
    T_CHECK_EQ(tc_write_file(bad, "{\"materials\": 3}"), 0);
    {
        const char *args[] = {"validate", up, NULL};
        T_CHECK_EQ(tc_run(args, &out, NULL), 0);
        free(out);
    }
    {
        const char *args[] = {"validate", bad, NULL};
        T_CHECK_EQ(tc_run(args, &out, NULL), 2);
        cJSON *o = out ? cJSON_Parse(out) : NULL;
        T_CHECK_EQ((long)num(o, "status"), 422);
        T_CHECK(cJSON_GetArraySize(cJSON_GetObjectItemCaseSensitive(o, "errors")) >= 1);
        cJSON_Delete(o);
        free(out);
    }
    {
        const char *args[] = {"analyze", up, bad, NULL};
        T_CHECK_EQ(tc_run(args, &out, NULL), 2);
        cJSON *o = out ? cJSON_Parse(out) : NULL;
        T_CHECK(o && num(o, "status") >= 400);
        cJSON_Delete(o);
        free(out);
    }
    {
        const char *args[] = {"analyze", up, NULL};
        T_CHECK_EQ(tc_run(args, &out, NULL), 2);
        free(out);
    }
    {
        const char *args[] = {"analyze", up, rp, "--svg", svg, NULL};
        T_CHECK_EQ(tc_run(args, &out, NULL), 0);
        cJSON *o = out ? cJSON_Parse(out) : NULL;
        T_CHECK_EQ(cJSON_GetArraySize(cJSON_GetObjectItemCaseSensitive(o, "modes")), 4);
        cJSON_Delete(o);
        free(out);
        snprintf(f1, sizeof f1, "%s/mode-shape-1.svg", svg);
        T_CHECK(access(f1, R_OK) == 0);
        snprintf(f1, sizeof f1, "%s/mode-shape-4.svg", svg);
        T_CHECK(access(f1, R_OK) == 0);
    }
    tc_server_cleanup(&s);
}

/* A job that cannot run ends 'failed' with a problem document as its error, the server
 * survives. The job row is written behind the server's back (it would refuse such a request
 * at POST), then picked up by start-up recovery. */
T_TEST(srv_http_failed_job_has_problem)
{
    if (tc_sqlite_only("srv_http_failed_job_has_problem"))
        return;
    tc_server s;
    tc_resp r;
    char st[32];
    sqlite3 *db = NULL;
    sqlite3_stmt *ins = NULL;
    const char *extra[] = {"--workers", "1", NULL};
    if (start(&s, extra) != 0) {
        T_CHECK(0);
        tc_server_cleanup(&s);
        return;
    }
    long id = post_unit(s.port, jeffcott);
    T_CHECK_EQ(tc_server_stop(&s), 0);
    T_CHECK(sqlite3_open_v2(s.db, &db, SQLITE_OPEN_READWRITE, NULL) == SQLITE_OK);
    T_CHECK(sqlite3_prepare_v2(db,
                               "INSERT INTO jobs (id, unit_id, unit_revision, type, request, "
                               "status, progress, created_at) VALUES (31, ?1, 1, 'campbell', "
                               "'{\"type\":\"campbell\",\"speed_rpm\":{\"from\":0,\"to\":10,"
                               "\"steps\":0}}', 'running', 0.25, '2026-12-14T07:00:00.000Z')",
                               -1, &ins, NULL) == SQLITE_OK);
    sqlite3_bind_int64(ins, 1, id);
    T_CHECK(sqlite3_step(ins) == SQLITE_DONE);
    sqlite3_finalize(ins);
    /* a valid job that has already been started SRV_MAX_ATTEMPTS (5) times without finishing */
    T_CHECK(sqlite3_prepare_v2(db,
                               "INSERT INTO jobs (id, unit_id, unit_revision, type, request, "
                               "status, progress, created_at, attempts) VALUES (32, ?1, 1, "
                               "'modal', '{\"type\":\"modal\",\"speed_rpm\":150}', 'running', 0, "
                               "'2026-12-14T07:00:00.000Z', 5)",
                               -1, &ins, NULL) == SQLITE_OK);
    sqlite3_bind_int64(ins, 1, id);
    T_CHECK(sqlite3_step(ins) == SQLITE_DONE);
    sqlite3_finalize(ins);
    sqlite3_close(db);
    if (tc_server_start(&s, extra) != 0) {
        T_CHECK(0);
        tc_server_cleanup(&s);
        return;
    }
    T_CHECK_STR(wait_job(s.port, 31, 60, st, sizeof st), "failed");
    T_CHECK_EQ(tc_get(s.port, "/api/v1/jobs/31", &r), 0);
    cJSON *o = body_json(&r);
    cJSON *e = cJSON_GetObjectItemCaseSensitive(o, "error");
    T_CHECK(cJSON_IsObject(e));
    T_CHECK_EQ((long)num(e, "status"), 422);
    T_CHECK_STR(str(e, "type"), "about:blank");
    T_CHECK(has_pointer(e, "/speed_rpm/steps"));
    cJSON_Delete(o);
    tc_resp_fini(&r);
    T_CHECK_STR(wait_job(s.port, 32, 60, st, sizeof st), "failed");
    T_CHECK_EQ(tc_get(s.port, "/api/v1/jobs/32", &r), 0);
    o = body_json(&r);
    e = cJSON_GetObjectItemCaseSensitive(o, "error");
    T_CHECK_EQ((long)num(e, "status"), 500);
    T_CHECK(str(e, "detail") && strstr(str(e, "detail"), "giving up"));
    T_CHECK_EQ((long)num(o, "attempts"), 6);
    /* errors[].pointer is a JSON Pointer ("" or "/..."), never a core function name */
    const cJSON *errs = cJSON_GetObjectItemCaseSensitive(e, "errors"), *it;
    cJSON_ArrayForEach(it, errs)
    {
        const char *p = str(it, "pointer");
        T_CHECK(p && (p[0] == '\0' || p[0] == '/'));
    }
    cJSON_Delete(o);
    tc_resp_fini(&r);
    T_CHECK_EQ(tc_get(s.port, "/api/v1/jobs/31/result", &r), 0);
    check_problem(&r, 409);
    tc_resp_fini(&r);
    T_CHECK_EQ(tc_get(s.port, "/healthz", &r), 0);
    T_CHECK_EQ(r.status, 200);
    tc_resp_fini(&r);
    finish(&s, 1);
}
