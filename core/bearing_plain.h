/* core/bearing_plain.h — plain (fixed-geometry) journal bearing: static equilibrium and the
 * eight linear coefficients at one speed (docs/MODEL.md §10, docs/benchmarks.md §4).
 *
 * Models:
 *  - CORE_PLAIN_SHORT: Ocvirk's short-bearing closed form (pi film), docs/benchmarks.md §4.1.
 *    Grooves are ignored (the closed form has none); the load must be nonzero.
 *  - CORE_PLAIN_FINITE: finite-difference Reynolds solution with the Reynolds cavitation
 *    condition (core/bearing_film.h) over the full 360 deg film, or over the lands between
 *    n_grooves axial supply grooves (p = 0 in the grooves, as Lund & Thomsen 1978).
 * Frame: theta from +x towards +y, the journal spins at omega > 0 about +z,
 * h = c - ex cos(theta) - ey sin(theta). The load is the force the journal puts on the bearing;
 * at equilibrium the film force on the journal is its opposite. Coefficients: film force on
 * the shaft f = -K u - C u' about the equilibrium, k[row][col] in the unit's x, y frame. */
#ifndef CORE_BEARING_PLAIN_H
#define CORE_BEARING_PLAIN_H

#include <stddef.h>

#include "core/bearing_film.h"
#include "core/err.h"

typedef enum core_plain_model { CORE_PLAIN_FINITE = 0, CORE_PLAIN_SHORT } core_plain_model;

typedef struct core_plain_geom {
    core_plain_model model;
    double diameter;     /* journal diameter D, m, > 0 */
    double length;       /* axial length L, m, > 0 */
    double clearance;    /* radial clearance c, m, 0 < c < D/2 */
    double viscosity;    /* eta, Pa s, > 0 */
    size_t n_grooves;    /* axial grooves, equally spaced (0 = closed 360 deg film) */
    double groove_arc;   /* rad, arc of each groove, n_grooves * groove_arc < 2 pi */
    double first_groove; /* rad, centre of groove 1 from +x towards +y */
} core_plain_geom;

typedef struct core_bearing_plain_ws core_bearing_plain_ws;

/* Workspace for one bearing geometry (copied). opts may be NULL (all defaults, see
 * core_bearing_opts). Returns NULL and sets err: CORE_E_INVALID (bad geometry or mesh),
 * CORE_E_LIMIT, CORE_E_NOMEM. */
core_bearing_plain_ws *core_bearing_plain_ws_create(const core_plain_geom *geom,
                                                    const core_bearing_opts *opts,
                                                    core_err *err);
void core_bearing_plain_ws_destroy(core_bearing_plain_ws *ws); /* NULL is fine */

/* Equilibrium and coefficients at spin omega (rad/s, > 0) for the static load (N, x and y
 * components of the force the journal puts on the bearing). out is overwritten; coef.m is
 * zero and coef.omega = omega. The finite model warm-starts from the previous call's
 * equilibrium when there is one (so sweeping speeds in order is cheapest).
 * Returns CORE_OK; CORE_E_INVALID (omega <= 0 or non-finite: a fluid film has no stiffness at
 * standstill; zero load in the short model); CORE_E_NOCONV (no equilibrium within max_iter,
 * e.g. eccentricity pushed to the wall); CORE_E_INTERNAL. */
core_code core_bearing_plain_solve(core_bearing_plain_ws *ws,
                                   double omega,
                                   const double load[2],
                                   core_bearing_result *out,
                                   core_err *err);

/* Film regions of the finite model (1 without grooves, else n_grooves; 0 for short). */
size_t core_bearing_plain_n_films(const core_bearing_plain_ws *ws);

/* Pressure (Pa) of film f from the last successful finite solve, on its node grid: theta
 * from *theta0 over *arc (rad) in n_theta_nodes points, z from -L/2 to L/2 in n_z_nodes
 * points; out[i + j * ld] (ld >= n_theta_nodes, room for ld * n_z_nodes). Pass out = NULL
 * to query the grid only. Returns CORE_OK or CORE_E_INVALID (f out of range, short model,
 * no solve yet). */
core_code core_bearing_plain_pressure(const core_bearing_plain_ws *ws,
                                      size_t f,
                                      double *out,
                                      size_t ld,
                                      size_t *n_theta_nodes,
                                      size_t *n_z_nodes,
                                      double *theta0,
                                      double *arc,
                                      core_err *err);

#endif
