/* core/bearing_geom.h — a fluid-film guide bearing described by its geometry and static load
 * (API.md "Bearings with geometry", MODEL.md §10): one evaluator that solves the plain or
 * tilting-pad bearing at a spin speed and gives the linear coefficients the FE model uses.
 *
 * The load law: F(omega) = force (omega / ref_speed)^exponent in direction `direction` (rad
 * from +x towards +y) of the force the journal puts on the bearing; exponent 0 is a constant
 * load. A fluid film has no stiffness at standstill: below min_speed the evaluator solves at
 * min_speed (and says so), so a Campbell diagram from 0 rpm still works. */
#ifndef CORE_BEARING_GEOM_H
#define CORE_BEARING_GEOM_H

#include <stddef.h>

#include "core/bearing_film.h"
#include "core/bearing_plain.h"
#include "core/bearing_tilt.h"
#include "core/err.h"
#include "core/unit.h"

typedef enum core_bearing_kind {
    CORE_BEARING_KIND_PLAIN = 0,
    CORE_BEARING_KIND_TILT
} core_bearing_kind;

/* The geometry a core_bearing may point to (core/unit.h: core_bearing.geometry). SI. */
struct core_bearing_geom {
    core_bearing_kind kind;
    core_plain_geom plain; /* kind PLAIN */
    core_tilt_geom tilt;   /* kind TILT */
    double load_force;     /* N, >= 0 */
    double load_direction; /* rad, from +x towards +y */
    double load_ref_speed; /* rad/s, > 0 when load_exponent != 0 (unused otherwise) */
    double load_exponent;  /* F = force (omega / ref)^exponent */
    double min_speed;      /* rad/s, > 0: slower speeds are solved at min_speed */
};

/* Static load (N, x and y of the force the journal puts on the bearing) at spin omega
 * (rad/s, >= 0; the caller clamps to min_speed first when it solves there). */
void core_bearing_geom_load(const core_bearing_geom *g, double omega, double load[2]);

typedef struct core_bearing_eval core_bearing_eval;

/* Evaluator for one geometry (copied); opts may be NULL (defaults of core_bearing_opts).
 * Returns NULL and sets err: CORE_E_INVALID (bad geometry, min_speed <= 0, bad load law),
 * CORE_E_LIMIT, CORE_E_NOMEM. */
core_bearing_eval *
core_bearing_eval_create(const core_bearing_geom *g, const core_bearing_opts *opts, core_err *err);
void core_bearing_eval_destroy(core_bearing_eval *ev); /* NULL is fine */

/* Equilibrium and coefficients at spin omega (rad/s, >= 0, finite), solved at
 * max(omega, min_speed): *clamped (may be NULL) = 1 when omega < min_speed. out->omega is the
 * speed actually solved at. added_mass != 0 (tilting pads only; plain bearings have none):
 * K, C, M from the least-squares impedance fit over 0.5 .. 1.5 x spin
 * (core_bearing_tilt_fit); else the synchronous reduction (m = 0). Warm-starts from the
 * previous call (ascending speeds are cheapest). Returns CORE_OK or the solver's code
 * (CORE_E_INVALID: non-finite omega, zero load in the short model; CORE_E_NOCONV). */
core_code core_bearing_eval_solve(core_bearing_eval *ev,
                                  double omega,
                                  int added_mass,
                                  core_bearing_result *out,
                                  int *clamped,
                                  core_err *err);

/* Film regions with a pressure field after a successful solve: the short model 1 (Ocvirk's
 * closed-form pressure), finite plain 1 or the number of lands, tilting pads the pads. */
size_t core_bearing_eval_n_films(const core_bearing_eval *ev);

/* Pressure (Pa) of film f at the last successful solve, as core_bearing_plain_pressure:
 * theta from *theta0 over *arc (rad) in *n_theta_nodes points, z from -L/2 to L/2 in
 * *n_z_nodes points, out[i + j * ld]; out = NULL queries the grid only. The short model uses
 * a 73 x 11 grid over the full circle, p = 3 eta omega (L^2/4 - z^2) (-dh/dtheta) / h^3
 * clipped at 0 (Ocvirk). Returns CORE_OK, CORE_E_INVALID (no solve, f out of range) or
 * CORE_E_DIM (ld too small). */
core_code core_bearing_eval_pressure(const core_bearing_eval *ev,
                                     size_t f,
                                     double *out,
                                     size_t ld,
                                     size_t *n_theta_nodes,
                                     size_t *n_z_nodes,
                                     double *theta0,
                                     double *arc,
                                     core_err *err);

#endif
