/* tests/core/test_bearing_tilt.c — tilting-pad bearings: the structure-level checks of
 * docs/benchmarks.md §5.1 (Lund's pad assembly), hand-derived limits (one pad, locked pads =
 * fixed-pad bearing, Lund & Thomsen §4.2), the T Fig 4 bearing as a plausibility check, mesh
 * independence and error paths. */
#include <complex.h>
#include <math.h>
#include <string.h>

#include "core/bearing_plain.h"
#include "core/bearing_tilt.h"
#include "core/mem.h"
#include "tests/t.h"

#define TT_PI 3.14159265358979323846
#define DEG   (TT_PI / 180)

/* docs/benchmarks.md §5.2 geometry (Fillon et al. 1992 via ROSS): 4 pads of 75 deg, pivots at
 * 45/135/225/315 deg (load between pads), offset 0.5, preload 0.47, C_p = 148 um,
 * D = 100 mm, L = 70 mm; isoviscous at mu(40 C) = 0.0277 Pa s. */
static core_tilt_geom lbp4(void)
{
    core_tilt_geom g = {0.1, 0.07, 148e-6, 0.0277, 4, 75 * DEG, 0.5, 0.47, 45 * DEG, 0, 0};
    return g;
}

static double offdiag_ratio(const core_bearing_coef *c, double omega)
{
    double kd = fmax(fabs(c->k[0][0]), fabs(c->k[1][1]));
    double off = fmax(fmax(fabs(c->k[0][1]), fabs(c->k[1][0])),
                      omega * fmax(fabs(c->c[0][1]), fabs(c->c[1][0])));
    return off / kd;
}

T_TEST(bearing_tilt_lbp4_symmetric_layout_no_cross_coupling)
{
    core_tilt_geom g = lbp4();
    core_err err;
    core_err_clear(&err);
    core_bearing_tilt_ws *ws = core_bearing_tilt_ws_create(&g, NULL, &err);
    T_CHECK(ws != NULL);
    double load[2] = {0, -10000};
    for (int rpm = 1000; rpm <= 4000; rpm += 1500) {
        double om = rpm * TT_PI / 30;
        core_bearing_result r;
        T_CHECK_EQ(core_bearing_tilt_solve(ws, om, load, &r, &err), CORE_OK);
        /* symmetric about the load line: k_xy = k_yx = 0 and c_xy = c_yx = 0 (§5.1) */
        T_CHECK_ABS(offdiag_ratio(&r.coef, om), 0, 1e-8);
        T_CHECK_ABS(r.attitude, 0, 1e-8);
        T_CHECK_ABS(r.ex, 0, 1e-9 * g.clearance);
        T_CHECK(r.ey < 0); /* the journal moves with the load */
        /* the two loaded pads (225, 315 deg) turn by the same amount relative to the
         * journal: delta_2 - delta_3 = -(sqrt 2) e / R (tangential motion == tilt) */
        double d2 = core_bearing_tilt_pad_tilt(ws, 2), d3 = core_bearing_tilt_pad_tilt(ws, 3);
        T_CHECK_ABS(d2 - d3, -sqrt(2.0) * fabs(r.ey) / 0.05, 1e-9);
        /* K_B = sum k_p n_p n_p^T with every n_p at 45 deg: k_xx = k_yy = sum k_p / 2 even
         * under load (the loaded pads carry more, but both directions see them alike) */
        T_CHECK_REL(r.coef.k[0][0], r.coef.k[1][1], 1e-8);
        T_CHECK_REL(r.coef.c[0][0], r.coef.c[1][1], 1e-8);
        T_CHECK(r.min_film > 0 && r.min_film < (1 - g.preload) * g.clearance);
        T_CHECK(r.power_loss > 0 && r.max_pressure > 10000 / (0.1 * 0.07));
    }
    core_bearing_tilt_ws_destroy(ws);
}

T_TEST(bearing_tilt_zero_load_isotropic)
{
    core_tilt_geom g = lbp4();
    g.pivot_offset = 0.6; /* isotropy holds for any offset: the 4-fold symmetry */
    core_bearing_tilt_ws *ws = core_bearing_tilt_ws_create(&g, NULL, NULL);
    double load[2] = {0, 0}, om = 2385 * TT_PI / 30;
    core_bearing_result r;
    T_CHECK_EQ(core_bearing_tilt_solve(ws, om, load, &r, NULL), CORE_OK);
    T_CHECK_ABS(r.eccentricity_ratio, 0, 1e-9);
    T_CHECK_REL(r.coef.k[0][0], r.coef.k[1][1], 1e-8);
    T_CHECK_REL(r.coef.c[0][0], r.coef.c[1][1], 1e-8);
    T_CHECK_ABS(offdiag_ratio(&r.coef, om), 0, 1e-8);
    T_CHECK(r.coef.k[0][0] > 0 && r.coef.c[0][0] > 0); /* preload gives stiffness unloaded */
    /* all pads tilt alike */
    for (size_t p = 1; p < 4; p++)
        T_CHECK_REL(core_bearing_tilt_pad_tilt(ws, p), core_bearing_tilt_pad_tilt(ws, 0), 1e-8);
    core_bearing_tilt_ws_destroy(ws);
}

T_TEST(bearing_tilt_lop5_no_cross_coupling)
{
    /* 5 pads of 60 deg, pad 1 centred on the (downward) load: load on pad, symmetric */
    core_tilt_geom g = {0.2385, 0.1117, 1.9e-4, 0.0183, 5, 60 * DEG, 0.5, 0.3, 270 * DEG, 0, 0};
    core_bearing_tilt_ws *ws = core_bearing_tilt_ws_create(&g, NULL, NULL);
    double load[2] = {0, -21500}, om = 313.7;
    core_bearing_result r;
    T_CHECK_EQ(core_bearing_tilt_solve(ws, om, load, &r, NULL), CORE_OK);
    T_CHECK_ABS(offdiag_ratio(&r.coef, om), 0, 1e-8);
    T_CHECK_ABS(r.attitude, 0, 1e-8);
    /* load on the bottom pad pivot: it carries most of the load */
    T_CHECK(r.coef.k[1][1] > r.coef.k[0][0]);
    core_bearing_tilt_ws_destroy(ws);
}

/* With J = 0 and frictionless pivots, each pad transmits force only along its pivot line, so
 * K and C are symmetric for any layout, offset and load (§5.1). In this film model tangential
 * journal motion equals pad tilt exactly, so the symmetry holds to round-off. */
T_TEST(bearing_tilt_asymmetric_layout_symmetric_matrices)
{
    core_tilt_geom g = {0.4123, 0.2011, 2.3e-4, 0.0291, 5, 57 * DEG, 0.6, 0.17, 17 * DEG, 0, 0};
    core_bearing_tilt_ws *ws = core_bearing_tilt_ws_create(&g, NULL, NULL);
    double load[2] = {-31000 * cos(20 * DEG), -31000 * sin(20 * DEG)}, om = 187.9;
    core_bearing_result r;
    T_CHECK_EQ(core_bearing_tilt_solve(ws, om, load, &r, NULL), CORE_OK);
    double kd = fmax(r.coef.k[0][0], r.coef.k[1][1]), cd = fmax(r.coef.c[0][0], r.coef.c[1][1]);
    T_CHECK_ABS(r.coef.k[0][1] - r.coef.k[1][0], 0, 1e-8 * kd);
    T_CHECK_ABS(r.coef.c[0][1] - r.coef.c[1][0], 0, 1e-8 * cd);
    T_CHECK(fabs(r.coef.k[0][1]) > 1e-4 * kd); /* genuinely coupled, yet symmetric */
    /* frequency-dependent reduction keeps the symmetry */
    core_bearing_coef c2;
    T_CHECK_EQ(core_bearing_tilt_coef(ws, 2.5 * om, &c2, NULL), CORE_OK);
    T_CHECK_ABS(c2.k[0][1] - c2.k[1][0], 0, 1e-8 * kd);
    /* no destabilising skew stiffness: positive definite symmetric K and C */
    T_CHECK(r.coef.k[0][0] * r.coef.k[1][1] - r.coef.k[0][1] * r.coef.k[1][0] > 0);
    T_CHECK(r.coef.c[0][0] * r.coef.c[1][1] - r.coef.c[0][1] * r.coef.c[1][0] > 0);
    core_bearing_tilt_ws_destroy(ws);
}

/* One pad, load on its pivot line: Z_red = z(w) n n^T (hand-derived, §5.1), so
 * k_xy / k_xx = tan(theta_p), k_yy / k_xx = tan^2(theta_p), det K = 0, at every w. */
T_TEST(bearing_tilt_single_pad_rank_one)
{
    double thp = 4.0123;
    core_tilt_geom g = {0.3, 0.15, 2e-4, 0.031, 1, 70 * DEG, 0.55, 0.2, thp, 0, 0};
    core_bearing_tilt_ws *ws = core_bearing_tilt_ws_create(&g, NULL, NULL);
    double load[2] = {8000 * cos(thp), 8000 * sin(thp)}, om = 150.0;
    core_bearing_result r;
    T_CHECK_EQ(core_bearing_tilt_solve(ws, om, load, &r, NULL), CORE_OK);
    double t = tan(thp);
    T_CHECK_REL(r.coef.k[0][1] / r.coef.k[0][0], t, 1e-8);
    T_CHECK_REL(r.coef.k[1][1] / r.coef.k[0][0], t * t, 1e-8);
    T_CHECK_REL(r.coef.c[1][0] / r.coef.c[0][0], t, 1e-8);
    T_CHECK_ABS(r.coef.k[0][0] * r.coef.k[1][1] - r.coef.k[0][1] * r.coef.k[1][0], 0,
                1e-8 * r.coef.k[1][1] * r.coef.k[1][1]);
    /* the journal sits on the pivot line (here on the far side: the preloaded pad pushes
     * harder than 8 kN with the journal centred) */
    T_CHECK_ABS(sin(atan2(r.ey, r.ex) - thp), 0, 1e-8);
    double complex z[2][2];
    T_CHECK_EQ(core_bearing_tilt_impedance(ws, 0.37 * om, z, NULL), CORE_OK);
    T_CHECK(cabs(z[0][0] * z[1][1] - z[0][1] * z[1][0]) < 1e-8 * cabs(z[1][1]) * cabs(z[1][1]));
    core_bearing_tilt_ws_destroy(ws);
}

/* Locking the pads recovers the fixed-pad bearing: two locked 160 deg pads centred at 90 and
 * 270 deg, no preload, are the two-axial-groove bearing of §4.2 (identical discretization
 * when the meshes match), and so also match Lund & Thomsen's L/D = 0.5, S = 0.580 row. */
T_TEST(bearing_tilt_locked_pads_are_the_fixed_bearing)
{
    core_tilt_geom tg = {0.1, 0.05, 1e-4, 0.02, 2, 160 * DEG, 0.5, 0.0, 90 * DEG, 0, 1};
    core_plain_geom pg = {CORE_PLAIN_FINITE, 0.1, 0.05, 1e-4, 0.02, 2, 20 * DEG, 0};
    core_bearing_opts to = {0}, po = {0};
    to.n_theta = 48;
    to.n_z = 8;
    po.n_theta = 108; /* 108 * 160 / 360 = 48 per land */
    po.n_z = 8;
    po.richardson = -1;    /* the pads' discretization: no axial extrapolation, */
    po.ratio_boundary = 1; /* and their sub-grid boundary rule */
    core_bearing_tilt_ws *tw = core_bearing_tilt_ws_create(&tg, &to, NULL);
    core_bearing_plain_ws *pw = core_bearing_plain_ws_create(&pg, &po, NULL);
    double N = 50, om = 2 * TT_PI * N, R = 0.05, c = 1e-4;
    double W = 0.02 * N * 0.05 * 0.1 * (R / c) * (R / c) / 0.580, load[2] = {0, -W};
    core_bearing_result rt, rp;
    T_CHECK_EQ(core_bearing_tilt_solve(tw, om, load, &rt, NULL), CORE_OK);
    T_CHECK_EQ(core_bearing_plain_solve(pw, om, load, &rp, NULL), CORE_OK);
    T_CHECK_REL(rt.eccentricity_ratio, rp.eccentricity_ratio, 1e-8);
    T_CHECK_REL(rt.attitude, rp.attitude, 1e-8);
    for (int i = 0; i < 2; i++)
        for (int j = 0; j < 2; j++) {
            T_CHECK_REL(rt.coef.k[i][j], rp.coef.k[i][j], 1e-7);
            T_CHECK_REL(rt.coef.c[i][j], rp.coef.c[i][j], 1e-7);
        }
    T_CHECK_REL(rt.power_loss, rp.power_loss, 1e-9);
    T_CHECK_REL(rt.max_pressure, rp.max_pressure, 1e-8);
    T_CHECK_EQ(core_bearing_tilt_pad_tilt(tw, 0), 0);
    /* Lund & Thomsen row (docs/benchmarks.md §4.2): eps 0.477, phi 51.01, Kxx 2.67 Kxy 3.70
     * Kyx -0.78 Kyy 1.75, Bxx 6.96 Bxy 1.94 Byy 2.40, LT frame (x along the load) */
    double s = c / W, sb = c * om / W;
    T_CHECK_ABS(rt.eccentricity_ratio, 0.477, 0.01);
    T_CHECK_ABS(rt.attitude / DEG, 51.01, 0.5);
    T_CHECK_ABS(rt.coef.k[1][1] * s, 2.67, 0.06 + 0.06 * 2.67);
    T_CHECK_ABS(-rt.coef.k[1][0] * s, 3.70, 0.06 + 0.06 * 3.70);
    T_CHECK_ABS(-rt.coef.k[0][1] * s, -0.78, 0.06 + 0.06 * 0.78);
    T_CHECK_ABS(rt.coef.k[0][0] * s, 1.75, 0.06 + 0.06 * 1.75);
    T_CHECK_ABS(rt.coef.c[1][1] * sb, 6.96, 0.06 + 0.06 * 6.96);
    T_CHECK_ABS(-rt.coef.c[0][1] * sb, 1.94, 0.06 + 0.06 * 1.94);
    T_CHECK_ABS(rt.coef.c[0][0] * sb, 2.40, 0.06 + 0.06 * 2.40);
    core_bearing_tilt_ws_destroy(tw);
    core_bearing_plain_ws_destroy(pw);
}

/* Locked preloaded pads are a fixed multi-lobe bearing: Lund & Thomsen's elliptical (lemon)
 * bearing, docs/benchmarks.md §4.2: L/D = 1, preload 0.5, 160 deg lobes, load on the middle of the
 * lower lobe, C_p = 200 um; ROSS's tolerances (eps 0.01, phi 2.5 deg, 0.06 + 0.06 |ref|). */
static const double lt_ell[4][10] = {
    {0.211, 0.260, 87.79, 6.65, 4.36, -3.21, 0.86, 13.09, -2.23, 3.70},
    {0.161, 0.304, 83.29, 5.63, 3.84, -2.32, 1.01, 10.75, -1.02, 3.07},
    {0.120, 0.350, 81.80, 4.99, 3.54, -1.52, 1.14, 9.04, -0.01, 2.49},
    {0.097, 0.381, 78.65, 4.82, 3.46, -1.01, 1.21, 8.26, 0.56, 2.10},
};

T_TEST(bearing_tilt_locked_preloaded_pads_are_the_lemon_bearing)
{
    core_tilt_geom g = {0.1, 0.1, 200e-6, 0.02, 2, 160 * DEG, 0.5, 0.5, 90 * DEG, 0, 1};
    core_bearing_tilt_ws *ws = core_bearing_tilt_ws_create(&g, NULL, NULL);
    double N = 50, om = 2 * TT_PI * N, R = 0.05, c = 200e-6;
    for (int r = 0; r < 4; r++) {
        const double *row = lt_ell[r];
        double W = 0.02 * N * 0.1 * 0.1 * (R / c) * (R / c) / row[0], load[2] = {0, -W};
        core_bearing_result res;
        T_CHECK_EQ(core_bearing_tilt_solve(ws, om, load, &res, NULL), CORE_OK);
        double s = c / W, sb = c * om / W;
        T_CHECK_ABS(res.eccentricity_ratio, row[1], 0.01);
        T_CHECK_ABS(res.attitude / DEG, row[2], 2.5);
        /* LT frame: Kxx = k_yy, Kxy = -k_yx, Kyx = -k_xy, Kyy = k_xx */
        T_CHECK_ABS(res.coef.k[1][1] * s, row[3], 0.06 + 0.06 * fabs(row[3]));
        T_CHECK_ABS(-res.coef.k[1][0] * s, row[4], 0.06 + 0.06 * fabs(row[4]));
        T_CHECK_ABS(-res.coef.k[0][1] * s, row[5], 0.06 + 0.06 * fabs(row[5]));
        T_CHECK_ABS(res.coef.k[0][0] * s, row[6], 0.06 + 0.06 * fabs(row[6]));
        T_CHECK_ABS(res.coef.c[1][1] * sb, row[7], 0.06 + 0.06 * fabs(row[7]));
        T_CHECK_ABS(-res.coef.c[1][0] * sb, row[8], 0.06 + 0.06 * fabs(row[8]));
        T_CHECK_ABS(res.coef.c[0][0] * sb, row[9], 0.06 + 0.06 * fabs(row[9]));
    }
    core_bearing_tilt_ws_destroy(ws);
}

T_TEST(bearing_tilt_frequency_reduction_and_mass_fit)
{
    core_tilt_geom g = lbp4();
    core_bearing_tilt_ws *ws = core_bearing_tilt_ws_create(&g, NULL, NULL);
    g.pad_inertia = 2.1e-4; /* kg m^2 about the pivot */
    core_bearing_tilt_ws *wj = core_bearing_tilt_ws_create(&g, NULL, NULL);
    double load[2] = {0, -10000}, om = 3000 * TT_PI / 30;
    core_bearing_result r, rj;
    T_CHECK_EQ(core_bearing_tilt_solve(ws, om, load, &r, NULL), CORE_OK);
    T_CHECK_EQ(core_bearing_tilt_solve(wj, om, load, &rj, NULL), CORE_OK);
    /* synchronous by default */
    core_bearing_coef c1;
    T_CHECK_EQ(core_bearing_tilt_coef(ws, om, &c1, NULL), CORE_OK);
    T_CHECK_REL(c1.k[1][1], r.coef.k[1][1], 1e-14);
    T_CHECK_REL(c1.c[0][0], r.coef.c[0][0], 1e-14);
    T_CHECK_REL(r.coef.omega, om, 1e-15);
    /* pad inertia does not change the statics, only the dynamic condensation */
    T_CHECK_REL(rj.eccentricity_ratio, r.eccentricity_ratio, 1e-12);
    double complex z0[2][2], zj0[2][2], z1[2][2], zj1[2][2];
    T_CHECK_EQ(core_bearing_tilt_impedance(ws, 0, z0, NULL), CORE_OK);
    T_CHECK_EQ(core_bearing_tilt_impedance(wj, 0, zj0, NULL), CORE_OK);
    T_CHECK_REL(creal(zj0[1][1]), creal(z0[1][1]), 1e-12);
    T_CHECK_EQ(core_bearing_tilt_impedance(ws, 2 * om, z1, NULL), CORE_OK);
    T_CHECK_EQ(core_bearing_tilt_impedance(wj, 2 * om, zj1, NULL), CORE_OK);
    T_CHECK(fabs(creal(zj1[1][1]) - creal(z1[1][1])) > 1e-4 * creal(z1[1][1]));
    /* w = 0: the statically condensed stiffness, no damping */
    T_CHECK_ABS(cimag(z0[1][1]), 0, 1e-12 * creal(z0[1][1]));
    /* two-frequency fit is exact in Re Z: K - w_k^2 M = Re Z(w_k) */
    double w2[2] = {0.6 * om, 1.4 * om};
    core_bearing_coef f;
    T_CHECK_EQ(core_bearing_tilt_fit(ws, 2, w2, &f, NULL), CORE_OK);
    for (int k = 0; k < 2; k++) {
        double complex z[2][2];
        T_CHECK_EQ(core_bearing_tilt_impedance(ws, w2[k], z, NULL), CORE_OK);
        for (int i = 0; i < 2; i++)
            T_CHECK_REL(f.k[i][i] - w2[k] * w2[k] * f.m[i][i], creal(z[i][i]), 1e-9);
    }
    /* default 5-frequency fit (0.5 .. 1.5 x spin): the K + i w C - w^2 M model is only
     * approximate for tilting pads; at the spin it stays within 5 % (K) and 10 % (C) */
    T_CHECK_EQ(core_bearing_tilt_fit(ws, 0, NULL, &f, NULL), CORE_OK);
    T_CHECK_REL(f.k[1][1] - om * om * f.m[1][1], r.coef.k[1][1], 0.05);
    T_CHECK_REL(f.c[1][1], r.coef.c[1][1], 0.10);
    T_CHECK(isfinite(f.m[0][0]) && isfinite(f.m[1][1]));
    T_CHECK_REL(f.omega, om, 1e-15);
    core_bearing_tilt_ws_destroy(wj);
    core_bearing_tilt_ws_destroy(ws);
}

/* Coefficients independent of the mesh: default 24 x 8 per pad vs 72 x 24. */
T_TEST(bearing_tilt_mesh_independence)
{
    core_tilt_geom g = lbp4();
    double load[2] = {0, -10000}, om = 2000 * TT_PI / 30;
    core_bearing_result r[2];
    for (int m = 0; m < 2; m++) {
        core_bearing_opts o = {0};
        o.n_theta = m ? 72 : 0;
        o.n_z = m ? 24 : 0;
        core_bearing_tilt_ws *ws = core_bearing_tilt_ws_create(&g, &o, NULL);
        T_CHECK_EQ(core_bearing_tilt_solve(ws, om, load, &r[m], NULL), CORE_OK);
        core_bearing_tilt_ws_destroy(ws);
    }
    T_CHECK_ABS(r[0].eccentricity_ratio, r[1].eccentricity_ratio, 0.005);
    T_CHECK_REL(r[0].coef.k[0][0], r[1].coef.k[0][0], 0.02);
    T_CHECK_REL(r[0].coef.k[1][1], r[1].coef.k[1][1], 0.02);
    T_CHECK_REL(r[0].coef.c[0][0], r[1].coef.c[0][0], 0.02);
    T_CHECK_REL(r[0].coef.c[1][1], r[1].coef.c[1][1], 0.02);
    T_CHECK_REL(r[0].power_loss, r[1].power_loss, 0.01);
}

/* T §2.3 / Fig 4 bearing as a plausibility check. From the thesis text: 12 pads, shaft
 * diameter 1.1 m, pad axial length 0.3 m, pivot offset 0.6, pad arc 26 deg, load
 * proportional to speed^2 with 30 kN at 150 rpm. The thesis gives neither clearance, preload
 * nor oil, and Fig 4's curves carry no readable numbers in our copy, so only the trends are
 * checked. Chosen here: C_p = 0.30 mm, preload 0.25, eta = 0.035 Pa s (ISO VG 68 near
 * 50 C), first pivot on +x, load along +x. */
T_TEST(bearing_tilt_thesis_fig4_trends)
{
    core_tilt_geom g = {1.1, 0.3, 0.3e-3, 0.035, 12, 26 * DEG, 0.6, 0.25, 0, 0, 0};
    core_bearing_tilt_ws *ws = core_bearing_tilt_ws_create(&g, NULL, NULL);
    double prev_k = 0, prev_e = 0, c_first = 0;
    for (int rpm = 30; rpm <= 300; rpm += 30) {
        double om = rpm * TT_PI / 30, f = 30e3 * (rpm / 150.0) * (rpm / 150.0);
        double load[2] = {f, 0};
        core_bearing_result r;
        T_CHECK_EQ(core_bearing_tilt_solve(ws, om, load, &r, NULL), CORE_OK);
        /* stiffness and eccentricity rise with speed (load ~ speed^2 beats film ~ speed) */
        T_CHECK(r.coef.k[0][0] > prev_k && r.eccentricity_ratio > prev_e);
        prev_k = r.coef.k[0][0];
        prev_e = r.eccentricity_ratio;
        /* 12 pads at 30 deg pitch with the load on a pad: nearly isotropic, symmetric */
        T_CHECK_ABS(r.coef.k[0][1] - r.coef.k[1][0], 0, 1e-8 * r.coef.k[0][0]);
        T_CHECK(r.coef.k[1][1] > 0.7 * r.coef.k[0][0] && r.coef.k[1][1] <= r.coef.k[0][0]);
        /* damping changes slowly with speed */
        if (rpm == 30)
            c_first = r.coef.c[0][0];
        T_CHECK(r.coef.c[0][0] > 0.8 * c_first && r.coef.c[0][0] < 1.5 * c_first);
        core_bearing_coef fit;
        T_CHECK_EQ(core_bearing_tilt_fit(ws, 0, NULL, &fit, NULL), CORE_OK);
        T_CHECK(isfinite(fit.m[0][0]) && isfinite(fit.m[1][1]));
        T_CHECK(r.min_film > 0.2 * g.clearance);
    }
    core_bearing_tilt_ws_destroy(ws);
}

/* Upper generator guide bearing of examples/kaplan_45mw_computed_bearings.json (D = 1.0 m,
 * L = 0.2 m, C_p = 0.35 mm, 8 pads of 38 deg, pivot offset 0.6, first pivot 22.5 deg,
 * eta = 0.028 Pa s, 10 kN along +x) with the preload set to 0 (and 0.05): the load lies
 * between pads 0 and 7 and the pivots are mirror images about it. With frictionless pivots a
 * pad's film depends only on the journal's displacement along its pivot line (the tangential
 * part is taken up by the tilt, bearing_tilt.h), so the mirror pads carry mirror forces and the
 * journal moves exactly along the load: attitude 0. The equilibrium is a function of speed and
 * load only, so a cold solve and one reached by stepping up from 5 rpm agree. The unloaded
 * pads of this case have a dry state as well as a loaded one (the old, lopsided answer: 0.374
 * at 14.5 deg cold, 0.389 at 2.6 deg warm). */
T_TEST(bearing_tilt_unpreloaded_symmetric_equilibrium)
{
    static const double preload[2] = {0.0, 0.05};
    for (int k = 0; k < 2; k++) {
        core_tilt_geom g = {1.0, 0.2,        0.35e-3,    0.028, 8, 38 * DEG,
                            0.6, preload[k], 22.5 * DEG, 0,     0};
        double load[2] = {10e3, 0}, om = 100 * TT_PI / 30;
        core_bearing_result cold, warm;
        core_bearing_tilt_ws *ws = core_bearing_tilt_ws_create(&g, NULL, NULL);
        T_CHECK(ws != NULL);
        if (!ws)
            return;
        T_CHECK_EQ(core_bearing_tilt_solve(ws, om, load, &cold, NULL), CORE_OK);
        core_bearing_tilt_ws_destroy(ws);
        ws = core_bearing_tilt_ws_create(&g, NULL, NULL);
        T_CHECK(ws != NULL);
        if (!ws)
            return;
        for (int rpm = 5; rpm <= 100; rpm += 5)
            T_CHECK_EQ(core_bearing_tilt_solve(ws, rpm * TT_PI / 30, load, &warm, NULL), CORE_OK);
        core_bearing_tilt_ws_destroy(ws);
        T_CHECK_ABS(cold.attitude / DEG, 0, 0.01);
        T_CHECK_ABS(warm.attitude / DEG, 0, 0.01);
        T_CHECK(cold.eccentricity_ratio > 0.2); /* the regime of the fault */
        T_CHECK_REL(warm.eccentricity_ratio, cold.eccentricity_ratio, 1e-6);
        /* symmetric about the load line: no cross-coupling (docs/benchmarks.md 5.1) */
        T_CHECK_ABS(cold.coef.k[0][1], 0, 1e-8 * cold.coef.k[0][0]);
        T_CHECK_ABS(cold.coef.k[1][0], 0, 1e-8 * cold.coef.k[0][0]);
        T_CHECK_REL(warm.coef.k[0][0], cold.coef.k[0][0], 1e-6);
    }
}

T_TEST(bearing_tilt_pressure_field)
{
    core_tilt_geom g = lbp4();
    core_bearing_tilt_ws *ws = core_bearing_tilt_ws_create(&g, NULL, NULL);
    core_err err;
    core_err_clear(&err);
    T_CHECK_EQ(core_bearing_tilt_pressure(ws, 0, NULL, 0, NULL, NULL, NULL, NULL, &err),
               CORE_E_INVALID);
    double load[2] = {0, -10000};
    core_bearing_result r;
    T_CHECK_EQ(core_bearing_tilt_solve(ws, 3000 * TT_PI / 30, load, &r, NULL), CORE_OK);
    size_t nth, nzn;
    double th0, arc, p[25 * 17];
    T_CHECK_EQ(core_bearing_tilt_pressure(ws, 3, NULL, 0, &nth, &nzn, &th0, &arc, NULL), CORE_OK);
    T_CHECK_EQ(nth, 25);
    T_CHECK_EQ(nzn, 17);
    T_CHECK_ABS(th0, (315 - 37.5) * DEG, 1e-12);
    T_CHECK_ABS(arc, 75 * DEG, 1e-12);
    core_err_clear(&err);
    T_CHECK_EQ(core_bearing_tilt_pressure(ws, 3, p, 10, NULL, NULL, NULL, NULL, &err), CORE_E_DIM);
    T_CHECK_EQ(core_bearing_tilt_pressure(ws, 3, p, nth, NULL, NULL, NULL, NULL, NULL), CORE_OK);
    double pmax = 0, m = 0, f = 0, dth = arc / 24, thp = 315 * DEG;
    for (size_t j = 0; j < nzn; j++)
        for (size_t i = 0; i < nth; i++) {
            double v = p[i + j * nth], th = th0 + dth * (double)i;
            pmax = fmax(pmax, v);
            m += v * sin(th - thp);
            f += v;
        }
    T_CHECK(pmax > 0 && pmax <= r.max_pressure);
    /* moment equilibrium about the pivot: the pressure centre sits on the pivot line
     * (trapezoid sum of the same nodes the solver integrates) */
    T_CHECK_ABS(m / f, 0, 1e-8);
    core_err_clear(&err);
    T_CHECK_EQ(core_bearing_tilt_pressure(ws, 4, p, nth, NULL, NULL, NULL, NULL, &err),
               CORE_E_INVALID);
    core_bearing_tilt_ws_destroy(ws);
}

T_TEST(bearing_tilt_errors)
{
    core_err err;
    core_tilt_geom good = lbp4(), bad[10];
    for (int i = 0; i < 10; i++)
        bad[i] = good;
    bad[0].pads = 0;
    bad[1].pads = 5; /* 5 x 75 deg > 360 deg */
    bad[2].pivot_offset = 0;
    bad[3].pivot_offset = 1;
    bad[4].preload = 1;
    bad[5].preload = -0.1;
    bad[6].pad_inertia = -1;
    bad[7].clearance = 0.06;
    bad[8].viscosity = NAN;
    bad[9].first_pivot = INFINITY;
    for (int i = 0; i < 10; i++) {
        core_err_clear(&err);
        T_CHECK(core_bearing_tilt_ws_create(&bad[i], NULL, &err) == NULL);
        T_CHECK_EQ(err.code, CORE_E_INVALID);
    }
    core_err_clear(&err);
    T_CHECK(core_bearing_tilt_ws_create(NULL, NULL, &err) == NULL);
    T_CHECK_EQ(err.code, CORE_E_INVALID);
    core_bearing_tilt_ws_destroy(NULL);

    core_bearing_tilt_ws *ws = core_bearing_tilt_ws_create(&good, NULL, NULL);
    double load[2] = {0, -10000}, om = 200.0;
    core_bearing_result r;
    core_bearing_coef c;
    double complex z[2][2];
    /* nothing solved yet */
    core_err_clear(&err);
    T_CHECK_EQ(core_bearing_tilt_impedance(ws, om, z, &err), CORE_E_INVALID);
    core_err_clear(&err);
    T_CHECK_EQ(core_bearing_tilt_fit(ws, 0, NULL, &c, &err), CORE_E_INVALID);
    T_CHECK_EQ(core_bearing_tilt_pad_tilt(ws, 0), 0);
    /* zero speed */
    core_err_clear(&err);
    T_CHECK_EQ(core_bearing_tilt_solve(ws, 0.0, load, &r, &err), CORE_E_INVALID);
    T_CHECK(strstr(err.detail, "standstill") != NULL);
    double nanload[2] = {0, NAN};
    core_err_clear(&err);
    T_CHECK_EQ(core_bearing_tilt_solve(ws, om, nanload, &r, &err), CORE_E_INVALID);
    T_CHECK_EQ(core_bearing_tilt_solve(ws, om, load, &r, NULL), CORE_OK);
    core_err_clear(&err);
    T_CHECK_EQ(core_bearing_tilt_coef(ws, 0.0, &c, &err), CORE_E_INVALID);
    core_err_clear(&err);
    T_CHECK_EQ(core_bearing_tilt_impedance(ws, -1.0, z, &err), CORE_E_INVALID);
    double one[1] = {om}, same[2] = {om, om}, neg[2] = {om, -om};
    core_err_clear(&err);
    T_CHECK_EQ(core_bearing_tilt_fit(ws, 1, one, &c, &err), CORE_E_INVALID);
    core_err_clear(&err);
    T_CHECK_EQ(core_bearing_tilt_fit(ws, 2, same, &c, &err), CORE_E_INVALID);
    core_err_clear(&err);
    T_CHECK_EQ(core_bearing_tilt_fit(ws, 2, neg, &c, &err), CORE_E_INVALID);
    /* a load beyond capacity: the journal cannot find equilibrium */
    double huge[2] = {0, -1e11};
    core_err_clear(&err);
    T_CHECK_EQ(core_bearing_tilt_solve(ws, om, huge, &r, &err), CORE_E_NOCONV);
    T_CHECK_EQ(err.code, CORE_E_NOCONV);
    /* after a failure there is no equilibrium to reduce about, then it recovers */
    core_err_clear(&err);
    T_CHECK_EQ(core_bearing_tilt_impedance(ws, om, z, &err), CORE_E_INVALID);
    T_CHECK_EQ(core_bearing_tilt_solve(ws, om, load, &r, NULL), CORE_OK);
    core_bearing_tilt_ws_destroy(ws);

    /* one Newton step is not enough from a cold start */
    core_bearing_opts o = {0};
    o.max_iter = 1;
    ws = core_bearing_tilt_ws_create(&good, &o, NULL);
    core_err_clear(&err);
    T_CHECK_EQ(core_bearing_tilt_solve(ws, om, load, &r, &err), CORE_E_NOCONV);
    core_bearing_tilt_ws_destroy(ws);
}

T_TEST(bearing_tilt_oom)
{
    core_tilt_geom g = lbp4();
    core_bearing_opts o = {0};
    o.n_theta = 8;
    o.n_z = 3;
    int fired = 1;
    for (long n = 1; fired && n < 200; n++) {
        core_err err;
        core_err_clear(&err);
        core_fault_arm(n);
        core_bearing_tilt_ws *ws = core_bearing_tilt_ws_create(&g, &o, &err);
        core_bearing_result r;
        double load[2] = {0, -10000};
        core_code rc = ws ? core_bearing_tilt_solve(ws, 300.0, load, &r, &err) : err.code;
        fired = core_fault_hit();
        core_fault_arm(0);
        if (fired) {
            T_CHECK_EQ(rc, CORE_E_NOMEM);
            T_CHECK(ws == NULL);
        } else {
            T_CHECK_EQ(rc, CORE_OK);
        }
        core_bearing_tilt_ws_destroy(ws);
    }
    T_CHECK(!fired);
}
