/* tests/server/test_measure_csv.c — through the real binary (STYLE X5): a plain logger CSV
 * (header row + data rows, no "# {json}" line) uploaded as multipart/form-data with its
 * channel descriptions in a "meta" part; what is missing named in the refusals; units and
 * requests with quantity strings ("600 mm", "150 MN/m", "150 rpm") stored in SI; warnings[]
 * for implausible values. The binary is HYDROROTOR_BIN. */
#include <math.h>
#include <pthread.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <cjson/cJSON.h>

#include "server/multipart.h"
#include "tests/server/http_client.h"
#include "tests/t.h"

#define BOUNDARY  "hr-7MA4YWxkTrZu0gW"
#define MULTIPART "multipart/form-data; boundary=" BOUNDARY

/* The shaft in millimetres, the bearings in MN/m, the density in g/cm3. */
static const char unit_mm[] =
    "{\"name\":\"csv unit\",\"materials\":{\"s\":{\"E\":\"206 GPa\",\"nu\":0.29,"
    "\"rho\":\"7.85 g/cm3\"}},\"shaft\":{\"sections\":[{\"length\":\"4000 mm\","
    "\"outer_diameter\":\"600 mm\",\"material\":\"s\",\"elements\":2}]},"
    "\"bearings\":[{\"name\":\"upper\",\"z\":0,\"k\":[[\"1000 MN/m\",0],[0,\"1 GN/m\"]]},"
    "{\"name\":\"lower\",\"z\":\"4 m\",\"k\":[[1e9,0],[0,1e9]]}]}";

static const char meta_part[] =
    "{\"title\":\"logger run 3\",\"speed_rpm\":\"150 rpm\",\"sample_rate_hz\":\"0.5 kHz\","
    "\"channels\":[{\"name\":\"d30\",\"kind\":\"displacement\",\"bearing\":\"upper\","
    "\"angle_deg\":30},{\"name\":\"kp\",\"kind\":\"keyphasor\"}]}";

/* As a logger exports it: a time column, the channels, CRLF line ends. */
static const char logger_csv[] = "t_s,d30,kp\r\n0,1.25e-4,0\r\n0.002,-2.5e-5,5\r\n"
                                 "0.004,3.5e-6,0\r\n0.006,7.75e-5,5\r\n";

static cJSON *body_json(const tc_resp *r)
{
    return r->body ? cJSON_ParseWithLengthOpts(r->body, r->len, NULL, 0) : NULL;
}

/* The error message at pointer of a problem document ("" when none). */
static const char *error_at(const cJSON *doc, const char *pointer)
{
    const cJSON *e;
    cJSON_ArrayForEach(e, cJSON_GetObjectItemCaseSensitive(doc, "errors"))
    {
        const cJSON *p = cJSON_GetObjectItemCaseSensitive(e, "pointer");
        const cJSON *m = cJSON_GetObjectItemCaseSensitive(e, "message");
        if (cJSON_IsString(p) && strcmp(p->valuestring, pointer) == 0 && cJSON_IsString(m))
            return m->valuestring;
    }
    return "";
}

/* A multipart body of the given parts (name, content type, content; NULL name ends). */
static char *multipart(const char *const parts[][3])
{
    size_t n = 64;
    for (size_t i = 0; parts[i][0]; i++)
        n += 160 + strlen(parts[i][2]);
    char *b = malloc(n), *p = b;
    if (!b)
        return NULL;
    for (size_t i = 0; parts[i][0]; i++)
        p += sprintf(p,
                     "--" BOUNDARY "\r\nContent-Disposition: form-data; name=\"%s\"; "
                     "filename=\"%s.txt\"\r\nContent-Type: %s\r\n\r\n%s\r\n",
                     parts[i][0], parts[i][0], parts[i][1], parts[i][2]);
    sprintf(p, "--" BOUNDARY "--\r\n");
    return b;
}

static int post(unsigned port, const char *path, const char *type, const char *body, tc_resp *r)
{
    return tc_request(port, "POST", path, type, body, strlen(body), r);
}

static double at(const cJSON *doc, const char *const *keys)
{
    const cJSON *o = doc;
    for (; *keys; keys++)
        o = (*keys)[0] >= '0' && (*keys)[0] <= '9' ? cJSON_GetArrayItem(o, atoi(*keys))
                                                   : cJSON_GetObjectItemCaseSensitive(o, *keys);
    return cJSON_IsNumber(o) ? o->valuedouble : NAN;
}

T_TEST(meas_csv_plain_logger_and_quantities)
{
    tc_server s;
    tc_resp r;
    if (tc_server_init(&s) != 0 || tc_server_start(&s, NULL) != 0) {
        printf("cannot start %s\n", tc_bin());
        tc_server_dump_log(&s);
        T_CHECK(0);
        return;
    }
    /* a unit typed in mm, MN/m, GPa, g/cm3: stored and returned in SI, no warnings */
    T_CHECK_EQ(post(s.port, "/api/v1/units", "application/json", unit_mm, &r), 0);
    T_CHECK_EQ(r.status, 201);
    cJSON *o = body_json(&r);
    long unit = (long)at(o, (const char *const[]){"id", NULL});
    T_CHECK_REL(at(o, (const char *const[]){"shaft", "sections", "0", "outer_diameter", NULL}), 0.6,
                1e-12);
    T_CHECK_REL(at(o, (const char *const[]){"shaft", "sections", "0", "length", NULL}), 4.0, 1e-12);
    T_CHECK_REL(at(o, (const char *const[]){"materials", "s", "rho", NULL}), 7850.0, 1e-12);
    T_CHECK_REL(at(o, (const char *const[]){"materials", "s", "E", NULL}), 2.06e11, 1e-12);
    T_CHECK_REL(at(o, (const char *const[]){"bearings", "0", "k", "1", "1", NULL}), 1e9, 1e-12);
    const cJSON *w = cJSON_GetObjectItemCaseSensitive(o, "warnings");
    T_CHECK(cJSON_IsArray(w) && cJSON_GetArraySize(w) == 0);
    cJSON_Delete(o);
    tc_resp_fini(&r);

    /* the wrong dimension: 422 at the pointer, nothing stored */
    char *bad = strdup(unit_mm);
    char *od = bad ? strstr(bad, "\"600 mm\"") : NULL;
    if (od)
        memcpy(od, "\"600 kg\"", 8);
    T_CHECK_EQ(post(s.port, "/api/v1/units", "application/json", bad ? bad : "", &r), 0);
    T_CHECK_EQ(r.status, 422);
    o = body_json(&r);
    T_CHECK(strstr(error_at(o, "/shaft/sections/0/outer_diameter"),
                   "expected a length (m), got kg (a mass)") != NULL);
    cJSON_Delete(o);
    tc_resp_fini(&r);
    /* millimetres typed as metres: accepted with a warning at the pointer */
    if (od)
        memcpy(od, "600     ", 8);
    T_CHECK_EQ(post(s.port, "/api/v1/units", "application/json", bad ? bad : "", &r), 0);
    T_CHECK_EQ(r.status, 201);
    o = body_json(&r);
    w = cJSON_GetArrayItem(cJSON_GetObjectItemCaseSensitive(o, "warnings"), 0);
    const cJSON *wp = cJSON_GetObjectItemCaseSensitive(w, "pointer");
    T_CHECK(cJSON_IsString(wp) && strcmp(wp->valuestring, "/shaft/sections/0/outer_diameter") == 0);
    cJSON_Delete(o);
    tc_resp_fini(&r);
    free(bad);

    /* an analysis request with a quantity: stored as the number */
    char path[128];
    snprintf(path, sizeof path, "/api/v1/units/%ld/analyses", unit);
    T_CHECK_EQ(post(s.port, path, "application/json",
                    "{\"type\":\"modal\",\"speed_rpm\":\"15.707963267948966 rad/s\",\"modes\":2}",
                    &r),
               0);
    T_CHECK_EQ(r.status, 202);
    o = body_json(&r);
    T_CHECK_REL(at(o, (const char *const[]){"request", "speed_rpm", NULL}), 150.0, 1e-12);
    cJSON_Delete(o);
    tc_resp_fini(&r);
    T_CHECK_EQ(post(s.port, path, "application/json",
                    "{\"type\":\"modal\",\"speed_rpm\":\"2.5 Hz\",\"modes\":2}", &r),
               0);
    T_CHECK_EQ(r.status, 422);
    o = body_json(&r);
    T_CHECK(strstr(error_at(o, "/speed_rpm"), "needs an angle") != NULL);
    cJSON_Delete(o);
    tc_resp_fini(&r);

    /* the plain logger CSV with its description in a "meta" part */
    snprintf(path, sizeof path, "/api/v1/units/%ld/measurements", unit);
    const char *const parts[][3] = {{"meta", "application/json", meta_part},
                                    {"data", "text/csv", logger_csv},
                                    {NULL, NULL, NULL}};
    char *mp = multipart(parts);
    T_CHECK_EQ(post(s.port, path, MULTIPART, mp ? mp : "", &r), 0);
    T_CHECK_EQ(r.status, 201);
    o = body_json(&r);
    long mid = (long)at(o, (const char *const[]){"id", NULL});
    T_CHECK_EQ((long)at(o, (const char *const[]){"n_samples", NULL}), 4);
    T_CHECK_REL(at(o, (const char *const[]){"sample_rate_hz", NULL}), 500.0, 1e-12);
    T_CHECK_REL(at(o, (const char *const[]){"speed_rpm", NULL}), 150.0, 1e-12);
    cJSON_Delete(o);
    tc_resp_fini(&r);
    free(mp);
    /* the samples back (float32 storage: 6e-8 relative) */
    snprintf(path, sizeof path, "/api/v1/measurements/%ld?format=csv", mid);
    T_CHECK_EQ(tc_get(s.port, path, &r), 0);
    const char *line = r.body ? strstr(r.body, "\nt_s,d30,kp\n") : NULL;
    const double want[4] = {1.25e-4, -2.5e-5, 3.5e-6, 7.75e-5};
    T_CHECK(line != NULL);
    for (int i = 0; line && i < 4; i++) {
        double t, a, b;
        line = strchr(line + 1, '\n');
        T_CHECK(line && sscanf(line + 1, "%lf,%lf,%lf", &t, &a, &b) == 3);
        if (!line)
            break;
        T_CHECK_REL(a, want[i], 6e-8);
        T_CHECK_REL(t, 0.002 * i, 1e-12);
    }
    tc_resp_fini(&r);

    /* what is missing is named: no descriptions at all */
    snprintf(path, sizeof path, "/api/v1/units/%ld/measurements", unit);
    T_CHECK_EQ(post(s.port, path, "text/csv", logger_csv, &r), 0);
    T_CHECK_EQ(r.status, 422);
    o = body_json(&r);
    T_CHECK(strstr(error_at(o, "/channels"), "\"meta\" JSON part") != NULL);
    T_CHECK(strstr(error_at(o, "/title"), "is required") != NULL);
    T_CHECK(strstr(error_at(o, "/sample_rate_hz"), "query parameter") != NULL);
    cJSON_Delete(o);
    tc_resp_fini(&r);
    /* a multipart upload without its "data" part */
    const char *const only_meta[][3] = {{"meta", "application/json", meta_part},
                                        {NULL, NULL, NULL}};
    mp = multipart(only_meta);
    T_CHECK_EQ(post(s.port, path, MULTIPART, mp ? mp : "", &r), 0);
    T_CHECK_EQ(r.status, 400);
    T_CHECK(r.body && strstr(r.body, "no part named \\\"data\\\"") != NULL);
    tc_resp_fini(&r);
    free(mp);
    /* a meta part that misses the channels: named, with where to put them */
    const char *const no_channels[][3] = {
        {"meta", "application/json", "{\"title\":\"x\",\"sample_rate_hz\":500}"},
        {"data", "text/csv", logger_csv},
        {NULL, NULL, NULL}};
    mp = multipart(no_channels);
    T_CHECK_EQ(post(s.port, path, MULTIPART, mp ? mp : "", &r), 0);
    T_CHECK_EQ(r.status, 422);
    o = body_json(&r);
    T_CHECK(strstr(error_at(o, "/channels"), "is required") != NULL);
    T_CHECK(cJSON_GetArraySize(cJSON_GetObjectItemCaseSensitive(o, "errors")) == 1);
    cJSON_Delete(o);
    tc_resp_fini(&r);
    free(mp);
    /* a malformed multipart body (no boundary parameter) */
    T_CHECK_EQ(post(s.port, path, "multipart/form-data", "--x\r\n\r\n", &r), 0);
    T_CHECK_EQ(r.status, 400);
    tc_resp_fini(&r);
    /* one record stored in all */
    T_CHECK_EQ(tc_get(s.port, path, &r), 0);
    o = body_json(&r);
    T_CHECK_EQ(cJSON_GetArraySize(cJSON_GetObjectItemCaseSensitive(o, "measurements")), 1);
    cJSON_Delete(o);
    tc_resp_fini(&r);

    /* the CLI converts quantities as the server does: the mm unit validates and analyses */
    char upath[400], rpath[400];
    snprintf(upath, sizeof upath, "%s/unit_mm.json", s.dir);
    snprintf(rpath, sizeof rpath, "%s/modal.json", s.dir);
    T_CHECK_EQ(tc_write_file(upath, unit_mm), 0);
    T_CHECK_EQ(tc_write_file(rpath, "{\"type\":\"modal\",\"speed_rpm\":\"150 rpm\",\"modes\":2}"),
               0);
    char *out = NULL;
    size_t out_len = 0;
    T_CHECK_EQ(tc_run((const char *const[]){"validate", upath, NULL}, &out, &out_len), 0);
    free(out);
    out = NULL;
    T_CHECK_EQ(tc_run((const char *const[]){"analyze", upath, rpath, NULL}, &out, &out_len), 0);
    o = out ? cJSON_ParseWithLength(out, out_len) : NULL;
    T_CHECK_REL(at(o, (const char *const[]){"speed_rpm", NULL}), 150.0, 1e-12);
    cJSON_Delete(o);
    free(out);
    out = NULL;
    T_CHECK_EQ(tc_write_file(rpath, "{\"type\":\"modal\",\"speed_rpm\":\"150 kg\"}"), 0);
    T_CHECK(tc_run((const char *const[]){"analyze", upath, rpath, NULL}, &out, &out_len) != 0);
    T_CHECK(out && strstr(out, "expected a rotational speed") != NULL);
    free(out);

    int rc = tc_server_stop(&s);
    T_CHECK_EQ(rc, 0);
    if (rc != 0)
        tc_server_dump_log(&s);
    tc_server_cleanup(&s);
}

/* The part of body named name as a string ("<absent>" / "<malformed>"). */
static const char *part(const char *ct, const char *body, const char *name, char *buf, size_t cap)
{
    const char *d = NULL;
    size_t n = 0;
    int got = srv_multipart_part(ct, body, strlen(body), name, &d, &n);
    if (got <= 0)
        return got == 0 ? "<absent>" : "<malformed>";
    snprintf(buf, cap, "%.*s", (int)n, d);
    return buf;
}

T_TEST(meas_csv_multipart_parts)
{
    char b[256];
    const char *ct = "multipart/form-data; boundary=\"a b\"";
    /* a preamble, a quoted boundary with a space, a part whose content holds "--a b" not at a
     * line start, an empty part, CRLF inside a part */
    const char *body = "preamble\r\n--a b\r\nContent-Disposition: form-data; name=\"data\"\r\n"
                       "\r\nx,y\r\n1,2--a b\r\n--a b\r\nContent-Disposition: form-data; "
                       "name=\"meta\"\r\n\r\n\r\n--a b--\r\n";
    T_CHECK_STR(part(ct, body, "data", b, sizeof b), "x,y\r\n1,2--a b");
    T_CHECK_STR(part(ct, body, "meta", b, sizeof b), "");
    T_CHECK_STR(part(ct, body, "other", b, sizeof b), "<absent>");
    /* name= must be the parameter, not a suffix of another (filename="data") */
    const char *fn = "--q\r\nContent-Disposition: form-data; name=\"x\"; filename=\"data\"\r\n\r\n1"
                     "\r\n--q--";
    T_CHECK_STR(part("multipart/form-data; boundary=q", fn, "data", b, sizeof b), "<absent>");
    T_CHECK_STR(part("multipart/form-data; boundary=q", fn, "x", b, sizeof b), "1");
    /* malformed: no boundary parameter, no delimiter, no closing delimiter */
    T_CHECK_STR(part("multipart/form-data", fn, "x", b, sizeof b), "<malformed>");
    T_CHECK_STR(part("multipart/form-data; boundary=zz", fn, "x", b, sizeof b), "<malformed>");
    T_CHECK_STR(part("multipart/form-data; boundary=q",
                     "--q\r\nContent-Disposition: form-data; name=\"x\"\r\n\r\n1", "x", b,
                     sizeof b),
                "<malformed>");
    T_CHECK(srv_multipart_is(" Multipart/Form-Data; boundary=x"));
    T_CHECK(!srv_multipart_is("multipart/mixed; boundary=x"));
}

/* Several clients at once convert quantities on the server's HTTP threads (one UDUNITS-2
 * system behind a mutex, server/quantities.c): every unit stored with the same SI values.
 * Named for `make tsan`, which runs it against the thread-sanitized server. */
typedef struct tsan_client {
    unsigned port;
    int ok;
} tsan_client;

static void *tsan_client_main(void *arg)
{
    tsan_client *c = arg;
    for (int i = 0; i < 4; i++) {
        tc_resp r;
        if (post(c->port, "/api/v1/units", "application/json", unit_mm, &r) == 0 &&
            r.status == 201) {
            cJSON *o = body_json(&r);
            c->ok += at(o, (const char *const[]){"shaft", "sections", "0", "outer_diameter",
                                                 NULL}) == 0.6;
            cJSON_Delete(o);
        }
        tc_resp_fini(&r);
    }
    return NULL;
}

T_TEST(meas_csv_tsan_concurrent_quantities)
{
    enum { N = 4 };
    tc_server s;
    const char *extra[] = {"--workers", "1", "--http-threads", "4", NULL};
    if (tc_server_init(&s) != 0 || tc_server_start(&s, extra) != 0) {
        tc_server_dump_log(&s);
        T_CHECK(0);
        return;
    }
    pthread_t th[N];
    tsan_client cs[N];
    for (int k = 0; k < N; k++) {
        cs[k].port = s.port;
        cs[k].ok = 0;
        T_CHECK_EQ(pthread_create(&th[k], NULL, tsan_client_main, &cs[k]), 0);
    }
    for (int k = 0; k < N; k++) {
        pthread_join(th[k], NULL);
        T_CHECK_EQ(cs[k].ok, 4);
    }
    int rc = tc_server_stop(&s);
    T_CHECK_EQ(rc, 0);
    if (rc != 0)
        tc_server_dump_log(&s);
    tc_server_cleanup(&s);
}
