/* core/transient.c — nonlinear transient at constant speed (see core/transient.h). */
#include "core/transient.h"

#include <cblas.h>
#include <complex.h>
#include <lapacke.h>
#include <limits.h>
#include <math.h>
#include <string.h>

#include "core/const.h"
#include "core/contact.h"
#include "core/mem.h"
#include "core/ode.h"
#include "core/static.h"
#include "core/ump_nl.h"

/* Number of interior dense-output points per step at which summary extrema are sampled;
 * DOP853's steps are ~4 times longer than Dormand-Prince 5(4)'s at the same tolerance, so it
 * samples 4 times as many in the summary window, keeping the sampling density. */
enum { SUMMARY_INTERIOR = 3, SUMMARY_INTERIOR_853 = 15 };

/* Up to this size the right-hand side's [M^-1 K, M^-1 (C + omega G)] [q; v] is one plain
 * loop (the compiler vectorises it; a BLAS call costs more than the 2 nr^2 flops here). */
enum { SMALL_MATVEC = 32 };

struct core_transient {
    const core_model *model;
    core_transient_params p;
    size_t n, nr, n_out;
    size_t *out_dofs;     /* n_out */
    size_t *master;       /* nr: full DOF of each reduced coordinate (master rows of T = I) */
    double *T;            /* n x nr */
    double *Ak, *Ac;      /* nr x nr: M^-1 K, M^-1 (C + omega G); Ac = Ak + nr^2 (one block, so
                             [Ak Ac] is nr x 2 nr column-major and multiplies y = [q; v]) */
    double *uc, *us, *uT; /* nr: M^-1 T^T Re F, M^-1 T^T Im F, M^-1 T^T f_T */
    int has_turb, contact_on;
    size_t tix, tiy; /* when the turbine x, y are reduced coordinates (rows of T = unit rows):
                        their indices, else nr (then the rows tx, ty are used) */
    core_contact ct;
    double *tx, *ty, *px, *py; /* nr: turbine x, y rows of T, M^-1 of them */
    int has_ump;               /* nonlinear pull: the force is evaluated at q_hub + u_ie */
    int has_lin_ump; /* linear pull: K holds -K_M, the constant K_M u_ie is a load (B eq 13) */
    core_ump_nl nl;
    double uie[4];
    double *th, *ph; /* 4 x nr rows of the hub DOFs (th[d * nr + k]), M^-1 th^T (ph[k + d nr]) */
    double *orow;    /* n_out x nr rows of T (orow[j * nr + k]) */
    double *M, *C, *G, *K; /* n x n assembly at the current speed */
    double complex *F;     /* n unbalance amplitudes */
    double *scr;           /* n x nr */
    double *Mr, *W, *B;    /* nr x nr LU of M_r, nr x nr scratch, nr x 9 force patterns */
    lapack_int *ipiv;      /* nr */
    core_reduce *own;      /* condensation of massless DOFs (no reduction given), or NULL */
    core_reduce *rd_band;  /* the given reduction beyond CORE_REDUCE_DENSE_MAX_DOF DOFs (kept:
                              it projects the band-stored matrices at every speed), or NULL */
    size_t tnode, gnode;
    double atol_vel_given; /* par->atol_vel (0: derived from the speed) */
    core_ode *ode;
    double *y0, *ys, *atol; /* 2 nr each */
    double *sec_tmp;        /* cap_sections x (2 n_out + 1) for reordering */
    core_transient_result res;
    size_t sec_count; /* sections seen (ring buffer position) */
    double period, t_end, t_sum, t_ser0, dt_ser;
    size_t next_sample;
    double next_sec;
    size_t sec_k;
    double win_contact, win_backward;
    int prev_contact, started, done, have_radius, have_slip;
    double alpha; /* run-up / run-down: spin acceleration, rad/s^2 (0: constant speed) */
    /* Unbalance phase of the last cos / sin call (the right-hand side rotates from it by the
     * phase increment, see unbalance_cs); have_ref = 0 until the first call of a run. */
    double ph_ref, c_ref, s_ref;
    int have_ref;
};

void core_transient_params_default(core_transient_params *p)
{
    memset(p, 0, sizeof *p);
    p->omega = 0.0;
    p->revolutions = 300.0;
    p->initial = CORE_TRANSIENT_REST;
    p->rtol = 1e-8;
    p->atol_disp = 1e-12;
    p->atol_vel = 0.0;
    p->h_max_rev = 0.25;
    p->slip_scale = -1.0;
    p->events = 1;
    p->summary_revolutions = 20;
    p->max_sections = 200;
    p->max_steps = 50000000;
    p->integrator = CORE_ODE_DOP853;
}

void core_transient_destroy(core_transient *tr)
{
    if (!tr)
        return;
    core_ode_destroy(tr->ode);
    core_free(tr->sec_tmp);
    core_free(tr->res.section);
    core_free(tr->res.section_t);
    core_free(tr->res.sample_whirl);
    core_free(tr->res.sample_slip);
    core_free(tr->res.sample_force);
    core_free(tr->res.sample_radius);
    core_free(tr->res.sample_q);
    core_free(tr->res.sample_t);
    core_free(tr->atol);
    core_free(tr->ys);
    core_free(tr->y0);
    core_free(tr->ipiv);
    core_free(tr->B);
    core_free(tr->W);
    core_free(tr->Mr);
    core_free(tr->scr);
    core_reduce_destroy(tr->own);
    core_free(tr->F);
    core_free(tr->K);
    core_free(tr->G);
    core_free(tr->C);
    core_free(tr->M);
    core_free(tr->orow);
    core_free(tr->ph);
    core_free(tr->th);
    core_free(tr->py);
    core_free(tr->px);
    core_free(tr->ty);
    core_free(tr->tx);
    core_free(tr->uT);
    core_free(tr->us);
    core_free(tr->uc);
    core_free(tr->Ak); /* Ac shares the block */
    core_free(tr->T);
    core_free(tr->master);
    core_free(tr->out_dofs);
    core_free(tr);
}

static int finite_all(const double *a, size_t n)
{
    for (size_t i = 0; i < n; i++)
        if (!isfinite(a[i]))
            return 0;
    return 1;
}

static core_code check_params(const core_transient_params *p, size_t n, core_err *err)
{
    const char *w = "core_transient_create";
    if (!(p->omega > 0) || !isfinite(p->omega))
        return core_err_set(err, CORE_E_INVALID, "speed", "the speed must be positive and finite");
    if (!(p->revolutions > 0) || !isfinite(p->revolutions))
        return core_err_set(err, CORE_E_INVALID, "revolutions",
                            "the duration must be a positive number of revolutions");
    if (p->initial != CORE_TRANSIENT_REST && p->initial != CORE_TRANSIENT_STATIC &&
        p->initial != CORE_TRANSIENT_GIVEN)
        return core_err_set(err, CORE_E_INVALID, "initial", "unknown initial state %d",
                            (int)p->initial);
    if (!(p->rtol > 0) || !(p->rtol < 1) || !(p->atol_disp > 0) || !isfinite(p->atol_disp) ||
        !(p->atol_vel >= 0) || !isfinite(p->atol_vel))
        return core_err_set(err, CORE_E_INVALID, w, "tolerances must be positive and finite");
    if (!(p->h_max_rev > 0) || !isfinite(p->h_max_rev))
        return core_err_set(err, CORE_E_INVALID, w, "h_max_rev must be positive");
    if (!(p->series_revolutions >= 0) || !isfinite(p->series_revolutions) ||
        !isfinite(p->section_phase))
        return core_err_set(err, CORE_E_INVALID, w, "bad output window or section phase");
    if (p->n_out && !p->out_dofs)
        return core_err_set(err, CORE_E_INVALID, w, "out_dofs missing");
    for (size_t j = 0; j < p->n_out; j++)
        if (p->out_dofs[j] >= n)
            return core_err_set(err, CORE_E_DIM, "out_dofs", "output DOF %zu out of range (%zu)",
                                p->out_dofs[j], n);
    if (p->max_steps == 0)
        return core_err_set(err, CORE_E_INVALID, w, "max_steps must be positive");
    if (!(p->omega_end >= 0) || !isfinite(p->omega_end))
        return core_err_set(err, CORE_E_INVALID, "speed_end",
                            "the end speed of a ramp must be positive and finite (0: no ramp)");
    if (p->storage != CORE_EIG_AUTO && p->storage != CORE_EIG_DENSE &&
        p->storage != CORE_EIG_BANDED)
        return core_err_set(err, CORE_E_INVALID, "storage", "unknown storage %d", (int)p->storage);
    if (p->integrator != CORE_ODE_DOPRI5 && p->integrator != CORE_ODE_DOP853)
        return core_err_set(err, CORE_E_INVALID, "integrator", "unknown integrator %d",
                            (int)p->integrator);
    return CORE_OK;
}

/* Ar = T^T A T (A n x n, T n x nr, scratch n x nr). */
static void project(size_t n, size_t nr, const double *T, const double *A, double *Ar, double *s)
{
    cblas_dgemm(CblasColMajor, CblasNoTrans, CblasNoTrans, (int)n, (int)nr, (int)n, 1.0, A, (int)n,
                T, (int)n, 0.0, s, (int)n);
    cblas_dgemm(CblasColMajor, CblasTrans, CblasNoTrans, (int)nr, (int)nr, (int)n, 1.0, T, (int)n,
                s, (int)n, 0.0, Ar, (int)nr);
}

static double dot(size_t n, const double *a, const double *b)
{
    double s = 0.0;
    for (size_t i = 0; i < n; i++)
        s += a[i] * b[i];
    return s;
}

static void axpy(size_t n, double a, const double *x, double *y)
{
    for (size_t i = 0; i < n; i++)
        y[i] += a * x[i];
}

/* Spin omega(t) = omega_0 + alpha t (rad/s) and unbalance phase, its integral (rad). */
static double spin_at(const core_transient *tr, double t)
{
    return tr->p.omega + tr->alpha * t;
}

static double phase_at(const core_transient *tr, double t)
{
    return t * (tr->p.omega + 0.5 * tr->alpha * t);
}

/* The time at which the phase reaches phi >= 0 (the root of alpha t^2 / 2 + omega_0 t = phi
 * in the cancellation-free form; the spin stays positive over a run, so the root is real). */
static double time_of_phase(const core_transient *tr, double phi)
{
    double w0 = tr->p.omega;
    if (tr->alpha == 0.0)
        return phi / w0;
    double d = w0 * w0 + 2.0 * tr->alpha * phi;
    return 2.0 * phi / (w0 + sqrt(d > 0 ? d : 0.0));
}

/* Contact evaluation of the turbine node at displacement (x, yy), velocity (vx, vy) at time t
 * (slip R omega(t)). */
static void turbine_xy(const core_transient *tr,
                       double t,
                       double x,
                       double yy,
                       double vx,
                       double vy,
                       core_contact_force_out *c)
{
    if (tr->contact_on) {
        core_contact_force(&tr->ct, spin_at(tr, t), x, yy, vx, vy, c);
    } else {
        core_contact ct0 = tr->ct;
        ct0.stiffness = 0.0;
        core_contact_force(&ct0, spin_at(tr, t), x, yy, vx, vy, c);
        c->fx = c->fy = c->normal = c->magnitude = 0.0;
        c->in_contact = 0;
    }
}

/* The same at reduced state y. */
static void
turbine_at(const core_transient *tr, double t, const double *y, core_contact_force_out *c)
{
    size_t nr = tr->nr;
    if (tr->tix < nr) {
        turbine_xy(tr, t, y[tr->tix], y[tr->tiy], y[nr + tr->tix], y[nr + tr->tiy], c);
        return;
    }
    double x = dot(nr, tr->tx, y), yy = dot(nr, tr->ty, y);
    double vx = dot(nr, tr->tx, y + nr), vy = dot(nr, tr->ty, y + nr);
    turbine_xy(tr, t, x, yy, vx, vy, c);
}

/* a -= A x for A m x k column-major (ld m), small: rows in blocks of 8 (then 4, then 1)
 * accumulated in registers over all columns (independent chains the compiler pairs into
 * vector operations, instead of one latency-bound sum or a load / store of a per column). */
static void matvec_sub(size_t m, size_t k, const double *A, const double *x, double *a)
{
    size_t i = 0;
    for (; i + 8 <= m; i += 8) {
        double s0 = a[i], s1 = a[i + 1], s2 = a[i + 2], s3 = a[i + 3];
        double s4 = a[i + 4], s5 = a[i + 5], s6 = a[i + 6], s7 = a[i + 7];
        const double *c = A + i;
        for (size_t j = 0; j < k; j++, c += m) {
            double xj = x[j];
            s0 -= c[0] * xj;
            s1 -= c[1] * xj;
            s2 -= c[2] * xj;
            s3 -= c[3] * xj;
            s4 -= c[4] * xj;
            s5 -= c[5] * xj;
            s6 -= c[6] * xj;
            s7 -= c[7] * xj;
        }
        a[i] = s0;
        a[i + 1] = s1;
        a[i + 2] = s2;
        a[i + 3] = s3;
        a[i + 4] = s4;
        a[i + 5] = s5;
        a[i + 6] = s6;
        a[i + 7] = s7;
    }
    for (; i + 4 <= m; i += 4) {
        double s0 = a[i], s1 = a[i + 1], s2 = a[i + 2], s3 = a[i + 3];
        const double *c = A + i;
        for (size_t j = 0; j < k; j++, c += m) {
            double xj = x[j];
            s0 -= c[0] * xj;
            s1 -= c[1] * xj;
            s2 -= c[2] * xj;
            s3 -= c[3] * xj;
        }
        a[i] = s0;
        a[i + 1] = s1;
        a[i + 2] = s2;
        a[i + 3] = s3;
    }
    for (; i < m; i++) {
        double s0 = a[i];
        for (size_t j = 0; j < k; j++)
            s0 -= A[i + j * m] * x[j];
        a[i] = s0;
    }
}

/* Largest phase increment |b| (rad) rotated from the reference instead of a new cos / sin:
 * the series below are then exact to < 3e-17 (first omitted terms b^17 / 17! and
 * b^16 / 16!). */
static const double ROT_MAX = 0.5;

/* cos and sin of the unbalance phase ph. Within ROT_MAX of the last phase evaluated by the
 * library (ph_ref; steps span a fraction of a revolution, so most stages are) the pair is
 * rotated by b = ph - ph_ref (exact: both are close): cos b and sin b from their Taylor series
 * and two products, a few ulps like cos / sin themselves (and far below the rounding of
 * ph = omega t, ~1e-16 |ph|), at a fraction of the cost. */
static void unbalance_cs(core_transient *tr, double ph, double *c, double *s)
{
    double b = ph - tr->ph_ref;
    if (!tr->have_ref || !(fabs(b) <= ROT_MAX)) {
        tr->ph_ref = ph;
        tr->c_ref = *c = cos(ph);
        tr->s_ref = *s = sin(ph);
        tr->have_ref = 1;
        return;
    }
    double b2 = b * b;
    double ps = 1.0 - b2 * (1.0 / 210.0);
    ps = 1.0 - b2 * (1.0 / 156.0) * ps;
    ps = 1.0 - b2 * (1.0 / 110.0) * ps;
    ps = 1.0 - b2 * (1.0 / 72.0) * ps;
    ps = 1.0 - b2 * (1.0 / 42.0) * ps;
    ps = 1.0 - b2 * (1.0 / 20.0) * ps;
    ps = 1.0 - b2 * (1.0 / 6.0) * ps;
    double pc = 1.0 - b2 * (1.0 / 182.0);
    pc = 1.0 - b2 * (1.0 / 132.0) * pc;
    pc = 1.0 - b2 * (1.0 / 90.0) * pc;
    pc = 1.0 - b2 * (1.0 / 56.0) * pc;
    pc = 1.0 - b2 * (1.0 / 30.0) * pc;
    pc = 1.0 - b2 * (1.0 / 12.0) * pc;
    double sb = b * ps, cb = 1.0 - b2 * 0.5 * pc;
    *c = tr->c_ref * cb - tr->s_ref * sb;
    *s = tr->s_ref * cb + tr->c_ref * sb;
}

static core_code rhs(void *ctx, double t, const double *y, double *f, core_err *err)
{
    core_transient *tr = ctx; /* mutable only for the phase reference of unbalance_cs */
    size_t nr = tr->nr;
    const double *q = y, *v = y + nr;
    double *a = f + nr;
    memcpy(f, v, nr * sizeof(double));
    /* Unbalance m e (phi'^2 (cos, sin) - phi'' (-sin, cos)) of phase phi(t): with the
     * amplitudes F at omega_0 (m e omega_0^2), Re(F (w^2 - i alpha) e^{i phi}) / omega_0^2;
     * at constant speed g = 1 and h = 0 exactly, so that case skips them. Gyroscopic
     * (omega(t) - omega_0) G on top of the (C + omega_0 G) in Ac. */
    double ph = phase_at(tr, t), c, s;
    unbalance_cs(tr, ph, &c, &s);
    const double *uc = tr->uc, *us = tr->us, *uT = tr->uT;
    if (tr->alpha == 0.0) {
        size_t k = 0;
        for (; k + 4 <= nr; k += 4) { /* values first, then stores: no aliasing in the way */
            double a0 = (c * uc[k] - s * us[k]) + uT[k];
            double a1 = (c * uc[k + 1] - s * us[k + 1]) + uT[k + 1];
            double a2 = (c * uc[k + 2] - s * us[k + 2]) + uT[k + 2];
            double a3 = (c * uc[k + 3] - s * us[k + 3]) + uT[k + 3];
            a[k] = a0;
            a[k + 1] = a1;
            a[k + 2] = a2;
            a[k + 3] = a3;
        }
        for (; k < nr; k++)
            a[k] = (c * uc[k] - s * us[k]) + uT[k];
    } else {
        double w = spin_at(tr, t), w0 = tr->p.omega;
        double g = (w * w) / (w0 * w0), h = tr->alpha / (w0 * w0);
        for (size_t k = 0; k < nr; k++)
            a[k] = g * (c * uc[k] - s * us[k]) + h * (c * us[k] + s * uc[k]) + uT[k];
    }
    /* a -= [M^-1 K, M^-1 (C + omega G)] [q; v] */
    if (nr <= SMALL_MATVEC) {
        matvec_sub(nr, 2 * nr, tr->Ak, y, a);
    } else {
        cblas_dgemv(CblasColMajor, CblasNoTrans, (int)nr, (int)(2 * nr), -1.0, tr->Ak, (int)nr, y,
                    1, 1.0, a, 1);
    }
    if (tr->alpha != 0.0)
        cblas_dgemv(CblasColMajor, CblasNoTrans, (int)nr, (int)nr, -(spin_at(tr, t) - tr->p.omega),
                    tr->W, (int)nr, v, 1, 1.0, a, 1);
    if (tr->contact_on) {
        /* Clearly inside the clearance (r^2 below delta^2 by more than round-off): no force,
         * no need for the velocities and the contact law. */
        double x = tr->tix < nr ? q[tr->tix] : dot(nr, tr->tx, q);
        double yy = tr->tix < nr ? q[tr->tiy] : dot(nr, tr->ty, q), d = tr->ct.clearance;
        if (!(x * x + yy * yy < d * d * (1.0 - 1e-12))) {
            core_contact_force_out co;
            turbine_at(tr, t, y, &co);
            if (co.in_contact) {
                axpy(nr, co.fx, tr->px, a);
                axpy(nr, co.fy, tr->py, a);
            }
        }
    }
    if (tr->has_ump) {
        double u[4], fe[4];
        for (int d = 0; d < 4; d++)
            u[d] = dot(nr, tr->th + (size_t)d * nr, q) + tr->uie[d];
        core_code rc = core_ump_nl_force(&tr->nl, u, fe, NULL, NULL, err);
        if (rc != CORE_OK)
            return rc;
        for (int d = 0; d < 4; d++)
            axpy(nr, fe[d], tr->ph + (size_t)d * nr, a);
    }
    return CORE_OK;
}

static void events(void *ctx, double t, const double *y, double *g)
{
    const core_transient *tr = ctx;
    (void)t;
    size_t nr = tr->nr;
    double x = tr->tix < nr ? y[tr->tix] : dot(nr, tr->tx, y);
    double yy = tr->tix < nr ? y[tr->tiy] : dot(nr, tr->ty, y);
    g[0] = sqrt(x * x + yy * yy) - tr->ct.clearance; /* no overflow at rotor scales */
}

/* Everything that depends on the speed: assembly at omega, (re)condensation of massless DOFs,
 * reduced matrices, the factorisation of M_r and M_r^-1 times every force pattern. No
 * allocation (all buffers made by create). */
static core_code setup_speed(core_transient *tr, double omega, core_err *err)
{
    const core_model *model = tr->model;
    const core_unit *u = core_model_unit(model);
    size_t n = tr->n, nr = tr->nr;
    double *T = tr->T, *B = tr->B;
    core_code rc = CORE_OK;
    if (tr->rd_band) {
        /* T^T X T from band storage (core/reduce.h): no n x n matrix */
        rc = core_reduce_assemble_band(tr->rd_band, model, omega, tr->Mr, tr->Ac, tr->W, tr->Ak,
                                       err);
        if (rc != CORE_OK)
            return rc;
    } else {
        rc = core_model_assemble(model, omega, tr->M, tr->C, tr->G, tr->K, err);
        if (rc != CORE_OK)
            return rc;
    }
    if (tr->own) {
        /* exact static condensation of the massless DOFs at this speed's stiffness */
        rc = core_reduce_compute(tr->own, tr->M, tr->K, CORE_REDUCE_GUYAN, 0, err);
        if (rc != CORE_OK)
            return rc;
        memcpy(T, core_reduce_transform(tr->own), n * nr * sizeof *T);
    }
    if (!tr->rd_band) {
        project(n, nr, T, tr->M, tr->Mr, tr->scr);
        project(n, nr, T, tr->K, tr->Ak, tr->scr);
        project(n, nr, T, tr->C, tr->Ac, tr->scr);
        project(n, nr, T, tr->G, tr->W, tr->scr);
    }
    for (size_t i = 0; i < nr * nr; i++)
        tr->Ac[i] += omega * tr->W[i];
    /* Force patterns (columns of B): Re F, Im F, f_T, x_t, y_t, the four hub rows. */
    memset(B, 0, nr * 9 * sizeof *B);
    core_model_unbalance_force(model, omega, tr->F);
    for (size_t k = 0; k < nr; k++) {
        double sr = 0, si = 0;
        for (size_t i = 0; i < n; i++) {
            double t = T[i + k * n];
            if (t != 0.0) {
                sr += t * creal(tr->F[i]);
                si += t * cimag(tr->F[i]);
            }
        }
        B[k] = sr;
        B[k + nr] = si;
    }
    if (tr->has_turb) {
        size_t ix = core_dof(tr->tnode, CORE_DOF_X), iy = core_dof(tr->tnode, CORE_DOF_Y);
        for (size_t k = 0; k < nr; k++) {
            tr->tx[k] = T[ix + k * n];
            tr->ty[k] = T[iy + k * n];
            B[k + 2 * nr] = u->turbine.lateral_fx * tr->tx[k] + u->turbine.lateral_fy * tr->ty[k];
            B[k + 3 * nr] = tr->tx[k];
            B[k + 4 * nr] = tr->ty[k];
        }
    }
    if (tr->has_ump)
        for (int d = 0; d < 4; d++)
            for (size_t k = 0; k < nr; k++) {
                tr->th[(size_t)d * nr + k] = T[core_dof(tr->gnode, d) + k * n];
                B[k + (size_t)(5 + d) * nr] = tr->th[(size_t)d * nr + k];
            }
    if (tr->has_lin_ump) {
        /* The linear pull K_M (q_hub + u_ie): K_M q_hub is in K, K_M u_ie is a constant hub
         * load added to the f_T pattern, as core/static.c adds it to its load (B eq 13). */
        double km[16], fh[4] = {0.0, 0.0, 0.0, 0.0};
        core_model_ump_linear(model, km);
        for (int i = 0; i < 4; i++)
            for (int j = 0; j < 4; j++)
                fh[i] += km[i + 4 * j] * tr->uie[j];
        for (int d = 0; d < 4; d++)
            for (size_t k = 0; k < nr; k++)
                B[k + 2 * nr] += fh[d] * T[core_dof(tr->gnode, d) + k * n];
    }
    for (size_t j = 0; j < tr->n_out; j++)
        for (size_t k = 0; k < nr; k++)
            tr->orow[j * nr + k] = T[tr->out_dofs[j] + k * n];
    tr->tix = tr->tiy = nr;
    if (tr->has_turb) {
        size_t nzx = 0, nzy = 0, ix = nr, iy = nr;
        for (size_t k = 0; k < nr; k++) {
            if (tr->tx[k] != 0.0) {
                nzx++;
                ix = k;
            }
            if (tr->ty[k] != 0.0) {
                nzy++;
                iy = k;
            }
        }
        if (nzx == 1 && nzy == 1 && tr->tx[ix] == 1.0 && tr->ty[iy] == 1.0) {
            tr->tix = ix;
            tr->tiy = iy;
        }
    }
    if (!finite_all(tr->Mr, nr * nr) || !finite_all(tr->Ak, nr * nr) ||
        !finite_all(tr->Ac, nr * nr) || !finite_all(B, nr * 9))
        return core_err_set(err, CORE_E_NONFINITE, "core_transient_create",
                            "the reduced system is not finite");
    lapack_int lnr = (lapack_int)nr;
    lapack_int info = LAPACKE_dgetrf_work(LAPACK_COL_MAJOR, lnr, lnr, tr->Mr, lnr, tr->ipiv);
    if (info > 0)
        return core_err_set(err, CORE_E_SINGULAR, "core_transient_create",
                            "the mass matrix of the integrated system is singular (pivot %d)",
                            (int)info);
    if (info == 0)
        info = LAPACKE_dgetrs_work(LAPACK_COL_MAJOR, 'N', lnr, lnr, tr->Mr, lnr, tr->ipiv, tr->Ak,
                                   lnr);
    if (info == 0)
        info = LAPACKE_dgetrs_work(LAPACK_COL_MAJOR, 'N', lnr, lnr, tr->Mr, lnr, tr->ipiv, tr->Ac,
                                   lnr);
    if (info == 0)
        info = LAPACKE_dgetrs_work(LAPACK_COL_MAJOR, 'N', lnr, 9, tr->Mr, lnr, tr->ipiv, B, lnr);
    if (info == 0) /* M_r^-1 G_r for the spin change of a ramp */
        info =
            LAPACKE_dgetrs_work(LAPACK_COL_MAJOR, 'N', lnr, lnr, tr->Mr, lnr, tr->ipiv, tr->W, lnr);
    if (info != 0)
        return core_err_set(err, CORE_E_INTERNAL, "core_transient_create", "LAPACK argument %d",
                            (int)-info);
    memcpy(tr->uc, B, nr * sizeof(double));
    memcpy(tr->us, B + nr, nr * sizeof(double));
    memcpy(tr->uT, B + 2 * nr, nr * sizeof(double));
    memcpy(tr->px, B + 3 * nr, nr * sizeof(double));
    memcpy(tr->py, B + 4 * nr, nr * sizeof(double));
    memcpy(tr->ph, B + 5 * nr, 4 * nr * sizeof(double));
    double av = tr->atol_vel_given > 0 ? tr->atol_vel_given : tr->p.atol_disp * omega;
    for (size_t k = 0; k < nr; k++) {
        tr->atol[k] = tr->p.atol_disp;
        tr->atol[k + nr] = av;
    }
    tr->p.omega = omega;
    tr->p.atol_vel = av;
    tr->res.omega = omega;
    tr->period = 2 * CORE_PI / omega;
    tr->t_end = tr->p.revolutions * tr->period;
    tr->alpha = 0.0;
    if (tr->p.omega_end > 0 && tr->p.omega_end != omega) {
        /* linear ramp covering the revolutions: phase 2 pi N = (omega_0 + omega_1) t_end / 2 */
        tr->t_end = 2.0 * tr->p.revolutions * (2 * CORE_PI) / (omega + tr->p.omega_end);
        tr->alpha = (tr->p.omega_end - omega) / tr->t_end;
    }
    tr->res.t_end = tr->t_end;
    tr->started = 0;
    tr->done = 0;
    return CORE_OK;
}

core_code core_transient_set_speed(core_transient *tr, double omega, core_err *err)
{
    if (!(omega > 0) || !isfinite(omega))
        return core_err_set(err, CORE_E_INVALID, "speed", "the speed must be positive and finite");
    return setup_speed(tr, omega, err);
}

core_code core_transient_create(const core_model *model,
                                core_reduce *rd,
                                const core_transient_params *par,
                                core_transient **out,
                                core_err *err)
{
    *out = NULL;
    size_t n = core_model_n_dof(model);
    core_code rc = check_params(par, n, err);
    if (rc != CORE_OK)
        return rc;
    if (n > (size_t)INT_MAX / 8 || n * n > (size_t)INT_MAX)
        return core_err_set(err, CORE_E_LIMIT, __func__, "%zu DOFs exceed LAPACK's range", n);
    if (rd && core_reduce_n(rd) != n)
        return core_err_set(err, CORE_E_DIM, __func__,
                            "the reduction is for %zu DOFs, the model has %zu", core_reduce_n(rd),
                            n);
    if (rd && !core_reduce_transform(rd))
        return core_err_set(err, CORE_E_INVALID, __func__, "the reduction has not been computed");
    const core_unit *u = core_model_unit(model);
    unsigned char *mask = NULL;
    core_transient *tr = core_calloc(1, sizeof *tr);
    if (!tr)
        return core_err_set(err, CORE_E_NOMEM, __func__, "out of memory");
    tr->model = model;
    tr->p = *par;
    tr->n = n;
    tr->n_out = par->n_out;
    tr->atol_vel_given = par->atol_vel;
    tr->rd_band = rd && (par->storage == CORE_EIG_BANDED ||
                         (par->storage == CORE_EIG_AUTO && n > CORE_REDUCE_DENSE_MAX_DOF))
                      ? rd
                      : NULL;
    if (!tr->rd_band) {
        tr->M = core_malloc(n * n * sizeof(double));
        tr->C = core_malloc(n * n * sizeof(double));
        tr->G = core_malloc(n * n * sizeof(double));
        tr->K = core_malloc(n * n * sizeof(double));
    }
    tr->F = core_malloc(n * sizeof *tr->F);
    mask = core_malloc(n);
    tr->out_dofs = core_malloc(par->n_out * sizeof *tr->out_dofs);
    if ((!tr->rd_band && (!tr->M || !tr->C || !tr->G || !tr->K)) || !tr->F || !mask ||
        !tr->out_dofs) {
        rc = core_err_set(err, CORE_E_NOMEM, __func__, "out of memory");
        goto fail;
    }
    if (par->n_out)
        memcpy(tr->out_dofs, par->out_dofs, par->n_out * sizeof *tr->out_dofs);
    /* The mass pattern does not depend on the speed (M is speed-independent). */
    size_t n_massless = core_model_massless_dofs(model, mask);
    tr->tnode = core_model_turbine_node(model);
    tr->gnode = core_model_generator_node(model);
    tr->has_turb = u->has_turbine && tr->tnode < core_model_n_nodes(model);
    if (tr->has_turb) {
        tr->contact_on = u->turbine.contact_stiffness > 0;
        if (tr->contact_on) {
            rc = core_contact_from_turbine(&u->turbine, par->slip_scale, &tr->ct, err);
            if (rc != CORE_OK)
                goto fail;
            if (mask[core_dof(tr->tnode, CORE_DOF_X)] || mask[core_dof(tr->tnode, CORE_DOF_Y)]) {
                rc = core_err_set(err, CORE_E_INVALID, "turbine",
                                  "the turbine node has no mass: a time simulation cannot carry "
                                  "the contact force there (give it mass or move the turbine)");
                goto fail;
            }
        } else {
            tr->ct.clearance = u->turbine.clearance;
            tr->ct.radius = u->turbine.radius;
        }
    }
    tr->has_ump = u->has_generator && u->generator.model == CORE_UMP_NONLINEAR &&
                  tr->gnode < core_model_n_nodes(model);
    if (tr->has_ump) {
        core_ump_nl_params np;
        core_ump_nl_params_from_generator(&u->generator, &np);
        rc = core_ump_nl_init(&tr->nl, &np, err);
        if (rc != CORE_OK)
            goto fail;
        for (int d = 0; d < 4; d++)
            if (mask[core_dof(tr->gnode, d)]) {
                rc = core_err_set(err, CORE_E_INVALID, "generator",
                                  "the generator hub DOF %d has no mass: a time simulation cannot "
                                  "carry the nonlinear magnetic pull there",
                                  d);
                goto fail;
            }
    }
    tr->has_lin_ump = u->has_generator && u->generator.model == CORE_UMP_LINEAR &&
                      tr->gnode < core_model_n_nodes(model);
    if (tr->has_ump || tr->has_lin_ump) {
        tr->uie[0] = u->generator.stator_ecc_x;
        tr->uie[1] = u->generator.stator_ecc_y;
    }
    /* The transformation: given (fixed), condensation of the massless DOFs (redone per speed),
     * or the identity. */
    if (!rd && n_massless > 0) {
        for (size_t i = 0; i < n; i++)
            mask[i] = !mask[i];
        rc = core_reduce_create(n, mask, &tr->own, err);
        if (rc != CORE_OK)
            goto fail;
    }
    size_t nr = rd ? core_reduce_n_master(rd) : tr->own ? core_reduce_n_master(tr->own) : n;
    tr->nr = nr;
    tr->T = core_malloc(n * nr * sizeof *tr->T);
    tr->master = core_malloc(nr * sizeof *tr->master);
    tr->Ak = core_malloc(2 * nr * nr * sizeof(double));
    tr->Ac = tr->Ak ? tr->Ak + nr * nr : NULL;
    tr->uc = core_calloc(nr, sizeof(double));
    tr->us = core_calloc(nr, sizeof(double));
    tr->uT = core_calloc(nr, sizeof(double));
    tr->tx = core_calloc(nr, sizeof(double));
    tr->ty = core_calloc(nr, sizeof(double));
    tr->px = core_calloc(nr, sizeof(double));
    tr->py = core_calloc(nr, sizeof(double));
    tr->th = core_calloc(4 * nr, sizeof(double));
    tr->ph = core_calloc(4 * nr, sizeof(double));
    tr->orow = core_calloc(par->n_out * nr, sizeof(double));
    tr->y0 = core_calloc(2 * nr, sizeof(double));
    tr->ys = core_calloc(2 * nr, sizeof(double));
    tr->atol = core_calloc(2 * nr, sizeof(double));
    tr->scr = tr->rd_band ? NULL : core_malloc(n * nr * sizeof(double));
    tr->Mr = core_malloc(nr * nr * sizeof(double));
    tr->W = core_malloc(nr * nr * sizeof(double));
    tr->B = core_calloc(nr * 9, sizeof(double));
    tr->ipiv = core_malloc(nr * sizeof *tr->ipiv);
    if (!tr->T || !tr->master || !tr->Ak || !tr->Ac || !tr->uc || !tr->us || !tr->uT || !tr->tx ||
        !tr->ty || !tr->px || !tr->py || !tr->th || !tr->ph || !tr->orow || !tr->y0 || !tr->ys ||
        !tr->atol || (!tr->rd_band && !tr->scr) || !tr->Mr || !tr->W || !tr->B || !tr->ipiv) {
        rc = core_err_set(err, CORE_E_NOMEM, __func__, "out of memory");
        goto fail;
    }
    if (rd) {
        memcpy(tr->T, core_reduce_transform(rd), n * nr * sizeof *tr->T);
        for (size_t k = 0; k < nr; k++)
            tr->master[k] = core_reduce_master(rd, k);
    } else if (tr->own) {
        for (size_t k = 0; k < nr; k++)
            tr->master[k] = core_reduce_master(tr->own, k);
    } else {
        memset(tr->T, 0, n * nr * sizeof *tr->T);
        for (size_t k = 0; k < nr; k++) {
            tr->T[k + k * n] = 1.0;
            tr->master[k] = k;
        }
    }
    /* Results. */
    size_t ns = par->n_samples, no = par->n_out, cs = par->max_sections;
    tr->res.cap_samples = ns;
    tr->res.cap_sections = cs;
    tr->res.sample_t = core_malloc(ns * sizeof(double));
    tr->res.sample_q = core_malloc(ns * no * sizeof(double));
    tr->res.sample_radius = core_malloc(ns * sizeof(double));
    tr->res.sample_force = core_malloc(ns * sizeof(double));
    tr->res.sample_slip = core_malloc(ns * sizeof(double));
    tr->res.sample_whirl = core_malloc(ns * sizeof(double));
    tr->res.section_t = core_malloc(cs * sizeof(double));
    tr->res.section = core_malloc(cs * 2 * no * sizeof(double));
    tr->sec_tmp = core_malloc(cs * (2 * no + 1) * sizeof(double));
    if (!tr->res.sample_t || !tr->res.sample_q || !tr->res.sample_radius || !tr->res.sample_force ||
        !tr->res.sample_slip || !tr->res.sample_whirl || !tr->res.section_t || !tr->res.section ||
        !tr->sec_tmp) {
        rc = core_err_set(err, CORE_E_NOMEM, __func__, "out of memory");
        goto fail;
    }
    rc = core_ode_create(2 * nr, tr->contact_on && par->events ? 1 : 0, &tr->ode, err);
    if (rc != CORE_OK)
        goto fail;
    tr->res.n_dof = n;
    tr->res.n_red = nr;
    tr->res.n_out = no;
    rc = setup_speed(tr, par->omega, err);
    if (rc != CORE_OK)
        goto fail;
    *out = tr;
    tr = NULL;
fail:
    core_free(mask);
    core_transient_destroy(tr);
    return rc;
}

static core_code initial_state(core_transient *tr, core_err *err)
{
    size_t nr = tr->nr, n = tr->n;
    memset(tr->y0, 0, 2 * nr * sizeof(double));
    if (tr->p.initial == CORE_TRANSIENT_GIVEN) {
        if (!tr->p.q0)
            return core_err_set(err, CORE_E_INVALID, "initial",
                                "a given initial state needs displacements q0");
        for (size_t k = 0; k < nr; k++) {
            tr->y0[k] = tr->p.q0[tr->master[k]];
            tr->y0[k + nr] = tr->p.v0 ? tr->p.v0[tr->master[k]] : 0.0;
        }
    } else if (tr->p.initial == CORE_TRANSIENT_STATIC) {
        core_code rc;
        core_static_ws *ws = core_static_ws_create(tr->model, err);
        core_static_result *sr = core_static_result_create(tr->model, 1, err);
        if (!ws || !sr) {
            rc = err && err->code != CORE_OK ? err->code : CORE_E_NOMEM;
            goto done;
        }
        rc = core_static_solve(tr->model, tr->p.omega, NULL, NULL, ws, NULL, NULL, sr, err);
        if (rc == CORE_OK && !sr->found)
            rc = core_err_set(err, CORE_E_NOCONV, "initial",
                              "no static equilibrium under the constant loads (fold at load "
                              "factor %.6g)",
                              sr->load_factor);
        if (rc == CORE_OK)
            for (size_t k = 0; k < nr; k++)
                tr->y0[k] = sr->q[tr->master[k]];
    done:
        core_static_result_destroy(sr);
        core_static_ws_destroy(ws);
        (void)n;
        return rc;
    }
    return CORE_OK;
}

core_code core_transient_start(core_transient *tr, core_err *err)
{
    tr->started = 0;
    tr->done = 0;
    core_code rc = initial_state(tr, err);
    if (rc != CORE_OK)
        return rc;
    core_ode_params op;
    core_ode_params_default(&op);
    op.rtol = tr->p.rtol;
    op.atol_v = tr->atol;
    op.h_max = tr->p.h_max_rev * (2 * CORE_PI / fmax(tr->p.omega, tr->p.omega_end));
    op.method = tr->p.integrator;
    if (op.method == CORE_ODE_DOP853)
        op.beta = 0.0; /* dop853.f's default: no integral term (0.04 suits dopri5) */
    rc = core_ode_init(tr->ode, 0.0, tr->y0, rhs, tr->contact_on && tr->p.events ? events : NULL,
                       tr, &op, err);
    if (rc != CORE_OK)
        return rc;
    /* Reset results. */
    core_transient_result *r = &tr->res;
    r->t = 0.0;
    r->n_samples = 0;
    r->n_sections = 0;
    r->max_contact_force = r->max_contact_force_all = 0.0;
    r->radius_max = 0.0;
    r->radius_min = 0.0;
    r->contact_fraction = r->backward_fraction = 0.0;
    r->min_slip = 0.0;
    r->time_in_contact = 0.0;
    r->impacts = 0;
    r->steps = r->rejected = r->n_rhs = r->events = 0;
    tr->sec_count = 0;
    tr->have_radius = 0;
    tr->have_slip = 0;
    tr->win_contact = tr->win_backward = 0.0;
    tr->prev_contact = 0;
    double wsum = (double)tr->p.summary_revolutions * tr->period;
    tr->t_sum = tr->t_end - wsum > 0 ? tr->t_end - wsum : 0.0;
    double wser = tr->p.series_revolutions > 0 ? tr->p.series_revolutions * tr->period : tr->t_end;
    tr->t_ser0 = tr->t_end - wser > 0 ? tr->t_end - wser : 0.0;
    if (tr->alpha != 0.0) { /* windows of the last revolutions, by phase */
        double nsum = tr->p.revolutions - (double)tr->p.summary_revolutions;
        double nser = tr->p.revolutions - tr->p.series_revolutions;
        tr->t_sum = nsum > 0 ? time_of_phase(tr, 2 * CORE_PI * nsum) : 0.0;
        tr->t_ser0 =
            tr->p.series_revolutions > 0 && nser > 0 ? time_of_phase(tr, 2 * CORE_PI * nser) : 0.0;
    }
    tr->dt_ser = tr->p.n_samples > 1 ? (tr->t_end - tr->t_ser0) / (double)(tr->p.n_samples - 1) : 0;
    tr->next_sample = 0;
    tr->sec_k = 1;
    tr->next_sec = time_of_phase(tr, 2 * CORE_PI * (double)tr->sec_k + tr->p.section_phase);
    while (tr->next_sec <= 0.0) {
        tr->sec_k++;
        tr->next_sec = time_of_phase(tr, 2 * CORE_PI * (double)tr->sec_k + tr->p.section_phase);
    }
    tr->have_ref = 0;
    tr->started = 1;
    return CORE_OK;
}

static core_code record_sample(core_transient *tr, double t, core_err *err)
{
    core_transient_result *r = &tr->res;
    size_t s = r->n_samples, nr = tr->nr;
    core_code rc = core_ode_dense_prepare(tr->ode, err);
    if (rc != CORE_OK)
        return rc;
    core_ode_dense(tr->ode, t, 2 * nr, NULL, tr->ys);
    r->sample_t[s] = t;
    for (size_t j = 0; j < tr->n_out; j++)
        r->sample_q[s * tr->n_out + j] = dot(nr, tr->orow + j * nr, tr->ys);
    core_contact_force_out c;
    memset(&c, 0, sizeof c);
    if (tr->has_turb)
        turbine_at(tr, t, tr->ys, &c);
    r->sample_radius[s] = c.r;
    r->sample_force[s] = c.magnitude;
    r->sample_slip[s] = c.vc;
    r->sample_whirl[s] = c.whirl;
    r->n_samples++;
    return CORE_OK;
}

static core_code record_section(core_transient *tr, double t, core_err *err)
{
    core_transient_result *r = &tr->res;
    size_t cap = r->cap_sections, nr = tr->nr, no = tr->n_out;
    if (cap == 0)
        return CORE_OK;
    size_t slot = tr->sec_count % cap;
    core_code rc = core_ode_dense_prepare(tr->ode, err);
    if (rc != CORE_OK)
        return rc;
    core_ode_dense(tr->ode, t, 2 * nr, NULL, tr->ys);
    r->section_t[slot] = t;
    for (size_t j = 0; j < no; j++) {
        r->section[slot * 2 * no + j] = dot(nr, tr->orow + j * nr, tr->ys);
        r->section[slot * 2 * no + no + j] = dot(nr, tr->orow + j * nr, tr->ys + nr);
    }
    tr->sec_count++;
    r->n_sections = tr->sec_count < cap ? tr->sec_count : cap;
    return CORE_OK;
}

/* Turbine contact state from the dense output at t: only the 4 components needed when the
 * turbine's x, y are reduced coordinates, else the whole state. */
static void turbine_dense(core_transient *tr, double t, core_contact_force_out *c)
{
    size_t nr = tr->nr;
    if (tr->tix < nr) {
        size_t comp[4] = {tr->tix, tr->tiy, tr->tix + nr, tr->tiy + nr};
        double z[4];
        core_ode_dense(tr->ode, t, 4, comp, z);
        turbine_xy(tr, t, z[0], z[1], z[2], z[3], c);
    } else {
        core_ode_dense(tr->ode, t, 2 * nr, NULL, tr->ys);
        turbine_at(tr, t, tr->ys, c);
    }
}

/* Summary bookkeeping of the step just taken [ta, tb]. With DOP853 the contact state (step
 * midpoint; each step is wholly in or out of contact with events on) and the whole-run
 * maximum contact force outside the summary window come from the cubic Hermite interpolant of
 * the step (core/ode.h), which costs no extra stages; inside the window the 7th-order dense
 * output is completed and sampled at SUMMARY_INTERIOR_853 interior points. */
static core_code account_step(core_transient *tr, double ta, double tb, core_err *err)
{
    core_transient_result *r = &tr->res;
    core_contact_force_out c;
    int in_win = tb > tr->t_sum, ni = SUMMARY_INTERIOR;
    if (in_win && tr->p.integrator == CORE_ODE_DOP853) {
        /* the window's extrema from the 7th-order dense output (3 more stages per step) */
        core_code rc = core_ode_dense_prepare(tr->ode, err);
        if (rc != CORE_OK)
            return rc;
        ni = SUMMARY_INTERIOR_853;
    }
    turbine_dense(tr, 0.5 * (ta + tb), &c);
    int inc = c.in_contact;
    if (inc) {
        r->time_in_contact += tb - ta;
        if (!tr->prev_contact)
            r->impacts++;
    }
    tr->prev_contact = inc;
    /* Outside the summary window only the whole-run maximum contact force is sampled: a step
     * out of contact at its midpoint is wholly out of contact when the events cut the steps
     * at r = delta (or there is no contact law), so its force is 0 and the samples are
     * skipped. */
    if (!in_win && !inc && (tr->p.events || !tr->contact_on))
        return CORE_OK;
    double wa = ta > tr->t_sum ? ta : tr->t_sum;
    if (in_win) {
        if (inc)
            tr->win_contact += tb - wa;
        if (wa != ta) { /* midpoint of the window part */
            turbine_dense(tr, 0.5 * (wa + tb), &c);
        }
        if (c.whirl < 0)
            tr->win_backward += tb - wa;
    }
    /* extrema at step end and interior points */
    for (int j = 0; j <= ni + 1; j++) {
        double t = j == ni + 1 ? tb : ta + (tb - ta) * j / (ni + 1.0);
        if (j == 0 && ta > 0)
            continue; /* the previous step's end */
        turbine_dense(tr, t, &c);
        if (c.magnitude > r->max_contact_force_all)
            r->max_contact_force_all = c.magnitude;
        if (t >= tr->t_sum) {
            if (c.magnitude > r->max_contact_force)
                r->max_contact_force = c.magnitude;
            if (!tr->have_radius) {
                r->radius_max = r->radius_min = c.r;
                tr->have_radius = 1;
            } else {
                if (c.r > r->radius_max)
                    r->radius_max = c.r;
                if (c.r < r->radius_min)
                    r->radius_min = c.r;
            }
            if (c.in_contact && (!tr->have_slip || c.vc < r->min_slip)) {
                r->min_slip = c.vc;
                tr->have_slip = 1;
            }
        }
    }
    return CORE_OK;
}

core_code core_transient_advance(core_transient *tr, double revs, int *done, core_err *err)
{
    if (done)
        *done = tr->done;
    if (!tr->started)
        return core_err_set(err, CORE_E_INVALID, __func__, "transient advanced before start");
    if (tr->done)
        return CORE_OK;
    double t = core_ode_t(tr->ode);
    double target = tr->alpha == 0.0 ? t + revs * tr->period
                                     : time_of_phase(tr, phase_at(tr, t) + 2 * CORE_PI * revs);
    if (!(revs > 0) || target > tr->t_end || tr->t_end - target < 1e-12 * tr->t_end)
        target = tr->t_end;
    core_ode_stats st;
    while (core_ode_t(tr->ode) < target) {
        int ev = -1;
        core_code rc = core_ode_step(tr->ode, target, &ev, err);
        core_ode_get_stats(tr->ode, &st);
        tr->res.steps = st.steps;
        tr->res.rejected = st.rejected;
        tr->res.n_rhs = st.n_rhs;
        tr->res.events = st.events;
        if (rc != CORE_OK)
            return rc;
        double ta = core_ode_t_prev(tr->ode), tb = core_ode_t(tr->ode);
        if (tr->has_turb)
            if ((rc = account_step(tr, ta, tb, err)) != CORE_OK)
                return rc;
        while (tr->next_sample < tr->p.n_samples) {
            double ts = tr->next_sample + 1 == tr->p.n_samples
                            ? tr->t_end
                            : tr->t_ser0 + tr->dt_ser * (double)tr->next_sample;
            if (ts > tb)
                break;
            rc = record_sample(tr, ts, err);
            if (rc != CORE_OK)
                return rc;
            tr->next_sample++;
        }
        while (tr->next_sec <= tb) {
            rc = record_section(tr, tr->next_sec, err);
            if (rc != CORE_OK)
                return rc;
            tr->sec_k++;
            tr->next_sec = time_of_phase(tr, 2 * CORE_PI * (double)tr->sec_k + tr->p.section_phase);
        }
        tr->res.t = tb;
        if (st.steps >= tr->p.max_steps && tb < tr->t_end)
            return core_err_set(err, CORE_E_LIMIT, __func__, "more than %zu time steps",
                                tr->p.max_steps);
    }
    if (core_ode_t(tr->ode) >= tr->t_end)
        tr->done = 1;
    if (done)
        *done = tr->done;
    return CORE_OK;
}

core_code
core_transient_run(core_transient *tr, core_progress_fn progress, void *ctx, core_err *err)
{
    core_code rc = core_transient_start(tr, err);
    if (rc != CORE_OK)
        return rc;
    int done = 0;
    while (!done) {
        rc = core_transient_advance(tr, 1.0, &done, err);
        if (rc != CORE_OK)
            return rc;
        if (progress && progress(ctx, core_ode_t(tr->ode) / tr->t_end))
            return core_err_set(err, CORE_E_CANCELLED, __func__, "the transient was cancelled");
    }
    return CORE_OK;
}

const core_transient_result *core_transient_result_get(core_transient *tr)
{
    core_transient_result *r = &tr->res;
    /* Put the section ring buffer in time order (oldest first). */
    size_t cap = r->cap_sections, no = tr->n_out, w = 2 * no;
    if (cap && tr->sec_count > cap && tr->sec_count % cap != 0) {
        size_t head = tr->sec_count % cap;
        for (size_t i = 0; i < cap; i++) {
            size_t src = (head + i) % cap;
            tr->sec_tmp[i * (w + 1)] = r->section_t[src];
            memcpy(tr->sec_tmp + i * (w + 1) + 1, r->section + src * w, w * sizeof(double));
        }
        for (size_t i = 0; i < cap; i++) {
            r->section_t[i] = tr->sec_tmp[i * (w + 1)];
            memcpy(r->section + i * w, tr->sec_tmp + i * (w + 1) + 1, w * sizeof(double));
        }
        tr->sec_count = cap; /* ordered now; later sections continue the ring from slot 0 */
    }
    double tw = r->t - tr->t_sum;
    if (tw > 0) {
        r->contact_fraction = tr->win_contact / tw;
        r->backward_fraction = tr->win_backward / tw;
    }
    return r;
}

const double *core_transient_state(const core_transient *tr, double *q, double *v)
{
    const double *y = core_ode_y(tr->ode);
    if (q)
        cblas_dgemv(CblasColMajor, CblasNoTrans, (int)tr->n, (int)tr->nr, 1.0, tr->T, (int)tr->n, y,
                    1, 0.0, q, 1);
    if (v)
        cblas_dgemv(CblasColMajor, CblasNoTrans, (int)tr->n, (int)tr->nr, 1.0, tr->T, (int)tr->n,
                    y + tr->nr, 1, 0.0, v, 1);
    return y;
}
