/* tests/api/test_paper_e.c — paper E (74 MVA generator, Table 3) through api_job: Campbell
 * diagrams of the four (kR, kT) load cases of E Table 3 (E Figs 5–6).
 *
 * Independent reference: at standstill the unit is the 4-DOF model of MODEL §2 (rigid rotor on
 * a massless Euler–Bernoulli shaft, bearings k1, k2), whose hub stiffness is the inverse of the
 * closed-form flexibility; paper E's pull acts on x, y only (rim height 0, offset 0:
 * K_M = [[kR, kT], [-kT, kR]], MODEL §5) and C = gamma K_struct (E: gamma = 0.011). The test
 * builds that 8x8 state matrix itself and solves it with LAPACK, then checks paper E's claims:
 * with kT != 0 frequencies and damping ratios split into four distinct values at zero speed;
 * the time-dependent cases (2), (4) have higher frequencies and lower stability than the
 * stationary ones (1), (3). */
#include <lapacke.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <cjson/cJSON.h>

#include "api/job.h"
#include "tests/t.h"

/* examples/generator_74mva.json (paper E Table 2) */
static const double E_L = 3.0, E_ALPHA = 0.7, E_D = 0.599959, E_E = 2.0e11, E_K = 2.0e8;
static const double E_PI = 3.14159265358979323846;
static const double E_M = 103000, E_JT = 0.4e6, E_GAMMA = 0.011;

/* E Table 3: (kR, kT) in N/m */
static const double E_CASES[4][2] = {{160e6, 0}, {94.8e6, 31.7e6}, {137.5e6, 0}, {85.9e6, 26.9e6}};

static char *read_example(void)
{
    char path[512];
    snprintf(path, sizeof path, "%s/examples/generator_74mva.json", t_srcdir());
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

/* The example with the pull of one Table 3 case; caller frees with cJSON_free. */
static char *unit_for_case(const char *example, double kr, double kt)
{
    cJSON *u = cJSON_Parse(example);
    cJSON *mp = cJSON_GetObjectItemCaseSensitive(cJSON_GetObjectItemCaseSensitive(u, "generator"),
                                                 "magnetic_pull");
    cJSON_SetNumberValue(cJSON_GetObjectItemCaseSensitive(mp, "k_radial"), kr);
    cJSON_SetNumberValue(cJSON_GetObjectItemCaseSensitive(mp, "k_tangential"), kt);
    char *s = cJSON_PrintUnformatted(u);
    cJSON_Delete(u);
    return s;
}

/* The four lowest damped modes at 0 rpm of the closed-form 4-DOF model: f (Hz), zeta, sorted
 * by frequency. Returns the number of modes found. */
static int reference_modes(double kr, double kt, double f[4], double zeta[4])
{
    double second_moment = E_PI * pow(E_D, 4) / 64.0, EI = E_E * second_moment;
    double a = E_ALPHA, b = 1.0 - a, L = E_L;
    double A = L * L * L * a * a * b * b / (3 * EI) + a * a / E_K + b * b / E_K;
    double B = L * L * a * b * (a - b) / (3 * EI) - (a / E_K - b / E_K) / L;
    double C = L * (1 - 3 * a * b) / (3 * EI) + (1 / E_K + 1 / E_K) / (L * L);
    /* F = [[A,0,0,-B],[0,A,B,0],[0,B,C,0],[-B,0,0,C]]: two 2x2 blocks, inverted by hand */
    double det = A * C - B * B;
    double K[16] = {0}; /* column-major hub stiffness */
    /* (x, ry) block [[A, -B], [-B, C]]^-1 and (y, rx) block [[A, B], [B, C]]^-1 */
    K[0 + 0 * 4] = C / det, K[0 + 3 * 4] = B / det, K[3 + 0 * 4] = B / det, K[3 + 3 * 4] = A / det;
    K[1 + 1 * 4] = C / det, K[1 + 2 * 4] = -B / det, K[2 + 1 * 4] = -B / det,
              K[2 + 2 * 4] = A / det;
    double m[4] = {E_M, E_M, E_JT, E_JT};
    double S[64] = {0}; /* state matrix [[0, I], [-M^-1 (K - K_M), -M^-1 gamma K]] */
    for (int i = 0; i < 4; i++) {
        S[i + (4 + i) * 8] = 1.0;
        for (int j = 0; j < 4; j++) {
            double kij = K[i + j * 4], km = 0;
            if (i < 2 && j < 2)
                km = (i == j) ? kr : (i == 0 ? kt : -kt);
            S[(4 + i) + j * 8] = -(kij - km) / m[i];
            S[(4 + i) + (4 + j) * 8] = -E_GAMMA * kij / m[i];
        }
    }
    double wr[8], wi[8], vl[1], vr[1];
    if (LAPACKE_dgeev(LAPACK_COL_MAJOR, 'N', 'N', 8, S, 8, wr, wi, vl, 1, vr, 1) != 0)
        return 0;
    int n = 0;
    for (int i = 0; i < 8 && n < 4; i++) {
        if (wi[i] > 0) {
            double mag = hypot(wr[i], wi[i]);
            f[n] = wi[i] / (2 * E_PI);
            zeta[n] = -wr[i] / mag;
            n++;
        }
    }
    for (int i = 1; i < n; i++) /* insertion sort by frequency */
        for (int j = i; j > 0 && f[j] < f[j - 1]; j--) {
            double t = f[j];
            f[j] = f[j - 1], f[j - 1] = t;
            t = zeta[j];
            zeta[j] = zeta[j - 1], zeta[j - 1] = t;
        }
    return n;
}

/* Result document of unit and req through api_job (one chunk); NULL on failure. */
static cJSON *job_doc(const char *unit, const char *req)
{
    api_job *job = NULL;
    api_report rep;
    char *res = NULL;
    core_err e;
    core_err_clear(&e);
    cJSON *doc = NULL;
    if (unit && api_job_create(unit, strlen(unit), req, strlen(req), &job, &rep, NULL) == CORE_OK &&
        api_job_run_chunk(job, 0, 1, NULL, NULL, &e) == CORE_OK &&
        api_job_finish(job, &res, &e) == CORE_OK)
        doc = cJSON_Parse(res);
    api_free(res);
    api_job_destroy(job);
    return doc;
}

/* Campbell 0 … 500 rpm (E Figs 5–6) of one case through api_job; returns the result. */
static cJSON *campbell_case(const char *example, double kr, double kt)
{
    static const char req[] =
        "{\"type\":\"campbell\",\"speed_rpm\":{\"from\":0,\"to\":500,\"steps\":11},\"modes\":4}";
    char *unit = unit_for_case(example, kr, kt);
    cJSON *doc = job_doc(unit, req);
    cJSON_free(unit);
    return doc;
}

static double at(const cJSON *doc, int mode, const char *what, int speed)
{
    const cJSON *m = cJSON_GetArrayItem(cJSON_GetObjectItemCaseSensitive(doc, "modes"), mode);
    const cJSON *v = cJSON_GetArrayItem(cJSON_GetObjectItemCaseSensitive(m, what), speed);
    return cJSON_IsNumber(v) ? v->valuedouble : NAN;
}

T_TEST(paper_e_table3_cases)
{
    char *example = read_example();
    T_CHECK(example != NULL);
    if (!example)
        return;
    cJSON *doc[4];
    for (int c = 0; c < 4; c++) {
        doc[c] = campbell_case(example, E_CASES[c][0], E_CASES[c][1]);
        T_CHECK(doc[c] != NULL);
    }
    for (int c = 0; c < 4; c++) {
        if (!doc[c])
            goto out;
        /* 0 rpm against the independent 4-DOF state matrix */
        double f[4], z[4];
        T_CHECK_EQ(reference_modes(E_CASES[c][0], E_CASES[c][1], f, z), 4);
        for (int i = 0; i < 4; i++) {
            T_CHECK_REL(at(doc[c], i, "freq_hz", 0), f[i], 1e-7);
            T_CHECK_REL(at(doc[c], i, "damping_ratio", 0), z[i], 1e-6);
        }
    }
    for (int c = 0; c < 4; c++) {
        /* E: with kT != 0 four distinct frequencies and damping ratios at zero speed; the
         * stationary cases (kT = 0) keep degenerate forward/backward pairs */
        int distinct = 1, pairs = 1;
        for (int i = 0; i + 1 < 4; i++) {
            double fa = at(doc[c], i, "freq_hz", 0), fb = at(doc[c], i + 1, "freq_hz", 0);
            double za = at(doc[c], i, "damping_ratio", 0),
                   zb = at(doc[c], i + 1, "damping_ratio", 0);
            if (fabs(fb - fa) < 1e-4 * fa || fabs(zb - za) < 1e-4 * fabs(za))
                distinct = 0;
        }
        for (int i = 0; i < 4; i += 2)
            if (fabs(at(doc[c], i + 1, "freq_hz", 0) - at(doc[c], i, "freq_hz", 0)) >
                1e-9 * at(doc[c], i, "freq_hz", 0))
                pairs = 0;
        if (E_CASES[c][1] != 0)
            T_CHECK(distinct);
        else
            T_CHECK(pairs);
    }
    /* E: "the eigenfrequencies have increased for the time-dependent simulations" and "the
     * stability of the rotor system has decreased": (2) vs (1), (4) vs (3), at every speed —
     * each pair's mean frequency higher, the least damped mode less damped. */
    for (int c = 1; c < 4; c += 2) {
        int higher = 1, less_stable = 1;
        for (int s = 0; s < 11; s++) {
            for (int i = 0; i < 4; i += 2) {
                double td = at(doc[c], i, "freq_hz", s) + at(doc[c], i + 1, "freq_hz", s);
                double st = at(doc[c - 1], i, "freq_hz", s) + at(doc[c - 1], i + 1, "freq_hz", s);
                if (!(td > st))
                    higher = 0;
            }
            double zt = INFINITY, zs = INFINITY;
            for (int i = 0; i < 4; i++) {
                zt = fmin(zt, at(doc[c], i, "damping_ratio", s));
                zs = fmin(zs, at(doc[c - 1], i, "damping_ratio", s));
            }
            if (!(zt < zs))
                less_stable = 0;
        }
        T_CHECK(higher);
        T_CHECK(less_stable);
    }
out:
    for (int c = 0; c < 4; c++)
        cJSON_Delete(doc[c]);
    free(example);
}

/* Issue 16 item 1 on E's own unit: a 2 mm stator eccentricity (9 % of the 22 mm air gap) with
 * the linear pull of case (4). The static hub offset is 0.79 mm; the transient from rest (the
 * unbalance orbit on top) must circle that point, not the origin: the mean of its time series
 * over whole revolutions equals the static solution to 1e-6 (it was 0.016 mm about the origin,
 * the same for 0 and 2 mm, before the linear pull's constant force reached time simulations). */
static const double *hub_xy(const cJSON *nodes, int node, double xy[2])
{
    const cJSON *n;
    cJSON_ArrayForEach(n, nodes)
    {
        const cJSON *ix = cJSON_GetObjectItemCaseSensitive(n, "index");
        if (cJSON_IsNumber(ix) && ix->valueint == node) {
            xy[0] = cJSON_GetObjectItemCaseSensitive(n, "x")->valuedouble;
            xy[1] = cJSON_GetObjectItemCaseSensitive(n, "y")->valuedouble;
            return xy;
        }
    }
    return NULL;
}

T_TEST(paper_e_stator_eccentricity_transient_mean)
{
    char *example = read_example();
    cJSON *u = example ? cJSON_Parse(example) : NULL;
    const cJSON *se = cJSON_GetObjectItemCaseSensitive(
        cJSON_GetObjectItemCaseSensitive(u, "generator"), "stator_eccentricity");
    cJSON_SetNumberValue(cJSON_GetObjectItemCaseSensitive(se, "x"), 0.002);
    char *unit = u ? cJSON_PrintUnformatted(u) : NULL;
    cJSON *st = job_doc(unit, "{\"type\": \"static\", \"speed_rpm\": 257, \"modes\": 4}");
    cJSON *tr = job_doc(unit, "{\"type\": \"transient\", \"speed_rpm\": 257, \"revolutions\": 200,"
                              " \"initial\": \"rest\", \"points\": [\"generator rotor\"],"
                              " \"output_points\": 400}");
    T_CHECK(st && tr);
    const cJSON *pts =
        cJSON_GetObjectItemCaseSensitive(cJSON_GetObjectItemCaseSensitive(tr, "series"), "points");
    const cJSON *p0 = cJSON_GetArrayItem(pts, 0);
    const cJSON *xs = cJSON_GetObjectItemCaseSensitive(p0, "x");
    const cJSON *ys = cJSON_GetObjectItemCaseSensitive(p0, "y");
    const cJSON *nd = cJSON_GetObjectItemCaseSensitive(p0, "node");
    double s[2];
    int n = cJSON_GetArraySize(xs);
    if (st && tr && n > 2 && cJSON_IsNumber(nd) &&
        hub_xy(cJSON_GetObjectItemCaseSensitive(st, "nodes"), nd->valueint, s)) {
        double mx = 0, my = 0;
        for (int k = 0; k + 1 < n; k++) {
            mx += cJSON_GetArrayItem(xs, k)->valuedouble / (n - 1);
            my += cJSON_GetArrayItem(ys, k)->valuedouble / (n - 1);
        }
        T_CHECK_REL(hypot(s[0], s[1]), 0.79e-3, 0.01); /* the static offset */
        T_CHECK(hypot(mx - s[0], my - s[1]) < 1e-6 * hypot(s[0], s[1]));
        printf("note E 2 mm stator eccentricity: transient mean (%.4f, %.4f) mm, static (%.4f, "
               "%.4f) mm\n",
               1e3 * mx, 1e3 * my, 1e3 * s[0], 1e3 * s[1]);
    } else {
        T_CHECK(0);
    }
    cJSON_Delete(tr);
    cJSON_Delete(st);
    cJSON_free(unit);
    cJSON_Delete(u);
    free(example);
}
