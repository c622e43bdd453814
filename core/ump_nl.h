/* core/ump_nl.h — nonlinear unbalanced magnetic pull of a generator rim on its hub
 * (MODEL §5 "Nonlinear pull"; T 11-13, D 6-8, tangential part E 12-16).
 *
 * The rim of height h spans xi in [l - h/2, l + h/2] below the hub node (l > 0: rim centre
 * below the hub). Given the air-gap eccentricity state u = q_hub + u_ie on the hub DOFs
 * [x, y, rx, ry] (u_ie = (ex, ey, 0, 0) the stator eccentricity), a rim slice at xi is off
 * centre by ur = (ur1, ur2) = (x + ry xi, y - rx xi) and carries the load per length
 *   radial:        df = (ke/h) ur g(|ur|/dR) dxi
 *                     + (kT/h) (ur2, -ur1) g(|ur|/dR) dxi
 *   componentwise: df = (ke/h) (ur1 g(ur1/dR), ur2 g(ur2/dR)) dxi      (paper D as printed)
 *                     + (kT/h) (ur2 g(ur2/dR), -ur1 g(ur1/dR)) dxi
 * with the exact g(r) = (1 - r^2)^(-3/2) (never the truncated series). The generalized force
 * on the hub is f = [int dfx, int dfy, -int xi dfy, +int xi dfx] (the conservative form),
 * i.e. f = int B(xi)^T df with B = d ur / d u = [[1, 0, 0, xi], [0, 1, -xi, 0]]. h = 0 is a
 * point pull at xi = l. For small u, f = K_M u (core/ump.h, MODEL §5).
 *
 * Tangential part (thesis §2.2, E): the same law with ke replaced by kT and each ur_i by the
 * perpendicular component, i.e. the slice's radial load turned by -90 degrees and scaled by
 * kT / ke, so f_T = (kT/ke) (f_y, -f_x, M_y, -M_x) of the radial part (tests/core/
 * test_ump_nl.c checks it against closed-form integrals and a plain Simpson rule). For small u
 * it integrates to the kT terms of K_M exactly as before; the difference from a linear
 * tangential part grows like 1.5 (e/dR)^2.
 *
 * Quadrature: composite Gauss-Legendre. The integrand is analytic on the rim except where
 * |ur(xi)| = dR (radial; |ur|^2 is quadratic in xi, so two real points outside the rim) or
 * |ur1| = dR, |ur2| = dR (componentwise). The rim is bisected until each panel's Bernstein
 * ellipse parameter rho with respect to every such point is >= rho_min; the n-point rule's
 * error then falls like rho^(-2n). With the defaults (16 points, rho_min 3.5) forces and
 * Jacobian integrate to 1e-12 relative or better for |ur|/dR <= 0.95 (tests/core/test_ump_nl.c
 * checks against closed-form integrals); measured against a 64-point rho_min 6 rule the error
 * is ~1e-15 up to 0.999 (10 panels) and ~1e-12 at 0.99999 (17 panels). The panel
 * structure depends only on the singular points, so f is smooth in u between (rare) panel
 * changes, each of which moves f by less than the quadrature error.
 *
 * Pure functions on caller storage: no allocation, no global state; thread-safe. */
#ifndef CORE_UMP_NL_H
#define CORE_UMP_NL_H

#include "core/err.h"
#include "core/unit.h"

enum {
    CORE_UMP_NL_GAUSS_DEFAULT = 16,  /* Gauss points per panel */
    CORE_UMP_NL_GAUSS_MAX = 64,      /* largest accepted n_gauss */
    CORE_UMP_NL_PANELS_DEFAULT = 64, /* most panels one evaluation may use */
    CORE_UMP_NL_PANELS_MAX = 256     /* largest accepted max_panels */
};
#define CORE_UMP_NL_RHO_DEFAULT 3.5 /* Bernstein-ellipse parameter every panel must clear */

/* Rim and quadrature parameters; 0 in n_gauss, rho_min or max_panels selects the default. */
typedef struct core_ump_nl_params {
    double height;  /* h, m, >= 0 (0: point pull at xi = offset) */
    double offset;  /* l, m, rim centre below hub positive */
    double air_gap; /* dR, m, > 0 */
    double ke;      /* linear radial stiffness of the whole rim, N/m (kR) */
    double kt;      /* tangential stiffness kT, N/m (0 without damper-winding effect) */
    core_ump_law law;
    int n_gauss;    /* Gauss-Legendre points per panel, 1 ... CORE_UMP_NL_GAUSS_MAX */
    double rho_min; /* > 1; larger = more panels near the stator */
    int max_panels; /* 1 ... CORE_UMP_NL_PANELS_MAX */
} core_ump_nl_params;

/* Initialized evaluator: the parameters with defaults filled in and the Gauss-Legendre nodes
 * and weights on [-1, 1]. Plain data in caller storage; read-only after core_ump_nl_init. */
typedef struct core_ump_nl {
    core_ump_nl_params p;
    double gx[CORE_UMP_NL_GAUSS_MAX];
    double gw[CORE_UMP_NL_GAUSS_MAX];
} core_ump_nl;

/* Facts about one evaluation. */
typedef struct core_ump_nl_info {
    double r_max;    /* max |ur|/dR on the rim (at one of its ends: |ur|^2 is convex in xi) */
    double r_top;    /* |ur|/dR at the upper rim end xi = l - h/2 */
    double r_bottom; /* |ur|/dR at the lower rim end xi = l + h/2 */
    int contact;     /* 1 when r_max >= 1: the rim touches the stator */
    int panels;      /* quadrature panels used (0 for h = 0 or on contact) */
    int refined;     /* 1 when max_panels stopped the refinement (accuracy below the target) */
} core_ump_nl_info;

/* Parameters with the rim and pull of a unit's generator (k_radial, k_tangential, law) and
 * default quadrature. */
void core_ump_nl_params_from_generator(const core_generator *g, core_ump_nl_params *out);

/* Validate par, fill defaults, compute the Gauss-Legendre rule into *nl (overwritten).
 * Returns CORE_OK, or CORE_E_INVALID (where = "core_ump_nl_init": h < 0, dR <= 0, non-finite
 * values, n_gauss / rho_min / max_panels out of range, unknown law). */
core_code core_ump_nl_init(core_ump_nl *nl, const core_ump_nl_params *par, core_err *err);

/* Generalized magnetic force on the hub at air-gap state u[4] = q_hub + u_ie
 * ([x, y] m, [rx, ry] rad):
 *   f[4]  = [fx, fy (N), Mx, My (N m)], overwritten;
 *   jac   = d f / d u, 4 x 4 column-major (jac[i + 4 j] = d f_i / d u_j), or NULL to skip;
 *           symmetric when kt = 0 (the pull is conservative);
 *   info  = facts about the evaluation, or NULL.
 * Returns CORE_OK; CORE_E_INVALID with where = "contact" when |ur| >= dR somewhere on the rim
 * (f and jac are then zero, info->contact = 1, info->r_max the finite ratio — never NaN);
 * CORE_E_NONFINITE (where = "core_ump_nl_force") for a non-finite u. err may be NULL. */
core_code core_ump_nl_force(const core_ump_nl *nl,
                            const double u[4],
                            double f[4],
                            double *jac,
                            core_ump_nl_info *info,
                            core_err *err);

/* |ur(xi)| / dR of the rim slice at xi (m below the hub) for state u[4]. */
double core_ump_nl_ratio(const core_ump_nl *nl, const double u[4], double xi);

/* Total pull of a uniformly displaced rim at relative eccentricity eps = e/dR (0 <= eps < 1):
 * fe = ke dR eps / (1 - eps^2)^(3/2), N (T 10-11, MODEL §5). ke N/m, air_gap m.
 * Returns +inf for eps >= 1. */
double core_ump_nl_pull(double ke, double air_gap, double eps);

#endif
