/* tests/core/test_ucs_band.c — the banded path of the undamped critical speed map (core/ucs.h
 * core_ucs_create_solver, core/ucs_band.c) against the dense one (zggev on the condensed pencil,
 * every root) on example units with their shaft meshes refined: every critical within 1e-9
 * relative and the same gaps (NaN where a unit has fewer forward criticals). The examples cover
 * rigid bodies with Jp > Jt (an indefinite M - iG: negative roots the map must skip), massless
 * shafts (singular M: the banded path keeps those DOFs, the dense one condenses them), bearing
 * supports and a linear magnetic pull (radial only: a tangential one is refused, below). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <cjson/cJSON.h>

#include "api/job.h"
#include "api/report.h"
#include "api/unit.h"
#include "core/ucs.h"
#include "tests/api/job_run.h"
#include "tests/api/svg_check.h"
#include "tests/t.h"

/* The example unit with every shaft section's "elements" times mult (JSON text, malloc'd). */
static char *ub_refined(const char *path, int mult)
{
    size_t len = 0;
    char *text = t_read_file(path, &len);
    cJSON *doc = text ? cJSON_Parse(text) : NULL;
    free(text);
    T_CHECK(doc != NULL);
    const cJSON *sec;
    cJSON_ArrayForEach(sec, cJSON_GetObjectItem(cJSON_GetObjectItem(doc, "shaft"), "sections"))
    {
        cJSON *el = cJSON_GetObjectItem(sec, "elements");
        if (cJSON_IsNumber(el))
            cJSON_SetNumberValue(el, el->valuedouble * mult);
    }
    char *out = doc ? cJSON_PrintUnformatted(doc) : NULL;
    cJSON_Delete(doc);
    return out;
}

/* The parsed unit of ub_refined (api_unit_destroy), or NULL after a test failure. */
static api_unit *ub_unit(const char *path, int mult)
{
    char *text = ub_refined(path, mult);
    api_unit *unit = NULL;
    api_report rep;
    T_CHECK(text && api_unit_parse(text, strlen(text), &unit, &rep) == CORE_OK);
    free(text);
    return unit;
}

/* Largest relative difference of the two maps' criticals; -1 when a NaN stands opposite a
 * number. *n_num gets the numbers compared. */
static double ub_compare(const core_ucs *a, const core_ucs *b, size_t *n_num)
{
    double m = 0;
    *n_num = 0;
    for (size_t i = 0; i < core_ucs_n_stiffness(a); i++)
        for (size_t j = 0; j < core_ucs_n_modes(a); j++) {
            double x = core_ucs_critical(a, i, j), y = core_ucs_critical(b, i, j);
            if (isnan(x) != isnan(y))
                return -1;
            if (isnan(x))
                continue;
            m = fmax(m, fabs(y - x) / x);
            ++*n_num;
        }
    return m;
}

/* Dense against banded (or auto) on path refined mult times, nk stiffnesses from 10^e0 N/m in
 * steps of 10^0.5, 6 modes: at least min_n criticals; *ran gets the path AUTO took. */
static void ub_check_as(const char *path,
                        int mult,
                        double e0,
                        int nk,
                        size_t min_n,
                        core_eig_solver solver,
                        core_eig_solver *ran)
{
    api_unit *unit = ub_unit(path, mult);
    if (!unit)
        return;
    double k[16];
    for (int i = 0; i < nk && i < 16; i++)
        k[i] = pow(10.0, e0 + 0.5 * i);
    core_ucs *d = NULL, *b = NULL;
    core_err e;
    core_err_clear(&e);
    T_CHECK_EQ(
        core_ucs_create_solver(api_unit_core(unit), k, (size_t)nk, 6, CORE_EIG_DENSE, &d, &e),
        CORE_OK);
    T_CHECK_EQ(core_ucs_create_solver(api_unit_core(unit), k, (size_t)nk, 6, solver, &b, &e),
               CORE_OK);
    if (d && b) {
        *ran = core_ucs_solver(b);
        T_CHECK_EQ(core_ucs_run_range(d, 0, (size_t)nk, NULL, NULL, &e), CORE_OK);
        /* two ranges: the result must not depend on the split */
        T_CHECK_EQ(core_ucs_run_range(b, 0, (size_t)nk / 2, NULL, NULL, &e), CORE_OK);
        T_CHECK_EQ(core_ucs_run_range(b, (size_t)nk / 2, (size_t)nk, NULL, NULL, &e), CORE_OK);
        size_t n = 0;
        double rel = ub_compare(d, b, &n);
        printf("  %s x%d: %zu criticals, max rel. difference %.2e\n", path, mult, n, rel);
        T_CHECK(n >= min_n);
        T_CHECK(rel >= 0 && rel <= 1e-9);
    }
    core_ucs_destroy(b);
    core_ucs_destroy(d);
    api_unit_destroy(unit);
}

/* 1e6 .. 1e12 N/m on the 45 MW unit x4; x16 (128 elements) from 1e7: at 1e6 N/m its shaft
 * elements are ~1e7 times stiffer than the springs, and the two paths' rounding reaches 1.7e-9
 * there. generator_70mw's linear pull outweighs springs below ~1e8 N/m (K(k) indefinite: the
 * banded path refuses it, CORE_E_SINGULAR naming k; the dense one maps it). The massless-shaft
 * generator_70mw_d_5pct has one forward critical per k in its band. */
static void ub_check(const char *path, int mult, double e0, int nk, size_t min_n)
{
    core_eig_solver ran = CORE_EIG_AUTO;
    ub_check_as(path, mult, e0, nk, min_n, CORE_EIG_BANDED, &ran);
    T_CHECK_EQ(ran, CORE_EIG_BANDED);
}

T_TEST(ucs_band_matches_dense_on_refined_examples)
{
    ub_check("examples/kaplan_45mw.json", 4, 6.0, 13, 13 * 5);
    ub_check("examples/kaplan_45mw.json", 16, 7.0, 5, 5 * 5);
    ub_check("examples/kaplan_45mw_brackets.json", 4, 6.0, 13, 13 * 5);
    ub_check("examples/generator_70mw_d_5pct.json", 4, 6.0, 13, 13);
    ub_check("examples/generator_70mw.json", 4, 9.0, 5, 5);
}

/* generator_74mva's pull has a tangential stiffness: K(k) is not symmetric, its roots are not
 * real (the dense map finds no forward critical at 1e8 N/m), and the banded path, whose
 * Lanczos needs a Hermitian pencil, refuses it at creation rather than report spurious ones. */
T_TEST(ucs_band_refuses_a_skew_stiffness)
{
    api_unit *unit = ub_unit("examples/generator_74mva.json", 1);
    if (!unit)
        return;
    double k = 1e8;
    core_ucs *u = NULL;
    core_err e;
    core_err_clear(&e);
    T_CHECK_EQ(core_ucs_create_solver(api_unit_core(unit), &k, 1, 3, CORE_EIG_BANDED, &u, &e),
               CORE_E_INVALID);
    T_CHECK(u == NULL && strstr(e.detail, "symmetric") != NULL);
    T_CHECK_EQ(core_ucs_create_solver(api_unit_core(unit), &k, 1, 3, CORE_EIG_DENSE, &u, &e),
               CORE_OK);
    T_CHECK(u && core_ucs_run_range(u, 0, 1, NULL, NULL, &e) == CORE_OK);
    T_CHECK(u && isnan(core_ucs_critical(u, 0, 0)));
    core_ucs_destroy(u);
    api_unit_destroy(unit);
    /* generator_70mw at 1e7 N/m: the linear pull outweighs the springs, K(k) is indefinite */
    unit = ub_unit("examples/generator_70mw.json", 1);
    k = 1e7;
    u = NULL;
    core_err_clear(&e);
    T_CHECK(unit && core_ucs_create_solver(api_unit_core(unit), &k, 1, 3, CORE_EIG_BANDED, &u,
                                           &e) == CORE_OK);
    T_CHECK(u && core_ucs_run_range(u, 0, 1, NULL, NULL, &e) == CORE_E_SINGULAR);
    T_CHECK(strstr(e.detail, "not positive definite") && strstr(e.detail, "1e+07"));
    core_ucs_destroy(u);
    api_unit_destroy(unit);
    /* AUTO from CORE_UCS_AUTO_MIN_DOF DOFs keeps dense storage up to CORE_UCS_DENSE_MAX_DOF and
     * solves there what the banded path refuses: generator_70mw x8 from 1e6 N/m (the soft
     * stiffnesses on the dense path), generator_74mva x4 (the whole map), both as DENSE does */
    core_eig_solver ran = CORE_EIG_AUTO;
    ub_check_as("examples/generator_70mw.json", 8, 6.0, 13, 11, CORE_EIG_AUTO, &ran);
    T_CHECK_EQ(ran, CORE_EIG_BANDED);
    ub_check_as("examples/generator_74mva.json", 4, 7.0, 5, 0, CORE_EIG_AUTO, &ran);
    T_CHECK_EQ(ran, CORE_EIG_DENSE);
}

/* Through the API: the 45 MW unit with 2000 shaft elements (beyond API_MAX_DENSE_NODES, banded
 * by AUTO) gives the 8-element unit's criticals to the discretization (the 5-element section's
 * element length 1.1 m against 2.8 mm: measured below 2e-3 relative). */
T_TEST(ucs_band_large_mesh_job)
{
    char *coarse = ub_refined("examples/kaplan_45mw.json", 1);
    char *fine = ub_refined("examples/kaplan_45mw.json", 250);
    const char *req = "{\"type\": \"ucs\", \"stiffness\": {\"from\": 1e8, \"to\": 1e10, \"steps\": "
                      "5}, \"modes\": 3}";
    char *ra = coarse ? t_job_run(coarse, req, 2, 0, NULL) : NULL;
    char *rb = fine ? t_job_run(fine, req, 2, 0, NULL) : NULL;
    cJSON *da = ra ? cJSON_Parse(ra) : NULL, *db = rb ? cJSON_Parse(rb) : NULL;
    T_CHECK(da && db);
    size_t n = 0;
    for (int m = 0; da && db && m < 3; m++) {
        const cJSON *ca = cJSON_GetObjectItem(
            cJSON_GetArrayItem(cJSON_GetObjectItem(da, "modes"), m), "critical_speed_rpm");
        const cJSON *cb = cJSON_GetObjectItem(
            cJSON_GetArrayItem(cJSON_GetObjectItem(db, "modes"), m), "critical_speed_rpm");
        T_CHECK_EQ(cJSON_GetArraySize(ca), 5);
        T_CHECK_EQ(cJSON_GetArraySize(cb), 5);
        for (int i = 0; i < 5; i++) {
            const cJSON *x = cJSON_GetArrayItem(ca, i), *y = cJSON_GetArrayItem(cb, i);
            T_CHECK(cJSON_IsNumber(x) == cJSON_IsNumber(y));
            if (cJSON_IsNumber(x) && cJSON_IsNumber(y)) {
                T_CHECK_REL(y->valuedouble, x->valuedouble, 2e-3);
                n++;
            }
        }
    }
    T_CHECK(n >= 10);
    cJSON_Delete(da);
    cJSON_Delete(db);
    api_free(ra);
    api_free(rb);
    free(coarse);
    free(fine);
}

/* Every allocation of a banded ucs job (kaplan_45mw x4: 132 DOFs, AUTO banded with dense
 * storage kept) may fail: CORE_E_NOMEM, nothing leaked (ASan), and the fault-free run succeeds
 * (tests/api/job_run.h). */
T_TEST(ucs_band_out_of_memory)
{
    char *u = ub_refined("examples/kaplan_45mw.json", 4);
    T_CHECK(u != NULL);
    if (u)
        T_CHECK(t_job_oom(u,
                          "{\"type\": \"ucs\", \"stiffness\": {\"from\": 1e8, \"to\": 1e9, "
                          "\"steps\": 2}, \"modes\": 2}",
                          NULL, NULL, 1, 4000) > 0);
    free(u);
}
