/* core/unbalance.h — steady-state unbalance response (MODEL §4):
 * (K - K_M - omega^2 M + i omega (C + omega G)) Q = F(omega), one complex solve per speed
 * (LAPACK zgesv), x(t) = Re(X e^{i omega t}). Same range/finish decomposition as Campbell. */
#ifndef CORE_UNBALANCE_H
#define CORE_UNBALANCE_H

#include <complex.h>
#include <stddef.h>

#include "core/err.h"
#include "core/fe.h"
#include "core/progress.h"

typedef struct core_unbalance core_unbalance;

/* Response at n_speeds spins omegas[] (rad/s, copied). The model must outlive the object. */
core_code core_unbalance_create(const core_model *model,
                                const double *omegas,
                                size_t n_speeds,
                                core_unbalance **out,
                                core_err *err);
void core_unbalance_destroy(core_unbalance *ub); /* NULL is fine */

/* Solve speeds [i0, i1); disjoint ranges may run concurrently. Returns CORE_E_SINGULAR when
 * the dynamic stiffness is singular at a speed (an undamped resonance hit exactly). */
core_code core_unbalance_run_range(
    core_unbalance *ub, size_t i0, size_t i1, core_progress_fn progress, void *ctx, core_err *err);

/* A speed's responses as a plain array, to move a range between processes (api/chunk_blob.c):
 * export gives the n_dof responses stored at speed (borrowed; NULL when out of range); import
 * copies n_dof of them into speed's slot, as run_range would have stored them (CORE_E_DIM and
 * nothing written when speed or n_dof do not fit). Disjoint speeds may import concurrently. */
const double complex *core_unbalance_export_speed(const core_unbalance *ub, size_t speed);
core_code core_unbalance_import_speed(
    core_unbalance *ub, size_t speed, const double complex *q, size_t n_dof, core_err *err);

/* 1 when speed's responses were computed (run_range) or imported. */
int core_unbalance_speed_done(const core_unbalance *ub, size_t speed);

size_t core_unbalance_n_speeds(const core_unbalance *ub);
double core_unbalance_omega(const core_unbalance *ub, size_t speed);
/* Complex amplitude of DOF dof (core_dof) at a speed. */
double complex core_unbalance_q(const core_unbalance *ub, size_t speed, size_t dof);
/* Complex amplitude of the force bearing b carries, K_b u + C_b u' (+ M_b u''), x and y
 * (docs/API.md: force the shaft puts on the bearing); u is the journal's displacement relative to
 * the bearing's support when it has one. */
void core_unbalance_bearing_force(
    const core_unbalance *ub, size_t speed, size_t bearing, double complex *fx, double complex *fy);

/* Complex amplitude of the force bearing b's support puts on ground, K_s u_s + C_s u_s'
 * (x and y, N); NaN when the bearing has no support or speed / bearing is out of range.
 * The support's displacement is core_unbalance_q at core_model_support_dof (+1 for y). */
void core_unbalance_support_force(
    const core_unbalance *ub, size_t speed, size_t bearing, double complex *fx, double complex *fy);

/* Harmonic orbit of x = Re(X e^{iwt}), y = Re(Y e^{iwt}): semi-axes (major >= minor >= 0,
 * m) and whirl sign of the orbit (+1 forward, -1 backward, 0 straight line). */
void core_orbit_axes(
    double complex X, double complex Y, double *major, double *minor, int *direction);

#endif
