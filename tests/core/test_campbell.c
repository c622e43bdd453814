/* tests/core/test_campbell.c — Campbell sweep, MAC tracking, critical speeds (core/campbell.c).
 * Values: docs/benchmarks.md §2.2 (Friswell Ex. 5.9.1), §3.3(b) (overhung disk criticals), §3.4(a)
 * (rigid rotor: closed-form lines and criticals). */
#include <complex.h>
#include <math.h>
#include <pthread.h>
#include <stdlib.h>
#include <string.h>

#include "core/campbell.h"
#include "core/fe.h"
#include "core/mem.h"
#include "tests/t.h"

#define PI 3.14159265358979323846

static const double steel_E = 211e9, steel_G = 81.2e9, steel_rho = 7810;

static double rpm(double r)
{
    return r * PI / 30;
}

static double to_rpm(double w)
{
    return w * 30 / PI;
}

static core_section section(double len, double od, double rho, size_t n_el)
{
    core_section s = {len, od, 0, steel_E, steel_G, rho, n_el};
    return s;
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

static core_bearing bearing(const char *name, double z, double k)
{
    core_bearing b;
    memset(&b, 0, sizeof b);
    strncpy(b.name, name, sizeof b.name - 1);
    b.z = z;
    b.coef.k[0][0] = b.coef.k[1][1] = k;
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

/* Friswell disk (docs/benchmarks.md §2.1): 70 mm thick, 50 mm bore. */
static core_rigid_body friswell_disk(const char *name, double z, double d_o)
{
    double w = 0.07, di = 0.05, m = steel_rho * PI * w * (d_o * d_o - di * di) / 4;
    double jp = m * (d_o * d_o + di * di) / 8;
    return body(name, z, m, jp, jp / 2 + m * w * w / 12);
}

/* Rigid rotor of docs/benchmarks.md §3.4(a) as in test_modal_benchmarks.c: the body on the centre
 * node of a massless shaft 1e3 x stiffer than steel, bearings of 1 MN/m at its ends. */
static const double rr_m = 122.6792, rr_ip = 0.613396, rr_it = 2.862515;

typedef struct rig {
    core_section s[2];
    core_rigid_body b[2];
    core_bearing br[2];
    core_unit u;
    core_model *model;
} rig;

static int rig_rigid_rotor(rig *r)
{
    r->s[0] = section(0.25, 0.2, 0, 1);
    r->s[1] = section(0.25, 0.2, 0, 1);
    r->s[0].E = r->s[1].E = 1e3 * steel_E;
    r->b[0] = body("rotor", 0.25, rr_m, rr_ip, rr_it);
    r->br[0] = bearing("1", 0, 1e6);
    r->br[1] = bearing("2", 0.5, 1e6);
    r->u = unit_of(r->s, 2, r->b, 1, r->br, 2, CORE_THEORY_EULER_BERNOULLI);
    return core_model_create(&r->u, &r->model, NULL) == CORE_OK;
}

static int rig_friswell(rig *r)
{
    r->s[0] = section(1.5, 0.05, steel_rho, 6);
    r->b[0] = friswell_disk("disk 1", 0.5, 0.28);
    r->b[1] = friswell_disk("disk 2", 1.0, 0.35);
    r->br[0] = bearing("left", 0, 1e6);
    r->br[1] = bearing("right", 1.5, 1e6);
    r->u = unit_of(r->s, 1, r->b, 2, r->br, 2, CORE_THEORY_TIMOSHENKO);
    return core_model_create(&r->u, &r->model, NULL) == CORE_OK;
}

/* §3.3(b) overhung disk on a clamped 0.4 m, 30 mm massless cantilever (clamp as in
 * test_modal_benchmarks.c: a 0.1 m section 1e6 x stiffer on two 1e13 N/m springs). */
static int rig_overhung(rig *r)
{
    r->s[0] = section(0.1, 0.03, 0, 1);
    r->s[0].E = 1e6 * steel_E;
    r->s[1] = section(0.4, 0.03, 0, 1);
    r->b[0] = body("disk", 0.5, 11.04113, 0.1242127, 0.0624744);
    r->br[0] = bearing("clamp a", 0, 1e13);
    r->br[1] = bearing("clamp b", 0.1, 1e13);
    r->u = unit_of(r->s, 2, r->b, 1, r->br, 2, CORE_THEORY_EULER_BERNOULLI);
    return core_model_create(&r->u, &r->model, NULL) == CORE_OK;
}

static double *linspace_rpm(double from, double to, size_t n)
{
    double *w = malloc(n * sizeof *w);
    for (size_t i = 0; w && i < n; i++)
        w[i] = rpm(from + (to - from) * (double)i / (double)(n - 1));
    return w;
}

/* A full sweep in one range; NULL (and a failed check) on error. */
static core_campbell *sweep(const core_model *m,
                            const double *w,
                            size_t n,
                            size_t n_modes,
                            const double *orders,
                            size_t n_orders)
{
    core_campbell_opts o = {n_modes, n_orders, orders, 0, 0};
    core_campbell *cb = NULL;
    core_err e;
    core_err_clear(&e);
    if (core_campbell_create(m, w, n, &o, &cb, &e) != CORE_OK ||
        core_campbell_run_range(cb, 0, n, NULL, NULL, &e) != CORE_OK ||
        core_campbell_finish(cb, &e) != CORE_OK) {
        t_fail(__FILE__, __LINE__, "sweep", "%s: %s", e.where, e.detail);
        core_campbell_destroy(cb);
        return NULL;
    }
    return cb;
}

T_TEST(campbell_friswell_5_9_1_tracks)
{
    /* docs/benchmarks.md §2.2 Ex. 5.9.1 at 4000 rpm: 85.39 (B), 87.80 (F), 251.78 (B), 294.71 (F),
     * 600.18 (B), 827.08 (F) rad/s; tracked lines continuous and monotone (B falls, F rises) */
    static const double w4[6] = {85.39, 87.80, 251.78, 294.71, 600.18, 827.08};
    rig r;
    T_CHECK(rig_friswell(&r));
    size_t n = 41;
    double *w = linspace_rpm(0, 4000, n), ord = 1;
    core_campbell *cb = w && r.model ? sweep(r.model, w, n, 6, &ord, 1) : NULL;
    if (cb) {
        T_CHECK_EQ(core_campbell_n_tracks(cb), 6);
        T_CHECK_EQ(core_campbell_n_speeds(cb), n);
        for (size_t t = 0; t < 6; t++) {
            core_whirl want = t % 2 ? CORE_WHIRL_FORWARD : CORE_WHIRL_BACKWARD;
            int mono = 1, label = 1, cont = 1;
            for (size_t s = 0; s < n; s++) {
                double f = core_campbell_wd(cb, t, s);
                if (isnan(f) || core_campbell_whirl(cb, t, s) != want)
                    label = 0;
                if (s > 0) {
                    double p = core_campbell_wd(cb, t, s - 1);
                    if (t % 2 ? f < p : f > p)
                        mono = 0;
                    if (!(fabs(f - p) < 0.02 * p))
                        cont = 0;
                }
            }
            T_CHECK(mono);
            T_CHECK(label);
            T_CHECK(cont);
            T_CHECK_REL(core_campbell_wd(cb, t, n - 1), w4[t], 2e-4);
        }
        /* synchronous crossings of the first two pairs; each satisfies wd = omega */
        T_CHECK_EQ(core_campbell_n_critical(cb), 4);
        for (size_t i = 0; i < core_campbell_n_critical(cb); i++) {
            const core_critical_speed *c = core_campbell_critical(cb, i);
            T_CHECK_REL(c->wd, c->omega, 1e-15);
            T_CHECK_EQ(c->whirl, c->track % 2 ? CORE_WHIRL_FORWARD : CORE_WHIRL_BACKWARD);
            T_CHECK(c->track < 4);
            if (i > 0)
                T_CHECK(c->omega >= core_campbell_critical(cb, i - 1)->omega);
        }
    }
    core_campbell_destroy(cb);
    free(w);
    core_model_destroy(r.model);
}

T_TEST(campbell_overhung_disk_criticals)
{
    /* docs/benchmarks.md §3.3(b): synchronous criticals FW 1875.3 rpm, BW 1609.5 and 7168.0 rpm; no
     * second forward critical (Ip > It). Printed to 0.1 rpm; model clamp/penalty ~3e-5. */
    rig r;
    T_CHECK(rig_overhung(&r));
    size_t n = 121;
    double *w = linspace_rpm(0, 12000, n), ord = 1;
    core_campbell *cb = w && r.model ? sweep(r.model, w, n, 4, &ord, 1) : NULL;
    if (cb) {
        T_CHECK_EQ(core_campbell_n_critical(cb), 3);
        double want[3] = {1609.5, 1875.3, 7168.0};
        core_whirl wh[3] = {CORE_WHIRL_BACKWARD, CORE_WHIRL_FORWARD, CORE_WHIRL_BACKWARD};
        size_t tr[3] = {0, 1, 2};
        for (size_t i = 0; i < 3 && i < core_campbell_n_critical(cb); i++) {
            const core_critical_speed *c = core_campbell_critical(cb, i);
            T_CHECK_REL(to_rpm(c->omega), want[i], 1e-4);
            T_CHECK_EQ(c->whirl, wh[i]);
            T_CHECK_EQ(c->track, tr[i]);
            T_CHECK_REL(c->order, 1, 0);
        }
    }
    core_campbell_destroy(cb);
    free(w);
    core_model_destroy(r.model);
}

T_TEST(campbell_rigid_rotor_crossing_and_criticals)
{
    /* docs/benchmarks.md §3.4(a): bounce sqrt(2k/m) at every speed (critical 1219.27 rpm, B and F);
     * pitch It w^2 -+ Ip W w - k(a^2+b^2) = 0 (criticals BW 1810.89, FW 2251.23 rpm). Up to
     * 12000 rpm the falling backward pitch line crosses both bounce lines (near 9551 rpm):
     * every track must follow its closed form at every speed (one physical mode per line). */
    rig r;
    T_CHECK(rig_rigid_rotor(&r));
    size_t n = 121;
    double *w = linspace_rpm(0, 12000, n), ord[2] = {1, 2};
    core_campbell *cb = w && r.model ? sweep(r.model, w, n, 4, ord, 1) : NULL;
    if (cb) {
        double kp = 1e6 * 2 * 0.25 * 0.25, bounce = sqrt(2e6 / rr_m);
        T_CHECK_EQ(core_campbell_n_tracks(cb), 4);
        int ok[4] = {1, 1, 1, 1}, crossed = 0;
        for (size_t s = 0; s < n; s++) {
            double W = w[s], q = sqrt(rr_ip * rr_ip * W * W + 4 * rr_it * kp);
            double want[4] = {bounce, bounce, (q - rr_ip * W) / (2 * rr_it),
                              (q + rr_ip * W) / (2 * rr_it)};
            core_whirl wh[4] = {CORE_WHIRL_BACKWARD, CORE_WHIRL_FORWARD, CORE_WHIRL_BACKWARD,
                                CORE_WHIRL_FORWARD};
            for (size_t t = 0; t < 4; t++) {
                double f = core_campbell_wd(cb, t, s);
                if (!(fabs(f - want[t]) <= 1e-6 * want[t]) ||
                    core_campbell_whirl(cb, t, s) != wh[t])
                    ok[t] = 0;
            }
            if (want[2] < bounce)
                crossed = 1;
        }
        T_CHECK(crossed);
        for (size_t t = 0; t < 4; t++)
            T_CHECK(ok[t]);
        T_CHECK_EQ(core_campbell_n_critical(cb), 4);
        double want_rpm[4] = {1219.27, 1219.27, 1810.89, 2251.23};
        for (size_t i = 0; i < 4 && i < core_campbell_n_critical(cb); i++) {
            const core_critical_speed *c = core_campbell_critical(cb, i);
            T_CHECK_REL(to_rpm(c->omega), want_rpm[i], 1e-5);
            if (i < 2)
                T_CHECK(c->track < 2);
            else
                T_CHECK_EQ(c->track, i);
            T_CHECK_EQ(c->whirl, c->track % 2 ? CORE_WHIRL_FORWARD : CORE_WHIRL_BACKWARD);
        }
        /* the crossing points are resolved to crit_tol: closed forms at full precision */
        if (core_campbell_n_critical(cb) == 4) {
            double wb = sqrt(kp / (rr_it + rr_ip)), wf = sqrt(kp / (rr_it - rr_ip));
            T_CHECK_REL(core_campbell_critical(cb, 0)->omega, bounce, 1e-6);
            T_CHECK_REL(core_campbell_critical(cb, 2)->omega, wb, 1e-6);
            T_CHECK_REL(core_campbell_critical(cb, 3)->omega, wf, 1e-6);
        }
    }
    core_campbell_destroy(cb);
    free(w);
    core_model_destroy(r.model);
}

/* Root of It s^2 + (ca - i Ip W) s + ka = 0 for the pitch of the rigid rotor in the complex
 * tilt p = rx + i ry (forward whirl: Im s > 0); sign = +1 forward, -1 backward. */
static double complex pitch_root(double W, double ca, double ka, int sign)
{
    double complex bq = ca - I * rr_ip * W;
    double complex d = csqrt(bq * bq - 4 * rr_it * ka);
    double complex s1 = (-bq + d) / (2 * rr_it), s2 = (-bq - d) / (2 * rr_it);
    return (cimag(s1) > 0) == (sign > 0) ? s1 : s2;
}

T_TEST(campbell_critical_damping_ratio_closed_form)
{
    /* docs/benchmarks.md §3.4(a) rigid rotor with a damper in both bearings (a = b = 0.25 m,
     * symmetric: bounce and pitch stay uncoupled) whose c rises linearly with speed,
     * c(W) = 523.7 + 9.55 W N s/m (a two-row speed table, interpolated exactly). Bounce:
     * m x'' + 2c x' + 2k x = 0, zeta = c(W) / sqrt(2 k m). Pitch: It s^2 + (2 c(W) a^2 -
     * i Ip W) s + 2 k a^2 = 0, zeta = -Re s / |s|. Both evaluated at each critical speed the
     * sweep finds: the damping ratio must be the crossing's, not a grid speed's (c changes by
     * ~0.7 % per 10 rpm here, the grid is 100 rpm). */
    rig r;
    core_bearing_coef tab[2];
    double k = 1e6, a = 0.25, c0 = 523.7, c1 = 9.55, wt[2] = {0, rpm(4000)};
    memset(&r, 0, sizeof r);
    memset(tab, 0, sizeof tab);
    for (int i = 0; i < 2; i++) {
        tab[i].omega = wt[i];
        tab[i].k[0][0] = tab[i].k[1][1] = k;
        tab[i].c[0][0] = tab[i].c[1][1] = c0 + c1 * wt[i];
    }
    r.s[0] = section(0.25, 0.2, 0, 1);
    r.s[1] = section(0.25, 0.2, 0, 1);
    r.s[0].E = r.s[1].E = 1e3 * steel_E;
    r.b[0] = body("rotor", 0.25, rr_m, rr_ip, rr_it);
    r.br[0] = bearing("1", 0, k);
    r.br[1] = bearing("2", 0.5, k);
    for (int i = 0; i < 2; i++) {
        r.br[i].n_table = 2;
        r.br[i].table = tab;
    }
    r.u = unit_of(r.s, 2, r.b, 1, r.br, 2, CORE_THEORY_EULER_BERNOULLI);
    T_CHECK_EQ(core_model_create(&r.u, &r.model, NULL), CORE_OK);
    size_t n = 41;
    double *w = linspace_rpm(0, 4000, n), ord[1] = {1};
    core_campbell *cb = w && r.model ? sweep(r.model, w, n, 4, ord, 1) : NULL;
    if (cb) {
        T_CHECK_EQ(core_campbell_n_critical(cb), 4);
        for (size_t i = 0; i < core_campbell_n_critical(cb); i++) {
            const core_critical_speed *cs = core_campbell_critical(cb, i);
            double W = cs->omega, c = c0 + c1 * W, want = c / sqrt(2 * k * rr_m);
            if (cs->track >= 2) {
                double complex sr = pitch_root(W, 2 * c * a * a, 2 * k * a * a,
                                               cs->whirl == CORE_WHIRL_FORWARD ? 1 : -1);
                want = -creal(sr) / cabs(sr);
                T_CHECK_REL(fabs(cimag(sr)), W, 1e-6); /* a crossing: |Im s| = W there */
            } else {
                T_CHECK_REL(sqrt(2 * k / rr_m) * sqrt(1 - want * want), W, 1e-6);
            }
            T_CHECK_REL(cs->zeta, want, 1e-6);
        }
    }
    core_campbell_destroy(cb);
    free(w);
    core_model_destroy(r.model);
}

static int count_progress(void *ctx, double fraction)
{
    int *calls = ctx;
    (*calls)++;
    (void)fraction;
    return 0;
}

static int cancel_third(void *ctx, double fraction)
{
    int *calls = ctx;
    (void)fraction;
    return ++*calls == 3;
}

T_TEST(campbell_chunks_bit_identical_and_cancel)
{
    rig r;
    T_CHECK(rig_rigid_rotor(&r));
    size_t n = 61;
    double *w = linspace_rpm(0, 12000, n), ord[2] = {1, 2};
    core_campbell_opts o = {4, 2, ord, 0, 0};
    core_campbell *a = NULL, *b = NULL;
    core_err e;
    core_err_clear(&e);
    if (!w || !r.model)
        goto out;
    T_CHECK_EQ(core_campbell_create(r.model, w, n, &o, &a, &e), CORE_OK);
    T_CHECK_EQ(core_campbell_create(r.model, w, n, &o, &b, &e), CORE_OK);
    if (!a || !b)
        goto out;
    int calls = 0;
    T_CHECK_EQ(core_campbell_run_range(a, 0, n, count_progress, &calls, &e), CORE_OK);
    T_CHECK_EQ(calls, (int)n);
    /* the other in three ranges, run out of order */
    T_CHECK_EQ(core_campbell_run_range(b, 40, n, NULL, NULL, &e), CORE_OK);
    T_CHECK_EQ(core_campbell_run_range(b, 0, 17, NULL, NULL, &e), CORE_OK);
    T_CHECK_EQ(core_campbell_finish(b, &e), CORE_E_INVALID); /* [17, 40) not run yet */
    core_err_clear(&e);
    T_CHECK_EQ(core_campbell_run_range(b, 17, 40, NULL, NULL, &e), CORE_OK);
    T_CHECK_EQ(core_campbell_finish(a, &e), CORE_OK);
    T_CHECK_EQ(core_campbell_finish(b, &e), CORE_OK);
    T_CHECK_EQ(core_campbell_n_tracks(a), core_campbell_n_tracks(b));
    int same = 1;
    for (size_t t = 0; t < core_campbell_n_tracks(a); t++)
        for (size_t s = 0; s < n; s++) {
            double x[3] = {core_campbell_wd(a, t, s), core_campbell_wn(a, t, s),
                           core_campbell_zeta(a, t, s)};
            double y[3] = {core_campbell_wd(b, t, s), core_campbell_wn(b, t, s),
                           core_campbell_zeta(b, t, s)};
            if (memcmp(x, y, sizeof x) != 0 ||
                core_campbell_whirl(a, t, s) != core_campbell_whirl(b, t, s) ||
                core_campbell_track_mode(a, t, s) != core_campbell_track_mode(b, t, s))
                same = 0;
        }
    T_CHECK(same);
    T_CHECK_EQ(core_campbell_n_critical(a), core_campbell_n_critical(b));
    T_CHECK(core_campbell_n_critical(a) >= 4); /* order 1: 4; order 2 adds more */
    for (size_t i = 0; i < core_campbell_n_critical(a) && i < core_campbell_n_critical(b); i++)
        T_CHECK(memcmp(core_campbell_critical(a, i), core_campbell_critical(b, i),
                       sizeof(core_critical_speed)) == 0);
    /* order-2 crossings satisfy wd = 2 omega */
    for (size_t i = 0; i < core_campbell_n_critical(a); i++) {
        const core_critical_speed *c = core_campbell_critical(a, i);
        T_CHECK_REL(core_campbell_modes_at(a, 0)->omega, 0, 0);
        T_CHECK_REL(c->wd, c->order * c->omega, 1e-15);
    }
    /* cancel from the progress callback */
    calls = 0;
    core_err_clear(&e);
    T_CHECK_EQ(core_campbell_run_range(b, 0, n, cancel_third, &calls, &e), CORE_E_CANCELLED);
    T_CHECK_EQ(e.code, CORE_E_CANCELLED);
    T_CHECK_EQ(calls, 3);
out:
    core_campbell_destroy(b);
    core_campbell_destroy(a);
    free(w);
    core_model_destroy(r.model);
}

T_TEST(campbell_errors_and_oom)
{
    rig r;
    T_CHECK(rig_rigid_rotor(&r));
    if (!r.model)
        return;
    size_t big = CORE_MAX_SPEEDS + 1;
    double *w = linspace_rpm(0, 3000, big), ord = 1;
    core_campbell_opts o = {4, 1, &ord, 0, 0};
    core_campbell *cb = NULL;
    core_err e;
    if (!w)
        goto out;
    core_err_clear(&e);
    T_CHECK_EQ(core_campbell_create(r.model, w, big, &o, &cb, &e), CORE_E_LIMIT);
    T_CHECK(cb == NULL);
    double desc[3] = {10, 5, 20};
    core_err_clear(&e);
    T_CHECK_EQ(core_campbell_create(r.model, desc, 3, &o, &cb, &e), CORE_E_INVALID);
    core_campbell_opts o0 = {0, 1, &ord, 0, 0};
    core_err_clear(&e);
    T_CHECK_EQ(core_campbell_create(r.model, w, 5, &o0, &cb, &e), CORE_E_INVALID);
    double bad_ord = -1;
    core_campbell_opts o1 = {4, 1, &bad_ord, 0, 0};
    core_err_clear(&e);
    T_CHECK_EQ(core_campbell_create(r.model, w, 5, &o1, &cb, &e), CORE_E_INVALID);
    core_err_clear(&e);
    T_CHECK_EQ(core_campbell_create(r.model, w, 5, &o, &cb, &e), CORE_OK);
    if (cb) {
        core_err_clear(&e);
        T_CHECK_EQ(core_campbell_run_range(cb, 3, 6, NULL, NULL, &e), CORE_E_DIM);
        core_err_clear(&e);
        T_CHECK_EQ(core_campbell_finish(cb, &e), CORE_E_INVALID);
        T_CHECK(isnan(core_campbell_wd(cb, 0, 0)));
        T_CHECK_EQ(core_campbell_n_critical(cb), 0);
        core_campbell_destroy(cb);
        cb = NULL;
    }
    /* OOM: fail each allocation of create + run + finish in turn (5 speeds over the bounce
     * critical so finish allocates its root-finding workspace too) */
    double *w5 = linspace_rpm(0, 3000, 5);
    int done = 0;
    for (long i = 1; i < 200 && !done && w5; i++) {
        core_err_clear(&e);
        core_fault_arm(i);
        core_code rc = core_campbell_create(r.model, w5, 5, &o, &cb, &e);
        if (rc == CORE_OK)
            rc = core_campbell_run_range(cb, 0, 5, NULL, NULL, &e);
        if (rc == CORE_OK)
            rc = core_campbell_finish(cb, &e);
        int hit = core_fault_hit();
        core_fault_arm(0);
        if (rc == CORE_OK) {
            T_CHECK(!hit);
            T_CHECK(core_campbell_n_critical(cb) >= 2);
            done = 1;
        } else
            T_CHECK_EQ(rc, CORE_E_NOMEM);
        core_campbell_destroy(cb);
        cb = NULL;
    }
    T_CHECK(done);
    free(w5);
out:
    free(w);
    core_model_destroy(r.model);
}

T_TEST(campbell_track_gap_overdamped_resumes)
{
    /* The §3.4(a) rigid rotor with speed-dependent bearing damping: 0 up to 280 rad/s,
     * 3e4 N s/m on [300, 400] rad/s (bounce zeta = c/sqrt(2 k m) ~ 1.9, pitch ~ 3.1: every
     * mode overdamped), 0 again from 420 rad/s. The tracks have no mode in the gap (NaN) and
     * resume after it on the undamped closed forms, each on its own line. */
    rig r;
    core_bearing_coef tab[6];
    memset(tab, 0, sizeof tab);
    double tw[6] = {0, 280, 300, 400, 420, 1000}, tc[6] = {0, 0, 3e4, 3e4, 0, 0};
    for (int i = 0; i < 6; i++) {
        tab[i].omega = tw[i];
        tab[i].k[0][0] = tab[i].k[1][1] = 1e6;
        tab[i].c[0][0] = tab[i].c[1][1] = tc[i];
    }
    r.s[0] = section(0.25, 0.2, 0, 1);
    r.s[1] = section(0.25, 0.2, 0, 1);
    r.s[0].E = r.s[1].E = 1e3 * steel_E;
    r.b[0] = body("rotor", 0.25, rr_m, rr_ip, rr_it);
    r.br[0] = bearing("1", 0, 1e6);
    r.br[1] = bearing("2", 0.5, 1e6);
    r.br[0].n_table = r.br[1].n_table = 6;
    r.br[0].table = r.br[1].table = tab;
    r.u = unit_of(r.s, 2, r.b, 1, r.br, 2, CORE_THEORY_EULER_BERNOULLI);
    r.model = NULL;
    T_CHECK_EQ(core_model_create(&r.u, &r.model, NULL), CORE_OK);
    size_t n = 61;
    double *w = malloc(n * sizeof *w), ord = 1;
    for (size_t i = 0; w && i < n; i++)
        w[i] = 10.0 * (double)i;
    core_campbell *cb = w && r.model ? sweep(r.model, w, n, 4, &ord, 1) : NULL;
    if (cb) {
        double kp = 1e6 * 2 * 0.25 * 0.25, bounce = sqrt(2e6 / rr_m);
        int ok = 1, gap = 1;
        for (size_t s = 0; s < n; s++) {
            double W = w[s], q = sqrt(rr_ip * rr_ip * W * W + 4 * rr_it * kp);
            double want[4] = {bounce, bounce, (q - rr_ip * W) / (2 * rr_it),
                              (q + rr_ip * W) / (2 * rr_it)};
            for (size_t t = 0; t < 4; t++) {
                double f = core_campbell_wd(cb, t, s);
                if ((W <= 280 || W >= 420) && !(fabs(f - want[t]) <= 1e-6 * want[t]))
                    ok = 0;
                if (W >= 300 && W <= 400 &&
                    (!isnan(f) || core_campbell_track_mode(cb, t, s) != (size_t)-1))
                    gap = 0;
            }
            if (W >= 300 && W <= 400 && core_campbell_modes_at(cb, s)->n_modes != 0)
                gap = 0;
        }
        T_CHECK(ok);
        T_CHECK(gap);
        T_CHECK_EQ(core_campbell_n_critical(cb), 4); /* all below 280 rad/s */
    }
    core_campbell_destroy(cb);
    free(w);
    core_model_destroy(r.model);
}

typedef struct range_job {
    core_campbell *cb;
    size_t i0, i1;
    core_code rc;
} range_job;

static void *run_job(void *p)
{
    range_job *j = p;
    j->rc = core_campbell_run_range(j->cb, j->i0, j->i1, NULL, NULL, NULL);
    return NULL;
}

T_TEST(campbell_tsan_concurrent_ranges_bit_identical)
{
    /* STYLE X5 / campbell.h: disjoint ranges on two threads, then finish, equal bit for bit
     * to one serial range (Friswell 5.9.1 model, 0..4000 rpm, orders 1 and 2). */
    rig r;
    T_CHECK(rig_friswell(&r));
    size_t n = 21;
    double *w = linspace_rpm(0, 4000, n), ord[2] = {1, 2};
    core_campbell_opts o = {6, 2, ord, 0, 0};
    core_campbell *a = NULL, *b = NULL;
    if (!w || !r.model)
        goto out;
    a = sweep(r.model, w, n, 6, ord, 2);
    T_CHECK_EQ(core_campbell_create(r.model, w, n, &o, &b, NULL), CORE_OK);
    if (!a || !b)
        goto out;
    range_job jobs[2] = {{b, 0, 9, CORE_E_INTERNAL}, {b, 9, n, CORE_E_INTERNAL}};
    pthread_t th[2];
    int started[2];
    for (int i = 0; i < 2; i++)
        started[i] = pthread_create(&th[i], NULL, run_job, &jobs[i]) == 0;
    for (int i = 0; i < 2; i++)
        if (started[i])
            pthread_join(th[i], NULL);
        else
            run_job(&jobs[i]);
    T_CHECK_EQ(jobs[0].rc, CORE_OK);
    T_CHECK_EQ(jobs[1].rc, CORE_OK);
    T_CHECK_EQ(core_campbell_finish(b, NULL), CORE_OK);
    int same = core_campbell_n_tracks(a) == core_campbell_n_tracks(b);
    for (size_t t = 0; same && t < core_campbell_n_tracks(a); t++)
        for (size_t s = 0; s < n; s++) {
            double x = core_campbell_wd(a, t, s), y = core_campbell_wd(b, t, s);
            if (memcmp(&x, &y, sizeof x) != 0)
                same = 0;
        }
    T_CHECK(same);
    T_CHECK_EQ(core_campbell_n_critical(a), core_campbell_n_critical(b));
    for (size_t i = 0; i < core_campbell_n_critical(a) && i < core_campbell_n_critical(b); i++)
        T_CHECK(memcmp(core_campbell_critical(a, i), core_campbell_critical(b, i),
                       sizeof(core_critical_speed)) == 0);
out:
    core_campbell_destroy(b);
    core_campbell_destroy(a);
    free(w);
    core_model_destroy(r.model);
}

/* core_campbell_import_speed (speeds moved between processes, api/chunk_blob.c): a sweep whose
 * every speed is imported from another sweep's per-speed results finishes to the same tracks
 * and critical speeds bit for bit; a speed out of range or modes of another model are refused
 * and leave the slot as it was. */
T_TEST(campbell_import_speed_bit_identical)
{
    rig r, f;
    T_CHECK(rig_rigid_rotor(&r));
    T_CHECK(rig_friswell(&f));
    size_t n = 31;
    double *w = linspace_rpm(0, 12000, n), ord[2] = {1, 2};
    core_campbell_opts o = {4, 2, ord, 0, 0};
    core_campbell *a = NULL, *b = NULL, *other = NULL;
    core_err e;
    core_err_clear(&e);
    if (!w || !r.model || !f.model)
        goto out;
    a = sweep(r.model, w, n, 4, ord, 2);
    other = sweep(f.model, w, n, 4, ord, 2);
    T_CHECK_EQ(core_campbell_create(r.model, w, n, &o, &b, &e), CORE_OK);
    if (!a || !b || !other)
        goto out;
    T_CHECK_EQ(core_campbell_import_speed(b, n, core_campbell_modes_at(a, 0), &e), CORE_E_DIM);
    core_err_clear(&e);
    T_CHECK_EQ(core_campbell_import_speed(b, 0, core_campbell_modes_at(other, 0), &e), CORE_E_DIM);
    T_CHECK_EQ(core_campbell_modes_at(b, 0)->n_modes, 0u);
    core_err_clear(&e);
    T_CHECK_EQ(core_campbell_finish(b, &e), CORE_E_INVALID); /* nothing counts as run yet */
    T_CHECK(!core_campbell_speed_done(b, 0) && core_campbell_speed_done(a, n - 1));
    T_CHECK(!core_campbell_speed_done(a, n));
    core_err_clear(&e);
    for (size_t s = n; s-- > 0;)
        T_CHECK_EQ(core_campbell_import_speed(b, s, core_campbell_modes_at(a, s), &e), CORE_OK);
    T_CHECK(core_campbell_speed_done(b, 0));
    T_CHECK_EQ(core_campbell_finish(b, &e), CORE_OK);
    T_CHECK_EQ(core_campbell_n_tracks(a), core_campbell_n_tracks(b));
    int same = 1;
    for (size_t t = 0; t < core_campbell_n_tracks(a); t++)
        for (size_t s = 0; s < n; s++) {
            double x[2] = {core_campbell_wd(a, t, s), core_campbell_zeta(a, t, s)};
            double y[2] = {core_campbell_wd(b, t, s), core_campbell_zeta(b, t, s)};
            if (memcmp(x, y, sizeof x) != 0 ||
                core_campbell_track_mode(a, t, s) != core_campbell_track_mode(b, t, s))
                same = 0;
        }
    T_CHECK(same);
    T_CHECK_EQ(core_campbell_n_critical(a), core_campbell_n_critical(b));
    T_CHECK(core_campbell_n_critical(a) >= 4);
    for (size_t i = 0; i < core_campbell_n_critical(a) && i < core_campbell_n_critical(b); i++)
        T_CHECK(memcmp(core_campbell_critical(a, i), core_campbell_critical(b, i),
                       sizeof(core_critical_speed)) == 0);
out:
    core_campbell_destroy(other);
    core_campbell_destroy(b);
    core_campbell_destroy(a);
    free(w);
    core_model_destroy(f.model);
    core_model_destroy(r.model);
}
