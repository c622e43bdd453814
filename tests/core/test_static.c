/* tests/core/test_static.c — stationary point and its stability (core/static, MODEL §5).
 *
 * The reference is a 1-DOF-per-plane analog solved independently here: a rigid generator
 * rotor at z = aL on a massless Euler-Bernoulli shaft in bearings k1 (z = 0), k2 (z = L),
 * point pull at the hub (h = 0, l = 0) and stator eccentricity e0 along x. A point force at
 * the hub moves the hub by A f with MODEL §2's flexibility
 *   A = L^3 a^2 b^2 / (3 EI) + a^2 / k2 + b^2 / k1,
 * (cubic Hermite elements are exact for nodal point loads), so the stationary point solves
 *   x / A = ke dR eps / (1 - eps^2)^(3/2),  eps = (x + e0) / dR,
 * i.e. phi(eps) = eps - kappa eps (1 - eps^2)^(-3/2) = eps0 with kappa = ke A, eps0 = e0/dR.
 * phi has its maximum (the fold) where phi'(eps) = 1 - kappa (1 + 2 eps^2)(1 - eps^2)^(-5/2)
 * vanishes; beyond it the rotor is pulled onto the stator. Roots by bisection below. */
#include <lapacke.h>
#include <math.h>
#include <string.h>

#include "core/mem.h"
#include "core/static.h"
#include "core/ump_nl.h"
#include "tests/t.h"

enum { AN_ELEMS = 3 };

typedef struct analog {
    core_section sec;
    core_rigid_body body;
    core_bearing brg[2];
    core_unit unit;
    double A; /* hub flexibility, m/N */
} analog;

static const double AN_L = 5.137, AN_ALPHA = 0.4137, AN_OD = 0.4813, AN_E = 2.06e11;
static const double AN_K1 = 7.31e8, AN_K2 = 5.17e8, AN_DR = 0.0123;

static void analog_init(analog *a, double ke, double e0, core_ump_model model)
{
    memset(a, 0, sizeof *a);
    a->sec.length = AN_L;
    a->sec.outer_diameter = AN_OD;
    a->sec.E = AN_E;
    a->sec.G = AN_E / 2.6;
    a->sec.rho = 0.0; /* massless shaft */
    a->sec.elements = AN_ELEMS;
    a->body.z = AN_ALPHA * AN_L;
    a->body.mass = 8.131e4;
    a->body.jp = 3.117e5;
    a->body.jt = 1.713e5;
    a->brg[0].z = 0.0;
    a->brg[0].coef.k[0][0] = a->brg[0].coef.k[1][1] = AN_K1;
    a->brg[1].z = AN_L;
    a->brg[1].coef.k[0][0] = a->brg[1].coef.k[1][1] = AN_K2;
    a->unit.theory = CORE_THEORY_EULER_BERNOULLI;
    a->unit.n_sections = 1;
    a->unit.sections = &a->sec;
    a->unit.n_bodies = 1;
    a->unit.bodies = &a->body;
    a->unit.n_bearings = 2;
    a->unit.bearings = a->brg;
    a->unit.has_generator = 1;
    a->unit.generator.hub_z = AN_ALPHA * AN_L;
    a->unit.generator.air_gap = AN_DR;
    a->unit.generator.model = model;
    a->unit.generator.law = CORE_UMP_RADIAL;
    a->unit.generator.k_radial = ke;
    a->unit.generator.stator_ecc_x = e0;
    a->unit.damping_stiffness = 0.003; /* C = gamma K, D: gamma = 0.003 */
    double Ia = 3.14159265358979323846 * pow(AN_OD, 4) / 64.0, al = AN_ALPHA, be = 1.0 - AN_ALPHA;
    a->A = pow(AN_L, 3) * al * al * be * be / (3.0 * AN_E * Ia) + al * al / AN_K2 + be * be / AN_K1;
}

static double phi(double kappa, double eps)
{
    return eps - kappa * eps * pow(1.0 - eps * eps, -1.5);
}

static double dphi(double kappa, double eps)
{
    return 1.0 - kappa * (1.0 + 2.0 * eps * eps) * pow(1.0 - eps * eps, -2.5);
}

/* eps where phi' = 0 (phi' decreases from 1 - kappa > 0 to -inf on (0, 1)). */
static double fold_eps(double kappa)
{
    double lo = 0.0, hi = 1.0 - 1e-15;
    for (int i = 0; i < 200; i++) {
        double m = 0.5 * (lo + hi);
        if (dphi(kappa, m) > 0)
            lo = m;
        else
            hi = m;
    }
    return 0.5 * (lo + hi);
}

/* root of phi(eps) = eps0 in (lo, hi) where phi - eps0 changes sign */
static double root(double kappa, double eps0, double lo, double hi)
{
    double flo = phi(kappa, lo) - eps0;
    for (int i = 0; i < 200; i++) {
        double m = 0.5 * (lo + hi), fm = phi(kappa, m) - eps0;
        if ((fm > 0) == (flo > 0)) {
            lo = m;
            flo = fm;
        } else {
            hi = m;
        }
    }
    return 0.5 * (lo + hi);
}

/* kappa at which the fold height phi_max equals eps0 (phi_max decreases with kappa). */
static double kappa_crit(double eps0)
{
    double lo = 0.0, hi = 1.0;
    for (int i = 0; i < 200; i++) {
        double m = 0.5 * (lo + hi);
        if (phi(m, fold_eps(m)) > eps0)
            lo = m;
        else
            hi = m;
    }
    return 0.5 * (lo + hi);
}

typedef struct solved {
    core_model *model;
    core_static_ws *ws;
    core_static_result *res;
    core_code rc;
} solved;

static void solve_unit(solved *s,
                       const core_unit *u,
                       double omega,
                       const double *f_static,
                       const core_static_params *par)
{
    core_err e;
    core_err_clear(&e);
    s->ws = NULL;
    s->res = NULL;
    s->rc = core_model_create(u, &s->model, &e);
    T_CHECK_EQ(s->rc, CORE_OK);
    if (s->rc)
        return;
    s->ws = core_static_ws_create(s->model, &e);
    s->res = core_static_result_create(s->model, 8, &e);
    T_CHECK(s->ws != NULL && s->res != NULL);
    s->rc = core_static_solve(s->model, omega, f_static, par, s->ws, NULL, NULL, s->res, &e);
}

static void solved_free(solved *s)
{
    core_static_result_destroy(s->res);
    core_static_ws_destroy(s->ws);
    core_model_destroy(s->model);
}

static const double EPS0 = 0.0537;

T_TEST(static_point_matches_scalar_analog)
{
    analog a;
    analog_init(&a, 1.0, EPS0 * AN_DR, CORE_UMP_NONLINEAR);
    double kappa = 0.6173 * kappa_crit(EPS0), ke = kappa / a.A;
    a.unit.generator.k_radial = ke;
    double es = fold_eps(kappa), eps = root(kappa, EPS0, 0.0, es);
    double x = AN_DR * eps - EPS0 * AN_DR, fx = ke * AN_DR * eps * pow(1 - eps * eps, -1.5);
    const double speeds[2] = {0.0, 31.42};
    for (int s = 0; s < 2; s++) {
        solved S;
        solve_unit(&S, &a.unit, speeds[s], NULL, NULL);
        T_CHECK_EQ(S.rc, CORE_OK);
        if (S.rc == CORE_OK) {
            core_static_result *r = S.res;
            size_t h = core_dof(core_model_generator_node(S.model), CORE_DOF_X);
            T_CHECK_EQ(r->found, 1);
            T_CHECK_REL(r->load_factor, 1.0, 0);
            T_CHECK_REL(r->q[h], x, 1e-9);
            T_CHECK_ABS(r->q[h + 1], 0.0, 1e-15 * AN_DR);
            T_CHECK_REL(r->ecc_hub, eps, 1e-9);
            T_CHECK_REL(r->ecc_rim_top, eps, 1e-9); /* h = 0: the rim is the hub slice */
            T_CHECK_REL(r->disp_hub, x / AN_DR, 1e-9);
            T_CHECK_REL(r->magnetic[0], fx, 1e-9);
            T_CHECK_REL(r->magnetic[0], x / a.A, 1e-9);
            /* the bearings carry the pull (static equilibrium) */
            T_CHECK_REL(r->bearing_load[0] + r->bearing_load[2], fx, 1e-9);
            /* lever rule: bearing 1 carries b/L of a hub force, bearing 2 a/L */
            T_CHECK_REL(r->bearing_load[0], (1.0 - AN_ALPHA) * fx, 1e-9);
            T_CHECK_EQ(r->stable, 1);
            T_CHECK(r->steps >= 1);
            T_CHECK_EQ(r->turbine_contact, 0);
        }
        solved_free(&S);
    }
}

T_TEST(static_laws_agree_along_one_axis)
{
    /* MODEL §5: eccentricity along x only (tilt in the x-z plane) -> both laws give the same
     * stationary point; rim height and offset included */
    analog a;
    analog_init(&a, 1.0, EPS0 * AN_DR, CORE_UMP_NONLINEAR);
    a.unit.generator.k_radial = 0.5 * kappa_crit(EPS0) / a.A;
    a.unit.generator.rim_height = 1.385;
    a.unit.generator.rim_offset = -0.2771;
    solved R, C;
    solve_unit(&R, &a.unit, 0.0, NULL, NULL);
    a.unit.generator.law = CORE_UMP_COMPONENTWISE;
    solve_unit(&C, &a.unit, 0.0, NULL, NULL);
    T_CHECK_EQ(R.rc, CORE_OK);
    T_CHECK_EQ(C.rc, CORE_OK);
    if (R.rc == CORE_OK && C.rc == CORE_OK) {
        size_t n = core_model_n_dof(R.model);
        double m = 0;
        for (size_t i = 0; i < n; i++)
            m = fmax(m, fabs(R.res->q[i]));
        for (size_t i = 0; i < n; i++)
            T_CHECK_ABS(C.res->q[i], R.res->q[i], 1e-9 * m);
        T_CHECK_EQ(R.res->found, 1);
        T_CHECK_REL(C.res->ecc_rim_bottom, R.res->ecc_rim_bottom, 1e-9);
        T_CHECK(R.res->ecc_rim_bottom != R.res->ecc_rim_top);
    }
    solved_free(&R);
    solved_free(&C);
}

T_TEST(static_linear_pull_closed_form)
{
    /* LINEAR: (K - K_M) q = K_M u_ie  =>  x = A kR e0 / (1 - A kR) (MODEL §5, D 10) */
    analog a;
    analog_init(&a, 1.0, EPS0 * AN_DR, CORE_UMP_LINEAR);
    double kr = 0.5311 / a.A;
    a.unit.generator.k_radial = kr;
    solved S;
    solve_unit(&S, &a.unit, 0.0, NULL, NULL);
    T_CHECK_EQ(S.rc, CORE_OK);
    if (S.rc == CORE_OK) {
        size_t h = core_dof(core_model_generator_node(S.model), CORE_DOF_X);
        double e0 = EPS0 * AN_DR, x = a.A * kr * e0 / (1.0 - a.A * kr);
        T_CHECK_EQ(S.res->found, 1);
        T_CHECK_EQ(S.res->steps, 1);
        T_CHECK_REL(S.res->q[h], x, 1e-9);
        T_CHECK_REL(S.res->magnetic[0], kr * (x + e0), 1e-9);
        T_CHECK_REL(S.res->ecc_hub, (x + e0) / AN_DR, 1e-9);
        T_CHECK_EQ(S.res->stable, 1);
    }
    solved_free(&S);
    /* nonlinear agrees with linear for small eccentricity: relative gap ~ 1.5 eps^2 ... */
    double e_small = 1.13e-4 * AN_DR;
    a.unit.generator.stator_ecc_x = e_small;
    solved L, N;
    solve_unit(&L, &a.unit, 0.0, NULL, NULL);
    a.unit.generator.model = CORE_UMP_NONLINEAR;
    solve_unit(&N, &a.unit, 0.0, NULL, NULL);
    if (L.rc == CORE_OK && N.rc == CORE_OK) {
        size_t h = core_dof(core_model_generator_node(L.model), CORE_DOF_X);
        T_CHECK_REL(N.res->q[h], L.res->q[h], 1e-6);
    }
    solved_free(&L);
    solved_free(&N);
}

T_TEST(static_fold_matches_scalar_fold)
{
    analog a;
    analog_init(&a, 1.0, EPS0 * AN_DR, CORE_UMP_NONLINEAR);
    double kc = kappa_crit(EPS0);
    core_static_params p;
    core_static_params_default(&p);
    p.step_min = 1e-9;
    /* beyond the fold: the continuation stops at lambda = phi_max / eps0 */
    double kappa = 1.0371 * kc;
    a.unit.generator.k_radial = kappa / a.A;
    solved S;
    solve_unit(&S, &a.unit, 0.0, NULL, &p);
    T_CHECK_EQ(S.rc, CORE_OK);
    if (S.rc == CORE_OK) {
        double es = fold_eps(kappa), lam = phi(kappa, es) / EPS0;
        T_CHECK(lam < 1.0);
        T_CHECK_EQ(S.res->found, 0);
        T_CHECK_REL(S.res->load_factor, lam, 1e-7);
        /* Newton accepts a residual of tol (1e-10) relative: the fold may be overshot by that */
        T_CHECK(S.res->load_factor <= lam * (1 + 1e-8));
        /* the state there is near the fold's eccentricity (sqrt-like approach) */
        T_CHECK_REL(S.res->ecc_hub, es, 1e-4);
        T_CHECK(S.res->ecc_hub < es);
        T_CHECK(S.res->rejected > 0);
    }
    solved_free(&S);
    /* onset: just below kappa_crit a point exists, just above none (default parameters) */
    const double f[2] = {0.995, 1.005};
    for (int i = 0; i < 2; i++) {
        a.unit.generator.k_radial = f[i] * kc / a.A;
        solve_unit(&S, &a.unit, 0.0, NULL, NULL);
        T_CHECK_EQ(S.rc, CORE_OK);
        if (S.rc == CORE_OK)
            T_CHECK_EQ(S.res->found, i == 0);
        solved_free(&S);
    }
}

/* Cholesky succeeds iff the symmetric matrix is positive definite. */
static int pos_def(const double *k, size_t n)
{
    double *c = core_malloc(n * n * sizeof(double));
    memcpy(c, k, n * n * sizeof(double));
    lapack_int info = LAPACKE_dpotrf(LAPACK_COL_MAJOR, 'L', (lapack_int)n, c, (lapack_int)n);
    core_free(c);
    return info == 0;
}

T_TEST(static_stability_both_sides_of_fold)
{
    /* MODEL §5: symmetric d f_e/d q and positive damping (C = gamma K) => stable iff
     * K - d f_e/d q positive definite, at any speed. Stable branch (smaller root) and unstable
     * branch (larger root, beyond the fold eccentricity) of the same unit. */
    analog a;
    analog_init(&a, 1.0, EPS0 * AN_DR, CORE_UMP_NONLINEAR);
    double kappa = 0.6173 * kappa_crit(EPS0), ke = kappa / a.A;
    a.unit.generator.k_radial = ke;
    double es = fold_eps(kappa), eps2 = root(kappa, EPS0, es, 1.0 - 1e-12);
    double x2 = AN_DR * eps2 - EPS0 * AN_DR;
    solved S;
    solve_unit(&S, &a.unit, 0.0, NULL, NULL);
    T_CHECK_EQ(S.rc, CORE_OK);
    if (S.rc != CORE_OK) {
        solved_free(&S);
        return;
    }
    size_t n = core_model_n_dof(S.model), h = core_dof(core_model_generator_node(S.model), 0);
    double *K = core_malloc(n * n * sizeof(double)), *q = core_calloc(n, sizeof(double));
    double *kt = core_malloc(n * n * sizeof(double));
    lapack_int *piv = core_malloc(n * sizeof *piv);
    core_err e;
    core_err_clear(&e);
    /* the unstable stationary point: q = K^-1 (fx at the hub), fx from the scalar root */
    T_CHECK_EQ(core_model_assemble(S.model, 0.0, NULL, NULL, NULL, K, &e), CORE_OK);
    q[h] = ke * AN_DR * eps2 * pow(1 - eps2 * eps2, -1.5);
    T_CHECK_EQ(
        LAPACKE_dgesv(LAPACK_COL_MAJOR, (lapack_int)n, 1, K, (lapack_int)n, piv, q, (lapack_int)n),
        0);
    T_CHECK_REL(q[h], x2, 1e-9);
    T_CHECK(pos_def(S.res->k_tangent, n));
    core_modes *m = core_modes_create(n, core_model_n_nodes(S.model), 8, &e);
    const double speeds[2] = {0.0, 47.31};
    for (int s = 0; s < 2; s++) {
        /* stable side: the solver's point */
        T_CHECK_EQ(core_static_linearize(S.model, speeds[s], S.res->q, 1.0, S.ws, kt, m, &e),
                   CORE_OK);
        T_CHECK_EQ(m->stable, 1);
        T_CHECK(m->max_real < 0);
        /* unstable side */
        T_CHECK_EQ(core_static_linearize(S.model, speeds[s], q, 1.0, S.ws, kt, m, &e), CORE_OK);
        T_CHECK_EQ(pos_def(kt, n), 0);
        T_CHECK_EQ(m->stable, 0);
        T_CHECK(m->max_real > 0);
    }
    /* the hub block of K_t is K - J with J symmetric (kT = 0) */
    for (size_t i = 0; i < n; i++)
        for (size_t j = 0; j < i; j++)
            T_CHECK_ABS(kt[i + j * n], kt[j + i * n], 1e-12 * fabs(kt[h + h * n]));
    core_modes_destroy(m);
    core_free(piv);
    core_free(kt);
    core_free(q);
    core_free(K);
    solved_free(&S);
}

/* A massive Timoshenko unit with turbine force, tilt-producing rim offset, tangential pull and
 * an extra static force: the solution must satisfy K q = F + E^T f_e (checked with core's
 * assembly and the pull evaluated here) and the bearings must carry all lateral loads. */
T_TEST(static_equilibrium_general_unit)
{
    core_section sec[2] = {{2.113, 0.62, 0.0, 2.06e11, 7.92e10, 7850.0, 4},
                           {3.417, 0.51, 0.11, 2.06e11, 7.92e10, 7850.0, 5}};
    core_rigid_body body = {"rotor", 1.913, 6.21e4, 2.71e5, 1.45e5, 0.0, 0.0};
    core_bearing brg[3];
    memset(brg, 0, sizeof brg);
    const double bz[3] = {0.0, 2.9, 5.53};
    const double bk[3] = {6.1e8, 4.3e8, 9.7e8};
    for (int i = 0; i < 3; i++) {
        brg[i].z = bz[i];
        brg[i].coef.k[0][0] = bk[i];
        brg[i].coef.k[1][1] = 1.13 * bk[i];
        brg[i].coef.k[0][1] = 0.07 * bk[i];
        brg[i].coef.k[1][0] = -0.05 * bk[i];
    }
    core_unit u;
    memset(&u, 0, sizeof u);
    u.theory = CORE_THEORY_TIMOSHENKO;
    u.n_sections = 2;
    u.sections = sec;
    u.n_bodies = 1;
    u.bodies = &body;
    u.n_bearings = 3;
    u.bearings = brg;
    u.has_generator = 1;
    u.generator = (core_generator){.hub_z = 1.913,
                                   .rim_height = 1.385,
                                   .rim_offset = 0.3117,
                                   .air_gap = 0.0123,
                                   .model = CORE_UMP_NONLINEAR,
                                   .law = CORE_UMP_RADIAL,
                                   .k_radial = 1.47e8,
                                   .k_tangential = 0.21e8,
                                   .stator_ecc_x = 0.000613,
                                   .stator_ecc_y = -0.000271};
    u.has_turbine = 1;
    u.turbine = (core_turbine){
        .z = 5.53, .radius = 1.2, .clearance = 0.0021, .lateral_fx = 8.3e4, .lateral_fy = -2.7e4};
    u.damping_stiffness = 0.003;
    solved S;
    core_model *tmp = NULL;
    T_CHECK_EQ(core_model_create(&u, &tmp, NULL), CORE_OK);
    size_t n = core_model_n_dof(tmp);
    double *fs = core_calloc(n, sizeof(double));
    fs[core_dof(3, CORE_DOF_Y)] = 1.9e4; /* an extra static force on node 3 */
    core_model_destroy(tmp);
    solve_unit(&S, &u, 21.3, fs, NULL);
    T_CHECK_EQ(S.rc, CORE_OK);
    if (S.rc == CORE_OK) {
        core_static_result *r = S.res;
        T_CHECK_EQ(r->found, 1);
        double *K = core_malloc(n * n * sizeof(double));
        T_CHECK_EQ(core_model_assemble(S.model, 21.3, NULL, NULL, NULL, K, NULL), CORE_OK);
        size_t h = core_dof(core_model_generator_node(S.model), 0);
        size_t t = core_dof(core_model_turbine_node(S.model), 0);
        core_ump_nl nl;
        core_ump_nl_params pp;
        core_ump_nl_params_from_generator(&u.generator, &pp);
        T_CHECK_EQ(core_ump_nl_init(&nl, &pp, NULL), CORE_OK);
        double ua[4] = {r->q[h] + 0.000613, r->q[h + 1] - 0.000271, r->q[h + 2], r->q[h + 3]};
        double fe[4];
        T_CHECK_EQ(core_ump_nl_force(&nl, ua, fe, NULL, NULL, NULL), CORE_OK);
        double big = 0, worst = 0;
        for (size_t i = 0; i < n; i++) {
            double ri = -fs[i];
            for (size_t j = 0; j < n; j++)
                ri += K[i + j * n] * r->q[j];
            if (i >= h && i < h + 4)
                ri -= fe[i - h];
            if (i == t)
                ri -= 8.3e4;
            if (i == t + 1)
                ri -= -2.7e4;
            worst = fmax(worst, fabs(ri));
            big = fmax(big, fabs(fe[0]) + 8.3e4);
        }
        T_CHECK(worst <= 1e-8 * big);
        /* the reported tangent is d R / d q: central differences of the residual's hub rows
         * (R_hub = (K q)_hub - f_e(q_hub + u_ie), the loads being constant) */
        double kmax = 0;
        for (size_t i = 0; i < 4; i++)
            for (size_t j = 0; j < 4; j++)
                kmax = fmax(kmax, fabs(r->k_tangent[(h + i) + (h + j) * n]));
        for (size_t j = 0; j < 4; j++) {
            double del = (j < 2 ? 1e-5 : 1e-5 / 1.385) * 0.0123, fp[4], fm[4], up[4], um[4];
            memcpy(up, ua, sizeof up);
            memcpy(um, ua, sizeof um);
            up[j] += del;
            um[j] -= del;
            T_CHECK_EQ(core_ump_nl_force(&nl, up, fp, NULL, NULL, NULL), CORE_OK);
            T_CHECK_EQ(core_ump_nl_force(&nl, um, fm, NULL, NULL, NULL), CORE_OK);
            for (size_t i = 0; i < 4; i++) {
                double fd = K[(h + i) + (h + j) * n] - (fp[i] - fm[i]) / (2 * del);
                double sc = j < 2 ? 1.0 : 1.0 / 1.385;
                T_CHECK_ABS(r->k_tangent[(h + i) + (h + j) * n] * sc, fd * sc, 1e-7 * kmax);
            }
        }
        /* kT != 0: the tangent is not symmetric (circulatory pull) */
        T_CHECK(fabs(r->k_tangent[h + (h + 1) * n] - r->k_tangent[(h + 1) + h * n]) > 1e7);
        for (int i = 0; i < 4; i++)
            T_CHECK_REL(r->magnetic[i], fe[i], 1e-12);
        /* lateral force balance (no shaft-end supports besides the bearings) */
        double sx = 0, sy = 0;
        for (int b = 0; b < 3; b++) {
            sx += r->bearing_load[2 * b];
            sy += r->bearing_load[2 * b + 1];
        }
        T_CHECK_REL(sx, fe[0] + 8.3e4, 1e-8);
        T_CHECK_REL(sy, fe[1] - 2.7e4 + 1.9e4, 1e-8);
        /* reported eccentricities from the state */
        double xa = 0.3117 - 0.5 * 1.385, xb = 0.3117 + 0.5 * 1.385;
        T_CHECK_REL(r->ecc_rim_top, hypot(ua[0] + ua[3] * xa, ua[1] - ua[2] * xa) / 0.0123, 1e-12);
        T_CHECK_REL(r->ecc_rim_bottom, hypot(ua[0] + ua[3] * xb, ua[1] - ua[2] * xb) / 0.0123,
                    1e-12);
        T_CHECK_REL(r->disp_rim_bottom,
                    hypot(r->q[h] + r->q[h + 3] * xb, r->q[h + 1] - r->q[h + 2] * xb) / 0.0123,
                    1e-12);
        T_CHECK_REL(r->turbine_radius, hypot(r->q[t], r->q[t + 1]), 1e-14);
        T_CHECK_EQ(r->turbine_contact, r->turbine_radius >= 0.0021);
        core_free(K);
    }
    solved_free(&S);
    /* the same unit with a tiny turbine clearance: flagged, not an error */
    u.turbine.clearance = 1e-9;
    solve_unit(&S, &u, 21.3, fs, NULL);
    T_CHECK_EQ(S.rc, CORE_OK);
    if (S.rc == CORE_OK)
        T_CHECK_EQ(S.res->turbine_contact, 1);
    solved_free(&S);
    core_free(fs);
}

static int cancel_at_half(void *ctx, double fraction)
{
    int *calls = ctx;
    (*calls)++;
    return fraction >= 0.5;
}

T_TEST(static_errors)
{
    analog a;
    analog_init(&a, 1.0, EPS0 * AN_DR, CORE_UMP_NONLINEAR);
    a.unit.generator.k_radial = 0.6 * kappa_crit(EPS0) / a.A;
    core_model *m = NULL, *m2 = NULL;
    core_err e;
    T_CHECK_EQ(core_model_create(&a.unit, &m, NULL), CORE_OK);
    a.sec.elements = 5;
    T_CHECK_EQ(core_model_create(&a.unit, &m2, NULL), CORE_OK);
    core_static_ws *ws = core_static_ws_create(m, NULL);
    core_static_ws *ws2 = core_static_ws_create(m2, NULL);
    core_static_result *r = core_static_result_create(m, 4, NULL);
    T_CHECK(ws && ws2 && r);
    /* another model's workspace */
    core_err_clear(&e);
    T_CHECK_EQ(core_static_solve(m, 0.0, NULL, NULL, ws2, NULL, NULL, r, &e), CORE_E_DIM);
    /* bad parameters */
    core_static_params p;
    core_static_params_default(&p);
    p.step_min = 0.0;
    core_err_clear(&e);
    T_CHECK_EQ(core_static_solve(m, 0.0, NULL, &p, ws, NULL, NULL, r, &e), CORE_E_INVALID);
    T_CHECK_STR(e.where, "core_static_params");
    /* step budget exhausted */
    core_static_params_default(&p);
    p.max_steps = 2;
    core_err_clear(&e);
    T_CHECK_EQ(core_static_solve(m, 0.0, NULL, &p, ws, NULL, NULL, r, &e), CORE_E_NOCONV);
    /* cancellation from the progress callback */
    int calls = 0;
    core_err_clear(&e);
    T_CHECK_EQ(core_static_solve(m, 0.0, NULL, NULL, ws, cancel_at_half, &calls, r, &e),
               CORE_E_CANCELLED);
    T_CHECK(calls >= 1);
    /* non-finite static force, speed, state */
    size_t n = core_model_n_dof(m);
    double *fs = core_calloc(n, sizeof(double));
    fs[1] = NAN;
    core_err_clear(&e);
    T_CHECK_EQ(core_static_solve(m, 0.0, fs, NULL, ws, NULL, NULL, r, &e), CORE_E_NONFINITE);
    T_CHECK_STR(e.where, "f_static");
    T_CHECK_EQ(core_static_solve(m, NAN, NULL, NULL, ws, NULL, NULL, r, NULL), CORE_E_NONFINITE);
    double *kt = core_malloc(n * n * sizeof(double));
    T_CHECK_EQ(core_static_linearize(m, 0.0, fs, 1.0, ws, kt, NULL, NULL), CORE_E_NONFINITE);
    /* a state on the stator: contact */
    fs[1] = 0.0;
    fs[core_dof(core_model_generator_node(m), CORE_DOF_X)] = 1.01 * AN_DR;
    core_err_clear(&e);
    T_CHECK_EQ(core_static_linearize(m, 0.0, fs, 0.0, ws, kt, NULL, &e), CORE_E_INVALID);
    T_CHECK_STR(e.where, "contact");
    T_CHECK_EQ(core_static_linearize(m, 0.0, fs, 0.0, ws2, kt, NULL, NULL), CORE_E_DIM);
    /* no room for modes */
    core_err_clear(&e);
    T_CHECK(core_static_result_create(m, 0, &e) == NULL);
    T_CHECK_EQ(e.code, CORE_E_DIM);
    core_free(kt);
    core_free(fs);
    core_static_result_destroy(r);
    core_static_ws_destroy(ws2);
    core_static_ws_destroy(ws);
    core_model_destroy(m2);
    core_model_destroy(m);
    /* a generator whose air gap the nonlinear pull cannot use is refused by core_model_create
     * (fe.c) before it reaches the solver; invalid rim data inside the solver: */
    a.sec.elements = AN_ELEMS;
    a.unit.generator.law = (core_ump_law)9;
    m = NULL;
    if (core_model_create(&a.unit, &m, NULL) == CORE_OK) {
        ws = core_static_ws_create(m, NULL);
        r = core_static_result_create(m, 4, NULL);
        core_err_clear(&e);
        T_CHECK_EQ(core_static_solve(m, 0.0, NULL, NULL, ws, NULL, NULL, r, &e), CORE_E_INVALID);
        T_CHECK_STR(e.where, "core_ump_nl_init");
        core_static_result_destroy(r);
        core_static_ws_destroy(ws);
    }
    core_model_destroy(m);
}

T_TEST(static_out_of_memory)
{
    /* every allocation of the workspace and the result fails in turn (STYLE X4) */
    analog a;
    analog_init(&a, 1.0, EPS0 * AN_DR, CORE_UMP_NONLINEAR);
    core_model *m = NULL;
    T_CHECK_EQ(core_model_create(&a.unit, &m, NULL), CORE_OK);
    for (int kind = 0; kind < 2; kind++) {
        int failed_once = 0;
        for (long k = 1; k < 200; k++) {
            core_err e;
            core_err_clear(&e);
            core_fault_arm(k);
            void *obj = kind == 0 ? (void *)core_static_ws_create(m, &e)
                                  : (void *)core_static_result_create(m, 4, &e);
            int hit = core_fault_hit();
            core_fault_arm(0);
            if (kind == 0)
                core_static_ws_destroy(obj);
            else
                core_static_result_destroy(obj);
            if (!hit) {
                T_CHECK(obj != NULL);
                break;
            }
            failed_once = 1;
            T_CHECK(obj == NULL);
            T_CHECK_EQ(e.code, CORE_E_NOMEM);
        }
        T_CHECK(failed_once);
    }
    /* STYLE O4: the solve itself allocates nothing (all scratch lives in the workspace) */
    core_static_ws *ws = core_static_ws_create(m, NULL);
    core_static_result *r = core_static_result_create(m, 4, NULL);
    core_fault_arm(1);
    T_CHECK_EQ(core_static_solve(m, 12.7, NULL, NULL, ws, NULL, NULL, r, NULL), CORE_OK);
    T_CHECK_EQ(core_fault_hit(), 0);
    core_fault_arm(0);
    core_static_result_destroy(r);
    core_static_ws_destroy(ws);
    core_model_destroy(m);
}

/* The pull quadrature the static solver uses (core/ump_nl.c: 4 or 8 Gauss points on panels
 * far from the stator, the 16-point rule elsewhere) against an independent fine rule (64
 * points per panel, panels refined to rho >= 6, no reduction since n_gauss != 16), over rim
 * states from 1 % to 95 % of the air gap, tilted and not, both laws: force and Jacobian agree
 * to 1e-13 relative to their largest entry (the accuracy target of core/ump_nl.h is 1e-12). */
T_TEST(static_pull_reduced_rule_matches_fine_rule)
{
    const double dr = 0.0217, h = 2.385, l = 0.417;
    const double ratios[6] = {0.0113, 0.137, 0.4171, 0.7329, 0.9013, 0.9487};
    const double tilts[4] = {0.0, 0.0371, 0.2113, 0.6187}; /* rim-end share of the ratio */
    for (int law = 0; law < 2; law++) {
        core_ump_nl_params p = {
            h, l, dr, 3.293e8, 1.137e7, law ? CORE_UMP_COMPONENTWISE : CORE_UMP_RADIAL, 0, 0.0, 0};
        core_ump_nl used, fine;
        T_CHECK_EQ(core_ump_nl_init(&used, &p, NULL), CORE_OK);
        p.n_gauss = 64;
        p.rho_min = 6.0;
        T_CHECK_EQ(core_ump_nl_init(&fine, &p, NULL), CORE_OK);
        for (int i = 0; i < 6; i++) {
            for (int t = 0; t < 4; t++) {
                /* hub offset and tilt chosen so that the lower rim end sits at ratios[i] dR */
                double r = ratios[i] * dr, xb = l + 0.5 * h, tilt = tilts[t] * r / xb;
                double c = cos(0.7313), s = sin(0.7313);
                double u[4] = {(r - tilt * xb) * c, (r - tilt * xb) * s, -tilt * s, tilt * c};
                double fa[4], fb[4], ja[16], jb[16], nf = 0, nj = 0, df = 0, dj = 0;
                T_CHECK_EQ(core_ump_nl_force(&used, u, fa, ja, NULL, NULL), CORE_OK);
                T_CHECK_EQ(core_ump_nl_force(&fine, u, fb, jb, NULL, NULL), CORE_OK);
                for (int k = 0; k < 4; k++) {
                    nf = fmax(nf, fabs(fb[k]));
                    df = fmax(df, fabs(fa[k] - fb[k]));
                }
                for (int k = 0; k < 16; k++) {
                    nj = fmax(nj, fabs(jb[k]));
                    dj = fmax(dj, fabs(ja[k] - jb[k]));
                }
                T_CHECK(nf > 0.0 && nj > 0.0);
                T_CHECK_ABS(df / nf, 0.0, 1e-13);
                T_CHECK_ABS(dj / nj, 0.0, 1e-13);
            }
        }
    }
}
