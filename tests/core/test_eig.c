/* tests/core/test_eig.c — state-space eigen-analysis on hand-built matrices (core/eig.c).
 * Closed forms: 1-DOF oscillator wn = sqrt(k/m), zeta = c/(2 sqrt(km)), logdec
 * 2 pi zeta/sqrt(1-zeta^2) (docs/benchmarks.md §0); rigid disk conical frequencies
 * (docs/benchmarks.md §3.3(a)); whirl conventions (docs/MODEL.md §1, §3; docs/API.md "modal"). */
#include <complex.h>
#include <math.h>
#include <string.h>

#include "core/eig.h"
#include "core/mem.h"
#include "tests/t.h"

#define PI 3.14159265358979323846

enum { N4 = 4, N8 = 8 };

/* One node: translations m, k, c on x and y; tilt jt, kt on rx, ry; gyroscopic jp (MODEL §2:
 * G = jp [[0, 1], [-1, 0]] on (rx, ry)). Column-major 4 x 4. */
static void disk4(double m,
                  double k,
                  double c,
                  double jt,
                  double kt,
                  double jp,
                  double *M,
                  double *C,
                  double *G,
                  double *K)
{
    memset(M, 0, 16 * sizeof *M);
    memset(C, 0, 16 * sizeof *C);
    memset(G, 0, 16 * sizeof *G);
    memset(K, 0, 16 * sizeof *K);
    M[0 + 0 * 4] = M[1 + 1 * 4] = m;
    M[2 + 2 * 4] = M[3 + 3 * 4] = jt;
    K[0 + 0 * 4] = K[1 + 1 * 4] = k;
    K[2 + 2 * 4] = K[3 + 3 * 4] = kt;
    C[0 + 0 * 4] = C[1 + 1 * 4] = c;
    G[2 + 3 * 4] = jp;
    G[3 + 2 * 4] = -jp;
}

/* Conical whirl frequency of a rigid disk, docs/benchmarks.md §3.3(a):
 * w = [s jp W + sqrt((jp W)^2 + 4 jt kt)] / (2 jt), s = +1 forward, -1 backward. */
static double conical(double jp, double jt, double kt, double W, double s)
{
    return (s * jp * W + sqrt(jp * W * jp * W + 4 * jt * kt)) / (2 * jt);
}

T_TEST(eig_jeffcott_closed_form_and_split_at_rest)
{
    double M[16], C[16], G[16], K[16];
    double m = 2.385, k = 1.2345e5, c = 27.31, jt = 0.0317, kt = 4.41e4;
    disk4(m, k, c, jt, kt, 0, M, C, G, K);
    core_err e;
    core_err_clear(&e);
    core_eig_ws *ws = core_eig_ws_create_n(N4, &e);
    core_modes *md = core_modes_create(N4, 1, 8, &e);
    T_CHECK(ws && md);
    if (!ws || !md)
        goto out;
    T_CHECK_EQ(core_eig_modes_matrices(N4, M, C, G, K, 0, ws, md, &e), CORE_OK);
    double wn = sqrt(k / m), zeta = c / (2 * sqrt(k * m));
    T_CHECK_EQ(md->n_modes, 4);
    T_CHECK_EQ(md->n_overdamped, 0);
    T_CHECK_EQ(md->stable, 1);
    for (int i = 0; i < 2; i++) {
        T_CHECK_REL(md->modes[i].wn, wn, 1e-12);
        T_CHECK_REL(md->modes[i].wd, wn * sqrt(1 - zeta * zeta), 1e-12);
        T_CHECK_REL(md->modes[i].zeta, zeta, 1e-10);
        T_CHECK_REL(md->modes[i].logdec, 2 * PI * zeta / sqrt(1 - zeta * zeta), 1e-10);
        T_CHECK_REL(creal(md->modes[i].lambda), -zeta * wn, 1e-10);
    }
    /* the degenerate pair splits into exactly one backward and one forward circle */
    T_CHECK_EQ(md->modes[0].whirl, CORE_WHIRL_BACKWARD);
    T_CHECK_EQ(md->modes[1].whirl, CORE_WHIRL_FORWARD);
    T_CHECK_REL(md->modes[0].whirl_ratio, -1, 1e-9);
    T_CHECK_REL(md->modes[1].whirl_ratio, 1, 1e-9);
    /* shape scaled: largest translation 1, phase 0 */
    T_CHECK_ABS(creal(md->modes[1].shape[0]), 1, 1e-15);
    T_CHECK_ABS(cimag(md->modes[1].shape[0]), 0, 1e-15);
    T_CHECK_ABS(cabs(md->modes[1].shape[1]), 1, 1e-9);
    /* forward: Im(conj(X) Y) < 0 (docs/benchmarks.md §0) */
    T_CHECK(cimag(conj(md->modes[1].shape[0]) * md->modes[1].shape[1]) < 0);
    /* the tilting pair (no translation): slope vectors decide, also split */
    T_CHECK_REL(md->modes[2].wd, sqrt(kt / jt), 1e-12);
    T_CHECK_REL(md->modes[3].wd, sqrt(kt / jt), 1e-12);
    T_CHECK_ABS(md->modes[2].zeta, 0, 1e-12);
    T_CHECK_EQ(md->modes[2].whirl, CORE_WHIRL_BACKWARD);
    T_CHECK_EQ(md->modes[3].whirl, CORE_WHIRL_FORWARD);
    T_CHECK_REL(md->modes[2].whirl_ratio, -1, 1e-9);
    T_CHECK_REL(md->modes[3].whirl_ratio, 1, 1e-9);
    T_CHECK_ABS(md->max_real, 0, 1e-9 * sqrt(kt / jt)); /* undamped tilt pair */
    /* a cut inside the degenerate pair keeps the backward part, deterministically */
    core_modes *one = core_modes_create(N4, 1, 1, &e);
    T_CHECK(one != NULL);
    if (one) {
        T_CHECK_EQ(core_eig_modes_matrices(N4, M, C, G, K, 0, ws, one, &e), CORE_OK);
        T_CHECK_EQ(one->n_modes, 1);
        T_CHECK_EQ(one->modes[0].whirl, CORE_WHIRL_BACKWARD);
        T_CHECK_REL(one->modes[0].whirl_ratio, -1, 1e-9);
    }
    core_modes_destroy(one);
out:
    core_modes_destroy(md);
    core_eig_ws_destroy(ws);
}

T_TEST(eig_anisotropic_is_planar)
{
    double M[16], C[16], G[16], K[16];
    disk4(3.17, 2.2e5, 0, 0.041, 9.7e4, 0, M, C, G, K);
    K[1 + 1 * 4] = 1.37e5; /* k_yy != k_xx: straight-line orbits */
    core_eig_ws *ws = core_eig_ws_create_n(N4, NULL);
    core_modes *md = core_modes_create(N4, 1, 4, NULL);
    T_CHECK(ws && md);
    if (ws && md) {
        T_CHECK_EQ(core_eig_modes_matrices(N4, M, C, G, K, 0, ws, md, NULL), CORE_OK);
        T_CHECK_REL(md->modes[0].wd, sqrt(1.37e5 / 3.17), 1e-12);
        T_CHECK_REL(md->modes[1].wd, sqrt(2.2e5 / 3.17), 1e-12);
        T_CHECK_EQ(md->modes[0].whirl, CORE_WHIRL_PLANAR);
        T_CHECK_EQ(md->modes[1].whirl, CORE_WHIRL_PLANAR);
        T_CHECK_ABS(md->modes[0].whirl_ratio, 0, 1e-12);
        /* the y mode: y is the largest translation, scaled to 1 */
        T_CHECK_ABS(cabs(md->modes[0].shape[1] - 1), 0, 1e-14);
        T_CHECK_ABS(cabs(md->modes[0].shape[0]), 0, 1e-12);
    }
    core_modes_destroy(md);
    core_eig_ws_destroy(ws);
}

T_TEST(eig_rigid_disk_conical_closed_form)
{
    /* docs/benchmarks.md §3.3(a): D = 0.3 m, h = 0.02 m steel disk, centred on a 0.8 m simply
     * supported d = 0.03 m shaft, EI = 8389.53 N m^2. Translation and tilt decouple. */
    double m = 11.04113, ip = 0.1242127, it = 0.0624744;
    double EI = 8389.53, L = 0.8;
    double k = 48 * EI / (L * L * L), kt = 12 * EI / L;
    double rpm[3] = {0, 3000, 10000};
    double want_bw[3] = {225.883, 181.5817, 114.4483}, want_fw[3] = {225.883, 280.9926, 445.8180};
    double M[16], C[16], G[16], K[16];
    disk4(m, k, 0, it, kt, ip, M, C, G, K);
    core_eig_ws *ws = core_eig_ws_create_n(N4, NULL);
    core_modes *md = core_modes_create(N4, 1, 4, NULL);
    T_CHECK(ws && md);
    if (!ws || !md)
        goto out;
    for (int s = 0; s < 3; s++) {
        double W = rpm[s] * PI / 30;
        T_CHECK_EQ(core_eig_modes_matrices(N4, M, C, G, K, W, ws, md, NULL), CORE_OK);
        T_CHECK_EQ(md->n_modes, 4);
        T_CHECK_EQ(md->stable, 1);
        /* translation: sqrt(k/m) = 42.4784 Hz at every speed */
        T_CHECK_REL(md->modes[0].wd / (2 * PI), 42.4784, 2e-6);
        T_CHECK_REL(md->modes[1].wd / (2 * PI), 42.4784, 2e-6);
        T_CHECK_EQ(md->modes[0].whirl, CORE_WHIRL_BACKWARD);
        T_CHECK_EQ(md->modes[1].whirl, CORE_WHIRL_FORWARD);
        const core_mode *bw = &md->modes[2], *fw = &md->modes[3];
        T_CHECK_REL(bw->wd, conical(ip, it, kt, W, -1), 1e-11);
        T_CHECK_REL(fw->wd, conical(ip, it, kt, W, +1), 1e-11);
        T_CHECK_REL(bw->wd / (2 * PI), want_bw[s], 3e-6);
        T_CHECK_REL(fw->wd / (2 * PI), want_fw[s], 3e-6);
        T_CHECK_EQ(bw->whirl, CORE_WHIRL_BACKWARD);
        T_CHECK_EQ(fw->whirl, CORE_WHIRL_FORWARD);
        T_CHECK_REL(bw->whirl_ratio, -1, 1e-9);
        T_CHECK_REL(fw->whirl_ratio, 1, 1e-9);
        if (s > 0) {
            /* forward rises, backward falls with speed (MODEL §2 sign check) */
            T_CHECK(fw->wd > 2 * PI * want_fw[s - 1] * (1 + 1e-4));
            T_CHECK(bw->wd < 2 * PI * want_bw[s - 1] * (1 - 1e-4));
        }
    }
out:
    core_modes_destroy(md);
    core_eig_ws_destroy(ws);
}

T_TEST(eig_rigid_disk_forward_asymptote)
{
    /* Jp < Jt: at high spin the forward conical frequency tends to W jp/jt (MODEL §2), from
     * above as W jp/jt + kt/(jp W) + ...; checked against the quadratic's exact root. */
    double m = 7.913, k = 3.37e6, jp = 0.0417, jt = 0.0829, kt = 3.1e4;
    double M[16], C[16], G[16], K[16];
    disk4(m, k, 0, jt, kt, jp, M, C, G, K);
    core_eig_ws *ws = core_eig_ws_create_n(N4, NULL);
    core_modes *md = core_modes_create(N4, 1, 4, NULL);
    T_CHECK(ws && md);
    if (!ws || !md)
        goto out;
    double W = 2.0e4; /* rad/s */
    T_CHECK_EQ(core_eig_modes_matrices(N4, M, C, G, K, W, ws, md, NULL), CORE_OK);
    /* sorted: backward conical (low), forward conical, then the two translations */
    double fw_want = conical(jp, jt, kt, W, +1), bw_want = conical(jp, jt, kt, W, -1);
    int found_f = 0, found_b = 0;
    for (size_t i = 0; i < md->n_modes; i++) {
        const core_mode *mo = &md->modes[i];
        if (fabs(mo->wd - fw_want) <= 1e-9 * fw_want) {
            found_f = 1;
            T_CHECK_EQ(mo->whirl, CORE_WHIRL_FORWARD);
            T_CHECK(mo->wd > W * jp / jt);
            T_CHECK_REL(mo->wd, W * jp / jt, 5e-3);
        }
        if (fabs(mo->wd - bw_want) <= 1e-9 * bw_want) {
            found_b = 1;
            T_CHECK_EQ(mo->whirl, CORE_WHIRL_BACKWARD);
        }
    }
    T_CHECK(found_f);
    T_CHECK(found_b);
out:
    core_modes_destroy(md);
    core_eig_ws_destroy(ws);
}

/* Two nodes: node 0 massless, node 1 a disk; K SPD coupling all 8 DOFs; damping and
 * gyroscopics on node 1 only, so static condensation of node 0 is exact (MODEL §2). */
static void two_node(double *M, double *C, double *G, double *K)
{
    static const double L[8][8] = {
        {2.17e3, 0, 0, 0, 0, 0, 0, 0},
        {0.31e3, 1.93e3, 0, 0, 0, 0, 0, 0},
        {-0.47e2, 0.23e2, 3.11e2, 0, 0, 0, 0, 0},
        {0.19e2, -0.61e2, 0.27e2, 2.87e2, 0, 0, 0, 0},
        {-1.41e3, 0.22e3, 0.13e2, -0.07e2, 1.21e3, 0, 0, 0},
        {0.17e3, -1.29e3, 0.05e2, 0.11e2, 0.41e3, 1.07e3, 0, 0},
        {0.09e2, -0.13e2, -1.77e2, 0.21e2, 0.33e2, -0.19e2, 1.63e2, 0},
        {0.15e2, 0.08e2, 0.17e2, -1.59e2, -0.21e2, 0.29e2, 0.35e2, 1.51e2},
    };
    for (int i = 0; i < 8; i++)
        for (int j = 0; j < 8; j++) {
            double s = 0;
            for (int p = 0; p < 8; p++)
                s += L[i][p] * L[j][p];
            K[i + 8 * j] = s;
            M[i + 8 * j] = C[i + 8 * j] = G[i + 8 * j] = 0;
        }
    M[4 + 8 * 4] = M[5 + 8 * 5] = 4.713;
    M[6 + 8 * 6] = M[7 + 8 * 7] = 0.0391;
    C[4 + 8 * 4] = C[5 + 8 * 5] = 61.3;
    C[6 + 8 * 6] = C[7 + 8 * 7] = 0.217;
    C[4 + 8 * 5] = C[5 + 8 * 4] = 7.9;
    G[6 + 8 * 7] = 0.0533;
    G[7 + 8 * 6] = -0.0533;
}

T_TEST(eig_massless_pencil_matches_condensed)
{
    double M[64], C[64], G[64], K[64];
    two_node(M, C, G, K);
    /* independent: condense node 0, Kc = Kmm - Kms Kss^-1 Ksm (Gauss-Jordan here) */
    double S[4][8];
    for (int i = 0; i < 4; i++)
        for (int j = 0; j < 4; j++) {
            S[i][j] = K[i + 8 * j];
            S[i][4 + j] = K[i + 8 * (4 + j)];
        }
    for (int p = 0; p < 4; p++) {
        double d = S[p][p];
        for (int j = 0; j < 8; j++)
            S[p][j] /= d;
        for (int i = 0; i < 4; i++)
            if (i != p) {
                double f = S[i][p];
                for (int j = 0; j < 8; j++)
                    S[i][j] -= f * S[p][j];
            }
    }
    double Mc[16], Cc[16], Gc[16], Kc[16];
    for (int i = 0; i < 4; i++)
        for (int j = 0; j < 4; j++) {
            double s = K[(4 + i) + 8 * (4 + j)];
            for (int p = 0; p < 4; p++)
                s -= K[(4 + i) + 8 * p] * S[p][4 + j];
            Kc[i + 4 * j] = s;
            Mc[i + 4 * j] = M[(4 + i) + 8 * (4 + j)];
            Cc[i + 4 * j] = C[(4 + i) + 8 * (4 + j)];
            Gc[i + 4 * j] = G[(4 + i) + 8 * (4 + j)];
        }
    core_eig_ws *w8 = core_eig_ws_create_n(N8, NULL), *w4 = core_eig_ws_create_n(N4, NULL);
    core_modes *m8 = core_modes_create(N8, 2, 6, NULL), *m4 = core_modes_create(N4, 1, 6, NULL);
    T_CHECK(w8 && w4 && m8 && m4);
    if (w8 && w4 && m8 && m4) {
        for (int s = 0; s < 2; s++) {
            double W = s ? 523.6 : 0;
            T_CHECK_EQ(core_eig_modes_matrices(N8, M, C, G, K, W, w8, m8, NULL), CORE_OK);
            T_CHECK_EQ(core_eig_modes_matrices(N4, Mc, Cc, Gc, Kc, W, w4, m4, NULL), CORE_OK);
            T_CHECK_EQ(m8->n_modes, m4->n_modes);
            T_CHECK_EQ(m8->n_modes, 4);
            T_CHECK_EQ(m8->n_overdamped, m4->n_overdamped);
            for (size_t i = 0; i < m4->n_modes && i < m8->n_modes; i++) {
                T_CHECK_REL(m8->modes[i].wd, m4->modes[i].wd, 1e-9);
                T_CHECK_REL(m8->modes[i].zeta, m4->modes[i].zeta, 1e-8);
                /* displacement of the massive node equals the condensed shape */
                T_CHECK(core_mac(4, m8->modes[i].shape + 4, m4->modes[i].shape) > 1 - 1e-9);
            }
            T_CHECK_EQ(m8->stable, 1);
        }
    }
    core_modes_destroy(m4);
    core_modes_destroy(m8);
    core_eig_ws_destroy(w4);
    core_eig_ws_destroy(w8);
}

T_TEST(eig_massless_damped_node_relaxation_root)
{
    /* A massless node 0 tied to node 1 by k1 and grounded by a damper c0 (1 DOF per plane in
     * effect): the first-order dynamics on node 0 give, per plane, det of
     * [[k1 + lam c0, -k1], [-k1, k1 + k2 + lam^2 m]] = 0, a cubic with one real root. Checked
     * against the cubic's residual. */
    double M[64] = {0}, C[64] = {0}, G[64] = {0}, K[64] = {0};
    double k1 = 3.3e5, k2 = 1.1e5, c0 = 713.0, m = 5.29, kt = 7.1e3, jt = 0.021;
    for (int d = 0; d < 2; d++) {
        K[d + 8 * d] = k1;
        K[(4 + d) + 8 * (4 + d)] = k1 + k2;
        K[d + 8 * (4 + d)] = K[(4 + d) + 8 * d] = -k1;
        C[d + 8 * d] = c0;
        M[(4 + d) + 8 * (4 + d)] = m;
        K[(2 + d) + 8 * (2 + d)] = kt; /* node 0 tilt: massless, stiff, undamped -> static */
        K[(6 + d) + 8 * (6 + d)] = kt;
        M[(6 + d) + 8 * (6 + d)] = jt;
    }
    core_eig_ws *ws = core_eig_ws_create_n(N8, NULL);
    core_modes *md = core_modes_create(N8, 2, 8, NULL);
    T_CHECK(ws && md);
    if (ws && md) {
        T_CHECK_EQ(core_eig_modes_matrices(N8, M, C, G, K, 0, ws, md, NULL), CORE_OK);
        /* per plane: cubic (k1 + lam c0)(k1 + k2 + m lam^2) - k1^2 = 0 -> one pair + one real */
        T_CHECK_EQ(md->n_overdamped, 2);
        T_CHECK_EQ(md->n_modes, 4);
        for (size_t i = 0; i < md->n_overdamped; i++) {
            double complex l = md->overdamped[i];
            double complex r = (k1 + l * c0) * (k1 + k2 + m * l * l) - k1 * k1;
            T_CHECK_ABS(cabs(r) / (k1 * k1), 0, 1e-10);
            T_CHECK_ABS(cimag(l), 0, 0);
        }
        double complex l = md->modes[0].lambda;
        double complex r = (k1 + l * c0) * (k1 + k2 + m * l * l) - k1 * k1;
        T_CHECK_ABS(cabs(r) / (k1 * k1), 0, 1e-10);
        T_CHECK_REL(md->modes[2].wd, sqrt(kt / jt), 1e-10);
        T_CHECK_EQ(md->stable, 1);
    }
    core_modes_destroy(md);
    core_eig_ws_destroy(ws);
}

T_TEST(eig_overdamped_and_unstable)
{
    double M[16], C[16], G[16], K[16];
    double m = 1.913, k = 4.7e4, jt = 0.0213, kt = 9.9e3;
    double wn = sqrt(k / m), z = 1.7;
    disk4(m, k, 2 * z * sqrt(k * m), jt, kt, 0, M, C, G, K);
    core_eig_ws *ws = core_eig_ws_create_n(N4, NULL);
    core_modes *md = core_modes_create(N4, 1, 4, NULL);
    T_CHECK(ws && md);
    if (!ws || !md)
        goto out;
    T_CHECK_EQ(core_eig_modes_matrices(N4, M, C, G, K, 0, ws, md, NULL), CORE_OK);
    /* zeta > 1: real roots -zeta wn -+ wn sqrt(zeta^2 - 1), twice (x and y) */
    T_CHECK_EQ(md->n_modes, 2);
    T_CHECK_EQ(md->n_overdamped, 4);
    double r1 = -z * wn + wn * sqrt(z * z - 1), r2 = -z * wn - wn * sqrt(z * z - 1);
    T_CHECK_REL(creal(md->overdamped[0]), r1, 1e-10);
    T_CHECK_REL(creal(md->overdamped[1]), r1, 1e-10);
    T_CHECK_REL(creal(md->overdamped[2]), r2, 1e-10);
    T_CHECK_REL(creal(md->overdamped[3]), r2, 1e-10);
    T_CHECK_EQ(md->stable, 1);
    T_CHECK_ABS(md->max_real, 0, 1e-9 * sqrt(kt / jt)); /* the undamped tilt pair */
    T_CHECK_REL(md->modes[0].wd, sqrt(kt / jt), 1e-12);

    /* zeta = 0.995 >= 0.99: a complex pair, but overdamped (listed once, Im > 0) */
    z = 0.995;
    disk4(m, k, 2 * z * sqrt(k * m), jt, kt, 0, M, C, G, K);
    T_CHECK_EQ(core_eig_modes_matrices(N4, M, C, G, K, 0, ws, md, NULL), CORE_OK);
    T_CHECK_EQ(md->n_modes, 2);
    T_CHECK_EQ(md->n_overdamped, 2);
    T_CHECK_REL(cabs(md->overdamped[0]), wn, 1e-10);
    T_CHECK_REL(cimag(md->overdamped[0]), wn * sqrt(1 - z * z), 1e-8);
    T_CHECK(cimag(md->overdamped[1]) > 0);

    /* negative damping: unstable, max_real = zeta wn */
    z = -0.031;
    disk4(m, k, 2 * z * sqrt(k * m), jt, kt, 0, M, C, G, K);
    T_CHECK_EQ(core_eig_modes_matrices(N4, M, C, G, K, 0, ws, md, NULL), CORE_OK);
    T_CHECK_EQ(md->stable, 0);
    T_CHECK_REL(md->max_real, -z * wn, 1e-10);
    T_CHECK_REL(md->modes[0].zeta, z, 1e-10);
    T_CHECK(md->modes[0].logdec < 0);
    /* an undamped system counts as stable (Re ~ roundoff) */
    disk4(m, k, 0, jt, kt, 0.0117, M, C, G, K);
    T_CHECK_EQ(core_eig_modes_matrices(N4, M, C, G, K, 811.3, ws, md, NULL), CORE_OK);
    T_CHECK_EQ(md->stable, 1);
out:
    core_modes_destroy(md);
    core_eig_ws_destroy(ws);
}

T_TEST(eig_whirl_ratio_mac_names)
{
    T_CHECK_REL(core_whirl_ratio(1, -I), 1, 1e-15);
    T_CHECK_REL(core_whirl_ratio(2.5 * I, 2.5), 1, 1e-15); /* Y lags X by 90 deg: forward */
    T_CHECK_REL(core_whirl_ratio(1, I), -1, 1e-15);
    T_CHECK_ABS(core_whirl_ratio(0.7, -1.3), 0, 1e-15);
    T_CHECK_ABS(core_whirl_ratio(0, 0), 0, 0);
    /* elliptic: X = a, Y = -i b -> 2ab/(a^2+b^2) */
    T_CHECK_REL(core_whirl_ratio(1.9, -0.6 * I), 2 * 1.9 * 0.6 / (1.9 * 1.9 + 0.36), 1e-14);
    double complex a[3] = {1, 2 * I, -0.5}, b[3] = {2.1 * I, -4.2, -1.05 * I};
    T_CHECK_REL(core_mac(3, a, b), 1, 1e-14);
    double complex c[2] = {1, -I}, d[2] = {1, I};
    T_CHECK_ABS(core_mac(2, c, d), 0, 1e-15);
    double complex z[2] = {0, 0};
    T_CHECK_ABS(core_mac(2, c, z), 0, 0);
    T_CHECK_STR(core_whirl_name(CORE_WHIRL_FORWARD), "forward");
    T_CHECK_STR(core_whirl_name(CORE_WHIRL_BACKWARD), "backward");
    T_CHECK_STR(core_whirl_name(CORE_WHIRL_MIXED), "mixed");
    T_CHECK_STR(core_whirl_name(CORE_WHIRL_PLANAR), "planar");
}

T_TEST(eig_errors_nonfinite_dim_copy)
{
    double M[16], C[16], G[16], K[16];
    disk4(2.1, 3.3e4, 1.7, 0.02, 4.4e3, 0.013, M, C, G, K);
    core_eig_ws *ws = core_eig_ws_create_n(N4, NULL);
    core_modes *md = core_modes_create(N4, 1, 4, NULL), *cp = core_modes_create(N4, 1, 4, NULL);
    core_modes *bad = core_modes_create(N8, 2, 4, NULL);
    T_CHECK(ws && md && cp && bad);
    if (!ws || !md || !cp || !bad)
        goto out;
    core_err e;
    const char *names[4] = {"M", "C", "G", "K"};
    double *mats[4] = {M, C, G, K};
    for (int i = 0; i < 4; i++) {
        double keep = mats[i][5];
        mats[i][5] = i == 2 ? INFINITY : NAN;
        core_err_clear(&e);
        T_CHECK_EQ(core_eig_modes_matrices(N4, M, C, G, K, 10, ws, md, &e), CORE_E_NONFINITE);
        T_CHECK_STR(e.where, names[i]);
        T_CHECK_EQ(md->n_modes, 0);
        mats[i][5] = keep;
    }
    core_err_clear(&e);
    T_CHECK_EQ(core_eig_modes_matrices(N4, M, C, G, K, NAN, ws, md, &e), CORE_E_NONFINITE);
    /* a DOF without mass, damping and stiffness: the pencil is singular */
    double M0[16], C0[16], G0[16], K0[16];
    disk4(2.1, 3.3e4, 1.7, 0.02, 4.4e3, 0, M0, C0, G0, K0);
    M0[3 + 3 * 4] = K0[3 + 3 * 4] = 0;
    core_err_clear(&e);
    T_CHECK_EQ(core_eig_modes_matrices(N4, M0, C0, G0, K0, 0, ws, md, &e), CORE_E_SINGULAR);
    core_err_clear(&e);
    T_CHECK_EQ(core_eig_modes_matrices(N4, M, C, G, K, 0, ws, bad, &e), CORE_E_DIM);
    core_err_clear(&e);
    T_CHECK_EQ(core_eig_modes_matrices(N8, M, C, G, K, 0, ws, md, &e), CORE_E_DIM);
    core_err_clear(&e);
    T_CHECK_EQ(core_eig_modes_matrices(N4, M, C, G, K, 0, NULL, md, &e), CORE_E_INVALID);
    /* copy: deep, with the destination's own storage */
    T_CHECK_EQ(core_eig_modes_matrices(N4, M, NULL, NULL, K, 0, ws, md, NULL), CORE_OK);
    T_CHECK_EQ(core_modes_copy(cp, md, NULL), CORE_OK);
    T_CHECK_EQ(cp->n_modes, md->n_modes);
    T_CHECK(cp->modes[1].shape != md->modes[1].shape);
    T_CHECK(cp->modes[1].shape[1] == md->modes[1].shape[1]);
    T_CHECK(cp->modes[3].wd == md->modes[3].wd);
    T_CHECK_EQ(core_modes_copy(bad, md, NULL), CORE_E_DIM);
    T_CHECK(core_eig_ws_create_n(0, NULL) == NULL);
out:
    core_modes_destroy(bad);
    core_modes_destroy(cp);
    core_modes_destroy(md);
    core_eig_ws_destroy(ws);
}

T_TEST(eig_oom_ws_and_modes)
{
    int ok_ws = 0, ok_md = 0;
    for (long i = 1; i < 64 && !ok_ws; i++) {
        core_err e;
        core_err_clear(&e);
        core_fault_arm(i);
        core_eig_ws *ws = core_eig_ws_create_n(N8, &e);
        int hit = core_fault_hit();
        core_fault_arm(0);
        if (ws) {
            T_CHECK(!hit);
            ok_ws = 1;
        } else
            T_CHECK_EQ(e.code, CORE_E_NOMEM);
        core_eig_ws_destroy(ws);
    }
    for (long i = 1; i < 64 && !ok_md; i++) {
        core_err e;
        core_err_clear(&e);
        core_fault_arm(i);
        core_modes *md = core_modes_create(N8, 2, 5, &e);
        int hit = core_fault_hit();
        core_fault_arm(0);
        if (md) {
            T_CHECK(!hit);
            ok_md = 1;
        } else
            T_CHECK_EQ(e.code, CORE_E_NOMEM);
        core_modes_destroy(md);
    }
    T_CHECK(ok_ws);
    T_CHECK(ok_md);
}
