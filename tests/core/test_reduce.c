/* tests/core/test_reduce.c — Guyan / IRS / iterated IRS (core/reduce.c): docs/benchmarks.md §6's
 * 3-DOF chain table, Guyan on massless DOFs against the full singular pencil (LAPACK dggev)
 * and against exact condensation (core/condense.c), master selection, error paths. */
#include <lapacke.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "core/condense.h"
#include "core/eig.h"
#include "core/fe.h"
#include "core/mem.h"
#include "core/reduce.h"
#include "tests/t.h"

static const double PI = 3.14159265358979323846;

/* docs/benchmarks.md §6: fixed-free chain, unit masses and springs. */
static const double CHAIN_M[9] = {1, 0, 0, 0, 1, 0, 0, 0, 1};
static const double CHAIN_K[9] = {2, -1, 0, -1, 2, -1, 0, -1, 1};

/* Eigenvalues (ascending) of the reduced pencil (K_R, M_R) of size 1 or 2, in closed form. */
static void reduced_eigs(const core_reduce *rd, double *lam)
{
    const double *m = core_reduce_mass(rd), *k = core_reduce_stiffness(rd);
    size_t nm = core_reduce_n_master(rd);
    if (nm == 1) {
        lam[0] = k[0] / m[0];
        return;
    }
    /* det(K - l M) = a l^2 + b l + c for symmetric 2x2 K, M. */
    double a = m[0] * m[3] - m[1] * m[1];
    double b = -(k[0] * m[3] + k[3] * m[0] - 2 * k[1] * m[1]);
    double c = k[0] * k[3] - k[1] * k[1];
    double d = sqrt(b * b - 4 * a * c);
    lam[0] = (-b - d) / (2 * a);
    lam[1] = (-b + d) / (2 * a);
}

static void
chain_case(size_t n_list, const size_t *dofs, core_reduce_method meth, int it, const double *want)
{
    unsigned char mask[3];
    core_reduce *rd = NULL;
    core_err err;
    core_err_clear(&err);
    T_CHECK_EQ(core_reduce_masters_dofs(3, n_list, dofs, mask, &err), CORE_OK);
    T_CHECK_EQ(core_reduce_create(3, mask, &rd, &err), CORE_OK);
    if (!rd)
        return;
    T_CHECK_EQ(core_reduce_compute(rd, CHAIN_M, CHAIN_K, meth, it, &err), CORE_OK);
    double lam[2];
    reduced_eigs(rd, lam);
    for (size_t j = 0; j < n_list; j++)
        T_CHECK_ABS(lam[j], want[j], 6e-9); /* table values carry 8 decimals */
    /* master rows of T are the identity for every method */
    const double *T = core_reduce_transform(rd);
    for (size_t j = 0; j < n_list; j++)
        for (size_t i = 0; i < n_list; i++)
            T_CHECK_ABS(T[dofs[i] + j * 3], i == j ? 1.0 : 0.0, 1e-15);
    core_reduce_destroy(rd);
}

T_TEST(reduce_chain_benchmark_tip)
{
    size_t m3[1] = {2}; /* DOF 3 (1-based) */
    double g[1] = {3.0 / 14.0}, irs[1] = {0.19830028}, i2[1] = {0.19807064}, i5[1] = {0.19806226};
    chain_case(1, m3, CORE_REDUCE_GUYAN, 0, g);
    chain_case(1, m3, CORE_REDUCE_IRS, 1, irs);
    chain_case(1, m3, CORE_REDUCE_IRS, 2, i2);
    chain_case(1, m3, CORE_REDUCE_IRS, 5, i5);
    /* converged: the exact lowest eigenvalue 2 - 2 cos(pi / 7) */
    double ex[1] = {2 - 2 * cos(PI / 7)};
    chain_case(1, m3, CORE_REDUCE_IRS, 60, ex);
}

T_TEST(reduce_chain_benchmark_two_masters)
{
    size_t m13[2] = {0, 2}; /* DOFs 1 and 3 */
    double g[2] = {0.20466635, 1.62866698}, irs[2] = {0.19808879, 1.57240301};
    double i2[2] = {0.19806266, 1.55957112}, i5[2] = {0.19806226, 1.55506195};
    chain_case(2, m13, CORE_REDUCE_GUYAN, 0, g);
    chain_case(2, m13, CORE_REDUCE_IRS, 1, irs);
    chain_case(2, m13, CORE_REDUCE_IRS, 2, i2);
    chain_case(2, m13, CORE_REDUCE_IRS, 5, i5);
    double ex[2] = {2 - 2 * cos(PI / 7), 2 - 2 * cos(3 * PI / 7)};
    chain_case(2, m13, CORE_REDUCE_IRS, 200, ex);
}

/* MODEL §2's generator unit: two massless E-B sections, a rigid body at the hub, bearings at
 * both ends (paper B data as in tests/core/test_condense.c). */
static core_model *hub_model(void)
{
    static const double E = 2.0e11, Iw = 0.0201, L = 6.5, alpha = 0.385;
    double d = pow(64.0 * Iw / PI, 0.25);
    core_section s[2] = {{alpha * L, d, 0.0, E, E / 2.6, 0.0, 2},
                         {(1.0 - alpha) * L, d, 0.0, E, E / 2.6, 0.0, 3}};
    core_rigid_body rb;
    memset(&rb, 0, sizeof rb);
    strcpy(rb.name, "generator");
    rb.z = alpha * L;
    rb.mass = 336000.0;
    rb.jp = 5.3e6;
    rb.jt = 3.3e6;
    core_bearing br[2];
    memset(br, 0, sizeof br);
    strcpy(br[0].name, "upper");
    br[0].coef.k[0][0] = br[0].coef.k[1][1] = 7.0e8;
    strcpy(br[1].name, "lower");
    br[1].z = L;
    br[1].coef.k[0][0] = br[1].coef.k[1][1] = 4.85e8;
    core_unit u;
    memset(&u, 0, sizeof u);
    u.theory = CORE_THEORY_EULER_BERNOULLI;
    u.sections = s;
    u.n_sections = 2;
    u.bodies = &rb;
    u.n_bodies = 1;
    u.bearings = br;
    u.n_bearings = 2;
    core_model *m = NULL;
    if (core_model_create(&u, &m, NULL) != CORE_OK)
        return NULL;
    return m;
}

static int cmp_dbl(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

T_TEST(reduce_guyan_massless_exact)
{
    core_model *m = hub_model();
    T_CHECK(m != NULL);
    if (!m)
        return;
    size_t n = core_model_n_dof(m);
    double *M = core_malloc(n * n * sizeof *M), *K = core_malloc(n * n * sizeof *K);
    double *A = core_malloc(n * n * sizeof *A), *B = core_malloc(n * n * sizeof *B);
    double *ar = core_malloc(n * sizeof *ar), *ai = core_malloc(n * sizeof *ai),
           *be = core_malloc(n * sizeof *be);
    unsigned char *mask = core_malloc(n), *slave = core_malloc(n);
    core_err err;
    core_err_clear(&err);
    core_reduce *rd = NULL;
    core_condense *cd = NULL;
    T_CHECK_EQ(core_model_assemble(m, 0.0, M, NULL, NULL, K, &err), CORE_OK);
    /* default masters = the rigid body's node = exactly the DOFs with mass */
    T_CHECK_EQ(core_reduce_masters_default(m, mask, &err), CORE_OK);
    T_CHECK_EQ(core_model_massless_dofs(m, slave), n - 4);
    for (size_t i = 0; i < n; i++)
        T_CHECK_EQ(mask[i], !slave[i]);
    T_CHECK_EQ(core_reduce_create(n, mask, &rd, &err), CORE_OK);
    T_CHECK_EQ(core_reduce_compute(rd, M, K, CORE_REDUCE_GUYAN, 0, &err), CORE_OK);
    /* Against exact condensation. */
    double kc[16];
    T_CHECK_EQ(core_condense_create(n, slave, &cd, &err), CORE_OK);
    T_CHECK_EQ(core_condense_stiffness(cd, K, kc, &err), CORE_OK);
    const double *kr = core_reduce_stiffness(rd);
    for (int i = 0; i < 16; i++)
        T_CHECK_ABS(kr[i], kc[i], 1e-9 * fabs(kc[0]));
    /* Full singular pencil K v = w^2 M v with dggev: finite roots = reduced roots. */
    memcpy(A, K, n * n * sizeof *A);
    memcpy(B, M, n * n * sizeof *B);
    double dummy[1];
    lapack_int info = LAPACKE_dggev(LAPACK_COL_MAJOR, 'N', 'N', (lapack_int)n, A, (lapack_int)n, B,
                                    (lapack_int)n, ar, ai, be, dummy, 1, dummy, 1);
    T_CHECK_EQ(info, 0);
    double fin[64];
    size_t nf = 0;
    for (size_t i = 0; i < n; i++)
        if (fabs(be[i]) > 1e-12 * fabs(ar[i]) && nf < 64)
            fin[nf++] = ar[i] / be[i];
    T_CHECK_EQ(nf, 4);
    qsort(fin, nf, sizeof fin[0], cmp_dbl);
    /* Reduced 4x4: M_R diagonal (no mass coupling), K_R in two 2x2 blocks -> closed form via
     * dsygv on copies. */
    double mr[16], krr[16], w[4];
    memcpy(mr, core_reduce_mass(rd), sizeof mr);
    memcpy(krr, kr, sizeof krr);
    info = LAPACKE_dsygv(LAPACK_COL_MAJOR, 1, 'N', 'U', 4, krr, 4, mr, 4, w);
    T_CHECK_EQ(info, 0);
    for (size_t i = 0; i < 4 && i < nf; i++)
        T_CHECK_REL(w[i], fin[i], 1e-8);
    /* Forces: T^T f of a unit load on a slave equals the static transfer. */
    double *f = core_calloc(n, sizeof *f), fr[4];
    if (f) {
        f[core_dof(1, CORE_DOF_X)] = 2.385;
        T_CHECK_EQ(core_reduce_vector(rd, f, fr, &err), CORE_OK);
        const double *T = core_reduce_transform(rd);
        T_CHECK_REL(fr[0], 2.385 * T[core_dof(1, CORE_DOF_X)], 1e-15);
        core_free(f);
    }
    core_condense_destroy(cd);
    core_reduce_destroy(rd);
    core_free(slave);
    core_free(mask);
    core_free(be);
    core_free(ai);
    core_free(ar);
    core_free(B);
    core_free(A);
    core_free(K);
    core_free(M);
    core_model_destroy(m);
}

T_TEST(reduce_masters_and_errors)
{
    core_err err;
    core_err_clear(&err);
    unsigned char mask[3] = {0, 0, 0};
    core_reduce *rd = NULL;
    T_CHECK_EQ(core_reduce_create(3, mask, &rd, &err), CORE_E_DIM); /* no master */
    T_CHECK_EQ(core_reduce_create(0, mask, &rd, NULL), CORE_E_DIM);
    size_t bad[1] = {3};
    T_CHECK_EQ(core_reduce_masters_dofs(3, 1, bad, mask, NULL), CORE_E_DIM);
    T_CHECK_EQ(core_reduce_masters_dofs(3, 0, bad, mask, NULL), CORE_E_DIM);
    size_t one[1] = {1};
    T_CHECK_EQ(core_reduce_masters_dofs(3, 1, one, mask, NULL), CORE_OK);
    T_CHECK_EQ(core_reduce_create(3, mask, &rd, NULL), CORE_OK);
    if (!rd)
        return;
    T_CHECK_EQ(core_reduce_n(rd), 3);
    T_CHECK_EQ(core_reduce_master(rd, 0), 1);
    double A[9], Ar[1], f[3] = {1, 2, 3};
    T_CHECK_EQ(core_reduce_matrix(rd, CHAIN_K, Ar, NULL), CORE_E_INVALID); /* before compute */
    T_CHECK_EQ(core_reduce_vector(rd, f, Ar, NULL), CORE_E_INVALID);
    T_CHECK(core_reduce_transform(rd) == NULL);
    T_CHECK_EQ(core_reduce_compute(rd, CHAIN_M, CHAIN_K, (core_reduce_method)7, 1, NULL),
               CORE_E_INVALID);
    T_CHECK_EQ(core_reduce_compute(rd, CHAIN_M, CHAIN_K, CORE_REDUCE_IRS, 0, NULL), CORE_E_INVALID);
    memcpy(A, CHAIN_K, sizeof A);
    A[4] = NAN;
    T_CHECK_EQ(core_reduce_compute(rd, CHAIN_M, A, CORE_REDUCE_GUYAN, 0, NULL), CORE_E_NONFINITE);
    T_CHECK_EQ(core_reduce_compute(rd, A, CHAIN_K, CORE_REDUCE_GUYAN, 0, NULL), CORE_E_NONFINITE);
    /* K_ii singular: slaves 0 and 2 decoupled and one of them unsupported. */
    double Ks[9] = {0, 0, 0, 0, 2, 0, 0, 0, 1};
    T_CHECK_EQ(core_reduce_compute(rd, CHAIN_M, Ks, CORE_REDUCE_GUYAN, 0, NULL), CORE_E_SINGULAR);
    /* reduced mass singular for IRS: no mass at all */
    double Mz[9] = {0, 0, 0, 0, 0, 0, 0, 0, 0};
    T_CHECK_EQ(core_reduce_compute(rd, Mz, CHAIN_K, CORE_REDUCE_IRS, 1, NULL), CORE_E_SINGULAR);
    T_CHECK_EQ(core_reduce_compute(rd, CHAIN_M, CHAIN_K, CORE_REDUCE_GUYAN, 0, NULL), CORE_OK);
    T_CHECK_EQ(core_reduce_matrix(rd, A, Ar, NULL), CORE_E_NONFINITE);
    T_CHECK_EQ(core_reduce_matrix(rd, CHAIN_M, Ar, NULL), CORE_OK);
    /* masters {2}: T = [1/2, 1, 1/2 + ...]: Guyan mass of the middle DOF of the chain */
    double t0 = 0.5, t2 = 1.0; /* slave rows -K_ii^-1 K_ie for K_ii = diag(2, 1), K_ie = -1 */
    T_CHECK_REL(Ar[0], 1 + t0 * t0 + t2 * t2, 1e-15);
    core_model *hm = hub_model();
    if (hm) {
        double sc[9], mr1[1];
        T_CHECK_EQ(core_reduce_assemble(rd, hm, 10.0, sc, mr1, NULL, NULL, NULL, NULL), CORE_E_DIM);
        core_model_destroy(hm);
    }
    core_reduce *rd_big = NULL;
    T_CHECK_EQ(core_reduce_create((size_t)1 << 40, mask, &rd_big, NULL), CORE_E_LIMIT);
    T_CHECK_STR(core_reduce_method_name(CORE_REDUCE_IRS), "irs");
    T_CHECK_STR(core_reduce_method_name(CORE_REDUCE_GUYAN), "guyan");
    core_reduce_destroy(rd);
    core_reduce_destroy(NULL);
    /* model-level master lists */
    core_model *m = hub_model();
    if (m) {
        size_t n = core_model_n_dof(m);
        unsigned char *mk = core_malloc(n);
        size_t nodes[2] = {0, 99};
        T_CHECK_EQ(core_reduce_masters_nodes(m, 2, nodes, mk, NULL), CORE_E_DIM);
        T_CHECK_EQ(core_reduce_masters_nodes(m, 0, nodes, mk, NULL), CORE_E_DIM);
        T_CHECK_EQ(core_reduce_masters_nodes(m, 1, nodes, mk, NULL), CORE_OK);
        size_t c = 0;
        for (size_t i = 0; i < n; i++)
            c += mk[i];
        T_CHECK_EQ(c, 4);
        T_CHECK_EQ(mk[core_dof(0, CORE_DOF_RY)], 1);
        core_free(mk);
        core_model_destroy(m);
    }
    /* OOM on each allocation in turn */
    unsigned char mm[3] = {1, 0, 1};
    for (long k = 1; k < 40; k++) {
        core_fault_arm(k);
        rd = NULL;
        core_code rc = core_reduce_create(3, mm, &rd, NULL);
        int hit = core_fault_hit();
        core_fault_arm(0);
        if (!hit) {
            T_CHECK_EQ(rc, CORE_OK);
            core_reduce_destroy(rd);
            break;
        }
        T_CHECK_EQ(rc, CORE_E_NOMEM);
        T_CHECK(rd == NULL);
    }
}

/* Guyan on the massless DOFs is exact also with spin: the damped modes of the reduced system
 * (core_reduce_assemble + core_eig_modes_matrices) equal those of the full model
 * (core_eig_modes, which treats the singular mass matrix itself, MODEL §2-3). */
T_TEST(reduce_guyan_massless_modes_with_spin)
{
    core_model *m = hub_model();
    T_CHECK(m != NULL);
    if (!m)
        return;
    size_t n = core_model_n_dof(m);
    double *M = core_malloc(n * n * sizeof *M), *K = core_malloc(n * n * sizeof *K);
    unsigned char *mask = core_malloc(n);
    core_err err;
    core_err_clear(&err);
    core_reduce *rd = NULL;
    core_eig_ws *wf = core_eig_ws_create(m, &err), *wr = core_eig_ws_create_n(4, &err);
    core_modes *mf = core_modes_create(n, n / 4, 4, &err), *mr = core_modes_create(4, 1, 4, &err);
    double Mr[16], Cr[16], Gr[16], Kr[16];
    if (!M || !K || !mask || !wf || !wr || !mf || !mr)
        goto done;
    T_CHECK_EQ(core_model_assemble(m, 0.0, M, NULL, NULL, K, &err), CORE_OK);
    T_CHECK_EQ(core_reduce_masters_default(m, mask, &err), CORE_OK);
    T_CHECK_EQ(core_reduce_create(n, mask, &rd, &err), CORE_OK);
    if (!rd)
        goto done;
    T_CHECK_EQ(core_reduce_assemble(rd, m, 31.4, M, Mr, Cr, Gr, Kr, NULL), CORE_E_INVALID);
    T_CHECK_EQ(core_reduce_compute(rd, M, K, CORE_REDUCE_GUYAN, 0, &err), CORE_OK);
    double omega = 31.4; /* rad/s, ~300 rpm */
    T_CHECK_EQ(core_reduce_assemble(rd, m, omega, M, Mr, Cr, Gr, Kr, &err), CORE_OK);
    T_CHECK_EQ(core_eig_modes(m, omega, wf, mf, &err), CORE_OK);
    T_CHECK_EQ(core_eig_modes_matrices(4, Mr, Cr, Gr, Kr, omega, wr, mr, &err), CORE_OK);
    T_CHECK_EQ(mr->n_modes, mf->n_modes);
    for (size_t i = 0; i < mr->n_modes && i < mf->n_modes; i++) {
        T_CHECK_REL(mr->modes[i].wd, mf->modes[i].wd, 1e-8);
        T_CHECK_EQ(mr->modes[i].whirl, mf->modes[i].whirl);
    }
    /* the gyroscopic split is there: forward and backward tilting differ */
    T_CHECK(mr->n_modes == 4 && fabs(mr->modes[3].wd - mr->modes[2].wd) > 1e-3);
done:
    core_modes_destroy(mr);
    core_modes_destroy(mf);
    core_eig_ws_destroy(wr);
    core_eig_ws_destroy(wf);
    core_reduce_destroy(rd);
    core_free(mask);
    core_free(K);
    core_free(M);
    core_model_destroy(m);
}
