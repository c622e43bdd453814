/* api/analysis/measurement/spectrum.c — spectrum (MODEL §9; T 38–45): Welch spectra of measured
 * channels and of derived bearing loads, with peaks labelled by their sources (1x, 2x, blade
 * passing, vortex rope, mains). The FFTW workspace is made and freed in meas_job.c, in the steps
 * the caller serializes (core/spectrum.h); here the plan only runs. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include <cjson/cJSON.h>

#include "api/analysis/measurement/meas_int.h"
#include "api/units.h"
#include "core/mem.h"
#include "core/spectrum.h"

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
        return api_meas_oom(err);
    }
    cJSON_AddStringToObject(o, "name", name);
    cJSON_AddStringToObject(o, "unit", unit_name);
    api_meas_num(o, "segments", (double)ns, &bad);
    api_meas_series(o, "amp", amp, 0, 1, nk, &bad);
    cJSON *pa = cJSON_AddArrayToObject(o, "peaks");
    for (size_t i = 0; pa && i < np; i++) {
        cJSON *p = cJSON_CreateObject();
        if (!p || !cJSON_AddItemToArray(pa, p)) {
            cJSON_Delete(p);
            return api_meas_oom(err);
        }
        api_meas_num(p, "freq_hz", pk[i].freq, &bad);
        api_meas_num(p, "amp", pk[i].amp, &bad);
        cJSON_AddStringToObject(p, "label", peak_label(pk[i].label));
    }
    if (bad)
        return bad == 2 ? api_meas_oom(err)
                        : core_err_set(err, CORE_E_NONFINITE, "spectrum", "a value is not finite");
    return CORE_OK;
}

static const char *channel_unit(api_channel_kind k)
{
    return k == API_CH_DISPLACEMENT ? "m" : k == API_CH_KEYPHASOR ? "1" : "m/m";
}

core_code api_meas_run_spectrum(api_meas_job *job, core_err *err)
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
        rc = api_meas_oom(err);
        goto out;
    }
    cJSON_AddStringToObject(res, "measurement", m->title);
    api_meas_num(res, "speed_rpm", m->speed_rpm, &bad);
    api_meas_num(res, "sample_rate_hz", fs, &bad);
    api_meas_num(res, "df_hz", df, &bad);
    api_meas_num(res, "segment", (double)r->seg_len, &bad);
    api_meas_num(res, "running_hz", api_rpm_to_hz(m->speed_rpm), &bad);
    for (size_t c = 0; c < r->n_channels && rc == CORE_OK; c++) {
        const api_channel *ch = &m->channels[api_meas_channel_index(m, r->channels[c])];
        if (api_meas_step_cancelled(job, c, r->n_channels + r->n_bearings, err)) {
            rc = CORE_E_CANCELLED;
            break;
        }
        memcpy(buf, ch->samples, n * sizeof *buf);
        rc = api_meas_lowpass(buf, n, fs, r->lowpass_hz, r->filter_order, err);
        if (rc == CORE_OK)
            rc = spectrum_of(job, buf, ch->name, channel_unit(ch->kind), amp, arr, err);
    }
    for (size_t b = 0; b < r->n_bearings && rc == CORE_OK; b++) {
        size_t ng;
        int ur, ut;
        if (api_meas_step_cancelled(job, r->n_channels + b, r->n_channels + r->n_bearings, err)) {
            rc = CORE_E_CANCELLED;
            break;
        }
        char name[API_MEAS_NAME + 8];
        rc = api_meas_bearing_force(m, r->ref, r->bearings[b], buf, fy, &ng, &ur, &ut, err);
        if (rc == CORE_OK)
            rc = api_meas_lowpass(buf, n, fs, r->lowpass_hz, r->filter_order, err);
        if (rc == CORE_OK)
            rc = api_meas_lowpass(fy, n, fs, r->lowpass_hz, r->filter_order, err);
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
