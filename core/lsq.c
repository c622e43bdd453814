/* core/lsq.c — Levenberg–Marquardt over LAPACK dposv (see core/lsq.h for the method and why
 * the normal equations). */
#include "core/lsq.h"

#include <lapacke.h>
#include <math.h>
#include <string.h>

#include "core/mem.h"

void core_lsq_opts_init(core_lsq_opts *o)
{
    o->lambda0 = 1e-3;
    o->lambda_up = 10;
    o->lambda_down = 10;
    o->lambda_min = 1e-12;
    o->max_tries = 30;
    o->max_iter = 50;
    o->tol = 1e-10;
    o->fd_step = 1e-6;
    o->influence = 1e-24;
}

static double sumsq(const double *r, size_t m)
{
    double s = 0;
    for (size_t i = 0; i < m; i++)
        s += r[i] * r[i];
    return s;
}

/* Solve the n x n SPD a (column-major, destroyed) against nrhs columns b (overwritten by
 * the solution): 0, or nonzero when a is not positive definite. */
static int spd_solve(double *a, double *b, size_t n, size_t nrhs)
{
    lapack_int ln = (lapack_int)n;
    return LAPACKE_dposv_work(LAPACK_COL_MAJOR, 'L', ln, (lapack_int)nrhs, a, ln, b, ln) != 0;
}

/* One solve: the problem, the options and the working arrays (one block). */
typedef struct lsq {
    core_lsq_fn fn;
    void *ctx;
    size_t m, n;
    const core_lsq_opts *o;
    const double *typ;
    double *jac;        /* m x n, column-major */
    double *rt;         /* m: trial residual */
    double *xt, *g, *d; /* n: trial point, J^T r, step */
    double *a, *ad;     /* n x n: J^T J and its damped copy */
    double *x, *r;      /* the caller's current point and residual */
    double f, lambda;   /* |r|^2 at x, damping */
} lsq;

/* Central-difference Jacobian at s->x into s->jac. */
static core_code jacobian(lsq *s, core_err *err)
{
    size_t m = s->m, n = s->n;
    for (size_t k = 0; k < n; k++) {
        double h = s->o->fd_step * s->typ[k];
        memcpy(s->xt, s->x, n * sizeof *s->xt);
        s->xt[k] = s->x[k] + h;
        core_code rc = s->fn(s->ctx, s->xt, s->rt, err);
        if (rc != CORE_OK)
            return rc;
        for (size_t i = 0; i < m; i++)
            s->jac[i + k * m] = s->rt[i];
        s->xt[k] = s->x[k] - h;
        rc = s->fn(s->ctx, s->xt, s->rt, err);
        if (rc != CORE_OK)
            return rc;
        for (size_t i = 0; i < m; i++)
            s->jac[i + k * m] = (s->jac[i + k * m] - s->rt[i]) / (2 * h);
    }
    return CORE_OK;
}

/* g = J^T r, a = J^T J. */
static void normal_equations(lsq *s)
{
    size_t m = s->m, n = s->n;
    const double *jac = s->jac;
    for (size_t k = 0; k < n; k++) {
        s->g[k] = 0;
        for (size_t i = 0; i < m; i++)
            s->g[k] += jac[i + k * m] * s->r[i];
        for (size_t l = 0; l < n; l++) {
            double v = 0;
            for (size_t i = 0; i < m; i++)
                v += jac[i + k * m] * jac[i + l * m];
            s->a[k + l * n] = v;
        }
    }
}

static core_code check_args(
    size_t m, size_t n, const double *x, const double *typ, const core_lsq_opts *o, core_err *err)
{
    if (m == 0 || n == 0)
        return core_err_set(err, CORE_E_DIM, "core_lsq_solve",
                            "needs at least one residual and one unknown (m = %zu, n = %zu)", m, n);
    for (size_t k = 0; k < n; k++)
        if (!(typ[k] > 0) || !isfinite(typ[k]) || !isfinite(x[k]))
            return core_err_set(err, CORE_E_INVALID, "core_lsq_solve",
                                "unknown %zu needs a finite start and a typical size > 0", k);
    if (!(o->lambda0 >= 0) || !(o->lambda_up > 1) || !(o->lambda_down > 1) ||
        !(o->lambda_min >= 0) || o->max_tries < 1 || o->max_iter < 1 || !(o->tol > 0) ||
        !(o->fd_step > 0) || !(o->influence >= 0))
        return core_err_set(err, CORE_E_INVALID, "core_lsq_solve", "invalid options");
    return CORE_OK;
}

/* The damped steps of one iteration: the first that does not raise |r|^2 is kept (x, r, f
 * and lambda updated, *kept 1, *converged by the criteria of core/lsq.h). */
static core_code damped_steps(lsq *s, int *kept, int *converged, core_err *err)
{
    size_t m = s->m, n = s->n;
    const core_lsq_opts *o = s->o;
    *kept = 0;
    for (int tries = 0; tries < o->max_tries; tries++) {
        memcpy(s->ad, s->a, n * n * sizeof *s->ad);
        for (size_t k = 0; k < n; k++) {
            s->ad[k + k * n] *= 1 + s->lambda;
            s->d[k] = -s->g[k];
        }
        if (spd_solve(s->ad, s->d, n, 1) != 0) {
            s->lambda *= o->lambda_up;
            continue;
        }
        for (size_t k = 0; k < n; k++)
            s->xt[k] = s->x[k] + s->d[k];
        core_err e2;
        core_err_clear(&e2);
        core_code trc = s->fn(s->ctx, s->xt, s->rt, &e2);
        if (trc == CORE_E_NOMEM || trc == CORE_E_CANCELLED) {
            if (err)
                *err = e2;
            return trc;
        }
        /* a trial the model cannot take: rejected as if it raised |r|^2 */
        double ft = trc == CORE_OK ? sumsq(s->rt, m) : INFINITY;
        if (ft <= s->f) {
            int small = 1;
            for (size_t k = 0; k < n; k++)
                small &= fabs(s->d[k]) <= o->tol * (fabs(s->x[k]) + s->typ[k]);
            *converged = small || s->f - ft <= o->tol * o->tol * s->f || ft == 0;
            memcpy(s->x, s->xt, n * sizeof *s->x);
            memcpy(s->r, s->rt, m * sizeof *s->r);
            s->f = ft;
            s->lambda = fmax(s->lambda / o->lambda_down, o->lambda_min);
            *kept = 1;
            return CORE_OK;
        }
        s->lambda *= o->lambda_up;
    }
    return CORE_OK;
}

core_code core_lsq_solve(core_lsq_fn fn,
                         void *ctx,
                         size_t m,
                         size_t n,
                         double *x,
                         const double *typ,
                         const core_lsq_opts *opts,
                         core_progress_fn progress,
                         void *pctx,
                         double *r,
                         double *cov,
                         core_lsq_result *res,
                         core_err *err)
{
    core_lsq_opts def;
    if (!opts) {
        core_lsq_opts_init(&def);
        opts = &def;
    }
    memset(res, 0, sizeof *res);
    res->singular = (size_t)-1;
    core_code rc = check_args(m, n, x, typ, opts, err);
    if (rc != CORE_OK)
        return rc;
    lsq s = {fn, ctx, m, n, opts, typ, NULL, NULL, NULL, NULL, NULL, NULL, NULL, x, r, 0, 0};
    /* one block: jac (m n), rt (m), xt, g, d (n), a, ad (n n) */
    s.jac = core_malloc((m * n + m + 3 * n + 2 * n * n) * sizeof *s.jac);
    if (!s.jac)
        return core_err_set(err, CORE_E_NOMEM, "core_lsq_solve", "out of memory");
    s.rt = s.jac + m * n;
    s.xt = s.rt + m;
    s.g = s.xt + n;
    s.d = s.g + n;
    s.a = s.d + n;
    s.ad = s.a + n * n;
    rc = fn(ctx, x, r, err);
    if (rc != CORE_OK)
        goto out;
    s.f = sumsq(r, m);
    s.lambda = opts->lambda0;
    res->f0 = s.f;
    int it = 0, converged = 0;
    for (; it < opts->max_iter && !converged; it++) {
        if (progress && progress(pctx, (double)it / opts->max_iter)) {
            rc = core_err_set(err, CORE_E_CANCELLED, "core_lsq_solve", "cancelled at iteration %d",
                              it);
            goto out;
        }
        rc = jacobian(&s, err);
        if (rc != CORE_OK)
            goto out;
        normal_equations(&s);
        for (size_t k = 0; k < n; k++)
            if (!(s.a[k + k * n] * typ[k] * typ[k] > opts->influence * (res->f0 + 1))) {
                res->singular = k;
                rc = core_err_set(err, CORE_E_SINGULAR, "core_lsq_solve",
                                  "unknown %zu does not influence the residuals", k);
                goto out;
            }
        int kept = 0;
        rc = damped_steps(&s, &kept, &converged, err);
        if (rc != CORE_OK)
            goto out;
        if (!kept)
            converged = 1; /* no damped step lowers |r|^2: a minimum to working precision */
    }
    res->iterations = it;
    res->converged = converged;
    res->f = s.f;
    /* covariance s^2 (J^T J)^{-1} from the last Jacobian (at the solution within tol) */
    if (cov && m > n) {
        double s2 = s.f / (double)(m - n);
        memcpy(s.ad, s.a, n * n * sizeof *s.ad);
        for (size_t l = 0; l < n; l++)
            for (size_t k = 0; k < n; k++)
                cov[k + l * n] = k == l;
        if (spd_solve(s.ad, cov, n, n) == 0) {
            for (size_t q = 0; q < n * n; q++)
                cov[q] *= s2;
            res->cov_ok = 1;
        }
    }
out:
    core_free(s.jac);
    return rc;
}

/* ---- straight line ---- */

core_code core_lsq_line(const double *x,
                        const double *y,
                        size_t n,
                        double *a,
                        double *b,
                        double *sa,
                        double *sb,
                        double *r2,
                        core_err *err)
{
    if (n < 2)
        return core_err_set(err, CORE_E_DIM, "core_lsq_line", "needs at least two points");
    double mx = 0, my = 0;
    for (size_t i = 0; i < n; i++) {
        mx += x[i] / (double)n;
        my += y[i] / (double)n;
    }
    double sxx = 0, sxy = 0, syy = 0;
    for (size_t i = 0; i < n; i++) {
        sxx += (x[i] - mx) * (x[i] - mx);
        sxy += (x[i] - mx) * (y[i] - my);
        syy += (y[i] - my) * (y[i] - my);
    }
    if (!(sxx > 0))
        return core_err_set(err, CORE_E_SINGULAR, "core_lsq_line", "all abscissae are equal");
    *b = sxy / sxx;
    *a = my - *b * mx;
    double sse = fmax(syy - *b * sxy, 0);
    *r2 = syy > 0 ? 1 - sse / syy : 1;
    double s2 = n > 2 ? sse / (double)(n - 2) : 0;
    double sx2 = 0;
    for (size_t i = 0; i < n; i++)
        sx2 += x[i] * x[i];
    *sb = sqrt(s2 / sxx);
    *sa = sqrt(s2 * sx2 / ((double)n * sxx));
    return CORE_OK;
}
