/* core/frf.c — frequency response functions at a fixed spin (core/frf.h, MODEL §4). */
#include "core/frf.h"

#include <lapacke.h>
#include <math.h>
#include <stdint.h>
#include <string.h>

#include "core/mem.h"

struct core_frf {
    const core_model *model;
    double omega;
    size_t n_freq, n_out, n_dof, in_dof;
    double *freq;      /* n_freq, rad/s */
    size_t *out_dof;   /* n_out */
    double complex *h; /* n_freq x n_out, frequency-major, NaN until solved */
};

core_code core_frf_create(const core_model *model,
                          double omega,
                          const double *freq,
                          size_t n_freq,
                          size_t in_dof,
                          const size_t *out_dof,
                          size_t n_out,
                          core_frf **out,
                          core_err *err)
{
    if (!out || !model || !freq || n_freq == 0 || !out_dof || n_out == 0)
        return core_err_set(err, CORE_E_INVALID, __func__, "Missing model, frequencies or DOFs.");
    *out = NULL;
    size_t n = core_model_n_dof(model);
    if (n > 46340)
        return core_err_set(err, CORE_E_LIMIT, __func__, "%zu DOFs exceed LAPACK's range.", n);
    if (!isfinite(omega))
        return core_err_set(err, CORE_E_INVALID, "omega", "The spin is not a finite number.");
    if (in_dof >= n)
        return core_err_set(err, CORE_E_INVALID, "input", "Input DOF %zu does not exist.", in_dof);
    for (size_t o = 0; o < n_out; o++)
        if (out_dof[o] >= n)
            return core_err_set(err, CORE_E_INVALID, "outputs", "Output DOF %zu does not exist.",
                                out_dof[o]);
    for (size_t i = 0; i < n_freq; i++)
        if (!isfinite(freq[i]) || freq[i] < 0)
            return core_err_set(err, CORE_E_INVALID, "frequency",
                                "Frequency %zu must be finite and >= 0.", i);
    if (n_freq > SIZE_MAX / sizeof(double complex) / n_out)
        return core_err_set(err, CORE_E_LIMIT, __func__, "Too many frequencies.");
    core_frf *f = core_calloc(1, sizeof *f);
    if (!f)
        return core_err_set(err, CORE_E_NOMEM, __func__, "Out of memory.");
    f->model = model;
    f->omega = omega;
    f->n_freq = n_freq;
    f->n_out = n_out;
    f->n_dof = n;
    f->in_dof = in_dof;
    f->freq = core_malloc(n_freq * sizeof *f->freq);
    f->out_dof = core_malloc(n_out * sizeof *f->out_dof);
    f->h = core_malloc(n_freq * n_out * sizeof *f->h);
    if (!f->freq || !f->out_dof || !f->h) {
        core_frf_destroy(f);
        return core_err_set(err, CORE_E_NOMEM, __func__, "Out of memory.");
    }
    memcpy(f->freq, freq, n_freq * sizeof *freq);
    memcpy(f->out_dof, out_dof, n_out * sizeof *out_dof);
    for (size_t i = 0; i < n_freq * n_out; i++)
        f->h[i] = NAN;
    *out = f;
    return CORE_OK;
}

void core_frf_destroy(core_frf *f)
{
    if (!f)
        return;
    core_free(f->freq);
    core_free(f->out_dof);
    core_free(f->h);
    core_free(f);
}

/* Lower and upper bandwidth of the pattern of M, CG, K (n x n column-major). */
static void
bandwidth(size_t n, const double *M, const double *CG, const double *K, size_t *kl, size_t *ku)
{
    *kl = *ku = 0;
    for (size_t j = 0; j < n; j++)
        for (size_t i = 0; i < n; i++) {
            size_t e = i + j * n;
            if (M[e] == 0 && CG[e] == 0 && K[e] == 0)
                continue;
            if (i > j && i - j > *kl)
                *kl = i - j;
            if (j > i && j - i > *ku)
                *ku = j - i;
        }
}

core_code core_frf_run_range(
    core_frf *f, size_t i0, size_t i1, core_progress_fn progress, void *ctx, core_err *err)
{
    if (!f || i0 > i1 || i1 > f->n_freq)
        return core_err_set(err, CORE_E_DIM, __func__, "Frequency range [%zu, %zu) out of range.",
                            i0, i1);
    if (i0 == i1)
        return CORE_OK;
    size_t n = f->n_dof, nn = n * n;
    core_code rc = CORE_OK;
    /* Scratch for this call only, so disjoint ranges can run on other threads. */
    double *real = core_malloc(3 * nn * sizeof *real);
    double complex *a = core_malloc(nn * sizeof *a); /* dense matrix, or the band storage */
    double complex *x = core_malloc(n * sizeof *x);
    lapack_int *ipiv = core_malloc(n * sizeof *ipiv);
    if (!real || !a || !x || !ipiv) {
        rc = core_err_set(err, CORE_E_NOMEM, __func__, "Out of memory.");
        goto out;
    }
    double *M = real, *CG = real + nn, *K = real + 2 * nn;
    /* G goes into a's storage first, then C + Omega G is formed in place. */
    double *G = (double *)a;
    rc = core_model_assemble(f->model, f->omega, M, CG, G, K, err);
    if (rc != CORE_OK)
        goto out;
    for (size_t e = 0; e < nn; e++)
        CG[e] += f->omega * G[e];
    /* The shaft couples neighbouring nodes only (bandwidth 7 with 4 DOFs per node); bearing
     * supports, numbered last, widen the band to the full matrix. LAPACK's banded LU (zgbsv,
     * partial pivoting: storage 2 kl + ku + 1 rows) costs ~n kl (kl + ku) against ~n^3 / 3, so
     * it is used when the band is narrow (3 (kl + ku + 1) < n; it then fits in a's storage). */
    size_t kl, ku;
    bandwidth(n, M, CG, K, &kl, &ku);
    int banded = 3 * (kl + ku + 1) < n;
    size_t ldab = 2 * kl + ku + 1;
    for (size_t s = i0; s < i1; s++) {
        double w = f->freq[s];
        memset(x, 0, n * sizeof *x);
        x[f->in_dof] = 1.0;
        lapack_int info;
        if (banded) {
            memset(a, 0, ldab * n * sizeof *a);
            for (size_t j = 0; j < n; j++) {
                size_t lo = j > ku ? j - ku : 0, hi = j + kl < n ? j + kl : n - 1;
                for (size_t i = lo; i <= hi; i++) {
                    size_t e = i + j * n;
                    a[kl + ku + i - j + j * ldab] = (K[e] - w * w * M[e]) + I * (w * CG[e]);
                }
            }
            info =
                LAPACKE_zgbsv_work(LAPACK_COL_MAJOR, (lapack_int)n, (lapack_int)kl, (lapack_int)ku,
                                   1, a, (lapack_int)ldab, ipiv, x, (lapack_int)n);
        } else {
            for (size_t e = 0; e < nn; e++)
                a[e] = (K[e] - w * w * M[e]) + I * (w * CG[e]);
            info = LAPACKE_zgesv_work(LAPACK_COL_MAJOR, (lapack_int)n, 1, a, (lapack_int)n, ipiv, x,
                                      (lapack_int)n);
        }
        if (info > 0) {
            rc = core_err_set(err, CORE_E_SINGULAR, __func__,
                              "The dynamic stiffness is singular at %g rad/s (an undamped "
                              "resonance, or a unit free to move at frequency 0).",
                              w);
            goto out;
        }
        if (info < 0) {
            rc = core_err_set(err, CORE_E_INTERNAL, banded ? "zgbsv" : "zgesv", "Bad argument %d.",
                              (int)-info);
            goto out;
        }
        for (size_t o = 0; o < f->n_out; o++)
            f->h[s * f->n_out + o] = x[f->out_dof[o]];
        if (progress && progress(ctx, (double)(s + 1 - i0) / (double)(i1 - i0))) {
            rc = core_err_set(err, CORE_E_CANCELLED, __func__, "Cancelled.");
            goto out;
        }
    }
out:
    core_free(ipiv);
    core_free(x);
    core_free(a);
    core_free(real);
    return rc;
}

size_t core_frf_n_freq(const core_frf *f)
{
    return f->n_freq;
}

double complex core_frf_h(const core_frf *f, size_t i, size_t o)
{
    return i < f->n_freq && o < f->n_out ? f->h[i * f->n_out + o] : NAN;
}
