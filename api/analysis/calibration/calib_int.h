/* api/analysis/calibration/calib_int.h — private parts of the model-against-measurement analyses of
 * api/ (calib_request.c, calib_job.c, api/plot/calibration.c; STYLE L4): model_comparison,
 * calibrate and pull_separation (issue 7; MODEL §4, §5, §9; paper A Fig 5; T §1.6, §7.1). Not for
 * server/.
 *
 * The measured loads of a record are those of the bearing_load analysis
 * (api/analysis/measurement/meas_job.c, run here on the record and its standstill reference): per
 * bearing the static load (mean x, y) and the 1x complex amplitudes X, Y with f(t) = Re(X e^{i
 * Omega t}), t from the record's first sample. The model's loads are the static solution
 * (core/static.h: stator eccentricity, lateral turbine force, pull) at the record's speed plus the
 * unbalance response (core/unbalance.h) at that speed: the force the shaft puts on each bearing. */
#ifndef API_CALIB_INT_H
#define API_CALIB_INT_H

#include <complex.h>
#include <stddef.h>

#include <cjson/cJSON.h>

#include "api/measurement.h"
#include "api/report.h"
#include "api/unit.h"
#include "core/err.h"
#include "core/progress.h"
#include "core/unit.h"

typedef enum api_calib_type {
    API_CALIB_MODEL_COMPARISON = 0,
    API_CALIB_CALIBRATE,
    API_CALIB_PULL_SEPARATION
} api_calib_type;

/* Type of a parsed request when it is one of these analyses, else -1. */
int api_calib_request_type(const cJSON *root);
const char *api_calib_type_name(api_calib_type t); /* static storage */

/* ---- the model's loads with parameters changed ----------------------------------------- */

/* Which parameters a calibration fits (bits) and their values. Cartesian unbalance
 * (ux, uy) = e (cos phi, sin phi) keeps the 1x response linear in the parameters. */
enum {
    API_CALIB_P_STATOR_ECC = 1, /* generator.stator_ecc_x, _y (m) */
    API_CALIB_P_UNBALANCE = 2,  /* body's unb_eccentricity, unb_phase as ux, uy (m) */
    API_CALIB_P_STIFFNESS = 4   /* scale of the k matrices of the chosen bearings */
};

typedef struct api_calib_params {
    double ecc_x, ecc_y; /* m */
    size_t body;         /* rigid body of the unbalance */
    double ux, uy;       /* m */
    double k_scale;      /* 1 = the unit's */
    unsigned scaled;     /* bearings scaled: bit b for bearing b (b < 32) */
} api_calib_params;

/* The unit's own values of the parameters (k_scale 1, all bearings scaled, body 0). */
void api_calib_params_of(const core_unit *u, size_t body, api_calib_params *p);

/* Model loads of u with parameters p (those in mask replace the unit's) at spin omega
 * (rad/s): stat[2 b + 0/1] static bearing load x, y (N); dyn[2 b + 0/1] the 1x complex
 * amplitudes (N; all 0 when omega == 0). Arrays of 2 n_bearings. Returns CORE_OK,
 * CORE_E_NOCONV (where "stationary point": none at full load), CORE_E_NOMEM, CORE_E_INVALID,
 * or a model / solver error. */
core_code api_calib_predict(const core_unit *u,
                            unsigned mask,
                            const api_calib_params *p,
                            double omega,
                            double *stat,
                            double complex *dyn,
                            core_err *err);

/* Measured loads of one bearing of a record (the bearing_load analysis). */
typedef struct api_calib_meas {
    size_t bearing;        /* index in the unit */
    double mean_x, mean_y; /* N */
    int has_1x;
    double complex x1, y1; /* 1x amplitudes, N */
} api_calib_meas;

/* bearing_load of m (ref: standstill reference or NULL; lowpass_hz < 0 = the analysis'
 * default) on unit: up to max entries into out, *n their number. Errors of the bearing_load
 * analysis go to rep (pointers as that analysis gives them). */
core_code api_calib_measured(const api_unit *unit,
                             const api_measurement *m,
                             const api_measurement *ref,
                             double lowpass_hz,
                             api_calib_meas *out,
                             size_t max,
                             size_t *n,
                             api_report *rep);

/* ---- requests and jobs ------------------------------------------------------------------ */

typedef struct api_calib_request {
    api_calib_type type;
    int series; /* pull_separation: a series of records ("measurement_ids"), not one record */
    api_measurement *own_meas, *own_ref;
    const api_measurement *meas, *ref;
    double lowpass_hz; /* < 0: bearing_load's default */
    /* calibrate */
    unsigned mask;
    char body[64];
    size_t body_index;
    unsigned scaled; /* bearing bits (default all) */
    int max_iter;
    double tol;
    /* pull_separation: records (inline owned or given borrowed), excitations */
    size_t n_set;
    api_measurement **own_set; /* n_set entries, NULL where borrowed */
    const api_measurement **set;
    double *excitation;
    char quantity[16]; /* "1x" (default) or "static" */
} api_calib_request;

/* Parse (the parsed body) against unit; meas/ref resolved from measurement_id /
 * reference_measurement_id, set/n_set from measurement_ids (NULL / 0 when none; borrowed). */
core_code api_calib_request_parse(const cJSON *root,
                                  const api_unit *unit,
                                  const api_measurement *meas,
                                  const api_measurement *ref,
                                  const api_measurement *const *set,
                                  size_t n_set,
                                  api_calib_request **out,
                                  api_report *rep);
void api_calib_request_destroy(api_calib_request *r); /* NULL is fine */

/* The job of a calibration analysis (calib_job.c). */
typedef struct api_calib_job {
    const api_unit *unit;
    api_calib_request *req;
    cJSON *result; /* set by the analysis' run, handed over by api_calib_job_finish */
} api_calib_job;

/* Bearings of a record and parameters of a fit, at most. */
#define API_CALIB_MAX_BRG 32
#define API_CALIB_MAX_P   5

/* An analysis' run: reads job->req, sets job->result (or err); progress may cancel. */
typedef core_code (*api_calib_run_fn)(api_calib_job *job,
                                      core_progress_fn progress,
                                      void *ctx,
                                      core_err *err);
core_code api_calib_run_model_comparison(api_calib_job *job,
                                         core_progress_fn progress,
                                         void *ctx,
                                         core_err *err); /* model_comparison.c */
core_code api_calib_run_calibrate(api_calib_job *job,
                                  core_progress_fn progress,
                                  void *ctx,
                                  core_err *err); /* calibrate.c */
core_code api_calib_run_pull_separation(api_calib_job *job,
                                        core_progress_fn progress,
                                        void *ctx,
                                        core_err *err); /* pull_separation.c */

/* The job of a parsed request (taken over) on unit (borrowed). */
core_code api_calib_job_create(const api_unit *unit,
                               api_calib_request *req,
                               api_calib_job **out,
                               api_report *rep);
void api_calib_job_destroy(api_calib_job *job); /* NULL is fine */
/* The one chunk of job: `run` between progress 0 and 1. */
core_code api_calib_job_run(
    api_calib_job *job, api_calib_run_fn run, core_progress_fn progress, void *ctx, core_err *err);
core_code api_calib_job_finish(api_calib_job *job, cJSON **out, core_err *err);

/* ---- helpers of the analyses (calib_job.c) ------------------------------------------------ */

core_code api_calib_oom(core_err *err);
/* A result member; a non-finite number is written as null, out of memory sets *bad = 2. */
void api_calib_num(cJSON *o, const char *key, double v, int *bad);
/* {"static": {"x", "y"}, "magnitude", "direction_deg", "1x": {"x": {"amp", "phase_deg"},
 * "y": {...}, "major", "minor"}} (the 1x part when has_1x) */
void api_calib_loads(cJSON *o,
                     const char *key,
                     double sx,
                     double sy,
                     int has_1x,
                     double complex x1,
                     double complex y1,
                     int *bad);
/* The end of a run that reports bearings (model_comparison, calibrate): res's "bearings" —
 * measured and model loads (st, dy) of the nm measured bearings and their difference — then
 * *res becomes job->result (taken, *res = NULL), or the error of bad (or of a member). */
core_code api_calib_end(api_calib_job *job,
                        cJSON **res,
                        const api_calib_meas *mm,
                        size_t nm,
                        const double *st,
                        const double complex *dy,
                        int bad,
                        core_err *err);
/* The error of a result with *bad set: out of memory (2) or a non-finite value. */
core_code api_calib_finish_bad(int bad, core_err *err);
/* Measured loads of record m (the request's reference and low-pass) into mm, at most
 * API_CALIB_MAX_BRG; none is an error. */
core_code api_calib_measure(const api_calib_job *job,
                            const api_measurement *m,
                            api_calib_meas *mm,
                            size_t *n,
                            core_err *err);

#endif
