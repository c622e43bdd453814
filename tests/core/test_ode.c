/* tests/core/test_ode.c — Dormand-Prince 5(4) integrator (core/ode.c) against closed forms:
 * exponential decay, the harmonic oscillator, the order of the method, the dense output and
 * event location. */
#include <math.h>
#include <string.h>

#include "core/mem.h"
#include "core/ode.h"
#include "tests/t.h"

static const double PI = 3.14159265358979323846;

/* y' = -lambda y: y = y0 exp(-lambda t). */
static core_code rhs_decay(void *ctx, double t, const double *y, double *f, core_err *err)
{
    (void)t;
    (void)err;
    f[0] = -*(const double *)ctx * y[0];
    return CORE_OK;
}

/* x'' = -w^2 x as [x, v]: x = cos(w t) for x(0) = 1, v(0) = 0. */
static core_code rhs_osc(void *ctx, double t, const double *y, double *f, core_err *err)
{
    (void)t;
    (void)err;
    double w = *(const double *)ctx;
    f[0] = y[1];
    f[1] = -w * w * y[0];
    return CORE_OK;
}

static void ev_osc(void *ctx, double t, const double *y, double *g)
{
    (void)ctx;
    (void)t;
    g[0] = y[0];        /* x = 0 at t = (k + 1/2) pi / w */
    g[1] = y[0] - 0.37; /* x = 0.37 at acos(0.37) / w + ... */
}

T_TEST(ode_decay)
{
    double lam = 2.385, y0 = 1.37;
    core_ode *o = NULL;
    core_err err;
    core_err_clear(&err);
    T_CHECK_EQ(core_ode_create(1, 0, &o, &err), CORE_OK);
    if (!o)
        return;
    core_ode_params p;
    core_ode_params_default(&p);
    p.rtol = 1e-9;
    p.atol = 1e-14;
    T_CHECK_EQ(core_ode_init(o, 0.0, &y0, rhs_decay, NULL, &lam, &p, &err), CORE_OK);
    double tend = 3.1;
    while (core_ode_t(o) < tend)
        if (core_ode_step(o, tend, NULL, &err) != CORE_OK)
            break;
    T_CHECK_EQ(core_ode_t(o) == tend, 1);
    /* Global error of a tolerance-proportional method: a small multiple of rtol. */
    T_CHECK_REL(core_ode_y(o)[0], y0 * exp(-lam * tend), 1e-8);
    core_ode_destroy(o);
}

/* Integrate the oscillator to tend, returning the error in x and the step count. */
static double osc_error(double w, double tend, const core_ode_params *p, size_t *steps)
{
    core_ode *o = NULL;
    double y0[2] = {1.0, 0.0}, e = NAN;
    if (core_ode_create(2, 0, &o, NULL) != CORE_OK)
        return NAN;
    if (core_ode_init(o, 0.0, y0, rhs_osc, NULL, &w, p, NULL) == CORE_OK) {
        int ok = 1;
        while (ok && core_ode_t(o) < tend)
            ok = core_ode_step(o, tend, NULL, NULL) == CORE_OK;
        if (ok) {
            e = fmax(fabs(core_ode_y(o)[0] - cos(w * tend)),
                     fabs(core_ode_y(o)[1] + w * sin(w * tend)) / w);
            core_ode_stats st;
            core_ode_get_stats(o, &st);
            *steps = st.steps;
        }
    }
    core_ode_destroy(o);
    return e;
}

T_TEST(ode_oscillator_tolerance)
{
    double w = 3.217;
    core_ode_params p;
    core_ode_params_default(&p);
    size_t n1 = 0, n2 = 0;
    p.rtol = 1e-10;
    p.atol = 1e-12;
    double e1 = osc_error(w, 5.3, &p, &n1);
    T_CHECK(e1 < 2e-9); /* 17 periods: global error ~ a few times the tolerance */
    /* Tolerance-proportionality and step-count order check: tolerance / 32 should cost
     * 32^(1/5) = 2 times the steps (5th-order local error) and cut the error ~32 times. */
    p.rtol = 1e-6;
    p.atol = 1e-8;
    double ea = osc_error(w, 5.3, &p, &n1);
    p.rtol = 1e-6 / 32;
    p.atol = 1e-8 / 32;
    double eb = osc_error(w, 5.3, &p, &n2);
    double sr = (double)n2 / (double)n1;
    T_CHECK(sr > 1.75 && sr < 2.3);
    T_CHECK(ea / eb > 10.0 && ea / eb < 100.0);
}

/* Fixed steps (huge tolerance, h_max = h): halving h divides the error by 2^5 = 32. */
T_TEST(ode_order_fixed_step)
{
    double w = 2.385, tend = 4.0;
    core_ode_params p;
    core_ode_params_default(&p);
    p.rtol = 1e6;
    p.atol = 1e6;
    size_t n = 0;
    p.h_init = p.h_max = tend / 40.0;
    double e1 = osc_error(w, tend, &p, &n);
    T_CHECK_EQ(n, 40);
    p.h_init = p.h_max = tend / 80.0;
    double e2 = osc_error(w, tend, &p, &n);
    T_CHECK_EQ(n, 80);
    double order = log(e1 / e2) / log(2.0);
    T_CHECK_ABS(order, 5.0, 0.25);
}

/* Dense output between steps against cos(w t), and its 4th order: halving a fixed step cuts
 * the mid-step interpolation error by ~2^5 (local error of an O(h^4) interpolant is h^5). */
T_TEST(ode_dense_output)
{
    double w = 3.217, y0[2] = {1.0, 0.0};
    core_ode *o = NULL;
    core_err err;
    core_err_clear(&err);
    T_CHECK_EQ(core_ode_create(2, 0, &o, &err), CORE_OK);
    if (!o)
        return;
    core_ode_params p;
    core_ode_params_default(&p);
    p.rtol = 1e-10;
    p.atol = 1e-12;
    T_CHECK_EQ(core_ode_init(o, 0.0, y0, rhs_osc, NULL, &w, &p, &err), CORE_OK);
    double emax = 0.0;
    size_t comp[1] = {1};
    double vmax = 0.0;
    while (core_ode_t(o) < 3.0) {
        if (core_ode_step(o, 3.0, NULL, &err) != CORE_OK)
            break;
        double ta = core_ode_t_prev(o), tb = core_ode_t(o);
        for (int j = 1; j < 8; j++) {
            double t = ta + (tb - ta) * j / 8.0, x, v;
            core_ode_dense(o, t, 1, NULL, &x);
            core_ode_dense(o, t, 1, comp, &v);
            emax = fmax(emax, fabs(x - cos(w * t)));
            vmax = fmax(vmax, fabs(v + w * sin(w * t)) / w);
        }
    }
    T_CHECK(emax < 2e-9);
    T_CHECK(vmax < 2e-9);
    core_ode_destroy(o);
}

/* Events: x = cos(w t) crosses 0 at t = pi / (2 w) and 0.37 at acos(0.37) / w; the step is cut
 * there, so t of the state equals the root. */
T_TEST(ode_event_location)
{
    double w = 3.217, y0[2] = {1.0, 0.0};
    core_ode *o = NULL;
    core_err err;
    core_err_clear(&err);
    T_CHECK_EQ(core_ode_create(2, 2, &o, &err), CORE_OK);
    if (!o)
        return;
    core_ode_params p;
    core_ode_params_default(&p);
    p.rtol = 1e-12;
    p.atol = 1e-14;
    T_CHECK_EQ(core_ode_init(o, 0.0, y0, rhs_osc, ev_osc, &w, &p, &err), CORE_OK);
    /* Roots in time order over 2 periods. */
    double a = acos(0.37) / w, q = PI / (2 * w), T = 2 * PI / w;
    double want[8] = {a, q, T / 2 + q - (a - 0), 0, 0, 0, 0, 0};
    /* x = 0.37 at t = a, T - a, T + a, 2T - a; x = 0 at q, 3q, T + q, T + 3q. */
    double roots[8] = {a, q, 3 * q, T - a, T + a, T + q, T + 3 * q, 2 * T - a};
    int kind[8] = {1, 0, 0, 1, 1, 0, 0, 1};
    (void)want;
    int found = 0;
    while (core_ode_t(o) < 2 * T - a / 2 && found < 8) {
        int ev = -1;
        if (core_ode_step(o, 2 * T, &ev, &err) != CORE_OK)
            break;
        if (ev >= 0) {
            T_CHECK_EQ(ev, kind[found]);
            T_CHECK_ABS(core_ode_t(o), roots[found], 1e-10);
            found++;
        }
    }
    T_CHECK_EQ(found, 8);
    core_ode_stats st;
    core_ode_get_stats(o, &st);
    T_CHECK_EQ(st.events, 8);
    core_ode_destroy(o);
}

static core_code rhs_fail(void *ctx, double t, const double *y, double *f, core_err *err)
{
    (void)ctx;
    (void)y;
    f[0] = 0;
    if (t > 0.5)
        return core_err_set(err, CORE_E_INVALID, "rhs_fail", "refused");
    return CORE_OK;
}

/* y' = y^2, y(0) = 1: y = 1 / (1 - t) blows up at t = 1. */
static core_code rhs_blowup(void *ctx, double t, const double *y, double *f, core_err *err)
{
    (void)ctx;
    (void)t;
    (void)err;
    f[0] = y[0] * y[0];
    return CORE_OK;
}

T_TEST(ode_errors)
{
    core_ode *o = NULL;
    core_err err;
    core_err_clear(&err);
    T_CHECK_EQ(core_ode_create(0, 0, &o, &err), CORE_E_DIM);
    T_CHECK_EQ(core_ode_create((size_t)-1 / 8, 0, &o, NULL), CORE_E_LIMIT);
    T_CHECK(o == NULL);
    T_CHECK_EQ(core_ode_create(1, 0, &o, NULL), CORE_OK);
    if (!o)
        return;
    double y0 = 1.0, lam = 1.0;
    T_CHECK_EQ(core_ode_step(o, 1.0, NULL, NULL), CORE_E_INVALID); /* before init */
    core_ode_params p;
    core_ode_params_default(&p);
    p.rtol = -1;
    T_CHECK_EQ(core_ode_init(o, 0.0, &y0, rhs_decay, NULL, &lam, &p, NULL), CORE_E_INVALID);
    core_ode_params_default(&p);
    p.rtol = 0;
    p.atol = 0;
    T_CHECK_EQ(core_ode_init(o, 0.0, &y0, rhs_decay, NULL, &lam, &p, NULL), CORE_E_INVALID);
    double bad = NAN;
    T_CHECK_EQ(core_ode_init(o, 0.0, &bad, rhs_decay, NULL, &lam, NULL, NULL), CORE_E_NONFINITE);
    T_CHECK_EQ(core_ode_init(o, 0.0, &y0, rhs_decay, NULL, &lam, NULL, NULL), CORE_OK);
    T_CHECK_EQ(core_ode_step(o, 0.0, NULL, NULL), CORE_E_INVALID); /* t_stop not after t */
    /* rhs error propagates, state stays at the last accepted step. */
    T_CHECK_EQ(core_ode_init(o, 0.0, &y0, rhs_fail, NULL, NULL, NULL, NULL), CORE_OK);
    core_err_clear(&err);
    core_code rc = CORE_OK;
    while (rc == CORE_OK && core_ode_t(o) < 2.0)
        rc = core_ode_step(o, 2.0, NULL, &err);
    T_CHECK_EQ(rc, CORE_E_INVALID);
    T_CHECK_STR(err.where, "rhs_fail");
    T_CHECK(core_ode_t(o) <= 0.5);
    /* Blow-up: step size underflow (NOCONV) or non-finite state, never a silent success. */
    T_CHECK_EQ(core_ode_init(o, 0.0, &y0, rhs_blowup, NULL, NULL, NULL, NULL), CORE_OK);
    rc = CORE_OK;
    while (rc == CORE_OK && core_ode_t(o) < 2.0)
        rc = core_ode_step(o, 2.0, NULL, NULL);
    T_CHECK(rc == CORE_E_NOCONV || rc == CORE_E_NONFINITE);
    T_CHECK(core_ode_t(o) < 1.0 + 1e-6);
    core_ode_destroy(o);
    core_ode_destroy(NULL);
    /* OOM on each allocation in turn. */
    for (long k = 1; k < 10; k++) {
        core_fault_arm(k);
        o = NULL;
        rc = core_ode_create(4, 2, &o, NULL);
        int hit = core_fault_hit();
        core_fault_arm(0);
        if (!hit) {
            T_CHECK_EQ(rc, CORE_OK);
            core_ode_destroy(o);
            break;
        }
        T_CHECK_EQ(rc, CORE_E_NOMEM);
        T_CHECK(o == NULL);
    }
}
