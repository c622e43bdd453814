/* core/ode.c — Dormand-Prince 5(4) with PI control, dense output, events (see core/ode.h). */
#include "core/ode.h"

#include <math.h>
#include <string.h>

#include "core/mem.h"

/* Dormand & Prince (1980) tableau, error weights (5th minus embedded 4th order) and Shampine's
 * (1986) dense-output coefficients, as tabulated by Hairer, Norsett & Wanner (dopri5). */
static const double C2 = 1.0 / 5.0, C3 = 3.0 / 10.0, C4 = 4.0 / 5.0, C5 = 8.0 / 9.0;
static const double A21 = 1.0 / 5.0;
static const double A31 = 3.0 / 40.0, A32 = 9.0 / 40.0;
static const double A41 = 44.0 / 45.0, A42 = -56.0 / 15.0, A43 = 32.0 / 9.0;
static const double A51 = 19372.0 / 6561.0, A52 = -25360.0 / 2187.0, A53 = 64448.0 / 6561.0,
                    A54 = -212.0 / 729.0;
static const double A61 = 9017.0 / 3168.0, A62 = -355.0 / 33.0, A63 = 46732.0 / 5247.0,
                    A64 = 49.0 / 176.0, A65 = -5103.0 / 18656.0;
static const double A71 = 35.0 / 384.0, A73 = 500.0 / 1113.0, A74 = 125.0 / 192.0,
                    A75 = -2187.0 / 6784.0, A76 = 11.0 / 84.0;
static const double E1 = 71.0 / 57600.0, E3 = -71.0 / 16695.0, E4 = 71.0 / 1920.0,
                    E5 = -17253.0 / 339200.0, E6 = 22.0 / 525.0, E7 = -1.0 / 40.0;
static const double D1 = -12715105075.0 / 11282082432.0, D3 = 87487479700.0 / 32700410799.0,
                    D4 = -10690763975.0 / 1880347072.0, D5 = 701980252875.0 / 199316789632.0,
                    D6 = -1453857185.0 / 822651844.0, D7 = 69997945.0 / 29380423.0;

struct core_ode {
    size_t n, n_ev;
    double *blk;                    /* the one allocation holding every vector */
    double *y, *f;                  /* state at t and f(t, y) (= k1 of the next step) */
    double *k2, *k3, *k4, *k5, *k6; /* stages */
    double *ynew, *fnew;            /* candidate end state and f there (k7, FSAL) */
    double *ytmp;                   /* stage argument / interpolation scratch */
    double *r1, *r2, *r3, *r4, *r5; /* dense-output coefficients of the last step */
    double *atol;                   /* per-component absolute tolerance */
    double *g0, *g1, *gs;           /* events at step start, at a sample, scratch */
    double t, t_prev, h, facold;
    int reject_last, ready;
    core_ode_rhs_fn rhs;
    core_ode_event_fn ev;
    void *ctx;
    core_ode_params p;
    core_ode_stats st;
};

void core_ode_params_default(core_ode_params *p)
{
    memset(p, 0, sizeof *p);
    p->rtol = 1e-8;
    p->atol = 1e-10;
    p->atol_v = NULL;
    p->h_init = 0.0;
    p->h_max = 0.0;
    p->h_min = 0.0;
    p->safety = 0.9;
    p->fac_min = 0.2;
    p->fac_max = 10.0;
    p->beta = 0.04;
    p->max_reject = 50;
    p->event_samples = 3;
    p->event_tol = 1e-12;
}

core_code core_ode_create(size_t n, size_t n_events, core_ode **out, core_err *err)
{
    *out = NULL;
    if (n == 0)
        return core_err_set(err, CORE_E_DIM, __func__, "an ODE system needs at least one equation");
    if (n > ((size_t)-1) / (32 * sizeof(double)) || n_events > ((size_t)-1) / (8 * sizeof(double)))
        return core_err_set(err, CORE_E_LIMIT, __func__, "ODE system too large");
    core_ode *o = core_calloc(1, sizeof *o);
    if (!o)
        return core_err_set(err, CORE_E_NOMEM, __func__, "out of memory for the integrator");
    o->n = n;
    o->n_ev = n_events;
    /* One block: 16 vectors of n, 3 of n_events. */
    double *blk = core_malloc((16 * n + 3 * n_events) * sizeof(double));
    if (!blk) {
        core_free(o);
        return core_err_set(err, CORE_E_NOMEM, __func__, "out of memory for the integrator");
    }
    double **v[] = {&o->y,    &o->f,    &o->k2, &o->k3, &o->k4, &o->k5, &o->k6, &o->ynew,
                    &o->fnew, &o->ytmp, &o->r1, &o->r2, &o->r3, &o->r4, &o->r5, &o->atol};
    size_t nv = sizeof v / sizeof v[0];
    for (size_t i = 0; i < nv; i++)
        *v[i] = blk + i * n;
    o->blk = blk;
    o->g0 = blk + 16 * n;
    o->g1 = o->g0 + n_events;
    o->gs = o->g1 + n_events;
    memset(blk, 0, (16 * n + 3 * n_events) * sizeof(double));
    core_ode_params_default(&o->p);
    *out = o;
    return CORE_OK;
}

void core_ode_destroy(core_ode *ode)
{
    if (!ode)
        return;
    core_free(ode->blk);
    core_free(ode);
}

static double scaled_norm(const core_ode *o, const double *v, const double *ya, const double *yb)
{
    double s = 0.0;
    for (size_t i = 0; i < o->n; i++) {
        double m = fabs(ya[i]);
        if (yb && fabs(yb[i]) > m)
            m = fabs(yb[i]);
        double sc = o->atol[i] + o->p.rtol * m;
        double e = v[i] / sc;
        s += e * e;
    }
    return sqrt(s / (double)o->n);
}

static core_code call_rhs(core_ode *o, double t, const double *y, double *f, core_err *err)
{
    o->st.n_rhs++;
    return o->rhs(o->ctx, t, y, f, err);
}

/* Hairer's initial step: h0 from |y0| / |f0|, then the second-derivative estimate. */
static core_code initial_step(core_ode *o, core_err *err)
{
    size_t n = o->n;
    double d0 = scaled_norm(o, o->y, o->y, NULL), d1 = scaled_norm(o, o->f, o->y, NULL);
    double h0 = (d0 < 1e-5 || d1 < 1e-5) ? 1e-6 : 0.01 * d0 / d1;
    if (o->p.h_max > 0 && h0 > o->p.h_max)
        h0 = o->p.h_max;
    for (size_t i = 0; i < n; i++)
        o->ytmp[i] = o->y[i] + h0 * o->f[i];
    core_code rc = call_rhs(o, o->t + h0, o->ytmp, o->k2, err);
    if (rc != CORE_OK)
        return rc;
    for (size_t i = 0; i < n; i++)
        o->k3[i] = (o->k2[i] - o->f[i]) / h0;
    double d2 = scaled_norm(o, o->k3, o->y, NULL);
    double dm = d1 > d2 ? d1 : d2;
    double h1 = dm <= 1e-15 ? fmax(1e-6, h0 * 1e-3) : pow(0.01 / dm, 0.2);
    double h = fmin(100.0 * h0, h1);
    if (o->p.h_max > 0 && h > o->p.h_max)
        h = o->p.h_max;
    o->h = h;
    return CORE_OK;
}

core_code core_ode_init(core_ode *ode,
                        double t0,
                        const double *y0,
                        core_ode_rhs_fn rhs,
                        core_ode_event_fn ev,
                        void *ctx,
                        const core_ode_params *par,
                        core_err *err)
{
    core_ode *o = ode;
    o->ready = 0;
    if (par)
        o->p = *par;
    else
        core_ode_params_default(&o->p);
    const core_ode_params *p = &o->p;
    if (!rhs || !(p->rtol >= 0.0) || !isfinite(p->rtol) || !(p->safety > 0.0 && p->safety <= 1.0) ||
        !(p->fac_min > 0.0 && p->fac_min < 1.0) || !(p->fac_max > 1.0) ||
        !(p->beta >= 0.0 && p->beta < 0.2) || p->max_reject < 1 || p->event_samples < 0 ||
        !(p->event_tol > 0.0) || !(p->h_max >= 0.0) || !(p->h_min >= 0.0) || !(p->h_init >= 0.0) ||
        !isfinite(t0))
        return core_err_set(err, CORE_E_INVALID, __func__, "invalid integrator parameters");
    for (size_t i = 0; i < o->n; i++) {
        double a = p->atol_v ? p->atol_v[i] : p->atol;
        if (!(a >= 0.0) || !isfinite(a) || (a == 0.0 && p->rtol == 0.0))
            return core_err_set(
                err, CORE_E_INVALID, __func__,
                "absolute tolerance %zu must be >= 0 and finite (> 0 when rtol = 0)", i);
        o->atol[i] = a;
        if (!isfinite(y0[i]))
            return core_err_set(err, CORE_E_NONFINITE, __func__, "initial state %zu is not finite",
                                i);
    }
    o->p.atol_v = NULL; /* copied into o->atol; the caller's array is not kept */
    memcpy(o->y, y0, o->n * sizeof(double));
    o->t = o->t_prev = t0;
    o->rhs = rhs;
    o->ev = o->n_ev ? ev : NULL;
    o->ctx = ctx;
    o->facold = 1e-4;
    o->reject_last = 0;
    memset(&o->st, 0, sizeof o->st);
    core_code rc = call_rhs(o, t0, o->y, o->f, err);
    if (rc != CORE_OK)
        return rc;
    if (p->h_init > 0.0) {
        o->h = p->h_init;
        if (p->h_max > 0 && o->h > p->h_max)
            o->h = p->h_max;
    } else {
        rc = initial_step(o, err);
        if (rc != CORE_OK)
            return rc;
    }
    /* Dense output before the first step: constant y0 (r2..r5 = 0). */
    memcpy(o->r1, o->y, o->n * sizeof(double));
    memset(o->r2, 0, o->n * sizeof(double));
    memset(o->r3, 0, o->n * sizeof(double));
    memset(o->r4, 0, o->n * sizeof(double));
    memset(o->r5, 0, o->n * sizeof(double));
    if (o->ev)
        o->ev(o->ctx, t0, o->y, o->g0);
    o->ready = 1;
    return CORE_OK;
}

/* One Dormand-Prince attempt of size h from (t, y, f): ynew, fnew, and the scaled error. */
static core_code attempt(core_ode *o, double h, double *errn, core_err *err)
{
    size_t n = o->n;
    const double *y = o->y, *k1 = o->f;
    double *yt = o->ytmp, t = o->t;
    core_code rc;
    for (size_t i = 0; i < n; i++)
        yt[i] = y[i] + h * A21 * k1[i];
    if ((rc = call_rhs(o, t + C2 * h, yt, o->k2, err)) != CORE_OK)
        return rc;
    for (size_t i = 0; i < n; i++)
        yt[i] = y[i] + h * (A31 * k1[i] + A32 * o->k2[i]);
    if ((rc = call_rhs(o, t + C3 * h, yt, o->k3, err)) != CORE_OK)
        return rc;
    for (size_t i = 0; i < n; i++)
        yt[i] = y[i] + h * (A41 * k1[i] + A42 * o->k2[i] + A43 * o->k3[i]);
    if ((rc = call_rhs(o, t + C4 * h, yt, o->k4, err)) != CORE_OK)
        return rc;
    for (size_t i = 0; i < n; i++)
        yt[i] = y[i] + h * (A51 * k1[i] + A52 * o->k2[i] + A53 * o->k3[i] + A54 * o->k4[i]);
    if ((rc = call_rhs(o, t + C5 * h, yt, o->k5, err)) != CORE_OK)
        return rc;
    for (size_t i = 0; i < n; i++)
        yt[i] = y[i] + h * (A61 * k1[i] + A62 * o->k2[i] + A63 * o->k3[i] + A64 * o->k4[i] +
                            A65 * o->k5[i]);
    if ((rc = call_rhs(o, t + h, yt, o->k6, err)) != CORE_OK)
        return rc;
    for (size_t i = 0; i < n; i++)
        o->ynew[i] = y[i] + h * (A71 * k1[i] + A73 * o->k3[i] + A74 * o->k4[i] + A75 * o->k5[i] +
                                 A76 * o->k6[i]);
    if ((rc = call_rhs(o, t + h, o->ynew, o->fnew, err)) != CORE_OK)
        return rc;
    /* Error vector into k2 (no longer needed: the dense output does not use it). */
    for (size_t i = 0; i < n; i++)
        o->k2[i] = h * (E1 * k1[i] + E3 * o->k3[i] + E4 * o->k4[i] + E5 * o->k5[i] + E6 * o->k6[i] +
                        E7 * o->fnew[i]);
    *errn = scaled_norm(o, o->k2, y, o->ynew);
    return CORE_OK;
}

/* Shampine's continuous extension for the step just attempted (uses y, f, k3..k6, fnew). */
static void dense_prepare(core_ode *o, double h)
{
    for (size_t i = 0; i < o->n; i++) {
        double dy = o->ynew[i] - o->y[i], bspl = h * o->f[i] - dy;
        o->r1[i] = o->y[i];
        o->r2[i] = dy;
        o->r3[i] = bspl;
        o->r4[i] = dy - h * o->fnew[i] - bspl;
        o->r5[i] = h * (D1 * o->f[i] + D3 * o->k3[i] + D4 * o->k4[i] + D5 * o->k5[i] +
                        D6 * o->k6[i] + D7 * o->fnew[i]);
    }
}

static double dense_one(const core_ode *o, size_t i, double th)
{
    double th1 = 1.0 - th;
    return o->r1[i] + th * (o->r2[i] + th1 * (o->r3[i] + th * (o->r4[i] + th1 * o->r5[i])));
}

/* Dense output on the step [t0, t0 + h] being examined (coefficients prepared). */
static void dense_all(const core_ode *o, double t0, double h, double t, double *y)
{
    double th = h > 0 ? (t - t0) / h : 0.0;
    for (size_t i = 0; i < o->n; i++)
        y[i] = dense_one(o, i, th);
}

void core_ode_dense(const core_ode *ode, double t, size_t n_comp, const size_t *comp, double *y)
{
    double h = ode->t - ode->t_prev;
    double th = h > 0 ? (t - ode->t_prev) / h : 0.0;
    if (th < 0.0)
        th = 0.0;
    if (th > 1.0)
        th = 1.0;
    if (n_comp > ode->n)
        n_comp = ode->n;
    for (size_t j = 0; j < n_comp; j++)
        y[j] = dense_one(ode, comp ? comp[j] : j, th);
}

static int crosses(double a, double b)
{
    return (a < 0.0 && b >= 0.0) || (a > 0.0 && b <= 0.0);
}

/* Illinois root of event k on [ta, tb] (crosses(ga, gb)) on the prepared dense output. */
static double
locate(core_ode *o, size_t k, double t0, double h, double ta, double ga, double tb, double gb)
{
    double tol = o->p.event_tol;
    int side = 0;
    for (int it = 0; it < 200 && fabs(tb - ta) > tol; it++) {
        double tc = (ta * gb - tb * ga) / (gb - ga);
        if (!(tc > fmin(ta, tb) && tc < fmax(ta, tb)))
            tc = 0.5 * (ta + tb);
        dense_all(o, t0, h, tc, o->ytmp);
        o->ev(o->ctx, tc, o->ytmp, o->gs);
        double gc = o->gs[k];
        if (gc == 0.0)
            return tc;
        if (crosses(ga, gc)) {
            tb = tc;
            gb = gc;
            if (side == -1)
                ga *= 0.5;
            side = -1;
        } else {
            ta = tc;
            ga = gc;
            if (side == 1)
                gb *= 0.5;
            side = 1;
        }
    }
    return tb; /* on the far side of the root: the event has happened at the cut */
}

/* Earliest event root in (t0 + tmin, t0 + h] of the prepared step; *k = -1 when none.
 * tmin (>= event_tol) is the minimum cut: a root closer than that to t0 is the crossing that
 * ended the previous step (its end state may sit on either side of g = 0 by round-off or by
 * the RK step's own error) and is ignored, so the same crossing never cuts a second,
 * near-empty step. */
static double find_event(core_ode *o, double t0, double h, double tmin, int *kout)
{
    *kout = -1;
    double best = t0 + h;
    int ns = o->p.event_samples;
    for (size_t k = 0; k < o->n_ev; k++) {
        double ta = t0, ga = o->g0[k];
        for (int j = 1; j <= ns + 1; j++) {
            double tb = j == ns + 1 ? t0 + h : t0 + h * (double)j / (double)(ns + 1);
            if (tb > best)
                break;
            if (j == ns + 1) {
                o->ev(o->ctx, tb, o->ynew, o->gs);
            } else {
                dense_all(o, t0, h, tb, o->ytmp);
                o->ev(o->ctx, tb, o->ytmp, o->gs);
            }
            double gb = o->gs[k];
            if (crosses(ga, gb)) {
                double r = locate(o, k, t0, h, ta, ga, tb, gb);
                if (r - t0 > tmin) {
                    if (r < best || *kout < 0) {
                        best = r;
                        *kout = (int)k;
                    }
                    break;
                }
            }
            ta = tb;
            ga = gb;
        }
    }
    return best;
}

static void commit(core_ode *o, double h)
{
    double *s;
    o->t_prev = o->t;
    o->t = o->t + h;
    s = o->y;
    o->y = o->ynew;
    o->ynew = s;
    s = o->f;
    o->f = o->fnew;
    o->fnew = s;
}

core_code core_ode_step(core_ode *ode, double t_stop, int *event, core_err *err)
{
    core_ode *o = ode;
    if (event)
        *event = -1;
    if (!o->ready)
        return core_err_set(err, CORE_E_INVALID, __func__, "integrator used before init");
    if (!(t_stop > o->t))
        return core_err_set(err, CORE_E_INVALID, __func__, "t_stop %.17g is not after t %.17g",
                            t_stop, o->t);
    const core_ode_params *p = &o->p;
    double expo1 = 0.2 - p->beta * 0.75;
    double hmin = p->h_min > 0 ? p->h_min : 1e-14 * fabs(o->t) + 1e-300;
    /* Minimum cut at an event: the root tolerance, but never below hmin, so that a cut step
     * always moves t by many ulps even late in a long run. */
    double tmin = fmax(p->event_tol, hmin);
    int root_retried = 0; /* a rejected attempt has already been retried up to its root */
    for (int tries = 0;; tries++) {
        double h = o->h;
        if (p->h_max > 0 && h > p->h_max)
            h = p->h_max;
        int last = 0;
        if (o->t + h >= t_stop || o->t + 1.01 * h >= t_stop) {
            h = t_stop - o->t;
            last = 1;
        }
        if (h < hmin)
            return core_err_set(err, CORE_E_NOCONV, __func__,
                                "step size %.3g underflow at t = %.17g", h, o->t);
        double en;
        core_code rc = attempt(o, h, &en, err);
        if (rc != CORE_OK)
            return rc;
        if (!isfinite(en)) {
            o->st.rejected++;
            o->h = h * p->fac_min;
            o->reject_last = 1;
            if (tries + 1 >= p->max_reject)
                return core_err_set(err, CORE_E_NONFINITE, __func__,
                                    "the solution is not finite near t = %.17g", o->t);
            continue;
        }
        double fac11 = pow(en, expo1);
        if (en <= 1.0) {
            double fac = fac11 / pow(o->facold, p->beta);
            fac = fmax(1.0 / p->fac_max, fmin(1.0 / p->fac_min, fac / p->safety));
            double hnew = h / fac;
            if (o->reject_last && hnew > h)
                hnew = h;
            o->facold = fmax(en, 1e-4);
            o->reject_last = 0;
            if (last && h < o->h && hnew < o->h)
                hnew = o->h; /* a step shortened to t_stop says little about the next one */
            if (p->h_max > 0 && hnew > p->h_max)
                hnew = p->h_max;
            dense_prepare(o, h);
            int k = -1;
            if (o->ev) {
                double tr = find_event(o, o->t, h, tmin, &k);
                if (k >= 0 && tr < o->t + h) {
                    /* Cut the step at the root: recompute a true RK step to it. */
                    double hc = tr - o->t, en2;
                    rc = attempt(o, hc, &en2, err);
                    if (rc != CORE_OK)
                        return rc;
                    dense_prepare(o, hc);
                    h = hc;
                    last = 0;
                    o->st.events++;
                } else if (k >= 0) {
                    o->st.events++;
                }
            }
            commit(o, h);
            if (last)
                o->t = t_stop; /* land exactly */
            o->h = hnew;
            o->st.steps++;
            if (o->ev)
                o->ev(o->ctx, o->t, o->y, o->g0);
            if (event)
                *event = k;
            return CORE_OK;
        }
        o->st.rejected++;
        double hctl = h / fmin(1.0 / p->fac_min, fac11 / p->safety); /* < h: en > 1 */
        o->h = hctl;
        o->reject_last = 1;
        if (o->ev) {
            /* A rejected step that crosses an event was most likely rejected because of the
             * kink there: retry up to the root (located on this attempt's dense output), where
             * the solution is smooth, instead of shrinking blindly across it. Two rules keep
             * this from looping (a stiff contact, kC = 1e11 N/m, chattering at r = delta used
             * to end in "50 rejected steps in a row", tests/core/test_ode.c):
             * - the root must lie inside the attempt by more than the minimum cut tmin. An
             *   attempt that already ends on the root (it was the retry; its end sits just
             *   past g = 0, as locate leaves it) finds that same root again, and "retrying"
             *   it would repeat the identical rejected attempt forever. Its error is not the
             *   kink's, so the controller's reduction is the right answer.
             * - the full jump to the root is made once per step; a later rejected attempt
             *   takes min(root, controller), so every retry shrinks h by at least the
             *   controller's factor (>= 1 / safety) and the loop ends in an accepted step,
             *   or at hmin / max_reject with CORE_E_NOCONV when the problem really is bad. */
            o->ev(o->ctx, o->t + h, o->ynew, o->g1);
            int any = 0;
            for (size_t k = 0; k < o->n_ev; k++)
                any |= crosses(o->g0[k], o->g1[k]);
            if (any) {
                int k = -1;
                dense_prepare(o, h);
                double hr = find_event(o, o->t, h, tmin, &k) - o->t;
                if (k >= 0 && hr < h - tmin) {
                    o->h = root_retried ? fmin(hr, hctl) : hr;
                    root_retried = 1;
                }
            }
        }
        if (tries + 1 >= p->max_reject)
            return core_err_set(err, CORE_E_NOCONV, __func__,
                                "%d rejected steps in a row at t = %.17g", p->max_reject, o->t);
    }
}

double core_ode_t(const core_ode *ode)
{
    return ode->t;
}
double core_ode_t_prev(const core_ode *ode)
{
    return ode->t_prev;
}
const double *core_ode_y(const core_ode *ode)
{
    return ode->y;
}
const double *core_ode_f(const core_ode *ode)
{
    return ode->f;
}
double core_ode_h(const core_ode *ode)
{
    return ode->h;
}
void core_ode_get_stats(const core_ode *ode, core_ode_stats *out)
{
    *out = ode->st;
}
