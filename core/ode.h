/* core/ode.h — adaptive explicit Runge-Kutta integrators with step-size control, dense output
 * and event location (MODEL §8): Dormand-Prince 5(4) and Dormand-Prince 8(5,3) (DOP853).
 *
 * CORE_ODE_DOPRI5: the Dormand-Prince 5(4) pair (FSAL, 7 stages, 6 new right-hand sides per
 * step), local extrapolation (the 5th-order solution is propagated), Hairer-Norsett-Wanner's
 * PI controller (Solving ODEs I, §II.4, "dopri5": exponents 0.2 - 0.75 beta and beta), the
 * 4th-order continuous extension of Shampine (1986) for dense output, free in every step.
 * Error norm: err = sqrt(1/n sum (e_i / sc_i)^2), sc_i = atol_i + rtol max(|y0_i|, |y1_i|).
 *
 * CORE_ODE_DOP853: Dormand & Prince's 8th-order method (Prince & Dormand 1981; coefficients
 * of Hairer's dop853.f, Solving ODEs I §II.5 and §II.10): 12 stages, FSAL (12 right-hand
 * sides per accepted step), the 5th- and 3rd-order error estimates combined as in dop853.f,
 * err = |h| E5 / sqrt(n (E5 + 0.01 E3)) with E_q = sum (e_q,i / sc_i)^2 (the norm scipy's
 * solve_ivp DOP853 uses too), PI controller exponents 1/8 - 0.2 beta and beta, initial step
 * with exponent 1/8. Dense output: the 7th-order continuous extension of dop853.f, which
 * needs 3 extra stages; they are evaluated only when the dense output of a step is needed
 * (core_ode_dense_prepare; inside core_ode_step when an event may lie in the step). Until
 * then core_ode_dense gives the cubic Hermite interpolant of the step's end values and
 * slopes (4th-order local error; the first 3 terms of the 7th-order extension).
 * A step is accepted when err <= 1.
 *
 * Events: g(t, y) = 0 for up to n_events user functions (one callback fills g[n_events]).
 * After a step is accepted the events are checked by the sign of g at the step's end and at
 * event_samples interior points of the dense output (so an even number of crossings inside
 * one step is still seen when the samples catch it; DOP853 samples the interior on the cubic
 * Hermite interpolant and, when any sign change is seen, evaluates its 3 extra stages and
 * checks and locates again on the 7th-order dense output). When some g changes sign, the
 * earliest root t* is located on the dense output by the Illinois (modified regula falsi)
 * method to |dt| <= event_tol, the step is then CUT: it is recomputed from the same start
 * with h = t* - t (a true RK step, so the state at t* has the method's order and the next step
 * starts on the non-smooth point instead of stepping across it). Minimum cut: a root closer
 * than tmin = max(event_tol, h_min) to the start of a step (h_min's default 1e-14 |t| when 0)
 * is the crossing just handled (the cut step's end may sit on either side of g = 0) and is
 * ignored for that same crossing, so no near-empty second step is cut at it. This way no step
 * straddles a contact onset or exit r = delta (the force's kink). A REJECTED attempt whose end
 * lies across an event (most likely rejected because of the kink) is retried with h = the root
 * located on its own dense output (DOP853: its cubic Hermite interpolant; only a step-size
 * guess) instead of the controller's blind reduction, so the controller does not have to
 * shrink steps to pass the kink (tests/core/test_transient.c's bouncing rub rotor). That jump
 * is taken only when the root lies inside the attempt by more than tmin (an attempt that
 * already ends on its root, e.g. the rejected retry itself, would be repeated unchanged: that
 * looped to max_reject on a stiff chattering contact), and in full once per step; later
 * rejected attempts take min(root, controller's h), so each retry shrinks h at least by the
 * controller's factor.
 *
 * Decomposition (STYLE M5): core_ode_create (all memory), core_ode_init (state, first step
 * size), core_ode_step (one accepted step, repeated by the caller), core_ode_dense_prepare +
 * core_ode_dense (values inside the last step), counters. No allocation after create; one
 * object per thread. */
#ifndef CORE_ODE_H
#define CORE_ODE_H

#include <stddef.h>

#include "core/err.h"

/* Right-hand side y' = f(t, y): y (n, read-only), f (n, overwritten). Return CORE_OK or an
 * error code (set in err), which ends the step with that code. */
typedef core_code (*core_ode_rhs_fn)(
    void *ctx, double t, const double *y, double *f, core_err *err);

/* Event functions: g (n_events, overwritten) at (t, y). Must be continuous in t along the
 * solution for the root finding to make sense. */
typedef void (*core_ode_event_fn)(void *ctx, double t, const double *y, double *g);

/* Integration method (core_ode_params.method). */
typedef enum core_ode_method {
    CORE_ODE_DOPRI5 = 0, /* Dormand-Prince 5(4), 4th-order dense output */
    CORE_ODE_DOP853      /* Dormand-Prince 8(5,3), 7th-order dense output (3 extra stages) */
} core_ode_method;

/* Parameters (STYLE M5); core_ode_params_default fills the documented defaults. */
typedef struct core_ode_params {
    double rtol;            /* relative tolerance, default 1e-8 */
    double atol;            /* absolute tolerance for every component, default 1e-10 */
    const double *atol_v;   /* per-component absolute tolerance (n), or NULL to use atol; copied
                               by core_ode_init */
    double h_init;          /* first step, 0 = automatic (Hairer's initial step estimate) */
    double h_max;           /* largest step, 0 = unlimited */
    double h_min;           /* below this a rejected step ends with CORE_E_NOCONV, default 0
                               (then 1e-14 |t| + tiny) */
    double safety;          /* step-size safety factor, default 0.9 */
    double fac_min;         /* smallest step ratio h_new / h, default 0.2 */
    double fac_max;         /* largest step ratio h_new / h, default 10 */
    double beta;            /* PI controller's integral gain on the previous error, default 0.04 */
    int max_reject;         /* rejected attempts per step before CORE_E_NOCONV, default 50 */
    int event_samples;      /* interior dense-output points checked for events, default 3 */
    double event_tol;       /* absolute time tolerance of event roots, s, default 1e-12 */
    core_ode_method method; /* default CORE_ODE_DOPRI5 */
} core_ode_params;

void core_ode_params_default(core_ode_params *p);

typedef struct core_ode core_ode; /* integrator for one system size; one per thread */

/* Integrator for n equations (n >= 1) with up to n_events event functions (may be 0).
 * CORE_OK: *out is new, destroy with core_ode_destroy. CORE_E_DIM (n = 0), CORE_E_NOMEM. */
core_code core_ode_create(size_t n, size_t n_events, core_ode **out, core_err *err);
void core_ode_destroy(core_ode *ode); /* NULL is fine */

/* Start at (t0, y0) (y0: n, copied) with right-hand side rhs and events ev (NULL when
 * n_events is 0 or no events are wanted); ctx is passed to both and borrowed. par NULL =
 * defaults (par and atol_v are copied). The direction of integration is t_dir = +1 (t grows).
 * Evaluates f(t0, y0) (and the initial step estimate when h_init = 0).
 * Returns CORE_OK, CORE_E_INVALID (bad parameters: rtol < 0, atol <= 0 with rtol = 0, unknown
 * method, ...),
 * CORE_E_NONFINITE (y0), or the code of rhs. */
core_code core_ode_init(core_ode *ode,
                        double t0,
                        const double *y0,
                        core_ode_rhs_fn rhs,
                        core_ode_event_fn ev,
                        void *ctx,
                        const core_ode_params *par,
                        core_err *err);

/* One accepted step, never beyond t_stop (> current t; the step is shortened to land on it).
 * *event (may be NULL) receives the index of the event whose root cut the step (the step then
 * ends at that root), or -1. After CORE_OK, core_ode_t/core_ode_y give the new state and
 * core_ode_dense interpolates on [core_ode_t_prev, core_ode_t].
 * Returns CORE_OK, CORE_E_INVALID (t_stop <= t, or before init), CORE_E_NOCONV (step size
 * underflow or max_reject rejections), CORE_E_NONFINITE (the solution blew up), or the code
 * of rhs. On error the state stays at the last accepted step. */
core_code core_ode_step(core_ode *ode, double t_stop, int *event, core_err *err);

/* Make the dense output of the last accepted step full order: DOP853 evaluates its 3 extra
 * stages (3 right-hand sides, counted in n_rhs), once per step; a no-op when already done,
 * for DOPRI5 and before the first step. Call it right after core_ode_step returned CORE_OK
 * (the stages are overwritten by the next step). Returns CORE_OK, CORE_E_INVALID (after a
 * failed step), or the code of rhs (the dense output then stays the cubic Hermite one). */
core_code core_ode_dense_prepare(core_ode *ode, core_err *err);

/* Dense output of the last accepted step at t (clamped to [t_prev, t]); y (n) overwritten.
 * Only the first n_comp components when comp is NULL (n_comp <= n), else components comp[j]
 * into y[j] for j < n_comp. Before the first step: y0. DOP853 without core_ode_dense_prepare
 * in this step: the cubic Hermite interpolant (see the top of this file). */
void core_ode_dense(const core_ode *ode, double t, size_t n_comp, const size_t *comp, double *y);

double core_ode_t(const core_ode *ode);        /* current time */
double core_ode_t_prev(const core_ode *ode);   /* start of the last accepted step */
const double *core_ode_y(const core_ode *ode); /* current state (n), borrowed */
const double *core_ode_f(const core_ode *ode); /* f(t, y) at the current state (n), borrowed */
double core_ode_h(const core_ode *ode);        /* step size proposed for the next step */

/* Counters since init. */
typedef struct core_ode_stats {
    size_t steps;    /* accepted steps */
    size_t rejected; /* rejected attempts */
    size_t n_rhs;    /* right-hand-side evaluations */
    size_t events;   /* steps cut at an event root */
} core_ode_stats;
void core_ode_get_stats(const core_ode *ode, core_ode_stats *out);

/* Coefficients of a method (for tests of the order conditions), static storage, borrowed:
 * stages s; c (s); a (s x s, row-major: a[i * s + j], j < i); b (s): weights of the propagated
 * solution; e (s): b minus the embedded solution's weights (DOPRI5: the 4th-order one;
 * DOP853: the 5th-order one); e3 (s, DOP853 only, else NULL): b minus the 3rd-order weights;
 * d (4 x s, DOP853 only, else NULL): the terms 4..7 of the dense output, d[r * s + j]. DOPRI5:
 * s = 7 with the FSAL stage; DOP853: s = 16 with the FSAL stage 12 (a row = b) and the 3
 * stages 13..15 of the dense output (b, e, e3 zero there). */
typedef struct core_ode_coeffs {
    size_t stages;
    const double *c, *a, *b, *e, *e3, *d;
} core_ode_coeffs;

/* Fills *out for method. Returns CORE_OK or CORE_E_INVALID (unknown method). */
core_code core_ode_coefficients(core_ode_method method, core_ode_coeffs *out, core_err *err);

#endif
