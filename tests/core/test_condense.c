/* tests/core/test_condense.c — exact static condensation (core/condense.c): MODEL §2's 4-DOF
 * flexibility identity and docs/benchmarks.md §6's Guyan values. */
#include <math.h>
#include <string.h>

#include "core/condense.h"
#include "core/fe.h"
#include "core/mem.h"
#include "tests/t.h"

static const double PI = 3.14159265358979323846;

/* MODEL §2: two massless Euler-Bernoulli sections, a rigid body at z = alpha L, bearings k1
 * at 0 and k2 at L. Paper B's 70 MW data (seed Table 1 of paper B: E = 2.0e11 Pa,
 * I = 0.0201 m^4, L = 6.5 m, k1 = 7e8 N/m, mass 336000 kg, Jp 5.3e6, Jt 3.3e6 kg m^2); k2 is
 * taken as 4.85e8 N/m instead of 7e8 so that the bearing part of B does not vanish. */
static void check_flexibility(double alpha)
{
    const double E = 2.0e11, Iw = 0.0201, L = 6.5, k1 = 7.0e8, k2 = 4.85e8;
    double d = pow(64.0 * Iw / PI, 0.25); /* solid shaft with I = 0.0201 m^4 */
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
    br[0].coef.k[0][0] = br[0].coef.k[1][1] = k1;
    strcpy(br[1].name, "lower");
    br[1].z = L;
    br[1].coef.k[0][0] = br[1].coef.k[1][1] = k2;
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
    core_err err;
    core_err_clear(&err);
    T_CHECK_EQ(core_model_create(&u, &m, &err), CORE_OK);
    if (!m)
        return;
    size_t n = core_model_n_dof(m), hub = core_model_body_node(m, 0);
    T_CHECK_EQ(n, 24);
    T_CHECK_EQ(hub, 2);
    double K[24 * 24], Kr[16];
    T_CHECK_EQ(core_model_assemble(m, 0.0, NULL, NULL, NULL, K, &err), CORE_OK);
    /* The slaves (everything but the hub) are exactly the massless DOFs here. */
    unsigned char slave[24];
    T_CHECK_EQ(core_model_massless_dofs(m, slave), 20);
    for (int dd = 0; dd < 4; dd++)
        T_CHECK_EQ(slave[core_dof(hub, dd)], 0);
    core_condense *cd = NULL;
    T_CHECK_EQ(core_condense_create(n, slave, &cd, &err), CORE_OK);
    if (!cd) {
        core_model_destroy(m);
        return;
    }
    T_CHECK_EQ(core_condense_n_master(cd), 4);
    T_CHECK_EQ(core_condense_master(cd, 0), core_dof(hub, CORE_DOF_X));
    T_CHECK_EQ(core_condense_stiffness(cd, K, Kr, &err), CORE_OK);
    /* Closed-form flexibility (MODEL §2), a = alpha, b = 1 - alpha. */
    double a = alpha, b = 1.0 - alpha, EI = E * Iw;
    double A = L * L * L * a * a * b * b / (3 * EI) + a * a / k2 + b * b / k1;
    double B = L * L * a * b * (a - b) / (3 * EI) - (a / k2 - b / k1) / L;
    double C = L * (1 - 3 * a * b) / (3 * EI) + (1 / k1 + 1 / k2) / (L * L);
    /* Inverse of [[A,0,0,-B],[0,A,B,0],[0,B,C,0],[-B,0,0,C]]: two 2x2 blocks, det A C - B^2. */
    double D = A * C - B * B;
    double want[4][4] = {
        {C / D, 0, 0, B / D}, {0, C / D, -B / D, 0}, {0, -B / D, A / D, 0}, {B / D, 0, 0, A / D}};
    double scale = sqrt(want[0][0] * want[2][2]);
    for (int i = 0; i < 4; i++)
        for (int j = 0; j < 4; j++) {
            if (want[i][j] != 0.0)
                T_CHECK_REL(Kr[i + 4 * j], want[i][j], 1e-9);
            else
                T_CHECK_ABS(Kr[i + 4 * j], 0.0, 1e-12 * scale);
        }
    /* T^T K T reproduces K_r. */
    double Kt[16];
    T_CHECK_EQ(core_condense_apply(cd, K, Kt, &err), CORE_OK);
    for (int i = 0; i < 16; i++)
        T_CHECK_ABS(Kt[i], Kr[i], 1e-9 * scale);
    core_condense_destroy(cd);
    core_model_destroy(m);
}

T_TEST(condense_flexibility_identity_alpha_05)
{
    check_flexibility(0.5);
}

T_TEST(condense_flexibility_identity_alpha_07)
{
    check_flexibility(0.7);
}

/* Roots of det(K - lambda M) = 0 for 2 x 2 column-major K, M (symmetric). */
static void eig2(const double *K, const double *M, double *l1, double *l2)
{
    double a = M[0] * M[3] - M[1] * M[2];
    double b = -(K[0] * M[3] + K[3] * M[0] - K[1] * M[2] - K[2] * M[1]);
    double c = K[0] * K[3] - K[1] * K[2];
    double disc = sqrt(b * b - 4 * a * c);
    *l1 = (-b - disc) / (2 * a);
    *l2 = (-b + disc) / (2 * a);
}

T_TEST(condense_guyan_chain)
{
    /* docs/benchmarks.md §6: M = I, K = [[2,-1,0],[-1,2,-1],[0,-1,1]]. */
    const double K[9] = {2, -1, 0, -1, 2, -1, 0, -1, 1};
    const double M[9] = {1, 0, 0, 0, 1, 0, 0, 0, 1};
    core_condense *cd = NULL;
    unsigned char tip[3] = {1, 1, 0};
    T_CHECK_EQ(core_condense_create(3, tip, &cd, NULL), CORE_OK);
    if (!cd)
        return;
    T_CHECK(core_condense_transform(cd) == NULL);
    double kr, mr;
    T_CHECK_EQ(core_condense_apply(cd, M, &mr, NULL), CORE_E_INVALID);
    T_CHECK_EQ(core_condense_stiffness(cd, K, &kr, NULL), CORE_OK);
    T_CHECK_EQ(core_condense_apply(cd, M, &mr, NULL), CORE_OK);
    /* K_r = 1/3, T = [1/3, 2/3, 1], M_r = 14/9 -> omega^2 = 3/14 = 0.21428571. */
    T_CHECK_REL(kr, 1.0 / 3.0, 1e-15);
    const double *T = core_condense_transform(cd);
    T_CHECK_REL(T[0], 1.0 / 3.0, 1e-15);
    T_CHECK_REL(T[1], 2.0 / 3.0, 1e-15);
    T_CHECK_EQ(T[2] == 1.0, 1);
    T_CHECK_REL(kr / mr, 3.0 / 14.0, 1e-14);
    core_condense_destroy(cd);

    unsigned char mid[3] = {0, 1, 0};
    T_CHECK_EQ(core_condense_create(3, mid, &cd, NULL), CORE_OK);
    if (!cd)
        return;
    double K2[4], M2[4], l1, l2;
    T_CHECK_EQ(core_condense_stiffness(cd, K, K2, NULL), CORE_OK);
    T_CHECK_EQ(core_condense_apply(cd, M, M2, NULL), CORE_OK);
    eig2(K2, M2, &l1, &l2);
    T_CHECK_ABS(l1, 0.20466635, 1e-8);
    T_CHECK_ABS(l2, 1.62866698, 1e-8);
    core_condense_destroy(cd);
}

T_TEST(condense_nonsymmetric_and_empty_slave_set)
{
    /* Non-symmetric K (cross-coupled bearings): K_r = K_mm - K_ms K_ss^-1 K_sm by hand.
     * K = [[4, 1.5], [-0.5, 2]] with slave DOF 1: K_r = 4 - 1.5 * (-0.5) / 2 = 4.375. */
    const double K[4] = {4, -0.5, 1.5, 2};
    unsigned char sl[2] = {0, 1};
    core_condense *cd = NULL;
    T_CHECK_EQ(core_condense_create(2, sl, &cd, NULL), CORE_OK);
    if (!cd)
        return;
    double kr, kt;
    T_CHECK_EQ(core_condense_stiffness(cd, K, &kr, NULL), CORE_OK);
    T_CHECK_REL(kr, 4.375, 1e-15);
    T_CHECK_EQ(core_condense_apply(cd, K, &kt, NULL), CORE_OK);
    T_CHECK_REL(kt, 4.375, 1e-15);
    core_condense_destroy(cd);
    /* No slaves: K_r = K, T = I. */
    unsigned char none[2] = {0, 0};
    double kk[4];
    T_CHECK_EQ(core_condense_create(2, none, &cd, NULL), CORE_OK);
    if (!cd)
        return;
    T_CHECK_EQ(core_condense_stiffness(cd, K, kk, NULL), CORE_OK);
    T_CHECK_EQ(memcmp(kk, K, sizeof kk), 0);
    core_condense_destroy(cd);
}

T_TEST(condense_error_paths)
{
    core_condense *cd = NULL;
    unsigned char all[3] = {1, 1, 1};
    core_err err;
    core_err_clear(&err);
    T_CHECK_EQ(core_condense_create(3, all, &cd, &err), CORE_E_DIM);
    T_CHECK(cd == NULL);
    T_CHECK_EQ(core_condense_create(0, all, &cd, NULL), CORE_E_DIM);
    T_CHECK_EQ(core_condense_create((size_t)1 << 40, all, &cd, NULL), CORE_E_LIMIT);
    /* Singular slave block: the slave DOF has no stiffness. */
    const double K[4] = {3, 0, 0, 0};
    unsigned char sl[2] = {0, 1};
    T_CHECK_EQ(core_condense_create(2, sl, &cd, NULL), CORE_OK);
    if (!cd)
        return;
    double kr;
    T_CHECK_EQ(core_condense_stiffness(cd, K, &kr, NULL), CORE_E_SINGULAR);
    T_CHECK(core_condense_transform(cd) == NULL);
    const double Kn[4] = {3, 0, 0, NAN};
    T_CHECK_EQ(core_condense_stiffness(cd, Kn, &kr, NULL), CORE_E_NONFINITE);
    const double Kg[4] = {3, 1, 1, 2};
    T_CHECK_EQ(core_condense_stiffness(cd, Kg, &kr, NULL), CORE_OK);
    T_CHECK_EQ(core_condense_apply(cd, Kn, &kr, NULL), CORE_E_NONFINITE);
    core_condense_destroy(cd);
    core_condense_destroy(NULL);
    /* Out of memory at each allocation of create. */
    int ok = 0;
    for (long n = 1; n < 40 && !ok; n++) {
        cd = NULL;
        core_fault_arm(n);
        core_code rc = core_condense_create(2, sl, &cd, NULL);
        int hit = core_fault_hit();
        core_fault_arm(0);
        if (hit) {
            T_CHECK_EQ(rc, CORE_E_NOMEM);
            T_CHECK(cd == NULL);
        } else {
            T_CHECK_EQ(rc, CORE_OK);
            ok = 1;
        }
        core_condense_destroy(cd);
    }
    T_CHECK(ok);
}
