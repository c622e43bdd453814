/* tests/api/test_static_job.c — the eccentric generator through api_job (api/job.c static and
 * linearized analyses, api/result.c "static", api/plot_static.c), MODEL §5.
 *
 * Unit: the 70 MW generator rotor of papers B and D (examples/generator_70mw.json: a rigid
 * rotor m = 336000 kg, Jt = 3.3e6 kg m^2 at mid-span a = 0.5 of a massless Euler-Bernoulli
 * shaft L = 6.5 m, d = 0.799938 m, E = 2e11 Pa, in bearings k1 = k2 = 7e8 N/m), modified per
 * test. References computed here, independently of core:
 *  - MODEL §2's closed-form flexibility of this 4-DOF model (A, B, C) — the hub's translational
 *    flexibility is A, and at standstill each lateral plane is the 2 x 2 system
 *    M = diag(m, Jt), K = inv([[A, -B], [-B, C]]) (x, ry) with K_M = kR [[1, l], [l, Gamma]],
 *    Gamma = h^2/12 + l^2 (MODEL §5), whose frequencies follow from a quadratic;
 *  - with a point pull at the hub (h = 0, l = 0) and stator eccentricity e0 at angle theta,
 *    the stationary air-gap eccentricity eps solves eps - kappa eps (1 - eps^2)^(-3/2) = eps0,
 *    kappa = ke A, solved by bisection (as tests/core/test_static.c); the fold is where the
 *    left side's derivative vanishes. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <cjson/cJSON.h>

#include "api/job.h"
#include "api/plot.h"
#include "core/mem.h"
#include "tests/api/job_run.h"
#include "tests/api/svg_check.h"
#include "tests/t.h"

#define G_PI 3.14159265358979323846
static const double G_L = 6.5, G_A = 0.5, G_D = 0.799938, G_E = 2.0e11, G_K = 7.0e8;
static const double G_M = 336000, G_JT = 3.3e6, G_DR = 0.022, G_EPS0 = 0.0613;
static const double G_THETA = 31.7 * G_PI / 180.0;

/* ---- closed forms ------------------------------------------------------------------------ */

static double g_I(void)
{
    return G_PI * pow(G_D, 4) / 64.0;
}

static void g_flex(double *A, double *B, double *C)
{
    double a = G_A, b = 1 - G_A, EI = G_E * g_I();
    *A = pow(G_L, 3) * a * a * b * b / (3 * EI) + a * a / G_K + b * b / G_K;
    *B = G_L * G_L * a * b * (a - b) / (3 * EI) - (a / G_K - b / G_K) / G_L;
    *C = G_L * (1 - 3 * a * b) / (3 * EI) + (1 / G_K + 1 / G_K) / (G_L * G_L);
}

/* undamped standstill frequencies (Hz, ascending) of one plane with pull kR, rim h, offset l */
static void g_freqs(double kr, double h, double l, double f[2])
{
    double A, B, C;
    g_flex(&A, &B, &C);
    double det = A * C - B * B, gam = h * h / 12 + l * l;
    double k11 = C / det - kr, k12 = B / det - l * kr, k22 = A / det - gam * kr;
    double p = k11 / G_M, q = k12 / G_M, r = k12 / G_JT, s = k22 / G_JT;
    double tr = p + s, dt = p * s - q * r, disc = sqrt(tr * tr / 4 - dt);
    f[0] = sqrt(tr / 2 - disc) / (2 * G_PI);
    f[1] = sqrt(tr / 2 + disc) / (2 * G_PI);
}

static double g_phi(double kappa, double e)
{
    return e - kappa * e * pow(1 - e * e, -1.5);
}

static double g_fold(double kappa)
{
    double lo = 0, hi = 1 - 1e-15;
    for (int i = 0; i < 200; i++) {
        double m = 0.5 * (lo + hi);
        if (1 - kappa * (1 + 2 * m * m) * pow(1 - m * m, -2.5) > 0)
            lo = m;
        else
            hi = m;
    }
    return 0.5 * (lo + hi);
}

static double g_root(double kappa, double eps0)
{
    double lo = 0, hi = g_fold(kappa);
    for (int i = 0; i < 200; i++) {
        double m = 0.5 * (lo + hi);
        if (g_phi(kappa, m) < eps0)
            lo = m;
        else
            hi = m;
    }
    return 0.5 * (lo + hi);
}

static double g_kappa_crit(double eps0)
{
    double lo = 0, hi = 1;
    for (int i = 0; i < 200; i++) {
        double m = 0.5 * (lo + hi);
        if (g_phi(m, g_fold(m)) > eps0)
            lo = m;
        else
            hi = m;
    }
    return 0.5 * (lo + hi);
}

/* ---- unit documents ---------------------------------------------------------------------- */

static cJSON *g_unit(void)
{
    size_t len = 0;
    char *text = t_read_data("../../examples/generator_70mw.json", &len);
    T_CHECK(text != NULL);
    cJSON *doc = text ? cJSON_ParseWithLength(text, len) : NULL;
    free(text);
    T_CHECK(doc != NULL);
    return doc;
}

/* The member at a JSON Pointer of plain member names ("/generator/air_gap"), created as an
 * object path when missing; the last one is replaced by item. */
static void g_set(cJSON *root, const char *path, cJSON *item)
{
    char buf[128];
    snprintf(buf, sizeof buf, "%s", path + 1);
    cJSON *o = root;
    char *seg = buf, *slash;
    while ((slash = strchr(seg, '/')) != NULL) {
        *slash = '\0';
        cJSON *next = cJSON_GetObjectItemCaseSensitive(o, seg);
        if (!next)
            next = cJSON_AddObjectToObject(o, seg);
        o = next;
        seg = slash + 1;
    }
    if (cJSON_GetObjectItemCaseSensitive(o, seg))
        cJSON_ReplaceItemInObjectCaseSensitive(o, seg, item);
    else
        cJSON_AddItemToObject(o, seg, item);
}

static void g_num(cJSON *root, const char *path, double v)
{
    g_set(root, path, cJSON_CreateNumber(v));
}

static void g_str(cJSON *root, const char *path, const char *s)
{
    g_set(root, path, cJSON_CreateString(s));
}

/* point pull at the hub, model nonlinear, stator eccentricity eps0 dR at theta, kappa */
static cJSON *g_point_unit(double kappa, const char *model)
{
    double A, B, C;
    g_flex(&A, &B, &C);
    cJSON *u = g_unit();
    g_num(u, "/generator/rim_height", 0.0);
    g_num(u, "/generator/rim_offset", 0.0);
    g_num(u, "/generator/magnetic_pull/k_radial", kappa / A);
    g_str(u, "/generator/magnetic_pull/model", model);
    g_num(u, "/generator/stator_eccentricity/x", G_EPS0 * G_DR * cos(G_THETA));
    g_num(u, "/generator/stator_eccentricity/y", G_EPS0 * G_DR * sin(G_THETA));
    return u;
}

/* ---- running jobs ------------------------------------------------------------------------ */

/* Create, run (chunks, serial), finish: the result document, or NULL (failures recorded).
 * With want_fail, the run is expected to fail: its error goes to *fail_err, NULL returned. */
static cJSON *g_run(const cJSON *unit, const char *req, size_t chunks, core_err *fail_err)
{
    char *ut = cJSON_PrintUnformatted(unit);
    api_job *job = NULL;
    api_report rep;
    cJSON *doc = NULL;
    if (api_job_create(ut, strlen(ut), req, strlen(req), &job, &rep, NULL) != CORE_OK) {
        t_fail(__FILE__, __LINE__, "api_job_create", "%s: %s", rep.n ? rep.errors[0].where : "",
               rep.n ? rep.errors[0].detail : "");
        cJSON_free(ut);
        return NULL;
    }
    size_t n = api_job_max_chunks(job, chunks);
    core_err err;
    core_err_clear(&err);
    core_code rc = CORE_OK;
    for (size_t k = 0; k < n && rc == CORE_OK; k++)
        rc = api_job_run_chunk(job, k, n, NULL, NULL, &err);
    if (fail_err) {
        T_CHECK(rc != CORE_OK);
        *fail_err = err;
    } else if (rc != CORE_OK) {
        t_fail(__FILE__, __LINE__, "api_job_run_chunk", "%s: %s", err.where, err.detail);
    } else {
        char *out = NULL;
        if (api_job_finish(job, &out, &err) != CORE_OK)
            t_fail(__FILE__, __LINE__, "api_job_finish", "%s: %s", err.where, err.detail);
        doc = out ? cJSON_Parse(out) : NULL;
        api_free(out);
    }
    api_job_destroy(job);
    cJSON_free(ut);
    return doc;
}

static double jn(const cJSON *o, const char *k)
{
    const cJSON *v = cJSON_GetObjectItemCaseSensitive(o, k);
    return cJSON_IsNumber(v) ? v->valuedouble : NAN;
}

static const cJSON *jo(const cJSON *o, const char *k)
{
    return cJSON_GetObjectItemCaseSensitive(o, k);
}

static const cJSON *ja(const cJSON *o, const char *k, int i)
{
    return cJSON_GetArrayItem(cJSON_GetObjectItemCaseSensitive(o, k), i);
}

static int jtrue(const cJSON *o, const char *k)
{
    return cJSON_IsTrue(cJSON_GetObjectItemCaseSensitive(o, k));
}

/* ---- static ------------------------------------------------------------------------------ */

T_TEST(static_job_matches_scalar_equation)
{
    double A, B, C;
    g_flex(&A, &B, &C);
    double kappa = 0.6173 * g_kappa_crit(G_EPS0), ke = kappa / A;
    double eps = g_root(kappa, G_EPS0), F = ke * G_DR * eps * pow(1 - eps * eps, -1.5);
    cJSON *u = g_point_unit(kappa, "nonlinear");
    const double speeds[2] = {0.0, 125.0};
    for (int s = 0; s < 2; s++) {
        char req[96];
        snprintf(req, sizeof req, "{\"type\": \"static\", \"speed_rpm\": %g, \"modes\": 4}",
                 speeds[s]);
        cJSON *r = g_run(u, req, 2, NULL);
        T_CHECK(r != NULL);
        if (!r)
            continue;
        T_CHECK(jtrue(r, "found"));
        T_CHECK(jtrue(r, "stable"));
        T_CHECK(!jtrue(r, "stator_contact"));
        T_CHECK_REL(jn(r, "speed_rpm"), speeds[s], 0);
        T_CHECK_REL(jn(r, "load_factor"), 1.0, 0);
        /* air-gap eccentricity |q + u_ie| / dR and the rotor's own e' = |q| / dR (along theta) */
        T_CHECK_REL(jn(jo(r, "eccentricity"), "hub"), eps, 1e-9);
        T_CHECK_REL(jn(jo(r, "eccentricity"), "rim_top"), eps, 1e-9); /* h = 0 */
        T_CHECK_REL(jn(jo(r, "eccentricity"), "rim_bottom"), eps, 1e-9);
        T_CHECK_REL(jn(jo(r, "rotor_displacement"), "hub"), eps - G_EPS0, 1e-8);
        /* pull along theta of magnitude F = ke dR eps g(eps); no moment without a rim */
        const cJSON *mf = jo(r, "magnetic_force");
        T_CHECK_REL(jn(mf, "fx"), F * cos(G_THETA), 1e-9);
        T_CHECK_REL(jn(mf, "fy"), F * sin(G_THETA), 1e-9);
        T_CHECK_ABS(jn(mf, "mx"), 0, 1e-9 * F);
        T_CHECK_ABS(jn(mf, "my"), 0, 1e-9 * F);
        /* the hub node's displacement: F A along theta (massless shaft, nodal load) */
        const cJSON *hub = ja(r, "nodes", 1);
        T_CHECK_REL(jn(hub, "z"), 3.25, 1e-15);
        T_CHECK_REL(jn(hub, "x"), F * A * cos(G_THETA), 1e-8);
        T_CHECK_REL(jn(hub, "y"), F * A * sin(G_THETA), 1e-8);
        /* symmetric unit: each bearing carries half the pull, in its direction */
        for (int b = 0; b < 2; b++) {
            const cJSON *bl = ja(r, "bearing_loads", b);
            T_CHECK_REL(jn(bl, "magnitude"), 0.5 * F, 1e-8);
            T_CHECK_REL(jn(bl, "fx"), 0.5 * F * cos(G_THETA), 1e-8);
            T_CHECK_REL(jn(bl, "direction_deg"), 31.7, 1e-8);
        }
        T_CHECK_REL(jn(ja(r, "bearing_loads", 1), "z"), 6.5, 0);
        T_CHECK(strcmp(cJSON_GetStringValue(jo(ja(r, "bearing_loads", 0), "name")),
                       "k1 upper generator bearing") == 0);
        /* the rim geometry for plots, and the linearization's modes (4 requested) */
        T_CHECK_REL(jn(jo(r, "generator"), "air_gap"), G_DR, 0);
        T_CHECK_EQ(cJSON_GetArraySize(jo(r, "modes")), 4);
        T_CHECK(jn(r, "max_real") < 0);
        T_CHECK(jn(jo(r, "continuation"), "steps") >= 1);
        cJSON_Delete(r);
    }
    /* continuation_steps: at least that many equal load steps, the same point */
    cJSON *r =
        g_run(u, "{\"type\": \"static\", \"speed_rpm\": 60, \"continuation_steps\": 40}", 1, NULL);
    T_CHECK(r != NULL);
    T_CHECK(jn(jo(r, "continuation"), "steps") >= 40);
    T_CHECK_REL(jn(jo(r, "eccentricity"), "hub"), eps, 1e-9);
    cJSON_Delete(r);
    cJSON_Delete(u);
}

T_TEST(static_job_fold_is_a_result)
{
    /* beyond the critical pull there is no stationary point: found false with the last load
     * factor lambda = phi_max / eps0 and the state there, not an error */
    double kc = g_kappa_crit(G_EPS0), kappa = 1.0371 * kc;
    double es = g_fold(kappa), lam = g_phi(kappa, es) / G_EPS0;
    cJSON *u = g_point_unit(kappa, "nonlinear");
    cJSON *r = g_run(u, "{\"type\": \"static\", \"speed_rpm\": 125}", 1, NULL);
    T_CHECK(r != NULL);
    if (r) {
        T_CHECK(!jtrue(r, "found"));
        T_CHECK(jtrue(r, "stator_contact"));
        T_CHECK(lam < 1);
        T_CHECK_REL(jn(r, "load_factor"), lam, 1e-5);
        T_CHECK(jn(r, "load_factor") <= lam * (1 + 1e-8));
        T_CHECK(jn(jo(r, "eccentricity"), "hub") < es);
        T_CHECK_REL(jn(jo(r, "eccentricity"), "hub"), es, 1e-2);
        T_CHECK(cJSON_IsArray(jo(r, "modes")));
        /* the plot says so */
        char *rt = cJSON_PrintUnformatted(r), *svg = NULL;
        core_err e;
        T_CHECK_EQ(
            api_plot_svg("static", rt, strlen(rt), NULL, 0, "static-deflection", 0, &svg, &e),
            CORE_OK);
        T_CHECK(svg && strstr(svg, "No stationary point") != NULL);
        api_free(svg);
        cJSON_free(rt);
        cJSON_Delete(r);
    }
    /* the linear analyses of this unit have nothing to linearize about: the job fails and
     * says why (the server turns it into the job's error) */
    core_err e;
    core_err_clear(&e);
    g_run(u, "{\"type\": \"modal\", \"speed_rpm\": 125}", 1, &e);
    T_CHECK_EQ(e.code, CORE_E_NOCONV);
    T_CHECK_STR(e.where, "stationary point");
    T_CHECK(strstr(e.detail, "no stationary point at 125 rpm") != NULL);
    core_err_clear(&e);
    g_run(u, "{\"type\": \"campbell\", \"speed_rpm\": {\"from\": 0, \"to\": 125, \"steps\": 3}}", 2,
          &e);
    T_CHECK_EQ(e.code, CORE_E_NOCONV);
    core_err_clear(&e);
    g_run(u,
          "{\"type\": \"unbalance_response\", \"speed_rpm\": {\"from\": 10, \"to\": 125, "
          "\"steps\": 3}}",
          1, &e);
    T_CHECK_EQ(e.code, CORE_E_NOCONV);
    cJSON_Delete(u);
}

T_TEST(static_job_plot_and_csv)
{
    double kappa = 0.5 * g_kappa_crit(G_EPS0);
    cJSON *u = g_point_unit(kappa, "nonlinear");
    g_num(u, "/generator/rim_height", 3.0);
    g_num(u, "/generator/rim_offset", 0.41);
    cJSON *r = g_run(u, "{\"type\": \"static\", \"speed_rpm\": 125}", 1, NULL);
    T_CHECK(r != NULL);
    if (r) {
        /* a rim: the ends see different air gaps (the rim tilts with the rotor) */
        T_CHECK(jn(jo(r, "eccentricity"), "rim_top") != jn(jo(r, "eccentricity"), "rim_bottom"));
        char *rt = cJSON_PrintUnformatted(r), *ut = cJSON_PrintUnformatted(u), *svg = NULL;
        char *csv = NULL;
        core_err e;
        core_err_clear(&e);
        T_CHECK_EQ(api_plot_svg("static", rt, strlen(rt), ut, strlen(ut), "static-deflection", 0,
                                &svg, &e),
                   CORE_OK);
        T_CHECK(svg && t_svg_well_formed(svg));
        T_CHECK(svg && strstr(svg, "generator rim") && strstr(svg, "stator centre"));
        T_CHECK(svg && strstr(svg, "k1 upper generator bearing") != NULL);
        T_CHECK(svg && strstr(svg, "Static deflection at 125 rpm (stable)") != NULL);
        api_free(svg);
        T_CHECK_EQ(api_result_csv("static", rt, strlen(rt), &csv, &e), CORE_OK);
        T_CHECK_EQ(t_count(csv, "\r\n"), 4); /* header + 3 nodes */
        T_CHECK(csv && strncmp(csv, "node,z,x,y,rx,ry\r\n0,0,", 22) == 0);
        api_free(csv);
        /* a result without nodes cannot be drawn */
        core_err_clear(&e);
        T_CHECK_EQ(api_plot_svg("static", "{}", 2, NULL, 0, "static-deflection", 0, &svg, &e),
                   CORE_E_INVALID);
        T_CHECK_EQ(api_result_csv("static", "{}", 2, &csv, &e), CORE_E_INVALID);
        T_CHECK_EQ(api_plot_svg("static", rt, strlen(rt), NULL, 0, "campbell", 0, &svg, &e),
                   CORE_E_INVALID);
        cJSON_free(ut);
        cJSON_free(rt);
        cJSON_Delete(r);
    }
    cJSON_Delete(u);
}

T_TEST(static_job_request_errors)
{
    cJSON *u = g_point_unit(0.3, "nonlinear");
    char *ut = cJSON_PrintUnformatted(u);
    static const char *const bad[][2] = {
        {"{\"type\": \"static\"}", "/speed_rpm"},
        {"{\"type\": \"static\", \"speed_rpm\": {\"from\": 0, \"to\": 5, \"steps\": 2}}",
         "/speed_rpm"},
        {"{\"type\": \"static\", \"speed_rpm\": -3}", "/speed_rpm"},
        {"{\"type\": \"static\", \"speed_rpm\": 3, \"continuation_steps\": 0}",
         "/continuation_steps"},
        {"{\"type\": \"static\", \"speed_rpm\": 3, \"continuation_steps\": 1001}",
         "/continuation_steps"},
        {"{\"type\": \"static\", \"speed_rpm\": 3, \"continuation_steps\": 2.5}",
         "/continuation_steps"},
        {"{\"type\": \"static\", \"speed_rpm\": 3, \"modes\": 0}", "/modes"},
        {"{\"type\": \"static\", \"speed_rpm\": 3, \"orders\": [1]}", "/orders"},
    };
    for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
        api_job *job = NULL;
        api_report rep;
        int uf = -1;
        core_code rc =
            api_job_create(ut, strlen(ut), bad[i][0], strlen(bad[i][0]), &job, &rep, &uf);
        T_CHECK(rc != CORE_OK);
        T_CHECK(job == NULL);
        T_CHECK_EQ(uf, 0);
        T_CHECK(rep.n >= 1);
        if (rep.n)
            T_CHECK_STR(rep.errors[0].where, bad[i][1]);
    }
    /* the example requests in tests/data/requests are valid */
    const char *files[2] = {"requests/static.json", "requests/static_continuation.json"};
    for (int i = 0; i < 2; i++) {
        size_t len = 0;
        char *req = t_read_data(files[i], &len);
        T_CHECK(req != NULL);
        api_job *job = NULL;
        api_report rep;
        T_CHECK_EQ(api_job_create(ut, strlen(ut), req ? req : "", len, &job, &rep, NULL), CORE_OK);
        T_CHECK_STR(api_job_type(job), "static");
        T_CHECK_EQ(api_job_max_chunks(job, 4), 1);
        api_job_destroy(job);
        free(req);
    }
    cJSON_free(ut);
    cJSON_Delete(u);
}

T_TEST(static_job_out_of_memory)
{
    cJSON *u = g_point_unit(0.4, "nonlinear");
    char *ut = cJSON_PrintUnformatted(u);
    const char *req = "{\"type\": \"static\", \"speed_rpm\": 50}";
    T_CHECK(t_job_oom(ut, req, NULL, NULL, 1, 2000) > 0);
    cJSON_free(ut);
    cJSON_Delete(u);
}

/* ---- linear analyses of a nonlinear unit --------------------------------------------------- */

static double mode_f(const cJSON *r, int i)
{
    return jn(ja(r, "modes", i), "freq_hz");
}

T_TEST(static_job_paper_b_frequency_drop_70mw)
{
    /* Paper B: the pull can lower natural frequencies by up to about 50 %. The 70 MW unit
     * (alpha = 0.5, l = 0, h = 3 m, kR = 3.31e8 N/m): the first (cylindrical) pair falls by
     * ~46 %, against the closed form of the 4-DOF model (undamped, standstill). */
    cJSON *u = g_unit();
    g_num(u, "/damping/stiffness_proportional", 0.0);
    double f0[2], f1[2];
    g_freqs(0.0, 3.0, 0.0, f0);
    g_freqs(3.31e8, 3.0, 0.0, f1);
    const char *req = "{\"type\": \"modal\", \"speed_rpm\": 0, \"modes\": 4}";
    const char *models[3] = {"none", "linear", "nonlinear"};
    for (int m = 0; m < 3; m++) {
        g_str(u, "/generator/magnetic_pull/model", models[m]);
        cJSON *r = g_run(u, req, 1, NULL);
        T_CHECK(r != NULL);
        const double *f = m == 0 ? f0 : f1;
        /* degenerate x/y pairs at standstill; nonlinear with no stator eccentricity
         * linearizes about q = 0, where d f_e / d q is exactly K_M */
        T_CHECK_REL(mode_f(r, 0), f[0], 1e-9);
        T_CHECK_REL(mode_f(r, 1), f[0], 1e-9);
        T_CHECK_REL(mode_f(r, 2), f[1], 1e-9);
        T_CHECK_REL(mode_f(r, 3), f[1], 1e-9);
        cJSON_Delete(r);
    }
    double drop = 1 - f1[0] / f0[0];
    T_CHECK(drop > 0.45 && drop < 0.47);
    cJSON_Delete(u);
}

T_TEST(static_job_linearized_approaches_linear)
{
    /* a rim with offset (tilt coupling) and a tiny stator eccentricity: the linearization's
     * d f_e / d q = K_M (1 + O(eps^2)), so modal, Campbell and unbalance response of the
     * nonlinear unit approach the linear unit's to 1e-6; at a large eccentricity they do
     * not (the pull stiffens: lower first frequency) */
    cJSON *u = g_unit();
    g_num(u, "/generator/rim_offset", 0.413);
    const char *reqs[3] = {
        "{\"type\": \"modal\", \"speed_rpm\": 117.3, \"modes\": 4}",
        "{\"type\": \"campbell\", \"speed_rpm\": {\"from\": 0, \"to\": 300, \"steps\": 5}, "
        "\"modes\": 4}",
        "{\"type\": \"unbalance_response\", \"speed_rpm\": {\"from\": 40, \"to\": 300, \"steps\": "
        "5}, \"nodes\": [\"generator rotor\"]}"};
    for (int t = 0; t < 3; t++) {
        g_str(u, "/generator/magnetic_pull/model", "linear");
        g_num(u, "/generator/stator_eccentricity/x", 0.0);
        cJSON *lin = g_run(u, reqs[t], 2, NULL);
        g_str(u, "/generator/magnetic_pull/model", "nonlinear");
        g_num(u, "/generator/stator_eccentricity/x", 1e-5 * G_DR);
        cJSON *nl = g_run(u, reqs[t], 2, NULL);
        T_CHECK(lin && nl);
        if (!lin || !nl) {
            cJSON_Delete(lin);
            cJSON_Delete(nl);
            continue;
        }
        if (t == 0) {
            for (int i = 0; i < 4; i++)
                T_CHECK_REL(mode_f(nl, i), mode_f(lin, i), 1e-6);
        } else if (t == 1) {
            for (int i = 0; i < 4; i++)
                for (int s = 0; s < 5; s++)
                    T_CHECK_REL(
                        cJSON_GetArrayItem(jo(ja(nl, "modes", i), "freq_hz"), s)->valuedouble,
                        cJSON_GetArrayItem(jo(ja(lin, "modes", i), "freq_hz"), s)->valuedouble,
                        1e-6);
        } else {
            const cJSON *ax = jo(jo(ja(nl, "points", 0), "x"), "amplitude");
            const cJSON *bx = jo(jo(ja(lin, "points", 0), "x"), "amplitude");
            for (int s = 0; s < 5; s++)
                T_CHECK_REL(cJSON_GetArrayItem(ax, s)->valuedouble,
                            cJSON_GetArrayItem(bx, s)->valuedouble, 1e-6);
        }
        if (t == 0) {
            g_num(u, "/generator/stator_eccentricity/x", 0.04 * G_DR);
            cJSON *big = g_run(u, reqs[0], 1, NULL);
            T_CHECK(big && mode_f(big, 0) < (1 - 1e-3) * mode_f(lin, 0));
            cJSON_Delete(big);
        }
        cJSON_Delete(lin);
        cJSON_Delete(nl);
    }
    cJSON_Delete(u);
}

T_TEST(static_job_stability_independent_of_speed)
{
    /* MODEL §5: symmetric pull stiffness and positive damping (C = gamma K): stable iff
     * K - K_M positive definite, at any speed. Point pull at the hub: K - kR e e^T is positive
     * definite iff kR A < 1 (A = e^T K^-1 e, the hub's flexibility with tilt free). */
    double A, B, C;
    g_flex(&A, &B, &C);
    const double factor[2] = {0.973, 1.027};
    const double speeds[2] = {0.0, 413.0};
    for (int f = 0; f < 2; f++) {
        cJSON *u = g_point_unit(factor[f], "linear");
        g_num(u, "/generator/stator_eccentricity/x", 0.0);
        g_num(u, "/generator/stator_eccentricity/y", 0.0);
        for (int s = 0; s < 2; s++) {
            char req[96];
            snprintf(req, sizeof req, "{\"type\": \"modal\", \"speed_rpm\": %g}", speeds[s]);
            cJSON *r = g_run(u, req, 1, NULL);
            T_CHECK(r != NULL);
            T_CHECK_EQ(jtrue(r, "stable"), f == 0);
            cJSON_Delete(r);
        }
        cJSON_Delete(u);
    }
    /* nonlinear: the stationary point on the physical branch is stable at both speeds,
     * and the linearized modal analysis agrees with the static one's modes */
    cJSON *u = g_point_unit(0.8 * g_kappa_crit(G_EPS0), "nonlinear");
    for (int s = 0; s < 2; s++) {
        char req[96];
        snprintf(req, sizeof req, "{\"type\": \"static\", \"speed_rpm\": %g}", speeds[s]);
        cJSON *st = g_run(u, req, 1, NULL);
        snprintf(req, sizeof req, "{\"type\": \"modal\", \"speed_rpm\": %g}", speeds[s]);
        cJSON *md = g_run(u, req, 1, NULL);
        T_CHECK(st && md);
        T_CHECK(jtrue(st, "found") && jtrue(st, "stable") && jtrue(md, "stable"));
        for (int i = 0; i < 4; i++)
            T_CHECK_REL(mode_f(st, i), mode_f(md, i), 1e-9);
        cJSON_Delete(st);
        cJSON_Delete(md);
    }
    cJSON_Delete(u);
}

T_TEST(static_job_tsan_linearized_campbell_threads)
{
    /* the per-speed linearization is reentrant: chunks of a nonlinear unit's Campbell sweep
     * on two threads give the serial result exactly */
    cJSON *u = g_unit();
    g_str(u, "/generator/magnetic_pull/model", "nonlinear");
    g_num(u, "/generator/rim_offset", -0.37);
    g_num(u, "/generator/stator_eccentricity/x", 0.021 * G_DR);
    const char *req = "{\"type\": \"campbell\", \"speed_rpm\": {\"from\": 0, \"to\": 400, "
                      "\"steps\": 6}, \"modes\": 4}";
    char *ut = cJSON_PrintUnformatted(u);
    size_t n_threaded = 0;
    char *text[2] = {t_job_run(ut, req, 1, 0, NULL), t_job_run(ut, req, 2, 1, &n_threaded)};
    T_CHECK_EQ(n_threaded, 2);
    T_CHECK(text[0] && text[1] && strcmp(text[0], text[1]) == 0);
    api_free(text[0]);
    api_free(text[1]);
    cJSON_free(ut);
    cJSON_Delete(u);
}
