/* tests/core/test_ode853.c — the DOP853 method of core/ode.c: its coefficients against the
 * Runge-Kutta order conditions (Butcher trees, Hairer-Norsett-Wanner, Solving ODEs I, §II.2),
 * the 8th order of the propagated solution and of the dense output on the harmonic oscillator
 * (closed form cos(w t)), tolerance proportionality, dense output between steps against the
 * closed form of a damped oscillator, event location and the error paths of the lazily
 * evaluated dense output. */
#include <math.h>
#include <string.h>

#include "core/ode.h"
#include "tests/t.h"

/* sum_i w_i c_i^p (sum_j a_ij c_j^r) over the first s stages. */
static double tree_bushy_tall(const core_ode_coeffs *m, const double *w, size_t s, int p, int r)
{
    size_t S = m->stages;
    double sum = 0.0;
    for (size_t i = 0; i < s; i++) {
        double inner = 0.0;
        for (size_t j = 0; j < i; j++)
            inner += m->a[i * S + j] * pow(m->c[j], r);
        sum += w[i] * pow(m->c[i], p) * inner;
    }
    return sum;
}

/* sum_i w_i c_i^p over the first s stages. */
static double tree_bushy(const core_ode_coeffs *m, const double *w, size_t s, int p)
{
    double sum = 0.0;
    for (size_t i = 0; i < s; i++)
        sum += w[i] * pow(m->c[i], p);
    return sum;
}

/* sum_i w_i sum_j a_ij sum_k a_jk c_k^r. */
static double tree_chain(const core_ode_coeffs *m, const double *w, size_t s, int r)
{
    size_t S = m->stages;
    double sum = 0.0;
    for (size_t i = 0; i < s; i++)
        for (size_t j = 0; j < i; j++) {
            double inner = 0.0;
            for (size_t k = 0; k < j; k++)
                inner += m->a[j * S + k] * pow(m->c[k], r);
            sum += w[i] * m->a[i * S + j] * inner;
        }
    return sum;
}

/* Order conditions of the 8th-order weights b (12 stages) for the trees that a few loops reach:
 * the bushy trees sum b c^(q-1) = 1/q (q <= 8), sum b c^p a c^r = 1 / ((r + 1)(p + r + 2))
 * (order p + r + 2 <= 8) and sum b a a c^r = 1 / ((r + 1)(r + 2)(r + 3)) (order r + 3 <= 8);
 * the row sums c_i = sum_j a_ij of all 16 stages (the dense-output stages too); the error
 * weights: b minus the 5th-order weights annihilates the bushy and bushy-tall trees up to
 * order 5 (both satisfy them), b minus the 3rd-order weights those up to order 3. */
T_TEST(ode853_order_conditions)
{
    core_ode_coeffs m;
    core_err err;
    core_err_clear(&err);
    T_CHECK_EQ(core_ode_coefficients(CORE_ODE_DOP853, &m, &err), CORE_OK);
    T_CHECK_EQ(m.stages, 16);
    if (m.stages != 16)
        return;
    size_t S = m.stages;
    for (size_t i = 1; i < S; i++) {
        double rs = 0.0;
        for (size_t j = 0; j < i; j++)
            rs += m.a[i * S + j];
        T_CHECK_ABS(rs, m.c[i], 1e-14);
    }
    /* the FSAL stage: its row is b */
    for (size_t j = 0; j < 12; j++)
        T_CHECK_ABS(m.a[12 * S + j], m.b[j], 0.0);
    for (int q = 1; q <= 8; q++)
        T_CHECK_ABS(tree_bushy(&m, m.b, 12, q - 1), 1.0 / q, 1e-13);
    for (int p = 0; p <= 6; p++)
        for (int r = 0; p + r + 2 <= 8; r++)
            T_CHECK_ABS(tree_bushy_tall(&m, m.b, 12, p, r), 1.0 / ((r + 1.0) * (p + r + 2.0)),
                        1e-13);
    for (int r = 0; r + 3 <= 8; r++)
        T_CHECK_ABS(tree_chain(&m, m.b, 12, r), 1.0 / ((r + 1.0) * (r + 2.0) * (r + 3.0)), 1e-13);
    /* the 9th-order bushy tree is NOT satisfied (the method has order 8, not more) */
    T_CHECK(fabs(tree_bushy(&m, m.b, 12, 8) - 1.0 / 9.0) > 1e-9);
    for (int q = 1; q <= 5; q++)
        T_CHECK_ABS(tree_bushy(&m, m.e, 12, q - 1), 0.0, 1e-12);
    for (int p = 0; p <= 3; p++)
        for (int r = 0; p + r + 2 <= 5; r++)
            T_CHECK_ABS(tree_bushy_tall(&m, m.e, 12, p, r), 0.0, 1e-12);
    for (int q = 1; q <= 3; q++)
        T_CHECK_ABS(tree_bushy(&m, m.e3, 12, q - 1), 0.0, 1e-12);
    /* the embedded estimates are of low order: they do not vanish at order 6 / 4 */
    T_CHECK(fabs(tree_bushy(&m, m.e, 12, 5)) > 1e-8);
    T_CHECK(fabs(tree_bushy(&m, m.e3, 12, 3)) > 1e-6);
    /* DOPRI5 for comparison: order 5 bushy trees, e annihilates order <= 4 */
    core_ode_coeffs m5;
    T_CHECK_EQ(core_ode_coefficients(CORE_ODE_DOPRI5, &m5, &err), CORE_OK);
    for (int q = 1; q <= 5; q++)
        T_CHECK_ABS(tree_bushy(&m5, m5.b, 6, q - 1), 1.0 / q, 1e-15);
    for (int q = 1; q <= 4; q++)
        T_CHECK_ABS(tree_bushy(&m5, m5.e, 7, q - 1), 0.0, 1e-15);
    T_CHECK(m5.e3 == NULL && m5.d == NULL);
    T_CHECK_EQ(core_ode_coefficients((core_ode_method)7, &m5, &err), CORE_E_INVALID);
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

/* Max error of x against cos(w t) at the step ends (ends = 1) or at the midpoints of the
 * steps from the dense output (ends = 0, after core_ode_dense_prepare), up to tend. */
static double
osc853(double w, double tend, const core_ode_params *p0, int ends, size_t *steps, size_t *n_rhs)
{
    double y0[2] = {1.0, 0.0}, e = 0.0;
    core_ode *o = NULL;
    if (core_ode_create(2, 0, &o, NULL) != CORE_OK)
        return NAN;
    core_ode_params p = *p0;
    p.method = CORE_ODE_DOP853;
    if (core_ode_init(o, 0.0, y0, rhs_osc, NULL, &w, &p, NULL) != CORE_OK) {
        core_ode_destroy(o);
        return NAN;
    }
    while (core_ode_t(o) < tend) {
        if (core_ode_step(o, tend, NULL, NULL) != CORE_OK) {
            e = NAN;
            break;
        }
        if (ends) {
            e = fmax(e, fabs(core_ode_y(o)[0] - cos(w * core_ode_t(o))));
        } else {
            double tm = 0.5 * (core_ode_t_prev(o) + core_ode_t(o)), x;
            if (core_ode_dense_prepare(o, NULL) != CORE_OK) {
                e = NAN;
                break;
            }
            core_ode_dense(o, tm, 1, NULL, &x);
            e = fmax(e, fabs(x - cos(w * tm)));
        }
    }
    core_ode_stats st;
    core_ode_get_stats(o, &st);
    if (steps)
        *steps = st.steps;
    if (n_rhs)
        *n_rhs = st.n_rhs;
    core_ode_destroy(o);
    return e;
}

/* Fixed steps (huge tolerance, h_max = h): halving h divides the error of the solution by
 * 2^8 = 256, and that of the dense output at mid-step too (its local error is O(h^8)). 12
 * right-hand sides per step (FSAL) plus 3 per step for the dense output when asked for. */
T_TEST(ode853_order_fixed_step)
{
    double w = 2.385, tend = 4.0;
    core_ode_params p;
    core_ode_params_default(&p);
    p.rtol = 1e6;
    p.atol = 1e6;
    size_t n = 0, nr = 0;
    p.h_init = p.h_max = tend / 20.0;
    double e1 = osc853(w, tend, &p, 1, &n, &nr);
    T_CHECK_EQ(n, 20);
    T_CHECK_EQ(nr, 1 + 20 * 12);
    double d1 = osc853(w, tend, &p, 0, &n, &nr);
    T_CHECK_EQ(nr, 1 + 20 * 15);
    p.h_init = p.h_max = tend / 40.0;
    double e2 = osc853(w, tend, &p, 1, &n, NULL);
    T_CHECK_EQ(n, 40);
    double d2 = osc853(w, tend, &p, 0, &n, NULL);
    T_CHECK_ABS(log(e1 / e2) / log(2.0), 8.0, 0.3);
    T_CHECK_ABS(log(d1 / d2) / log(2.0), 8.0, 0.5);
    T_CHECK(e1 < 1e-6 && e2 > 1e-13); /* both well above round-off */
}

/* Tolerance proportionality: rtol / 256 costs 256^(1/8) = 2 times the steps and cuts the
 * global error by ~256 (within 30 ... 2000: the error is a few times the tolerance). */
T_TEST(ode853_tolerance)
{
    double w = 3.217;
    core_ode_params p;
    core_ode_params_default(&p);
    size_t n1 = 0, n2 = 0;
    p.rtol = 1e-6;
    p.atol = 1e-8;
    double ea = osc853(w, 5.3, &p, 1, &n1, NULL);
    p.rtol = 1e-6 / 256;
    p.atol = 1e-8 / 256;
    double eb = osc853(w, 5.3, &p, 1, &n2, NULL);
    double sr = (double)n2 / (double)n1;
    T_CHECK(sr > 1.7 && sr < 2.4);
    T_CHECK(ea / eb > 30.0 && ea / eb < 2000.0);
    p.rtol = 1e-11;
    p.atol = 1e-13;
    T_CHECK(osc853(w, 5.3, &p, 1, &n1, NULL) < 1e-10); /* 17 periods */
}

/* Damped oscillator x'' + 2 z w x' + w^2 x = 0, x(0) = 1, x'(0) = 0:
 * x = e^{-z w t} (cos(wd t) + z w / wd sin(wd t)), wd = w sqrt(1 - z^2),
 * x' = -e^{-z w t} (w^2 / wd) sin(wd t). */
typedef struct damped {
    double w, z;
} damped;

static core_code rhs_damped(void *ctx, double t, const double *y, double *f, core_err *err)
{
    (void)t;
    (void)err;
    const damped *d = ctx;
    f[0] = y[1];
    f[1] = -2.0 * d->z * d->w * y[1] - d->w * d->w * y[0];
    return CORE_OK;
}

static void damped_exact(const damped *d, double t, double *x, double *v)
{
    double wd = d->w * sqrt(1.0 - d->z * d->z), ex = exp(-d->z * d->w * t);
    *x = ex * (cos(wd * t) + d->z * d->w / wd * sin(wd * t));
    *v = -ex * (d->w * d->w / wd) * sin(wd * t);
}

/* Dense output between steps (7 points per step) against the closed form: after
 * core_ode_dense_prepare within a few times the tolerance like the step ends; without it
 * (the cubic Hermite interpolant) clearly worse, but still 3rd order accurate. */
T_TEST(ode853_dense_output)
{
    damped d = {4.173, 0.0837};
    double y0[2] = {1.0, 0.0};
    core_ode *o = NULL;
    core_err err;
    core_err_clear(&err);
    T_CHECK_EQ(core_ode_create(2, 0, &o, &err), CORE_OK);
    if (!o)
        return;
    core_ode_params p;
    core_ode_params_default(&p);
    p.method = CORE_ODE_DOP853;
    p.rtol = 1e-10;
    p.atol = 1e-12;
    T_CHECK_EQ(core_ode_init(o, 0.0, y0, rhs_damped, NULL, &d, &p, &err), CORE_OK);
    double ex = 0.0, ev = 0.0, eh = 0.0, eend = 0.0;
    size_t comp[1] = {1};
    while (core_ode_t(o) < 6.1) {
        if (core_ode_step(o, 6.1, NULL, &err) != CORE_OK)
            break;
        double ta = core_ode_t_prev(o), tb = core_ode_t(o), xe, ve;
        damped_exact(&d, tb, &xe, &ve);
        eend = fmax(eend, fabs(core_ode_y(o)[0] - xe));
        for (int j = 1; j < 8; j++) { /* Hermite first */
            double t = ta + (tb - ta) * j / 8.0, x;
            core_ode_dense(o, t, 1, NULL, &x);
            damped_exact(&d, t, &xe, &ve);
            eh = fmax(eh, fabs(x - xe));
        }
        T_CHECK_EQ(core_ode_dense_prepare(o, &err), CORE_OK);
        T_CHECK_EQ(core_ode_dense_prepare(o, &err), CORE_OK); /* once per step: a no-op */
        for (int j = 1; j < 8; j++) {
            double t = ta + (tb - ta) * j / 8.0, x, v, yy[2];
            core_ode_dense(o, t, 1, NULL, &x);
            core_ode_dense(o, t, 1, comp, &v);
            core_ode_dense(o, t, 2, NULL, yy); /* the vectorised path gives the same */
            T_CHECK_ABS(yy[0], x, 1e-15);
            T_CHECK_ABS(yy[1], v, 1e-15 * d.w);
            damped_exact(&d, t, &xe, &ve);
            ex = fmax(ex, fabs(x - xe));
            ev = fmax(ev, fabs(v - ve) / d.w);
        }
    }
    T_CHECK_ABS(core_ode_t(o), 6.1, 0.0);
    T_CHECK(eend < 1e-9);
    T_CHECK(ex < 2e-9);
    T_CHECK(ev < 2e-9);
    T_CHECK(eh > 10.0 * ex); /* the full dense output is what prepare buys */
    T_CHECK(eh < 1e-3);
    core_ode_stats st;
    core_ode_get_stats(o, &st);
    T_CHECK_EQ(st.n_rhs, 2 + 12 * (st.steps + st.rejected) + 3 * st.steps); /* init: f0 + h0 */
    core_ode_destroy(o);
}

static core_code rhs_fail_late(void *ctx, double t, const double *y, double *f, core_err *err)
{
    (void)y;
    f[0] = 0.3;
    if (t > *(const double *)ctx)
        return core_err_set(err, CORE_E_NONFINITE, "rhs_fail_late", "refused at t = %g", t);
    return CORE_OK;
}

/* Error paths of the lazy dense output: before the first step prepare is a no-op (the
 * dense output is y0); a failing right-hand side inside the 3 extra stages returns its code
 * and a second prepare can still succeed; after a failed step CORE_E_INVALID (the stages of
 * the last accepted step are gone). y' = 0.3: y = 1.25 + 0.3 t exactly, 1 s fixed steps. */
T_TEST(ode853_dense_errors)
{
    core_ode *o = NULL;
    core_err err;
    core_err_clear(&err);
    T_CHECK_EQ(core_ode_create(1, 0, &o, &err), CORE_OK);
    if (!o)
        return;
    core_ode_params p;
    core_ode_params_default(&p);
    p.method = CORE_ODE_DOP853;
    p.h_init = p.h_max = 1.0;
    p.rtol = 1e6;
    p.atol = 1e6;
    double lim = 10.0, y0 = 1.25, y;
    T_CHECK_EQ(core_ode_init(o, 0.0, &y0, rhs_fail_late, NULL, &lim, &p, &err), CORE_OK);
    T_CHECK_EQ(core_ode_dense_prepare(o, &err), CORE_OK);
    core_ode_dense(o, 0.0, 1, NULL, &y);
    T_CHECK_ABS(y, 1.25, 0.0);
    T_CHECK_EQ(core_ode_step(o, 5.0, NULL, &err), CORE_OK); /* [0, 1] */
    T_CHECK_ABS(core_ode_y(o)[0], 1.55, 1e-15);
    core_ode_dense(o, 0.4, 1, NULL, &y); /* Hermite: exact for a line */
    T_CHECK_ABS(y, 1.37, 1e-15);
    /* the extra stages of [0, 1] are at t = 0.1, 0.2, 0.78: a limit of 0.5 refuses the last */
    lim = 0.5;
    core_err_clear(&err);
    T_CHECK_EQ(core_ode_dense_prepare(o, &err), CORE_E_NONFINITE);
    T_CHECK_STR(err.where, "rhs_fail_late");
    lim = 10.0;
    T_CHECK_EQ(core_ode_dense_prepare(o, &err), CORE_OK);
    core_ode_dense(o, 0.4, 1, NULL, &y);
    T_CHECK_ABS(y, 1.37, 1e-14);
    T_CHECK_EQ(core_ode_step(o, 5.0, NULL, &err), CORE_OK); /* [1, 2] */
    lim = 2.5;                                              /* [2, 3] fails */
    core_err_clear(&err);
    T_CHECK_EQ(core_ode_step(o, 5.0, NULL, &err), CORE_E_NONFINITE);
    core_err_clear(&err);
    T_CHECK_EQ(core_ode_dense_prepare(o, &err), CORE_E_INVALID);
    /* unknown method */
    p.method = (core_ode_method)9;
    T_CHECK_EQ(core_ode_init(o, 0.0, &y0, rhs_fail_late, NULL, &lim, &p, NULL), CORE_E_INVALID);
    core_ode_destroy(o);
}
