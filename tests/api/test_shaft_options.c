/* tests/api/test_shaft_options.c — the unit's shaft options "rotary_inertia" and "mass"
 * (issue 16 item 5; api/unit.c parse_shaft, core/fe_int.h core_fe_shaft_element): parsed
 * into core_unit, refused with a JSON Pointer when malformed, and, end to end, a lumped
 * shaft without rotary inertia reproduces the exact discrete closed form of
 * tests/core/test_fe.c (pinned by stiff springs here, so to 1e-6). */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include <cjson/cJSON.h>

#include "api/job.h"
#include "api/unit.h"
#include "tests/api/job_run.h"
#include "tests/t.h"

#define PI 3.14159265358979323846

static const char *const shaft_fmt =
    "{\"materials\": {\"steel\": {\"E\": 2.11e11, \"G\": 8.12e10, \"rho\": 7810}},"
    " \"shaft\": {\"theory\": \"euler-bernoulli\"%s, \"sections\": [{\"length\": 0.5,"
    " \"outer_diameter\": 0.1, \"material\": \"steel\", \"elements\": 16}]}}";

static api_unit *parse(const char *opts, api_report *rep)
{
    char buf[1024];
    snprintf(buf, sizeof buf, shaft_fmt, opts);
    api_unit *u = NULL;
    api_unit_parse(buf, strlen(buf), &u, rep);
    return u;
}

static int has_err(const api_report *rep, const char *ptr)
{
    for (size_t i = 0; i < rep->n; i++)
        if (strcmp(rep->errors[i].where, ptr) == 0)
            return 1;
    return 0;
}

T_TEST(shaftopt_parse)
{
    static const struct {
        const char *opts;
        int no_rotary;
        core_shaft_mass mass;
    } ok[] = {{"", 0, CORE_MASS_CONSISTENT},
              {", \"rotary_inertia\": false, \"mass\": \"lumped\"", 1, CORE_MASS_LUMPED},
              {", \"rotary_inertia\": true, \"mass\": \"consistent\"", 0, CORE_MASS_CONSISTENT}};
    api_report rep;
    for (size_t i = 0; i < sizeof ok / sizeof ok[0]; i++) {
        api_unit *u = parse(ok[i].opts, &rep);
        T_CHECK(u != NULL);
        if (u) {
            T_CHECK_EQ(api_unit_core(u)->no_rotary_inertia, ok[i].no_rotary);
            T_CHECK_EQ(api_unit_core(u)->shaft_mass, ok[i].mass);
        }
        api_unit_destroy(u);
    }
    static const char *const bad[][2] = {{", \"rotary_inertia\": 0", "/shaft/rotary_inertia"},
                                         {", \"mass\": \"diagonal\"", "/shaft/mass"},
                                         {", \"mass\": 2", "/shaft/mass"}};
    for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
        api_unit *u = parse(bad[i][0], &rep);
        T_CHECK(u == NULL && has_err(&rep, bad[i][1]));
        api_unit_destroy(u);
    }
}

/* 16 lumped elements, no rotary inertia, pinned by 1e14 N/m springs at the ends: the lowest
 * frequency is f1 / sqrt(1 + sum_p ((2 p N - 1)^-4 + (2 p N + 1)^-4)) (test_fe.c), f1 the
 * classical (pi / L)^2 sqrt(E I / (rho A)) / (2 pi); the springs lower it, by about the
 * ratio of the shaft's 48 E I / L^3 = 4e8 N/m to k_pin (measured 1.6e-6). A modal job finds it in
 * both planes (no gyroscopics: the same at 3000 rpm). */
T_TEST(shaftopt_lumped_no_rotary_modal)
{
    const char unit[] =
        "{\"materials\": {\"steel\": {\"E\": 2.11e11, \"G\": 8.12e10, \"rho\": 7810}},"
        " \"shaft\": {\"theory\": \"euler-bernoulli\", \"rotary_inertia\": false,"
        " \"mass\": \"lumped\", \"sections\": [{\"length\": 0.5, \"outer_diameter\": 0.1,"
        " \"material\": \"steel\", \"elements\": 16}]},"
        " \"bearings\": [{\"z\": 0, \"k\": [[1e14, 0], [0, 1e14]]},"
        "   {\"z\": 0.5, \"k\": [[1e14, 0], [0, 1e14]]}]}";
    char *out =
        t_job_run(unit, "{\"type\": \"modal\", \"speed_rpm\": 3000, \"modes\": 2}", 1, 0, NULL);
    cJSON *doc = out ? cJSON_Parse(out) : NULL;
    const cJSON *modes = doc ? cJSON_GetObjectItemCaseSensitive(doc, "modes") : NULL;
    T_CHECK(cJSON_GetArraySize(modes) == 2);
    if (cJSON_GetArraySize(modes) == 2) {
        double A = PI * 0.1 * 0.1 / 4, I = PI * pow(0.1, 4) / 64, N = 16;
        double f1 = pow(PI / 0.5, 2) * sqrt(2.11e11 * I / (7810 * A)) / (2 * PI), sum = 1.0;
        for (int p = 1; p < 2000; p++)
            sum += pow(2 * p * N - 1, -4) + pow(2 * p * N + 1, -4);
        double want = f1 / sqrt(sum);
        for (int k = 0; k < 2; k++) {
            const cJSON *f =
                cJSON_GetObjectItemCaseSensitive(cJSON_GetArrayItem(modes, k), "freq_hz");
            T_CHECK(cJSON_IsNumber(f));
            if (cJSON_IsNumber(f)) {
                T_CHECK_REL(f->valuedouble, want, 4e-6);
                T_CHECK(f->valuedouble < want);
            }
        }
        printf("note lumped no-rotary modal f1 closed form %.6f Hz, classical %.6f Hz\n", want, f1);
    }
    cJSON_Delete(doc);
    api_free(out);
}
