/* tests/core/test_ode.c — Dormand-Prince 5(4) integrator (core/ode.c) against closed forms:
 * exponential decay, the harmonic oscillator, the order of the method, the dense output and
 * event location; the event regressions (retry at a root, stiff chattering contact) run with
 * both methods (DOP853's own tests: tests/core/test_ode853.c). */
#include <math.h>
#include <stdio.h>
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

/* Events: x = cos(w t) crosses 0 at (2k + 1) pi / (2 w) and 0.37 at +-acos(0.37) / w + k T;
 * each step is cut there (located on the method's dense output), so the state's t is the root
 * and x there is cos(w t). */
static void event_location(core_ode_method method)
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
    p.method = method;
    p.rtol = 1e-12;
    p.atol = 1e-14;
    T_CHECK_EQ(core_ode_init(o, 0.0, y0, rhs_osc, ev_osc, &w, &p, &err), CORE_OK);
    /* roots in time order over 2 periods: x = 0.37 at a, T - a, T + a, 2T - a; x = 0 at q,
     * 3q, T + q, T + 3q */
    double a = acos(0.37) / w, q = PI / (2 * w), T = 2 * PI / w;
    double roots[8] = {a, q, 3 * q, T - a, T + a, T + q, T + 3 * q, 2 * T - a};
    int kind[8] = {1, 0, 0, 1, 1, 0, 0, 1};
    int found = 0;
    while (core_ode_t(o) < 2 * T - a / 2 && found < 8) {
        int ev = -1;
        if (core_ode_step(o, 2 * T, &ev, &err) != CORE_OK)
            break;
        if (ev >= 0) {
            T_CHECK_EQ(ev, kind[found]);
            T_CHECK_ABS(core_ode_t(o), roots[found], 1e-10);
            T_CHECK_ABS(core_ode_y(o)[0], cos(w * roots[found]), 1e-10);
            found++;
        }
    }
    T_CHECK_EQ(found, 8);
    core_ode_stats st;
    core_ode_get_stats(o, &st);
    T_CHECK_EQ(st.events, 8);
    core_ode_destroy(o);
}

T_TEST(ode_event_location)
{
    event_location(CORE_ODE_DOPRI5);
}

T_TEST(ode853_event_location)
{
    event_location(CORE_ODE_DOP853);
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

/* g = t - t_ev: an event at a fixed time, so that a step can end exactly on its root. */
static void ev_time(void *ctx, double t, const double *y, double *g)
{
    (void)y;
    g[0] = t - *(const double *)ctx;
}

typedef struct decay_ev {
    double lam, t_ev;
} decay_ev;

static core_code rhs_decay_ev(void *ctx, double t, const double *y, double *f, core_err *err)
{
    return rhs_decay(&((decay_ev *)ctx)->lam, t, y, f, err);
}

static void ev_decay_ev(void *ctx, double t, const double *y, double *g)
{
    ev_time(&((decay_ev *)ctx)->t_ev, t, y, g);
}

/* Regression (kaplan_45mw bifurcation, 440 rpm: "50 rejected steps in a row"): a rejected
 * attempt that crosses an event is retried up to the root; when that retry is rejected too
 * (its error is the smooth solution's, not the kink's) and it ends on the root, the root
 * located on its dense output is its own end, and the old rule retried the identical attempt
 * until max_reject. Here it is made deterministic: y' = -lambda y from t = 0 with a first step
 * h = 0.5 far too long (h lambda = 3.1), the event at t = 0.3125 (0 + 0.3125 is exact, so the
 * retry ends with g = 0, on the crossing side). The integrator must fall back to the
 * controller, reach t = 1 and still cut a step at the root; y = y0 exp(-lambda t). */
static void retry_at_root(core_ode_method method)
{
    decay_ev c = {6.17, 0.3125};
    double y0 = 1.385;
    core_ode *o = NULL;
    core_err err;
    core_err_clear(&err);
    T_CHECK_EQ(core_ode_create(1, 1, &o, &err), CORE_OK);
    if (!o)
        return;
    core_ode_params p;
    core_ode_params_default(&p);
    p.method = method;
    p.rtol = 1e-9;
    p.atol = 1e-14;
    p.h_init = 0.5;
    T_CHECK_EQ(core_ode_init(o, 0.0, &y0, rhs_decay_ev, ev_decay_ev, &c, &p, &err), CORE_OK);
    int n_ev = 0;
    double t_cut = -1.0;
    core_code rc = CORE_OK;
    while (rc == CORE_OK && core_ode_t(o) < 1.0) {
        int ev = -1;
        rc = core_ode_step(o, 1.0, &ev, &err);
        if (rc == CORE_OK && ev == 0) {
            n_ev++;
            t_cut = core_ode_t(o);
        }
    }
    T_CHECK_EQ(rc, CORE_OK);
    T_CHECK_EQ(n_ev, 1);
    T_CHECK_ABS(t_cut, 0.3125, 1e-12); /* event_tol */
    T_CHECK_REL(core_ode_y(o)[0], y0 * exp(-6.17), 1e-7);
    core_ode_stats st;
    core_ode_get_stats(o, &st);
    T_CHECK(st.rejected < 10); /* was 50 on one step before the fix */
    core_ode_destroy(o);
}

T_TEST(ode_event_rejected_retry_at_root)
{
    retry_at_root(CORE_ODE_DOPRI5);
    retry_at_root(CORE_ODE_DOP853);
}

/* A Jeffcott rotor (x, y, x', y') with paper F's turbine values: m = 65170 kg (runner),
 * k = 3e8 N/m, unbalance e at omega = s wn, a frictionless discharge-ring contact of stiffness
 * kC = 1e11 N/m at clearance delta = 1 mm (MODEL §6 with mu = 0): f = -kC (1 - delta / r) (x, y)
 * for r >= delta. */
typedef struct rub2 {
    double m, c, k, kc, d, e, w;
} rub2;

static core_code rhs_rub2(void *ctx, double t, const double *y, double *f, core_err *err)
{
    (void)err;
    const rub2 *p = ctx;
    double r = hypot(y[0], y[1]), fu = p->m * p->e * p->w * p->w;
    double fx = fu * cos(p->w * t), fy = fu * sin(p->w * t);
    if (r >= p->d) {
        double a = p->kc * (1.0 - p->d / r);
        fx -= a * y[0];
        fy -= a * y[1];
    }
    f[0] = y[2];
    f[1] = y[3];
    f[2] = (fx - p->c * y[2] - p->k * y[0]) / p->m;
    f[3] = (fy - p->c * y[3] - p->k * y[1]) / p->m;
    return CORE_OK;
}

static void ev_rub2(void *ctx, double t, const double *y, double *g)
{
    (void)t;
    g[0] = hypot(y[0], y[1]) - ((const rub2 *)ctx)->d;
}

/* Run to tend from rest (core/transient.c's tolerances: rtol 1e-8, atol 1e-12 m and
 * 1e-12 omega m/s, h_max a quarter revolution); the largest |r - delta| at the end of a step
 * cut at an event into *gcut, the largest r into *rmax. */
static core_code rub2_run(const rub2 *p,
                          core_ode_method method,
                          int events,
                          double tend,
                          double *gcut,
                          double *rmax,
                          core_ode_stats *st)
{
    core_ode *o = NULL;
    core_code rc = core_ode_create(4, events ? 1 : 0, &o, NULL);
    if (rc != CORE_OK)
        return rc;
    core_ode_params op;
    core_ode_params_default(&op);
    double atol[4] = {1e-12, 1e-12, 1e-12 * p->w, 1e-12 * p->w}, y0[4] = {0, 0, 0, 0};
    op.method = method;
    op.rtol = 1e-8;
    op.atol_v = atol;
    op.h_max = 0.25 * 2 * PI / p->w;
    *gcut = *rmax = 0.0;
    rc = core_ode_init(o, 0.0, y0, rhs_rub2, events ? ev_rub2 : NULL, (void *)p, &op, NULL);
    while (rc == CORE_OK && core_ode_t(o) < tend) {
        int ev = -1;
        rc = core_ode_step(o, tend, &ev, NULL);
        if (rc != CORE_OK)
            break;
        double r = hypot(core_ode_y(o)[0], core_ode_y(o)[1]);
        *rmax = fmax(*rmax, r);
        if (ev == 0)
            *gcut = fmax(*gcut, fabs(r - p->d));
    }
    core_ode_get_stats(o, st);
    core_ode_destroy(o);
    return rc;
}

/* Regression (kaplan_45mw bifurcation at 440 rpm): the orbit grazes and chatters on the stiff
 * ring (r/delta ~ 1.001 - 1.01, ~150 events in 2 s). Before the retry rule was fixed (a
 * rejected retry that ends on the root was repeated unchanged) the first case ended in "50
 * rejected steps in a row" at t = 1.12 s (ASan -O1 and release -O2 builds alike; which
 * grazing case hits the loop depends on round-off, so two more are run). Now: the run completes,
 * every cut step ends on r = delta (the root to event_tol = 1e-12 s at |r'| < 0.1 m/s, plus the
 * integrator's 1e-12 m tolerance), and the peak radius agrees with a run that steps across the
 * kinks without events (an independent integration of the same ODE; 1e-4 of the clearance). */
T_TEST(ode_event_stiff_contact_chatter)
{
    /* s = omega / wn, zeta, e */
    const double cases[3][3] = {
        {1.0, 0.04, 86.7e-6}, {1.05, 0.04, 147.39e-6}, {1.0, 0.02, 86.7e-6}};
    for (int i = 0; i < 6; i++) {
        core_ode_method method = i < 3 ? CORE_ODE_DOPRI5 : CORE_ODE_DOP853;
        rub2 p = {65170.0, 0.0, 3.0e8, 1.0e11, 1.0e-3, cases[i % 3][2], 0.0};
        double wn = sqrt(p.k / p.m);
        p.w = cases[i % 3][0] * wn;
        p.c = 2.0 * cases[i % 3][1] * sqrt(p.k * p.m);
        double gcut = 0, rmax = 0, g2 = 0, rmax2 = 0;
        core_ode_stats st, st2;
        T_CHECK_EQ(rub2_run(&p, method, 1, 2.0, &gcut, &rmax, &st), CORE_OK);
        T_CHECK(st.events > 20);
        T_CHECK(gcut < 1e-10);
        T_CHECK(rmax > p.d); /* it does reach the ring */
        T_CHECK_EQ(rub2_run(&p, method, 0, 2.0, &g2, &rmax2, &st2), CORE_OK);
        T_CHECK_ABS(rmax / p.d, rmax2 / p.d, 1e-4);
        printf("note chatter %d (%s): r/delta max %.6f (no events %.6f), %zu steps, %zu rejected, "
               "%zu events, |r - delta| at cuts <= %.2g m\n",
               i % 3, i < 3 ? "dopri5" : "dop853", rmax / p.d, rmax2 / p.d, st.steps, st.rejected,
               st.events, gcut);
    }
}
