/* tests/server/test_auth.c — access control with the real binary (issue 11): every route
 * against every role (a table: route x role -> status), tokens made by the CLI and over HTTP
 * (stored as BLAKE2b only, recomputed here), expiry and revocation, 401/403 problem
 * documents, the failure slow-down per address (127.0.0.2 stays served), the audit rows of a
 * scripted session (append-only even for SQL), created_by, and the listen-address decision
 * (a network namespace when one can be made). The binary is HYDROROTOR_BIN. */
#include <arpa/inet.h>
#include <errno.h>
#include <netinet/in.h>
#include <sodium.h>
#include <sqlite3.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/socket.h>
#include <sys/time.h>
#include <unistd.h>

#include <cjson/cJSON.h>

#include "server/auth.h"
#include "server/cli.h"
#include "server/srv.h"
#include "tests/server/auth_client.h"
#include "tests/t.h"

static int start_srv(tc_server *s, const char *const *extra)
{
    if (tc_server_init(s) != 0 || tc_server_start(s, extra) != 0) {
        printf("cannot start %s\n", tc_bin());
        tc_server_dump_log(s);
        return -1;
    }
    return 0;
}

static void stop_srv(tc_server *s)
{
    T_CHECK_EQ(tc_server_stop(s), 0);
    tc_server_cleanup(s);
}

static cJSON *json_of(const tc_resp *r)
{
    return r->body ? cJSON_ParseWithLengthOpts(r->body, r->len, NULL, 0) : NULL;
}

static const char *member_str(const cJSON *o, const char *key)
{
    const cJSON *v = cJSON_GetObjectItemCaseSensitive(o, key);
    return cJSON_IsString(v) ? v->valuestring : NULL;
}

static long member_num(const cJSON *o, const char *key)
{
    const cJSON *v = cJSON_GetObjectItemCaseSensitive(o, key);
    return cJSON_IsNumber(v) ? (long)v->valuedouble : -1;
}

/* POST the test unit with token; its id (0 on failure). */
static long post_unit(unsigned port, const char *token)
{
    tc_resp r;
    long id = 0;
    if (ta_request(port, "POST", "/api/v1/units", token, NULL, ta_unit_json, &r) == 0 &&
        r.status == 201) {
        cJSON *o = json_of(&r);
        id = member_num(o, "id");
        cJSON_Delete(o);
    }
    tc_resp_fini(&r);
    return id;
}

/* Run one SQL statement on the server's database file; the SQLite code. */
static int sql(const char *db_path, const char *stmt)
{
    sqlite3 *db = NULL;
    int rc = sqlite3_open(db_path, &db);
    if (rc == SQLITE_OK) {
        sqlite3_busy_timeout(db, 5000);
        rc = sqlite3_exec(db, stmt, NULL, NULL, NULL);
    }
    sqlite3_close(db);
    return rc;
}

/* ---- route x role --------------------------------------------------------------------------- */

typedef struct role_case {
    const char *route; /* srv_routes_name of the route exercised */
    const char *method, *path, *body;
    int want[4]; /* no token, viewer, engineer, admin */
} role_case;

T_TEST(auth_route_role_table)
{
    tc_server s;
    const char *extra[] = {"--workers", "1", NULL};
    char tok[3][128], path_unit[64], path_meas[64], hdr[256];
    long unit;
    tc_resp r;
    if (start_srv(&s, extra) != 0) {
        T_CHECK(0);
        return;
    }
    /* no token yet, on loopback: everything works anonymously, as before access control */
    unit = post_unit(s.port, NULL);
    T_CHECK(unit > 0);
    T_CHECK_EQ(ta_request(s.port, "GET", "/api/v1/whoami", NULL, NULL, NULL, &r), 0);
    {
        cJSON *o = json_of(&r);
        T_CHECK_EQ(r.status, 200);
        T_CHECK(cJSON_IsFalse(cJSON_GetObjectItemCaseSensitive(o, "authenticated")));
        T_CHECK_STR(member_str(o, "role"), "admin");
        cJSON_Delete(o);
    }
    T_CHECK(!tc_header(&r, "Cache-Control", hdr, sizeof hdr)); /* anonymous: no token to guard */
    tc_resp_fini(&r);

    T_CHECK_EQ(ta_token_create(s.db, "viewer", "view", NULL, tok[0], sizeof tok[0]), 0);
    T_CHECK_EQ(ta_token_create(s.db, "engineer", "eng", NULL, tok[1], sizeof tok[1]), 0);
    T_CHECK_EQ(ta_token_create(s.db, "admin", "adm", NULL, tok[2], sizeof tok[2]), 0);
    snprintf(path_unit, sizeof path_unit, "/api/v1/units/%ld", unit);
    snprintf(path_meas, sizeof path_meas, "/api/v1/units/%ld/measurements", unit);
    /* Destructive routes aim at ids that do not exist, so every allowed role reaches the
     * handler (404/422) and nothing changes between the rows. */
    const role_case cases[] = {
        {"GET /healthz", "GET", "/healthz", NULL, {200, 200, 200, 200}},
        {"GET /metrics", "GET", "/metrics", NULL, {401, 200, 200, 200}},
        {"GET /api/v1/openapi.json", "GET", "/api/v1/openapi.json", NULL, {401, 200, 200, 200}},
        {"GET /api/v1/analyses", "GET", "/api/v1/analyses", NULL, {401, 200, 200, 200}},
        {"POST /api/v1/units", "POST", "/api/v1/units", "{}", {401, 403, 422, 422}},
        {"GET /api/v1/units", "GET", "/api/v1/units", NULL, {401, 200, 200, 200}},
        {"GET /api/v1/units/{id}", "GET", path_unit, NULL, {401, 200, 200, 200}},
        {"PUT /api/v1/units/{id}",
         "PUT",
         "/api/v1/units/999999",
         ta_unit_json,
         {401, 403, 404, 404}},
        {"DELETE /api/v1/units/{id}", "DELETE", "/api/v1/units/999999", NULL, {401, 403, 403, 404}},
        {"POST /api/v1/units/{id}/analyses",
         "POST",
         "/api/v1/units/999999/analyses",
         ta_modal_json,
         {401, 403, 404, 404}},
        {"GET /api/v1/units/{id}/report",
         "GET",
         "/api/v1/units/999999/report",
         NULL,
         {401, 404, 404, 404}},
        {"POST /api/v1/units/{id}/measurements",
         "POST",
         "/api/v1/units/999999/measurements",
         "{}",
         {401, 403, 404, 404}},
        {"GET /api/v1/units/{id}/measurements", "GET", path_meas, NULL, {401, 200, 200, 200}},
        {"GET /api/v1/measurements/{mid}",
         "GET",
         "/api/v1/measurements/999999",
         NULL,
         {401, 404, 404, 404}},
        {"DELETE /api/v1/measurements/{mid}",
         "DELETE",
         "/api/v1/measurements/999999",
         NULL,
         {401, 403, 403, 404}},
        {"GET /api/v1/jobs", "GET", "/api/v1/jobs", NULL, {401, 200, 200, 200}},
        {"GET /api/v1/jobs/{jid}", "GET", "/api/v1/jobs/999999", NULL, {401, 404, 404, 404}},
        {"DELETE /api/v1/jobs/{jid}", "DELETE", "/api/v1/jobs/999999", NULL, {401, 403, 404, 404}},
        {"GET /api/v1/jobs/{jid}/result",
         "GET",
         "/api/v1/jobs/999999/result",
         NULL,
         {401, 404, 404, 404}},
        {"GET /api/v1/jobs/{jid}/plots/{plot}.svg",
         "GET",
         "/api/v1/jobs/999999/plots/x.svg",
         NULL,
         {401, 404, 404, 404}},
        {"GET /api/v1/whoami", "GET", "/api/v1/whoami", NULL, {401, 200, 200, 200}},
        {"GET /api/v1/tokens", "GET", "/api/v1/tokens", NULL, {401, 403, 403, 200}},
        {"POST /api/v1/tokens", "POST", "/api/v1/tokens", "{\"name\":\"x\"}", {401, 403, 403, 422}},
        {"DELETE /api/v1/tokens/{name}",
         "DELETE",
         "/api/v1/tokens/nosuch",
         NULL,
         {401, 403, 403, 404}},
        {"GET /api/v1/audit", "GET", "/api/v1/audit", NULL, {401, 403, 403, 200}},
        {"GET /", "GET", "/", NULL, {200, 200, 200, 200}},
        {"GET /{file}", "GET", "/app.js", NULL, {200, 200, 200, 200}},
        /* an unknown API path: 401 first, so a stranger learns nothing about what exists */
        {"", "GET", "/api/v1/nothing", NULL, {401, 404, 404, 404}},
    };
    const size_t n_cases = sizeof cases / sizeof cases[0];
    for (size_t i = 0; i < n_cases; i++)
        for (int role = 0; role < 4; role++) {
            const char *t = role == 0 ? NULL : tok[role - 1];
            int got = ta_status(s.port, cases[i].method, cases[i].path, t, cases[i].body);
            if (got != cases[i].want[role])
                printf("%s %s as %s: %d, want %d\n", cases[i].method, cases[i].path,
                       role == 0 ? "nobody" : srv_role_name((srv_role)role), got,
                       cases[i].want[role]);
            T_CHECK_EQ(got, cases[i].want[role]);
        }
    /* the design report: a viewer's GET may enqueue the one report of a revision (the unit of
     * ta_unit_json has no rated speed: 422 from the validation, past the role check), but
     * ?refresh=1 renders another each time it is asked and needs an engineer */
    {
        char rp[96];
        snprintf(rp, sizeof rp, "/api/v1/units/%ld/report", unit);
        T_CHECK_EQ(ta_status(s.port, "GET", rp, tok[0], NULL), 422);
        snprintf(rp, sizeof rp, "/api/v1/units/%ld/report?refresh=1", unit);
        T_CHECK_EQ(ta_status(s.port, "GET", rp, tok[0], NULL), 403);
        T_CHECK_EQ(ta_status(s.port, "GET", rp, tok[1], NULL), 422);
    }
    /* the table covers every route of server/routes.c */
    for (size_t k = 0; k < srv_routes_count(); k++) {
        int found = 0;
        for (size_t i = 0; i < n_cases; i++)
            found |= strcmp(cases[i].route, srv_routes_name(k)) == 0;
        if (!found)
            printf("route %s has no row in the role table\n", srv_routes_name(k));
        T_CHECK(found);
    }
    /* 401: a problem document with the challenge; 403: one naming the role needed */
    T_CHECK_EQ(ta_request(s.port, "GET", "/api/v1/units", NULL, NULL, NULL, &r), 0);
    T_CHECK(ta_is_problem(&r, 401));
    T_CHECK(tc_header(&r, "WWW-Authenticate", hdr, sizeof hdr) &&
            strcmp(hdr, "Bearer realm=\"hydrorotor\"") == 0);
    tc_resp_fini(&r);
    T_CHECK_EQ(ta_request(s.port, "GET", "/api/v1/units", "hr_wrong", NULL, NULL, &r), 0);
    T_CHECK(ta_is_problem(&r, 401));
    T_CHECK(tc_header(&r, "WWW-Authenticate", hdr, sizeof hdr) &&
            strstr(hdr, "error=\"invalid_token\""));
    tc_resp_fini(&r);
    T_CHECK_EQ(ta_request(s.port, "DELETE", path_unit, tok[1], NULL, NULL, &r), 0);
    T_CHECK(ta_is_problem(&r, 403));
    T_CHECK(r.body && strstr(r.body, "needs the admin role") && strstr(r.body, "eng is engineer"));
    tc_resp_fini(&r);
    /* an authenticated reply is not cached anywhere */
    T_CHECK_EQ(ta_request(s.port, "GET", path_unit, tok[0], NULL, NULL, &r), 0);
    T_CHECK_EQ(r.status, 200);
    T_CHECK(tc_header(&r, "Cache-Control", hdr, sizeof hdr) && strcmp(hdr, "no-store") == 0);
    tc_resp_fini(&r);
    /* the unit is still there: no row of the table changed anything */
    T_CHECK_EQ(ta_status(s.port, "GET", path_unit, tok[0], NULL), 200);
    stop_srv(&s);

    /* --metrics-open: Prometheus scrapes without a token, the API still needs one */
    {
        const char *open_extra[] = {"--metrics-open", NULL};
        char t[128];
        if (start_srv(&s, open_extra) != 0) {
            T_CHECK(0);
            return;
        }
        T_CHECK_EQ(ta_token_create(s.db, "viewer", "v", NULL, t, sizeof t), 0);
        T_CHECK_EQ(ta_status(s.port, "GET", "/metrics", NULL, NULL), 200);
        T_CHECK_EQ(ta_status(s.port, "GET", "/api/v1/units", NULL, NULL), 401);
        T_CHECK_EQ(ta_status(s.port, "GET", "/api/v1/units", t, NULL), 200);
        stop_srv(&s);
    }
}

/* ---- tokens: storage, HTTP management, expiry, revocation --------------------------------------
 */

/* The stored hash of token name (32 bytes into out); 1 when found. */
static int stored_hash(const char *db_path, const char *name, unsigned char out[32])
{
    sqlite3 *db = NULL;
    sqlite3_stmt *st = NULL;
    int ok = 0;
    if (sqlite3_open(db_path, &db) == SQLITE_OK &&
        sqlite3_prepare_v2(db, "SELECT hash FROM tokens WHERE name = ?1", -1, &st, NULL) ==
            SQLITE_OK &&
        sqlite3_bind_text(st, 1, name, -1, SQLITE_STATIC) == SQLITE_OK &&
        sqlite3_step(st) == SQLITE_ROW && sqlite3_column_bytes(st, 0) == 32) {
        memcpy(out, sqlite3_column_blob(st, 0), 32);
        ok = 1;
    }
    sqlite3_finalize(st);
    sqlite3_close(db);
    return ok;
}

T_TEST(auth_tokens_expiry_revocation)
{
    if (tc_sqlite_only("auth_tokens_expiry_revocation"))
        return;
    tc_server s;
    char adm[128], cli_tok[128], *out = NULL, body[160];
    unsigned char want[32], got[32];
    tc_resp r;
    if (start_srv(&s, NULL) != 0) {
        T_CHECK(0);
        return;
    }
    T_CHECK_EQ(ta_token_create(s.db, "admin", "adm", NULL, adm, sizeof adm), 0);
    /* hr_ + 64 hex digits = 256 random bits; stored only as BLAKE2b-256 of the text */
    T_CHECK_EQ(strlen(adm), 3 + 64);
    T_CHECK(strncmp(adm, "hr_", 3) == 0 && strspn(adm + 3, "0123456789abcdef") == 64);
    T_CHECK(sodium_init() >= 0);
    crypto_generichash(want, sizeof want, (const unsigned char *)adm, strlen(adm), NULL, 0);
    T_CHECK(stored_hash(s.db, "adm", got) && memcmp(want, got, 32) == 0);
    {
        const char *args[] = {"token", "list", "--db", s.db, NULL};
        T_CHECK_EQ(tc_run(args, &out, NULL), 0);
        T_CHECK(out && strstr(out, "adm") && strstr(out, "admin") && !strstr(out, adm + 3));
        free(out);
        out = NULL;
    }
    /* usage errors of the CLI: exit 2, nothing created */
    T_CHECK_EQ(ta_token_create(s.db, "root", "bad1", NULL, cli_tok, sizeof cli_tok), 2);
    T_CHECK_EQ(ta_token_create(s.db, "viewer", "bad2", "0", cli_tok, sizeof cli_tok), 2);
    T_CHECK_EQ(ta_token_create(s.db, "viewer", "bad name", NULL, cli_tok, sizeof cli_tok), 2);
    T_CHECK_EQ(ta_token_create(s.db, "viewer", "adm", NULL, cli_tok, sizeof cli_tok), 2);

    /* over HTTP, for admins: the secret once, in the 201 */
    T_CHECK_EQ(ta_request(s.port, "POST", "/api/v1/tokens", adm, NULL,
                          "{\"name\":\"ci\",\"role\":\"viewer\",\"expires_days\":30}", &r),
               0);
    T_CHECK_EQ(r.status, 201);
    char ci[128] = "";
    {
        cJSON *o = json_of(&r);
        snprintf(ci, sizeof ci, "%s", member_str(o, "token") ? member_str(o, "token") : "");
        T_CHECK_STR(member_str(o, "role"), "viewer");
        T_CHECK_EQ(member_num(o, "expires_days"), 30);
        cJSON_Delete(o);
    }
    tc_resp_fini(&r);
    T_CHECK_EQ(strlen(ci), 67);
    T_CHECK_EQ(ta_status(s.port, "GET", "/api/v1/units", ci, NULL), 200);
    T_CHECK_EQ(ta_status(s.port, "POST", "/api/v1/units", ci, ta_unit_json), 403);
    T_CHECK_EQ(ta_request(s.port, "POST", "/api/v1/tokens", adm, NULL,
                          "{\"name\":\"ci\",\"role\":\"viewer\"}", &r),
               0);
    T_CHECK(ta_is_problem(&r, 409));
    tc_resp_fini(&r);
    T_CHECK_EQ(ta_request(s.port, "POST", "/api/v1/tokens", adm, NULL,
                          "{\"name\":\"x2\",\"role\":\"root\"}", &r),
               0);
    T_CHECK(ta_is_problem(&r, 422) && strstr(r.body, "\"pointer\":\"/role\""));
    tc_resp_fini(&r);
    /* the list: names, roles, times, never a secret or hash */
    T_CHECK_EQ(ta_request(s.port, "GET", "/api/v1/tokens", adm, NULL, NULL, &r), 0);
    {
        cJSON *o = json_of(&r), *t;
        T_CHECK_EQ(member_num(o, "total"), 2);
        cJSON_ArrayForEach(t, cJSON_GetObjectItemCaseSensitive(o, "tokens"))
        {
            T_CHECK(!cJSON_HasObjectItem(t, "hash") && !cJSON_HasObjectItem(t, "token"));
            if (strcmp(member_str(t, "name"), "ci") == 0) {
                T_CHECK_STR(member_str(t, "created_by"), "adm");
                T_CHECK(member_str(t, "expires_at") != NULL);
                T_CHECK(member_str(t, "last_used") != NULL); /* it was just used */
            }
        }
        cJSON_Delete(o);
    }
    T_CHECK(r.body && !strstr(r.body, ci + 3) && !strstr(r.body, adm + 3));
    tc_resp_fini(&r);

    /* expiry: the same token once its expiry time has passed */
    T_CHECK_EQ(sql(s.db, "UPDATE tokens SET expires_at = '2000-01-01T00:00:00Z' WHERE name = 'ci'"),
               SQLITE_OK);
    T_CHECK_EQ(ta_request(s.port, "GET", "/api/v1/units", ci, NULL, NULL, &r), 0);
    T_CHECK(ta_is_problem(&r, 401) && strstr(r.body, "expired"));
    tc_resp_fini(&r);

    /* revocation over HTTP */
    T_CHECK_EQ(ta_request(s.port, "POST", "/api/v1/tokens", adm, NULL,
                          "{\"name\":\"ci2\",\"role\":\"engineer\"}", &r),
               0);
    {
        cJSON *o = json_of(&r);
        snprintf(ci, sizeof ci, "%s", member_str(o, "token") ? member_str(o, "token") : "");
        cJSON_Delete(o);
    }
    tc_resp_fini(&r);
    T_CHECK_EQ(ta_status(s.port, "POST", "/api/v1/units", ci, ta_unit_json), 201);
    T_CHECK_EQ(ta_status(s.port, "DELETE", "/api/v1/tokens/ci2", adm, NULL), 204);
    T_CHECK_EQ(ta_request(s.port, "GET", "/api/v1/units", ci, NULL, NULL, &r), 0);
    T_CHECK(ta_is_problem(&r, 401) && strstr(r.body, "revoked"));
    tc_resp_fini(&r);
    T_CHECK_EQ(ta_status(s.port, "DELETE", "/api/v1/tokens/ci2", adm, NULL), 404);

    /* revocation by the CLI, while the server runs */
    T_CHECK_EQ(ta_token_create(s.db, "viewer", "cli1", "7", cli_tok, sizeof cli_tok), 0);
    T_CHECK_EQ(ta_status(s.port, "GET", "/api/v1/jobs", cli_tok, NULL), 200);
    {
        const char *args[] = {"token", "revoke", "cli1", "--db", s.db, NULL};
        T_CHECK_EQ(tc_run(args, &out, NULL), 0);
        free(out);
        out = NULL;
        T_CHECK_EQ(tc_run(args, &out, NULL), 2); /* revoked already */
        free(out);
        out = NULL;
    }
    T_CHECK_EQ(ta_status(s.port, "GET", "/api/v1/jobs", cli_tok, NULL), 401);
    /* revoking the admin token too leaves no valid token, yet the server stays closed */
    snprintf(body, sizeof body, "/api/v1/tokens/adm");
    T_CHECK_EQ(ta_status(s.port, "DELETE", body, adm, NULL), 204);
    T_CHECK_EQ(ta_status(s.port, "GET", "/api/v1/units", NULL, NULL), 401);
    T_CHECK_EQ(ta_status(s.port, "GET", "/api/v1/units", adm, NULL), 401);
    /* no secret ever reaches the log */
    {
        FILE *f = fopen(s.log, "r");
        char line[2048];
        int leaked = 0;
        while (f && fgets(line, sizeof line, f))
            leaked |= strstr(line, adm + 3) != NULL || strstr(line, cli_tok + 3) != NULL;
        if (f)
            fclose(f);
        T_CHECK(f != NULL && !leaked);
    }
    stop_srv(&s);
}

/* ---- the failure slow-down ----------------------------------------------------------------------
 */

/* GET path from source address src (a loopback address other than 127.0.0.1): the status. */
static int status_from(const char *src, unsigned port, const char *path, const char *token)
{
    struct sockaddr_in a, me;
    struct timeval tv = {60, 0};
    char buf[4096];
    int fd = socket(AF_INET, SOCK_STREAM, 0), st = 0;
    size_t n = 0;
    if (fd < 0)
        return 0;
    memset(&me, 0, sizeof me);
    me.sin_family = AF_INET;
    inet_pton(AF_INET, src, &me.sin_addr);
    memset(&a, 0, sizeof a);
    a.sin_family = AF_INET;
    a.sin_port = htons((unsigned short)port);
    a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    setsockopt(fd, SOL_SOCKET, SO_RCVTIMEO, &tv, sizeof tv);
    if (bind(fd, (struct sockaddr *)&me, sizeof me) == 0 &&
        connect(fd, (struct sockaddr *)&a, sizeof a) == 0) {
        int k = snprintf(buf, sizeof buf,
                         "GET %s HTTP/1.1\r\nHost: x\r\nConnection: close\r\nAuthorization: "
                         "Bearer %s\r\n\r\n",
                         path, token);
        if (send(fd, buf, (size_t)k, MSG_NOSIGNAL) == k) {
            ssize_t got;
            while (n < sizeof buf - 1 && (got = recv(fd, buf + n, sizeof buf - 1 - n, 0)) > 0)
                n += (size_t)got;
            buf[n] = '\0';
            sscanf(buf, "HTTP/1.%*d %d", &st);
        }
    }
    close(fd);
    return st;
}

T_TEST(auth_failures_slowed_per_address)
{
    tc_server s;
    char tok[128], hdr[64];
    tc_resp r;
    if (start_srv(&s, NULL) != 0) {
        T_CHECK(0);
        return;
    }
    T_CHECK_EQ(ta_token_create(s.db, "viewer", "v", NULL, tok, sizeof tok), 0);
    /* requests without a token are not guesses: never slowed */
    for (int i = 0; i < SRV_AUTH_FAIL_MAX + 5; i++)
        T_CHECK_EQ(ta_status(s.port, "GET", "/api/v1/units", NULL, NULL), 401);
    for (int i = 0; i < SRV_AUTH_FAIL_MAX; i++)
        T_CHECK_EQ(ta_status(s.port, "GET", "/api/v1/units", "hr_guess", NULL), 401);
    T_CHECK_EQ(ta_request(s.port, "GET", "/api/v1/units", "hr_guess", NULL, NULL, &r), 0);
    T_CHECK(ta_is_problem(&r, 429));
    {
        long wait = tc_header(&r, "Retry-After", hdr, sizeof hdr) ? atol(hdr) : 0;
        T_CHECK(wait >= 1 && wait <= SRV_AUTH_FAIL_WINDOW_S + 1);
    }
    tc_resp_fini(&r);
    /* the whole address waits (a right guess must not show), other addresses do not */
    T_CHECK_EQ(ta_status(s.port, "GET", "/api/v1/units", tok, NULL), 429);
    T_CHECK_EQ(status_from("127.0.0.2", s.port, "/api/v1/units", tok), 200);
    T_CHECK_EQ(status_from("127.0.0.2", s.port, "/api/v1/units", "hr_guess"), 401);
    T_CHECK_EQ(ta_status(s.port, "GET", "/healthz", NULL, NULL), 200);
    stop_srv(&s);
}

/* ---- audit and created_by -----------------------------------------------------------------------
 */

typedef struct step {
    const char *token_name; /* NULL = none */
    const char *method;
    char path[64];
    const char *body;
    int want;
    char request_id[24];
} step;

/* One displacement channel at the test unit's upper bearing. */
static const char meas_json[] =
    "{\"title\":\"audit run\",\"sample_rate_hz\":100,\"channels\":[{\"name\":\"d\","
    "\"kind\":\"displacement\",\"bearing\":\"upper\",\"angle_deg\":0,\"samples\":[0,1e-6,"
    "2e-6,1e-6]}]}";

T_TEST(auth_audit_session)
{
    if (tc_sqlite_only("auth_audit_session"))
        return;
    tc_server s;
    const char *extra[] = {"--workers", "1", NULL};
    char tok[3][128], path[96];
    const char *names[] = {"view", "eng", "adm"};
    long anon_unit, unit;
    tc_resp r;
    if (start_srv(&s, extra) != 0) {
        T_CHECK(0);
        return;
    }
    anon_unit = post_unit(s.port, NULL); /* before any token: audited without a name */
    T_CHECK(anon_unit > 0);
    T_CHECK_EQ(ta_token_create(s.db, "viewer", "view", NULL, tok[0], sizeof tok[0]), 0);
    T_CHECK_EQ(ta_token_create(s.db, "engineer", "eng", NULL, tok[1], sizeof tok[1]), 0);
    T_CHECK_EQ(ta_token_create(s.db, "admin", "adm", NULL, tok[2], sizeof tok[2]), 0);
    unit = post_unit(s.port, tok[1]);
    T_CHECK(unit > 0);
    step steps[] = {
        {"view", "PUT", "", ta_unit_json, 403, ""},
        {NULL, "GET", "/api/v1/units", NULL, 401, ""},
        {"eng", "POST", "", ta_modal_json, 202, ""},
        {"eng", "POST", "", meas_json, 201, ""},
        {"adm", "DELETE", "/api/v1/measurements/999999", NULL, 404, ""},
        {"view", "GET", "/api/v1/units", NULL, 200, ""}, /* a read: not audited */
        {"eng", "GET", "/api/v1/audit", NULL, 403, ""},  /* a refusal: audited */
    };
    snprintf(steps[0].path, sizeof steps[0].path, "/api/v1/units/%ld", unit);
    snprintf(steps[2].path, sizeof steps[2].path, "/api/v1/units/%ld/analyses", unit);
    snprintf(steps[3].path, sizeof steps[3].path, "/api/v1/units/%ld/measurements", unit);
    const size_t n_steps = sizeof steps / sizeof steps[0];
    long job = 0, meas = 0;
    for (size_t i = 0; i < n_steps; i++) {
        const char *t = NULL;
        for (int k = 0; k < 3; k++)
            if (steps[i].token_name && strcmp(steps[i].token_name, names[k]) == 0)
                t = tok[k];
        T_CHECK_EQ(ta_request(s.port, steps[i].method, steps[i].path, t, NULL, steps[i].body, &r),
                   0);
        T_CHECK_EQ(r.status, steps[i].want);
        tc_header(&r, "X-Request-Id", steps[i].request_id, sizeof steps[i].request_id);
        if (r.status == 202) {
            cJSON *o = json_of(&r);
            job = member_num(o, "id");
            T_CHECK_STR(member_str(o, "created_by"), "eng");
            cJSON_Delete(o);
        }
        if (r.status == 201) {
            cJSON *o = json_of(&r);
            meas = member_num(o, "id");
            T_CHECK_STR(member_str(o, "created_by"), "eng");
            cJSON_Delete(o);
        }
        tc_resp_fini(&r);
    }
    /* the log: the anonymous POST, the engineer's POST, then every step but the read */
    T_CHECK_EQ(ta_request(s.port, "GET", "/api/v1/audit", tok[2], NULL, NULL, &r), 0);
    T_CHECK_EQ(r.status, 200);
    {
        cJSON *o = json_of(&r), *rows = cJSON_GetObjectItemCaseSensitive(o, "audit");
        const cJSON *row;
        size_t k = 0;
        T_CHECK_EQ(member_num(o, "total"), 2 + (long)n_steps - 1);
        row = cJSON_GetArrayItem(rows, 0);
        T_CHECK_STR(member_str(row, "method"), "POST");
        T_CHECK_STR(member_str(row, "path"), "/api/v1/units");
        T_CHECK_EQ(member_num(row, "status"), 201);
        T_CHECK(cJSON_IsNull(cJSON_GetObjectItemCaseSensitive(row, "token")));
        T_CHECK_STR(member_str(row, "remote"), "127.0.0.1");
        row = cJSON_GetArrayItem(rows, 1);
        T_CHECK_STR(member_str(row, "token"), "eng");
        T_CHECK_STR(member_str(row, "role"), "engineer");
        T_CHECK_EQ(member_num(row, "status"), 201);
        for (size_t i = 0; i < n_steps; i++) {
            if (steps[i].want == 200)
                continue;
            row = cJSON_GetArrayItem(rows, (int)(2 + k++));
            T_CHECK_STR(member_str(row, "method"), steps[i].method);
            T_CHECK_STR(member_str(row, "path"), steps[i].path);
            T_CHECK_EQ(member_num(row, "status"), steps[i].want);
            T_CHECK_STR(member_str(row, "request_id"), steps[i].request_id);
            if (steps[i].token_name)
                T_CHECK_STR(member_str(row, "token"), steps[i].token_name);
            else
                T_CHECK(cJSON_IsNull(cJSON_GetObjectItemCaseSensitive(row, "token")));
            T_CHECK(member_str(row, "time") && strlen(member_str(row, "time")) >= 20);
        }
        T_CHECK_EQ(cJSON_GetArraySize(rows), 2 + (int)k);
        cJSON_Delete(o);
    }
    tc_resp_fini(&r);
    /* since= and paging with Link rel="next" */
    T_CHECK_EQ(ta_request(s.port, "GET", "/api/v1/audit?since=2999-01-01T00:00:00Z", tok[2], NULL,
                          NULL, &r),
               0);
    {
        cJSON *o = json_of(&r);
        T_CHECK_EQ(member_num(o, "total"), 0);
        cJSON_Delete(o);
    }
    tc_resp_fini(&r);
    T_CHECK_EQ(ta_status(s.port, "GET", "/api/v1/audit?since=yesterday", tok[2], NULL), 400);
    T_CHECK_EQ(ta_request(s.port, "GET", "/api/v1/audit?limit=2", tok[2], NULL, NULL, &r), 0);
    {
        char link[256];
        cJSON *o = json_of(&r);
        T_CHECK_EQ(cJSON_GetArraySize(cJSON_GetObjectItemCaseSensitive(o, "audit")), 2);
        T_CHECK(tc_header(&r, "Link", link, sizeof link) &&
                strcmp(link, "</api/v1/audit?limit=2&offset=2>; rel=\"next\"") == 0);
        cJSON_Delete(o);
    }
    tc_resp_fini(&r);
    /* append-only, whoever asks: the triggers refuse SQL too */
    T_CHECK(sql(s.db, "UPDATE audit SET status = 200") != SQLITE_OK);
    T_CHECK(sql(s.db, "DELETE FROM audit") != SQLITE_OK);
    /* created_by on units and jobs (and measurements, stamped the same way) */
    snprintf(path, sizeof path, "/api/v1/units/%ld", unit);
    T_CHECK_EQ(ta_request(s.port, "GET", path, tok[0], NULL, NULL, &r), 0);
    {
        cJSON *o = json_of(&r);
        T_CHECK_STR(member_str(o, "created_by"), "eng");
        cJSON_Delete(o);
    }
    tc_resp_fini(&r);
    snprintf(path, sizeof path, "/api/v1/units/%ld", anon_unit);
    T_CHECK_EQ(ta_request(s.port, "GET", path, tok[0], NULL, NULL, &r), 0);
    {
        cJSON *o = json_of(&r);
        T_CHECK(cJSON_IsNull(cJSON_GetObjectItemCaseSensitive(o, "created_by")));
        cJSON_Delete(o);
    }
    tc_resp_fini(&r);
    const char *const kinds[] = {"jobs", "measurements"};
    for (int i = 0; i < 2; i++) {
        snprintf(path, sizeof path, "/api/v1/%s/%ld", kinds[i], i == 0 ? job : meas);
        T_CHECK_EQ(ta_request(s.port, "GET", path, tok[0], NULL, NULL, &r), 0);
        cJSON *o = json_of(&r);
        T_CHECK_EQ(r.status, 200);
        T_CHECK_STR(member_str(o, "created_by"), "eng");
        cJSON_Delete(o);
        tc_resp_fini(&r);
    }
    stop_srv(&s);
}

/* ---- secure by default ---------------------------------------------------------------------- */

T_TEST(auth_listen_decision)
{
    char msg[512];
    tc_server s;
    FILE *f;
    char line[1024];
    int said = 0;
    T_CHECK(srv_auth_is_loopback("127.0.0.1") && srv_auth_is_loopback("127.8.9.10"));
    T_CHECK(srv_auth_is_loopback("localhost"));
    T_CHECK(!srv_auth_is_loopback("0.0.0.0") && !srv_auth_is_loopback("128.0.0.1"));
    T_CHECK(!srv_auth_is_loopback("192.0.2.2") && !srv_auth_is_loopback("10.127.0.1"));
    T_CHECK_EQ(srv_auth_listen_ok("127.0.0.1", 0, 0, msg, sizeof msg), 1);
    T_CHECK_EQ(srv_auth_listen_ok("0.0.0.0", 1, 0, msg, sizeof msg), 1);
    T_CHECK_EQ(srv_auth_listen_ok("0.0.0.0", 0, 1, msg, sizeof msg), 1);
    T_CHECK_EQ(srv_auth_listen_ok("0.0.0.0", 0, 0, msg, sizeof msg), 0);
    T_CHECK(strstr(msg, "hydrorotor token create") && strstr(msg, "--allow-anonymous"));
    T_CHECK_EQ(srv_auth_listen_ok("192.0.2.2", 0, 0, msg, sizeof msg), 0);

    /* the binary refuses before it binds anything: no token, every address */
    {
        const char *extra[] = {"--listen", "0.0.0.0:0", NULL};
        T_CHECK(tc_server_init(&s) == 0);
        T_CHECK(tc_server_start(&s, extra) != 0);
        f = fopen(s.log, "r");
        while (f && fgets(line, sizeof line, f))
            said |= strstr(line, "refusing to serve 0.0.0.0") && strstr(line, "token create");
        if (f)
            fclose(f);
        T_CHECK(said);
        tc_server_cleanup(&s);
    }
    /* --allow-anonymous on 0.0.0.0 inside a network namespace of our own (nothing outside can
     * reach it): it starts, warns at start and in /healthz */
    if (system("unshare -n true 2>/dev/null") != 0) {
        printf("auth_listen_decision: no network namespace here; the decision function is "
               "tested directly\n");
        return;
    }
    {
        char cmd[4096], out_path[400];
        T_CHECK(tc_server_init(&s) == 0);
        snprintf(out_path, sizeof out_path, "%s/healthz.json", s.dir);
        snprintf(cmd, sizeof cmd,
                 "unshare -n sh -c 'ip link set lo up 2>/dev/null; \"%s\" serve --db \"%s\" "
                 "--listen 0.0.0.0:0 --port-file \"%s/port\" --web \"%s/web\" --workers 1 "
                 "--allow-anonymous 2>\"%s\" & pid=$!; i=0; while [ ! -s \"%s/port\" ] && "
                 "[ $i -lt 600 ]; do sleep 0.1; i=$((i+1)); done; curl -s "
                 "http://127.0.0.1:$(cat \"%s/port\")/healthz >\"%s\"; kill $pid; wait $pid'",
                 tc_bin(), s.db, s.dir, t_srcdir(), s.log, s.dir, s.dir, out_path);
        T_CHECK_EQ(system(cmd), 0);
        f = fopen(out_path, "r");
        line[0] = '\0';
        if (f) {
            if (!fgets(line, sizeof line, f))
                line[0] = '\0';
            fclose(f);
        }
        T_CHECK(strstr(line, "\"status\":\"ok\"") && strstr(line, "\"warning\":"));
        said = 0;
        f = fopen(s.log, "r");
        while (f && fgets(line, sizeof line, f))
            said |= strstr(line, "warn") && strstr(line, "--allow-anonymous") != NULL;
        if (f)
            fclose(f);
        T_CHECK(said);
        tc_server_cleanup(&s);
    }
}

/* ---- per-token job cap ------------------------------------------------------------------------
 */

/* --max-jobs-per-client 2 counts a token's jobs, not its address's: with one worker busy,
 * engineer A's third job is 429 with Retry-After while engineer B on the same address still
 * gets 202 (two plant systems on one host are two clients). */
T_TEST(auth_job_cap_follows_the_token)
{
    /* examples/requests/kaplan_45mw_bifurcation.json: ~10 s, so the first job is still running */
    static const char long_job[] =
        "{\"type\":\"bifurcation\",\"speed_rpm\":{\"from\":300,\"to\":500,\"steps\":101},"
        "\"transient_revolutions\":400,\"sections\":200,\"initial\":\"static\",\"model\":"
        "\"reduced\","
        "\"reduction\":{\"method\":\"iterated_irs\",\"iterations\":5,\"masters\":{\"nodes\":[1,8]}}"
        "}";
    const char *extra[] = {"--workers", "1", "--max-jobs-per-client", "2", NULL};
    char a[128], b[128], path[64], ra[16];
    long jobs[4] = {0, 0, 0, 0};
    tc_server s;
    tc_resp r;
    if (start_srv(&s, extra) != 0) {
        T_CHECK(0);
        return;
    }
    T_CHECK_EQ(ta_token_create(s.db, "engineer", "plant-a", NULL, a, sizeof a), 0);
    T_CHECK_EQ(ta_token_create(s.db, "engineer", "plant-b", NULL, b, sizeof b), 0);
    long unit = 0;
    {
        /* the 45 MW example: the bifurcation needs its turbine */
        char file[1024], *text = NULL;
        size_t len = 0;
        snprintf(file, sizeof file, "%s/examples/kaplan_45mw.json", t_srcdir());
        if (srv_cli_read_file(file, 1 << 20, &text, &len, NULL) == CORE_OK &&
            ta_request(s.port, "POST", "/api/v1/units", a, NULL, text, &r) == 0) {
            cJSON *o = json_of(&r);
            unit = r.status == 201 ? member_num(o, "id") : 0;
            cJSON_Delete(o);
            tc_resp_fini(&r);
        }
        free(text);
    }
    T_CHECK(unit > 0);
    snprintf(path, sizeof path, "/api/v1/units/%ld/analyses", unit);
    for (int i = 0; i < 3; i++) {
        T_CHECK_EQ(ta_request(s.port, "POST", path, a, NULL, long_job, &r), 0);
        if (i < 2) {
            T_CHECK_EQ(r.status, 202);
            cJSON *o = json_of(&r);
            jobs[i] = member_num(o, "id");
            cJSON_Delete(o);
        } else {
            T_CHECK_EQ(r.status, 429);
            T_CHECK(ta_is_problem(&r, 429));
            T_CHECK(tc_header(&r, "Retry-After", ra, sizeof ra) && atoi(ra) > 0);
            T_CHECK(r.body && strstr(r.body, "token:plant-a") != NULL);
        }
        tc_resp_fini(&r);
    }
    T_CHECK_EQ(ta_request(s.port, "POST", path, b, NULL, long_job, &r), 0);
    T_CHECK_EQ(r.status, 202);
    {
        cJSON *o = json_of(&r);
        jobs[2] = member_num(o, "id");
        cJSON_Delete(o);
    }
    tc_resp_fini(&r);
    for (int i = 0; i < 3; i++) {
        snprintf(path, sizeof path, "/api/v1/jobs/%ld", jobs[i]);
        T_CHECK(jobs[i] > 0);
        int st = ta_status(s.port, "DELETE", path, i == 2 ? b : a, NULL);
        T_CHECK(st == 202 || st == 204); /* running: cancel requested; queued: cancelled */
    }
    stop_srv(&s);
}
