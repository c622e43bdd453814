/* core/static.c — stationary point by Newton-Raphson with load continuation (MODEL §5, D §6). */
#include "core/static.h"

#include <float.h>
#include <lapacke.h>
#include <limits.h>
#include <math.h>
#include <string.h>

#include "core/mem.h"
#include "core/ump_nl.h"

struct core_static_ws {
    const core_model *model;
    size_t n;
    double *M, *C, *G, *K; /* assembled at the analysis speed */
    double *LU;            /* tangent, factorized in place by dgetrf */
    double *F;             /* constant load at lambda = 1 (turbine, f_static, K_M u_ie) */
    double *r;             /* residual / right-hand side */
    double *t;             /* dq/dlambda at the last accepted state (tangent predictor) */
    double *q_try;         /* Newton iterate */
    double *q_back;        /* backtracking trial */
    lapack_int *ipiv;
    core_eig_ws *eig;
    /* banded workspace (issue 12): K in LAPACK general band storage, band order, kl = ku = kd,
     * entry (i, j) at Kb[kd + i - j + j ld], ld = 2 kd + 1 (core/fe.h
     * core_model_assemble_band); the tangent's dgbtrf factors in LUb, ldlu = 3 kd + 1 (kd more
     * rows for the fill-in of row pivoting), entry (i, j) at LUb[2 kd + i - j + j ldlu]. The
     * pull's Jacobian acts on the hub node's four DOFs, consecutive in band order, so
     * K_t = K - E^T J E has the same band. No n x n matrix. */
    int banded;
    size_t kd, ld, ldlu;
    size_t *pos;      /* DOF -> band row (core_model_band_order) */
    double *Kb, *LUb; /* K (ld x n) and the tangent's dgbtrf factors (ldlu x n) */
    double *xb, *yb;  /* band-order scratch vectors (n) */
    /* per-solve setup */
    int nonlinear;       /* generator.model == NONLINEAR */
    int has_gen;         /* has a generator with dR > 0: eccentricities are reported */
    size_t hub;          /* first DOF of the hub node */
    double uie[4];       /* stator eccentricity on the hub DOFs at lambda = 1 */
    double km[16];       /* linear K_M (LINEAR units) */
    double fe[4];        /* pull at the last evaluation */
    double jac[16];      /* its Jacobian */
    double knorm, fnorm; /* ||K q||_inf, ||F||_inf of the last evaluation */
    double kabs;         /* || |K| |q| ||_inf of the last evaluation: bounds K q's rounding */
    double *ra;          /* |K| |q| (scratch, n; band order on the banded path) */
    core_ump_nl nl;
    /* Condensed Newton algebra (nonlinear pull only): the pull acts on the 4 hub DOFs, so
     * K_t = K - E^T J E is solved by Woodbury with K^-1 made once per solve, and
     * det K_t = det K det(I - J S), S = E K^-1 E^T: a 4 x 4 factorization per iteration
     * instead of an n x n dgetrf (K singular or not finite: the full path, condensed = 0). */
    int condensed; /* K^-1 is valid (K regular) */
    int sign_k;    /* sign of det K */
    double *Kinv;  /* K^-1, n x n column-major */
    double *y;     /* scratch vector (n) */
    double a4[16]; /* LU of I - J S (row-pivoted, in place) */
    int piv4[4];   /* its pivots (0-based, LAPACK order) */
};

/* Newton also stops at the rounding floor of its residual: R = K q - ... is computed with an
 * error up to about sqrt(m) eps || |K| |q| || (m entries a row), and a fine mesh's K q cancels
 * large terms (EI / l_e^3 grows with refinement), so tol ||K q|| can lie below what the
 * arithmetic resolves — a 160-element massless shaft under nonlinear pull stalled at a
 * residual of 0.5-0.6 eps || |K| |q| || against tol ||K q|| = 0.3 of that and failed every
 * continuation step. 16 ulps lies above that stall and far below a residual Newton is still
 * reducing (the step before the stall was at 155). Coarse meshes reach tol ||K q|| first, so
 * their iterates are unchanged. */
#define STATIC_FLOOR_ULPS 16.0

void core_static_params_default(core_static_params *p)
{
    p->tol = 1e-10;
    p->max_iter = 30;
    p->contraction = 1.0;
    p->max_backtrack = 12;
    p->fast_iter = 4;
    p->step_initial = 0.25;
    p->step_min = 1e-6;
    p->step_max = 1.0;
    p->max_steps = 5000;
    p->max_ratio_step = 0.05;
}

core_static_result *
core_static_result_create(const core_model *model, size_t max_modes, core_err *err)
{
    size_t n = core_model_n_dof(model), nb = core_model_unit(model)->n_bearings;
    if (max_modes == 0) {
        core_err_set(err, CORE_E_DIM, __func__, "The result needs room for at least 1 mode.");
        return NULL;
    }
    if (n <= CORE_STATIC_DENSE_MAX_DOF && n > SIZE_MAX / sizeof(double) / n) {
        core_err_set(err, CORE_E_LIMIT, __func__, "%zu DOFs are too many.", n);
        return NULL;
    }
    core_static_result *r = core_calloc(1, sizeof *r);
    if (!r)
        goto nomem;
    r->n_dof = n;
    r->n_bearings = nb;
    r->q = core_calloc(n, sizeof(double));
    /* beyond CORE_STATIC_DENSE_MAX_DOF an n x n tangent is not kept (570 MiB at 8448 DOFs) */
    if (n <= CORE_STATIC_DENSE_MAX_DOF) {
        r->k_tangent = core_calloc(n * n, sizeof(double));
        if (!r->k_tangent)
            goto nomem;
    }
    r->bearing_load = core_calloc(2 * nb, sizeof(double));
    r->support_q = core_calloc(2 * nb, sizeof(double));
    r->support_load = core_calloc(2 * nb, sizeof(double));
    if (!r->q || !r->bearing_load || !r->support_q || !r->support_load)
        goto nomem;
    r->modes = core_modes_create(n, core_model_n_nodes(model), max_modes, err);
    if (!r->modes)
        goto fail;
    return r;
nomem:
    core_err_set(err, CORE_E_NOMEM, __func__, "Out of memory for the static result.");
fail:
    core_static_result_destroy(r);
    return NULL;
}

void core_static_result_destroy(core_static_result *r)
{
    if (!r)
        return;
    core_modes_destroy(r->modes);
    core_free(r->support_load);
    core_free(r->support_q);
    core_free(r->bearing_load);
    core_free(r->k_tangent);
    core_free(r->q);
    core_free(r);
}

core_eig_solver core_static_solver_auto(const core_model *model, core_eig_solver requested)
{
    if (requested != CORE_EIG_AUTO)
        return requested;
    return core_model_n_dof(model) > CORE_STATIC_DENSE_MAX_DOF ? CORE_EIG_BANDED : CORE_EIG_DENSE;
}

core_static_ws *core_static_ws_create(const core_model *model, core_err *err)
{
    return core_static_ws_create_solver(model, CORE_EIG_AUTO, err);
}

core_static_ws *
core_static_ws_create_solver(const core_model *model, core_eig_solver solver, core_err *err)
{
    size_t n = core_model_n_dof(model);
    int banded = core_static_solver_auto(model, solver) == CORE_EIG_BANDED;
    size_t kd = core_model_band_kd(model);
    size_t cols = banded ? 3 * kd + 1 : n; /* doubles per column of the largest matrix */
    if (n > (size_t)INT_MAX / cols || n > SIZE_MAX / sizeof(double) / cols) {
        core_err_set(err, CORE_E_LIMIT, __func__, "%zu DOFs exceed the LAPACK index range.", n);
        return NULL;
    }
    core_static_ws *ws = core_calloc(1, sizeof *ws);
    if (!ws)
        goto nomem;
    ws->model = model;
    ws->n = n;
    ws->banded = banded;
    if (banded) {
        ws->kd = kd;
        ws->ld = 2 * kd + 1;
        ws->ldlu = 3 * kd + 1;
        ws->pos = core_malloc(n * sizeof *ws->pos);
        ws->Kb = core_malloc(ws->ld * n * sizeof(double));
        ws->LUb = core_malloc(ws->ldlu * n * sizeof(double));
        ws->xb = core_malloc(n * sizeof(double));
        ws->yb = core_malloc(n * sizeof(double));
        if (!ws->pos || !ws->Kb || !ws->LUb || !ws->xb || !ws->yb)
            goto nomem;
        core_model_band_order(model, ws->pos);
    } else {
        double **mats[6] = {&ws->M, &ws->C, &ws->G, &ws->K, &ws->LU, &ws->Kinv};
        for (int i = 0; i < 6; i++) {
            *mats[i] = core_malloc(n * n * sizeof(double));
            if (!*mats[i])
                goto nomem;
        }
    }
    double **vecs[7] = {&ws->F, &ws->r, &ws->t, &ws->q_try, &ws->q_back, &ws->y, &ws->ra};
    for (int i = 0; i < 7; i++) {
        *vecs[i] = core_calloc(n, sizeof(double));
        if (!*vecs[i])
            goto nomem;
    }
    ws->ipiv = core_calloc(n, sizeof *ws->ipiv);
    if (!ws->ipiv)
        goto nomem;
    /* the banded path makes its eigen workspace per report (the linearization's model is
     * made there, core_static_linearize) */
    if (!banded) {
        ws->eig = core_eig_ws_create_n(n, err);
        if (!ws->eig)
            goto fail;
    }
    return ws;
nomem:
    core_err_set(err, CORE_E_NOMEM, __func__, "Out of memory for the static workspace.");
fail:
    core_static_ws_destroy(ws);
    return NULL;
}

void core_static_ws_destroy(core_static_ws *ws)
{
    if (!ws)
        return;
    core_eig_ws_destroy(ws->eig);
    core_free(ws->yb);
    core_free(ws->xb);
    core_free(ws->LUb);
    core_free(ws->Kb);
    core_free(ws->pos);
    core_free(ws->ipiv);
    core_free(ws->ra);
    core_free(ws->y);
    core_free(ws->Kinv);
    core_free(ws->q_back);
    core_free(ws->q_try);
    core_free(ws->t);
    core_free(ws->r);
    core_free(ws->F);
    core_free(ws->LU);
    core_free(ws->K);
    core_free(ws->G);
    core_free(ws->C);
    core_free(ws->M);
    core_free(ws);
}

static double norm_inf(const double *v, size_t n)
{
    double m = 0.0;
    for (size_t i = 0; i < n; i++) {
        double a = fabs(v[i]);
        if (a > m) /* as fmax: a NaN entry is skipped */
            m = a;
    }
    return m;
}

static void condense(core_static_ws *ws);

/* Assemble at omega and set up loads and the pull model. */
static core_code setup(const core_model *model,
                       double omega,
                       const double *f_static,
                       core_static_ws *ws,
                       core_err *err)
{
    size_t n = ws->n;
    const core_unit *u = core_model_unit(model);
    core_code rc = ws->banded
                       ? core_model_assemble_band(model, omega, NULL, NULL, NULL, ws->Kb, err)
                       : core_model_assemble(model, omega, ws->M, ws->C, ws->G, ws->K, err);
    if (rc)
        return rc;
    memset(ws->F, 0, n * sizeof(double));
    if (f_static) {
        for (size_t i = 0; i < n; i++) {
            if (!isfinite(f_static[i]))
                return core_err_set(err, CORE_E_NONFINITE, "f_static",
                                    "Static force entry %zu is not finite.", i);
            ws->F[i] = f_static[i];
        }
    }
    if (u->has_turbine) {
        size_t tn = core_model_turbine_node(model);
        ws->F[core_dof(tn, CORE_DOF_X)] += u->turbine.lateral_fx;
        ws->F[core_dof(tn, CORE_DOF_Y)] += u->turbine.lateral_fy;
    }
    ws->nonlinear = 0;
    ws->has_gen = 0;
    memset(ws->uie, 0, sizeof ws->uie);
    memset(ws->km, 0, sizeof ws->km);
    memset(ws->fe, 0, sizeof ws->fe);
    memset(ws->jac, 0, sizeof ws->jac);
    if (u->has_generator) {
        const core_generator *g = &u->generator;
        ws->hub = core_dof(core_model_generator_node(model), CORE_DOF_X);
        ws->uie[0] = g->stator_ecc_x;
        ws->uie[1] = g->stator_ecc_y;
        ws->has_gen = g->air_gap > 0.0;
        if (g->model == CORE_UMP_NONLINEAR) {
            core_ump_nl_params p;
            core_ump_nl_params_from_generator(g, &p);
            rc = core_ump_nl_init(&ws->nl, &p, err);
            if (rc)
                return rc;
            ws->nonlinear = 1;
        } else if (g->model == CORE_UMP_LINEAR) {
            /* K already holds -K_M; the pull's constant part K_M u_ie is a load */
            core_model_ump_linear(model, ws->km);
            for (int i = 0; i < 4; i++)
                for (int j = 0; j < 4; j++)
                    ws->F[ws->hub + (size_t)i] += ws->km[i + 4 * j] * ws->uie[j];
        }
        if (ws->has_gen && !ws->nonlinear) {
            /* geometry for the eccentricity report even without nonlinear pull */
            core_ump_nl_params p;
            core_ump_nl_params_from_generator(g, &p);
            p.law = CORE_UMP_RADIAL;
            rc = core_ump_nl_init(&ws->nl, &p, err);
            if (rc)
                return rc;
        }
    }
    condense(ws);
    return CORE_OK;
}

static void hub_state(const core_static_ws *ws, const double *q, double lambda, double u[4])
{
    for (int i = 0; i < 4; i++)
        u[i] = q[ws->hub + (size_t)i] + lambda * ws->uie[i];
}

/* r = K q (original DOF order) from the band storage: O(n kd); ws->ra = |K| |q| in band
 * order. */
static void band_mult(core_static_ws *ws, const double *q, double *r)
{
    size_t n = ws->n, kd = ws->kd, ld = ws->ld;
    double *xb = ws->xb, *yb = ws->yb, *ra = ws->ra;
    for (size_t i = 0; i < n; i++) {
        xb[ws->pos[i]] = q[i];
        yb[i] = 0.0;
        ra[i] = 0.0;
    }
    for (size_t j = 0; j < n; j++) {
        double xj = xb[j];
        if (xj == 0.0)
            continue;
        size_t i0 = j > kd ? j - kd : 0, i1 = j + kd < n ? j + kd + 1 : n;
        const double *col = ws->Kb + kd - j + j * ld;
        double aj = fabs(xj);
        for (size_t i = i0; i < i1; i++) {
            yb[i] += col[i] * xj;
            ra[i] += fabs(col[i]) * aj;
        }
    }
    for (size_t i = 0; i < n; i++)
        r[i] = yb[ws->pos[i]];
}

/* The tangent K - E^T J E into LUb (dgbtrf layout, unfactorized). */
static void band_tangent(core_static_ws *ws)
{
    size_t n = ws->n, kd = ws->kd, ld = ws->ld, ldlu = ws->ldlu;
    for (size_t j = 0; j < n; j++) {
        double *dst = ws->LUb + j * ldlu;
        memset(dst, 0, kd * sizeof *dst);
        memcpy(dst + kd, ws->Kb + j * ld, ld * sizeof *dst);
    }
    if (ws->nonlinear)
        for (size_t j = 0; j < 4; j++)
            for (size_t i = 0; i < 4; i++) {
                size_t bi = ws->pos[ws->hub + i], bj = ws->pos[ws->hub + j];
                ws->LUb[2 * kd + bi - bj + bj * ldlu] -= ws->jac[i + 4 * j];
            }
}

/* R = K q - lambda F - E^T f_e; with tangent, ws->LU = K - E^T J E (unfactorized; LUb on the
 * banded path). CORE_E_INVALID: contact (err untouched; the caller decides). */
static core_code evaluate(core_static_ws *ws, const double *q, double lambda, int tangent)
{
    size_t n = ws->n;
    if (ws->banded) {
        band_mult(ws, q, ws->r);
    } else {
        for (size_t i = 0; i < n; i++)
            ws->r[i] = ws->ra[i] = 0.0;
        for (size_t j = 0; j < n; j++) {
            double qj = q[j];
            if (qj == 0.0)
                continue;
            const double *col = ws->K + j * n;
            double aj = fabs(qj);
            for (size_t i = 0; i < n; i++) {
                ws->r[i] += col[i] * qj;
                ws->ra[i] += fabs(col[i]) * aj;
            }
        }
    }
    ws->knorm = norm_inf(ws->r, n);
    ws->kabs = norm_inf(ws->ra, n);
    for (size_t i = 0; i < n; i++)
        ws->r[i] -= lambda * ws->F[i];
    ws->fnorm = 0.0;
    if (ws->nonlinear) {
        double u[4];
        hub_state(ws, q, lambda, u);
        core_code rc = core_ump_nl_force(&ws->nl, u, ws->fe, ws->jac, NULL, NULL);
        if (rc)
            return rc;
        for (int i = 0; i < 4; i++)
            ws->r[ws->hub + (size_t)i] -= ws->fe[i];
        ws->fnorm = norm_inf(ws->fe, 4);
    }
    if (tangent && ws->banded) {
        band_tangent(ws);
    } else if (tangent) {
        memcpy(ws->LU, ws->K, n * n * sizeof(double));
        if (ws->nonlinear)
            for (size_t j = 0; j < 4; j++)
                for (size_t i = 0; i < 4; i++)
                    ws->LU[(ws->hub + i) + (ws->hub + j) * n] -= ws->jac[i + 4 * j];
    }
    for (size_t i = 0; i < n; i++)
        if (!isfinite(ws->r[i]))
            return CORE_E_NONFINITE;
    return CORE_OK;
}

/* Factorize ws->LUb by dgbtrf (O(n kd^2)); returns 0 when singular or not finite, else the
 * sign of det (+1 / -1): the product of U's diagonal and the row swaps. */
static int factor_band(core_static_ws *ws)
{
    size_t n = ws->n, kd = ws->kd, ldlu = ws->ldlu;
    for (size_t i = 0; i < ldlu * n; i++)
        if (!isfinite(ws->LUb[i]))
            return 0;
    lapack_int info =
        LAPACKE_dgbtrf_work(LAPACK_COL_MAJOR, (lapack_int)n, (lapack_int)n, (lapack_int)kd,
                            (lapack_int)kd, ws->LUb, (lapack_int)ldlu, ws->ipiv);
    if (info != 0)
        return 0;
    int sign = 1;
    for (size_t i = 0; i < n; i++) {
        if (ws->LUb[2 * kd + i * ldlu] < 0.0)
            sign = -sign;
        if (ws->ipiv[i] != (lapack_int)i + 1)
            sign = -sign;
    }
    return sign;
}

/* Factorize ws->LU by dgetrf (ws->LUb by dgbtrf on the banded path); returns 0 when singular,
 * else the sign of det (+1 / -1). */
static int factor_full(core_static_ws *ws)
{
    if (ws->banded)
        return factor_band(ws);
    lapack_int n = (lapack_int)ws->n;
    lapack_int info = LAPACKE_dgetrf_work(LAPACK_COL_MAJOR, n, n, ws->LU, n, ws->ipiv);
    if (info != 0)
        return 0;
    int sign = 1;
    for (lapack_int i = 0; i < n; i++) {
        if (ws->LU[i + (size_t)i * ws->n] < 0.0)
            sign = -sign;
        if (ws->ipiv[i] != i + 1)
            sign = -sign;
    }
    return sign;
}

/* LU with partial pivoting of a 4 x 4 column-major a (in place, full-row swaps as dgetf2);
 * returns 0 when a pivot is zero (or NaN), else the sign of det a. */
static int lu4(double *a, int *piv)
{
    int sign = 1;
    for (int k = 0; k < 4; k++) {
        int p = k;
        double m = fabs(a[k + 4 * k]);
        for (int i = k + 1; i < 4; i++) {
            if (fabs(a[i + 4 * k]) > m) {
                m = fabs(a[i + 4 * k]);
                p = i;
            }
        }
        piv[k] = p;
        if (!(m > 0.0))
            return 0;
        if (p != k) {
            for (int j = 0; j < 4; j++) {
                double tmp = a[k + 4 * j];
                a[k + 4 * j] = a[p + 4 * j];
                a[p + 4 * j] = tmp;
            }
            sign = -sign;
        }
        if (a[k + 4 * k] < 0.0)
            sign = -sign;
        for (int i = k + 1; i < 4; i++) {
            double l = a[i + 4 * k] / a[k + 4 * k];
            a[i + 4 * k] = l;
            for (int j = k + 1; j < 4; j++)
                a[i + 4 * j] -= l * a[k + 4 * j];
        }
    }
    return sign;
}

/* Solve (LU from lu4) x = b in place. */
static void lu4_solve(const double *a, const int *piv, double *b)
{
    for (int k = 0; k < 4; k++) {
        double tmp = b[k];
        b[k] = b[piv[k]];
        b[piv[k]] = tmp;
    }
    for (int k = 0; k < 4; k++)
        for (int i = k + 1; i < 4; i++)
            b[i] -= a[i + 4 * k] * b[k];
    for (int k = 3; k >= 0; k--) {
        double v = b[k];
        for (int j = k + 1; j < 4; j++)
            v -= a[k + 4 * j] * b[j];
        b[k] = v / a[k + 4 * k];
    }
}

/* K^-1 and sign(det K) for the condensed algebra (nonlinear pull only). A singular or
 * non-finite K leaves condensed = 0: the full n x n factorization is used then. */
static void condense(core_static_ws *ws)
{
    size_t n = ws->n;
    lapack_int ln = (lapack_int)n;
    ws->condensed = 0;
    /* banded: a band LU per Newton iteration costs O(n kd^2), less than the condensed
     * algebra's dense K^-1 */
    if (!ws->nonlinear || ws->banded)
        return;
    memcpy(ws->LU, ws->K, n * n * sizeof(double));
    for (size_t i = 0; i < n * n; i++)
        if (!isfinite(ws->LU[i]))
            return;
    int sign = factor_full(ws);
    if (sign == 0)
        return;
    memset(ws->Kinv, 0, n * n * sizeof(double));
    for (size_t i = 0; i < n; i++)
        ws->Kinv[i + i * n] = 1.0;
    if (LAPACKE_dgetrs_work(LAPACK_COL_MAJOR, 'N', ln, ln, ws->LU, ln, ws->ipiv, ws->Kinv, ln) != 0)
        return;
    for (size_t i = 0; i < n * n; i++)
        if (!isfinite(ws->Kinv[i]))
            return;
    ws->sign_k = sign;
    ws->condensed = 1;
}

/* Factorize the tangent of the last evaluate(..., tangent = 1); returns 0 when singular, else
 * the sign of det K_t (+1 / -1). Condensed: det K_t = det K det(I - J S). */
static int factor(core_static_ws *ws)
{
    if (!ws->condensed)
        return factor_full(ws);
    size_t n = ws->n, h = ws->hub;
    for (int j = 0; j < 4; j++) {
        for (int i = 0; i < 4; i++) {
            double v = i == j ? 1.0 : 0.0;
            for (int k = 0; k < 4; k++)
                v -= ws->jac[i + 4 * k] * ws->Kinv[(h + (size_t)k) + (h + (size_t)j) * n];
            ws->a4[i + 4 * j] = v;
        }
    }
    int s4 = lu4(ws->a4, ws->piv4);
    return s4 == 0 ? 0 : s4 * ws->sign_k;
}

/* Solve K_t x = b in place (b, n entries) after factor. Condensed (Woodbury):
 * x = y + Z (I - J S)^-1 J E y with y = K^-1 b, Z = K^-1 E^T. */
static void solve(core_static_ws *ws, double *b)
{
    size_t n = ws->n, h = ws->hub;
    if (ws->banded) {
        for (size_t i = 0; i < n; i++)
            ws->xb[ws->pos[i]] = b[i];
        LAPACKE_dgbtrs_work(LAPACK_COL_MAJOR, 'N', (lapack_int)n, (lapack_int)ws->kd,
                            (lapack_int)ws->kd, 1, ws->LUb, (lapack_int)ws->ldlu, ws->ipiv, ws->xb,
                            (lapack_int)n);
        for (size_t i = 0; i < n; i++)
            b[i] = ws->xb[ws->pos[i]];
        return;
    }
    if (!ws->condensed) {
        lapack_int ln = (lapack_int)n;
        LAPACKE_dgetrs_work(LAPACK_COL_MAJOR, 'N', ln, 1, ws->LU, ln, ws->ipiv, b, ln);
        return;
    }
    double *y = ws->y;
    for (size_t i = 0; i < n; i++)
        y[i] = 0.0;
    for (size_t j = 0; j < n; j++) {
        double bj = b[j];
        if (bj == 0.0)
            continue;
        const double *col = ws->Kinv + j * n;
        for (size_t i = 0; i < n; i++)
            y[i] += col[i] * bj;
    }
    double z[4];
    for (int i = 0; i < 4; i++) {
        double v = 0.0;
        for (int k = 0; k < 4; k++)
            v += ws->jac[i + 4 * k] * y[h + (size_t)k];
        z[i] = v;
    }
    lu4_solve(ws->a4, ws->piv4, z);
    for (size_t i = 0; i < n; i++) {
        double v = y[i];
        for (size_t k = 0; k < 4; k++)
            v += ws->Kinv[i + (h + k) * n] * z[k];
        b[i] = v;
    }
}

/* 1 when the state keeps the rim clear of the stator. */
static int rim_clear(const core_static_ws *ws, const double *q, double lambda)
{
    if (!ws->nonlinear)
        return 1;
    const core_ump_nl_params *p = &ws->nl.p;
    double u[4];
    hub_state(ws, q, lambda, u);
    return core_ump_nl_ratio(&ws->nl, u, p->offset - 0.5 * p->height) < 1.0 &&
           core_ump_nl_ratio(&ws->nl, u, p->offset + 0.5 * p->height) < 1.0;
}

/* Newton at fixed lambda from q (in/out). Returns 1 on convergence. */
static int
newton(core_static_ws *ws, double *q, double lambda, const core_static_params *par, size_t *iters)
{
    size_t n = ws->n;
    double dn_prev = INFINITY;
    for (int it = 0; it < par->max_iter; it++) {
        if (evaluate(ws, q, lambda, 1) != CORE_OK)
            return 0;
        double rn = norm_inf(ws->r, n);
        double fn = lambda * norm_inf(ws->F, n) + ws->fnorm;
        if (rn <= par->tol * (ws->knorm + fn) ||
            rn <= STATIC_FLOOR_ULPS * DBL_EPSILON * (ws->kabs + fn))
            return 1;
        if (factor(ws) == 0)
            return 0;
        for (size_t i = 0; i < n; i++)
            ws->r[i] = -ws->r[i];
        solve(ws, ws->r);
        (*iters)++;
        double s = 1.0;
        int ok = 0;
        for (int b = 0; b <= par->max_backtrack; b++, s *= 0.5) {
            for (size_t i = 0; i < n; i++)
                ws->q_back[i] = q[i] + s * ws->r[i];
            if (rim_clear(ws, ws->q_back, lambda)) {
                ok = 1;
                break;
            }
        }
        if (!ok)
            return 0;
        memcpy(q, ws->q_back, n * sizeof(double));
        double dn = s * norm_inf(ws->r, n);
        if (!isfinite(dn))
            return 0;
        if (s == 1.0 && dn <= par->tol * norm_inf(q, n))
            return 1;
        /* updates that stop shrinking mean no solution near q (beyond a fold): give up early
         * instead of spending max_iter iterations per rejected step */
        if (it >= 2 && dn > par->contraction * dn_prev)
            return 0;
        dn_prev = dn;
    }
    return 0;
}

/* Tangent at q (after a successful Newton), factorized; returns the det sign (0 singular)
 * and the predictor dq/dlambda in ws->t. */
static int tangent_and_predictor(core_static_ws *ws, const double *q, double lambda)
{
    if (evaluate(ws, q, lambda, 1) != CORE_OK)
        return 0;
    int sign = factor(ws);
    if (sign == 0)
        return 0;
    size_t n = ws->n;
    for (size_t i = 0; i < n; i++)
        ws->t[i] = ws->F[i];
    if (ws->nonlinear)
        for (size_t i = 0; i < 4; i++)
            for (size_t j = 0; j < 4; j++)
                ws->t[ws->hub + i] += ws->jac[i + 4 * j] * ws->uie[j];
    solve(ws, ws->t);
    return sign;
}

/* Largest |delta ur| / dR at the rim ends between states (a, la) and (b, lb). */
static double
rim_step(const core_static_ws *ws, const double *a, double la, const double *b, double lb)
{
    if (!ws->nonlinear)
        return 0.0;
    const core_ump_nl_params *p = &ws->nl.p;
    double ua[4], ub[4], d[4];
    hub_state(ws, a, la, ua);
    hub_state(ws, b, lb, ub);
    for (int i = 0; i < 4; i++)
        d[i] = ub[i] - ua[i];
    return fmax(core_ump_nl_ratio(&ws->nl, d, p->offset - 0.5 * p->height),
                core_ump_nl_ratio(&ws->nl, d, p->offset + 0.5 * p->height));
}

static double rim_ratio(const core_static_ws *ws, const double u[4], double xi)
{
    return core_ump_nl_ratio(&ws->nl, u, xi);
}

/* core_model_km_fn of the linearization's model: the pull's Jacobian at the state (constant). */
static core_code jac_km(void *ctx, double omega, double km[16], core_err *err)
{
    (void)omega;
    (void)err;
    memcpy(km, ctx, 16 * sizeof *km);
    return CORE_OK;
}

/* The banded path's linearization after evaluate(..., tangent = 1): k_tangent (if not NULL)
 * expanded from the band, the modes by the eigen-solver AUTO picks (core/eig.h: banded from
 * CORE_EIG_AUTO_MIN_DOF DOFs on, with its dense fallback up to CORE_EIG_FALLBACK_MAX_DOF, so
 * no n x n matrix beyond the dense sizes) on the model
 * itself (K_t = K without a nonlinear pull) or on a model whose hub block is K - J
 * (core_model_create_km with the Jacobian at the state: the same M, C, G, K_t). */
static core_code linearize_banded(
    double omega, core_static_ws *ws, double *k_tangent, core_modes *modes, core_err *err)
{
    size_t n = ws->n, kd = ws->kd;
    if (k_tangent) {
        for (size_t j = 0; j < n; j++)
            for (size_t i = 0; i < n; i++) {
                size_t bi = ws->pos[i], bj = ws->pos[j];
                int in = bi + kd >= bj && bj + kd >= bi;
                k_tangent[i + j * n] = in ? ws->LUb[2 * kd + bi - bj + bj * ws->ldlu] : 0.0;
            }
    }
    if (!modes)
        return CORE_OK;
    double jac[16];
    memcpy(jac, ws->jac, sizeof jac);
    core_model *lin = NULL;
    const core_model *m = ws->model;
    core_code rc = CORE_OK;
    if (ws->nonlinear) {
        rc = core_model_create_km(core_model_unit(ws->model), jac_km, jac, &lin, err);
        if (rc)
            return rc;
        m = lin;
    }
    core_eig_ws *eig = core_eig_ws_create_solver(m, CORE_EIG_AUTO, err);
    if (!eig)
        rc = err && err->code ? err->code : CORE_E_NOMEM;
    else
        rc = core_eig_modes(m, omega, eig, modes, err);
    core_eig_ws_destroy(eig);
    core_model_destroy(lin);
    return rc;
}

/* The linearization at (q, lambda) on a workspace already set up for this model and omega
 * (the solve's own setup: matrices and pull model; f_static does not enter K_t), so the
 * report neither re-assembles nor re-initializes the quadrature. */
static core_code linearize_set_up(double omega,
                                  const double *q,
                                  double lambda,
                                  core_static_ws *ws,
                                  double *k_tangent,
                                  core_modes *modes,
                                  core_err *err)
{
    size_t n = ws->n;
    core_code rc = evaluate(ws, q, lambda, 1);
    if (rc == CORE_E_INVALID)
        return core_err_set(err, CORE_E_INVALID, "contact",
                            "The generator rim touches the stator in this state.");
    if (rc)
        return core_err_set(err, rc, "core_static_linearize", "The residual is not finite.");
    if (ws->banded)
        return linearize_banded(omega, ws, k_tangent, modes, err);
    if (k_tangent)
        memcpy(k_tangent, ws->LU, n * n * sizeof(double));
    if (!modes)
        return CORE_OK;
    return core_eig_modes_matrices(n, ws->M, ws->C, ws->G, ws->LU, omega, ws->eig, modes, err);
}

/* Fill the reported quantities and the linearization at (q, lambda) = out->q, load_factor;
 * the modes only with_modes (else out->stable = 0). */
static core_code report(const core_model *model,
                        double omega,
                        core_static_ws *ws,
                        int with_modes,
                        core_static_result *out,
                        core_err *err)
{
    const core_unit *u = core_model_unit(model);
    core_code rc = linearize_set_up(omega, out->q, out->load_factor, ws, out->k_tangent,
                                    with_modes ? out->modes : NULL, err);
    if (rc)
        return rc;
    out->stable = with_modes ? out->modes->stable : 0;
    memset(out->magnetic, 0, sizeof out->magnetic);
    out->ecc_hub = out->ecc_rim_top = out->ecc_rim_bottom = 0.0;
    out->disp_hub = out->disp_rim_top = out->disp_rim_bottom = 0.0;
    if (u->has_generator) {
        double ua[4], ur[4];
        hub_state(ws, out->q, out->load_factor, ua);
        hub_state(ws, out->q, 0.0, ur);
        if (ws->nonlinear) {
            memcpy(out->magnetic, ws->fe, sizeof out->magnetic);
        } else {
            for (int i = 0; i < 4; i++)
                for (int j = 0; j < 4; j++)
                    out->magnetic[i] += ws->km[i + 4 * j] * ua[j];
        }
        if (ws->has_gen) {
            const core_generator *g = &u->generator;
            double xa = g->rim_offset - 0.5 * g->rim_height;
            double xb = g->rim_offset + 0.5 * g->rim_height;
            out->ecc_hub = rim_ratio(ws, ua, 0.0);
            out->ecc_rim_top = rim_ratio(ws, ua, xa);
            out->ecc_rim_bottom = rim_ratio(ws, ua, xb);
            out->disp_hub = rim_ratio(ws, ur, 0.0);
            out->disp_rim_top = rim_ratio(ws, ur, xa);
            out->disp_rim_bottom = rim_ratio(ws, ur, xb);
        }
    }
    for (size_t b = 0; b < u->n_bearings; b++) {
        core_bearing_coef c;
        core_model_bearing_coef(model, b, omega, &c);
        size_t d = core_dof(core_model_bearing_node(model, b), CORE_DOF_X);
        size_t ds = core_model_support_dof(model, b);
        double sx = ds == (size_t)-1 ? 0.0 : out->q[ds];
        double sy = ds == (size_t)-1 ? 0.0 : out->q[ds + 1];
        /* the film acts on the journal's displacement relative to its support */
        double x = out->q[d] - sx, y = out->q[d + 1] - sy;
        out->bearing_load[2 * b] = c.k[0][0] * x + c.k[0][1] * y;
        out->bearing_load[2 * b + 1] = c.k[1][0] * x + c.k[1][1] * y;
        const double(*ks)[2] = u->bearings[b].support_k;
        out->support_q[2 * b] = sx;
        out->support_q[2 * b + 1] = sy;
        out->support_load[2 * b] = ds == (size_t)-1 ? 0.0 : ks[0][0] * sx + ks[0][1] * sy;
        out->support_load[2 * b + 1] = ds == (size_t)-1 ? 0.0 : ks[1][0] * sx + ks[1][1] * sy;
    }
    out->turbine_radius = 0.0;
    out->turbine_contact = 0;
    if (u->has_turbine) {
        size_t d = core_dof(core_model_turbine_node(model), CORE_DOF_X);
        out->turbine_radius = hypot(out->q[d], out->q[d + 1]);
        out->turbine_contact =
            u->turbine.clearance > 0.0 && out->turbine_radius >= u->turbine.clearance;
    }
    return CORE_OK;
}

static core_code check_params(const core_static_params *p, core_err *err)
{
    if (!(p->tol > 0.0 && p->tol < 1.0) || p->max_iter < 1 || p->max_backtrack < 0 ||
        p->fast_iter < 0 || !(p->step_min > 0.0) || !(p->step_initial >= p->step_min) ||
        !(p->step_max >= p->step_initial) || !(p->step_max <= 1.0) || p->max_steps < 1 ||
        !(p->max_ratio_step > 0.0) || !(p->contraction > 0.0))
        return core_err_set(err, CORE_E_INVALID, "core_static_params",
                            "Static solver parameters out of range (need 0 < tol < 1, "
                            "max_iter >= 1, 0 < step_min <= step_initial <= step_max <= 1, "
                            "max_ratio_step > 0, contraction > 0).");
    return CORE_OK;
}

core_code core_static_linearize(const core_model *model,
                                double omega,
                                const double *q,
                                double lambda,
                                core_static_ws *ws,
                                double *k_tangent,
                                core_modes *modes,
                                core_err *err)
{
    size_t n = core_model_n_dof(model);
    if (ws->n != n || ws->model != model || (modes && modes->n_dof != n))
        return core_err_set(err, CORE_E_DIM, __func__,
                            "Workspace or modes were made for another model.");
    if (!isfinite(lambda) || !isfinite(omega))
        return core_err_set(err, CORE_E_NONFINITE, __func__, "Speed or load factor not finite.");
    for (size_t i = 0; i < n; i++)
        if (!isfinite(q[i]))
            return core_err_set(err, CORE_E_NONFINITE, __func__, "State entry %zu not finite.", i);
    core_code rc = setup(model, omega, NULL, ws, err);
    if (rc)
        return rc;
    return linearize_set_up(omega, q, lambda, ws, k_tangent, modes, err);
}

static core_code solve_impl(const core_model *model,
                            double omega,
                            const double *f_static,
                            const core_static_params *par,
                            core_static_ws *ws,
                            core_progress_fn progress,
                            void *ctx,
                            int with_modes,
                            core_static_result *out,
                            core_err *err)
{
    core_static_params p;
    if (par)
        p = *par;
    else
        core_static_params_default(&p);
    core_code rc = check_params(&p, err);
    if (rc)
        return rc;
    size_t n = core_model_n_dof(model);
    if (ws->n != n || ws->model != model || out->n_dof != n)
        return core_err_set(err, CORE_E_DIM, __func__,
                            "Workspace or result were made for another model.");
    if (!isfinite(omega))
        return core_err_set(err, CORE_E_NONFINITE, __func__, "The spin is not finite.");
    rc = setup(model, omega, f_static, ws, err);
    if (rc)
        return rc;
    out->omega = omega;
    out->found = 0;
    out->load_factor = 0.0;
    out->steps = out->rejected = out->iterations = 0;
    out->stable = 0;
    memset(out->q, 0, n * sizeof(double));
    double *q = out->q, lambda = 0.0;

    int sign = tangent_and_predictor(ws, q, 0.0);
    if (sign != 0) {
        double dl = ws->nonlinear ? p.step_initial : 1.0;
        while (lambda < 1.0) {
            if (out->steps + out->rejected >= p.max_steps)
                return core_err_set(err, CORE_E_NOCONV, __func__,
                                    "No stationary point after %zu load steps (lambda %g).",
                                    out->steps + out->rejected, lambda);
            int last = dl >= 1.0 - lambda;
            if (last)
                dl = 1.0 - lambda;
            double lt = last ? 1.0 : lambda + dl;
            size_t it0 = out->iterations;
            /* tangent predictor first, then the previous state */
            int ok = 0;
            for (int attempt = 0; attempt < 2 && !ok; attempt++) {
                for (size_t i = 0; i < n; i++)
                    ws->q_try[i] = q[i] + (attempt == 0 ? dl * ws->t[i] : 0.0);
                if (attempt == 0 && !rim_clear(ws, ws->q_try, lt))
                    continue;
                ok = newton(ws, ws->q_try, lt, &p, &out->iterations) &&
                     rim_step(ws, q, lambda, ws->q_try, lt) <= p.max_ratio_step;
            }
            int new_sign = 0;
            if (ok) {
                /* keep t of the accepted state unless this step is accepted */
                memcpy(ws->q_back, ws->t, n * sizeof(double));
                new_sign = tangent_and_predictor(ws, ws->q_try, lt);
                if (new_sign != sign) {
                    memcpy(ws->t, ws->q_back, n * sizeof(double));
                    ok = 0;
                }
            }
            if (!ok) {
                out->rejected++;
                dl *= 0.5;
                if (dl < p.step_min)
                    break; /* fold: no stationary point beyond lambda */
                continue;
            }
            memcpy(q, ws->q_try, n * sizeof(double));
            lambda = lt;
            out->steps++;
            if (out->iterations - it0 <= (size_t)p.fast_iter)
                dl = fmin(2.0 * dl, p.step_max);
            if (progress && progress(ctx, lambda))
                return core_err_set(err, CORE_E_CANCELLED, __func__, "Cancelled at load factor %g.",
                                    lambda);
        }
    }
    out->found = lambda >= 1.0;
    out->load_factor = lambda;
    return report(model, omega, ws, with_modes, out, err);
}

core_code core_static_solve(const core_model *model,
                            double omega,
                            const double *f_static,
                            const core_static_params *par,
                            core_static_ws *ws,
                            core_progress_fn progress,
                            void *ctx,
                            core_static_result *out,
                            core_err *err)
{
    return solve_impl(model, omega, f_static, par, ws, progress, ctx, 1, out, err);
}

core_code core_static_solve_point(const core_model *model,
                                  double omega,
                                  const double *f_static,
                                  const core_static_params *par,
                                  core_static_ws *ws,
                                  core_progress_fn progress,
                                  void *ctx,
                                  core_static_result *out,
                                  core_err *err)
{
    return solve_impl(model, omega, f_static, par, ws, progress, ctx, 0, out, err);
}
