/* core/bearing_geom.h — a fluid-film guide bearing described by its geometry and static load
 * (docs/API.md "Bearings with geometry", docs/MODEL.md §10): one evaluator that solves the plain or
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
    /* "load": {"from": "static"} (core/bearing_load.h): the load is not the law above (its
     * force, direction, exponent are then 0) but the force the journal puts on the bearing
     * in the rotor's own static equilibrium, found jointly for all such bearings. */
    int load_from_static;  /* nonzero: load from the static solution */
    double load_min_force; /* N: a static load below this is raised to it along its own
                              direction (+x for an exactly zero load); < 0: the default rule
                              of core/bearing_load.h */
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

/* As core_bearing_eval_solve, but at the given static load (N, x and y of the force the
 * journal puts on the bearing, finite) instead of the geometry's load law: used for loads taken
 * from the rotor's static solution (core/bearing_load.h). out->load is that load. Returns as
 * core_bearing_eval_solve (CORE_E_INVALID also for a non-finite load, and for a zero load in
 * the short model). */
core_code core_bearing_eval_solve_load(core_bearing_eval *ev,
                                       double omega,
                                       const double load[2],
                                       int added_mass,
                                       core_bearing_result *out,
                                       int *clamped,
                                       core_err *err);

/* Default relative tolerance of core_bearing_eval_table (STYLE M5): interpolated K (and C, M)
 * agree with a fresh solve to this fraction of the largest |K_ij| (|C_ij|, |M_ij|). */
#define CORE_BEARING_TABLE_RTOL 1e-4

/* Synchronous equilibria and coefficients at n speeds omega[0..n-1] (rad/s, >= 0, finite,
 * strictly ascending), as n calls of core_bearing_eval_solve (added_mass 0) would give them,
 * but with fewer solves: speeds below min_speed are solved once (at min_speed, clamped[r] = 1);
 * above it a tilting-pad bearing is solved at a coarse set of the speeds (every 16th row or
 * so, and the last), and every other row is interpolated from them (cubic Lagrange in
 * log omega through the two nearest solved speeds on each side, fewer at the ends; K, C omega
 * and M omega^2 interpolated). Adaptive: each interval between solved speeds is checked by a
 * fresh solve at its middle row, compared with the interpolant made without it; an interval
 * whose K, C or M there differs by more than rtol x the largest |entry| of the fresh K (C, M)
 * is halved and both halves are checked, depth-first, until every check passes; a failing
 * interval of at most 4 rows has its rows solved, and after two consecutive coarse intervals
 * that needed every row the remaining rows are all solved, in ascending order. Solves move up the
 * speeds with short steps back (the solvers warm-start from the previous one). rtol <= 0 solves
 * every row in ascending order (the exact path); so do tables of at most 8 rows and plain bearings
 * (the short model is a closed form; the finite model's cavitating 360 deg film gives K a kink
 * wherever a mesh node changes state, a few per rpm, which no interpolant follows to 1e-4).
 * Interpolated rows carry iterations 0 and the load of the load law at their speed. out[r],
 * clamped[r] and solved[r] (1: row r was solved, 0: interpolated or copied) are overwritten for
 * every row (all three have n entries). On failure *bad_row (may be NULL) is the row whose solve
 * failed. Returns CORE_OK, CORE_E_INVALID (speeds not ascending or not finite, NULL arrays) or the
 * solver's code. */
core_code core_bearing_eval_table(core_bearing_eval *ev,
                                  size_t n,
                                  const double *omega,
                                  double rtol,
                                  core_bearing_result *out,
                                  unsigned char *clamped,
                                  unsigned char *solved,
                                  size_t *bad_row,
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
