/* tests/core/test_bearing_plain.c — plain journal bearings: Ocvirk closed form
 * (docs/benchmarks.md §4.1), Lund & Thomsen tables (§4.2), short-bearing limit, mesh convergence,
 * Petroff loss, error paths. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "core/bearing_plain.h"
#include "core/mem.h"
#include "tests/t.h"

#define PT_PI 3.14159265358979323846

static core_plain_geom friswell_geom(core_plain_model model)
{
    /* Friswell et al. (2010) Ex. 5.5.1: D = 100 mm, L = 30 mm, c = 0.1 mm, eta = 0.1 Pa s */
    core_plain_geom g = {model, 0.1, 0.03, 1e-4, 0.1, 0, 0, 0};
    return g;
}

T_TEST(bearing_plain_ocvirk_friswell_1500rpm)
{
    core_plain_geom g = friswell_geom(CORE_PLAIN_SHORT);
    core_err err;
    core_err_clear(&err);
    core_bearing_plain_ws *ws = core_bearing_plain_ws_create(&g, NULL, &err);
    T_CHECK(ws != NULL);
    T_CHECK_EQ(core_bearing_plain_n_films(ws), 0);
    /* f0 = 525 N acting downward on the journal: the journal pushes the bearing down */
    double load[2] = {0, -525}, om = 1500 * PT_PI / 30;
    core_bearing_result r;
    T_CHECK_EQ(core_bearing_plain_solve(ws, om, load, &r, &err), CORE_OK);
    /* docs/benchmarks.md §4.1 worked example, full precision */
    T_CHECK_ABS(r.eccentricity_ratio, 0.266298, 1e-6);
    T_CHECK_ABS(r.attitude, 1.232552, 1e-6);
    T_CHECK_REL(r.coef.k[0][0], 12.80796e6, 1e-6);
    T_CHECK_REL(r.coef.k[0][1], 16.39359e6, 1e-6);
    T_CHECK_REL(r.coef.k[1][0], -25.06039e6, 1e-6);
    T_CHECK_REL(r.coef.k[1][1], 8.81530e6, 1e-6);
    T_CHECK_REL(r.coef.c[0][0], 232.8969e3, 1e-6);
    T_CHECK_REL(r.coef.c[0][1], -81.9244e3, 1e-6);
    T_CHECK_REL(r.coef.c[1][0], -81.9244e3, 1e-6);
    T_CHECK_REL(r.coef.c[1][1], 294.9116e3, 1e-6);
    /* journal centre x/c = +0.2512, y/c = -0.0884 [R] */
    T_CHECK_ABS(r.ex / g.clearance, 0.2512, 1e-4);
    T_CHECK_ABS(r.ey / g.clearance, -0.0884, 1e-4);
    T_CHECK_REL(r.min_film, g.clearance * (1 - r.eccentricity_ratio), 1e-12);
    /* Sommerfeld root: S_s = D w eta L^3 / (8 c^2 f0) = 1.009798 */
    double e = r.eccentricity_ratio, q = 1 - e * e;
    T_CHECK_REL(q * q / (e * sqrt(PT_PI * PT_PI * q + 16 * e * e)), 1.009798, 1e-6);
    /* Petroff power for the full film: 2 pi eta R^3 w^2 L / (c sqrt(1 - e^2)) */
    T_CHECK_REL(r.power_loss, 2 * PT_PI * 0.1 * pow(0.05, 3) * om * om * 0.03 / (1e-4 * sqrt(q)),
                1e-12);
    /* Ocvirk peak pressure, independent: maximize sin t / (1 + e cos t)^3 by a fine scan */
    double best = 0;
    for (int i = 0; i < 200000; i++) {
        double t = PT_PI * i / 200000.0, v = sin(t) / pow(1 + e * cos(t), 3);
        best = v > best ? v : best;
    }
    T_CHECK_REL(r.max_pressure, 3 * 0.1 * om / 1e-8 * 0.25 * 0.03 * 0.03 * e * best, 1e-8);
    core_bearing_plain_ws_destroy(ws);
}

T_TEST(bearing_plain_ocvirk_friswell_2000rpm_and_load_direction)
{
    core_plain_geom g = friswell_geom(CORE_PLAIN_SHORT);
    core_bearing_plain_ws *ws = core_bearing_plain_ws_create(&g, NULL, NULL);
    double load[2] = {0, -525}, om = 2000 * PT_PI / 30;
    core_bearing_result r, s;
    T_CHECK_EQ(core_bearing_plain_solve(ws, om, load, &r, NULL), CORE_OK);
    /* docs/benchmarks.md §4.1, 2000 rpm row [D], 5 digits */
    T_CHECK_ABS(r.eccentricity_ratio, 0.212571, 1e-6);
    T_CHECK_ABS(r.attitude * 180 / PT_PI, 74.518, 1e-3);
    T_CHECK_REL(r.coef.k[0][0], 13.005e6, 5e-4);
    T_CHECK_REL(r.coef.k[0][1], 22.025e6, 5e-4);
    T_CHECK_REL(r.coef.k[1][0], -28.957e6, 5e-4);
    T_CHECK_REL(r.coef.k[1][1], 8.021e6, 5e-4);
    T_CHECK_REL(r.coef.c[0][0], 224.87e3, 5e-4);
    T_CHECK_REL(r.coef.c[0][1], -62.28e3, 5e-4);
    T_CHECK_REL(r.coef.c[1][1], 261.98e3, 5e-4);
    /* the same load turned by a = 0.7385 rad: everything turns with it, K' = Q K Q^T */
    double a = 0.7385, ca = cos(a), sa = sin(a);
    double l2[2] = {ca * load[0] - sa * load[1], sa * load[0] + ca * load[1]};
    T_CHECK_EQ(core_bearing_plain_solve(ws, om, l2, &s, NULL), CORE_OK);
    double Q[2][2] = {{ca, -sa}, {sa, ca}};
    for (int i = 0; i < 2; i++)
        for (int j = 0; j < 2; j++) {
            double kr = 0, cr = 0;
            for (int p = 0; p < 2; p++)
                for (int q = 0; q < 2; q++) {
                    kr += Q[i][p] * r.coef.k[p][q] * Q[j][q];
                    cr += Q[i][p] * r.coef.c[p][q] * Q[j][q];
                }
            T_CHECK_REL(s.coef.k[i][j], kr, 1e-9);
            T_CHECK_REL(s.coef.c[i][j], cr, 1e-9);
        }
    T_CHECK_REL(s.attitude, r.attitude, 1e-12);
    core_bearing_plain_ws_destroy(ws);
}

/* docs/benchmarks.md §4.1 dimensionless table [D]: columns eps, S_s, phi, a_xx a_xy a_yx a_yy,
 * b_xx b_xy b_yy */
static const double ocvirk_table[9][10] = {
    {0.1, 3.11011, 82.708, 2.5308, 9.7577, -10.3811, 1.3284, 19.7905, -2.5325, 20.4872},
    {0.2, 1.44888, 75.431, 2.4849, 4.5203, -5.7631, 1.4978, 9.5869, -2.4916, 10.9798},
    {0.3, 0.85507, 68.178, 2.4126, 2.6246, -4.4825, 1.7949, 6.0612, -2.4270, 8.1530},
    {0.4, 0.53552, 60.940, 2.3189, 1.5715, -4.0478, 2.2493, 4.2164, -2.3430, 7.0221},
    {0.5, 0.33316, 53.680, 2.2099, 0.8577, -3.9766, 2.9233, 3.0539, -2.2450, 6.6148},
    {0.6, 0.19644, 46.321, 2.0917, 0.3071, -4.1377, 3.9512, 2.2389, -2.1380, 6.6507},
    {0.7, 0.10356, 38.704, 1.9695, -0.1734, -4.5347, 5.6594, 1.6240, -2.0267, 7.0987},
    {0.8, 0.04362, 30.500, 1.8477, -0.6739, -5.3264, 9.0423, 1.1281, -1.9151, 8.1768},
    {0.9, 0.01041, 20.826, 1.7294, -1.4213, -7.2637, 19.0955, 0.6869, -1.8059, 10.9978},
};

T_TEST(bearing_plain_ocvirk_table)
{
    core_plain_geom g = {CORE_PLAIN_SHORT, 0.2385, 0.0713, 1.37e-4, 0.0317, 0, 0, 0};
    core_bearing_plain_ws *ws = core_bearing_plain_ws_create(&g, NULL, NULL);
    double om = 123.4;
    for (int r = 0; r < 9; r++) {
        const double *row = ocvirk_table[r];
        double e = row[0], q = 1 - e * e;
        double ss = q * q / (e * sqrt(PT_PI * PT_PI * q + 16 * e * e));
        T_CHECK_ABS(ss, row[1], 5e-6 + 2e-5 * row[1]); /* table rounding */
        /* load giving this S_s: f0 = D w eta L^3 / (8 c^2 S_s) */
        double f0 =
            g.diameter * om * g.viscosity * pow(g.length, 3) / (8 * g.clearance * g.clearance * ss);
        double load[2] = {0, -f0};
        core_bearing_result res;
        T_CHECK_EQ(core_bearing_plain_solve(ws, om, load, &res, NULL), CORE_OK);
        T_CHECK_ABS(res.eccentricity_ratio, e, 1e-9);
        T_CHECK_ABS(res.attitude * 180 / PT_PI, row[2], 1e-3);
        double sk = g.clearance / f0, sc = g.clearance * om / f0;
        T_CHECK_ABS(res.coef.k[0][0] * sk, row[3], 1e-4 + 5e-5 * fabs(row[3]));
        T_CHECK_ABS(res.coef.k[0][1] * sk, row[4], 1e-4 + 5e-5 * fabs(row[4]));
        T_CHECK_ABS(res.coef.k[1][0] * sk, row[5], 1e-4 + 5e-5 * fabs(row[5]));
        T_CHECK_ABS(res.coef.k[1][1] * sk, row[6], 1e-4 + 5e-5 * fabs(row[6]));
        T_CHECK_ABS(res.coef.c[0][0] * sc, row[7], 1e-4 + 5e-5 * fabs(row[7]));
        T_CHECK_ABS(res.coef.c[0][1] * sc, row[8], 1e-4 + 5e-5 * fabs(row[8]));
        T_CHECK_ABS(res.coef.c[1][0] * sc, row[8], 1e-4 + 5e-5 * fabs(row[8]));
        T_CHECK_ABS(res.coef.c[1][1] * sc, row[9], 1e-4 + 5e-5 * fabs(row[9]));
    }
    core_bearing_plain_ws_destroy(ws);
}

/* docs/benchmarks.md §4.2, Lund & Thomsen (1978) two-axial-groove bearing, rows
 * (S, eps, phi, Kxx, Kxy, Kyx, Kyy, Bxx, Bxy, Byy), LT frame: x along the load. */
static const double lt_05[5][10] = {
    {1.656, 0.244, 65.85, 1.69, 5.06, -2.20, 1.95, 9.93, 2.15, 4.80},
    {0.917, 0.372, 57.45, 2.12, 4.01, -1.30, 1.85, 7.70, 2.06, 3.23},
    {0.580, 0.477, 51.01, 2.67, 3.70, -0.78, 1.75, 6.96, 1.94, 2.40},
    {0.379, 0.570, 45.43, 3.33, 3.64, -0.43, 1.68, 6.76, 1.87, 1.89},
    {0.244, 0.655, 40.25, 4.21, 3.74, -0.13, 1.64, 6.87, 1.82, 1.54},
};
static const double lt_10[5][10] = {
    {0.991, 0.150, 70.58, 1.56, 7.29, -2.16, 1.52, 14.66, 1.58, 4.49},
    {0.635, 0.224, 63.54, 1.62, 5.33, -1.57, 1.56, 10.80, 1.70, 3.41},
    {0.235, 0.460, 49.27, 2.19, 3.57, -0.80, 1.55, 7.36, 1.89, 2.19},
    {0.159, 0.559, 44.33, 2.73, 3.36, -0.48, 1.48, 6.94, 1.78, 1.74},
    {0.108, 0.650, 39.72, 3.45, 3.34, -0.23, 1.44, 6.89, 1.72, 1.43},
};

#define LT_TOL(ref) (0.06 + 0.06 * fabs(ref)) /* ROSS's tolerance, docs/benchmarks.md §4.2 */

static void lund_thomsen(double l_over_d, const double (*rows)[10], const core_bearing_opts *o)
{
    /* ROSS's case: D = 0.1 m, mu = 0.02 Pa s, 3000 rpm, c = 100 um; 160 deg lands between
     * 20 deg grooves at the horizontal split (0 and 180 deg), load vertical, downward */
    core_plain_geom g = {CORE_PLAIN_FINITE, 0.1, 0.1 * l_over_d, 1e-4, 0.02, 2,
                         20 * PT_PI / 180,  0};
    core_err err;
    core_err_clear(&err);
    core_bearing_plain_ws *ws = core_bearing_plain_ws_create(&g, o, &err);
    T_CHECK(ws != NULL);
    T_CHECK_EQ(core_bearing_plain_n_films(ws), 2);
    double N = 50, om = 2 * PT_PI * N, R = 0.05;
    for (int r = 0; r < 5; r++) {
        const double *row = rows[r];
        double W =
            0.02 * N * g.length * g.diameter * (R / g.clearance) * (R / g.clearance) / row[0];
        double load[2] = {0, -W};
        core_bearing_result res;
        T_CHECK_EQ(core_bearing_plain_solve(ws, om, load, &res, &err), CORE_OK);
        T_CHECK_ABS(res.eccentricity_ratio, row[1], 0.01);
        T_CHECK_ABS(res.attitude * 180 / PT_PI, row[2], 0.5);
        /* frame map: Kxx(LT) = k_yy, Kxy(LT) = -k_yx, Kyx(LT) = -k_xy, Kyy(LT) = k_xx */
        double s = g.clearance / W, sb = g.clearance * om / W;
        T_CHECK_ABS(res.coef.k[1][1] * s, row[3], LT_TOL(row[3]));
        T_CHECK_ABS(-res.coef.k[1][0] * s, row[4], LT_TOL(row[4]));
        T_CHECK_ABS(-res.coef.k[0][1] * s, row[5], LT_TOL(row[5]));
        T_CHECK_ABS(res.coef.k[0][0] * s, row[6], LT_TOL(row[6]));
        T_CHECK_ABS(res.coef.c[1][1] * sb, row[7], LT_TOL(row[7]));
        T_CHECK_ABS(-res.coef.c[1][0] * sb, row[8], LT_TOL(row[8]));
        T_CHECK_ABS(-res.coef.c[0][1] * sb, row[8], LT_TOL(row[8]));
        T_CHECK_ABS(res.coef.c[0][0] * sb, row[9], LT_TOL(row[9]));
        /* the film's damping is symmetric (Lund) */
        T_CHECK_REL(res.coef.c[0][1], res.coef.c[1][0], 1e-9);
        /* the minimum film lies on the lower land: exactly c (1 - eps) */
        T_CHECK_REL(res.min_film, g.clearance * (1 - res.eccentricity_ratio), 1e-12);
        T_CHECK(res.max_pressure > W / (g.length * g.diameter));
    }
    core_bearing_plain_ws_destroy(ws);
}

T_TEST(bearing_plain_lund_thomsen_ld05)
{
    lund_thomsen(0.5, lt_05, NULL);
}

T_TEST(bearing_plain_lund_thomsen_ld10)
{
    lund_thomsen(1.0, lt_10, NULL);
}

T_TEST(bearing_plain_lund_thomsen_fine_mesh)
{
    core_bearing_opts o = {0};
    o.n_theta = 240;
    o.n_z = 20;
    lund_thomsen(0.5, lt_05, &o);
}

/* Finite-difference model -> Ocvirk as L/D -> 0: eccentricity and attitude approach the
 * closed form monotonically (finite-length effects ~ (L/D)^2); the coefficients agree within
 * a few percent of the largest one, the rest being the FD model's cavitation-boundary
 * resolution at this mesh (180 x 10). */
static double short_gap(double l_over_d, double *eps_gap, double *att_gap)
{
    double D = 0.1385, c = 1.1e-4, eta = 0.0271, om = 187.3, e_target = 0.55;
    core_plain_geom gf = {CORE_PLAIN_FINITE, D, D * l_over_d, c, eta, 0, 0, 0};
    core_plain_geom gs = gf;
    gs.model = CORE_PLAIN_SHORT;
    double L = D * l_over_d, q = 1 - e_target * e_target;
    double ss = q * q / (e_target * sqrt(PT_PI * PT_PI * q + 16 * e_target * e_target));
    double f0 = D * om * eta * L * L * L / (8 * c * c * ss);
    double load[2] = {0.3 * f0, -sqrt(0.91) * f0};
    core_bearing_opts o = {0};
    o.n_theta = 180;
    core_bearing_plain_ws *wf = core_bearing_plain_ws_create(&gf, &o, NULL);
    core_bearing_plain_ws *wsh = core_bearing_plain_ws_create(&gs, NULL, NULL);
    core_bearing_result rf, rs;
    T_CHECK_EQ(core_bearing_plain_solve(wf, om, load, &rf, NULL), CORE_OK);
    T_CHECK_EQ(core_bearing_plain_solve(wsh, om, load, &rs, NULL), CORE_OK);
    T_CHECK_ABS(rs.eccentricity_ratio, e_target, 1e-9);
    double gap = 0, norm = 0;
    for (int i = 0; i < 2; i++)
        for (int j = 0; j < 2; j++) {
            gap = fmax(gap, fabs(rf.coef.k[i][j] - rs.coef.k[i][j]));
            gap = fmax(gap, om * fabs(rf.coef.c[i][j] - rs.coef.c[i][j]));
            norm = fmax(norm, fabs(rs.coef.k[i][j]));
        }
    *eps_gap = fabs(rf.eccentricity_ratio - rs.eccentricity_ratio);
    *att_gap = fabs(rf.attitude - rs.attitude);
    core_bearing_plain_ws_destroy(wf);
    core_bearing_plain_ws_destroy(wsh);
    return gap / norm;
}

T_TEST(bearing_plain_fd_tends_to_ocvirk)
{
    double e4, e2, e1, e05, a4, a2, a1, a05;
    double g4 = short_gap(0.4, &e4, &a4), g2 = short_gap(0.2, &e2, &a2);
    double g1 = short_gap(0.1, &e1, &a1), g05 = short_gap(0.05, &e05, &a05);
    T_CHECK(e05 < e1 && e1 < e2 && e2 < e4);
    T_CHECK(a05 < a1 && a1 < a2 && a2 < a4);
    T_CHECK_ABS(e1, 0, 0.005); /* L/D = 0.1: eps within 0.005, attitude within 0.2 deg */
    T_CHECK_ABS(a1 * 180 / PT_PI, 0, 0.2);
    T_CHECK_ABS(g1, 0, 0.03); /* coefficients within 3 % of the largest */
    T_CHECK_ABS(g05, 0, 0.03);
    T_CHECK(g4 > g1); /* L/D = 0.4 is clearly not short */
    (void)g2;
}

/* Mesh convergence of the finite model against a 2x finer mesh (240 x 20), for a lightly
 * loaded full film (eps ~ 0.05, long cavitated arc, the slowest case), with the default
 * boundary rule (and, n_z even, the axial Richardson step): 120 x 10 is within 2.5 % of the
 * largest stiffness and 0.005 in eps and phi (rad); a 2x coarser 60 x 5 is within 10 %, and
 * the error falls faster than the mesh spacing (~h^1.5, the cavitation boundary being
 * resolved to sub-cell accuracy). */
T_TEST(bearing_plain_mesh_convergence)
{
    core_plain_geom g = {CORE_PLAIN_FINITE, 0.2385, 0.1713, 1.37e-4, 0.0317, 0, 0, 0};
    double load[2] = {4813.0, -2390.0}, om = 152.7;
    core_bearing_result r[3];
    size_t nt[3] = {60, 120, 240}, nz[3] = {5, 10, 20};
    double tol[2] = {0.10, 0.025}, gap[2];
    for (int m = 0; m < 3; m++) {
        core_bearing_opts o = {0};
        o.n_theta = nt[m];
        o.n_z = nz[m];
        core_bearing_plain_ws *ws = core_bearing_plain_ws_create(&g, &o, NULL);
        T_CHECK_EQ(core_bearing_plain_solve(ws, om, load, &r[m], NULL), CORE_OK);
        core_bearing_plain_ws_destroy(ws);
    }
    for (int m = 0; m < 2; m++) {
        double norm = 0, dk = 0;
        for (int i = 0; i < 2; i++)
            for (int j = 0; j < 2; j++) {
                norm = fmax(norm, fabs(r[2].coef.k[i][j]));
                dk = fmax(dk, fabs(r[m].coef.k[i][j] - r[2].coef.k[i][j]));
                dk = fmax(dk, om * fabs(r[m].coef.c[i][j] - r[2].coef.c[i][j]));
            }
        T_CHECK_ABS(dk / norm, 0, tol[m]);
        gap[m] = dk / norm;
        T_CHECK_ABS(r[m].eccentricity_ratio, r[2].eccentricity_ratio, 0.005);
        T_CHECK_ABS(r[m].attitude, r[2].attitude, 0.005);
    }
    T_CHECK(gap[1] < 0.35 * gap[0]);
}

/* Issue 16 item 3: the default mesh (300 x 4 with the axial Richardson step and the vertex
 * boundary, docs/bearing_mesh.md) is within 0.2 % of a converged solution: each of K and C
 * against 1920 x 16 (Richardson) with the node boundary (core_bearing_opts.node_boundary, which
 * converges in theta; within 0.02 % of 1920 x 40), error measured against the largest entry of
 * the same matrix, for the three cases of docs/bearing_mesh.md: the paper F turbine guide
 * bearing at 125 rpm (eps 0.56) and 250 rpm (eps 0.40) and the lightly loaded film of the test
 * above (eps 0.05). The former default (120 x 10, ratio boundary, no extrapolation) is 0.7 to
 * 2 % off, also checked: the reason for the change. */
static double
mesh_gap(const core_plain_geom *g, double om, const double load[2], const core_bearing_opts *o)
{
    core_bearing_opts fine = {0};
    fine.n_theta = 1920;
    fine.n_z = 16;
    fine.node_boundary = 1;
    core_bearing_plain_ws *wd = core_bearing_plain_ws_create(g, o, NULL);
    core_bearing_plain_ws *wf = core_bearing_plain_ws_create(g, &fine, NULL);
    core_bearing_result rd, rf;
    double gap = INFINITY;
    if (wd && wf && core_bearing_plain_solve(wd, om, load, &rd, NULL) == CORE_OK &&
        core_bearing_plain_solve(wf, om, load, &rf, NULL) == CORE_OK) {
        double km = 0, cm = 0, dk = 0, dc = 0;
        for (int i = 0; i < 2; i++)
            for (int j = 0; j < 2; j++) {
                km = fmax(km, fabs(rf.coef.k[i][j]));
                cm = fmax(cm, fabs(rf.coef.c[i][j]));
                dk = fmax(dk, fabs(rd.coef.k[i][j] - rf.coef.k[i][j]));
                dc = fmax(dc, fabs(rd.coef.c[i][j] - rf.coef.c[i][j]));
            }
        gap = fmax(dk / km, dc / cm);
        T_CHECK_ABS(rd.eccentricity_ratio, rf.eccentricity_ratio, 1e-3);
    }
    core_bearing_plain_ws_destroy(wf);
    core_bearing_plain_ws_destroy(wd);
    return gap;
}

T_TEST(bearing_plain_converged_mesh)
{
    core_plain_geom tg = {CORE_PLAIN_FINITE, 0.85, 0.45, 4e-4, 0.028, 0, 0, 0};
    core_plain_geom lg = {CORE_PLAIN_FINITE, 0.2385, 0.1713, 1.37e-4, 0.0317, 0, 0, 0};
    double tl[2] = {70000.0, 0.0}, ll[2] = {4813.0, -2390.0};
    double w0 = 125 * PT_PI / 30, w1 = 250 * PT_PI / 30;
    core_bearing_opts old = {0};
    old.n_theta = 120;
    old.n_z = 10;
    old.richardson = -1;
    old.ratio_boundary = 1;
    double g0 = mesh_gap(&tg, w0, tl, NULL), g1 = mesh_gap(&tg, w1, tl, NULL);
    double g2 = mesh_gap(&lg, 152.7, ll, NULL);
    double d0 = mesh_gap(&tg, w0, tl, &old), d2 = mesh_gap(&lg, 152.7, ll, &old);
    T_CHECK_ABS(g0, 0, 2e-3);
    T_CHECK_ABS(g1, 0, 2e-3);
    T_CHECK_ABS(g2, 0, 2e-3);
    T_CHECK(d0 > 5e-3 && d2 > 1.5e-2); /* the former default is not */
    printf("note plain default 300 x 4 vs 1920 x 16 node boundary: %.3f %%, %.3f %%, %.3f %%; "
           "former 120 x 10: %.2f %%, %.2f %% of the largest entry\n",
           100 * g0, 100 * g1, 100 * g2, 100 * d0, 100 * d2);
}

/* Concentric limit: tiny load on an ungrooved bearing gives eps -> 0, the full-film Petroff
 * loss 2 pi eta R^3 w^2 L / c and a centred film thickness c. */
T_TEST(bearing_plain_petroff_and_zero_load)
{
    core_plain_geom g = {CORE_PLAIN_FINITE, 0.3117, 0.1452, 2.1e-4, 0.0415, 0, 0, 0};
    core_bearing_plain_ws *ws = core_bearing_plain_ws_create(&g, NULL, NULL);
    double load[2] = {0, 0}, om = 91.7, R = 0.5 * g.diameter;
    core_bearing_result r;
    T_CHECK_EQ(core_bearing_plain_solve(ws, om, load, &r, NULL), CORE_OK);
    T_CHECK_ABS(r.eccentricity_ratio, 0, 1e-12);
    T_CHECK_REL(r.power_loss,
                2 * PT_PI * g.viscosity * R * R * R * om * om * g.length / g.clearance, 1e-9);
    T_CHECK_REL(r.min_film, g.clearance, 1e-12);
    /* concentric plain film: isotropic, k_xx = k_yy, k_xy = -k_yx */
    T_CHECK_REL(r.coef.k[0][0], r.coef.k[1][1], 1e-6);
    T_CHECK_REL(r.coef.k[0][1], -r.coef.k[1][0], 1e-6);
    T_CHECK_REL(r.coef.c[0][0], r.coef.c[1][1], 1e-6);
    core_bearing_plain_ws_destroy(ws);
}

T_TEST(bearing_plain_pressure_field)
{
    core_plain_geom g = {CORE_PLAIN_FINITE, 0.1, 0.05, 1e-4, 0.02, 2, 20 * PT_PI / 180, 0};
    core_bearing_plain_ws *ws = core_bearing_plain_ws_create(&g, NULL, NULL);
    double load[2] = {0, -3000}, om = 314.159;
    core_bearing_result r;
    core_err err;
    core_err_clear(&err);
    T_CHECK_EQ(core_bearing_plain_pressure(ws, 0, NULL, 0, NULL, NULL, NULL, NULL, &err),
               CORE_E_INVALID);
    T_CHECK_EQ(core_bearing_plain_solve(ws, om, load, &r, NULL), CORE_OK);
    size_t nth, nzn;
    double th0, arc;
    T_CHECK_EQ(core_bearing_plain_pressure(ws, 1, NULL, 0, &nth, &nzn, &th0, &arc, NULL), CORE_OK);
    T_CHECK_ABS(th0, PT_PI + 10 * PT_PI / 180, 1e-12); /* lower land starts after 180 deg */
    T_CHECK_ABS(arc, 160 * PT_PI / 180, 1e-12);
    double *p = malloc(nth * nzn * sizeof *p); /* the default mesh's size */
    T_CHECK(p != NULL);
    if (!p) {
        core_bearing_plain_ws_destroy(ws);
        return;
    }
    core_err_clear(&err);
    T_CHECK_EQ(core_bearing_plain_pressure(ws, 1, p, nth - 1, NULL, NULL, NULL, NULL, &err),
               CORE_E_DIM);
    T_CHECK_EQ(core_bearing_plain_pressure(ws, 1, p, nth, NULL, NULL, NULL, NULL, NULL), CORE_OK);
    /* the loaded (lower) land carries the peak; p vanishes at the land edges; the
     * integral of p sin(theta) over the film balances the load */
    double pmax = 0, fy = 0, dth = arc / (double)(nth - 1), dz = g.length / (double)(nzn - 1);
    for (size_t j = 0; j < nzn; j++)
        for (size_t i = 0; i < nth; i++) {
            pmax = fmax(pmax, p[i + j * nth]);
            fy -= p[i + j * nth] * sin(th0 + dth * (double)i) * 0.05 * dth * dz;
        }
    T_CHECK_REL(pmax, r.max_pressure, 1e-12);
    T_CHECK(p[0 + (nzn / 2) * nth] == 0 && p[nth - 1 + (nzn / 2) * nth] == 0);
    T_CHECK_REL(fy, 3000, 0.02); /* upper land carries almost nothing at this load */
    core_err_clear(&err);
    T_CHECK_EQ(core_bearing_plain_pressure(ws, 2, p, nth, NULL, NULL, NULL, NULL, &err),
               CORE_E_INVALID);
    free(p);
    core_bearing_plain_ws_destroy(ws);
}

T_TEST(bearing_plain_errors)
{
    core_err err;
    core_plain_geom good = {CORE_PLAIN_FINITE, 0.1, 0.05, 1e-4, 0.02, 0, 0, 0};
    core_plain_geom bad[7];
    for (int i = 0; i < 7; i++)
        bad[i] = good;
    bad[0].diameter = 0;
    bad[1].length = -1;
    bad[2].clearance = 0.06; /* above the radius */
    bad[3].viscosity = NAN;
    bad[4].n_grooves = 3;
    bad[4].groove_arc = 2.2; /* no land left */
    bad[5].model = (core_plain_model)7;
    bad[6].n_grooves = 2;
    bad[6].groove_arc = -0.1;
    for (int i = 0; i < 7; i++) {
        core_err_clear(&err);
        T_CHECK(core_bearing_plain_ws_create(&bad[i], NULL, &err) == NULL);
        T_CHECK_EQ(err.code, CORE_E_INVALID);
    }
    core_err_clear(&err);
    T_CHECK(core_bearing_plain_ws_create(NULL, NULL, &err) == NULL);
    T_CHECK_EQ(err.code, CORE_E_INVALID);
    core_bearing_opts tiny = {0};
    tiny.n_z = 1;
    core_err_clear(&err);
    T_CHECK(core_bearing_plain_ws_create(&good, &tiny, &err) == NULL);
    T_CHECK_EQ(err.code, CORE_E_INVALID);
    core_bearing_plain_ws_destroy(NULL);

    core_bearing_plain_ws *ws = core_bearing_plain_ws_create(&good, NULL, NULL);
    core_bearing_result r;
    double load[2] = {0, -1000};
    /* zero speed: a film has no stiffness at standstill */
    core_err_clear(&err);
    T_CHECK_EQ(core_bearing_plain_solve(ws, 0.0, load, &r, &err), CORE_E_INVALID);
    T_CHECK(strstr(err.detail, "standstill") != NULL);
    core_err_clear(&err);
    T_CHECK_EQ(core_bearing_plain_solve(ws, -3.0, load, &r, &err), CORE_E_INVALID);
    core_err_clear(&err);
    T_CHECK_EQ(core_bearing_plain_solve(ws, NAN, load, &r, &err), CORE_E_INVALID);
    double nanload[2] = {NAN, 0};
    core_err_clear(&err);
    T_CHECK_EQ(core_bearing_plain_solve(ws, 100.0, nanload, &r, &err), CORE_E_INVALID);
    /* a load far beyond the film's capacity pushes the journal to the wall */
    double huge[2] = {0, -1e12};
    core_err_clear(&err);
    T_CHECK_EQ(core_bearing_plain_solve(ws, 100.0, huge, &r, &err), CORE_E_NOCONV);
    T_CHECK_EQ(err.code, CORE_E_NOCONV);
    /* and the workspace recovers for a sane load afterwards */
    T_CHECK_EQ(core_bearing_plain_solve(ws, 100.0, load, &r, NULL), CORE_OK);
    core_bearing_plain_ws_destroy(ws);

    core_plain_geom sg = good;
    sg.model = CORE_PLAIN_SHORT;
    ws = core_bearing_plain_ws_create(&sg, NULL, NULL);
    double zero[2] = {0, 0};
    core_err_clear(&err);
    T_CHECK_EQ(core_bearing_plain_solve(ws, 100.0, zero, &r, &err), CORE_E_INVALID);
    core_err_clear(&err);
    T_CHECK_EQ(core_bearing_plain_pressure(ws, 0, NULL, 0, NULL, NULL, NULL, NULL, &err),
               CORE_E_INVALID);
    core_bearing_plain_ws_destroy(ws);
}

T_TEST(bearing_plain_oom)
{
    core_plain_geom g = {CORE_PLAIN_FINITE, 0.1, 0.05, 1e-4, 0.02, 2, 0.35, 0};
    core_bearing_opts o = {0};
    o.n_theta = 40;
    o.n_z = 4;
    int fired = 1;
    for (long n = 1; fired && n < 200; n++) {
        core_err err;
        core_err_clear(&err);
        core_fault_arm(n);
        core_bearing_plain_ws *ws = core_bearing_plain_ws_create(&g, &o, &err);
        core_bearing_result r;
        double load[2] = {0, -2000};
        core_code rc = ws ? core_bearing_plain_solve(ws, 300.0, load, &r, &err) : err.code;
        fired = core_fault_hit();
        core_fault_arm(0);
        if (fired) {
            T_CHECK_EQ(rc, CORE_E_NOMEM);
            T_CHECK(ws == NULL);
        } else {
            T_CHECK_EQ(rc, CORE_OK);
        }
        core_bearing_plain_ws_destroy(ws);
    }
    T_CHECK(!fired);
}
