/* core/frf.h — frequency response functions at a fixed spin (issue 17, MODEL §4):
 *     (K - omega_f^2 M + i omega_f (C + Omega G)) H = e_in,
 * H[j] the complex receptance of DOF j to a unit harmonic force (or moment) on DOF in,
 * f(t) = Re(e^{i omega_f t}); all matrices assembled once at the spin Omega (bearing
 * coefficients and the linear magnetic pull at Omega, core_model_assemble_band).
 * One direct complex band LU solve per frequency (LAPACK zgbsv) in core_model_band_order,
 * where the shaft couples neighbouring nodes only and a bearing support's DOFs follow its
 * journal's: half-bandwidth core_model_band_kd (7, 9 with supports), cost ~n kd^2 and memory
 * ~n kd whatever the supports, so a mesh of API_MAX_NODES (api/limits.h) is cheap. Modal
 * superposition is not offered: with non-proportional bearing damping and gyroscopics it
 * needs the complex modes of the state-space form, and the direct solve is exact.
 * Same range decomposition as Campbell (STYLE M5): disjoint frequency ranges may run
 * concurrently, each call with its own scratch. */
#ifndef CORE_FRF_H
#define CORE_FRF_H

#include <complex.h>
#include <stddef.h>

#include "core/err.h"
#include "core/fe.h"
#include "core/progress.h"

typedef struct core_frf core_frf;

/* FRFs of model (outlives the object) at spin omega (rad/s) over n_freq excitation
 * frequencies freq[] (rad/s, >= 0, copied), input DOF in_dof, outputs out_dof[n_out]
 * (copied; any DOF < core_model_n_dof). CORE_OK: *out is new, destroy with core_frf_destroy.
 * CORE_E_INVALID (bad arguments, where names which), CORE_E_LIMIT, CORE_E_NOMEM. */
core_code core_frf_create(const core_model *model,
                          double omega,
                          const double *freq,
                          size_t n_freq,
                          size_t in_dof,
                          const size_t *out_dof,
                          size_t n_out,
                          core_frf **out,
                          core_err *err);
void core_frf_destroy(core_frf *frf); /* NULL is fine */

/* Solve frequencies [i0, i1). CORE_E_SINGULAR at an undamped resonance hit exactly (or a
 * frequency 0 on a unit that is free to move), CORE_E_NONFINITE, CORE_E_CANCELLED. */
core_code core_frf_run_range(
    core_frf *frf, size_t i0, size_t i1, core_progress_fn progress, void *ctx, core_err *err);

size_t core_frf_n_freq(const core_frf *frf);
/* H of output o at frequency i (m/N, rad/N, m/(N m) or rad/(N m) by the DOFs' kinds);
 * NaN out of range or before the frequency was solved. */
double complex core_frf_h(const core_frf *frf, size_t i, size_t o);

#endif
