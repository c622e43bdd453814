/* core/newton2.h — the damped 2-D Newton iteration of the journal bearings' static
 * equilibrium (core/bearing_plain.c, core/bearing_tilt.c): find the journal position e
 * (dimensionless, e / clearance) where the film force balances the load, r(e) = F(e) + W = 0,
 * with dF/de = -K (K the film's static stiffness, column-major 2 x 2).
 *
 * Step d = K^-1 r; when K is singular (|det| <= 1e-12 trace^2: a single pad gives a rank-1
 * stiffness) the minimum-norm step r / trace, and with no stiffness at all a nudge of 0.05
 * along r. Backtracking: t = 1, 1/2, ... (CORE_NEWTON2_HALVINGS tries); a trial is kept when
 * |r| falls by the fraction 1e-4 t (Armijo's sufficient decrease), or at the last try. */
#ifndef CORE_NEWTON2_H
#define CORE_NEWTON2_H

#include <stddef.h>

#include "core/err.h"

#define CORE_NEWTON2_HALVINGS 40

/* What the bearing provides (ctx its workspace). */
typedef struct core_newton2_ops {
    /* converged at e with residual norm rn? (each bearing has its own reference force) */
    int (*converged)(void *ctx, const double e[2], double rn);
    /* K at the current point e (after the last accepted trial, or the start) */
    core_code (*stiffness)(void *ctx, const double e[2], double K[4], core_err *err);
    /* the film force F at a trial point; CORE_E_INVALID with err left clear when the film
     * cannot take the point (the trial is skipped), any other error stops the iteration */
    core_code (*force)(void *ctx, const double e[2], double F[2], core_err *err);
    /* the last trial is the new current point */
    void (*accept)(void *ctx);
} core_newton2_ops;

typedef enum core_newton2_status {
    CORE_NEWTON2_CONVERGED = 0,
    CORE_NEWTON2_MAX_ITER, /* not converged within max_iter steps */
    CORE_NEWTON2_STALLED   /* no feasible trial along a step */
} core_newton2_status;

/* Balance the load W (the residual is r = F + W) from e (overwritten) where the force is F
 * (overwritten: the force at the final e). *iters: steps taken. Returns CORE_OK with *status
 * (the caller words a failure: it knows the units), or the first error of a callback. err must
 * not be NULL (it tells a skipped trial from a failed one). */
core_code core_newton2_solve(const core_newton2_ops *ops,
                             void *ctx,
                             const double W[2],
                             size_t max_iter,
                             double e[2],
                             double F[2],
                             size_t *iters,
                             core_newton2_status *status,
                             core_err *err);

#endif
