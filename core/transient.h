/* core/transient.h — nonlinear transient simulation of a unit at constant speed (MODEL §6,
 * §8; T 20, paper F §5).
 *
 *   M q'' + (C + omega G) q' + K q = f_unb(t) + f_T + f_C(q, q') + f_e(q)
 *
 * on the full model or a reduced one (q = T q_r, core/reduce.h; M, C, G, K and every force
 * reduced with T: T^T X T, T^T f). f_unb = Re(F e^{i omega t}) (core_model_unbalance_force),
 * f_T the turbine's constant lateral force, f_C the discharge-ring contact with friction
 * (core/contact.h) on the turbine node, f_e the nonlinear magnetic pull (core/ump_nl.h) on the
 * generator hub when generator.model is CORE_UMP_NONLINEAR, evaluated at q_hub + u_ie (u_ie the
 * stator eccentricity). The linear pull K_M (q_hub + u_ie) splits into -K_M in K and the
 * constant hub load K_M u_ie, which is part of f_T (B eq 13, as core/static.c loads it).
 *
 * First-order form y = [q_r, q_r'], y' = [q_r', M_r^-1 (f - (C + omega G) q_r' - K q_r)], with
 * M_r factored once (LU) and M_r^-1 K, M_r^-1 (C + omega G) and M_r^-1 times every force
 * pattern formed once at create: the right-hand side is two matrix-vector products plus a few
 * axpys (for nr <= 32 one hand-written loop over [M^-1 K, M^-1 (C + omega G)] [q; v], BLAS
 * beyond; the unbalance phase's cos / sin rotated from the last library call, see
 * transient.c). Integrated by core/ode.h (DOP853 by default, or Dormand-Prince 5(4):
 * params.integrator) with the contact onset / exit r = delta as an event, so that steps end on
 * impacts.
 *
 * Massless DOFs: on the full model (no reduction given) DOFs without mass are condensed out
 * statically first (Guyan on exactly those DOFs: exact for the elastic forces, and for damping
 * only when none acts on them or C is proportional to K, MODEL §2). A nonlinear force on a
 * massless DOF (turbine node x, y with contact; generator hub with the nonlinear pull) is
 * refused with CORE_E_INVALID (MODEL §2: a time simulation cannot carry it).
 *
 * Outputs, all from the dense output (never the nearest step):
 *   time series of chosen full-model DOFs at n_samples equally spaced times over the last
 *     series_revolutions (plus turbine radius, contact force magnitude, slip speed and the
 *     whirl indicator x y' - y x' of the turbine node);
 *   Poincare sections at the unbalance phase: omega t = 2 pi k + section_phase, the last
 *     max_sections of them, with the chosen DOFs' displacements and velocities;
 *   a summary over the last summary_revolutions: max contact force, turbine orbit radius
 *     max / min, contact fraction (time in contact / window; exact with events on, since each
 *     step is then wholly in or out of contact), backward-whirl fraction (time with
 *     x y' - y x' < 0); extrema are taken at every step end and 3 interior dense points
 *     (DOP853: 15, on its 7th-order dense output; outside the window the whole-run maximum
 *     contact force is sampled on the cubic Hermite interpolant of steps in contact only).
 *
 * Decomposition (STYLE M5): core_transient_create (all memory, matrices, factorisation),
 * core_transient_start (initial state), core_transient_advance (a chunk of revolutions; the
 * worker calls it repeatedly and reports progress / checks cancellation between chunks),
 * core_transient_result_get. core_transient_run does start + advance loop with a progress
 * callback. core_transient_set_speed changes the spin in place (bifurcation sweeps:
 * set_speed, then start GIVEN from the previous core_transient_state). No allocation after
 * create. Measured (tests/core/test_transient.c, benchmarks §7 rub Jeffcott at s = 1,
 * rtol 1e-8, asan build): DOP853 ~28 steps and ~350 right-hand sides per revolution (Dormand-
 * Prince 5(4): ~150 and ~900); paper F's 8-DOF reduced model at 300 rpm, release build:
 * 19 steps, ~25 us per revolution (bench/bench_bifurcation.c). A linear run-up or run-down of the
 * spin (omega_end) is integrated with the same machinery (tests/api/test_paper_f.c). */
#ifndef CORE_TRANSIENT_H
#define CORE_TRANSIENT_H

#include <stddef.h>

#include "core/err.h"
#include "core/fe.h"
#include "core/ode.h"
#include "core/progress.h"
#include "core/reduce.h"

typedef enum core_transient_initial {
    CORE_TRANSIENT_REST = 0, /* q = q' = 0 */
    CORE_TRANSIENT_STATIC,   /* q from core_static_solve at omega (constant loads), q' = 0 */
    CORE_TRANSIENT_GIVEN     /* q0, v0 given (full-model DOFs) */
} core_transient_initial;

/* Parameters; core_transient_params_default fills the documented defaults. */
typedef struct core_transient_params {
    double omega;                   /* spin, rad/s, > 0 (no default) */
    double revolutions;             /* duration in revolutions, > 0, default 300 */
    core_transient_initial initial; /* default REST */
    const double *q0;               /* GIVEN: n_dof displacements (m, rad), read at start */
    const double *v0;               /* GIVEN: n_dof velocities (m/s, rad/s), or NULL for zero */
    double rtol;                    /* integrator relative tolerance, default 1e-8 */
    double atol_disp;  /* absolute tolerance on displacements (m, rad), default 1e-12 */
    double atol_vel;   /* on velocities (m/s, rad/s); 0 = atol_disp * omega (default) */
    double h_max_rev;  /* largest step as a fraction of a revolution, default 0.25 */
    double slip_scale; /* contact smoothed-sign slip scale, m/s; < 0 = default (core/contact.h) */
    int events;        /* 1 = locate contact onset/exit r = delta (default), 0 = step across */
    size_t n_out;      /* recorded full-model DOFs (time series, sections), may be 0 */
    const size_t *out_dofs;     /* n_out global DOF indices (core_dof), copied at create */
    size_t n_samples;           /* time-series points (0 = none), default 0 */
    double series_revolutions;  /* span of the time series at the end of the run; 0 = all */
    size_t summary_revolutions; /* summary window at the end of the run, default 20 */
    size_t max_sections;        /* Poincare points kept (the last ones), default 200 */
    double section_phase;       /* rad, default 0 */
    size_t max_steps;           /* accepted steps before CORE_E_LIMIT, default 50 000 000 */
    /* Run-up / run-down: 0 (default) = constant speed omega; > 0 = the spin ramps linearly
     * from omega at t = 0 to omega_end (rad/s) at the end, omega(t) = omega + alpha t, over
     * `revolutions` revolutions of the rotor (t_end = 4 pi revolutions / (omega + omega_end)).
     * omega(t) enters the gyroscopic term, the unbalance force m e (phi'^2 (cos phi, sin phi)
     * - phi'' (-sin phi, cos phi)) with phase phi = integral of omega (section_phase and the
     * Poincare sections refer to phi), and the contact slip R omega(t); M, C, K and speed-
     * dependent bearings stay as assembled at omega (the start speed). Windows given in
     * revolutions (summary, series) are the last revolutions of phi. */
    double omega_end;
    /* Integrator (core/ode.h): CORE_ODE_DOP853 (default; controller beta 0 as dop853.f) or
     * CORE_ODE_DOPRI5 (beta 0.04). */
    core_ode_method integrator;
    /* With a reduction: how M, C, G, K are held while they are reduced. CORE_EIG_DENSE: n x n
     * matrices, CORE_EIG_BANDED: band storage (core_reduce_assemble_band), CORE_EIG_AUTO
     * (default): DENSE up to CORE_REDUCE_DENSE_MAX_DOF DOFs, BANDED beyond. Ignored for the
     * full model (its integrated system is dense anyway). */
    core_eig_solver storage;
} core_transient_params;

void core_transient_params_default(core_transient_params *p);

/* Results (arrays belong to the simulation; valid until it is destroyed). */
typedef struct core_transient_result {
    double omega; /* rad/s */
    double t;     /* time reached, s */
    double t_end; /* end of the run, s */
    size_t n_dof; /* full model */
    size_t n_red; /* size of the integrated second-order system */
    size_t n_out;
    /* time series */
    size_t n_samples, cap_samples;
    double *sample_t;      /* n_samples times, s */
    double *sample_q;      /* n_samples x n_out, sample-major: sample_q[s * n_out + j] */
    double *sample_radius; /* turbine node |(x, y)|, m (0 without a turbine) */
    double *sample_force;  /* contact force magnitude, N */
    double *sample_slip;   /* slip speed vc, m/s */
    double *sample_whirl;  /* x y' - y x' of the turbine node, m^2/s (> 0 forward) */
    /* Poincare sections: ring buffer flattened in time order by core_transient_result */
    size_t n_sections, cap_sections;
    double *section_t; /* s */
    double *section;   /* n_sections x (2 n_out): displacements then velocities of out DOFs */
    /* summary over the last summary_revolutions (the window is [t_end - window, t_end]) */
    double max_contact_force; /* N */
    double radius_max;        /* m */
    double radius_min;        /* m */
    double contact_fraction;  /* time in contact / window */
    double backward_fraction; /* time with x y' - y x' < 0 / window */
    double min_slip;          /* smallest slip speed in contact in the window, m/s */
    /* whole run */
    double max_contact_force_all; /* N */
    double time_in_contact;       /* s */
    size_t impacts;               /* contact onsets */
    /* integrator counters */
    size_t steps, rejected, n_rhs, events;
} core_transient_result;

typedef struct core_transient core_transient; /* one simulation; one per thread */

/* Simulation of model with par (copied; out_dofs copied). rd: a reduction computed on this
 * model's n_dof (core_reduce_compute done), or NULL for the full model. With par->storage
 * DENSE (AUTO up to CORE_REDUCE_DENSE_MAX_DOF DOFs, core/reduce.h) rd is used during create
 * only, not kept, and M, C, G, K are assembled dense at par->omega and reduced; BANDED (AUTO
 * beyond) keeps rd, which reduces them from band storage (core_reduce_assemble_band) here and
 * at every core_transient_set_speed (no n x n matrix: issue 12), so rd must then outlive the
 * simulation, unchanged, and belong to its thread. Then factors.
 * CORE_OK: *out is new, destroy with core_transient_destroy. Returns CORE_E_INVALID (bad
 * parameters; nonlinear force on a massless DOF; turbine / generator data), CORE_E_DIM (rd
 * for another size, out DOF out of range), CORE_E_SINGULAR (reduced mass matrix singular),
 * CORE_E_NONFINITE, CORE_E_NOMEM, CORE_E_LIMIT. */
core_code core_transient_create(const core_model *model,
                                core_reduce *rd,
                                const core_transient_params *par,
                                core_transient **out,
                                core_err *err);
void core_transient_destroy(core_transient *tr); /* NULL is fine */

/* Set the initial state (par->initial) at t = 0 and reset all results. STATIC runs
 * core_static_solve (its workspace made and freed here): CORE_E_NOCONV when no stationary
 * point exists (fold), or its errors. GIVEN without q0: CORE_E_INVALID. */
core_code core_transient_start(core_transient *tr, core_err *err);

/* Integrate up to revs more revolutions (clamped at the end of the run). *done (may be NULL)
 * = 1 when the end is reached. Returns CORE_OK, CORE_E_INVALID (before start), CORE_E_LIMIT
 * (max_steps), or an integrator / force error (CORE_E_NOCONV, CORE_E_NONFINITE,
 * CORE_E_INVALID with where "contact" when the generator rim touches the stator). */
core_code core_transient_advance(core_transient *tr, double revs, int *done, core_err *err);

/* start + advance one revolution at a time; progress(ctx, fraction) after each (nonzero:
 * CORE_E_CANCELLED). */
core_code
core_transient_run(core_transient *tr, core_progress_fn progress, void *ctx, core_err *err);

/* Results so far (sections put in time order; summary final once done). Borrowed. */
const core_transient_result *core_transient_result_get(core_transient *tr);

/* Change the spin to omega (rad/s, > 0) without allocating: re-assembles M, C, G, K at omega
 * (speed-dependent bearings), redoes the condensation of massless DOFs (a given reduction's T
 * stays fixed, as paper F reduces once), refactors; the duration stays par->revolutions at
 * the new speed. The run must be started again (e.g. GIVEN from core_transient_state of the
 * previous speed, for continuation in a bifurcation sweep). Returns CORE_OK, CORE_E_INVALID,
 * CORE_E_SINGULAR, CORE_E_NONFINITE. */
core_code core_transient_set_speed(core_transient *tr, double omega, core_err *err);

/* Current reduced state: n_red displacements then n_red velocities (borrowed), and the
 * full-model displacements q = T q_r and velocities v = T q_r' into q, v (n_dof each,
 * overwritten) when not NULL. */
const double *core_transient_state(const core_transient *tr, double *q, double *v);

#endif
