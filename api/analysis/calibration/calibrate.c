/* api/analysis/calibration/calibrate.c — calibrate: unit parameters fitted to a record.
 *
 * calibrate: damped least squares (Levenberg-Marquardt, Marquardt's diagonal scaling) on the
 * residual r(p) = model loads - measured loads, per measured bearing [static x, static y,
 * Re X, Im X, Re Y, Im Y] (the last four when the record turns), in N, unweighted. The
 * parameters are p = [stator ecc x, y (m)], [ux, uy (m)] = e (cos phi, sin phi) of the
 * named body, [k scale] in that order, those chosen. The fit is core_lsq_solve (core/lsq.h:
 * central-difference Jacobian, damped normal equations through LAPACK, its default damping
 * schedule; the request sets max_iter and tol). Uncertainty: cov = s^2 (J^T J)^{-1} at the
 * solution with s^2 = |r|^2 / (m - p) (the usual linearised estimate; no std when m <= p). */
#include <complex.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

#include <cjson/cJSON.h>

#include "api/analysis/calibration/calib_int.h"
#include "api/units.h"
#include "core/lsq.h"
#include "core/mem.h"

typedef struct lm {
    const core_unit *u;
    unsigned mask;
    api_calib_params base;
    double omega;
    const api_calib_meas *mm;
    size_t nm, m, np;
    double *st;
    double complex *dy;
} lm;

static void unpack(const lm *s, const double *x, api_calib_params *p)
{
    *p = s->base;
    size_t k = 0;
    if (s->mask & API_CALIB_P_STATOR_ECC) {
        p->ecc_x = x[k++];
        p->ecc_y = x[k++];
    }
    if (s->mask & API_CALIB_P_UNBALANCE) {
        p->ux = x[k++];
        p->uy = x[k++];
    }
    if (s->mask & API_CALIB_P_STIFFNESS)
        p->k_scale = x[k++];
}

/* r (s->m) = model - measured at x (a core_lsq_fn). */
static core_code resid(void *ctx, const double *x, double *r, core_err *err)
{
    const lm *s = ctx;
    api_calib_params p;
    unpack(s, x, &p);
    core_code rc = api_calib_predict(s->u, s->mask, &p, s->omega, s->st, s->dy, err);
    if (rc != CORE_OK)
        return rc;
    size_t k = 0;
    for (size_t i = 0; i < s->nm; i++) {
        size_t b = s->mm[i].bearing;
        r[k++] = s->st[2 * b] - s->mm[i].mean_x;
        r[k++] = s->st[2 * b + 1] - s->mm[i].mean_y;
        if (s->mm[i].has_1x) {
            double complex dx = s->dy[2 * b] - s->mm[i].x1, dyy = s->dy[2 * b + 1] - s->mm[i].y1;
            r[k++] = creal(dx);
            r[k++] = cimag(dx);
            r[k++] = creal(dyy);
            r[k++] = cimag(dyy);
        }
    }
    return CORE_OK;
}

static const char *const pnames[API_CALIB_MAX_P] = {"stator_eccentricity_x",
                                                    "stator_eccentricity_y", "unbalance_x",
                                                    "unbalance_y", "bearing_stiffness_scale"};

/* Which named parameters are active, in the order of x. */
static size_t active(unsigned mask, size_t *idx)
{
    size_t np = 0;
    if (mask & API_CALIB_P_STATOR_ECC) {
        idx[np++] = 0;
        idx[np++] = 1;
    }
    if (mask & API_CALIB_P_UNBALANCE) {
        idx[np++] = 2;
        idx[np++] = 3;
    }
    if (mask & API_CALIB_P_STIFFNESS)
        idx[np++] = 4;
    return np;
}

/* res's "unbalance": the fitted eccentricity of the named body, its phase, m e and their
 * linearised std (from cov, np x np, when has_cov). */
static void add_unbalance(cJSON *res,
                          const api_calib_request *rq,
                          const core_unit *u,
                          const double *x,
                          const double *cov,
                          size_t np,
                          int has_cov,
                          int *bad)
{
    size_t k = (rq->mask & API_CALIB_P_STATOR_ECC) ? 2 : 0;
    double ux = x[k], uy = x[k + 1], e = hypot(ux, uy);
    cJSON *ob = cJSON_AddObjectToObject(res, "unbalance");
    if (ob) {
        cJSON_AddStringToObject(ob, "body", rq->body);
        api_calib_num(ob, "eccentricity", e, bad);
        api_calib_num(ob, "phase_deg", api_rad_to_deg(atan2(uy, ux)), bad);
        api_calib_num(ob, "m_e", u->bodies[rq->body_index].mass * e, bad);
        if (has_cov && e > 0) {
            double sxx = cov[k + k * np], syy = cov[k + 1 + (k + 1) * np],
                   sxy = cov[k + (k + 1) * np];
            api_calib_num(ob, "eccentricity_std",
                          sqrt(fmax(ux * ux * sxx + 2 * ux * uy * sxy + uy * uy * syy, 0)) / e,
                          bad);
            api_calib_num(
                ob, "phase_std_deg",
                api_rad_to_deg(sqrt(fmax(uy * uy * sxx - 2 * ux * uy * sxy + ux * ux * syy, 0)) /
                               (e * e)),
                bad);
        }
    }
}

core_code
api_calib_run_calibrate(api_calib_job *job, core_progress_fn progress, void *ctx, core_err *err)
{
    const api_calib_request *rq = job->req;
    const api_measurement *m = rq->meas;
    const core_unit *u = api_unit_core(job->unit);
    api_calib_meas mm[API_CALIB_MAX_BRG];
    lm s;
    memset(&s, 0, sizeof s);
    size_t idx[API_CALIB_MAX_P];
    double x[API_CALIB_MAX_P], x0[API_CALIB_MAX_P], typ[API_CALIB_MAX_P],
        cov[API_CALIB_MAX_P * API_CALIB_MAX_P];
    double *r = NULL;
    cJSON *res = cJSON_CreateObject();
    int bad = 0;
    core_code rc = api_calib_measure(job, m, mm, &s.nm, err);
    if (rc != CORE_OK)
        goto out;
    s.u = u;
    s.mask = rq->mask;
    s.omega = api_rpm_to_rad_s(m->speed_rpm);
    s.mm = mm;
    api_calib_params_of(u, rq->body_index, &s.base);
    s.base.scaled = rq->scaled;
    for (size_t i = 0; i < s.nm; i++)
        s.m += mm[i].has_1x ? 6 : 2;
    s.np = active(rq->mask, idx);
    size_t np = s.np, mres = s.m;
    r = core_malloc(mres * sizeof *r);
    s.st = core_calloc(2 * u->n_bearings + 1, sizeof *s.st);
    s.dy = core_calloc(2 * u->n_bearings + 1, sizeof *s.dy);
    if (!res || !r || !s.st || !s.dy) {
        rc = api_calib_oom(err);
        goto out;
    }
    /* start at the unit's values; typical sizes set the difference steps and tolerances */
    double gap = u->has_generator && u->generator.air_gap > 0 ? u->generator.air_gap : 1e-2;
    double full[API_CALIB_MAX_P] = {s.base.ecc_x, s.base.ecc_y, s.base.ux, s.base.uy,
                                    s.base.k_scale};
    double tfull[API_CALIB_MAX_P] = {0.01 * gap, 0.01 * gap, 1e-5, 1e-5, 1};
    for (size_t k = 0; k < np; k++) {
        x[k] = x0[k] = full[idx[k]];
        typ[k] = fmax(fabs(x[k]), tfull[idx[k]]);
    }
    core_lsq_opts opt;
    core_lsq_opts_init(&opt);
    opt.max_iter = rq->max_iter;
    opt.tol = rq->tol;
    core_lsq_result fit;
    rc = core_lsq_solve(resid, &s, mres, np, x, typ, &opt, progress, ctx, r, cov, &fit, err);
    if (rc == CORE_E_SINGULAR && fit.singular < np) {
        core_err_clear(err);
        rc = core_err_set(err, CORE_E_SINGULAR, "/parameters",
                          "%s does not influence the measured loads", pnames[idx[fit.singular]]);
    } else if (rc == CORE_E_CANCELLED) {
        core_err_clear(err);
        rc = core_err_set(err, CORE_E_CANCELLED, "job", "the job was cancelled");
    }
    if (rc != CORE_OK)
        goto out;
    double f = fit.f, f0 = fit.f0;
    int it = fit.iterations, converged = fit.converged, has_cov = fit.cov_ok;
    cJSON_AddStringToObject(res, "measurement", m->title);
    api_calib_num(res, "speed_rpm", m->speed_rpm, &bad);
    cJSON *pa = cJSON_AddArrayToObject(res, "parameters");
    for (size_t k = 0; pa && k < np; k++) {
        cJSON *o = cJSON_CreateObject();
        if (!o || !cJSON_AddItemToArray(pa, o)) {
            cJSON_Delete(o);
            bad = 2;
            break;
        }
        cJSON_AddStringToObject(o, "name", pnames[idx[k]]);
        cJSON_AddStringToObject(o, "unit", idx[k] == 4 ? "1" : "m");
        api_calib_num(o, "initial", x0[k], &bad);
        api_calib_num(o, "value", x[k], &bad);
        api_calib_num(o, "std", has_cov ? sqrt(fmax(cov[k + k * np], 0)) : NAN, &bad);
    }
    if (rq->mask & API_CALIB_P_UNBALANCE)
        add_unbalance(res, rq, u, x, cov, np, has_cov, &bad);
    cJSON *ro = cJSON_AddObjectToObject(res, "residual");
    if (ro) {
        api_calib_num(ro, "initial_rms", sqrt(f0 / (double)mres), &bad);
        api_calib_num(ro, "rms", sqrt(f / (double)mres), &bad);
        api_calib_num(ro, "norm", sqrt(f), &bad);
        api_calib_num(ro, "count", (double)mres, &bad);
        api_calib_num(ro, "dof", (double)mres - (double)np, &bad);
    }
    api_calib_num(res, "iterations", it, &bad);
    cJSON_AddBoolToObject(res, "converged", converged);
    /* the fitted model's loads beside the measured ones */
    rc = resid(&s, x, r, err);
    if (rc != CORE_OK)
        goto out;
    rc = api_calib_end(job, &res, mm, s.nm, s.st, s.dy, bad, err);
out:
    cJSON_Delete(res);
    core_free(r);
    core_free(s.st);
    core_free(s.dy);
    return rc;
}
