/* api/analysis/measurement/meas_job.c — the job the measurement analyses share (MODEL §9;
 * T 38–45; papers A, C): its checks of the records against the request, the FFTW workspace of a
 * spectrum, the helpers of the analyses (bearing loads from spoke strains or load cells with
 * pre-load and temperature compensation, zero-phase filtering, result members) and the one-chunk
 * run around an analysis' own run function (bearing_load.c, spectrum.c, shaft_loads.c,
 * bearing_identification.c; their rows in measurement.c).
 *
 * Pairing rules (documented in readme_measurements.md):
 *   - a temperature_strain channel of a bearing with the angle_deg of a spoke compensates
 *     that spoke; one without angle_deg compensates every spoke of the bearing that has none;
 *   - the pre-load offset of a gauge is taken from the reference record's channel of the same
 *     name (and its temperature channel of the same name);
 *   - displacement probes: two per bearing at angle_deg a1, a2 (not parallel); the shaft
 *     displacement u solves u . e(a_j) = d_j;
 *   - shaft bending gauges: angle_deg nearest 0 is the x gauge, nearest 90 the y gauge;
 *   - keyphasor: rising crossings of the mid level give samples per revolution.
 *
 * Threads: a spectrum job makes its FFTW workspace in api_meas_job_create and frees it in
 * api_meas_job_destroy; those two calls must be serialized process-wide by the caller (the
 * server holds its FFTW mutex around job creation and destruction, server/worker.c), run
 * only executes the plan (core/spectrum.h). */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include <cjson/cJSON.h>

#include "api/analysis/measurement/meas_int.h"
#include "api/json_build.h"
#include "api/json_check.h"
#include "api/units.h"
#include "core/filter.h"
#include "core/measure.h"
#include "core/mem.h"
#include "core/spectrum.h"

/* A step boundary of a measurement analysis — one bearing or channel done, of a record that
 * may hold 10 minutes of 18 channels: 1 (err set) when the job is to stop (cancel, timeout),
 * so it stops within one step instead of at the end (issue 11). */
int api_meas_step_cancelled(const api_meas_job *job, size_t done, size_t of, core_err *err)
{
    if (!job->progress || !job->progress(job->pctx, of ? 0.9 * (double)done / (double)of : 0))
        return 0;
    core_err_set(err, CORE_E_CANCELLED, "job", "the job was cancelled");
    return 1;
}

void api_meas_job_destroy(api_meas_job *job)
{
    if (!job)
        return;
    core_spectrum_ws_destroy(job->sws);
    cJSON_Delete(job->result);
    api_meas_request_destroy(job->req);
    core_free(job);
}

/* Bearings whose loads a request needs: the named ones, else every bearing of the unit with
 * spoke or load-cell channels. */
static int has_load_channels(const api_measurement *m, const char *bearing)
{
    for (size_t i = 0; i < m->n_channels; i++)
        if ((m->channels[i].kind == API_CH_SPOKE_STRAIN ||
             m->channels[i].kind == API_CH_LOAD_CELL) &&
            strcmp(m->channels[i].bearing, bearing) == 0)
            return 1;
    return 0;
}

core_code api_meas_job_create(const api_unit *unit,
                              api_meas_request *req,
                              api_meas_job **out,
                              api_report *rep)
{
    *out = NULL;
    core_err e;
    core_err_clear(&e);
    api_meas_job *job = core_calloc(1, sizeof *job);
    if (!job) {
        api_meas_request_destroy(req);
        return api_report_add(rep, CORE_E_NOMEM, "", "out of memory");
    }
    job->unit = unit;
    job->req = req;
    const core_unit *u = api_unit_core(unit);
    const api_measurement *m = req->meas;
    if (req->load_channels) {
        if (req->n_bearings == 0 && req->auto_bearings) {
            for (size_t b = 0; b < u->n_bearings && req->n_bearings < 32; b++)
                if (has_load_channels(m, u->bearings[b].name))
                    snprintf(req->bearings[req->n_bearings++], API_MEAS_NAME, "%s",
                             u->bearings[b].name);
            if (req->n_bearings == 0)
                api_report_add(rep, API_E_SCHEMA, "/measurement/channels",
                               "no spoke_strain or load_cell channel belongs to a bearing of the "
                               "unit");
        }
        for (size_t b = 0; b < req->n_bearings; b++)
            if (!has_load_channels(m, req->bearings[b])) {
                char p[API_PTR_MAX];
                if (req->single_bearing)
                    snprintf(p, sizeof p, "/bearing");
                else
                    snprintf(p, sizeof p, "/bearings/%zu", b);
                api_report_add(rep, API_E_SCHEMA, p,
                               "the measurement has no spoke_strain or load_cell channel of "
                               "bearing '%.60s'",
                               req->bearings[b]);
            }
    }
    /* every gauge of the analysed bearings needs its standstill channel in the reference */
    for (size_t b = 0; req->ref && b < req->n_bearings; b++)
        for (size_t i = 0; i < m->n_channels; i++) {
            const api_channel *c = &m->channels[i];
            if ((c->kind == API_CH_SPOKE_STRAIN || c->kind == API_CH_LOAD_CELL ||
                 c->kind == API_CH_TEMPERATURE_STRAIN) &&
                strcmp(c->bearing, req->bearings[b]) == 0 &&
                api_meas_channel_index(req->ref, c->name) == (size_t)-1)
                api_report_add(rep, API_E_SCHEMA,
                               req->own_ref ? "/reference/channels" : "/reference_measurement_id",
                               "the reference record has no channel '%.60s' (pre-load offsets are "
                               "taken from the channel of the same name)",
                               c->name);
        }
    if (req->spectrum && req->n_channels + 2 * req->n_bearings == 0)
        api_report_add(rep, API_E_SCHEMA, "/channels", "nothing to analyse: no channels");
    if (rep->n) {
        api_meas_job_destroy(job);
        return rep->code;
    }
    if (req->spectrum) {
        /* the FFTW plan: here, in the step the caller serializes (core/spectrum.h) */
        job->sws = core_spectrum_ws_create(req->seg_len, &e);
        if (!job->sws) {
            core_code rc =
                api_report_add(rep, e.code ? e.code : CORE_E_NOMEM, "/segment", "%s", e.detail);
            api_meas_job_destroy(job);
            return rc;
        }
    }
    *out = job;
    return CORE_OK;
}

/* ---- helpers of the analyses (bearing_load.c, spectrum.c, shaft_loads.c,
 * bearing_identification.c) */

/* Adds a number, remembering a non-finite one (results refuse them, STYLE M4). */
void api_meas_num(cJSON *o, const char *key, double v, int *bad)
{
    if (!isfinite(v)) {
        *bad = 1;
        return;
    }
    if (!cJSON_AddNumberToObject(o, key, v))
        *bad = 2;
}

cJSON *api_meas_xy(cJSON *o, const char *key, double x, double y, int *bad)
{
    cJSON *c = cJSON_AddObjectToObject(o, key);
    if (!c) {
        *bad = 2;
        return NULL;
    }
    api_meas_num(c, "x", x, bad);
    api_meas_num(c, "y", y, bad);
    return c;
}

/* Array of v[i0 + j * step] for j < count. NaN entries are written as null. */
cJSON *api_meas_series(
    cJSON *o, const char *key, const double *v, size_t i0, size_t step, size_t count, int *bad)
{
    cJSON *a = cJSON_AddArrayToObject(o, key);
    if (!a) {
        *bad = 2;
        return NULL;
    }
    for (size_t j = 0; j < count; j++) {
        double x = v[i0 + j * step];
        cJSON *n = isfinite(x) ? cJSON_CreateNumber(x) : cJSON_CreateNull();
        if (!n || !cJSON_AddItemToArray(a, n)) {
            cJSON_Delete(n);
            *bad = 2;
            return a;
        }
    }
    return a;
}

core_code api_meas_oom(core_err *err)
{
    return core_err_set(err, CORE_E_NOMEM, "measurement", "out of memory");
}

core_code api_meas_filtfilt(core_filter *f, double *x, size_t n, core_err *err)
{
    core_filter_ws *ws = f ? core_filter_ws_create(f, n, err) : NULL;
    core_code rc = ws          ? core_filter_filtfilt(f, x, n, x, ws, err)
                   : err->code ? err->code
                               : api_meas_oom(err);
    core_filter_ws_destroy(ws);
    core_filter_destroy(f);
    return rc;
}

/* Zero-phase low-pass (lp > 0) of x in place, order `order`. */
core_code api_meas_lowpass(double *x, size_t n, double fs, double lp, int order, core_err *err)
{
    if (!(lp > 0))
        return CORE_OK;
    return api_meas_filtfilt(core_filter_lowpass_create(order, lp, fs, err), x, n, err);
}

/* Bearing load (fx, fy, n samples of m) of one bearing from its spokes (or load cells when it
 * has no spokes), compensated by temperature channels and the reference's pre-load.
 * *n_gauges and *used_ref report what was used. */
core_code api_meas_bearing_force(const api_measurement *m,
                                 const api_measurement *ref,
                                 const char *bearing,
                                 double *fx,
                                 double *fy,
                                 size_t *n_gauges,
                                 int *used_ref,
                                 int *used_temp,
                                 core_err *err)
{
    core_gauge g[API_MAX_CHANNELS];
    size_t ng = 0;
    int spokes = 0;
    *used_ref = 0;
    *used_temp = 0;
    for (size_t i = 0; i < m->n_channels; i++)
        spokes |= m->channels[i].kind == API_CH_SPOKE_STRAIN &&
                  strcmp(m->channels[i].bearing, bearing) == 0;
    api_channel_kind want = spokes ? API_CH_SPOKE_STRAIN : API_CH_LOAD_CELL;
    for (size_t i = 0; i < m->n_channels; i++) {
        const api_channel *c = &m->channels[i];
        if (c->kind != want || strcmp(c->bearing, bearing) != 0)
            continue;
        core_gauge *q = &g[ng++];
        memset(q, 0, sizeof *q);
        q->angle = api_deg_to_rad(c->angle_deg);
        q->inclination = api_deg_to_rad(c->inclination_deg);
        q->gain = spokes ? c->e * c->area : c->k;
        q->strain = c->samples;
        /* temperature gauge: same bearing and angle first, else the bearing's common one */
        const api_channel *tc = NULL;
        for (size_t j = 0; j < m->n_channels; j++) {
            const api_channel *t = &m->channels[j];
            if (t->kind != API_CH_TEMPERATURE_STRAIN || strcmp(t->bearing, bearing) != 0)
                continue;
            if (isfinite(t->angle_deg) && fabs(remainder(t->angle_deg - c->angle_deg, 360)) < 0.5)
                tc = t;
            else if (!isfinite(t->angle_deg) && !tc)
                tc = t;
        }
        q->temp_strain = tc ? tc->samples : NULL;
        *used_temp |= tc != NULL;
        if (ref) {
            size_t k = api_meas_channel_index(ref, c->name);
            size_t kt = tc ? api_meas_channel_index(ref, tc->name) : (size_t)-1;
            if (k == (size_t)-1)
                return core_err_set(err, CORE_E_INVALID, "/reference",
                                    "the reference record has no channel '%.60s'", c->name);
            core_code rc = core_measure_preload(ref->channels[k].samples,
                                                kt != (size_t)-1 ? ref->channels[kt].samples : NULL,
                                                ref->n_samples, &q->offset, err);
            if (rc != CORE_OK)
                return rc;
            *used_ref = 1;
        }
    }
    *n_gauges = ng;
    return spokes ? core_measure_spoke_load(g, ng, m->n_samples, fx, fy, err)
                  : core_measure_cell_load(g, ng, m->n_samples, fx, fy, err);
}

/* ---- run / finish ----------------------------------------------------------------------- */

core_code api_meas_job_run(api_meas_job *job,
                           size_t k,
                           api_meas_run_fn run,
                           core_progress_fn progress,
                           void *ctx,
                           core_err *err)
{
    if (k != 0 || job->result)
        return CORE_OK;
    if (progress && progress(ctx, 0.0))
        return core_err_set(err, CORE_E_CANCELLED, "job", "the job was cancelled");
    job->progress = progress;
    job->pctx = ctx;
    core_code rc = run(job, err);
    job->progress = NULL;
    if (rc == CORE_OK && progress && progress(ctx, 1.0))
        return core_err_set(err, CORE_E_CANCELLED, "job", "the job was cancelled");
    return rc;
}

core_code api_meas_job_finish(api_meas_job *job, cJSON **out, core_err *err)
{
    *out = NULL;
    if (!job->result)
        return core_err_set(err, CORE_E_INTERNAL, "api_job_finish", "the analysis has not run");
    *out = job->result; /* handed over: a job is finished once */
    job->result = NULL;
    return CORE_OK;
}
