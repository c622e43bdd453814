/* core/ucs_int.h — private parts of core/ucs.c shared with its banded path core/ucs_band.c
 * (STYLE L4). */
#ifndef CORE_UCS_INT_H
#define CORE_UCS_INT_H

#include <complex.h>
#include <stddef.h>

#include "core/eig.h"
#include "core/ucs.h"

struct core_ucs {
    size_t n_k, n_modes, n_dof, n_nodes;
    double *k;               /* n_k, N/m */
    double *crit;            /* n_k x n_modes, rad/s, NaN where none */
    double *M, *G;           /* n_dof^2, column-major (dense storage, or NULL) */
    double *K0;              /* stiffness with every bearing spring 0 */
    double *Kb;              /* d K / d k: the bearings' unit springs */
    unsigned char *massless; /* n_dof (with dense storage) */
    size_t n_massless;
    core_eig_solver solver;      /* DENSE or BANDED */
    size_t kd;                   /* band storage: half-bandwidth */
    double *Mb, *Gb, *K0b, *Kbb; /* the same in core/fe.h's band layout (or NULL) */
    size_t *pos;                 /* pos[dof] = its row in band order (core_model_band_order) */
};

/* A root mu = Omega^2 of the pencil and where its eigenvector is (the solver's column). */
typedef struct core_ucs_root {
    double mu;
    size_t col;
} core_ucs_root;

/* The full-DOF shape (n_dof entries, original order) of the root in column col into q. */
typedef void (*core_ucs_shape_fn)(void *ctx, size_t col, double complex *q);

/* From roots[0..nr) (real, positive, ascending), the forward criticals at stiffness i into
 * u->crit: clusters of <= 2 roots within CORE_UCS_CLUSTER_RTOL, each cluster's forward count by
 * the forward share of the span of its shapes (q: 2 n_dof scratch). Returns how many roots it
 * used (all of them when fewer than n_modes are forward); *found gets the forward criticals. */
size_t core_ucs_pick(core_ucs *u,
                     size_t i,
                     const core_ucs_root *roots,
                     size_t nr,
                     double complex *q,
                     core_ucs_shape_fn shape,
                     void *ctx,
                     size_t *found);

/* Stiffness i on the dense path (the banded one's fallback where K(k) is not positive definite
 * and the map keeps dense storage, core/ucs.h AUTO). */
core_code core_ucs_dense_one(core_ucs *u, size_t i, core_err *err);

/* The banded path (core/ucs_band.c): the stiffnesses [i0, i1) for run_range. */
core_code core_ucs_band_run(
    core_ucs *u, size_t i0, size_t i1, core_progress_fn progress, void *ctx, core_err *err);

#endif
