/* tests/core/test_bearing_film.c — the film Reynolds solver against closed forms and an
 * independent projected Gauss–Seidel solve. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "core/bearing_film.h"
#include "core/mem.h"
#include "tests/t.h"

#define FT_PI 3.14159265358979323846

/* Linear film H = a + b theta on [0, arc]: fills 2 nt + 1 samples. */
static void linear_film(double *h, size_t nt, double arc, double h_in, double h_out)
{
    for (size_t s = 0; s <= 2 * nt; s++)
        h[s] = h_in + (h_out - h_in) * (double)s / (double)(2 * nt);
    (void)arc;
}

/* Infinitely wide plane slider, closed form (e.g. Hamrock, Fundamentals of Fluid Film
 * Lubrication, §8): d/dth(H^3 dP/dth) = dH/dth, H = a + b th, P(0) = P(arc) = 0:
 * P(th) = -(1/b)(1/H - 1/Hin) + (Hs / (2 b))(1/H^2 - 1/Hin^2), Hs = 2 Hin Hout / (Hin + Hout).
 * Peak at H = Hs. */
static double slider_p(double H, double h_in, double h_out, double b)
{
    double hs = 2 * h_in * h_out / (h_in + h_out);
    return -(1 / b) * (1 / H - 1 / h_in) + hs / (2 * b) * (1 / (H * H) - 1 / (h_in * h_in));
}

/* mid-plane pressure of a very wide pad vs the 1-D slider; returns max relative error */
static double slider_error(size_t nt)
{
    double arc = 0.4123, h_in = 2.385, h_out = 1.0 + 0.1234, half = 30 * arc;
    core_err err;
    core_err_clear(&err);
    core_film_ws *ws = core_film_ws_create(nt, 40, 0, 50, &err);
    double *h = malloc((2 * nt + 1) * sizeof *h);
    size_t nth, nzn;
    linear_film(h, nt, arc, h_in, h_out);
    T_CHECK_EQ(core_film_solve(ws, h, arc, half, &err), CORE_OK);
    core_film_grid(ws, &nth, &nzn);
    double *p = malloc(nth * nzn * sizeof *p);
    core_film_pressure(ws, p, nth);
    double b = (h_out - h_in) / arc, emax = 0, pmax = 0;
    size_t mid = (nzn - 1) / 2;
    for (size_t i = 0; i < nth; i++) {
        double th = arc * (double)i / (double)nt;
        double ref = slider_p(h_in + b * th, h_in, h_out, b);
        if (ref > pmax)
            pmax = ref;
    }
    for (size_t i = 0; i < nth; i++) {
        double th = arc * (double)i / (double)nt;
        double ref = slider_p(h_in + b * th, h_in, h_out, b);
        double e = fabs(p[i + mid * nth] - ref) / pmax;
        if (e > emax)
            emax = e;
    }
    free(p);
    free(h);
    core_film_ws_destroy(ws);
    return emax;
}

T_TEST(bearing_film_slider_closed_form)
{
    double e1 = slider_error(20), e2 = slider_error(40);
    /* second-order finite volumes: 20 intervals within 0.2 % of the peak, and the error
     * falls by ~4 when the mesh is halved */
    T_CHECK_ABS(e1, 0, 2e-3);
    T_CHECK_ABS(e2, 0, 5e-4);
    T_CHECK(e1 / e2 > 3.0 && e1 / e2 < 5.0);
}

/* Independent reference: projected Gauss–Seidel (Christopherson) on the same finite-volume
 * stencil, written here from the equations in bearing_film.h, iterated to 1e-14. */
static void pgs_reference(const double *h,
                          size_t nt,
                          size_t nz,
                          double arc,
                          double half,
                          int periodic,
                          double *p /* (nt+1) x (nz+1), p[k + j (nt+1)] */)
{
    double dth = arc / (double)nt, dz = half / (double)nz;
    size_t ld = nt + 1;
    memset(p, 0, ld * (nz + 1) * sizeof *p);
    for (int sweep = 0; sweep < 200000; sweep++) {
        double change = 0;
        size_t k0 = periodic ? 0 : 1, k1 = periodic ? nt : nt - 1;
        for (size_t k = k0; k < k1 + (periodic ? 0 : 1); k++) {
            for (size_t j = 0; j < nz; j++) {
                double dzj = j == 0 ? 0.5 * dz : dz;
                size_t s = 2 * k;
                double hm = h[s == 0 ? 2 * nt - 1 : s - 1], hp = h[s + 1], hn = h[s];
                double cm = hm * hm * hm * dzj / dth, cp = hp * hp * hp * dzj / dth;
                double cz = hn * hn * hn * dth / dz;
                size_t km = periodic ? (k + nt - 1) % nt : k - 1;
                size_t kp = periodic ? (k + 1) % nt : k + 1;
                double pm = p[km + j * ld], pp = p[kp + j * ld];
                double pzp = p[k + (j + 1) * ld], pzm = j > 0 ? p[k + (j - 1) * ld] : 0;
                double diag = cm + cp + cz + (j > 0 ? cz : 0);
                double b = -(hp - hm) * dzj;
                double v = (b + cm * pm + cp * pp + cz * pzp + (j > 0 ? cz * pzm : 0)) / diag;
                if (v < 0)
                    v = 0;
                change = fmax(change, fabs(v - p[k + j * ld]));
                p[k + j * ld] = v;
            }
        }
        if (periodic)
            for (size_t j = 0; j <= nz; j++)
                p[nt + j * ld] = p[j * ld];
        if (change < 1e-14)
            break;
    }
}

static void cavitation_case(int periodic)
{
    size_t nt = periodic ? 36 : 18, nz = 6;
    double arc = periodic ? 2 * FT_PI : 1.7, half = 0.5 * 0.8123, th0 = periodic ? 0 : 2.2;
    double X = 0.4385, Y = -0.2817;
    double *h = malloc((2 * nt + 1) * sizeof *h);
    for (size_t s = 0; s <= 2 * nt; s++) {
        double th = th0 + arc * (double)s / (double)(2 * nt);
        h[s] = 1 - X * cos(th) - Y * sin(th);
    }
    core_err err;
    core_err_clear(&err);
    core_film_ws *ws = core_film_ws_create(nt, nz, periodic, 100, &err);
    T_CHECK(ws != NULL);
    T_CHECK_EQ(core_film_solve(ws, h, arc, half, &err), CORE_OK);
    size_t nth, nzn;
    core_film_grid(ws, &nth, &nzn);
    T_CHECK_EQ(nth, nt + 1);
    T_CHECK_EQ(nzn, 2 * nz + 1);
    double *p = malloc(nth * nzn * sizeof *p), *ref = malloc(nth * (nz + 1) * sizeof *ref);
    core_film_pressure(ws, p, nth);
    pgs_reference(h, nt, nz, arc, half, periodic, ref);
    double pmax = 0, emax = 0, neg = 0;
    int dry = 0;
    for (size_t j = 0; j <= nz; j++)
        for (size_t k = 0; k < nth; k++) {
            double got = p[k + (nz + j) * nth]; /* upper half, j from the mid-plane */
            pmax = fmax(pmax, ref[k + j * nth]);
            emax = fmax(emax, fabs(got - ref[k + j * nth]));
            neg = fmin(neg, got);
            dry += (j < nz && got == 0);
        }
    T_CHECK(emax <= 1e-9 * pmax);
    T_CHECK(neg >= 0); /* Reynolds condition p >= 0 */
    T_CHECK(dry > 0);  /* this film cavitates */
    T_CHECK(pmax > 0.01);
    /* mirror symmetry about the mid-plane */
    T_CHECK(p[5 + 2 * nth] == p[5 + (nzn - 3) * nth]);
    T_CHECK_REL(core_film_max_pressure(ws), pmax, 1e-9);
    free(ref);
    free(p);
    free(h);
    core_film_ws_destroy(ws);
}

T_TEST(bearing_film_cavitation_matches_projected_gauss_seidel)
{
    cavitation_case(0);
    cavitation_case(1);
}

/* Linearized coefficients against central differences of the static forces.
 * preload 0.3 and a strong tilt: the pad film converges everywhere, no cavitation, and
 * the linearization is the exact derivative of the discrete forces (to 1e-6).
 * preload -0.9 (a diverging-converging pad): the film ruptures; the linearization then puts
 * the rupture boundary between nodes (sub-cell), while differences of the discrete forces
 * see it jump node by node, so they agree only to the mesh resolution (5 % here). */
static void fd_case(double preload, double X, double Y, double tilt, double rel_tol)
{
    size_t nt = 30, nz = 7, ns = 2 * nt + 1;
    double arc = 1.2345, half = 0.3817, th0 = 4.1, thp = th0 + 0.6 * arc;
    double q0[3] = {X, Y, tilt};
    double *h = malloc(ns * sizeof *h), *g = malloc(3 * ns * sizeof *g);
    core_err err;
    core_err_clear(&err);
    core_film_ws *ws = core_film_ws_create(nt, nz, 0, 100, &err);
    for (size_t s = 0; s < ns; s++) {
        double th = th0 + arc * (double)s / (double)(2 * nt);
        g[s] = -cos(th);
        g[s + ns] = -sin(th);
        g[s + 2 * ns] = -sin(th - thp);
    }
    double k[9], c[9];
    for (size_t s = 0; s < ns; s++)
        h[s] = 1 - preload * cos(th0 + arc * (double)s / (double)(2 * nt) - thp) + q0[0] * g[s] +
               q0[1] * g[s + ns] + q0[2] * g[s + 2 * ns];
    T_CHECK_EQ(core_film_solve(ws, h, arc, half, &err), CORE_OK);
    T_CHECK_EQ(core_film_coefficients(ws, 3, g, ns, k, c, &err), CORE_OK);
    double dk[3];
    T_CHECK_EQ(core_film_stiffness_column(ws, 3, g, ns, 1, dk, &err), CORE_OK);
    T_CHECK_REL(dk[2], k[2 + 3], 1e-14); /* the same column as the full set */
    core_err_clear(&err);
    T_CHECK_EQ(core_film_stiffness_column(ws, 3, g, ns, 3, dk, &err), CORE_E_DIM);
    /* damping column r = 2 after a stiffness column: the same numbers as the full set */
    double dc[3];
    T_CHECK_EQ(core_film_damping_column(ws, 3, g, ns, 2, dc, &err), CORE_OK);
    for (int q = 0; q < 3; q++)
        T_CHECK_REL(dc[q], c[q + 3 * 2], 1e-14);
    core_err_clear(&err);
    T_CHECK_EQ(core_film_damping_column(ws, 3, g, ns, 3, dc, &err), CORE_E_DIM);
    double kmax = 0;
    for (int i = 0; i < 9; i++)
        kmax = fmax(kmax, fabs(k[i]));
    double step = 1e-6;
    for (int r = 0; r < 3; r++) {
        double qp[3], qm[3];
        for (int sgn = 0; sgn < 2; sgn++) {
            double d = sgn ? -step : step;
            for (size_t s = 0; s < ns; s++)
                h[s] = 1 - preload * cos(th0 + arc * (double)s / (double)(2 * nt) - thp) +
                       q0[0] * g[s] + q0[1] * g[s + ns] + q0[2] * g[s + 2 * ns] +
                       d * g[s + (size_t)r * ns];
            T_CHECK_EQ(core_film_solve(ws, h, arc, half, &err), CORE_OK);
            core_film_forces(ws, 3, g, ns, sgn ? qm : qp);
        }
        for (int q = 0; q < 3; q++)
            T_CHECK_ABS(k[q + 3 * r], -(qp[q] - qm[q]) / (2 * step), rel_tol * kmax);
    }
    /* squeeze damping of a pressurised film is positive on the diagonal */
    T_CHECK(c[0] > 0 && c[4] > 0 && c[8] > 0);
    free(g);
    free(h);
    core_film_ws_destroy(ws);
}

T_TEST(bearing_film_stiffness_matches_finite_differences)
{
    fd_case(0.3, 0.1017, -0.0523, 0.5, 1e-6);
    fd_case(-0.9, 0.1385, -0.4213, 0.0712, 0.05);
}

/* Petroff integral of 1/H over a full concentric-to-eccentric film: closed form
 * integral_0^{2 pi} dth / (1 - e cos th) = 2 pi / sqrt(1 - e^2), times 2 zeta_half. */
T_TEST(bearing_film_petroff_closed_form)
{
    size_t nt = 48;
    double e = 0.6173, half = 0.4455;
    double *h = malloc((2 * nt + 1) * sizeof *h);
    for (size_t s = 0; s <= 2 * nt; s++)
        h[s] = 1 - e * cos(2 * FT_PI * (double)s / (double)(2 * nt));
    core_film_ws *ws = core_film_ws_create(nt, 4, 1, 50, NULL);
    T_CHECK_EQ(core_film_solve(ws, h, 0, half, NULL), CORE_OK);
    T_CHECK_REL(core_film_petroff(ws), 2 * FT_PI / sqrt(1 - e * e) * 2 * half, 1e-9);
    free(h);
    core_film_ws_destroy(ws);
}

T_TEST(bearing_film_errors)
{
    core_err err;
    double h[9] = {1, 1, 1, 1, 1, 1, 1, 1, 1}, g[9] = {0}, k[1], c[1];
    core_err_clear(&err);
    T_CHECK(core_film_ws_create(3, 4, 0, 10, &err) == NULL);
    T_CHECK_EQ(err.code, CORE_E_INVALID);
    core_err_clear(&err);
    T_CHECK(core_film_ws_create(4, 1, 0, 10, &err) == NULL);
    T_CHECK_EQ(err.code, CORE_E_INVALID);
    core_err_clear(&err);
    T_CHECK(core_film_ws_create(4, 4, 0, 0, &err) == NULL);
    T_CHECK_EQ(err.code, CORE_E_INVALID);
    core_err_clear(&err);
    T_CHECK(core_film_ws_create((size_t)1 << 22, 400, 1, 10, &err) == NULL);
    T_CHECK_EQ(err.code, CORE_E_LIMIT);
    core_film_ws_destroy(NULL);

    core_film_ws *ws = core_film_ws_create(4, 2, 0, 10, NULL);
    T_CHECK_EQ(core_film_n_samples(ws), 9);
    core_err_clear(&err);
    T_CHECK_EQ(core_film_coefficients(ws, 1, g, 9, k, c, &err), CORE_E_INTERNAL);
    core_err_clear(&err);
    T_CHECK_EQ(core_film_coefficients(ws, 0, g, 9, k, c, &err), CORE_E_DIM);
    core_err_clear(&err);
    T_CHECK_EQ(core_film_coefficients(ws, 1, g, 3, k, c, &err), CORE_E_DIM);
    core_err_clear(&err);
    T_CHECK_EQ(core_film_damping_column(ws, 1, g, 9, 0, k, &err), CORE_E_INTERNAL);
    T_CHECK(core_film_max_pressure(ws) == 0);
    core_err_clear(&err);
    h[3] = 0;
    T_CHECK_EQ(core_film_solve(ws, h, 1.0, 0.5, &err), CORE_E_INVALID);
    h[3] = NAN;
    core_err_clear(&err);
    T_CHECK_EQ(core_film_solve(ws, h, 1.0, 0.5, &err), CORE_E_INVALID);
    h[3] = 1;
    core_err_clear(&err);
    T_CHECK_EQ(core_film_solve(ws, h, -1.0, 0.5, &err), CORE_E_INVALID);
    core_err_clear(&err);
    T_CHECK_EQ(core_film_solve(ws, h, 1.0, 0.0, &err), CORE_E_INVALID);
    core_film_ws_destroy(ws);

    /* one active-set sweep cannot settle a cavitating film */
    size_t nt = 24;
    double hh[49];
    for (size_t s = 0; s <= 2 * nt; s++)
        hh[s] = 1 - 0.6 * cos(2 * FT_PI * (double)s / (double)(2 * nt));
    ws = core_film_ws_create(nt, 4, 1, 1, NULL);
    core_err_clear(&err);
    T_CHECK_EQ(core_film_solve(ws, hh, 0, 0.5, &err), CORE_E_NOCONV);
    T_CHECK_EQ(err.code, CORE_E_NOCONV);
    core_film_ws_destroy(ws);
}

T_TEST(bearing_film_oom)
{
    int fired = 1;
    for (long n = 1; fired && n < 100; n++) {
        core_err err;
        core_err_clear(&err);
        core_fault_arm(n);
        core_film_ws *ws = core_film_ws_create(8, 3, 1, 10, &err);
        fired = core_fault_hit();
        core_fault_arm(0);
        if (fired) {
            T_CHECK(ws == NULL);
            T_CHECK_EQ(err.code, CORE_E_NOMEM);
        } else {
            T_CHECK(ws != NULL);
        }
        core_film_ws_destroy(ws);
    }
    T_CHECK(!fired);
}
