/* tests/core/test_eig_banded_job.c — the banded eigen-solver through api jobs (issue 12):
 * "solver" in modal and campbell requests, the result's "solver" and per-mode "residual",
 * computed (geometry) bearings and a linearized nonlinear pull on both solvers, refusals
 * naming the field or the limit. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <cjson/cJSON.h>

#include "api/job.h"
#include "api/limits.h"
#include "api/report.h"
#include "tests/api/job_run.h"
#include "tests/api/svg_check.h"
#include "tests/t.h"

/* The request text with ,"solver":"<solver>" before its closing brace (static buffer). */
static const char *ebj_with_solver(const char *req, const char *solver)
{
    static char buf[512];
    size_t n = strlen(req);
    while (n > 0 && req[n - 1] != '}')
        n--;
    snprintf(buf, sizeof buf, "%.*s, \"solver\": \"%s\"}", (int)(n ? n - 1 : 0), req, solver);
    return buf;
}

/* Largest relative difference between two numeric arrays member `key` of every entry of
 * array `list` in a and b (nulls must match); -1 on a structural mismatch. */
static double ebj_max_rel(const cJSON *a, const cJSON *b, const char *list, const char *key)
{
    const cJSON *la = cJSON_GetObjectItem(a, list), *lb = cJSON_GetObjectItem(b, list);
    if (cJSON_GetArraySize(la) != cJSON_GetArraySize(lb) || cJSON_GetArraySize(la) == 0)
        return -1;
    double worst = 0;
    for (int i = 0; i < cJSON_GetArraySize(la); i++) {
        const cJSON *va = cJSON_GetObjectItem(cJSON_GetArrayItem(la, i), key);
        const cJSON *vb = cJSON_GetObjectItem(cJSON_GetArrayItem(lb, i), key);
        int arr = cJSON_IsArray(va);
        int n = arr ? cJSON_GetArraySize(va) : 1;
        if (arr != cJSON_IsArray(vb) || (arr && n != cJSON_GetArraySize(vb)))
            return -1;
        for (int j = 0; j < n; j++) {
            const cJSON *x = arr ? cJSON_GetArrayItem(va, j) : va;
            const cJSON *y = arr ? cJSON_GetArrayItem(vb, j) : vb;
            if (cJSON_IsNull(x) || cJSON_IsNull(y)) {
                if (cJSON_IsNull(x) != cJSON_IsNull(y))
                    return -1;
                continue;
            }
            double p = x->valuedouble, q = y->valuedouble;
            double d = fabs(p - q) / (fabs(p) > 0 ? fabs(p) : 1);
            if (d > worst)
                worst = d;
        }
    }
    return worst;
}

/* Largest "residual" over the modes (modal) or over every track and speed (campbell). */
static double ebj_max_residual(const cJSON *doc)
{
    double worst = -1;
    const cJSON *modes = cJSON_GetObjectItem(doc, "modes");
    for (int i = 0; i < cJSON_GetArraySize(modes); i++) {
        const cJSON *r = cJSON_GetObjectItem(cJSON_GetArrayItem(modes, i), "residual");
        int n = cJSON_IsArray(r) ? cJSON_GetArraySize(r) : 1;
        for (int j = 0; j < n; j++) {
            const cJSON *v = cJSON_IsArray(r) ? cJSON_GetArrayItem(r, j) : r;
            if (cJSON_IsNumber(v) && v->valuedouble > worst)
                worst = v->valuedouble;
        }
    }
    return worst;
}

/* Run unit + req on the dense and the banded solver and compare. */
static void ebj_compare(const char *unit_path, const char *req)
{
    size_t len = 0;
    char *unit = t_read_data(unit_path, &len);
    T_CHECK(unit != NULL);
    if (!unit)
        return;
    char dreq[512];
    snprintf(dreq, sizeof dreq, "%s", ebj_with_solver(req, "dense"));
    char *rd = t_job_run(unit, dreq, 2, 0, NULL);
    char *rb = t_job_run(unit, ebj_with_solver(req, "banded"), 2, 0, NULL);
    cJSON *d = rd ? cJSON_Parse(rd) : NULL, *b = rb ? cJSON_Parse(rb) : NULL;
    T_CHECK(d && b);
    if (d && b) {
        T_CHECK_STR(cJSON_GetStringValue(cJSON_GetObjectItem(d, "solver")), "dense");
        T_CHECK_STR(cJSON_GetStringValue(cJSON_GetObjectItem(b, "solver")), "banded");
        double fd = ebj_max_rel(d, b, "modes", "freq_hz");
        T_CHECK(fd >= 0 && fd <= 1e-9);
        double zd = ebj_max_rel(d, b, "modes", "damping_ratio");
        T_CHECK(zd >= 0 && zd <= 1e-7); /* relative; the absolute 1e-9 holds in core tests */
        double rmax = ebj_max_residual(b);
        T_CHECK(rmax >= 0 && rmax <= 1e-10);
        T_CHECK(ebj_max_residual(d) <= 1e-10);
        if (cJSON_GetObjectItem(d, "critical_speeds")) {
            double cd = ebj_max_rel(d, b, "critical_speeds", "speed_rpm");
            T_CHECK(cd >= 0 && cd <= 1e-7);
        }
    }
    cJSON_Delete(d);
    cJSON_Delete(b);
    api_free(rd);
    api_free(rb);
    free(unit);
}

T_TEST(eig_banded_job_computed_bearings_campbell)
{
    /* geometry bearings: api evaluates them at the job's speeds (speed-dependent tables) */
    ebj_compare(
        "../../examples/kaplan_45mw_computed_bearings.json",
        "{\"type\": \"campbell\", \"speed_rpm\": {\"from\": 0, \"to\": 250, \"steps\": 21}, "
        "\"modes\": 6, \"orders\": [1, 2]}");
}

T_TEST(eig_banded_job_nonlinear_pull_modal)
{
    /* the linearization about the stationary point (MODEL §5) of a massless shaft */
    ebj_compare("../../examples/generator_70mw_d_5pct.json",
                "{\"type\": \"modal\", \"speed_rpm\": 125, \"modes\": 4}");
    ebj_compare("../../examples/kaplan_45mw_brackets.json",
                "{\"type\": \"modal\", \"speed_rpm\": 0, \"modes\": 8}");
}

/* The 45 MW example with its 5-element section made 600 elements (608 nodes, > 1024 DOFs:
 * beyond API_MAX_DENSE_NODES and core/reduce.h's CORE_REDUCE_DENSE_MAX_DOF); malloc'd. */
static char *ebj_big(const char *unit, size_t len)
{
    char *big = malloc(len + 64);
    const char *el = strstr(unit, "\"elements\": 5");
    T_CHECK(big != NULL && el != NULL);
    if (!big || !el) {
        free(big);
        return NULL;
    }
    snprintf(big, len + 64, "%.*s\"elements\": 600%s", (int)(el - unit), unit,
             el + strlen("\"elements\": 5"));
    return big;
}

/* Member `key` of object `obj` in the result doc (a number), or NAN. */
static double ebj_num(const cJSON *doc, const char *obj, const char *key)
{
    const cJSON *v = cJSON_GetObjectItem(cJSON_GetObjectItem(doc, obj), key);
    return cJSON_IsNumber(v) ? v->valuedouble : NAN;
}

/* Guyan reduction onto the default masters (the rigid bodies' and the turbine's nodes) is
 * exact static condensation, and the shaft elements reproduce the static shapes exactly, so
 * the reduced M, C, G, K and every result on the reduced model do not depend on the mesh
 * (measured: 4e-14 to 3e-12 relative between 5 and 600 elements). The 600-element mesh runs on
 * band storage (core_reduce_compute_model, core_reduce_assemble_band), the 5-element one on
 * dense matrices: the reduction's reduced frequencies and the reduced transient's orbit agree,
 * while the full model's frequencies (banded solver there) differ by the discretization only. */
T_TEST(eig_banded_job_reduction_and_reduced_transient_beyond_dense_nodes)
{
    size_t len = 0;
    char *unit = t_read_data("../../examples/kaplan_45mw.json", &len);
    char *big = unit ? ebj_big(unit, len) : NULL;
    T_CHECK(big != NULL);
    if (!big) {
        free(unit);
        return;
    }
    const char *red = "{\"type\": \"reduction\", \"speed_rpm\": {\"from\": 0, \"to\": 500, "
                      "\"steps\": 3}, \"method\": \"guyan\", \"modes\": 4}";
    const char *tr = "{\"type\": \"transient\", \"speed_rpm\": 430, \"revolutions\": 30, "
                     "\"initial\": \"rest\", \"model\": \"reduced\", \"reduction\": "
                     "{\"method\": \"guyan\"}, \"points\": [\"turbine runner\"], "
                     "\"summary_revolutions\": 10, \"output_points\": 50}";
    char *rs = t_job_run(unit, red, 2, 0, NULL), *rb = t_job_run(big, red, 2, 0, NULL);
    char *ts = t_job_run(unit, tr, 1, 0, NULL), *tb = t_job_run(big, tr, 1, 0, NULL);
    cJSON *js = rs ? cJSON_Parse(rs) : NULL, *jb = rb ? cJSON_Parse(rb) : NULL;
    cJSON *ks = ts ? cJSON_Parse(ts) : NULL, *kb = tb ? cJSON_Parse(tb) : NULL;
    T_CHECK(js && jb && ks && kb);
    if (js && jb) {
        T_CHECK(cJSON_GetObjectItem(jb, "n_dof_full")->valuedouble > 1024);
        const cJSON *ss = cJSON_GetObjectItem(js, "speeds"),
                    *sb = cJSON_GetObjectItem(jb, "speeds");
        T_CHECK_EQ(cJSON_GetArraySize(ss), 3);
        T_CHECK_EQ(cJSON_GetArraySize(sb), 3);
        size_t compared = 0;
        for (int i = 0; i < cJSON_GetArraySize(ss) && i < cJSON_GetArraySize(sb); i++) {
            const cJSON *ms = cJSON_GetObjectItem(cJSON_GetArrayItem(ss, i), "modes");
            const cJSON *mb = cJSON_GetObjectItem(cJSON_GetArrayItem(sb, i), "modes");
            T_CHECK_EQ(cJSON_GetArraySize(ms), 4);
            T_CHECK_EQ(cJSON_GetArraySize(mb), 4);
            for (int j = 0; j < cJSON_GetArraySize(ms) && j < cJSON_GetArraySize(mb); j++) {
                const cJSON *a = cJSON_GetArrayItem(ms, j), *b = cJSON_GetArrayItem(mb, j);
                double fa = ebj_num(a, "full", "freq_hz"), fb = ebj_num(b, "full", "freq_hz");
                double ra = ebj_num(a, "reduced", "freq_hz"), rr = ebj_num(b, "reduced", "freq_hz");
                T_CHECK(fa > 0 && ra > 0);
                T_CHECK_REL(fb, fa, 1e-5); /* discretization: ~2e-6 measured */
                T_CHECK_REL(rr, ra, 1e-9); /* mesh-independent: ~1e-11 measured */
                compared++;
            }
        }
        T_CHECK_EQ(compared, 12);
    }
    if (ks && kb) {
        T_CHECK_STR(cJSON_GetStringValue(cJSON_GetObjectItem(kb, "model")), "reduced");
        double r0 = ebj_num(ks, "summary", "radius_max"), r1 = ebj_num(kb, "summary", "radius_max");
        T_CHECK(r0 > 1e-4); /* the runner reaches the discharge ring: contact */
        T_CHECK_REL(r1, r0, 1e-7);
        double c0 = ebj_num(ks, "summary", "contact_fraction");
        T_CHECK(c0 > 0);
        T_CHECK_REL(ebj_num(kb, "summary", "contact_fraction"), c0, 1e-5);
        T_CHECK_REL(ebj_num(kb, "summary", "max_contact_force"),
                    ebj_num(ks, "summary", "max_contact_force"), 1e-5);
    }
    /* the full-model transient stays capped: explicit, dense, super-linear (api/limits.h) */
    t_job_refused(big, "{\"type\": \"transient\", \"speed_rpm\": 430, \"model\": \"full\"}",
                  "/shaft/sections", "API_MAX_DENSE_NODES");
    cJSON_Delete(kb);
    cJSON_Delete(ks);
    cJSON_Delete(jb);
    cJSON_Delete(js);
    api_free(tb);
    api_free(ts);
    api_free(rb);
    api_free(rs);
    free(big);
    free(unit);
}

T_TEST(eig_banded_job_refusals)
{
    size_t len = 0;
    char *unit = t_read_data("../../examples/kaplan_45mw.json", &len);
    T_CHECK(unit != NULL);
    if (!unit)
        return;
    t_job_refused(unit, "{\"type\": \"modal\", \"speed_rpm\": 100, \"solver\": \"arpack\"}",
                  "/solver", "unknown solver");
    /* solver belongs to modal and campbell only */
    t_job_refused(unit,
                  "{\"type\": \"unbalance_response\", \"speed_rpm\": {\"from\": 10, \"to\": 100, "
                  "\"steps\": 3}, \"solver\": \"banded\"}",
                  "/solver", "");
    /* a mesh beyond API_MAX_DENSE_NODES: fine for a banded modal, refused for a dense one and
     * for an analysis with dense storage (the full-model transient's: above), naming the limit */
    char *big = ebj_big(unit, len);
    if (big) {
        t_job_refused(big, "{\"type\": \"modal\", \"speed_rpm\": 100, \"solver\": \"dense\"}",
                      "/shaft/sections", "API_MAX_DENSE_NODES");
        /* static runs on the band LU (core/static.c) and, the shaft elements being nodally
         * exact in statics, gives the 5-element mesh's turbine displacement */
        const char *sreq = "{\"type\": \"static\", \"speed_rpm\": 100, \"modes\": 4}";
        char *sb = t_job_run(big, sreq, 1, 0, NULL);
        char *sd = t_job_run(unit, sreq, 1, 0, NULL);
        cJSON *jb = sb ? cJSON_Parse(sb) : NULL, *jd = sd ? cJSON_Parse(sd) : NULL;
        T_CHECK(jb && jd);
        if (jb && jd) {
            const cJSON *tb =
                cJSON_GetObjectItem(cJSON_GetObjectItem(jb, "turbine"), "displacement");
            const cJSON *td =
                cJSON_GetObjectItem(cJSON_GetObjectItem(jd, "turbine"), "displacement");
            T_CHECK(cJSON_IsNumber(tb) && cJSON_IsNumber(td) && td->valuedouble > 0);
            if (cJSON_IsNumber(tb) && cJSON_IsNumber(td))
                T_CHECK_REL(tb->valuedouble, td->valuedouble, 1e-8);
            T_CHECK(cJSON_IsTrue(cJSON_GetObjectItem(jb, "found")));
            T_CHECK(cJSON_IsTrue(cJSON_GetObjectItem(jb, "stable")));
            double bl = ebj_max_rel(jd, jb, "bearing_loads", "magnitude");
            T_CHECK(bl >= 0 && bl <= 1e-8);
        }
        cJSON_Delete(jb);
        cJSON_Delete(jd);
        api_free(sb);
        api_free(sd);
        char *r =
            t_job_run(big, "{\"type\": \"modal\", \"speed_rpm\": 100, \"modes\": 4}", 1, 0, NULL);
        cJSON *doc = r ? cJSON_Parse(r) : NULL;
        T_CHECK(doc != NULL);
        if (doc) {
            T_CHECK_STR(cJSON_GetStringValue(cJSON_GetObjectItem(doc, "solver")), "banded");
            T_CHECK_EQ(cJSON_GetArraySize(cJSON_GetObjectItem(doc, "modes")), 4);
            T_CHECK(ebj_max_residual(doc) <= 1e-10);
        }
        cJSON_Delete(doc);
        api_free(r);
        /* a Campbell sweep whose shape store exceeds API_MAX_CAMPBELL_BYTES */
        t_job_refused(big,
                      "{\"type\": \"campbell\", \"speed_rpm\": {\"from\": 0, \"to\": 250, "
                      "\"steps\": 1001}, \"modes\": 100}",
                      "/speed_rpm", "API_MAX_CAMPBELL_BYTES");
    }
    free(big);
    free(unit);
}

/* Every allocation of a banded modal and Campbell job may fail: CORE_E_NOMEM, nothing leaked
 * (ASan), and the fault-free run succeeds (tests/api/job_run.h). */
T_TEST(eig_banded_job_out_of_memory)
{
    size_t len = 0;
    char *unit = t_read_data("../../examples/kaplan_45mw_brackets.json", &len);
    T_CHECK(unit != NULL);
    if (!unit)
        return;
    T_CHECK(
        t_job_oom(unit,
                  "{\"type\": \"modal\", \"speed_rpm\": 60, \"modes\": 4, \"solver\": \"banded\"}",
                  NULL, NULL, 1, 2000) > 0);
    T_CHECK(t_job_oom(
                unit,
                "{\"type\": \"campbell\", \"speed_rpm\": {\"from\": 0, \"to\": 200, \"steps\": 4}, "
                "\"modes\": 3, \"solver\": \"banded\"}",
                NULL, NULL, 2, 4000) > 0);
    free(unit);
}
