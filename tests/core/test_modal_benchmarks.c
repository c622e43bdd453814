/* tests/core/test_modal_benchmarks.c — modal analysis of FE models (core/fe.c + core/eig.c)
 * against docs/benchmarks.md §2 (Friswell et al. 2010 ch. 5, printed values [P]) and the closed
 * forms of docs/benchmarks.md §3 (Jeffcott, simply supported shaft, rigid rotor). */
#include <complex.h>
#include <math.h>
#include <string.h>

#include "core/eig.h"
#include "core/fe.h"
#include "core/mem.h"
#include "tests/t.h"

#define PI 3.14159265358979323846

static const double steel_E = 211e9, steel_G = 81.2e9, steel_rho = 7810;

static double rpm(double r)
{
    return r * PI / 30;
}

static core_section section(double len, double od, double id, double rho, size_t n_el)
{
    core_section s = {len, od, id, steel_E, steel_G, rho, n_el};
    return s;
}

/* Friswell disk (docs/benchmarks.md §2.1): hollow cylinder w thick, bore di, rigid. */
static core_rigid_body friswell_disk(const char *name, double z, double d_o)
{
    double w = 0.07, di = 0.05;
    core_rigid_body b;
    memset(&b, 0, sizeof b);
    strncpy(b.name, name, sizeof b.name - 1);
    b.z = z;
    b.mass = steel_rho * PI * w * (d_o * d_o - di * di) / 4;
    b.jp = b.mass * (d_o * d_o + di * di) / 8;
    b.jt = b.jp / 2 + b.mass * w * w / 12;
    return b;
}

static core_rigid_body body(const char *name, double z, double m, double jp, double jt)
{
    core_rigid_body b;
    memset(&b, 0, sizeof b);
    strncpy(b.name, name, sizeof b.name - 1);
    b.z = z;
    b.mass = m;
    b.jp = jp;
    b.jt = jt;
    return b;
}

static core_bearing bearing(const char *name, double z, double kxx, double kyy, double c)
{
    core_bearing b;
    memset(&b, 0, sizeof b);
    strncpy(b.name, name, sizeof b.name - 1);
    b.z = z;
    b.coef.k[0][0] = kxx;
    b.coef.k[1][1] = kyy;
    b.coef.c[0][0] = b.coef.c[1][1] = c;
    return b;
}

static core_unit unit_of(const core_section *s,
                         size_t ns,
                         const core_rigid_body *b,
                         size_t nb,
                         const core_bearing *br,
                         size_t nbr,
                         core_theory th)
{
    core_unit u;
    memset(&u, 0, sizeof u);
    u.theory = th;
    u.n_sections = ns;
    u.sections = s;
    u.n_bodies = nb;
    u.bodies = b;
    u.n_bearings = nbr;
    u.bearings = br;
    return u;
}

/* Modes of unit at spin omega into a new result (caller destroys); NULL on failure. */
static core_modes *modes_of(const core_unit *u, double omega, size_t max_modes)
{
    core_model *m = NULL;
    core_eig_ws *ws = NULL;
    core_modes *md = NULL;
    core_err e;
    core_err_clear(&e);
    if (core_model_create(u, &m, &e) != CORE_OK)
        goto fail;
    ws = core_eig_ws_create(m, &e);
    md = core_modes_create(core_model_n_dof(m), core_model_n_nodes(m), max_modes, &e);
    if (!ws || !md || core_eig_modes(m, omega, ws, md, &e) != CORE_OK)
        goto fail;
    core_eig_ws_destroy(ws);
    core_model_destroy(m);
    return md;
fail:
    t_fail(__FILE__, __LINE__, "modes_of", "%s: %s", e.where, e.detail);
    core_modes_destroy(md);
    core_eig_ws_destroy(ws);
    core_model_destroy(m);
    return NULL;
}

/* docs/benchmarks.md §2.1: 1.5 m, 50 mm shaft, 6 Timoshenko elements, disks at 0.5 and 1.0 m. */
static void friswell_check(double kxx,
                           double kyy,
                           double c,
                           double omega,
                           const double *want,
                           double rtol,
                           const core_whirl *whirl)
{
    core_section s = section(1.5, 0.05, 0, steel_rho, 6);
    core_rigid_body d[2] = {friswell_disk("disk 1", 0.5, 0.28), friswell_disk("disk 2", 1.0, 0.35)};
    core_bearing b[2] = {bearing("left", 0, kxx, kyy, c), bearing("right", 1.5, kxx, kyy, c)};
    core_unit u = unit_of(&s, 1, d, 2, b, 2, CORE_THEORY_TIMOSHENKO);
    core_modes *md = modes_of(&u, omega, 6);
    if (!md)
        return;
    T_CHECK_EQ(md->n_modes, 6);
    for (size_t i = 0; i < 6 && i < md->n_modes; i++) {
        T_CHECK_REL(md->modes[i].wn, want[i], rtol);
        if (whirl)
            T_CHECK_EQ(md->modes[i].whirl, whirl[i]);
    }
    T_CHECK_EQ(md->stable, 1);
    core_modes_destroy(md);
}

T_TEST(modal_friswell_5_9_1_isotropic)
{
    /* docs/benchmarks.md §2.2 Ex. 5.9.1, |lambda| rad/s, 2e-4 (printed to 4-5 figures) */
    static const double w0[6] = {86.66, 86.66, 274.31, 274.31, 716.78, 716.78};
    static const double w4[6] = {85.39, 87.80, 251.78, 294.71, 600.18, 827.08};
    static const core_whirl bf[6] = {CORE_WHIRL_BACKWARD, CORE_WHIRL_FORWARD,  CORE_WHIRL_BACKWARD,
                                     CORE_WHIRL_FORWARD,  CORE_WHIRL_BACKWARD, CORE_WHIRL_FORWARD};
    friswell_check(1e6, 1e6, 0, 0, w0, 2e-4, bf); /* split at rest: B, F per pair */
    friswell_check(1e6, 1e6, 0, rpm(4000), w4, 2e-4, bf);
}

T_TEST(modal_friswell_5_9_2_anisotropic)
{
    static const double w0[6] = {82.65, 86.66, 254.52, 274.31, 679.49, 716.79};
    static const double w4[6] = {82.33, 86.86, 239.64, 287.25, 583.49, 806.89};
    friswell_check(1e6, 0.8e6, 0, 0, w0, 2e-4, NULL);
    friswell_check(1e6, 0.8e6, 0, rpm(4000), w4, 2e-4, NULL);
}

/* Friswell model with bearing coefficients b (both bearings); Hz compared at half a printed
 * unit (10^-decimals / 2) plus 2e-4 relative. */
static void friswell_hz(const core_bearing_coef *bc, double omega, const double *want_hz, int dec)
{
    core_section s = section(1.5, 0.05, 0, steel_rho, 6);
    core_rigid_body d[2] = {friswell_disk("disk 1", 0.5, 0.28), friswell_disk("disk 2", 1.0, 0.35)};
    core_bearing b[2] = {bearing("left", 0, 0, 0, 0), bearing("right", 1.5, 0, 0, 0)};
    b[0].coef = b[1].coef = *bc;
    core_unit u = unit_of(&s, 1, d, 2, b, 2, CORE_THEORY_TIMOSHENKO);
    core_modes *md = modes_of(&u, omega, 6);
    if (!md)
        return;
    T_CHECK_EQ(md->n_modes, 6);
    for (size_t i = 0; i < 6 && i < md->n_modes; i++)
        T_CHECK_ABS(md->modes[i].wn / (2 * PI), want_hz[i],
                    0.5 * pow(10, -dec) + 2e-4 * want_hz[i]);
    core_modes_destroy(md);
}

T_TEST(modal_friswell_5_9_3_and_5_9_4)
{
    /* docs/benchmarks.md §2.2 Ex. 5.9.3 (k_yy = 0.2 MN/m) at 4000 rpm, Hz printed to 0.001 / 0.01 /
     * 0.1: 8.545, 13.77, 22.35, 44.06, 78.76, 120.4 (checked per value's own digits below);
     * Ex. 5.9.4 (k_xy = k_yx = 0.5 MN/m) at 0 rpm, where the printed values belong: 11.66,
     * 14.80, 33.97, 49.19, 97.97, 126.61 Hz. */
    core_bearing_coef c3, c4;
    memset(&c3, 0, sizeof c3);
    memset(&c4, 0, sizeof c4);
    c3.k[0][0] = 1e6;
    c3.k[1][1] = 0.2e6;
    c4.k[0][0] = c4.k[1][1] = 1e6;
    c4.k[0][1] = c4.k[1][0] = 0.5e6;
    static const double w3[6] = {8.545, 13.77, 22.35, 44.06, 78.76, 120.4};
    static const double w4[6] = {11.66, 14.80, 33.97, 49.19, 97.97, 126.61};
    core_section s = section(1.5, 0.05, 0, steel_rho, 6);
    core_rigid_body d[2] = {friswell_disk("disk 1", 0.5, 0.28), friswell_disk("disk 2", 1.0, 0.35)};
    core_bearing b[2] = {bearing("left", 0, 0, 0, 0), bearing("right", 1.5, 0, 0, 0)};
    b[0].coef = b[1].coef = c3;
    core_unit u = unit_of(&s, 1, d, 2, b, 2, CORE_THEORY_TIMOSHENKO);
    core_modes *md = modes_of(&u, rpm(4000), 6);
    if (md) {
        static const int dec[6] = {3, 2, 2, 2, 2, 1};
        for (size_t i = 0; i < 6 && i < md->n_modes; i++)
            T_CHECK_ABS(md->modes[i].wn / (2 * PI), w3[i], 0.5 * pow(10, -dec[i]) + 2e-4 * w3[i]);
        /* the example's point ("mixed modes", MODEL §3, T Fig 20): a mode whose nodes whirl
         * forward and backward at once is labelled mixed */
        int mixed = 0;
        for (size_t i = 0; i < md->n_modes; i++) {
            double lo = 1, hi = -1;
            for (size_t k = 0; k < md->n_nodes; k++) {
                lo = fmin(lo, md->modes[i].node_whirl_ratio[k]);
                hi = fmax(hi, md->modes[i].node_whirl_ratio[k]);
            }
            if (lo < -0.1 && hi > 0.1) {
                mixed++;
                T_CHECK_EQ(md->modes[i].whirl, CORE_WHIRL_MIXED);
            }
        }
        T_CHECK(mixed >= 1);
        core_modes_destroy(md);
    }
    friswell_hz(&c4, 0, w4, 2);
}

T_TEST(modal_friswell_5_9_5_damped)
{
    /* docs/benchmarks.md §2.2 Ex. 5.9.5: c = 3 kN s/m; Hz printed to 0.01 and zeta to 1e-4, so the
     * tolerance is half a printed unit plus 2e-4 relative. */
    static const double wn0[6] = {13.91, 13.91, 48.18, 48.18, 137.06, 137.06};
    static const double wd0[6] = {13.89, 13.89, 46.54, 46.54, 103.22, 103.22};
    static const double z0[6] = {0.0506, 0.0506, 0.2585, 0.2585, 0.6579, 0.6579};
    static const double wn4[6] = {13.70, 14.09, 43.61, 52.18, 122.37, 149.81};
    static const double wd4[6] = {13.68, 14.07, 41.98, 50.65, 104.25, 105.66};
    static const double z4[6] = {0.0474, 0.0536, 0.2704, 0.2404, 0.5236, 0.7089};
    core_section s = section(1.5, 0.05, 0, steel_rho, 6);
    core_rigid_body d[2] = {friswell_disk("disk 1", 0.5, 0.28), friswell_disk("disk 2", 1.0, 0.35)};
    core_bearing b[2] = {bearing("left", 0, 1e6, 1e6, 3e3), bearing("right", 1.5, 1e6, 1e6, 3e3)};
    core_unit u = unit_of(&s, 1, d, 2, b, 2, CORE_THEORY_TIMOSHENKO);
    for (int sp = 0; sp < 2; sp++) {
        core_modes *md = modes_of(&u, sp ? rpm(4000) : 0, 6);
        if (!md)
            return;
        const double *wn = sp ? wn4 : wn0, *wd = sp ? wd4 : wd0, *z = sp ? z4 : z0;
        T_CHECK_EQ(md->n_modes, 6);
        for (size_t i = 0; i < 6 && i < md->n_modes; i++) {
            T_CHECK_ABS(md->modes[i].wn / (2 * PI), wn[i], 0.005 + 2e-4 * wn[i]);
            T_CHECK_ABS(md->modes[i].wd / (2 * PI), wd[i], 0.005 + 2e-4 * wd[i]);
            T_CHECK_ABS(md->modes[i].zeta, z[i], 0.00005 + 2e-4 * z[i]);
        }
        T_CHECK_EQ(md->stable, 1);
        core_modes_destroy(md);
    }
}

T_TEST(modal_friswell_5_9_9_overhung)
{
    /* docs/benchmarks.md §2.2 Ex. 5.9.9: bearings at 0 and 1.0 m (10 MN/m), 350 mm disk at 1.5 m */
    static const double w0[6] = {90.14, 90.14, 630.73, 630.73, 830.43, 830.43};
    static const double w4[6] = {76.19, 103.91, 565.99, 634.23, 647.75, 1174.2};
    core_section s = section(1.5, 0.05, 0, steel_rho, 6);
    core_rigid_body d = friswell_disk("disk", 1.5, 0.35);
    core_bearing b[2] = {bearing("a", 0, 1e7, 1e7, 0), bearing("b", 1.0, 1e7, 1e7, 0)};
    core_unit u = unit_of(&s, 1, &d, 1, b, 2, CORE_THEORY_TIMOSHENKO);
    for (int sp = 0; sp < 2; sp++) {
        core_modes *md = modes_of(&u, sp ? rpm(4000) : 0, 6);
        if (!md)
            return;
        T_CHECK_EQ(md->n_modes, 6);
        for (size_t i = 0; i < 6 && i < md->n_modes; i++)
            T_CHECK_REL(md->modes[i].wn, (sp ? w4 : w0)[i], 2e-4);
        core_modes_destroy(md);
    }
}

/* docs/benchmarks.md §3.2: L = 0.5 m, d = 0.1 m, pinned by springs on translations. Deviation:
 * 1e15 N/m instead of 1e13 — with 1e13 the Rayleigh frequencies sit 1.6e-5 (n = 1) to 1e-4
 * (n = 3) below the closed forms (the pin compliance, measured here), more than the 1e-5 of
 * §3.2; with 1e15 the residual is below 1e-6. */
static core_modes *ss_shaft(size_t n_el, core_theory th, double omega, size_t max_modes)
{
    core_section s = section(0.5, 0.1, 0, steel_rho, n_el);
    core_bearing b[2] = {bearing("pin a", 0, 1e15, 1e15, 0), bearing("pin b", 0.5, 1e15, 1e15, 0)};
    core_unit u = unit_of(&s, 1, NULL, 0, b, 2, th);
    return modes_of(&u, omega, max_modes);
}

/* Rayleigh beam closed form (docs/benchmarks.md §3.2): positive roots of
 * (A + I k^2) w^2 -+ Ip k^2 W w - (E/rho) I k^4 = 0, s = +1 forward. */
static double rayleigh(int n, double W, double s)
{
    double L = 0.5, d = 0.1, A = PI * d * d / 4, Iy = PI * d * d * d * d / 64, Ip = 2 * Iy;
    double k = n * PI / L;
    double a = A + Iy * k * k, b = -s * Ip * k * k * W,
           c = -(steel_E / steel_rho) * Iy * k * k * k * k;
    return (-b + sqrt(b * b - 4 * a * c)) / (2 * a);
}

T_TEST(modal_simply_supported_rayleigh)
{
    /* E-B elements keep rotary inertia and gyroscopics (MODEL §2): a Rayleigh beam. 40
     * elements, 1e-5 (docs/benchmarks.md §3.2). Table: 806.571, 3115.708, 6647.078 Hz at rest;
     * 798.585 / 814.638, 3085.909 / 3145.796, 6586.782 / 6707.925 Hz at 20 000 rpm. */
    static const double tab0[3] = {806.571, 3115.708, 6647.078};
    static const double tab_b[3] = {798.585, 3085.909, 6586.782};
    static const double tab_f[3] = {814.638, 3145.796, 6707.925};
    core_modes *md = ss_shaft(40, CORE_THEORY_EULER_BERNOULLI, 0, 6);
    if (md) {
        for (int n = 1; n <= 3; n++) {
            T_CHECK_REL(md->modes[2 * n - 2].wd, rayleigh(n, 0, 1), 1e-5);
            T_CHECK_REL(md->modes[2 * n - 1].wd, rayleigh(n, 0, 1), 1e-5);
            T_CHECK_REL(rayleigh(n, 0, 1) / (2 * PI), tab0[n - 1], 1e-6);
        }
        core_modes_destroy(md);
    }
    double W = rpm(20000);
    md = ss_shaft(40, CORE_THEORY_EULER_BERNOULLI, W, 6);
    if (md) {
        for (int n = 1; n <= 3; n++) {
            const core_mode *b = &md->modes[2 * n - 2], *f = &md->modes[2 * n - 1];
            T_CHECK_REL(b->wd, rayleigh(n, W, -1), 1e-5);
            T_CHECK_REL(f->wd, rayleigh(n, W, 1), 1e-5);
            T_CHECK_REL(b->wd / (2 * PI), tab_b[n - 1], 1e-5);
            T_CHECK_REL(f->wd / (2 * PI), tab_f[n - 1], 1e-5);
            T_CHECK_EQ(b->whirl, CORE_WHIRL_BACKWARD);
            T_CHECK_EQ(f->whirl, CORE_WHIRL_FORWARD);
        }
        core_modes_destroy(md);
    }
}

/* Timoshenko closed form, lower root of (rho^2 I/(kG)) w^4 - [rho A + rho I k^2 (1 +
 * E/(kG))] w^2 + E I k^4 = 0 (docs/benchmarks.md §3.2), Cowper kappa for nu = E/(2G) - 1. */
static double timoshenko(int n)
{
    double L = 0.5, d = 0.1, A = PI * d * d / 4, Iy = PI * d * d * d * d / 64;
    double nu = steel_E / (2 * steel_G) - 1;
    double kap = 6 * (1 + nu) / (7 + 6 * nu);
    double k = n * PI / L, kG = kap * steel_G, r = steel_rho;
    double a = r * r * Iy / kG, b = -(r * A + r * Iy * k * k * (1 + steel_E / kG)),
           c = steel_E * Iy * k * k * k * k;
    double w2 = (-b - sqrt(b * b - 4 * a * c)) / (2 * a);
    return sqrt(w2);
}

T_TEST(modal_simply_supported_timoshenko_convergence)
{
    /* docs/benchmarks.md §3.2: n = 1 780.103 Hz to 1e-4; FE converges from above (20, 40, 80
     * elements: 780.144, 780.105, 780.095 Hz), n = 3 5488.477 Hz. */
    T_CHECK_REL(timoshenko(1) / (2 * PI), 780.103, 2e-6);
    T_CHECK_REL(timoshenko(3) / (2 * PI), 5488.477, 2e-6);
    size_t els[3] = {10, 20, 40};
    double prev1 = INFINITY, prev3 = INFINITY;
    for (int i = 0; i < 3; i++) {
        core_modes *md = ss_shaft(els[i], CORE_THEORY_TIMOSHENKO, 0, 6);
        if (!md)
            return;
        double f1 = md->modes[0].wd, f3 = md->modes[4].wd;
        T_CHECK(f1 < prev1);
        T_CHECK(f3 < prev3);
        T_CHECK(f1 > timoshenko(1) * (1 - 2e-5)); /* from above, up to the pin residual */
        T_CHECK(f3 > timoshenko(3) * (1 - 2e-5));
        if (els[i] >= 20)
            T_CHECK_REL(f1, timoshenko(1), 1e-4);
        prev1 = f1;
        prev3 = f3;
        core_modes_destroy(md);
    }
    T_CHECK_REL(prev3, timoshenko(3), 1e-3);
}

T_TEST(modal_jeffcott_massless_and_light_shaft)
{
    /* docs/benchmarks.md §3.1: L = 0.6 m, d = 0.02 m, m = 5 kg at midspan, rigid supports:
     * wn = sqrt(48 EI / (L^3 m)) = 271.3907 rad/s, to 1e-6. rho = 0 (massless shaft, dggev
     * pencil, infinite roots discarded) and a near-massless shaft (dgeev). The disk's tilt
     * inertia is irrelevant at midspan; a small one keeps the light-shaft case regular. */
    double EI = steel_E * PI * pow(0.02, 4) / 64;
    double want = sqrt(48 * EI / (0.6 * 0.6 * 0.6) / 5);
    T_CHECK_REL(want, 271.3907, 2e-7);
    for (int light = 0; light < 2; light++) {
        core_section s = section(0.6, 0.02, 0, light ? 1e-6 : 0, 2);
        core_rigid_body d = body("disk", 0.3, 5, light ? 2e-3 : 0, light ? 1e-3 : 0);
        core_bearing b[2] = {bearing("a", 0, 1e13, 1e13, 0), bearing("b", 0.6, 1e13, 1e13, 0)};
        core_unit u = unit_of(&s, 1, &d, 1, b, 2, CORE_THEORY_EULER_BERNOULLI);
        core_modes *md = modes_of(&u, rpm(1500), 2);
        if (!md)
            return;
        T_CHECK_EQ(md->n_modes, 2);
        T_CHECK_REL(md->modes[0].wd, want, 1e-6);
        T_CHECK_REL(md->modes[1].wd, want, 1e-6);
        T_CHECK_EQ(md->stable, 1);
        core_modes_destroy(md);
    }
}

/* docs/benchmarks.md §3.4 rigid rotor m = 122.6792 kg, Ip = 0.613396, It = 2.862515 kg m^2 (about
 * the centre). Model: the body on the centre node of a massless (rho = 0) shaft 1e3 times
 * stiffer than steel, bearings at its ends (massless nodes: the dggev path) on translations.
 * The shaft is a near-rigid lever: its flexibility (48 EI / L^3 ~ 6e12 N/m against 1e6)
 * lowers the frequencies by ~2e-7, hence 1e-6 against the closed forms. A stiffer shaft
 * trades that for roundoff (stiffness ratio 1e11 at 1e5 x steel: ~1e-7 again). Two bearings
 * on one node cannot carry the pitch moment (bearings act on translations only). */
static const double rr_m = 122.6792, rr_ip = 0.613396, rr_it = 2.862515;

static core_unit rigid_rotor(double a,
                             double b,
                             double k1,
                             double k2,
                             core_section s[2],
                             core_rigid_body *bd,
                             core_bearing br[2])
{
    s[0] = section(a, 0.2, 0, 0, 1);
    s[1] = section(b, 0.2, 0, 0, 1);
    s[0].E = s[1].E = 1e3 * steel_E;
    *bd = body("rotor", a, rr_m, rr_ip, rr_it);
    br[0] = bearing("1", 0, k1, k1, 0);
    br[1] = bearing("2", a + b, k2, k2, 0);
    return unit_of(s, 2, bd, 1, br, 2, CORE_THEORY_EULER_BERNOULLI);
}

T_TEST(modal_rigid_rotor_symmetric)
{
    /* (a) a = b = 0.25 m, k = 1 MN/m: bounce sqrt(2k/m) = 20.3212 Hz at every speed; pitch
     * It w^2 -+ Ip W w - k (a^2 + b^2) = 0: 33.2584 Hz at rest, 31.5206 / 35.0920 Hz at
     * 1000 rpm, 28.3299 / 39.0442 at 3000, 25.5075 / 43.3646 at 5000. */
    core_section s[2];
    core_rigid_body bd;
    core_bearing br[2];
    core_unit u = rigid_rotor(0.25, 0.25, 1e6, 1e6, s, &bd, br);
    double speeds[4] = {0, 1000, 3000, 5000};
    double tb[4] = {33.2584, 31.5206, 28.3299, 25.5075},
           tf[4] = {33.2584, 35.0920, 39.0442, 43.3646};
    double kp = 1e6 * (0.25 * 0.25 * 2);
    for (int i = 0; i < 4; i++) {
        double W = rpm(speeds[i]);
        core_modes *md = modes_of(&u, W, 4);
        if (!md)
            return;
        T_CHECK_EQ(md->n_modes, 4);
        double bounce = sqrt(2e6 / rr_m);
        T_CHECK_REL(bounce / (2 * PI), 20.3212, 3e-6);
        T_CHECK_REL(md->modes[0].wd, bounce, 1e-6);
        T_CHECK_REL(md->modes[1].wd, bounce, 1e-6);
        T_CHECK_EQ(md->modes[0].whirl, CORE_WHIRL_BACKWARD);
        T_CHECK_EQ(md->modes[1].whirl, CORE_WHIRL_FORWARD);
        T_CHECK_REL(md->modes[0].whirl_ratio, -1, 1e-9);
        T_CHECK_REL(md->modes[1].whirl_ratio, 1, 1e-9);
        double pb = (-rr_ip * W + sqrt(rr_ip * rr_ip * W * W + 4 * rr_it * kp)) / (2 * rr_it);
        double pf = (rr_ip * W + sqrt(rr_ip * rr_ip * W * W + 4 * rr_it * kp)) / (2 * rr_it);
        T_CHECK_REL(md->modes[2].wd, pb, 1e-6);
        T_CHECK_REL(md->modes[3].wd, pf, 1e-6);
        T_CHECK_REL(md->modes[2].wd / (2 * PI), tb[i], 3e-6);
        T_CHECK_REL(md->modes[3].wd / (2 * PI), tf[i], 3e-6);
        T_CHECK_EQ(md->modes[2].whirl, CORE_WHIRL_BACKWARD);
        T_CHECK_EQ(md->modes[3].whirl, CORE_WHIRL_FORWARD);
        core_modes_destroy(md);
    }
}

T_TEST(modal_rigid_rotor_asymmetric)
{
    /* (b) a = 0.2 m, k1 = 1 MN/m; b = 0.3 m, k2 = 1.5 MN/m, at rest: 20.3817 and 40.6121 Hz,
     * the roots of det(K - w^2 diag(m, It)) = 0, K = [[k1+k2, -k1a+k2b], [., k1a^2+k2b^2]]. */
    core_section s[2];
    core_rigid_body bd;
    core_bearing br[2];
    core_unit u = rigid_rotor(0.2, 0.3, 1e6, 1.5e6, s, &bd, br);
    double k11 = 2.5e6, k12 = -1e6 * 0.2 + 1.5e6 * 0.3, k22 = 1e6 * 0.04 + 1.5e6 * 0.09;
    double a = rr_m * rr_it, b = -(k11 * rr_it + k22 * rr_m), c = k11 * k22 - k12 * k12;
    double w1 = sqrt((-b - sqrt(b * b - 4 * a * c)) / (2 * a));
    double w2 = sqrt((-b + sqrt(b * b - 4 * a * c)) / (2 * a));
    T_CHECK_REL(w1 / (2 * PI), 20.3817, 3e-6);
    T_CHECK_REL(w2 / (2 * PI), 40.6121, 3e-6);
    core_modes *md = modes_of(&u, 0, 4);
    if (!md)
        return;
    T_CHECK_REL(md->modes[0].wd, w1, 1e-6);
    T_CHECK_REL(md->modes[1].wd, w1, 1e-6);
    T_CHECK_REL(md->modes[2].wd, w2, 1e-6);
    T_CHECK_REL(md->modes[3].wd, w2, 1e-6);
    core_modes_destroy(md);
}

/* docs/benchmarks.md §3.3(b): 0.3 m x 0.02 m disk on a 0.4 m, 30 mm cantilever (EI = 8389.53).
 * Clamp: a massless section 0.1 m long, 1e6 times stiffer, with 1e13 N/m springs at both
 * ends (rotational stiffness ~ 5e10 N m/rad against k22 = 8.4e4). Massless E-B shaft. */
static const double od_m = 11.04113, od_ip = 0.1242127, od_it = 0.0624744;

static core_unit overhung(core_section s[2], core_rigid_body *bd, core_bearing br[2])
{
    s[0] = section(0.1, 0.03, 0, 0, 1);
    s[0].E = 1e6 * steel_E;
    s[1] = section(0.4, 0.03, 0, 0, 1);
    *bd = body("disk", 0.5, od_m, od_ip, od_it);
    br[0] = bearing("clamp a", 0, 1e13, 1e13, 0);
    br[1] = bearing("clamp b", 0.1, 1e13, 1e13, 0);
    return unit_of(s, 2, bd, 1, br, 2, CORE_THEORY_EULER_BERNOULLI);
}

T_TEST(modal_overhung_disk_stodola_green)
{
    /* table of §3.3(b), Hz: BW 28.8819, 191.8074 / FW the same at rest; 3000 rpm BW 25.0746,
     * 153.0971, FW 32.6370, 244.9456; 10 000 rpm BW 17.5497, 105.6880, FW 39.8971, 414.7103.
     * Sorted by frequency: [B1, F1, B2, F2]. */
    static const double want[3][4] = {{28.8819, 28.8819, 191.8074, 191.8074},
                                      {25.0746, 32.6370, 153.0971, 244.9456},
                                      {17.5497, 39.8971, 105.6880, 414.7103}};
    static const core_whirl wh[4] = {CORE_WHIRL_BACKWARD, CORE_WHIRL_FORWARD, CORE_WHIRL_BACKWARD,
                                     CORE_WHIRL_FORWARD};
    double speeds[3] = {0, 3000, 10000};
    core_section s[2];
    core_rigid_body bd;
    core_bearing br[2];
    core_unit u = overhung(s, &bd, br);
    for (int i = 0; i < 3; i++) {
        core_modes *md = modes_of(&u, rpm(speeds[i]), 4);
        if (!md)
            return;
        T_CHECK_EQ(md->n_modes, 4);
        for (size_t j = 0; j < 4 && j < md->n_modes; j++) {
            T_CHECK_REL(md->modes[j].wd / (2 * PI), want[i][j], 3e-5);
            T_CHECK_EQ(md->modes[j].whirl, wh[j]);
        }
        core_modes_destroy(md);
    }
}

T_TEST(modal_eig_ws_model_oom_and_wrong_ws)
{
    core_section s = section(1.5, 0.05, 0, steel_rho, 6);
    core_bearing b[2] = {bearing("a", 0, 1e6, 1e6, 0), bearing("b", 1.5, 1e6, 1e6, 0)};
    core_unit u = unit_of(&s, 1, NULL, 0, b, 2, CORE_THEORY_TIMOSHENKO);
    core_model *m = NULL;
    T_CHECK_EQ(core_model_create(&u, &m, NULL), CORE_OK);
    if (!m)
        return;
    int ok = 0;
    for (long i = 1; i < 64 && !ok; i++) {
        core_err e;
        core_err_clear(&e);
        core_fault_arm(i);
        core_eig_ws *ws = core_eig_ws_create(m, &e);
        int hit = core_fault_hit();
        core_fault_arm(0);
        if (ws) {
            T_CHECK(!hit);
            ok = 1;
        } else
            T_CHECK_EQ(e.code, CORE_E_NOMEM);
        core_eig_ws_destroy(ws);
    }
    T_CHECK(ok);
    /* a workspace made for bare matrices cannot assemble the model */
    core_eig_ws *wn = core_eig_ws_create_n(core_model_n_dof(m), NULL);
    core_modes *md = core_modes_create(core_model_n_dof(m), core_model_n_nodes(m), 4, NULL);
    core_err e;
    core_err_clear(&e);
    T_CHECK_EQ(core_eig_modes(m, 0, wn, md, &e), CORE_E_INVALID);
    core_modes_destroy(md);
    core_eig_ws_destroy(wn);
    core_model_destroy(m);
}
