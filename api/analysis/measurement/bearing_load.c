/* api/analysis/measurement/bearing_load.c — bearing_load (MODEL §9; T 38–45; paper A): guide
 * bearing loads from spoke strains or load cells (api_meas_bearing_force, meas_job.c),
 * zero-phase filtered, with their statics, 1x / 2x / blade-passing sine fits, an optional band,
 * the orbit and the decimated time series. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include <cjson/cJSON.h>

#include "api/analysis/measurement/meas_int.h"
#include "api/units.h"
#include "core/filter.h"
#include "core/measure.h"
#include "core/mem.h"
#include "core/signal.h"

static core_code
bandpass(double *x, size_t n, double fs, double lo, double hi, int order, core_err *err)
{
    return api_meas_filtfilt(core_filter_bandpass_create(order, lo, hi, fs, err), x, n, err);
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

/* o's "dynamic": amplitude and phase of A cos(w t + phi) (docs/API.md phases) of fx, fy at
 * each of the nh labelled harmonics. */
static core_code add_dynamic(cJSON *o,
                             const double *fx,
                             const double *fy,
                             size_t n,
                             double fs,
                             const double *hf,
                             const char *const *hl,
                             size_t nh,
                             int *bad,
                             core_err *err)
{
    core_code rc = CORE_OK;
    cJSON *dyn = cJSON_AddArrayToObject(o, "dynamic");
    for (size_t h = 0; dyn && h < nh; h++) {
        core_sine_fit sx, sy;
        rc = core_sine_fit_run(fx, n, fs, api_hz_to_rad_s(hf[h]), &sx, err);
        if (rc == CORE_OK)
            rc = core_sine_fit_run(fy, n, fs, api_hz_to_rad_s(hf[h]), &sy, err);
        if (rc != CORE_OK)
            return rc;
        cJSON *d = cJSON_CreateObject();
        if (!d || !cJSON_AddItemToArray(dyn, d)) {
            cJSON_Delete(d);
            *bad = 2;
            break;
        }
        cJSON_AddStringToObject(d, "label", hl[h]);
        api_meas_num(d, "freq_hz", hf[h], bad);
        cJSON *x = cJSON_AddObjectToObject(d, "x"), *y = cJSON_AddObjectToObject(d, "y");
        if (!x || !y) {
            *bad = 2;
            break;
        }
        api_meas_num(x, "amp", sx.amp, bad);
        api_meas_num(x, "phase_deg", api_rad_to_deg(sx.phase), bad);
        api_meas_num(y, "amp", sy.amp, bad);
        api_meas_num(y, "phase_deg", api_rad_to_deg(sy.phase), bad);
    }
    return rc;
}

/* o's "orbit" (ox, oy: the band-passed loads when there is a band) and "time" (fx, fy) series,
 * decimated to about r->orbit_points points. */
static void add_orbit_time(cJSON *o,
                           const api_measurement *m,
                           const api_meas_request *r,
                           const double *fx,
                           const double *fy,
                           const double *ox,
                           const double *oy,
                           int *bad)
{
    size_t n = m->n_samples;
    double fs = m->sample_rate_hz;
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
        api_meas_series(orb, "x", ox, i0, step, cnt, bad);
        api_meas_series(orb, "y", oy, i0, step, cnt, bad);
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
        api_meas_series(tim, "fx", fx, 0, ts, tc, bad);
        api_meas_series(tim, "fy", fy, 0, ts, tc, bad);
    }
    if (!orb || !tim)
        *bad = 2;
}

core_code api_meas_run_bearing_load(api_meas_job *job, core_err *err)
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
        rc = api_meas_oom(err);
        goto out;
    }
    if (r->band_hi_hz > 0 &&
        (!(bx = core_malloc(n * sizeof *bx)) || !(by = core_malloc(n * sizeof *by)))) {
        rc = api_meas_oom(err);
        goto out;
    }
    cJSON_AddStringToObject(res, "measurement", m->title);
    api_meas_num(res, "speed_rpm", m->speed_rpm, &bad);
    api_meas_num(res, "sample_rate_hz", fs, &bad);
    double lp = r->lowpass_hz;
    if (lp > 0 && !(lp < 0.45 * fs)) {
        /* the default 30 Hz does not fit a slow record: leave it out and say so */
        cJSON_AddItemToArray(notes, cJSON_CreateString("low-pass skipped: its cutoff is not "
                                                       "below half the sample rate"));
        lp = 0;
    }
    api_meas_num(res, "lowpass_hz", lp, &bad);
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
        if (api_meas_step_cancelled(job, b, r->n_bearings, err)) {
            rc = CORE_E_CANCELLED;
            goto out;
        }
        rc = api_meas_bearing_force(m, r->ref, r->bearings[b], fx, fy, &ng, &used_ref, &used_temp,
                                    err);
        if (rc == CORE_OK)
            rc = api_meas_lowpass(fx, n, fs, lp, r->filter_order, err);
        if (rc == CORE_OK)
            rc = api_meas_lowpass(fy, n, fs, lp, r->filter_order, err);
        core_load_stats st;
        if (rc == CORE_OK)
            rc = core_measure_load_stats(fx, fy, n, &st, err);
        if (rc != CORE_OK)
            goto out;
        cJSON *o = cJSON_CreateObject();
        if (!o || !cJSON_AddItemToArray(arr, o)) {
            cJSON_Delete(o);
            rc = api_meas_oom(err);
            goto out;
        }
        cJSON_AddStringToObject(o, "name", r->bearings[b]);
        api_meas_num(o, "gauges", (double)ng, &bad);
        cJSON_AddBoolToObject(o, "preload_compensated", used_ref);
        cJSON_AddBoolToObject(o, "temperature_compensated", used_temp);
        api_meas_xy(o, "mean", st.mean_x, st.mean_y, &bad);
        api_meas_xy(o, "std", st.std_x, st.std_y, &bad);
        api_meas_num(o, "mean_magnitude", st.mean_magnitude, &bad);
        api_meas_num(o, "mean_direction_deg", api_rad_to_deg(st.mean_direction), &bad);
        rc = add_dynamic(o, fx, fy, n, fs, hf, hl, nh, &bad, err);
        if (rc != CORE_OK)
            goto out;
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
                api_meas_num(bo, "from_hz", r->band_lo_hz, &bad);
                api_meas_num(bo, "to_hz", r->band_hi_hz, &bad);
                api_meas_xy(bo, "std", bs.std_x, bs.std_y, &bad);
            }
            ox = bx;
            oy = by;
        }
        add_orbit_time(o, m, r, fx, fy, ox, oy, &bad);
    }
    if (bad) {
        rc = bad == 2 ? api_meas_oom(err)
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
