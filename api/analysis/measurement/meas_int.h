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
#include "core/filter.h"
#include "core/progress.h"
#include "core/spectrum.h"
#include "core/unit.h"

/* ---- measurement analyses (meas_request.c, meas_job.c, one file per analysis) ----------- */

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
    /* what the job's set-up checks for this type (api/analysis/measurement/meas_request.c's
     * table): the named bearings need load channels; none named = every bearing with them;
     * one bearing, at /bearing; a spectrum (channels or loads to analyse, the FFTW plan) */
    int load_channels, auto_bearings, single_bearing, spectrum;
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

/* The job of a measurement analysis (meas_job.c). */
typedef struct api_meas_job {
    const api_unit *unit;
    api_meas_request *req;
    core_spectrum_ws *sws;     /* spectrum: made in api_meas_job_create (serialized) */
    cJSON *result;             /* set by the analysis' run, handed over by api_meas_job_finish */
    core_progress_fn progress; /* of the running api_meas_job_run (api_meas_step_cancelled) */
    void *pctx;
} api_meas_job;

/* An analysis' run: reads job->req, sets job->result (or err). */
typedef core_code (*api_meas_run_fn)(api_meas_job *job, core_err *err);
core_code api_meas_run_bearing_load(api_meas_job *job, core_err *err); /* bearing_load.c */
core_code api_meas_run_spectrum(api_meas_job *job, core_err *err);     /* spectrum.c */
core_code api_meas_run_shaft_loads(api_meas_job *job, core_err *err);  /* shaft_loads.c */
core_code api_meas_run_bearing_identification(api_meas_job *job,
                                              core_err *err); /* bearing_identification.c */

/* The job of a parsed request (taken over) on unit (borrowed). Spectrum jobs create their
 * FFTW workspaces here (the serialized step, core/spectrum.h). */
core_code api_meas_job_create(const api_unit *unit,
                              api_meas_request *req,
                              api_meas_job **out,
                              api_report *rep);
void api_meas_job_destroy(api_meas_job *job);
/* Chunk k (only 0 runs) of job: `run` between progress 0 and 1. */
core_code api_meas_job_run(api_meas_job *job,
                           size_t k,
                           api_meas_run_fn run,
                           core_progress_fn progress,
                           void *ctx,
                           core_err *err);
core_code api_meas_job_finish(api_meas_job *job, cJSON **out, core_err *err);

/* ---- helpers of the analyses (meas_job.c) ------------------------------------------------ */

/* 1 (err set) when the job is to stop at this step boundary (done of `of` steps). */
int api_meas_step_cancelled(const api_meas_job *job, size_t done, size_t of, core_err *err);
/* Result members: a non-finite number sets *bad = 1 (results refuse them, STYLE M4), out of
 * memory *bad = 2; api_meas_series writes v[i0 + j * step], j < count, NaN as null. */
void api_meas_num(cJSON *o, const char *key, double v, int *bad);
cJSON *api_meas_xy(cJSON *o, const char *key, double x, double y, int *bad);
cJSON *api_meas_series(
    cJSON *o, const char *key, const double *v, size_t i0, size_t step, size_t count, int *bad);
core_code api_meas_oom(core_err *err);
/* Zero-phase filter f (taken: NULL when its create failed, err set) over x in place. */
core_code api_meas_filtfilt(core_filter *f, double *x, size_t n, core_err *err);
/* Zero-phase low-pass (lp > 0) of x in place, order `order`; lp <= 0: nothing. */
core_code api_meas_lowpass(double *x, size_t n, double fs, double lp, int order, core_err *err);
/* Load (fx, fy) of one bearing from its spokes or load cells, compensated (meas_job.c). */
core_code api_meas_bearing_force(const api_measurement *m,
                                 const api_measurement *ref,
                                 const char *bearing,
                                 double *fx,
                                 double *fy,
                                 size_t *n_gauges,
                                 int *used_ref,
                                 int *used_temp,
                                 core_err *err);

#endif
