/* api/analysis/calibration/calib_job.c — the job the calibration analyses share
 * (api/analysis/calibration/calib_int.h): the model's loads at given parameters
 * (api_calib_predict), the measured loads of a record through the measurement family's
 * bearing_load job (api_calib_measured), the checks of the records, result members and the
 * one-chunk run around an analysis' own run function (model_comparison.c, calibrate.c,
 * pull_separation.c; their rows in calibration.c). */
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

core_code api_calib_oom(core_err *err)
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
            rc = api_calib_oom(err);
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
            rc = api_calib_oom(err);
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
    /* the stationary point alone: the loads are core_static_solve's bit for bit, without the
     * eigen-analysis of the linearization that no calibration result reads (core/static.h) */
    rc = core_static_solve_point(model, omega, NULL, NULL, ws, NULL, NULL, res, err);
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
    size_t n = req->series ? req->n_set : 1;
    for (size_t i = 0; i < n; i++) {
        api_meas_job *mj = NULL;
        const api_measurement *m = req->series ? req->set[i] : req->meas;
        api_report sub;
        api_report_init(&sub);
        if (load_job(unit, m, req->ref, req->lowpass_hz, &mj, &sub) != CORE_OK) {
            for (size_t k = 0; k < sub.n; k++) {
                char p[160];
                if (req->series)
                    snprintf(p, sizeof p, "/measurements/%zu%s", i, sub.errors[k].where);
                else
                    snprintf(p, sizeof p, "%s", sub.errors[k].where);
                api_report_add(rep, sub.errors[k].code, p, "%s", sub.errors[k].detail);
            }
        }
        api_meas_job_destroy(mj);
    }
    if (!req->series && !(req->meas->speed_rpm >= 0))
        api_report_add(rep, API_E_SCHEMA, "/measurement/speed_rpm", "must be >= 0");
    if (rep->n) {
        api_calib_job_destroy(job);
        return rep->code;
    }
    *out = job;
    return CORE_OK;
}

/* ---- result helpers ----------------------------------------------------------------------- */

void api_calib_num(cJSON *o, const char *key, double v, int *bad)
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
void api_calib_loads(cJSON *o,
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
    api_calib_num(s, "x", sx, bad);
    api_calib_num(s, "y", sy, bad);
    api_calib_num(l, "magnitude", hypot(sx, sy), bad);
    api_calib_num(l, "direction_deg", api_rad_to_deg(atan2(sy, sx)), bad);
    if (!has_1x)
        return;
    cJSON *d = cJSON_AddObjectToObject(l, "1x");
    cJSON *dx = d ? cJSON_AddObjectToObject(d, "x") : NULL;
    cJSON *dy = d ? cJSON_AddObjectToObject(d, "y") : NULL;
    if (!dy) {
        *bad = 2;
        return;
    }
    api_calib_num(dx, "amp", cabs(x1), bad);
    api_calib_num(dx, "phase_deg", api_rad_to_deg(carg(x1)), bad);
    api_calib_num(dy, "amp", cabs(y1), bad);
    api_calib_num(dy, "phase_deg", api_rad_to_deg(carg(y1)), bad);
    double major, minor;
    int dir;
    core_orbit_axes(x1, y1, &major, &minor, &dir);
    api_calib_num(d, "major", major, bad);
    api_calib_num(d, "minor", minor, bad);
}

core_code api_calib_finish_bad(int bad, core_err *err)
{
    return bad == 2 ? api_calib_oom(err)
                    : core_err_set(err, CORE_E_NONFINITE, "calibrate", "a value is not finite");
}

/* Measured loads of the request's record into mm (errors into err). */
core_code api_calib_measure(const api_calib_job *job,
                            const api_measurement *m,
                            api_calib_meas *mm,
                            size_t *n,
                            core_err *err)
{
    api_report rep;
    api_report_init(&rep);
    core_code rc = api_calib_measured(job->unit, m, job->req->ref, job->req->lowpass_hz, mm,
                                      API_CALIB_MAX_BRG, n, &rep);
    if (rc != CORE_OK) {
        *err = rep.errors[0];
        return rc;
    }
    if (*n == 0)
        return core_err_set(err, CORE_E_INVALID, "/measurement",
                            "the record gives no bearing load");
    return CORE_OK;
}

/* res's "bearings": measured and model loads (st, dy) of the nm measured bearings and their
 * difference (model_comparison, calibrate). */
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
        api_calib_loads(o, "measured", mm[i].mean_x, mm[i].mean_y, mm[i].has_1x, mm[i].x1, mm[i].y1,
                        bad);
        api_calib_loads(o, "model", st[2 * b], st[2 * b + 1], mm[i].has_1x, dy[2 * b],
                        dy[2 * b + 1], bad);
        cJSON *d = cJSON_AddObjectToObject(o, "difference");
        if (!d) {
            *bad = 2;
            return;
        }
        /* model - measured */
        api_calib_num(d, "static_x", st[2 * b] - mm[i].mean_x, bad);
        api_calib_num(d, "static_y", st[2 * b + 1] - mm[i].mean_y, bad);
        if (mm[i].has_1x) {
            api_calib_num(d, "1x_x", cabs(dy[2 * b] - mm[i].x1), bad);
            api_calib_num(d, "1x_y", cabs(dy[2 * b + 1] - mm[i].y1), bad);
        }
    }
    if (!arr)
        *bad = 2;
}

core_code api_calib_end(api_calib_job *job,
                        cJSON **res,
                        const api_calib_meas *mm,
                        size_t nm,
                        const double *st,
                        const double complex *dy,
                        int bad,
                        core_err *err)
{
    add_bearings(*res, api_unit_core(job->unit), mm, nm, st, dy, &bad);
    if (bad)
        return api_calib_finish_bad(bad, err);
    job->result = *res;
    *res = NULL;
    return CORE_OK;
}

/* ---- run / finish -------------------------------------------------------------------------- */

core_code api_calib_job_run(
    api_calib_job *job, api_calib_run_fn run, core_progress_fn progress, void *ctx, core_err *err)
{
    if (job->result)
        return CORE_OK;
    if (progress && progress(ctx, 0.0))
        return core_err_set(err, CORE_E_CANCELLED, "job", "the job was cancelled");
    core_code rc = run(job, progress, ctx, err);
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
