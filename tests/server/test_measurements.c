/* tests/server/test_measurements.c — measurement records over HTTP with the real binary
 * (STYLE X5): JSON and CSV upload, 415/422/413 refusals that store nothing, list, preview,
 * raw CSV round trip (float32 storage), delete, and analyses on stored records by
 * measurement_id / reference_measurement_id (bearing_load recovering a known load, spectrum,
 * plot), with the records of another unit refused. The binary is HYDROROTOR_BIN. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include <cjson/cJSON.h>

#include "tests/server/http_client.h"
#include "tests/t.h"

#define TPI 6.283185307179586477
#define DEG (TPI / 360.0)

static const char unit_json[] =
    "{\"name\":\"meas unit\",\"materials\":{\"s\":{\"E\":2.06e11,\"nu\":0.29,\"rho\":7850}},"
    "\"shaft\":{\"sections\":[{\"length\":4.0,\"outer_diameter\":0.6,\"material\":\"s\","
    "\"elements\":2}]},\"bearings\":[{\"name\":\"upper\",\"z\":0,\"k\":[[1e9,0],[0,1e9]],\"c\":"
    "[[0,0],[0,0]]},{\"name\":\"lower\",\"z\":4,\"k\":[[1e9,0],[0,1e9]],\"c\":[[0,0],[0,0]]}],"
    "\"turbine\":{\"z\":4,\"radius\":1.2,\"clearance\":0.001,\"contact_stiffness\":1e10,"
    "\"friction\":0.1,\"blades\":5}}";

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

/* 1 when the problem document of r has an error at pointer. */
static int has_pointer(const tc_resp *r, const char *pointer)
{
    cJSON *o = body_json(r);
    const cJSON *e;
    int found = 0;
    cJSON_ArrayForEach(e, cJSON_GetObjectItemCaseSensitive(o, "errors"))
    {
        const cJSON *p = cJSON_GetObjectItemCaseSensitive(e, "pointer");
        found |= cJSON_IsString(p) && strcmp(p->valuestring, pointer) == 0;
    }
    if (!found)
        printf("  no error at %s in %.300s\n", pointer, r->body ? r->body : "");
    cJSON_Delete(o);
    return found;
}

static long post(unsigned port, const char *path, const char *type, const char *body, int *status)
{
    tc_resp r;
    long id = 0;
    *status = 0;
    if (tc_request(port, "POST", path, type, body, strlen(body), &r) == 0) {
        *status = r.status;
        cJSON *o = body_json(&r);
        if (r.status == 201 || r.status == 202)
            id = (long)num(o, "id");
        else if (r.status != 422 && r.status != 415)
            printf("  POST %s: %d %.300s\n", path, r.status, r.body ? r.body : "");
        cJSON_Delete(o);
    }
    tc_resp_fini(&r);
    return id;
}

static int list_count(unsigned port, long unit)
{
    char path[64];
    tc_resp r;
    int n = -1;
    snprintf(path, sizeof path, "/api/v1/units/%ld/measurements", unit);
    if (tc_get(port, path, &r) == 0 && r.status == 200) {
        cJSON *o = body_json(&r);
        n = cJSON_GetArraySize(cJSON_GetObjectItemCaseSensitive(o, "measurements"));
        cJSON_Delete(o);
    }
    tc_resp_fini(&r);
    return n;
}

static cJSON *wait_result(unsigned port, long jid)
{
    char path[64];
    tc_resp r;
    cJSON *res = NULL;
    for (int i = 0; i < 1200; i++) {
        snprintf(path, sizeof path, "/api/v1/jobs/%ld", jid);
        if (tc_get(port, path, &r) != 0) {
            tc_resp_fini(&r);
            return NULL;
        }
        cJSON *o = body_json(&r);
        const cJSON *st = cJSON_GetObjectItemCaseSensitive(o, "status");
        int done = cJSON_IsString(st) && (strcmp(st->valuestring, "succeeded") == 0 ||
                                          strcmp(st->valuestring, "failed") == 0);
        int ok = done && strcmp(st->valuestring, "succeeded") == 0;
        if (done && !ok)
            printf("  job %ld failed: %.400s\n", jid, r.body);
        cJSON_Delete(o);
        tc_resp_fini(&r);
        if (done) {
            if (!ok)
                return NULL;
            snprintf(path, sizeof path, "/api/v1/jobs/%ld/result", jid);
            if (tc_get(port, path, &r) == 0 && r.status == 200)
                res = body_json(&r);
            tc_resp_fini(&r);
            return res;
        }
        sleep_ms(50);
    }
    return NULL;
}

/* A 12-spoke bracket of bearing "upper" (eps_i = -(2 / (n E A)) F . e_i for equal spokes, the
 * direct stiffness method; see tests/api/test_meas_job.c) under F = F0 + rotating F1 at
 * 150 rpm, with pre-load p_i; standstill: the pre-load alone. */
#define NSP 12
#define EA  (2.06e11 * 0.02504)
#define F0X 31250.0
#define F0Y 8125.0
#define F1  4400.0

static char *bracket_record(int standstill)
{
    size_t n = 1000;
    double fs = 100.0, w = TPI * 150 / 60.0;
    cJSON *r = cJSON_CreateObject(), *arr;
    cJSON_AddStringToObject(r, "title", standstill ? "standstill" : "150 rpm");
    cJSON_AddNumberToObject(r, "sample_rate_hz", fs);
    cJSON_AddNumberToObject(r, "speed_rpm", standstill ? 0 : 150);
    if (!standstill) {
        cJSON_AddNumberToObject(r, "power_mw", 41.7);
        cJSON_AddNumberToObject(r, "excitation", 0.93);
    }
    arr = cJSON_AddArrayToObject(r, "channels");
    double *v = malloc(n * sizeof *v);
    for (size_t i = 0; i < NSP; i++) {
        double phi = 30.0 * (double)i + 7.5;
        for (size_t j = 0; j < n; j++) {
            double t = (double)j / fs;
            double fx = standstill ? 0 : F0X + F1 * cos(w * t);
            double fy = standstill ? 0 : F0Y + F1 * sin(w * t);
            v[j] = -(2.0 / (NSP * EA)) * (fx * cos(phi * DEG) + fy * sin(phi * DEG)) +
                   2.7e-5 * cos(phi * DEG - 1.1) + 1e-5;
        }
        cJSON *c = cJSON_CreateObject();
        char name[8];
        snprintf(name, sizeof name, "s%zu", i);
        cJSON_AddItemToArray(arr, c);
        cJSON_AddStringToObject(c, "name", name);
        cJSON_AddStringToObject(c, "kind", "spoke_strain");
        cJSON_AddStringToObject(c, "bearing", "upper");
        cJSON_AddNumberToObject(c, "angle_deg", phi);
        cJSON_AddNumberToObject(c, "E", 2.06e11);
        cJSON_AddNumberToObject(c, "area", 0.02504);
        cJSON_AddItemToObject(c, "samples", cJSON_CreateDoubleArray(v, (int)n));
    }
    free(v);
    char *text = cJSON_PrintUnformatted(r);
    cJSON_Delete(r);
    return text;
}

static const char csv_body[] =
    "# {\"title\":\"logger export\",\"channels\":[{\"name\":\"d30\",\"kind\":\"displacement\","
    "\"bearing\":\"lower\",\"angle_deg\":30},{\"name\":\"kp\",\"kind\":\"keyphasor\"}]}\n"
    "d30,kp\n1.2345678e-4,0\n-2.5e-5,5\n3.3e-6,0\n7.77e-5,5\n";

T_TEST(meas_http_records)
{
    tc_server s;
    tc_resp r;
    int st = 0;
    if (tc_server_init(&s) != 0 || tc_server_start(&s, NULL) != 0) {
        printf("cannot start %s\n", tc_bin());
        tc_server_dump_log(&s);
        T_CHECK(0);
        return;
    }
    long unit = post(s.port, "/api/v1/units", "application/json", unit_json, &st);
    long unit2 = post(s.port, "/api/v1/units", "application/json", unit_json, &st);
    T_CHECK(unit > 0 && unit2 > 0);
    char path[128];
    snprintf(path, sizeof path, "/api/v1/units/%ld/measurements", unit);

    /* JSON upload: 201, Location, metadata without samples */
    char *rec = bracket_record(0), *ref = bracket_record(1);
    T_CHECK_EQ(tc_request(s.port, "POST", path, "application/json", rec, strlen(rec), &r), 0);
    T_CHECK_EQ(r.status, 201);
    char loc[128];
    cJSON *o = body_json(&r);
    long m1 = (long)num(o, "id");
    T_CHECK(m1 > 0);
    T_CHECK_EQ((long)num(o, "n_samples"), 1000);
    T_CHECK(r.body && strstr(r.body, "\"samples\"") == NULL);
    snprintf(path, sizeof path, "/api/v1/measurements/%ld", m1);
    T_CHECK_STR(tc_header(&r, "Location", loc, sizeof loc), path);
    cJSON_Delete(o);
    tc_resp_fini(&r);
    snprintf(path, sizeof path, "/api/v1/units/%ld/measurements", unit);
    long m_ref = post(s.port, path, "application/json", ref, &st);
    T_CHECK_EQ(st, 201);
    T_CHECK_EQ(list_count(s.port, unit), 2);
    /* the list carries the operating point of each record: speed, power, excitation */
    T_CHECK_EQ(tc_get(s.port, path, &r), 0);
    o = body_json(&r);
    const cJSON *items = cJSON_GetObjectItemCaseSensitive(o, "measurements");
    T_CHECK_REL(num(cJSON_GetArrayItem(items, 0), "excitation"), 0.93, 1e-15);
    T_CHECK_REL(num(cJSON_GetArrayItem(items, 0), "power_mw"), 41.7, 1e-15);
    T_CHECK_REL(num(cJSON_GetArrayItem(items, 0), "speed_rpm"), 150.0, 1e-15);
    T_CHECK(!cJSON_HasObjectItem(cJSON_GetArrayItem(items, 1), "excitation"));
    cJSON_Delete(o);
    tc_resp_fini(&r);

    /* refusals store nothing: 422 with pointers, 415, 413 */
    const char badrec[] =
        "{\"title\":\"x\",\"sample_rate_hz\":100,\"channels\":[{\"name\":\"a\",\"kind\":"
        "\"spoke_strain\",\"bearing\":\"middle\",\"angle_deg\":0,\"E\":2e11,\"area\":0.02,"
        "\"samples\":[1,2,3]},{\"name\":\"b\",\"kind\":\"keyphasor\",\"samples\":[1,2]}]}";
    T_CHECK_EQ(tc_request(s.port, "POST", path, "application/json", badrec, strlen(badrec), &r), 0);
    T_CHECK_EQ(r.status, 422);
    T_CHECK(has_pointer(&r, "/channels/0/bearing"));
    T_CHECK(has_pointer(&r, "/channels/1/samples"));
    tc_resp_fini(&r);
    T_CHECK_EQ(tc_request(s.port, "POST", path, "text/plain", csv_body, strlen(csv_body), &r), 0);
    T_CHECK_EQ(r.status, 415);
    tc_resp_fini(&r);
    char head[256];
    snprintf(head, sizeof head,
             "POST %s HTTP/1.1\r\nHost: x\r\nConnection: close\r\nContent-Type: text/csv\r\n"
             "Content-Length: 201326593\r\n\r\n",
             path); /* CSV: API_MAX_MEAS_CSV_BYTES + 1 */
    T_CHECK_EQ(tc_raw_stream(s.port, head, 0, 0, &r), 0);
    T_CHECK_EQ(r.status, 413);
    tc_resp_fini(&r);
    snprintf(head, sizeof head,
             "POST %s HTTP/1.1\r\nHost: x\r\nConnection: close\r\nContent-Type: "
             "application/json\r\nContent-Length: 9437184\r\n\r\n",
             path); /* JSON: the server's 8 MiB body cap */
    T_CHECK_EQ(tc_raw_stream(s.port, head, 0, 0, &r), 0);
    T_CHECK_EQ(r.status, 413);
    tc_resp_fini(&r);
    snprintf(head, sizeof head,
             "POST %s HTTP/1.1\r\nHost: x\r\nConnection: close\r\nContent-Type: "
             "application/json\r\nTransfer-Encoding: chunked\r\n\r\n",
             path);
    T_CHECK_EQ(tc_raw_stream(s.port, head, 8u * 1024u * 1024u + 65536u, 1, &r), 0);
    T_CHECK_EQ(r.status, 413);
    tc_resp_fini(&r);
    char qpath[192];
    snprintf(qpath, sizeof qpath, "%s?sample_rate_hz=250&speed_rpm=83.3", path);
    const char badcsv[] = "# {\"title\":\"t\",\"channels\":[{\"name\":\"kp\",\"kind\":"
                          "\"keyphasor\"}]}\nkp\n1\nx\n";
    T_CHECK_EQ(tc_request(s.port, "POST", qpath, "text/csv", badcsv, strlen(badcsv), &r), 0);
    T_CHECK_EQ(r.status, 422);
    T_CHECK(has_pointer(&r, "/channels/0/samples/1"));
    tc_resp_fini(&r);
    snprintf(qpath, sizeof qpath, "%s?sample_rate_hz=fast", path);
    T_CHECK_EQ(tc_request(s.port, "POST", qpath, "text/csv", csv_body, strlen(csv_body), &r), 0);
    T_CHECK_EQ(r.status, 422);
    T_CHECK(has_pointer(&r, "/sample_rate_hz"));
    tc_resp_fini(&r);
    T_CHECK_EQ(list_count(s.port, unit), 2);

    /* CSV upload with metadata from the comment line and the query */
    snprintf(qpath, sizeof qpath, "%s?sample_rate_hz=250&speed_rpm=83.3&title=Porjus%%20run", path);
    long m_csv = post(s.port, qpath, "text/csv; charset=utf-8", csv_body, &st);
    T_CHECK_EQ(st, 201);
    T_CHECK_EQ(list_count(s.port, unit), 3);
    T_CHECK_EQ(list_count(s.port, unit2), 0);

    /* raw data back: float32 storage, values within 6e-8 relative */
    snprintf(path, sizeof path, "/api/v1/measurements/%ld?format=csv", m_csv);
    T_CHECK_EQ(tc_get(s.port, path, &r), 0);
    T_CHECK_EQ(r.status, 200);
    const double want[4][2] = {{1.2345678e-4, 0}, {-2.5e-5, 5}, {3.3e-6, 0}, {7.77e-5, 5}};
    const char *line = r.body ? strstr(r.body, "\nt_s,d30,kp\n") : NULL;
    T_CHECK(line != NULL);
    T_CHECK(r.body && strstr(r.body, "\"title\":\"Porjus run\"") && strstr(r.body, "83.3"));
    for (int i = 0; line && i < 4; i++) {
        line = strchr(line + 1, '\n');
        double t, a, b;
        T_CHECK(line && sscanf(line + 1, "%lf,%lf,%lf", &t, &a, &b) == 3);
        if (!line)
            break;
        T_CHECK_REL(t, i / 250.0, 1e-15);
        T_CHECK_REL(a, want[i][0], 6e-8);
        T_CHECK_REL(b, want[i][1], 0);
    }
    tc_resp_fini(&r);
    /* metadata with a decimated preview */
    snprintf(path, sizeof path, "/api/v1/measurements/%ld", m1);
    T_CHECK_EQ(tc_get(s.port, path, &r), 0);
    T_CHECK_EQ(r.status, 200);
    o = body_json(&r);
    const cJSON *pv = cJSON_GetObjectItemCaseSensitive(o, "preview");
    T_CHECK_EQ((long)num(pv, "step"), 2); /* 1000 samples, 500 points */
    T_CHECK_EQ(cJSON_GetArraySize(cJSON_GetObjectItemCaseSensitive(pv, "t_s")), 500);
    T_CHECK_EQ(cJSON_GetArraySize(cJSON_GetObjectItemCaseSensitive(pv, "channels")), NSP);
    cJSON_Delete(o);
    tc_resp_fini(&r);
    snprintf(path, sizeof path, "/api/v1/measurements/%ld?format=xml", m1);
    T_CHECK_EQ(tc_get(s.port, path, &r), 0);
    T_CHECK_EQ(r.status, 400);
    tc_resp_fini(&r);

    /* bearing_load on the stored records: the known static and 1x load */
    char req[256];
    snprintf(path, sizeof path, "/api/v1/units/%ld/analyses", unit);
    snprintf(req, sizeof req,
             "{\"type\":\"bearing_load\",\"measurement_id\":%ld,\"reference_measurement_id\":%ld}",
             m1, m_ref);
    long jid = post(s.port, path, "application/json", req, &st);
    T_CHECK_EQ(st, 202);
    cJSON *res = jid ? wait_result(s.port, jid) : NULL;
    T_CHECK(res != NULL);
    const cJSON *b = cJSON_GetArrayItem(cJSON_GetObjectItemCaseSensitive(res, "bearings"), 0);
    const cJSON *mean = cJSON_GetObjectItemCaseSensitive(b, "mean");
    T_CHECK_REL(num(mean, "x"), F0X, 2e-3); /* 1x averages over 25 revolutions */
    T_CHECK_REL(num(mean, "y"), F0Y, 5e-3);
    const cJSON *d = cJSON_GetArrayItem(cJSON_GetObjectItemCaseSensitive(b, "dynamic"), 0);
    T_CHECK_REL(num(cJSON_GetObjectItemCaseSensitive(d, "x"), "amp"), F1, 1e-2);
    cJSON_Delete(res);
    snprintf(qpath, sizeof qpath, "/api/v1/jobs/%ld/plots/load-orbit.svg", jid);
    T_CHECK_EQ(tc_get(s.port, qpath, &r), 0);
    T_CHECK_EQ(r.status, 200);
    T_CHECK(r.body && strstr(r.body, "<svg"));
    tc_resp_fini(&r);
    snprintf(qpath, sizeof qpath, "/api/v1/jobs/%ld/result?format=csv", jid);
    T_CHECK_EQ(tc_get(s.port, qpath, &r), 0);
    T_CHECK_EQ(r.status, 200);
    T_CHECK(r.body && strstr(r.body, "\r\nupper,"));
    tc_resp_fini(&r);

    /* spectrum by id (the FFTW plan is made under the server's mutex) */
    snprintf(req, sizeof req,
             "{\"type\":\"spectrum\",\"measurement_id\":%ld,\"reference_measurement_id\":%ld,"
             "\"channels\":[],\"bearings\":[\"upper\"]}",
             m1, m_ref);
    jid = post(s.port, path, "application/json", req, &st);
    T_CHECK_EQ(st, 202);
    res = jid ? wait_result(s.port, jid) : NULL;
    T_CHECK(res != NULL);
    const cJSON *sp = cJSON_GetArrayItem(cJSON_GetObjectItemCaseSensitive(res, "spectra"), 0);
    const cJSON *pk = cJSON_GetArrayItem(cJSON_GetObjectItemCaseSensitive(sp, "peaks"), 0);
    T_CHECK(pk && strcmp(cJSON_GetObjectItemCaseSensitive(pk, "label")->valuestring, "1x") == 0);
    T_CHECK_ABS(num(pk, "freq_hz"), 2.5, 0.02);
    cJSON_Delete(res);

    /* unknown or foreign records: 422 at the member */
    snprintf(req, sizeof req, "{\"type\":\"bearing_load\",\"measurement_id\":9999}");
    T_CHECK_EQ(tc_request(s.port, "POST", path, "application/json", req, strlen(req), &r), 0);
    T_CHECK_EQ(r.status, 422);
    T_CHECK(has_pointer(&r, "/measurement_id"));
    tc_resp_fini(&r);
    snprintf(path, sizeof path, "/api/v1/units/%ld/analyses", unit2);
    snprintf(req, sizeof req,
             "{\"type\":\"bearing_load\",\"measurement_id\":%ld,\"reference_measurement_id\":%ld}",
             m1, m_ref);
    T_CHECK_EQ(tc_request(s.port, "POST", path, "application/json", req, strlen(req), &r), 0);
    T_CHECK_EQ(r.status, 422);
    T_CHECK(has_pointer(&r, "/measurement_id"));
    T_CHECK(has_pointer(&r, "/reference_measurement_id"));
    tc_resp_fini(&r);

    /* delete */
    snprintf(path, sizeof path, "/api/v1/measurements/%ld", m_csv);
    T_CHECK_EQ(tc_request(s.port, "DELETE", path, NULL, NULL, 0, &r), 0);
    T_CHECK_EQ(r.status, 204);
    tc_resp_fini(&r);
    T_CHECK_EQ(tc_get(s.port, path, &r), 0);
    T_CHECK_EQ(r.status, 404);
    tc_resp_fini(&r);
    T_CHECK_EQ(tc_request(s.port, "DELETE", path, NULL, NULL, 0, &r), 0);
    T_CHECK_EQ(r.status, 404);
    tc_resp_fini(&r);
    T_CHECK_EQ(list_count(s.port, unit), 2);
    T_CHECK_EQ(tc_get(s.port, "/api/v1/units/999/measurements", &r), 0);
    T_CHECK_EQ(r.status, 404);
    tc_resp_fini(&r);
    T_CHECK_EQ(tc_get(s.port, "/api/v1/measurements/abc", &r), 0);
    T_CHECK_EQ(r.status, 404);
    tc_resp_fini(&r);
    T_CHECK_EQ(tc_request(s.port, "PUT", "/api/v1/measurements/1", "application/json", "{}", 2, &r),
               0);
    T_CHECK_EQ(r.status, 405);
    tc_resp_fini(&r);
    /* deleting the unit deletes its records */
    snprintf(path, sizeof path, "/api/v1/units/%ld", unit);
    T_CHECK_EQ(tc_request(s.port, "DELETE", path, NULL, NULL, 0, &r), 0);
    T_CHECK_EQ(r.status, 204);
    tc_resp_fini(&r);
    snprintf(path, sizeof path, "/api/v1/measurements/%ld", m1);
    T_CHECK_EQ(tc_get(s.port, path, &r), 0);
    T_CHECK_EQ(r.status, 404);
    tc_resp_fini(&r);

    free(rec);
    free(ref);
    int rc = tc_server_stop(&s);
    T_CHECK_EQ(rc, 0);
    if (rc != 0)
        tc_server_dump_log(&s);
    tc_server_cleanup(&s);
}
