/* tests/api/test_calibrate.c — model_comparison and calibrate
 * (api/analysis/calibration/calibrate.c, model_comparison.c) on synthetic bracket records
 * (api/synth.c).
 *
 * Independent references: the static bearing loads of a shaft on two bearings under one
 * lateral force follow from statics alone (lever rule: R2 = F (zt - z1) / (z2 - z1),
 * R1 = F - R2, whatever the stiffnesses); the model's 1x bearing forces are checked against
 * the unbalance_response analysis (api/result.c) of the same unit. For calibrate the records
 * are generated FROM the model with known parameters (stator eccentricity, the generator's
 * unbalance, a bearing stiffness scale) and the fit must give them back. */
#include <complex.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <cjson/cJSON.h>

#include "api/analysis/calibration/calib_int.h"
#include "api/job.h"
#include "api/plot.h"
#include "api/synth.h"
#include "api/unit.h"
#include "core/mem.h"
#include "tests/api/job_run.h"
#include "tests/t.h"

#define TPI 6.283185307179586477
#define DEG (TPI / 360.0)
#define RPM 125.0
/* 42 revolutions of 96 samples at 200 Hz: the sample mean of a 1x tone is exactly zero */
#define NREC 4032

/* two bearings, turbine lateral force, no generator: statically determinate */
static const char unit2_json[] =
    "{\"name\":\"two-bearing\",\"rated_speed_rpm\":125,\"materials\":{\"s\":{\"E\":2.06e11,"
    "\"nu\":0.29,\"rho\":7850}},\"shaft\":{\"sections\":[{\"length\":6.0,\"outer_diameter\":"
    "0.7,\"inner_diameter\":0.2,\"material\":\"s\",\"elements\":6}]},\"rigid_bodies\":[{"
    "\"name\":\"runner\",\"z\":6.0,\"mass\":21000,\"Jp\":9000,\"Jt\":5000,\"unbalance\":{"
    "\"eccentricity\":0.00021,\"phase_deg\":-35}}],\"bearings\":[{\"name\":\"upper\",\"z\":0.5,"
    "\"k\":[[1.1e9,0],[0,1.1e9]],\"c\":[[3e6,0],[0,3e6]]},{\"name\":\"lower\",\"z\":5.0,"
    "\"k\":[[8.3e8,0],[0,8.3e8]],\"c\":[[2e6,0],[0,2e6]]}],\"turbine\":{\"z\":6.0,\"radius\":"
    "1.5,\"clearance\":0.002,\"contact_stiffness\":1e10,\"lateral_force\":{\"x\":41300,\"y\":"
    "-18700},\"blades\":5}}";

/* three bearings, generator with linear pull, turbine lateral force: the calibration unit
 * (stator eccentricity 0, no unbalance, nominal k: the starting guess) */
static const char unit3_json[] =
    "{\"name\":\"three-bearing\",\"rated_speed_rpm\":125,\"materials\":{\"s\":{\"E\":2.06e11,"
    "\"nu\":0.29,\"rho\":7850}},\"shaft\":{\"sections\":[{\"length\":9.0,\"outer_diameter\":"
    "0.8,\"inner_diameter\":0.1,\"material\":\"s\",\"elements\":9}]},\"rigid_bodies\":[{"
    "\"name\":\"generator rotor\",\"z\":2.0,\"mass\":150000,\"Jp\":2.1e6,\"Jt\":1.2e6}],"
    "\"bearings\":[{\"name\":\"upper\",\"z\":0.0,\"k\":[[9e8,0],[0,9e8]],\"c\":[[4e6,0],[0,"
    "4e6]]},{\"name\":\"lower\",\"z\":4.0,\"k\":[[1.2e9,0],[0,1.2e9]],\"c\":[[5e6,0],[0,5e6]]},"
    "{\"name\":\"turbine\",\"z\":8.0,\"k\":[[7e8,0],[0,7e8]],\"c\":[[3e6,0],[0,3e6]]}],"
    "\"generator\":{\"hub_z\":2.0,\"rim_height\":1.5,\"rim_offset\":0.0,\"air_gap\":0.02,"
    "\"magnetic_pull\":{\"model\":\"linear\",\"k_radial\":2.3e8,\"k_tangential\":0},"
    "\"stator_eccentricity\":{\"x\":0,\"y\":0}},\"turbine\":{\"z\":9.0,\"radius\":1.5,"
    "\"clearance\":0.002,\"contact_stiffness\":1e10,\"lateral_force\":{\"x\":38700,\"y\":"
    "12900},\"blades\":5}}";

/* the true parameters of the records (high-entropy values) */
#define T_EX  4.13e-4
#define T_EY  (-2.71e-4)
#define T_E   1.37e-4
#define T_PHI (37.0 * DEG)
#define T_S   1.23

static api_unit *unit_of(const char *json)
{
    api_unit *u = NULL;
    api_report rep;
    api_report_init(&rep);
    if (api_unit_parse(json, strlen(json), &u, &rep) != CORE_OK)
        printf("  unit refused: %s: %s\n", rep.errors[0].where, rep.errors[0].detail);
    return u;
}

/* A bracket of n spokes on bearing with static load (sx, sy) and 1x amplitudes (x1, y1). */
static void bracket(api_synth_bracket *b,
                    const char *bearing,
                    const char *prefix,
                    size_t n,
                    double area,
                    double sx,
                    double sy,
                    double complex x1,
                    double complex y1,
                    int noisy)
{
    memset(b, 0, sizeof *b);
    snprintf(b->bearing, sizeof b->bearing, "%s", bearing);
    snprintf(b->prefix, sizeof b->prefix, "%s", prefix);
    b->n_spokes = n;
    b->angle0_deg = 7.5;
    b->e = 2.06e11;
    b->area = area;
    b->mean_x = sx;
    b->mean_y = sy;
    b->n_tones = 1;
    b->tones[0].freq_hz = RPM / 60.0;
    b->tones[0].x = x1;
    b->tones[0].y = y1;
    b->seed = 1000 + n;
    if (noisy) {
        /* paper A conditions: pre-load, drifting temperature, 50 Hz pick-up, noise, a 0.65 Hz
         * vortex-rope load and 10.4 Hz blade passing */
        b->preload = 2.1e-5;
        b->thermal0 = 3.3e-6;
        b->thermal_drift = 1.1e-7;
        b->temp_channel = 1;
        b->mains_hz = 50;
        b->mains_strain = 3e-7;
        b->noise_strain = 2e-8;
        b->n_tones = 3;
        b->tones[1].freq_hz = 0.65;
        b->tones[1].x = 1900;
        b->tones[2].freq_hz = 5 * RPM / 60.0;
        b->tones[2].x = 1300 * cexp(I * 1.1);
        b->tones[2].y = -1300 * I * cexp(I * 1.1);
    }
}

/* Run request text (measurement / reference borrowed as if resolved by the server). */
static cJSON *run(const char *unit_json,
                  const char *req,
                  const api_measurement *m,
                  const api_measurement *ref,
                  core_code *code,
                  char **text_out)
{
    api_job *job = NULL;
    api_report rep;
    core_err e;
    char *res = NULL;
    cJSON *out = NULL;
    core_err_clear(&e);
    core_code rc = api_job_create_with_data(unit_json, strlen(unit_json), req, strlen(req), m, ref,
                                            &job, &rep, NULL);
    if (rc == CORE_OK)
        rc = api_job_run_chunk(job, 0, api_job_max_chunks(job, 4), NULL, NULL, &e);
    if (rc == CORE_OK)
        rc = api_job_finish(job, &res, &e);
    if (rc == CORE_OK)
        out = cJSON_Parse(res);
    else if (code == NULL)
        printf("  job failed: %s: %s\n", rep.n ? rep.errors[0].where : e.where,
               rep.n ? rep.errors[0].detail : e.detail);
    if (code)
        *code = rc;
    if (text_out && rc == CORE_OK)
        *text_out = res;
    else
        api_free(res);
    api_job_destroy(job);
    return out;
}

static double jget(const cJSON *o, const char *path)
{
    /* "a/b/c" */
    char buf[128];
    snprintf(buf, sizeof buf, "%s", path);
    const cJSON *x = o;
    for (char *tok = strtok(buf, "/"); tok && x; tok = strtok(NULL, "/")) {
        if (cJSON_IsArray(x))
            x = cJSON_GetArrayItem(x, (int)strtol(tok, NULL, 10));
        else
            x = cJSON_GetObjectItem(x, tok);
    }
    return cJSON_IsNumber(x) ? x->valuedouble : NAN;
}

static const cJSON *param(const cJSON *res, const char *name)
{
    const cJSON *p;
    cJSON_ArrayForEach(p, cJSON_GetObjectItem(res, "parameters"))
    {
        const cJSON *n = cJSON_GetObjectItem(p, "name");
        if (cJSON_IsString(n) && strcmp(n->valuestring, name) == 0)
            return p;
    }
    return NULL;
}

T_TEST(calib_model_comparison_two_bearings)
{
    /* measured: arbitrary loads on 12-spoke (A = 25 040 mm^2, Porsi upper) and 8-spoke
     * inclined brackets (A = 42 620 mm^2, 5 deg, Porsi lower) */
    api_synth_bracket br[2];
    bracket(&br[0], "upper", "u", 12, 0.02504, -9100, 4300, 2100, -2100 * I, 0);
    bracket(&br[1], "lower", "l", 8, 0.04262, 50400, -22800, 3900 * cexp(0.3 * I),
            -3900 * I * cexp(0.3 * I), 0);
    br[1].inclination_deg = 5;
    api_measurement *m = NULL;
    core_err e;
    T_CHECK_EQ(api_synth_record("125 rpm", 200, NREC, RPM, NAN, br, 2, 0, &m, &e), CORE_OK);
    char *txt = NULL;
    cJSON *r =
        run(unit2_json, "{\"type\":\"model_comparison\",\"measurement_id\":3,\"lowpass_hz\":0}", m,
            NULL, NULL, &txt);
    T_CHECK(r != NULL);
    /* lever rule: z1 = 0.5, z2 = 5.0, zt = 6.0 */
    double fx = 41300, fy = -18700, r2 = (6.0 - 0.5) / (5.0 - 0.5);
    T_CHECK_REL(jget(r, "bearings/1/model/static/x"), fx * r2, 1e-6);
    T_CHECK_REL(jget(r, "bearings/1/model/static/y"), fy * r2, 1e-6);
    T_CHECK_REL(jget(r, "bearings/0/model/static/x"), fx * (1 - r2), 1e-6);
    T_CHECK_REL(jget(r, "bearings/0/model/static/y"), fy * (1 - r2), 1e-6);
    /* measured: the synthetic loads */
    T_CHECK_REL(jget(r, "bearings/0/measured/static/x"), -9100, 1e-6);
    T_CHECK_REL(jget(r, "bearings/1/measured/static/y"), -22800, 1e-6);
    T_CHECK_REL(jget(r, "bearings/1/measured/1x/x/amp"), 3900, 1e-6);
    T_CHECK_ABS(jget(r, "bearings/1/measured/1x/x/phase_deg"), 0.3 / DEG, 1e-4);
    T_CHECK_REL(jget(r, "bearings/0/difference/static_x"), fx * (1 - r2) + 9100, 1e-6);
    /* model 1x: the unbalance_response analysis of the same unit at 125 rpm */
    const char *ureq = "{\"type\":\"unbalance_response\",\"speed_rpm\":{\"from\":100,\"to\":125,"
                       "\"steps\":2}}";
    cJSON *ur = run(unit2_json, ureq, NULL, NULL, NULL, NULL);
    T_CHECK(ur != NULL);
    for (int b = 0; b < 2; b++) {
        char p[96], q[96];
        snprintf(p, sizeof p, "bearings/%d/fx/amplitude/1", b);
        snprintf(q, sizeof q, "bearings/%d/model/1x/x/amp", b);
        T_CHECK_REL(jget(r, q), jget(ur, p), 1e-9);
        snprintf(p, sizeof p, "bearings/%d/fy/phase_deg/1", b);
        snprintf(q, sizeof q, "bearings/%d/model/1x/y/phase_deg", b);
        T_CHECK_ABS(jget(r, q), jget(ur, p), 1e-7);
    }
    /* plot and table */
    char *svg = NULL, *csv = NULL;
    T_CHECK_EQ(api_plot_svg("model_comparison", txt, strlen(txt), unit2_json, strlen(unit2_json),
                            "model-comparison", 0, &svg, &e),
               CORE_OK);
    /* categories "static", "1x" under each bearing's name (the x axis has no numbers) */
    T_CHECK(svg && strstr(svg, "<svg") && strstr(svg, ">static<") && strstr(svg, ">upper<"));
    T_CHECK_EQ(api_result_csv("model_comparison", txt, strlen(txt), &csv, &e), CORE_OK);
    T_CHECK(csv && strstr(csv, "lower,model,"));
    api_free(svg);
    svg = NULL;
    T_CHECK(api_plot_svg("model_comparison", txt, strlen(txt), unit2_json, strlen(unit2_json),
                         "nope", 0, &svg, &e) != CORE_OK);
    api_free(svg);
    api_free(csv);
    api_free(txt);
    cJSON_Delete(ur);
    cJSON_Delete(r);
    api_measurement_destroy(m);
}

/* A geometry beside the typed coefficients of a bearing changes nothing for model_comparison
 * (it runs on the typed k, c: the same document as without the geometry); a geometry alone
 * leaves no coefficients to compare with: 422 naming the bearing. */
T_TEST(calib_model_comparison_geometry_bearings)
{
    static const char typed[] = "\"k\":[[1.1e9,0],[0,1.1e9]],\"c\":[[3e6,0],[0,3e6]]}";
    static const char geom[] =
        "\"geometry\":{\"type\":\"plain\",\"model\":\"short\",\"diameter\":0.8,\"length\":0.3,"
        "\"radial_clearance\":0.0004,\"viscosity\":0.028,\"load\":{\"force\":23000,"
        "\"direction_deg\":0}}";
    const char *at = strstr(unit2_json, typed);
    T_CHECK(at != NULL);
    if (!at)
        return;
    size_t head = (size_t)(at - unit2_json);
    char both[2048], alone[2048];
    /* {..."upper",...,"k":...,"c":...,"geometry":{...}} and {..."upper",...,"geometry":{...}} */
    snprintf(both, sizeof both, "%.*s%.*s,%s}%s", (int)head, unit2_json, (int)strlen(typed) - 1, at,
             geom, at + strlen(typed));
    snprintf(alone, sizeof alone, "%.*s%s}%s", (int)head, unit2_json, geom, at + strlen(typed));
    api_synth_bracket br[2];
    bracket(&br[0], "upper", "u", 12, 0.02504, -9100, 4300, 2100, -2100 * I, 0);
    bracket(&br[1], "lower", "l", 8, 0.04262, 50400, -22800, 3900, -3900 * I, 0);
    api_measurement *m = NULL;
    core_err e;
    T_CHECK_EQ(api_synth_record("125 rpm", 200, NREC, RPM, NAN, br, 2, 0, &m, &e), CORE_OK);
    const char *req = "{\"type\":\"model_comparison\",\"measurement_id\":3,\"lowpass_hz\":0}";
    char *t0 = NULL, *t1 = NULL;
    cJSON *r0 = run(unit2_json, req, m, NULL, NULL, &t0);
    cJSON *r1 = run(both, req, m, NULL, NULL, &t1);
    T_CHECK(t0 && t1 && strcmp(t0, t1) == 0);
    api_job *job = NULL;
    api_report rep;
    T_CHECK_EQ(
        api_job_create_with_data(alone, strlen(alone), req, strlen(req), m, NULL, &job, &rep, NULL),
        API_E_SCHEMA);
    T_CHECK(rep.n >= 1 && strstr(rep.errors[0].detail, "'upper' has a geometry and no typed") &&
            strstr(rep.errors[0].detail, "model_comparison"));
    api_job_destroy(job);
    api_free(t0);
    api_free(t1);
    cJSON_Delete(r0);
    cJSON_Delete(r1);
    api_measurement_destroy(m);
}

/* Records of unit3 with the true parameters (noisy: paper A disturbances; the reference is
 * the standstill record of the same brackets). */
static void true_records_n(int noisy, size_t n, api_measurement **m, api_measurement **ref)
{
    api_unit *u = unit_of(unit3_json);
    const core_unit *cu = api_unit_core(u);
    api_calib_params p;
    api_calib_params_of(cu, 0, &p);
    p.ecc_x = T_EX;
    p.ecc_y = T_EY;
    p.ux = T_E * cos(T_PHI);
    p.uy = T_E * sin(T_PHI);
    p.k_scale = T_S;
    double st[6];
    double complex dy[6];
    core_err e;
    core_err_clear(&e);
    T_CHECK_EQ(api_calib_predict(
                   cu, API_CALIB_P_STATOR_ECC | API_CALIB_P_UNBALANCE | API_CALIB_P_STIFFNESS, &p,
                   RPM * TPI / 60, st, dy, &e),
               CORE_OK);
    static const char *const names[3] = {"upper", "lower", "turbine"};
    static const char *const pre[3] = {"u", "l", "t"};
    static const size_t ns[3] = {12, 8, 18};
    static const double area[3] = {0.02504, 0.04262, 0.02730}; /* A, A, C */
    api_synth_bracket br[3];
    for (int b = 0; b < 3; b++)
        bracket(&br[b], names[b], pre[b], ns[b], area[b], st[2 * b], st[2 * b + 1], dy[2 * b],
                dy[2 * b + 1], noisy);
    br[1].inclination_deg = 5;
    T_CHECK_EQ(api_synth_record("operating", 200, n, RPM, 0.9, br, 3, 0, m, &e), CORE_OK);
    if (ref)
        T_CHECK_EQ(api_synth_record("standstill", 200, 1000, 0, NAN, br, 3, 1, ref, &e), CORE_OK);
    api_unit_destroy(u);
}

static void true_records(int noisy, api_measurement **m, api_measurement **ref)
{
    true_records_n(noisy, NREC, m, ref);
}

static const char calib_req[] =
    "{\"type\":\"calibrate\",\"measurement_id\":1,%s\"parameters\":[\"stator_eccentricity\","
    "\"unbalance\",\"bearing_stiffness_scale\"],\"body\":\"generator rotor\"}";

T_TEST(calib_calibrate_recovers_parameters_noise_free)
{
    api_measurement *m = NULL;
    true_records(0, &m, NULL);
    char req[512];
    snprintf(req, sizeof req, calib_req, "\"lowpass_hz\":0,");
    char *txt = NULL;
    cJSON *r = run(unit3_json, req, m, NULL, NULL, &txt);
    T_CHECK(r != NULL);
    T_CHECK(cJSON_IsTrue(cJSON_GetObjectItem(r, "converged")));
    T_CHECK_REL(jget(param(r, "stator_eccentricity_x"), "value"), T_EX, 1e-6);
    T_CHECK_REL(jget(param(r, "stator_eccentricity_y"), "value"), T_EY, 1e-6);
    T_CHECK_REL(jget(param(r, "bearing_stiffness_scale"), "value"), T_S, 1e-6);
    T_CHECK_REL(jget(r, "unbalance/eccentricity"), T_E, 1e-6);
    T_CHECK_ABS(jget(r, "unbalance/phase_deg"), 37.0, 1e-5);
    T_CHECK_REL(jget(r, "unbalance/m_e"), 150000 * T_E, 1e-6);
    T_CHECK(jget(r, "residual/rms") < 1e-5 * jget(r, "residual/initial_rms"));
    T_CHECK_EQ(jget(r, "residual/count"), 18);
    /* the fitted model's loads reproduce the record */
    T_CHECK_REL(jget(r, "bearings/2/model/static/x"), jget(r, "bearings/2/measured/static/x"),
                1e-6);
    char *svg = NULL;
    core_err e;
    T_CHECK_EQ(api_plot_svg("calibrate", txt, strlen(txt), unit3_json, strlen(unit3_json),
                            "model-comparison", 0, &svg, &e),
               CORE_OK);
    api_free(svg);
    api_free(txt);
    cJSON_Delete(r);
    api_measurement_destroy(m);
}

T_TEST(calib_calibrate_with_noise_and_what_breaks)
{
    api_measurement *m = NULL, *ref = NULL;
    true_records(1, &m, &ref);
    char req[512];
    snprintf(req, sizeof req, calib_req, "\"reference_measurement_id\":2,");
    cJSON *r = run(unit3_json, req, m, ref, NULL, NULL);
    T_CHECK(r != NULL);
    /* stated tolerance with paper A's disturbances (20 s at 200 Hz, noise 2e-8 strain, 30 Hz
     * low-pass): stator eccentricity 1 %, unbalance 1 % and 0.5 deg, stiffness scale 2 % */
    T_CHECK_REL(jget(param(r, "stator_eccentricity_x"), "value"), T_EX, 0.01);
    T_CHECK_REL(jget(param(r, "stator_eccentricity_y"), "value"), T_EY, 0.01);
    T_CHECK_REL(jget(r, "unbalance/eccentricity"), T_E, 0.01);
    T_CHECK_ABS(jget(r, "unbalance/phase_deg"), 37.0, 0.5);
    T_CHECK_REL(jget(param(r, "bearing_stiffness_scale"), "value"), T_S, 0.02);
    double sd = jget(param(r, "stator_eccentricity_x"), "std");
    T_CHECK(sd > 0 && sd < 0.01 * T_EX);
    T_CHECK(jget(r, "unbalance/phase_std_deg") > 0);
    cJSON_Delete(r);
    /* without the standstill reference the pre-load reads as load: the eccentricity is off */
    snprintf(req, sizeof req, calib_req, "");
    r = run(unit3_json, req, m, NULL, NULL, NULL);
    T_CHECK(r != NULL);
    double ex = jget(param(r, "stator_eccentricity_x"), "value");
    T_CHECK(fabs(ex - T_EX) > 0.1 * fabs(T_EX));
    cJSON_Delete(r);
    api_measurement_destroy(m);
    api_measurement_destroy(ref);
}

T_TEST(calib_request_errors)
{
    api_measurement *m = NULL;
    true_records(0, &m, NULL);
    static const struct {
        const char *req, *ptr;
    } cases[] = {
        {"{\"type\":\"calibrate\",\"measurement_id\":1}", "/parameters"},
        {"{\"type\":\"calibrate\",\"measurement_id\":1,\"parameters\":[\"mass\"]}",
         "/parameters/0"},
        {"{\"type\":\"calibrate\",\"measurement_id\":1,\"parameters\":[\"unbalance\"]}", "/body"},
        {"{\"type\":\"calibrate\",\"measurement_id\":1,\"parameters\":[\"unbalance\"],\"body\":"
         "\"rotor\"}",
         "/body"},
        {"{\"type\":\"calibrate\",\"measurement_id\":1,\"parameters\":[\"stator_eccentricity\","
         "\"stator_eccentricity\"]}",
         "/parameters/1"},
        {"{\"type\":\"calibrate\",\"measurement_id\":1,\"parameters\":[\"stator_eccentricity\"],"
         "\"body\":\"generator rotor\"}",
         "/body"},
        {"{\"type\":\"calibrate\",\"measurement_id\":1,\"parameters\":[\"bearing_stiffness_scale\"]"
         ",\"bearings\":[\"middle\"]}",
         "/bearings/0"},
        {"{\"type\":\"calibrate\",\"measurement_id\":1,\"parameters\":[\"stator_eccentricity\"],"
         "\"bearings\":[\"upper\"]}",
         "/bearings"},
        {"{\"type\":\"calibrate\",\"measurement_id\":1,\"parameters\":[\"stator_eccentricity\"],"
         "\"max_iter\":0}",
         "/max_iter"},
        {"{\"type\":\"calibrate\",\"measurement_id\":1,\"parameters\":[\"stator_eccentricity\"],"
         "\"tol\":2}",
         "/tol"},
        {"{\"type\":\"model_comparison\",\"measurement_id\":1,\"lowpass_hz\":-1}", "/lowpass_hz"},
        {"{\"type\":\"model_comparison\",\"measurement_id\":1,\"extra\":1}", "/extra"},
        {"{\"type\":\"model_comparison\",\"measurement_id\":1.5}", "/measurement_id"},
        {"{\"type\":\"model_comparison\"}", ""},
        {"{\"type\":\"model_comparison\",\"measurement_id\":1,\"measurement\":{}}", "/measurement"},
    };
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
        api_job *job = NULL;
        api_report rep;
        core_code rc = api_job_check_with_data(unit3_json, strlen(unit3_json), cases[i].req,
                                               strlen(cases[i].req), m, NULL, &job, &rep, NULL);
        T_CHECK(rc != CORE_OK);
        T_CHECK(rep.n >= 1);
        if (rep.n && strcmp(rep.errors[0].where, cases[i].ptr) != 0)
            printf("  case %zu: pointer '%s' (%s), want '%s'\n", i, rep.errors[0].where,
                   rep.errors[0].detail, cases[i].ptr);
        T_CHECK(rep.n && strcmp(rep.errors[0].where, cases[i].ptr) == 0);
        api_job_destroy(job);
    }
    /* by id without the server */
    api_job *job = NULL;
    api_report rep;
    const char *q = "{\"type\":\"model_comparison\",\"measurement_id\":4}";
    T_CHECK(api_job_create(unit3_json, strlen(unit3_json), q, strlen(q), &job, &rep, NULL) !=
            CORE_OK);
    T_CHECK_STR(rep.errors[0].where, "/measurement_id");
    /* a record without load channels of the unit's bearings */
    api_synth_bracket tb;
    bracket(&tb, "turbine", "t", 6, 0.0273, 100, 0, 0, 0, 0);
    api_measurement *mt = NULL;
    core_err e;
    T_CHECK_EQ(api_synth_record("t", 200, 400, RPM, NAN, &tb, 1, 0, &mt, &e), CORE_OK);
    const char *u2 = unit2_json;
    q = "{\"type\":\"model_comparison\",\"measurement_id\":1}";
    T_CHECK(api_job_create_with_data(u2, strlen(u2), q, strlen(q), mt, NULL, &job, &rep, NULL) !=
            CORE_OK);
    T_CHECK_STR(rep.errors[0].where, "/measurement/channels");
    api_measurement_destroy(mt);
    /* check-only jobs tell their type */
    T_CHECK_EQ(api_job_check_with_data(unit3_json, strlen(unit3_json), q, strlen(q), m, NULL, &job,
                                       &rep, NULL),
               CORE_OK);
    T_CHECK_STR(api_job_type(job), "model_comparison");
    api_job_destroy(job);
    /* a parameter the loads do not depend on: stiffness scale of no... stator eccentricity of
     * a unit whose pull is zero */
    char *nopull = core_malloc(sizeof unit3_json + 8);
    snprintf(nopull, sizeof unit3_json + 8, "%s", unit3_json);
    char *k = strstr(nopull, "2.3e8");
    memcpy(k, "0.0e0", 5);
    q = "{\"type\":\"calibrate\",\"measurement_id\":1,\"parameters\":[\"stator_eccentricity\"]}";
    core_code rc;
    cJSON *r = run(nopull, q, m, NULL, &rc, NULL);
    T_CHECK(r == NULL);
    T_CHECK_EQ(rc, CORE_E_SINGULAR);
    core_free(nopull);
    api_measurement_destroy(m);
}

T_TEST(calib_out_of_memory_everywhere)
{
    /* a short record (5 revolutions) keeps the allocation count small */
    api_measurement *m = NULL;
    true_records_n(0, 480, &m, NULL);
    static const char *const reqs[] = {
        "{\"type\":\"model_comparison\",\"measurement_id\":1}",
        "{\"type\":\"calibrate\",\"measurement_id\":1,\"parameters\":[\"unbalance\"],\"body\":"
        "\"generator rotor\",\"max_iter\":1}"};
    for (size_t t = 0; t < 2; t++)
        T_CHECK(t_job_oom(unit3_json, reqs[t], m, NULL, 1, 4000) > 0);
    api_measurement_destroy(m);
}

T_TEST(calib_synth_rejects_bad_specs)
{
    api_synth_bracket b;
    bracket(&b, "upper", "u", 2, 0.02504, 0, 0, 0, 0, 0);
    api_measurement *m = NULL;
    core_err e;
    T_CHECK_EQ(api_synth_record("x", 200, 100, RPM, NAN, &b, 1, 0, &m, &e), CORE_E_INVALID);
    b.n_spokes = 40;
    api_synth_bracket two[2] = {b, b};
    T_CHECK_EQ(api_synth_record("x", 200, 100, RPM, NAN, two, 2, 0, &m, &e), CORE_E_LIMIT);
    T_CHECK_EQ(api_synth_record("x", 0, 100, RPM, NAN, &b, 1, 0, &m, &e), CORE_E_INVALID);
    T_CHECK(m == NULL);
    core_fault_arm(3);
    T_CHECK_EQ(api_synth_record("x", 200, 100, RPM, NAN, &b, 1, 0, &m, &e), CORE_E_NOMEM);
    core_fault_arm(0);
}
