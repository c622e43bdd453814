/* tests/api/test_large_mesh.c — the analyses that take meshes up to API_MAX_NODES (issue 12,
 * docs/eigen_banded.md "Which analysis takes which mesh"), on the Porsi-like example unit
 * (examples/measurements/porsi_unit.json, 9 shaft elements) and the same unit with its shaft
 * cut into 2000 elements (2004 nodes, 8016 DOFs: beyond API_MAX_DENSE_NODES and every dense
 * threshold of core/).
 *
 * The measurement analyses never touch the model: their results must be the same bytes on
 * both meshes. The calibration analyses solve the stationary point and the 1x response on it
 * (band storage beyond 1024 DOFs, core/static.h, core/unbalance.h): the shaft elements are
 * nodally exact in statics, so the static bearing loads agree to rounding, and the 1x loads
 * by the discretization only. */
#include <complex.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <cjson/cJSON.h>

#include "api/analysis.h"
#include "api/job.h"
#include "api/limits.h"
#include "core/mem.h"
#include "tests/api/job_run.h"
#include "tests/api/svg_check.h"
#include "tests/t.h"

#define LM_ELEMENTS "\"elements\":9"

/* porsi_unit.json with its one section cut into `elements` elements; malloc'd. */
static char *lm_unit(int elements)
{
    size_t len = 0;
    char *u = t_read_file("examples/measurements/porsi_unit.json", &len);
    const char *at = u ? strstr(u, LM_ELEMENTS) : NULL;
    T_CHECK(at != NULL);
    char *out = at ? malloc(len + 32) : NULL;
    if (out)
        snprintf(out, len + 32, "%.*s\"elements\":%d%s", (int)(at - u), u, elements,
                 at + strlen(LM_ELEMENTS));
    free(u);
    return out;
}

/* {"type": type, <members>, "measurement": porsi_operating, "reference": porsi_standstill};
 * malloc'd. */
static char *lm_request(const char *type, const char *members)
{
    size_t lm = 0, lr = 0;
    char *m = t_read_file("examples/measurements/porsi_operating.json", &lm);
    char *r = t_read_file("examples/measurements/porsi_standstill.json", &lr);
    size_t n = lm + lr + strlen(type) + strlen(members) + 128;
    char *q = m && r ? malloc(n) : NULL;
    T_CHECK(q != NULL);
    if (q)
        snprintf(q, n, "{\"type\":\"%s\",%s\"measurement\":%s,\"reference\":%s}", type, members, m,
                 r);
    free(m);
    free(r);
    return q;
}

/* Number doc[a][b][c] (b, c may be NULL; a digit string indexes an array), or NAN. */
static double lm_num(const cJSON *doc, const char *a, const char *b, const char *c)
{
    const char *key[3] = {a, b, c};
    const cJSON *o = doc;
    for (int i = 0; i < 3 && key[i] && o; i++)
        o = cJSON_IsArray(o) ? cJSON_GetArrayItem(o, atoi(key[i])) : cJSON_GetObjectItem(o, key[i]);
    return cJSON_IsNumber(o) ? o->valuedouble : NAN;
}

/* The analysis of req on the 9- and the 2000-element unit: both results (api_free). */
static void lm_both(const char *req, char **coarse, char **fine)
{
    char *u9 = lm_unit(9), *u2k = lm_unit(2000);
    *coarse = u9 && req ? t_job_run(u9, req, 1, 0, NULL) : NULL;
    *fine = u2k && req ? t_job_run(u2k, req, 1, 0, NULL) : NULL;
    free(u9);
    free(u2k);
}

/* bearing_load and spectrum read the records only: the 2000-element
 * unit (refused before issue 12 at API_MAX_DENSE_NODES) gives the 9-element unit's result to
 * the byte, and that result is the one examples/README.md tabulates (static upper load
 * (35 464, -16 679) N read back, 0.2 % from the (35 500, -16 700) N put into the record). */
T_TEST(large_mesh_measurement_rows_ignore_the_mesh)
{
    static const char *const reqs[][2] = {
        {"bearing_load", ""},
        {"spectrum", "\"channels\":[\"u3\"],"},
    };
    for (size_t i = 0; i < sizeof reqs / sizeof reqs[0]; i++) {
        char *req = lm_request(reqs[i][0], reqs[i][1]), *a = NULL, *b = NULL;
        lm_both(req, &a, &b);
        T_CHECK(a && b);
        if (a && b)
            T_CHECK_STR(b, a);
        if (i == 0 && a) {
            cJSON *doc = cJSON_Parse(a);
            T_CHECK_REL(lm_num(cJSON_GetArrayItem(cJSON_GetObjectItem(doc, "bearings"), 0), "mean",
                               "x", NULL),
                        35500, 2e-3);
            T_CHECK_REL(lm_num(cJSON_GetArrayItem(cJSON_GetObjectItem(doc, "bearings"), 0), "mean",
                               "y", NULL),
                        -16700, 2e-3);
            cJSON_Delete(doc);
        }
        api_free(a);
        api_free(b);
        free(req);
    }
}

/* A record as JSON text: one channel object per (name, kind, bearing, angle_deg, E, area) and
 * its samples. */
typedef struct lm_channel {
    const char *name, *kind;
    double angle, e, area;
    const double *v;
} lm_channel;

static char *lm_record(double fs, double rpm, const lm_channel *ch, size_t nch, size_t n)
{
    cJSON *r = cJSON_CreateObject();
    cJSON_AddStringToObject(r, "title", "synthetic");
    cJSON_AddNumberToObject(r, "sample_rate_hz", fs);
    cJSON_AddNumberToObject(r, "speed_rpm", rpm);
    cJSON *arr = cJSON_AddArrayToObject(r, "channels");
    for (size_t i = 0; i < nch; i++) {
        cJSON *c = cJSON_CreateObject();
        cJSON_AddItemToArray(arr, c);
        cJSON_AddStringToObject(c, "name", ch[i].name);
        cJSON_AddStringToObject(c, "kind", ch[i].kind);
        if (ch[i].e > 0 || ch[i].angle >= 0)
            cJSON_AddStringToObject(c, "bearing", "lower guide bearing");
        if (ch[i].angle >= 0)
            cJSON_AddNumberToObject(c, "angle_deg", ch[i].angle);
        if (ch[i].e > 0) {
            cJSON_AddNumberToObject(c, "E", ch[i].e);
            cJSON_AddNumberToObject(c, "area", ch[i].area);
        }
        cJSON_AddItemToObject(c, "samples", cJSON_CreateDoubleArray(ch[i].v, (int)n));
    }
    char *t = cJSON_PrintUnformatted(r);
    cJSON_Delete(r);
    return t;
}

/* shaft_loads reads the unit's first section (not the mesh): an axial strain eps gives
 * F = eps E A (T 42) on both meshes, to the byte. bearing_identification on a bracket of 18
 * spokes at the lower bearing, f = k u + c u' over a three-harmonic orbit read by two probes
 * (tests/api/test_meas_job.c's construction): k on both meshes, to the byte. */
T_TEST(large_mesh_shaft_loads_and_identification_ignore_the_mesh)
{
    const size_t n = 6000, ns = 18;
    const double fs = 500, rpm = 83.3, k = 2.385e8, c = 1.7e6, E = 2.06e11, A = 0.0273;
    const double amp[3] = {1.0e-4, 4.0e-5, 2.0e-5}, ord[3] = {1.0, 0.37, 2.7},
                 ph[3] = {0.0, 0.3, 1.0}, deg = 3.14159265358979323846 / 180;
    double w = 2 * 3.14159265358979323846 * rpm / 60.0;
    double *ux = malloc(n * sizeof *ux), *uy = malloc(n * sizeof *uy), *fx = malloc(n * sizeof *fx),
           *fy = malloc(n * sizeof *fy), *v = malloc((ns + 2) * n * sizeof *v);
    T_CHECK(ux && uy && fx && fy && v);
    if (!ux || !uy || !fx || !fy || !v)
        goto out;
    /* orbit u = x + i y = sum a_h e^{i (o_h w t + p_h)}, u' = sum i o_h w (...) */
    for (size_t j = 0; j < n; j++) {
        double complex u = 0, du = 0;
        for (int h = 0; h < 3; h++) {
            double complex z = amp[h] * cexp(I * (ord[h] * w * (double)j / fs + ph[h]));
            u += z;
            du += I * ord[h] * w * z;
        }
        ux[j] = creal(u);
        uy[j] = cimag(u);
        fx[j] = k * creal(u) + c * creal(du);
        fy[j] = k * cimag(u) + c * cimag(du);
    }
    lm_channel ch[20];
    char names[20][8];
    for (size_t i = 0; i < ns; i++) {
        double phi = 20.0 * (double)i;
        for (size_t j = 0; j < n; j++)
            v[i * n + j] =
                -(2.0 / ((double)ns * E * A)) * (fx[j] * cos(phi * deg) + fy[j] * sin(phi * deg));
        snprintf(names[i], sizeof names[i], "g%zu", i);
        ch[i] = (lm_channel){names[i], "spoke_strain", phi, E, A, v + i * n};
    }
    for (size_t p = 0; p < 2; p++) {
        double phi = p ? 120 : 30;
        for (size_t j = 0; j < n; j++)
            v[(ns + p) * n + j] = ux[j] * cos(phi * deg) + uy[j] * sin(phi * deg);
        ch[ns + p] = (lm_channel){p ? "p120" : "p30", "displacement", phi, 0, 0, v + (ns + p) * n};
    }
    char *rec = lm_record(fs, rpm, ch, ns + 2, n);
    size_t len = rec ? strlen(rec) + 128 : 0;
    char *req = rec ? malloc(len) : NULL, *a = NULL, *b = NULL;
    if (req) {
        snprintf(req, len,
                 "{\"type\":\"bearing_identification\",\"bearing\":\"lower guide bearing\","
                 "\"stride\":7,\"measurement\":%s}",
                 rec);
        lm_both(req, &a, &b);
        T_CHECK(a && b);
        if (a && b)
            T_CHECK_STR(b, a);
        cJSON *doc = a ? cJSON_Parse(a) : NULL;
        T_CHECK_REL(lm_num(doc, "k", NULL, NULL), k, 5e-3);
        cJSON_Delete(doc);
    }
    api_free(a);
    api_free(b);
    free(req);
    cJSON_free(rec);
    /* axial strain only: porsi_unit.json's section ro = 0.4 m, ri = 0.1 m, E = 206 GPa */
    const double eps = 3.1e-5;
    for (size_t j = 0; j < 400; j++)
        v[j] = eps;
    lm_channel ax = {"ax", "shaft_strain_axial", -1, 0, 0, v};
    rec = lm_record(100, 125, &ax, 1, 400);
    len = rec ? strlen(rec) + 64 : 0;
    req = rec ? malloc(len) : NULL;
    a = b = NULL;
    if (req) {
        snprintf(req, len, "{\"type\":\"shaft_loads\",\"measurement\":%s}", rec);
        lm_both(req, &a, &b);
        T_CHECK(a && b);
        if (a && b)
            T_CHECK_STR(b, a);
        cJSON *doc = a ? cJSON_Parse(a) : NULL;
        T_CHECK_REL(lm_num(doc, "axial_force", "mean", NULL),
                    eps * 2.06e11 * 3.14159265358979323846 * (0.4 * 0.4 - 0.1 * 0.1), 1e-12);
        cJSON_Delete(doc);
    }
    api_free(a);
    api_free(b);
    free(req);
    cJSON_free(rec);
out:
    free(ux);
    free(uy);
    free(fx);
    free(fy);
    free(v);
}

/* Largest |b - a| / |a| over the numbers of array member `key` of every entry of a's and b's
 * array `list` (nested arrays flattened: k, c matrices per speed), or +inf when the shapes
 * differ or nothing is compared. */
static double lm_rel(const cJSON *a, const cJSON *b, int *count)
{
    if (cJSON_IsNumber(a) && cJSON_IsNumber(b)) {
        ++*count;
        return a->valuedouble != 0 ? fabs(b->valuedouble - a->valuedouble) / fabs(a->valuedouble)
                                   : fabs(b->valuedouble);
    }
    if (!cJSON_IsArray(a) || !cJSON_IsArray(b) || cJSON_GetArraySize(a) != cJSON_GetArraySize(b))
        return INFINITY;
    double m = 0;
    for (int i = 0; i < cJSON_GetArraySize(a); i++)
        m = fmax(m, lm_rel(cJSON_GetArrayItem(a, i), cJSON_GetArrayItem(b, i), count));
    return m;
}

static double lm_max_rel(const cJSON *da, const cJSON *db, const char *list, const char *key)
{
    const cJSON *la = cJSON_GetObjectItem(da, list), *lb = cJSON_GetObjectItem(db, list);
    int count = 0, n = cJSON_GetArraySize(la);
    double m = n > 0 && n == cJSON_GetArraySize(lb) ? 0 : INFINITY;
    for (int i = 0; i < n && m < INFINITY; i++)
        m = fmax(m, lm_rel(cJSON_GetObjectItem(cJSON_GetArrayItem(la, i), key),
                           cJSON_GetObjectItem(cJSON_GetArrayItem(lb, i), key), &count));
    return count ? m : INFINITY;
}

/* bearing_coefficients with "load": {"from": "static"} (examples/kaplan_45mw_static_loads.json):
 * every coefficient at the rotor's static bearing loads, found by core/bearing_load.c's fixed
 * point on core_static_solve_point (dense LU at 5 shaft elements, band LU at 2000: beyond
 * core/static.h's CORE_STATIC_DENSE_MAX_DOF). Statics being nodally exact, the loads and so the
 * coefficients agree to the fixed point's tolerance (measured 1.0e-8). */
T_TEST(large_mesh_bearing_coefficients_static_loads)
{
    size_t len = 0;
    char *u = t_read_file("examples/kaplan_45mw_static_loads.json", &len);
    const char *at = u ? strstr(u, "\"elements\": 5") : NULL;
    char *big = at ? malloc(len + 16) : NULL;
    T_CHECK(big != NULL);
    if (big)
        snprintf(big, len + 16, "%.*s\"elements\": 2000%s", (int)(at - u), u,
                 at + strlen("\"elements\": 5"));
    const char *req = "{\"type\":\"bearing_coefficients\",\"speed_rpm\":{\"from\":50,\"to\":250,"
                      "\"steps\":3}}";
    char *ra = u ? t_job_run(u, req, 1, 0, NULL) : NULL;
    char *rb = big ? t_job_run(big, req, 1, 0, NULL) : NULL;
    cJSON *da = ra ? cJSON_Parse(ra) : NULL, *db = rb ? cJSON_Parse(rb) : NULL;
    T_CHECK(da && db);
    if (da && db) {
        T_CHECK(lm_max_rel(da, db, "bearings", "load") <= 1e-7);
        T_CHECK(lm_max_rel(da, db, "bearings", "k") <= 1e-7);
        T_CHECK(lm_max_rel(da, db, "bearings", "c") <= 1e-7);
        T_CHECK(lm_max_rel(da, db, "bearings", "eccentricity_ratio") <= 1e-7);
    }
    cJSON_Delete(da);
    cJSON_Delete(db);
    api_free(ra);
    api_free(rb);
    free(big);
    free(u);
}

/* model_comparison and calibrate solve the model's stationary point and 1x response
 * (api_calib_predict: band LU beyond 1024 DOFs, core/static.h, core/unbalance.h): on the
 * 2000-element unit the static model loads are the 9-element ones to rounding (nodally exact
 * statics; measured 4e-10), the measured side to the byte, and the fitted stator eccentricity
 * and unbalance agree within the 1x discretization (measured 1e-9 and 1e-7). pull_separation
 * regresses measured loads only: the same bytes. */
T_TEST(large_mesh_calibration_rows)
{
    char *req = lm_request("model_comparison", ""), *a = NULL, *b = NULL;
    lm_both(req, &a, &b);
    cJSON *da = a ? cJSON_Parse(a) : NULL, *db = b ? cJSON_Parse(b) : NULL;
    T_CHECK(da && db);
    for (int i = 0; da && db && i < 2; i++) {
        const cJSON *ba = cJSON_GetArrayItem(cJSON_GetObjectItem(da, "bearings"), i);
        const cJSON *bb = cJSON_GetArrayItem(cJSON_GetObjectItem(db, "bearings"), i);
        double xa = lm_num(ba, "model", "static", "x"), ya = lm_num(ba, "model", "static", "y");
        T_CHECK(fabs(xa) > 100);
        T_CHECK_REL(lm_num(bb, "model", "static", "x"), xa, 1e-8);
        T_CHECK_REL(lm_num(bb, "model", "static", "y"), ya, 1e-8);
        char *ma = cJSON_PrintUnformatted(cJSON_GetObjectItem(ba, "measured"));
        char *mb = cJSON_PrintUnformatted(cJSON_GetObjectItem(bb, "measured"));
        T_CHECK(ma && mb);
        if (ma && mb)
            T_CHECK_STR(mb, ma);
        cJSON_free(ma);
        cJSON_free(mb);
    }
    cJSON_Delete(da);
    cJSON_Delete(db);
    api_free(a);
    api_free(b);
    free(req);
    req = lm_request("calibrate",
                     "\"parameters\":[\"stator_eccentricity\",\"unbalance\"],\"body\":\"generator "
                     "rotor\",");
    lm_both(req, &a, &b);
    da = a ? cJSON_Parse(a) : NULL;
    db = b ? cJSON_Parse(b) : NULL;
    T_CHECK(da && db);
    if (da && db) {
        for (int p = 0; p < 4; p++) {
            char ix[16];
            snprintf(ix, sizeof ix, "%d", p);
            double va = lm_num(da, "parameters", ix, "value");
            T_CHECK(fabs(va) > 1e-6);
            T_CHECK_REL(lm_num(db, "parameters", ix, "value"), va, p < 2 ? 1e-7 : 1e-5);
        }
        T_CHECK_REL(lm_num(db, "residual", "rms", NULL), lm_num(da, "residual", "rms", NULL), 1e-8);
    }
    cJSON_Delete(da);
    cJSON_Delete(db);
    api_free(a);
    api_free(b);
    free(req);
    /* three excitations inline */
    static const char *const ex[3] = {"040", "070", "100"};
    char *rec[3] = {NULL, NULL, NULL};
    size_t lr[3] = {0, 0, 0};
    for (int i = 0; i < 3; i++) {
        char path[96];
        snprintf(path, sizeof path, "examples/measurements/porsi_excitation_%s.json", ex[i]);
        rec[i] = t_read_file(path, &lr[i]);
    }
    size_t n = lr[0] + lr[1] + lr[2] + 96;
    req = rec[0] && rec[1] && rec[2] ? malloc(n) : NULL;
    T_CHECK(req != NULL);
    if (req) {
        snprintf(req, n, "{\"type\":\"pull_separation\",\"measurements\":[%s,%s,%s]}", rec[0],
                 rec[1], rec[2]);
        lm_both(req, &a, &b);
        T_CHECK(a && b);
        if (a && b)
            T_CHECK_STR(b, a);
        /* examples/README.md: the intercept, 3 107 N against the 3 100 N put in */
        da = a ? cJSON_Parse(a) : NULL;
        T_CHECK_REL(lm_num(da, "bearings", "0", "mechanical"), 3100, 5e-3);
        cJSON_Delete(da);
        api_free(a);
        api_free(b);
    }
    free(req);
    for (int i = 0; i < 3; i++)
        free(rec[i]);
}

/* design_report runs modal, campbell, ucs, unbalance_response and static as ordinary jobs, each
 * on band storage for a large mesh: the 45 MW unit with 264 shaft elements (beyond
 * API_MAX_DENSE_NODES; 2000 elements take 11 s in a release build) gives every section of the
 * 8-element unit's report, none failed, and the same verdict. */
T_TEST(large_mesh_design_report)
{
    size_t len = 0;
    char *text = t_read_file("examples/kaplan_45mw.json", &len);
    cJSON *doc = text ? cJSON_Parse(text) : NULL;
    const cJSON *sec;
    cJSON_ArrayForEach(sec, cJSON_GetObjectItem(cJSON_GetObjectItem(doc, "shaft"), "sections"))
    {
        cJSON *el = cJSON_GetObjectItem(sec, "elements");
        cJSON_SetNumberValue(el, el->valuedouble * 33);
    }
    char *big = doc ? cJSON_PrintUnformatted(doc) : NULL;
    cJSON_Delete(doc);
    const char *req = "{\"type\": \"design_report\"}";
    char *ra = text ? t_job_run(text, req, 1, 0, NULL) : NULL;
    char *rb = big ? t_job_run(big, req, 1, 0, NULL) : NULL;
    cJSON *da = ra ? cJSON_Parse(ra) : NULL, *db = rb ? cJSON_Parse(rb) : NULL;
    const char *ha = cJSON_GetStringValue(cJSON_GetObjectItem(da, "html"));
    const char *hb = cJSON_GetStringValue(cJSON_GetObjectItem(db, "html"));
    T_CHECK(ha && hb);
    static const char *const heads[] = {
        "<h2>Natural frequencies at 125 rpm</h2>", "<h2>Campbell diagram and critical speeds</h2>",
        "<h2>Undamped critical speed map</h2>",    "<h2>Unbalance response and bearing loads</h2>",
        "<h2>Stationary point at 125 rpm</h2>",    "Verdict: <strong class=\"pass\">"};
    for (size_t i = 0; ha && hb && i < sizeof heads / sizeof heads[0]; i++) {
        T_CHECK(strstr(ha, heads[i]) != NULL);
        T_CHECK(strstr(hb, heads[i]) != NULL);
    }
    T_CHECK(hb && !strstr(hb, "analysis failed"));
    cJSON_Delete(da);
    cJSON_Delete(db);
    api_free(ra);
    api_free(rb);
    cJSON_free(big);
    free(text);
}

/* What keeps API_MAX_DENSE_NODES (api/limits.h says why): the full-model transient and
 * bifurcation, modal and campbell with "solver": "dense", and sweep. The 422 is at
 * /shaft/sections, names the limit, says what to use instead and which rows keep the cap (from
 * the table's flags), and fits a problem document's 256-byte message (api/problem.c) whole. */
T_TEST(large_mesh_capped_rows_say_what_to_use)
{
    static const char *const cases[][2] = {
        {"{\"type\":\"transient\",\"speed_rpm\":430,\"model\":\"full\"}", "\"model\": \"reduced\""},
        {"{\"type\":\"bifurcation\",\"speed_rpm\":{\"from\":100,\"to\":200,\"steps\":3},"
         "\"model\":\"full\"}",
         "\"model\": \"reduced\""},
        {"{\"type\":\"modal\",\"speed_rpm\":100,\"solver\":\"dense\"}", "\"solver\": \"auto\""},
        {"{\"type\":\"campbell\",\"speed_rpm\":{\"from\":0,\"to\":100,\"steps\":3},"
         "\"solver\":\"dense\"}",
         "\"solver\": \"auto\""},
        {"{\"type\":\"sweep\",\"parameters\":[{\"pointer\":\"/generator/rim_offset\",\"from\":0,"
         "\"to\":0.5,\"steps\":2}],\"analysis\":{\"type\":\"modal\",\"speed_rpm\":125}}",
         "modal or static at the points of interest"},
    };
    char *u = lm_unit(2000);
    for (size_t i = 0; u && i < sizeof cases / sizeof cases[0]; i++) {
        api_job *job = NULL;
        api_report rep;
        const char *q = cases[i][0];
        T_CHECK_EQ(api_job_create(u, strlen(u), q, strlen(q), &job, &rep, NULL), CORE_E_LIMIT);
        T_CHECK(job == NULL);
        const char *d = rep.n ? rep.errors[0].detail : "";
        T_CHECK_STR(rep.n ? rep.errors[0].where : "", "/shaft/sections");
        T_CHECK(strstr(d, "at most 256 (API_MAX_DENSE_NODES)") && strstr(d, cases[i][1]));
        T_CHECK(strstr(d, "only modal, campbell, transient, bifurcation, sweep keep that cap, the "
                          "rest takes 2112 (API_MAX_NODES)") != NULL);
        T_CHECK(strlen(d) < 256);
        api_job_destroy(job);
    }
    free(u);
}

/* Every row that keeps the cap for some request says what to use instead; no banded row does. */
T_TEST(large_mesh_every_capped_row_has_an_alternative)
{
    size_t capped = 0;
    for (size_t i = 0; i < api_analysis_count(); i++) {
        const api_analysis_row *row = api_analysis_at(i);
        int banded = (row->flags & API_AN_BANDED) != 0;
        T_CHECK((api_analysis_large_mesh(row) != NULL) == !banded);
        capped += !banded;
    }
    T_CHECK_EQ(capped, 5); /* modal, campbell, transient, bifurcation, sweep */
    char list[API_ANALYSIS_NAMES_MAX];
    api_analysis_capped_join(list, sizeof list);
    T_CHECK_STR(list, "modal, campbell, transient, bifurcation, sweep");
}
