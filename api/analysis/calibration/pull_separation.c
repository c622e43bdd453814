/* api/analysis/calibration/pull_separation.c — pull_separation: the magnetic pull separated from
 * records at several excitations.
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
#include "api/units.h"
#include "core/lsq.h"
#include "core/mem.h"
#include "core/unbalance.h"

core_code api_calib_run_pull_separation(api_calib_job *job,
                                        core_progress_fn progress,
                                        void *ctx,
                                        core_err *err)
{
    (void)progress;
    (void)ctx;
    const api_calib_request *rq = job->req;
    const core_unit *u = api_unit_core(job->unit);
    size_t n = rq->n_set, nb = u->n_bearings;
    int use_1x = strcmp(rq->quantity, "1x") == 0, bad = 0;
    double *val = core_malloc((n * nb + 1) * sizeof *val);
    double *ex2 = core_malloc((n + 1) * sizeof *ex2);
    unsigned char *seen = core_calloc(nb + 1, 1);
    api_calib_meas mm[API_CALIB_MAX_BRG];
    cJSON *res = cJSON_CreateObject();
    core_code rc = CORE_OK;
    if (!val || !ex2 || !seen || !res) {
        rc = api_calib_oom(err);
        goto out;
    }
    for (size_t i = 0; i < n * nb; i++)
        val[i] = NAN;
    for (size_t i = 0; i < n; i++) {
        size_t nm = 0;
        ex2[i] = rq->excitation[i] * rq->excitation[i];
        rc = api_calib_measure(job, rq->set[i], mm, &nm, err);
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
        api_calib_num(o, "mechanical", a, &bad);
        api_calib_num(o, "mechanical_std", sa, &bad);
        api_calib_num(o, "magnetic_coefficient", sl, &bad);
        api_calib_num(o, "magnetic_coefficient_std", sb, &bad);
        api_calib_num(o, "r2", r2, &bad);
        cJSON *pts = cJSON_AddArrayToObject(o, "points");
        for (size_t i = 0; pts && i < n; i++) {
            cJSON *pt = cJSON_CreateObject();
            if (!pt || !cJSON_AddItemToArray(pts, pt)) {
                cJSON_Delete(pt);
                bad = 2;
                break;
            }
            cJSON_AddStringToObject(pt, "measurement", rq->set[i]->title);
            api_calib_num(pt, "excitation", rq->excitation[i], &bad);
            api_calib_num(pt, "value", ycol[i], &bad);
            api_calib_num(pt, "magnetic", sl * ex2[i], &bad);
        }
    }
    if (!arr || bad) {
        rc = api_calib_finish_bad(arr ? bad : 2, err);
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
