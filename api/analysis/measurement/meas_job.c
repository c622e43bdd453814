/* api/analysis/measurement/meas_job.c — the measurement analyses (MODEL §9; T 38–45; papers A, C):
 * bearing loads from spoke strains or load cells with pre-load and temperature compensation and
 * zero-phase filtering, Welch spectra with labelled peaks, shaft loads from strain telemetry,
 * bearing k, c identification. One chunk; results serialised here with cJSON.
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
#include "core/identify.h"
#include "core/measure.h"
#include "core/mem.h"
#include "core/signal.h"
#include "core/spectrum.h"

struct api_meas_job {
    const api_unit *unit;
    api_meas_request *req;
    core_spectrum_ws *sws;
    cJSON *result;
    core_progress_fn progress; /* of the running api_meas_job_run (step_cancelled) */
    void *pctx;
};

/* A step boundary of a measurement analysis — one bearing or channel done, of a record that
 * may hold 10 minutes of 18 channels: 1 (err set) when the job is to stop (cancel, timeout),
 * so it stops within one step instead of at the end (issue 11). */
static int step_cancelled(const api_meas_job *job, size_t done, size_t of, core_err *err)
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

const char *api_meas_job_type(const api_meas_job *job)
{
    return job ? api_meas_type_name(job->req->type) : "";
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
    if (req->type == API_MEAS_BEARING_LOAD || req->type == API_MEAS_SPECTRUM ||
        req->type == API_MEAS_BEARING_IDENTIFICATION) {
        if (req->n_bearings == 0 && req->type == API_MEAS_BEARING_LOAD) {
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
                if (req->type == API_MEAS_BEARING_IDENTIFICATION)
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
    if (req->type == API_MEAS_SPECTRUM && req->n_channels + 2 * req->n_bearings == 0)
        api_report_add(rep, API_E_SCHEMA, "/channels", "nothing to analyse: no channels");
    if (rep->n) {
        api_meas_job_destroy(job);
        return rep->code;
    }
    if (req->type == API_MEAS_SPECTRUM) {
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

/* ---- helpers ---------------------------------------------------------------------------- */

/* Adds a number, remembering a non-finite one (results refuse them, STYLE M4). */
static void add_num(cJSON *o, const char *key, double v, int *bad)
{
    if (!isfinite(v)) {
        *bad = 1;
        return;
    }
    if (!cJSON_AddNumberToObject(o, key, v))
        *bad = 2;
}

static cJSON *add_xy(cJSON *o, const char *key, double x, double y, int *bad)
{
    cJSON *c = cJSON_AddObjectToObject(o, key);
    if (!c) {
        *bad = 2;
        return NULL;
    }
    add_num(c, "x", x, bad);
    add_num(c, "y", y, bad);
    return c;
}

/* Array of v[i0 + j * step] for j < count. NaN entries are written as null. */
static cJSON *add_series(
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

static core_code oom(core_err *err)
{
    return core_err_set(err, CORE_E_NOMEM, "measurement", "out of memory");
}

/* Zero-phase low-pass (lp > 0) of x in place, order `order`. */
static core_code lowpass(double *x, size_t n, double fs, double lp, int order, core_err *err)
{
    if (!(lp > 0))
        return CORE_OK;
    core_filter *f = core_filter_lowpass_create(order, lp, fs, err);
    core_filter_ws *ws = f ? core_filter_ws_create(f, n, err) : NULL;
    core_code rc = ws          ? core_filter_filtfilt(f, x, n, x, ws, err)
                   : err->code ? err->code
                               : oom(err);
    core_filter_ws_destroy(ws);
    core_filter_destroy(f);
    return rc;
}

static core_code
bandpass(double *x, size_t n, double fs, double lo, double hi, int order, core_err *err)
{
    core_filter *f = core_filter_bandpass_create(order, lo, hi, fs, err);
    core_filter_ws *ws = f ? core_filter_ws_create(f, n, err) : NULL;
    core_code rc = ws          ? core_filter_filtfilt(f, x, n, x, ws, err)
                   : err->code ? err->code
                               : oom(err);
    core_filter_ws_destroy(ws);
    core_filter_destroy(f);
    return rc;
}

/* Bearing load (fx, fy, n samples of m) of one bearing from its spokes (or load cells when it
 * has no spokes), compensated by temperature channels and the reference's pre-load.
 * *n_gauges and *used_ref report what was used. */
static core_code bearing_force(const api_measurement *m,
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

/* Labelled harmonic frequencies of a record: 1x, 2x, blade passing (Hz). */
static size_t
harmonics(const api_measurement *m, const core_unit *u, double fs, double *freq, const char **label)
{
    size_t n = 0;
    double f1 = api_rpm_to_hz(m->speed_rpm);
    if (!(f1 > 0))
        return 0;
    freq[n] = f1;
    label[n++] = "1x";
    freq[n] = 2 * f1;
    label[n++] = "2x";
    if (u->has_turbine && u->turbine.blades > 0) {
        freq[n] = u->turbine.blades * f1;
        label[n++] = "blade_passing";
    }
    size_t k = 0;
    double dur = (double)m->n_samples / fs;
    /* a sine fit needs the tone below Nyquist and at least two of its periods in the record */
    for (size_t i = 0; i < n; i++)
        if (freq[i] < fs / 2 && freq[i] * dur >= 2) {
            freq[k] = freq[i];
            label[k++] = label[i];
        }
    return k;
}

/* ---- bearing_load ----------------------------------------------------------------------- */

static core_code run_bearing_load(api_meas_job *job, core_err *err)
{
    const api_meas_request *r = job->req;
    const api_measurement *m = r->meas;
    const core_unit *u = api_unit_core(job->unit);
    size_t n = m->n_samples;
    double fs = m->sample_rate_hz;
    core_code rc = CORE_OK;
    int bad = 0;
    double *fx = core_malloc(n * sizeof *fx), *fy = core_malloc(n * sizeof *fy);
    double *bx = NULL, *by = NULL;
    cJSON *res = cJSON_CreateObject(), *arr = NULL, *notes = NULL;
    if (!fx || !fy || !res || !(arr = cJSON_AddArrayToObject(res, "bearings")) ||
        !(notes = cJSON_AddArrayToObject(res, "notes"))) {
        rc = oom(err);
        goto out;
    }
    if (r->band_hi_hz > 0 &&
        (!(bx = core_malloc(n * sizeof *bx)) || !(by = core_malloc(n * sizeof *by)))) {
        rc = oom(err);
        goto out;
    }
    cJSON_AddStringToObject(res, "measurement", m->title);
    add_num(res, "speed_rpm", m->speed_rpm, &bad);
    add_num(res, "sample_rate_hz", fs, &bad);
    double lp = r->lowpass_hz;
    if (lp > 0 && !(lp < 0.45 * fs)) {
        /* the default 30 Hz does not fit a slow record: leave it out and say so */
        cJSON_AddItemToArray(notes, cJSON_CreateString("low-pass skipped: its cutoff is not "
                                                       "below half the sample rate"));
        lp = 0;
    }
    add_num(res, "lowpass_hz", lp, &bad);
    if (!r->ref)
        cJSON_AddItemToArray(notes,
                             cJSON_CreateString("no standstill reference: static loads include the "
                                                "spokes' pre-load"));
    double hf[4];
    const char *hl[4];
    size_t nh = harmonics(m, u, fs, hf, hl);
    for (size_t b = 0; b < r->n_bearings; b++) {
        size_t ng = 0;
        int used_ref = 0, used_temp = 0;
        if (step_cancelled(job, b, r->n_bearings, err)) {
            rc = CORE_E_CANCELLED;
            goto out;
        }
        rc = bearing_force(m, r->ref, r->bearings[b], fx, fy, &ng, &used_ref, &used_temp, err);
        if (rc == CORE_OK)
            rc = lowpass(fx, n, fs, lp, r->filter_order, err);
        if (rc == CORE_OK)
            rc = lowpass(fy, n, fs, lp, r->filter_order, err);
        core_load_stats st;
        if (rc == CORE_OK)
            rc = core_measure_load_stats(fx, fy, n, &st, err);
        if (rc != CORE_OK)
            goto out;
        cJSON *o = cJSON_CreateObject();
        if (!o || !cJSON_AddItemToArray(arr, o)) {
            cJSON_Delete(o);
            rc = oom(err);
            goto out;
        }
        cJSON_AddStringToObject(o, "name", r->bearings[b]);
        add_num(o, "gauges", (double)ng, &bad);
        cJSON_AddBoolToObject(o, "preload_compensated", used_ref);
        cJSON_AddBoolToObject(o, "temperature_compensated", used_temp);
        add_xy(o, "mean", st.mean_x, st.mean_y, &bad);
        add_xy(o, "std", st.std_x, st.std_y, &bad);
        add_num(o, "mean_magnitude", st.mean_magnitude, &bad);
        add_num(o, "mean_direction_deg", api_rad_to_deg(st.mean_direction), &bad);
        cJSON *dyn = cJSON_AddArrayToObject(o, "dynamic");
        for (size_t h = 0; dyn && h < nh; h++) {
            /* amplitude and phase of A cos(w t + phi) (docs/API.md phases) */
            core_sine_fit sx, sy;
            rc = core_sine_fit_run(fx, n, fs, api_hz_to_rad_s(hf[h]), &sx, err);
            if (rc == CORE_OK)
                rc = core_sine_fit_run(fy, n, fs, api_hz_to_rad_s(hf[h]), &sy, err);
            if (rc != CORE_OK)
                goto out;
            cJSON *d = cJSON_CreateObject();
            if (!d || !cJSON_AddItemToArray(dyn, d)) {
                cJSON_Delete(d);
                bad = 2;
                break;
            }
            cJSON_AddStringToObject(d, "label", hl[h]);
            add_num(d, "freq_hz", hf[h], &bad);
            cJSON *x = cJSON_AddObjectToObject(d, "x"), *y = cJSON_AddObjectToObject(d, "y");
            if (!x || !y) {
                bad = 2;
                break;
            }
            add_num(x, "amp", sx.amp, &bad);
            add_num(x, "phase_deg", api_rad_to_deg(sx.phase), &bad);
            add_num(y, "amp", sy.amp, &bad);
            add_num(y, "phase_deg", api_rad_to_deg(sy.phase), &bad);
        }
        const double *ox = fx, *oy = fy;
        if (bx) {
            memcpy(bx, fx, n * sizeof *bx);
            memcpy(by, fy, n * sizeof *by);
            rc = bandpass(bx, n, fs, r->band_lo_hz, r->band_hi_hz, r->filter_order, err);
            if (rc == CORE_OK)
                rc = bandpass(by, n, fs, r->band_lo_hz, r->band_hi_hz, r->filter_order, err);
            core_load_stats bs;
            if (rc == CORE_OK)
                rc = core_measure_load_stats(bx, by, n, &bs, err);
            if (rc != CORE_OK)
                goto out;
            cJSON *bo = cJSON_AddObjectToObject(o, "band");
            if (bo) {
                add_num(bo, "from_hz", r->band_lo_hz, &bad);
                add_num(bo, "to_hz", r->band_hi_hz, &bad);
                add_xy(bo, "std", bs.std_x, bs.std_y, &bad);
            }
            ox = bx;
            oy = by;
        }
        /* orbit: orbit_revolutions revolutions from the middle of the record (away from the
         * filters' end transients; the whole record at standstill) */
        size_t span = n;
        if (m->speed_rpm > 0) {
            double s = r->orbit_revolutions * fs * 60.0 / m->speed_rpm;
            if (s < (double)n)
                span = s < 2 ? 2 : (size_t)s;
        }
        size_t step = (span + r->orbit_points - 1) / r->orbit_points;
        step = step ? step : 1;
        size_t cnt = span / step, i0 = (n - cnt * step) / 2;
        cJSON *orb = cJSON_AddObjectToObject(o, "orbit");
        if (orb) {
            add_series(orb, "x", ox, i0, step, cnt, &bad);
            add_series(orb, "y", oy, i0, step, cnt, &bad);
        }
        /* time series of the whole record, decimated */
        size_t ts = (n + r->orbit_points - 1) / r->orbit_points;
        ts = ts ? ts : 1;
        size_t tc = (n + ts - 1) / ts;
        cJSON *tim = cJSON_AddObjectToObject(o, "time");
        if (tim) {
            cJSON *t = cJSON_AddArrayToObject(tim, "t_s");
            for (size_t j = 0; t && j < tc; j++)
                cJSON_AddItemToArray(t, cJSON_CreateNumber((double)(j * ts) / fs));
            add_series(tim, "fx", fx, 0, ts, tc, &bad);
            add_series(tim, "fy", fy, 0, ts, tc, &bad);
        }
        if (!orb || !tim)
            bad = 2;
    }
    if (bad) {
        rc = bad == 2 ? oom(err)
                      : core_err_set(err, CORE_E_NONFINITE, "bearing_load",
                                     "a load statistic is not finite");
        goto out;
    }
    job->result = res;
    res = NULL;
out:
    cJSON_Delete(res);
    core_free(fx);
    core_free(fy);
    core_free(bx);
    core_free(by);
    return rc;
}

/* ---- spectrum --------------------------------------------------------------------------- */

static const char *peak_label(core_peak_label l)
{
    switch (l) {
    case CORE_PEAK_1X:
        return "1x";
    case CORE_PEAK_2X:
        return "2x";
    case CORE_PEAK_BLADE_PASS:
        return "blade_passing";
    case CORE_PEAK_VORTEX_ROPE:
        return "vortex_rope";
    case CORE_PEAK_MAINS:
        return "mains";
    case CORE_PEAK_MAINS_2X:
        return "2x_mains";
    default:
        return "unknown";
    }
}

static core_code spectrum_of(api_meas_job *job,
                             const double *x,
                             const char *name,
                             const char *unit_name,
                             double *amp,
                             cJSON *arr,
                             core_err *err)
{
    const api_meas_request *r = job->req;
    const api_measurement *m = r->meas;
    const core_unit *u = api_unit_core(job->unit);
    double fs = m->sample_rate_hz, df = fs / (double)r->seg_len;
    size_t nb = core_spectrum_n_bins(job->sws), ns = 0, np = 0;
    core_code rc = core_spectrum_welch(x, m->n_samples, fs, r->overlap, CORE_SPECTRUM_DETREND_MEAN,
                                       job->sws, amp, NULL, &ns, err);
    if (rc != CORE_OK)
        return rc;
    core_peak pk[100];
    double top = 0;
    for (size_t k = 1; k < nb; k++)
        top = amp[k] > top ? amp[k] : top;
    /* peaks above 2 % of the largest line: the known sources stand out of the noise floor */
    rc = core_spectrum_peaks(amp, nb, df, top * 0.02, CORE_PEAK_INTERP_HANN, r->max_peaks, pk, &np,
                             err);
    if (rc != CORE_OK)
        return rc;
    core_peak_sources src;
    core_peak_sources_init(&src);
    src.omega = api_rpm_to_rad_s(m->speed_rpm);
    src.blades = u->has_turbine ? u->turbine.blades : 0;
    src.mains_freq = r->mains_hz;
    src.tol = 2 * df;
    if (np && (rc = core_spectrum_label_peaks(&src, pk, np, err)) != CORE_OK)
        return rc;
    size_t nk = nb;
    if (r->max_freq_hz > 0 && (size_t)(r->max_freq_hz / df) + 1 < nb)
        nk = (size_t)(r->max_freq_hz / df) + 1;
    int bad = 0;
    cJSON *o = cJSON_CreateObject();
    if (!o || !cJSON_AddItemToArray(arr, o)) {
        cJSON_Delete(o);
        return oom(err);
    }
    cJSON_AddStringToObject(o, "name", name);
    cJSON_AddStringToObject(o, "unit", unit_name);
    add_num(o, "segments", (double)ns, &bad);
    add_series(o, "amp", amp, 0, 1, nk, &bad);
    cJSON *pa = cJSON_AddArrayToObject(o, "peaks");
    for (size_t i = 0; pa && i < np; i++) {
        cJSON *p = cJSON_CreateObject();
        if (!p || !cJSON_AddItemToArray(pa, p)) {
            cJSON_Delete(p);
            return oom(err);
        }
        add_num(p, "freq_hz", pk[i].freq, &bad);
        add_num(p, "amp", pk[i].amp, &bad);
        cJSON_AddStringToObject(p, "label", peak_label(pk[i].label));
    }
    if (bad)
        return bad == 2 ? oom(err)
                        : core_err_set(err, CORE_E_NONFINITE, "spectrum", "a value is not finite");
    return CORE_OK;
}

static const char *channel_unit(api_channel_kind k)
{
    return k == API_CH_DISPLACEMENT ? "m" : k == API_CH_KEYPHASOR ? "1" : "m/m";
}

static core_code run_spectrum(api_meas_job *job, core_err *err)
{
    const api_meas_request *r = job->req;
    const api_measurement *m = r->meas;
    size_t n = m->n_samples, nb = core_spectrum_n_bins(job->sws);
    double fs = m->sample_rate_hz, df = fs / (double)r->seg_len;
    core_code rc = CORE_OK;
    int bad = 0;
    double *amp = core_malloc(nb * sizeof *amp), *buf = core_malloc(n * sizeof *buf),
           *fy = core_malloc(n * sizeof *fy);
    cJSON *res = cJSON_CreateObject(), *arr = NULL;
    if (!amp || !buf || !fy || !res || !(arr = cJSON_AddArrayToObject(res, "spectra"))) {
        rc = oom(err);
        goto out;
    }
    cJSON_AddStringToObject(res, "measurement", m->title);
    add_num(res, "speed_rpm", m->speed_rpm, &bad);
    add_num(res, "sample_rate_hz", fs, &bad);
    add_num(res, "df_hz", df, &bad);
    add_num(res, "segment", (double)r->seg_len, &bad);
    add_num(res, "running_hz", api_rpm_to_hz(m->speed_rpm), &bad);
    for (size_t c = 0; c < r->n_channels && rc == CORE_OK; c++) {
        const api_channel *ch = &m->channels[api_meas_channel_index(m, r->channels[c])];
        if (step_cancelled(job, c, r->n_channels + r->n_bearings, err)) {
            rc = CORE_E_CANCELLED;
            break;
        }
        memcpy(buf, ch->samples, n * sizeof *buf);
        rc = lowpass(buf, n, fs, r->lowpass_hz, r->filter_order, err);
        if (rc == CORE_OK)
            rc = spectrum_of(job, buf, ch->name, channel_unit(ch->kind), amp, arr, err);
    }
    for (size_t b = 0; b < r->n_bearings && rc == CORE_OK; b++) {
        size_t ng;
        int ur, ut;
        if (step_cancelled(job, r->n_channels + b, r->n_channels + r->n_bearings, err)) {
            rc = CORE_E_CANCELLED;
            break;
        }
        char name[API_MEAS_NAME + 8];
        rc = bearing_force(m, r->ref, r->bearings[b], buf, fy, &ng, &ur, &ut, err);
        if (rc == CORE_OK)
            rc = lowpass(buf, n, fs, r->lowpass_hz, r->filter_order, err);
        if (rc == CORE_OK)
            rc = lowpass(fy, n, fs, r->lowpass_hz, r->filter_order, err);
        snprintf(name, sizeof name, "%s fx", r->bearings[b]);
        if (rc == CORE_OK)
            rc = spectrum_of(job, buf, name, "N", amp, arr, err);
        snprintf(name, sizeof name, "%s fy", r->bearings[b]);
        if (rc == CORE_OK)
            rc = spectrum_of(job, fy, name, "N", amp, arr, err);
    }
    if (rc == CORE_OK && bad)
        rc = core_err_set(err, CORE_E_NONFINITE, "spectrum", "a value is not finite");
    if (rc == CORE_OK) {
        job->result = res;
        res = NULL;
    }
out:
    cJSON_Delete(res);
    core_free(amp);
    core_free(buf);
    core_free(fy);
    return rc;
}

/* ---- shaft_loads ------------------------------------------------------------------------ */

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
    add_num(c, "mean", st.mean, bad);
    add_num(c, "std", st.std, bad);
    add_num(c, "min", st.min, bad);
    add_num(c, "max", st.max, bad);
}

static core_code run_shaft_loads(api_meas_job *job, core_err *err)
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
        rc = oom(err);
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
    add_num(res, "speed_rpm", m->speed_rpm, &bad);
    cJSON *so = cJSON_AddObjectToObject(res, "section");
    if (so) {
        add_num(so, "outer_radius", sec.r_outer, &bad);
        add_num(so, "inner_radius", sec.r_inner, &bad);
        add_num(so, "E", sec.e, &bad);
        add_num(so, "nu", sec.nu, &bad);
    }
    stats_obj(res, "axial_force", out.f_axial, n, &bad);
    stats_obj(res, "torque", out.m_torsion, n, &bad);
    stats_obj(res, "bending_moment_x", out.m_bend_x, n, &bad);
    stats_obj(res, "bending_moment_y", out.m_bend_y, n, &bad);
    stats_obj(res, "bending_stress", out.sigma_bend, n, &bad);
    stats_obj(res, "power", out.power, n, &bad);
    if (bad) {
        rc = bad == 2 ? oom(err)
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

/* ---- bearing_identification ------------------------------------------------------------- */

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

static core_code run_identification(api_meas_job *job, core_err *err)
{
    const api_meas_request *r = job->req;
    const api_measurement *m = r->meas;
    size_t n = m->n_samples;
    double fs = m->sample_rate_hz;
    const char *bearing = r->bearings[0];
    const api_channel *p1 = NULL, *p2 = NULL;
    for (size_t i = 0; i < m->n_channels; i++) {
        const api_channel *c = &m->channels[i];
        if (c->kind != API_CH_DISPLACEMENT || strcmp(c->bearing, bearing) != 0)
            continue;
        if (!p1)
            p1 = c;
        else if (!p2 && fabs(sin(api_deg_to_rad(c->angle_deg - p1->angle_deg))) > 0.1)
            p2 = c;
    }
    if (!p1 || !p2)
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
        rc = oom(err);
        goto out;
    }
    double *fx = buf, *fy = buf + n, *ux = buf + 2 * n, *uy = buf + 3 * n, *vx = buf + 4 * n,
           *vy = buf + 5 * n;
    size_t ng;
    int ur, ut;
    rc = bearing_force(m, r->ref, bearing, fx, fy, &ng, &ur, &ut, err);
    if (rc != CORE_OK)
        goto out;
    rc = core_probe_displacement(p1->samples, p2->samples, n, api_deg_to_rad(p1->angle_deg),
                                 api_deg_to_rad(p2->angle_deg), ux, uy, err);
    if (rc != CORE_OK)
        goto out;
    double *sig[4] = {fx, fy, ux, uy};
    for (int k = 0; k < 4 && rc == CORE_OK; k++)
        rc = lowpass(sig[k], n, fs, r->lowpass_hz, r->filter_order, err);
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
        rc = ws ? oom(err) : err->code;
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
    add_num(res, "k", sum.k, &bad);
    add_num(res, "c", sum.c, &bad);
    add_num(res, "k_iqr", sum.k_iqr, &bad);
    add_num(res, "c_iqr", sum.c_iqr, &bad);
    add_num(res, "n_sets", (double)n_sets, &bad);
    add_num(res, "n_accepted", (double)sum.n_accepted, &bad);
    add_num(res, "accepted_fraction", sum.accepted_fraction, &bad);
    add_num(res, "samples_per_rev", par.samples_per_rev, &bad);
    add_num(res, "cond_max", r->cond_max, &bad);
    cJSON *po = cJSON_AddObjectToObject(res, "polar");
    if (po) {
        for (size_t i = 0; i < r->bins; i++) {
            pb[i] = ((double)i + 0.5) * 360.0 / (double)r->bins;
            pb[r->bins + i] = (double)cnt[i];
        }
        add_series(po, "angle_deg", pb, 0, 1, r->bins, &bad);
        add_series(po, "k", kb, 0, 1, r->bins, &bad);
        add_series(po, "c", cb, 0, 1, r->bins, &bad);
        add_series(po, "count", pb + r->bins, 0, 1, r->bins, &bad);
    } else
        bad = 2;
    if (bad) {
        rc = bad == 2 ? oom(err)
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

/* ---- run / finish ----------------------------------------------------------------------- */

core_code
api_meas_job_run(api_meas_job *job, size_t k, core_progress_fn progress, void *ctx, core_err *err)
{
    if (k != 0 || job->result)
        return CORE_OK;
    if (progress && progress(ctx, 0.0))
        return core_err_set(err, CORE_E_CANCELLED, "job", "the job was cancelled");
    core_code rc;
    job->progress = progress;
    job->pctx = ctx;
    switch (job->req->type) {
    case API_MEAS_BEARING_LOAD:
        rc = run_bearing_load(job, err);
        break;
    case API_MEAS_SPECTRUM:
        rc = run_spectrum(job, err);
        break;
    case API_MEAS_SHAFT_LOADS:
        rc = run_shaft_loads(job, err);
        break;
    default:
        rc = run_identification(job, err);
        break;
    }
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
