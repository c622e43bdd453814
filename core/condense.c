/* core/condense.c — exact static condensation (see core/condense.h). */
#include "core/condense.h"

#include <cblas.h>
#include <lapacke.h>
#include <limits.h>
#include <math.h>
#include <string.h>

#include "core/mem.h"

struct core_condense {
    size_t n, nm, ns;
    size_t *master; /* nm original indices */
    size_t *slave;  /* ns original indices */
    double *kss;    /* ns x ns, LU factors after core_condense_stiffness */
    lapack_int *ipiv;
    double *x;       /* ns x nm: K_ss^-1 K_sm */
    double *t;       /* n x nm */
    double *scratch; /* n x nm: A T */
    int have_t;
};

static int size_ok(size_t n)
{
    return n <= (size_t)INT_MAX / 2 && n * n <= (size_t)INT_MAX;
}

core_code
core_condense_create(size_t n, const unsigned char *slave_mask, core_condense **out, core_err *err)
{
    if (!out || !slave_mask || n == 0)
        return core_err_set(err, CORE_E_DIM, __func__, "Nothing to condense.");
    *out = NULL;
    if (!size_ok(n))
        return core_err_set(err, CORE_E_LIMIT, __func__, "%zu DOFs exceed LAPACK's range.", n);
    size_t ns = 0;
    for (size_t i = 0; i < n; i++)
        ns += slave_mask[i] != 0;
    if (ns == n)
        return core_err_set(err, CORE_E_DIM, __func__, "Every DOF is a slave: no master left.");
    core_code rc = CORE_OK;
    core_condense *cd = core_calloc(1, sizeof *cd);
    if (!cd)
        return core_err_set(err, CORE_E_NOMEM, __func__, "Out of memory.");
    cd->n = n;
    cd->ns = ns;
    cd->nm = n - ns;
    cd->master = core_malloc(cd->nm * sizeof *cd->master);
    cd->slave = core_malloc(ns * sizeof *cd->slave);
    cd->kss = core_malloc(ns * ns * sizeof *cd->kss);
    cd->ipiv = core_malloc(ns * sizeof *cd->ipiv);
    cd->x = core_malloc(ns * cd->nm * sizeof *cd->x);
    cd->t = core_malloc(n * cd->nm * sizeof *cd->t);
    cd->scratch = core_malloc(n * cd->nm * sizeof *cd->scratch);
    if (!cd->master || !cd->slave || !cd->kss || !cd->ipiv || !cd->x || !cd->t || !cd->scratch) {
        rc = core_err_set(err, CORE_E_NOMEM, __func__, "Out of memory.");
        goto fail;
    }
    size_t im = 0, is = 0;
    for (size_t i = 0; i < n; i++) {
        if (slave_mask[i])
            cd->slave[is++] = i;
        else
            cd->master[im++] = i;
    }
    *out = cd;
    return CORE_OK;
fail:
    core_condense_destroy(cd);
    return rc;
}

void core_condense_destroy(core_condense *cd)
{
    if (!cd)
        return;
    core_free(cd->scratch);
    core_free(cd->t);
    core_free(cd->x);
    core_free(cd->ipiv);
    core_free(cd->kss);
    core_free(cd->slave);
    core_free(cd->master);
    core_free(cd);
}

size_t core_condense_n_master(const core_condense *cd)
{
    return cd->nm;
}

size_t core_condense_master(const core_condense *cd, size_t j)
{
    return j < cd->nm ? cd->master[j] : (size_t)-1;
}

const double *core_condense_transform(const core_condense *cd)
{
    return cd->have_t ? cd->t : NULL;
}

static int finite_all(const double *a, size_t n)
{
    for (size_t i = 0; i < n; i++)
        if (!isfinite(a[i]))
            return 0;
    return 1;
}

core_code core_condense_stiffness(core_condense *cd, const double *K, double *Kr, core_err *err)
{
    size_t n = cd->n, nm = cd->nm, ns = cd->ns;
    cd->have_t = 0;
    if (!finite_all(K, n * n))
        return core_err_set(err, CORE_E_NONFINITE, "K", "The stiffness is not finite.");
    /* Gather K_ss into kss and K_sm into x (the right-hand sides). */
    for (size_t j = 0; j < ns; j++)
        for (size_t i = 0; i < ns; i++)
            cd->kss[i + j * ns] = K[cd->slave[i] + cd->slave[j] * n];
    for (size_t j = 0; j < nm; j++)
        for (size_t i = 0; i < ns; i++)
            cd->x[i + j * ns] = K[cd->slave[i] + cd->master[j] * n];
    if (ns > 0) {
        lapack_int lns = (lapack_int)ns, lnm = (lapack_int)nm;
        /* kss is overwritten by its LU factors, x by K_ss^-1 K_sm. */
        lapack_int info = LAPACKE_dgetrf_work(LAPACK_COL_MAJOR, lns, lns, cd->kss, lns, cd->ipiv);
        if (info > 0)
            return core_err_set(err, CORE_E_SINGULAR, "K_ss",
                                "The slave stiffness block is singular (pivot %d).", (int)info);
        if (info < 0)
            return core_err_set(err, CORE_E_INTERNAL, "dgetrf", "Bad argument %d.", (int)-info);
        info = LAPACKE_dgetrs_work(LAPACK_COL_MAJOR, 'N', lns, lnm, cd->kss, lns, cd->ipiv, cd->x,
                                   lns);
        if (info < 0)
            return core_err_set(err, CORE_E_INTERNAL, "dgetrs", "Bad argument %d.", (int)-info);
    }
    memset(cd->t, 0, n * nm * sizeof *cd->t);
    for (size_t j = 0; j < nm; j++) {
        cd->t[cd->master[j] + j * n] = 1.0;
        for (size_t i = 0; i < ns; i++)
            cd->t[cd->slave[i] + j * n] = -cd->x[i + j * ns];
    }
    cd->have_t = 1;
    if (Kr) {
        /* K_r = K_mm - K_ms X, formed directly (exact, no product with T). */
        for (size_t j = 0; j < nm; j++) {
            for (size_t i = 0; i < nm; i++) {
                double s = K[cd->master[i] + cd->master[j] * n];
                for (size_t k = 0; k < ns; k++)
                    s -= K[cd->master[i] + cd->slave[k] * n] * cd->x[k + j * ns];
                Kr[i + j * nm] = s;
            }
        }
    }
    return CORE_OK;
}

core_code core_condense_apply(core_condense *cd, const double *A, double *Ar, core_err *err)
{
    if (!cd->have_t)
        return core_err_set(err, CORE_E_INVALID, __func__,
                            "No transformation yet: condense a stiffness first.");
    size_t n = cd->n, nm = cd->nm;
    if (!finite_all(A, n * n))
        return core_err_set(err, CORE_E_NONFINITE, __func__, "The matrix is not finite.");
    int ln = (int)n, lnm = (int)nm;
    /* scratch = A T, Ar = T^T scratch. */
    cblas_dgemm(CblasColMajor, CblasNoTrans, CblasNoTrans, ln, lnm, ln, 1.0, A, ln, cd->t, ln, 0.0,
                cd->scratch, ln);
    cblas_dgemm(CblasColMajor, CblasTrans, CblasNoTrans, lnm, lnm, ln, 1.0, cd->t, ln, cd->scratch,
                ln, 0.0, Ar, lnm);
    return CORE_OK;
}
