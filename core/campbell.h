/* core/campbell.h — Campbell sweep: modes at a list of speeds, tracked across speeds by
 * eigenvector similarity (MAC), and critical speeds where a tracked mode's damped frequency
 * crosses order * omega, located by root finding between speed steps (MODEL §3).
 *
 * Decomposed for the worker pool (STYLE M5): core_campbell_run_range computes the per-speed
 * eigen-analyses for a range of speed indices; disjoint ranges may run concurrently on the
 * same object from different threads (each call uses its own workspace and writes only its
 * own speed slots). core_campbell_finish then tracks and locates critical speeds (serial).
 * The result of finish is identical whatever the split into ranges (on either solver). */
#ifndef CORE_CAMPBELL_H
#define CORE_CAMPBELL_H

#include <stddef.h>

#include "core/eig.h"
#include "core/err.h"
#include "core/fe.h"
#include "core/progress.h"

/* Most speed points of one sweep (core_campbell_create returns CORE_E_LIMIT beyond it). The
 * sweep stores every speed's modes with shapes: n_speeds x (n_modes + 4) x n_dof complex
 * entries (16 B each), e.g. 10001 x 14 x 400 DOFs = 0.9 GB, so api/ caps n_dof x speeds too. */
#define CORE_MAX_SPEEDS 10001

typedef struct core_campbell_opts {
    size_t n_modes;       /* modes to report (tracks), >= 1 */
    size_t n_orders;      /* excitation orders for critical speeds (may be 0) */
    const double *orders; /* e.g. {1, 2, 5}; copied at creation */
    double mac_min;       /* minimum MAC to continue a track; 0 selects the default 0.5 */
    double crit_tol;      /* relative tolerance on critical speeds; 0 selects 1e-9 */
} core_campbell_opts;

typedef struct core_campbell core_campbell;

/* A sweep over n_speeds spins omegas[] (rad/s, ascending, copied). The model must outlive
 * the object. CORE_OK: *out is new, destroy with core_campbell_destroy. */
core_code core_campbell_create(const core_model *model,
                               const double *omegas,
                               size_t n_speeds,
                               const core_campbell_opts *opts,
                               core_campbell **out,
                               core_err *err);
void core_campbell_destroy(core_campbell *cb); /* NULL is fine */

/* Eigen-analyses at speed indices [i0, i1). progress (may be NULL) is called after every speed
 * with the fraction of [i0, i1) done; a nonzero return cancels (CORE_E_CANCELLED). */
core_code core_campbell_run_range(
    core_campbell *cb, size_t i0, size_t i1, core_progress_fn progress, void *ctx, core_err *err);

/* 1 when speed's eigen-analysis has been run (or imported), else 0 (also out of range). */
int core_campbell_speed_done(const core_campbell *cb, size_t speed);

/* A speed's stored results taken from elsewhere (a range run in another process, moved as
 * plain arrays by api/chunk_blob.c): src — what core_campbell_modes_at(speed) gave there after
 * run_range — is copied into speed's slot, which then counts as run. src must have the sweep's
 * n_dof and n_nodes and at most its capacity of modes (core_campbell_modes_at(..)->max_modes),
 * else CORE_E_DIM and the slot is unchanged. Disjoint speeds may import concurrently. */
core_code
core_campbell_import_speed(core_campbell *cb, size_t speed, const core_modes *src, core_err *err);

/* Track modes and find critical speeds; all speeds must have been run. */
core_code core_campbell_finish(core_campbell *cb, core_err *err);

/* Results after finish. Frequencies in rad/s; NaN where a track has no mode at that speed
 * (it became overdamped or left the reported set). */
size_t core_campbell_n_speeds(const core_campbell *cb);

/* The eigen-solver of the sweep (issue 12), before any range runs: AUTO (the default) picks
 * by model size (core/eig.h). Returns CORE_OK or CORE_E_INVALID (unknown solver). */
core_code core_campbell_set_solver(core_campbell *cb, core_eig_solver solver, core_err *err);
/* The solver the sweep runs (AUTO resolved: DENSE or BANDED). */
core_eig_solver core_campbell_solver(const core_campbell *cb);
double core_campbell_omega(const core_campbell *cb, size_t speed);
size_t core_campbell_n_tracks(const core_campbell *cb);
double core_campbell_wd(const core_campbell *cb, size_t track, size_t speed);
double core_campbell_wn(const core_campbell *cb, size_t track, size_t speed);
double core_campbell_zeta(const core_campbell *cb, size_t track, size_t speed);
core_whirl core_campbell_whirl(const core_campbell *cb, size_t track, size_t speed);
/* The per-speed modal result (all modes found there, untracked); borrowed. */
const core_modes *core_campbell_modes_at(const core_campbell *cb, size_t speed);
/* Mode index within core_campbell_modes_at(speed) of a track, or (size_t)-1. */
size_t core_campbell_track_mode(const core_campbell *cb, size_t track, size_t speed);

typedef struct core_critical_speed {
    double order;     /* k in wd = k omega */
    size_t track;     /* 0-based track index */
    core_whirl whirl; /* of the mode at the crossing */
    double omega;     /* spin at the crossing, rad/s */
    double wd;        /* damped frequency there, rad/s (= order * omega) */
    double zeta;      /* damping ratio of the mode at the crossing (-Re lambda / |lambda|) */
} core_critical_speed;

size_t core_campbell_n_critical(const core_campbell *cb);
const core_critical_speed *core_campbell_critical(const core_campbell *cb, size_t i);

#endif
