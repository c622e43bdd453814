/* tests/core/test_lsq.c — Levenberg–Marquardt (core/lsq.h).
 * References: a linear least-squares problem solved independently by LAPACK dgels (QR), with
 * which a Gauss–Newton first step (lambda0 = 0) coincides, and to which the damped default
 * schedule converges; a Hadamard design (A^T A = 4 I) whose solution A^T b / 4 and covariance
 * s^2 I / 4 are closed forms; Rosenbrock's function as residuals (minimum (1, 1), More,
 * Garbow & Hillstrom 1981, problem 1) and an exponential decay fitted to exact samples of
 * known parameters. */
#include <lapacke.h>
#include <math.h>
#include <string.h>

#include "core/lsq.h"
#include "tests/t.h"

typedef struct lin {
    size_t m, n;
    const double *a; /* m x n column-major */
    const double *b;
    int calls;
} lin;

static core_code lin_fn(void *ctx, const double *x, double *r, core_err *err)
{
    (void)err;
    lin *p = ctx;
    p->calls++;
    for (size_t i = 0; i < p->m; i++) {
        r[i] = -p->b[i];
        for (size_t k = 0; k < p->n; k++)
            r[i] += p->a[i + k * p->m] * x[k];
    }
    return CORE_OK;
}

/* a quadratic through 7 points (an inconsistent system: the points are not on one) */
static const double t7[7] = {0.0, 0.5, 1.1, 1.9, 2.4, 3.2, 4.0};
static const double y7[7] = {1.3, 0.2, -0.4, 0.9, 2.2, 4.9, 9.7};

static void quad_design(double *a)
{
    for (size_t i = 0; i < 7; i++) {
        a[i] = 1;
        a[i + 7] = t7[i];
        a[i + 14] = t7[i] * t7[i];
    }
}

static void dgels_solution(double *xls)
{
    double a[21], b[7];
    quad_design(a);
    memcpy(b, y7, sizeof b);
    T_CHECK_EQ(LAPACKE_dgels(LAPACK_COL_MAJOR, 'N', 7, 3, 1, a, 7, b, 7), 0);
    memcpy(xls, b, 3 * sizeof *xls);
}

T_TEST(lsq_linear_gauss_newton_step_is_dgels)
{
    double a[21], xls[3];
    quad_design(a);
    dgels_solution(xls);
    lin p = {7, 3, a, y7, 0};
    double x[3] = {0, 0, 0}, typ[3] = {1, 1, 1}, r[7];
    core_lsq_opts o;
    core_lsq_opts_init(&o);
    o.lambda0 = 0; /* undamped: the first step is the least-squares solution */
    /* central differences of a linear r are exact but for rounding, eps |r| / h: a wide step
     * makes the Jacobian exact to ~1e-14 (the default 1e-6 leaves ~1e-10) */
    o.fd_step = 1e-2;
    core_lsq_result res;
    core_err e;
    core_err_clear(&e);
    T_CHECK_EQ(core_lsq_solve(lin_fn, &p, 7, 3, x, typ, &o, NULL, NULL, r, NULL, &res, &e),
               CORE_OK);
    /* step 1 lands on the solution, step 2 (a rounding-sized step) confirms it */
    T_CHECK_EQ(res.iterations, 2);
    T_CHECK(res.converged);
    for (int k = 0; k < 3; k++)
        T_CHECK_REL(x[k], xls[k], 1e-12);
    /* r returned at the solution; f its sum of squares */
    double f = 0;
    for (int i = 0; i < 7; i++)
        f += r[i] * r[i];
    T_CHECK_REL(res.f, f, 1e-15);
    T_CHECK(res.f < res.f0);
}

T_TEST(lsq_linear_damped_converges_to_dgels)
{
    double a[21], xls[3];
    quad_design(a);
    dgels_solution(xls);
    lin p = {7, 3, a, y7, 0};
    double x[3] = {5, -3, 2}, typ[3] = {1, 1, 1}, r[7];
    core_lsq_opts o;
    core_lsq_opts_init(&o);
    o.fd_step = 1e-2; /* as above: an exact Jacobian, the default damping schedule */
    core_lsq_result res;
    core_err e;
    core_err_clear(&e);
    T_CHECK_EQ(core_lsq_solve(lin_fn, &p, 7, 3, x, typ, &o, NULL, NULL, r, NULL, &res, &e),
               CORE_OK);
    /* a damped step leaves lambda / (mu + lambda) of the error along an eigenvector of the
     * scaled normal matrix D^-1/2 A^T A D^-1/2 (mu its eigenvalue); the smallest is 0.0159
     * here, so with lambda = 1e-3, 1e-4, ... the error is 1.5e-11 of the start after four
     * steps and the fifth (or, by rounding, sixth) is below tol */
    T_CHECK(res.converged);
    T_CHECK(res.iterations >= 5 && res.iterations <= 6);
    for (int k = 0; k < 3; k++)
        T_CHECK_REL(x[k], xls[k], 1e-10);
}

T_TEST(lsq_hadamard_covariance_closed_form)
{
    /* A^T A = 4 I: x = A^T b / 4, cov = s^2 I / 4, s^2 = |r|^2 / (m - n) */
    static const double a[12] = {1, 1, 1, 1, 1, -1, 1, -1, 1, 1, -1, -1};
    static const double b[4] = {2.0, -1.0, 0.5, 3.5};
    lin p = {4, 3, a, b, 0};
    double x[3] = {0, 0, 0}, typ[3] = {1, 1, 1}, r[4], cov[9];
    core_lsq_opts o;
    core_lsq_opts_init(&o);
    o.fd_step = 1e-2; /* an exact Jacobian (see above): cov to rounding */
    core_lsq_result res;
    core_err e;
    core_err_clear(&e);
    T_CHECK_EQ(core_lsq_solve(lin_fn, &p, 4, 3, x, typ, &o, NULL, NULL, r, cov, &res, &e), CORE_OK);
    double want[3] = {(2.0 - 1.0 + 0.5 + 3.5) / 4, (2.0 + 1.0 + 0.5 - 3.5) / 4,
                      (2.0 - 1.0 - 0.5 - 3.5) / 4};
    T_CHECK_REL(x[0], want[0], 1e-10);
    T_CHECK_ABS(x[1], want[1], 1e-10); /* 0 */
    T_CHECK_REL(x[2], want[2], 1e-10);
    /* residual along the fourth Hadamard column (1, -1, -1, 1): (b . h)^2 / 4 */
    double bh = 2.0 + 1.0 - 0.5 + 3.5, f = bh * bh / 4;
    T_CHECK_REL(res.f, f, 1e-10);
    T_CHECK(res.cov_ok);
    for (int k = 0; k < 3; k++)
        for (int l = 0; l < 3; l++)
            T_CHECK_ABS(cov[k + 3 * l], k == l ? f / 4 : 0, 1e-12 * f);
    /* m == n: no variance estimate */
    lin sq = {3, 3, a, b, 0};
    double xs[3] = {0, 0, 0};
    T_CHECK_EQ(core_lsq_solve(lin_fn, &sq, 3, 3, xs, typ, NULL, NULL, NULL, r, cov, &res, &e),
               CORE_OK);
    T_CHECK(!res.cov_ok);
}

static core_code rosenbrock(void *ctx, const double *x, double *r, core_err *err)
{
    (void)ctx;
    (void)err;
    r[0] = 10 * (x[1] - x[0] * x[0]);
    r[1] = 1 - x[0];
    return CORE_OK;
}

T_TEST(lsq_rosenbrock_minimum)
{
    double x[2] = {-1.2, 1.0}, typ[2] = {1, 1}, r[2];
    core_lsq_result res;
    core_err e;
    core_err_clear(&e);
    T_CHECK_EQ(core_lsq_solve(rosenbrock, NULL, 2, 2, x, typ, NULL, NULL, NULL, r, NULL, &res, &e),
               CORE_OK);
    T_CHECK(res.converged);
    T_CHECK_ABS(x[0], 1.0, 1e-10);
    T_CHECK_ABS(x[1], 1.0, 1e-10);
    T_CHECK_REL(res.f0, 24.2, 1e-12); /* 10^2 (1 - 1.44)^2 + 2.2^2 */
    T_CHECK(res.f < 1e-20);
}

/* y = a e^{-b t} + c sampled exactly at 12 points */
#define EA 3.7
#define EB 0.83
#define EC (-0.41)
static core_code expo(void *ctx, const double *x, double *r, core_err *err)
{
    (void)ctx;
    (void)err;
    for (int i = 0; i < 12; i++) {
        double t = 0.25 * i;
        r[i] = x[0] * exp(-x[1] * t) + x[2] - (EA * exp(-EB * t) + EC);
    }
    return CORE_OK;
}

T_TEST(lsq_exponential_fit_recovers_parameters)
{
    double x[3] = {1.0, 0.2, 0.0}, typ[3] = {1, 1, 1}, r[12];
    core_lsq_result res;
    core_err e;
    core_err_clear(&e);
    T_CHECK_EQ(core_lsq_solve(expo, NULL, 12, 3, x, typ, NULL, NULL, NULL, r, NULL, &res, &e),
               CORE_OK);
    T_CHECK(res.converged);
    T_CHECK_REL(x[0], EA, 1e-10);
    T_CHECK_REL(x[1], EB, 1e-10);
    T_CHECK_REL(x[2], EC, 1e-10);
}

/* r does not depend on x[1] */
static core_code blind(void *ctx, const double *x, double *r, core_err *err)
{
    (void)ctx;
    (void)err;
    r[0] = x[0] - 1;
    r[1] = 2 * x[0] + 3;
    return CORE_OK;
}

/* r = x^2 - 1, a point the model cannot take for x >= 1.5: from 0.3 the undamped step
 * (to 1.817) and the next two damped ones land there, lambda = 1 gives 1.058 (kept) */
static core_code fenced(void *ctx, const double *x, double *r, core_err *err)
{
    int *hits = ctx;
    if (!(x[0] < 1.5)) {
        ++*hits;
        return core_err_set(err, CORE_E_NOCONV, "fenced", "no solution here");
    }
    r[0] = x[0] * x[0] - 1;
    return CORE_OK;
}

static int cancel_at_2(void *ctx, double frac)
{
    int *calls = ctx;
    (void)frac;
    return ++*calls > 2;
}

T_TEST(lsq_singular_rejected_cancelled_and_bad_arguments)
{
    double x[2] = {0, 0}, typ[2] = {1, 1}, r[2];
    core_lsq_result res;
    core_err e;
    core_err_clear(&e);
    T_CHECK_EQ(core_lsq_solve(blind, NULL, 2, 2, x, typ, NULL, NULL, NULL, r, NULL, &res, &e),
               CORE_E_SINGULAR);
    T_CHECK_EQ(res.singular, 1);
    /* trial points that fail are rejected, not returned: the fit goes round the fence */
    double xf[1] = {0.3}, tf[1] = {1}, rf[1];
    int hits = 0;
    core_err_clear(&e);
    T_CHECK_EQ(core_lsq_solve(fenced, &hits, 1, 1, xf, tf, NULL, NULL, NULL, rf, NULL, &res, &e),
               CORE_OK);
    T_CHECK_EQ(hits, 3);
    T_CHECK(res.converged);
    T_CHECK_REL(xf[0], 1.0, 1e-10);
    /* cancelled before the third iteration (Rosenbrock needs more) */
    int calls = 0;
    double xr[2] = {-1.2, 1.0};
    core_err_clear(&e);
    T_CHECK_EQ(core_lsq_solve(rosenbrock, NULL, 2, 2, xr, typ, NULL, cancel_at_2, &calls, r, NULL,
                              &res, &e),
               CORE_E_CANCELLED);
    T_CHECK_EQ(calls, 3);
    /* a typical size of 0, no residuals */
    double t0[2] = {1, 0};
    core_err_clear(&e);
    T_CHECK_EQ(core_lsq_solve(rosenbrock, NULL, 2, 2, xr, t0, NULL, NULL, NULL, r, NULL, &res, &e),
               CORE_E_INVALID);
    core_err_clear(&e);
    T_CHECK_EQ(core_lsq_solve(rosenbrock, NULL, 0, 2, xr, typ, NULL, NULL, NULL, r, NULL, &res, &e),
               CORE_E_DIM);
}
