/* core/ucs.h — undamped critical speed map (issue 17): every bearing replaced by an isotropic
 * spring k (no damping, no cross-coupling, no added mass; bearing supports, the shaft and the
 * linear magnetic pull kept as they are, structural damping dropped), and for each k the
 * synchronous forward critical speeds: spins Omega at which a forward whirl of frequency
 * Omega solves the undamped gyroscopic equation (MODEL §3),
 *     (K(k) - Omega^2 (M - i G)) Q = 0,   q(t) = Re(Q e^{i Omega t}),
 * a generalized eigenproblem in mu = Omega^2 (LAPACK zggev on the pencil after exact static
 * condensation of the massless DOFs, core/condense.h; M - iG is Hermitian but indefinite when
 * a body's Jp exceeds its Jt, so no Hermitian-definite solver applies). Real positive mu whose
 * eigenvector whirls forward (forward share of the shaft nodes' x, y amplitude > 1/2) are
 * forward criticals; a forward and a backward root that coincide (a mode gyroscopics do not
 * touch) count once, as forward. K is linear in k: K(k) = K0 + k Kb, assembled once.
 * Same range decomposition as Campbell (STYLE M5): disjoint stiffness ranges may run
 * concurrently; each call has its own scratch. */
#ifndef CORE_UCS_H
#define CORE_UCS_H

#include <stddef.h>

#include "core/eig.h"
#include "core/err.h"
#include "core/progress.h"
#include "core/unit.h"

typedef struct core_ucs core_ucs;

/* Map of unit (read, not kept) over n_k spring stiffnesses k[] (N/m, > 0, copied), up to
 * n_modes (>= 1) forward criticals each. CORE_OK: *out is new, destroy with core_ucs_destroy.
 * CORE_E_INVALID (bad arguments, or the unit's model cannot be built: err as
 * core_model_create), CORE_E_LIMIT, CORE_E_NOMEM. */
core_code core_ucs_create(const core_unit *unit,
                          const double *k,
                          size_t n_k,
                          size_t n_modes,
                          core_ucs **out,
                          core_err *err);
/* The same with a chosen path (issue 12): DENSE as above; BANDED keeps M, G and K(k) in band
 * storage (core/fe.h, O(n_dof kd) memory) and finds the lowest roots mu of each pencil by
 * block Lanczos on L^-1 (M - iG) L^-T, K(k) = L L^T by band Cholesky (dpbtrf): with K(k)
 * symmetric positive definite that operator is Hermitian and its largest positive eigenvalues
 * are 1/mu of the lowest positive roots (massless DOFs give 0: no condensation needed). Blocks
 * of 2 find double roots (forward and backward modes gyroscopics do not split); every reported
 * root's Ritz residual is below CORE_UCS_BAND_RTOL, and the roots are taken in order up to one
 * beyond the last used, all converged (core/ucs_band.c). Both paths give the same criticals to
 * rounding (tests/core/test_ucs_band.c). BANDED refuses a non-symmetric K (a tangential pull
 * stiffness: CORE_E_INVALID) and a K(k) that is not positive definite (a linear pull outweighing
 * the springs: CORE_E_SINGULAR naming k at run). AUTO: DENSE below CORE_UCS_AUTO_MIN_DOF DOFs;
 * from there BANDED, which up to CORE_UCS_DENSE_MAX_DOF keeps dense storage too and solves on
 * it where BANDED refuses (the whole map for a non-symmetric K, one stiffness for an indefinite
 * K(k)); beyond that BANDED alone. */
core_code core_ucs_create_solver(const core_unit *unit,
                                 const double *k,
                                 size_t n_k,
                                 size_t n_modes,
                                 core_eig_solver solver,
                                 core_ucs **out,
                                 core_err *err);
/* As core/static.h's and core/eig.h's dense fallback: 1024 DOFs (~130 MiB of dense pencils). */
#define CORE_UCS_DENSE_MAX_DOF CORE_EIG_FALLBACK_MAX_DOF
/* From this many DOFs on AUTO is BANDED. Measured (make bench's machine, 45 MW example, 61
 * stiffnesses, 4 modes): 36 DOFs dense 0.039 s / banded 0.047 s, 68 DOFs 0.24 / 0.059 s, 132
 * DOFs 2.1 / 0.12 s, 260 DOFs 16 / 0.19 s: the crossing lies near core/eig.h's. */
#define CORE_UCS_AUTO_MIN_DOF CORE_EIG_AUTO_MIN_DOF
/* Ritz residual |C y - theta y| of a reported root relative to the largest |theta| (above). */
#define CORE_UCS_BAND_RTOL 1e-12
void core_ucs_destroy(core_ucs *ucs); /* NULL is fine */
/* DENSE or BANDED: the path the map runs. */
core_eig_solver core_ucs_solver(const core_ucs *ucs);

/* Solve stiffness indices [i0, i1). CORE_E_SINGULAR when the condensation fails (a massless
 * part held by nothing), CORE_E_NOCONV (zggev), CORE_E_CANCELLED, CORE_E_NOMEM. */
core_code core_ucs_run_range(
    core_ucs *ucs, size_t i0, size_t i1, core_progress_fn progress, void *ctx, core_err *err);

/* A stiffness' criticals as a plain array, to move a range between processes
 * (api/chunk_blob.c): export gives the n_modes values stored at stiffness i (borrowed; NULL
 * out of range); import copies n_modes of them into i's slot as run_range stores them
 * (CORE_E_DIM and nothing written when i or n_modes do not fit). Disjoint i may import
 * concurrently. */
const double *core_ucs_export_stiffness(const core_ucs *ucs, size_t i);
core_code core_ucs_import_stiffness(
    core_ucs *ucs, size_t i, const double *crit, size_t n_modes, core_err *err);

size_t core_ucs_n_stiffness(const core_ucs *ucs);
size_t core_ucs_n_modes(const core_ucs *ucs);
double core_ucs_stiffness(const core_ucs *ucs, size_t i); /* N/m */
/* mode-th (0-based, ascending) forward critical speed at stiffness i, rad/s; NaN where the
 * system has fewer forward criticals (or i, mode out of range). */
double core_ucs_critical(const core_ucs *ucs, size_t i, size_t mode);

#endif
