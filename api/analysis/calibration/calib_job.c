/* api/analysis/calibration/calib_job.c — model_comparison, calibrate and pull_separation
 * (api/analysis/calibration/calib_int.h).
 *
 * calibrate: damped least squares (Levenberg-Marquardt, Marquardt's diagonal scaling) on the
 * residual r(p) = model loads - measured loads, per measured bearing [static x, static y,
 * Re X, Im X, Re Y, Im Y] (the last four when the record turns), in N, unweighted. The
 * parameters are p = [stator ecc x, y (m)], [ux, uy (m)] = e (cos phi, sin phi) of the
 * named body, [k scale] in that order, those chosen. The fit is core_lsq_solve (core/lsq.h:
 * central-difference Jacobian, damped normal equations through LAPACK, its default damping
 * schedule; the request sets max_iter and tol). Uncertainty: cov = s^2 (J^T J)^{-1} at the
 * solution with s^2 = |r|^2 / (m - p) (the usual linearised estimate; no std when m <= p).
 *
 * pull_separation (paper A Fig 5): the pull of an eccentric rotor grows with the square of
 * the air-gap flux density, and the flux with the excitation (field current, as a fraction
 * of rated; linear magnetic circuit). So a bearing load quantity q measured at excitations
 * E_i is regressed as q = a + b E^2: a, the excitation-independent intercept, is the
 * mechanical part (mass unbalance, hydraulic loads), b E^2 the magnetic part. q is the 1x
 * orbit's major semi-axis ("1x") or the static load magnitude ("static"). A scalar model:
 * it assumes the magnetic and mechanical parts add in phase (as A's Fig 5 reads them). */
#include <complex.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

#include <cjson/cJSON.h>

#include "api/analysis/calibration/calib_int.h"
#include "api/analysis/measurement/meas_int.h"
#include "api/json_build.h"
#include "api/units.h"
#include "core/fe.h"
#include "core/linearize.h"
#include "core/lsq.h"
#include "core/mem.h"
#include "core/static.h"
#include "core/unbalance.h"

#define MAX_BRG 32
#define MAX_P   5

struct api_calib_job {
    const api_unit *unit;
    api_calib_request *req;
    cJSON *result;
};

static core_code oom(core_err *err)
{
    return core_err_set(err, CORE_E_NOMEM, "calibrate", "out of memory");
}

void api_calib_params_of(const core_unit *u, size_t body, api_calib_params *p)
{
    memset(p, 0, sizeof *p);
    p->ecc_x = u->has_generator ? u->generator.stator_ecc_x : 0;
    p->ecc_y = u->has_generator ? u->generator.stator_ecc_y : 0;
    p->body = body;
    if (body < u->n_bodies) {
        p->ux = u->bodies[body].unb_eccentricity * cos(u->bodies[body].unb_phase);
        p->uy = u->bodies[body].unb_eccentricity * sin(u->bodies[body].unb_phase);
    }
    p->k_scale = 1;
    p->scaled = u->n_bearings >= 32 ? 0xffffffffu : (1u << u->n_bearings) - 1u;
}

core_code api_calib_predict(const core_unit *u,
                            unsigned mask,
                            const api_calib_params *p,
                            double omega,
                            double *stat,
                            double complex *dyn,
                            core_err *err)
{
    core_unit cu = *u;
    core_rigid_body *bodies = NULL;
    core_bearing *brg = NULL;
    core_bearing_coef *tab = NULL;
    core_model *model = NULL;
    core_static_ws *ws = NULL;
    core_static_result *res = NULL;
    core_linearized *lin = NULL;
    core_unbalance *ub = NULL;
    core_code rc = CORE_OK;
    size_t nb = u->n_bearings;
    if ((mask & API_CALIB_P_STATOR_ECC) && cu.has_generator) {
        cu.generator.stator_ecc_x = p->ecc_x;
        cu.generator.stator_ecc_y = p->ecc_y;
    }
    if ((mask & API_CALIB_P_UNBALANCE) && p->body < u->n_bodies) {
        bodies = core_malloc(u->n_bodies * sizeof *bodies);
        if (!bodies) {
            rc = oom(err);
            goto out;
        }
        memcpy(bodies, u->bodies, u->n_bodies * sizeof *bodies);
        bodies[p->body].unb_eccentricity = hypot(p->ux, p->uy);
        bodies[p->body].unb_phase = atan2(p->uy, p->ux);
        cu.bodies = bodies;
    }
    if (mask & API_CALIB_P_STIFFNESS) {
        if (!(p->k_scale > 0) || !isfinite(p->k_scale)) {
            rc = core_err_set(err, CORE_E_INVALID, "bearing_stiffness_scale",
                              "the stiffness scale must be positive (got %g)", p->k_scale);
            goto out;
        }
        size_t rows = 0;
        for (size_t b = 0; b < nb; b++)
            rows += u->bearings[b].n_table;
        brg = core_malloc((nb ? nb : 1) * sizeof *brg);
        tab = core_malloc((rows ? rows : 1) * sizeof *tab);
        if (!brg || !tab) {
            rc = oom(err);
            goto out;
        }
        memcpy(brg, u->bearings, nb * sizeof *brg);
        size_t off = 0;
        for (size_t b = 0; b < nb; b++) {
            double s = (b < 32 && ((p->scaled >> b) & 1u)) ? p->k_scale : 1.0;
            for (int i = 0; i < 4; i++)
                brg[b].coef.k[i / 2][i % 2] *= s;
            if (brg[b].n_table) {
                memcpy(tab + off, u->bearings[b].table, brg[b].n_table * sizeof *tab);
                for (size_t j = 0; j < brg[b].n_table; j++)
                    for (int i = 0; i < 4; i++)
                        tab[off + j].k[i / 2][i % 2] *= s;
                brg[b].table = tab + off;
                off += brg[b].n_table;
            }
        }
        cu.bearings = brg;
    }
    rc = core_model_create(&cu, &model, err);
    if (rc != CORE_OK)
        goto out;
    ws = core_static_ws_create(model, err);
    res = ws ? core_static_result_create(model, 1, err) : NULL;
    if (!res) {
        rc = err && err->code ? err->code : CORE_E_NOMEM;
        goto out;
    }
    rc = core_static_solve(model, omega, NULL, NULL, ws, NULL, NULL, res, err);
    if (rc != CORE_OK)
        goto out;
    if (!res->found) {
        rc = core_err_set(err, CORE_E_NOCONV, "stationary point",
                          "the model has no stationary point at full load (fold at load "
                          "factor %.4g)",
                          res->load_factor);
        goto out;
    }
    for (size_t b = 0; b < 2 * nb; b++) {
        stat[b] = res->bearing_load[b];
        dyn[b] = 0;
    }
    if (omega > 0) {
        const core_model *am = model;
        if (cu.has_generator && cu.generator.model == CORE_UMP_NONLINEAR) {
            /* the 1x response about the stationary point (MODEL §5) */
            rc = core_linearized_create(model, NULL, &lin, err);
            if (rc != CORE_OK)
                goto out;
            am = core_linearized_model(lin);
        }
        rc = core_unbalance_create(am, &omega, 1, &ub, err);
        if (rc == CORE_OK)
            rc = core_unbalance_run_range(ub, 0, 1, NULL, NULL, err);
        if (rc != CORE_OK)
            goto out;
        for (size_t b = 0; b < nb; b++)
            core_unbalance_bearing_force(ub, 0, b, &dyn[2 * b], &dyn[2 * b + 1]);
    }
out:
    core_unbalance_destroy(ub);
    core_linearized_destroy(lin);
    core_static_result_destroy(res);
    core_static_ws_destroy(ws);
    core_model_destroy(model);
    core_free(tab);
    core_free(brg);
    core_free(bodies);
    return rc;
}

/* ---- measured loads: the bearing_load analysis on the record --------------------------- */

static double num(const cJSON *o, const char *a, const char *b)
{
    const cJSON *x = cJSON_GetObjectItemCaseSensitive(o, a);
    if (b)
        x = cJSON_GetObjectItemCaseSensitive(x, b);
    return cJSON_IsNumber(x) ? x->valuedouble : NAN;
}

/* The bearing_load job of m (validated; run when run != 0). */
static core_code load_job(const api_unit *unit,
                          const api_measurement *m,
                          const api_measurement *ref,
                          double lowpass_hz,
                          api_meas_job **out,
                          api_report *rep)
{
    cJSON *req = cJSON_CreateObject();
    api_meas_request *mr = NULL;
    core_code rc = CORE_OK;
    if (!req || !cJSON_AddStringToObject(req, "type", "bearing_load") ||
        !cJSON_AddNumberToObject(req, "measurement_id", 1) ||
        (ref && !cJSON_AddNumberToObject(req, "reference_measurement_id", 1)) ||
        (lowpass_hz >= 0 && !cJSON_AddNumberToObject(req, "lowpass_hz", lowpass_hz)))
        rc = api_report_add(rep, CORE_E_NOMEM, "", "out of memory");
    if (rc == CORE_OK)
        rc = api_meas_request_parse(req, unit, m, ref, &mr, rep);
    cJSON_Delete(req);
    if (rc != CORE_OK)
        return rc;
    return api_meas_job_create(unit, mr, out, rep);
}

core_code api_calib_measured(const api_unit *unit,
                             const api_measurement *m,
                             const api_measurement *ref,
                             double lowpass_hz,
                             api_calib_meas *out,
                             size_t max,
                             size_t *n,
                             api_report *rep)
{
    *n = 0;
    api_meas_job *mj = NULL;
    cJSON *doc = NULL;
    core_err e;
    core_err_clear(&e);
    core_code rc = load_job(unit, m, ref, lowpass_hz, &mj, rep);
    if (rc != CORE_OK)
        return rc;
    rc = api_meas_job_run(mj, 0, api_meas_run_bearing_load, NULL, NULL, &e);
    if (rc == CORE_OK)
        rc = api_meas_job_finish(mj, &doc, &e); /* the bearing_load result, as a tree */
    if (rc != CORE_OK) {
        api_report_add_err(rep, &e);
        goto out;
    }
    const cJSON *bs = cJSON_GetObjectItemCaseSensitive(doc, "bearings"), *b;
    const core_unit *u = api_unit_core(unit);
    cJSON_ArrayForEach(b, bs)
    {
        const cJSON *name = cJSON_GetObjectItemCaseSensitive(b, "name");
        if (*n >= max || !cJSON_IsString(name))
            break;
        api_calib_meas *o = &out[*n];
        memset(o, 0, sizeof *o);
        o->bearing = (size_t)-1;
        for (size_t k = 0; k < u->n_bearings; k++)
            if (strcmp(u->bearings[k].name, name->valuestring) == 0)
                o->bearing = k;
        o->mean_x = num(b, "mean", "x");
        o->mean_y = num(b, "mean", "y");
        const cJSON *d;
        cJSON_ArrayForEach(d, cJSON_GetObjectItemCaseSensitive(b, "dynamic"))
        {
            const cJSON *l = cJSON_GetObjectItemCaseSensitive(d, "label");
            if (!cJSON_IsString(l) || strcmp(l->valuestring, "1x") != 0)
                continue;
            o->has_1x = 1;
            o->x1 = num(d, "x", "amp") * cexp(I * api_deg_to_rad(num(d, "x", "phase_deg")));
            o->y1 = num(d, "y", "amp") * cexp(I * api_deg_to_rad(num(d, "y", "phase_deg")));
        }
        if (o->bearing != (size_t)-1)
            (*n)++;
    }
out:
    cJSON_Delete(doc);
    api_meas_job_destroy(mj);
    return rc;
}

/* ---- job --------------------------------------------------------------------------------- */

void api_calib_job_destroy(api_calib_job *job)
{
    if (!job)
        return;
    cJSON_Delete(job->result);
    api_calib_request_destroy(job->req);
    core_free(job);
}

const char *api_calib_job_type(const api_calib_job *job)
{
    return job ? api_calib_type_name(job->req->type) : "";
}

core_code api_calib_job_create(const api_unit *unit,
                               api_calib_request *req,
                               api_calib_job **out,
                               api_report *rep)
{
    *out = NULL;
    api_calib_job *job = core_calloc(1, sizeof *job);
    if (!job) {
        api_calib_request_destroy(req);
        return api_report_add(rep, CORE_E_NOMEM, "", "out of memory");
    }
    job->unit = unit;
    job->req = req;
    /* the records must suit bearing_load (load channels, reference channels): checked by
     * making (not running) its job */
    size_t n = req->type == API_CALIB_PULL_SEPARATION ? req->n_set : 1;
    for (size_t i = 0; i < n; i++) {
        api_meas_job *mj = NULL;
        const api_measurement *m = req->type == API_CALIB_PULL_SEPARATION ? req->set[i] : req->meas;
        api_report sub;
        api_report_init(&sub);
        if (load_job(unit, m, req->ref, req->lowpass_hz, &mj, &sub) != CORE_OK) {
            for (size_t k = 0; k < sub.n; k++) {
                char p[160];
                if (req->type == API_CALIB_PULL_SEPARATION)
                    snprintf(p, sizeof p, "/measurements/%zu%s", i, sub.errors[k].where);
                else
                    snprintf(p, sizeof p, "%s", sub.errors[k].where);
                api_report_add(rep, sub.errors[k].code, p, "%s", sub.errors[k].detail);
            }
        }
        api_meas_job_destroy(mj);
    }
    if (req->type != API_CALIB_PULL_SEPARATION && !(req->meas->speed_rpm >= 0))
        api_report_add(rep, API_E_SCHEMA, "/measurement/speed_rpm", "must be >= 0");
    if (rep->n) {
        api_calib_job_destroy(job);
        return rep->code;
    }
    *out = job;
    return CORE_OK;
}

/* ---- result helpers ----------------------------------------------------------------------- */

static void add_num(cJSON *o, const char *key, double v, int *bad)
{
    if (!isfinite(v)) {
        if (!cJSON_AddNullToObject(o, key))
            *bad = 2;
        return;
    }
    if (!cJSON_AddNumberToObject(o, key, v))
        *bad = 2;
}

/* {"static": {"x", "y"}, "magnitude", "direction_deg", "1x": {"x": {"amp", "phase_deg"},
 * "y": {...}, "major", "minor"}} */
static void add_loads(cJSON *o,
                      const char *key,
                      double sx,
                      double sy,
                      int has_1x,
                      double complex x1,
                      double complex y1,
                      int *bad)
{
    cJSON *l = cJSON_AddObjectToObject(o, key);
    cJSON *s = l ? cJSON_AddObjectToObject(l, "static") : NULL;
    if (!s) {
        *bad = 2;
        return;
    }
    add_num(s, "x", sx, bad);
    add_num(s, "y", sy, bad);
    add_num(l, "magnitude", hypot(sx, sy), bad);
    add_num(l, "direction_deg", api_rad_to_deg(atan2(sy, sx)), bad);
    if (!has_1x)
        return;
    cJSON *d = cJSON_AddObjectToObject(l, "1x");
    cJSON *dx = d ? cJSON_AddObjectToObject(d, "x") : NULL;
    cJSON *dy = d ? cJSON_AddObjectToObject(d, "y") : NULL;
    if (!dy) {
        *bad = 2;
        return;
    }
    add_num(dx, "amp", cabs(x1), bad);
    add_num(dx, "phase_deg", api_rad_to_deg(carg(x1)), bad);
    add_num(dy, "amp", cabs(y1), bad);
    add_num(dy, "phase_deg", api_rad_to_deg(carg(y1)), bad);
    double major, minor;
    int dir;
    core_orbit_axes(x1, y1, &major, &minor, &dir);
    add_num(d, "major", major, bad);
    add_num(d, "minor", minor, bad);
}

static core_code finish_bad(int bad, core_err *err)
{
    return bad == 2 ? oom(err)
                    : core_err_set(err, CORE_E_NONFINITE, "calibrate", "a value is not finite");
}

/* Measured loads of the request's record into mm (errors into err). */
static core_code measure(const api_calib_job *job,
                         const api_measurement *m,
                         api_calib_meas *mm,
                         size_t *n,
                         core_err *err)
{
    api_report rep;
    api_report_init(&rep);
    core_code rc =
        api_calib_measured(job->unit, m, job->req->ref, job->req->lowpass_hz, mm, MAX_BRG, n, &rep);
    if (rc != CORE_OK) {
        *err = rep.errors[0];
        return rc;
    }
    if (*n == 0)
        return core_err_set(err, CORE_E_INVALID, "/measurement",
                            "the record gives no bearing load");
    return CORE_OK;
}

/* ---- model_comparison ------------------------------------------------------------------ */

static void add_bearings(cJSON *res,
                         const core_unit *u,
                         const api_calib_meas *mm,
                         size_t nm,
                         const double *st,
                         const double complex *dy,
                         int *bad)
{
    cJSON *arr = cJSON_AddArrayToObject(res, "bearings");
    for (size_t i = 0; arr && i < nm; i++) {
        size_t b = mm[i].bearing;
        cJSON *o = cJSON_CreateObject();
        if (!o || !cJSON_AddItemToArray(arr, o)) {
            cJSON_Delete(o);
            *bad = 2;
            return;
        }
        cJSON_AddStringToObject(o, "name", u->bearings[b].name);
        add_loads(o, "measured", mm[i].mean_x, mm[i].mean_y, mm[i].has_1x, mm[i].x1, mm[i].y1, bad);
        add_loads(o, "model", st[2 * b], st[2 * b + 1], mm[i].has_1x, dy[2 * b], dy[2 * b + 1],
                  bad);
        cJSON *d = cJSON_AddObjectToObject(o, "difference");
        if (!d) {
            *bad = 2;
            return;
        }
        /* model - measured */
        add_num(d, "static_x", st[2 * b] - mm[i].mean_x, bad);
        add_num(d, "static_y", st[2 * b + 1] - mm[i].mean_y, bad);
        if (mm[i].has_1x) {
            add_num(d, "1x_x", cabs(dy[2 * b] - mm[i].x1), bad);
            add_num(d, "1x_y", cabs(dy[2 * b + 1] - mm[i].y1), bad);
        }
    }
    if (!arr)
        *bad = 2;
}

static core_code run_comparison(api_calib_job *job, core_err *err)
{
    const api_measurement *m = job->req->meas;
    const core_unit *u = api_unit_core(job->unit);
    api_calib_meas mm[MAX_BRG];
    size_t nm = 0;
    double *st = core_calloc(2 * u->n_bearings + 1, sizeof *st);
    double complex *dy = core_calloc(2 * u->n_bearings + 1, sizeof *dy);
    cJSON *res = cJSON_CreateObject();
    int bad = 0;
    core_code rc = CORE_OK;
    if (!st || !dy || !res) {
        rc = oom(err);
        goto out;
    }
    rc = measure(job, m, mm, &nm, err);
    double omega = api_rpm_to_rad_s(m->speed_rpm);
    api_calib_params p;
    api_calib_params_of(u, 0, &p);
    if (rc == CORE_OK)
        rc = api_calib_predict(u, 0, &p, omega, st, dy, err);
    if (rc != CORE_OK)
        goto out;
    cJSON_AddStringToObject(res, "measurement", m->title);
    add_num(res, "speed_rpm", m->speed_rpm, &bad);
    cJSON *mo = cJSON_AddObjectToObject(res, "model");
    if (mo) {
        cJSON *se = cJSON_AddObjectToObject(mo, "stator_eccentricity");
        if (se) {
            add_num(se, "x", u->has_generator ? u->generator.stator_ecc_x : 0, &bad);
            add_num(se, "y", u->has_generator ? u->generator.stator_ecc_y : 0, &bad);
        }
        cJSON *lf = cJSON_AddObjectToObject(mo, "lateral_force");
        if (lf) {
            add_num(lf, "x", u->has_turbine ? u->turbine.lateral_fx : 0, &bad);
            add_num(lf, "y", u->has_turbine ? u->turbine.lateral_fy : 0, &bad);
        }
    }
    add_bearings(res, u, mm, nm, st, dy, &bad);
    if (bad) {
        rc = finish_bad(bad, err);
        goto out;
    }
    job->result = res;
    res = NULL;
out:
    cJSON_Delete(res);
    core_free(st);
    core_free(dy);
    return rc;
}

/* ---- calibrate --------------------------------------------------------------------------- */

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

static const char *const pnames[MAX_P] = {"stator_eccentricity_x", "stator_eccentricity_y",
                                          "unbalance_x", "unbalance_y", "bearing_stiffness_scale"};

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

static core_code
run_calibrate(api_calib_job *job, core_progress_fn progress, void *ctx, core_err *err)
{
    const api_calib_request *rq = job->req;
    const api_measurement *m = rq->meas;
    const core_unit *u = api_unit_core(job->unit);
    api_calib_meas mm[MAX_BRG];
    lm s;
    memset(&s, 0, sizeof s);
    size_t idx[MAX_P];
    double x[MAX_P], x0[MAX_P], typ[MAX_P], cov[MAX_P * MAX_P];
    double *r = NULL;
    cJSON *res = cJSON_CreateObject();
    int bad = 0;
    core_code rc = measure(job, m, mm, &s.nm, err);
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
        rc = oom(err);
        goto out;
    }
    /* start at the unit's values; typical sizes set the difference steps and tolerances */
    double gap = u->has_generator && u->generator.air_gap > 0 ? u->generator.air_gap : 1e-2;
    double full[MAX_P] = {s.base.ecc_x, s.base.ecc_y, s.base.ux, s.base.uy, s.base.k_scale};
    double tfull[MAX_P] = {0.01 * gap, 0.01 * gap, 1e-5, 1e-5, 1};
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
    add_num(res, "speed_rpm", m->speed_rpm, &bad);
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
        add_num(o, "initial", x0[k], &bad);
        add_num(o, "value", x[k], &bad);
        add_num(o, "std", has_cov ? sqrt(fmax(cov[k + k * np], 0)) : NAN, &bad);
    }
    if (rq->mask & API_CALIB_P_UNBALANCE) {
        size_t k = (rq->mask & API_CALIB_P_STATOR_ECC) ? 2 : 0;
        double ux = x[k], uy = x[k + 1], e = hypot(ux, uy);
        cJSON *ob = cJSON_AddObjectToObject(res, "unbalance");
        if (ob) {
            cJSON_AddStringToObject(ob, "body", rq->body);
            add_num(ob, "eccentricity", e, &bad);
            add_num(ob, "phase_deg", api_rad_to_deg(atan2(uy, ux)), &bad);
            add_num(ob, "m_e", u->bodies[rq->body_index].mass * e, &bad);
            if (has_cov && e > 0) {
                double sxx = cov[k + k * np], syy = cov[k + 1 + (k + 1) * np],
                       sxy = cov[k + (k + 1) * np];
                add_num(ob, "eccentricity_std",
                        sqrt(fmax(ux * ux * sxx + 2 * ux * uy * sxy + uy * uy * syy, 0)) / e, &bad);
                add_num(
                    ob, "phase_std_deg",
                    api_rad_to_deg(
                        sqrt(fmax(uy * uy * sxx - 2 * ux * uy * sxy + ux * ux * syy, 0)) / (e * e)),
                    &bad);
            }
        }
    }
    cJSON *ro = cJSON_AddObjectToObject(res, "residual");
    if (ro) {
        add_num(ro, "initial_rms", sqrt(f0 / (double)mres), &bad);
        add_num(ro, "rms", sqrt(f / (double)mres), &bad);
        add_num(ro, "norm", sqrt(f), &bad);
        add_num(ro, "count", (double)mres, &bad);
        add_num(ro, "dof", (double)mres - (double)np, &bad);
    }
    add_num(res, "iterations", it, &bad);
    cJSON_AddBoolToObject(res, "converged", converged);
    /* the fitted model's loads beside the measured ones */
    rc = resid(&s, x, r, err);
    if (rc != CORE_OK)
        goto out;
    add_bearings(res, u, mm, s.nm, s.st, s.dy, &bad);
    if (bad) {
        rc = finish_bad(bad, err);
        goto out;
    }
    job->result = res;
    res = NULL;
out:
    cJSON_Delete(res);
    core_free(r);
    core_free(s.st);
    core_free(s.dy);
    return rc;
}

/* ---- pull_separation --------------------------------------------------------------------- */

static core_code run_pull(api_calib_job *job, core_err *err)
{
    const api_calib_request *rq = job->req;
    const core_unit *u = api_unit_core(job->unit);
    size_t n = rq->n_set, nb = u->n_bearings;
    int use_1x = strcmp(rq->quantity, "1x") == 0, bad = 0;
    double *val = core_malloc((n * nb + 1) * sizeof *val);
    double *ex2 = core_malloc((n + 1) * sizeof *ex2);
    unsigned char *seen = core_calloc(nb + 1, 1);
    api_calib_meas mm[MAX_BRG];
    cJSON *res = cJSON_CreateObject();
    core_code rc = CORE_OK;
    if (!val || !ex2 || !seen || !res) {
        rc = oom(err);
        goto out;
    }
    for (size_t i = 0; i < n * nb; i++)
        val[i] = NAN;
    for (size_t i = 0; i < n; i++) {
        size_t nm = 0;
        ex2[i] = rq->excitation[i] * rq->excitation[i];
        rc = measure(job, rq->set[i], mm, &nm, err);
        if (rc != CORE_OK)
            goto out;
        for (size_t k = 0; k < nm; k++) {
            size_t b = mm[k].bearing;
            double major = NAN, minor;
            int dir;
            if (use_1x && mm[k].has_1x)
                core_orbit_axes(mm[k].x1, mm[k].y1, &major, &minor, &dir);
            val[i * nb + b] = use_1x ? major : hypot(mm[k].mean_x, mm[k].mean_y);
            seen[b]++;
        }
    }
    cJSON_AddStringToObject(res, "quantity", rq->quantity);
    cJSON_AddStringToObject(res, "model",
                            "q(E) = a + b E^2: a the mechanical part (excitation-independent "
                            "intercept), b E^2 the magnetic part (pull ~ flux^2 ~ excitation^2)");
    cJSON *arr = cJSON_AddArrayToObject(res, "bearings");
    double *y = val; /* reuse: the column of one bearing is gathered into ycol */
    double ycol[64];
    for (size_t b = 0; arr && b < nb; b++) {
        if (seen[b] != n)
            continue;
        for (size_t i = 0; i < n; i++) {
            ycol[i] = y[i * nb + b];
            if (!isfinite(ycol[i])) {
                rc = core_err_set(err, CORE_E_INVALID, "/measurements",
                                  "record %zu has no 1x load of bearing '%.60s' (it needs a "
                                  "running speed and at least two revolutions)",
                                  i, u->bearings[b].name);
                goto out;
            }
        }
        double a, sl, sa, sb, r2;
        rc = core_lsq_line(ex2, ycol, n, &a, &sl, &sa, &sb, &r2, err);
        if (rc != CORE_OK)
            goto out;
        cJSON *o = cJSON_CreateObject();
        if (!o || !cJSON_AddItemToArray(arr, o)) {
            cJSON_Delete(o);
            bad = 2;
            break;
        }
        cJSON_AddStringToObject(o, "name", u->bearings[b].name);
        add_num(o, "mechanical", a, &bad);
        add_num(o, "mechanical_std", sa, &bad);
        add_num(o, "magnetic_coefficient", sl, &bad);
        add_num(o, "magnetic_coefficient_std", sb, &bad);
        add_num(o, "r2", r2, &bad);
        cJSON *pts = cJSON_AddArrayToObject(o, "points");
        for (size_t i = 0; pts && i < n; i++) {
            cJSON *pt = cJSON_CreateObject();
            if (!pt || !cJSON_AddItemToArray(pts, pt)) {
                cJSON_Delete(pt);
                bad = 2;
                break;
            }
            cJSON_AddStringToObject(pt, "measurement", rq->set[i]->title);
            add_num(pt, "excitation", rq->excitation[i], &bad);
            add_num(pt, "value", ycol[i], &bad);
            add_num(pt, "magnetic", sl * ex2[i], &bad);
        }
    }
    if (!arr || bad) {
        rc = finish_bad(arr ? bad : 2, err);
        goto out;
    }
    job->result = res;
    res = NULL;
out:
    cJSON_Delete(res);
    core_free(val);
    core_free(ex2);
    core_free(seen);
    return rc;
}

/* ---- run / finish -------------------------------------------------------------------------- */

core_code api_calib_job_run(api_calib_job *job, core_progress_fn progress, void *ctx, core_err *err)
{
    if (job->result)
        return CORE_OK;
    if (progress && progress(ctx, 0.0))
        return core_err_set(err, CORE_E_CANCELLED, "job", "the job was cancelled");
    core_code rc;
    switch (job->req->type) {
    case API_CALIB_MODEL_COMPARISON:
        rc = run_comparison(job, err);
        break;
    case API_CALIB_CALIBRATE:
        rc = run_calibrate(job, progress, ctx, err);
        break;
    default:
        rc = run_pull(job, err);
        break;
    }
    if (rc == CORE_OK && progress && progress(ctx, 1.0))
        return core_err_set(err, CORE_E_CANCELLED, "job", "the job was cancelled");
    return rc;
}

core_code api_calib_job_finish(api_calib_job *job, cJSON **out, core_err *err)
{
    *out = NULL;
    if (!job->result)
        return core_err_set(err, CORE_E_INTERNAL, "api_job_finish", "the analysis has not run");
    *out = job->result; /* handed over: a job is finished once */
    job->result = NULL;
    return CORE_OK;
}
