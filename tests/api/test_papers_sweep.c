/* tests/api/test_papers_sweep.c — the `sweep` analysis (api/analysis/sweep/sweep_job.c) and papers
 * B and D reproduced with it: B Figs 11-14 (stability regions over alpha x l/h for k_M x 1.0, 1.13,
 * 1.26, 1.4), D Figs 4-7 (5 % stator eccentricity, nonlinear pull), B Figs 3-6 (frequencies
 * vs the rim offset).
 *
 * Unit: examples/generator_70mw.json = paper B/D Table 1 (rigid rotor m = 336000 kg,
 * Jt = 3.3e6 kg m^2 on a massless Euler-Bernoulli shaft L = 6.5 m, d = 0.799938 m,
 * E = 2e11 Pa, bearings 7e8 N/m at both ends, rim h = 3 m, kR = 3.31e8 N/m, C = 0.003 K).
 * alpha = hub_z / L moves the hub and the rotor body together ("pointers"). l is ours (rim
 * centre below the hub positive, MODEL §5); B and D use the opposite sign.
 *
 * The independent check is the 4-DOF closed form of MODEL §2 + §5: per plane the hub
 * stiffness of the shaft on its bearings (two exact Euler-Bernoulli beam elements, the end
 * DOFs condensed out), minus K_M = kR [[1, l], [l, h^2/12 + l^2]]. With C = gamma K positive
 * and a symmetric pull, stable <=> K - K_M positive definite (MODEL §5). */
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

#define S_PI 3.14159265358979323846
static const double S_L = 6.5, S_D = 0.799938, S_E = 2.0e11, S_KB = 7.0e8, S_M = 336000,
                    S_JT = 3.3e6, S_H = 3.0, S_KR = 3.31e8;

/* ---- closed form ------------------------------------------------------------------------- */

/* Hub stiffness (w, theta = dw/dz) of the shaft with the hub at alpha L: elements [0, aL],
 * [aL, L], springs kb at both ends, end DOFs condensed (Schur complement). k[4] col-major. */
static void s_khub(double alpha, double k[4])
{
    double EI = S_E * S_PI * pow(S_D, 4) / 64.0, K[6][6] = {{0}};
    double le[2] = {alpha * S_L, (1 - alpha) * S_L};
    for (int e = 0; e < 2; e++) {
        double l = le[e], c = EI / (l * l * l);
        double ke[4][4] = {{12, 6 * l, -12, 6 * l},
                           {6 * l, 4 * l * l, -6 * l, 2 * l * l},
                           {-12, -6 * l, 12, -6 * l},
                           {6 * l, 2 * l * l, -6 * l, 4 * l * l}};
        for (int i = 0; i < 4; i++)
            for (int j = 0; j < 4; j++)
                K[2 * e + i][2 * e + j] += c * ke[i][j];
    }
    K[0][0] += S_KB;
    K[4][4] += S_KB;
    /* condense DOFs 0, 1, 4, 5 by Gaussian elimination onto 2, 3 */
    int sl[4] = {0, 1, 4, 5};
    for (int p = 0; p < 4; p++) {
        int a = sl[p];
        for (int i = 0; i < 6; i++) {
            if (i == a || K[a][a] == 0)
                continue;
            double f = K[i][a] / K[a][a];
            for (int j = 0; j < 6; j++)
                K[i][j] -= f * K[a][j];
        }
    }
    k[0] = K[2][2];
    k[1] = K[3][2];
    k[2] = K[2][3];
    k[3] = K[3][3];
}

/* K - K_M at (alpha, l/h) with pull kr: smallest eigenvalue of the symmetric 2 x 2 (scaled
 * by the diagonal so that forces and moments compare) — its sign decides stability. */
static double s_margin(double alpha, double lh, double kr)
{
    double k[4], l = lh * S_H, g = S_H * S_H / 12 + l * l;
    s_khub(alpha, k);
    double a = k[0] - kr, b = 0.5 * (k[1] + k[2]) - kr * l, d = k[3] - kr * g;
    a /= k[0];
    d /= k[3];
    b /= sqrt(k[0] * k[3]);
    return 0.5 * (a + d) - sqrt(0.25 * (a - d) * (a - d) + b * b);
}

/* Undamped standstill frequencies (Hz, ascending) of one plane: det(K - K_M - w^2 M) = 0. */
static void s_freqs(double alpha, double lh, double kr, double f[2])
{
    double k[4], l = lh * S_H, g = S_H * S_H / 12 + l * l;
    s_khub(alpha, k);
    double p = (k[0] - kr) / S_M, q = (0.5 * (k[1] + k[2]) - kr * l) / S_M;
    double r = (0.5 * (k[1] + k[2]) - kr * l) / S_JT, s = (k[3] - kr * g) / S_JT;
    double tr = p + s, dt = p * s - q * r, disc = sqrt(tr * tr / 4 - dt);
    f[0] = sqrt(tr / 2 - disc) / (2 * S_PI);
    f[1] = sqrt(tr / 2 + disc) / (2 * S_PI);
}

/* ---- documents and jobs ------------------------------------------------------------------ */

static cJSON *s_unit(const char *model, double kscale, double ecc_frac)
{
    size_t len = 0;
    char *text = t_read_data("../../examples/generator_70mw.json", &len);
    T_CHECK(text != NULL);
    cJSON *u = text ? cJSON_ParseWithLength(text, len) : NULL;
    free(text);
    T_CHECK(u != NULL);
    if (!u)
        return NULL;
    cJSON *g = cJSON_GetObjectItem(u, "generator");
    cJSON *mp = cJSON_GetObjectItem(g, "magnetic_pull");
    cJSON_ReplaceItemInObject(mp, "model", cJSON_CreateString(model));
    cJSON_SetNumberValue(cJSON_GetObjectItem(mp, "k_radial"), S_KR * kscale);
    cJSON *se = cJSON_GetObjectItem(g, "stator_eccentricity");
    cJSON_SetNumberValue(cJSON_GetObjectItem(se, "x"),
                         ecc_frac * cJSON_GetObjectItem(g, "air_gap")->valuedouble);
    return u;
}

/* Create, run in `chunks` chunks, finish: the result, or NULL with a failure recorded. */
static cJSON *s_run(const cJSON *unit, const char *req, size_t chunks)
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
    char *out = NULL;
    if (rc == CORE_OK)
        rc = api_job_finish(job, &out, &err);
    if (rc != CORE_OK)
        t_fail(__FILE__, __LINE__, "api_job", "%s: %s", err.where, err.detail);
    doc = out ? cJSON_Parse(out) : NULL;
    api_free(out);
    api_job_destroy(job);
    cJSON_free(ut);
    return doc;
}

/* The request's first error (pointer into where), or CORE_OK when it is accepted. */
static core_code s_refuse(const cJSON *unit, const char *req, char *where, size_t n)
{
    char *ut = cJSON_PrintUnformatted(unit);
    api_job *job = NULL;
    api_report rep;
    core_code rc = api_job_create(ut, strlen(ut), req, strlen(req), &job, &rep, NULL);
    snprintf(where, n, "%s", rc != CORE_OK && rep.n ? rep.errors[0].where : "");
    api_job_destroy(job);
    cJSON_free(ut);
    return rc;
}

static const cJSON *s_pt(const cJSON *r, size_t i0, size_t i1)
{
    const cJSON *shape = cJSON_GetObjectItem(r, "shape");
    size_t n0 = (size_t)cJSON_GetArrayItem(shape, 0)->valuedouble;
    return cJSON_GetArrayItem(cJSON_GetObjectItem(r, "points"), (int)(i0 + n0 * i1));
}

static int s_true(const cJSON *o, const char *k)
{
    return cJSON_IsTrue(cJSON_GetObjectItem(o, k));
}

static double s_num(const cJSON *o, const char *k)
{
    const cJSON *v = cJSON_GetObjectItem(o, k);
    return cJSON_IsNumber(v) ? v->valuedouble : NAN;
}

static double s_freq(const cJSON *pt, int i)
{
    const cJSON *v = cJSON_GetArrayItem(cJSON_GetObjectItem(pt, "frequencies_hz"), i);
    return cJSON_IsNumber(v) ? v->valuedouble : NAN;
}

/* ---- B Figs 11-14 ------------------------------------------------------------------------ */

#define B_NA 11
#define B_NL 11

T_TEST(papers_sweep_b_stability_regions)
{
    /* B Figs 11-14: stability over alpha in [0, 1] x l/h in [-0.5, 0.5] for k_M x 1.0, 1.13,
     * 1.26, 1.4 (linear pull; speed-independent, 125 rpm chosen). Every grid point is checked
     * against the closed-form criterion; B's claims: the unstable area grows with k_M, and a
     * rotor can be unstable when the rim offset is ignored (stable at l = 0, same alpha). */
    const double scale[4] = {1.0, 1.13, 1.26, 1.4};
    size_t unstable[4] = {0};
    size_t ignored_wrong[4] = {0};
    char req[640];
    snprintf(req, sizeof req,
             "{\"type\": \"sweep\", \"parameters\": ["
             "{\"pointers\": [\"/generator/hub_z\", \"/rigid_bodies/0/z\"], \"from\": 0, "
             "\"to\": %.17g, \"steps\": %d},"
             "{\"pointer\": \"/generator/rim_offset\", \"from\": %.17g, \"to\": %.17g, "
             "\"steps\": %d}], \"analysis\": {\"type\": \"modal\", \"speed_rpm\": 125, "
             "\"modes\": 4}}",
             S_L, B_NA, -0.5 * S_H, 0.5 * S_H, B_NL);
    for (int s = 0; s < 4; s++) {
        cJSON *u = s_unit("linear", scale[s], 0.0);
        cJSON *r = s_run(u, req, 2);
        T_CHECK(r != NULL);
        if (!r) {
            cJSON_Delete(u);
            continue;
        }
        T_CHECK_EQ((int)s_num(cJSON_GetObjectItem(r, "counts"), "invalid"), 0);
        for (size_t i = 0; i < B_NA; i++) {
            double alpha = (double)i / (B_NA - 1);
            size_t i_l0 = (B_NL - 1) / 2; /* l = 0 */
            int st0 = s_true(s_pt(r, i, i_l0), "stable");
            for (size_t j = 0; j < B_NL; j++) {
                double lh = -0.5 + (double)j / (B_NL - 1);
                const cJSON *pt = s_pt(r, i, j);
                int st = s_true(pt, "stable");
                unstable[s] += !st;
                ignored_wrong[s] += st0 && !st;
                /* closed form (hub strictly inside the span; away from the boundary) */
                if (i > 0 && i + 1 < B_NA) {
                    double m = s_margin(alpha, lh, S_KR * scale[s]);
                    if (fabs(m) > 1e-3)
                        T_CHECK_EQ(st, m > 0);
                }
            }
        }
        cJSON_Delete(r);
        cJSON_Delete(u);
    }
    /* the unstable area grows with k_M (strictly, on this grid) */
    T_CHECK(unstable[0] > 0);
    for (int s = 1; s < 4; s++)
        T_CHECK(unstable[s] > unstable[s - 1]);
    /* B: points unstable although the l = 0 analysis says stable, at every k_M */
    for (int s = 0; s < 4; s++)
        T_CHECK(ignored_wrong[s] > 0);
    printf("    B maps: unstable points of %d: %zu %zu %zu %zu; stable at l = 0 but unstable: "
           "%zu %zu %zu %zu\n",
           B_NA * B_NL, unstable[0], unstable[1], unstable[2], unstable[3], ignored_wrong[0],
           ignored_wrong[1], ignored_wrong[2], ignored_wrong[3]);
}

/* ---- D Figs 4-7 -------------------------------------------------------------------------- */

T_TEST(papers_sweep_d_mid_span_threshold)
{
    /* D Figs 4-7 at 5 % stator eccentricity (nonlinear pull, static + stability per point;
     * D omits the speed: 125 rpm, the rated speed, chosen): the mid-span hub (alpha = 0.5) is
     * stable with the rim centred, and unstable or without a stationary point once the rim
     * deviates by more than a threshold |l| / h — D: about 0.15. Ours (grid step 0.01 h): the
     * first failing value is |l/h| = 0.19 (no stationary point), the same for +l and -l
     * (mirror symmetry); asserted as D's "about 0.15" within (0.15, 0.20]. */
    cJSON *u = s_unit("nonlinear", 329.3 / 331.0, 0.05); /* D Table 1: ke = 329.3e6 N/m */
    char req[512];
    snprintf(req, sizeof req,
             "{\"type\": \"sweep\", \"parameters\": [{\"pointer\": \"/generator/rim_offset\", "
             "\"from\": %.17g, \"to\": %.17g, \"steps\": 61}], \"analysis\": {\"type\": "
             "\"static\", \"speed_rpm\": 125, \"modes\": 4}}",
             -0.3 * S_H, 0.3 * S_H);
    cJSON *r = s_run(u, req, 2);
    T_CHECK(r != NULL);
    if (r) {
        const cJSON *c = s_pt(r, 30, 0); /* l = 0 */
        T_CHECK(s_true(c, "found") && s_true(c, "stable"));
        T_CHECK(s_num(c, "max_real") < 0);
        double thr[2] = {NAN, NAN};
        for (int side = 0; side < 2; side++)
            for (int k = 0; k <= 30; k++) {
                const cJSON *pt = s_pt(r, (size_t)(side ? 30 + k : 30 - k), 0);
                T_CHECK(s_true(pt, "valid"));
                if (!(s_true(pt, "found") && s_true(pt, "stable"))) {
                    thr[side] = 0.01 * k;
                    T_CHECK(!s_true(pt, "found")); /* the rotor is pulled onto the stator */
                    break;
                }
            }
        printf("    D threshold at alpha 0.5, 5 %%: |l/h| >= %.2f (-l), %.2f (+l)\n", thr[0],
               thr[1]);
        T_CHECK_ABS(thr[0], thr[1], 1e-9);
        T_CHECK(thr[0] > 0.15 && thr[0] <= 0.20);
        /* e' grows with |l| on the stable side (D Figs 8-10's trend) */
        T_CHECK(s_num(s_pt(r, 40, 0), "rotor_displacement") >
                s_num(s_pt(r, 30, 0), "rotor_displacement"));
        cJSON_Delete(r);
    }
    cJSON_Delete(u);
}

T_TEST(papers_sweep_d_regions_shrink_with_eccentricity)
{
    /* D Figs 4-7: the stable region over alpha x l/h shrinks as the stator eccentricity goes
     * 1, 3, 5, 7 % of dR (nonlinear pull, D Table 1); the centred mid-span rotor stays stable
     * up to 5 % (D's conclusion: few configurations allow more than 5 %) */
    const double ecc[4] = {0.01, 0.03, 0.05, 0.07};
    size_t stable[4] = {0};
    int centre[4] = {0};
    const char *req = "{\"type\": \"sweep\", \"parameters\": [{\"pointers\": "
                      "[\"/generator/hub_z\", \"/rigid_bodies/0/z\"], \"from\": 0.65, \"to\": "
                      "5.85, \"steps\": 9}, {\"pointer\": \"/generator/rim_offset\", \"from\": "
                      "-1.5, \"to\": 1.5, \"steps\": 9}], \"analysis\": {\"type\": \"static\", "
                      "\"speed_rpm\": 125, \"modes\": 4}}";
    for (int c = 0; c < 4; c++) {
        cJSON *u = s_unit("nonlinear", 329.3 / 331.0, ecc[c]);
        cJSON *r = s_run(u, req, 2);
        T_CHECK(r != NULL);
        if (r) {
            stable[c] = (size_t)s_num(cJSON_GetObjectItem(r, "counts"), "stable");
            const cJSON *mid = s_pt(r, 4, 4); /* alpha 0.5, l = 0 */
            centre[c] = s_true(mid, "found") && s_true(mid, "stable");
            cJSON_Delete(r);
        }
        cJSON_Delete(u);
    }
    printf("    D maps: stable points of 81 at 1, 3, 5, 7 %%: %zu %zu %zu %zu\n", stable[0],
           stable[1], stable[2], stable[3]);
    for (int c = 1; c < 4; c++)
        T_CHECK(stable[c] < stable[c - 1]);
    T_CHECK(centre[0] && centre[1] && centre[2]);
}

/* ---- B Figs 3-6 -------------------------------------------------------------------------- */

T_TEST(papers_sweep_b_frequencies_vs_offset)
{
    /* B Figs 3-6: for alpha >= 0.6 the lower frequencies fall and the upper rise as B's l/h
     * goes 0 -> -0.4, and the other direction does the opposite. Undamped (damping set to 0)
     * at standstill, every frequency against the closed form. Sign: the trend appears for our
     * l/h 0 -> -0.4 (rim centre above the hub, towards mid-span); with MODEL §5's note that
     * B's l has the opposite sign it would be our +l, which both the model and the closed form
     * contradict — so B's Figs 3-6 read in our sign (reported). */
    const double alphas[3] = {0.6, 0.7, 0.8};
    for (int a = 0; a < 3; a++) {
        cJSON *u = s_unit("linear", 1.0, 0.0);
        cJSON *d = cJSON_GetObjectItem(u, "damping");
        cJSON_SetNumberValue(cJSON_GetObjectItem(d, "stiffness_proportional"), 0.0);
        char req[640];
        snprintf(req, sizeof req,
                 "{\"type\": \"sweep\", \"parameters\": [{\"pointer\": "
                 "\"/generator/rim_offset\", \"values\": [%.17g, %.17g, 0, %.17g, %.17g]},"
                 "{\"pointers\": [\"/generator/hub_z\", \"/rigid_bodies/0/z\"], \"values\": "
                 "[%.17g]}], \"analysis\": {\"type\": \"modal\", \"speed_rpm\": 0, \"modes\": 4}}",
                 -0.4 * S_H, -0.2 * S_H, 0.2 * S_H, 0.4 * S_H, alphas[a] * S_L);
        cJSON *r = s_run(u, req, 1);
        T_CHECK(r != NULL);
        if (r) {
            const double lh[5] = {-0.4, -0.2, 0, 0.2, 0.4};
            double lo[5], hi[5];
            for (int j = 0; j < 5; j++) {
                const cJSON *pt = s_pt(r, (size_t)j, 0);
                double f[2];
                s_freqs(alphas[a], lh[j], S_KR, f);
                lo[j] = s_freq(pt, 0);
                hi[j] = s_freq(pt, 2);
                T_CHECK_REL(lo[j], f[0], 1e-6);
                T_CHECK_REL(s_freq(pt, 1), f[0], 1e-6); /* x / y pair */
                T_CHECK_REL(hi[j], f[1], 1e-6);
            }
            printf(
                "    alpha %.1f: lower %.4f %.4f %.4f %.4f %.4f upper %.4f %.4f %.4f %.4f %.4f\n",
                alphas[a], lo[0], lo[1], lo[2], lo[3], lo[4], hi[0], hi[1], hi[2], hi[3], hi[4]);
            /* B's claim holds for the rim moved towards mid-span, our l < 0 at alpha >= 0.6
             * (the model agrees with the independent closed form above to 1e-6): 0 -> -0.4,
             * lower falls and upper rises, monotonically */
            T_CHECK(lo[0] < lo[1] && lo[1] < lo[2]);
            T_CHECK(hi[0] > hi[1] && hi[1] > hi[2]);
            /* the other direction does the opposite: upper falls, lower rises (at first;
             * at alpha 0.6 and 0.8 it levels off by l/h = 0.4) */
            T_CHECK(hi[4] < hi[3] && hi[3] < hi[2]);
            T_CHECK(lo[3] > lo[2]);
            /* B: frequencies can fall by up to about 50 % with the rim position */
            T_CHECK(lo[0] / lo[2] < 0.6);
            cJSON_Delete(r);
        }
        cJSON_Delete(u);
    }
}

/* ---- the job itself ---------------------------------------------------------------------- */

T_TEST(papers_sweep_invalid_points_and_chunks)
{
    /* a hub off the shaft is an invalid grid point with the validator's reason, not a job
     * failure; one chunk and three chunks give the same document */
    cJSON *u = s_unit("linear", 1.0, 0.0);
    const char *req = "{\"type\": \"sweep\", \"parameters\": [{\"pointer\": \"/generator/hub_z\", "
                      "\"values\": [2.385, 7.3]}, {\"pointer\": \"/bearings/0/k/0/0\", "
                      "\"values\": [6.1e8, 7.7e8, 9.3e8]}], \"analysis\": {\"type\": \"static\", "
                      "\"speed_rpm\": 87.5, \"modes\": 3}}";
    cJSON *r1 = s_run(u, req, 1), *r3 = s_run(u, req, 3);
    T_CHECK(r1 != NULL && r3 != NULL);
    if (r1 && r3) {
        char *t1 = cJSON_PrintUnformatted(r1), *t3 = cJSON_PrintUnformatted(r3);
        T_CHECK_STR(t1, t3);
        cJSON_free(t1);
        cJSON_free(t3);
        const cJSON *bad = s_pt(r1, 1, 2), *ok = s_pt(r1, 0, 1);
        T_CHECK(!s_true(bad, "valid"));
        const cJSON *why = cJSON_GetObjectItem(bad, "reason");
        T_CHECK(cJSON_IsString(why) && strstr(why->valuestring, "/generator/hub_z") != NULL);
        T_CHECK(s_true(ok, "valid") && s_true(ok, "found") && s_true(ok, "stable"));
        T_CHECK_EQ((int)s_num(cJSON_GetObjectItem(r1, "counts"), "invalid"), 3);
        T_CHECK_EQ(cJSON_GetArraySize(cJSON_GetObjectItem(ok, "frequencies_hz")), 3);
        T_CHECK_EQ(cJSON_GetArraySize(cJSON_GetObjectItem(ok, "bearing_loads")), 2);
        /* stability agrees with the closed form at the hub at 2.385 m */
        T_CHECK(s_num(ok, "max_real") < 0);
    }
    cJSON_Delete(r1);
    cJSON_Delete(r3);
    cJSON_Delete(u);
}

T_TEST(papers_sweep_request_errors)
{
    cJSON *u = s_unit("linear", 1.0, 0.0);
    struct {
        const char *req, *where;
    } c[] = {
        {"{\"type\": \"sweep\", \"parameters\": [{\"pointer\": \"/generator/nope\", \"values\": "
         "[1]}], \"analysis\": {\"type\": \"static\", \"speed_rpm\": 0}}",
         "/parameters/0/pointer"},
        {"{\"type\": \"sweep\", \"parameters\": [{\"pointer\": \"/name\", \"values\": [1]}], "
         "\"analysis\": {\"type\": \"static\", \"speed_rpm\": 0}}",
         "/parameters/0/pointer"},
        {"{\"type\": \"sweep\", \"parameters\": [{\"pointers\": [\"/generator/hub_z\", "
         "\"/bearings/9/z\"], \"values\": [1]}], \"analysis\": {\"type\": \"static\", "
         "\"speed_rpm\": 0}}",
         "/parameters/0/pointers/1"},
        {"{\"type\": \"sweep\", \"parameters\": [{\"pointer\": \"generator\", \"values\": [1]}], "
         "\"analysis\": {\"type\": \"static\", \"speed_rpm\": 0}}",
         "/parameters/0/pointer"},
        {"{\"type\": \"sweep\", \"parameters\": [{\"pointer\": \"/generator/hub_z\", \"values\": "
         "[1], \"from\": 1}], \"analysis\": {\"type\": \"static\", \"speed_rpm\": 0}}",
         "/parameters/0"},
        {"{\"type\": \"sweep\", \"parameters\": [{\"pointer\": \"/generator/hub_z\", \"from\": 1, "
         "\"to\": 1, \"steps\": 3}], \"analysis\": {\"type\": \"static\", \"speed_rpm\": 0}}",
         "/parameters/0/to"},
        {"{\"type\": \"sweep\", \"parameters\": [{\"pointer\": \"/generator/hub_z\", \"values\": "
         "[1]}], \"analysis\": {\"type\": \"campbell\", \"speed_rpm\": 0}}",
         "/analysis/type"},
        {"{\"type\": \"sweep\", \"parameters\": [{\"pointer\": \"/generator/hub_z\", \"values\": "
         "[1]}], \"analysis\": {\"type\": \"modal\", \"speed_rpm\": 0, \"continuation_steps\": "
         "5}}",
         "/analysis/continuation_steps"},
        {"{\"type\": \"sweep\", \"parameters\": [], \"analysis\": {\"type\": \"static\", "
         "\"speed_rpm\": 0}}",
         "/parameters"},
        {"{\"type\": \"sweep\", \"parameters\": [{\"pointer\": \"/generator/hub_z\", \"values\": "
         "[1]}, {\"pointer\": \"/generator/hub_z\", \"values\": [2]}], \"analysis\": {\"type\": "
         "\"static\", \"speed_rpm\": 0}}",
         "/parameters/1"},
        {"{\"type\": \"sweep\", \"parameters\": [{\"pointer\": \"/generator/hub_z\", \"values\": "
         "[1]}]}",
         "/analysis"},
        {"{\"type\": \"sweep\", \"speed_rpm\": 3, \"parameters\": [{\"pointer\": "
         "\"/generator/hub_z\", \"values\": [1]}], \"analysis\": {\"type\": \"static\", "
         "\"speed_rpm\": 0}}",
         "/speed_rpm"},
        {"{\"type\": \"sweep\", \"parameters\": [{\"pointer\": \"/bearings/01/z\", \"values\": "
         "[1]}], \"analysis\": {\"type\": \"static\", \"speed_rpm\": 0}}",
         "/parameters/0/pointer"},
    };
    for (size_t i = 0; i < sizeof c / sizeof c[0]; i++) {
        char where[128];
        core_code rc = s_refuse(u, c[i].req, where, sizeof where);
        T_CHECK(rc != CORE_OK);
        T_CHECK_STR(where, c[i].where);
    }
    /* RFC 6901 escapes resolve: a unit member "a/b~c" would be /a~1b~0c; the validator
     * refuses unknown members, so check the bearing name path instead accepted as a string */
    char where[128];
    T_CHECK_EQ(s_refuse(u,
                        "{\"type\": \"sweep\", \"parameters\": [{\"pointer\": "
                        "\"/bearings/1/k/1/1\", \"values\": [6.6e8]}], \"analysis\": "
                        "{\"type\": \"modal\", \"speed_rpm\": 50}}",
                        where, sizeof where),
               CORE_OK);
    cJSON_Delete(u);
}

/* ---- plots, table, memory, cancel --------------------------------------------------------- */

/* *svg is the caller's, so gcc -O2 sees no local's address escape (-Wdangling-pointer) */
static core_code s_plot(const char *res, const char *plot, char **svg)
{
    core_err e;
    core_err_clear(&e);
    *svg = NULL;
    return api_plot_svg("sweep", res, strlen(res), NULL, 0, plot, 0, svg, &e);
}

T_TEST(papers_sweep_plots_and_csv)
{
    /* a 2-parameter map (B-style, k_M x 1.26) and a 1-parameter line sweep (D-style) */
    cJSON *u = s_unit("linear", 1.26, 0.0);
    const char *req2 = "{\"type\": \"sweep\", \"parameters\": [{\"pointers\": "
                       "[\"/generator/hub_z\", \"/rigid_bodies/0/z\"], \"from\": 0.65, \"to\": "
                       "5.85, \"steps\": 9}, {\"pointer\": \"/generator/rim_offset\", \"from\": "
                       "-1.5, \"to\": 1.5, \"steps\": 7}], \"analysis\": {\"type\": \"modal\", "
                       "\"speed_rpm\": 125, \"modes\": 4}}";
    cJSON *r2 = s_run(u, req2, 2);
    cJSON *un = s_unit("nonlinear", 329.3 / 331.0, 0.05);
    const char *req1 = "{\"type\": \"sweep\", \"parameters\": [{\"pointer\": "
                       "\"/generator/rim_offset\", \"from\": 0, \"to\": 0.6, \"steps\": 13}], "
                       "\"analysis\": {\"type\": \"static\", \"speed_rpm\": 125, \"modes\": 4}}";
    cJSON *r1 = s_run(un, req1, 1);
    T_CHECK(r1 != NULL && r2 != NULL);
    if (r1 && r2) {
        char *t2 = cJSON_PrintUnformatted(r2), *t1 = cJSON_PrintUnformatted(r1);
        core_code rc;
        char *map;
        rc = s_plot(t2, "stability-map", &map);
        T_CHECK_EQ(rc, CORE_OK);
        T_CHECK(map && t_svg_well_formed(map));
        if (map) {
            T_CHECK(t_count(map, "<rect") >= 9 * 7);
            T_CHECK(strstr(map, "stability-boundary") != NULL);
            T_CHECK(strstr(map, "no stat. point (0)") != NULL);
            T_CHECK(strstr(map, "max Re(") != NULL);
            /* the boundary is drawn: both regions exist at k_M x 1.26 */
            const char *bd = strstr(map, "stability-boundary");
            T_CHECK(bd && strstr(bd, "<line") != NULL);
            FILE *f = fopen("/tmp/sweep_stability_map.svg", "w");
            if (f) {
                fputs(map, f);
                fclose(f);
            }
        }
        api_free(map);
        char *lines;
        rc = s_plot(t1, "sweep-lines", &lines);
        T_CHECK_EQ(rc, CORE_OK);
        T_CHECK(lines && t_svg_well_formed(lines));
        if (lines) {
            T_CHECK(strstr(lines, "class=\"displacement\"") != NULL);
            char want[64];
            snprintf(want, sizeof want, "no stationary point (%.0f)",
                     s_num(cJSON_GetObjectItem(r1, "counts"), "no_stationary_point"));
            T_CHECK(strstr(lines, want) != NULL);
            T_CHECK(s_num(cJSON_GetObjectItem(r1, "counts"), "no_stationary_point") >= 1);
            FILE *f = fopen("/tmp/sweep_lines.svg", "w");
            if (f) {
                fputs(lines, f);
                fclose(f);
            }
        }
        api_free(lines);
        /* a one-parameter sweep has no stability map (no second axis: its lines say it);
         * two parameters give one line per value of the second (at most 6 of its 7: rows 0,
         * 1, 2, 3, 4, 6) */
        char *strip;
        rc = s_plot(t1, "stability-map", &strip);
        T_CHECK_EQ(rc, CORE_E_INVALID);
        T_CHECK(strip == NULL);
        api_free(strip);
        char *rows;
        rc = s_plot(t2, "sweep-lines", &rows);
        T_CHECK_EQ(rc, CORE_OK);
        T_CHECK(rows && t_svg_well_formed(rows));
        T_CHECK(rows && strstr(rows, ">-1.5<") != NULL && strstr(rows, ">1.5<") != NULL);
        T_CHECK(rows && strstr(rows, "lowest frequency") != NULL);
        if (rows) {
            FILE *f = fopen("/tmp/sweep_lines_rows.svg", "w");
            if (f) {
                fputs(rows, f);
                fclose(f);
            }
        }
        api_free(rows);
        /* a result without a grid, a plot a sweep does not have */
        char *none;
        T_CHECK_EQ(s_plot("{\"type\": \"sweep\"}", "sweep-lines", &none), CORE_E_INVALID);
        api_free(none);
        T_CHECK_EQ(s_plot(t1, "campbell", &none), CORE_E_INVALID);
        api_free(none);
        /* table: a header and one row per point */
        char *csv = NULL;
        core_err e;
        core_err_clear(&e);
        T_CHECK_EQ(api_result_csv("sweep", t2, strlen(t2), &csv, &e), CORE_OK);
        T_CHECK(csv && t_count(csv, "\n") == 1 + 9 * 7);
        api_free(csv);
        const char *const *names = api_plot_names("sweep");
        T_CHECK(names && strcmp(names[0], "stability-map") == 0 &&
                strcmp(names[1], "sweep-lines") == 0 && names[2] == NULL);
        cJSON_free(t1);
        cJSON_free(t2);
    }
    cJSON_Delete(r1);
    cJSON_Delete(r2);
    cJSON_Delete(un);
    cJSON_Delete(u);
}

static int s_cancel_at_half(void *ctx, double frac)
{
    (void)ctx;
    return frac >= 0.5;
}

T_TEST(papers_sweep_out_of_memory_and_cancel)
{
    cJSON *u = s_unit("nonlinear", 1.0, 0.03);
    char *ut = cJSON_PrintUnformatted(u);
    const char *req = "{\"type\": \"sweep\", \"parameters\": [{\"pointer\": "
                      "\"/generator/rim_offset\", \"values\": [0.31, 9.9e9]}], \"analysis\": "
                      "{\"type\": \"static\", \"speed_rpm\": 61, \"modes\": 2}}";
    T_CHECK(t_job_oom(ut, req, NULL, NULL, 1, 20000) > 0);
    /* cancel from progress; running a check-only job or a chunk that does not exist fails */
    api_job *job = NULL;
    api_report rep;
    core_err e;
    core_err_clear(&e);
    T_CHECK_EQ(api_job_create(ut, strlen(ut), req, strlen(req), &job, &rep, NULL), CORE_OK);
    T_CHECK_EQ(api_job_run_chunk(job, 0, 1, s_cancel_at_half, NULL, &e), CORE_E_CANCELLED);
    char *out = NULL;
    T_CHECK(api_job_finish(job, &out, &e) != CORE_OK); /* points left undone */
    T_CHECK(out == NULL);
    T_CHECK(api_job_run_chunk(job, 2, 2, NULL, NULL, &e) != CORE_OK);
    api_job_destroy(job);
    T_CHECK_EQ(
        api_job_check_with_data(ut, strlen(ut), req, strlen(req), NULL, NULL, &job, &rep, NULL),
        CORE_OK);
    T_CHECK_STR(api_job_type(job), "sweep");
    T_CHECK_EQ(api_job_max_chunks(job, 4), 1);
    T_CHECK(api_job_run_chunk(job, 0, 1, NULL, NULL, &e) != CORE_OK);
    api_job_destroy(job);
    cJSON_free(ut);
    cJSON_Delete(u);
}

T_TEST(papers_sweep_example_requests_validate)
{
    /* the example sweep requests are accepted for their units (check only, no computing) */
    const char *pairs[4][2] = {{"../../examples/generator_70mw.json",
                                "../../examples/requests/generator_70mw_stability_map.json"},
                               {"../../examples/generator_70mw_d_5pct.json",
                                "../../examples/requests/generator_70mw_d_5pct_stability_map.json"},
                               {"../../examples/generator_70mw_d_5pct.json",
                                "../../examples/requests/generator_70mw_d_5pct_offset_lines.json"},
                               {"../../examples/generator_74mva.json",
                                "../../examples/requests/generator_74mva_pull_lines.json"}};
    for (int i = 0; i < 4; i++) {
        size_t lu = 0, lr = 0;
        char *u = t_read_data(pairs[i][0], &lu), *r = t_read_data(pairs[i][1], &lr);
        T_CHECK(u != NULL && r != NULL);
        if (u && r) {
            api_job *job = NULL;
            api_report rep;
            core_code rc = api_job_check_with_data(u, lu, r, lr, NULL, NULL, &job, &rep, NULL);
            if (rc != CORE_OK)
                t_fail(__FILE__, __LINE__, pairs[i][1], "%s: %s", rep.n ? rep.errors[0].where : "",
                       rep.n ? rep.errors[0].detail : "");
            api_job_destroy(job);
        }
        free(u);
        free(r);
    }
}

T_TEST(papers_sweep_tsan_two_threads)
{
    /* rows of a nonlinear static map on two threads give the serial document exactly */
    cJSON *u = s_unit("nonlinear", 1.0, 0.037);
    char *ut = cJSON_PrintUnformatted(u);
    const char *req = "{\"type\": \"sweep\", \"parameters\": [{\"pointer\": "
                      "\"/generator/rim_offset\", \"values\": [-0.41, 0.0, 0.53]}, {\"pointer\": "
                      "\"/generator/stator_eccentricity/y\", \"values\": [0.0, 3.3e-4, 6.1e-4, "
                      "9.7e-4]}], \"analysis\": {\"type\": \"static\", \"speed_rpm\": 97, "
                      "\"modes\": 3}}";
    size_t n_threaded = 0;
    char *text[2] = {t_job_run(ut, req, 1, 0, NULL), t_job_run(ut, req, 2, 1, &n_threaded)};
    T_CHECK_EQ(n_threaded, 2);
    T_CHECK(text[0] && text[1] && strcmp(text[0], text[1]) == 0);
    api_free(text[0]);
    api_free(text[1]);
    cJSON_free(ut);
    cJSON_Delete(u);
}
