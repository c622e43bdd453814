/* bench/bench_mesh.c — the analyses issue 12 moved onto band storage, against the mesh:
 * 1. ucs (61 stiffnesses 1e7 ... 1e11 N/m, 4 modes) of examples/kaplan_45mw.json refined to
 *    125, 500 and 2000 shaft elements (API_MAX_ELEMENTS is 2045) through the core API
 *    (core/ucs_band.c), and banded against the dense map (zggev, every root) at 32 elements
 *    (at 125 the dense map takes minutes);
 * 2. calibrate (stator eccentricity and unbalance fitted to examples/measurements/
 *    porsi_operating.json) on the Porsi unit with 125, 500 and 2000 elements through api_job
 *    (stationary points: dense LU up to core/static.h's 1024 DOFs, band LU beyond; 1x
 *    responses on the band).
 * Each: seconds per job, ms per stiffness, and the growth t(2000) / t(125) (linear would be
 * 16, cubic 4096). One run each; figures and ratios only. Run from the repository root. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <cjson/cJSON.h>

#include "api/job.h"
#include "api/report.h"
#include "api/unit.h"
#include "bench/bench.h"
#include "core/ucs.h"

#define MSH_NK 61

/* The unit at path with its sections' elements scaled so the shaft has `elements` in all
 * (proportionally; the last section takes the rest). malloc'd JSON or NULL. */
static char *msh_refine(const char *path, int elements)
{
    char *text = bench_read_file(path, NULL);
    cJSON *doc = text ? cJSON_Parse(text) : NULL;
    free(text);
    cJSON *secs = cJSON_GetObjectItem(cJSON_GetObjectItem(doc, "shaft"), "sections");
    int total = 0, n = cJSON_GetArraySize(secs), used = 0;
    for (int i = 0; i < n; i++)
        total += (int)cJSON_GetObjectItem(cJSON_GetArrayItem(secs, i), "elements")->valuedouble;
    for (int i = 0; total > 0 && i < n; i++) {
        cJSON *el = cJSON_GetObjectItem(cJSON_GetArrayItem(secs, i), "elements");
        int e = i + 1 < n ? (int)(el->valuedouble * elements / total) : elements - used;
        e = e < 1 ? 1 : e;
        used += e;
        cJSON_SetNumberValue(el, e);
    }
    char *out = doc ? cJSON_PrintUnformatted(doc) : NULL;
    cJSON_Delete(doc);
    return out;
}

/* One ucs map of the unit text on solver; seconds, or -1. */
static double msh_ucs(const char *unit_json, core_eig_solver solver)
{
    api_unit *u = NULL;
    api_report rep;
    if (!unit_json || api_unit_parse(unit_json, strlen(unit_json), &u, &rep) != CORE_OK)
        return -1;
    double k[MSH_NK];
    for (int i = 0; i < MSH_NK; i++)
        k[i] = 1e7 * pow(1e4, (double)i / (MSH_NK - 1));
    core_ucs *m = NULL;
    core_err e;
    core_err_clear(&e);
    double t0 = bench_now();
    int ok = core_ucs_create_solver(api_unit_core(u), k, MSH_NK, 4, solver, &m, &e) == CORE_OK &&
             core_ucs_run_range(m, 0, MSH_NK, NULL, NULL, &e) == CORE_OK;
    double t = bench_now() - t0;
    if (!ok)
        printf("mesh: ucs failed: %s\n", e.detail);
    core_ucs_destroy(m);
    api_unit_destroy(u);
    return ok ? t : -1;
}

/* One job of req on unit (one chunk); seconds, or -1. */
static double msh_job(const char *unit, const char *req)
{
    api_job *job = NULL;
    api_report rep;
    core_err e;
    core_err_clear(&e);
    char *out = NULL;
    double t0 = bench_now();
    int ok = unit && req &&
             api_job_create(unit, strlen(unit), req, strlen(req), &job, &rep, NULL) == CORE_OK &&
             api_job_run_chunk(job, 0, 1, NULL, NULL, &e) == CORE_OK &&
             api_job_finish(job, &out, &e) == CORE_OK;
    double t = bench_now() - t0;
    if (!ok)
        printf("mesh: job failed: %s\n", rep.n ? rep.errors[0].detail : e.detail);
    api_free(out);
    api_job_destroy(job);
    return ok ? t : -1;
}

int bench_mesh(void)
{
    static const int els[3] = {125, 500, 2000};
    double tu[3], tc[3];
    int status = 0;
    char *m = bench_read_file("examples/measurements/porsi_operating.json", NULL);
    char *r = bench_read_file("examples/measurements/porsi_standstill.json", NULL);
    size_t n = m && r ? strlen(m) + strlen(r) + 256 : 0;
    char *req = n ? malloc(n) : NULL;
    if (req)
        snprintf(req, n,
                 "{\"type\":\"calibrate\",\"parameters\":[\"stator_eccentricity\",\"unbalance\"],"
                 "\"body\":\"generator rotor\",\"measurement\":%s,\"reference\":%s}",
                 m, r);
    for (int i = 0; i < 3; i++) {
        char *ku = msh_refine("examples/kaplan_45mw.json", els[i]);
        char *pu = msh_refine("examples/measurements/porsi_unit.json", els[i]);
        tu[i] = msh_ucs(ku, CORE_EIG_BANDED);
        tc[i] = msh_job(pu, req);
        if (i == 0) {
            char *k32 = msh_refine("examples/kaplan_45mw.json", 32);
            double td = msh_ucs(k32, CORE_EIG_DENSE), tb = msh_ucs(k32, CORE_EIG_BANDED);
            printf("mesh: ucs 32 elements: dense %.3f s, banded %.3f s, dense / banded %.1f\n", td,
                   tb, tb > 0 ? td / tb : -1);
            free(k32);
        }
        printf("mesh: %4d elements: ucs banded %.3f s (%.2f ms/stiffness), calibrate %.3f s\n",
               els[i], tu[i], 1e3 * tu[i] / MSH_NK, tc[i]);
        status |= tu[i] < 0 || tc[i] < 0;
        free(ku);
        free(pu);
    }
    printf("mesh: growth t(2000)/t(125): ucs %.1f, calibrate %.1f (linear 16, cubic 4096)\n",
           tu[0] > 0 ? tu[2] / tu[0] : -1, tc[0] > 0 ? tc[2] / tc[0] : -1);
    free(req);
    free(m);
    free(r);
    return status;
}
