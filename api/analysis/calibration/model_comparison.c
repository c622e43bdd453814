/* api/analysis/calibration/model_comparison.c — model_comparison: the model's bearing loads
 * (static and 1x) beside those measured in a record (api_calib_measured), bearing by bearing. */
#include <complex.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

#include <cjson/cJSON.h>

#include "api/analysis/calibration/calib_int.h"
#include "api/units.h"
#include "core/mem.h"

core_code api_calib_run_model_comparison(api_calib_job *job,
                                         core_progress_fn progress,
                                         void *ctx,
                                         core_err *err)
{
    (void)progress;
    (void)ctx;
    const api_measurement *m = job->req->meas;
    const core_unit *u = api_unit_core(job->unit);
    api_calib_meas mm[API_CALIB_MAX_BRG];
    size_t nm = 0;
    double *st = core_calloc(2 * u->n_bearings + 1, sizeof *st);
    double complex *dy = core_calloc(2 * u->n_bearings + 1, sizeof *dy);
    cJSON *res = cJSON_CreateObject();
    int bad = 0;
    core_code rc = CORE_OK;
    if (!st || !dy || !res) {
        rc = api_calib_oom(err);
        goto out;
    }
    rc = api_calib_measure(job, m, mm, &nm, err);
    double omega = api_rpm_to_rad_s(m->speed_rpm);
    api_calib_params p;
    api_calib_params_of(u, 0, &p);
    if (rc == CORE_OK)
        rc = api_calib_predict(u, 0, &p, omega, st, dy, err);
    if (rc != CORE_OK)
        goto out;
    cJSON_AddStringToObject(res, "measurement", m->title);
    api_calib_num(res, "speed_rpm", m->speed_rpm, &bad);
    cJSON *mo = cJSON_AddObjectToObject(res, "model");
    if (mo) {
        cJSON *se = cJSON_AddObjectToObject(mo, "stator_eccentricity");
        if (se) {
            api_calib_num(se, "x", u->has_generator ? u->generator.stator_ecc_x : 0, &bad);
            api_calib_num(se, "y", u->has_generator ? u->generator.stator_ecc_y : 0, &bad);
        }
        cJSON *lf = cJSON_AddObjectToObject(mo, "lateral_force");
        if (lf) {
            api_calib_num(lf, "x", u->has_turbine ? u->turbine.lateral_fx : 0, &bad);
            api_calib_num(lf, "y", u->has_turbine ? u->turbine.lateral_fy : 0, &bad);
        }
    }
    rc = api_calib_end(job, &res, mm, nm, st, dy, bad, err);
out:
    cJSON_Delete(res);
    core_free(st);
    core_free(dy);
    return rc;
}
