/* core/reduce.c — Guyan / IRS / iterated IRS reduction (see core/reduce.h). */
#include "core/reduce.h"

#include <cblas.h>
#include <lapacke.h>
#include <limits.h>
#include <math.h>
#include <string.h>

#include "core/mem.h"

struct core_reduce {
    size_t n, nm, ns;
    size_t *master, *slave; /* original indices, ascending */
    double *kss;            /* ns x ns, LU factors of K_ii */
    lapack_int *ipiv_s;     /* ns */
    double *tg;             /* n x nm, Guyan T */
    double *t;              /* n x nm, current T */
    double *y, *w;          /* n x nm scratch */
    double *mr, *kr;        /* nm x nm reduced M, K */
    double *x, *lu;         /* nm x nm scratch */
    lapack_int *ipiv_m;     /* nm */
    double *z;              /* ns x nm scratch */
    int have_t;
    /* banded path (core_reduce_compute_model, issue 12): M, K, and the matrix being reduced in
     * band storage (core/fe.h core_model_assemble_band, ld = 2 kd + 1), the slaves in band
     * order (removing rows and columns of a band matrix keeps its half-bandwidth, so K_ii of
     * band-ordered slaves has half-bandwidth <= kd) and K_ii's dgbtrf factors (ldlu = 3 kd + 1).
     * Made on the first banded compute; kss (dense K_ii) only on the first dense one. */
    size_t kd, ldb, ldlu;
    size_t *pos;          /* DOF -> band row */
    size_t *sband;        /* ns: slave a in band order is DOF sband[a] */
    size_t *inv;          /* n: band row -> DOF */
    double *mb, *kb, *ab; /* ldb x n */
    double *kssb;         /* ldlu x ns */
    double *scr;          /* n x n, core_reduce_assemble's own dense scratch (scratch NULL) */
};

const char *core_reduce_method_name(core_reduce_method m)
{
    switch (m) {
    case CORE_REDUCE_GUYAN:
        return "guyan";
    case CORE_REDUCE_IRS:
        return "irs";
    }
    return "unknown";
}

static int size_ok(size_t n)
{
    return n <= (size_t)INT_MAX / 2 && n * n <= (size_t)INT_MAX;
}

void core_reduce_destroy(core_reduce *rd)
{
    if (!rd)
        return;
    core_free(rd->scr);
    core_free(rd->kssb);
    core_free(rd->ab);
    core_free(rd->kb);
    core_free(rd->mb);
    core_free(rd->inv);
    core_free(rd->sband);
    core_free(rd->pos);
    core_free(rd->z);
    core_free(rd->ipiv_m);
    core_free(rd->lu);
    core_free(rd->x);
    core_free(rd->kr);
    core_free(rd->mr);
    core_free(rd->w);
    core_free(rd->y);
    core_free(rd->t);
    core_free(rd->tg);
    core_free(rd->ipiv_s);
    core_free(rd->kss);
    core_free(rd->slave);
    core_free(rd->master);
    core_free(rd);
}

core_code
core_reduce_create(size_t n, const unsigned char *master_mask, core_reduce **out, core_err *err)
{
    *out = NULL;
    if (n == 0 || !master_mask)
        return core_err_set(err, CORE_E_DIM, __func__, "nothing to reduce");
    if (!size_ok(n))
        return core_err_set(err, CORE_E_LIMIT, __func__, "%zu DOFs exceed LAPACK's range", n);
    size_t nm = 0;
    for (size_t i = 0; i < n; i++)
        nm += master_mask[i] != 0;
    if (nm == 0)
        return core_err_set(err, CORE_E_DIM, __func__, "no master DOF selected");
    core_reduce *rd = core_calloc(1, sizeof *rd);
    if (!rd)
        return core_err_set(err, CORE_E_NOMEM, __func__, "out of memory");
    size_t ns = n - nm;
    rd->n = n;
    rd->nm = nm;
    rd->ns = ns;
    rd->master = core_malloc(nm * sizeof *rd->master);
    rd->slave = core_malloc(ns * sizeof *rd->slave);
    rd->ipiv_s = core_malloc(ns * sizeof *rd->ipiv_s);
    rd->tg = core_malloc(n * nm * sizeof(double));
    rd->t = core_malloc(n * nm * sizeof(double));
    rd->y = core_malloc(n * nm * sizeof(double));
    rd->w = core_malloc(n * nm * sizeof(double));
    rd->mr = core_malloc(nm * nm * sizeof(double));
    rd->kr = core_malloc(nm * nm * sizeof(double));
    rd->x = core_malloc(nm * nm * sizeof(double));
    rd->lu = core_malloc(nm * nm * sizeof(double));
    rd->ipiv_m = core_malloc(nm * sizeof *rd->ipiv_m);
    rd->z = core_malloc(ns * nm * sizeof(double));
    if (!rd->master || !rd->slave || !rd->ipiv_s || !rd->tg || !rd->t || !rd->y || !rd->w ||
        !rd->mr || !rd->kr || !rd->x || !rd->lu || !rd->ipiv_m || !rd->z) {
        core_reduce_destroy(rd);
        return core_err_set(err, CORE_E_NOMEM, __func__, "out of memory");
    }
    size_t im = 0, is = 0;
    for (size_t i = 0; i < n; i++) {
        if (master_mask[i])
            rd->master[im++] = i;
        else
            rd->slave[is++] = i;
    }
    *out = rd;
    return CORE_OK;
}

size_t core_reduce_n(const core_reduce *rd)
{
    return rd->n;
}
size_t core_reduce_n_master(const core_reduce *rd)
{
    return rd->nm;
}
size_t core_reduce_master(const core_reduce *rd, size_t j)
{
    return rd->master[j];
}
const double *core_reduce_transform(const core_reduce *rd)
{
    return rd->have_t ? rd->t : NULL;
}
const double *core_reduce_mass(const core_reduce *rd)
{
    return rd->have_t ? rd->mr : NULL;
}
const double *core_reduce_stiffness(const core_reduce *rd)
{
    return rd->have_t ? rd->kr : NULL;
}

static int finite_all(const double *a, size_t n)
{
    for (size_t i = 0; i < n; i++)
        if (!isfinite(a[i]))
            return 0;
    return 1;
}

/* Ar = T^T A T with T = rd->t (y as scratch). */
static void project(core_reduce *rd, const double *A, double *Ar)
{
    int n = (int)rd->n, nm = (int)rd->nm;
    cblas_dgemm(CblasColMajor, CblasNoTrans, CblasNoTrans, n, nm, n, 1.0, A, n, rd->t, n, 0.0,
                rd->y, n);
    cblas_dgemm(CblasColMajor, CblasTrans, CblasNoTrans, nm, nm, n, 1.0, rd->t, n, rd->y, n, 0.0,
                Ar, nm);
}

core_code core_reduce_compute(core_reduce *rd,
                              const double *M,
                              const double *K,
                              core_reduce_method method,
                              int iterations,
                              core_err *err)
{
    size_t n = rd->n, nm = rd->nm, ns = rd->ns;
    rd->have_t = 0;
    if (method != CORE_REDUCE_GUYAN && method != CORE_REDUCE_IRS)
        return core_err_set(err, CORE_E_INVALID, __func__, "unknown reduction method %d",
                            (int)method);
    if (method == CORE_REDUCE_IRS && iterations < 1)
        return core_err_set(err, CORE_E_INVALID, __func__,
                            "IRS needs at least one iteration (got %d)", iterations);
    if (!finite_all(M, n * n))
        return core_err_set(err, CORE_E_NONFINITE, "M", "the mass matrix is not finite");
    if (!finite_all(K, n * n))
        return core_err_set(err, CORE_E_NONFINITE, "K", "the stiffness matrix is not finite");
    /* Guyan: master rows identity, slave rows -K_ii^-1 K_ie. */
    memset(rd->tg, 0, n * nm * sizeof(double));
    for (size_t j = 0; j < nm; j++)
        rd->tg[rd->master[j] + j * n] = 1.0;
    lapack_int lns = (lapack_int)ns, lnm = (lapack_int)nm, info;
    if (ns > 0 && !rd->kss) {
        rd->kss = core_malloc(ns * ns * sizeof *rd->kss);
        if (!rd->kss)
            return core_err_set(err, CORE_E_NOMEM, __func__, "out of memory for K_ii");
    }
    if (ns > 0) {
        for (size_t b = 0; b < ns; b++)
            for (size_t a = 0; a < ns; a++)
                rd->kss[a + b * ns] = K[rd->slave[a] + rd->slave[b] * n];
        for (size_t j = 0; j < nm; j++)
            for (size_t a = 0; a < ns; a++)
                rd->z[a + j * ns] = -K[rd->slave[a] + rd->master[j] * n];
        info = LAPACKE_dgetrf_work(LAPACK_COL_MAJOR, lns, lns, rd->kss, lns, rd->ipiv_s);
        if (info > 0)
            return core_err_set(err, CORE_E_SINGULAR, __func__,
                                "the slave stiffness K_ii is singular (pivot %d)", (int)info);
        if (info < 0)
            return core_err_set(err, CORE_E_INTERNAL, __func__, "dgetrf argument %d", (int)-info);
        info = LAPACKE_dgetrs_work(LAPACK_COL_MAJOR, 'N', lns, lnm, rd->kss, lns, rd->ipiv_s, rd->z,
                                   lns);
        if (info != 0)
            return core_err_set(err, CORE_E_INTERNAL, __func__, "dgetrs argument %d", (int)-info);
        for (size_t j = 0; j < nm; j++)
            for (size_t a = 0; a < ns; a++)
                rd->tg[rd->slave[a] + j * n] = rd->z[a + j * ns];
    }
    memcpy(rd->t, rd->tg, n * nm * sizeof(double));
    int passes = (method == CORE_REDUCE_IRS && ns > 0) ? iterations : 0;
    for (int it = 0; it < passes; it++) {
        project(rd, M, rd->mr);
        project(rd, K, rd->kr);
        /* X = M_j^-1 K_j */
        memcpy(rd->lu, rd->mr, nm * nm * sizeof(double));
        memcpy(rd->x, rd->kr, nm * nm * sizeof(double));
        info = LAPACKE_dgetrf_work(LAPACK_COL_MAJOR, lnm, lnm, rd->lu, lnm, rd->ipiv_m);
        if (info > 0)
            return core_err_set(err, CORE_E_SINGULAR, __func__,
                                "the reduced mass matrix is singular (IRS pass %d)", it + 1);
        if (info < 0)
            return core_err_set(err, CORE_E_INTERNAL, __func__, "dgetrf argument %d", (int)-info);
        info = LAPACKE_dgetrs_work(LAPACK_COL_MAJOR, 'N', lnm, lnm, rd->lu, lnm, rd->ipiv_m, rd->x,
                                   lnm);
        if (info != 0)
            return core_err_set(err, CORE_E_INTERNAL, __func__, "dgetrs argument %d", (int)-info);
        /* W = M (T_j X); slave rows solved with K_ii. */
        int in = (int)n, inm = (int)nm;
        cblas_dgemm(CblasColMajor, CblasNoTrans, CblasNoTrans, in, inm, inm, 1.0, rd->t, in, rd->x,
                    inm, 0.0, rd->y, in);
        cblas_dgemm(CblasColMajor, CblasNoTrans, CblasNoTrans, in, inm, in, 1.0, M, in, rd->y, in,
                    0.0, rd->w, in);
        for (size_t j = 0; j < nm; j++)
            for (size_t a = 0; a < ns; a++)
                rd->z[a + j * ns] = rd->w[rd->slave[a] + j * n];
        info = LAPACKE_dgetrs_work(LAPACK_COL_MAJOR, 'N', lns, lnm, rd->kss, lns, rd->ipiv_s, rd->z,
                                   lns);
        if (info != 0)
            return core_err_set(err, CORE_E_INTERNAL, __func__, "dgetrs argument %d", (int)-info);
        memcpy(rd->t, rd->tg, n * nm * sizeof(double));
        for (size_t j = 0; j < nm; j++)
            for (size_t a = 0; a < ns; a++)
                rd->t[rd->slave[a] + j * n] += rd->z[a + j * ns];
    }
    project(rd, M, rd->mr);
    project(rd, K, rd->kr);
    if (!finite_all(rd->t, n * nm))
        return core_err_set(err, CORE_E_NONFINITE, __func__, "the transformation is not finite");
    rd->have_t = 1;
    return CORE_OK;
}

/* Band storage, band order and the band-ordered slaves for model (first banded compute). */
static core_code band_alloc(core_reduce *rd, const core_model *model, core_err *err)
{
    size_t n = rd->n, kd = core_model_band_kd(model);
    if (rd->pos && rd->kd == kd)
        return CORE_OK;
    if (rd->pos)
        return core_err_set(err, CORE_E_DIM, "core_reduce_compute_model",
                            "the reduction was made for a model of another bandwidth");
    rd->kd = kd;
    rd->ldb = 2 * kd + 1;
    rd->ldlu = 3 * kd + 1;
    rd->pos = core_malloc(n * sizeof *rd->pos);
    rd->inv = core_malloc(n * sizeof *rd->inv);
    rd->sband = core_malloc((rd->ns ? rd->ns : 1) * sizeof *rd->sband);
    rd->mb = core_malloc(rd->ldb * n * sizeof(double));
    rd->kb = core_malloc(rd->ldb * n * sizeof(double));
    rd->ab = core_malloc(rd->ldb * n * sizeof(double));
    rd->kssb = core_malloc((rd->ns ? rd->ns : 1) * rd->ldlu * sizeof(double));
    if (!rd->pos || !rd->inv || !rd->sband || !rd->mb || !rd->kb || !rd->ab || !rd->kssb) {
        double **d[5] = {&rd->mb, &rd->kb, &rd->ab, &rd->kssb, NULL};
        size_t **z[4] = {&rd->pos, &rd->inv, &rd->sband, NULL};
        for (int i = 0; d[i]; i++) {
            core_free(*d[i]);
            *d[i] = NULL;
        }
        for (int i = 0; z[i]; i++) { /* rd->pos NULL: made again on the next call */
            core_free(*z[i]);
            *z[i] = NULL;
        }
        return core_err_set(err, CORE_E_NOMEM, "core_reduce_compute_model", "out of memory");
    }
    core_model_band_order(model, rd->pos);
    for (size_t i = 0; i < n; i++)
        rd->inv[rd->pos[i]] = i;
    size_t a = 0;
    for (size_t r = 0; r < n; r++) {
        size_t d = rd->inv[r];
        size_t lo = 0, hi = rd->ns; /* is d a slave? (rd->slave ascending) */
        while (lo < hi) {
            size_t mid = lo + (hi - lo) / 2;
            if (rd->slave[mid] < d)
                lo = mid + 1;
            else
                hi = mid;
        }
        if (lo < rd->ns && rd->slave[lo] == d)
            rd->sband[a++] = d;
    }
    return CORE_OK;
}

/* Entry (i, j) (DOFs) of band matrix A in band order. */
static double band_get(const core_reduce *rd, const double *A, size_t i, size_t j)
{
    size_t pi = rd->pos[i], pj = rd->pos[j];
    if (pi > pj + rd->kd || pj > pi + rd->kd)
        return 0.0;
    return A[rd->kd + pi - pj + pj * rd->ldb];
}

/* Y = A X for band A and X, Y n x nm (original order, ld n): O(n kd nm). */
static void band_mult(const core_reduce *rd, const double *A, const double *X, double *Y)
{
    size_t n = rd->n, kd = rd->kd, ld = rd->ldb;
    memset(Y, 0, n * rd->nm * sizeof *Y);
    for (size_t j = 0; j < rd->nm; j++) {
        const double *x = X + j * n;
        double *y = Y + j * n;
        for (size_t c = 0; c < n; c++) {
            double xc = x[rd->inv[c]];
            if (xc == 0.0)
                continue;
            size_t r0 = c > kd ? c - kd : 0, r1 = c + kd < n ? c + kd + 1 : n;
            const double *col = A + kd - c + c * ld;
            for (size_t r = r0; r < r1; r++)
                y[rd->inv[r]] += col[r] * xc;
        }
    }
}

/* Ar = T^T A T for band A (y as scratch). */
static void project_band(core_reduce *rd, const double *A, double *Ar)
{
    int n = (int)rd->n, nm = (int)rd->nm;
    band_mult(rd, A, rd->t, rd->y);
    cblas_dgemm(CblasColMajor, CblasTrans, CblasNoTrans, nm, nm, n, 1.0, rd->t, n, rd->y, n, 0.0,
                Ar, nm);
}

/* z (ns x nm, band-ordered slaves) := K_ii^-1 z by the band factors. */
static core_code band_solve(core_reduce *rd, core_err *err)
{
    lapack_int info = LAPACKE_dgbtrs_work(
        LAPACK_COL_MAJOR, 'N', (lapack_int)rd->ns, (lapack_int)rd->kd, (lapack_int)rd->kd,
        (lapack_int)rd->nm, rd->kssb, (lapack_int)rd->ldlu, rd->ipiv_s, rd->z, (lapack_int)rd->ns);
    if (info != 0)
        return core_err_set(err, CORE_E_INTERNAL, "core_reduce_compute_model", "dgbtrs argument %d",
                            (int)-info);
    return CORE_OK;
}

core_code core_reduce_compute_model(core_reduce *rd,
                                    const core_model *model,
                                    double omega,
                                    core_reduce_method method,
                                    int iterations,
                                    core_err *err)
{
    static const char fn[] = "core_reduce_compute_model";
    size_t n = rd->n, nm = rd->nm, ns = rd->ns, kd;
    rd->have_t = 0;
    if (core_model_n_dof(model) != n)
        return core_err_set(err, CORE_E_DIM, fn, "the model has %zu DOFs, the reduction %zu",
                            core_model_n_dof(model), n);
    if (method != CORE_REDUCE_GUYAN && method != CORE_REDUCE_IRS)
        return core_err_set(err, CORE_E_INVALID, fn, "unknown reduction method %d", (int)method);
    if (method == CORE_REDUCE_IRS && iterations < 1)
        return core_err_set(err, CORE_E_INVALID, fn, "IRS needs at least one iteration (got %d)",
                            iterations);
    core_code rc = band_alloc(rd, model, err);
    if (rc != CORE_OK)
        return rc;
    kd = rd->kd;
    rc = core_model_assemble_band(model, omega, rd->mb, NULL, NULL, rd->kb, err);
    if (rc != CORE_OK)
        return rc;
    if (!finite_all(rd->mb, rd->ldb * n))
        return core_err_set(err, CORE_E_NONFINITE, "M", "the mass matrix is not finite");
    if (!finite_all(rd->kb, rd->ldb * n))
        return core_err_set(err, CORE_E_NONFINITE, "K", "the stiffness matrix is not finite");
    memset(rd->tg, 0, n * nm * sizeof(double));
    for (size_t j = 0; j < nm; j++)
        rd->tg[rd->master[j] + j * n] = 1.0;
    if (ns > 0) {
        size_t ldlu = rd->ldlu;
        memset(rd->kssb, 0, ldlu * ns * sizeof(double));
        for (size_t b = 0; b < ns; b++) {
            size_t a0 = b > kd ? b - kd : 0, a1 = b + kd < ns ? b + kd + 1 : ns;
            for (size_t a = a0; a < a1; a++)
                rd->kssb[2 * kd + a - b + b * ldlu] =
                    band_get(rd, rd->kb, rd->sband[a], rd->sband[b]);
        }
        for (size_t j = 0; j < nm; j++)
            for (size_t a = 0; a < ns; a++)
                rd->z[a + j * ns] = -band_get(rd, rd->kb, rd->sband[a], rd->master[j]);
        lapack_int info =
            LAPACKE_dgbtrf_work(LAPACK_COL_MAJOR, (lapack_int)ns, (lapack_int)ns, (lapack_int)kd,
                                (lapack_int)kd, rd->kssb, (lapack_int)ldlu, rd->ipiv_s);
        if (info > 0)
            return core_err_set(err, CORE_E_SINGULAR, fn,
                                "the slave stiffness K_ii is singular (pivot %d)", (int)info);
        if (info < 0)
            return core_err_set(err, CORE_E_INTERNAL, fn, "dgbtrf argument %d", (int)-info);
        if ((rc = band_solve(rd, err)) != CORE_OK)
            return rc;
        for (size_t j = 0; j < nm; j++)
            for (size_t a = 0; a < ns; a++)
                rd->tg[rd->sband[a] + j * n] = rd->z[a + j * ns];
    }
    memcpy(rd->t, rd->tg, n * nm * sizeof(double));
    int passes = (method == CORE_REDUCE_IRS && ns > 0) ? iterations : 0;
    lapack_int lnm = (lapack_int)nm;
    for (int it = 0; it < passes; it++) {
        project_band(rd, rd->mb, rd->mr);
        project_band(rd, rd->kb, rd->kr);
        /* X = M_j^-1 K_j */
        memcpy(rd->lu, rd->mr, nm * nm * sizeof(double));
        memcpy(rd->x, rd->kr, nm * nm * sizeof(double));
        lapack_int info = LAPACKE_dgetrf_work(LAPACK_COL_MAJOR, lnm, lnm, rd->lu, lnm, rd->ipiv_m);
        if (info > 0)
            return core_err_set(err, CORE_E_SINGULAR, fn,
                                "the reduced mass matrix is singular (IRS pass %d)", it + 1);
        if (info < 0)
            return core_err_set(err, CORE_E_INTERNAL, fn, "dgetrf argument %d", (int)-info);
        LAPACKE_dgetrs_work(LAPACK_COL_MAJOR, 'N', lnm, lnm, rd->lu, lnm, rd->ipiv_m, rd->x, lnm);
        /* W = M (T_j X); slave rows solved with K_ii */
        int in = (int)n, inm = (int)nm;
        cblas_dgemm(CblasColMajor, CblasNoTrans, CblasNoTrans, in, inm, inm, 1.0, rd->t, in, rd->x,
                    inm, 0.0, rd->y, in);
        band_mult(rd, rd->mb, rd->y, rd->w);
        for (size_t j = 0; j < nm; j++)
            for (size_t a = 0; a < ns; a++)
                rd->z[a + j * ns] = rd->w[rd->sband[a] + j * n];
        if ((rc = band_solve(rd, err)) != CORE_OK)
            return rc;
        memcpy(rd->t, rd->tg, n * nm * sizeof(double));
        for (size_t j = 0; j < nm; j++)
            for (size_t a = 0; a < ns; a++)
                rd->t[rd->sband[a] + j * n] += rd->z[a + j * ns];
    }
    project_band(rd, rd->mb, rd->mr);
    project_band(rd, rd->kb, rd->kr);
    if (!finite_all(rd->t, n * nm))
        return core_err_set(err, CORE_E_NONFINITE, fn, "the transformation is not finite");
    rd->have_t = 1;
    return CORE_OK;
}

core_code core_reduce_matrix(core_reduce *rd, const double *A, double *Ar, core_err *err)
{
    if (!rd->have_t)
        return core_err_set(err, CORE_E_INVALID, __func__, "no transformation computed yet");
    if (!finite_all(A, rd->n * rd->n))
        return core_err_set(err, CORE_E_NONFINITE, __func__, "the matrix to reduce is not finite");
    project(rd, A, Ar);
    return CORE_OK;
}

core_code core_reduce_vector(const core_reduce *rd, const double *f, double *fr, core_err *err)
{
    if (!rd->have_t)
        return core_err_set(err, CORE_E_INVALID, __func__, "no transformation computed yet");
    cblas_dgemv(CblasColMajor, CblasTrans, (int)rd->n, (int)rd->nm, 1.0, rd->t, (int)rd->n, f, 1,
                0.0, fr, 1);
    return CORE_OK;
}

/* core_reduce_assemble (dense scratch) and core_reduce_assemble_band (scratch NULL: band
 * storage held by rd). */
static core_code assemble_impl(core_reduce *rd,
                               const core_model *model,
                               double omega,
                               double *scratch,
                               double *const out[4],
                               const char *fn,
                               core_err *err)
{
    if (!rd->have_t)
        return core_err_set(err, CORE_E_INVALID, fn, "no transformation computed yet");
    if (core_model_n_dof(model) != rd->n)
        return core_err_set(err, CORE_E_DIM, fn, "the model has %zu DOFs, the reduction %zu",
                            core_model_n_dof(model), rd->n);
    core_code rc = scratch ? CORE_OK : band_alloc(rd, model, err);
    if (rc != CORE_OK)
        return rc;
    double *a = scratch ? scratch : rd->ab;
    for (int k = 0; k < 4; k++) {
        if (!out[k])
            continue;
        double *s[4] = {k == 0 ? a : NULL, k == 1 ? a : NULL, k == 2 ? a : NULL, k == 3 ? a : NULL};
        rc = scratch ? core_model_assemble(model, omega, s[0], s[1], s[2], s[3], err)
                     : core_model_assemble_band(model, omega, s[0], s[1], s[2], s[3], err);
        if (rc != CORE_OK)
            return rc;
        if (!scratch && !finite_all(a, rd->ldb * rd->n))
            return core_err_set(err, CORE_E_NONFINITE, fn, "the matrix to reduce is not finite");
        if (scratch)
            project(rd, a, out[k]);
        else
            project_band(rd, a, out[k]);
    }
    return CORE_OK;
}

core_code core_reduce_assemble(core_reduce *rd,
                               const core_model *model,
                               double omega,
                               double *scratch,
                               double *Mr,
                               double *Cr,
                               double *Gr,
                               double *Kr,
                               core_err *err)
{
    double *const out[4] = {Mr, Cr, Gr, Kr};
    if (!scratch && rd->n <= CORE_REDUCE_DENSE_MAX_DOF && !rd->scr &&
        !(rd->scr = core_malloc(rd->n * rd->n * sizeof *rd->scr)))
        return core_err_set(err, CORE_E_NOMEM, __func__, "out of memory");
    if (!scratch && rd->n <= CORE_REDUCE_DENSE_MAX_DOF)
        scratch = rd->scr;
    return assemble_impl(rd, model, omega, scratch, out, __func__, err);
}

core_code core_reduce_assemble_band(core_reduce *rd,
                                    const core_model *model,
                                    double omega,
                                    double *Mr,
                                    double *Cr,
                                    double *Gr,
                                    double *Kr,
                                    core_err *err)
{
    double *const out[4] = {Mr, Cr, Gr, Kr};
    return assemble_impl(rd, model, omega, NULL, out, __func__, err);
}

core_code core_reduce_compute_auto(core_reduce *rd,
                                   const core_model *model,
                                   double omega,
                                   core_reduce_method method,
                                   int iterations,
                                   core_err *err)
{
    size_t n = rd->n;
    if (n > CORE_REDUCE_DENSE_MAX_DOF)
        return core_reduce_compute_model(rd, model, omega, method, iterations, err);
    if (core_model_n_dof(model) != n)
        return core_err_set(err, CORE_E_DIM, __func__, "the model has %zu DOFs, the reduction %zu",
                            core_model_n_dof(model), n);
    double *M = core_malloc(n * n * sizeof *M), *K = core_malloc(n * n * sizeof *K);
    core_code rc = !M || !K ? core_err_set(err, CORE_E_NOMEM, __func__, "out of memory")
                            : core_model_assemble(model, omega, M, NULL, NULL, K, err);
    if (rc == CORE_OK)
        rc = core_reduce_compute(rd, M, K, method, iterations, err);
    core_free(M);
    core_free(K);
    return rc;
}

core_code core_reduce_masters_default(const core_model *model, unsigned char *mask, core_err *err)
{
    size_t n = core_model_n_dof(model), nn = core_model_n_nodes(model);
    memset(mask, 0, n);
    const core_unit *u = core_model_unit(model);
    size_t cnt = 0;
    for (size_t b = 0; b < u->n_bodies; b++) {
        size_t node = core_model_body_node(model, b);
        if (node < nn) {
            for (int d = 0; d < CORE_DOF_PER_NODE; d++)
                mask[core_dof(node, d)] = 1;
            cnt++;
        }
    }
    size_t tn = core_model_turbine_node(model);
    if (tn < nn) {
        for (int d = 0; d < CORE_DOF_PER_NODE; d++)
            mask[core_dof(tn, d)] = 1;
        cnt++;
    }
    if (!cnt)
        return core_err_set(err, CORE_E_DIM, __func__,
                            "the unit has no rigid body or turbine to keep as masters");
    return CORE_OK;
}

core_code core_reduce_masters_nodes(
    const core_model *model, size_t n_list, const size_t *nodes, unsigned char *mask, core_err *err)
{
    size_t n = core_model_n_dof(model), nn = core_model_n_nodes(model);
    memset(mask, 0, n);
    if (n_list == 0)
        return core_err_set(err, CORE_E_DIM, __func__, "empty master node list");
    for (size_t k = 0; k < n_list; k++) {
        if (nodes[k] >= nn)
            return core_err_set(err, CORE_E_DIM, __func__, "master node %zu out of range (%zu)",
                                nodes[k], nn);
        for (int d = 0; d < CORE_DOF_PER_NODE; d++)
            mask[core_dof(nodes[k], d)] = 1;
    }
    return CORE_OK;
}

core_code core_reduce_masters_dofs(
    size_t n_dof, size_t n_list, const size_t *dofs, unsigned char *mask, core_err *err)
{
    memset(mask, 0, n_dof);
    if (n_list == 0)
        return core_err_set(err, CORE_E_DIM, __func__, "empty master DOF list");
    for (size_t k = 0; k < n_list; k++) {
        if (dofs[k] >= n_dof)
            return core_err_set(err, CORE_E_DIM, __func__, "master DOF %zu out of range (%zu)",
                                dofs[k], n_dof);
        mask[dofs[k]] = 1;
    }
    return CORE_OK;
}
