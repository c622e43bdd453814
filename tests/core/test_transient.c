/* tests/core/test_transient.c — nonlinear transient (core/transient.c) on Jeffcott rotors built
 * as units: the linear unbalance response (docs/benchmarks.md §3.1), the rub-impact rotor
 * (docs/benchmarks.md §7), the static start under the turbine's lateral force, error paths.
 *
 * The Jeffcott unit: a rigid body m = 5 kg at z = 0 with a bearing (k, c) to ground on the same
 * node and the turbine (contact) there too; a massless, free-ended Euler-Bernoulli stub to
 * z = 0.1 m makes the shaft (its node is condensed out statically and adds no stiffness: a
 * free end carries no force). The body has jt = 0.01 kg m^2, jp = 0, so the node's rotations
 * have mass, no stiffness and no load, and stay zero: the x, y motion is exactly
 * m x'' + c x' + k x = f.
 *
 * Mapping of docs/benchmarks.md §7 to MODEL §6: their z = x + i y and the rub force on the left
 * side F_rub = N (1 + i mu) z / |z|, N = k_r (|z| - delta), i.e. the force on the rotor is
 * -N (1 + i mu) z/|z|:  fx = -N/r (x - mu y), fy = -N/r (y + mu x). That is MODEL §6's
 * (fCx, fCy) with kC = k_r and sign(vc) = +1. With the runner radius R = 0.05 m the slip speed
 * vc = R Omega + (x y' - y x')/r is dominated by R Omega ~ 13.6 m/s against a whirl term of at
 * most ~0.1 m/s here, so sign(vc) = +1 throughout (checked: min_slip > 0) and the smoothed sign
 * differs from 1 by < 1e-8: the friction direction is the benchmark's. */
#include <math.h>
#include <stdio.h>
#include <string.h>
#include <time.h>

#include "core/contact.h"
#include "core/fe.h"
#include "core/mem.h"
#include "core/reduce.h"
#include "core/static.h"
#include "core/transient.h"
#include "tests/t.h"

static const double PI = 3.14159265358979323846;
static const double JK = 368264.47, JM = 5.0; /* benchmarks §3.1 / §7 */

typedef struct jeff {
    core_section s;
    core_rigid_body rb;
    core_bearing br;
    core_unit u;
} jeff;

static void jeff_init(jeff *j, double c, double e, double delta, double kr, double mu)
{
    memset(j, 0, sizeof *j);
    j->s = (core_section){0.1, 0.01, 0.0, 2.0e11, 2.0e11 / 2.6, 0.0, 1};
    strcpy(j->rb.name, "disk");
    j->rb.mass = JM;
    j->rb.jt = 0.01;
    j->rb.unb_eccentricity = e;
    strcpy(j->br.name, "support");
    j->br.coef.k[0][0] = j->br.coef.k[1][1] = JK;
    j->br.coef.c[0][0] = j->br.coef.c[1][1] = c;
    j->u.theory = CORE_THEORY_EULER_BERNOULLI;
    j->u.n_sections = 1;
    j->u.sections = &j->s;
    j->u.n_bodies = 1;
    j->u.bodies = &j->rb;
    j->u.n_bearings = 1;
    j->u.bearings = &j->br;
    j->u.has_turbine = 1;
    j->u.turbine.radius = 0.05;
    j->u.turbine.clearance = delta;
    j->u.turbine.contact_stiffness = kr;
    j->u.turbine.friction = mu;
}

/* A point pull (h = l = 0) at the disk: air gap dR, stiffnesses kR, kT. */
static void jeff_pull(jeff *j, core_ump_model model, double air_gap, double kr, double kt)
{
    j->u.has_generator = 1;
    j->u.generator.hub_z = 0.0;
    j->u.generator.air_gap = air_gap;
    j->u.generator.model = model;
    j->u.generator.k_radial = kr;
    j->u.generator.k_tangential = kt;
}

/* benchmarks §7 closed form: steady synchronous full annular rub radius, bisection on
 * [lo, hi] (one root inside). */
static double rub_root(double s, double zeta, double e, double delta, double lo, double hi)
{
    double w = s * sqrt(JK / JM), c = 2 * zeta * sqrt(JK * JM), kr = 10 * JK, mu = 0.1;
    double a = lo * delta, b = hi * delta;
    for (int i = 0; i < 200; i++) {
        double r = 0.5 * (a + b);
        double p = (JK - JM * w * w) * r + kr * (r - delta), q = c * w * r + mu * kr * (r - delta);
        double f = p * p + q * q - pow(JM * e * w * w, 2);
        double ra = a, pa = (JK - JM * w * w) * ra + kr * (ra - delta),
               qa = c * w * ra + mu * kr * (ra - delta);
        double fa = pa * pa + qa * qa - pow(JM * e * w * w, 2);
        if ((f < 0) == (fa < 0))
            a = r;
        else
            b = r;
    }
    return 0.5 * (a + b);
}

typedef struct run_out {
    core_transient_result r;
    double sec_x, sec_y;                               /* last Poincare point of node 0 (x, y) */
    double last_sample_t, last_sample_r, sample_r_dof; /* last time-series point */
    double seconds;                                    /* wall time (test only) */
} run_out;

static core_code run_jeff(
    const jeff *j, double omega, double revs, int events, core_reduce *rd, double slip, run_out *o)
{
    core_model *m = NULL;
    core_transient *tr = NULL;
    core_err err;
    core_err_clear(&err);
    memset(o, 0, sizeof *o);
    core_code rc = core_model_create(&j->u, &m, &err);
    if (rc != CORE_OK)
        return rc;
    core_transient_params p;
    core_transient_params_default(&p);
    p.omega = omega;
    p.revolutions = revs;
    p.events = events;
    p.slip_scale = slip;
    size_t dofs[2] = {core_dof(0, CORE_DOF_X), core_dof(0, CORE_DOF_Y)};
    p.n_out = 2;
    p.out_dofs = dofs;
    p.n_samples = 50;
    p.series_revolutions = 5;
    p.max_sections = 10;
    clock_t c0 = clock();
    rc = core_transient_create(m, rd, &p, &tr, &err);
    if (rc == CORE_OK)
        rc = core_transient_run(tr, NULL, NULL, &err);
    if (rc == CORE_OK) {
        const core_transient_result *r = core_transient_result_get(tr);
        o->r = *r;
        if (r->n_samples) {
            size_t k = r->n_samples - 1;
            o->last_sample_t = r->sample_t[k];
            o->last_sample_r = r->sample_radius[k];
            o->sample_r_dof = hypot(r->sample_q[k * 2], r->sample_q[k * 2 + 1]);
        }
        if (r->n_sections) {
            o->sec_x = r->section[(r->n_sections - 1) * 4 + 0];
            o->sec_y = r->section[(r->n_sections - 1) * 4 + 1];
        }
    } else {
        fprintf(stderr, "run_jeff: %s %s: %s\n", core_code_name(rc), err.where, err.detail);
    }
    o->seconds = (double)(clock() - c0) / CLOCKS_PER_SEC;
    core_transient_destroy(tr);
    core_model_destroy(m);
    return rc;
}

/* benchmarks §3.1: |r|/e = s^2 / sqrt((1 - s^2)^2 + (2 zeta s)^2), lag atan2(2 zeta s, 1 - s^2),
 * zeta = 0.02; from rest, after > 14 time constants 1/(zeta wn) = 0.184 s. */
static void linear_case(double s, double revs, double want_ratio, double want_lag_deg)
{
    jeff j;
    double zeta = 0.02, c = 2 * zeta * sqrt(JK * JM), e = 37.5e-6;
    jeff_init(&j, c, e, 1.0, 0.0, 0.0); /* kC = 0: no contact, radius still tracked */
    run_out o;
    T_CHECK_EQ(run_jeff(&j, s * sqrt(JK / JM), revs, 1, NULL, -1.0, &o), CORE_OK);
    double ratio = s * s / sqrt(pow(1 - s * s, 2) + pow(2 * zeta * s, 2));
    T_CHECK_REL(ratio, want_ratio, 2e-6); /* the formula against the table */
    T_CHECK_REL(o.r.radius_max / e, ratio, 1e-4);
    T_CHECK_REL(o.r.radius_min / e, ratio, 1e-4);
    T_CHECK_EQ(o.r.n_red, 4); /* x, y, rx, ry of the disk node; the stub condensed out */
    /* Poincare point at Omega t = 2 pi k: x = |X| cos(lag), y = -|X| sin(lag) (MODEL §4). */
    double lag = atan2(-o.sec_y, o.sec_x) * 180 / PI;
    T_CHECK_ABS(lag, want_lag_deg, 2e-3);
    T_CHECK_EQ(o.r.n_sections, 10);
    T_CHECK_EQ(o.r.n_samples, 50);
    T_CHECK_REL(o.last_sample_t, revs * 2 * PI / (s * sqrt(JK / JM)), 1e-14);
    T_CHECK_REL(o.last_sample_r / e, ratio, 1e-4);
    T_CHECK_REL(o.sample_r_dof, o.last_sample_r, 1e-14);
    T_CHECK_EQ(o.r.contact_fraction == 0.0, 1);
    T_CHECK_EQ(o.r.backward_fraction == 0.0, 1); /* synchronous forward whirl */
    printf("note linear s=%.1f: %zu steps (%zu rejected) in %.0f rev\n", s, o.r.steps, o.r.rejected,
           revs);
}

T_TEST(transient_linear_jeffcott_below)
{
    linear_case(0.5, 60, 0.333215, 1.5275);
}

T_TEST(transient_linear_jeffcott_above)
{
    linear_case(2.0, 230, 1.332860, 178.4725);
}

/* benchmarks §7, zeta = 0.1, e = 60 um, delta = 0.2 mm, k_r = 10 k, mu = 0.1. */
static void
rub_case(double s, double lo, double hi, double want, double revs, double fluct, const char *name)
{
    jeff j;
    double zeta = 0.1, c = 2 * zeta * sqrt(JK * JM), e = 60e-6, d = 0.2e-3;
    jeff_init(&j, c, e, d, 10 * JK, 0.1);
    double root = rub_root(s, zeta, e, d, lo, hi) / d;
    T_CHECK_ABS(root, want, 1e-6); /* closed form against the table */
    run_out o;
    T_CHECK_EQ(run_jeff(&j, s * sqrt(JK / JM), revs, 1, NULL, -1.0, &o), CORE_OK);
    T_CHECK_REL(o.r.radius_max / d, root, 1e-4);
    T_CHECK_REL(o.r.radius_min / d, root, 1e-4);
    /* zero radius fluctuation (after transients) */
    T_CHECK((o.r.radius_max - o.r.radius_min) / d < fluct);
    if ((o.r.radius_max - o.r.radius_min) / d >= fluct)
        printf("note %s: fluctuation %.3g delta, r/delta %.9f .. %.9f\n", name,
               (o.r.radius_max - o.r.radius_min) / d, o.r.radius_min / d, o.r.radius_max / d);
    T_CHECK_REL(o.r.contact_fraction, 1.0, 1e-12);
    double N = 10 * JK * (root - 1) * d;
    T_CHECK_REL(o.r.max_contact_force, N * sqrt(1 + 0.01), 2e-3);
    T_CHECK(o.r.min_slip > 0); /* sign(vc) = +1: the benchmark's friction direction */
    T_CHECK_EQ(o.r.backward_fraction == 0.0, 1);
    printf("note %s: %zu steps (%zu rejected, %zu rhs, %zu events) in %.0f rev = %.1f steps/rev, "
           "%.3g ms/rev (this build)\n",
           name, o.r.steps, o.r.rejected, o.r.n_rhs, o.r.events, revs, o.r.steps / revs,
           1e3 * o.seconds / revs);
}

T_TEST(transient_rub_full_annular_s1)
{
    /* N = 14.702 N (benchmarks §7) */
    rub_case(1.0, 1.0, 1.5, 1.019961, 120, 1e-6, "rub s=1.0");
}

T_TEST(transient_rub_jump_s12)
{
    /* from rest the simulation locks into the upper rub root 1.074837 delta; the approach is
     * slower than at s = 1 (after 120 revolutions the radius still moves by 2e-5 delta), so
     * 200 revolutions and a fluctuation bound of 1e-5 delta */
    rub_case(1.2, 1.05, 1.5, 1.074837, 200, 1e-5, "rub s=1.2");
}

/* Lighter damping (zeta = 0.02, e = 20 um): the rub root exists but the orbit keeps bouncing
 * between ~0.68 and ~1.06 delta (benchmarks §7; qualitative). */
T_TEST(transient_rub_bouncing)
{
    jeff j;
    double zeta = 0.02, c = 2 * zeta * sqrt(JK * JM), e = 20e-6, d = 0.2e-3;
    jeff_init(&j, c, e, d, 10 * JK, 0.1);
    T_CHECK_ABS(rub_root(1.0, zeta, e, d, 1.0, 1.5) / d, 1.0087, 1e-4);
    run_out o;
    T_CHECK_EQ(run_jeff(&j, sqrt(JK / JM), 150, 1, NULL, -1.0, &o), CORE_OK);
    T_CHECK((o.r.radius_max - o.r.radius_min) / d > 0.2);
    T_CHECK(o.r.radius_max / d > 1.0 && o.r.radius_max / d < 1.15);
    T_CHECK(o.r.radius_min / d > 0.55 && o.r.radius_min / d < 0.8);
    T_CHECK(o.r.contact_fraction > 0.0 && o.r.contact_fraction < 1.0);
    T_CHECK(o.r.impacts > 10);
    printf("note rub bouncing: r/delta in [%.4f, %.4f], contact fraction %.3f, %zu impacts, "
           "%zu steps (%zu rejected, %zu events) = %.1f steps/rev, %.3g ms/rev\n",
           o.r.radius_min / d, o.r.radius_max / d, o.r.contact_fraction, o.r.impacts, o.r.steps,
           o.r.rejected, o.r.events, o.r.steps / 150.0, 1e3 * o.seconds / 150.0);
    /* Without event location the same run must step across impacts: it still works but the
     * controller pays with rejected steps. */
    run_out o2;
    T_CHECK_EQ(run_jeff(&j, sqrt(JK / JM), 150, 0, NULL, -1.0, &o2), CORE_OK);
    T_CHECK_ABS(o2.r.radius_max / d, o.r.radius_max / d, 1e-3);
    /* MODEL §6: insensitive to the slip scale of the smoothed sign (here |vc| >> vs) */
    run_out o3;
    T_CHECK_EQ(run_jeff(&j, sqrt(JK / JM), 150, 1, NULL, 0.0, &o3), CORE_OK); /* exact sign */
    T_CHECK_REL(o3.r.radius_max, o.r.radius_max, 1e-6);
    T_CHECK_REL(o3.r.radius_min, o.r.radius_min, 1e-6);
    T_CHECK_REL(o3.r.max_contact_force, o.r.max_contact_force, 1e-4);
    printf("note rub bouncing without events: %zu steps (%zu rejected), %.3g ms/rev\n", o2.r.steps,
           o2.r.rejected, 1e3 * o2.seconds / 150.0);
}

/* A reduction given explicitly (Guyan on the default masters = the disk node) gives the same
 * system as the automatic condensation of the massless stub. */
T_TEST(transient_reduced_model_same)
{
    jeff j;
    double zeta = 0.1, c = 2 * zeta * sqrt(JK * JM), e = 60e-6, d = 0.2e-3;
    jeff_init(&j, c, e, d, 10 * JK, 0.1);
    core_model *m = NULL;
    T_CHECK_EQ(core_model_create(&j.u, &m, NULL), CORE_OK);
    if (!m)
        return;
    size_t n = core_model_n_dof(m);
    double M[64], K[64];
    unsigned char mask[8];
    core_reduce *rd = NULL;
    T_CHECK_EQ(n, 8);
    T_CHECK_EQ(core_model_assemble(m, 0.0, M, NULL, NULL, K, NULL), CORE_OK);
    T_CHECK_EQ(core_reduce_masters_default(m, mask, NULL), CORE_OK);
    T_CHECK_EQ(core_reduce_create(n, mask, &rd, NULL), CORE_OK);
    T_CHECK_EQ(core_reduce_compute(rd, M, K, CORE_REDUCE_IRS, 2, NULL), CORE_OK);
    run_out o;
    T_CHECK_EQ(run_jeff(&j, sqrt(JK / JM), 100, 1, rd, -1.0, &o), CORE_OK);
    T_CHECK_REL(o.r.radius_max / d, 1.0199612, 1e-4);
    core_reduce_destroy(rd);
    core_model_destroy(m);
}

/* Static start under the turbine's lateral force (no unbalance, no contact): x = fT / k, and
 * the rotor stays there. */
T_TEST(transient_static_start)
{
    jeff j;
    jeff_init(&j, 54.278, 0.0, 1.0, 0.0, 0.0);
    j.u.turbine.lateral_fx = 1234.5;
    j.u.turbine.lateral_fy = -567.8;
    core_model *m = NULL;
    core_transient *tr = NULL;
    T_CHECK_EQ(core_model_create(&j.u, &m, NULL), CORE_OK);
    if (!m)
        return;
    core_transient_params p;
    core_transient_params_default(&p);
    p.omega = 123.4;
    p.revolutions = 10;
    p.initial = CORE_TRANSIENT_STATIC;
    T_CHECK_EQ(core_transient_create(m, NULL, &p, &tr, NULL), CORE_OK);
    if (tr) {
        T_CHECK_EQ(core_transient_run(tr, NULL, NULL, NULL), CORE_OK);
        const core_transient_result *r = core_transient_result_get(tr);
        double want = hypot(1234.5, -567.8) / JK;
        /* integrator tolerance rtol = 1e-8 */
        T_CHECK_REL(r->radius_max, want, 1e-7);
        T_CHECK_REL(r->radius_min, want, 1e-7);
        double q[8];
        core_transient_state(tr, q, NULL);
        T_CHECK_REL(q[0], 1234.5 / JK, 1e-7);
        T_CHECK_REL(q[1], -567.8 / JK, 1e-7);
        /* given state = the same point: stays */
        double q0[8] = {1234.5 / JK, -567.8 / JK, 0, 0, 0, 0, 0, 0};
        core_transient_destroy(tr);
        tr = NULL;
        p.initial = CORE_TRANSIENT_GIVEN;
        p.q0 = q0;
        T_CHECK_EQ(core_transient_create(m, NULL, &p, &tr, NULL), CORE_OK);
        if (tr) {
            T_CHECK_EQ(core_transient_run(tr, NULL, NULL, NULL), CORE_OK);
            T_CHECK_REL(core_transient_result_get(tr)->radius_max, want, 1e-7);
        }
    }
    core_transient_destroy(tr);
    core_model_destroy(m);
}

static int cancel_after(void *ctx, double f)
{
    (void)f;
    int *k = ctx;
    return ++*k >= 3;
}

T_TEST(transient_errors)
{
    jeff j;
    jeff_init(&j, 54.278, 10e-6, 0.2e-3, 10 * JK, 0.1);
    core_model *m = NULL;
    core_transient *tr = NULL;
    core_err err;
    core_err_clear(&err);
    T_CHECK_EQ(core_model_create(&j.u, &m, NULL), CORE_OK);
    if (!m)
        return;
    core_transient_params p;
    core_transient_params_default(&p);
    T_CHECK_EQ(core_transient_create(m, NULL, &p, &tr, &err), CORE_E_INVALID); /* omega 0 */
    T_CHECK_STR(err.where, "speed");
    p.omega = 271.39;
    p.revolutions = -1;
    T_CHECK_EQ(core_transient_create(m, NULL, &p, &tr, NULL), CORE_E_INVALID);
    p.revolutions = 5;
    p.rtol = 0;
    T_CHECK_EQ(core_transient_create(m, NULL, &p, &tr, NULL), CORE_E_INVALID);
    p.rtol = 1e-8;
    size_t bad[1] = {8};
    p.n_out = 1;
    p.out_dofs = bad;
    T_CHECK_EQ(core_transient_create(m, NULL, &p, &tr, NULL), CORE_E_DIM);
    p.n_out = 0;
    p.initial = (core_transient_initial)9;
    T_CHECK_EQ(core_transient_create(m, NULL, &p, &tr, NULL), CORE_E_INVALID);
    p.initial = CORE_TRANSIENT_GIVEN; /* without q0: refused at start */
    T_CHECK_EQ(core_transient_create(m, NULL, &p, &tr, NULL), CORE_OK);
    if (tr) {
        int done = 0;
        T_CHECK_EQ(core_transient_advance(tr, 1, &done, NULL), CORE_E_INVALID); /* before start */
        T_CHECK_EQ(core_transient_start(tr, NULL), CORE_E_INVALID);
        core_transient_destroy(tr);
        tr = NULL;
    }
    p.initial = CORE_TRANSIENT_REST;
    /* cancellation between revolutions */
    T_CHECK_EQ(core_transient_create(m, NULL, &p, &tr, NULL), CORE_OK);
    if (tr) {
        int k = 0;
        T_CHECK_EQ(core_transient_run(tr, cancel_after, &k, NULL), CORE_E_CANCELLED);
        T_CHECK_EQ(k, 3);
        core_transient_destroy(tr);
        tr = NULL;
    }
    /* max_steps */
    p.max_steps = 10;
    T_CHECK_EQ(core_transient_create(m, NULL, &p, &tr, NULL), CORE_OK);
    if (tr) {
        T_CHECK_EQ(core_transient_run(tr, NULL, NULL, NULL), CORE_E_LIMIT);
        core_transient_destroy(tr);
        tr = NULL;
    }
    p.max_steps = 1000000;
    /* a reduction for another size */
    unsigned char mk[3] = {1, 0, 0};
    core_reduce *rd = NULL;
    T_CHECK_EQ(core_reduce_create(3, mk, &rd, NULL), CORE_OK);
    T_CHECK_EQ(core_transient_create(m, rd, &p, &tr, NULL), CORE_E_DIM);
    core_reduce_destroy(rd);
    /* a reduction not computed yet */
    unsigned char mk8[8] = {1, 1, 1, 1, 0, 0, 0, 0};
    T_CHECK_EQ(core_reduce_create(8, mk8, &rd, NULL), CORE_OK);
    T_CHECK_EQ(core_transient_create(m, rd, &p, &tr, NULL), CORE_E_INVALID);
    core_reduce_destroy(rd);
    /* OOM on each allocation of create in turn */
    for (long k = 1; k < 200; k++) {
        core_fault_arm(k);
        tr = NULL;
        core_code rc = core_transient_create(m, NULL, &p, &tr, NULL);
        int hit = core_fault_hit();
        core_fault_arm(0);
        if (!hit) {
            T_CHECK_EQ(rc, CORE_OK);
            core_transient_destroy(tr);
            break;
        }
        T_CHECK_EQ(rc, CORE_E_NOMEM);
        T_CHECK(tr == NULL);
    }
    core_model_destroy(m);
    /* contact on a massless node is refused (MODEL §2): the turbine on the stub's free end */
    j.u.turbine.z = 0.1;
    T_CHECK_EQ(core_model_create(&j.u, &m, NULL), CORE_OK);
    if (m) {
        core_err_clear(&err);
        T_CHECK_EQ(core_transient_create(m, NULL, &p, &tr, &err), CORE_E_INVALID);
        T_CHECK_STR(err.where, "turbine");
        core_model_destroy(m);
        m = NULL;
    }
    /* bad contact data */
    j.u.turbine.z = 0.0;
    j.u.turbine.friction = -0.1;
    T_CHECK_EQ(core_model_create(&j.u, &m, NULL), CORE_OK);
    if (m) {
        T_CHECK_EQ(core_transient_create(m, NULL, &p, &tr, NULL), CORE_E_INVALID);
        core_model_destroy(m);
    }
}

/* MODEL §6 contact force against its formula with high-entropy inputs; sign and smoothing. */
T_TEST(transient_contact_force)
{
    core_turbine t;
    memset(&t, 0, sizeof t);
    t.radius = 1.385;
    t.clearance = 1.0e-3;
    t.contact_stiffness = 1.0e11;
    t.friction = 0.2;
    core_contact c;
    T_CHECK_EQ(core_contact_from_turbine(&t, 0.0, &c, NULL), CORE_OK);
    double x = 0.8e-3, y = -0.7e-3, vx = 0.31, vy = -0.017, w = 15.7;
    core_contact_force_out o;
    core_contact_force(&c, w, x, y, vx, vy, &o);
    double r = hypot(x, y), vc = 1.385 * w + (x * vy - y * vx) / r, a = 1e11 * (1 - 1e-3 / r);
    T_CHECK_EQ(o.in_contact, 1);
    T_CHECK_REL(o.r, r, 1e-15);
    T_CHECK_REL(o.vc, vc, 1e-14);
    T_CHECK_REL(o.fx, -a * (x - 0.2 * y), 1e-13);
    T_CHECK_REL(o.fy, -a * (y + 0.2 * x), 1e-13);
    T_CHECK_REL(o.normal, 1e11 * (r - 1e-3), 1e-13);
    T_CHECK_REL(o.magnitude, o.normal * sqrt(1 + 0.04), 1e-13); /* F 11 */
    /* backward slip flips the friction */
    core_contact_force(&c, -w, x, y, 0, 0, &o);
    T_CHECK_REL(o.fx, -a * (x + 0.2 * y), 1e-13);
    /* out of contact */
    core_contact_force(&c, w, 0.5e-3, 0.2e-3, vx, vy, &o);
    T_CHECK_EQ(o.in_contact, 0);
    T_CHECK_EQ(o.magnitude == 0.0, 1);
    T_CHECK_ABS(core_contact_sign(0.0, 0.0), 0.0, 0);
    T_CHECK_ABS(core_contact_sign(-2.5, 0.0), -1.0, 0);
    T_CHECK_REL(core_contact_sign(3e-3, 1e-3), 3.0 / sqrt(10.0), 1e-15);
    T_CHECK_EQ(core_contact_from_turbine(&t, -1.0, &c, NULL), CORE_OK);
    T_CHECK_REL(c.slip_scale, CORE_CONTACT_SLIP_SCALE_DEFAULT, 0);
    core_turbine b = t;
    b.clearance = 0;
    T_CHECK_EQ(core_contact_from_turbine(&b, 0, &c, NULL), CORE_E_INVALID);
    b = t;
    b.contact_stiffness = -1;
    T_CHECK_EQ(core_contact_from_turbine(&b, 0, &c, NULL), CORE_E_INVALID);
    b = t;
    b.radius = NAN;
    T_CHECK_EQ(core_contact_from_turbine(&b, 0, &c, NULL), CORE_E_INVALID);
    T_CHECK_EQ(core_contact_from_turbine(&t, NAN, &c, NULL), CORE_E_INVALID);
}

/* Nonlinear magnetic pull (point pull at the hub, l = h = 0) at small eccentricity acts as the
 * negative stiffness ke: the steady unbalance amplitude is the Jeffcott one (benchmarks §3.1's
 * formula) with k - ke; the nonlinear correction 1.5 eps^2 is < 1e-7 at eps = r / dR ~ 2e-4. */
T_TEST(transient_nonlinear_ump_small)
{
    jeff j;
    double c = 54.278, e = 37.5e-6, ke = 0.3 * JK;
    jeff_init(&j, c, e, 1.0, 0.0, 0.0);
    jeff_pull(&j, CORE_UMP_NONLINEAR, 0.05, ke, 0.0);
    double kp = JK - ke, wn = sqrt(kp / JM), zeta = c / (2 * sqrt(kp * JM)), s = 0.6;
    run_out o;
    T_CHECK_EQ(run_jeff(&j, s * wn, 80, 1, NULL, -1.0, &o), CORE_OK);
    double ratio = s * s / sqrt(pow(1 - s * s, 2) + pow(2 * zeta * s, 2));
    T_CHECK_REL(o.r.radius_max / e, ratio, 1e-4);
    T_CHECK_REL(o.r.radius_min / e, ratio, 1e-4);
    /* the pull on a massless hub is refused (MODEL §2) */
    j.u.generator.hub_z = 0.1;
    core_model *m = NULL;
    core_transient *tr = NULL;
    core_err err;
    core_err_clear(&err);
    T_CHECK_EQ(core_model_create(&j.u, &m, NULL), CORE_OK);
    if (m) {
        core_transient_params p;
        core_transient_params_default(&p);
        p.omega = 100.0;
        T_CHECK_EQ(core_transient_create(m, NULL, &p, &tr, &err), CORE_E_INVALID);
        T_CHECK_STR(err.where, "generator");
        core_model_destroy(m);
    }
}

/* Speed change without re-creating (bifurcation sweeps): the run at the new speed matches the
 * closed form (benchmarks §3.1) and a fresh simulation at that speed; continuation from the
 * previous final state (GIVEN) lands on the same steady orbit. */
T_TEST(transient_set_speed)
{
    jeff j;
    double zeta = 0.02, c = 2 * zeta * sqrt(JK * JM), e = 37.5e-6, wn = sqrt(JK / JM);
    jeff_init(&j, c, e, 1.0, 0.0, 0.0);
    core_model *m = NULL;
    core_transient *tr = NULL;
    T_CHECK_EQ(core_model_create(&j.u, &m, NULL), CORE_OK);
    if (!m)
        return;
    core_transient_params p;
    core_transient_params_default(&p);
    p.omega = 0.5 * wn;
    p.revolutions = 60;
    T_CHECK_EQ(core_transient_create(m, NULL, &p, &tr, NULL), CORE_OK);
    if (tr) {
        T_CHECK_EQ(core_transient_run(tr, NULL, NULL, NULL), CORE_OK);
        T_CHECK_REL(core_transient_result_get(tr)->radius_max / e, 0.333215, 1e-4);
        double q[8], v[8];
        core_transient_state(tr, q, v);
        T_CHECK_EQ(core_transient_set_speed(tr, -1.0, NULL), CORE_E_INVALID);
        T_CHECK_EQ(core_transient_set_speed(tr, 2.0 * wn, NULL), CORE_OK);
        T_CHECK_EQ(core_transient_advance(tr, 1, NULL, NULL), CORE_E_INVALID); /* restart first */
        T_CHECK_EQ(core_transient_run(tr, NULL, NULL, NULL), CORE_OK);
        /* 60 revolutions at s = 2 are 0.69 s = 3.8 time constants: not settled; run 230 */
        core_transient_destroy(tr);
        tr = NULL;
        p.revolutions = 230;
        T_CHECK_EQ(core_transient_create(m, NULL, &p, &tr, NULL), CORE_OK);
    }
    if (tr) {
        T_CHECK_EQ(core_transient_set_speed(tr, 2.0 * wn, NULL), CORE_OK);
        T_CHECK_EQ(core_transient_run(tr, NULL, NULL, NULL), CORE_OK);
        double r1 = core_transient_result_get(tr)->radius_max;
        T_CHECK_REL(r1 / e, 1.332860, 1e-4);
        /* continuation: start from the final state at the same speed; stays on the orbit */
        double q[8], v[8];
        core_transient_state(tr, q, v);
        core_transient_destroy(tr);
        tr = NULL;
        p.omega = 2.0 * wn;
        p.revolutions = 5;
        p.summary_revolutions = 5;
        p.initial = CORE_TRANSIENT_GIVEN;
        p.q0 = q;
        p.v0 = v;
        T_CHECK_EQ(core_transient_create(m, NULL, &p, &tr, NULL), CORE_OK);
        if (tr) {
            T_CHECK_EQ(core_transient_run(tr, NULL, NULL, NULL), CORE_OK);
            /* the free transient left after 230 revolutions is a few 1e-6 of the orbit */
            T_CHECK_REL(core_transient_result_get(tr)->radius_min, r1, 1e-5);
            T_CHECK_REL(core_transient_result_get(tr)->radius_max, r1, 1e-5);
        }
    }
    core_transient_destroy(tr);
    core_model_destroy(m);
}

/* Energy balance of an undamped, contact-free run (issue 5): 1/2 k |q|^2 + 1/2 m |q'|^2 is
 * conserved to the integrator's tolerance. */
T_TEST(transient_energy_undamped)
{
    jeff j;
    jeff_init(&j, 0.0, 0.0, 1.0, 0.0, 0.0);
    core_model *m = NULL;
    core_transient *tr = NULL;
    T_CHECK_EQ(core_model_create(&j.u, &m, NULL), CORE_OK);
    if (!m)
        return;
    double q0[8] = {1.385e-4, -0.42e-4, 0, 0, 0, 0, 0, 0};
    double v0[8] = {0.0123, 0.0317, 0, 0, 0, 0, 0, 0};
    core_transient_params p;
    core_transient_params_default(&p);
    p.omega = 157.3;
    p.revolutions = 50;
    /* DP5 is not symplectic: the energy error grows ~ steps x tolerance; tight tolerances */
    p.rtol = 1e-10;
    p.atol_disp = 1e-17;
    p.initial = CORE_TRANSIENT_GIVEN;
    p.q0 = q0;
    p.v0 = v0;
    T_CHECK_EQ(core_transient_create(m, NULL, &p, &tr, NULL), CORE_OK);
    if (tr) {
        T_CHECK_EQ(core_transient_run(tr, NULL, NULL, NULL), CORE_OK);
        double q[8], v[8];
        core_transient_state(tr, q, v);
        double e0 =
            0.5 * JK * (q0[0] * q0[0] + q0[1] * q0[1]) + 0.5 * JM * (v0[0] * v0[0] + v0[1] * v0[1]);
        double e1 = 0.5 * JK * (q[0] * q[0] + q[1] * q[1]) + 0.5 * JM * (v[0] * v[0] + v[1] * v[1]);
        T_CHECK_REL(e1, e0, 1e-7);
        /* the closed-form free vibration x = x0 cos(wn t) + v0 / wn sin(wn t) */
        double wn = sqrt(JK / JM), t = core_transient_result_get(tr)->t;
        T_CHECK_ABS(q[0], q0[0] * cos(wn * t) + v0[0] / wn * sin(wn * t), 1e-6 * 1.385e-4);
    }
    core_transient_destroy(tr);
    core_model_destroy(m);
}

/* Issue 16 item 1: the stator eccentricity u_ie loads the rotor in a time simulation as in
 * core_static_solve, for both pull models (B eq 13: f = K_M (q_hub + u_ie) when linear). A
 * point pull at the disk (h = l = 0, dR = 20 mm, kR = 0.3 k, kT = 0.1 kR) with u_ie = (2, -1)
 * mm and zeta 0.2: after 60 revolutions the free transient is below 1e-9 of the offset, so
 * the mean of the time series over whole revolutions (the unbalance orbit averages out
 * exactly for the linear pull; none for the nonlinear one, whose orbit would shift the mean
 * by its own rectification) is the static solution. The linear one is also checked against
 * its closed form (k - K_M) q = K_M u_ie. */
static void pull_mean_case(core_ump_model model, double e)
{
    jeff j;
    double kr = 0.3 * JK, kt = 0.1 * kr, kp = JK - kr, c = 2 * 0.2 * sqrt(kp * JM);
    jeff_init(&j, c, e, 1.0, 0.0, 0.0);
    jeff_pull(&j, model, 0.02, kr, kt);
    j.u.generator.stator_ecc_x = 2e-3;
    j.u.generator.stator_ecc_y = -1e-3;
    core_model *m = NULL;
    core_transient *tr = NULL;
    core_static_ws *ws = NULL;
    core_static_result *sr = NULL;
    T_CHECK_EQ(core_model_create(&j.u, &m, NULL), CORE_OK);
    if (!m)
        return;
    ws = core_static_ws_create(m, NULL);
    sr = core_static_result_create(m, 1, NULL);
    double w = 0.6 * sqrt(kp / JM);
    T_CHECK_EQ(core_static_solve(m, w, NULL, NULL, ws, NULL, NULL, sr, NULL), CORE_OK);
    T_CHECK_EQ(sr->found, 1);
    double qs[2] = {sr->q[core_dof(0, CORE_DOF_X)], sr->q[core_dof(0, CORE_DOF_Y)]};
    if (model == CORE_UMP_LINEAR) {
        /* [[kp, -kt], [kt, kp]] q = [[kr, kt], [-kt, kr]] u_ie */
        double ux = 2e-3, uy = -1e-3, bx = kr * ux + kt * uy, by = -kt * ux + kr * uy;
        double det = kp * kp + kt * kt;
        T_CHECK_REL(qs[0], (kp * bx + kt * by) / det, 1e-12);
        T_CHECK_REL(qs[1], (-kt * bx + kp * by) / det, 1e-12);
    }
    core_transient_params p;
    core_transient_params_default(&p);
    p.omega = w;
    p.revolutions = 60;
    size_t dofs[2] = {core_dof(0, CORE_DOF_X), core_dof(0, CORE_DOF_Y)};
    p.n_out = 2;
    p.out_dofs = dofs;
    p.n_samples = 201; /* 200 intervals over 10 revolutions: the mean of the first 200 points of
                          a synchronous orbit is exactly its centre */
    p.series_revolutions = 10;
    T_CHECK_EQ(core_transient_create(m, NULL, &p, &tr, NULL), CORE_OK);
    if (tr && core_transient_run(tr, NULL, NULL, NULL) == CORE_OK) {
        const core_transient_result *r = core_transient_result_get(tr);
        T_CHECK_EQ(r->n_samples, 201);
        double mx = 0, my = 0;
        for (size_t k = 0; k + 1 < r->n_samples; k++) {
            mx += r->sample_q[2 * k];
            my += r->sample_q[2 * k + 1];
        }
        mx /= (double)(r->n_samples - 1);
        my /= (double)(r->n_samples - 1);
        double qn = hypot(qs[0], qs[1]);
        T_CHECK(hypot(mx - qs[0], my - qs[1]) < 1e-6 * qn);
        printf("note pull %s mean (%.9g, %.9g) mm static (%.9g, %.9g) mm\n",
               model == CORE_UMP_LINEAR ? "linear" : "nonlinear", 1e3 * mx, 1e3 * my, 1e3 * qs[0],
               1e3 * qs[1]);
    } else {
        T_CHECK(0);
    }
    core_transient_destroy(tr);
    core_static_result_destroy(sr);
    core_static_ws_destroy(ws);
    core_model_destroy(m);
}

T_TEST(transient_pull_mean_is_static_linear)
{
    pull_mean_case(CORE_UMP_LINEAR, 37.5e-6);
}

T_TEST(transient_pull_mean_is_static_nonlinear)
{
    pull_mean_case(CORE_UMP_NONLINEAR, 0.0);
}
