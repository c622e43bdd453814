/* core/reduce.h — model reduction: Guyan, IRS and iterated IRS (MODEL §7, T §2.5, F §3,
 * docs/benchmarks.md §6).
 *
 * Masters e (kept, ascending original order), slaves i. With the partitions of M and K,
 *   Guyan          T_G = P [I; -K_ii^-1 K_ie]
 *   IRS (it = 1)   T_1 = T_G + S M T_G M_G^-1 K_G
 *   iterated IRS   T_{j+1} = T_G + S M T_j M_j^-1 K_j,  M_j = T_j^T M T_j, K_j = T_j^T K T_j
 * with S = P [[0, 0], [0, K_ii^-1]] P^T and P the permutation back to the original DOF order
 * (so q = T q_e and the master rows of T are the identity for every method). The same T
 * reduces C, G (T^T X T) and forces (T^T f). Without damping and spin, iterated IRS converges
 * to the exact lowest eigenvalues of (K, M) that the masters can represent (SEREP).
 * Guyan on exactly the massless DOFs is exact static condensation (core/condense.h). */
#ifndef CORE_REDUCE_H
#define CORE_REDUCE_H

#include <stddef.h>

#include "core/eig.h"
#include "core/err.h"
#include "core/fe.h"

typedef enum core_reduce_method { CORE_REDUCE_GUYAN = 0, CORE_REDUCE_IRS } core_reduce_method;

/* "guyan", "irs" (static storage). */
const char *core_reduce_method_name(core_reduce_method m);

typedef struct core_reduce core_reduce; /* one partition, its T and scratch; one per thread */

/* Reduction of n DOFs keeping the DOFs with master_mask[i] != 0 (n entries, read, not kept).
 * At least one master (CORE_E_DIM otherwise). CORE_OK: *out is new, destroy with
 * core_reduce_destroy. CORE_E_DIM, CORE_E_LIMIT (n beyond LAPACK's integers), CORE_E_NOMEM. */
core_code
core_reduce_create(size_t n, const unsigned char *master_mask, core_reduce **out, core_err *err);
void core_reduce_destroy(core_reduce *rd); /* NULL is fine */

size_t core_reduce_n(const core_reduce *rd);        /* full size n */
size_t core_reduce_n_master(const core_reduce *rd); /* reduced size */
/* Original DOF index of master j, ascending. */
size_t core_reduce_master(const core_reduce *rd, size_t j);

/* Form T from M and K (n x n, column-major, ld = n, read-only; K_ii must be regular, M_j
 * regular for IRS). iterations: IRS passes for CORE_REDUCE_IRS (1 = IRS, > 1 iterated IRS),
 * ignored for Guyan. Keeps T, M_R = T^T M T and K_R = T^T K T in rd. Returns CORE_OK,
 * CORE_E_INVALID (unknown method, iterations < 1 for IRS), CORE_E_NONFINITE (M or K),
 * CORE_E_SINGULAR (K_ii or a reduced mass matrix singular), CORE_E_INTERNAL. */
core_code core_reduce_compute(core_reduce *rd,
                              const double *M,
                              const double *K,
                              core_reduce_method method,
                              int iterations,
                              core_err *err);

/* The same from model at spin omega on the banded path (issue 12): M and K assembled in band
 * storage (core/fe.h), K_ii of the slaves in band order factored by dgbtrf (O(n kd^2), its
 * half-bandwidth <= kd), every product with M or K a band product (O(n kd n_master)): memory
 * O(n (kd + n_master)), no n x n matrix. T, M_R, K_R equal core_reduce_compute's on the
 * assembled matrices to rounding (tests/core/test_reduce_banded.c). Returns as
 * core_reduce_compute, plus CORE_E_DIM (model of another size) and the assembly's errors. */
core_code core_reduce_compute_model(core_reduce *rd,
                                    const core_model *model,
                                    double omega,
                                    core_reduce_method method,
                                    int iterations,
                                    core_err *err);

/* Up to this many DOFs core_reduce_compute_auto and core_reduce_assemble (scratch NULL) assemble
 * dense
 * n x n matrices (core_reduce_compute, core_reduce_assemble: the results of every model of
 * api/limits.h's API_MAX_DENSE_NODES stay what they were); beyond it band storage
 * (core_reduce_compute_model, core_reduce_assemble_band: O(n (kd + n_master)) memory, where
 * 2112 nodes in dense storage would need 4 x 570 MiB). The same size as core/static.h's. */
#define CORE_REDUCE_DENSE_MAX_DOF CORE_EIG_FALLBACK_MAX_DOF

/* core_reduce_compute on M and K of model at omega (dense, assembled and freed here) up to
 * CORE_REDUCE_DENSE_MAX_DOF DOFs, core_reduce_compute_model beyond. Returns as those.
 * core_reduce_assemble with scratch NULL makes the same choice. */
core_code core_reduce_compute_auto(core_reduce *rd,
                                   const core_model *model,
                                   double omega,
                                   core_reduce_method method,
                                   int iterations,
                                   core_err *err);

/* As core_reduce_assemble, assembling each matrix in band storage held by rd (no scratch). */
core_code core_reduce_assemble_band(core_reduce *rd,
                                    const core_model *model,
                                    double omega,
                                    double *Mr,
                                    double *Cr,
                                    double *Gr,
                                    double *Kr,
                                    core_err *err);

/* T (n x n_master, ld = n), M_R and K_R (n_master x n_master, ld = n_master) of the last
 * successful core_reduce_compute, borrowed from rd; NULL before one. */
const double *core_reduce_transform(const core_reduce *rd);
const double *core_reduce_mass(const core_reduce *rd);
const double *core_reduce_stiffness(const core_reduce *rd);

/* Ar = T^T A T for A (n x n, ld = n, read-only) into Ar (n_master x n_master, ld = n_master,
 * overwritten). CORE_E_INVALID before a successful compute, CORE_E_NONFINITE for A. */
core_code core_reduce_matrix(core_reduce *rd, const double *A, double *Ar, core_err *err);

/* fr = T^T f for f (n) into fr (n_master, overwritten). CORE_E_INVALID before compute. */
core_code core_reduce_vector(const core_reduce *rd, const double *f, double *fr, core_err *err);

/* The reduced system of model at spin omega (rad/s): assembles M, C, G, K one at a time into
 * scratch (n x n doubles, caller's, overwritten; NULL: an n x n scratch held by rd, made on the
 * first call, up to CORE_REDUCE_DENSE_MAX_DOF DOFs, band storage as core_reduce_assemble_band
 * beyond) and writes T^T X T into Mr, Cr, Gr, Kr
 * (n_master x n_master each, ld = n_master, overwritten; any may be NULL to skip), with the T
 * of the last core_reduce_compute (fixed: paper F reduces once and keeps T over the speed
 * range). For core_eig_modes_matrices on the reduced model (n_master = 4 x master nodes).
 * Returns CORE_OK, CORE_E_INVALID (before compute), CORE_E_DIM (model of another size),
 * CORE_E_NONFINITE. */
core_code core_reduce_assemble(core_reduce *rd,
                               const core_model *model,
                               double omega,
                               double *scratch,
                               double *Mr,
                               double *Cr,
                               double *Gr,
                               double *Kr,
                               core_err *err);

/* Master masks for a model (mask: n_dof entries, overwritten, 1 = master):
 * default: all 4 DOFs (translations and rotations) of every rigid body's node and of the
 *          turbine node (MODEL §7; paper F's generator + turbine nodes). CORE_E_DIM when the
 *          model has neither.
 * nodes:   all 4 DOFs of the given nodes (n_list entries). CORE_E_DIM for a node out of range
 *          or an empty list.
 * dofs:    the given global DOF indices (n_list entries, core_dof numbering). CORE_E_DIM as
 *          above. */
core_code core_reduce_masters_default(const core_model *model, unsigned char *mask, core_err *err);
core_code core_reduce_masters_nodes(const core_model *model,
                                    size_t n_list,
                                    const size_t *nodes,
                                    unsigned char *mask,
                                    core_err *err);
core_code core_reduce_masters_dofs(
    size_t n_dof, size_t n_list, const size_t *dofs, unsigned char *mask, core_err *err);

#endif
