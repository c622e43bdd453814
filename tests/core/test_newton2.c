/* tests/core/test_newton2.c — the bearings' damped 2-D Newton (core/newton2.h).
 * References: a linear film F(e) = -K e (K constant) is balanced in one full step at
 * e = K^-1 W; a cubic-stiffening film F = -k |e|^2 e from e0 is Newton's iteration on a
 * scalar cubic, whose exact root is (|W| / k)^(1/3) along W; a feasibility fence the solution
 * lies beyond stalls the iteration. */
#include <math.h>
#include <string.h>

#include "core/newton2.h"
#include "tests/t.h"

typedef struct film {
    double K[4];  /* linear part, column-major */
    double cubic; /* k of -k |e|^2 e */
    double W[2];
    double fence; /* trials with |e| > fence infeasible (0: none) */
    int accepted, trials;
} film;

static void force(const film *f, const double e[2], double F[2])
{
    double e2 = e[0] * e[0] + e[1] * e[1];
    F[0] = -(f->K[0] * e[0] + f->K[2] * e[1]) - f->cubic * e2 * e[0];
    F[1] = -(f->K[1] * e[0] + f->K[3] * e[1]) - f->cubic * e2 * e[1];
}

static int conv(void *ctx, const double e[2], double rn)
{
    const film *f = ctx;
    (void)e;
    return rn <= 1e-13 * hypot(f->W[0], f->W[1]);
}

static core_code stiff(void *ctx, const double e[2], double K[4], core_err *err)
{
    const film *f = ctx;
    (void)err;
    /* -dF/de of the cubic part: k (|e|^2 I + 2 e e^T) */
    double e2 = e[0] * e[0] + e[1] * e[1];
    K[0] = f->K[0] + f->cubic * (e2 + 2 * e[0] * e[0]);
    K[1] = f->K[1] + f->cubic * 2 * e[0] * e[1];
    K[2] = f->K[2] + f->cubic * 2 * e[0] * e[1];
    K[3] = f->K[3] + f->cubic * (e2 + 2 * e[1] * e[1]);
    return CORE_OK;
}

static core_code trial(void *ctx, const double e[2], double F[2], core_err *err)
{
    film *f = ctx;
    (void)err;
    f->trials++;
    if (f->fence > 0 && hypot(e[0], e[1]) > f->fence)
        return CORE_E_INVALID; /* err left clear: a point the film cannot take */
    force(f, e, F);
    return CORE_OK;
}

static void accept(void *ctx)
{
    ((film *)ctx)->accepted++;
}

static const core_newton2_ops ops = {conv, stiff, trial, accept};

T_TEST(newton2_linear_film_one_step)
{
    /* cross-coupled K (as an oil film's): e = K^-1 W by the 2 x 2 inverse */
    film f = {{3.0, -1.2, 0.8, 2.5}, 0, {0.7, -0.4}, 0, 0, 0};
    double e[2] = {0, 0}, F[2];
    force(&f, e, F);
    size_t it = 0;
    core_newton2_status st;
    core_err err;
    core_err_clear(&err);
    T_CHECK_EQ(core_newton2_solve(&ops, &f, f.W, 20, e, F, &it, &st, &err), CORE_OK);
    T_CHECK_EQ(st, CORE_NEWTON2_CONVERGED);
    T_CHECK_EQ(it, 1);
    double det = 3.0 * 2.5 - 0.8 * -1.2;
    T_CHECK_REL(e[0], (2.5 * 0.7 - 0.8 * -0.4) / det, 1e-14);
    T_CHECK_REL(e[1], (1.2 * 0.7 + 3.0 * -0.4) / det, 1e-14);
    /* the returned force is the final point's */
    double rr[2];
    force(&f, e, rr);
    T_CHECK_EQ(F[0], rr[0]);
    T_CHECK_EQ(F[1], rr[1]);
}

T_TEST(newton2_cubic_film_and_fallbacks)
{
    /* no linear part: K = 0 at e = 0 (the nudge), then the cubic's root along W */
    film f = {{0, 0, 0, 0}, 2.0, {0.3, 0.4}, 0, 0, 0};
    double e[2] = {0, 0}, F[2];
    force(&f, e, F);
    size_t it = 0;
    core_newton2_status st;
    core_err err;
    core_err_clear(&err);
    T_CHECK_EQ(core_newton2_solve(&ops, &f, f.W, 100, e, F, &it, &st, &err), CORE_OK);
    T_CHECK_EQ(st, CORE_NEWTON2_CONVERGED);
    double rho = cbrt(0.5 / 2.0);
    T_CHECK_REL(e[0], rho * 0.6, 1e-12);
    T_CHECK_REL(e[1], rho * 0.8, 1e-12);
    T_CHECK_EQ(f.accepted, (int)it);
    /* the root lies beyond a fence at 0.5 rho: every step toward it ends infeasible */
    film g = {{0, 0, 0, 0}, 2.0, {0.3, 0.4}, 0.5 * rho, 0, 0};
    double eg[2] = {0.1 * rho * 0.6, 0.1 * rho * 0.8}, Fg[2];
    force(&g, eg, Fg);
    T_CHECK_EQ(core_newton2_solve(&ops, &g, g.W, 100, eg, Fg, &it, &st, &err), CORE_OK);
    /* each kept trial is the first halving inside the fence, so the gap to it at least
     * halves per step; once it is below 2^-39 of the step no trial fits: stalled, just
     * inside (a few dozen steps, well below the cap of 100) */
    T_CHECK_EQ(st, CORE_NEWTON2_STALLED);
    T_CHECK(it > 5 && it < 60);
    T_CHECK(hypot(eg[0], eg[1]) <= 0.5 * rho);
    T_CHECK_ABS(hypot(eg[0], eg[1]), 0.5 * rho, 1e-9);
    /* too few steps allowed */
    double e3[2] = {0, 0}, F3[2];
    force(&f, e3, F3);
    T_CHECK_EQ(core_newton2_solve(&ops, &f, f.W, 2, e3, F3, &it, &st, &err), CORE_OK);
    T_CHECK_EQ(st, CORE_NEWTON2_MAX_ITER);
    T_CHECK_EQ(it, 2);
}
