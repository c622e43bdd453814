/* tests/server/test_pull_http.c — pull_separation over HTTP on stored records named by
 * "measurement_ids" (server/handlers_measurements.c resolve_set) with the real binary: three
 * records at excitations E whose 1x load amplitude is a + b E^2 (12-spoke bracket,
 * eps_i = -(2 / (n E A)) F . e_i, the direct stiffness method) give a and b back; an id of
 * another unit is a 422 at its pointer. The binary is HYDROROTOR_BIN. */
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
    "{\"name\":\"pull unit\",\"materials\":{\"s\":{\"E\":2.06e11,\"nu\":0.29,\"rho\":7850}},"
    "\"shaft\":{\"sections\":[{\"length\":4.0,\"outer_diameter\":0.6,\"material\":\"s\","
    "\"elements\":2}]},\"bearings\":[{\"name\":\"upper\",\"z\":0,\"k\":[[1e9,0],[0,1e9]]},"
    "{\"name\":\"lower\",\"z\":4,\"k\":[[1e9,0],[0,1e9]]}]}";

#define PH_A 4710.0
#define PH_B 8230.0

static void nap(long ms)
{
    struct timespec ts = {ms / 1000, (ms % 1000) * 1000000L};
    nanosleep(&ts, NULL);
}

/* 150 rpm at 100 Hz: 40 samples per revolution, 25 revolutions */
static char *record_at(double ex)
{
    size_t n = 1000;
    double fs = 100.0, w = TPI * 150 / 60.0, amp = PH_A + PH_B * ex * ex, ea = 2.06e11 * 0.02504;
    cJSON *r = cJSON_CreateObject(), *arr;
    char title[32];
    snprintf(title, sizeof title, "E = %.2f", ex);
    cJSON_AddStringToObject(r, "title", title);
    cJSON_AddNumberToObject(r, "sample_rate_hz", fs);
    cJSON_AddNumberToObject(r, "speed_rpm", 150);
    cJSON_AddNumberToObject(r, "excitation", ex);
    arr = cJSON_AddArrayToObject(r, "channels");
    double *v = malloc(n * sizeof *v);
    for (size_t i = 0; i < 12; i++) {
        double phi = 30.0 * (double)i + 7.5;
        for (size_t j = 0; j < n; j++) {
            double t = (double)j / fs, fx = 12000 + amp * cos(w * t), fy = amp * sin(w * t);
            v[j] = -(2.0 / (12 * ea)) * (fx * cos(phi * DEG) + fy * sin(phi * DEG));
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

static long post_id(unsigned port, const char *path, const char *body, int *status, char **resp)
{
    tc_resp r;
    long id = 0;
    *status = 0;
    if (tc_request(port, "POST", path, "application/json", body, strlen(body), &r) == 0) {
        *status = r.status;
        cJSON *o = r.body ? cJSON_ParseWithLengthOpts(r.body, r.len, NULL, 0) : NULL;
        const cJSON *v = cJSON_GetObjectItemCaseSensitive(o, "id");
        id = cJSON_IsNumber(v) ? (long)v->valuedouble : 0;
        cJSON_Delete(o);
        if (resp && r.body) {
            *resp = malloc(r.len + 1);
            memcpy(*resp, r.body, r.len);
            (*resp)[r.len] = 0;
        }
    }
    tc_resp_fini(&r);
    return id;
}

static cJSON *result_of(unsigned port, long jid)
{
    char path[64];
    tc_resp r;
    for (int i = 0; i < 1200; i++) {
        snprintf(path, sizeof path, "/api/v1/jobs/%ld", jid);
        if (tc_get(port, path, &r) != 0) {
            tc_resp_fini(&r);
            return NULL;
        }
        int done = r.body && (strstr(r.body, "\"succeeded\"") || strstr(r.body, "\"failed\""));
        int ok = r.body && strstr(r.body, "\"succeeded\"");
        if (done && !ok)
            printf("  job %ld failed: %.400s\n", jid, r.body);
        tc_resp_fini(&r);
        if (done) {
            cJSON *res = NULL;
            snprintf(path, sizeof path, "/api/v1/jobs/%ld/result", jid);
            if (ok && tc_get(port, path, &r) == 0 && r.status == 200)
                res = cJSON_ParseWithLengthOpts(r.body, r.len, NULL, 0);
            if (ok)
                tc_resp_fini(&r);
            return res;
        }
        nap(50);
    }
    return NULL;
}

T_TEST(pull_http_measurement_ids)
{
    tc_server s;
    int st = 0;
    if (tc_server_init(&s) != 0 || tc_server_start(&s, NULL) != 0) {
        printf("cannot start %s\n", tc_bin());
        tc_server_dump_log(&s);
        T_CHECK(0);
        return;
    }
    long unit = post_id(s.port, "/api/v1/units", unit_json, &st, NULL);
    long other = post_id(s.port, "/api/v1/units", unit_json, &st, NULL);
    T_CHECK(unit > 0 && other > 0);
    static const double ex[3] = {0.31, 0.66, 0.97};
    long mid[3], foreign = 0;
    char path[96];
    for (int i = 0; i < 3; i++) {
        char *rec = record_at(ex[i]);
        snprintf(path, sizeof path, "/api/v1/units/%ld/measurements", unit);
        mid[i] = post_id(s.port, path, rec, &st, NULL);
        T_CHECK_EQ(st, 201);
        if (i == 0) {
            snprintf(path, sizeof path, "/api/v1/units/%ld/measurements", other);
            foreign = post_id(s.port, path, rec, &st, NULL);
            T_CHECK_EQ(st, 201);
        }
        free(rec);
    }
    char req[256];
    snprintf(path, sizeof path, "/api/v1/units/%ld/analyses", unit);
    snprintf(req, sizeof req,
             "{\"type\":\"pull_separation\",\"measurement_ids\":[%ld,%ld,%ld],\"lowpass_hz\":0}",
             mid[0], mid[1], mid[2]);
    long jid = post_id(s.port, path, req, &st, NULL);
    T_CHECK_EQ(st, 202);
    cJSON *res = jid ? result_of(s.port, jid) : NULL;
    T_CHECK(res != NULL);
    const cJSON *b = cJSON_GetArrayItem(cJSON_GetObjectItemCaseSensitive(res, "bearings"), 0);
    const cJSON *a = cJSON_GetObjectItemCaseSensitive(b, "mechanical");
    const cJSON *m = cJSON_GetObjectItemCaseSensitive(b, "magnetic_coefficient");
    /* float32 storage: ~1e-7 relative per sample */
    T_CHECK(cJSON_IsNumber(a) && fabs(a->valuedouble - PH_A) < 1e-4 * PH_A);
    T_CHECK(cJSON_IsNumber(m) && fabs(m->valuedouble - PH_B) < 1e-4 * PH_B);
    cJSON_Delete(res);
    /* a record of another unit, and a malformed id: 422 at their pointers */
    snprintf(req, sizeof req, "{\"type\":\"pull_separation\",\"measurement_ids\":[%ld,%ld]}",
             mid[0], foreign);
    char *body = NULL;
    post_id(s.port, path, req, &st, &body);
    T_CHECK_EQ(st, 422);
    T_CHECK(body && strstr(body, "/measurement_ids/1"));
    free(body);
    body = NULL;
    snprintf(req, sizeof req, "{\"type\":\"pull_separation\",\"measurement_ids\":[%ld,\"x\"]}",
             mid[0]);
    post_id(s.port, path, req, &st, &body);
    T_CHECK_EQ(st, 422);
    T_CHECK(body && strstr(body, "/measurement_ids/1"));
    free(body);
    int rc = tc_server_stop(&s);
    T_CHECK_EQ(rc, 0);
    if (rc != 0)
        tc_server_dump_log(&s);
    tc_server_cleanup(&s);
}
