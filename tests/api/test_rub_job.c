/* tests/api/test_rub_job.c — `transient`, `bifurcation` and `reduction` through api_job (JSON
 * unit + request in, result JSON out; api/analysis/time/rub_job.c, api/analysis/time/rub_request.c,
 * api/analysis/time/rub_result.c, api/plot/rub.c with the real core).
 *
 * The rub unit is tests/core/test_transient.c's Jeffcott rotor written as JSON: a rigid disk
 * m = 5 kg (Jt = 0.01, Jp = 0) at z = 0 with a bearing (k, c) to ground and the turbine on the
 * same node, and a massless free-ended Euler-Bernoulli stub to z = 0.1 m (condensed out; a free
 * end carries no force), so the disk's x, y obey m x'' + c x' + k x = f exactly
 * (docs/benchmarks.md §3.1 k = 368264.47 N/m, m = 5 kg). Contact as docs/benchmarks.md §7 (kC = 10
 * k, mu = 0.1, R = 0.05 m so that sign(vc) = +1; see test_transient.c for the mapping). */
#include <math.h>
#include <pthread.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <cjson/cJSON.h>

#include "api/analysis/time/rub_int.h"
#include "api/job.h"
#include "api/plot.h"
#include "api/unit.h"
#include "core/eig.h"
#include "core/fe.h"
#include "core/mem.h"
#include "core/reduce.h"
#include "tests/api/job_run.h"
#include "tests/api/svg_check.h"
#include "tests/t.h"

#define R_PI 3.14159265358979323846
static const double RK = 368264.47, RM = 5.0; /* benchmarks §3.1 / §7 */

static double wn(void)
{
    return sqrt(RK / RM);
}

static double rpm_of(double s)
{
    return s * wn() * 60 / (2 * R_PI);
}

/* The rub Jeffcott unit as JSON into buf. */
static void rub_unit(char *buf, size_t n, double zeta, double e, double delta, double kc, double mu)
{
    double c = 2 * zeta * sqrt(RK * RM);
    snprintf(buf, n,
             "{\"name\": \"rub Jeffcott\","
             " \"materials\": {\"massless\": {\"E\": 2.0e11, \"nu\": 0.3, \"rho\": 0}},"
             " \"shaft\": {\"theory\": \"euler-bernoulli\", \"sections\": ["
             "   {\"length\": 0.1, \"outer_diameter\": 0.01, \"material\": \"massless\","
             "    \"elements\": 1}]},"
             " \"rigid_bodies\": [{\"name\": \"disk\", \"z\": 0, \"mass\": 5, \"Jp\": 0,"
             "   \"Jt\": 0.01, \"unbalance\": {\"eccentricity\": %.17g, \"phase_deg\": 0}}],"
             " \"bearings\": [{\"name\": \"support\", \"z\": 0,"
             "   \"k\": [[%.17g, 0], [0, %.17g]], \"c\": [[%.17g, 0], [0, %.17g]]}],"
             " \"turbine\": {\"z\": 0, \"radius\": 0.05, \"clearance\": %.17g,"
             "   \"contact_stiffness\": %.17g, \"friction\": %.17g}}",
             e, RK, RK, c, c, delta, kc, mu);
}

/* benchmarks §7 closed form: steady synchronous full annular rub radius r > delta, bisection
 * on [lo, hi] delta (one root inside). */
static double rub_root(double s, double zeta, double e, double delta, double lo, double hi)
{
    double w = s * wn(), c = 2 * zeta * sqrt(RK * RM), kr = 10 * RK, mu = 0.1;
    double a = lo * delta, b = hi * delta;
    for (int i = 0; i < 200; i++) {
        double r = 0.5 * (a + b);
        double p = (RK - RM * w * w) * r + kr * (r - delta), q = c * w * r + mu * kr * (r - delta);
        double pa = (RK - RM * w * w) * a + kr * (a - delta),
               qa = c * w * a + mu * kr * (a - delta);
        double f = p * p + q * q - pow(RM * e * w * w, 2);
        double fa = pa * pa + qa * qa - pow(RM * e * w * w, 2);
        if ((f < 0) == (fa < 0))
            a = r;
        else
            b = r;
    }
    return 0.5 * (a + b);
}

typedef struct prog {
    int calls, cancel_at;
    double last;
    int monotone;
} prog;

static int prog_cb(void *ctx, double f)
{
    prog *p = ctx;
    p->calls++;
    if (f + 1e-12 < p->last)
        p->monotone = 0;
    p->last = f;
    return p->cancel_at > 0 && p->calls >= p->cancel_at;
}

/* Create, run n_chunks chunks (serially), finish: the result text (api_free) or NULL. */
static char *analyze(const char *unit, const char *req, size_t n_chunks)
{
    api_job *job = NULL;
    api_report rep;
    if (api_job_create(unit, strlen(unit), req, strlen(req), &job, &rep, NULL) != CORE_OK) {
        t_fail(__FILE__, __LINE__, "api_job_create", "%s: %s", rep.n ? rep.errors[0].where : "",
               rep.n ? rep.errors[0].detail : "");
        return NULL;
    }
    core_err err;
    core_err_clear(&err);
    int ok = 1;
    for (size_t k = 0; k < n_chunks && ok; k++) {
        prog p = {0, 0, 0.0, 1};
        if (api_job_run_chunk(job, k, n_chunks, prog_cb, &p, &err) != CORE_OK) {
            t_fail(__FILE__, __LINE__, "api_job_run_chunk", "%s: %s", err.where, err.detail);
            ok = 0;
        }
        T_CHECK(p.monotone);
        T_CHECK(p.calls >= 1);
    }
    char *out = NULL;
    if (ok && api_job_finish(job, &out, &err) != CORE_OK)
        t_fail(__FILE__, __LINE__, "api_job_finish", "%s: %s", err.where, err.detail);
    api_job_destroy(job);
    return out;
}

static double num(const cJSON *o, const char *k)
{
    const cJSON *v = cJSON_GetObjectItemCaseSensitive(o, k);
    return cJSON_IsNumber(v) ? v->valuedouble : NAN;
}

static const cJSON *obj(const cJSON *o, const char *k)
{
    return cJSON_GetObjectItemCaseSensitive(o, k);
}

static const char *str(const cJSON *o, const char *k)
{
    const cJSON *v = cJSON_GetObjectItemCaseSensitive(o, k);
    return cJSON_IsString(v) ? v->valuestring : NULL;
}

/* Every plot of type renders to well-formed SVG; also written to $RUB_SVG_DIR when set (to
 * look at them), and the CSV table has a header and rows. */
static void check_plots(const char *type, const char *result, const char *unit)
{
    const char *const *names = api_plot_names(type);
    T_CHECK(names != NULL);
    for (size_t k = 0; names && names[k]; k++) {
        char *svg = NULL;
        core_err err;
        core_err_clear(&err);
        core_code rc =
            api_plot_svg(type, result, strlen(result), unit, strlen(unit), names[k], 0, &svg, &err);
        T_CHECK_EQ(rc, CORE_OK);
        if (rc != CORE_OK)
            printf("note plot %s/%s: %s\n", type, names[k], err.detail);
        T_CHECK(svg && t_svg_well_formed(svg));
        const char *dir = getenv("RUB_SVG_DIR");
        if (svg && dir) {
            char path[512];
            snprintf(path, sizeof path, "%s/%s-%s.svg", dir, type, names[k]);
            FILE *f = fopen(path, "w");
            if (f) {
                fputs(svg, f);
                fclose(f);
            }
        }
        api_free(svg);
    }
    char *csv = NULL;
    core_err err;
    core_err_clear(&err);
    T_CHECK_EQ(api_result_csv(type, result, strlen(result), &csv, &err), CORE_OK);
    T_CHECK(csv && t_count(csv, "\r\n") >= 2);
    api_free(csv);
}

/* ---- transient -------------------------------------------------------------------------- */

/* benchmarks §7: s = 1.0 from rest converges to the full annular rub r / delta = 1.0199612 with
 * zero radius fluctuation; contact force N sqrt(1 + mu^2), N = kC (r - delta). */
T_TEST(rubjob_transient_full_annular_rub)
{
    char unit[2048], req[512];
    double zeta = 0.1, e = 60e-6, d = 0.2e-3;
    rub_unit(unit, sizeof unit, zeta, e, d, 10 * RK, 0.1);
    double root = rub_root(1.0, zeta, e, d, 1.0, 1.5) / d;
    T_CHECK_ABS(root, 1.019961, 1e-6); /* the closed form against the table */
    snprintf(req, sizeof req,
             "{\"type\": \"transient\", \"speed_rpm\": %.17g, \"revolutions\": 120,"
             " \"initial\": \"rest\", \"output_points\": 400, \"sections\": 15,"
             " \"points\": [\"turbine\", \"disk\"]}",
             rpm_of(1.0));
    char *out = analyze(unit, req, 1);
    cJSON *doc = out ? cJSON_Parse(out) : NULL;
    T_CHECK(doc != NULL);
    if (doc) {
        const cJSON *s = obj(doc, "summary");
        T_CHECK_REL(num(s, "radius_max") / d, 1.0199612, 1e-4);
        T_CHECK_REL(num(s, "radius_min") / d, 1.0199612, 1e-4);
        T_CHECK_REL(num(s, "contact_fraction"), 1.0, 1e-12);
        T_CHECK_EQ(num(s, "backward_whirl_fraction"), 0.0);
        double N = 10 * RK * (root - 1) * d;
        T_CHECK_REL(num(s, "max_contact_force"), N * sqrt(1 + 0.01), 2e-3);
        T_CHECK(num(s, "min_slip_speed") > 0);
        T_CHECK_EQ(num(s, "revolutions"), 20);
        T_CHECK_STR(str(doc, "model"), "full");
        T_CHECK_EQ(num(doc, "n_dof_integrated"), 4);
        const cJSON *se = obj(doc, "series");
        T_CHECK_EQ(cJSON_GetArraySize(obj(se, "t")), 400);
        T_CHECK_EQ(cJSON_GetArraySize(obj(se, "contact_force")), 400);
        const cJSON *p0 = cJSON_GetArrayItem(obj(se, "points"), 0);
        T_CHECK_STR(str(p0, "name"), "turbine");
        T_CHECK_EQ(cJSON_GetArraySize(obj(p0, "vx")), 400);
        /* the orbit is a circle of radius r: the central-difference speed is ~ r Omega */
        double x = cJSON_GetArrayItem(obj(p0, "x"), 200)->valuedouble;
        double y = cJSON_GetArrayItem(obj(p0, "y"), 200)->valuedouble;
        double vx = cJSON_GetArrayItem(obj(p0, "vx"), 200)->valuedouble;
        double vy = cJSON_GetArrayItem(obj(p0, "vy"), 200)->valuedouble;
        T_CHECK_REL(hypot(x, y) / d, 1.0199612, 1e-4);
        /* 400 samples over 20 revolutions (both ends included): the central difference over
         * +-dt is low by sin(w dt) / (w dt), w dt = 2 pi 20 / 399 */
        double h = 2 * R_PI * 20 / 399;
        T_CHECK_REL(hypot(vx, vy), hypot(x, y) * wn() * sin(h) / h, 1e-3);
        T_CHECK((x * vy - y * vx) > 0); /* forward whirl */
        const cJSON *po = obj(doc, "poincare");
        T_CHECK_EQ(cJSON_GetArraySize(obj(po, "t")), 15);
        T_CHECK(num(obj(doc, "run"), "impacts") >= 1);
        check_plots("transient", out, unit);
        cJSON_Delete(doc);
    }
    api_free(out);
}

/* Without contact (clearance 1 m) the steady orbit is the unbalance closed form
 * |r|/e = s^2 / sqrt((1 - s^2)^2 + (2 zeta s)^2), lag atan2(2 zeta s, 1 - s^2) (benchmarks §3.1:
 * s = 0.5: 0.333215, 1.5275 deg); the Poincare point at Omega t = 2 pi k is (|X| cos lag,
 * -|X| sin lag) (MODEL §4). Also the reduced model (Guyan on the disk node: exact here). */
T_TEST(rubjob_transient_linear_unbalance)
{
    char unit[2048], req[512];
    double zeta = 0.02, e = 37.5e-6;
    rub_unit(unit, sizeof unit, zeta, e, 1.0, 0.0, 0.0);
    for (int reduced = 0; reduced < 2; reduced++) {
        snprintf(req, sizeof req,
                 "{\"type\": \"transient\", \"speed_rpm\": %.17g, \"revolutions\": 60,"
                 " \"summary_revolutions\": 10, \"output_points\": 50, \"sections\": 5%s}",
                 rpm_of(0.5),
                 reduced ? ", \"model\": \"reduced\", \"reduction\": {\"method\": \"guyan\"}" : "");
        char *out = analyze(unit, req, 1);
        cJSON *doc = out ? cJSON_Parse(out) : NULL;
        T_CHECK(doc != NULL);
        if (doc) {
            const cJSON *s = obj(doc, "summary");
            T_CHECK_REL(num(s, "radius_max") / e, 0.333215, 1e-4);
            T_CHECK_REL(num(s, "radius_min") / e, 0.333215, 1e-4);
            T_CHECK_EQ(num(s, "contact_fraction"), 0.0);
            T_CHECK_EQ(num(s, "max_contact_force"), 0.0);
            T_CHECK(obj(s, "min_slip_speed") == NULL);
            const cJSON *pp = cJSON_GetArrayItem(obj(obj(doc, "poincare"), "points"), 0);
            const cJSON *xs = obj(pp, "x"), *ys = obj(pp, "y");
            int n = cJSON_GetArraySize(xs);
            T_CHECK_EQ(n, 5);
            double x = cJSON_GetArrayItem(xs, n - 1)->valuedouble;
            double y = cJSON_GetArrayItem(ys, n - 1)->valuedouble;
            T_CHECK_ABS(atan2(-y, x) * 180 / R_PI, 1.5275, 2e-3);
            T_CHECK_STR(str(doc, "model"), reduced ? "reduced" : "full");
            cJSON_Delete(doc);
        }
        api_free(out);
    }
}

/* ---- bifurcation ------------------------------------------------------------------------ */

/* No contact (clearance 1 m), small unbalance: every speed is period-1 with the closed-form
 * radius; splitting into segments (each warmed up) gives the same points. */
T_TEST(rubjob_bifurcation_period1)
{
    char unit[2048], req[512];
    double zeta = 0.1, e = 23.7e-6, delta = 1.0;
    rub_unit(unit, sizeof unit, zeta, e, delta, 10 * RK, 0.1);
    snprintf(req, sizeof req,
             "{\"type\": \"bifurcation\", \"speed_rpm\": {\"from\": %.17g, \"to\": %.17g,"
             " \"steps\": 4}, \"transient_revolutions\": 40, \"sections\": 12}",
             rpm_of(0.3), rpm_of(0.6));
    char *one = analyze(unit, req, 1), *two = analyze(unit, req, 2);
    cJSON *a = one ? cJSON_Parse(one) : NULL, *b = two ? cJSON_Parse(two) : NULL;
    T_CHECK(a && b);
    if (a && b) {
        T_CHECK(cJSON_IsNull(obj(a, "first_contact_speed_rpm")));
        T_CHECK_EQ(cJSON_GetArraySize(obj(a, "segments")), 1);
        T_CHECK_EQ(cJSON_GetArraySize(obj(b, "segments")), 2);
        for (int i = 0; i < 4; i++) {
            const cJSON *sa = cJSON_GetArrayItem(obj(a, "speeds"), i);
            const cJSON *sb = cJSON_GetArrayItem(obj(b, "speeds"), i);
            double s = 0.3 + 0.1 * i;
            double ratio = s * s / sqrt(pow(1 - s * s, 2) + pow(2 * zeta * s, 2));
            T_CHECK_STR(str(sa, "classification"), "period-1");
            T_CHECK_EQ(num(sa, "period"), 1);
            T_CHECK_STR(str(sb, "classification"), "period-1");
            T_CHECK_REL(num(sa, "radius_max") / e, ratio, 1e-4);
            T_CHECK_EQ(num(sa, "max_contact_force"), 0.0);
            T_CHECK(cJSON_IsFalse(obj(sa, "backward_whirl")));
            const cJSON *xa = obj(obj(sa, "poincare"), "x"), *xb = obj(obj(sb, "poincare"), "x");
            T_CHECK_EQ(cJSON_GetArraySize(xa), 12);
            /* normalised by the clearance: the radius / delta; chunked the same within the
             * decay of the free transient */
            double x0 = cJSON_GetArrayItem(xa, 11)->valuedouble;
            double y0 = cJSON_GetArrayItem(obj(obj(sa, "poincare"), "y"), 11)->valuedouble;
            T_CHECK_REL(hypot(x0, y0) * delta / e, ratio, 1e-4);
            T_CHECK_ABS(cJSON_GetArrayItem(xb, 11)->valuedouble, x0, 1e-4 * e / delta);
        }
        check_plots("bifurcation", one, unit);
    }
    cJSON_Delete(a);
    cJSON_Delete(b);
    api_free(one);
    api_free(two);
}

/* benchmarks §7 light damping (zeta = 0.02, e = 20 um, s = 1): the synchronous rub root exists
 * but is not reached, the orbit keeps bouncing between ~0.68 and ~1.06 delta, so the motion at
 * the unbalance phase is not period-1: classified LoC or period-n with n > 1, with contact part
 * of the time. */
T_TEST(rubjob_bifurcation_bouncing_not_period1)
{
    char unit[2048], req[512];
    double zeta = 0.02, e = 20e-6, d = 0.2e-3;
    rub_unit(unit, sizeof unit, zeta, e, d, 10 * RK, 0.1);
    snprintf(req, sizeof req,
             "{\"type\": \"bifurcation\", \"speed_rpm\": {\"from\": %.17g, \"to\": %.17g,"
             " \"steps\": 2}, \"transient_revolutions\": 100, \"sections\": 40}",
             rpm_of(0.999), rpm_of(1.0));
    char *out = analyze(unit, req, 1);
    cJSON *doc = out ? cJSON_Parse(out) : NULL;
    T_CHECK(doc != NULL);
    if (doc) {
        for (int i = 0; i < 2; i++) {
            const cJSON *s = cJSON_GetArrayItem(obj(doc, "speeds"), i);
            T_CHECK(num(s, "period") != 1);
            T_CHECK(num(s, "contact_fraction") > 0 && num(s, "contact_fraction") < 1);
            T_CHECK(num(s, "radius_max") / d > 1.0 && num(s, "radius_max") / d < 1.15);
            T_CHECK(num(s, "max_contact_force") > 0);
            printf("note bouncing %d: %s, contact fraction %.3f, r/delta %.3f..%.3f\n", i,
                   str(s, "classification"), num(s, "contact_fraction"), num(s, "radius_min") / d,
                   num(s, "radius_max") / d);
        }
        T_CHECK_REL(num(doc, "first_contact_speed_rpm"), rpm_of(0.999), 1e-12);
        cJSON_Delete(doc);
    }
    api_free(out);
}

/* Issue 16 item 1: a stator eccentricity that pushes the rotor into the discharge ring is found
 * by the bifurcation for the linear pull too (before the fix its constant force K_M u_ie was
 * missing from time simulations, so no speed showed contact). No unbalance, zeta = 0.2, a
 * point pull at the disk with kR = 0.3 k, kT = 0, u_ie = (2 mm, 0): free, the disk would sit
 * at kR u / (k - kR) = 0.857 mm, beyond the 0.5 mm clearance. The rest state in contact
 * solves (k - kR) q - kR u_ie = f_C(q), f_C = -N/r (x - mu y, y + mu x), N = kC (r - delta)
 * (sign(vc) = +1: the runner's R Omega alone), computed here by Newton's method. */
static void pull_contact_res(const double *k, double x, double y, double g[2])
{
    double rr = hypot(x, y), N = k[2] * (rr - k[4]);
    g[0] = k[0] * x - k[1] + N / rr * (x - k[3] * y);
    g[1] = k[0] * y + N / rr * (y + k[3] * x);
}

/* k = {k - kR, kR u_x, kC, mu, delta}; q the rest state in contact. */
static void pull_contact_root(const double k[5], double q[2])
{
    q[0] = 0.6e-3;
    q[1] = 0.0;
    for (int it = 0; it < 60; it++) {
        double r[2], gx[2], gy[2], h = 1e-12;
        pull_contact_res(k, q[0], q[1], r);
        pull_contact_res(k, q[0] + h, q[1], gx);
        pull_contact_res(k, q[0], q[1] + h, gy);
        double a = (gx[0] - r[0]) / h, c = (gx[1] - r[1]) / h;
        double b = (gy[0] - r[0]) / h, dd = (gy[1] - r[1]) / h, det = a * dd - b * c;
        q[0] -= (dd * r[0] - b * r[1]) / det;
        q[1] -= (-c * r[0] + a * r[1]) / det;
    }
}

T_TEST(rubjob_bifurcation_stator_eccentricity_contact)
{
    char unit[4096], req[512];
    double zeta = 0.2, d = 0.5e-3, kc = 10 * RK, mu = 0.1, kr = 0.3 * RK, ux = 2e-3;
    rub_unit(unit, sizeof unit, zeta, 0.0, d, kc, mu);
    size_t n = strlen(unit);
    snprintf(unit + n - 1, sizeof unit - n + 1,
             ", \"generator\": {\"hub_z\": 0, \"rim_height\": 0, \"rim_offset\": 0,"
             " \"air_gap\": 0.02, \"magnetic_pull\": {\"model\": \"linear\", \"k_radial\": %.17g,"
             " \"k_tangential\": 0}, \"stator_eccentricity\": {\"x\": %.17g, \"y\": 0}}}",
             kr, ux);
    snprintf(req, sizeof req,
             "{\"type\": \"bifurcation\", \"speed_rpm\": {\"from\": %.17g, \"to\": %.17g,"
             " \"steps\": 2}, \"transient_revolutions\": 60, \"sections\": 10}",
             rpm_of(0.3), rpm_of(0.5));
    double q[2], k[5] = {RK - kr, kr * ux, kc, mu, d};
    pull_contact_root(k, q);
    double root = hypot(q[0], q[1]);
    T_CHECK(root > d && root < kr * ux / (RK - kr));
    char *out = analyze(unit, req, 1);
    cJSON *doc = out ? cJSON_Parse(out) : NULL;
    T_CHECK(doc != NULL);
    if (doc) {
        T_CHECK_REL(num(doc, "first_contact_speed_rpm"), rpm_of(0.3), 1e-12);
        for (int i = 0; i < 2; i++) {
            const cJSON *s = cJSON_GetArrayItem(obj(doc, "speeds"), i);
            T_CHECK_REL(num(s, "contact_fraction"), 1.0, 1e-12);
            T_CHECK_REL(num(s, "radius_max"), root, 1e-6);
            T_CHECK_REL(num(s, "radius_min"), root, 1e-6);
            /* |f_C| = N sqrt(1 + mu^2); r - delta is 4.7 % of r, so 1e-6 in r is 2e-5 in N */
            T_CHECK_REL(num(s, "max_contact_force"), kc * (root - d) * sqrt(1 + mu * mu), 1e-4);
        }
        printf("note stator-eccentricity contact: r/delta %.6f (root %.6f)\n",
               num(cJSON_GetArrayItem(obj(doc, "speeds"), 0), "radius_max") / d, root / d);
        cJSON_Delete(doc);
    }
    api_free(out);
}

/* ---- reduction -------------------------------------------------------------------------- */

/* A steel shaft (rho = 7850) of 1.6 m, 8 elements, d = 0.08 m, bearings at the ends, a disk
 * at 0.6 m; no damping. */
static const char shaft_unit[] =
    "{\"name\": \"shaft with disk\","
    " \"materials\": {\"steel\": {\"E\": 2.11e11, \"nu\": 0.3, \"rho\": 7850}},"
    " \"shaft\": {\"sections\": [{\"length\": 1.6, \"outer_diameter\": 0.08,"
    "   \"material\": \"steel\", \"elements\": 8}]},"
    " \"rigid_bodies\": [{\"name\": \"disk\", \"z\": 0.6, \"mass\": 41.3, \"Jp\": 0.83,"
    "   \"Jt\": 0.44}],"
    " \"bearings\": [{\"name\": \"top\", \"z\": 0, \"k\": [[2.3e7, 0], [0, 2.3e7]]},"
    "   {\"name\": \"bottom\", \"z\": 1.6, \"k\": [[2.9e7, 0], [0, 2.9e7]]}]}";

/* Natural frequencies (Hz) of the full model at omega, computed here independently. */
static size_t full_freqs(const char *unit_json, double omega, double *f, size_t max)
{
    api_unit *u = NULL;
    core_model *m = NULL;
    core_eig_ws *ws = NULL;
    core_modes *md = NULL;
    size_t n = 0;
    if (api_unit_parse(unit_json, strlen(unit_json), &u, NULL) != CORE_OK)
        return 0;
    if (core_model_create(api_unit_core(u), &m, NULL) == CORE_OK) {
        ws = core_eig_ws_create(m, NULL);
        md = core_modes_create(core_model_n_dof(m), core_model_n_nodes(m), max, NULL);
        if (ws && md && core_eig_modes(m, omega, ws, md, NULL) == CORE_OK)
            for (n = 0; n < md->n_modes; n++)
                f[n] = md->modes[n].wn / (2 * R_PI);
    }
    core_modes_destroy(md);
    core_eig_ws_destroy(ws);
    core_model_destroy(m);
    api_unit_destroy(u);
    return n;
}

static cJSON *reduction(const char *unit, const char *method_etc, size_t chunks)
{
    char req[512];
    snprintf(req, sizeof req,
             "{\"type\": \"reduction\", \"speed_rpm\": {\"from\": 0, \"to\": 600, \"steps\": 4},"
             " \"modes\": 4%s}",
             method_etc);
    char *out = analyze(unit, req, chunks);
    cJSON *doc = out ? cJSON_Parse(out) : NULL;
    if (doc && chunks == 1)
        check_plots("reduction", out, unit);
    api_free(out);
    return doc;
}

/* Error of mode j at speed i. */
static double red_err(const cJSON *doc, int i, int j, const char *what)
{
    const cJSON *m = cJSON_GetArrayItem(obj(cJSON_GetArrayItem(obj(doc, "speeds"), i), "modes"), j);
    return num(obj(m, "error"), what);
}

/* Iterated IRS converges to the full model's lowest modes (SEREP; benchmarks §6) with enough
 * masters; Guyan with the same masters is an upper bound and worse; the result's full values
 * are the independent core_eig_modes ones; the split does not change the result. */
T_TEST(rubjob_reduction_converges)
{
    const char *masters = ", \"masters\": {\"nodes\": [2, 3, 5, 7]}";
    char opt[256];
    snprintf(opt, sizeof opt, ", \"method\": \"iterated_irs\", \"iterations\": 40%s", masters);
    cJSON *irs = reduction(shaft_unit, opt, 1);
    cJSON *irs2 = reduction(shaft_unit, opt, 2);
    snprintf(opt, sizeof opt, ", \"method\": \"guyan\"%s", masters);
    cJSON *gy = reduction(shaft_unit, opt, 1);
    T_CHECK(irs && irs2 && gy);
    if (irs && irs2 && gy) {
        T_CHECK_STR(str(irs, "method"), "iterated_irs");
        T_CHECK_EQ(num(irs, "n_dof_reduced"), 16);
        double f[8];
        size_t nf = full_freqs(shaft_unit, 0.0, f, 4);
        T_CHECK_EQ(nf, 4);
        const cJSON *s0 = cJSON_GetArrayItem(obj(irs, "speeds"), 0);
        for (int j = 0; j < 4 && (size_t)j < nf; j++) {
            const cJSON *m = cJSON_GetArrayItem(obj(s0, "modes"), j);
            T_CHECK_REL(num(obj(m, "full"), "natural_freq_hz"), f[j], 1e-12);
            /* the lowest two bending pairs: converged to < 1e-7 */
            T_CHECK(fabs(red_err(irs, 0, j, "natural_freq")) < 1e-7);
            T_CHECK(red_err(gy, 0, j, "natural_freq") > 0); /* Rayleigh-Ritz upper bound */
            T_CHECK(red_err(gy, 0, j, "natural_freq") > fabs(red_err(irs, 0, j, "natural_freq")));
        }
        /* at speed (gyroscopics reduced with the fixed T) still close for the first pair */
        T_CHECK(fabs(red_err(irs, 3, 0, "natural_freq")) < 1e-4);
        T_CHECK(fabs(red_err(irs, 3, 1, "natural_freq")) < 1e-4);
        char *pa = cJSON_PrintUnformatted(irs), *pb = cJSON_PrintUnformatted(irs2);
        T_CHECK(pa && pb && strcmp(pa, pb) == 0);
        cJSON_free(pa);
        cJSON_free(pb);
        printf("note reduction: Guyan error mode 1 %.3g, iterated IRS %.3g\n",
               red_err(gy, 0, 0, "natural_freq"), red_err(irs, 0, 0, "natural_freq"));
    }
    cJSON_Delete(irs);
    cJSON_Delete(irs2);
    cJSON_Delete(gy);
}

/* Guyan on exactly the massless DOFs is exact: the massless-shaft rub Jeffcott reduced to the
 * disk node (the default masters: rigid bodies + turbine node). */
T_TEST(rubjob_reduction_guyan_massless_exact)
{
    char unit[2048];
    rub_unit(unit, sizeof unit, 0.05, 0.0, 1.0, 0.0, 0.0);
    cJSON *doc = reduction(unit, ", \"method\": \"guyan\"", 1);
    T_CHECK(doc != NULL);
    if (doc) {
        T_CHECK_EQ(num(doc, "n_dof_reduced"), 4);
        /* the translation: wn = sqrt(k / m) (benchmarks §3.1), zeta = 0.05; the disk's free
         * tilt (Jt, no stiffness) gives zero-frequency modes, not compared */
        const cJSON *m;
        int found = 0;
        cJSON_ArrayForEach(m, obj(cJSON_GetArrayItem(obj(doc, "speeds"), 0), "modes"))
        {
            if (fabs(num(obj(m, "full"), "natural_freq_hz") / (wn() / (2 * R_PI)) - 1) > 1e-3)
                continue;
            found++;
            T_CHECK_REL(num(obj(m, "full"), "natural_freq_hz"), wn() / (2 * R_PI), 1e-9);
            T_CHECK_REL(num(obj(m, "reduced"), "natural_freq_hz"), wn() / (2 * R_PI), 1e-9);
            T_CHECK_REL(num(obj(m, "reduced"), "damping_ratio"), 0.05, 1e-9);
            T_CHECK(fabs(num(obj(m, "error"), "natural_freq")) < 1e-9);
            T_CHECK(fabs(num(obj(m, "error"), "damping_ratio")) < 1e-9);
        }
        T_CHECK_EQ(found, 2); /* the forward / backward pair */
        cJSON_Delete(doc);
    }
}

/* ---- validation and cancel -------------------------------------------------------------- */

T_TEST(rubjob_validation_pointers)
{
    char unit[2048];
    rub_unit(unit, sizeof unit, 0.1, 60e-6, 0.2e-3, 10 * RK, 0.1);
    t_job_refused(unit, "{\"type\": \"transient\", \"speed_rpm\": {\"from\": 1, \"to\": 2}}",
                  "/speed_rpm", "must be a number");
    t_job_refused(unit, "{\"type\": \"transient\", \"speed_rpm\": 0}", "/speed_rpm", "positive");
    {
        /* contact on a massless node (the stub's free end) cannot be integrated (MODEL §2) */
        char u2[2048];
        rub_unit(u2, sizeof u2, 0.1, 60e-6, 0.2e-3, 10 * RK, 0.1);
        char u3[2100];
        const char *key = "\"turbine\": {\"z\": 0,";
        char *tz = strstr(u2, key);
        T_CHECK(tz != NULL);
        if (tz)
            snprintf(u3, sizeof u3, "%.*s\"turbine\": {\"z\": 0.1,%s", (int)(tz - u2), u2,
                     tz + strlen(key));
        t_job_refused(u3, "{\"type\": \"transient\", \"speed_rpm\": 100}", "/model", "");
    }
    t_job_refused(unit, "{\"type\": \"transient\", \"speed_rpm\": 100, \"revolutions\": 0.5}",
                  "/revolutions", "must be within");
    t_job_refused(unit, "{\"type\": \"transient\", \"speed_rpm\": 100, \"initial\": \"moving\"}",
                  "/initial", "must be \"rest\"");
    t_job_refused(unit,
                  "{\"type\": \"transient\", \"speed_rpm\": 100, \"initial\": {\"q\": [1, 2]}}",
                  "/initial/q", "one entry per DOF");
    t_job_refused(unit,
                  "{\"type\": \"transient\", \"speed_rpm\": 100, \"initial\": {\"q\": [1, \"a\"]}}",
                  "/initial/q/1", "must be a number");
    t_job_refused(unit, "{\"type\": \"transient\", \"speed_rpm\": 100, \"points\": [\"rotor\"]}",
                  "/points/0", "unknown component");
    t_job_refused(unit, "{\"type\": \"transient\", \"speed_rpm\": 100, \"points\": [17]}",
                  "/points/0", "does not exist");
    t_job_refused(unit, "{\"type\": \"transient\", \"speed_rpm\": 100, \"output_points\": 1}",
                  "/output_points", "");
    t_job_refused(unit, "{\"type\": \"transient\", \"speed_rpm\": 100, \"model\": \"half\"}",
                  "/model", "must be \"full\" or \"reduced\"");
    t_job_refused(unit,
                  "{\"type\": \"transient\", \"speed_rpm\": 100, \"reduction\": {\"method\": "
                  "\"guyan\"}}",
                  "/reduction", "applies to \"model\": \"reduced\" only");
    t_job_refused(unit,
                  "{\"type\": \"transient\", \"speed_rpm\": 100, \"revolutions\": 10,"
                  " \"summary_revolutions\": 11}",
                  "/summary_revolutions", "must not exceed");
    t_job_refused(unit, "{\"type\": \"transient\", \"speed_rpm\": 100, \"rtol\": 0.5}", "/rtol",
                  "must be within");
    t_job_refused(unit, "{\"type\": \"transient\", \"speed_rpm\": 100, \"events\": 1}", "/events",
                  "must be true or false");
    t_job_refused(unit, "{\"type\": \"transient\", \"speed_rpm\": 100, \"modes\": 3}", "/modes",
                  "unknown member");
    t_job_refused(
        unit,
        "{\"type\": \"bifurcation\", \"speed_rpm\": {\"from\": 1, \"to\": 2, \"steps\": 3},"
        " \"period_tolerance\": 2}",
        "/period_tolerance", "must be below 1");
    t_job_refused(
        unit,
        "{\"type\": \"bifurcation\", \"speed_rpm\": {\"from\": 1, \"to\": 2, \"steps\": 3},"
        " \"initial\": {\"q\": []}}",
        "/initial", "must be \"rest\" or \"static\"");
    t_job_refused(
        shaft_unit,
        "{\"type\": \"bifurcation\", \"speed_rpm\": {\"from\": 1, \"to\": 2, \"steps\": 3}}",
        "/type", "needs a turbine");
    const char *rr = "{\"type\": \"reduction\", \"speed_rpm\": {\"from\": 0, \"to\": 10, "
                     "\"steps\": 2}, ";
    char req[512];
    snprintf(req, sizeof req, "%s\"method\": \"serep\"}", rr);
    t_job_refused(shaft_unit, req, "/method", "must be \"guyan\"");
    snprintf(req, sizeof req, "%s\"method\": \"guyan\", \"iterations\": 3}", rr);
    t_job_refused(shaft_unit, req, "/iterations", "applies to");
    snprintf(req, sizeof req, "%s\"method\": \"irs\", \"iterations\": 3}", rr);
    t_job_refused(shaft_unit, req, "/iterations", "must be 1");
    snprintf(req, sizeof req, "%s\"masters\": {\"nodes\": [2, 99]}}", rr);
    t_job_refused(shaft_unit, req, "/masters/nodes/1", "does not exist");
    snprintf(req, sizeof req, "%s\"masters\": {\"dofs\": [0, 1, 2]}}", rr);
    t_job_refused(shaft_unit, req, "/masters/dofs", "multiple of 4");
    snprintf(req, sizeof req, "%s\"masters\": {\"dofs\": [0, 1, 2, 3], \"nodes\": [1]}}", rr);
    t_job_refused(shaft_unit, req, "/masters", "exactly one");
    snprintf(req, sizeof req, "%s\"masters\": {\"nodes\": [0, 1, 2, 3, 4, 5, 6, 7, 8]}}", rr);
    t_job_refused(shaft_unit, req, "/masters", "nothing to reduce");
    snprintf(req, sizeof req, "%s\"masters\": {\"nodes\": []}}", rr);
    t_job_refused(shaft_unit, req, "/masters/nodes", "at least one");
    /* the default masters need a rigid body or a turbine */
    const char *bare = "{\"materials\": {\"s\": {\"E\": 2e11, \"nu\": 0.3, \"rho\": 7800}},"
                       " \"shaft\": {\"sections\": [{\"length\": 1, \"outer_diameter\": 0.1,"
                       "   \"material\": \"s\", \"elements\": 4}]},"
                       " \"bearings\": [{\"z\": 0, \"k\": [[1e7, 0], [0, 1e7]]},"
                       "   {\"z\": 1, \"k\": [[1e7, 0], [0, 1e7]]}]}";
    snprintf(req, sizeof req, "%s\"modes\": 2}", rr);
    t_job_refused(bare, req, "", "default masters");
}

/* A progress callback that returns nonzero stops the run with CORE_E_CANCELLED. */
T_TEST(rubjob_cancel)
{
    char unit[2048], req[512];
    rub_unit(unit, sizeof unit, 0.1, 60e-6, 0.2e-3, 10 * RK, 0.1);
    const char *reqs[3];
    char r2[512], r3[512];
    snprintf(req, sizeof req, "{\"type\": \"transient\", \"speed_rpm\": %.17g}", rpm_of(1.0));
    snprintf(r2, sizeof r2,
             "{\"type\": \"bifurcation\", \"speed_rpm\": {\"from\": %.17g, \"to\": %.17g, "
             "\"steps\": 3}, \"transient_revolutions\": 20, \"sections\": 10}",
             rpm_of(0.5), rpm_of(1.0));
    snprintf(r3, sizeof r3,
             "{\"type\": \"reduction\", \"speed_rpm\": {\"from\": 0, \"to\": 100, \"steps\": 5}}");
    reqs[0] = req;
    reqs[1] = r2;
    reqs[2] = r3;
    for (int t = 0; t < 3; t++) {
        api_job *job = NULL;
        api_report rep;
        const char *u = t == 2 ? shaft_unit : unit;
        T_CHECK_EQ(api_job_create(u, strlen(u), reqs[t], strlen(reqs[t]), &job, &rep, NULL),
                   CORE_OK);
        if (!job)
            continue;
        prog p = {0, 3, 0.0, 1};
        core_err err;
        core_err_clear(&err);
        T_CHECK_EQ(api_job_run_chunk(job, 0, 1, prog_cb, &p, &err), CORE_E_CANCELLED);
        T_CHECK_EQ(p.calls, 3);
        char *out = NULL;
        T_CHECK(api_job_finish(job, &out, &err) != CORE_OK);
        T_CHECK(out == NULL);
        api_job_destroy(job);
    }
    /* chunking: a bifurcation of 25 speeds offers 2 segments of >= 10 speeds; one without
     * parallel segments, 1 */
    snprintf(r2, sizeof r2,
             "{\"type\": \"bifurcation\", \"speed_rpm\": {\"from\": 1, \"to\": 2, \"steps\": 25}}");
    api_job *job = NULL;
    T_CHECK_EQ(api_job_create(unit, strlen(unit), r2, strlen(r2), &job, NULL, NULL), CORE_OK);
    T_CHECK_EQ(api_job_max_chunks(job, 8), 2);
    api_job_destroy(job);
    job = NULL;
    snprintf(r2, sizeof r2,
             "{\"type\": \"bifurcation\", \"speed_rpm\": {\"from\": 1, \"to\": 2, \"steps\": 25},"
             " \"parallel_segments\": false}");
    T_CHECK_EQ(api_job_create(unit, strlen(unit), r2, strlen(r2), &job, NULL, NULL), CORE_OK);
    T_CHECK_EQ(api_job_max_chunks(job, 8), 1);
    T_CHECK_STR(api_job_type(job), "bifurcation");
    api_job_destroy(job);
    job = NULL;
    T_CHECK_EQ(api_job_create(unit, strlen(unit), req, strlen(req), &job, NULL, NULL), CORE_OK);
    T_CHECK_EQ(api_job_max_chunks(job, 8), 1);
    api_job_destroy(job);
}

/* Period classification on synthetic Poincare points: period 3 within the tolerance, LoC for
 * a quasi-periodic sequence (irrational rotation), period 1 for a fixed point. */
T_TEST(rubjob_period_classification)
{
    double pts[2 * 60];
    for (int k = 0; k < 60; k++) {
        pts[2 * k] = 0.37 * cos(2 * R_PI * k / 3.0) + 1e-5 * (k % 2);
        pts[2 * k + 1] = 0.21 * sin(2 * R_PI * k / 3.0);
    }
    T_CHECK_EQ(api_rub_period(pts, 60, 2, 12, 1e-3), 3);
    T_CHECK_EQ(api_rub_period(pts, 60, 2, 2, 1e-3), 0); /* n > max: LoC */
    T_CHECK_EQ(api_rub_period(pts, 5, 2, 12, 1e-3), 0); /* too few points for 3 */
    for (int k = 0; k < 60; k++) {
        pts[2 * k] = cos(2 * R_PI * k * (sqrt(5.0) - 1) / 2);
        pts[2 * k + 1] = sin(2 * R_PI * k * (sqrt(5.0) - 1) / 2);
    }
    T_CHECK_EQ(api_rub_period(pts, 60, 2, 12, 1e-3), 0);
    for (int k = 0; k < 60; k++)
        pts[2 * k] = pts[2 * k + 1] = 0.123;
    T_CHECK_EQ(api_rub_period(pts, 60, 2, 12, 1e-3), 1);
    T_CHECK_EQ(api_rub_period(pts, 1, 2, 12, 1e-3), 0);
}

/* Out of memory anywhere in create / run / finish is CORE_E_NOMEM, never a crash or a leak
 * (ASan), for each of the three types. */
T_TEST(rubjob_out_of_memory)
{
    char unit[2048], r1[512], r2[512];
    rub_unit(unit, sizeof unit, 0.1, 60e-6, 0.2e-3, 10 * RK, 0.1);
    snprintf(r1, sizeof r1,
             "{\"type\": \"transient\", \"speed_rpm\": %.17g, \"revolutions\": 3,"
             " \"summary_revolutions\": 2, \"output_points\": 20, \"sections\": 2,"
             " \"model\": \"reduced\"}",
             rpm_of(1.0));
    snprintf(r2, sizeof r2,
             "{\"type\": \"bifurcation\", \"speed_rpm\": {\"from\": %.17g, \"to\": %.17g,"
             " \"steps\": 2}, \"transient_revolutions\": 2, \"sections\": 3, \"initial\": "
             "\"static\"}",
             rpm_of(0.5), rpm_of(1.0));
    const char *r3 = "{\"type\": \"reduction\", \"speed_rpm\": {\"from\": 0, \"to\": 100,"
                     " \"steps\": 2}, \"modes\": 2, \"masters\": {\"dofs\": [0, 1, 2, 3]}}";
    const char *reqs[3] = {r1, r2, r3};
    for (int r = 0; r < 3; r++)
        T_CHECK(t_job_oom(r == 2 ? shaft_unit : unit, reqs[r], NULL, NULL, 2, 5000) > 0);
}

typedef struct thr_arg {
    api_job *job;
    size_t k, n;
    core_code rc;
    core_err err;
} thr_arg;

static void *thr_run(void *p)
{
    thr_arg *a = p;
    core_err_clear(&a->err);
    a->rc = api_job_run_chunk(a->job, a->k, a->n, NULL, NULL, &a->err);
    return NULL;
}

/* Chunks run concurrently (the worker pool's way; run under tsan too) give the serial result:
 * reduction identical, bifurcation segments as when run one after the other. */
T_TEST(rubjob_chunks_concurrent)
{
    char unit[2048], rb[512];
    rub_unit(unit, sizeof unit, 0.1, 23.7e-6, 1.0, 10 * RK, 0.1);
    snprintf(rb, sizeof rb,
             "{\"type\": \"bifurcation\", \"speed_rpm\": {\"from\": %.17g, \"to\": %.17g,"
             " \"steps\": 4}, \"transient_revolutions\": 20, \"sections\": 6}",
             rpm_of(0.3), rpm_of(0.6));
    const char *rr = "{\"type\": \"reduction\", \"speed_rpm\": {\"from\": 0, \"to\": 600,"
                     " \"steps\": 6}, \"modes\": 4, \"masters\": {\"nodes\": [2, 3, 5]}}";
    const char *units[2] = {unit, shaft_unit}, *reqs[2] = {rb, rr};
    for (int t = 0; t < 2; t++) {
        char *serial = analyze(units[t], reqs[t], 3);
        api_job *job = NULL;
        T_CHECK_EQ(
            api_job_create(units[t], strlen(units[t]), reqs[t], strlen(reqs[t]), &job, NULL, NULL),
            CORE_OK);
        if (!job || !serial) {
            api_free(serial);
            api_job_destroy(job);
            continue;
        }
        thr_arg a[3];
        pthread_t th[3];
        for (size_t k = 0; k < 3; k++) {
            a[k] = (thr_arg){job, k, 3, CORE_OK, {0}};
            pthread_create(&th[k], NULL, thr_run, &a[k]);
        }
        for (size_t k = 0; k < 3; k++) {
            pthread_join(th[k], NULL);
            T_CHECK_EQ(a[k].rc, CORE_OK);
        }
        char *out = NULL;
        T_CHECK_EQ(api_job_finish(job, &out, NULL), CORE_OK);
        T_CHECK(out && strcmp(out, serial) == 0);
        api_free(out);
        api_free(serial);
        api_job_destroy(job);
    }
}

/* A result document without the members a plot or table needs is refused (CORE_E_INVALID,
 * where "result"), for every plot of the three types; an unknown plot name too. */
T_TEST(rubjob_plots_bad_result)
{
    static const char *const types[] = {"transient", "bifurcation", "reduction"};
    const char *empty = "{}";
    for (int t = 0; t < 3; t++) {
        const char *const *names = api_plot_names(types[t]);
        for (size_t k = 0; names && names[k]; k++) {
            char *svg = NULL;
            core_err err;
            core_err_clear(&err);
            T_CHECK_EQ(api_plot_svg(types[t], empty, 2, NULL, 0, names[k], 0, &svg, &err),
                       CORE_E_INVALID);
            T_CHECK_STR(err.where, "result");
            T_CHECK(svg == NULL);
        }
        char *svg = NULL, *csv = NULL;
        core_err err;
        core_err_clear(&err);
        T_CHECK_EQ(api_plot_svg(types[t], empty, 2, NULL, 0, "campbell", 0, &svg, &err),
                   CORE_E_INVALID);
        T_CHECK_STR(err.where, "plot");
        core_err_clear(&err);
        T_CHECK_EQ(api_result_csv(types[t], empty, 2, &csv, &err), CORE_E_INVALID);
        T_CHECK(csv == NULL);
    }
    T_CHECK_STR(api_plot_names("transient")[3], "phase");
    T_CHECK_STR(api_plot_names("bifurcation")[1], "contact-force");
    T_CHECK_STR(api_plot_names("reduction")[0], "frequencies");
}
