/* tests/api/test_design.c — the ucs and frf analyses end to end (api/analysis/design/ucs.c,
 * api/analysis/design/frf.c, api/plot/ucs.c, api/plot/frf.c; issue 17): JSON in, result JSON, plots
 * and CSV out.
 *
 * The unit is a disk (m = 2000 kg, Jp = 300, Jt = 900 kg m^2) midway (a = 0.8 m) between two
 * bearings on a massless Euler-Bernoulli steel shaft (d = 0.4 m). Each bearing acts on the disk
 * in series with a cantilever of length a clamped at the disk, 3EI/a^3, so with
 * k_eff = (1/k + a^3/(3EI))^-1: bounce Omega^2 = 2 k_eff / m, forward conical
 * Omega^2 = 2 k_eff a^2 / (Jt - Jp); receptance of the disk's translation
 * H = 1 / (2 z - m w^2), z = (1/(kb + i w cb) + a^3/(3EI))^-1 (exact for cubic elements on a
 * massless shaft; tests/core/test_ucs.c, test_frf.c). */
#include <complex.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <cjson/cJSON.h>

#include "api/job.h"
#include "api/plot.h"
#include "api/request.h"
#include "tests/api/job_run.h"
#include "tests/api/svg_check.h"
#include "tests/t.h"

#define D_A  0.8
#define D_M  2000.0
#define D_JP 300.0
#define D_JT 900.0
#define D_KB 2e8
#define D_CB 4e4
#define D_PI 3.14159265358979323846

static const char unit_json[] =
    "{\"name\": \"disk between two bearings\", \"rated_speed_rpm\": 600,"
    " \"operating_speed_range_rpm\": {\"min\": 500, \"max\": 650}, \"runaway_speed_rpm\": 1100,"
    " \"materials\": {\"steel\": {\"E\": 2e11, \"G\": 8e10, \"rho\": 0}},"
    " \"shaft\": {\"theory\": \"euler-bernoulli\", \"sections\": ["
    "   {\"length\": 1.6, \"outer_diameter\": 0.4, \"material\": \"steel\", \"elements\": 2}]},"
    " \"rigid_bodies\": [{\"name\": \"disk\", \"z\": 0.8, \"mass\": 2000, \"Jp\": 300,"
    "   \"Jt\": 900}],"
    " \"bearings\": ["
    "   {\"name\": \"upper\", \"z\": 0, \"k\": [[2e8, 0], [0, 2e8]], \"c\": [[4e4, 0], [0, 4e4]]},"
    "   {\"name\": \"lower\", \"z\": 1.6, \"k\": [[2e8, 0], [0, 3e8]],"
    "    \"c\": [[4e4, 0], [0, 4e4]]}]}";

static double flex(void) /* a^3 / (3 EI) */
{
    double EI = 2e11 * D_PI * pow(0.4, 4) / 64;
    return pow(D_A, 3) / (3 * EI);
}

static double rpm(double w)
{
    return w * 60 / (2 * D_PI);
}

static double num_at(const cJSON *arr, int i)
{
    const cJSON *v = cJSON_GetArrayItem(arr, i);
    return cJSON_IsNumber(v) ? v->valuedouble : NAN;
}

T_TEST(design_ucs_job_closed_form)
{
    const char *req =
        "{\"type\": \"ucs\", \"stiffness\": {\"from\": 1e7, \"to\": 1e9, \"steps\": 5},"
        " \"modes\": 3}";
    size_t n_run = 0;
    char *out = t_job_run(unit_json, req, 3, 1, &n_run);
    if (!out)
        return;
    T_CHECK_EQ(n_run, 2); /* 5 stiffnesses: two per chunk at least */
    cJSON *doc = cJSON_Parse(out);
    const cJSON *ks = cJSON_GetObjectItem(doc, "stiffness");
    const cJSON *modes = cJSON_GetObjectItem(doc, "modes");
    T_CHECK_EQ(cJSON_GetArraySize(ks), 5);
    T_CHECK_EQ(cJSON_GetArraySize(modes), 3);
    const cJSON *m1 = cJSON_GetObjectItem(cJSON_GetArrayItem(modes, 0), "critical_speed_rpm");
    const cJSON *m2 = cJSON_GetObjectItem(cJSON_GetArrayItem(modes, 1), "critical_speed_rpm");
    const cJSON *m3 = cJSON_GetObjectItem(cJSON_GetArrayItem(modes, 2), "critical_speed_rpm");
    for (int i = 0; i < 5; i++) {
        double k = 1e7 * pow(100.0, i / 4.0);
        T_CHECK_REL(num_at(ks, i), k, 1e-14);
        double ke = 1 / (1 / k + flex());
        double b = rpm(sqrt(2 * ke / D_M)), c = rpm(sqrt(2 * ke * D_A * D_A / (D_JT - D_JP)));
        T_CHECK_REL(num_at(m1, i), fmin(b, c), 1e-9);
        T_CHECK_REL(num_at(m2, i), fmax(b, c), 1e-9);
        T_CHECK(cJSON_IsNull(cJSON_GetArrayItem(m3, i))); /* a rigid disk has two */
    }
    /* the overlay: 0 to the runaway speed, the real bearings' kxx, kyy */
    const cJSON *brg = cJSON_GetObjectItem(doc, "bearings");
    T_CHECK_EQ(cJSON_GetArraySize(brg), 2);
    const cJSON *lower = cJSON_GetArrayItem(brg, 1);
    const cJSON *sp = cJSON_GetObjectItem(lower, "speed_rpm");
    T_CHECK_EQ(cJSON_GetArraySize(sp), 31);
    T_CHECK_REL(num_at(sp, 30), 1100, 0);
    T_CHECK_REL(num_at(cJSON_GetObjectItem(lower, "kyy"), 7), 3e8, 0);
    T_CHECK_REL(num_at(cJSON_GetObjectItem(lower, "kxx"), 7), 2e8, 0);

    char *svg = NULL, *csv = NULL;
    core_err err;
    core_err_clear(&err);
    T_CHECK_EQ(
        api_plot_svg("ucs", out, strlen(out), unit_json, strlen(unit_json), "ucs", 0, &svg, &err),
        CORE_OK);
    if (svg) {
        T_CHECK(t_svg_well_formed(svg));
        T_CHECK(strstr(svg, "mode 2 (forward)") != NULL);
        T_CHECK(strstr(svg, "kyy lower") != NULL);
        T_CHECK(strstr(svg, "rated speed") != NULL);
    }
    T_CHECK_EQ(api_result_csv("ucs", out, strlen(out), &csv, &err), CORE_OK);
    if (csv) {
        T_CHECK(strncmp(csv, "stiffness_N_per_m,mode_1_rpm,mode_2_rpm,mode_3_rpm\r\n", 51) == 0);
        T_CHECK_EQ(t_count(csv, "\r\n"), 6);
    }
    api_free(svg);
    api_free(csv);
    cJSON_Delete(doc);
    api_free(out);
}

T_TEST(design_frf_job_closed_form)
{
    const char *req = "{\"type\": \"frf\", \"speed_rpm\": 300,"
                      " \"frequency_hz\": {\"from\": 0, \"to\": 40, \"steps\": 9},"
                      " \"input\": {\"at\": \"disk\", \"direction\": \"x\"},"
                      " \"outputs\": [{\"at\": \"disk\", \"direction\": \"x\"},"
                      "               {\"at\": \"upper\", \"direction\": \"ry\"}]}";
    char *out = t_job_run(unit_json, req, 4, 1, NULL);
    if (!out)
        return;
    cJSON *doc = cJSON_Parse(out);
    const cJSON *f = cJSON_GetObjectItem(doc, "frequency_hz");
    const cJSON *o0 = cJSON_GetArrayItem(cJSON_GetObjectItem(doc, "outputs"), 0);
    T_CHECK_EQ(cJSON_GetArraySize(f), 9);
    T_CHECK(strcmp(cJSON_GetObjectItem(o0, "unit")->valuestring, "m/N") == 0);
    const cJSON *o1 = cJSON_GetArrayItem(cJSON_GetObjectItem(doc, "outputs"), 1);
    T_CHECK(strcmp(cJSON_GetObjectItem(o1, "unit")->valuestring, "rad/N") == 0);
    T_CHECK_STR(cJSON_GetStringValue(cJSON_GetObjectItem(doc, "method")), "direct");
    for (int i = 0; i < 9; i++) {
        double w = 2 * D_PI * num_at(f, i);
        T_CHECK_REL(num_at(f, i), 5.0 * i, 1e-15);
        /* the lower bearing's kyy differs, but a force in x at the disk moves x only */
        double complex z = 1 / (1 / (D_KB + I * D_CB * w) + flex());
        double complex h = 1 / (2 * z - D_M * w * w);
        double complex got =
            num_at(cJSON_GetObjectItem(o0, "re"), i) + I * num_at(cJSON_GetObjectItem(o0, "im"), i);
        T_CHECK_REL(cabs(got - h) / cabs(h), 0, 1e-9);
        T_CHECK_REL(num_at(cJSON_GetObjectItem(o0, "amplitude"), i), cabs(h), 1e-9);
        T_CHECK_ABS(num_at(cJSON_GetObjectItem(o0, "phase_deg"), i), carg(h) * 180 / D_PI, 1e-6);
    }
    const char *plots[2] = {"frf", "frf-nyquist"};
    for (int p = 0; p < 2; p++) {
        char *svg = NULL;
        core_err err;
        core_err_clear(&err);
        T_CHECK_EQ(api_plot_svg("frf", out, strlen(out), unit_json, strlen(unit_json), plots[p], 0,
                                &svg, &err),
                   CORE_OK);
        T_CHECK(svg && t_svg_well_formed(svg));
        T_CHECK(svg && strstr(svg, "upper ry") != NULL);
        api_free(svg);
    }
    char *csv = NULL;
    core_err err;
    core_err_clear(&err);
    T_CHECK_EQ(api_result_csv("frf", out, strlen(out), &csv, &err), CORE_OK);
    T_CHECK(csv && strstr(csv, "disk x re (m/N)") != NULL);
    T_CHECK_EQ(csv ? t_count(csv, "\r\n") : 0, 10);
    api_free(csv);
    cJSON_Delete(doc);
    api_free(out);
}

/* frf solves on the band (core/frf.c), so a mesh past API_MAX_DENSE_NODES (256) is taken:
 * the disk unit with 300 elements (301 nodes) still gives the closed form (cubic elements on
 * a massless shaft are exact however fine) to the conditioning: 5.3 mm elements are
 * 12EI/L^3 ~ 2e16 N/m stiff against 2e8 N/m bearings, so rounding reaches ~1e-7 (at 1200
 * elements ~1e-4, growing as the element stiffness, as a dense solve would). */
T_TEST(design_frf_large_mesh)
{
    char *u = malloc(sizeof unit_json + 8), *at;
    if (!u)
        return;
    strcpy(u, unit_json);
    at = strstr(u, "\"elements\": 2}");
    T_CHECK(at != NULL);
    if (!at) {
        free(u);
        return;
    }
    snprintf(at, sizeof unit_json + 8 - (size_t)(at - u), "\"elements\": 300}%s",
             strstr(unit_json, "\"elements\": 2}") + strlen("\"elements\": 2}"));
    const char *req = "{\"type\": \"frf\", \"speed_rpm\": 300,"
                      " \"frequency_hz\": {\"from\": 10, \"to\": 30, \"steps\": 3},"
                      " \"input\": {\"at\": \"disk\", \"direction\": \"x\"},"
                      " \"outputs\": [{\"at\": \"disk\", \"direction\": \"x\"}]}";
    char *out = t_job_run(u, req, 2, 0, NULL);
    cJSON *doc = out ? cJSON_Parse(out) : NULL;
    const cJSON *o0 = cJSON_GetArrayItem(cJSON_GetObjectItem(doc, "outputs"), 0);
    for (int i = 0; o0 && i < 3; i++) {
        double w = 2 * D_PI * (10.0 + 10.0 * i);
        double complex z = 1 / (1 / (D_KB + I * D_CB * w) + flex());
        double complex h = 1 / (2 * z - D_M * w * w);
        double complex got =
            num_at(cJSON_GetObjectItem(o0, "re"), i) + I * num_at(cJSON_GetObjectItem(o0, "im"), i);
        T_CHECK_ABS(cabs(got - h) / cabs(h), 0, 1e-6);
    }
    T_CHECK(o0 != NULL);
    cJSON_Delete(doc);
    api_free(out);
    const char *ucs = "{\"type\": \"ucs\", \"stiffness\": {\"from\": 1e7, \"to\": 1e9,"
                      " \"steps\": 3}}";
    api_job *job = NULL;
    api_report rep;
    /* ucs takes the mesh too, on band storage (core/ucs_band.c) */
    T_CHECK_EQ(api_job_create(u, strlen(u), ucs, strlen(ucs), &job, &rep, NULL), CORE_OK);
    api_job_destroy(job);
    free(u);
}

T_TEST(design_requests_refused_by_pointer)
{
#define FRF_OUT(at, dir)                                                                           \
    "{\"type\": \"frf\", \"speed_rpm\": 300, \"frequency_hz\": {\"from\": 1, \"to\": 40, "         \
    "\"steps\": 9}, \"input\": {\"at\": \"disk\", \"direction\": \"x\"}, \"outputs\": [{\"at\": "  \
    "\"%s\", \"direction\": \"%s\"}]}",                                                            \
        at, dir
    char req[512];
    snprintf(req, sizeof req, FRF_OUT("middle", "x"));
    t_job_refused(unit_json, req, "/outputs/0/at", "unknown component 'middle'");
    snprintf(req, sizeof req, FRF_OUT("disk", "z"));
    t_job_refused(unit_json, req, "/outputs/0/direction", "must be one of x, y, rx, ry");
    t_job_refused(unit_json,
                  "{\"type\": \"frf\", \"speed_rpm\": 300, \"input\": {\"at\": 99, "
                  "\"direction\": \"x\"}, \"outputs\": [{\"at\": \"disk\", \"direction\": \"x\"}],"
                  " \"frequency_hz\": {\"from\": 1, \"to\": 2, \"steps\": 2}}",
                  "/input/at", "node 99 does not exist");
    t_job_refused(unit_json, "{\"type\": \"ucs\", \"modes\": 3}", "/stiffness", "is required");
    /* a request parsed without its unit: the overlay's speeds must then be given */
    api_request *rq = NULL;
    api_report rp;
    const char *ucs =
        "{\"type\": \"ucs\", \"stiffness\": {\"from\": 1e7, \"to\": 1e9, \"steps\": 3}}";
    T_CHECK_EQ(api_request_parse(ucs, strlen(ucs), NULL, &rq, &rp), API_E_SCHEMA);
    T_CHECK(rq == NULL && rp.n == 1 && strcmp(rp.errors[0].where, "/speed_rpm") == 0);
    t_job_refused(unit_json,
                  "{\"type\": \"ucs\", \"stiffness\": {\"from\": 1e9, \"to\": 1e7, \"steps\": 5}}",
                  "/stiffness/to", "must be greater than from");
    t_job_refused(
        unit_json,
        "{\"type\": \"ucs\", \"stiffness\": {\"from\": 1e7, \"to\": 1e9, \"steps\": 999}}",
        "/stiffness/steps", "");
    /* the unit's design speeds */
    char *u = malloc(sizeof unit_json + 16);
    if (!u)
        return;
    strcpy(u, unit_json);
    char *r = strstr(u, "1100");
    memcpy(r, "0550", 4);
    t_job_refused(u, "{\"type\": \"modal\", \"speed_rpm\": 10}", "/runaway_speed_rpm",
                  "must be at least");
    strcpy(u, unit_json);
    r = strstr(u, "\"min\": 500");
    memcpy(r, "\"min\": 700", 10);
    t_job_refused(u, "{\"type\": \"modal\", \"speed_rpm\": 10}", "/operating_speed_range_rpm/max",
                  "must be at least min");
    free(u);
}

T_TEST(design_jobs_out_of_memory)
{
    T_CHECK(t_job_oom(unit_json,
                      "{\"type\": \"ucs\", \"stiffness\": {\"from\": 1e7, \"to\": 1e9, \"steps\": "
                      "4}, \"speed_rpm\": {\"from\": 0, \"to\": 600, \"steps\": 3}}",
                      NULL, NULL, 2, 400) > 0);
    T_CHECK(t_job_oom(unit_json,
                      "{\"type\": \"frf\", \"speed_rpm\": 300, \"frequency_hz\": {\"from\": 1, "
                      "\"to\": 40, \"steps\": 4}, \"input\": {\"at\": \"disk\", \"direction\": "
                      "\"y\"}, \"outputs\": [{\"at\": \"lower\", \"direction\": \"y\"}]}",
                      NULL, NULL, 2, 400) > 0);
}
