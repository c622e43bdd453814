/* core/eig.h — state-space eigen-analysis, whirl classification (MODEL §3, docs/API.md "modal").
 *
 * Roots of det(lambda^2 M + lambda (C + omega G) + K) = 0 from the first-order form
 * (LAPACK dgeev on A = [[0, I], [-M^-1 K, -M^-1 (C + omega G)]] when M is regular, dggev on
 * the pencil when M is singular — massless DOFs; infinite eigenvalues discarded; exact static
 * condensation of massless DOFs is used instead where it is exact, MODEL §2).
 * For large meshes the banded solver (core/eig_banded.c, issue 12) finds the lowest modes by
 * shift-invert Krylov-Schur on band storage; core_eig_ws_create_solver chooses. */
#ifndef CORE_EIG_H
#define CORE_EIG_H

#include <complex.h>
#include <stddef.h>

#include "core/err.h"
#include "core/fe.h"

typedef enum core_whirl {
    CORE_WHIRL_FORWARD = 0,
    CORE_WHIRL_BACKWARD,
    CORE_WHIRL_MIXED,
    CORE_WHIRL_PLANAR
} core_whirl;

/* "forward", "backward", "mixed", "planar" (static storage). */
const char *core_whirl_name(core_whirl w);

/* One mode: the root with Im(lambda) > 0 of a conjugate pair with zeta < 0.99. */
typedef struct core_mode {
    double complex lambda;    /* sigma + i wd, rad/s */
    double wd;                /* damped frequency Im(lambda), rad/s, > 0 */
    double wn;                /* |lambda|, rad/s */
    double zeta;              /* -sigma / |lambda| */
    double logdec;            /* 2 pi zeta / sqrt(1 - zeta^2) */
    core_whirl whirl;         /* docs/API.md rules (1 % amplitude, 0.01 ratio thresholds) */
    double whirl_ratio;       /* amplitude-weighted mean of node_whirl_ratio, in [-1, 1] */
    double complex *shape;    /* n_dof right-eigenvector entries (displacement part), scaled
                                 so the largest translational amplitude of the shaft nodes is
                                 1 with phase 0 (support DOFs scaled along); storage belongs
                                 to the core_modes */
    double *node_whirl_ratio; /* n_nodes, in [-1, 1]; storage belongs to the core_modes */
    double residual;          /* backward error |P(lambda) x| / ((|lambda|^2 |M| + |lambda| |D|
                                 + |K|) |x|), Frobenius norms, of shape x (issue 12) */
} core_mode;

/* Which eigen-solver runs (issue 12): DENSE is the full state-space solve (every root);
 * BANDED the shift-invert Krylov solver on band storage for the lowest modes
 * (core/eig_banded.c); AUTO picks BANDED from CORE_EIG_AUTO_MIN_DOF DOFs on. */
typedef enum core_eig_solver { CORE_EIG_AUTO = 0, CORE_EIG_DENSE, CORE_EIG_BANDED } core_eig_solver;

/* "auto", "dense", "banded" (static storage). */
const char *core_eig_solver_name(core_eig_solver s);

/* From this many DOFs on, AUTO uses the banded solver. Measured on the 2-core machine of
 * `make bench` (45 MW example refined, Campbell 101 speeds, 8 modes, one thread): 36 DOFs
 * dense 0.11 s / banded 0.10 s, 44 DOFs 0.20 / 0.22 s, 68 DOFs 0.50 / 0.21 s, 132 DOFs
 * 1.90 / 0.29 s; the crossing lies between 44 and 68. */
#define CORE_EIG_AUTO_MIN_DOF 56
/* AUTO falls back to the dense solve where the banded one cannot complete the band (core/eig.c)
 * up to this many DOFs: dense 2 n_dof x 2 n_dof pencils, ~130 MiB at 1024 (api/limits.h
 * API_MAX_DENSE_NODES). */
#define CORE_EIG_FALLBACK_MAX_DOF 1024

/* Result of one eigen-analysis at one speed. Fields are read-only for callers. */
typedef struct core_modes {
    size_t n_dof, n_nodes;
    size_t max_modes; /* capacity given at creation */
    double omega;     /* spin of this analysis, rad/s */
    size_t n_modes;   /* <= max_modes: the lowest by wd, sorted ascending */
    core_mode *modes;
    size_t n_overdamped;        /* real roots and pairs with zeta >= 0.99, sorted by |lambda| */
    double complex *overdamped; /* one entry per overdamped root (pairs once, Im >= 0) */
    int stable;                 /* 1 when every finite root (overdamped included) has Re < 0 */
    double max_real;            /* largest Re(lambda) over all finite roots, rad/s */
    core_eig_solver solver;     /* the solver that ran (DENSE or BANDED). BANDED finds the roots
                                   inside a verified circle only: overdamped, stable and
                                   max_real then cover those roots, not the whole spectrum */
} core_modes;

/* Storage for up to max_modes modes of an n_dof system with n_nodes shaft nodes
 * (core_model_n_nodes; n_dof may exceed 4 n_nodes by the bearing-support DOFs).
 * NULL + err (CORE_E_NOMEM) on failure. */
core_modes *core_modes_create(size_t n_dof, size_t n_nodes, size_t max_modes, core_err *err);
void core_modes_destroy(core_modes *modes); /* NULL is fine */
/* Deep copy of src into dst (same n_dof, n_nodes; dst->max_modes >= src->n_modes). */
core_code core_modes_copy(core_modes *dst, const core_modes *src, core_err *err);

typedef struct core_eig_ws core_eig_ws; /* scratch for one model; one per thread */

/* Workspace for analyses of model (sizes, LAPACK lwork queries done here, once).
 * NULL + err on failure. The model must outlive the workspace. */
core_eig_ws *core_eig_ws_create(const core_model *model, core_err *err);
/* Workspace for core_eig_modes_matrices on systems of n_dof DOFs. */
core_eig_ws *core_eig_ws_create_n(size_t n_dof, core_err *err);
/* Workspace for core_eig_modes with a chosen solver; AUTO resolves here from the model's size
 * (core_eig_ws_solver tells which). A BANDED workspace holds band storage only (O(n_dof
 * bandwidth) memory, no dense matrix) and cannot run core_eig_modes_matrices. Each solve's
 * result depends on (model, omega, max_modes) only, not on earlier solves. */
core_eig_ws *
core_eig_ws_create_solver(const core_model *model, core_eig_solver solver, core_err *err);
core_eig_solver core_eig_ws_solver(const core_eig_ws *ws);
/* The solver AUTO resolves to for model. */
core_eig_solver core_eig_solver_auto(const core_model *model, core_eig_solver requested);
void core_eig_ws_destroy(core_eig_ws *ws); /* NULL is fine */

/* Damped modes of the model at spin omega (rad/s): assembles, solves, classifies whirl,
 * splits degenerate forward/backward pairs into circular parts (docs/API.md), sorts by wd and
 * keeps the lowest out->max_modes. out is overwritten.
 * Returns CORE_OK, CORE_E_NONFINITE, CORE_E_NOCONV, CORE_E_SINGULAR, CORE_E_INTERNAL. */
core_code core_eig_modes(
    const core_model *model, double omega, core_eig_ws *ws, core_modes *out, core_err *err);

/* The same for explicitly given matrices (n_dof x n_dof column-major, ld = n_dof, read-only):
 * M q'' + (C + omega G) q' + K q = 0. Used by core_eig_modes and by analyses that linearize
 * about a stationary point (K replaced by a tangent stiffness). The first 4 out->n_nodes DOFs
 * are the shaft nodes' [x, y, rx, ry] blocks (4 n_nodes <= n_dof); DOFs after them (bearing
 * supports, core_model_support_dof) take part in the solve and the shapes but not in the
 * scaling or the whirl classification. */
core_code core_eig_modes_matrices(size_t n_dof,
                                  const double *M,
                                  const double *C,
                                  const double *G,
                                  const double *K,
                                  double omega,
                                  core_eig_ws *ws,
                                  core_modes *out,
                                  core_err *err);

/* Whirl ratio of one node from complex x, y amplitudes: 2 (-Im(conj(X) Y)) / (|X|^2 + |Y|^2),
 * in [-1, 1]; +1 circular forward (docs/API.md). 0 when both vanish. */
double core_whirl_ratio(double complex X, double complex Y);

/* Modal assurance criterion |a^H b|^2 / ((a^H a)(b^H b)) of two complex vectors of length n. */
double core_mac(size_t n, const double complex *a, const double complex *b);
/* a^H a as core_mac sums it, and core_mac from the two norms so summed: the same bits as
 * core_mac, for a tracking that compares one shape with many (core/campbell.c), where the
 * norms were two thirds of the arithmetic. */
double core_mac_norm(size_t n, const double complex *a);
double
core_mac_normed(size_t n, const double complex *a, const double complex *b, double aa, double bb);

#endif
