/* tests/server/test_faults_http.c — exhaustion and bad input against the real binary (issue
 * 11): the job wall-time limit frees its worker, per-client caps on jobs and connections
 * (429 + Retry-After), uploads refused before their body is read, U+0000 in names refused at
 * the pointer, and a server under a file-size limit (ulimit -f) that keeps running and says
 * in /healthz why it cannot store anything. */
#include <arpa/inet.h>
#include <dirent.h>
#include <netinet/in.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include <time.h>
#include <unistd.h>

#include <cjson/cJSON.h>

#include "server/cli.h"
#include "tests/server/http_client.h"
#include "tests/t.h"

/* ~1000 eigen-solutions: seconds even in the release build */
/* examples/requests/kaplan_45mw_bifurcation.json: ~1 s a speed step in the ASan build, ~10 s
 * in all, far past the 1 s --job-timeout below on any machine (a 1001-speed Campbell takes
 * under a second and finished before the limit when the machine was idle) */
static const char long_job[] =
    "{\"type\":\"bifurcation\",\"speed_rpm\":{\"from\":300,\"to\":500,\"steps\":101},"
    "\"transient_revolutions\":400,\"sections\":200,\"initial\":\"static\",\"model\":\"reduced\","
    "\"reduction\":{\"method\":\"iterated_irs\",\"iterations\":5,\"masters\":{\"nodes\":[1,8]}}}";
static const char short_job[] = "{\"type\":\"modal\",\"speed_rpm\":150,\"modes\":2}";

static void sleep_ms(long ms)
{
    struct timespec ts = {ms / 1000, (ms % 1000) * 1000000L};
    nanosleep(&ts, NULL);
}

/* examples/kaplan_45mw.json (malloc'd), NULL when unreadable. */
static char *example_unit(void)
{
    char path[1024], *text = NULL;
    size_t len = 0;
    snprintf(path, sizeof path, "%s/examples/kaplan_45mw.json", t_srcdir());
    return srv_cli_read_file(path, 1 << 20, &text, &len, NULL) == CORE_OK ? text : NULL;
}

static int start(tc_server *s, const char *const *extra)
{
    if (tc_server_init(s) != 0 || tc_server_start(s, extra) != 0) {
        printf("cannot start %s\n", tc_bin());
        tc_server_dump_log(s);
        tc_server_cleanup(s);
        return -1;
    }
    return 0;
}

static void finish(tc_server *s)
{
    T_CHECK_EQ(tc_server_stop(s), 0);
    tc_server_cleanup(s);
}

/* The number member key of a JSON body; -1 when absent. */
static double body_num(const tc_resp *r, const char *key)
{
    cJSON *o = r->body ? cJSON_Parse(r->body) : NULL;
    const cJSON *v = cJSON_GetObjectItemCaseSensitive(o, key);
    double x = cJSON_IsNumber(v) ? v->valuedouble : -1;
    cJSON_Delete(o);
    return x;
}

/* POST the example unit; its id, 0 on failure. */
static long post_example(unsigned port)
{
    char *unit = example_unit();
    tc_resp r;
    long id = 0;
    if (unit && tc_json(port, "POST", "/api/v1/units", unit, &r) == 0) {
        if (r.status == 201)
            id = (long)body_num(&r, "id");
        tc_resp_fini(&r);
    }
    free(unit);
    return id;
}

/* POST an analysis; the job id (0 when refused), *status the reply's status. */
static long post_job(unsigned port, long unit, const char *req, int *status, tc_resp *keep)
{
    char path[96];
    tc_resp r;
    long jid = 0;
    snprintf(path, sizeof path, "/api/v1/units/%ld/analyses", unit);
    *status = tc_json(port, "POST", path, req, &r) == 0 ? r.status : 0;
    if (*status == 202)
        jid = (long)body_num(&r, "id");
    if (keep)
        *keep = r;
    else
        tc_resp_fini(&r);
    return jid;
}

/* Wait (up to ms) for job jid to leave queued/running; its final job document (caller
 * frees), NULL on timeout. */
static cJSON *wait_job(unsigned port, long jid, long ms)
{
    char path[64];
    snprintf(path, sizeof path, "/api/v1/jobs/%ld", jid);
    for (long t = 0; t < ms; t += 100) {
        tc_resp r;
        cJSON *o = NULL;
        if (tc_get(port, path, &r) == 0 && r.status == 200)
            o = cJSON_Parse(r.body);
        tc_resp_fini(&r);
        const cJSON *st = cJSON_GetObjectItemCaseSensitive(o, "status");
        if (cJSON_IsString(st) && strcmp(st->valuestring, "queued") != 0 &&
            strcmp(st->valuestring, "running") != 0)
            return o;
        cJSON_Delete(o);
        sleep_ms(100);
    }
    return NULL;
}

static const char *jstr(const cJSON *o, const char *a, const char *b)
{
    const cJSON *v = cJSON_GetObjectItemCaseSensitive(o, a);
    if (b)
        v = cJSON_GetObjectItemCaseSensitive(v, b);
    return cJSON_IsString(v) ? v->valuestring : NULL;
}

/* --job-timeout 1 with one worker: the long job ends failed within a few seconds with a
 * problem document naming the limit, and the freed worker then runs a short job. */
T_TEST(srv_faults_job_timeout_frees_worker)
{
    tc_server s;
    const char *extra[] = {"--workers", "1", "--job-timeout", "1", NULL};
    int st = 0;
    if (start(&s, extra) != 0) {
        T_CHECK(0);
        return;
    }
    long unit = post_example(s.port);
    T_CHECK(unit > 0);
    long slow = post_job(s.port, unit, long_job, &st, NULL);
    T_CHECK_EQ(st, 202);
    long quick = post_job(s.port, unit, short_job, &st, NULL);
    T_CHECK_EQ(st, 202);
    cJSON *a = wait_job(s.port, slow, 30000);
    T_CHECK_STR(jstr(a, "status", NULL), "failed");
    const char *detail = jstr(a, "error", "detail");
    T_CHECK(detail && strstr(detail, "wall-time limit of 1 s"));
    T_CHECK_STR(jstr(a, "error", "code"), "CORE_E_LIMIT");
    cJSON *b = wait_job(s.port, quick, 30000);
    T_CHECK_STR(jstr(b, "status", NULL), "succeeded");
    cJSON_Delete(a);
    cJSON_Delete(b);
    finish(&s);
}

/* --max-jobs-per-client 2: a third job from the same address while two are queued or
 * running is 429 with Retry-After; after a cancel frees a slot, a job is accepted again. */
T_TEST(srv_faults_jobs_per_client_cap)
{
    tc_server s;
    const char *extra[] = {"--workers", "1", "--max-jobs-per-client", "2", NULL};
    char ra[16], path[64];
    int st = 0;
    tc_resp r;
    if (start(&s, extra) != 0) {
        T_CHECK(0);
        return;
    }
    long unit = post_example(s.port);
    long j1 = post_job(s.port, unit, long_job, &st, NULL);
    long j2 = post_job(s.port, unit, long_job, &st, NULL);
    T_CHECK(j1 > 0 && j2 > 0);
    post_job(s.port, unit, long_job, &st, &r);
    T_CHECK_EQ(st, 429);
    T_CHECK(tc_header(&r, "Retry-After", ra, sizeof ra) && atoi(ra) > 0);
    T_CHECK(r.body && strstr(r.body, "\"status\":429") && strstr(r.body, "2 jobs"));
    tc_resp_fini(&r);
    snprintf(path, sizeof path, "/api/v1/jobs/%ld", j2);
    T_CHECK_EQ(tc_request(s.port, "DELETE", path, NULL, NULL, 0, &r), 0);
    tc_resp_fini(&r);
    long j3 = post_job(s.port, unit, short_job, &st, NULL);
    T_CHECK_EQ(st, 202);
    snprintf(path, sizeof path, "/api/v1/jobs/%ld", j1);
    tc_request(s.port, "DELETE", path, NULL, NULL, 0, &r);
    tc_resp_fini(&r);
    cJSON *o = wait_job(s.port, j3, 30000);
    T_CHECK_STR(jstr(o, "status", NULL), "succeeded");
    cJSON_Delete(o);
    finish(&s);
}

static int connect_idle(unsigned port)
{
    struct sockaddr_in a;
    int fd = socket(AF_INET, SOCK_STREAM, 0);
    memset(&a, 0, sizeof a);
    a.sin_family = AF_INET;
    a.sin_port = htons((uint16_t)port);
    a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    if (fd >= 0 && connect(fd, (struct sockaddr *)&a, sizeof a) != 0) {
        close(fd);
        fd = -1;
    }
    return fd;
}

/* --max-conns-per-client 2: with two idle connections open, a request on a third gets 429
 * with Retry-After; once they close, the same request gets 200. */
T_TEST(srv_faults_conns_per_client_cap)
{
    tc_server s;
    const char *extra[] = {"--max-conns-per-client", "2", NULL};
    char ra[16];
    tc_resp r;
    if (start(&s, extra) != 0) {
        T_CHECK(0);
        return;
    }
    int a = connect_idle(s.port), b = connect_idle(s.port);
    T_CHECK(a >= 0 && b >= 0);
    sleep_ms(300); /* the daemon has accepted both */
    T_CHECK_EQ(tc_get(s.port, "/api/v1/units", &r), 0);
    T_CHECK_EQ(r.status, 429);
    T_CHECK(tc_header(&r, "Retry-After", ra, sizeof ra) && atoi(ra) > 0);
    T_CHECK(r.body && strstr(r.body, "more than 2 open connections"));
    tc_resp_fini(&r);
    close(a);
    close(b);
    sleep_ms(300);
    T_CHECK_EQ(tc_get(s.port, "/api/v1/units", &r), 0);
    T_CHECK_EQ(r.status, 200);
    tc_resp_fini(&r);
    finish(&s);
}

/* An upload is judged on its head: a 100 MB text/csv for a unit that does not exist is 404
 * and a wrong Content-Type 415, both without one byte of the body sent. */
T_TEST(srv_faults_upload_refused_before_body)
{
    tc_server s;
    tc_resp r;
    if (start(&s, NULL) != 0) {
        T_CHECK(0);
        return;
    }
    long unit = post_example(s.port);
    static const char missing[] = "POST /api/v1/units/999/measurements HTTP/1.1\r\nHost: x\r\n"
                                  "Content-Type: text/csv\r\nContent-Length: 100000000\r\n"
                                  "Connection: close\r\n\r\n";
    T_CHECK_EQ(tc_raw(s.port, missing, strlen(missing), &r), 0);
    T_CHECK_EQ(r.status, 404);
    T_CHECK(r.body && strstr(r.body, "unit 999 does not exist"));
    tc_resp_fini(&r);
    char head[256];
    snprintf(head, sizeof head,
             "POST /api/v1/units/%ld/measurements HTTP/1.1\r\nHost: x\r\nContent-Type: "
             "image/png\r\nContent-Length: 1000000\r\nConnection: close\r\n\r\n",
             unit);
    T_CHECK_EQ(tc_raw(s.port, head, strlen(head), &r), 0);
    T_CHECK_EQ(r.status, 415);
    tc_resp_fini(&r);
    finish(&s);
}

/* "\u0000" in a unit name would cut it short: 422 at /name, nothing stored. */
T_TEST(srv_faults_nul_in_name_refused)
{
    tc_server s;
    tc_resp r;
    if (start(&s, NULL) != 0) {
        T_CHECK(0);
        return;
    }
    static const char name[] = "\"45 MW low-head Kaplan unit (Gustavsson 2008, paper F)\"";
    char *unit = example_unit();
    char *p = unit ? strstr(unit, name) : NULL;
    T_CHECK(p != NULL);
    if (p) {
        char *bad = malloc(strlen(unit) + 16);
        *p = '\0';
        sprintf(bad, "%s\"Exam\\u0000ple\"%s", unit, p + strlen(name));
        T_CHECK_EQ(tc_json(s.port, "POST", "/api/v1/units", bad, &r), 0);
        T_CHECK_EQ(r.status, 422);
        T_CHECK(r.body && strstr(r.body, "\"pointer\":\"/name\""));
        tc_resp_fini(&r);
        T_CHECK_EQ(tc_get(s.port, "/api/v1/units", &r), 0);
        T_CHECK(r.body && strstr(r.body, "\"units\":[]"));
        tc_resp_fini(&r);
        free(bad);
    }
    free(unit);
    finish(&s);
}

/* Under ulimit -f (512 KiB) the database soon cannot grow: the process must survive the
 * SIGXFSZ (ignored), refuse the write with a problem document, and /healthz answer 503 with
 * the reason. */
T_TEST(srv_faults_file_size_limit)
{
    tc_server s;
    tc_resp r;
    char wrapper[400], *unit = example_unit();
    const char *real = tc_bin();
    char real_abs[1024];
    char cwd[512];
    if (real[0] == '/')
        snprintf(real_abs, sizeof real_abs, "%s", real);
    else
        snprintf(real_abs, sizeof real_abs, "%s/%s", getcwd(cwd, sizeof cwd) ? cwd : ".", real);
    if (!unit || tc_server_init(&s) != 0) {
        T_CHECK(0);
        free(unit);
        return;
    }
    snprintf(wrapper, sizeof wrapper, "%s/limited.sh", s.dir);
    char script[1400];
    snprintf(script, sizeof script, "#!/bin/sh\nulimit -f 1024\nexec '%s' \"$@\"\n", real_abs);
    T_CHECK_EQ(tc_write_file(wrapper, script), 0);
    chmod(wrapper, 0755);
    char *saved = getenv("HYDROROTOR_BIN") ? strdup(getenv("HYDROROTOR_BIN")) : NULL;
    setenv("HYDROROTOR_BIN", wrapper, 1);
    int started = tc_server_start(&s, NULL) == 0;
    if (saved)
        setenv("HYDROROTOR_BIN", saved, 1);
    else
        unsetenv("HYDROROTOR_BIN");
    free(saved);
    T_CHECK(started);
    if (!started) {
        tc_server_dump_log(&s);
        tc_server_cleanup(&s);
        free(unit);
        return;
    }
    int refused = 0, stored = 0;
    for (int i = 0; i < 400 && !refused; i++) {
        if (tc_json(s.port, "POST", "/api/v1/units", unit, &r) != 0) {
            T_CHECK(0); /* the server died */
            break;
        }
        if (r.status == 201)
            stored++;
        else
            refused = r.status;
        tc_resp_fini(&r);
    }
    printf("stored %d units before the refusal %d\n", stored, refused);
    T_CHECK(stored > 0);
    T_CHECK_EQ(refused, 500);
    T_CHECK_EQ(tc_get(s.port, "/healthz", &r), 0);
    T_CHECK_EQ(r.status, 503);
    T_CHECK(r.body && (strstr(r.body, "full") || strstr(r.body, "I/O error")));
    printf("healthz: %s\n", r.body ? r.body : "");
    tc_resp_fini(&r);
    finish(&s);
    free(unit);
}

/* Heads over the server's own limits get problem documents, not libmicrohttpd's HTML: a
 * 12 KB query is 414, a 20 KB header 431 (both inside the connection pool, which the library
 * would otherwise answer itself). */
T_TEST(srv_faults_long_heads_get_problems)
{
    tc_server s;
    tc_resp r;
    char ct[64];
    if (start(&s, NULL) != 0) {
        T_CHECK(0);
        return;
    }
    size_t n = 12000;
    char *raw = malloc(n + 20000 + 256);
    if (!raw) {
        T_CHECK(0);
        finish(&s);
        return;
    }
    strcpy(raw, "GET /api/v1/units?x=");
    memset(raw + strlen(raw), 'a', n);
    strcpy(raw + 20 + n, " HTTP/1.1\r\nHost: x\r\nConnection: close\r\n\r\n");
    T_CHECK_EQ(tc_raw(s.port, raw, strlen(raw), &r), 0);
    T_CHECK_EQ(r.status, 414);
    T_CHECK(tc_header(&r, "Content-Type", ct, sizeof ct) &&
            strcmp(ct, "application/problem+json") == 0);
    T_CHECK(r.body && strstr(r.body, "\"title\":\"URI Too Long\""));
    tc_resp_fini(&r);
    strcpy(raw, "GET /api/v1/units HTTP/1.1\r\nHost: x\r\nConnection: close\r\nX-Big: ");
    size_t k = strlen(raw);
    memset(raw + k, 'b', 20000);
    strcpy(raw + k + 20000, "\r\n\r\n");
    T_CHECK_EQ(tc_raw(s.port, raw, strlen(raw), &r), 0);
    T_CHECK_EQ(r.status, 431);
    T_CHECK(tc_header(&r, "Content-Type", ct, sizeof ct) &&
            strcmp(ct, "application/problem+json") == 0);
    tc_resp_fini(&r);
    free(raw);
    finish(&s);
}

/* A CSV upload past SRV_SPOOL_BYTES (8 MiB) goes through the spool file and is stored whole:
 * 1.6 M samples of 6 bytes each (9.6 MB), every one read back in the count and in the
 * streamed raw download; the unlinked spool leaves nothing in the database's directory. */
T_TEST(srv_faults_large_upload_spooled)
{
    tc_server s;
    tc_resp r;
    enum { ROWS = 1600000 };
    static const char meta[] =
        "# {\"title\":\"big\",\"sample_rate_hz\":1000,\"channels\":[{\"name\":"
        "\"kp\",\"kind\":\"keyphasor\"}]}\nkp\n";
    if (start(&s, NULL) != 0) {
        T_CHECK(0);
        return;
    }
    long unit = post_example(s.port);
    size_t n = strlen(meta) + (size_t)ROWS * 6;
    char *csv = malloc(n + 1), path[96];
    T_CHECK(csv != NULL && unit > 0);
    if (csv) {
        memcpy(csv, meta, strlen(meta));
        for (size_t i = 0; i < ROWS; i++)
            memcpy(csv + strlen(meta) + 6 * i, i % 2 ? "0.125\n" : "-2.50\n", 6);
        csv[n] = '\0';
        snprintf(path, sizeof path, "/api/v1/units/%ld/measurements", unit);
        T_CHECK_EQ(tc_request(s.port, "POST", path, "text/csv", csv, n, &r), 0);
        T_CHECK_EQ(r.status, 201);
        long mid = (long)body_num(&r, "id");
        tc_resp_fini(&r);
        snprintf(path, sizeof path, "/api/v1/measurements/%ld", mid);
        T_CHECK_EQ(tc_get(s.port, path, &r), 0);
        T_CHECK_EQ(r.status, 200);
        T_CHECK_EQ((long)body_num(&r, "n_samples"), ROWS);
        tc_resp_fini(&r);
        /* and back as a stream (64 KiB pieces): every row, t = i / 1000 s */
        snprintf(path, sizeof path, "/api/v1/measurements/%ld?format=csv", mid);
        T_CHECK_EQ(tc_get(s.port, path, &r), 0);
        T_CHECK_EQ(r.status, 200);
        size_t lines = 0;
        for (size_t i = 0; i < r.len; i++)
            lines += r.body[i] == '\n';
        T_CHECK_EQ(lines, (size_t)ROWS + 2);
        T_CHECK(r.body && strstr(r.body, "\nt_s,kp\n0,-2.5\n0.001,0.125\n0.002,-2.5\n"));
        T_CHECK(r.len > 16 && strcmp(r.body + r.len - 16, "\n1599.999,0.125\n") == 0);
        tc_resp_fini(&r);
        free(csv);
    }
    /* no spool file left: only the database, its WAL/SHM, the log and the port file */
    DIR *d = opendir(s.dir);
    int left = 0;
    T_CHECK(d != NULL);
    for (struct dirent *de; d && (de = readdir(d)) != NULL;)
        left += strstr(de->d_name, "upload") != NULL;
    if (d)
        closedir(d);
    T_CHECK_EQ(left, 0);
    finish(&s);
}
