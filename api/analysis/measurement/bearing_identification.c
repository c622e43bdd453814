/* api/analysis/measurement/bearing_identification.c — bearing_identification (MODEL §9; paper C):
 * a bearing's stiffness k and damping c from its measured loads and the shaft orbit of two
 * displacement probes, set by set over revolutions, with their spread and a polar map. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include <cjson/cJSON.h>

#include "api/analysis/measurement/meas_int.h"
#include "api/units.h"
#include "core/identify.h"
#include "core/measure.h"
#include "core/mem.h"
#include "core/signal.h"

/* Samples per revolution from the first keyphasor channel with at least two marks
 * (core/signal.h), 0 when there is none. */
static double keyphasor_rev(const api_measurement *m)
{
    for (size_t i = 0; i < m->n_channels; i++) {
        const api_channel *c = &m->channels[i];
        if (c->kind != API_CH_KEYPHASOR)
            continue;
        core_keyphasor kp;
        core_keyphasor_scan(c->samples, m->n_samples, NULL, 0, &kp);
        if (kp.n_marks >= 2)
            return kp.samples_per_rev;
    }
    return 0;
}

/* The bearing's first displacement probe and the next one not parallel to it: 1, or 0 when
 * there are no two such probes. */
static int find_probes(const api_measurement *m,
                       const char *bearing,
                       const api_channel **p1,
                       const api_channel **p2)
{
    for (size_t i = 0; i < m->n_channels; i++) {
        const api_channel *c = &m->channels[i];
        if (c->kind != API_CH_DISPLACEMENT || strcmp(c->bearing, bearing) != 0)
            continue;
        if (!*p1)
            *p1 = c;
        else if (!*p2 && fabs(sin(api_deg_to_rad(c->angle_deg - (*p1)->angle_deg))) > 0.1)
            *p2 = c;
    }
    return *p1 && *p2;
}

/* res's "polar": k, c and the count of accepted sets per angle bin (pb: 2 * bins scratch). */
static void add_polar(cJSON *res,
                      size_t bins,
                      const double *kb,
                      const double *cb,
                      const size_t *cnt,
                      double *pb,
                      int *bad)
{
    cJSON *po = cJSON_AddObjectToObject(res, "polar");
    if (po) {
        for (size_t i = 0; i < bins; i++) {
            pb[i] = ((double)i + 0.5) * 360.0 / (double)bins;
            pb[bins + i] = (double)cnt[i];
        }
        api_meas_series(po, "angle_deg", pb, 0, 1, bins, bad);
        api_meas_series(po, "k", kb, 0, 1, bins, bad);
        api_meas_series(po, "c", cb, 0, 1, bins, bad);
        api_meas_series(po, "count", pb + bins, 0, 1, bins, bad);
    } else
        *bad = 2;
}

core_code api_meas_run_bearing_identification(api_meas_job *job, core_err *err)
{
    const api_meas_request *r = job->req;
    const api_measurement *m = r->meas;
    size_t n = m->n_samples;
    double fs = m->sample_rate_hz;
    const char *bearing = r->bearings[0];
    const api_channel *p1 = NULL, *p2 = NULL;
    if (!find_probes(m, bearing, &p1, &p2))
        return core_err_set(err, CORE_E_INVALID, "/measurement/channels",
                            "bearing '%.60s' needs two displacement probes at different angles",
                            bearing);
    core_code rc = CORE_OK;
    int bad = 0;
    size_t n_sets = 0;
    core_identify_ws *ws = NULL;
    core_identify_set *sets = NULL;
    double *buf = core_malloc(6 * n * sizeof *buf), *kb = NULL, *cb = NULL, *pb = NULL;
    size_t *cnt = NULL;
    cJSON *res = cJSON_CreateObject();
    if (!buf || !res) {
        rc = api_meas_oom(err);
        goto out;
    }
    double *fx = buf, *fy = buf + n, *ux = buf + 2 * n, *uy = buf + 3 * n, *vx = buf + 4 * n,
           *vy = buf + 5 * n;
    size_t ng;
    int ur, ut;
    rc = api_meas_bearing_force(m, r->ref, bearing, fx, fy, &ng, &ur, &ut, err);
    if (rc != CORE_OK)
        goto out;
    rc = core_probe_displacement(p1->samples, p2->samples, n, api_deg_to_rad(p1->angle_deg),
                                 api_deg_to_rad(p2->angle_deg), ux, uy, err);
    if (rc != CORE_OK)
        goto out;
    double *sig[4] = {fx, fy, ux, uy};
    for (int k = 0; k < 4 && rc == CORE_OK; k++)
        rc = api_meas_lowpass(sig[k], n, fs, r->lowpass_hz, r->filter_order, err);
    if (rc == CORE_OK)
        rc = core_identify_velocity(ux, n, fs, vx, err);
    if (rc == CORE_OK)
        rc = core_identify_velocity(uy, n, fs, vy, err);
    if (rc != CORE_OK)
        goto out;
    core_identify_params par;
    core_identify_params_init(&par);
    par.n_rows = r->rows;
    par.cond_max = r->cond_max;
    par.stride = r->stride;
    double kp = keyphasor_rev(m);
    par.samples_per_rev = kp > 0 ? kp : fs * 60.0 / m->speed_rpm;
    size_t ns = core_identify_n_sets(n, &par);
    if (ns == 0) {
        rc = core_err_set(err, CORE_E_DIM, "/measurement",
                          "the record is shorter than %zu revolutions", r->rows);
        goto out;
    }
    ws = core_identify_ws_create(r->rows, ns, err);
    sets = core_malloc(ns * sizeof *sets);
    kb = core_malloc(r->bins * sizeof *kb);
    cb = core_malloc(r->bins * sizeof *cb);
    cnt = core_malloc(r->bins * sizeof *cnt);
    pb = core_malloc(2 * r->bins * sizeof *pb);
    if (!ws || !sets || !kb || !cb || !cnt || !pb) {
        rc = ws ? api_meas_oom(err) : err->code;
        goto out;
    }
    rc = core_identify_run(fx, fy, ux, uy, vx, vy, n, &par, ws, sets, ns, &n_sets, err);
    core_identify_summary sum;
    if (rc == CORE_OK)
        rc = core_identify_summarize(sets, n_sets, ws, &sum, err);
    if (rc == CORE_OK)
        rc = core_identify_polar(sets, n_sets, r->bins, kb, cb, cnt, err);
    if (rc != CORE_OK)
        goto out;
    cJSON_AddStringToObject(res, "measurement", m->title);
    cJSON_AddStringToObject(res, "bearing", bearing);
    api_meas_num(res, "k", sum.k, &bad);
    api_meas_num(res, "c", sum.c, &bad);
    api_meas_num(res, "k_iqr", sum.k_iqr, &bad);
    api_meas_num(res, "c_iqr", sum.c_iqr, &bad);
    api_meas_num(res, "n_sets", (double)n_sets, &bad);
    api_meas_num(res, "n_accepted", (double)sum.n_accepted, &bad);
    api_meas_num(res, "accepted_fraction", sum.accepted_fraction, &bad);
    api_meas_num(res, "samples_per_rev", par.samples_per_rev, &bad);
    api_meas_num(res, "cond_max", r->cond_max, &bad);
    add_polar(res, r->bins, kb, cb, cnt, pb, &bad);
    if (bad) {
        rc = bad == 2 ? api_meas_oom(err)
                      : core_err_set(err, CORE_E_NONFINITE, "bearing_identification",
                                     "a value is not finite");
        goto out;
    }
    job->result = res;
    res = NULL;
out:
    cJSON_Delete(res);
    core_identify_ws_destroy(ws);
    core_free(sets);
    core_free(kb);
    core_free(cb);
    core_free(cnt);
    core_free(pb);
    core_free(buf);
    return rc;
}
