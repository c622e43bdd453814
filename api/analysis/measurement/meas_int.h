/* api/analysis/measurement/meas_int.h — private parts shared by the measurement analyses
 * (meas_request.c, meas_job.c; plots in api/plot/measurement.c; STYLE L4). Not for server/. */
#ifndef API_MEAS_INT_H
#define API_MEAS_INT_H

#include <stddef.h>

#include <cjson/cJSON.h>

#include "api/measurement.h"
#include "api/record_int.h"
#include "api/report.h"
#include "api/unit.h"
#include "core/err.h"
#include "core/progress.h"
#include "core/unit.h"

/* ---- measurement analyses (meas_request.c, meas_job.c) ---------------------------------- */

typedef enum api_meas_type {
    API_MEAS_BEARING_LOAD = 0,
    API_MEAS_SPECTRUM,
    API_MEAS_SHAFT_LOADS,
    API_MEAS_BEARING_IDENTIFICATION
} api_meas_type;

#define API_MEAS_NAME 64

/* A parsed measurement analysis request. meas/ref point at the inline records (owned) or at
 * the caller's resolved ones (borrowed, api_job_create_with_data). */
typedef struct api_meas_request {
    api_meas_type type;
    api_measurement *own_meas, *own_ref;
    const api_measurement *meas, *ref;
    /* bearing_load, spectrum loads, identification: bearing names (0 = every bearing with
     * load channels) */
    size_t n_bearings;
    char bearings[32][API_MEAS_NAME];
    double lowpass_hz; /* 0 = no low-pass */
    int lowpass_given;
    double band_lo_hz, band_hi_hz; /* 0, 0 = no band-pass */
    int filter_order;
    size_t orbit_points;
    double orbit_revolutions;
    /* spectrum */
    size_t n_channels;
    char channels[API_MAX_CHANNELS][API_MEAS_NAME];
    size_t seg_len, overlap;
    double mains_hz;
    size_t max_peaks;
    double max_freq_hz; /* 0 = Nyquist */
    /* shaft_loads */
    double ro, ri, e, nu;
    /* bearing_identification */
    size_t rows, stride, bins;
    double cond_max;
} api_meas_request;

/* Parse a measurement analysis request (its parsed body) against unit; meas/ref are the records the
 * caller resolved from measurement_id / reference_measurement_id (NULL when none). */
core_code api_meas_request_parse(const cJSON *root,
                                 const api_unit *unit,
                                 const api_measurement *meas,
                                 const api_measurement *ref,
                                 api_meas_request **out,
                                 api_report *rep);
void api_meas_request_destroy(api_meas_request *r);
const char *api_meas_type_name(api_meas_type t);

typedef struct api_meas_job api_meas_job;
/* The job of a parsed request (taken over) on unit (borrowed). Spectrum jobs create their
 * FFTW workspaces here (the serialized step, core/spectrum.h). */
core_code api_meas_job_create(const api_unit *unit,
                              api_meas_request *req,
                              api_meas_job **out,
                              api_report *rep);
void api_meas_job_destroy(api_meas_job *job);
const char *api_meas_job_type(const api_meas_job *job);
core_code
api_meas_job_run(api_meas_job *job, size_t k, core_progress_fn progress, void *ctx, core_err *err);
core_code api_meas_job_finish(api_meas_job *job, cJSON **out, core_err *err);

#endif
