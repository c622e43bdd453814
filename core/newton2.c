/* core/newton2.c — damped 2-D Newton of the bearing equilibria (core/newton2.h). */
#include "core/newton2.h"

#include <math.h>

/* d = K^-1 r, or the fallbacks of core/newton2.h. */
static void newton_step(const double K[4], double r0, double r1, double rn, double *dX, double *dY)
{
    double det = K[0] * K[3] - K[2] * K[1];
    if (isfinite(det) && fabs(det) > 1e-12 * (K[0] + K[3]) * (K[0] + K[3])) {
        *dX = (K[3] * r0 - K[2] * r1) / det;
        *dY = (-K[1] * r0 + K[0] * r1) / det;
    } else if (K[0] + K[3] > 0) {
        /* rank-1 stiffness (a single pad): the minimum-norm step r / trace */
        *dX = r0 / (K[0] + K[3]);
        *dY = r1 / (K[0] + K[3]);
    } else {
        *dX = 0.05 * r0 / (rn > 0 ? rn : 1); /* no stiffness at all: nudge */
        *dY = 0.05 * r1 / (rn > 0 ? rn : 1);
    }
}

core_code core_newton2_solve(const core_newton2_ops *ops,
                             void *ctx,
                             const double W[2],
                             size_t max_iter,
                             double e[2],
                             double F[2],
                             size_t *iters,
                             core_newton2_status *status,
                             core_err *err)
{
    size_t it = 0;
    *status = CORE_NEWTON2_CONVERGED;
    for (;;) {
        double r0 = F[0] + W[0], r1 = F[1] + W[1], rn = hypot(r0, r1);
        if (ops->converged(ctx, e, rn))
            break;
        if (it >= max_iter) {
            *status = CORE_NEWTON2_MAX_ITER;
            break;
        }
        it++;
        double K[4], dX, dY;
        core_code rc = ops->stiffness(ctx, e, K, err);
        if (rc != CORE_OK)
            return rc;
        newton_step(K, r0, r1, rn, &dX, &dY);
        double t = 1, en[2], Fn[2];
        int accepted = 0;
        for (int half = 0; half < CORE_NEWTON2_HALVINGS; half++, t *= 0.5) {
            en[0] = e[0] + t * dX;
            en[1] = e[1] + t * dY;
            rc = ops->force(ctx, en, Fn, err);
            if (rc == CORE_E_INVALID && err->code == CORE_OK)
                continue; /* the film cannot take the point: a shorter step */
            if (rc != CORE_OK)
                return rc;
            if (hypot(Fn[0] + W[0], Fn[1] + W[1]) < (1 - 1e-4 * t) * rn ||
                half == CORE_NEWTON2_HALVINGS - 1) {
                accepted = 1;
                break;
            }
        }
        if (!accepted) {
            *status = CORE_NEWTON2_STALLED;
            break;
        }
        ops->accept(ctx);
        e[0] = en[0];
        e[1] = en[1];
        F[0] = Fn[0];
        F[1] = Fn[1];
    }
    *iters = it;
    return CORE_OK;
}
