/* core/lsq.h — nonlinear least squares by Levenberg–Marquardt (Marquardt 1963, his diagonal
 * scaling): minimise |r(x)|^2 over x (n unknowns, m >= 1 residuals).
 *
 * Each iteration takes the Jacobian by central differences (step fd_step typ_k in unknown k)
 * and solves the damped normal equations (J^T J + lambda diag J^T J) dx = -J^T r with LAPACK
 * dposv (Cholesky). A step is kept when it does not raise |r|^2 (lambda / lambda_down), else
 * lambda * lambda_up and the step is tried again (up to max_tries); no step lowering |r|^2 at
 * all means a minimum to working precision. Converged: a kept step with |dx_k| <= tol
 * (|x_k| + typ_k) for every k, or a decrease of |r|^2 by <= tol^2 |r|^2, or |r| = 0.
 *
 * Why the normal equations (dposv) and not the augmented system [J; sqrt(lambda) D] (dgels):
 * the unknowns are few (n <= 5 for api's calibrate), J^T J is also what the covariance needs
 * (s^2 (J^T J)^{-1}, below), a failed factorisation is the signal to raise lambda, and the
 * Marquardt scaling makes the step independent of the units of x (metres against a stiffness
 * factor of 1) — the accuracy the squared condition number costs is far below the model's. */
#ifndef CORE_LSQ_H
#define CORE_LSQ_H

#include <stddef.h>

#include "core/err.h"
#include "core/progress.h"

/* r (m values) at x (n values). A failure at the start or while differencing is returned by
 * core_lsq_solve; at a trial step it rejects the step (a point the model cannot take, e.g. no
 * stationary point), except CORE_E_NOMEM and CORE_E_CANCELLED, which are returned. */
typedef core_code (*core_lsq_fn)(void *ctx, const double *x, double *r, core_err *err);

typedef struct core_lsq_opts {
    double lambda0;     /* 1e-3: damping of the first step */
    double lambda_up;   /* 10: lambda *= after a rejected step */
    double lambda_down; /* 10: lambda /= after a kept step */
    double lambda_min;  /* 1e-12: lambda never falls below */
    int max_tries;      /* 30: damped steps tried per iteration */
    int max_iter;       /* 50: iterations (Jacobians) */
    double tol;         /* 1e-10: relative step and residual change (see above) */
    double fd_step;     /* 1e-6: central-difference step, relative to typ */
    /* 1e-24: unknown k has no influence when (J^T J)_kk typ_k^2 <= influence (|r(x0)|^2 + 1)
     * (CORE_E_SINGULAR, result.singular = k): the fit could not determine it */
    double influence;
} core_lsq_opts;

/* The defaults above. */
void core_lsq_opts_init(core_lsq_opts *o);

typedef struct core_lsq_result {
    int iterations;  /* Jacobians taken */
    int converged;   /* 1: a criterion above held; 0: max_iter reached */
    double f0, f;    /* |r|^2 at the start and at the solution */
    size_t singular; /* with CORE_E_SINGULAR: the unknown without influence, else (size_t)-1 */
    /* cov (when given): s^2 (J^T J)^{-1} from the last Jacobian, s^2 = f / (m - n); cov_ok 0
     * (cov's contents then undefined) when m <= n or J^T J is not positive definite */
    int cov_ok;
} core_lsq_result;

/* Minimise |fn(x)|^2 from x (n, overwritten by the solution). typ (n): typical magnitudes
 * (> 0) setting the difference steps and the step tolerance. r (m): the residual at the
 * solution on return. cov (n x n, column-major) may be NULL. progress (may be NULL) is
 * called before each iteration with iteration / max_iter; nonzero cancels
 * (CORE_E_CANCELLED). Returns CORE_OK (res->converged tells whether a criterion held),
 * CORE_E_SINGULAR (res->singular), CORE_E_INVALID (bad arguments), CORE_E_NOMEM, or fn's
 * error. opts NULL: the defaults. */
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
                         core_err *err);

/* Least-squares line y = a + b x over n points, in closed form (mean-centred sums): a, b,
 * their standard errors sa, sb (n >= 3; 0 with n == 2) and r^2. CORE_E_DIM (n < 2), CORE_E_SINGULAR
 * (all x equal). */
core_code core_lsq_line(const double *x,
                        const double *y,
                        size_t n,
                        double *a,
                        double *b,
                        double *sa,
                        double *sb,
                        double *r2,
                        core_err *err);

#endif
