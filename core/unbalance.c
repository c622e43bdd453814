/* core/unbalance.c — steady-state unbalance response (MODEL §4, core/unbalance.h). */
#include "core/unbalance.h"

#include <complex.h>
#include <lapacke.h>
#include <limits.h>
#include <math.h>
#include <stdint.h>
#include <string.h>

#include "core/mem.h"

/* An orbit whose forward and backward circular parts differ by less than this fraction of
 * the major semi-axis is reported as a straight line (direction 0). */
#define ORBIT_LINE_RTOL 1e-12

struct core_unbalance {
    const core_model *model;
    size_t n_speeds, n_dof;
    double *omega;       /* n_speeds, rad/s */
    double complex *q;   /* n_speeds x n_dof responses, speed-major */
    unsigned char *done; /* n_speeds: the speed's responses were computed or imported */
};

core_code core_unbalance_create(const core_model *model,
                                const double *omegas,
                                size_t n_speeds,
                                core_unbalance **out,
                                core_err *err)
{
    if (!out || !model || (n_speeds && !omegas))
        return core_err_set(err, CORE_E_INVALID, __func__, "Missing model or speeds.");
    *out = NULL;
    size_t n = core_model_n_dof(model);
    /* band storage, (3 kd + 1) n entries, must fit LAPACK's 32-bit lapack_int */
    if (n > INT_MAX / 64)
        return core_err_set(err, CORE_E_LIMIT, __func__, "%zu DOFs exceed LAPACK's range.", n);
    if (n_speeds > SIZE_MAX / sizeof(double complex) / n)
        return core_err_set(err, CORE_E_LIMIT, __func__, "Too many speeds.");
    for (size_t i = 0; i < n_speeds; i++)
        if (!isfinite(omegas[i]))
            return core_err_set(err, CORE_E_INVALID, "omegas", "Speed %zu is not a finite number.",
                                i);
    core_code rc = CORE_OK;
    core_unbalance *ub = core_calloc(1, sizeof *ub);
    if (!ub)
        return core_err_set(err, CORE_E_NOMEM, __func__, "Out of memory.");
    ub->model = model;
    ub->n_speeds = n_speeds;
    ub->n_dof = n;
    ub->omega = core_malloc(n_speeds * sizeof *ub->omega);
    ub->q = core_calloc(n_speeds * n, sizeof *ub->q);
    ub->done = core_calloc(n_speeds ? n_speeds : 1, 1);
    if (!ub->omega || !ub->q || !ub->done) {
        rc = core_err_set(err, CORE_E_NOMEM, __func__, "Out of memory.");
        goto fail;
    }
    if (n_speeds)
        memcpy(ub->omega, omegas, n_speeds * sizeof *ub->omega);
    *out = ub;
    return CORE_OK;
fail:
    core_unbalance_destroy(ub);
    return rc;
}

void core_unbalance_destroy(core_unbalance *ub)
{
    if (!ub)
        return;
    core_free(ub->done);
    core_free(ub->q);
    core_free(ub->omega);
    core_free(ub);
}

const double complex *core_unbalance_export_speed(const core_unbalance *ub, size_t speed)
{
    return ub && speed < ub->n_speeds ? ub->q + speed * ub->n_dof : NULL;
}

core_code core_unbalance_import_speed(
    core_unbalance *ub, size_t speed, const double complex *q, size_t n_dof, core_err *err)
{
    if (!ub || !q)
        return core_err_set(err, CORE_E_INVALID, __func__, "Missing argument.");
    if (speed >= ub->n_speeds || n_dof != ub->n_dof)
        return core_err_set(err, CORE_E_DIM, __func__,
                            "Speed %zu of %zu DOFs does not fit [0, %zu) x %zu DOFs.", speed, n_dof,
                            ub->n_speeds, ub->n_dof);
    memcpy(ub->q + speed * n_dof, q, n_dof * sizeof *q);
    ub->done[speed] = 1;
    return CORE_OK;
}

int core_unbalance_speed_done(const core_unbalance *ub, size_t speed)
{
    return ub && speed < ub->n_speeds && ub->done[speed];
}

core_code core_unbalance_run_range(
    core_unbalance *ub, size_t i0, size_t i1, core_progress_fn progress, void *ctx, core_err *err)
{
    if (i0 > i1 || i1 > ub->n_speeds)
        return core_err_set(err, CORE_E_DIM, __func__, "Speed range [%zu, %zu) outside [0, %zu).",
                            i0, i1, ub->n_speeds);
    if (i0 == i1)
        return CORE_OK;
    size_t n = ub->n_dof, kd = core_model_band_kd(ub->model), ld = 2 * kd + 1, ldlu = 3 * kd + 1;
    core_code rc = CORE_OK;
    /* Scratch for this call only, so disjoint ranges can run on other threads. The dynamic
     * stiffness is banded in core_model_band_order (issue 12): band storage and LAPACK's band
     * LU (zgbtrf/zgbtrs, partial pivoting as zgesv) make a speed O(n kd^2), memory O(n kd). */
    double *real = core_malloc(4 * ld * n * sizeof *real);
    double complex *a = core_malloc(ldlu * n * sizeof *a);
    double complex *f = core_malloc(n * sizeof *f);
    size_t *pos = core_malloc(n * sizeof *pos);
    lapack_int *ipiv = core_malloc(n * sizeof *ipiv);
    if (!real || !a || !f || !pos || !ipiv) {
        rc = core_err_set(err, CORE_E_NOMEM, __func__, "Out of memory.");
        goto out;
    }
    core_model_band_order(ub->model, pos);
    double *M = real, *C = real + ld * n, *G = real + 2 * ld * n, *K = real + 3 * ld * n;
    for (size_t s = i0; s < i1; s++) {
        double w = ub->omega[s];
        rc = core_model_assemble_band(ub->model, w, M, C, G, K, err);
        if (rc)
            goto out;
        /* K already holds - K_M (core_model_assemble_band); zgbtrf's layout has kd extra rows
         * on top for the fill-in of pivoting */
        core_band_dynamic(n, kd, M, C, G, w, K, w, a);
        double complex *q = ub->q + s * n;
        core_model_unbalance_force(ub->model, w, q);
        for (size_t d = 0; d < n; d++)
            f[pos[d]] = q[d];
        lapack_int info =
            LAPACKE_zgbtrf_work(LAPACK_COL_MAJOR, (lapack_int)n, (lapack_int)n, (lapack_int)kd,
                                (lapack_int)kd, a, (lapack_int)ldlu, ipiv);
        if (info == 0)
            info =
                LAPACKE_zgbtrs_work(LAPACK_COL_MAJOR, 'N', (lapack_int)n, (lapack_int)kd,
                                    (lapack_int)kd, 1, a, (lapack_int)ldlu, ipiv, f, (lapack_int)n);
        if (info > 0) {
            for (size_t k = 0; k < n; k++)
                q[k] = NAN;
            rc = core_err_set(err, CORE_E_SINGULAR, __func__,
                              "The dynamic stiffness is singular at %g rad/s (a resonance "
                              "without damping).",
                              w);
            goto out;
        }
        if (info < 0) {
            rc = core_err_set(err, CORE_E_INTERNAL, "zgbtrf", "Bad argument %d.", (int)-info);
            goto out;
        }
        for (size_t d = 0; d < n; d++)
            q[d] = f[pos[d]];
        ub->done[s] = 1;
        if (progress && progress(ctx, (double)(s + 1 - i0) / (double)(i1 - i0))) {
            rc = core_err_set(err, CORE_E_CANCELLED, __func__, "Cancelled.");
            goto out;
        }
    }
out:
    core_free(ipiv);
    core_free(pos);
    core_free(f);
    core_free(a);
    core_free(real);
    return rc;
}

size_t core_unbalance_n_speeds(const core_unbalance *ub)
{
    return ub->n_speeds;
}

double core_unbalance_omega(const core_unbalance *ub, size_t speed)
{
    return speed < ub->n_speeds ? ub->omega[speed] : NAN;
}

double complex core_unbalance_q(const core_unbalance *ub, size_t speed, size_t dof)
{
    if (speed >= ub->n_speeds || dof >= ub->n_dof)
        return NAN;
    return ub->q[speed * ub->n_dof + dof];
}

void core_unbalance_bearing_force(
    const core_unbalance *ub, size_t speed, size_t bearing, double complex *fx, double complex *fy)
{
    const core_unit *u = core_model_unit(ub->model);
    if (speed >= ub->n_speeds || bearing >= u->n_bearings) {
        *fx = *fy = NAN;
        return;
    }
    double w = ub->omega[speed];
    core_bearing_coef c;
    core_model_bearing_coef(ub->model, bearing, w, &c);
    size_t node = core_model_bearing_node(ub->model, bearing);
    size_t ds = core_model_support_dof(ub->model, bearing);
    const double complex *q = ub->q + speed * ub->n_dof;
    double complex uv[2] = {q[core_dof(node, CORE_DOF_X)], q[core_dof(node, CORE_DOF_Y)]};
    if (ds != (size_t)-1) { /* the film acts on the journal relative to its support */
        uv[0] -= q[ds];
        uv[1] -= q[ds + 1];
    }
    double complex f[2];
    /* K_b u + C_b u' + M_b u'' with u' = i w u, u'' = -w^2 u. */
    for (int i = 0; i < 2; i++) {
        f[i] = 0.0;
        for (int j = 0; j < 2; j++)
            f[i] += (c.k[i][j] + I * w * c.c[i][j] - w * w * c.m[i][j]) * uv[j];
    }
    *fx = f[0];
    *fy = f[1];
}

void core_orbit_axes(
    double complex X, double complex Y, double *major, double *minor, int *direction)
{
    /* x + i y = R_f e^{iwt} + R_b e^{-iwt} with R_f = (X + iY)/2, R_b = conj(X - iY)/2: a
     * forward and a backward circle; the ellipse's semi-axes are |R_f| +- |R_b|. */
    double rf = cabs(X + I * Y) / 2.0, rb = cabs(X - I * Y) / 2.0;
    *major = rf + rb;
    *minor = fabs(rf - rb);
    if (*minor <= ORBIT_LINE_RTOL * *major)
        *direction = 0;
    else
        *direction = rf > rb ? 1 : -1;
}

void core_unbalance_support_force(
    const core_unbalance *ub, size_t speed, size_t bearing, double complex *fx, double complex *fy)
{
    const core_unit *u = core_model_unit(ub->model);
    size_t ds = bearing < u->n_bearings ? core_model_support_dof(ub->model, bearing) : (size_t)-1;
    if (speed >= ub->n_speeds || ds == (size_t)-1) {
        *fx = *fy = NAN;
        return;
    }
    double w = ub->omega[speed];
    const core_bearing *b = &u->bearings[bearing];
    const double complex *q = ub->q + speed * ub->n_dof;
    double complex f[2];
    /* K_s u_s + C_s u_s' with u_s' = i w u_s: what the bracket puts on its foundation */
    for (int i = 0; i < 2; i++) {
        f[i] = 0.0;
        for (int j = 0; j < 2; j++)
            f[i] += (b->support_k[i][j] + I * w * b->support_c[i][j]) * q[ds + (size_t)j];
    }
    *fx = f[0];
    *fy = f[1];
}
