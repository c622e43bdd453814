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
void core_ucs_destroy(core_ucs *ucs); /* NULL is fine */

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
