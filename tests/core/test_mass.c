/* tests/core/test_mass.c — mass properties of a rotor (core/mass.c) against hand-worked hollow
 * cylinders and, independently, against the assembled FE matrices: the mass matrix's form on
 * the rigid translation is the total mass, on the rigid tilt about the centre of gravity the
 * transverse moment there, and the gyroscopic matrix's form on the two rigid tilts the polar
 * moment (MODEL §2). */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "core/const.h"
#include "core/fe.h"
#include "core/mass.h"
#include "tests/t.h"

/* a^T A b of an n x n column-major matrix */
static double form(size_t n, const double *A, const double *a, const double *b)
{
    double s = 0.0;
    for (size_t j = 0; j < n; j++)
        for (size_t i = 0; i < n; i++)
            s += a[i] * A[i + n * j] * b[j];
    return s;
}

/* Two sections (solid 0.5 m OD, 1.2 m, 3 elements; hollow 0.4 / 0.1 m, 2.0 m, 4 elements) and
 * two rigid bodies (a generator rotor at 0.8 m, a runner at the bottom end 3.2 m). */
static core_unit test_unit(core_section *s, core_rigid_body *b, core_bearing *br)
{
    core_section s0 = {1.2, 0.5, 0.0, 2.1e11, 8.1e10, 7850.0, 3};
    core_section s1 = {2.0, 0.4, 0.1, 2.1e11, 8.1e10, 7850.0, 4};
    s[0] = s0;
    s[1] = s1;
    memset(b, 0, 2 * sizeof *b);
    b[0].z = 0.8;
    b[0].mass = 12000.0;
    b[0].jp = 9000.0;
    b[0].jt = 4600.0;
    b[1].z = 3.2;
    b[1].mass = 3500.0;
    b[1].jp = 1400.0;
    b[1].jt = 800.0;
    memset(br, 0, 2 * sizeof *br);
    br[0].z = 0.0;
    br[1].z = 2.6;
    for (int i = 0; i < 2; i++)
        br[i].coef.k[0][0] = br[i].coef.k[1][1] = 1e9;
    core_unit u;
    memset(&u, 0, sizeof u);
    u.theory = CORE_THEORY_TIMOSHENKO;
    u.sections = s;
    u.n_sections = 2;
    u.bodies = b;
    u.n_bodies = 2;
    u.bearings = br;
    u.n_bearings = 2;
    return u;
}

T_TEST(mass_hollow_cylinders_by_hand)
{
    core_section s[2];
    core_rigid_body b[2];
    core_bearing br[2];
    core_unit u = test_unit(s, b, br);
    core_mass_props p;
    core_err err;
    core_err_clear(&err);
    T_CHECK_EQ(core_mass_properties(&u, &p, &err), CORE_OK);
    double m0 = 7850.0 * CORE_PI * 0.25 / 4 * 1.2;          /* solid 0.5 m */
    double m1 = 7850.0 * CORE_PI * (0.16 - 0.01) / 4 * 2.0; /* hollow 0.4 / 0.1 m */
    double m = m0 + m1 + 15500.0;
    T_CHECK_REL(p.shaft_mass, m0 + m1, 1e-14);
    T_CHECK_REL(p.mass, m, 1e-14);
    T_CHECK_REL(p.weight, m * 9.80665, 1e-14);
    double zc = (m0 * 0.6 + m1 * 2.2 + 12000.0 * 0.8 + 3500.0 * 3.2) / m;
    T_CHECK_REL(p.z_cg, zc, 1e-14);
    T_CHECK_REL(p.jp, m0 * 0.25 / 8 + m1 * 0.17 / 8 + 10400.0, 1e-14);
    double jt = m0 * (0.25 / 16 + 1.44 / 12) + m0 * (0.6 - zc) * (0.6 - zc) +
                m1 * (0.17 / 16 + 4.0 / 12) + m1 * (2.2 - zc) * (2.2 - zc) + 4600.0 +
                12000.0 * (0.8 - zc) * (0.8 - zc) + 800.0 + 3500.0 * (3.2 - zc) * (3.2 - zc);
    T_CHECK_REL(p.jt_cg, jt, 1e-13);
    /* a massless rotor has no centre of gravity */
    s[0].rho = s[1].rho = 0;
    b[0].mass = b[1].mass = 0;
    core_err_clear(&err);
    T_CHECK_EQ(core_mass_properties(&u, &p, &err), CORE_E_INVALID);
}

T_TEST(mass_properties_match_the_fe_matrices)
{
    core_section s[2];
    core_rigid_body b[2];
    core_bearing br[2];
    core_unit u = test_unit(s, b, br);
    core_mass_props p;
    core_model *model = NULL;
    T_CHECK_EQ(core_mass_properties(&u, &p, NULL), CORE_OK);
    T_CHECK_EQ(core_model_create(&u, &model, NULL), CORE_OK);
    if (!model)
        return;
    size_t n = core_model_n_dof(model), nn = core_model_n_nodes(model);
    double *M = calloc(n * n, sizeof *M), *G = calloc(n * n, sizeof *G);
    double *t = calloc(n, sizeof *t), *ry = calloc(n, sizeof *ry), *rx = calloc(n, sizeof *rx);
    T_CHECK(M && G && t && ry && rx);
    if (M && G && t && ry && rx) {
        T_CHECK_EQ(core_model_assemble(model, 0.0, M, NULL, G, NULL, NULL), CORE_OK);
        for (size_t i = 0; i < nn; i++) {
            double a = core_model_node_z(model, i) - p.z_cg;
            t[core_dof(i, CORE_DOF_X)] = 1.0;
            /* tilt about y through the CG: x = (z - z_cg), ry = 1; about x: y = -(z - z_cg) */
            ry[core_dof(i, CORE_DOF_X)] = a;
            ry[core_dof(i, CORE_DOF_RY)] = 1.0;
            rx[core_dof(i, CORE_DOF_Y)] = -a;
            rx[core_dof(i, CORE_DOF_RX)] = 1.0;
        }
        T_CHECK_REL(form(n, M, t, t), p.mass, 1e-12);
        T_CHECK_ABS(form(n, M, t, ry), 0.0, 1e-9 * p.mass); /* the CG: no first moment */
        T_CHECK_REL(form(n, M, ry, ry), p.jt_cg, 1e-12);
        T_CHECK_REL(form(n, G, rx, ry), p.jp, 1e-12);
    }
    free(M);
    free(G);
    free(t);
    free(ry);
    free(rx);
    core_model_destroy(model);
}
