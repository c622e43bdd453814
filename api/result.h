/* api/result.h — core results -> result JSON documents in docs/API.md's shapes (the shapes are
 * written out at the top of api/result.c). Numbers are printed by cJSON (the shortest of
 * %.15g / %.17g that reads back exactly); a non-finite value is refused with
 * CORE_E_NONFINITE (cJSON would print it as null, STYLE M4), except the documented nulls of
 * a Campbell track where a mode does not exist. The text is core_malloc memory: caller frees
 * with api_free. */
#ifndef API_RESULT_H
#define API_RESULT_H

#include <stddef.h>

#include <cjson/cJSON.h>

#include "core/campbell.h"
#include "core/eig.h"
#include "core/err.h"
#include "core/fe.h"
#include "core/static.h"
#include "core/unbalance.h"

/* A critical speed whose mode has a damping ratio above this is "critically_damped" in a
 * Campbell result: amplification factor 1 / (2 zeta) < 2.5, the API 617/684 limit below which
 * no separation margin is required. */
#define API_CRITICALLY_DAMPED_ZETA 0.2

/* The name results use for a component: its own name, else "<kind> <index + 1>" (kind
 * "bearing" or "rigid body"; index 0-based in the unit's array). out has n bytes. */
void api_component_name(char *out, size_t n, const char *name, const char *kind, size_t index);

/* The result writers of the linear analyses build the result document as a cJSON tree (*out,
 * the caller deletes it; the generic job adds its members and prints once, api/job.c). On an
 * error *out is NULL and err says why (CORE_E_NONFINITE: STYLE M4, a non-finite value is a
 * failed job naming the member, never a silent null; CORE_E_NOMEM).
 * api_result_modal and api_result_unbalance give the same document as text (*json, freed with
 * api_free). */

/* Modal result of modes (one speed, speed_rpm as requested) on model (node positions). */
core_code api_result_modal_tree(
    const core_modes *modes, const core_model *model, double speed_rpm, cJSON **out, core_err *err);
core_code api_result_modal(
    const core_modes *modes, const core_model *model, double speed_rpm, char **json, core_err *err);

/* Campbell result of a finished sweep cb (core_campbell_finish done). speeds_rpm: the
 * n_speeds speeds as requested; orders: the n_orders excitation orders requested (echoed as
 * "orders" so plots can draw every excitation line). */
core_code api_result_campbell_tree(const core_campbell *cb,
                                   const core_model *model,
                                   const double *speeds_rpm,
                                   size_t n_orders,
                                   const double *orders,
                                   cJSON **out,
                                   core_err *err);

/* A reported point of an unbalance response: its name in the result and its node. */
typedef struct api_result_point {
    char name[64];
    size_t node;
} api_result_point;

/* Unbalance-response result of a solved ub (every speed run) for n_points points (node
 * indices < n_nodes, else CORE_E_INVALID) and every bearing of the model's unit. */
core_code api_result_unbalance_tree(const core_unbalance *ub,
                                    const core_model *model,
                                    const double *speeds_rpm,
                                    size_t n_points,
                                    const api_result_point *points,
                                    cJSON **out,
                                    core_err *err);
core_code api_result_unbalance(const core_unbalance *ub,
                               const core_model *model,
                               const double *speeds_rpm,
                               size_t n_points,
                               const api_result_point *points,
                               char **json,
                               core_err *err);

/* Static result (stationary point, api/result.c "static") of r solved on model at speed_rpm
 * as requested: found or not (a fold is a result), eccentricities, node displacements,
 * bearing loads, magnetic force, the rim geometry and the modes of the linearization there.
 * CORE_E_INTERNAL when r belongs to another model. */
core_code api_result_static_tree(const core_static_result *r,
                                 const core_model *model,
                                 double speed_rpm,
                                 cJSON **out,
                                 core_err *err);

#endif
