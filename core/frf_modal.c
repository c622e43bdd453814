/* core/frf_modal.c — FRF by modal superposition of the first-order form (core/frf.h, issue 17):
 * measured against the direct banded solve (core/frf.c) in bench/bench_design.c and docs/frf.md,
 * where the direct solve won; kept for that measurement and its test (tests/core/test_frf.c). */
#include <lapacke.h>
#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "core/frf.h"
#include "core/mem.h"

/* One root or one conjugate pair (kept together, so a truncated sum stays real in time). */
typedef struct frm_unit {
    double mag;
    size_t r, count;
} frm_unit;

static int frm_cmp(const void *a, const void *b)
{
    const frm_unit *x = a, *y = b;
    if (x->mag != y->mag)
        return (x->mag > y->mag) - (x->mag < y->mag);
    return (x->r > y->r) - (x->r < y->r);
}

core_code core_frf_modal(const core_model *model,
                         double omega,
                         const double *freq,
                         size_t n_freq,
                         size_t in_dof,
                         const size_t *out_dof,
                         size_t n_out,
                         size_t n_modes,
                         int residual,
                         double complex *h,
                         size_t *n_used,
                         core_err *err)
{
    if (!h)
        return core_err_set(err, CORE_E_INVALID, __func__, "Missing output.");
    /* (2n)^2 state matrices: 2n <= 32000 keeps (2n)^2 in lapack_int */
    core_code rc0 = core_frf_check(model, omega, freq, n_freq, in_dof, out_dof, n_out, 16000, err);
    if (rc0 != CORE_OK)
        return rc0;
    size_t n = core_model_n_dof(model), n2 = 2 * n, nn = n * n;
    core_code rc = CORE_OK;
    lapack_int ln = (lapack_int)n, ln2 = (lapack_int)n2, info;
    double *mat = core_malloc(5 * nn * sizeof *mat); /* M, C, G, K, M's LU */
    double *A = core_malloc(n2 * n2 * sizeof *A), *vr = core_malloc(n2 * n2 * sizeof *vr);
    double *wr = core_malloc(n2 * sizeof *wr), *wi = core_malloc(n2 * sizeof *wi);
    double *g = core_malloc(n * sizeof *g);
    double complex *X = core_malloc(n2 * n2 * sizeof *X), *z = core_malloc(n2 * sizeof *z);
    double complex *xo = core_malloc(n_out * n2 * sizeof *xo), *res = NULL;
    lapack_int *ipiv = core_malloc(n2 * sizeof *ipiv);
    frm_unit *units = core_malloc(n2 * sizeof *units);
    if (!mat || !A || !vr || !wr || !wi || !g || !X || !z || !xo || !ipiv || !units) {
        rc = core_err_set(err, CORE_E_NOMEM, __func__, "Out of memory.");
        goto out;
    }
    double *M = mat, *C = mat + nn, *G = mat + 2 * nn, *K = mat + 3 * nn, *Mlu = mat + 4 * nn;
    rc = core_model_assemble(model, omega, M, C, G, K, err);
    if (rc != CORE_OK)
        goto out;
    memcpy(Mlu, M, nn * sizeof *M);
    info = LAPACKE_dgetrf_work(LAPACK_COL_MAJOR, ln, ln, Mlu, ln, ipiv);
    if (info > 0) {
        rc = core_err_set(err, CORE_E_SINGULAR, "mass",
                          "The mass matrix is singular (massless DOFs): modal superposition of "
                          "the first-order form needs a regular M; the direct solve has no such "
                          "limit.");
        goto out;
    }
    /* A = [[0, I], [-M^-1 K, -M^-1 (C + omega G)]]: the lower block row by one dgetrs. */
    memset(A, 0, n2 * n2 * sizeof *A);
    for (size_t j = 0; j < n; j++) {
        A[j + (n + j) * n2] = 1.0;
        for (size_t i = 0; i < n; i++) {
            A[n + i + j * n2] = -K[i + j * n];
            A[n + i + (n + j) * n2] = -(C[i + j * n] + omega * G[i + j * n]);
        }
    }
    info = LAPACKE_dgetrs_work(LAPACK_COL_MAJOR, 'N', ln, ln2, Mlu, ln, ipiv, A + n, ln2);
    if (info == 0)
        info = LAPACKE_dgeev(LAPACK_COL_MAJOR, 'N', 'V', ln2, A, ln2, wr, wi, NULL, 1, vr, ln2);
    if (info != 0) {
        rc = core_err_set(err, info > 0 ? CORE_E_NOCONV : CORE_E_INTERNAL, "dgeev",
                          "The eigen-solve failed (info %d).", (int)info);
        goto out;
    }
    /* Complex right eigenvectors X (dgeev packs a pair as re, im columns). */
    for (size_t r = 0; r < n2; r++) {
        if (wi[r] != 0 && r + 1 < n2) {
            for (size_t i = 0; i < n2; i++) {
                X[i + r * n2] = vr[i + r * n2] + I * vr[i + (r + 1) * n2];
                X[i + (r + 1) * n2] = vr[i + r * n2] - I * vr[i + (r + 1) * n2];
            }
            r++;
        } else {
            for (size_t i = 0; i < n2; i++)
                X[i + r * n2] = vr[i + r * n2];
        }
    }
    for (size_t o = 0; o < n_out; o++)
        for (size_t r = 0; r < n2; r++)
            xo[o * n2 + r] = X[out_dof[o] + r * n2];
    /* The left eigenvectors are the rows of (B X)^-1, B = diag(I, M) (the adjoint relation with
     * Y^H B X = I, degenerate forward/backward pairs included); only their inner products with
     * the force [0; e_in] are needed: z = X^-1 B^-1 [0; e_in] = X^-1 [0; M^-1 e_in]. */
    memset(g, 0, n * sizeof *g);
    g[in_dof] = 1.0;
    LAPACKE_dgetrs_work(LAPACK_COL_MAJOR, 'N', ln, 1, Mlu, ln, ipiv, g, ln);
    for (size_t i = 0; i < n; i++) {
        z[i] = 0;
        z[n + i] = g[i];
    }
    info = LAPACKE_zgesv_work(LAPACK_COL_MAJOR, ln2, 1, X, ln2, ipiv, z, ln2);
    if (info != 0) {
        rc = core_err_set(err, CORE_E_SINGULAR, "modes",
                          "The eigenvectors are not independent (a defective root).");
        goto out;
    }
    /* The lowest n_modes roots by |lambda| (0 = all), a conjugate pair counted as two. */
    size_t nu = 0;
    for (size_t r = 0; r < n2; r++) {
        units[nu].mag = hypot(wr[r], wi[r]);
        units[nu].r = r;
        units[nu].count = wi[r] != 0 && r + 1 < n2 ? 2 : 1;
        r += units[nu].count - 1;
        nu++;
    }
    qsort(units, nu, sizeof *units, frm_cmp);
    size_t want = n_modes == 0 || n_modes > n2 ? n2 : n_modes, kept = 0, ku = 0;
    while (ku < nu && kept < want)
        kept += units[ku++].count;
    /* Static residual flexibility: the exact K^-1 e_in less the kept modes' part at w = 0. */
    if (residual && kept < n2) {
        res = core_calloc(n_out, sizeof *res);
        double *kc = core_malloc(nn * sizeof *kc);
        if (!res || !kc) {
            core_free(kc);
            rc = core_err_set(err, CORE_E_NOMEM, __func__, "Out of memory.");
            goto out;
        }
        memcpy(kc, K, nn * sizeof *K);
        memset(g, 0, n * sizeof *g);
        g[in_dof] = 1.0;
        info = LAPACKE_dgesv_work(LAPACK_COL_MAJOR, ln, 1, kc, ln, ipiv, g, ln);
        core_free(kc);
        if (info != 0) {
            rc = core_err_set(err, CORE_E_SINGULAR, "residual",
                              "K is singular (a unit free to move): no static residual.");
            goto out;
        }
        for (size_t o = 0; o < n_out; o++) {
            res[o] = g[out_dof[o]];
            for (size_t u = 0; u < ku; u++)
                for (size_t c = 0; c < units[u].count; c++) {
                    size_t r = units[u].r + c;
                    double complex lam = wr[r] + I * wi[r];
                    res[o] -= xo[o * n2 + r] * z[r] / -lam;
                }
        }
    }
    for (size_t i = 0; i < n_freq; i++)
        for (size_t o = 0; o < n_out; o++) {
            double complex s = res ? res[o] : 0;
            for (size_t u = 0; u < ku; u++)
                for (size_t c = 0; c < units[u].count; c++) {
                    size_t r = units[u].r + c;
                    double complex lam = wr[r] + I * wi[r];
                    s += xo[o * n2 + r] * z[r] / (I * freq[i] - lam);
                }
            h[i * n_out + o] = s;
        }
    if (n_used)
        *n_used = kept;
out:
    core_free(res);
    core_free(units);
    core_free(ipiv);
    core_free(xo);
    core_free(z);
    core_free(X);
    core_free(g);
    core_free(wi);
    core_free(wr);
    core_free(vr);
    core_free(A);
    core_free(mat);
    return rc;
}

double core_frf_error(const double complex *a, const double complex *b, size_t n_freq, size_t n_out)
{
    double worst = 0;
    for (size_t o = 0; o < n_out; o++) {
        double d = 0, m = 0;
        for (size_t i = 0; i < n_freq; i++) {
            d = fmax(d, cabs(a[i * n_out + o] - b[i * n_out + o]));
            m = fmax(m, cabs(b[i * n_out + o]));
        }
        worst = fmax(worst, m > 0 ? d / m : d);
    }
    return worst;
}
