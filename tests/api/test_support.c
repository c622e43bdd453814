/* tests/api/test_support.c — bearing supports through the unit JSON and api_job (issue 6):
 * validation at JSON Pointers (api/bearing_support.c), the "supports" members of modal,
 * unbalance_response and static results (api/result.c), transient / bifurcation / reduction
 * on a unit with supports, and examples/kaplan_45mw_brackets.json against its rigid original.
 *
 * References computed here: a rigid rotor on two bearings in series with their supports
 * (statics: reactions from the lever rule, deflections of springs in series; the shaft is
 * short and thick, its own flexibility F a^2 b^2 L^3 / (3 EI) added in closed form), and the
 * convergence of the supported unit to the rigid one as k_s grows (the series stiffness
 * k_b k_s / (k_b + k_s) differs from k_b by ~k_b / k_s). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <cjson/cJSON.h>

#include "api/job.h"
#include "api/unit.h"
#include "core/mem.h"
#include "tests/api/job_run.h"
#include "tests/t.h"

static const double SJ_PI = 3.14159265358979323846;

/* A short thick shaft (L = 2.137 m, d = 0.731 m, E = 2.07e11) with a body at z = 0.7713 m,
 * bearings at both ends, the lower one on a support. */
static const char SJ_UNIT[] =
    "{\"name\": \"support test\","
    " \"materials\": {\"steel\": {\"E\": 2.07e11, \"nu\": 0.3, \"rho\": 7850}},"
    " \"shaft\": {\"theory\": \"euler-bernoulli\", \"sections\": [{\"length\": 2.137,"
    "   \"outer_diameter\": 0.731, \"material\": \"steel\", \"elements\": 3}]},"
    " \"rigid_bodies\": [{\"name\": \"rotor\", \"z\": 0.7713, \"mass\": 2.317e4, \"Jp\": 3.1e3,"
    "   \"Jt\": 1.9e3, \"unbalance\": {\"eccentricity\": 1.3e-4, \"phase_deg\": 17}}],"
    " \"bearings\": ["
    "  {\"name\": \"upper\", \"z\": 0, \"k\": [[4.13e8, 0], [0, 4.13e8]],"
    "   \"c\": [[1.1e5, 0], [0, 1.1e5]]},"
    "  {\"name\": \"lower\", \"z\": 2.137, \"k\": [[3.71e8, 0], [0, 3.71e8]],"
    "   \"c\": [[1.3e5, 0], [0, 1.3e5]],"
    "   \"support\": {\"k\": [[8.31e8, 0], [0, 8.31e8]], \"c\": [[2.1e5, 0], [0, 2.1e5]],"
    "                 \"m\": 3.17e3}}],"
    " \"turbine\": {\"z\": 2.137, \"radius\": 1.1, \"clearance\": 0.003,"
    "   \"contact_stiffness\": 1e10, \"friction\": 0.1,"
    "   \"lateral_force\": {\"x\": 3.71e4, \"y\": -1.93e4}}}";

/* ---- helpers --------------------------------------------------------------------------- */

static cJSON *sj_run(const char *unit, const char *req)
{
    char *out = t_job_run(unit, req, 2, 0, NULL);
    cJSON *doc = out ? cJSON_Parse(out) : NULL;
    api_free(out);
    return doc;
}

static const cJSON *sj_o(const cJSON *o, const char *k)
{
    return cJSON_GetObjectItemCaseSensitive(o, k);
}

static double sj_n(const cJSON *o, const char *k)
{
    const cJSON *v = sj_o(o, k);
    return cJSON_IsNumber(v) ? v->valuedouble : NAN;
}

static double sj_at(const cJSON *arr, int i)
{
    const cJSON *v = cJSON_GetArrayItem(arr, i);
    return cJSON_IsNumber(v) ? v->valuedouble : NAN;
}

/* The unit with one bearing member replaced: bearings[b].support = support_json. */
static char *sj_unit_with(const char *support_json, int b)
{
    cJSON *u = cJSON_Parse(SJ_UNIT);
    cJSON *br = cJSON_GetArrayItem(sj_o(u, "bearings"), b);
    cJSON_DeleteItemFromObjectCaseSensitive(br, "support");
    if (support_json)
        cJSON_AddItemToObject(br, "support", cJSON_Parse(support_json));
    char *s = cJSON_PrintUnformatted(u);
    cJSON_Delete(u);
    return s;
}

/* ---- validation -------------------------------------------------------------------------- */

static void sj_expect_error(const char *support_json, int b, const char *pointer, const char *msg)
{
    char *s = sj_unit_with(support_json, b);
    api_unit *unit = NULL;
    api_report rep;
    core_code rc = api_unit_parse(s, strlen(s), &unit, &rep);
    T_CHECK(rc != CORE_OK);
    T_CHECK(unit == NULL);
    int found = 0;
    for (size_t i = 0; i < rep.n; i++)
        found |= strcmp(rep.errors[i].where, pointer) == 0 && strstr(rep.errors[i].detail, msg);
    if (!found)
        t_fail(__FILE__, __LINE__, pointer, "want '%s' at %s; got %zu errors, first %s '%s'", msg,
               pointer, rep.n, rep.n ? rep.errors[0].where : "", rep.n ? rep.errors[0].detail : "");
    else
        t_pass();
    api_unit_destroy(unit);
    cJSON_free(s);
}

T_TEST(support_json_validation_names_the_field)
{
    sj_expect_error("[1, 2]", 1, "/bearings/1/support", "must be an object");
    sj_expect_error("{\"c\": [[1, 0], [0, 1]]}", 1, "/bearings/1/support/k", "is required");
    sj_expect_error("{\"k\": [[1e9, 0]]}", 0, "/bearings/0/support/k", "2x2 matrix");
    sj_expect_error("{\"k\": [[1e9, 0], [0]]}", 0, "/bearings/0/support/k/1", "2x2 matrix");
    sj_expect_error("{\"k\": [[1e9, 0], [0, 0]]}", 1, "/bearings/1/support/k/1/1", "> 0");
    sj_expect_error("{\"k\": [[1e9, \"a\"], [0, 1e9]]}", 1, "/bearings/1/support/k/0/1", "number");
    sj_expect_error("{\"k\": [[1e9, 0], [0, 1e9]], \"c\": [[-3, 0], [0, 1]]}", 0,
                    "/bearings/0/support/c/0/0", ">= 0");
    sj_expect_error("{\"k\": [[1e9, 0], [0, 1e9]], \"m\": -2.5}", 1, "/bearings/1/support/m",
                    ">= 0");
    sj_expect_error("{\"k\": [[1e9, 0], [0, 1e9]], \"mass\": 2.5}", 1, "/bearings/1/support/mass",
                    "unknown");
    /* a valid support parses, with defaults c = 0, m = 0 */
    char *s = sj_unit_with("{\"k\": [[1.3e9, 2e7], [-2e7, 1.1e9]]}", 0);
    api_unit *unit = NULL;
    api_report rep;
    T_CHECK_EQ(api_unit_parse(s, strlen(s), &unit, &rep), CORE_OK);
    if (unit) {
        const core_bearing *b = &api_unit_core(unit)->bearings[0];
        T_CHECK_EQ(b->has_support, 1);
        T_CHECK_REL(b->support_k[0][1], 2e7, 0);
        T_CHECK_REL(b->support_k[1][0], -2e7, 0);
        T_CHECK_REL(b->support_c[1][1], 0, 0);
        T_CHECK_REL(b->support_m, 0, 0);
        T_CHECK_EQ(api_unit_core(unit)->bearings[1].has_support, 1);
    }
    api_unit_destroy(unit);
    cJSON_free(s);
}

/* ---- results ----------------------------------------------------------------------------- */

T_TEST(support_json_static_series_and_members)
{
    cJSON *doc = sj_run(SJ_UNIT, "{\"type\": \"static\", \"speed_rpm\": 0}");
    if (!doc)
        return;
    /* statics of the rigid-body-plus-beam (test comment): reactions by the lever rule */
    const double L = 2.137, zl = 0.7713, F[2] = {3.71e4, -1.93e4};
    const double kb = 3.71e8, ks = 8.31e8;
    /* the turbine force acts at the lower end (z = L): the lower bearing takes all of it */
    (void)zl;
    const cJSON *sa = sj_o(doc, "supports");
    T_CHECK(cJSON_IsArray(sa) && cJSON_GetArraySize(sa) == 1);
    const cJSON *s0 = cJSON_GetArrayItem(sa, 0);
    const cJSON *nm = sj_o(s0, "bearing");
    T_CHECK(cJSON_IsString(nm) && strcmp(nm->valuestring, "lower") == 0);
    T_CHECK_REL(sj_n(s0, "z"), L, 1e-15);
    T_CHECK_REL(sj_n(s0, "fx"), F[0], 1e-10);
    T_CHECK_REL(sj_n(s0, "fy"), F[1], 1e-10);
    T_CHECK_REL(sj_n(s0, "x"), F[0] / ks, 1e-10);
    T_CHECK_REL(sj_n(s0, "y"), F[1] / ks, 1e-10);
    T_CHECK_REL(sj_n(s0, "magnitude"), hypot(F[0], F[1]), 1e-10);
    const cJSON *bl = cJSON_GetArrayItem(sj_o(doc, "bearing_loads"), 1);
    T_CHECK_REL(sj_n(bl, "fx"), F[0], 1e-10);
    T_CHECK_REL(sj_n(bl, "fy"), F[1], 1e-10);
    T_CHECK_ABS(sj_n(cJSON_GetArrayItem(sj_o(doc, "bearing_loads"), 0), "fx"), 0, 1e-6);
    /* the lower end moves F (1/kb + 1/ks) */
    const cJSON *nodes = sj_o(doc, "nodes");
    const cJSON *last = cJSON_GetArrayItem(nodes, cJSON_GetArraySize(nodes) - 1);
    T_CHECK_REL(sj_n(last, "x"), F[0] * (1 / kb + 1 / ks), 1e-10);
    T_CHECK_REL(sj_n(last, "y"), F[1] * (1 / kb + 1 / ks), 1e-10);
    /* the linearization's modes list the support DOFs */
    const cJSON *m0 = cJSON_GetArrayItem(sj_o(doc, "modes"), 0);
    T_CHECK(cJSON_IsArray(sj_o(m0, "supports")));
    cJSON_Delete(doc);
}

T_TEST(support_json_modal_and_unbalance_members)
{
    cJSON *doc = sj_run(SJ_UNIT, "{\"type\": \"modal\", \"speed_rpm\": 317, \"modes\": 6}");
    if (doc) {
        const cJSON *modes = sj_o(doc, "modes");
        T_CHECK_EQ(cJSON_GetArraySize(modes), 6);
        const cJSON *m;
        cJSON_ArrayForEach(m, modes)
        {
            const cJSON *sp = sj_o(m, "supports");
            T_CHECK(cJSON_IsArray(sp) && cJSON_GetArraySize(sp) == 1);
            const cJSON *e = cJSON_GetArrayItem(sp, 0);
            T_CHECK(cJSON_IsString(sj_o(e, "bearing")));
            T_CHECK(isfinite(sj_n(sj_o(e, "x"), "re")) && isfinite(sj_n(sj_o(e, "y"), "im")));
        }
        cJSON_Delete(doc);
    }
    /* Campbell diagram on the supported unit: tracked lines, no shapes */
    doc = sj_run(SJ_UNIT, "{\"type\": \"campbell\", \"speed_rpm\": {\"from\": 0, \"to\": 600, "
                          "\"steps\": 7}, \"modes\": 4, \"orders\": [1]}");
    if (doc) {
        const cJSON *m0 = cJSON_GetArrayItem(sj_o(doc, "modes"), 0);
        T_CHECK_EQ(cJSON_GetArraySize(sj_o(m0, "freq_hz")), 7);
        T_CHECK(sj_at(sj_o(m0, "freq_hz"), 0) > 0);
        cJSON_Delete(doc);
    }
    /* the rigid unit has no "supports" members */
    char *rigid = sj_unit_with(NULL, 1);
    doc = sj_run(rigid, "{\"type\": \"modal\", \"speed_rpm\": 317, \"modes\": 2}");
    if (doc) {
        T_CHECK(sj_o(cJSON_GetArrayItem(sj_o(doc, "modes"), 0), "supports") == NULL);
        cJSON_Delete(doc);
    }
    cJSON_free(rigid);

    /* unbalance: the support's ground force is |k_s u + i w c_s u| of its displacement, and at
     * a low speed (quasi-static) it equals the bearing force */
    doc = sj_run(SJ_UNIT, "{\"type\": \"unbalance_response\", \"speed_rpm\": {\"from\": 3, "
                          "\"to\": 600, \"steps\": 5}, \"nodes\": [\"rotor\"]}");
    if (doc) {
        const cJSON *sp = cJSON_GetArrayItem(sj_o(doc, "supports"), 0);
        const cJSON *sr = sj_o(doc, "speed_rpm");
        T_CHECK(sp != NULL);
        for (int i = 0; sp && i < 5; i++) {
            double w = sj_at(sr, i) * 2 * SJ_PI / 60, ks = 8.31e8, cs = 2.1e5;
            double ux = sj_at(sj_o(sj_o(sp, "x"), "amplitude"), i);
            double fx = sj_at(sj_o(sj_o(sp, "fx"), "amplitude"), i);
            T_CHECK_REL(fx, ux * hypot(ks, w * cs), 1e-12);
            double px = sj_at(sj_o(sj_o(sp, "x"), "phase_deg"), i);
            double pf = sj_at(sj_o(sj_o(sp, "fx"), "phase_deg"), i);
            double dp = fmod(pf - px + 540.0, 360.0) - 180.0;
            T_CHECK_REL(dp, atan2(w * cs, ks) * 180 / SJ_PI, 1e-9);
        }
        if (sp) {
            const cJSON *bf = cJSON_GetArrayItem(sj_o(doc, "bearings"), 1);
            double fb = sj_at(sj_o(sj_o(bf, "fx"), "amplitude"), 0);
            double fs = sj_at(sj_o(sj_o(sp, "fx"), "amplitude"), 0);
            T_CHECK_REL(fs, fb, 1e-6); /* they differ by ms w^2 u_s: ~1e-9 at 3 rpm */
            T_CHECK(cJSON_IsArray(sj_o(sp, "max")) && cJSON_IsArray(sj_o(sp, "major")));
        }
        cJSON_Delete(doc);
    }
}

/* ---- time integration and reduction on a unit with supports ------------------------------ */

T_TEST(support_json_transient_starts_at_static)
{
    /* no unbalance: the static state is an equilibrium, the transient stays there */
    cJSON *u = cJSON_Parse(SJ_UNIT);
    cJSON *rb = cJSON_GetArrayItem(sj_o(u, "rigid_bodies"), 0);
    cJSON_DeleteItemFromObjectCaseSensitive(rb, "unbalance");
    char *unit = cJSON_PrintUnformatted(u);
    cJSON_Delete(u);
    cJSON *st = sj_run(unit, "{\"type\": \"static\", \"speed_rpm\": 213}");
    const char *reqs[2] = {
        "{\"type\": \"transient\", \"speed_rpm\": 213, \"revolutions\": 3, \"initial\": "
        "\"static\", \"points\": [\"rotor\"], \"output_points\": 50}",
        "{\"type\": \"transient\", \"speed_rpm\": 213, \"revolutions\": 3, \"initial\": "
        "\"static\", \"points\": [\"rotor\"], \"output_points\": 50, \"model\": \"reduced\","
        " \"reduction\": {\"method\": \"guyan\", \"masters\": {\"nodes\": [2, 4]}}}"};
    for (int k = 0; k < 2 && st; k++) {
        cJSON *tr = sj_run(unit, reqs[k]);
        if (!tr)
            continue;
        /* the rotor's node in the static result */
        double zr = 0.7713, xs = NAN, ys = NAN;
        const cJSON *nd;
        cJSON_ArrayForEach(nd, sj_o(st, "nodes"))
        {
            if (fabs(sj_n(nd, "z") - zr) < 1e-9) {
                xs = sj_n(nd, "x");
                ys = sj_n(nd, "y");
            }
        }
        const cJSON *pt = cJSON_GetArrayItem(sj_o(sj_o(tr, "series"), "points"), 0);
        const cJSON *xa = sj_o(pt, "x"), *ya = sj_o(pt, "y");
        T_CHECK(cJSON_GetArraySize(xa) > 2);
        double tol = 1e-6; /* Guyan is exact for loads on masters (the turbine node) */
        for (int i = 0; i < cJSON_GetArraySize(xa); i++) {
            T_CHECK_ABS(sj_at(xa, i), xs, tol * fabs(xs));
            T_CHECK_ABS(sj_at(ya, i), ys, tol * fabs(ys));
        }
        cJSON_Delete(tr);
    }
    cJSON_Delete(st);
    /* a bifurcation diagram and a reduction run too */
    cJSON *bf = sj_run(unit, "{\"type\": \"bifurcation\", \"speed_rpm\": {\"from\": 200, \"to\": "
                             "220, \"steps\": 2}, \"transient_revolutions\": 4, \"sections\": 4,"
                             " \"initial\": \"static\"}");
    T_CHECK(bf && cJSON_GetArraySize(sj_o(bf, "speeds")) == 2);
    cJSON_Delete(bf);
    /* support DOFs as masters (both bearings supported: DOFs 20..23 after the 5 nodes) */
    char *two = sj_unit_with("{\"k\": [[9.1e8, 0], [0, 9.1e8]], \"m\": 2.3e3}", 0);
    cJSON *rd = sj_run(two, "{\"type\": \"reduction\", \"speed_rpm\": {\"from\": 0, \"to\": 300,"
                            " \"steps\": 2}, \"method\": \"guyan\", \"masters\": {\"dofs\": "
                            "[4, 5, 6, 7, 20, 21, 22, 23]}}");
    if (rd) {
        const cJSON *ms = sj_o(rd, "masters");
        T_CHECK_EQ(cJSON_GetArraySize(ms), 8);
        const cJSON *c4 = sj_o(cJSON_GetArrayItem(ms, 4), "coordinate");
        const cJSON *c7 = sj_o(cJSON_GetArrayItem(ms, 7), "coordinate");
        T_CHECK(cJSON_IsString(c4) && strcmp(c4->valuestring, "support_x") == 0);
        T_CHECK(cJSON_IsString(c7) && strcmp(c7->valuestring, "support_y") == 0);
        T_CHECK_REL(sj_n(cJSON_GetArrayItem(ms, 7), "z"), 2.137, 1e-15);
        cJSON_Delete(rd);
    }
    cJSON_free(two);
    /* one support: its 2 DOFs join whole shaft nodes as masters (6 in all); shaft DOFs that
     * are not whole nodes are refused at the list's pointer */
    cJSON *r6 = sj_run(unit, "{\"type\": \"reduction\", \"speed_rpm\": {\"from\": 0, \"to\": 300,"
                             " \"steps\": 2}, \"method\": \"guyan\", \"masters\": {\"dofs\": "
                             "[4, 5, 6, 7, 20, 21]}}");
    T_CHECK(r6 && cJSON_GetArraySize(sj_o(r6, "masters")) == 6);
    cJSON_Delete(r6);
    t_job_refused(unit,
                  "{\"type\": \"reduction\", \"speed_rpm\": {\"from\": 0, \"to\": 300, \"steps\": "
                  "2}, \"masters\": {\"dofs\": [4, 5, 6, 20, 21]}}",
                  "/masters/dofs", "must be whole nodes");
    /* a massless support: its DOFs are condensed out of the time integration (exactly for
     * the static state), and the run starts and stays there too */
    cJSON *mu = cJSON_Parse(unit);
    cJSON *sp =
        cJSON_GetObjectItemCaseSensitive(cJSON_GetArrayItem(sj_o(mu, "bearings"), 1), "support");
    cJSON_ReplaceItemInObjectCaseSensitive(sp, "m", cJSON_CreateNumber(0));
    char *massless = cJSON_PrintUnformatted(mu);
    cJSON_Delete(mu);
    cJSON *st0 = sj_run(massless, "{\"type\": \"static\", \"speed_rpm\": 213}");
    cJSON *tr0 = sj_run(massless, reqs[0]);
    if (st0 && tr0) {
        const cJSON *nd = cJSON_GetArrayItem(sj_o(st0, "nodes"), 2); /* the rotor's node */
        T_CHECK_REL(sj_n(nd, "z"), 0.7713, 1e-12);
        const cJSON *pt = cJSON_GetArrayItem(sj_o(sj_o(tr0, "series"), "points"), 0);
        const cJSON *xa = sj_o(pt, "x");
        T_CHECK(cJSON_GetArraySize(xa) > 2);
        for (int i = 0; i < cJSON_GetArraySize(xa); i++)
            T_CHECK_ABS(sj_at(xa, i), sj_n(nd, "x"), 1e-6 * fabs(sj_n(nd, "x")));
        /* 20 shaft DOFs + 2 massless support DOFs, condensed */
        T_CHECK(sj_n(tr0, "n_dof_integrated") < 22);
    }
    cJSON_Delete(tr0);
    cJSON_Delete(st0);
    cJSON_free(massless);
    cJSON_free(unit);
}

/* ---- the example: flexible generator brackets -------------------------------------------- */

static char *sj_read(const char *rel)
{
    char path[512];
    snprintf(path, sizeof path, "%s/%s", t_srcdir(), rel);
    FILE *f = fopen(path, "rb");
    if (!f)
        return NULL;
    fseek(f, 0, SEEK_END);
    long n = ftell(f);
    fseek(f, 0, SEEK_SET);
    char *s = malloc((size_t)n + 1);
    if (s && fread(s, 1, (size_t)n, f) != (size_t)n) {
        free(s);
        s = NULL;
    }
    if (s)
        s[n] = '\0';
    fclose(f);
    return s;
}

static int sj_freqs(const char *unit, double *f, int n)
{
    cJSON *doc = sj_run(unit, "{\"type\": \"modal\", \"speed_rpm\": 125, \"modes\": 6}");
    int got = 0;
    if (doc) {
        const cJSON *m;
        cJSON_ArrayForEach(m, sj_o(doc, "modes"))
        {
            if (got < n)
                f[got++] = sj_n(m, "freq_hz");
        }
        cJSON_Delete(doc);
    }
    return got;
}

T_TEST(support_example_brackets_lower_frequencies)
{
    char *rigid = sj_read("examples/kaplan_45mw.json");
    char *flex = sj_read("examples/kaplan_45mw_brackets.json");
    T_CHECK(rigid && flex);
    if (!rigid || !flex) {
        free(rigid);
        free(flex);
        return;
    }
    double fr[6], ff[6], fs[6];
    int nr = sj_freqs(rigid, fr, 6), nf = sj_freqs(flex, ff, 6);
    T_CHECK_EQ(nr, 6);
    T_CHECK_EQ(nf, 6);
    for (int i = 0; i < 4 && i < nr && i < nf; i++)
        T_CHECK(ff[i] < fr[i]); /* softer supports, lower frequencies */
    /* stiff brackets: the support modes move far up and the rotor modes tend to the rigid ones */
    cJSON *u = cJSON_Parse(flex);
    const cJSON *b;
    cJSON_ArrayForEach(b, sj_o(u, "bearings"))
    {
        cJSON *sp = cJSON_GetObjectItemCaseSensitive(b, "support");
        if (!sp)
            continue;
        cJSON_ReplaceItemInObjectCaseSensitive(sp, "k", cJSON_Parse("[[1e15, 0], [0, 1e15]]"));
    }
    char *stiff = cJSON_PrintUnformatted(u);
    cJSON_Delete(u);
    int ns = sj_freqs(stiff, fs, 6);
    T_CHECK_EQ(ns, 6);
    for (int i = 0; i < 6 && i < ns && i < nr; i++)
        T_CHECK_REL(fs[i], fr[i], 1e-6);
    cJSON_free(stiff);
    free(rigid);
    free(flex);
}
