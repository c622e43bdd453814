/* tests/core/test_fe.c — shaft element, mesh, assembly, model API (core/fe.c, core/fe_shaft.c).
 * Expected values are closed forms (beam theory), docs/benchmarks.md §0, or hand arithmetic shown
 * in the comments. */
#include <complex.h>
#include <lapacke.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "core/fe.h"
#include "core/fe_int.h"
#include "core/mem.h"
#include "core/ump.h"
#include "tests/t.h"

static const double PI = 3.14159265358979323846;

static core_section steel(double len, double od, double id, size_t elements)
{
    core_section s = {len, od, id, 2.11e11, 8.12e10, 7810.0, elements};
    return s;
}

/* Quadratic/bilinear form a^T A b of an n x n column-major matrix. */
static double form(size_t n, const double *A, const double *a, const double *b)
{
    double s = 0.0;
    for (size_t j = 0; j < n; j++)
        for (size_t i = 0; i < n; i++)
            s += a[i] * A[i + j * n] * b[j];
    return s;
}

/* Solve K u = f with the DOFs in fixed[] (mask) removed; u has n entries (0 at fixed DOFs).
 * Returns the LAPACK info. */
static int
solve_fixed(size_t n, const double *K, const unsigned char *fixed, const double *f, double *u)
{
    size_t idx[64], m = 0;
    for (size_t i = 0; i < n; i++)
        if (!fixed[i])
            idx[m++] = i;
    double A[64 * 64], b[64];
    lapack_int ipiv[64];
    for (size_t j = 0; j < m; j++) {
        b[j] = f[idx[j]];
        for (size_t i = 0; i < m; i++)
            A[i + j * m] = K[idx[i] + idx[j] * n];
    }
    int info = LAPACKE_dgesv(LAPACK_COL_MAJOR, (int)m, 1, A, (int)m, ipiv, b, (int)m);
    for (size_t i = 0; i < n; i++)
        u[i] = 0.0;
    for (size_t j = 0; j < m; j++)
        u[idx[j]] = b[j];
    return info;
}

T_TEST(fe_cowper_kappa)
{
    /* docs/benchmarks.md §0: solid section, nu = 0.29926 -> 0.8863. */
    T_CHECK_ABS(core_fe_cowper_kappa(0.29926, 0.0), 0.8863, 5e-5);
    /* Hand arithmetic, nu = 0.3, r = 0.5: (1+r^2)^2 = 1.5625, num = 6*1.3*1.5625 = 12.1875,
     * den = 8.8*1.5625 + 23.6*0.25 = 19.65 -> 0.6202290076. */
    T_CHECK_REL(core_fe_cowper_kappa(0.3, 0.5), 12.1875 / 19.65, 1e-14);
    /* The section's nu comes from E and G: 211/(2*81.2) - 1 = 0.29926. */
    core_section s = steel(0.25, 0.05, 0.0, 1);
    core_fe_section_props p;
    core_fe_section_props_of(&s, &p);
    T_CHECK_ABS(p.kappa, 0.8863, 5e-5);
    T_CHECK_REL(p.area, PI * 0.05 * 0.05 / 4.0, 1e-14);
    T_CHECK_REL(p.inertia, PI * pow(0.05, 4) / 64.0, 1e-14);
}

/* Rigid-body vectors of one element of length L: translation in x; rotation ry = 1
 * (x = z); rotation rx = 1 (y = -z). */
static void rigid_vectors(double L, double *tx, double *rot_y, double *rot_x)
{
    memset(tx, 0, 8 * sizeof *tx);
    memset(rot_y, 0, 8 * sizeof *rot_y);
    memset(rot_x, 0, 8 * sizeof *rot_x);
    tx[0] = tx[4] = 1.0;
    rot_y[3] = rot_y[7] = 1.0;
    rot_y[4] = L;
    rot_x[2] = rot_x[6] = 1.0;
    rot_x[5] = -L;
}

T_TEST(fe_element_mass_and_gyroscopic)
{
    /* A thick hollow element (Phi ~ 0.55) and its Euler-Bernoulli twin. */
    core_section s = steel(0.2385, 0.3175, 0.1123, 1);
    core_fe_section_props p;
    core_fe_section_props_of(&s, &p);
    double L = 0.2385;
    for (int th = 0; th < 2; th++) {
        core_theory theory = th ? CORE_THEORY_EULER_BERNOULLI : CORE_THEORY_TIMOSHENKO;
        double ke[64], me[64], ge[64], tx[8], ry[8], rx[8];
        core_fe_shaft_element(&s, L, theory, 0, ke, me, ge);
        rigid_vectors(L, tx, ry, rx);
        /* Rigid translation: kinetic energy form = rho A L (total mass). */
        T_CHECK_REL(form(8, me, tx, tx), s.rho * p.area * L, 1e-13);
        /* Rigid rotation about the first node: int rho A z^2 + rho I L. */
        T_CHECK_REL(form(8, me, ry, ry), s.rho * (p.area * L * L * L / 3.0 + p.inertia * L), 1e-13);
        T_CHECK_REL(form(8, me, rx, rx), s.rho * (p.area * L * L * L / 3.0 + p.inertia * L), 1e-13);
        /* Rigid-body modes have no strain energy. */
        T_CHECK_ABS(form(8, ke, tx, tx), 0.0, 1e-6 * ke[0]);
        T_CHECK_ABS(form(8, ke, ry, ry), 0.0, 1e-6 * ke[0] * L * L);
        /* Gyroscopic: skew-symmetric; on rigid tilts it equals the rigid body's
         * rho Ip L [[0, 1], [-1, 0]] on (rx, ry) (MODEL §2 sign). */
        double skew = 0.0, big = 0.0;
        for (int i = 0; i < 8; i++)
            for (int j = 0; j < 8; j++) {
                skew = fmax(skew, fabs(ge[i + 8 * j] + ge[j + 8 * i]));
                big = fmax(big, fabs(ge[i + 8 * j]));
            }
        T_CHECK(big > 0.0);
        T_CHECK_ABS(skew, 0.0, 1e-15 * big);
        T_CHECK_REL(form(8, ge, rx, ry), s.rho * p.polar * L, 1e-13);
        T_CHECK_REL(form(8, ge, ry, rx), -s.rho * p.polar * L, 1e-13);
        /* Symmetry of K and M. */
        double asym = 0.0;
        for (int i = 0; i < 8; i++)
            for (int j = 0; j < 8; j++)
                asym = fmax(asym, fabs(ke[i + 8 * j] - ke[j + 8 * i]) / ke[0] +
                                      fabs(me[i + 8 * j] - me[j + 8 * i]) / me[0]);
        T_CHECK_ABS(asym, 0.0, 1e-15);
    }
    /* Euler-Bernoulli: Phi = 0; Timoshenko: Phi = 12 E I / (kappa G A L^2). */
    T_CHECK_EQ(core_fe_shear_phi(&s, L, CORE_THEORY_EULER_BERNOULLI) == 0.0, 1);
    T_CHECK_REL(core_fe_shear_phi(&s, L, CORE_THEORY_TIMOSHENKO),
                12.0 * s.E * p.inertia / (p.kappa * s.G * p.area * L * L), 1e-14);
}

static core_unit bare_unit(const core_section *secs, size_t n, core_theory theory)
{
    core_unit u;
    memset(&u, 0, sizeof u);
    u.theory = theory;
    u.sections = secs;
    u.n_sections = n;
    return u;
}

T_TEST(fe_cantilever_static_deflection)
{
    /* Clamped at z = 0, tip load P at z = L: Timoshenko tip deflection
     * P L^3/(3 E I) + P L/(kappa G A), tip section rotation P L^2/(2 E I) (both exact for the
     * element with a point load at a node). A thick shaft so that shear matters (~8 %). */
    double L = 0.615, od = 0.2385, id = 0.0713, P = 1.2345e4;
    for (int th = 0; th < 2; th++) {
        core_section s = steel(L, od, id, 3);
        core_theory theory = th ? CORE_THEORY_EULER_BERNOULLI : CORE_THEORY_TIMOSHENKO;
        core_unit u = bare_unit(&s, 1, theory);
        core_model *m = NULL;
        core_err err;
        core_err_clear(&err);
        T_CHECK_EQ(core_model_create(&u, &m, &err), CORE_OK);
        if (!m)
            return;
        size_t n = core_model_n_dof(m);
        T_CHECK_EQ(n, 16);
        double K[16 * 16], f[16] = {0}, q[16];
        unsigned char fixed[16] = {0};
        T_CHECK_EQ(core_model_assemble(m, 0.0, NULL, NULL, NULL, K, &err), CORE_OK);
        for (int d = 0; d < 4; d++)
            fixed[core_dof(0, d)] = 1;
        core_fe_section_props p;
        core_fe_section_props_of(&s, &p);
        double EI = s.E * p.inertia;
        double shear = th ? 0.0 : P * L / (p.kappa * s.G * p.area);
        f[core_dof(3, CORE_DOF_X)] = P;
        f[core_dof(3, CORE_DOF_Y)] = -0.7 * P;
        T_CHECK_EQ(solve_fixed(n, K, fixed, f, q), 0);
        T_CHECK_REL(q[core_dof(3, CORE_DOF_X)], P * L * L * L / (3.0 * EI) + shear, 1e-10);
        T_CHECK_REL(q[core_dof(3, CORE_DOF_RY)], P * L * L / (2.0 * EI), 1e-10);
        /* y plane: dy/dz = -rx, so a load -0.7 P in y tilts rx by +0.7 P L^2/(2 E I). */
        T_CHECK_REL(q[core_dof(3, CORE_DOF_Y)], -0.7 * (P * L * L * L / (3.0 * EI) + shear), 1e-10);
        T_CHECK_REL(q[core_dof(3, CORE_DOF_RX)], 0.7 * P * L * L / (2.0 * EI), 1e-10);
        core_model_destroy(m);
    }
}

T_TEST(fe_simply_supported_static_deflection)
{
    /* Pinned ends, midspan load: P L^3/(48 E I) + P L/(4 kappa G A) (Timoshenko). Two
     * sections of one element each, so the midspan node is the section boundary. */
    double L = 0.8132, od = 0.1985, P = 2.7183e4;
    core_section s[2] = {steel(L / 2, od, 0.0, 1), steel(L / 2, od, 0.0, 1)};
    core_unit u = bare_unit(s, 2, CORE_THEORY_TIMOSHENKO);
    core_model *m = NULL;
    T_CHECK_EQ(core_model_create(&u, &m, NULL), CORE_OK);
    if (!m)
        return;
    double K[12 * 12], f[12] = {0}, q[12];
    unsigned char fixed[12] = {0};
    T_CHECK_EQ(core_model_assemble(m, 0.0, NULL, NULL, NULL, K, NULL), CORE_OK);
    fixed[core_dof(0, CORE_DOF_X)] = fixed[core_dof(0, CORE_DOF_Y)] = 1;
    fixed[core_dof(2, CORE_DOF_X)] = fixed[core_dof(2, CORE_DOF_Y)] = 1;
    f[core_dof(1, CORE_DOF_X)] = P;
    f[core_dof(1, CORE_DOF_Y)] = 0.4142 * P;
    T_CHECK_EQ(solve_fixed(12, K, fixed, f, q), 0);
    core_fe_section_props p;
    core_fe_section_props_of(&s[0], &p);
    double want =
        P * L * L * L / (48.0 * s[0].E * p.inertia) + P * L / (4.0 * p.kappa * s[0].G * p.area);
    T_CHECK_REL(q[core_dof(1, CORE_DOF_X)], want, 1e-10);
    T_CHECK_REL(q[core_dof(1, CORE_DOF_Y)], 0.4142 * want, 1e-10);
    /* End slope P L^2/(16 E I): dx/dz = ry at z = 0 positive, dy/dz = -rx. */
    T_CHECK_REL(q[core_dof(0, CORE_DOF_RY)], P * L * L / (16.0 * s[0].E * p.inertia), 1e-10);
    T_CHECK_REL(q[core_dof(0, CORE_DOF_RX)], -0.4142 * P * L * L / (16.0 * s[0].E * p.inertia),
                1e-10);
    core_model_destroy(m);
}

T_TEST(fe_mesh_nodes_at_components)
{
    /* Section 1: 0.7 m in 2 elements (boundaries 0.35, 0.7); section 2: 1.3 m in 3
     * (1.1333.., 1.5666.., 2.0). Components: body at 0.5 (splits [0.35, 0.7]), body just past
     * 0.7 (merges), hub at 1.1 (splits [0.7, 1.1333]), bearings at 0 and 2.0, turbine
     * 5e-10 past the end (merges into 2.0). */
    core_section s[2] = {steel(0.7, 0.3, 0.0, 2), steel(1.3, 0.25, 0.05, 3)};
    core_unit u = bare_unit(s, 2, CORE_THEORY_TIMOSHENKO);
    core_rigid_body b[2];
    memset(b, 0, sizeof b);
    strcpy(b[0].name, "runner");
    b[0].z = 0.5;
    b[0].mass = 123.4;
    strcpy(b[1].name, "thrust");
    b[1].z = 0.7 + 4e-10;
    b[1].mass = 56.7;
    core_bearing br[2];
    memset(br, 0, sizeof br);
    strcpy(br[0].name, "upper");
    strcpy(br[1].name, "lower");
    br[1].z = 2.0;
    u.bodies = b;
    u.n_bodies = 2;
    u.bearings = br;
    u.n_bearings = 2;
    u.has_generator = 1;
    u.generator.hub_z = 1.1;
    u.generator.air_gap = 0.01;
    u.has_turbine = 1;
    u.turbine.z = 2.0 + 5e-10;
    core_model *m = NULL;
    core_err err;
    core_err_clear(&err);
    T_CHECK_EQ(core_model_create(&u, &m, &err), CORE_OK);
    if (!m)
        return;
    const double want[] = {0.0, 0.35, 0.5, 0.7, 1.1, 0.7 + 1.3 / 3, 0.7 + 2.6 / 3, 2.0};
    T_CHECK_EQ(core_model_n_nodes(m), 8);
    T_CHECK_EQ(core_model_n_dof(m), 32);
    for (size_t i = 0; i < 8; i++)
        T_CHECK_ABS(core_model_node_z(m, i), want[i], 1e-12);
    T_CHECK_REL(core_model_length(m), 2.0, 1e-15);
    T_CHECK_EQ(core_model_body_node(m, 0), 2);
    T_CHECK_EQ(core_model_body_node(m, 1), 3);
    T_CHECK_EQ(core_model_bearing_node(m, 0), 0);
    T_CHECK_EQ(core_model_bearing_node(m, 1), 7);
    T_CHECK_EQ(core_model_generator_node(m), 4);
    T_CHECK_EQ(core_model_turbine_node(m), 7);
    /* The split elements keep their section: the total x-translation mass is
     * rho (A1 0.7 + A2 1.3) + bodies. */
    double M[32 * 32], tx[32] = {0};
    T_CHECK_EQ(core_model_assemble(m, 12.3, M, NULL, NULL, NULL, &err), CORE_OK);
    for (size_t i = 0; i < 8; i++)
        tx[core_dof(i, CORE_DOF_X)] = 1.0;
    double a1 = PI * 0.09 / 4, a2 = PI * (0.0625 - 0.0025) / 4;
    T_CHECK_REL(form(32, M, tx, tx), 7810.0 * (a1 * 0.7 + a2 * 1.3) + 123.4 + 56.7, 1e-13);
    core_model_destroy(m);

    /* Without components the nodes are the element boundaries only. */
    core_unit v = bare_unit(s, 2, CORE_THEORY_EULER_BERNOULLI);
    T_CHECK_EQ(core_model_create(&v, &m, NULL), CORE_OK);
    if (m) {
        T_CHECK_EQ(core_model_n_nodes(m), 6);
        T_CHECK_EQ(core_model_generator_node(m), (size_t)-1);
        T_CHECK_EQ(core_model_turbine_node(m), (size_t)-1);
    }
    core_model_destroy(m);
}

static core_bearing_coef coef_row(double omega, double k0)
{
    core_bearing_coef c;
    memset(&c, 0, sizeof c);
    c.omega = omega;
    for (int i = 0; i < 2; i++)
        for (int j = 0; j < 2; j++) {
            c.k[i][j] = k0 * (1 + i + 2 * j);
            c.c[i][j] = 0.01 * k0 * (3 - i - j);
            c.m[i][j] = i == j ? 1e-6 * k0 : 0.0;
        }
    return c;
}

T_TEST(fe_speed_table_interpolation)
{
    core_section s = steel(1.0, 0.2, 0.0, 2);
    core_unit u = bare_unit(&s, 1, CORE_THEORY_TIMOSHENKO);
    core_bearing_coef *tab = core_malloc(3 * sizeof *tab);
    tab[0] = coef_row(10.0, 1.0e8);
    tab[1] = coef_row(30.0, 2.0e8);
    tab[2] = coef_row(70.0, 4.4e8);
    core_bearing br[2];
    memset(br, 0, sizeof br);
    strcpy(br[0].name, "guide");
    br[0].z = 0.0;
    br[0].n_table = 3;
    br[0].table = tab;
    strcpy(br[1].name, "fixed");
    br[1].z = 1.0;
    br[1].coef = coef_row(0.0, 3.3e7);
    u.bearings = br;
    u.n_bearings = 2;
    core_model *m = NULL;
    T_CHECK_EQ(core_model_create(&u, &m, NULL), CORE_OK);
    /* The model copied the table: scribble over and free the caller's. */
    memset(tab, 0xff, 3 * sizeof *tab);
    core_free(tab);
    memset(br, 0, sizeof br);
    if (!m)
        return;
    core_bearing_coef c;
    /* 20 rad/s: half-way between rows 0 and 1 -> k0 = 1.5e8. */
    core_model_bearing_coef(m, 0, 20.0, &c);
    T_CHECK_REL(c.k[0][1], 1.5e8 * 3, 1e-14);
    T_CHECK_REL(c.c[1][0], 0.01 * 1.5e8 * 2, 1e-14);
    T_CHECK_REL(c.m[1][1], 1e-6 * 1.5e8, 1e-14);
    T_CHECK_EQ(c.omega == 20.0, 1);
    /* 40 rad/s: a quarter of the way from 30 to 70 -> k0 = 2e8 + 0.25 * 2.4e8 = 2.6e8. */
    core_model_bearing_coef(m, 0, 40.0, &c);
    T_CHECK_REL(c.k[1][1], 2.6e8 * 4, 1e-14);
    /* Clamped at both ends. */
    core_model_bearing_coef(m, 0, 2.5, &c);
    T_CHECK_REL(c.k[0][0], 1.0e8, 1e-15);
    core_model_bearing_coef(m, 0, 1234.5, &c);
    T_CHECK_REL(c.k[0][0], 4.4e8, 1e-15);
    T_CHECK_REL(c.c[0][0], 0.03 * 4.4e8, 1e-15);
    /* Exactly at a row. */
    core_model_bearing_coef(m, 0, 30.0, &c);
    T_CHECK_REL(c.k[1][0], 2.0e8 * 2, 1e-15);
    /* Constant bearing. */
    core_model_bearing_coef(m, 1, 55.5, &c);
    T_CHECK_REL(c.k[1][0], 3.3e7 * 2, 1e-15);
    const core_unit *cu = core_model_unit(m);
    T_CHECK_STR(cu->bearings[0].name, "guide");
    T_CHECK_EQ(cu->bearings[0].n_table, 3);
    T_CHECK_REL(cu->bearings[0].table[2].omega, 70.0, 0);
    T_CHECK_REL(cu->sections[0].outer_diameter, 0.2, 0);
    core_model_destroy(m);
}

T_TEST(fe_assembly_components)
{
    /* Massless shaft of 2 elements; rigid body at node 1; bearing with cross-coupling and
     * damping at node 2; linear pull at node 1; Rayleigh damping a, b. */
    core_section s = steel(1.46, 0.21, 0.0, 2);
    s.rho = 0.0;
    core_unit u = bare_unit(&s, 1, CORE_THEORY_TIMOSHENKO);
    u.damping_mass = 0.0317;
    u.damping_stiffness = 2.3e-4;
    core_rigid_body rb;
    memset(&rb, 0, sizeof rb);
    strcpy(rb.name, "rotor");
    rb.z = 0.73;
    rb.mass = 3312.0;
    rb.jp = 412.5;
    rb.jt = 233.7;
    core_bearing br;
    memset(&br, 0, sizeof br);
    strcpy(br.name, "lower");
    br.z = 1.46;
    br.coef.k[0][0] = 7.1e8;
    br.coef.k[0][1] = 1.3e8;
    br.coef.k[1][0] = -0.9e8;
    br.coef.k[1][1] = 5.7e8;
    br.coef.c[0][0] = 2.2e5;
    br.coef.c[0][1] = 0.4e5;
    br.coef.c[1][1] = 1.9e5;
    br.coef.m[0][0] = 17.5;
    u.bodies = &rb;
    u.n_bodies = 1;
    u.bearings = &br;
    u.n_bearings = 1;
    u.has_generator = 1;
    u.generator.hub_z = 0.73;
    u.generator.model = CORE_UMP_LINEAR;
    u.generator.k_radial = 3.31e8;
    u.generator.k_tangential = 0.47e8;
    u.generator.rim_height = 1.35;
    u.generator.rim_offset = 0.28;
    u.generator.air_gap = 0.02;
    core_model *m = NULL;
    T_CHECK_EQ(core_model_create(&u, &m, NULL), CORE_OK);
    if (!m)
        return;
    enum { N = 12 };
    double M[N * N], C[N * N], G[N * N], K[N * N], K0[N * N];
    T_CHECK_EQ(core_model_assemble(m, 31.4, M, C, G, K, NULL), CORE_OK);
    size_t x1 = core_dof(1, CORE_DOF_X), rx1 = core_dof(1, CORE_DOF_RX);
    size_t ry1 = core_dof(1, CORE_DOF_RY), x2 = core_dof(2, CORE_DOF_X);
    T_CHECK_REL(M[x1 + x1 * N], 3312.0, 1e-15);
    T_CHECK_REL(M[rx1 + rx1 * N], 233.7, 1e-15);
    T_CHECK_REL(M[x2 + x2 * N], 17.5, 1e-15);
    /* MODEL §2: rigid body G = Jp [[0, 1], [-1, 0]] on (rx, ry). */
    T_CHECK_REL(G[rx1 + ry1 * N], 412.5, 1e-15);
    T_CHECK_REL(G[ry1 + rx1 * N], -412.5, 1e-15);
    /* k[row][col] on (x, y) rows/cols. */
    core_model_destroy(m);
    u.generator.model = CORE_UMP_NONE;
    T_CHECK_EQ(core_model_create(&u, &m, NULL), CORE_OK);
    if (!m)
        return;
    T_CHECK_EQ(core_model_assemble(m, 31.4, NULL, NULL, NULL, K0, NULL), CORE_OK);
    double km0[16];
    core_model_ump_linear(m, km0);
    T_CHECK_EQ(km0[0] == 0.0 && km0[15] == 0.0, 1);
    core_model_destroy(m);
    /* Bearing entries: K0 minus the shaft alone. */
    core_bearing none = br;
    memset(&none.coef, 0, sizeof none.coef);
    u.bearings = &none;
    double Ks[N * N], Ms[N * N];
    T_CHECK_EQ(core_model_create(&u, &m, NULL), CORE_OK);
    if (!m)
        return;
    T_CHECK_EQ(core_model_assemble(m, 31.4, Ms, NULL, NULL, Ks, NULL), CORE_OK);
    core_model_destroy(m);
    size_t y2 = core_dof(2, CORE_DOF_Y);
    T_CHECK_REL(K0[x2 + y2 * N] - Ks[x2 + y2 * N], 1.3e8, 1e-9);
    T_CHECK_REL(K0[y2 + x2 * N] - Ks[y2 + x2 * N], -0.9e8, 1e-9);
    /* K = K_struct - K_M on the hub DOFs (MODEL §5), K_M independently from core/ump. */
    double km[16];
    core_ump_linear_km(3.31e8, 0.47e8, 1.35, 0.28, km);
    double worst = 0.0;
    for (size_t j = 0; j < N; j++)
        for (size_t i = 0; i < N; i++) {
            double want = K0[i + j * N];
            if (i >= x1 && i < x1 + 4 && j >= x1 && j < x1 + 4)
                want -= km[(i - x1) + 4 * (j - x1)];
            worst = fmax(worst, fabs(K[i + j * N] - want));
        }
    T_CHECK_ABS(worst, 0.0, 1e-6);
    /* C = C_b + a M + b K_struct (never K_M). */
    worst = 0.0;
    for (size_t j = 0; j < N; j++)
        for (size_t i = 0; i < N; i++) {
            double cb = 0.0;
            if ((i == x2 || i == y2) && (j == x2 || j == y2))
                cb = br.coef.c[i - x2][j - x2];
            double want = cb + 0.0317 * M[i + j * N] + 2.3e-4 * K0[i + j * N];
            worst = fmax(worst, fabs(C[i + j * N] - want) / 1e5);
        }
    T_CHECK_ABS(worst, 0.0, 1e-12);
    /* NONLINEAR: the linear assembly leaves K_M out. */
    u.bearings = &br;
    u.generator.model = CORE_UMP_NONLINEAR;
    T_CHECK_EQ(core_model_create(&u, &m, NULL), CORE_OK);
    if (!m)
        return;
    double Kn[N * N];
    T_CHECK_EQ(core_model_assemble(m, 31.4, NULL, NULL, NULL, Kn, NULL), CORE_OK);
    T_CHECK_EQ(memcmp(Kn, K0, sizeof Kn), 0);
    /* Massless DOFs: the shaft is massless; node 1 has m and Jt, node 2 has m_b on x only
     * (row and column): massless = node 0 (4), node 2 y, rx, ry (3). */
    unsigned char mask[N];
    T_CHECK_EQ(core_model_massless_dofs(m, mask), 7);
    T_CHECK_EQ(mask[x2], 0);
    T_CHECK_EQ(mask[y2], 1);
    T_CHECK_EQ(mask[x1], 0);
    T_CHECK_EQ(mask[core_dof(0, CORE_DOF_RY)], 1);
    T_CHECK_EQ(core_model_assemble(m, NAN, NULL, NULL, NULL, Kn, NULL), CORE_E_NONFINITE);
    core_model_destroy(m);
}

T_TEST(fe_massless_dofs_speed_table)
{
    /* A bearing m that is zero at one table row but not at another still has mass. A body
     * with mass but no Jt leaves its tilts massless. */
    core_section s = steel(2.0, 0.3, 0.0, 1);
    s.rho = 0.0;
    core_unit u = bare_unit(&s, 1, CORE_THEORY_EULER_BERNOULLI);
    core_bearing_coef tab[2];
    memset(tab, 0, sizeof tab);
    tab[0].omega = 0.0;
    tab[1].omega = 50.0;
    tab[1].m[1][0] = 2.5; /* couples y row with x column */
    core_bearing br;
    memset(&br, 0, sizeof br);
    strcpy(br.name, "b");
    br.z = 2.0;
    br.n_table = 2;
    br.table = tab;
    core_rigid_body rb;
    memset(&rb, 0, sizeof rb);
    strcpy(rb.name, "disk");
    rb.mass = 10.0;
    u.bearings = &br;
    u.n_bearings = 1;
    u.bodies = &rb;
    u.n_bodies = 1;
    core_model *m = NULL;
    T_CHECK_EQ(core_model_create(&u, &m, NULL), CORE_OK);
    if (!m)
        return;
    unsigned char mask[8];
    T_CHECK_EQ(core_model_massless_dofs(m, mask), 4);
    T_CHECK_EQ(mask[0] + mask[1], 0);
    T_CHECK_EQ(mask[2] + mask[3], 2);
    T_CHECK_EQ(mask[4] + mask[5], 0);
    T_CHECK_EQ(mask[6] + mask[7], 2);
    core_model_destroy(m);
}

T_TEST(fe_unbalance_force_vector)
{
    /* MODEL §4: m e w^2 e^{i phi} (1, -i) on x, y of each body's node. */
    core_section s = steel(1.0, 0.1, 0.0, 2);
    core_unit u = bare_unit(&s, 1, CORE_THEORY_TIMOSHENKO);
    core_rigid_body rb[2];
    memset(rb, 0, sizeof rb);
    rb[0].z = 0.5;
    rb[0].mass = 12.5;
    rb[0].unb_eccentricity = 3.1e-4;
    rb[0].unb_phase = 0.7;
    rb[1].z = 0.5;
    rb[1].mass = 4.0;
    rb[1].unb_eccentricity = 1e-4;
    rb[1].unb_phase = -2.0;
    u.bodies = rb;
    u.n_bodies = 2;
    core_model *m = NULL;
    T_CHECK_EQ(core_model_create(&u, &m, NULL), CORE_OK);
    if (!m)
        return;
    double complex F[12];
    double w = 77.7;
    core_model_unbalance_force(m, w, F);
    double complex f = 12.5 * 3.1e-4 * w * w * cexp(0.7 * I) + 4.0e-4 * w * w * cexp(-2.0 * I);
    T_CHECK_REL(creal(F[4]), creal(f), 1e-14);
    T_CHECK_REL(cimag(F[4]), cimag(f), 1e-14);
    T_CHECK_REL(creal(F[5]), cimag(f), 1e-14);
    T_CHECK_REL(cimag(F[5]), -creal(f), 1e-14);
    T_CHECK_EQ(cabs(F[0]) + cabs(F[6]) + cabs(F[8]) == 0.0, 1);
    core_model_destroy(m);
}

T_TEST(fe_error_paths)
{
    core_section s = steel(1.5, 0.1, 0.0, 4);
    core_unit u = bare_unit(&s, 1, CORE_THEORY_TIMOSHENKO);
    core_rigid_body rb;
    memset(&rb, 0, sizeof rb);
    strcpy(rb.name, "generator rotor");
    rb.z = -0.01;
    rb.mass = 1.0;
    u.bodies = &rb;
    u.n_bodies = 1;
    core_model *m = (core_model *)&u; /* must be reset to NULL on failure */
    core_err err;
    core_err_clear(&err);
    T_CHECK_EQ(core_model_create(&u, &m, &err), CORE_E_INVALID);
    T_CHECK(m == NULL);
    T_CHECK_STR(err.where, "generator rotor");
    rb.z = 1.5 + 2e-9;
    core_err_clear(&err);
    T_CHECK_EQ(core_model_create(&u, &m, &err), CORE_E_INVALID);
    T_CHECK_STR(err.where, "generator rotor");
    rb.z = 1.5 + 5e-10; /* within the merge tolerance: on the shaft end */
    T_CHECK_EQ(core_model_create(&u, &m, NULL), CORE_OK);
    if (m)
        T_CHECK_EQ(core_model_body_node(m, 0), 4);
    core_model_destroy(m);
    rb.z = 0.3;
    /* Bearing off the shaft, unnamed: where names it by index. */
    core_bearing br;
    memset(&br, 0, sizeof br);
    br.z = 7.0;
    u.bearings = &br;
    u.n_bearings = 1;
    core_err_clear(&err);
    T_CHECK_EQ(core_model_create(&u, &m, &err), CORE_E_INVALID);
    T_CHECK_STR(err.where, "bearing 0");
    br.z = 1.5;
    /* Non-finite inputs. */
    br.coef.k[1][0] = INFINITY;
    T_CHECK_EQ(core_model_create(&u, &m, NULL), CORE_E_INVALID);
    br.coef.k[1][0] = 0.0;
    s.E = NAN;
    core_err_clear(&err);
    T_CHECK_EQ(core_model_create(&u, &m, &err), CORE_E_INVALID);
    T_CHECK_STR(err.where, "section 0");
    s.E = 2.11e11;
    rb.jp = NAN;
    T_CHECK_EQ(core_model_create(&u, &m, NULL), CORE_E_INVALID);
    rb.jp = 0.0;
    u.has_generator = 1;
    u.generator.hub_z = NAN;
    core_err_clear(&err);
    T_CHECK_EQ(core_model_create(&u, &m, &err), CORE_E_INVALID);
    T_CHECK_STR(err.where, "generator");
    u.generator.hub_z = 0.75;
    u.has_turbine = 1;
    u.turbine.z = 1.6;
    core_err_clear(&err);
    T_CHECK_EQ(core_model_create(&u, &m, &err), CORE_E_INVALID);
    T_CHECK_STR(err.where, "turbine");
    u.turbine.z = 1.5;
    /* Bad data: inner >= outer diameter, zero elements, unsorted table. */
    s.inner_diameter = 0.1;
    T_CHECK_EQ(core_model_create(&u, &m, NULL), CORE_E_INVALID);
    s.inner_diameter = 0.0;
    s.elements = 0;
    T_CHECK_EQ(core_model_create(&u, &m, NULL), CORE_E_INVALID);
    s.elements = 4;
    core_bearing_coef tab[2];
    memset(tab, 0, sizeof tab);
    tab[0].omega = 5.0;
    tab[1].omega = 5.0;
    br.table = tab;
    br.n_table = 2;
    T_CHECK_EQ(core_model_create(&u, &m, NULL), CORE_E_INVALID);
    br.n_table = 0;
    T_CHECK_EQ(core_model_create(&u, &m, NULL), CORE_OK);
    core_model_destroy(m);
    T_CHECK_EQ(core_model_create(NULL, &m, NULL), CORE_E_INVALID);
}

T_TEST(fe_node_limit)
{
    /* CORE_MAX_NODES - 1 elements = CORE_MAX_NODES nodes is the limit; one element more, or a
     * component splitting an element, exceed it. */
    core_section s[2] = {steel(1.0, 0.1, 0.0, CORE_MAX_NODES / 2),
                         steel(1.0, 0.1, 0.0, CORE_MAX_NODES / 2 - 1)};
    core_unit u = bare_unit(s, 2, CORE_THEORY_EULER_BERNOULLI);
    core_model *m = NULL;
    T_CHECK_EQ(core_model_create(&u, &m, NULL), CORE_OK);
    if (m)
        T_CHECK_EQ(core_model_n_nodes(m), CORE_MAX_NODES);
    core_model_destroy(m);
    core_rigid_body rb;
    memset(&rb, 0, sizeof rb);
    rb.z = 0.00037;
    u.bodies = &rb;
    u.n_bodies = 1;
    core_err err;
    core_err_clear(&err);
    T_CHECK_EQ(core_model_create(&u, &m, &err), CORE_E_LIMIT);
    T_CHECK(m == NULL);
    u.n_bodies = 0;
    s[1].elements = CORE_MAX_NODES / 2;
    T_CHECK_EQ(core_model_create(&u, &m, NULL), CORE_E_LIMIT);
    s[1].elements = (size_t)-1 / 2;
    T_CHECK_EQ(core_model_create(&u, &m, NULL), CORE_E_LIMIT);
}

T_TEST(fe_create_out_of_memory)
{
    core_section s[2] = {steel(0.9, 0.3, 0.1, 3), steel(1.1, 0.2, 0.0, 2)};
    core_unit u = bare_unit(s, 2, CORE_THEORY_TIMOSHENKO);
    core_bearing_coef tab[2] = {coef_row(1.0, 1e8), coef_row(9.0, 2e8)};
    core_bearing br[2];
    memset(br, 0, sizeof br);
    br[0].n_table = 2;
    br[0].table = tab;
    br[1].z = 2.0;
    core_rigid_body rb;
    memset(&rb, 0, sizeof rb);
    rb.z = 0.45;
    rb.mass = 2.0;
    u.bearings = br;
    u.n_bearings = 2;
    u.bodies = &rb;
    u.n_bodies = 1;
    int ok = 0;
    for (long n = 1; n < 100 && !ok; n++) {
        core_model *m = NULL;
        core_err err;
        core_err_clear(&err);
        core_fault_arm(n);
        core_code rc = core_model_create(&u, &m, &err);
        int hit = core_fault_hit();
        core_fault_arm(0);
        if (hit) {
            T_CHECK_EQ(rc, CORE_E_NOMEM);
            T_CHECK(m == NULL);
        } else {
            T_CHECK_EQ(rc, CORE_OK);
            ok = 1;
        }
        core_model_destroy(m);
    }
    T_CHECK(ok);
}

/* Lowest x-plane natural frequency (Hz) of a pinned-pinned shaft (x DOFs of the end nodes
 * removed) from the generalized symmetric eigenproblem on the x-plane DOFs (x, ry). */
static double pinned_f1(core_theory theory, size_t elements)
{
    core_section s = {0.5, 0.1, 0.0, 2.11e11, 8.12e10, 7810.0, elements};
    core_unit u = bare_unit(&s, 1, theory);
    core_model *m = NULL;
    if (core_model_create(&u, &m, NULL) != CORE_OK)
        return NAN;
    size_t n = core_model_n_dof(m), nn = core_model_n_nodes(m);
    double *K = malloc(n * n * sizeof *K), *M = malloc(n * n * sizeof *M);
    size_t *idx = malloc(n * sizeof *idx), r = 0;
    for (size_t i = 0; i < nn; i++) {
        if (i != 0 && i != nn - 1)
            idx[r++] = core_dof(i, CORE_DOF_X);
        idx[r++] = core_dof(i, CORE_DOF_RY);
    }
    double *Kr = malloc(r * r * sizeof *Kr), *Mr = malloc(r * r * sizeof *Mr);
    double *ev = malloc(r * sizeof *ev), f1 = NAN;
    if (core_model_assemble(m, 0.0, M, NULL, NULL, K, NULL) == CORE_OK) {
        for (size_t j = 0; j < r; j++)
            for (size_t i = 0; i < r; i++) {
                Kr[i + j * r] = K[idx[i] + idx[j] * n];
                Mr[i + j * r] = M[idx[i] + idx[j] * n];
            }
        if (LAPACKE_dsygv(LAPACK_COL_MAJOR, 1, 'N', 'U', (int)r, Kr, (int)r, Mr, (int)r, ev) == 0)
            f1 = sqrt(ev[0]) / (2.0 * PI);
    }
    free(ev);
    free(Mr);
    free(Kr);
    free(idx);
    free(M);
    free(K);
    core_model_destroy(m);
    return f1;
}

T_TEST(fe_simply_supported_frequencies)
{
    /* docs/benchmarks.md §3.2 (L = 0.5 m, d = 0.1 m): Rayleigh beam (our Euler-Bernoulli keeps
     * rotary inertia) 806.571 Hz, to about 1e-6 with 40 elements; Timoshenko closed form
     * 780.103 Hz. The [R] FE values (780.144, 780.105, 780.095, 780.093 Hz at 20-160
     * elements) sit about 1.5e-5 low because of its 1e13 N/m pin springs; with exact pins (DOFs
     * removed, here) the FE converges from above to the closed form: the h^2 Richardson
     * extrapolation of 80 and 160 elements lands on 780.103. */
    T_CHECK_REL(pinned_f1(CORE_THEORY_EULER_BERNOULLI, 40), 806.571, 1e-6);
    double t20 = pinned_f1(CORE_THEORY_TIMOSHENKO, 20), t40 = pinned_f1(CORE_THEORY_TIMOSHENKO, 40);
    double t80 = pinned_f1(CORE_THEORY_TIMOSHENKO, 80),
           t160 = pinned_f1(CORE_THEORY_TIMOSHENKO, 160);
    T_CHECK_REL(t40, 780.105, 2e-5);
    T_CHECK_REL(t40, 780.103, 1e-4);
    T_CHECK(t20 > t40 && t40 > t80 && t80 > t160 && t160 > 780.103);
    T_CHECK_REL(t160 - (t80 - t160) / 3.0, 780.103, 2e-6);
}

/* Issue 16 item 5: the thesis' simplest FE model (Euler-Bernoulli without rotary inertia and
 * gyroscopics) and a lumped-mass option, element level: rigid-body forms and zero ge. */
T_TEST(fe_element_no_rotary_and_lumped)
{
    core_section s = steel(0.2385, 0.3175, 0.1123, 1);
    core_fe_section_props p;
    core_fe_section_props_of(&s, &p);
    double L = 0.2385, ke0[64], ke[64], me[64], ge[64], tx[8], ry[8], rx[8];
    rigid_vectors(L, tx, ry, rx);
    core_fe_shaft_element(&s, L, CORE_THEORY_EULER_BERNOULLI, 0, ke0, NULL, NULL);
    for (unsigned opts = 1; opts < 4; opts++) {
        core_fe_shaft_element(&s, L, CORE_THEORY_EULER_BERNOULLI, opts, ke, me, ge);
        int lump = (opts & CORE_FE_LUMPED) != 0, rot = !(opts & CORE_FE_NO_ROTARY);
        T_CHECK_EQ(memcmp(ke, ke0, sizeof ke), 0); /* stiffness unchanged */
        T_CHECK_REL(form(8, me, tx, tx), s.rho * p.area * L, 1e-13);
        /* rotation about the first node: rho A L^3 / 3 (consistent) or rho A L / 2 L^2
         * (lumped: the second node's half mass at distance L), plus rho I L with rotary
         * inertia */
        double trans = lump ? 0.5 * s.rho * p.area * L * L * L : s.rho * p.area * L * L * L / 3;
        double want = trans + (rot ? s.rho * p.inertia * L : 0.0);
        T_CHECK_REL(form(8, me, ry, ry), want, 1e-13);
        T_CHECK_REL(form(8, me, rx, rx), want, 1e-13);
        double off = 0.0, gmax = 0.0;
        for (int i = 0; i < 8; i++)
            for (int j = 0; j < 8; j++) {
                if (i != j)
                    off = fmax(off, fabs(me[i + 8 * j]));
                gmax = fmax(gmax, fabs(ge[i + 8 * j]));
            }
        if (lump)
            T_CHECK_EQ(off == 0.0, 1);
        if (rot)
            T_CHECK_REL(form(8, ge, rx, ry), s.rho * p.polar * L, 1e-13);
        else
            T_CHECK_EQ(gmax == 0.0, 1);
    }
}

/* The lowest nf x-plane natural frequencies (Hz) of unit u pinned at both ends (x DOFs of the
 * end nodes removed); DOFs without mass (rotations of a lumped model without rotary inertia)
 * are condensed statically (exact: they carry no inertia load). 0 on success. */
static int pinned_freqs(const core_unit *u, size_t nf, double *f)
{
    core_model *m = NULL;
    if (core_model_create(u, &m, NULL) != CORE_OK)
        return -1;
    size_t n = core_model_n_dof(m), nn = core_model_n_nodes(m), na = 0, nb = 0;
    double *K = malloc(n * n * sizeof *K), *M = malloc(n * n * sizeof *M);
    size_t *ia = malloc(n * sizeof *ia), *ib = malloc(n * sizeof *ib);
    double *Ka = malloc(n * n * sizeof *Ka), *Ma = malloc(n * n * sizeof *Ma);
    double *Kb = malloc(n * n * sizeof *Kb), *Kab = malloc(n * n * sizeof *Kab);
    double *ev = malloc(n * sizeof *ev);
    int rc = -1;
    if (core_model_assemble(m, 0.0, M, NULL, NULL, K, NULL) != CORE_OK)
        goto out;
    for (size_t i = 0; i < nn; i++) {
        size_t d[2] = {core_dof(i, CORE_DOF_X), core_dof(i, CORE_DOF_RY)};
        for (int k = (i == 0 || i == nn - 1); k < 2; k++) {
            if (M[d[k] + d[k] * n] > 0.0)
                ia[na++] = d[k];
            else
                ib[nb++] = d[k];
        }
    }
    for (size_t j = 0; j < na; j++)
        for (size_t i = 0; i < na; i++) {
            Ka[i + j * na] = K[ia[i] + ia[j] * n];
            Ma[i + j * na] = M[ia[i] + ia[j] * n];
        }
    if (nb > 0) {
        /* Ka -= Kab^T Kb^-1 Kab */
        for (size_t j = 0; j < nb; j++)
            for (size_t i = 0; i < nb; i++)
                Kb[i + j * nb] = K[ib[i] + ib[j] * n];
        for (size_t j = 0; j < na; j++)
            for (size_t i = 0; i < nb; i++)
                Kab[i + j * nb] = K[ib[i] + ia[j] * n];
        double *X = malloc(nb * na * sizeof *X);
        memcpy(X, Kab, nb * na * sizeof *X);
        int info = LAPACKE_dposv(LAPACK_COL_MAJOR, 'U', (int)nb, (int)na, Kb, (int)nb, X, (int)nb);
        for (size_t j = 0; j < na && info == 0; j++)
            for (size_t i = 0; i < na; i++) {
                double sum = 0.0;
                for (size_t k = 0; k < nb; k++)
                    sum += Kab[k + i * nb] * X[k + j * nb];
                Ka[i + j * na] -= sum;
            }
        free(X);
        if (info != 0)
            goto out;
    }
    if (nf <= na &&
        LAPACKE_dsygv(LAPACK_COL_MAJOR, 1, 'N', 'U', (int)na, Ka, (int)na, Ma, (int)na, ev) == 0) {
        for (size_t k = 0; k < nf; k++)
            f[k] = sqrt(ev[k]) / (2.0 * PI);
        rc = 0;
    }
out:
    free(ev);
    free(Kab);
    free(Kb);
    free(Ma);
    free(Ka);
    free(ib);
    free(ia);
    free(M);
    free(K);
    core_model_destroy(m);
    return rc;
}

/* Simply supported uniform shaft (docs/benchmarks.md §3.2's L = 0.5 m, d = 0.1 m), Euler-Bernoulli
 * without rotary inertia:
 *   consistent mass: converges from above (h^4) to the classical f_n = (n pi / L)^2
 *     sqrt(E I / (rho A)) / (2 pi);
 *   lumped mass without rotary inertia: N - 1 equal masses rho A L / N on a beam whose
 *     condensed stiffness is exact (cubic elements), so the discrete modes are sin(n pi z / L)
 *     at the nodes and, from the Fourier series of the pinned beam's flexibility with the
 *     aliases k = 2 p N +- n of mode n,
 *       f_n = f_n,classical / (n^2 sqrt(sum_k k^-4)),  k in {n, 2N - n, 2N + n, 4N - n, ...},
 *     exact for every N (converges from below, h^2);
 *   lumped with rotary inertia: below the consistent Rayleigh beam f_n / sqrt(1 + (n pi r /
 *     L)^2), r^2 = I / A, converging to it. */
T_TEST(fe_simply_supported_no_rotary_and_lumped)
{
    core_section s = {0.5, 0.1, 0.0, 2.11e11, 8.12e10, 7810.0, 40};
    core_unit u = bare_unit(&s, 1, CORE_THEORY_EULER_BERNOULLI);
    core_fe_section_props p;
    core_fe_section_props_of(&s, &p);
    double c = sqrt(s.E * p.inertia / (s.rho * p.area)) / (2 * PI), L = s.length;
    double fc[3], f[3];
    for (int n = 1; n <= 3; n++)
        fc[n - 1] = pow(n * PI / L, 2) * c;
    u.no_rotary_inertia = 1;
    T_CHECK_EQ(pinned_freqs(&u, 3, f), 0);
    for (int k = 0; k < 3; k++) {
        /* h^4: 2.6e-8 for mode 1 at 40 elements, growing like n^4 */
        T_CHECK_REL(f[k], fc[k], 4e-8 * pow(k + 1, 4));
        T_CHECK(f[k] >= fc[k]);
    }
    printf("note EB no rotary 40 el: %.6f %.6f %.6f Hz (closed %.6f %.6f %.6f)\n", f[0], f[1], f[2],
           fc[0], fc[1], fc[2]);
    u.shaft_mass = CORE_MASS_LUMPED;
    for (size_t N = 8; N <= 32; N *= 2) {
        s.elements = N;
        T_CHECK_EQ(pinned_freqs(&u, 3, f), 0);
        for (int n = 1; n <= 3; n++) {
            double sum = pow(n, -4.0);
            for (int q = 1; q < 2000; q++)
                sum += pow(2.0 * q * N - n, -4.0) + pow(2.0 * q * N + n, -4.0);
            double want = fc[n - 1] / (n * n * sqrt(sum));
            T_CHECK_REL(f[n - 1], want, 1e-10);
            T_CHECK(f[n - 1] < fc[n - 1]);
        }
    }
    /* with rotary inertia: Rayleigh beam closed form */
    u.no_rotary_inertia = 0;
    double f40[1], f80[1], ray = fc[0] / sqrt(1 + pow(PI / L, 2) * p.inertia / p.area);
    s.elements = 40;
    T_CHECK_EQ(pinned_freqs(&u, 1, f40), 0);
    s.elements = 80;
    T_CHECK_EQ(pinned_freqs(&u, 1, f80), 0);
    T_CHECK(f40[0] < f80[0] && f80[0] < ray);
    T_CHECK_REL(f80[0] + (f80[0] - f40[0]) / 3.0, ray, 1e-5); /* h^2 Richardson */
    /* a bad mass model is refused, naming the field */
    u.shaft_mass = (core_shaft_mass)7;
    core_model *m = NULL;
    core_err e;
    core_err_clear(&e);
    T_CHECK_EQ(core_model_create(&u, &m, &e), CORE_E_INVALID);
    T_CHECK_STR(e.where, "mass");
}

/* Without rotary inertia there are no gyroscopics: G of a bare shaft is zero (with it, not). */
T_TEST(fe_no_rotary_no_gyroscopic)
{
    core_section s = steel(1.2, 0.2, 0.05, 6);
    for (int lump = 0; lump < 2; lump++) {
        for (int rot = 0; rot < 2; rot++) {
            core_unit u = bare_unit(&s, 1, CORE_THEORY_TIMOSHENKO);
            u.no_rotary_inertia = !rot;
            u.shaft_mass = lump ? CORE_MASS_LUMPED : CORE_MASS_CONSISTENT;
            core_model *m = NULL;
            T_CHECK_EQ(core_model_create(&u, &m, NULL), CORE_OK);
            if (!m)
                continue;
            size_t n = core_model_n_dof(m);
            double *G = malloc(n * n * sizeof *G), gmax = 0.0;
            T_CHECK_EQ(core_model_assemble(m, 10.0, NULL, NULL, G, NULL, NULL), CORE_OK);
            for (size_t i = 0; i < n * n; i++)
                gmax = fmax(gmax, fabs(G[i]));
            T_CHECK_EQ(gmax > 0.0, rot);
            free(G);
            core_model_destroy(m);
        }
    }
}
