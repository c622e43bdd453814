/* api/analysis/measurement/shaft_loads.c — shaft_loads (MODEL §9; T 38–45): axial force, torque,
 * bending moments and stress and power from shaft strain telemetry, as statistics. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include <cjson/cJSON.h>

#include "api/analysis/measurement/meas_int.h"
#include "api/units.h"
#include "core/measure.h"
#include "core/mem.h"
#include "core/signal.h"

static void stats_obj(cJSON *o, const char *key, const double *v, size_t n, int *bad)
{
    if (!v)
        return;
    core_series_stats st;
    core_series_stats_of(v, n, &st);
    cJSON *c = cJSON_AddObjectToObject(o, key);
    if (!c) {
        *bad = 2;
        return;
    }
    api_meas_num(c, "mean", st.mean, bad);
    api_meas_num(c, "std", st.std, bad);
    api_meas_num(c, "min", st.min, bad);
    api_meas_num(c, "max", st.max, bad);
}

core_code api_meas_run_shaft_loads(api_meas_job *job, core_err *err)
{
    const api_meas_request *r = job->req;
    const api_measurement *m = r->meas;
    size_t n = m->n_samples;
    const double *ax = NULL, *tv = NULL, *bxs = NULL, *bys = NULL;
    double dx = 1e9, dy = 1e9;
    for (size_t i = 0; i < m->n_channels; i++) {
        const api_channel *c = &m->channels[i];
        if (c->kind == API_CH_SHAFT_AXIAL && !ax)
            ax = c->samples;
        else if (c->kind == API_CH_SHAFT_TORSION && !tv)
            tv = c->samples;
        else if (c->kind == API_CH_SHAFT_BENDING) {
            double a = isfinite(c->angle_deg) ? c->angle_deg : 0;
            double ex = fabs(remainder(a, 180)), ey = fabs(remainder(a - 90, 180));
            if (ex <= ey && ex < dx) {
                dx = ex;
                bxs = c->samples;
            } else if (ey < ex && ey < dy) {
                dy = ey;
                bys = c->samples;
            }
        }
    }
    if (!ax && !tv && !bxs && !bys)
        return core_err_set(err, CORE_E_INVALID, "/measurement/channels",
                            "the measurement has no shaft_strain_* channel");
    core_shaft_section sec = {r->ro, r->ri, r->e, r->nu};
    double *buf = core_calloc(6 * n, sizeof *buf);
    cJSON *res = cJSON_CreateObject();
    core_code rc = CORE_OK;
    int bad = 0;
    if (!buf || !res) {
        rc = api_meas_oom(err);
        goto out;
    }
    core_shaft_loads out = {ax ? buf : NULL,
                            tv ? buf + n : NULL,
                            bxs ? buf + 2 * n : NULL,
                            bys ? buf + 3 * n : NULL,
                            bxs && bys ? buf + 4 * n : NULL,
                            tv ? buf + 5 * n : NULL};
    rc = core_measure_shaft_loads(&sec, n, ax, tv, bxs, bys, api_rpm_to_rad_s(m->speed_rpm), &out,
                                  err);
    if (rc != CORE_OK)
        goto out;
    cJSON_AddStringToObject(res, "measurement", m->title);
    api_meas_num(res, "speed_rpm", m->speed_rpm, &bad);
    cJSON *so = cJSON_AddObjectToObject(res, "section");
    if (so) {
        api_meas_num(so, "outer_radius", sec.r_outer, &bad);
        api_meas_num(so, "inner_radius", sec.r_inner, &bad);
        api_meas_num(so, "E", sec.e, &bad);
        api_meas_num(so, "nu", sec.nu, &bad);
    }
    stats_obj(res, "axial_force", out.f_axial, n, &bad);
    stats_obj(res, "torque", out.m_torsion, n, &bad);
    stats_obj(res, "bending_moment_x", out.m_bend_x, n, &bad);
    stats_obj(res, "bending_moment_y", out.m_bend_y, n, &bad);
    stats_obj(res, "bending_stress", out.sigma_bend, n, &bad);
    stats_obj(res, "power", out.power, n, &bad);
    if (bad) {
        rc = bad == 2 ? api_meas_oom(err)
                      : core_err_set(err, CORE_E_NONFINITE, "shaft_loads", "a value is not finite");
        goto out;
    }
    job->result = res;
    res = NULL;
out:
    cJSON_Delete(res);
    core_free(buf);
    return rc;
}
