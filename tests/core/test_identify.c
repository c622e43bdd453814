/* tests/core/test_identify.c — bearing k, c identification (core/identify.h; paper C eqs 1–6,
 * MODEL §9). Synthetic records of a known isotropic bearing f = k u + c u' (C eq 1 with
 * k_xx = k_yy, no cross terms) at Porjus speed (C: 83.3 rpm); the orbit has a static part,
 * 1x, a sub-synchronous (vortex-rope-like) and a 2.7x component, so rows one revolution apart
 * differ. Velocity is analytic where exactness is tested. */
#include <math.h>
#include <stdint.h>
#include <stdlib.h>

#include "core/filter.h"
#include "core/identify.h"
#include "core/mem.h"
#include "tests/t.h"

static const double tpi = 6.283185307179586477;
static const double k_true = 6.37e8, c_true = 2.93e7;

typedef struct rec {
    size_t n;
    double *fx, *fy, *ux, *uy, *vx, *vy;
} rec;

static void rec_free(rec *r)
{
    free(r->fx);
    free(r->fy);
    free(r->ux);
    free(r->uy);
    free(r->vx);
    free(r->vy);
}

static int rec_alloc(rec *r, size_t n)
{
    r->n = n;
    r->fx = malloc(n * sizeof(double));
    r->fy = malloc(n * sizeof(double));
    r->ux = malloc(n * sizeof(double));
    r->uy = malloc(n * sizeof(double));
    r->vx = malloc(n * sizeof(double));
    r->vy = malloc(n * sizeof(double));
    return r->fx && r->fy && r->ux && r->uy && r->vx && r->vy;
}

/* Orbit sum_j a_j (cos, sin)(w_j t + p_j) (+ static part) and its exact derivative. */
static void make_orbit(rec *r, double fs, double omega, int synchronous_only)
{
    const double a[3] = {6.3e-5, 2.1e-5, 0.9e-5}, m[3] = {1.0, 0.31, 2.7}, p[3] = {0.3, 1.1, 2.9};
    size_t nc = synchronous_only ? 1 : 3;
    for (size_t i = 0; i < r->n; i++) {
        double t = (double)i / fs;
        double ux = 1.2e-4, uy = -0.7e-4, vx = 0.0, vy = 0.0;
        for (size_t j = 0; j < nc; j++) {
            double w = m[j] * omega, ph = w * t + p[j];
            double ay = j == 1 ? 0.8 * a[j] : a[j]; /* elliptic sub-synchronous part */
            ux += a[j] * cos(ph);
            uy += ay * sin(ph);
            vx += -a[j] * w * sin(ph);
            vy += ay * w * cos(ph);
        }
        r->ux[i] = ux;
        r->uy[i] = uy;
        r->vx[i] = vx;
        r->vy[i] = vy;
        r->fx[i] = k_true * ux + c_true * vx;
        r->fy[i] = k_true * uy + c_true * vy;
    }
}

/* Eigenvalues of a symmetric 3x3 matrix by the trigonometric closed form (Smith, CACM 4, 1961),
 * for an independent condition number: cond(A) = sqrt(lmax / lmin) of A^T A. */
static void sym3_eig(const double s[3][3], double *lmin, double *lmax)
{
    double p1 = s[0][1] * s[0][1] + s[0][2] * s[0][2] + s[1][2] * s[1][2];
    double q = (s[0][0] + s[1][1] + s[2][2]) / 3.0;
    double p2 = (s[0][0] - q) * (s[0][0] - q) + (s[1][1] - q) * (s[1][1] - q) +
                (s[2][2] - q) * (s[2][2] - q) + 2.0 * p1;
    double p = sqrt(p2 / 6.0), b[3][3];
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++)
            b[i][j] = (s[i][j] - (i == j ? q : 0.0)) / p;
    double detb = b[0][0] * (b[1][1] * b[2][2] - b[1][2] * b[2][1]) -
                  b[0][1] * (b[1][0] * b[2][2] - b[1][2] * b[2][0]) +
                  b[0][2] * (b[1][0] * b[2][1] - b[1][1] * b[2][0]);
    double r = fmax(-1.0, fmin(1.0, detb / 2.0));
    double phi = acos(r) / 3.0;
    *lmax = q + 2.0 * p * cos(phi);
    *lmin = q + 2.0 * p * cos(phi + tpi / 3.0);
}

T_TEST(identify_noise_free_recovers_k_c)
{
    const double fs = 200.0, omega = tpi * 83.3 / 60.0;
    rec r;
    core_identify_params p;
    core_identify_params_init(&p);
    T_CHECK_EQ(p.n_rows, 3);
    p.samples_per_rev = fs * tpi / omega; /* 144.06: rows round to the nearest sample */
    size_t n = 4500;
    size_t ns = core_identify_n_sets(n, &p);
    core_identify_set *sets = malloc(ns * sizeof *sets);
    core_identify_ws *ws = core_identify_ws_create(3, ns, NULL);
    int ok = rec_alloc(&r, n) && sets && ws;
    T_CHECK(ok);
    if (!ok)
        goto out;
    T_CHECK_EQ(ns, n - 1 - (size_t)llround(2.0 * p.samples_per_rev) + 1);
    make_orbit(&r, fs, omega, 0);
    size_t got = 0;
    T_CHECK_EQ(
        core_identify_run(r.fx, r.fy, r.ux, r.uy, r.vx, r.vy, n, &p, ws, sets, ns, &got, NULL),
        CORE_OK);
    T_CHECK_EQ(got, ns);
    double worst = 0.0;
    size_t acc = 0;
    for (size_t i = 0; i < got; i++) {
        if (sets[i].status != CORE_IDENTIFY_ACCEPTED)
            continue;
        acc++;
        worst = fmax(worst, fmax(fabs(sets[i].k / k_true - 1.0), fabs(sets[i].c / c_true - 1.0)));
    }
    T_CHECK(acc > got / 2);
    T_CHECK(worst < 1e-6);
    core_identify_summary sum;
    T_CHECK_EQ(core_identify_summarize(sets, got, ws, &sum, NULL), CORE_OK);
    T_CHECK_REL(sum.k, k_true, 1e-6);
    T_CHECK_REL(sum.c, c_true, 1e-6);
    T_CHECK(sum.k_iqr < 1e-6 * k_true);
    T_CHECK_EQ(sum.n_accepted, acc);
    T_CHECK_REL(sum.accepted_fraction, (double)acc / (double)got, 1e-15);

    /* Independent condition number of set 1234's column-scaled R. */
    size_t s0 = 1234;
    double a[3][3], ata[3][3] = {{0}}, nrm[3] = {0, 0, 0};
    for (size_t j = 0; j < 3; j++) {
        size_t q = s0 + (size_t)llround((double)j * p.samples_per_rev);
        a[j][0] = r.ux[q] * r.ux[q] + r.uy[q] * r.uy[q];
        a[j][1] = r.vx[q] * r.vx[q] + r.vy[q] * r.vy[q];
        a[j][2] = 2.0 * (r.ux[q] * r.vx[q] + r.uy[q] * r.vy[q]);
        for (size_t c = 0; c < 3; c++)
            nrm[c] += a[j][c] * a[j][c];
    }
    for (size_t i = 0; i < 3; i++)
        for (size_t j = 0; j < 3; j++)
            for (size_t m = 0; m < 3; m++)
                ata[i][j] += a[m][i] * a[m][j] / sqrt(nrm[i] * nrm[j]);
    double lmin, lmax;
    sym3_eig(ata, &lmin, &lmax);
    T_CHECK_REL(sets[s0].cond, sqrt(lmax / lmin), 1e-6);
    T_CHECK_EQ(sets[s0].sample, s0);
    T_CHECK_REL(sets[s0].phase, tpi * fmod(1234.0, p.samples_per_rev) / p.samples_per_rev, 1e-14);
    T_CHECK_REL(sets[s0].alpha, atan2(r.uy[s0], r.ux[s0]), 1e-15);

    /* A threshold just below a set's condition number rejects it. */
    core_identify_params p2 = p;
    p2.cond_max = sets[s0].cond * (1.0 - 1e-9);
    p2.stride = 617;
    size_t ns2 = core_identify_n_sets(n, &p2), got2 = 0;
    T_CHECK_EQ(ns2, (n - 1 - (size_t)llround(2.0 * p.samples_per_rev)) / 617 + 1);
    T_CHECK_EQ(
        core_identify_run(r.fx, r.fy, r.ux, r.uy, r.vx, r.vy, n, &p2, ws, sets, ns, &got2, NULL),
        CORE_OK);
    T_CHECK_EQ(got2, ns2);
    T_CHECK_EQ(sets[2].sample, 1234);
    T_CHECK_EQ(sets[2].status, CORE_IDENTIFY_ILL_CONDITIONED);

    /* Polar data in 2.5 degree bins (C Figs 8–9): every bin holds the true k and c. */
    T_CHECK_EQ(
        core_identify_run(r.fx, r.fy, r.ux, r.uy, r.vx, r.vy, n, &p, ws, sets, ns, &got, NULL),
        CORE_OK);
    double km[144], cm[144];
    size_t cnt[144], tot = 0;
    T_CHECK_EQ(core_identify_polar(sets, got, 144, km, cm, cnt, NULL), CORE_OK);
    double pw = 0.0;
    for (size_t b = 0; b < 144; b++) {
        tot += cnt[b];
        if (cnt[b])
            pw = fmax(pw, fmax(fabs(km[b] / k_true - 1.0), fabs(cm[b] / c_true - 1.0)));
        else
            T_CHECK(isnan(km[b]) && isnan(cm[b]));
    }
    T_CHECK_EQ(tot, acc);
    T_CHECK(pw < 1e-6);
out:
    rec_free(&r);
    free(sets);
    core_identify_ws_destroy(ws);
}

/* Noise on force and displacement (1 % of the dynamic amplitudes), velocity from the 8 Hz
 * zero-phase low-passed displacement by central differences (as C); medians within a few %. */
T_TEST(identify_noisy_with_derived_velocity)
{
    const double fs = 200.0, omega = tpi * 83.3 / 60.0;
    const size_t n = 12000;
    rec r;
    core_identify_params p;
    core_identify_params_init(&p);
    p.samples_per_rev = fs * tpi / omega;
    p.n_rows = 5;
    p.cond_max = 300.0;
    p.stride = 3;
    size_t ns = core_identify_n_sets(n, &p);
    core_identify_set *sets = malloc(ns * sizeof *sets);
    core_identify_ws *ws = core_identify_ws_create(5, ns, NULL);
    core_filter *lp = core_filter_lowpass_create(4, 8.0, fs, NULL);
    core_filter_ws *fws = lp ? core_filter_ws_create(lp, n, NULL) : NULL;
    int ok = rec_alloc(&r, n) && sets && ws && lp && fws;
    T_CHECK(ok);
    if (!ok)
        goto out;
    make_orbit(&r, fs, omega, 0);
    uint64_t st = 0x2545F4914F6CDD1DULL;
    for (size_t i = 0; i < n; i++) {
        double g[4];
        for (size_t j = 0; j < 4; j++) {
            /* Sum of 12 uniforms - 6: unit-variance near-Gaussian (independent source). */
            double s = -6.0;
            for (int m = 0; m < 12; m++) {
                st = st * 6364136223846793005ULL + 1442695040888963407ULL;
                s += (double)(st >> 11) / 9007199254740992.0;
            }
            g[j] = s;
        }
        r.ux[i] += 6.3e-7 * g[0];
        r.uy[i] += 6.3e-7 * g[1];
        r.fx[i] += 0.01 * k_true * 6.3e-5 * g[2];
        r.fy[i] += 0.01 * k_true * 6.3e-5 * g[3];
    }
    T_CHECK_EQ(core_filter_filtfilt(lp, r.ux, n, r.ux, fws, NULL), CORE_OK);
    T_CHECK_EQ(core_filter_filtfilt(lp, r.uy, n, r.uy, fws, NULL), CORE_OK);
    T_CHECK_EQ(core_filter_filtfilt(lp, r.fx, n, r.fx, fws, NULL), CORE_OK);
    T_CHECK_EQ(core_filter_filtfilt(lp, r.fy, n, r.fy, fws, NULL), CORE_OK);
    T_CHECK_EQ(core_identify_velocity(r.ux, n, fs, r.vx, NULL), CORE_OK);
    T_CHECK_EQ(core_identify_velocity(r.uy, n, fs, r.vy, NULL), CORE_OK);
    size_t got = 0;
    T_CHECK_EQ(
        core_identify_run(r.fx, r.fy, r.ux, r.uy, r.vx, r.vy, n, &p, ws, sets, ns, &got, NULL),
        CORE_OK);
    core_identify_summary sum;
    T_CHECK_EQ(core_identify_summarize(sets, got, ws, &sum, NULL), CORE_OK);
    T_CHECK_REL(sum.k, k_true, 0.03);
    T_CHECK_REL(sum.c, c_true, 0.05);
    T_CHECK(sum.accepted_fraction > 0.2);
out:
    rec_free(&r);
    free(sets);
    core_identify_ws_destroy(ws);
    core_filter_ws_destroy(fws);
    core_filter_destroy(lp);
}

/* A purely synchronous orbit with a whole number of samples per revolution repeats every row:
 * R has rank 1, every set is ill-conditioned and discarded (C Fig 7), and the summary says so. */
T_TEST(identify_rejects_ill_conditioned_sets)
{
    const double fs = 144.0, omega = tpi; /* 1 rev/s: exactly 144 samples per revolution */
    const size_t n = 600;
    rec r;
    core_identify_params p;
    core_identify_params_init(&p);
    p.samples_per_rev = 144.0;
    size_t ns = core_identify_n_sets(n, &p), got = 0;
    core_identify_set *sets = malloc(ns * sizeof *sets);
    core_identify_ws *ws = core_identify_ws_create(3, ns, NULL);
    int ok = rec_alloc(&r, n) && sets && ws;
    T_CHECK(ok);
    if (!ok)
        goto out;
    make_orbit(&r, fs, omega, 1);
    T_CHECK_EQ(
        core_identify_run(r.fx, r.fy, r.ux, r.uy, r.vx, r.vy, n, &p, ws, sets, ns, &got, NULL),
        CORE_OK);
    size_t bad = 0;
    for (size_t i = 0; i < got; i++)
        bad += sets[i].status == CORE_IDENTIFY_ILL_CONDITIONED && isnan(sets[i].k) &&
               (sets[i].cond > 1e8 || isinf(sets[i].cond));
    T_CHECK_EQ(bad, got);
    core_identify_summary sum;
    core_err e;
    core_err_clear(&e);
    T_CHECK_EQ(core_identify_summarize(sets, got, ws, &sum, &e), CORE_E_SINGULAR);
    T_CHECK_EQ(sum.n_accepted, 0);
    T_CHECK(isnan(sum.k));
out:
    rec_free(&r);
    free(sets);
    core_identify_ws_destroy(ws);
}

/* Central differences: exact for quadratics (ends included); on a sine the interior reads
 * A w cos(w t) sin(w h) / (w h) exactly. */
T_TEST(identify_velocity_differences)
{
    const double fs = 173.0, h = 1.0 / fs;
    double u[50], v[50];
    for (size_t i = 0; i < 50; i++) {
        double t = (double)i * h;
        u[i] = 2.3e-4 - 1.7e-3 * t + 4.1e-2 * t * t;
    }
    T_CHECK_EQ(core_identify_velocity(u, 50, fs, v, NULL), CORE_OK);
    for (size_t i = 0; i < 50; i++)
        T_CHECK_ABS(v[i], -1.7e-3 + 8.2e-2 * (double)i * h, 1e-15);
    const double w = tpi * 2.08, a = 7.7e-5;
    for (size_t i = 0; i < 50; i++)
        u[i] = a * sin(w * (double)i * h + 0.4);
    T_CHECK_EQ(core_identify_velocity(u, 50, fs, v, NULL), CORE_OK);
    for (size_t i = 1; i < 49; i++)
        T_CHECK_REL(v[i], a * w * cos(w * (double)i * h + 0.4) * sin(w * h) / (w * h), 1e-9);
}

T_TEST(identify_errors)
{
    core_err e;
    double x[400];
    for (size_t i = 0; i < 400; i++)
        x[i] = 1e-5 * sin(0.05 * (double)i) + 1e-6 * cos(0.013 * (double)i);
    core_err_clear(&e);
    T_CHECK(core_identify_ws_create(2, 10, &e) == NULL);
    T_CHECK_EQ(e.code, CORE_E_INVALID);
    core_identify_ws *ws = core_identify_ws_create(3, 400, NULL);
    T_CHECK(ws != NULL);
    if (!ws)
        return;
    core_identify_set sets[400];
    size_t got = 0;
    core_identify_params p;
    core_identify_params_init(&p);
    core_err_clear(&e); /* samples per revolution not set */
    T_CHECK_EQ(core_identify_run(x, x, x, x, x, x, 400, &p, ws, sets, 400, &got, &e),
               CORE_E_INVALID);
    T_CHECK_EQ(core_identify_n_sets(400, &p), 0);
    p.samples_per_rev = 250.0;
    core_err_clear(&e); /* two revolutions need 501 samples */
    T_CHECK_EQ(core_identify_run(x, x, x, x, x, x, 400, &p, ws, sets, 400, &got, &e), CORE_E_DIM);
    p.samples_per_rev = 100.0;
    core_err_clear(&e);
    T_CHECK_EQ(core_identify_run(x, x, x, x, x, x, 400, &p, ws, sets, 10, &got, &e), CORE_E_DIM);
    p.n_rows = 4;
    core_err_clear(&e);
    T_CHECK_EQ(core_identify_run(x, x, x, x, x, x, 400, &p, ws, sets, 400, &got, &e),
               CORE_E_INVALID);
    p.n_rows = 3;
    x[377] = NAN;
    core_err_clear(&e);
    T_CHECK_EQ(core_identify_run(x, x, x, x, x, x, 400, &p, ws, sets, 400, &got, &e),
               CORE_E_NONFINITE);
    core_identify_summary sum;
    core_err_clear(&e);
    T_CHECK_EQ(core_identify_summarize(sets, 401, ws, &sum, &e), CORE_E_DIM);
    core_err_clear(&e);
    T_CHECK_EQ(core_identify_polar(sets, 3, 0, x, x, NULL, &e), CORE_E_INVALID);
    double v[4];
    core_err_clear(&e);
    T_CHECK_EQ(core_identify_velocity(x, 2, 100.0, v, &e), CORE_E_DIM);
    core_err_clear(&e);
    T_CHECK_EQ(core_identify_velocity(x, 4, 0.0, v, &e), CORE_E_INVALID); /* zero sample rate */
    core_err_clear(&e);
    T_CHECK_EQ(core_identify_velocity(x + 375, 4, 100.0, v, &e), CORE_E_NONFINITE);
    core_identify_ws_destroy(ws);
}

T_TEST(identify_oom)
{
    int ok = 0;
    for (long n = 1; n < 20 && !ok; n++) {
        core_fault_arm(n);
        core_err e;
        core_err_clear(&e);
        core_identify_ws *ws = core_identify_ws_create(4, 100, &e);
        int hit = core_fault_hit();
        core_fault_arm(0);
        if (hit) {
            T_CHECK(ws == NULL);
            T_CHECK_EQ(e.code, CORE_E_NOMEM);
        } else {
            T_CHECK(ws != NULL);
            ok = 1;
        }
        core_identify_ws_destroy(ws);
    }
    T_CHECK(ok);
}
