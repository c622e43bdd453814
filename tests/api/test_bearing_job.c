/* tests/api/test_bearing_job.c — geometry bearings through api_job (api/job_bearing.c):
 * the coefficients an analysis uses, the bearing_coefficients analysis, its plots.
 *
 * Rigid rotor: a disk of mass m on node 0 of a massless shaft whose other end is free, one
 * fluid-film bearing at the disk. The free massless cantilever carries no force, so the disk's
 * translation obeys m u'' + C u' + K u = 0 exactly, with the bearing's K, C: the modes are the
 * roots of det(m l^2 I + l C + K) = 0, a quartic solved here by Durand-Kerner. The bearing is
 * Friswell et al. (2010) Ex. 5.5.1 (docs/benchmarks.md §4.1): D = 0.1 m, L = 0.03 m, c = 0.1 mm,
 * eta = 0.1 Pa s, 525 N downward on the bearing (direction -90 deg). */
#include <complex.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include <cjson/cJSON.h>

#include "api/job.h"
#include "api/plot.h"
#include "core/bearing_geom.h"
#include "core/bearing_plain.h"
#include "core/bearing_tilt.h"
#include "core/mem.h"
#include "tests/api/job_run.h"
#include "tests/t.h"

#define BJ_PI   3.14159265358979323846
#define BJ_MASS 48750.0

#define BJ_MAT "\"materials\":{\"air\":{\"E\":2.1e11,\"nu\":0.3,\"rho\":0}}"
#define BJ_SHAFT                                                                                   \
    "\"shaft\":{\"sections\":[{\"length\":0.4,\"outer_diameter\":0.12,\"material\":\"air\"}]}"
#define BJ_DISK "\"rigid_bodies\":[{\"name\":\"disk\",\"z\":0,\"mass\":48750,\"Jt\":2350,\"Jp\":0}]"
#define BJ_SHORT                                                                                   \
    "{\"type\":\"plain\",\"model\":\"short\",\"diameter\":0.1,\"length\":0.03,"                    \
    "\"radial_clearance\":1e-4,\"viscosity\":0.1,\"load\":{\"force\":525,\"direction_deg\":-90}}"

static const char short_unit[] = "{\"name\":\"rigid rotor\",\"rated_speed_rpm\":1500," BJ_MAT
                                 "," BJ_SHAFT "," BJ_DISK ",\"bearings\":[{\"name\":\"guide\","
                                 "\"z\":0,\"geometry\":" BJ_SHORT "}]}";

/* Create, run every chunk serially, finish. Returns the result (api_free) or NULL. */
static char *bj_run(const char *unit, const char *req)
{
    return t_job_run(unit, req, 3, 0, NULL);
}

static double bj_num(const cJSON *o, const char *k)
{
    const cJSON *v = cJSON_GetObjectItemCaseSensitive(o, k);
    return cJSON_IsNumber(v) ? v->valuedouble : NAN;
}

/* m[r][c] of the i-th matrix of array member key of o. */
static double bj_mat(const cJSON *o, const char *key, int i, int r, int c)
{
    const cJSON *m = cJSON_GetArrayItem(cJSON_GetObjectItemCaseSensitive(o, key), i);
    const cJSON *v = cJSON_GetArrayItem(cJSON_GetArrayItem(m, r), c);
    return cJSON_IsNumber(v) ? v->valuedouble : NAN;
}

static double bj_at(const cJSON *o, const char *key, int i)
{
    const cJSON *v = cJSON_GetArrayItem(cJSON_GetObjectItemCaseSensitive(o, key), i);
    return cJSON_IsNumber(v) ? v->valuedouble : NAN;
}

/* Independent Ocvirk solution of the Friswell bearing at rpm. */
static core_bearing_result friswell_at(double rpm)
{
    core_plain_geom g = {CORE_PLAIN_SHORT, 0.1, 0.03, 1e-4, 0.1, 0, 0, 0};
    core_bearing_plain_ws *ws = core_bearing_plain_ws_create(&g, NULL, NULL);
    double load[2] = {525 * cos(-BJ_PI / 2), 525 * sin(-BJ_PI / 2)};
    core_bearing_result r;
    memset(&r, 0, sizeof r);
    T_CHECK_EQ(core_bearing_plain_solve(ws, rpm * BJ_PI / 30, load, &r, NULL), CORE_OK);
    core_bearing_plain_ws_destroy(ws);
    return r;
}

/* Roots of det(m l^2 I + l C + K) (Durand-Kerner on the monic quartic). */
static void rigid_roots(const core_bearing_coef *b, double m, double complex root[4])
{
    const double(*k)[2] = b->k, (*c)[2] = b->c;
    double a[5] = {m * m, m * (c[0][0] + c[1][1]),
                   m * (k[0][0] + k[1][1]) + c[0][0] * c[1][1] - c[0][1] * c[1][0],
                   c[0][0] * k[1][1] + c[1][1] * k[0][0] - c[0][1] * k[1][0] - c[1][0] * k[0][1],
                   k[0][0] * k[1][1] - k[0][1] * k[1][0]};
    double scale = sqrt((k[0][0] + k[1][1]) / m);
    for (int i = 0; i < 4; i++)
        root[i] = scale * cpow(0.4 + 0.9 * I, i);
    for (int it = 0; it < 500; it++)
        for (int i = 0; i < 4; i++) {
            double complex l = root[i];
            double complex p = (((a[0] * l + a[1]) * l + a[2]) * l + a[3]) * l + a[4];
            double complex d = a[0];
            for (int j = 0; j < 4; j++)
                if (j != i)
                    d *= l - root[j];
            root[i] = l - p / d;
        }
}

T_TEST(bearingjob_modal_uses_ocvirk)
{
    char *out = bj_run(short_unit, "{\"type\":\"modal\",\"speed_rpm\":1500,\"modes\":6}");
    cJSON *doc = out ? cJSON_Parse(out) : NULL;
    T_CHECK(doc != NULL);
    core_bearing_result r = friswell_at(1500);
    const cJSON *bc = cJSON_GetObjectItemCaseSensitive(doc, "bearing_coefficients");
    T_CHECK_EQ(cJSON_GetArraySize(bc), 1);
    const cJSON *b = cJSON_GetArrayItem(bc, 0);
    T_CHECK(b && strcmp(cJSON_GetObjectItemCaseSensitive(b, "name")->valuestring, "guide") == 0);
    T_CHECK_EQ(cJSON_GetArraySize(cJSON_GetObjectItemCaseSensitive(b, "clamped_speeds_rpm")), 0);
    T_CHECK_REL(bj_at(b, "speed_rpm", 0), 1500, 0);
    /* 75 rpm = 5 % of rated_speed_rpm 1500 (docs/API.md default) */
    T_CHECK_REL(bj_num(b, "min_speed_rpm"), 75, 1e-12);
    for (int i = 0; i < 2; i++)
        for (int j = 0; j < 2; j++) {
            T_CHECK_REL(bj_mat(b, "k", 0, i, j), r.coef.k[i][j], 1e-12);
            T_CHECK_REL(bj_mat(b, "c", 0, i, j), r.coef.c[i][j], 1e-12);
        }
    /* docs/benchmarks.md §4.1 at 1500 rpm, full precision */
    T_CHECK_REL(bj_mat(b, "k", 0, 1, 0), -25.06039e6, 1e-6);
    T_CHECK_REL(bj_mat(b, "c", 0, 1, 1), 294.9116e3, 1e-6);
    T_CHECK_ABS(bj_at(b, "eccentricity_ratio", 0), 0.266298, 1e-6);
    T_CHECK_ABS(bj_at(b, "attitude_deg", 0), 1.232552 * 180 / BJ_PI, 1e-4);
    /* the rigid rotor's modes: the two roots of the quartic with Im > 0 */
    double complex root[4];
    rigid_roots(&r.coef, BJ_MASS, root);
    const cJSON *modes = cJSON_GetObjectItemCaseSensitive(doc, "modes");
    int found = 0;
    for (int q = 0; q < 4; q++) {
        if (cimag(root[q]) <= 0)
            continue;
        double f = cimag(root[q]) / (2 * BJ_PI), z = -creal(root[q]) / cabs(root[q]);
        const cJSON *md;
        cJSON_ArrayForEach(md, modes)
        {
            if (fabs(bj_num(md, "freq_hz") - f) <= 1e-7 * f) {
                T_CHECK_ABS(bj_num(md, "damping_ratio"), z, 1e-7);
                found++;
                break;
            }
        }
    }
    T_CHECK_EQ(found, 2);
    cJSON_Delete(doc);
    api_free(out);
}

/* static and transient results list the computed coefficients they used too */
T_TEST(bearingjob_static_and_transient_list_coefficients)
{
    core_bearing_result r = friswell_at(1500);
    const char *reqs[2] = {"{\"type\":\"static\",\"speed_rpm\":1500}",
                           "{\"type\":\"transient\",\"speed_rpm\":1500,\"revolutions\":2}"};
    for (int q = 0; q < 2; q++) {
        char *out = bj_run(short_unit, reqs[q]);
        cJSON *doc = out ? cJSON_Parse(out) : NULL;
        const cJSON *bc = cJSON_GetObjectItemCaseSensitive(doc, "bearing_coefficients");
        T_CHECK_EQ(cJSON_GetArraySize(bc), 1);
        const cJSON *b = cJSON_GetArrayItem(bc, 0);
        T_CHECK_REL(bj_at(b, "speed_rpm", 0), 1500, 0);
        T_CHECK_REL(bj_mat(b, "k", 0, 1, 0), r.coef.k[1][0], 1e-12);
        T_CHECK_REL(bj_mat(b, "c", 0, 0, 0), r.coef.c[0][0], 1e-12);
        cJSON_Delete(doc);
        api_free(out);
    }
}

T_TEST(bearingjob_campbell_from_zero_clamps)
{
    char *out = bj_run(short_unit, "{\"type\":\"campbell\",\"speed_rpm\":{\"from\":0,\"to\":1500,"
                                   "\"steps\":4},\"modes\":4}");
    cJSON *doc = out ? cJSON_Parse(out) : NULL;
    T_CHECK(doc != NULL);
    const cJSON *b =
        cJSON_GetArrayItem(cJSON_GetObjectItemCaseSensitive(doc, "bearing_coefficients"), 0);
    const cJSON *cl = cJSON_GetObjectItemCaseSensitive(b, "clamped_speeds_rpm");
    T_CHECK_EQ(cJSON_GetArraySize(cl), 1);
    T_CHECK_REL(bj_at(b, "clamped_speeds_rpm", 0), 0, 0);
    T_CHECK_EQ(cJSON_GetArraySize(cJSON_GetObjectItemCaseSensitive(b, "speed_rpm")), 4);
    /* 0 rpm uses the coefficients at min_speed_rpm = 75; 1000 rpm its own */
    core_bearing_result r75 = friswell_at(75), r1000 = friswell_at(1000);
    for (int i = 0; i < 2; i++)
        for (int j = 0; j < 2; j++) {
            T_CHECK_REL(bj_mat(b, "k", 0, i, j), r75.coef.k[i][j], 1e-12);
            T_CHECK_REL(bj_mat(b, "c", 0, i, j), r75.coef.c[i][j], 1e-12);
            T_CHECK_REL(bj_mat(b, "k", 2, i, j), r1000.coef.k[i][j], 1e-12);
        }
    T_CHECK_REL(bj_at(b, "eccentricity_ratio", 0), r75.eccentricity_ratio, 1e-12);
    /* the Campbell's modes at 1500 rpm are the modal analysis's there */
    double complex root[4];
    core_bearing_result r1500 = friswell_at(1500);
    rigid_roots(&r1500.coef, BJ_MASS, root);
    const cJSON *modes = cJSON_GetObjectItemCaseSensitive(doc, "modes");
    int found = 0;
    for (int q = 0; q < 4; q++) {
        if (cimag(root[q]) <= 0)
            continue;
        double f = cimag(root[q]) / (2 * BJ_PI);
        const cJSON *md;
        cJSON_ArrayForEach(md, modes)
        {
            const cJSON *fh =
                cJSON_GetArrayItem(cJSON_GetObjectItemCaseSensitive(md, "freq_hz"), 3);
            if (cJSON_IsNumber(fh) && fabs(fh->valuedouble - f) <= 1e-7 * f) {
                found++;
                break;
            }
        }
    }
    /* the backward mode is overdamped at 0 rpm (film at 75 rpm), so only the forward one is a
     * track starting there (tracks begin at the first speed, docs/API.md) */
    T_CHECK_EQ(found, 1);
    cJSON_Delete(doc);
    api_free(out);
}

T_TEST(bearingjob_unbalance_lists_coefficients)
{
    char *out =
        bj_run(short_unit, "{\"type\":\"unbalance_response\",\"speed_rpm\":{\"from\":600,\"to\":"
                           "1500,\"steps\":2}}");
    cJSON *doc = out ? cJSON_Parse(out) : NULL;
    T_CHECK(doc != NULL);
    /* the existing "bearings" member (forces) stays; the coefficients are added beside it */
    T_CHECK(cJSON_GetObjectItemCaseSensitive(doc, "bearings") != NULL);
    const cJSON *b =
        cJSON_GetArrayItem(cJSON_GetObjectItemCaseSensitive(doc, "bearing_coefficients"), 0);
    core_bearing_result r = friswell_at(600);
    T_CHECK_REL(bj_mat(b, "k", 0, 0, 1), r.coef.k[0][1], 1e-12);
    T_CHECK_REL(bj_at(b, "speed_rpm", 1), 1500, 0);
    cJSON_Delete(doc);
    api_free(out);
}

T_TEST(bearingjob_coefficients_friswell_1500)
{
    char *out = bj_run(short_unit, "{\"type\":\"bearing_coefficients\",\"speed_rpm\":1500,"
                                   "\"bearing\":\"guide\"}");
    cJSON *doc = out ? cJSON_Parse(out) : NULL;
    T_CHECK(doc != NULL);
    T_CHECK_REL(bj_at(doc, "speed_rpm", 0), 1500, 0);
    const cJSON *b = cJSON_GetArrayItem(cJSON_GetObjectItemCaseSensitive(doc, "bearings"), 0);
    /* docs/benchmarks.md §4.1, Friswell Ex. 5.5.1 at 1500 rpm, full precision, 1e-6 */
    T_CHECK_ABS(bj_at(b, "eccentricity_ratio", 0), 0.266298, 1e-6);
    T_CHECK_ABS(bj_at(b, "attitude_deg", 0) * BJ_PI / 180, 1.232552, 1e-6);
    static const double k[2][2] = {{12.80796e6, 16.39359e6}, {-25.06039e6, 8.81530e6}};
    static const double c[2][2] = {{232.8969e3, -81.9244e3}, {-81.9244e3, 294.9116e3}};
    for (int i = 0; i < 2; i++)
        for (int j = 0; j < 2; j++) {
            T_CHECK_REL(bj_mat(b, "k", 0, i, j), k[i][j], 1e-6);
            T_CHECK_REL(bj_mat(b, "c", 0, i, j), c[i][j], 1e-6);
            T_CHECK_REL(bj_mat(b, "m", 0, i, j), 0, 0);
        }
    double e = bj_at(b, "eccentricity_ratio", 0), om = 1500 * BJ_PI / 30;
    T_CHECK_REL(bj_at(b, "min_film_thickness", 0), 1e-4 * (1 - e), 1e-12);
    /* Petroff loss of the full film: 2 pi eta R^3 w^2 L / (c sqrt(1 - e^2)) */
    T_CHECK_REL(bj_at(b, "power_loss", 0),
                2 * BJ_PI * 0.1 * pow(0.05, 3) * om * om * 0.03 / (1e-4 * sqrt(1 - e * e)), 1e-9);
    /* the pressure field's peak is the reported max_pressure within the 5 deg grid: the
     * Ocvirk profile sin t / (1 + e cos t)^3 is flat at its top */
    const cJSON *pr = cJSON_GetObjectItemCaseSensitive(doc, "pressure");
    const cJSON *film = cJSON_GetArrayItem(cJSON_GetObjectItemCaseSensitive(pr, "films"), 0);
    double pmax = 0;
    const cJSON *row, *v;
    cJSON_ArrayForEach(row, cJSON_GetObjectItemCaseSensitive(film, "p"))
    {
        cJSON_ArrayForEach(v, row) pmax = fmax(pmax, v->valuedouble);
    }
    T_CHECK(pmax <= bj_at(b, "max_pressure", 0) * (1 + 1e-12));
    T_CHECK(pmax >= 0.97 * bj_at(b, "max_pressure", 0));
    /* plots and table */
    char *svg = NULL;
    core_err err;
    core_err_clear(&err);
    T_CHECK_EQ(api_plot_svg("bearing_coefficients", out, strlen(out), NULL, 0,
                            "bearing-coefficients", 0, &svg, &err),
               CORE_OK);
    T_CHECK(svg && strstr(svg, "<svg") && strstr(svg, "stiffness k"));
    api_free(svg);
    svg = NULL;
    T_CHECK_EQ(
        api_plot_svg("bearing_coefficients", out, strlen(out), NULL, 0, "pressure", 0, &svg, &err),
        CORE_OK);
    T_CHECK(svg && strstr(svg, "<rect") && strstr(svg, "Film pressure"));
    api_free(svg);
    char *csv = NULL;
    T_CHECK_EQ(api_result_csv("bearing_coefficients", out, strlen(out), &csv, &err), CORE_OK);
    T_CHECK(csv && strstr(csv, "guide,1500,"));
    api_free(csv);
    cJSON_Delete(doc);
    api_free(out);
}

/* 5 pads of 60 deg, load between pads 0 and 1 (Lund's load-between-pads layout). */
#define BJ_TILT                                                                                    \
    "{\"type\":\"tilting_pad\",\"diameter\":0.2385,\"length\":0.0917,\"radial_clearance\":"        \
    "1.37e-4,\"pads\":5,\"pad_arc_deg\":60,\"pivot_offset\":0.5,\"preload\":0.25,"                 \
    "\"first_pivot_deg\":-54,\"viscosity\":0.0274,\"pad_inertia\":0.0113,\"load\":{\"force\":"     \
    "8650,\"direction_deg\":-90,\"at_speed_rpm\":3000,\"speed_exponent\":2}}"

static const char tilt_unit[] = "{\"name\":\"tilting rotor\"," BJ_MAT "," BJ_SHAFT "," BJ_DISK
                                ",\"bearings\":[{\"name\":\"tp\",\"z\":0,\"min_speed_rpm\":200,"
                                "\"geometry\":" BJ_TILT "}]}";

static core_bearing_tilt_ws *tilt_ws(void)
{
    core_tilt_geom g = {0.2385, 0.0917, 1.37e-4,           0.0274, 5, 60 * BJ_PI / 180,
                        0.5,    0.25,   -54 * BJ_PI / 180, 0.0113, 0};
    return core_bearing_tilt_ws_create(&g, NULL, NULL);
}

T_TEST(bearingjob_tilting_pad_modal_and_fit)
{
    /* modal at 2400 rpm: the synchronous reduction at the load 8650 (2400/3000)^2 N */
    char *out = bj_run(tilt_unit, "{\"type\":\"modal\",\"speed_rpm\":2400}");
    cJSON *doc = out ? cJSON_Parse(out) : NULL;
    T_CHECK(doc != NULL);
    const cJSON *b =
        cJSON_GetArrayItem(cJSON_GetObjectItemCaseSensitive(doc, "bearing_coefficients"), 0);
    core_bearing_tilt_ws *ws = tilt_ws();
    double f = 8650 * pow(2400.0 / 3000.0, 2), load[2] = {0, -f};
    core_bearing_result r;
    T_CHECK_EQ(core_bearing_tilt_solve(ws, 2400 * BJ_PI / 30, load, &r, NULL), CORE_OK);
    for (int i = 0; i < 2; i++)
        for (int j = 0; j < 2; j++) {
            T_CHECK_REL(bj_mat(b, "k", 0, i, j), r.coef.k[i][j], 1e-9);
            T_CHECK_REL(bj_mat(b, "c", 0, i, j), r.coef.c[i][j], 1e-9);
        }
    const cJSON *l0 = cJSON_GetArrayItem(cJSON_GetObjectItemCaseSensitive(b, "load"), 0);
    T_CHECK_REL(cJSON_GetArrayItem(l0, 1)->valuedouble, -f, 1e-12);
    T_CHECK_ABS(cJSON_GetArrayItem(l0, 0)->valuedouble, 0, 1e-9);
    cJSON_Delete(doc);
    api_free(out);
    /* bearing_coefficients with frequency_dependent: the K, C, M impedance fit; 100 rpm is
     * below min_speed_rpm 200 and is listed */
    out = bj_run(tilt_unit, "{\"type\":\"bearing_coefficients\",\"speed_rpm\":{\"from\":100,"
                            "\"to\":2400,\"steps\":2},\"frequency_dependent\":true}");
    doc = out ? cJSON_Parse(out) : NULL;
    T_CHECK(doc != NULL);
    b = cJSON_GetArrayItem(cJSON_GetObjectItemCaseSensitive(doc, "bearings"), 0);
    T_CHECK(cJSON_IsTrue(cJSON_GetObjectItemCaseSensitive(doc, "frequency_dependent")));
    T_CHECK_REL(bj_at(b, "clamped_speeds_rpm", 0), 100, 0);
    core_bearing_coef fit;
    T_CHECK_EQ(core_bearing_tilt_fit(ws, 0, NULL, &fit, NULL), CORE_OK);
    /* the job reached 2400 rpm warm-started from 200 rpm, ws from cold: the equilibria agree
     * to the solvers' tolerance (force residual 1e-10 of the load), the coefficients to ~1e-7 */
    for (int i = 0; i < 2; i++)
        for (int j = 0; j < 2; j++) {
            T_CHECK_REL(bj_mat(b, "k", 1, i, j), fit.k[i][j], 1e-6);
            T_CHECK_REL(bj_mat(b, "c", 1, i, j), fit.c[i][j], 1e-6);
            T_CHECK_ABS(bj_mat(b, "m", 1, i, j), fit.m[i][j], 1e-6 * fabs(fit.m[1][1]));
        }
    T_CHECK(fabs(fit.m[1][1]) > 0);
    /* 5 pads: five films in the pressure field */
    const cJSON *pr = cJSON_GetObjectItemCaseSensitive(doc, "pressure");
    T_CHECK_EQ(cJSON_GetArraySize(cJSON_GetObjectItemCaseSensitive(pr, "films")), 5);
    core_bearing_tilt_ws_destroy(ws);
    cJSON_Delete(doc);
    api_free(out);
}

/* Expect api_job_create to refuse with an error at ptr containing substr. */
static void
bj_refuse(const char *unit, const char *req, const char *ptr, const char *substr, int line)
{
    api_job *job = NULL;
    api_report rep;
    core_code rc = api_job_create(unit, strlen(unit), req, strlen(req), &job, &rep, NULL);
    int hit = 0;
    for (size_t i = 0; i < rep.n; i++)
        hit |= strcmp(rep.errors[i].where, ptr) == 0 && strstr(rep.errors[i].detail, substr);
    if (rc == CORE_OK || job || !hit)
        t_fail(__FILE__, line, "bj_refuse", "want %s '%s'; got rc %d first %s '%s'", ptr, substr,
               (int)rc, rep.n ? rep.errors[0].where : "", rep.n ? rep.errors[0].detail : "");
    else
        t_pass();
    api_job_destroy(job);
}

T_TEST(bearingjob_request_errors)
{
    bj_refuse(short_unit,
              "{\"type\":\"bearing_coefficients\",\"speed_rpm\":1500,\"bearing\":"
              "\"nope\"}",
              "/bearing", "unknown bearing", __LINE__);
    bj_refuse(short_unit,
              "{\"type\":\"bearing_coefficients\",\"speed_rpm\":1500,"
              "\"frequency_dependent\":1}",
              "/frequency_dependent", "true or false", __LINE__);
    bj_refuse(short_unit, "{\"type\":\"bearing_coefficients\",\"speed_rpm\":1500,\"modes\":3}",
              "/modes", "unknown member", __LINE__);
    static const char typed[] = "{" BJ_MAT "," BJ_SHAFT "," BJ_DISK ",\"bearings\":[{\"name\":"
                                "\"t\",\"z\":0,\"k\":[[1e7,0],[0,1e7]]}]}";
    bj_refuse(typed, "{\"type\":\"bearing_coefficients\",\"speed_rpm\":1500}", "/type",
              "no bearing with a geometry", __LINE__);
    bj_refuse(typed, "{\"type\":\"bearing_coefficients\",\"speed_rpm\":1500,\"bearing\":\"t\"}",
              "/bearing", "typed coefficients", __LINE__);
    /* a finite bearing that cannot carry its load at min_speed_rpm: 422 at its geometry */
    static const char crushed[] =
        "{" BJ_MAT "," BJ_SHAFT "," BJ_DISK ",\"bearings\":[{\"name\":\"g\",\"z\":0,"
        "\"geometry\":{\"type\":\"plain\",\"model\":\"finite\",\"diameter\":0.1,\"length\":0.03,"
        "\"radial_clearance\":1e-4,\"viscosity\":0.1,\"load\":{\"force\":5.25e9,"
        "\"direction_deg\":-90}}}]}";
    bj_refuse(crushed, "{\"type\":\"modal\",\"speed_rpm\":10}", "/bearings/0/geometry",
              "bearing 'g' at", __LINE__);
}

/* One job with the n-th allocation failing: CORE_OK and a result, or a clean failure. */
static core_code bj_run_quiet(const char *unit, const char *req, char **out)
{
    *out = NULL;
    api_job *job = NULL;
    api_report rep;
    core_code rc = api_job_create(unit, strlen(unit), req, strlen(req), &job, &rep, NULL);
    core_err err;
    core_err_clear(&err);
    size_t n = rc == CORE_OK ? api_job_max_chunks(job, 2) : 0;
    for (size_t k = 0; k < n && rc == CORE_OK; k++)
        rc = api_job_run_chunk(job, k, n, NULL, NULL, &err);
    if (rc == CORE_OK)
        rc = api_job_finish(job, out, &err);
    api_job_destroy(job);
    return rc;
}

T_TEST(bearingjob_oom)
{
    static const char *const reqs[] = {
        "{\"type\":\"modal\",\"speed_rpm\":1500,\"modes\":4}",
        "{\"type\":\"bearing_coefficients\",\"speed_rpm\":{\"from\":0,\"to\":1500,\"steps\":3}}"};
    for (size_t q = 0; q < 2; q++) {
        int fired = 1;
        long n = 1;
        for (; fired && n < 2000; n++) {
            char *out = NULL;
            core_fault_arm(n);
            core_code rc = bj_run_quiet(short_unit, reqs[q], &out);
            fired = core_fault_hit();
            core_fault_arm(0);
            if (!fired) {
                T_CHECK_EQ(rc, CORE_OK);
                T_CHECK(out && strstr(out, "\"eccentricity_ratio\""));
            } else if (rc == CORE_OK) {
                T_CHECK(out != NULL); /* a fault some path tolerated */
            } else {
                T_CHECK(out == NULL);
            }
            api_free(out);
        }
        T_CHECK(!fired);
    }
}
