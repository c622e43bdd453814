/* core/static.h — stationary point of a unit under its constant loads and the generator's
 * magnetic pull, and the stability of the linearization there (MODEL §5 "Stationary point",
 * D §6, D 10-14).
 *
 * Solves  K q = f_e(q_hub + lambda u_ie) + lambda (f_T + f_static)  for q (n_dof), with
 *   K        structural stiffness at spin omega (core_model_assemble; massless DOFs are fine:
 *            the static problem needs only K),
 *   f_e      the nonlinear pull on the hub DOFs (core/ump_nl.h) for generator.model
 *            CORE_UMP_NONLINEAR; for CORE_UMP_LINEAR f_e = K_M (q_hub + u_ie), i.e. the
 *            linear problem (the assembled K already holds -K_M); none otherwise,
 *   u_ie     the stator eccentricity (ex, ey, 0, 0),
 *   f_T      the turbine's constant lateral force on its node (core_unit.turbine),
 *   f_static an optional extra constant force vector (n_dof).
 * Newton-Raphson with the analytic tangent K_t = K - d f_e / d q, continuation in the one load
 * factor lambda in (0, 1] that scales all constant loads together, from q = 0, with step
 * control, so that the physical (stable) branch is followed. A step is rejected when Newton
 * does not converge, the rim would touch the stator, the rim's state moves by more than
 * max_ratio_step dR in one step, or sign(det K_t) changes (a fold passed or a jump to another
 * branch). When the step falls below step_min the point is a fold: no
 * stationary point exists at full load (the rotor is pulled onto the stator) and the result
 * holds found = 0, the last load factor reached and the state there. */
#ifndef CORE_STATIC_H
#define CORE_STATIC_H

#include <stddef.h>

#include "core/eig.h"
#include "core/err.h"
#include "core/fe.h"
#include "core/progress.h"

/* Solver parameters (STYLE M5). core_static_params_default fills the documented defaults. */
typedef struct core_static_params {
    double tol;            /* Newton converged when ||dq||_inf <= tol ||q||_inf or
                              ||R||_inf <= tol (||K q||_inf + ||loads||_inf); default 1e-10 */
    int max_iter;          /* Newton iterations per load step, default 30 */
    double contraction;    /* from the third Newton iteration on, an update larger than
                              contraction times the previous one ends the attempt, default 1 */
    int max_backtrack;     /* halvings of a Newton update that would reach the stator, default 12 */
    int fast_iter;         /* a step converging in <= fast_iter iterations doubles the next
                              step, default 4 */
    double step_initial;   /* first load step, default 0.25 (1 for linear problems, always) */
    double step_min;       /* smallest load step before a fold is declared, default 1e-6 */
    double step_max;       /* largest load step, default 1 */
    double max_ratio_step; /* largest change of the rim's air-gap state per load step, as a
                              fraction of dR (|delta ur| at either rim end), default 0.05:
                              keeps Newton from jumping to a distant branch */
    size_t max_steps;      /* accepted + rejected load steps before CORE_E_NOCONV, default 5000 */
} core_static_params;

/* Fill *p with the defaults documented above. */
void core_static_params_default(core_static_params *p);

/* The stationary point and what is reported about it. Created for one model; arrays belong
 * to the result. Eccentricities are fractions of the air gap dR (0 without a generator or
 * with dR = 0); "top" is the rim's upper end xi = l - h/2, "bottom" xi = l + h/2. */
typedef struct core_static_result {
    size_t n_dof, n_bearings;
    double omega;           /* spin of the analysis, rad/s */
    int found;              /* 1: stationary point at full load; 0: fold (see load_factor) */
    double load_factor;     /* lambda of the reported state (1 when found) */
    double *q;              /* n_dof displacements at the reported state, m and rad */
    double *k_tangent;      /* n_dof x n_dof column-major K - d f_e / d q there (N/m ...);
                               NULL beyond CORE_STATIC_DENSE_MAX_DOF DOFs */
    double ecc_hub;         /* |q_hub + lambda u_ie| / dR, air-gap eccentricity */
    double ecc_rim_top;     /* |ur| / dR of the air gap at the rim's upper end */
    double ecc_rim_bottom;  /* ... at its lower end */
    double disp_hub;        /* |q_hub (x, y)| / dR, the rotor's own displacement (D's e') */
    double disp_rim_top;    /* rotor displacement of the rim's upper end / dR */
    double disp_rim_bottom; /* ... lower end */
    double magnetic[4];     /* pull on the hub: fx, fy (N), Mx, My (N m) */
    double *bearing_load;   /* 2 per bearing: K_b (u_journal - u_support) (x, y), N (force
                               carried; u_support = 0 without a support) */
    double turbine_radius;  /* |(x, y)| of the turbine node, m (0 without a turbine) */
    int turbine_contact;    /* 1 when turbine_radius >= clearance > 0 (flag only, MODEL §5) */
    size_t steps;           /* accepted load steps */
    size_t rejected;        /* rejected load steps */
    size_t iterations;      /* Newton iterations in all */
    int stable;             /* 1 when every root of the linearization has Re < 0 */
    core_modes *modes;      /* modes of the linearization at the reported state */
    double *support_q;      /* 2 per bearing: its support's displacement x, y, m (0 without) */
    double *support_load;   /* 2 per bearing: force the support puts on ground, K_s u_s, N */
} core_static_result;

/* Result storage for model with room for max_modes modes (>= 1). NULL + err (CORE_E_NOMEM,
 * CORE_E_DIM for max_modes 0) on failure. Caller frees with core_static_result_destroy. */
core_static_result *
core_static_result_create(const core_model *model, size_t max_modes, core_err *err);
void core_static_result_destroy(core_static_result *r); /* NULL is fine */

typedef struct core_static_ws core_static_ws; /* scratch for one model; one per thread */

/* Up to this many DOFs the automatic choice is the dense path (dgetrf on n x n matrices, the
 * linearization's modes by the dense eigen-solve: every root, so `stable` covers the whole
 * spectrum), and the result keeps k_tangent. Beyond it (issue 12) the banded path: K and the
 * tangent K - E^T J E in band storage (core/fe.h), factored by dgbtrf per Newton iteration,
 * O(n kd^2) time and O(n kd) memory, and the modes by the banded eigen-solver (core/eig.h:
 * stability then covers the roots inside its verified circle). The same as core/eig.h's
 * dense fallback size, 1024 DOFs (~130 MiB of dense matrices). */
#define CORE_STATIC_DENSE_MAX_DOF CORE_EIG_FALLBACK_MAX_DOF

/* DENSE or BANDED: requested unless AUTO, then by CORE_STATIC_DENSE_MAX_DOF. */
core_eig_solver core_static_solver_auto(const core_model *model, core_eig_solver requested);

/* Workspace for core_static_solve on model (all scratch, LAPACK and eigen workspace made
 * here, once). The model must outlive it. NULL + err (CORE_E_NOMEM, CORE_E_LIMIT) on failure.
 * Caller frees with core_static_ws_destroy. */
core_static_ws *core_static_ws_create(const core_model *model, core_err *err);
/* The same with a chosen path (DENSE, BANDED, or AUTO as core_static_ws_create); both give the
 * same stationary point to rounding (tests/core/test_static_banded.c). */
core_static_ws *
core_static_ws_create_solver(const core_model *model, core_eig_solver solver, core_err *err);
void core_static_ws_destroy(core_static_ws *ws); /* NULL is fine */

/* Stationary point of model at spin omega (rad/s) under its constant loads plus f_static
 * (n_dof N / N m, or NULL), with par (NULL = defaults); progress(ctx, lambda) is called after
 * every accepted load step (may be NULL; nonzero cancels). out (from
 * core_static_result_create for this model) is overwritten; its modes are those of
 * M q'' + (C + omega G) q' + K_t q = 0 at the reported state (found or not).
 * Returns CORE_OK (also when found = 0: a fold is a result), CORE_E_DIM (ws / out made for
 * another size), CORE_E_INVALID (generator data the pull cannot use, bad parameters),
 * CORE_E_NONFINITE, CORE_E_NOCONV (max_steps exhausted), CORE_E_CANCELLED, or an eigen-
 * analysis error (CORE_E_NOCONV, CORE_E_SINGULAR, CORE_E_INTERNAL). */
core_code core_static_solve(const core_model *model,
                            double omega,
                            const double *f_static,
                            const core_static_params *par,
                            core_static_ws *ws,
                            core_progress_fn progress,
                            void *ctx,
                            core_static_result *out,
                            core_err *err);

/* As core_static_solve, without the eigen-analysis of the linearization: everything in out is
 * as core_static_solve leaves it (q, k_tangent, loads, eccentricities, counters, bit for bit)
 * except out->modes, left untouched, and out->stable, set to 0 (not examined). For callers that
 * need only the stationary point (e.g. core/bearing_load.c). Returns as core_static_solve
 * without the eigen-analysis errors. */
core_code core_static_solve_point(const core_model *model,
                                  double omega,
                                  const double *f_static,
                                  const core_static_params *par,
                                  core_static_ws *ws,
                                  core_progress_fn progress,
                                  void *ctx,
                                  core_static_result *out,
                                  core_err *err);

/* Linearization at a given state q (n_dof, read-only) at load factor lambda (scales u_ie):
 * k_tangent (n_dof x n_dof, overwritten; may be NULL to skip) = K - d f_e / d q, and the modes of
 * M q'' + (C + omega G) q' + K_t q = 0 into modes (overwritten; may be NULL to skip).
 * Used by core_static_solve and to examine other branches. Returns CORE_OK, CORE_E_DIM,
 * CORE_E_INVALID (where "contact" when the rim touches the stator at q), CORE_E_NONFINITE,
 * or an eigen-analysis error. */
core_code core_static_linearize(const core_model *model,
                                double omega,
                                const double *q,
                                double lambda,
                                core_static_ws *ws,
                                double *k_tangent,
                                core_modes *modes,
                                core_err *err);

#endif
