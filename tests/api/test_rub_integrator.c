/* tests/api/test_rub_integrator.c — the "integrator" member of transient and bifurcation
 * requests (api/analysis/time/rub_request.c -> core_transient_params.integrator): both methods
 * reach the closed-form steady unbalance response, bad values are refused with a pointer.
 *
 * Unit: tests/api/test_rub_job.c's Jeffcott rotor (rigid disk m = 5 kg on a bearing k to
 * ground, docs/benchmarks.md §3.1 k = 368264.47 N/m, massless stub condensed out), clearance 1 m so
 * there is no contact. Steady radius at s = omega / wn, damping ratio zeta, eccentricity e:
 * r / e = s^2 / sqrt((1 - s^2)^2 + (2 zeta s)^2) (the linear Jeffcott closed form). */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include <cjson/cJSON.h>

#include "api/job.h"
#include "api/report.h"
#include "api/unit.h"
#include "core/fe.h"
#include "core/transient.h"
#include "tests/api/job_run.h"
#include "tests/t.h"

#define RI_PI 3.14159265358979323846
static const double RI_K = 368264.47, RI_M = 5.0;

static void ri_unit(char *buf, size_t n, double zeta, double e)
{
    double c = 2 * zeta * sqrt(RI_K * RI_M);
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
             " \"turbine\": {\"z\": 0, \"radius\": 0.05, \"clearance\": 1.0,"
             "   \"contact_stiffness\": %.17g, \"friction\": 0.1}}",
             e, RI_K, RI_K, c, c, 10 * RI_K);
}

static double ri_num(const cJSON *o, const char *k)
{
    const cJSON *v = cJSON_GetObjectItemCaseSensitive(o, k);
    return cJSON_IsNumber(v) ? v->valuedouble : NAN;
}

/* Transient at s = 0.5 with each integrator: the summary radius equals the closed form to
 * 1e-4 (the summary samples the dense output) with both, and the two agree closely. */
T_TEST(rubint_transient_both_methods)
{
    char unit[2048], req[512];
    double zeta = 0.0237, e = 41.3e-6, s = 0.5;
    double want = s * s / sqrt(pow(1 - s * s, 2) + pow(2 * zeta * s, 2));
    ri_unit(unit, sizeof unit, zeta, e);
    const char *names[2] = {"dop853", "dopri5"};
    double rmax[2] = {0, 0};
    for (int k = 0; k < 2; k++) {
        snprintf(req, sizeof req,
                 "{\"type\": \"transient\", \"speed_rpm\": %.17g, \"revolutions\": 60,"
                 " \"summary_revolutions\": 10, \"output_points\": 50, \"sections\": 5,"
                 " \"integrator\": \"%s\"}",
                 s * sqrt(RI_K / RI_M) * 60 / (2 * RI_PI), names[k]);
        char *out = t_job_run(unit, req, 1, 0, NULL);
        cJSON *doc = out ? cJSON_Parse(out) : NULL;
        T_CHECK(doc != NULL);
        if (doc) {
            const cJSON *sm = cJSON_GetObjectItemCaseSensitive(doc, "summary");
            rmax[k] = ri_num(sm, "radius_max") / e;
            T_CHECK_REL(rmax[k], want, 1e-4);
            T_CHECK_REL(ri_num(sm, "radius_min") / e, want, 1e-4);
            cJSON_Delete(doc);
        }
        api_free(out);
    }
    T_CHECK_REL(rmax[0], rmax[1], 2e-5);
}

/* A bifurcation request takes the member too (both values). */
T_TEST(rubint_bifurcation_accepts)
{
    char unit[2048], req[512];
    ri_unit(unit, sizeof unit, 0.1, 23.7e-6);
    for (int k = 0; k < 2; k++) {
        snprintf(req, sizeof req,
                 "{\"type\": \"bifurcation\", \"speed_rpm\": {\"from\": 500, \"to\": 700,"
                 " \"steps\": 2}, \"transient_revolutions\": 20, \"sections\": 4,"
                 " \"integrator\": \"%s\"}",
                 k ? "dopri5" : "dop853");
        char *out = t_job_run(unit, req, 1, 0, NULL);
        T_CHECK(out != NULL);
        api_free(out);
    }
}

T_TEST(rubint_validation)
{
    char unit[2048];
    ri_unit(unit, sizeof unit, 0.1, 23.7e-6);
    t_job_refused(unit, "{\"type\": \"transient\", \"speed_rpm\": 100, \"integrator\": \"rk4\"}",
                  "/integrator", "must be \"dop853\" or \"dopri5\"");
    t_job_refused(unit, "{\"type\": \"transient\", \"speed_rpm\": 100, \"integrator\": 853}",
                  "/integrator", "");
    t_job_refused(unit,
                  "{\"type\": \"bifurcation\", \"speed_rpm\": {\"from\": 500, \"to\": 700,"
                  " \"steps\": 2}, \"integrator\": \"DOP853\"}",
                  "/integrator", "must be");
}

/* core_transient_create refuses an unknown integrator (CORE_E_INVALID, where "integrator");
 * both known ones are accepted on the same model. */
T_TEST(rubint_core_unknown_integrator)
{
    char unit[2048];
    ri_unit(unit, sizeof unit, 0.1, 23.7e-6);
    api_unit *au = NULL;
    api_report rep;
    core_model *m = NULL;
    core_err err;
    core_err_clear(&err);
    T_CHECK_EQ(api_unit_parse(unit, strlen(unit), &au, &rep), CORE_OK);
    if (!au)
        return;
    T_CHECK_EQ(core_model_create(api_unit_core(au), &m, &err), CORE_OK);
    if (m) {
        core_transient_params p;
        core_transient_params_default(&p);
        T_CHECK_EQ(p.integrator, CORE_ODE_DOP853);
        p.omega = 61.3;
        core_transient *tr = NULL;
        for (int k = 0; k < 2; k++) {
            p.integrator = k ? CORE_ODE_DOPRI5 : CORE_ODE_DOP853;
            T_CHECK_EQ(core_transient_create(m, NULL, &p, &tr, &err), CORE_OK);
            core_transient_destroy(tr);
            tr = NULL;
        }
        p.integrator = (core_ode_method)5;
        core_err_clear(&err);
        T_CHECK_EQ(core_transient_create(m, NULL, &p, &tr, &err), CORE_E_INVALID);
        T_CHECK(tr == NULL);
        T_CHECK_STR(err.where, "integrator");
    }
    core_model_destroy(m);
    api_unit_destroy(au);
}
