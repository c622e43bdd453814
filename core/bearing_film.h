/* core/bearing_film.h — finite-difference Reynolds solver for one fluid-film region (a pad, or
 * the full 360 deg film of a plain bearing), docs/MODEL.md §10 (T 15).
 *
 * The film is written in dimensionless form. With c a reference clearance (plain: radial
 * clearance; tilting pad: the pad's machined clearance C_p), R the journal radius, Omega the
 * spin (rad/s) and tau = Omega t:
 *   H = h / c,  zeta = z / R,  p = (6 eta Omega R^2 / c^2) P,
 *   d/dtheta(H^3 dP/dtheta) + d/dzeta(H^3 dP/dzeta) = dH/dtheta + 2 dH/dtau,
 * P >= 0 with the Reynolds (Swift–Stieber) cavitation condition, P = 0 at the axial ends and
 * (non-periodic films) at both circumferential edges. The film is symmetric about the
 * mid-plane (no misalignment), so only half the length is meshed (dP/dzeta = 0 at zeta = 0).
 *
 * Discretization: finite volumes on a uniform mesh, n_theta intervals along the arc and n_z
 * intervals over the half length; conductances H^3 at the cell faces from the exact film
 * thickness, so the scheme is second order. The cavitation condition is the linear
 * complementarity problem A P = b + w, P >= 0, w >= 0, P w = 0 (Christopherson's projection
 * in its exact form), solved by a primal–dual active-set loop in which each step is one banded
 * Cholesky solve (own band routine, LAPACK's band layout) on the pressurised set. A periodic film
 * orders its theta lines 0, N-1, 1, N-2, ... so the ring stays banded, or, when a theta line is
 * dry over the whole length (it cuts the ring), naturally from the line after it (half the
 * bandwidth). Dry nodes are skipped by the factor and the solves.
 *
 * Perturbations: the film thickness depends linearly on a few generalized coordinates q_r
 * (journal x/c, y/c, pad tilt R delta/c, ...) through g_r(theta) = dH/dq_r. The generalized
 * film force conjugate to q is Q = integral of P g dtheta dzeta (virtual work of the pressure,
 * exact to first order in c/R, the order of the film model), so for g_x = -cos(theta) it is the
 * dimensionless x force on the journal. Coefficients K_qr = -dQ_q/dq_r and C_qr = -dQ_q/dq_r'
 * (' = d/dtau) come from the linearized Reynolds equation on the pressurised set of the static
 * solution (the cavitation boundary's motion is second order, Lund 1964).
 *
 * Thickness and g samples are passed at the 2 n_theta + 1 points
 *   theta_k = theta0 + k * arc / (2 n_theta),   k = 0 .. 2 n_theta,
 * (even k: mesh nodes, odd k: cell faces); a periodic film has arc = 2 pi. */
#ifndef CORE_BEARING_FILM_H
#define CORE_BEARING_FILM_H

#include <stddef.h>

#include "core/err.h"
#include "core/unit.h"

#define CORE_FILM_MAX_DOF 4 /* generalized coordinates per film (x, y, tilt, spare) */

/* Solver settings shared by the plain and tilting-pad bearings (STYLE M5). A zero field means
 * "use the default" stated beside it. */
typedef struct core_bearing_opts {
    size_t n_theta;     /* intervals per film region: plain 360 deg film (default 300,
                           docs/bearing_mesh.md;
                           grooved pads get their share of it, at least 12); tilting pad
                           per pad (default 24) */
    size_t n_z;         /* intervals over the half length (default 4 plain, 8 tilting pad) */
    double tol;         /* equilibrium: |force residual| <= tol * load, pad moments
                           likewise relative to the pad's own force scale (default 1e-10) */
    size_t max_iter;    /* Newton iterations for the journal and for each pad (default 100) */
    size_t max_active;  /* active-set sweeps per Reynolds solve (default 200) */
    double min_film;    /* Newton steps keep h/c above this (default 1e-3) */
    int richardson;     /* plain finite bearing: 1 = Richardson extrapolation over n_z and
                           n_z / 2 (n_z even, >= 4; about 1.5 x the cost), -1 = off; 0 = the
                           default, on for the plain bearing (with the default mesh it puts K
                           and C within 0.2 % of converged, docs/bearing_mesh.md), off for
                           tilting pads (which ignore it) */
    int node_boundary;  /* plain finite bearing: 1 = linearize with the cavitation boundary at
                           the first dry node instead of between nodes (default 0; converges
                           faster in theta but K has a kink wherever a node changes state,
                           which can stall the static-load fixed point; docs/bearing_mesh.md) */
    int ratio_boundary; /* plain finite bearing: 1 = sub-grid boundary by the pressure ratio
                           of the last two wet nodes, as on the tilting pads (O(h) bias), instead
                           of the default vertex fit (0; core_film_set_vertex) */
} core_bearing_opts;

/* Results of one bearing at one speed, SI (STYLE U1). */
typedef struct core_bearing_result {
    double omega;              /* spin, rad/s */
    double load[2];            /* N, force the journal puts on the bearing (x, y) */
    double ex, ey;             /* m, journal centre relative to the bearing centre */
    double eccentricity_ratio; /* |e| / radial_clearance (pad clearance for tilting pads) */
    double attitude;           /* rad, from the load line to e, positive in the spin sense */
    double min_film;           /* m, minimum film thickness over all films */
    double max_pressure;       /* Pa */
    double power_loss;         /* W: Petroff shear integral, eta (R Omega)^2 / h over the
                                  whole film area (cavitated parts counted as full film) */
    core_bearing_coef coef;    /* f = -k u - c u' - m u'' in the unit's frame; coef.omega
                                  is the excitation frequency of the reduction */
    size_t iterations;         /* journal Newton iterations used */
} core_bearing_result;

/* Fill opts' zero fields with the defaults for a plain (tilt = 0) or tilting-pad (tilt = 1)
 * bearing. opts must not be NULL. */
void core_bearing_opts_defaults(core_bearing_opts *opts, int tilt);

/* Warm-start history of a bearing's journal equilibrium over ascending speeds (caller's
 * storage, zero-initialized = empty): the last three equilibria (dimensionless X, Y) and their
 * speeds. */
typedef struct core_film_track {
    size_t n;    /* entries held, <= 3 (the newest last) */
    double x[3]; /* log of the spin, rad/s */
    double X[3], Y[3];
} core_film_track;

/* Record the equilibrium (X, Y) at spin omega (rad/s, > 0). A speed not above the newest one
 * starts a new history (it is not a continuation). */
void core_film_track_push(core_film_track *t, double omega, double X, double Y);

/* Extrapolate the history to spin omega (rad/s): quadratic in log omega through the last
 * three equilibria (linear through two) when omega lies beyond the newest by at most twice
 * the last step, and the result stays inside radius r_max. Returns 1 and sets *X, *Y then;
 * else 0 and leaves them. */
int core_film_track_predict(
    const core_film_track *t, double omega, double r_max, double *X, double *Y);

typedef struct core_film_ws core_film_ws;

/* Workspace for one film region: n_theta >= 4 intervals along the arc (>= 3 free lines),
 * n_z >= 2 intervals over the half length, periodic != 0 for a closed 360 deg film,
 * max_active >= 1 active-set sweeps per solve. Holds the mesh, the banded factor, the
 * static pressure and the active set (kept as warm start for the next solve).
 * Returns NULL and sets err (CORE_E_INVALID, CORE_E_LIMIT, CORE_E_NOMEM) on failure. */
core_film_ws *
core_film_ws_create(size_t n_theta, size_t n_z, int periodic, size_t max_active, core_err *err);
void core_film_ws_destroy(core_film_ws *ws); /* NULL is fine */

/* Boundary of the linearized problems: on (the default) imposes the perturbation's p' = 0 at
 * the rupture / reformation boundary estimated between nodes (coefficients move continuously
 * with the film, but converge only like h, docs/bearing_mesh.md); off imposes it at the first
 * dry node, the discrete linearization of the static problem (converges faster on the closed
 * 360 deg film of a plain bearing, with a wiggle of the mesh's size as the boundary crosses
 * nodes). */
void core_film_set_subgrid(core_film_ws *ws, int on);

/* Sub-grid boundary across theta faces: on puts it at the vertex of the parabola through the
 * last wet node and the two behind it (O(h^2), may lie up to two spacings out, used by the
 * plain bearing); off (the default, the tilting pads) by the ratio of the last two wet nodes'
 * pressures (O(h) bias). docs/bearing_mesh.md. */
void core_film_set_vertex(core_film_ws *ws, int on);

/* Number of samples the caller passes per function (2 n_theta + 1). */
size_t core_film_n_samples(const core_film_ws *ws);

/* Static solution for the film thickness samples h (dimensionless, all > 0), arc (rad, the
 * angular extent; ignored for periodic films, which span 2 pi) and half_length = L / (2 R).
 * h is copied. Returns CORE_OK, CORE_E_INVALID (h <= 0 or non-finite, bad arc/length),
 * CORE_E_NOCONV (active set did not settle within max_active sweeps), CORE_E_INTERNAL. */
core_code
core_film_solve(core_film_ws *ws, const double *h, double arc, double half_length, core_err *err);

/* Generalized forces Q[q] = integral of P g_q over the film (both halves), for n_dof
 * functions g (column q is g + q * ld, samples as above), of the last core_film_solve. */
void core_film_forces(
    const core_film_ws *ws, size_t n_dof, const double *g, size_t ld, double *q_out);

/* Dimensionless stiffness k[q + r n_dof] = -dQ_q/dq_r and damping c[...] = -dQ_q/dq_r'
 * (column-major n_dof x n_dof, n_dof <= CORE_FILM_MAX_DOF) at the last static solution,
 * by linearized Reynolds solves with its factor. Returns CORE_OK, CORE_E_DIM, CORE_E_INTERNAL
 * (no prior solve). */
core_code core_film_coefficients(core_film_ws *ws,
                                 size_t n_dof,
                                 const double *g,
                                 size_t ld,
                                 double *k,
                                 double *c,
                                 core_err *err);

/* Column r of the stiffness only: k_col[q] = -dQ_q/dq_r (q < n_dof), one linearized solve
 * (for Newton iterations that need a single derivative). Returns as core_film_coefficients,
 * CORE_E_DIM also for r >= n_dof. */
core_code core_film_stiffness_column(core_film_ws *ws,
                                     size_t n_dof,
                                     const double *g,
                                     size_t ld,
                                     size_t r,
                                     double *k_col,
                                     core_err *err);

/* Column r of the stiffness of the discrete static problem on its own active set (no
 * sub-grid boundary): k_col[q] = -dQ_q/dq_r of the last core_film_solve's forces as long as
 * no node changes state, one solve with that solve's own factor (no new factorization): the
 * consistent Jacobian for Newton iterations on the film forces. Call it before any of the
 * linearized functions above replace the factor (they do unless the film has no pressurised
 * node beside a dry one, where both matrices agree). Returns as core_film_stiffness_column,
 * CORE_E_INTERNAL also when the static factor is gone. */
core_code core_film_static_stiffness_column(core_film_ws *ws,
                                            size_t n_dof,
                                            const double *g,
                                            size_t ld,
                                            size_t r,
                                            double *k_col,
                                            core_err *err);

/* Column r of the damping only: c_col[q] = -dQ_q/dq_r' (q < n_dof), one linearized solve with
 * the factor core_film_coefficients / core_film_stiffness_column use (made once per static
 * solution, so stiffness columns during an iteration and damping columns at its end share
 * it). Returns as core_film_stiffness_column. */
core_code core_film_damping_column(core_film_ws *ws,
                                   size_t n_dof,
                                   const double *g,
                                   size_t ld,
                                   size_t r,
                                   double *c_col,
                                   core_err *err);

/* Largest dimensionless pressure of the last solve (0 before any). */
double core_film_max_pressure(const core_film_ws *ws);

/* Integral of 1/H over the film area in theta and zeta (both halves), for the Petroff loss
 * (dimensional loss = eta Omega^2 R^4 / c times this). */
double core_film_petroff(const core_film_ws *ws);

/* The dimensionless pressure of the last solve on the full node grid: n_theta + 1 nodes
 * along the arc (a periodic film repeats node 0 at the end) times 2 n_z + 1 nodes from
 * z = -L/2 to +L/2. out[i + j * ld] = P at theta node i, axial node j; ld >= n_theta + 1,
 * out has room for ld * (2 n_z + 1). Grid sizes via n_theta_nodes/n_z_nodes if given. */
void core_film_pressure(const core_film_ws *ws, double *out, size_t ld);
void core_film_grid(const core_film_ws *ws, size_t *n_theta_nodes, size_t *n_z_nodes);
/* The grid sizes (when the pointers are given) and, when out is not NULL, the pressure field
 * as core_film_pressure writes it, multiplied by scale (dimensionless -> Pa). The shared tail
 * of the plain and tilting-pad pressure accessors. CORE_E_DIM when ld < n_theta_nodes. */
core_code core_film_pressure_field(const core_film_ws *ws,
                                   double scale,
                                   double *out,
                                   size_t ld,
                                   size_t *n_theta_nodes,
                                   size_t *n_z_nodes,
                                   core_err *err);

#endif
