/* core/bearing_tilt.h — tilting-pad journal bearing: pad moment equilibrium, journal
 * equilibrium and the pad-assembly (Lund 1964) reduction (docs/MODEL.md §10, docs/benchmarks.md
 * §5.1, T §2.3 and Fig 4).
 *
 * Geometry (MODEL §10): pad p = 0 .. pads-1 has its pivot at
 *   theta_p = first_pivot + p * 2 pi / pads,
 * arc beta, leading edge theta_p - alpha beta, trailing edge theta_p + (1 - alpha) beta
 * (alpha = pivot_offset, the journal spins from leading to trailing edge). Film thickness
 *   h = C_p - (C_p - C_b) cos(theta - theta_p) - ex cos(theta) - ey sin(theta)
 *       - R delta_p sin(theta - theta_p),   C_b = (1 - preload) C_p.
 * Tilt sign: delta_p > 0 opens the leading edge and closes the trailing edge, i.e. the pad
 * turns counter-clockwise (about +z) about its pivot. Pivots are rigid and frictionless;
 * a pad's only degree of freedom is its tilt, with inertia pad_inertia about the pivot.
 *
 * Each pad's film (core/bearing_film.h) gives 3 x 3 stiffness and damping over (x, y, delta).
 * Statically every pad is in moment equilibrium (Newton per pad inside a Newton on the
 * journal position). Dynamically the pad tilt is condensed at the excitation frequency w:
 *   Z_p(w) = K_p + i w C_p,  Z_red = Z_jj - Z_jd (Z_dd - w^2 J)^-1 Z_dj,  Z_B = sum_p Z_red,
 * and K = Re Z_B, C = Im Z_B / w (synchronous: w = Omega). Added mass: least-squares fit of
 * Z_B(w_k) = K - w_k^2 M + i w_k C over several w_k, as in T Fig 4(d).
 * Coefficients are film forces on the shaft, f = -K u - C u' - M u'', k[row][col] in the
 * unit's x, y frame. */
#ifndef CORE_BEARING_TILT_H
#define CORE_BEARING_TILT_H

#include <complex.h>
#include <stddef.h>

#include "core/bearing_film.h"
#include "core/err.h"

#define CORE_TILT_MAX_PADS 64

typedef struct core_tilt_geom {
    double diameter;     /* journal diameter D, m, > 0 */
    double length;       /* pad axial length L, m, > 0 */
    double clearance;    /* pad machined radial clearance C_p, m, 0 < C_p < D/2 */
    double viscosity;    /* Pa s, > 0 */
    size_t pads;         /* 1 .. CORE_TILT_MAX_PADS */
    double pad_arc;      /* beta, rad, > 0, pads * beta < 2 pi */
    double pivot_offset; /* alpha, fraction of the arc from the leading edge, (0, 1) */
    double preload;      /* m, 0 <= m < 1 */
    double first_pivot;  /* rad, pivot of pad 0 from +x towards +y */
    double pad_inertia;  /* J, kg m^2 about the pivot, >= 0 */
    int lock_pads;       /* nonzero: every pad held at zero tilt (fixed-pad bearing) */
} core_tilt_geom;

typedef struct core_bearing_tilt_ws core_bearing_tilt_ws;

/* Workspace for one bearing geometry (copied). opts may be NULL (defaults of
 * core_bearing_opts, tilting-pad column). Returns NULL and sets err: CORE_E_INVALID (bad
 * geometry or mesh), CORE_E_LIMIT, CORE_E_NOMEM. */
core_bearing_tilt_ws *core_bearing_tilt_ws_create(const core_tilt_geom *geom,
                                                  const core_bearing_opts *opts,
                                                  core_err *err);
void core_bearing_tilt_ws_destroy(core_bearing_tilt_ws *ws); /* NULL is fine */

/* Pad and journal equilibrium at spin omega (rad/s, > 0) under load (N, force the journal
 * puts on the bearing), and the synchronously reduced coefficients (coef.omega = omega,
 * coef.m = 0). Warm-starts from the previous call. out is overwritten.
 * Returns CORE_OK; CORE_E_INVALID (omega <= 0 or non-finite, non-finite load); CORE_E_NOCONV
 * (journal or a pad found no equilibrium within max_iter); CORE_E_INTERNAL. */
core_code core_bearing_tilt_solve(core_bearing_tilt_ws *ws,
                                  double omega,
                                  const double load[2],
                                  core_bearing_result *out,
                                  core_err *err);

/* Bearing impedance Z_B(w) = K + i w C (N/m) at excitation frequency w (rad/s, >= 0) about
 * the last equilibrium: z[row][col]. Returns CORE_OK or CORE_E_INVALID (no equilibrium yet,
 * w < 0 or non-finite). */
core_code core_bearing_tilt_impedance(const core_bearing_tilt_ws *ws,
                                      double w,
                                      double complex z[2][2],
                                      core_err *err);

/* Frequency-dependent coefficients at w > 0: k = Re Z_B(w), c = Im Z_B(w) / w, m = 0,
 * coef->omega = w. Returns as core_bearing_tilt_impedance (w must be > 0). */
core_code core_bearing_tilt_coef(const core_bearing_tilt_ws *ws,
                                 double w,
                                 core_bearing_coef *coef,
                                 core_err *err);

/* Fit K, C, M (per entry, least squares) to Z_B at the n_freq excitation frequencies
 * w[0..n_freq-1] (rad/s, > 0, at least two distinct), coef->omega = spin. w = NULL uses the
 * default set {0.5, 0.75, 1, 1.25, 1.5} x Omega (n_freq ignored). Returns CORE_OK or
 * CORE_E_INVALID. */
core_code core_bearing_tilt_fit(const core_bearing_tilt_ws *ws,
                                size_t n_freq,
                                const double *w,
                                core_bearing_coef *coef,
                                core_err *err);

/* Tilt of pad p at the last equilibrium, rad (sign as above); 0 if p is out of range. */
double core_bearing_tilt_pad_tilt(const core_bearing_tilt_ws *ws, size_t p);

/* Pressure (Pa) on pad p as core_bearing_plain_pressure: theta from *theta0 (leading edge)
 * over *arc, z from -L/2 to L/2; out[i + j * ld], out = NULL queries the grid. Returns CORE_OK,
 * CORE_E_INVALID (p out of range, no solve yet) or CORE_E_DIM (ld too small). */
core_code core_bearing_tilt_pressure(const core_bearing_tilt_ws *ws,
                                     size_t p,
                                     double *out,
                                     size_t ld,
                                     size_t *n_theta_nodes,
                                     size_t *n_z_nodes,
                                     double *theta0,
                                     double *arc,
                                     core_err *err);

#endif
