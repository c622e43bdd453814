/* tests/core/test_unbalance.c — steady-state unbalance response (core/unbalance.c), MODEL §4,
 * docs/benchmarks.md §2.3 and §3.1. */
#include <complex.h>
#include <lapacke.h>
#include <math.h>
#include <pthread.h>
#include <stdlib.h>
#include <string.h>

#include "core/fe.h"
#include "core/mem.h"
#include "core/unbalance.h"
#include "tests/t.h"

static const double PI = 3.14159265358979323846;

/* docs/benchmarks.md §3.1 Jeffcott rotor: L = 0.6 m, d = 0.02 m, massless shaft of 2 E-B elements,
 * 5 kg disk at midspan, supports k_b each (k_eff = [1/k + 1/(2 k_b)]^-1 with k = 48 E I/L^3),
 * and a damper c = 2 zeta sqrt(k_eff m) at the disk as a bearing with k = 0. */
typedef struct jeffcott {
    core_section s;
    core_rigid_body disk;
    core_bearing br[3];
    core_unit u;
    double k_eff, wn, e;
} jeffcott;

static void jeffcott_init(jeffcott *j, double zeta)
{
    const double L = 0.6, d = 0.02, E = 2.11e11, kb = 2.385e7, m = 5.0;
    memset(j, 0, sizeof *j);
    core_section s = {L, d, 0.0, E, 8.12e10, 0.0, 2};
    j->s = s;
    double Iw = PI * pow(d, 4) / 64.0, k = 48.0 * E * Iw / (L * L * L);
    j->k_eff = 1.0 / (1.0 / k + 1.0 / (2.0 * kb));
    j->wn = sqrt(j->k_eff / m);
    j->e = 1.7e-5;
    strcpy(j->disk.name, "disk");
    j->disk.z = L / 2;
    j->disk.mass = m;
    j->disk.jp = 0.0123; /* irrelevant at midspan (docs/benchmarks.md §3.1) */
    j->disk.jt = 0.0071;
    j->disk.unb_eccentricity = j->e;
    strcpy(j->br[0].name, "left");
    j->br[0].coef.k[0][0] = j->br[0].coef.k[1][1] = kb;
    strcpy(j->br[1].name, "right");
    j->br[1].z = L;
    j->br[1].coef.k[0][0] = j->br[1].coef.k[1][1] = kb;
    strcpy(j->br[2].name, "damper");
    j->br[2].z = L / 2;
    j->br[2].coef.c[0][0] = j->br[2].coef.c[1][1] = 2.0 * zeta * sqrt(j->k_eff * m);
    j->u.theory = CORE_THEORY_EULER_BERNOULLI;
    j->u.sections = &j->s;
    j->u.n_sections = 1;
    j->u.bodies = &j->disk;
    j->u.n_bodies = 1;
    j->u.bearings = j->br;
    j->u.n_bearings = 3;
}

T_TEST(unbalance_jeffcott_table)
{
    jeffcott j;
    jeffcott_init(&j, 0.02);
    core_model *m = NULL;
    core_err err;
    core_err_clear(&err);
    T_CHECK_EQ(core_model_create(&j.u, &m, &err), CORE_OK);
    if (!m)
        return;
    /* docs/benchmarks.md §3.1 table: s, |r|/e, phase lag (deg). */
    const double tab[3][3] = {
        {0.5, 0.333215, 1.5275}, {1.0, 25.0, 90.0}, {2.0, 1.332860, 178.4725}};
    double w[3];
    for (int i = 0; i < 3; i++)
        w[i] = tab[i][0] * j.wn;
    core_unbalance *ub = NULL;
    T_CHECK_EQ(core_unbalance_create(m, w, 3, &ub, &err), CORE_OK);
    if (!ub) {
        core_model_destroy(m);
        return;
    }
    T_CHECK_EQ(core_unbalance_run_range(ub, 0, 3, NULL, NULL, &err), CORE_OK);
    T_CHECK_EQ(core_unbalance_n_speeds(ub), 3);
    size_t node = core_model_body_node(m, 0);
    for (int i = 0; i < 3; i++) {
        double s = tab[i][0], zeta = 0.02;
        double complex X = core_unbalance_q(ub, i, core_dof(node, CORE_DOF_X));
        double complex Y = core_unbalance_q(ub, i, core_dof(node, CORE_DOF_Y));
        /* Closed form s^2 / sqrt((1-s^2)^2 + (2 zeta s)^2) and the table's 6 digits. */
        double ratio = s * s / sqrt((1 - s * s) * (1 - s * s) + (2 * zeta * s) * (2 * zeta * s));
        T_CHECK_REL(cabs(X) / j.e, ratio, 1e-9);
        T_CHECK_ABS(cabs(X) / j.e, tab[i][1], 5e-7 * (i == 1 ? 10 : 1));
        /* x(t) = A cos(w t + phi): a lag is a negative phase (docs/API.md). */
        double lag = -carg(X) * 180.0 / PI;
        T_CHECK_ABS(lag, atan2(2 * zeta * s, 1 - s * s) * 180.0 / PI, 1e-7);
        T_CHECK_ABS(lag, tab[i][2], 5e-5);
        /* The unbalance whirls forward: Y = -i X, a circular forward orbit. */
        double major, minor;
        int dir;
        core_orbit_axes(X, Y, &major, &minor, &dir);
        T_CHECK_REL(major, cabs(X), 1e-9);
        T_CHECK_REL(minor, cabs(X), 1e-9);
        T_CHECK_EQ(dir, 1);
        /* No tilt at midspan. */
        T_CHECK_ABS(cabs(core_unbalance_q(ub, i, core_dof(node, CORE_DOF_RX))), 0.0,
                    1e-9 * cabs(X));
        /* The supports carry the shaft's elastic force k_eff X (massless shaft); the damper
         * carries i w c X. */
        double complex f0x, f0y, f1x, f1y, fdx, fdy;
        core_unbalance_bearing_force(ub, i, 0, &f0x, &f0y);
        core_unbalance_bearing_force(ub, i, 1, &f1x, &f1y);
        core_unbalance_bearing_force(ub, i, 2, &fdx, &fdy);
        T_CHECK_REL(cabs(f0x + f1x - j.k_eff * X), 0.0, 1e-9 * j.k_eff * cabs(X));
        T_CHECK_REL(cabs(fdx - I * w[i] * j.br[2].coef.c[0][0] * X), 0.0, 1e-12 * cabs(fdx));
        T_CHECK_REL(cabs(f0y + f1y - j.k_eff * Y), 0.0, 1e-9 * j.k_eff * cabs(X));
    }
    T_CHECK_REL(core_unbalance_omega(ub, 2), w[2], 0);
    core_unbalance_destroy(ub);
    core_model_destroy(m);
}

/* A model with gyroscopics, unbalance on two bodies with phases, anisotropic cross-coupled
 * damped bearings, Rayleigh damping and a linear pull with kT. */
static core_model *rich_model(void)
{
    static const core_section secs[2] = {{0.83, 0.21, 0.06, 2.05e11, 7.9e10, 7850.0, 2},
                                         {1.17, 0.17, 0.0, 2.05e11, 7.9e10, 7850.0, 3}};
    core_rigid_body rb[2];
    memset(rb, 0, sizeof rb);
    strcpy(rb[0].name, "generator");
    rb[0].z = 0.61;
    rb[0].mass = 412.0;
    rb[0].jp = 38.5;
    rb[0].jt = 21.3;
    rb[0].unb_eccentricity = 2.1e-4;
    rb[0].unb_phase = 0.37;
    strcpy(rb[1].name, "runner");
    rb[1].z = 2.0;
    rb[1].mass = 233.0;
    rb[1].jp = 17.9;
    rb[1].jt = 11.2;
    rb[1].unb_eccentricity = 1.3e-4;
    rb[1].unb_phase = -2.2;
    core_bearing br[2];
    memset(br, 0, sizeof br);
    strcpy(br[0].name, "upper");
    br[0].coef.k[0][0] = 3.7e8;
    br[0].coef.k[0][1] = 0.9e8;
    br[0].coef.k[1][0] = -1.4e8;
    br[0].coef.k[1][1] = 2.2e8;
    br[0].coef.c[0][0] = 4.1e5;
    br[0].coef.c[0][1] = 0.3e5;
    br[0].coef.c[1][0] = 0.7e5;
    br[0].coef.c[1][1] = 2.9e5;
    strcpy(br[1].name, "lower");
    br[1].z = 1.45;
    br[1].coef.k[0][0] = 5.3e8;
    br[1].coef.k[1][1] = 6.1e8;
    br[1].coef.k[0][1] = 0.4e8;
    br[1].coef.c[0][0] = 1.2e5;
    br[1].coef.c[1][1] = 1.6e5;
    core_unit u;
    memset(&u, 0, sizeof u);
    u.sections = secs;
    u.n_sections = 2;
    u.bodies = rb;
    u.n_bodies = 2;
    u.bearings = br;
    u.n_bearings = 2;
    u.damping_mass = 0.21;
    u.damping_stiffness = 1.7e-5;
    u.has_generator = 1;
    u.generator.hub_z = 0.61;
    u.generator.model = CORE_UMP_LINEAR;
    u.generator.k_radial = 4.4e7;
    u.generator.k_tangential = 0.8e7;
    u.generator.rim_height = 0.9;
    u.generator.rim_offset = 0.15;
    u.generator.air_gap = 0.012;
    core_model *m = NULL;
    if (core_model_create(&u, &m, NULL) != CORE_OK)
        return NULL;
    return m; /* the unit above goes out of scope: the model holds its own copy */
}

T_TEST(unbalance_real_form_matches_complex)
{
    /* With x = a cos wt - b sin wt (= Re((a + i b) e^{iwt})) and f = Fc cos wt + Fs sin wt
     * (F = Fc - i Fs, f = Re(F e^{iwt})), M x'' + D x' + K x = f, D = C + w G, gives
     *   cos: (K - w^2 M) a - w D b = Fc,   sin: w D a + (K - w^2 M) b = -Fs,
     * i.e. [[K - w^2 M, -w D], [w D, K - w^2 M]] [a; b] = [Re F; Im F] (thesis B 18-19). */
    core_model *m = rich_model();
    T_CHECK(m != NULL);
    if (!m)
        return;
    size_t n = core_model_n_dof(m), n2 = 2 * n;
    const double w[2] = {57.3, 211.9};
    core_unbalance *ub = NULL;
    T_CHECK_EQ(core_unbalance_create(m, w, 2, &ub, NULL), CORE_OK);
    T_CHECK_EQ(core_unbalance_run_range(ub, 0, 2, NULL, NULL, NULL), CORE_OK);
    double *Mm = malloc(4 * n * n * sizeof *Mm), *A = malloc(n2 * n2 * sizeof *A);
    double *rhs = malloc(n2 * sizeof *rhs);
    double complex *F = malloc(n * sizeof *F);
    lapack_int *ipiv = malloc(n2 * sizeof *ipiv);
    double *C = Mm + n * n, *G = Mm + 2 * n * n, *K = Mm + 3 * n * n;
    for (int s = 0; s < 2 && ub; s++) {
        T_CHECK_EQ(core_model_assemble(m, w[s], Mm, C, G, K, NULL), CORE_OK);
        for (size_t c = 0; c < n; c++)
            for (size_t r = 0; r < n; r++) {
                double kd = K[r + c * n] - w[s] * w[s] * Mm[r + c * n];
                double wd = w[s] * (C[r + c * n] + w[s] * G[r + c * n]);
                A[r + c * n2] = kd;
                A[(r + n) + (c + n) * n2] = kd;
                A[r + (c + n) * n2] = -wd;
                A[(r + n) + c * n2] = wd;
            }
        core_model_unbalance_force(m, w[s], F);
        for (size_t r = 0; r < n; r++) {
            rhs[r] = creal(F[r]);
            rhs[r + n] = cimag(F[r]);
        }
        T_CHECK_EQ(LAPACKE_dgesv(LAPACK_COL_MAJOR, (int)n2, 1, A, (int)n2, ipiv, rhs, (int)n2), 0);
        double big = 0.0, diff = 0.0;
        for (size_t r = 0; r < n; r++) {
            double complex q = core_unbalance_q(ub, s, r);
            big = fmax(big, cabs(q));
            diff = fmax(diff, cabs(q - (rhs[r] + I * rhs[r + n])));
        }
        T_CHECK(big > 0.0);
        T_CHECK_ABS(diff, 0.0, 1e-10 * big);
    }
    free(ipiv);
    free(F);
    free(rhs);
    free(A);
    free(Mm);
    core_unbalance_destroy(ub);
    core_model_destroy(m);
}

T_TEST(unbalance_ranges_and_cancel)
{
    /* Split ranges give bit-identical results to one run; cancel stops at a step. */
    core_model *m = rich_model();
    if (!m)
        return;
    const double w[5] = {10.5, 40.25, 77.0, 130.0, 190.75};
    core_unbalance *a = NULL, *b = NULL;
    T_CHECK_EQ(core_unbalance_create(m, w, 5, &a, NULL), CORE_OK);
    T_CHECK_EQ(core_unbalance_create(m, w, 5, &b, NULL), CORE_OK);
    if (!a || !b) {
        core_unbalance_destroy(a);
        core_unbalance_destroy(b);
        core_model_destroy(m);
        return;
    }
    T_CHECK_EQ(core_unbalance_run_range(a, 0, 5, NULL, NULL, NULL), CORE_OK);
    T_CHECK_EQ(core_unbalance_run_range(b, 3, 5, NULL, NULL, NULL), CORE_OK);
    T_CHECK_EQ(core_unbalance_run_range(b, 0, 3, NULL, NULL, NULL), CORE_OK);
    T_CHECK_EQ(core_unbalance_run_range(b, 2, 2, NULL, NULL, NULL), CORE_OK);
    int same = 1;
    for (size_t s = 0; s < 5; s++)
        for (size_t d = 0; d < core_model_n_dof(m); d++) {
            double complex p = core_unbalance_q(a, s, d), q = core_unbalance_q(b, s, d);
            same &= memcmp(&p, &q, sizeof p) == 0;
        }
    T_CHECK(same);
    core_err err;
    core_err_clear(&err);
    T_CHECK_EQ(core_unbalance_run_range(a, 4, 6, NULL, NULL, &err), CORE_E_DIM);
    T_CHECK_EQ(core_unbalance_run_range(a, 3, 2, NULL, NULL, NULL), CORE_E_DIM);
    T_CHECK(isnan(creal(core_unbalance_q(a, 5, 0))));
    T_CHECK(isnan(core_unbalance_omega(a, 5)));
    core_unbalance_destroy(b);
    core_unbalance_destroy(a);
    core_model_destroy(m);
}

static int cancel_after_two(void *ctx, double fraction)
{
    int *calls = ctx;
    (*calls)++;
    T_CHECK(fraction > 0.0 && fraction <= 1.0);
    return *calls >= 2;
}

T_TEST(unbalance_cancel_and_errors)
{
    core_model *m = rich_model();
    if (!m)
        return;
    const double w[4] = {10.0, 20.0, 30.0, 40.0};
    core_unbalance *ub = NULL;
    T_CHECK_EQ(core_unbalance_create(m, w, 4, &ub, NULL), CORE_OK);
    if (ub) {
        int calls = 0;
        T_CHECK_EQ(core_unbalance_run_range(ub, 0, 4, cancel_after_two, &calls, NULL),
                   CORE_E_CANCELLED);
        T_CHECK_EQ(calls, 2);
    }
    core_unbalance_destroy(ub);
    const double bad[2] = {10.0, NAN};
    ub = NULL;
    core_err err;
    core_err_clear(&err);
    T_CHECK_EQ(core_unbalance_create(m, bad, 2, &ub, &err), CORE_E_INVALID);
    T_CHECK(ub == NULL);
    T_CHECK_STR(err.where, "omegas");
    /* Out of memory at each allocation of create and of run_range. */
    int ok = 0;
    for (long n = 1; n < 40 && !ok; n++) {
        ub = NULL;
        core_fault_arm(n);
        core_code rc = core_unbalance_create(m, w, 4, &ub, NULL);
        if (rc == CORE_OK)
            rc = core_unbalance_run_range(ub, 1, 3, NULL, NULL, NULL);
        int hit = core_fault_hit();
        core_fault_arm(0);
        if (hit) {
            T_CHECK_EQ(rc, CORE_E_NOMEM);
        } else {
            T_CHECK_EQ(rc, CORE_OK);
            ok = 1;
        }
        core_unbalance_destroy(ub);
    }
    T_CHECK(ok);
    core_model_destroy(m);
}

T_TEST(unbalance_singular_at_undamped_resonance)
{
    /* A free-free Euler-Bernoulli element without bearings at w = 0: the dynamic stiffness is
     * K alone, which has the rigid-body modes (rank 2 per plane). */
    core_section s = {0.5, 0.1, 0.0, 2.0e11, 8.0e10, 7800.0, 1};
    core_unit u;
    memset(&u, 0, sizeof u);
    u.theory = CORE_THEORY_EULER_BERNOULLI;
    u.sections = &s;
    u.n_sections = 1;
    core_model *m = NULL;
    T_CHECK_EQ(core_model_create(&u, &m, NULL), CORE_OK);
    if (!m)
        return;
    const double w[1] = {0.0};
    core_unbalance *ub = NULL;
    T_CHECK_EQ(core_unbalance_create(m, w, 1, &ub, NULL), CORE_OK);
    core_err err;
    core_err_clear(&err);
    if (ub)
        T_CHECK_EQ(core_unbalance_run_range(ub, 0, 1, NULL, NULL, &err), CORE_E_SINGULAR);
    T_CHECK(isnan(creal(core_unbalance_q(ub, 0, 0))));
    core_unbalance_destroy(ub);
    core_model_destroy(m);
}

/* docs/benchmarks.md §2.3 (Friswell et al. 2010 Ex. 6.3.1), hollow rigid disks (50 mm bore). */
static void hollow_disk(core_rigid_body *b, const char *name, double z, double od)
{
    const double rho = 7810.0, w = 0.07, id = 0.05;
    memset(b, 0, sizeof *b);
    strcpy(b->name, name);
    b->z = z;
    b->mass = rho * PI * w * (od * od - id * id) / 4.0;
    b->jp = b->mass * (od * od + id * id) / 8.0;
    b->jt = b->jp / 2.0 + b->mass * w * w / 12.0;
}

T_TEST(unbalance_friswell_6_3_1)
{
    core_section s = {1.5, 0.05, 0.0, 2.11e11, 8.11e10, 7810.0, 6};
    core_rigid_body rb[2];
    hollow_disk(&rb[0], "disk 1", 0.5, 0.28);
    hollow_disk(&rb[1], "disk 2", 1.0, 0.35);
    /* docs/benchmarks.md §2.1 masses, as a check of the disk formulas. */
    T_CHECK_ABS(rb[0].mass, 32.5897, 1e-4);
    T_CHECK_ABS(rb[1].jt, 0.42358, 1e-5);
    rb[0].unb_eccentricity = 0.001 / rb[0].mass; /* m e = 0.001 kg m */
    core_bearing br[2];
    memset(br, 0, sizeof br);
    for (int i = 0; i < 2; i++) {
        br[i].z = 1.5 * i;
        br[i].coef.k[0][0] = 1.0e6;
        br[i].coef.k[1][1] = 0.8e6;
        br[i].coef.c[0][0] = br[i].coef.c[1][1] = 100.0;
    }
    core_unit u;
    memset(&u, 0, sizeof u);
    u.theory = CORE_THEORY_TIMOSHENKO;
    u.sections = &s;
    u.n_sections = 1;
    u.bodies = rb;
    u.n_bodies = 2;
    u.bearings = br;
    u.n_bearings = 2;
    core_model *m = NULL;
    T_CHECK_EQ(core_model_create(&u, &m, NULL), CORE_OK);
    if (!m)
        return;
    T_CHECK_EQ(core_model_n_nodes(m), 7);
    /* [R] amplitudes (0-peak, um): rpm, disk 1 x, y, disk 2 x, y. */
    const double tab[5][5] = {{500, 5.856, 6.789, 5.302, 6.172},
                              {1000, 28.30, 22.95, 32.70, 27.78},
                              {2000, 2.330, 10.33, 20.65, 25.68},
                              {3000, 81.10, 63.77, 36.11, 24.58},
                              {4000, 33.50, 31.00, 5.464, 3.974}};
    double w[5];
    for (int i = 0; i < 5; i++)
        w[i] = tab[i][0] * 2.0 * PI / 60.0;
    core_unbalance *ub = NULL;
    T_CHECK_EQ(core_unbalance_create(m, w, 5, &ub, NULL), CORE_OK);
    if (ub)
        T_CHECK_EQ(core_unbalance_run_range(ub, 0, 5, NULL, NULL, NULL), CORE_OK);
    for (int i = 0; i < 5 && ub; i++) {
        for (int dk = 0; dk < 2; dk++) {
            size_t node = core_model_body_node(m, (size_t)dk);
            T_CHECK_EQ(node, 2 + 2 * (size_t)dk);
            double ax = cabs(core_unbalance_q(ub, i, core_dof(node, CORE_DOF_X))) * 1e6;
            double ay = cabs(core_unbalance_q(ub, i, core_dof(node, CORE_DOF_Y))) * 1e6;
            T_CHECK_REL(ax, tab[i][1 + 2 * dk], 5e-4); /* brief: 2e-3; 4-5 digits printed */
            T_CHECK_REL(ay, tab[i][2 + 2 * dk], 5e-4);
        }
        /* Bearing force = K_b u + C_b u' at the bearing node. */
        double complex fx, fy;
        core_unbalance_bearing_force(ub, i, 1, &fx, &fy);
        double complex ux = core_unbalance_q(ub, i, core_dof(6, CORE_DOF_X));
        double complex uy = core_unbalance_q(ub, i, core_dof(6, CORE_DOF_Y));
        T_CHECK_ABS(cabs(fx - (1.0e6 + I * w[i] * 100.0) * ux), 0.0, 1e-12 * cabs(fx));
        T_CHECK_ABS(cabs(fy - (0.8e6 + I * w[i] * 100.0) * uy), 0.0, 1e-12 * cabs(fy));
    }
    core_unbalance_destroy(ub);
    core_model_destroy(m);
}

/* Semi-axes by sampling the orbit densely (independent of the circular decomposition). */
static void sample_axes(double complex X, double complex Y, double *rmax, double *rmin)
{
    *rmax = 0.0;
    *rmin = INFINITY;
    for (int k = 0; k < 200000; k++) {
        double t = 2.0 * PI * k / 200000.0;
        double complex e = cexp(I * t);
        double r = hypot(creal(X * e), creal(Y * e));
        *rmax = fmax(*rmax, r);
        *rmin = fmin(*rmin, r);
    }
}

T_TEST(unbalance_orbit_axes)
{
    double major, minor;
    int dir;
    /* Circle x = cos wt, y = sin wt: forward (x toward y). */
    core_orbit_axes(1.0, -I, &major, &minor, &dir);
    T_CHECK_REL(major, 1.0, 1e-15);
    T_CHECK_REL(minor, 1.0, 1e-15);
    T_CHECK_EQ(dir, 1);
    core_orbit_axes(1.0, I, &major, &minor, &dir);
    T_CHECK_EQ(dir, -1);
    /* Line x = y = cos wt: semi-axis sqrt 2, no minor axis. */
    core_orbit_axes(1.0, 1.0, &major, &minor, &dir);
    T_CHECK_REL(major, sqrt(2.0), 1e-15);
    T_CHECK_ABS(minor, 0.0, 1e-15);
    T_CHECK_EQ(dir, 0);
    core_orbit_axes(0.0, 0.0, &major, &minor, &dir);
    T_CHECK_EQ(major == 0.0 && minor == 0.0 && dir == 0, 1);
    /* A tilted ellipse against dense sampling; sense from -Im(conj(X) Y) (MODEL §3). */
    double complex X = 2.3 * cexp(0.4 * I), Y = 0.9 * cexp(-1.9 * I);
    double rmax, rmin;
    sample_axes(X, Y, &rmax, &rmin);
    core_orbit_axes(X, Y, &major, &minor, &dir);
    T_CHECK_REL(major, rmax, 1e-9);
    T_CHECK_REL(minor, rmin, 1e-6);
    T_CHECK_EQ(dir, -cimag(conj(X) * Y) > 0 ? 1 : -1);
}

typedef struct range_job {
    core_unbalance *ub;
    size_t i0, i1;
    core_code rc;
} range_job;

static void *run_job(void *arg)
{
    range_job *j = arg;
    j->rc = core_unbalance_run_range(j->ub, j->i0, j->i1, NULL, NULL, NULL);
    return NULL;
}

T_TEST(unbalance_tsan_disjoint_ranges_concurrently)
{
    /* Two threads on disjoint ranges of one object give bit-identical results to a serial
     * run (each call has its own scratch; the model is read-only). */
    core_model *m = rich_model();
    if (!m)
        return;
    const double w[6] = {5.5, 33.0, 61.25, 97.0, 150.5, 201.0};
    core_unbalance *a = NULL, *b = NULL;
    T_CHECK_EQ(core_unbalance_create(m, w, 6, &a, NULL), CORE_OK);
    T_CHECK_EQ(core_unbalance_create(m, w, 6, &b, NULL), CORE_OK);
    if (a && b) {
        T_CHECK_EQ(core_unbalance_run_range(a, 0, 6, NULL, NULL, NULL), CORE_OK);
        range_job jobs[2] = {{b, 0, 3, CORE_E_INTERNAL}, {b, 3, 6, CORE_E_INTERNAL}};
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
        int same = 1;
        for (size_t s = 0; s < 6; s++)
            for (size_t d = 0; d < core_model_n_dof(m); d++) {
                double complex p = core_unbalance_q(a, s, d), q = core_unbalance_q(b, s, d);
                same &= memcmp(&p, &q, sizeof p) == 0;
            }
        T_CHECK(same);
    }
    core_unbalance_destroy(b);
    core_unbalance_destroy(a);
    core_model_destroy(m);
}

/* Export / import of a speed (api/chunk_blob.c moves speeds between processes): a response
 * whose every speed is imported from another's export is bit-identical to it; a speed out of
 * range or another DOF count is refused and writes nothing. */
T_TEST(unbalance_export_import_speed)
{
    core_model *m = rich_model();
    if (!m)
        return;
    const double w[3] = {10.5, 77.0, 190.75};
    size_t n = core_model_n_dof(m);
    core_unbalance *a = NULL, *b = NULL;
    T_CHECK_EQ(core_unbalance_create(m, w, 3, &a, NULL), CORE_OK);
    T_CHECK_EQ(core_unbalance_create(m, w, 3, &b, NULL), CORE_OK);
    if (a && b && core_unbalance_run_range(a, 0, 3, NULL, NULL, NULL) == CORE_OK) {
        core_err err;
        core_err_clear(&err);
        T_CHECK(core_unbalance_export_speed(a, 3) == NULL);
        const double complex *q0 = core_unbalance_export_speed(a, 0);
        T_CHECK_EQ(core_unbalance_import_speed(b, 3, q0, n, &err), CORE_E_DIM);
        T_CHECK_EQ(core_unbalance_import_speed(b, 0, q0, n - 1, NULL), CORE_E_DIM);
        T_CHECK_EQ(creal(core_unbalance_q(b, 0, 0)), 0.0); /* untouched: zeroed at creation */
        for (size_t s = 0; s < 3; s++)
            T_CHECK_EQ(
                core_unbalance_import_speed(b, s, core_unbalance_export_speed(a, s), n, NULL),
                CORE_OK);
        int same = 1, nonzero = 0;
        for (size_t s = 0; s < 3; s++)
            for (size_t d = 0; d < n; d++) {
                double complex p = core_unbalance_q(a, s, d), q = core_unbalance_q(b, s, d);
                same &= memcmp(&p, &q, sizeof p) == 0;
                nonzero |= cabs(p) > 0;
            }
        T_CHECK(same && nonzero);
    }
    core_unbalance_destroy(b);
    core_unbalance_destroy(a);
    core_model_destroy(m);
}
