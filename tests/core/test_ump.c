/* tests/core/test_ump.c — linear magnetic pull (core/ump.c), MODEL §5. */
#include <math.h>
#include <string.h>

#include "core/fe.h"
#include "core/ump.h"
#include "tests/t.h"

/* Slice-by-slice generalized force of a rim xi in [l - h/2, l + h/2] (MODEL §5): per length
 * (1/h)(kR ur1 + kT ur2, -kT ur1 + kR ur2) with ur1 = x + ry xi, ur2 = y - rx xi, and moments
 * Mx = -int xi fy, My = +int xi fx; composite Simpson with 2 * half intervals (exact for
 * these quadratics, so the only error is rounding). Independent of core_ump_linear_km. */
static void rim_force(double kr, double kt, double h, double l, const double q[4], double f[4])
{
    const int n = 64;
    double a = l - h / 2, dx = h / (2 * n);
    memset(f, 0, 4 * sizeof *f);
    for (int i = 0; i <= 2 * n; i++) {
        double xi = a + dx * i;
        double w = (i == 0 || i == 2 * n) ? 1.0 : (i % 2 ? 4.0 : 2.0);
        w *= dx / 3.0 / h;
        double u1 = q[0] + q[3] * xi, u2 = q[1] - q[2] * xi;
        double fx = kr * u1 + kt * u2, fy = -kt * u1 + kr * u2;
        f[0] += w * fx;
        f[1] += w * fy;
        f[2] += -w * xi * fy;
        f[3] += w * xi * fx;
    }
}

T_TEST(ump_gamma_vs_numeric_integral)
{
    /* Gamma = mean of xi^2 over the rim: (1/h) int xi^2 dxi by a fine midpoint rule. */
    const double cases[3][2] = {{1.35, 0.28}, {2.385, -0.61}, {0.5, 0.0}};
    for (int c = 0; c < 3; c++) {
        double h = cases[c][0], l = cases[c][1], s = 0.0;
        const int n = 200000;
        for (int i = 0; i < n; i++) {
            double xi = l - h / 2 + h * (i + 0.5) / n;
            s += xi * xi;
        }
        s /= n;
        T_CHECK_REL(core_ump_gamma(h, l), s, 1e-9);
        /* and the printed form ((h/2 + l)^3 + (h/2 - l)^3) / (3 h) */
        T_CHECK_REL(core_ump_gamma(h, l), (pow(h / 2 + l, 3) + pow(h / 2 - l, 3)) / (3 * h), 1e-13);
    }
    /* h = 0: point pull at xi = l. */
    T_CHECK_REL(core_ump_gamma(0.0, 0.37), 0.37 * 0.37, 1e-15);
}

T_TEST(ump_km_matches_rim_integral)
{
    /* K_M q equals the integrated slice forces for arbitrary q, with kT != 0. */
    double kr = 3.31e8, kt = 0.713e8, h = 3.0, l = -0.6;
    double km[16];
    core_ump_linear_km(kr, kt, h, l, km);
    const double qs[4][4] = {
        {1, 0, 0, 0}, {0, 1, 0, 0}, {0, 0, 1, 0}, {1.7e-4, -2.3e-4, 3.1e-5, -4.4e-5}};
    for (int c = 0; c < 4; c++) {
        double f[4], g[4] = {0};
        rim_force(kr, kt, h, l, qs[c], f);
        for (int i = 0; i < 4; i++)
            for (int j = 0; j < 4; j++)
                g[i] += km[i + 4 * j] * qs[c][j];
        double scale = fabs(f[0]) + fabs(f[1]) + fabs(f[2]) + fabs(f[3]);
        for (int i = 0; i < 4; i++)
            T_CHECK_ABS(g[i], f[i], 1e-12 * scale);
    }
}

T_TEST(ump_km_symmetric_without_tangential)
{
    /* kT = 0: symmetric and equal to B eq 12, kR [[1,0,0,l],[0,1,-l,0],[0,-l,G,0],[l,0,0,G]]. */
    double kr = 2.385e8, h = 1.9, l = 0.43, g = h * h / 12 + l * l;
    double km[16];
    core_ump_linear_km(kr, 0.0, h, l, km);
    const double b12[4][4] = {{1, 0, 0, l}, {0, 1, -l, 0}, {0, -l, g, 0}, {l, 0, 0, g}};
    for (int i = 0; i < 4; i++)
        for (int j = 0; j < 4; j++) {
            T_CHECK_REL(km[i + 4 * j], kr * b12[i][j], 1e-15);
            T_CHECK_EQ(km[i + 4 * j] == km[j + 4 * i], 1);
        }
    /* l = 0, h = 0: point pull on x, y only, E eq 16 [[kR, kT], [-kT, kR]]. */
    double kt = 0.57e8;
    core_ump_linear_km(kr, kt, 0.0, 0.0, km);
    const double e16[4][4] = {{kr, kt, 0, 0}, {-kt, kr, 0, 0}, {0, 0, 0, 0}, {0, 0, 0, 0}};
    for (int i = 0; i < 4; i++)
        for (int j = 0; j < 4; j++)
            T_CHECK_EQ(km[i + 4 * j] == e16[i][j], 1);
}

T_TEST(ump_ke_from_machine_data)
{
    /* T 10: ke = mu0 pi Ss^2 Rs^3 h / (2 p^2 dR^3), mu0 = 4 pi 1e-7 = 1.2566370614359173e-6.
     * Ss = 5.2e4 A/m, Rs = 3.45 m, h = 1.62 m, p = 14, dR = 0.0185 m:
     * 1.2566370614359173e-6 * pi * 2.704e9 * 41.063625 * 1.62 / (2 * 196 * 6.331625e-6). */
    double want = 1.2566370614359173e-6 * 3.14159265358979323846 * 2.704e9 * 41.063625 * 1.62 /
                  (2.0 * 196.0 * 6.331625e-6);
    T_CHECK_REL(core_ump_ke(5.2e4, 3.45, 1.62, 14.0, 0.0185), want, 1e-14);
    T_CHECK(want > 1e8 && want < 1e10); /* the order of the thesis' 331e6 N/m */
}

T_TEST(ump_model_km_at_hub)
{
    /* core_model_ump_linear returns the same K_M for a LINEAR generator. */
    core_section s = {2.0, 0.4, 0.0, 2.0e11, 7.7e10, 7850.0, 2};
    core_unit u;
    memset(&u, 0, sizeof u);
    u.sections = &s;
    u.n_sections = 1;
    u.has_generator = 1;
    u.generator.hub_z = 0.5;
    u.generator.model = CORE_UMP_LINEAR;
    u.generator.k_radial = 1.23e8;
    u.generator.k_tangential = -0.31e8;
    u.generator.rim_height = 0.0;
    u.generator.rim_offset = 0.25;
    u.generator.air_gap = 0.015;
    core_model *m = NULL;
    T_CHECK_EQ(core_model_create(&u, &m, NULL), CORE_OK);
    if (!m)
        return;
    double a[16], b[16];
    core_model_ump_linear(m, a);
    core_ump_linear_km(1.23e8, -0.31e8, 0.0, 0.25, b);
    T_CHECK_EQ(memcmp(a, b, sizeof a), 0);
    /* h = 0, l != 0: a point pull at xi = l still has the tilt terms, Gamma = l^2. */
    T_CHECK_REL(a[2 + 4 * 2], 1.23e8 * 0.0625, 1e-15);
    T_CHECK_EQ(core_model_generator_node(m), 1);
    core_model_destroy(m);
}
