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

const double complex *core_frf_export_freq(const core_frf *frf, size_t i)
{
    return frf && i < frf->n_freq ? frf->h + i * frf->n_out : NULL;
}

core_code
core_frf_import_freq(core_frf *frf, size_t i, const double complex *h, size_t n_out, core_err *err)
{
    if (!frf || !h)
        return core_err_set(err, CORE_E_INVALID, __func__, "missing argument");
    if (i >= frf->n_freq || n_out != frf->n_out)
        return core_err_set(err, CORE_E_DIM, __func__,
                            "frequency %zu of %zu outputs does not fit [0, %zu) x %zu outputs", i,
                            n_out, frf->n_freq, frf->n_out);
    memcpy(frf->h + i * n_out, h, n_out * sizeof *h);
    return CORE_OK;
}

core_code core_frf_check(const core_model *model,
                         double omega,
                         const double *freq,
                         size_t n_freq,
                         size_t in_dof,
                         const size_t *out_dof,
                         size_t n_out,
                         size_t max_dof,
                         core_err *err)
{
    if (!model || !freq || n_freq == 0 || !out_dof || n_out == 0)
        return core_err_set(err, CORE_E_INVALID, __func__, "Missing model, frequencies or DOFs.");
    size_t n = core_model_n_dof(model);
    if (n > max_dof)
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
    return CORE_OK;
}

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
    if (!out)
        return core_err_set(err, CORE_E_INVALID, __func__, "Missing output.");
    *out = NULL;
    core_code rc0 = core_frf_check(model, omega, freq, n_freq, in_dof, out_dof, n_out, 46340, err);
    if (rc0 != CORE_OK)
        return rc0;
    size_t n = core_model_n_dof(model);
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

core_code core_frf_run_range(
    core_frf *f, size_t i0, size_t i1, core_progress_fn progress, void *ctx, core_err *err)
{
    if (!f || i0 > i1 || i1 > f->n_freq)
        return core_err_set(err, CORE_E_DIM, __func__, "Frequency range [%zu, %zu) out of range.",
                            i0, i1);
    if (i0 == i1)
        return CORE_OK;
    size_t n = f->n_dof, kd = core_model_band_kd(f->model), ld = 2 * kd + 1, ldlu = 3 * kd + 1;
    core_code rc = CORE_OK;
    /* Scratch for this call only, so disjoint ranges can run on other threads. The matrices
     * are banded in core_model_band_order (issue 12: a bearing support's DOFs follow its
     * journal's, so supports do not widen the band): band storage and LAPACK's band LU
     * (zgbsv, partial pivoting as zgesv; kd extra rows on top for its fill-in) make a
     * frequency O(n kd^2) and the memory O(n kd), as core/unbalance.c. */
    double *real = core_malloc(3 * ld * n * sizeof *real);
    double complex *a = core_malloc(ldlu * n * sizeof *a);
    double complex *x = core_malloc(n * sizeof *x);
    size_t *pos = core_malloc(n * sizeof *pos);
    lapack_int *ipiv = core_malloc(n * sizeof *ipiv);
    if (!real || !a || !x || !pos || !ipiv) {
        rc = core_err_set(err, CORE_E_NOMEM, __func__, "Out of memory.");
        goto out;
    }
    core_model_band_order(f->model, pos);
    double *M = real, *CG = real + ld * n, *K = real + 2 * ld * n;
    /* G goes into a's storage first (ld n doubles fit in ldlu n complex), then C + Omega G */
    double *G = (double *)a;
    rc = core_model_assemble_band(f->model, f->omega, M, CG, G, K, err);
    if (rc != CORE_OK)
        goto out;
    for (size_t e = 0; e < ld * n; e++)
        CG[e] += f->omega * G[e];
    for (size_t s = i0; s < i1; s++) {
        double w = f->freq[s];
        core_band_dynamic(n, kd, M, CG, NULL, 0, K, w, a);
        memset(x, 0, n * sizeof *x);
        x[pos[f->in_dof]] = 1.0;
        lapack_int info =
            LAPACKE_zgbsv_work(LAPACK_COL_MAJOR, (lapack_int)n, (lapack_int)kd, (lapack_int)kd, 1,
                               a, (lapack_int)ldlu, ipiv, x, (lapack_int)n);
        if (info > 0) {
            rc = core_err_set(err, CORE_E_SINGULAR, __func__,
                              "The dynamic stiffness is singular at %g rad/s (an undamped "
                              "resonance, or a unit free to move at frequency 0).",
                              w);
            goto out;
        }
        if (info < 0) {
            rc = core_err_set(err, CORE_E_INTERNAL, "zgbsv", "Bad argument %d.", (int)-info);
            goto out;
        }
        for (size_t o = 0; o < f->n_out; o++)
            f->h[s * f->n_out + o] = x[pos[f->out_dof[o]]];
        if (progress && progress(ctx, (double)(s + 1 - i0) / (double)(i1 - i0))) {
            rc = core_err_set(err, CORE_E_CANCELLED, __func__, "Cancelled.");
            goto out;
        }
    }
out:
    core_free(ipiv);
    core_free(pos);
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
