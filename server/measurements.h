/* server/measurements.h — stored measurement records (migrations/0002) and the job creation
 * that resolves a request's measurement_id / reference_measurement_id (issue 7).
 *
 * Storage: measurements.meta holds the record's JSON without samples
 * (api_measurement_meta_json); measurement_channels one row per channel whose data BLOB is
 * the samples as little-endian float32. An insert is one transaction (STYLE D1). */
#ifndef SRV_MEASUREMENTS_H
#define SRV_MEASUREMENTS_H

#include <stdint.h>

#include <cjson/cJSON.h>
#include <sqlite3.h>

#include "api/job.h"
#include "api/measurement.h"
#include "api/report.h"
#include "core/err.h"
#include "server/srv.h"

/* Store record m of unit_id. SRV_E_NOT_FOUND when the unit does not exist. *id gets the new
 * id, created_at (40 bytes) its time. */
core_code srv_db_meas_insert(sqlite3 *db,
                             int64_t unit_id,
                             const api_measurement *m,
                             int64_t *id,
                             char *created_at,
                             core_err *err);

/* [{id, unit_id, title, time?, speed_rpm?, sample_rate_hz, n_channels, n_samples, created_at}]
 * of unit_id, oldest first. SRV_E_NOT_FOUND when the unit does not exist. */
core_code srv_db_meas_list(sqlite3 *db, int64_t unit_id, cJSON **out, core_err *err);

/* Load record mid: *out (caller destroys), *unit_id, created_at (40 bytes, may be NULL).
 * SRV_E_NOT_FOUND; SRV_E_DB also for a BLOB of the wrong size. */
core_code srv_db_meas_load(sqlite3 *db,
                           int64_t mid,
                           api_measurement **out,
                           int64_t *unit_id,
                           char *created_at,
                           core_err *err);

/* Delete record mid with its channels. SRV_E_NOT_FOUND. */
core_code srv_db_meas_delete(sqlite3 *db, int64_t mid, core_err *err);

/* The records a job borrows (api_job_create_with_data). */
typedef struct srv_meas_hold {
    api_measurement *meas, *ref;
    /* pull_separation's "measurement_ids": n_set records in the order of the ids */
    api_measurement **set;
    size_t n_set;
} srv_meas_hold;

/* api_job_create_with_data with the request's "measurement_id" and
 * "reference_measurement_id" loaded from db (records of the job's unit only: unit_id, or,
 * when 0, the unit of job job_id). A missing record is a 422 at its member's pointer. The
 * creation of a spectrum job runs under ctx->fft_mu: it plans FFTW there (core/spectrum.h;
 * the only FFTW planner calls of the process are these and the destruction). hold
 * keeps the records until srv_job_destroy. Returns rep->code as api_job_create does.
 * With unit_id given (the analyses handler) the job is only validated
 * (api_job_check_with_data: nothing computed, no FFTW plan) and can only be asked its type;
 * with job_id (the worker) it is made to run. */
core_code srv_job_create(srv_ctx *ctx,
                         srv_store *db,
                         int64_t unit_id,
                         int64_t job_id,
                         const char *unit_json,
                         size_t unit_len,
                         const char *request_json,
                         size_t request_len,
                         api_job **out,
                         srv_meas_hold *hold,
                         api_report *rep,
                         int *unit_failed);

/* api_job_destroy (under ctx->fft_mu for a spectrum job), then the held records. job may be
 * NULL. */
void srv_job_destroy(srv_ctx *ctx, api_job *job, srv_meas_hold *hold);

/* Body cap of a request: cfg.body_max, raised to API_MAX_MEAS_CSV_BYTES for a text/csv POST
 * to /api/v1/units/{id}/measurements (a 10-minute 18-channel record at 1 kHz is ~130 MB of
 * CSV; the CSV parser builds no tree, so it costs the body plus 8 bytes per sample). */
size_t
srv_body_max(const srv_ctx *ctx, const char *method, const char *path, const char *content_type);

/* 1 when a POST to path may carry content_type other than JSON: text/csv for
 * /api/v1/units/{id}/measurements. */
int srv_meas_accepts_type(const char *path, const char *content_type);

#endif
