/* core/eig_int.h — private parts of core/eig.c shared with core/campbell.c (STYLE L4). */
#ifndef CORE_EIG_INT_H
#define CORE_EIG_INT_H

#include <complex.h>
#include <lapacke.h>
#include <stddef.h>

#include "core/eig.h"

/* Tolerances of the eigen-analysis (STYLE M5: documented, not buried).
 * CORE_EIG_DEGEN_RTOL: two roots closer than this (relative to |lambda|) form a degenerate pair
 *   that is split into its circular forward/backward parts (docs/API.md).
 * CORE_EIG_INF_RTOL: a pencil root with |beta| <= tol |alpha| (pencil scaled to unit norms, see
 *   eig.c) is infinite (massless DOFs) and discarded.
 * CORE_EIG_STAB_RTOL, CORE_EIG_STAB_ATOL: a root counts as unstable only when
 *   Re(lambda) > RTOL |lambda| + ATOL rho, rho = largest |lambda| (the backward error of the
 *   eigenvalues is of order eps rho, so an undamped system, Re ~ 1e-13 |lambda|, is stable).
 * CORE_EIG_TILT_RTOL: a mode whose largest translation is below this times its largest rotation
 *   (m per rad) is a pure tilting mode: it is scaled by its largest rotation and its whirl is
 *   taken from the slope vectors (ry, -rx) at every node.
 * CORE_EIG_AMP_FRAC, CORE_EIG_WHIRL_TOL: docs/API.md's 1 % amplitude and 0.01 ratio thresholds. */
#define CORE_EIG_DEGEN_RTOL 1e-8
#define CORE_EIG_INF_RTOL   1e-7
#define CORE_EIG_STAB_RTOL  1e-9
#define CORE_EIG_STAB_ATOL  1e-12
#define CORE_EIG_TILT_RTOL  1e-9
#define CORE_EIG_AMP_FRAC   0.01
#define CORE_EIG_WHIRL_TOL  0.01
#define CORE_EIG_ZETA_MAX   0.99

/* Banded solver (core/eig_banded.c). The roots found are complete inside a verified circle
 * |lambda - sigma| < R; a mode of damping ratio <= CORE_EIGB_ZETA_C with wd <= R sqrt(1 -
 * CORE_EIGB_ZETA_C^2) lies inside it, so only modes below that frequency are reported (more
 * heavily damped ones below it could lie outside: the dense path is the reference for them).
 * CORE_EIGB_RESIDUAL_MAX: the largest backward error |P(lambda) x| / ((|lambda|^2 |M| +
 * |lambda| |D| + |K|) |x|) (Frobenius norms) a reported mode may have (issue 12). */
#define CORE_EIGB_ZETA_C       0.3
#define CORE_EIGB_RESIDUAL_MAX 1e-10

typedef struct core_eigb_ws core_eigb_ws;
core_eigb_ws *core_eigb_ws_create(const core_model *model, core_err *err);
void core_eigb_ws_destroy(core_eigb_ws *ws); /* NULL is fine */
/* Roots of the model at omega: every root inside a circle verified by a count, enough that
 * `want` modes (Im > 0, zeta < CORE_EIG_ZETA_MAX) have wd <= *wcut (or CORE_E_NOCONV).
 * *lambda[n_roots] and *vecs (n_dof entries per root, original DOF order, displacement part;
 * the second of a conjugate pair has the conjugate vector) are borrowed from ws until the
 * next call. The result depends on the arguments only (no state kept between calls). */
core_code core_eigb_roots(const core_model *model,
                          double omega,
                          size_t want,
                          core_eigb_ws *ws,
                          size_t *n_roots,
                          const double complex **lambda,
                          const double complex **vecs,
                          double *wcut,
                          core_err *err);
/* The backward error above of (lambda, x) (x: n_dof entries, original order) for the
 * matrices of the last core_eigb_roots call. */
double core_eigb_residual(core_eigb_ws *ws, double complex lambda, const double complex *x);

/* The projection's kernels of the banded solver (core/eig_banded.c, ritz_hessenberg), shown
 * for their unit test (tests/core/test_eig_banded_hqr.c). core_eigb_hqr: the eigenvalues of
 * the upper Hessenberg a (n x n, leading dimension lda; destroyed) into wr, wi, each where it
 * deflated, a complex pair as (wr, +wi), (wr, -wi); 0, or -1 when a root takes more than 30
 * iterations. core_eigb_invit: a right eigenvector yr + i yi (|y|_1 = 1) of the upper
 * Hessenberg H (m x m, leading dimension ldh) for its eigenvalue tr + i ti by one
 * inverse-iteration step, eps3 = eps |H| replacing a zero pivot, ar and ai (m x m) scratch;
 * 0, or -1 when the vector fails dlaein's growth test. */
int core_eigb_hqr(size_t n, double *a, size_t lda, double *wr, double *wi);
/* The banded solver's real band LU (core/eig_banded.c), shown for its unit test
 * (tests/core/test_eig_banded_lu.c): ab (n columns, leading dimension ldab >= 3 kd + 1) in
 * dgbtrf's layout with kl = ku = kd and the first kd rows zero, factored in place with the
 * pivots (1-based) into ipiv, as dgbtrf; 0, or j + 1 at the first zero pivot j (the factors
 * then unfinished). */
int core_eigb_band_lu(size_t n, size_t kd, double *ab, size_t ldab, lapack_int *ipiv);
int core_eigb_invit(size_t m,
                    const double *H,
                    size_t ldh,
                    double tr,
                    double ti,
                    double eps3,
                    double *ar,
                    double *ai,
                    double *yr,
                    double *yi);

/* Make *m a core_modes over caller storage (no allocation): modes[max_modes],
 * shapes[max_modes * n_dof], ratios[max_modes * n_nodes], overdamped[2 * n_dof]. The storage
 * must outlive *m; core_modes_destroy must not be called on it. */
void core_modes_bind(core_modes *m,
                     size_t n_dof,
                     size_t n_nodes,
                     size_t max_modes,
                     core_mode *modes,
                     double complex *shapes,
                     double *ratios,
                     double complex *overdamped);

#endif
