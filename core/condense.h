/* core/condense.h — exact static condensation of a DOF set (MODEL §2 massless DOFs; the
 * Guyan transformation of docs/benchmarks.md §6).
 *
 * The n DOFs split into masters (kept, in ascending original order) and slaves s. From a
 * stiffness K (n x n, column-major, need not be symmetric):
 *   K_r = K_mm - K_ms K_ss^-1 K_sm,   T = P [I; -K_ss^-1 K_sm]  (n x n_master),
 * P the permutation back to the original DOF order, so q = T q_m and T^T K T = K_r.
 * The same T applied to M, C, G gives their condensed (Guyan) forms; for massless slaves
 * without damping, or with C proportional to K, the condensation is exact (MODEL §2). */
#ifndef CORE_CONDENSE_H
#define CORE_CONDENSE_H

#include <stddef.h>

#include "core/err.h"

typedef struct core_condense core_condense; /* workspace for one partition; one per thread */

/* Workspace for condensing n DOFs, slave_mask[i] = 1 marking DOF i as a slave (n entries,
 * read, not kept). At least one master is required (CORE_E_DIM otherwise).
 * CORE_OK: *out is new, destroy with core_condense_destroy. CORE_E_DIM, CORE_E_LIMIT
 * (n too large for LAPACK's integers), CORE_E_NOMEM. */
core_code
core_condense_create(size_t n, const unsigned char *slave_mask, core_condense **out, core_err *err);
void core_condense_destroy(core_condense *cd); /* NULL is fine */

size_t core_condense_n_master(const core_condense *cd);
/* Original DOF index of master j (0 <= j < n_master), ascending. */
size_t core_condense_master(const core_condense *cd, size_t j);

/* Factor K_ss of K (n x n, ld = n, read-only), form T (kept in cd) and write K_r
 * (n_master x n_master, ld = n_master, overwritten; may be NULL). Returns CORE_OK,
 * CORE_E_NONFINITE (K not finite), CORE_E_SINGULAR (K_ss singular), CORE_E_INTERNAL. */
core_code core_condense_stiffness(core_condense *cd, const double *K, double *Kr, core_err *err);

/* T^T A T for A (n x n, ld = n, read-only) into Ar (n_master x n_master, ld = n_master,
 * overwritten), with T from the last successful core_condense_stiffness (CORE_E_INVALID
 * before one). Uses the workspace's scratch. CORE_E_NONFINITE when A is not finite. */
core_code core_condense_apply(core_condense *cd, const double *A, double *Ar, core_err *err);

/* The transformation T (n x n_master, column-major, ld = n), borrowed from cd; NULL before
 * a successful core_condense_stiffness. */
const double *core_condense_transform(const core_condense *cd);

#endif
