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
    rd->kss = core_malloc(ns * ns * sizeof *rd->kss);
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
    if (!rd->master || !rd->slave || !rd->kss || !rd->ipiv_s || !rd->tg || !rd->t || !rd->y ||
        !rd->w || !rd->mr || !rd->kr || !rd->x || !rd->lu || !rd->ipiv_m || !rd->z) {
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
    if (!rd->have_t)
        return core_err_set(err, CORE_E_INVALID, __func__, "no transformation computed yet");
    if (core_model_n_dof(model) != rd->n)
        return core_err_set(err, CORE_E_DIM, __func__, "the model has %zu DOFs, the reduction %zu",
                            core_model_n_dof(model), rd->n);
    double *out[4] = {Mr, Cr, Gr, Kr};
    for (int k = 0; k < 4; k++) {
        if (!out[k])
            continue;
        core_code rc =
            core_model_assemble(model, omega, k == 0 ? scratch : NULL, k == 1 ? scratch : NULL,
                                k == 2 ? scratch : NULL, k == 3 ? scratch : NULL, err);
        if (rc != CORE_OK)
            return rc;
        project(rd, scratch, out[k]);
    }
    return CORE_OK;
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
