/* tests/core/test_ump_nl.c — nonlinear magnetic pull (core/ump_nl, MODEL §5).
 *
 * References are independent of the quadrature: closed-form antiderivatives of the rim
 * integrals (derived in the comments below), MODEL §5's K_M and total-pull formula, and
 * central finite differences for the Jacobian. */
#include <math.h>
#include <string.h>

#include "core/ump_nl.h"
#include "tests/t.h"

/* Rim and pull of the tests: high-entropy values of hydropower size (D Table 1 scale). */
static core_ump_nl_params rim_params(double h, double l, core_ump_law law, double kt)
{
    core_ump_nl_params p;
    memset(&p, 0, sizeof p);
    p.height = h;
    p.offset = l;
    p.air_gap = 0.0123;
    p.ke = 2.385e8;
    p.kt = kt;
    p.law = law;
    return p;
}

static void init_ok(core_ump_nl *nl, const core_ump_nl_params *p)
{
    core_err e;
    core_err_clear(&e);
    T_CHECK_EQ(core_ump_nl_init(nl, p, &e), CORE_OK);
}

/* MODEL §5 K_M (column-major), written out here independently of core/ump.c. */
static void model_km(double kr, double kt, double h, double l, double km[16])
{
    double G = h * h / 12.0 + l * l;
    const double rows[4][4] = {{kr, kt, -l * kt, l * kr},
                               {-kt, kr, -l * kr, -l * kt},
                               {l * kt, -l * kr, G * kr, G * kt},
                               {l * kr, l * kt, -G * kt, G * kr}};
    for (int i = 0; i < 4; i++)
        for (int j = 0; j < 4; j++)
            km[i + 4 * j] = rows[i][j];
}

/* Radial law, tilted rim: R(xi) = 1 - |ur|^2/dR^2 = A + B xi + C xi^2 (C < 0) and
 *   int R^-3/2     = 2 (2 C xi + B) / (Delta sqrt R),       Delta = 4 A C - B^2,
 *   int xi R^-3/2  = -2 (2 A + B xi) / (Delta sqrt R),
 *   int xi^2 R^-3/2 = (int R^-1/2 - A int R^-3/2 - B int xi R^-3/2) / C,
 *   int R^-1/2     = -asin((2 C xi + B) / sqrt(-Delta)) / sqrt(-C)
 * (differentiate to check; standard tables, e.g. Gradshteyn & Ryzhik 2.264). */
static void radial_closed(const core_ump_nl_params *p, const double u[4], double f[4])
{
    double d2 = p->air_gap * p->air_gap;
    double a = u[3] * u[3] + u[2] * u[2], b = u[0] * u[3] - u[1] * u[2];
    double c0 = u[0] * u[0] + u[1] * u[1];
    double A = 1.0 - c0 / d2, B = -2.0 * b / d2, C = -a / d2, Dl = 4.0 * A * C - B * B;
    double I[3] = {0, 0, 0};
    for (int end = 0; end < 2; end++) {
        double xi = p->offset + (end ? 0.5 : -0.5) * p->height, sgn = end ? 1.0 : -1.0;
        double R = A + B * xi + C * xi * xi, sR = sqrt(R);
        double i0 = 2.0 * (2.0 * C * xi + B) / (Dl * sR);
        double i1 = -2.0 * (2.0 * A + B * xi) / (Dl * sR);
        double im = -asin((2.0 * C * xi + B) / sqrt(-Dl)) / sqrt(-C);
        double i2 = (im - A * i0 - B * i1) / C;
        I[0] += sgn * i0;
        I[1] += sgn * i1;
        I[2] += sgn * i2;
    }
    double s = p->ke / p->height;
    f[0] = s * (u[0] * I[0] + u[3] * I[1]);
    f[1] = s * (u[1] * I[0] - u[2] * I[1]);
    f[2] = -s * (u[1] * I[1] - u[2] * I[2]);
    f[3] = s * (u[0] * I[1] + u[3] * I[2]);
}

/* Componentwise law: with s = ur1/dR, xi = (dR s - x)/ry,
 *   int ur1 g dxi      = dR^2/ry [ (1 - s^2)^-1/2 ],
 *   int xi ur1 g dxi   = dR^2/ry^2 [ dR (s/sqrt(1-s^2) - asin s) - x (1 - s^2)^-1/2 ],
 * and likewise for y with s = ur2/dR, xi = (y - dR s)/rx. */
static void comp_closed(const core_ump_nl_params *p, const double u[4], double f[4])
{
    double d = p->air_gap, k = p->ke / p->height;
    double xa = p->offset - 0.5 * p->height, xb = p->offset + 0.5 * p->height;
    double Fx = 0, My = 0, Fy = 0, Mx = 0;
    for (int end = 0; end < 2; end++) {
        double xi = end ? xb : xa, sgn = end ? 1.0 : -1.0;
        double s1 = (u[0] + u[3] * xi) / d, s2 = (u[1] - u[2] * xi) / d;
        double q1 = 1.0 / sqrt(1.0 - s1 * s1), q2 = 1.0 / sqrt(1.0 - s2 * s2);
        Fx += sgn * d * d / u[3] * q1;
        My += sgn * d * d / (u[3] * u[3]) * (d * (s1 * q1 - asin(s1)) - u[0] * q1);
        /* y: dxi = -dR/rx ds, xi = (y - dR s)/rx */
        Fy += sgn * (-d * d / u[2]) * q2;
        Mx += sgn * (d * d / (u[2] * u[2])) * (u[1] * q2 - d * (s2 * q2 - asin(s2)));
    }
    f[0] = k * Fx;
    f[1] = k * Fy;
    f[2] = k * Mx;
    f[3] = k * My;
}

static double max_abs(const double *a, int n)
{
    double m = 0;
    for (int i = 0; i < n; i++)
        m = fmax(m, fabs(a[i]));
    return m;
}

/* A tilted state whose rim ends reach ratios r_top / r_bottom in the direction theta. */
static void
tilted_state(const core_ump_nl_params *p, double r_top, double r_bot, double th, double u[4])
{
    double xa = p->offset - 0.5 * p->height, xb = p->offset + 0.5 * p->height;
    /* ur(xi) along direction (cos th, sin th) with a small orthogonal component at the top */
    double ea = r_top * p->air_gap, eb = r_bot * p->air_gap;
    double slope = (eb - ea) / (xb - xa);
    double e0 = ea - slope * xa; /* magnitude at xi = 0 along the direction */
    u[0] = e0 * cos(th);
    u[1] = e0 * sin(th);
    u[3] = slope * cos(th);  /* ry: d ur1 / d xi */
    u[2] = -slope * sin(th); /* rx: d ur2 / d xi = -rx */
}

T_TEST(ump_nl_uniform_rim_total_pull)
{
    /* MODEL §5 / T 10-11: |f| = ke dR eps / (1 - eps^2)^(3/2) for a uniformly displaced rim */
    const double eps_list[4] = {0.0371, 0.3517, 0.7392, 0.95};
    for (int law = 0; law < 2; law++) {
        for (int hh = 0; hh < 2; hh++) {
            core_ump_nl nl;
            core_ump_nl_params p = rim_params(hh ? 1.385 : 0.0, 0.2135, (core_ump_law)law, 0.0);
            init_ok(&nl, &p);
            for (int k = 0; k < 4; k++) {
                double eps = eps_list[k], th = law == CORE_UMP_RADIAL ? 0.7133 : 0.0;
                double u[4] = {eps * p.air_gap * cos(th), eps * p.air_gap * sin(th), 0, 0};
                double f[4];
                core_ump_nl_info info;
                T_CHECK_EQ(core_ump_nl_force(&nl, u, f, NULL, &info, NULL), CORE_OK);
                double want = p.ke * p.air_gap * eps / pow(1.0 - eps * eps, 1.5);
                T_CHECK_REL(hypot(f[0], f[1]), want, 1e-12);
                T_CHECK_REL(core_ump_nl_pull(p.ke, p.air_gap, eps), want, 1e-14);
                /* the rim's centre is l below the hub: moment = l x force (My = l fx) */
                T_CHECK_REL(f[3], p.offset * f[0], 1e-12);
                T_CHECK_REL(f[2], -p.offset * f[1], 1e-12);
                T_CHECK_REL(info.r_max, eps, 1e-14);
                T_CHECK_EQ(info.contact, 0);
            }
        }
    }
    T_CHECK(isinf(core_ump_nl_pull(2.385e8, 0.0123, 1.0)));
}

T_TEST(ump_nl_exact_integrand_not_series)
{
    /* MODEL §5: the truncated series 1 + 3/2 r^2 + 15/8 r^4 + 35/16 r^6 + 315/128 r^8 is
     * ~53 % below the exact (1 - r^2)^(-3/2) at r = 0.9; the code must use the exact one. */
    double r = 0.9, r2 = r * r;
    double series = 1 + 1.5 * r2 + 15.0 / 8 * r2 * r2 + 35.0 / 16 * r2 * r2 * r2 +
                    315.0 / 128 * r2 * r2 * r2 * r2;
    double exact = pow(1.0 - r2, -1.5);
    T_CHECK_REL(1.0 - series / exact, 0.53, 0.01);
    core_ump_nl nl;
    core_ump_nl_params p = rim_params(1.385, -0.3113, CORE_UMP_RADIAL, 0.0);
    init_ok(&nl, &p);
    double u[4] = {r * p.air_gap, 0, 0, 0}, f[4];
    T_CHECK_EQ(core_ump_nl_force(&nl, u, f, NULL, NULL, NULL), CORE_OK);
    T_CHECK_REL(f[0], p.ke * u[0] * exact, 1e-13);
    T_CHECK(fabs(f[0] - p.ke * u[0] * series) > 0.5 * f[0]);
}

T_TEST(ump_nl_linear_limit_is_km)
{
    /* MODEL §5: for small u the pull is K_M u; the Jacobian at u = 0 is K_M exactly (the
     * kT part is linear by construction). Both laws, h > 0 and h = 0, l != 0. */
    const double kt = 0.3817e8;
    for (int law = 0; law < 2; law++) {
        for (int hh = 0; hh < 2; hh++) {
            double h = hh ? 1.385 : 0.0, l = -0.4127;
            core_ump_nl nl;
            core_ump_nl_params p = rim_params(h, l, (core_ump_law)law, kt);
            init_ok(&nl, &p);
            double km[16], jac[16], f[4], u0[4] = {0, 0, 0, 0};
            model_km(p.ke, kt, h, l, km);
            T_CHECK_EQ(core_ump_nl_force(&nl, u0, f, jac, NULL, NULL), CORE_OK);
            for (int i = 0; i < 16; i++)
                T_CHECK_ABS(jac[i], km[i], 1e-13 * max_abs(km, 16));
            /* |u|/dR ~ 1e-5: nonlinear correction ~ 1.5 r^2 ~ 1e-10 relative */
            double d = p.air_gap;
            double u[4] = {1.13e-5 * d, -0.71e-5 * d, 0.57e-5 * d / 1.385, 0.93e-5 * d / 1.385};
            T_CHECK_EQ(core_ump_nl_force(&nl, u, f, NULL, NULL, NULL), CORE_OK);
            for (int i = 0; i < 4; i++) {
                double want = 0;
                for (int j = 0; j < 4; j++)
                    want += km[i + 4 * j] * u[j];
                T_CHECK_REL(f[i], want, 1e-8);
            }
        }
    }
}

T_TEST(ump_nl_tilted_rim_closed_form)
{
    /* Quadrature vs the closed-form integrals above, rim ends up to 0.95 (target 1e-12) and
     * nearer the stator (0.999: the refinement keeps ~1e-10). */
    const double cases[5][3] = {{0.1137, 0.4529, 0.3},
                                {0.6171, 0.2238, 1.9},
                                {0.05, 0.95, -0.8},
                                {0.95, 0.3, 2.6},
                                {0.2, 0.999, 0.45}};
    for (int c = 0; c < 5; c++) {
        double tol = c < 4 ? 1e-12 : 1e-10;
        core_ump_nl nl;
        core_ump_nl_params p = rim_params(1.385, 0.2171, CORE_UMP_RADIAL, 0.0);
        init_ok(&nl, &p);
        double u[4], f[4], want[4];
        tilted_state(&p, cases[c][0], cases[c][1], cases[c][2], u);
        /* add an orthogonal offset so the eccentricity path is not a ray through the axis */
        u[0] += 0.01 * p.air_gap * -sin(cases[c][2]);
        u[1] += 0.01 * p.air_gap * cos(cases[c][2]);
        core_ump_nl_info info;
        T_CHECK_EQ(core_ump_nl_force(&nl, u, f, NULL, &info, NULL), CORE_OK);
        radial_closed(&p, u, want);
        for (int i = 0; i < 4; i++)
            T_CHECK_ABS(f[i], want[i], tol * max_abs(want, 4));
        T_CHECK(info.panels >= 1);
        T_CHECK_EQ(info.refined, 0);

        core_ump_nl_params pc = rim_params(1.385, 0.2171, CORE_UMP_COMPONENTWISE, 0.0);
        init_ok(&nl, &pc);
        T_CHECK_EQ(core_ump_nl_force(&nl, u, f, NULL, NULL, NULL), CORE_OK);
        comp_closed(&pc, u, want);
        for (int i = 0; i < 4; i++)
            T_CHECK_ABS(f[i], want[i], tol * max_abs(want, 4));
    }
}

static void fd_check(const core_ump_nl_params *p, const double u[4])
{
    core_ump_nl nl;
    init_ok(&nl, p);
    double jac[16], f[4];
    T_CHECK_EQ(core_ump_nl_force(&nl, u, f, jac, NULL, NULL), CORE_OK);
    double hs = p->height > 0 ? p->height : 1.0;
    double scale[4] = {p->air_gap, p->air_gap, p->air_gap / hs, p->air_gap / hs};
    double jmax = max_abs(jac, 16);
    for (int j = 0; j < 4; j++) {
        double up[4], um[4], fp[4], fm[4], del = 1e-5 * scale[j];
        memcpy(up, u, sizeof up);
        memcpy(um, u, sizeof um);
        up[j] += del;
        um[j] -= del;
        T_CHECK_EQ(core_ump_nl_force(&nl, up, fp, NULL, NULL, NULL), CORE_OK);
        T_CHECK_EQ(core_ump_nl_force(&nl, um, fm, NULL, NULL, NULL), CORE_OK);
        for (int i = 0; i < 4; i++) {
            /* entries scaled to the same units: J_ij scale_j vs the largest */
            double fd = (fp[i] - fm[i]) / (2 * del);
            T_CHECK_ABS(jac[i + 4 * j] * scale[j], fd * scale[j], 1e-7 * jmax * scale[j] + 0.0);
        }
    }
}

T_TEST(ump_nl_jacobian_vs_finite_differences)
{
    /* both laws, tilt, l != 0, h > 0 and h = 0, with and without kT */
    for (int law = 0; law < 2; law++) {
        for (int hh = 0; hh < 2; hh++) {
            for (int t = 0; t < 2; t++) {
                core_ump_nl_params p =
                    rim_params(hh ? 1.385 : 0.0, 0.3271, (core_ump_law)law, t ? 0.4413e8 : 0.0);
                double u[4];
                if (hh) {
                    tilted_state(&p, 0.3127, 0.8113, 0.6317, u);
                    u[0] += 0.0813 * p.air_gap;
                } else {
                    u[0] = 0.4137 * p.air_gap;
                    u[1] = -0.2519 * p.air_gap;
                    u[2] = 0.1173 * p.air_gap;
                    u[3] = -0.3311 * p.air_gap;
                }
                fd_check(&p, u);
            }
        }
    }
}

T_TEST(ump_nl_jacobian_symmetry)
{
    /* kT = 0: conservative pull, d f / d u symmetric; kT != 0: J - J^T = kT-skew part */
    for (int law = 0; law < 2; law++) {
        core_ump_nl nl;
        core_ump_nl_params p = rim_params(1.385, -0.2711, (core_ump_law)law, 0.0);
        init_ok(&nl, &p);
        double u[4], jac[16], f[4];
        tilted_state(&p, 0.7121, 0.2419, 1.1173, u);
        T_CHECK_EQ(core_ump_nl_force(&nl, u, f, jac, NULL, NULL), CORE_OK);
        double m = max_abs(jac, 16);
        for (int i = 0; i < 4; i++)
            for (int j = 0; j < i; j++)
                T_CHECK_ABS(jac[i + 4 * j], jac[j + 4 * i], 1e-14 * m);
        p.kt = 0.5113e8;
        init_ok(&nl, &p);
        double jt[16], km0[16], km1[16];
        T_CHECK_EQ(core_ump_nl_force(&nl, u, f, jt, NULL, NULL), CORE_OK);
        /* the kT contribution is the radial one's rows turned, (fy, -fx, My, -Mx) kT / ke
         * (issue 16: the tangential part follows the same nonlinear law); it is not the
         * linear K_M(0, kT) - K_M(0, 0) at this state (r up to 0.71) */
        double q = p.kt / p.ke, dev = 0.0;
        model_km(p.ke, p.kt, p.height, p.offset, km1);
        model_km(p.ke, 0.0, p.height, p.offset, km0);
        for (int j = 0; j < 4; j++) {
            const double *c = jac + 4 * j;
            const double rot[4] = {q * c[1], -q * c[0], q * c[3], -q * c[2]};
            for (int i = 0; i < 4; i++) {
                T_CHECK_ABS(jt[i + 4 * j] - jac[i + 4 * j], rot[i], 1e-13 * m);
                dev = fmax(dev, fabs(rot[i] - (km1[i + 4 * j] - km0[i + 4 * j])));
            }
        }
        T_CHECK(dev > 0.1 * p.kt);
        T_CHECK(fabs(jt[1] - jt[4]) > 1e7);
    }
}

/* Issue 16 item 2: the tangential part follows the nonlinear law (thesis §2.2: ke -> kT and
 * ur_i -> the perpendicular component). Two independent references: the closed-form integrals
 * of the radial and componentwise laws above, turned ((fy, -fx, My, -Mx) of a rim with ke =
 * kT), and a plain composite Simpson rule (20000 intervals, error ~ h^4) on the slice load
 * written out here. Tilted rim, l != 0, r from 0.21 to 0.87 along the rim. */
static void simpson_pull(const core_ump_nl_params *p, const double u[4], double f[4])
{
    enum { N = 20000 };
    double xa = p->offset - 0.5 * p->height, hs = p->height / N, d = p->air_gap;
    for (int i = 0; i < 4; i++)
        f[i] = 0.0;
    for (int k = 0; k <= N; k++) {
        double xi = xa + k * hs, w = (k == 0 || k == N) ? 1.0 : (k % 2 ? 4.0 : 2.0);
        double u1 = u[0] + u[3] * xi, u2 = u[1] - u[2] * xi;
        double g1, g2;
        if (p->law == CORE_UMP_RADIAL) {
            g1 = g2 = pow(1.0 - (u1 * u1 + u2 * u2) / (d * d), -1.5);
        } else {
            g1 = pow(1.0 - u1 * u1 / (d * d), -1.5);
            g2 = pow(1.0 - u2 * u2 / (d * d), -1.5);
        }
        double fx = p->ke * u1 * g1 + p->kt * u2 * g2, fy = p->ke * u2 * g2 - p->kt * u1 * g1;
        double c = w * hs / 3.0 / p->height;
        f[0] += c * fx;
        f[1] += c * fy;
        f[2] -= c * xi * fy;
        f[3] += c * xi * fx;
    }
}

T_TEST(ump_nl_tangential_nonlinear_vs_independent)
{
    for (int law = 0; law < 2; law++) {
        core_ump_nl_params p = rim_params(1.385, 0.2117, (core_ump_law)law, 0.3 * 2.385e8);
        core_ump_nl nl;
        init_ok(&nl, &p);
        double u[4];
        tilted_state(&p, 0.2113, 0.8713, 0.5173, u);
        u[1] += 0.0731 * p.air_gap; /* off the direction: the two laws differ */
        double f[4], fs[4], fr[4], ft[4];
        T_CHECK_EQ(core_ump_nl_force(&nl, u, f, NULL, NULL, NULL), CORE_OK);
        simpson_pull(&p, u, fs);
        /* closed form: radial part with ke, tangential = turned radial part with kT */
        core_ump_nl_params pt = p;
        pt.ke = p.kt;
        if (law == CORE_UMP_RADIAL) {
            radial_closed(&p, u, fr);
            radial_closed(&pt, u, ft);
        } else {
            comp_closed(&p, u, fr);
            comp_closed(&pt, u, ft);
        }
        const double want[4] = {fr[0] + ft[1], fr[1] - ft[0], fr[2] + ft[3], fr[3] - ft[2]};
        double m = max_abs(want, 4), lin[4], km[16];
        for (int i = 0; i < 4; i++) {
            T_CHECK_ABS(f[i], want[i], 1e-12 * m);
            T_CHECK_ABS(fs[i], want[i], 1e-10 * m);
        }
        /* and the tangential part is not the linear kT u of K_M any more */
        model_km(0.0, p.kt, p.height, p.offset, km);
        for (int i = 0; i < 4; i++) {
            lin[i] = 0.0;
            for (int j = 0; j < 4; j++)
                lin[i] += km[i + 4 * j] * u[j];
        }
        T_CHECK(fabs((ft[1] - lin[0]) / lin[0]) > 0.05);
    }
}

T_TEST(ump_nl_laws_coincide_along_one_axis)
{
    /* MODEL §5: radial and componentwise agree when the eccentricity lies along one axis
     * (forces and the in-plane stiffness; the transverse stiffness differs: ke g(r) vs ke) */
    for (int axis = 0; axis < 2; axis++) {
        core_ump_nl nr, nc;
        core_ump_nl_params pr = rim_params(1.385, 0.1771, CORE_UMP_RADIAL, 0.0);
        core_ump_nl_params pc = rim_params(1.385, 0.1771, CORE_UMP_COMPONENTWISE, 0.0);
        init_ok(&nr, &pr);
        init_ok(&nc, &pc);
        double u[4] = {0, 0, 0, 0};
        if (axis == 0) {
            u[0] = 0.4311 * pr.air_gap;
            u[3] = 0.2017 * pr.air_gap / 1.385;
        } else {
            u[1] = -0.5123 * pr.air_gap;
            u[2] = 0.1933 * pr.air_gap / 1.385;
        }
        double fr[4], fc[4], jr[16], jc[16];
        T_CHECK_EQ(core_ump_nl_force(&nr, u, fr, jr, NULL, NULL), CORE_OK);
        T_CHECK_EQ(core_ump_nl_force(&nc, u, fc, jc, NULL, NULL), CORE_OK);
        for (int i = 0; i < 4; i++)
            T_CHECK_ABS(fr[i], fc[i], 1e-13 * max_abs(fr, 4));
        /* in-plane block: x with ry (axis 0) or y with rx (axis 1) */
        int a = axis == 0 ? 0 : 1, b = axis == 0 ? 3 : 2;
        T_CHECK_REL(jr[a + 4 * a], jc[a + 4 * a], 1e-12);
        T_CHECK_REL(jr[a + 4 * b], jc[a + 4 * b], 1e-12);
        T_CHECK_REL(jr[b + 4 * b], jc[b + 4 * b], 1e-12);
        int o = 1 - a;
        T_CHECK(jr[o + 4 * o] > 1.05 * jc[o + 4 * o]);
    }
}

T_TEST(ump_nl_contact_is_flagged_and_finite)
{
    core_ump_nl nl;
    core_ump_nl_params p = rim_params(1.385, 0.2171, CORE_UMP_RADIAL, 0.2e8);
    init_ok(&nl, &p);
    double u[4], f[4], jac[16];
    /* lower end beyond the stator, upper end inside */
    tilted_state(&p, 0.4, 1.0371, 0.37, u);
    core_err e;
    core_err_clear(&e);
    core_ump_nl_info info;
    T_CHECK_EQ(core_ump_nl_force(&nl, u, f, jac, &info, &e), CORE_E_INVALID);
    T_CHECK_STR(e.where, "contact");
    T_CHECK_EQ(info.contact, 1);
    T_CHECK_REL(info.r_max, 1.0371, 1e-12);
    T_CHECK_REL(info.r_bottom, 1.0371, 1e-12);
    T_CHECK_REL(info.r_top, 0.4, 1e-12);
    for (int i = 0; i < 4; i++)
        T_CHECK(isfinite(f[i]));
    for (int i = 0; i < 16; i++)
        T_CHECK(isfinite(jac[i]));
    /* exactly touching with a point pull (h = 0), componentwise law */
    core_ump_nl_params pp = rim_params(0.0, 0.0, CORE_UMP_COMPONENTWISE, 0.0);
    init_ok(&nl, &pp);
    double ut[4] = {pp.air_gap, 0, 0, 0};
    T_CHECK_EQ(core_ump_nl_force(&nl, ut, f, NULL, &info, NULL), CORE_E_INVALID);
    T_CHECK_EQ(info.contact, 1);
    T_CHECK(isfinite(f[0]) && isfinite(f[1]));
    /* just inside: finite, large */
    ut[0] = 0.999999 * pp.air_gap;
    T_CHECK_EQ(core_ump_nl_force(&nl, ut, f, NULL, &info, NULL), CORE_OK);
    T_CHECK(isfinite(f[0]) && f[0] > 1e6 * pp.ke * pp.air_gap);
    /* non-finite state */
    core_err_clear(&e);
    ut[2] = NAN;
    T_CHECK_EQ(core_ump_nl_force(&nl, ut, f, jac, &info, &e), CORE_E_NONFINITE);
    T_CHECK(isfinite(f[0]));
    T_CHECK_STR(e.where, "core_ump_nl_force");
    T_CHECK_REL(core_ump_nl_ratio(&nl, (double[4]){0.3 * pp.air_gap, 0.4 * pp.air_gap, 0, 0}, 0.7),
                0.5, 1e-15);
}

T_TEST(ump_nl_refinement_near_stator)
{
    core_ump_nl nl;
    core_ump_nl_params p = rim_params(1.385, 0.2171, CORE_UMP_RADIAL, 0.0);
    init_ok(&nl, &p);
    double u[4], f[4];
    core_ump_nl_info info;
    tilted_state(&p, 0.1, 0.5, 0.2, u);
    T_CHECK_EQ(core_ump_nl_force(&nl, u, f, NULL, &info, NULL), CORE_OK);
    int few = info.panels;
    tilted_state(&p, 0.1, 0.9999, 0.2, u);
    T_CHECK_EQ(core_ump_nl_force(&nl, u, f, NULL, &info, NULL), CORE_OK);
    T_CHECK(info.panels > few);
    T_CHECK_EQ(info.refined, 0);
    /* a cap of one panel stops refinement and says so */
    p.max_panels = 1;
    init_ok(&nl, &p);
    T_CHECK_EQ(core_ump_nl_force(&nl, u, f, NULL, &info, NULL), CORE_OK);
    T_CHECK_EQ(info.refined, 1);
    T_CHECK_EQ(info.panels, 1);
}

T_TEST(ump_nl_gauss_rule_exact_for_polynomials)
{
    /* an n-point Gauss-Legendre rule integrates x^k exactly for k <= 2n - 1 */
    const int ns[4] = {1, 5, 16, 64};
    for (int t = 0; t < 4; t++) {
        core_ump_nl nl;
        core_ump_nl_params p = rim_params(1.0, 0.0, CORE_UMP_RADIAL, 0.0);
        p.n_gauss = ns[t];
        init_ok(&nl, &p);
        for (int k = 0; k <= 2 * ns[t] - 1 && k <= 40; k++) {
            double s = 0;
            for (int i = 0; i < ns[t]; i++)
                s += nl.gw[i] * pow(nl.gx[i], k);
            T_CHECK_ABS(s, k % 2 ? 0.0 : 2.0 / (k + 1), 1e-14);
        }
    }
}

T_TEST(ump_nl_init_errors_and_generator)
{
    core_ump_nl nl;
    core_err e;
    core_ump_nl_params base = rim_params(1.385, 0.2, CORE_UMP_RADIAL, 0.0), p;
    for (int c = 0; c < 9; c++) {
        p = base;
        switch (c) {
        case 0:
            p.height = -1;
            break;
        case 1:
            p.air_gap = 0;
            break;
        case 2:
            p.ke = NAN;
            break;
        case 3:
            p.law = (core_ump_law)7;
            break;
        case 4:
            p.n_gauss = 65;
            break;
        case 5:
            p.rho_min = 0.5;
            break;
        case 6:
            p.max_panels = -2;
            break;
        case 7:
            p.offset = INFINITY;
            break;
        default:
            p.max_panels = CORE_UMP_NL_PANELS_MAX + 1;
            break;
        }
        core_err_clear(&e);
        T_CHECK_EQ(core_ump_nl_init(&nl, &p, &e), CORE_E_INVALID);
        T_CHECK_STR(e.where, "core_ump_nl_init");
    }
    core_generator g;
    memset(&g, 0, sizeof g);
    g.rim_height = 1.385;
    g.rim_offset = -0.25;
    g.air_gap = 0.0123;
    g.k_radial = 2.1e8;
    g.k_tangential = 0.3e8;
    g.law = CORE_UMP_COMPONENTWISE;
    core_ump_nl_params_from_generator(&g, &p);
    init_ok(&nl, &p);
    T_CHECK_EQ(nl.p.n_gauss, CORE_UMP_NL_GAUSS_DEFAULT);
    T_CHECK_EQ(nl.p.max_panels, CORE_UMP_NL_PANELS_DEFAULT);
    T_CHECK_REL(nl.p.rho_min, CORE_UMP_NL_RHO_DEFAULT, 0);
    T_CHECK_REL(nl.p.offset, -0.25, 0);
    T_CHECK_REL(nl.p.kt, 0.3e8, 0);
    T_CHECK_EQ(nl.p.law, CORE_UMP_COMPONENTWISE);
}
