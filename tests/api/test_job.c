/* tests/api/test_job.c — api_job end to end: JSON unit + request in, result JSON out
 * (api/job.c, api/result.c with the real core).
 *
 * The unit is a Jeffcott rotor: a massless Euler-Bernoulli shaft of length L = 1.2 m and
 * diameter d = 0.05 m (E = 2.07e11 Pa) on two bearings of stiffness kb = 3.85e7 N/m at its
 * ends, a rigid disk of mass m = 23.85 kg at mid-span. By symmetry the disk's translation
 * decouples from its tilt (so gyroscopics do not move it), and the disk sees the shaft's
 * mid-span stiffness ks = 48 E I / L^3 (I = pi d^4 / 64) in series with the two bearings in
 * parallel: k = 1 / (1/ks + 1/(2 kb)), w = sqrt(k/m) (e.g. Friswell et al. 2010, sec. 3.3;
 * Hermite beam elements are exact for a massless shaft with nodal loads, so the FE value
 * matches to rounding). Unbalance m e at phi = 0: X = m e W^2 / (k - m W^2), Y = -i X
 * (MODEL §4), each bearing carries k X / 2. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <cjson/cJSON.h>

#include "api/job.h"
#include "core/mem.h"
#include "tests/api/job_run.h"
#include "tests/t.h"

#define J_L   1.2
#define J_D   0.05
#define J_E   2.07e11
#define J_KB  3.85e7
#define J_M   23.85
#define J_ECC 1.7e-4
#define J_PI  3.14159265358979323846

static const char jeffcott[] =
    "{\"name\": \"Jeffcott rotor\","
    " \"materials\": {\"massless\": {\"E\": 2.07e11, \"nu\": 0.3, \"rho\": 0}},"
    " \"shaft\": {\"theory\": \"euler-bernoulli\", \"sections\": ["
    "   {\"length\": 0.6, \"outer_diameter\": 0.05, \"material\": \"massless\", \"elements\": 1},"
    "   {\"length\": 0.6, \"outer_diameter\": 0.05, \"material\": \"massless\", \"elements\": 1}]},"
    " \"rigid_bodies\": [{\"name\": \"disk\", \"z\": 0.6, \"mass\": 23.85, \"Jp\": 0.0735,"
    "   \"Jt\": 0.0412, \"unbalance\": {\"eccentricity\": 1.7e-4, \"phase_deg\": 0}}],"
    " \"bearings\": ["
    "   {\"name\": \"left\", \"z\": 0, \"k\": [[3.85e7, 0], [0, 3.85e7]]},"
    "   {\"name\": \"right\", \"z\": 1.2, \"k\": [[3.85e7, 0], [0, 3.85e7]]}]}";

static double k_eff(void)
{
    double I = J_PI * pow(J_D, 4) / 64;
    double ks = 48 * J_E * I / pow(J_L, 3);
    return 1 / (1 / ks + 1 / (2 * J_KB));
}

static double omega_n(void)
{
    return sqrt(k_eff() / J_M);
}

typedef struct run_opts {
    size_t chunks;
    int threads;
} run_opts;

/* Create, run in `chunks` chunks (optionally each on its own thread), finish. Returns the
 * result text (api_free) or NULL. */
static char *analyze(const char *unit, const char *req, run_opts o)
{
    return t_job_run(unit, req, o.chunks, o.threads, NULL);
}

static double num(const cJSON *o, const char *k)
{
    const cJSON *v = cJSON_GetObjectItemCaseSensitive(o, k);
    return cJSON_IsNumber(v) ? v->valuedouble : NAN;
}

static const char *str(const cJSON *o, const char *k)
{
    const cJSON *v = cJSON_GetObjectItemCaseSensitive(o, k);
    return cJSON_IsString(v) ? v->valuestring : NULL;
}

static const cJSON *at(const cJSON *o, const char *k, int i)
{
    return cJSON_GetArrayItem(cJSON_GetObjectItemCaseSensitive(o, k), i);
}

T_TEST(job_modal_jeffcott)
{
    /* 1234.5 rpm: the translational frequency does not depend on the speed here. */
    const char *req = "{\"type\": \"modal\", \"speed_rpm\": 1234.5, \"modes\": 4}";
    char *out = analyze(jeffcott, req, (run_opts){1, 0});
    T_CHECK(out != NULL);
    cJSON *doc = out ? cJSON_Parse(out) : NULL;
    T_CHECK(doc != NULL);
    double fn = omega_n() / (2 * J_PI);
    T_CHECK_REL(num(doc, "speed_rpm"), 1234.5, 0);
    T_CHECK(cJSON_IsTrue(cJSON_GetObjectItemCaseSensitive(doc, "stable")));
    const cJSON *m1 = at(doc, "modes", 0), *m2 = at(doc, "modes", 1);
    T_CHECK_REL(num(m1, "natural_freq_hz"), fn, 1e-8);
    T_CHECK_REL(num(m1, "freq_hz"), fn, 1e-8);
    T_CHECK_REL(num(m1, "freq_rpm"), 60 * fn, 1e-8);
    T_CHECK_REL(num(m2, "freq_hz"), fn, 1e-8); /* the x/y pair */
    T_CHECK_ABS(num(m1, "damping_ratio"), 0, 1e-9);
    T_CHECK_EQ((long)num(m1, "index"), 1);
    /* nodes: 0, 0.6, 1.2 m; a shape entry per node with x, y, rx, ry and a whirl ratio. */
    T_CHECK_EQ(cJSON_GetArraySize(cJSON_GetObjectItemCaseSensitive(doc, "nodes")), 3);
    T_CHECK_REL(num(at(doc, "nodes", 1), "z"), 0.6, 1e-15);
    const cJSON *shape = cJSON_GetObjectItemCaseSensitive(m1, "shape");
    T_CHECK_EQ(cJSON_GetArraySize(shape), 3);
    const cJSON *mid = cJSON_GetArrayItem(shape, 1);
    /* Largest translational amplitude (of x or y) 1 (docs/API.md), at the disk; circular. */
    const cJSON *x = cJSON_GetObjectItemCaseSensitive(mid, "x");
    const cJSON *y = cJSON_GetObjectItemCaseSensitive(mid, "y");
    double ax = hypot(num(x, "re"), num(x, "im")), ay = hypot(num(y, "re"), num(y, "im"));
    T_CHECK_REL(fmax(ax, ay), 1, 1e-9);
    T_CHECK_REL(ax, ay, 1e-9);
    T_CHECK(cJSON_IsObject(cJSON_GetObjectItemCaseSensitive(mid, "rx")));
    T_CHECK(cJSON_IsNumber(cJSON_GetObjectItemCaseSensitive(mid, "whirl_ratio")));
    T_CHECK(cJSON_IsArray(cJSON_GetObjectItemCaseSensitive(doc, "overdamped")));
    /* The degenerate pair is split into circular forward and backward parts. */
    const char *w1 = str(m1, "whirl"), *w2 = str(m2, "whirl");
    T_CHECK(w1 && w2 &&
            ((!strcmp(w1, "forward") && !strcmp(w2, "backward")) ||
             (!strcmp(w1, "backward") && !strcmp(w2, "forward"))));
    cJSON_Delete(doc);
    api_free(out);
}

T_TEST(job_campbell_chunks_identical)
{
    const char *req = "{\"type\": \"campbell\", \"speed_rpm\": {\"from\": 0, \"to\": 4000,"
                      " \"steps\": 11}, \"modes\": 4, \"orders\": [1, 2.5]}";
    char *one = analyze(jeffcott, req, (run_opts){1, 0});
    char *three = analyze(jeffcott, req, (run_opts){3, 0});
    char *threaded = analyze(jeffcott, req, (run_opts){3, 1});
    T_CHECK(one && three && threaded);
    T_CHECK(one && three && strcmp(one, three) == 0);
    T_CHECK(one && threaded && strcmp(one, threaded) == 0);
    cJSON *doc = one ? cJSON_Parse(one) : NULL;
    T_CHECK(doc != NULL);
    T_CHECK_EQ(cJSON_GetArraySize(cJSON_GetObjectItemCaseSensitive(doc, "speed_rpm")), 11);
    T_CHECK_REL(
        cJSON_GetArrayItem(cJSON_GetObjectItemCaseSensitive(doc, "speed_rpm"), 10)->valuedouble,
        4000, 0);
    T_CHECK_REL(cJSON_GetArrayItem(cJSON_GetObjectItemCaseSensitive(doc, "orders"), 1)->valuedouble,
                2.5, 0);
    const cJSON *m1 = at(doc, "modes", 0);
    T_CHECK_EQ(cJSON_GetArraySize(cJSON_GetObjectItemCaseSensitive(m1, "freq_hz")), 11);
    T_CHECK_REL(cJSON_GetArrayItem(cJSON_GetObjectItemCaseSensitive(m1, "freq_hz"), 5)->valuedouble,
                omega_n() / (2 * J_PI), 1e-8);
    /* Critical speeds: the translational pair meets w = W at W = wn and w = 2.5 W at wn/2.5;
     * every crossing is at one of these. */
    const cJSON *cs = cJSON_GetObjectItemCaseSensitive(doc, "critical_speeds");
    T_CHECK(cJSON_GetArraySize(cs) >= 2);
    double c1 = omega_n() * 60 / (2 * J_PI), c25 = c1 / 2.5;
    int n1 = 0, n25 = 0;
    const cJSON *c;
    cJSON_ArrayForEach(c, cs)
    {
        double s = num(c, "speed_rpm"), k = num(c, "order");
        if (k == 1 && fabs(s - c1) <= 1e-6 * c1)
            n1++;
        if (k == 2.5 && fabs(s - c25) <= 1e-6 * c25)
            n25++;
        T_CHECK_REL(num(c, "freq_hz"), k * s / 60, 1e-9);
        T_CHECK(str(c, "whirl") != NULL);
        T_CHECK(num(c, "mode") >= 1);
    }
    T_CHECK(n1 >= 1);
    T_CHECK(n25 >= 1);
    cJSON_Delete(doc);
    api_free(one);
    api_free(three);
    api_free(threaded);
}

T_TEST(job_campbell_critical_damping)
{
    /* A rigid rotor (docs/benchmarks.md §3.4(a) mass on a 1000x stiff massless shaft, bearings
     * k = 1e6 N/m at 0 and 0.5 m, damper c in each): bounce zeta = c / sqrt(2 k m) at every
     * speed, critical at W = wn sqrt(1 - zeta^2), wn = sqrt(2k/m). c = 1523.7 gives zeta 0.097
     * (AF 5.1, not critically damped), c = 5600 zeta 0.357 (AF 1.4 < 2.5: critically damped,
     * API 684). The undamped Jeffcott of job_campbell_chunks_identical has AF null. */
    const double m = 122.6792, k = 1e6, cs[2] = {1523.7, 5600};
    for (int t = 0; t < 2; t++) {
        char unit[1400];
        snprintf(
            unit, sizeof unit,
            "{\"name\": \"damped rigid rotor\","
            " \"materials\": {\"stiff\": {\"E\": 2.11e14, \"G\": 8.12e13, \"rho\": 0}},"
            " \"shaft\": {\"theory\": \"euler-bernoulli\", \"sections\": [{\"length\": 0.5,"
            " \"outer_diameter\": 0.2, \"material\": \"stiff\", \"elements\": 2}]},"
            " \"rigid_bodies\": [{\"name\": \"rotor\", \"z\": 0.25, \"mass\": %.17g,"
            " \"Jp\": 0.613396, \"Jt\": 2.862515}],"
            " \"bearings\": [{\"name\": \"1\", \"z\": 0, \"k\": [[1e6, 0], [0, 1e6]],"
            " \"c\": [[%.17g, 0], [0, %.17g]]}, {\"name\": \"2\", \"z\": 0.5, \"k\": [[1e6, 0],"
            " [0, 1e6]], \"c\": [[%.17g, 0], [0, %.17g]]}]}",
            m, cs[t], cs[t], cs[t], cs[t]);
        const char *req = "{\"type\": \"campbell\", \"speed_rpm\": {\"from\": 0, \"to\": 1600,"
                          " \"steps\": 17}, \"modes\": 2, \"orders\": [1]}";
        char *out = analyze(unit, req, (run_opts){1, 0});
        cJSON *doc = out ? cJSON_Parse(out) : NULL;
        double z = cs[t] / sqrt(2 * k * m), wn = sqrt(2 * k / m);
        const cJSON *list = cJSON_GetObjectItemCaseSensitive(doc, "critical_speeds"), *c;
        T_CHECK_EQ(cJSON_GetArraySize(list), 2); /* the bounce pair (bwd, fwd) */
        cJSON_ArrayForEach(c, list)
        {
            T_CHECK_REL(num(c, "speed_rpm"), wn * sqrt(1 - z * z) * 30 / J_PI, 1e-6);
            T_CHECK_REL(num(c, "damping_ratio"), z, 1e-6);
            T_CHECK_REL(num(c, "amplification_factor"), 1 / (2 * z), 1e-6);
            T_CHECK(cJSON_IsBool(cJSON_GetObjectItemCaseSensitive(c, "critically_damped")));
            T_CHECK_EQ(cJSON_IsTrue(cJSON_GetObjectItemCaseSensitive(c, "critically_damped")),
                       t == 1);
        }
        cJSON_Delete(doc);
        api_free(out);
    }
    /* undamped: zeta 0, no amplification factor (null), not critically damped */
    const char *req = "{\"type\": \"campbell\", \"speed_rpm\": {\"from\": 0, \"to\": 4000,"
                      " \"steps\": 11}, \"modes\": 2, \"orders\": [1]}";
    char *out = analyze(jeffcott, req, (run_opts){1, 0});
    cJSON *doc = out ? cJSON_Parse(out) : NULL;
    const cJSON *c0 =
        cJSON_GetArrayItem(cJSON_GetObjectItemCaseSensitive(doc, "critical_speeds"), 0);
    T_CHECK_ABS(num(c0, "damping_ratio"), 0, 1e-9);
    T_CHECK(cJSON_IsNull(cJSON_GetObjectItemCaseSensitive(c0, "amplification_factor")));
    T_CHECK(cJSON_IsFalse(cJSON_GetObjectItemCaseSensitive(c0, "critically_damped")));
    cJSON_Delete(doc);
    api_free(out);
}

T_TEST(job_unbalance_jeffcott)
{
    const char *req = "{\"type\": \"unbalance_response\", \"speed_rpm\": {\"from\": 1000,"
                      " \"to\": 4000, \"steps\": 4}}";
    char *out = analyze(jeffcott, req, (run_opts){2, 0});
    T_CHECK(out != NULL);
    cJSON *doc = out ? cJSON_Parse(out) : NULL;
    T_CHECK(doc != NULL);
    /* Default points: every rigid body, then the bearings (no generator or turbine). */
    const cJSON *pts = cJSON_GetObjectItemCaseSensitive(doc, "points");
    T_CHECK_EQ(cJSON_GetArraySize(pts), 3);
    T_CHECK_STR(str(cJSON_GetArrayItem(pts, 0), "name"), "disk");
    T_CHECK_STR(str(cJSON_GetArrayItem(pts, 1), "name"), "left");
    T_CHECK_STR(str(cJSON_GetArrayItem(pts, 2), "name"), "right");
    const cJSON *disk = cJSON_GetArrayItem(pts, 0);
    T_CHECK_EQ((long)num(disk, "node"), 1);
    T_CHECK_REL(num(disk, "z"), 0.6, 1e-15);
    double k = k_eff();
    for (int i = 0; i < 4; i++) {
        double W = (1000.0 + 1000.0 * i) * 2 * J_PI / 60;
        double X = J_M * J_ECC * W * W / (k - J_M * W * W);
        const cJSON *xh = cJSON_GetObjectItemCaseSensitive(disk, "x");
        const cJSON *yh = cJSON_GetObjectItemCaseSensitive(disk, "y");
        T_CHECK_REL(at(xh, "amplitude", i)->valuedouble, fabs(X), 1e-8);
        T_CHECK_REL(at(yh, "amplitude", i)->valuedouble, fabs(X), 1e-8);
        T_CHECK_REL(at(disk, "major", i)->valuedouble, fabs(X), 1e-8);
        T_CHECK_REL(at(disk, "minor", i)->valuedouble, fabs(X), 1e-6);
        T_CHECK_STR(at(disk, "whirl", i)->valuestring, "forward");
        /* x(t) = A cos(W t + phi): in phase with the unbalance below the critical speed
         * (2568 rpm), opposite above; y lags x by 90 degrees (Y = -i X). */
        double ph = at(xh, "phase_deg", i)->valuedouble;
        if (X > 0)
            T_CHECK_ABS(ph, 0, 1e-6);
        else
            T_CHECK_ABS(fabs(ph), 180, 1e-6);
        double py = at(yh, "phase_deg", i)->valuedouble;
        T_CHECK_ABS(fmod(py - ph + 540, 360) - 180, -90, 1e-6);
        /* Each bearing carries half the shaft force k X. */
        const cJSON *b = at(doc, "bearings", 0);
        T_CHECK_REL(at(b, "max", i)->valuedouble, k * fabs(X) / 2, 1e-7);
        T_CHECK_REL(at(cJSON_GetObjectItemCaseSensitive(b, "fx"), "amplitude", i)->valuedouble,
                    k * fabs(X) / 2, 1e-7);
    }
    const cJSON *b1 = at(doc, "bearings", 1);
    T_CHECK_STR(str(b1, "name"), "right");
    T_CHECK_EQ((long)num(b1, "node"), 2);
    cJSON_Delete(doc);
    api_free(out);

    /* Named and numbered points; the label of a node index is "node N". */
    req = "{\"type\": \"unbalance_response\", \"speed_rpm\": {\"from\": 1500, \"to\": 3000,"
          " \"steps\": 2}, \"nodes\": [\"right\", 1, \"disk\"]}";
    out = analyze(jeffcott, req, (run_opts){1, 0});
    doc = out ? cJSON_Parse(out) : NULL;
    pts = cJSON_GetObjectItemCaseSensitive(doc, "points");
    T_CHECK_EQ(cJSON_GetArraySize(pts), 3);
    T_CHECK_STR(str(cJSON_GetArrayItem(pts, 0), "name"), "right");
    T_CHECK_EQ((long)num(cJSON_GetArrayItem(pts, 0), "node"), 2);
    T_CHECK_STR(str(cJSON_GetArrayItem(pts, 1), "name"), "node 1");
    T_CHECK_EQ((long)num(cJSON_GetArrayItem(pts, 2), "node"), 1);
    cJSON_Delete(doc);
    api_free(out);
}

static int cancel_at_once(void *ctx, double fraction)
{
    (void)ctx;
    (void)fraction;
    return 1;
}

static core_code
create(const char *unit, const char *req, api_job **job, api_report *rep, int *unit_failed)
{
    return api_job_create(unit, strlen(unit), req, strlen(req), job, rep, unit_failed);
}

T_TEST(job_errors)
{
    api_job *job = (api_job *)&job; /* must be reset to NULL */
    api_report rep;
    int uf = -1;
    /* Malformed unit: 400, unit_failed, the request is not examined. */
    T_CHECK_EQ(create("{", "{\"type\": \"bogus\"}", &job, &rep, &uf), API_E_SYNTAX);
    T_CHECK(job == NULL);
    T_CHECK_EQ(uf, 1);
    T_CHECK_EQ(rep.code, API_E_SYNTAX);
    /* Invalid unit value: its pointer. */
    char bad_unit[sizeof jeffcott + 8];
    memcpy(bad_unit, jeffcott, sizeof jeffcott);
    char *mass = strstr(bad_unit, "23.85");
    memcpy(mass, "-3.85", 5);
    T_CHECK(create(bad_unit, "{\"type\": \"modal\", \"speed_rpm\": 100}", &job, &rep, &uf) !=
            CORE_OK);
    T_CHECK_EQ(uf, 1);
    T_CHECK(rep.n >= 1);
    T_CHECK_STR(rep.errors[0].where, "/rigid_bodies/0/mass");
    /* Invalid request: unit_failed stays 0, pointer into the request. */
    T_CHECK(create(jeffcott, "{\"type\": \"modal\", \"speed_rpm\": 100, \"modes\": 0}", &job, &rep,
                   &uf) != CORE_OK);
    T_CHECK_EQ(uf, 0);
    T_CHECK(rep.n >= 1);
    T_CHECK_STR(rep.errors[0].where, "/modes");
    T_CHECK(create(jeffcott, "[1, 2", &job, &rep, NULL) == API_E_SYNTAX);
    /* A node index beyond the mesh (3 nodes) is the job's check. */
    T_CHECK_EQ(create(jeffcott,
                      "{\"type\": \"unbalance_response\", \"speed_rpm\": {\"from\": 100,"
                      " \"to\": 200, \"steps\": 2}, \"nodes\": [0, 7]}",
                      &job, &rep, &uf),
               CORE_E_INVALID);
    T_CHECK_EQ(uf, 0);
    T_CHECK_EQ(rep.n, 1);
    T_CHECK_STR(rep.errors[0].where, "/nodes/1");
    /* More modes than the model has (2 n_dof = 24 roots) -> /modes. */
    T_CHECK(
        create(jeffcott,
               "{\"type\": \"campbell\", \"speed_rpm\": {\"from\": 0, \"to\": 100, \"steps\": 3},"
               " \"modes\": 99}",
               &job, &rep, &uf) != CORE_OK);
    T_CHECK_STR(rep.errors[0].where, "/modes");
    T_CHECK_EQ(create(jeffcott, "{}", NULL, &rep, NULL), CORE_E_INVALID);

    /* Chunks, order of calls, cancellation. */
    T_CHECK_EQ(create(jeffcott, "{\"type\": \"modal\", \"speed_rpm\": 100}", &job, &rep, &uf),
               CORE_OK);
    T_CHECK_STR(api_job_type(job), "modal");
    T_CHECK_EQ(api_job_max_chunks(job, 8), 1);
    core_err err;
    core_err_clear(&err);
    char *out = (char *)"x";
    T_CHECK_EQ(api_job_finish(job, &out, &err), CORE_E_INTERNAL); /* not run yet */
    T_CHECK(out == NULL);
    core_err_clear(&err);
    T_CHECK_EQ(api_job_run_chunk(job, 1, 1, NULL, NULL, &err), CORE_E_INVALID);
    T_CHECK_EQ(api_job_run_chunk(job, 0, 0, NULL, NULL, NULL), CORE_E_INVALID);
    T_CHECK_EQ(api_job_run_chunk(job, 0, 1, cancel_at_once, NULL, NULL), CORE_E_CANCELLED);
    T_CHECK_EQ(api_job_run_chunk(job, 1, 2, NULL, NULL, NULL), CORE_OK); /* nothing to do */
    T_CHECK_EQ(api_job_finish(job, NULL, NULL), CORE_E_INVALID);
    api_job_destroy(job);
    T_CHECK_EQ(api_job_finish(NULL, &out, NULL), CORE_E_INVALID);
    api_job_destroy(NULL);
    T_CHECK_STR(api_job_type(NULL), "");

    T_CHECK_EQ(create(jeffcott,
                      "{\"type\": \"campbell\", \"speed_rpm\": {\"from\": 0, \"to\": 100,"
                      " \"steps\": 11}}",
                      &job, &rep, &uf),
               CORE_OK);
    T_CHECK_STR(api_job_type(job), "campbell");
    T_CHECK_EQ(api_job_max_chunks(job, 8), 5);
    T_CHECK_EQ(api_job_max_chunks(job, 0), 1);
    T_CHECK_EQ(api_job_run_chunk(job, 0, 2, cancel_at_once, NULL, NULL), CORE_E_CANCELLED);
    api_job_destroy(job);
}

/* Each core_malloc in create / run / finish fails in turn: the failure surfaces as
 * CORE_E_NOMEM and nothing leaks (ASan). */
T_TEST(job_oom_each_allocation)
{
    const char *reqs[] = {"{\"type\": \"modal\", \"speed_rpm\": 100, \"modes\": 2}",
                          "{\"type\": \"campbell\", \"speed_rpm\": {\"from\": 0, \"to\": 3000,"
                          " \"steps\": 3}, \"modes\": 2}",
                          "{\"type\": \"unbalance_response\", \"speed_rpm\": {\"from\": 1000,"
                          " \"to\": 2000, \"steps\": 2}}"};
    for (size_t r = 0; r < sizeof reqs / sizeof reqs[0]; r++)
        T_CHECK(t_job_oom(jeffcott, reqs[r], NULL, NULL, 1, 2000) > 0);
}

/* api_job_check_with_data validates like api_job_create (same errors, same pointers) but
 * prepares nothing: the job knows its type and refuses to run. */
T_TEST(apijob_check_only_validates_without_running)
{
    static const char unit[] =
        "{\"materials\":{\"s\":{\"E\":2.11e11,\"nu\":0.3,\"rho\":0}},"
        "\"shaft\":{\"theory\":\"euler-bernoulli\",\"sections\":[{\"length\":0.6,"
        "\"outer_diameter\":0.02,\"material\":\"s\",\"elements\":2}]},"
        "\"rigid_bodies\":[{\"name\":\"disk\",\"z\":0.3,\"mass\":5}],"
        "\"bearings\":[{\"z\":0,\"k\":[[1e9,0],[0,1e9]]},{\"z\":0.6,\"k\":[[1e9,0],[0,1e9]]}]}";
    static const char good[] =
        "{\"type\":\"campbell\",\"speed_rpm\":{\"from\":0,\"to\":3000,\"steps\":11},\"modes\":2}";
    static const char bad[] = "{\"type\":\"unbalance_response\",\"speed_rpm\":{\"from\":0,"
                              "\"to\":3000,\"steps\":11},\"nodes\":[\"disk\",\"rotor\"]}";
    api_report rep;
    api_job *job = NULL;
    T_CHECK_EQ(api_job_check_with_data(unit, strlen(unit), good, strlen(good), NULL, NULL, &job,
                                       &rep, NULL),
               CORE_OK);
    T_CHECK_STR(api_job_type(job), "campbell");
    T_CHECK_EQ(api_job_max_chunks(job, 4), 1);
    core_err e;
    core_err_clear(&e);
    T_CHECK_EQ(api_job_run_chunk(job, 0, 1, NULL, NULL, &e), CORE_E_INVALID);
    char *res = (char *)&e;
    T_CHECK_EQ(api_job_finish(job, &res, &e), CORE_E_INVALID);
    T_CHECK(res == NULL);
    api_job_destroy(job);
    job = NULL;
    T_CHECK(api_job_check_with_data(unit, strlen(unit), bad, strlen(bad), NULL, NULL, &job, &rep,
                                    NULL) != CORE_OK);
    T_CHECK(job == NULL);
    T_CHECK(rep.n >= 1 && strcmp(rep.errors[0].where, "/nodes/1") == 0);
}
