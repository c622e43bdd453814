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

typedef struct api_calib_job api_calib_job;
/* The job of a parsed request (taken over) on unit (borrowed). */
core_code api_calib_job_create(const api_unit *unit,
                               api_calib_request *req,
                               api_calib_job **out,
                               api_report *rep);
void api_calib_job_destroy(api_calib_job *job); /* NULL is fine */
const char *api_calib_job_type(const api_calib_job *job);
core_code
api_calib_job_run(api_calib_job *job, core_progress_fn progress, void *ctx, core_err *err);
core_code api_calib_job_finish(api_calib_job *job, cJSON **out, core_err *err);

#endif
