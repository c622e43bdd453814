/* tests/api/test_pull_separation.c — pull_separation (paper A Fig 5;
 * api/analysis/calibration/pull_separation.c): records of one unit at several excitation levels E,
 * made (api/synth.c) with a 1x load amplitude q(E) = a + b E^2 in a fixed direction (a mechanical,
 * b E^2 magnetic: the pull grows with the square of the flux, proportional to the excitation), must
 * give a and b back; the regression itself is checked against the closed-form least-squares line.
 */
#include <complex.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

#include <cjson/cJSON.h>

#include "api/analysis/calibration/calib_int.h"
#include "api/job.h"
#include "api/plot.h"
#include "api/synth.h"
#include "core/lsq.h"
#include "core/mem.h"
#include "tests/t.h"

/* Porjus-like unit (paper C): 18-spoke bracket on the upper bearing, 83.3 rpm */
static const char unit_json[] =
    "{\"name\":\"Porjus-like\",\"rated_speed_rpm\":83.3,\"materials\":{\"s\":{\"E\":2.06e11,"
    "\"nu\":0.29,\"rho\":7850}},\"shaft\":{\"sections\":[{\"length\":6.0,\"outer_diameter\":"
    "0.7,\"inner_diameter\":0.2,\"material\":\"s\",\"elements\":4}]},\"bearings\":[{\"name\":"
    "\"upper\",\"z\":0.5,\"k\":[[1e9,0],[0,1e9]]},{\"name\":\"lower\",\"z\":5.5,\"k\":[[1e9,0],"
    "[0,1e9]]}]}";

#define PS_RPM 83.3
/* 72 samples per revolution, 40 revolutions: the sample mean of a 1x tone is exactly 0 */
#define PS_FS (83.3 * 72 / 60)
#define PS_A  5230.0  /* N, mechanical 1x amplitude */
#define PS_B  9170.0  /* N, magnetic 1x amplitude at rated excitation */
#define PS_SA 18400.0 /* N, static mechanical */
#define PS_SB 31100.0 /* N, static magnetic at rated excitation */

static api_measurement *at_excitation(double ex, int with_ex)
{
    api_synth_bracket b;
    memset(&b, 0, sizeof b);
    snprintf(b.bearing, sizeof b.bearing, "upper");
    snprintf(b.prefix, sizeof b.prefix, "s");
    b.n_spokes = 18;
    b.e = 2.06e11;
    b.area = 0.0273; /* C: 27 300 mm^2 */
    double amp = PS_A + PS_B * ex * ex, st = PS_SA + PS_SB * ex * ex, dir = 0.71;
    b.mean_x = st * cos(dir);
    b.mean_y = st * sin(dir);
    b.n_tones = 1;
    b.tones[0].freq_hz = PS_RPM / 60;
    /* forward circular 1x load: x = amp cos(wt + p), y = amp sin(wt + p) */
    b.tones[0].x = amp * cexp(0.4 * I);
    b.tones[0].y = -I * amp * cexp(0.4 * I);
    api_measurement *m = NULL;
    core_err e;
    char title[64];
    snprintf(title, sizeof title, "excitation %.2f", ex);
    if (api_synth_record(title, PS_FS, 2880, PS_RPM, with_ex ? ex : NAN, &b, 1, 0, &m, &e) !=
        CORE_OK)
        return NULL;
    return m;
}

#define NEX 4
static const double exc[NEX] = {0.23, 0.51, 0.78, 1.0};

static char *run_set(const char *req, api_measurement **set, size_t n, core_code *rc_out)
{
    api_job *job = NULL;
    api_report rep;
    core_err e;
    char *res = NULL;
    core_err_clear(&e);
    core_code rc =
        api_job_create_with_set(unit_json, strlen(unit_json), req, strlen(req),
                                (const api_measurement *const *)set, n, NULL, 0, &job, &rep, NULL);
    if (rc == CORE_OK)
        rc = api_job_run_chunk(job, 0, 1, NULL, NULL, &e);
    if (rc == CORE_OK)
        rc = api_job_finish(job, &res, &e);
    if (rc != CORE_OK && !rc_out)
        printf("  job failed: %s\n", rep.n ? rep.errors[0].detail : e.detail);
    if (rc_out)
        *rc_out = rc;
    api_job_destroy(job);
    return res;
}

static double num(const cJSON *o, const char *k)
{
    const cJSON *v = cJSON_GetObjectItem(o, k);
    return cJSON_IsNumber(v) ? v->valuedouble : NAN;
}

T_TEST(pull_separation_recovers_mechanical_and_magnetic_parts)
{
    api_measurement *set[NEX];
    for (int i = 0; i < NEX; i++)
        set[i] = at_excitation(exc[i], 1);
    const char *req = "{\"type\":\"pull_separation\",\"measurement_ids\":[4,7,9,12],"
                      "\"lowpass_hz\":0}";
    char *txt = run_set(req, set, NEX, NULL);
    T_CHECK(txt != NULL);
    cJSON *r = cJSON_Parse(txt);
    const cJSON *b = cJSON_GetArrayItem(cJSON_GetObjectItem(r, "bearings"), 0);
    T_CHECK_STR(cJSON_GetObjectItem(b, "name")->valuestring, "upper");
    T_CHECK_REL(num(b, "mechanical"), PS_A, 1e-6);
    T_CHECK_REL(num(b, "magnetic_coefficient"), PS_B, 1e-6);
    T_CHECK_REL(num(b, "r2"), 1.0, 1e-9);
    const cJSON *p3 = cJSON_GetArrayItem(cJSON_GetObjectItem(b, "points"), 3);
    T_CHECK_REL(num(p3, "magnetic"), PS_B, 1e-6);
    T_CHECK_REL(num(p3, "value"), PS_A + PS_B, 1e-6);
    /* plot and table */
    char *svg = NULL, *csv = NULL;
    core_err e;
    T_CHECK_EQ(api_plot_svg("pull_separation", txt, strlen(txt), unit_json, strlen(unit_json),
                            "pull-separation", 0, &svg, &e),
               CORE_OK);
    T_CHECK(svg && strstr(svg, "<svg") && strstr(svg, "mechanical part"));
    T_CHECK_EQ(api_result_csv("pull_separation", txt, strlen(txt), &csv, &e), CORE_OK);
    T_CHECK(csv && strstr(csv, "upper,1,"));
    api_free(svg);
    api_free(csv);
    cJSON_Delete(r);
    api_free(txt);
    /* the static load magnitude, records inline */
    cJSON *q = cJSON_CreateObject();
    cJSON_AddStringToObject(q, "type", "pull_separation");
    cJSON_AddStringToObject(q, "quantity", "static");
    cJSON_AddNumberToObject(q, "lowpass_hz", 0);
    cJSON *ms = cJSON_AddArrayToObject(q, "measurements");
    for (int i = 0; i < NEX; i++) {
        char *mj = NULL;
        core_err_clear(&e);
        T_CHECK_EQ(api_measurement_csv(set[i], &mj, &e), CORE_OK);
        api_free(mj);
    }
    /* inline records need JSON: build them from the synthetic arrays */
    for (int i = 0; i < NEX; i++) {
        cJSON *rec = cJSON_CreateObject();
        cJSON_AddStringToObject(rec, "title", set[i]->title);
        cJSON_AddNumberToObject(rec, "sample_rate_hz", set[i]->sample_rate_hz);
        cJSON_AddNumberToObject(rec, "speed_rpm", set[i]->speed_rpm);
        cJSON_AddNumberToObject(rec, "excitation", set[i]->excitation);
        cJSON *chs = cJSON_AddArrayToObject(rec, "channels");
        for (size_t c = 0; c < set[i]->n_channels; c++) {
            const api_channel *ch = &set[i]->channels[c];
            cJSON *o = cJSON_CreateObject();
            cJSON_AddItemToArray(chs, o);
            cJSON_AddStringToObject(o, "name", ch->name);
            cJSON_AddStringToObject(o, "kind", "spoke_strain");
            cJSON_AddStringToObject(o, "bearing", ch->bearing);
            cJSON_AddNumberToObject(o, "angle_deg", ch->angle_deg);
            cJSON_AddNumberToObject(o, "E", ch->e);
            cJSON_AddNumberToObject(o, "area", ch->area);
            cJSON_AddItemToObject(o, "samples",
                                  cJSON_CreateDoubleArray(ch->samples, (int)set[i]->n_samples));
        }
        cJSON_AddItemToArray(ms, rec);
    }
    char *qt = cJSON_PrintUnformatted(q);
    txt = run_set(qt, NULL, 0, NULL);
    T_CHECK(txt != NULL);
    r = cJSON_Parse(txt);
    b = cJSON_GetArrayItem(cJSON_GetObjectItem(r, "bearings"), 0);
    T_CHECK_REL(num(b, "mechanical"), PS_SA, 1e-6);
    T_CHECK_REL(num(b, "magnetic_coefficient"), PS_SB, 1e-6);
    cJSON_Delete(r);
    api_free(txt);
    cJSON_free(qt);
    cJSON_Delete(q);
    for (int i = 0; i < NEX; i++)
        api_measurement_destroy(set[i]);
}

T_TEST(pull_separation_line_closed_form)
{
    /* y = 2.385 + 0.731 x exactly, then with residuals (+e, -e, -e, +e) at x = 1, 2, 3, 4:
     * the residuals are orthogonal to 1 and x - 2.5 only in sum... closed form: with
     * x = [1, 2, 3, 4], Sxx = 5; r = [e, -e, -e, e] has sum 0 and sum (x - 2.5) r = 0, so
     * the line is unchanged, SSE = 4 e^2, s^2 = 2 e^2, sb = sqrt(s^2 / 5),
     * sa = sqrt(s^2 * 30 / (4 * 5)). */
    double x[4] = {1, 2, 3, 4}, y[4], e = 0.0173;
    for (int i = 0; i < 4; i++)
        y[i] = 2.385 + 0.731 * x[i] + ((i == 0 || i == 3) ? e : -e);
    double a, b, sa, sb, r2;
    core_err err;
    T_CHECK_EQ(core_lsq_line(x, y, 4, &a, &b, &sa, &sb, &r2, &err), CORE_OK);
    T_CHECK_REL(a, 2.385, 1e-12);
    T_CHECK_REL(b, 0.731, 1e-12);
    T_CHECK_REL(sb, sqrt(2 * e * e / 5), 1e-9);
    T_CHECK_REL(sa, sqrt(2 * e * e * 30 / 20), 1e-9);
    T_CHECK_REL(r2, 1 - 4 * e * e / (0.731 * 0.731 * 5 + 4 * e * e), 1e-9);
    T_CHECK_EQ(core_lsq_line(x, y, 1, &a, &b, &sa, &sb, &r2, &err), CORE_E_DIM);
    double same[3] = {0.5, 0.5, 0.5};
    T_CHECK_EQ(core_lsq_line(same, y, 3, &a, &b, &sa, &sb, &r2, &err), CORE_E_SINGULAR);
}

T_TEST(pull_separation_request_errors)
{
    api_measurement *set[3] = {at_excitation(0.4, 1), at_excitation(0.4, 1), at_excitation(0.9, 0)};
    static const struct {
        const char *req;
        size_t n;
        const char *ptr;
    } cases[] = {
        {"{\"type\":\"pull_separation\",\"measurement_ids\":[1]}", 1, "/measurement_ids"},
        {"{\"type\":\"pull_separation\",\"measurement_ids\":[1,2]}", 2, "/measurement_ids"},
        {"{\"type\":\"pull_separation\",\"measurement_ids\":[1,2,3]}", 3, "/measurement_ids/2"},
        {"{\"type\":\"pull_separation\",\"measurement_ids\":[1,0]}", 2, "/measurement_ids/1"},
        {"{\"type\":\"pull_separation\",\"measurement_ids\":[1,2]}", 0, "/measurement_ids"},
        {"{\"type\":\"pull_separation\",\"measurement_ids\":[1,2],\"measurements\":[]}", 2,
         "/measurements"},
        {"{\"type\":\"pull_separation\",\"measurement_ids\":[1,3],\"quantity\":\"rms\"}", 2,
         "/quantity"},
        {"{\"type\":\"pull_separation\",\"measurement_id\":1}", 0, "/measurement_id"},
    };
    api_measurement *other = at_excitation(0.9, 1);
    api_measurement *pair[2] = {set[0], other};
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
        api_job *job = NULL;
        api_report rep;
        api_measurement **s = i == 6 ? pair : set;
        core_code rc = api_job_create_with_set(
            unit_json, strlen(unit_json), cases[i].req, strlen(cases[i].req),
            (const api_measurement *const *)s, cases[i].n, NULL, 1, &job, &rep, NULL);
        T_CHECK(rc != CORE_OK);
        if (rep.n && strcmp(rep.errors[0].where, cases[i].ptr) != 0)
            printf("  case %zu: pointer '%s' (%s), want '%s'\n", i, rep.errors[0].where,
                   rep.errors[0].detail, cases[i].ptr);
        T_CHECK(rep.n && strcmp(rep.errors[0].where, cases[i].ptr) == 0);
        api_job_destroy(job);
    }
    /* a standstill record has no 1x load: the run says so */
    set[1]->speed_rpm = 0;
    set[1]->excitation = 0.7;
    core_code rc;
    char *txt = run_set("{\"type\":\"pull_separation\",\"measurement_ids\":[1,2]}", set, 2, &rc);
    T_CHECK(txt == NULL);
    T_CHECK_EQ(rc, CORE_E_INVALID);
    for (int i = 0; i < 3; i++)
        api_measurement_destroy(set[i]);
    api_measurement_destroy(other);
}
