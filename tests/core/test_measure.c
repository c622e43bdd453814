/* tests/core/test_measure.c — bearing loads from bracket strain and load cells, shaft loads
 * from telemetry, load statistics (core/measure.h; MODEL §9, T 38–45, paper A eqs 1–3).
 *
 * Independent forward model used to synthesise spoke strains: the hub is a rigid body held by
 * pin-jointed spokes of axial stiffness E A_i / L_i along d_i = (cos b_i e_i, sin b_i), e_i =
 * (cos phi_i, sin phi_i). A hub displacement u (in plane) shortens spoke i by cos b_i (u . e_i),
 * so eps_i = -cos b_i (u . e_i) / L_i, and the in-plane restoring force is K u with
 * K = sum_i (E A_i cos^2 b_i / L_i) e_i e_i^T (direct stiffness method). Given F(t), u = K^-1 F.
 * Nothing of core/measure.c (the equilibrium inverse) is reused. */
#include <math.h>
#include <stdlib.h>

#include "core/measure.h"
#include "tests/t.h"

static const double tpi = 6.283185307179586477;

typedef struct spoke_geom {
    double phi, beta, ea, len;
} spoke_geom;

/* eps[i * n + t] for the load F(t) = F0 + F1 (cos(w t + p), sin(w t + p)). */
static void synth_spokes(const spoke_geom *s,
                         size_t ns,
                         const double *t,
                         size_t n,
                         double f0x,
                         double f0y,
                         double f1,
                         double w,
                         double p,
                         double *eps,
                         double *fx,
                         double *fy)
{
    double kxx = 0.0, kxy = 0.0, kyy = 0.0;
    for (size_t i = 0; i < ns; i++) {
        double k = s[i].ea * cos(s[i].beta) * cos(s[i].beta) / s[i].len;
        double c = cos(s[i].phi), sn = sin(s[i].phi);
        kxx += k * c * c;
        kxy += k * c * sn;
        kyy += k * sn * sn;
    }
    double det = kxx * kyy - kxy * kxy;
    for (size_t j = 0; j < n; j++) {
        double gx = f0x + f1 * cos(w * t[j] + p), gy = f0y + f1 * sin(w * t[j] + p);
        fx[j] = gx;
        fy[j] = gy;
        double ux = (kyy * gx - kxy * gy) / det, uy = (-kxy * gx + kxx * gy) / det;
        for (size_t i = 0; i < ns; i++)
            eps[i * n + j] = -cos(s[i].beta) * (ux * cos(s[i].phi) + uy * sin(s[i].phi)) / s[i].len;
    }
}

static double max_rel_err(const double *got, const double *want, size_t n, double scale)
{
    double m = 0.0;
    for (size_t i = 0; i < n; i++)
        m = fmax(m, fabs(got[i] - want[i]) / scale);
    return m;
}

#define NS 64
#define NT 12

/* Porsi upper bracket (A): 12 equally spaced horizontal spokes, A = 25 040 mm^2; a rotating
 * 1x load on a static load. Then 7 spokes at arbitrary angles, lengths, areas and inclinations:
 * equilibrium makes the inverse exact for any arrangement. */
T_TEST(measure_spoke_load_recovers_rotating_load)
{
    const double e = 206e9, area = 25040e-6, w = tpi * 2.08;
    double t[NS], eps[NT * NS], fx[NS], fy[NS], gx[NS], gy[NS];
    for (size_t j = 0; j < NS; j++)
        t[j] = 0.00731 * (double)j;
    spoke_geom s[NT];
    for (size_t i = 0; i < 12; i++)
        s[i] = (spoke_geom){tpi * (double)i / 12.0 + 0.213, 0.0, e * area, 3.85};
    synth_spokes(s, 12, t, NS, 23.7e3, -11.2e3, 8.3e3, w, 0.61, eps, fx, fy);
    core_gauge g[NT];
    for (size_t i = 0; i < 12; i++)
        g[i] = (core_gauge){s[i].phi, 0.0, e * area, 0.0, eps + i * NS, NULL};
    T_CHECK_EQ(core_measure_spoke_load(g, 12, NS, gx, gy, NULL), CORE_OK);
    T_CHECK(max_rel_err(gx, fx, NS, 3e4) < 1e-12);
    T_CHECK(max_rel_err(gy, fy, NS, 3e4) < 1e-12);

    const spoke_geom odd[7] = {{0.31, 0.05, 4.1e9, 3.2}, {1.27, 0.0, 5.3e9, 4.1},
                               {1.93, 0.12, 4.7e9, 2.9}, {2.88, 0.0, 6.2e9, 3.7},
                               {3.71, 0.08, 3.9e9, 4.4}, {4.95, 0.0, 5.8e9, 3.3},
                               {5.62, 0.03, 4.4e9, 3.9}};
    synth_spokes(odd, 7, t, NS, -4.71e4, 1.93e4, 1.27e4, w, 2.2, eps, fx, fy);
    for (size_t i = 0; i < 7; i++)
        g[i] = (core_gauge){odd[i].phi, odd[i].beta, odd[i].ea, 0.0, eps + i * NS, NULL};
    T_CHECK_EQ(core_measure_spoke_load(g, 7, NS, gx, gy, NULL), CORE_OK);
    T_CHECK(max_rel_err(gx, fx, NS, 5e4) < 1e-12);
    T_CHECK(max_rel_err(gy, fy, NS, 5e4) < 1e-12);
}

/* Porsi lower bracket (A): 8 spokes inclined 5 deg, A = 42 620 mm^2: the cos(inclination)
 * projection is needed; leaving it out overestimates by 1/cos 5 deg. Also the common
 * shortcut of synthesising eps_i = -2 F.e_i / (n E A) is consistent with the inverse only when
 * sum e_i e_i^T = (n/2) I, i.e. equally spaced spokes (n >= 3). */
T_TEST(measure_spoke_load_inclined_and_equal_spacing)
{
    const double e = 206e9, area = 42620e-6, beta = 5.0 * tpi / 360.0;
    double t[NS], eps[NT * NS], fx[NS], fy[NS], gx[NS], gy[NS];
    for (size_t j = 0; j < NS; j++)
        t[j] = 0.0113 * (double)j;
    spoke_geom s[8];
    for (size_t i = 0; i < 8; i++)
        s[i] = (spoke_geom){tpi * (double)i / 8.0 - 0.47, beta, e * area, 4.3};
    synth_spokes(s, 8, t, NS, 1.19e4, 1.57e4, 8.8e4, tpi * 0.65, 0.1, eps, fx, fy);
    core_gauge g[8];
    for (size_t i = 0; i < 8; i++)
        g[i] = (core_gauge){s[i].phi, beta, e * area, 0.0, eps + i * NS, NULL};
    T_CHECK_EQ(core_measure_spoke_load(g, 8, NS, gx, gy, NULL), CORE_OK);
    T_CHECK(max_rel_err(gx, fx, NS, 1e5) < 1e-12);
    T_CHECK(max_rel_err(gy, fy, NS, 1e5) < 1e-12);
    for (size_t i = 0; i < 8; i++)
        g[i].inclination = 0.0;
    T_CHECK_EQ(core_measure_spoke_load(g, 8, NS, gx, gy, NULL), CORE_OK);
    T_CHECK_REL(gx[5], fx[5] / cos(beta), 1e-12);

    /* Projection shortcut, 18 equally spaced spokes (Porjus, C: A = 27 300 mm^2). */
    const double ea = e * 27300e-6, f0x = -3.37e4, f0y = 2.21e4;
    for (size_t i = 0; i < 18; i++) {
        double phi = tpi * (double)i / 18.0;
        eps[i] = -2.0 * (f0x * cos(phi) + f0y * sin(phi)) / (18.0 * ea);
    }
    core_gauge g18[18];
    for (size_t i = 0; i < 18; i++)
        g18[i] = (core_gauge){tpi * (double)i / 18.0, 0.0, ea, 0.0, eps + i, NULL};
    T_CHECK_EQ(core_measure_spoke_load(g18, 18, 1, gx, gy, NULL), CORE_OK);
    T_CHECK_REL(gx[0], f0x, 1e-12);
    T_CHECK_REL(gy[0], f0y, 1e-12);
    /* Same shortcut on 5 unequal angles: not the inverse (documents the convention). */
    const double ang[5] = {0.1, 0.9, 1.4, 3.3, 4.0};
    for (size_t i = 0; i < 5; i++) {
        eps[i] = -2.0 * (f0x * cos(ang[i]) + f0y * sin(ang[i])) / (5.0 * ea);
        g18[i] = (core_gauge){ang[i], 0.0, ea, 0.0, eps + i, NULL};
    }
    T_CHECK_EQ(core_measure_spoke_load(g18, 5, 1, gx, gy, NULL), CORE_OK);
    T_CHECK(fabs(gx[0] - f0x) > 0.05 * fabs(f0x) || fabs(gy[0] - f0y) > 0.05 * fabs(f0y));
}

/* A eq 3 and A/C text: apparent strain = force strain + pre-load + thermal strain; subtracting
 * the standstill mean of (gauge - temperature gauge) and the temperature gauge removes both
 * exactly; leaving either out breaks the result. A uniform thermal strain cancels without a
 * temperature gauge only for equally spaced spokes (sum e_i = 0). */
T_TEST(measure_preload_and_temperature_compensation)
{
    const double e = 206e9, area = 25040e-6;
    double t[NS], eps[NT * NS], app[NT * NS], tmp[NT * NS], ref[NT * NS], reft[NT * NS];
    double fx[NS], fy[NS], gx[NS], gy[NS];
    for (size_t j = 0; j < NS; j++)
        t[j] = 0.0171 * (double)j;
    spoke_geom s[12];
    for (size_t i = 0; i < 12; i++)
        s[i] = (spoke_geom){tpi * (double)i / 12.0, 0.0, e * area, 3.85};
    synth_spokes(s, 12, t, NS, 3.9e4, -0.83e4, 6.1e3, tpi * 2.08, 1.3, eps, fx, fy);
    core_gauge g[12];
    for (size_t i = 0; i < 12; i++) {
        double pre = 1e-5 * sin(1.7 * (double)i + 0.3); /* pre-load, ~ 10 x the load strain */
        for (size_t j = 0; j < NS; j++) {
            /* Thermal strain differs per spoke and drifts in time (sun on one side). */
            double th = 4.1e-6 * (1.0 + 0.3 * cos((double)i)) * (1.0 + 0.21 * t[j]);
            double thr = 3.3e-6 * (1.0 + 0.5 * sin((double)i)) * (1.0 - 0.07 * t[j]);
            app[i * NS + j] = eps[i * NS + j] + pre + th;
            tmp[i * NS + j] = th;
            ref[i * NS + j] = pre + thr; /* standstill: no force strain */
            reft[i * NS + j] = thr;
        }
        double off = 0.0;
        T_CHECK_EQ(core_measure_preload(ref + i * NS, reft + i * NS, NS, &off, NULL), CORE_OK);
        T_CHECK_REL(off, pre, 1e-12);
        g[i] = (core_gauge){s[i].phi, 0.0, e * area, off, app + i * NS, tmp + i * NS};
    }
    T_CHECK_EQ(core_measure_spoke_load(g, 12, NS, gx, gy, NULL), CORE_OK);
    T_CHECK(max_rel_err(gx, fx, NS, 4e4) < 1e-9);
    T_CHECK(max_rel_err(gy, fy, NS, 4e4) < 1e-9);
    /* Without the temperature gauges: wrong by the unbalanced thermal strain. */
    for (size_t i = 0; i < 12; i++)
        g[i].temp_strain = NULL;
    T_CHECK_EQ(core_measure_spoke_load(g, 12, NS, gx, gy, NULL), CORE_OK);
    T_CHECK(max_rel_err(gx, fx, NS, 4e4) > 0.05);
    /* Without the pre-load offsets: wrong by the pre-load. */
    for (size_t i = 0; i < 12; i++) {
        g[i].temp_strain = tmp + i * NS;
        g[i].offset = 0.0;
    }
    T_CHECK_EQ(core_measure_spoke_load(g, 12, NS, gx, gy, NULL), CORE_OK);
    T_CHECK(max_rel_err(gx, fx, NS, 4e4) > 0.05);
    /* Uniform thermal strain, equally spaced: cancels with no temperature gauge. */
    for (size_t i = 0; i < 12; i++) {
        for (size_t j = 0; j < NS; j++)
            app[i * NS + j] = eps[i * NS + j] + 7.3e-6 * (1.0 + 0.4 * t[j]);
        g[i] = (core_gauge){s[i].phi, 0.0, e * area, 0.0, app + i * NS, NULL};
    }
    T_CHECK_EQ(core_measure_spoke_load(g, 12, NS, gx, gy, NULL), CORE_OK);
    T_CHECK(max_rel_err(gx, fx, NS, 4e4) < 1e-9);
    T_CHECK(max_rel_err(gy, fy, NS, 4e4) < 1e-9);
    /* ... but not when one spoke is missing (11 of 12: sum e_i != 0). */
    T_CHECK_EQ(core_measure_spoke_load(g, 11, NS, gx, gy, NULL), CORE_OK);
    double lost = 0.0;
    for (size_t j = 0; j < NS; j++)
        lost = fmax(lost, fabs(gx[j] - fx[j]));
    T_CHECK(lost > 0.1 * 4e4);
}

/* T 40–41: pads with load cells; pad i of stiffness s_i carries P_i = s_i (u . e_i) and reads
 * eps_i = P_i / k_i; F = K u with K = sum s_i e_i e_i^T. */
T_TEST(measure_load_cells)
{
    const size_t np = 8;
    double eps[8 * 4], fx[4], fy[4];
    core_gauge g[8];
    const double f[4][2] = {{1.37e5, -2.9e4}, {-8.1e4, 6.6e4}, {3.3e3, 1.21e5}, {0.0, -4.4e4}};
    double kxx = 0.0, kxy = 0.0, kyy = 0.0, s[8], kc[8], phi[8];
    for (size_t i = 0; i < np; i++) {
        phi[i] = tpi * (double)i / 8.0 + 0.05 * (double)(i % 3); /* imperfect pad angles */
        s[i] = 1.3e9 * (1.0 + 0.1 * (double)i);
        kc[i] = 2.9e10 * (1.0 - 0.04 * (double)i);
        kxx += s[i] * cos(phi[i]) * cos(phi[i]);
        kxy += s[i] * cos(phi[i]) * sin(phi[i]);
        kyy += s[i] * sin(phi[i]) * sin(phi[i]);
    }
    double det = kxx * kyy - kxy * kxy;
    for (size_t j = 0; j < 4; j++) {
        double ux = (kyy * f[j][0] - kxy * f[j][1]) / det,
               uy = (kxx * f[j][1] - kxy * f[j][0]) / det;
        for (size_t i = 0; i < np; i++)
            eps[i * 4 + j] = s[i] * (ux * cos(phi[i]) + uy * sin(phi[i])) / kc[i];
    }
    for (size_t i = 0; i < np; i++)
        g[i] = (core_gauge){phi[i], 0.37 /* ignored for cells */, kc[i], 0.0, eps + i * 4, NULL};
    T_CHECK_EQ(core_measure_cell_load(g, np, 4, fx, fy, NULL), CORE_OK);
    for (size_t j = 0; j < 4; j++) {
        T_CHECK_ABS(fx[j], f[j][0], 1e-9 * 1.4e5);
        T_CHECK_ABS(fy[j], f[j][1], 1e-9 * 1.4e5);
    }
}

/* T 42–45 against hand computation (values from an independent Python evaluation of the same
 * textbook relations: sigma = E eps, N = sigma A; tau = G gamma, gamma = 2 eps_45, G = E/(2(1+nu)),
 * M = tau J / ro; M = sigma I / ro): ro = 0.4125 m, ri = 0.1375 m, E = 206 GPa, nu = 0.3, 125 rpm.
 */
T_TEST(measure_shaft_telemetry)
{
    const core_shaft_section sec = {0.4125, 0.1375, 206e9, 0.3};
    const double ro = 0.4125, ri = 0.1375, e = 206e9, nu = 0.3, om = tpi * 125.0 / 60.0;
    double ax[3] = {-37.2e-6, 11.9e-6, 0.0}, v[3] = {21.7e-6, -3.1e-6, 5.5e-6},
           bx[3] = {13.9e-6, 0.0, -2.2e-6}, by[3] = {-8.3e-6, 4.4e-6, 0.0};
    double fa[3], mv[3], mbx[3], mby[3], sig[3], p[3];
    core_shaft_loads out = {fa, mv, mbx, mby, sig, p};
    T_CHECK_EQ(core_measure_shaft_loads(&sec, 3, ax, v, bx, by, om, &out, NULL), CORE_OK);
    T_CHECK_REL(fa[0], -3641291.239477132, 1e-13);
    T_CHECK_REL(mv[0], 374438.33525606187, 1e-13);
    T_CHECK_REL(mbx[0], 155900.93820454006, 1e-13);
    T_CHECK_REL(sig[0], 3335037.5710027614, 1e-13);
    T_CHECK_REL(p[0], 4901386.346928483, 1e-13);
    double jp = 0.5 * tpi / 2.0 * (pow(ro, 4) - pow(ri, 4)), in = jp / 2.0;
    double g = e / (2.0 * (1.0 + nu));
    for (size_t i = 0; i < 3; i++) {
        T_CHECK_REL(fa[i], e * ax[i] * 0.5 * tpi * (ro * ro - ri * ri), 1e-13);
        T_CHECK_REL(mv[i], g * 2.0 * v[i] * jp / ro, 1e-13);
        T_CHECK_REL(mbx[i], e * bx[i] * in / ro, 1e-13);
        T_CHECK_REL(mby[i], e * by[i] * in / ro, 1e-13);
        T_CHECK_REL(sig[i], e * hypot(bx[i], by[i]), 1e-13); /* = c sqrt(Mbx^2+Mby^2)/I */
        T_CHECK_REL(p[i], mv[i] * om, 1e-13);
    }
    /* Only some channels: the rest untouched. */
    double keep[3] = {-1.5, -1.5, -1.5};
    core_shaft_loads part = {NULL, NULL, keep, NULL, keep, NULL};
    T_CHECK_EQ(core_measure_shaft_loads(&sec, 3, NULL, NULL, NULL, by, om, &part, NULL), CORE_OK);
    T_CHECK_REL(keep[1], -1.5, 0);
    core_err er;
    core_err_clear(&er);
    core_shaft_section bad = {0.2, 0.3, 206e9, 0.3};
    T_CHECK_EQ(core_measure_shaft_loads(&bad, 3, ax, v, bx, by, om, &out, &er), CORE_E_INVALID);
    core_err_clear(&er);
    T_CHECK_EQ(core_measure_shaft_loads(&sec, 0, ax, v, bx, by, om, &out, &er), CORE_E_DIM);
    v[2] = NAN;
    core_err_clear(&er);
    T_CHECK_EQ(core_measure_shaft_loads(&sec, 3, ax, v, bx, by, om, &out, &er), CORE_E_NONFINITE);
}

/* Over whole periods: mean = static load, sample std of a cos = a sqrt(n / (2 (n - 1))). */
T_TEST(measure_load_stats)
{
    const size_t n = 240;
    double fx[240], fy[240];
    for (size_t i = 0; i < n; i++) {
        double ph = tpi * 7.0 * (double)i / (double)n + 0.43;
        fx[i] = -2.87e4 + 6.1e3 * cos(ph);
        fy[i] = 1.93e4 + 2.3e3 * sin(ph);
    }
    core_load_stats st;
    T_CHECK_EQ(core_measure_load_stats(fx, fy, n, &st, NULL), CORE_OK);
    T_CHECK_REL(st.mean_x, -2.87e4, 1e-12);
    T_CHECK_REL(st.mean_y, 1.93e4, 1e-12);
    T_CHECK_REL(st.std_x, 6.1e3 * sqrt((double)n / (2.0 * (double)(n - 1))), 1e-12);
    T_CHECK_REL(st.std_y, 2.3e3 * sqrt((double)n / (2.0 * (double)(n - 1))), 1e-12);
    T_CHECK_REL(st.mean_magnitude, sqrt(2.87e4 * 2.87e4 + 1.93e4 * 1.93e4), 1e-12);
    T_CHECK_REL(st.mean_direction, tpi / 2.0 - atan(1.93e4 / 2.87e4), 1e-12); /* 2nd quadrant */
}

T_TEST(measure_errors)
{
    core_err e;
    double x[4] = {1e-6, 2e-6, 3e-6, NAN}, fx[4], fy[4], off = 0.0;
    core_gauge g = {0.3, 0.0, 5e9, 0.0, x, NULL};
    core_err_clear(&e);
    T_CHECK_EQ(core_measure_spoke_load(&g, 0, 4, fx, fy, &e), CORE_E_DIM);
    core_err_clear(&e);
    T_CHECK_EQ(core_measure_spoke_load(&g, 1, 0, fx, fy, &e), CORE_E_DIM);
    core_err_clear(&e);
    T_CHECK_EQ(core_measure_spoke_load(&g, 1, 4, fx, fy, &e), CORE_E_NONFINITE);
    T_CHECK_STR(e.where, "core_measure_spoke_load");
    core_err_clear(&e);
    T_CHECK_EQ(core_measure_cell_load(&g, 1, 3, NULL, fy, &e), CORE_E_INVALID);
    g.gain = INFINITY;
    core_err_clear(&e);
    T_CHECK_EQ(core_measure_cell_load(&g, 1, 3, fx, fy, &e), CORE_E_INVALID);
    g.gain = 5e9;
    g.strain = NULL;
    core_err_clear(&e);
    T_CHECK_EQ(core_measure_spoke_load(&g, 1, 3, fx, fy, &e), CORE_E_INVALID);
    g.strain = x;
    g.temp_strain = x + 1; /* x[3] NaN reaches the temperature gauge at sample 2 */
    core_err_clear(&e);
    T_CHECK_EQ(core_measure_spoke_load(&g, 1, 3, fx, fy, &e), CORE_E_NONFINITE);
    core_err_clear(&e);
    T_CHECK_EQ(core_measure_preload(x, NULL, 0, &off, &e), CORE_E_DIM);
    core_err_clear(&e);
    T_CHECK_EQ(core_measure_preload(x, NULL, 4, &off, &e), CORE_E_NONFINITE);
    core_load_stats st;
    core_err_clear(&e);
    T_CHECK_EQ(core_measure_load_stats(x, x, 1, &st, &e), CORE_E_DIM);
    core_err_clear(&e);
    T_CHECK_EQ(core_measure_load_stats(x, x, 4, &st, &e), CORE_E_NONFINITE);
}
