/* tests/core/test_support.c — bearing supports (issue 6): a support mass on a spring and
 * damper between a bearing and ground, as extra DOFs (core/fe.c), through the static solve,
 * the eigen-analysis and the unbalance response.
 *
 * References, computed here independently of core:
 *  - statics: a shaft on two bearings, each in series with its support, loaded at z = aL by
 *    F: the reactions are (1 - a) F and a F (statics), each end moves by
 *    (K_b^-1 + K_s^-1) R (two springs in series, 2x2 matrices), the support by K_s^-1 R, and
 *    the load point by the simply supported Euler-Bernoulli deflection F a^2 b^2 L^3 / (3 EI)
 *    plus the rigid-body part (1 - a) d0 + a d1 (cubic Hermite elements are exact for nodal
 *    point loads); to 5e-12 (the LU solve of K, condition ~1e4, leaves ~1e-12);
 *  - a symmetric massless shaft with a mass m at mid-span, identical bearings kb and supports
 *    (ks, ms) at its ends: the symmetric modes are the 2-DOF chain m -- K1 -- 2 ms -- 2 ks with
 *    K1 = k_sh 2 kb / (k_sh + 2 kb), k_sh = 48 EI / L^3; the antisymmetric mode rotates the
 *    massless shaft rigidly about its mid-span, the bearings carry nothing and the supports
 *    vibrate alone at sqrt(ks / ms);
 *  - a massless, undamped support is a spring in series: K_eq = (K_b^-1 + K_s^-1)^-1; damped,
 *    at one frequency w the impedances combine, Z_eq = (Z_b^-1 + Z_s^-1)^-1, Z = K + i w C;
 *  - d'Alembert: summing the x (or y) rows of the steady-state equation with the rigid
 *    translation vector, shaft and bearing blocks cancel, so the supports' ground forces add
 *    up to the unbalance force plus w^2 times the translational momentum amplitude. */
#include <complex.h>
#include <math.h>
#include <string.h>

#include "core/eig.h"
#include "core/fe.h"
#include "core/mem.h"
#include "core/static.h"
#include "core/unbalance.h"
#include "tests/t.h"

static const double SP_PI = 3.14159265358979323846;

/* inverse of a 2x2 matrix a[row][col] */
static void inv2(const double a[2][2], double out[2][2])
{
    double det = a[0][0] * a[1][1] - a[0][1] * a[1][0];
    out[0][0] = a[1][1] / det;
    out[0][1] = -a[0][1] / det;
    out[1][0] = -a[1][0] / det;
    out[1][1] = a[0][0] / det;
}

static void mul2v(const double a[2][2], const double v[2], double out[2])
{
    out[0] = a[0][0] * v[0] + a[0][1] * v[1];
    out[1] = a[1][0] * v[0] + a[1][1] * v[1];
}

static void set2(double m[2][2], double xx, double xy, double yx, double yy)
{
    m[0][0] = xx;
    m[0][1] = xy;
    m[1][0] = yx;
    m[1][1] = yy;
}

/* ---- 1. statics: series springs ------------------------------------------------------------ */

T_TEST(support_static_series_springs)
{
    const double L = 4.317, a = 0.3719, od = 0.5213, id = 0.1034, E = 2.07e11;
    const double F[2] = {7.31e4, -4.27e4};
    core_section sec = {L, od, id, E, E / 2.6, 7850.0, 3};
    core_rigid_body body;
    memset(&body, 0, sizeof body);
    strcpy(body.name, "load");
    body.z = a * L;
    body.mass = 1234.5;
    core_bearing br[2];
    memset(br, 0, sizeof br);
    strcpy(br[0].name, "top");
    br[0].z = 0.0;
    set2(br[0].coef.k, 3.71e8, 2.3e7, -1.9e7, 4.13e8);
    br[0].has_support = 1;
    set2(br[0].support_k, 8.3e8, 4.1e7, 3.3e7, 9.7e8);
    set2(br[0].support_c, 1.3e5, 0, 0, 1.7e5);
    br[0].support_m = 2.3e3;
    strcpy(br[1].name, "bottom");
    br[1].z = L;
    set2(br[1].coef.k, 5.17e8, 0, 0, 5.17e8);
    br[1].has_support = 1;
    set2(br[1].support_k, 6.9e8, -1.2e7, -1.2e7, 7.7e8);
    br[1].support_m = 0.0; /* massless support */
    core_unit u;
    memset(&u, 0, sizeof u);
    u.theory = CORE_THEORY_EULER_BERNOULLI;
    u.n_sections = 1;
    u.sections = &sec;
    u.n_bodies = 1;
    u.bodies = &body;
    u.n_bearings = 2;
    u.bearings = br;

    core_err e;
    core_err_clear(&e);
    core_model *m = NULL;
    T_CHECK_EQ(core_model_create(&u, &m, &e), CORE_OK);
    if (!m)
        return;
    size_t n = core_model_n_dof(m), nsh = core_model_n_shaft_dof(m);
    T_CHECK_EQ(nsh, 4 * core_model_n_nodes(m));
    T_CHECK_EQ(n, nsh + 4);
    T_CHECK_EQ(core_model_n_supports(m), 2);
    T_CHECK_EQ(core_model_support_dof(m, 0), nsh);
    T_CHECK_EQ(core_model_support_dof(m, 1), nsh + 2);
    T_CHECK_EQ(core_model_support_dof(m, 2), (size_t)-1);

    double *f = core_calloc(n, sizeof *f);
    size_t bn = core_model_body_node(m, 0);
    f[core_dof(bn, CORE_DOF_X)] = F[0];
    f[core_dof(bn, CORE_DOF_Y)] = F[1];
    core_static_ws *ws = core_static_ws_create(m, &e);
    core_static_result *r = core_static_result_create(m, 4, &e);
    T_CHECK(ws && r && f);
    if (ws && r && f) {
        T_CHECK_EQ(core_static_solve(m, 0.0, f, NULL, ws, NULL, NULL, r, &e), CORE_OK);
        T_CHECK(r->found);
        double EI = E * SP_PI * (pow(od, 4) - pow(id, 4)) / 64.0, b = 1.0 - a;
        double R[2][2] = {{b * F[0], b * F[1]}, {a * F[0], a * F[1]}}, d[2][2], s[2][2];
        for (int i = 0; i < 2; i++) {
            double kbi[2][2], ksi[2][2], fl[2][2];
            inv2(br[i].coef.k, kbi);
            inv2(br[i].support_k, ksi);
            for (int p = 0; p < 2; p++)
                for (int q = 0; q < 2; q++)
                    fl[p][q] = kbi[p][q] + ksi[p][q];
            mul2v(fl, R[i], d[i]);
            mul2v(ksi, R[i], s[i]);
            size_t dj = core_dof(core_model_bearing_node(m, (size_t)i), CORE_DOF_X);
            size_t ds = core_model_support_dof(m, (size_t)i);
            for (int p = 0; p < 2; p++) {
                T_CHECK_REL(r->q[dj + (size_t)p], d[i][p], 5e-12);
                T_CHECK_REL(r->q[ds + (size_t)p], s[i][p], 5e-12);
                T_CHECK_REL(r->support_q[2 * i + p], s[i][p], 5e-12);
                T_CHECK_REL(r->bearing_load[2 * i + p], R[i][p], 5e-12);
                T_CHECK_REL(r->support_load[2 * i + p], R[i][p], 5e-12);
            }
        }
        for (int p = 0; p < 2; p++) {
            double want = F[p] * a * a * b * b * L * L * L / (3 * EI) + b * d[0][p] + a * d[1][p];
            T_CHECK_REL(r->q[core_dof(bn, p)], want, 5e-12);
        }
    }
    core_static_result_destroy(r);
    core_static_ws_destroy(ws);
    core_free(f);
    core_model_destroy(m);
}

/* ---- 2. a 2-DOF chain per direction ---------------------------------------------------------- */

T_TEST(support_modes_two_dof_chain)
{
    const double L = 3.113, od = 0.4127, E = 2.06e11, mass = 2.719e4;
    const double kb = 3.17e8, ks = 7.43e8, ms = 4.31e3;
    core_section sec = {L, od, 0.0, E, E / 2.6, 0.0, 2}; /* massless */
    core_rigid_body body;
    memset(&body, 0, sizeof body);
    body.z = L / 2;
    body.mass = mass;
    core_bearing br[2];
    memset(br, 0, sizeof br);
    for (int i = 0; i < 2; i++) {
        br[i].z = i ? L : 0.0;
        set2(br[i].coef.k, kb, 0, 0, kb);
        br[i].has_support = 1;
        set2(br[i].support_k, ks, 0, 0, ks);
        br[i].support_m = ms;
    }
    core_unit u;
    memset(&u, 0, sizeof u);
    u.theory = CORE_THEORY_EULER_BERNOULLI;
    u.n_sections = 1;
    u.sections = &sec;
    u.n_bodies = 1;
    u.bodies = &body;
    u.n_bearings = 2;
    u.bearings = br;

    double EI = E * SP_PI * pow(od, 4) / 64.0, ksh = 48 * EI / (L * L * L);
    double K1 = ksh * 2 * kb / (ksh + 2 * kb), K2 = 2 * ks, M1 = mass, M2 = 2 * ms;
    /* det([[K1 - w2 M1, -K1], [-K1, K1 + K2 - w2 M2]]) = 0 */
    double qa = M1 * M2, qb = -(K1 * M2 + (K1 + K2) * M1), qc = K1 * K2;
    double disc = sqrt(qb * qb - 4 * qa * qc);
    double want[3] = {sqrt((-qb - disc) / (2 * qa)), sqrt(ks / ms), sqrt((-qb + disc) / (2 * qa))};
    if (want[1] > want[2]) {
        double t = want[1];
        want[1] = want[2];
        want[2] = t;
    }

    core_err e;
    core_err_clear(&e);
    core_model *m = NULL;
    T_CHECK_EQ(core_model_create(&u, &m, &e), CORE_OK);
    if (!m)
        return;
    size_t n = core_model_n_dof(m);
    core_eig_ws *ws = core_eig_ws_create(m, &e);
    core_modes *md = core_modes_create(n, core_model_n_nodes(m), 12, &e);
    T_CHECK(ws && md);
    if (ws && md) {
        T_CHECK_EQ(core_eig_modes(m, 0.0, ws, md, &e), CORE_OK);
        T_CHECK_EQ(md->n_modes, 6); /* x and y of each */
        for (size_t i = 0; i < md->n_modes && i < 6; i++)
            T_CHECK_REL(md->modes[i].wd, want[i / 2], 1e-9);
        /* the supports take part in the shape: in the antisymmetric pair the mass is at rest
         * and the supports move in opposite directions */
        size_t s0 = core_model_support_dof(m, 0), s1 = core_model_support_dof(m, 1);
        const core_mode *anti = &md->modes[2];
        if (want[1] != sqrt(ks / ms))
            anti = &md->modes[4];
        double sx = cabs(anti->shape[s0]) + cabs(anti->shape[s0 + 1]);
        T_CHECK(sx > 0);
        T_CHECK_REL(creal(anti->shape[s0] + anti->shape[s1]), 0.0, 1e-9 * sx);
        /* the shape is scaled on the shaft: its largest translational entry is 1 */
        double big = 0;
        for (size_t k = 0; k < core_model_n_nodes(m); k++)
            for (int d = 0; d < 2; d++)
                big = fmax(big, cabs(anti->shape[core_dof(k, d)]));
        T_CHECK_REL(big, 1.0, 1e-12);
    }
    /* more shaft nodes than the DOFs hold: refused */
    core_modes *bad = core_modes_create(n, n / 4 + 1, 4, &e);
    if (ws && bad) {
        core_err_clear(&e);
        T_CHECK_EQ(core_eig_modes(m, 0.0, ws, bad, &e), CORE_E_DIM);
    }
    core_modes_destroy(bad);
    core_modes_destroy(md);
    core_eig_ws_destroy(ws);
    core_model_destroy(m);
}

/* ---- 3. a massless support is a spring (impedance) in series ------------------------------- */

typedef struct rotor {
    core_section sec;
    core_rigid_body body;
    core_bearing br[2];
    core_unit u;
} rotor;

/* Timoshenko shaft with mass, a disk off mid-span (gyroscopic), two bearings. */
static void rotor_init(rotor *r)
{
    memset(r, 0, sizeof *r);
    core_section s = {2.871, 0.3137, 0.0413, 2.08e11, 2.08e11 / 2.6, 7810.0, 4};
    r->sec = s;
    strcpy(r->body.name, "disk");
    r->body.z = 0.41 * 2.871;
    r->body.mass = 3.917e3;
    r->body.jp = 2.713e3;
    r->body.jt = 1.419e3;
    r->body.unb_eccentricity = 3.1e-5;
    r->body.unb_phase = 0.6173;
    r->br[0].z = 0.0;
    r->br[1].z = 2.871;
    r->u.theory = CORE_THEORY_TIMOSHENKO;
    r->u.n_sections = 1;
    r->u.sections = &r->sec;
    r->u.n_bodies = 1;
    r->u.bodies = &r->body;
    r->u.n_bearings = 2;
    r->u.bearings = r->br;
}

static const double KB[2][2][2] = {{{2.31e8, 0}, {0, 2.77e8}}, {{1.83e8, 0}, {0, 1.61e8}}};
static const double KS[2][2][2] = {{{4.13e8, 0}, {0, 3.37e8}}, {{5.71e8, 0}, {0, 6.29e8}}};
static const double CB[2][2] = {{2.1e5, 1.7e5}, {1.3e5, 2.9e5}}; /* xx, yy */
static const double CS[2][2] = {{3.7e5, 4.1e5}, {0.9e5, 1.1e5}};

T_TEST(support_massless_equals_series_spring)
{
    rotor a, b;
    rotor_init(&a);
    rotor_init(&b);
    for (int i = 0; i < 2; i++) {
        memcpy(a.br[i].coef.k, KB[i], sizeof KB[i]);
        a.br[i].has_support = 1;
        memcpy(a.br[i].support_k, KS[i], sizeof KS[i]);
        for (int d = 0; d < 2; d++) {
            double kb = KB[i][d][d], ks = KS[i][d][d];
            b.br[i].coef.k[d][d] = kb * ks / (kb + ks);
        }
    }
    core_err e;
    core_err_clear(&e);
    core_model *ma = NULL, *mb = NULL;
    T_CHECK_EQ(core_model_create(&a.u, &ma, &e), CORE_OK);
    T_CHECK_EQ(core_model_create(&b.u, &mb, &e), CORE_OK);
    if (!ma || !mb) {
        core_model_destroy(ma);
        core_model_destroy(mb);
        return;
    }
    core_eig_ws *wa = core_eig_ws_create(ma, &e), *wb = core_eig_ws_create(mb, &e);
    core_modes *da = core_modes_create(core_model_n_dof(ma), core_model_n_nodes(ma), 8, &e);
    core_modes *db = core_modes_create(core_model_n_dof(mb), core_model_n_nodes(mb), 8, &e);
    T_CHECK(wa && wb && da && db);
    const double omega = 61.37; /* rad/s: gyroscopic splitting */
    if (wa && wb && da && db) {
        T_CHECK_EQ(core_eig_modes(ma, omega, wa, da, &e), CORE_OK);
        T_CHECK_EQ(core_eig_modes(mb, omega, wb, db, &e), CORE_OK);
        T_CHECK_EQ(da->n_modes, 8);
        T_CHECK_EQ(db->n_modes, 8);
        for (size_t i = 0; i < da->n_modes && i < db->n_modes; i++) {
            T_CHECK_REL(da->modes[i].wd, db->modes[i].wd, 1e-9);
            T_CHECK_ABS(creal(da->modes[i].lambda), creal(db->modes[i].lambda),
                        1e-9 * cabs(db->modes[i].lambda));
            T_CHECK_EQ(da->modes[i].whirl, db->modes[i].whirl);
        }
    }
    core_modes_destroy(da);
    core_modes_destroy(db);
    core_eig_ws_destroy(wa);
    core_eig_ws_destroy(wb);
    core_model_destroy(ma);
    core_model_destroy(mb);
}

T_TEST(support_massless_damped_equals_series_impedance)
{
    const double omega = 83.17;
    rotor a, b;
    rotor_init(&a);
    rotor_init(&b);
    for (int i = 0; i < 2; i++) {
        memcpy(a.br[i].coef.k, KB[i], sizeof KB[i]);
        a.br[i].has_support = 1;
        memcpy(a.br[i].support_k, KS[i], sizeof KS[i]);
        for (int d = 0; d < 2; d++) {
            a.br[i].coef.c[d][d] = CB[i][d];
            a.br[i].support_c[d][d] = CS[i][d];
            double complex zb = KB[i][d][d] + I * omega * CB[i][d];
            double complex zs = KS[i][d][d] + I * omega * CS[i][d];
            double complex z = zb * zs / (zb + zs);
            b.br[i].coef.k[d][d] = creal(z);
            b.br[i].coef.c[d][d] = cimag(z) / omega;
        }
    }
    core_err e;
    core_err_clear(&e);
    core_model *ma = NULL, *mb = NULL;
    T_CHECK_EQ(core_model_create(&a.u, &ma, &e), CORE_OK);
    T_CHECK_EQ(core_model_create(&b.u, &mb, &e), CORE_OK);
    core_unbalance *ua = NULL, *ub = NULL;
    if (ma && mb) {
        T_CHECK_EQ(core_unbalance_create(ma, &omega, 1, &ua, &e), CORE_OK);
        T_CHECK_EQ(core_unbalance_create(mb, &omega, 1, &ub, &e), CORE_OK);
    }
    if (ua && ub) {
        T_CHECK_EQ(core_unbalance_run_range(ua, 0, 1, NULL, NULL, &e), CORE_OK);
        T_CHECK_EQ(core_unbalance_run_range(ub, 0, 1, NULL, NULL, &e), CORE_OK);
        size_t nn = core_model_n_nodes(mb);
        T_CHECK_EQ(core_model_n_nodes(ma), nn);
        double scale = 0;
        for (size_t k = 0; k < 4 * nn; k++)
            scale = fmax(scale, cabs(core_unbalance_q(ub, 0, k)));
        for (size_t k = 0; k < 4 * nn; k++) {
            double complex qa = core_unbalance_q(ua, 0, k), qb = core_unbalance_q(ub, 0, k);
            T_CHECK_ABS(cabs(qa - qb), 0.0, 1e-9 * scale);
        }
        for (size_t j = 0; j < 2; j++) {
            double complex fxa, fya, fxb, fyb, gx, gy;
            core_unbalance_bearing_force(ua, 0, j, &fxa, &fya);
            core_unbalance_bearing_force(ub, 0, j, &fxb, &fyb);
            core_unbalance_support_force(ua, 0, j, &gx, &gy);
            double fs = cabs(fxb) + cabs(fyb);
            T_CHECK_ABS(cabs(fxa - fxb), 0.0, 1e-9 * fs);
            T_CHECK_ABS(cabs(fya - fyb), 0.0, 1e-9 * fs);
            /* a massless support passes the bearing force on to ground unchanged */
            T_CHECK_ABS(cabs(gx - fxb), 0.0, 1e-9 * fs);
            T_CHECK_ABS(cabs(gy - fyb), 0.0, 1e-9 * fs);
            core_unbalance_support_force(ub, 0, j, &gx, &gy); /* no support: NaN */
            T_CHECK(isnan(creal(gx)) && isnan(creal(gy)));
        }
    }
    core_unbalance_destroy(ua);
    core_unbalance_destroy(ub);
    core_model_destroy(ma);
    core_model_destroy(mb);
}

/* ---- 4. ground forces balance the unbalance force and the inertia ---------------------------- */

T_TEST(support_unbalance_dalembert_balance)
{
    const double L = 3.517, e0 = 2.71e-4, phi = -0.8127, mass = 1.237e4;
    const double ms[2] = {3.13e3, 1.79e3};
    core_section sec = {L, 0.4413, 0.0, 2.05e11, 2.05e11 / 2.6, 0.0, 3}; /* massless */
    core_rigid_body body;
    memset(&body, 0, sizeof body);
    body.z = 0.4327 * L;
    body.mass = mass;
    body.jp = 4.71e3;
    body.jt = 2.93e3;
    body.unb_eccentricity = e0;
    body.unb_phase = phi;
    core_bearing br[2];
    memset(br, 0, sizeof br);
    for (int i = 0; i < 2; i++) {
        br[i].z = i ? L : 0.0;
        set2(br[i].coef.k, 2.9e8 + 1.1e8 * i, 1.3e7, -1.3e7, 3.1e8);
        set2(br[i].coef.c, 2.3e5, 1.1e4, -1.1e4, 2.7e5);
        br[i].has_support = 1;
        set2(br[i].support_k, 6.1e8, 2.2e7 * i, 0, 5.3e8 + 1e8 * i);
        set2(br[i].support_c, 4.3e5, 0, 3e4, 3.9e5);
        br[i].support_m = ms[i];
    }
    core_unit u;
    memset(&u, 0, sizeof u);
    u.theory = CORE_THEORY_TIMOSHENKO;
    u.n_sections = 1;
    u.sections = &sec;
    u.n_bodies = 1;
    u.bodies = &body;
    u.n_bearings = 2;
    u.bearings = br;
    core_err e;
    core_err_clear(&e);
    core_model *m = NULL;
    T_CHECK_EQ(core_model_create(&u, &m, &e), CORE_OK);
    if (!m)
        return;
    const double w[3] = {7.913, 41.37, 113.9};
    core_unbalance *ub = NULL;
    T_CHECK_EQ(core_unbalance_create(m, w, 3, &ub, &e), CORE_OK);
    if (ub && core_unbalance_run_range(ub, 0, 3, NULL, NULL, &e) == CORE_OK) {
        size_t bn = core_model_body_node(m, 0);
        for (size_t s = 0; s < 3; s++) {
            double complex funb = mass * e0 * w[s] * w[s] * cexp(I * phi);
            double complex want[2] = {funb, -I * funb}, got[2] = {0, 0};
            for (int d = 0; d < 2; d++) {
                want[d] += w[s] * w[s] * mass * core_unbalance_q(ub, s, core_dof(bn, d));
                for (size_t j = 0; j < 2; j++)
                    want[d] += w[s] * w[s] * ms[j] *
                               core_unbalance_q(ub, s, core_model_support_dof(m, j) + (size_t)d);
            }
            for (size_t j = 0; j < 2; j++) {
                double complex gx, gy;
                core_unbalance_support_force(ub, s, j, &gx, &gy);
                got[0] += gx;
                got[1] += gy;
            }
            for (int d = 0; d < 2; d++)
                T_CHECK_ABS(cabs(got[d] - want[d]), 0.0, 1e-9 * cabs(want[d]));
        }
        double complex gx = 0, gy = 0;
        core_unbalance_support_force(ub, 3, 0, &gx, &gy); /* speed out of range */
        T_CHECK(isnan(creal(gx)) && isnan(creal(gy)));
        core_unbalance_support_force(ub, 0, 2, &gx, &gy); /* bearing out of range */
        T_CHECK(isnan(creal(gx)) && isnan(creal(gy)));
    }
    core_unbalance_destroy(ub);
    core_model_destroy(m);
}

/* ---- assembly details and errors ------------------------------------------------------------- */

T_TEST(support_assembly_blocks_and_massless_mask)
{
    rotor r;
    rotor_init(&r);
    memcpy(r.br[1].coef.k, KB[1], sizeof KB[1]);
    r.br[1].coef.m[0][0] = 0.0;
    r.br[1].has_support = 1;
    memcpy(r.br[1].support_k, KS[1], sizeof KS[1]);
    r.br[1].support_c[0][0] = 1.7e4;
    r.br[1].support_m = 0.0;
    memcpy(r.br[0].coef.k, KB[0], sizeof KB[0]);
    r.u.damping_stiffness = 1.3e-4;
    r.u.damping_mass = 0.021;
    core_err e;
    core_err_clear(&e);
    core_model *m = NULL;
    T_CHECK_EQ(core_model_create(&r.u, &m, &e), CORE_OK);
    if (!m)
        return;
    size_t n = core_model_n_dof(m), ds = core_model_support_dof(m, 1);
    size_t dj = core_dof(core_model_bearing_node(m, 1), CORE_DOF_X);
    T_CHECK_EQ(core_model_support_dof(m, 0), (size_t)-1);
    T_CHECK_EQ(ds, n - 2);
    double *M = core_malloc(n * n * sizeof *M), *C = core_malloc(n * n * sizeof *C);
    double *K = core_malloc(n * n * sizeof *K);
    unsigned char *mask = core_malloc(n);
    if (M && C && K && mask) {
        T_CHECK_EQ(core_model_assemble(m, 0.0, M, C, NULL, K, &e), CORE_OK);
        double kb = KB[1][0][0], ks = KS[1][0][0];
        T_CHECK_REL(K[ds + ds * n], kb + ks, 1e-15);
        T_CHECK_REL(K[ds + dj * n], -kb, 1e-15);
        T_CHECK_REL(K[dj + ds * n], -kb, 1e-15);
        T_CHECK_REL(K[(ds + 1) + (ds + 1) * n], KB[1][1][1] + KS[1][1][1], 1e-15);
        T_CHECK_REL(M[ds + ds * n], 0.0, 0.0);
        /* C = c_s + a M + b K_struct on the support DOF (K_struct includes the support) */
        T_CHECK_REL(C[ds + ds * n], 1.7e4 + 1.3e-4 * (kb + ks), 1e-14);
        T_CHECK_REL(C[ds + dj * n], -1.3e-4 * kb, 1e-14);
        /* massless support DOFs are massless DOFs (condensation, transient) */
        core_model_massless_dofs(m, mask);
        T_CHECK_EQ(mask[ds], 1);
        T_CHECK_EQ(mask[ds + 1], 1);
        T_CHECK_EQ(mask[dj], 0);
    }
    core_free(mask);
    core_free(K);
    core_free(C);
    core_free(M);
    core_model_destroy(m);
}

T_TEST(support_invalid_data_refused)
{
    rotor r;
    rotor_init(&r);
    memcpy(r.br[0].coef.k, KB[0], sizeof KB[0]);
    memcpy(r.br[1].coef.k, KB[1], sizeof KB[1]);
    strcpy(r.br[1].name, "lower");
    r.br[1].has_support = 1;
    memcpy(r.br[1].support_k, KS[1], sizeof KS[1]);
    core_model *m = NULL;
    core_err e;
    const double bad[4] = {NAN, -1.0, 0.0, INFINITY};
    for (int t = 0; t < 4; t++) {
        rotor q = r;
        q.u.bearings = q.br;
        q.u.sections = &q.sec;
        q.u.bodies = &q.body;
        if (t == 0)
            q.br[1].support_c[0][1] = bad[t];
        else if (t == 1)
            q.br[1].support_m = bad[t];
        else if (t == 2)
            q.br[1].support_k[1][1] = bad[t];
        else
            q.br[1].support_k[0][1] = bad[t];
        core_err_clear(&e);
        T_CHECK_EQ(core_model_create(&q.u, &m, &e), CORE_E_INVALID);
        T_CHECK(m == NULL);
        T_CHECK_STR(e.where, "lower");
    }
    /* out of memory at every allocation of a model with supports */
    for (long k = 1; k < 40; k++) {
        core_fault_arm(k);
        core_code rc = core_model_create(&r.u, &m, NULL);
        int hit = core_fault_hit();
        core_fault_arm(0);
        if (!hit) {
            T_CHECK_EQ(rc, CORE_OK);
            core_model_destroy(m);
            break;
        }
        T_CHECK_EQ(rc, CORE_E_NOMEM);
        T_CHECK(m == NULL);
    }
}
