/* core/frf.h — frequency response functions at a fixed spin (issue 17, MODEL §4):
 *     (K - omega_f^2 M + i omega_f (C + Omega G)) H = e_in,
 * H[j] the complex receptance of DOF j to a unit harmonic force (or moment) on DOF in,
 * f(t) = Re(e^{i omega_f t}); all matrices assembled once at the spin Omega (bearing
 * coefficients and the linear magnetic pull at Omega, core_model_assemble_band).
 * One direct complex band LU solve per frequency (LAPACK zgbsv) in core_model_band_order,
 * where the shaft couples neighbouring nodes only and a bearing support's DOFs follow its
 * journal's: half-bandwidth core_model_band_kd (7, 9 with supports), cost ~n kd^2 and memory
 * ~n kd whatever the supports, so a mesh of API_MAX_NODES (api/limits.h) is cheap. Modal
 * superposition of the complex state-space modes (core_frf_modal) was measured against it
 * (docs/frf.md): all modes cost a dense O(n^3) eigen-solve, truncation misses 1e-8, so the
 * analysis runs the direct solve.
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

/* The arguments both FRF methods share (core_frf_create, core_frf_modal), checked: a model,
 * at most max_dof DOFs (what LAPACK's int indexing of that method's matrices allows), a finite
 * spin, existing input and output DOFs, finite frequencies >= 0. CORE_OK, or the error with
 * where = the member at fault. */
core_code core_frf_check(const core_model *model,
                         double omega,
                         const double *freq,
                         size_t n_freq,
                         size_t in_dof,
                         const size_t *out_dof,
                         size_t n_out,
                         size_t max_dof,
                         core_err *err);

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

/* A frequency's responses as a plain array, to move a range between processes
 * (api/chunk_blob.c): export gives the n_out values H stored at frequency i (borrowed; NULL out
 * of range); import copies n_out of them into i's slot as run_range stores them (CORE_E_DIM
 * and nothing written when i or n_out do not fit). Disjoint i may import concurrently. */
const double complex *core_frf_export_freq(const core_frf *frf, size_t i);
core_code
core_frf_import_freq(core_frf *frf, size_t i, const double complex *h, size_t n_out, core_err *err);

size_t core_frf_n_freq(const core_frf *frf);
/* H of output o at frequency i (m/N, rad/N, m/(N m) or rad/(N m) by the DOFs' kinds);
 * NaN out of range or before the frequency was solved. */
double complex core_frf_h(const core_frf *frf, size_t i, size_t o);

/* Modal superposition (issue 17, docs/frf.md), a measurement beside the direct solve:
 * H(w) = sum_r x_r[out] (y_r^H [0; e_in]) / (i w - lambda_r) over the roots of the first-order
 * form z' = A z, A = [[0, I], [-M^-1 K, -M^-1 (C + omega G)]] (dense, LAPACK dgeev), x_r the
 * right eigenvectors and y_r^H the rows of (B X)^-1, B = diag(I, M) (biorthonormal left
 * eigenvectors, degenerate pairs included). n_modes: the lowest roots by |lambda| (a conjugate
 * pair counted as two, never split; 0 = all 2 n_dof, the exact result); residual != 0 adds the
 * static residual flexibility K^-1 e_in - sum_kept x_r y_r^H [0; e_in] / (-lambda_r) to a
 * truncated sum. h: n_freq x n_out, frequency-major, caller's; *n_used (may be NULL) gets the
 * roots kept. Needs a regular M (CORE_E_SINGULAR, where "mass", with massless DOFs) and, for
 * the residual, a regular K (where "residual"); CORE_E_INVALID, CORE_E_NOCONV, CORE_E_NOMEM. */
core_code core_frf_modal(const core_model *model,
                         double omega,
                         const double *freq,
                         size_t n_freq,
                         size_t in_dof,
                         const size_t *out_dof,
                         size_t n_out,
                         size_t n_modes,
                         int residual,
                         double complex *h,
                         size_t *n_used,
                         core_err *err);

/* The FRF error measure of docs/frf.md: per output, max_i |a - b| over max_i |b| (the
 * absolute difference where b is all zero), the worst output; a, b n_freq x n_out,
 * frequency-major. (A pointwise relative error is meaningless at anti-resonances.) */
double
core_frf_error(const double complex *a, const double complex *b, size_t n_freq, size_t n_out);

#endif
