/* core/fe.h — finite-element model of a unit: mesh, element matrices, assembly (MODEL §1–2).
 *
 * DOFs per node are [x, y, rx, ry] (core_dof), nodes ordered by z (top first). The mesh has
 * a node at every section boundary, every element boundary, and every component's z
 * (rigid bodies, bearings, generator hub, turbine), so each component sits on a node.
 * Bearing supports (core_bearing.has_support) add two DOFs each (x, y) after all shaft DOFs,
 * in bearing order (core_model_support_dof); only shaft DOFs have a node.
 * The linear equation of motion is  M q'' + (C + omega G) q' + (K - K_M) q = f(t). */
#ifndef CORE_FE_H
#define CORE_FE_H

#include <complex.h>
#include <stddef.h>

#include "core/err.h"
#include "core/unit.h"

/* Most nodes a mesh may have (core_model_create returns CORE_E_LIMIT beyond it): element
 * matrices are 1.5 KiB per element; the caps of what a request may ask live in api/limits.h. */
#define CORE_MAX_NODES 8192

enum { CORE_DOF_X = 0, CORE_DOF_Y = 1, CORE_DOF_RX = 2, CORE_DOF_RY = 3, CORE_DOF_PER_NODE = 4 };

/* Global DOF index of DOF d (CORE_DOF_*) of node. */
static inline size_t core_dof(size_t node, int d)
{
    return node * CORE_DOF_PER_NODE + (size_t)d;
}

typedef struct core_model core_model; /* opaque, immutable after creation: thread-safe reads */

/* Build the mesh and the speed-independent element matrices from unit (read-only; not kept).
 * CORE_OK: *out is a new model the caller destroys with core_model_destroy.
 * Returns CORE_E_INVALID (component off the shaft, bad data; where = component name),
 * CORE_E_LIMIT (too many nodes), CORE_E_NOMEM. */
core_code core_model_create(const core_unit *unit, core_model **out, core_err *err);
void core_model_destroy(core_model *model); /* NULL is fine */

/* Magnetic stiffness of the hub DOFs at spin omega (rad/s) for a model made by
 * core_model_create_km: km[16] (column-major 4 x 4 on [x, y, rx, ry], overwritten) enters K as
 * K - km, like K_M. Called from core_model_assemble, possibly from several threads at once with
 * the same ctx: it must be reentrant. Returns CORE_OK or an error that assemble passes on. */
typedef core_code (*core_model_km_fn)(void *ctx, double omega, double km[16], core_err *err);

/* Like core_model_create, but core_model_assemble takes the hub block of K_M from
 * km_fn(km_ctx, omega) at every spin instead of the linear K_M, whatever generator.model says
 * (used to linearize a nonlinear pull about a speed-dependent stationary point, core/linearize.h).
 * The unit must have a generator (CORE_E_INVALID otherwise). km_ctx is borrowed and must
 * outlive the model. Returns as core_model_create. */
core_code core_model_create_km(
    const core_unit *unit, core_model_km_fn km_fn, void *km_ctx, core_model **out, core_err *err);

size_t core_model_n_nodes(const core_model *model);
/* All DOFs: 4 * n_nodes shaft DOFs, then 2 (x, y) per bearing support in bearing order. */
size_t core_model_n_dof(const core_model *model);
size_t core_model_n_shaft_dof(const core_model *model); /* 4 * n_nodes */
size_t core_model_n_supports(const core_model *model);  /* bearings with has_support */
/* First DOF (x; y is the next) of bearing b's support, >= core_model_n_shaft_dof;
 * (size_t)-1 when the bearing has no support (or b is out of range). */
size_t core_model_support_dof(const core_model *model, size_t bearing);
double core_model_node_z(const core_model *model, size_t node); /* m */
double core_model_length(const core_model *model);              /* m, total shaft length */

/* Node index of each component (index into the unit's arrays as given at creation). */
size_t core_model_body_node(const core_model *model, size_t body);
size_t core_model_bearing_node(const core_model *model, size_t bearing);
/* Generator hub / turbine node; returns (size_t)-1 when the unit has none. */
size_t core_model_generator_node(const core_model *model);
size_t core_model_turbine_node(const core_model *model);

/* The unit description the model was built from, as copied at creation (borrowed, valid for
 * the model's lifetime; its arrays are the model's own copies). */
const core_unit *core_model_unit(const core_model *model);

/* Bearing b's coefficients at spin omega (rad/s): constant, or speed_table interpolated
 * linearly and clamped at the table's ends. */
void core_model_bearing_coef(const core_model *model,
                             size_t bearing,
                             double omega,
                             core_bearing_coef *out);

/* Replace bearing b's constant coefficients (k, c, m; coef->omega ignored) in model by *coef,
 * for a model the caller owns exclusively: the model is otherwise immutable and shared reads
 * are thread-safe, so it must not be used by another thread (nor any analysis be running on
 * it) while this runs. Assembly afterwards equals that of a model created with these
 * coefficients. Returns CORE_OK; CORE_E_INVALID (b out of range, a bearing with a speed table,
 * NULL arguments) or CORE_E_NONFINITE (a coefficient not finite; the model is unchanged). */
core_code core_model_set_bearing_coef(core_model *model,
                                      size_t bearing,
                                      const core_bearing_coef *coef,
                                      core_err *err);

/* Assemble the linear system at spin omega (rad/s) into caller storage, each
 * n_dof x n_dof column-major with ld = n_dof, fully overwritten:
 *   M  mass (shaft consistent mass + rotary inertia, rigid bodies, bearing m, support masses)
 *   C  damping: bearings c + supports c + a M + b K_struct (K_struct = shaft + bearings at
 *      omega + supports: everything in K but the magnetic pull)
 *   G  gyroscopic (skew-symmetric; multiplied by omega in the equation of motion)
 *   K  stiffness: shaft + bearings(omega) + supports - K_M (linear magnetic pull, MODEL §5)
 * A bearing with a support acts on u_journal - u_support (block [[B, -B], [-B, B]] on the
 * journal's x, y and the support's DOFs, B = its k, c, m); the support's k, c act to ground.
 * Any pointer may be NULL to skip that matrix. Returns CORE_OK or CORE_E_NONFINITE (or the
 * error of km_fn for a model made by core_model_create_km, e.g. no stationary point). */
core_code core_model_assemble(const core_model *model,
                              double omega,
                              double *M,
                              double *C,
                              double *G,
                              double *K,
                              core_err *err);

/* Banded storage (issue 12). In band order each bearing support's two DOFs follow its journal
 * node's four (core_model_n_dof rows in all), so every matrix of core_model_assemble is
 * banded with half-bandwidth core_model_band_kd (9 with one support per node, 7 without).
 * core_model_band_order writes pos[dof] = the DOF's row in band order (n_dof entries).
 * core_model_assemble_band assembles the same M, C, G, K as core_model_assemble, band-ordered,
 * in LAPACK general band storage with kl = ku = kd: entry (i, j) at a[kd + i - j + j ld],
 * ld = 2 kd + 1, each array (2 kd + 1) n_dof doubles; any pointer may be NULL. Returns as
 * core_model_assemble. */
size_t core_model_band_kd(const core_model *model);
/* The dynamic stiffness K - w^2 M + i w (C + g G) of n band-stored columns (the layout above,
 * half-bandwidth kd) into ab in the layout of LAPACK's zgbtrf / zgbsv with kl = ku = kd:
 * ldab = 3 kd + 1, the top kd rows zero for the fill-in of pivoting. G may be NULL (none).
 * The unbalance response (g = w) and the FRF (g = the spin, already in C) share it. */
void core_band_dynamic(size_t n,
                       size_t kd,
                       const double *M,
                       const double *C,
                       const double *G,
                       double g,
                       const double *K,
                       double w,
                       double _Complex *ab);
void core_model_band_order(const core_model *model, size_t *pos);
core_code core_model_assemble_band(const core_model *model,
                                   double omega,
                                   double *M,
                                   double *C,
                                   double *G,
                                   double *K,
                                   core_err *err);

/* The 4x4 linear magnetic-pull stiffness K_M on the hub DOFs [x, y, rx, ry] (MODEL §5),
 * column-major into km[16]; zero when the unit has no generator or model != LINEAR.
 * With generator.model == CORE_UMP_NONLINEAR the linear assembly (core_model_assemble) leaves
 * K_M out: the analyses linearize the nonlinear pull about the stationary point themselves. */
void core_model_ump_linear(const core_model *model, double km[16]);

/* Complex amplitudes of the unbalance forces at spin omega: F[i] with f(t) = Re(F e^{i omega t})
 * (MODEL §4: m e omega^2 e^{i phi} (1, -i) on x, y of each body's node). F has n_dof entries,
 * overwritten. */
void core_model_unbalance_force(const core_model *model, double omega, double complex *F);

/* DOF mask of massless DOFs (zero row and column in M at every speed): mask[i] = 1 when DOF i
 * has no mass. mask has n_dof entries. Returns the number of massless DOFs. */
size_t core_model_massless_dofs(const core_model *model, unsigned char *mask);

#endif
