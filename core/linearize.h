/* core/linearize.h — linear analyses of a unit with a nonlinear magnetic pull (MODEL §5, last
 * bullets): modal, Campbell and unbalance response linearize about the stationary point at
 * each speed, using d f_e / d q there (the 4 x 4 hub block of the pull's Jacobian at the
 * air-gap state q_hub + u_ie, core/ump_nl.h) in place of the linear K_M.
 *
 * core_linearized wraps the unit's model in a second model (core_model_create_km) whose
 * assembly at spin omega subtracts J(omega) = d f_e / d q at the stationary point at omega,
 * found by core_static_solve on the original model. The stationary point depends on omega
 * only through speed-dependent bearings, but it is solved afresh at every assembly, so
 * Campbell's intermediate speeds (critical-speed refinement) are exact too. Every existing
 * analysis (core_eig_modes, core_campbell_*, core_unbalance_*) runs on the wrapped model
 * unchanged. Where no stationary point exists (the fold: the rotor is pulled onto the stator)
 * the assembly, and so the analysis, fails with CORE_E_NOCONV, where = "stationary point",
 * and a sentence naming the speed and the load factor reached. */
#ifndef CORE_LINEARIZE_H
#define CORE_LINEARIZE_H

#include "core/err.h"
#include "core/fe.h"
#include "core/static.h"

/* Hub block of d f_e / d q at the stationary point of base at spin omega (rad/s), column-major
 * into jac[16] (jac[i + 4 j] = d f_i / d q_j, N/m, N, N m/m, N m per the DOFs [x, y, rx, ry]).
 * base: a model whose generator.model is CORE_UMP_NONLINEAR (CORE_UMP_LINEAR gives the
 * constant K_M without a solve). par: static solver parameters (NULL = defaults).
 * Allocates its own workspace per call (reentrant, thread-safe on a shared base).
 * Returns CORE_OK; CORE_E_NOCONV (where "stationary point") when there is no stationary point
 * at omega; CORE_E_INVALID (no generator, or model none); CORE_E_NOMEM; or a static-solver
 * error (core_static_solve). */
core_code core_linearize_pull(const core_model *base,
                              double omega,
                              const core_static_params *par,
                              double jac[16],
                              core_err *err);

typedef struct core_linearized core_linearized;

/* A linearization of base (generator.model CORE_UMP_NONLINEAR, else CORE_E_INVALID) for the
 * linear analyses; par copied (NULL = defaults). base must outlive the object.
 * CORE_OK: *out is new, destroy with core_linearized_destroy. CORE_E_NOMEM, or as
 * core_model_create. */
core_code core_linearized_create(const core_model *base,
                                 const core_static_params *par,
                                 core_linearized **out,
                                 core_err *err);
void core_linearized_destroy(core_linearized *lin); /* NULL is fine */

/* The wrapped model (same mesh, nodes and components as base; its K at omega is
 * K_struct(omega) - J(omega)). Borrowed, valid for the object's lifetime. */
const core_model *core_linearized_model(const core_linearized *lin);

#endif
