/* core/bearing_load.h — guide-bearing static loads taken from the rotor's own stationary point
 * ("load": {"from": "static"}, docs/MODEL.md §5 and §10; T §7 names load-dependent bearings as the
 * model's weakest assumption).
 *
 * On a vertical unit the guide bearings carry the lateral forces on the rotor (the turbine's
 * lateral force, the generator's magnetic pull with stator eccentricity), shared among them
 * according to their stiffness — which in turn depends on the load. At one spin speed this is
 * a fixed point on the loads L_b of the static-load bearings:
 *   1. coefficients K_b(L_b) of every static-load bearing at its current load (film
 *      equilibrium at that load, core_bearing_eval_solve_load);
 *   2. the rotor's stationary point with all bearings linear at those coefficients
 *      (core_static_solve: nonlinear pull, supports and typed bearings included);
 *   3. new loads L_b' = K_b (u_journal - u_support), the force the journal puts on bearing b in
 *      that solution (core_static_result.bearing_load);
 * repeated until max_b |L_b' - L_b| <= tol max_b |L_b'| (tol default 1e-8), each step
 * L_b += relax (L_b' - L_b) with relax = 1 halved whenever the change grows (a film whose
 * stiffness rises steeply with load can make plain substitution expansive), down to
 * CORE_BEARING_LOAD_MIN_RELAX: the fixed point is the same. The first loads come
 * from a static solution with the static-load bearings rigid (isotropic CORE_BEARING_LOAD_RIGID
 * times the largest translational shaft stiffness on the diagonal), or, warm, from the caller's
 * previous speed.
 *
 * What is exact and what is not: the loads are exact reactions of the rotor's static
 * equilibrium (force and moment balance hold to rounding whatever the coefficients), so for a
 * statically determinate rotor (two bearings, rigid or flexible shaft) they are the lever rule
 * and do not depend on the films at all. For an indeterminate rotor (three guide bearings) the
 * share each bearing takes depends on its stiffness, and here the film enters through its
 * tangent stiffness K_b at the converged load, i.e. the rotor's static deflection is computed
 * as if the film were linear from the bearing centre to the equilibrium (the usual practice of
 * rotor-bearing codes). The consistent statement is that the film's nonlinear static force at
 * the journal position balances the rotor's reaction, with the journal positions of rotor and
 * film agreeing; a film stiffens with load (its tangent stiffness K_b exceeds its secant W / e,
 * so K_b e > W for the journal eccentricity e), and the consistent shares differ from these by
 * the different tangent/secant ratios of the bearings — an approximation of the order of each
 * film's nonlinearity over 0 .. e. Accordingly the film's journal eccentricity
 * (core_bearing_result.ex, ey) and the rotor's static displacement at the bearing are not the
 * same number.
 *
 * Minimum load: a static load below the bearing's min_force (core_bearing_geom.load_min_force)
 * is raised to min_force along its own direction (+x when it is exactly zero), so a bearing
 * near the zero of the load distribution still has a defined equilibrium. Default (min_force
 * < 0): tilting pads 0 — a zero load is a valid, isotropic equilibrium (the preloaded pads
 * centre the journal and keep a direct stiffness); plain bearings CORE_BEARING_LOAD_MIN_REL of
 * the largest static load of any static-load bearing at that iteration: the short model refuses
 * a zero load (Ocvirk's closed form is singular there), and the finite model's film carries no
 * pressure at zero load, so it has no stiffness at all (and at light load almost only the
 * cross-coupled pair), so a light load is the physical limit (a real unloaded plain bearing runs
 * at the small load of residual unbalance and misalignment). When every static load is zero
 * (nothing loads the rotor laterally), a plain bearing without a positive min_force is refused
 * (CORE_E_INVALID naming it); tilting pads run at zero load. */
#ifndef CORE_BEARING_LOAD_H
#define CORE_BEARING_LOAD_H

#include <stddef.h>

#include "core/bearing_geom.h"
#include "core/err.h"
#include "core/unit.h"

#define CORE_BEARING_LOAD_TOL       1e-8   /* default relative load change at convergence */
#define CORE_BEARING_LOAD_MAX_ITER  200    /* default fixed-point iterations per speed */
#define CORE_BEARING_LOAD_MIN_REL   0.01   /* default min_force of a plain bearing, fraction */
#define CORE_BEARING_LOAD_RIGID     1e3    /* start: rigid bearings, x the shaft's largest k_ii */
#define CORE_BEARING_LOAD_MIN_RELAX 0.0625 /* smallest under-relaxation factor (1/16) */

/* Iteration parameters (STYLE M5); a zero field means the default above. */
typedef struct core_bearing_load_params {
    double tol;      /* converged when max_b |L_b' - L_b| <= tol max_b |L_b'| */
    size_t max_iter; /* fixed-point iterations before CORE_E_NOCONV */
} core_bearing_load_params;

/* 1 when bearing b of unit is a geometry bearing whose load is taken from the static solution. */
int core_bearing_load_from_static(const core_unit *unit, size_t b);

typedef struct core_bearing_load_ws core_bearing_load_ws;

/* Workspace for the loads of unit (borrowed: it must outlive the workspace and not change):
 * a working copy of its bearings, made once. NULL + err (CORE_E_NOMEM; CORE_E_INVALID for a
 * unit without bearings) on failure. Caller frees with core_bearing_load_ws_destroy. */
core_bearing_load_ws *core_bearing_load_ws_create(const core_unit *unit, core_err *err);
void core_bearing_load_ws_destroy(core_bearing_load_ws *ws); /* NULL is fine */

/* Coefficients of every geometry bearing of the unit at spin omega (rad/s, finite, >= 0),
 * the static-load ones at their loads from the coupled iteration above, the others at their
 * load law. ev has n_bearings entries: ev[b] is the evaluator of bearing b's geometry (non-NULL
 * for every geometry bearing, made from it; it warm-starts across calls, so ascending speeds are
 * cheapest), ignored for typed bearings, which enter the static problem as typed. res and
 * clamped have n_bearings entries; for every geometry bearing res[b] is overwritten with its
 * result (res[b].load: the load its coefficients were computed at, the static reaction after
 * the min_force rule) and clamped[b] (may be NULL) with 1 when omega < its min_speed. warm != 0
 * starts the static-load bearings from res[b].load as passed in (e.g. the previous speed's),
 * plus, when omega continues the workspace's last two converged speeds upwards (by at most
 * twice their spacing), their load change extrapolated linearly in speed; else from the
 * rigid-bearing solution (the start changes the iterations, not the fixed point). The iteration
 * uses synchronous coefficients; with added_mass != 0 the reported coefficients of tilting-pad
 * bearings are then refitted at the converged loads (core_bearing_eval_solve_load). *iterations
 * (may be NULL) = fixed-point iterations used (0 without static-load bearings); *bad (may be NULL)
 * = the bearing whose solve failed, n_bearings if the static problem failed. par may be NULL
 * (defaults). Returns CORE_OK; CORE_E_NOCONV (no convergence within max_iter: err names the bearing
 * whose load changed most and the speed; or no stationary point, a fold); CORE_E_INVALID (bad
 * arguments, a geometry bearing without evaluator, a plain bearing left at zero load: where =
 * its name); or the film or static solver's code. */
core_code core_bearing_load_solve(core_bearing_load_ws *ws,
                                  core_bearing_eval *const *ev,
                                  double omega,
                                  int warm,
                                  int added_mass,
                                  const core_bearing_load_params *par,
                                  core_bearing_result *res,
                                  int *clamped,
                                  size_t *iterations,
                                  size_t *bad,
                                  core_err *err);

#endif
