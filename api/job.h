/* api/job.h — one analysis job from JSON in to JSON out: the seam between server/ (and the
 * CLI) and the numerics. The server never sees core structs.
 *
 * Life of a job: api_job_create (parse + validate unit and request; builds the model),
 * api_job_run_chunk for every chunk k in [0, n_chunks) — concurrently from different threads
 * for different k — then api_job_finish (merge, track, serialise), api_job_destroy.
 * Sweep types split their speed list into n_chunks contiguous ranges; the merged result is
 * identical to a one-chunk run — except a bifurcation in parallel segments, whose segments
 * start afresh by design, so it equals a run of the same n_chunks (api/README.md "Chunk
 * portability"). */
#ifndef API_JOB_H
#define API_JOB_H

#include <stddef.h>

#include "api/report.h"
#include "core/err.h"
#include "core/progress.h"

typedef struct api_job api_job;

/* Parse and validate unit_json (a unit, docs/API.md) and request_json (an analysis request).
 * CORE_OK: *out is a new job the caller destroys. Else *out is NULL and rep lists the errors
 * with JSON Pointers into the document at fault: the unit is checked first and, when it fails,
 * the request is not examined (*unit_failed = 1; unit_failed may be NULL). rep->code tells
 * API_E_SYNTAX (400) from API_E_SCHEMA / CORE_E_INVALID / CORE_E_LIMIT (422). */
core_code api_job_create(const char *unit_json,
                         size_t unit_len,
                         const char *request_json,
                         size_t request_len,
                         api_job **out,
                         api_report *rep,
                         int *unit_failed);
void api_job_destroy(api_job *job); /* NULL is fine */

/* As api_job_create, for measurement analyses (bearing_load, spectrum, shaft_loads,
 * bearing_identification) whose request names stored records by "measurement_id" /
 * "reference_measurement_id": meas and ref are those records as the caller loaded them
 * (api/measurement.h; NULL when the request has none). They are borrowed and must outlive
 * the job. Other types ignore them. A spectrum job makes its FFTW plan here and frees it in
 * api_job_destroy: callers running jobs on several threads must serialize those two calls
 * (core/spectrum.h; the server holds a mutex). */
struct api_measurement;
core_code api_job_create_with_data(const char *unit_json,
                                   size_t unit_len,
                                   const char *request_json,
                                   size_t request_len,
                                   const struct api_measurement *meas,
                                   const struct api_measurement *ref,
                                   api_job **out,
                                   api_report *rep,
                                   int *unit_failed);

/* As api_job_create_with_data, but validate only: parse and check the unit and the request and
 * build the mesh, leaving out the work that computes (coefficients of geometry bearings,
 * stationary points, FFTW plans, per-speed storage). The job can be asked its type and
 * destroyed, nothing else. For HTTP handlers, which never compute (STYLE T3); what only the
 * computation can find (a geometry bearing without equilibrium) ends the job failed later. */
core_code api_job_check_with_data(const char *unit_json,
                                  size_t unit_len,
                                  const char *request_json,
                                  size_t request_len,
                                  const struct api_measurement *meas,
                                  const struct api_measurement *ref,
                                  api_job **out,
                                  api_report *rep,
                                  int *unit_failed);

/* As api_job_create_with_data (check_only 0) or api_job_check_with_data (check_only 1) for
 * a pull_separation request naming several stored records by "measurement_ids": set holds
 * the n_set records in the order of the ids (borrowed, outliving the job), ref the record of
 * "reference_measurement_id" (or NULL). */
core_code api_job_create_with_set(const char *unit_json,
                                  size_t unit_len,
                                  const char *request_json,
                                  size_t request_len,
                                  const struct api_measurement *const *set,
                                  size_t n_set,
                                  const struct api_measurement *ref,
                                  int check_only,
                                  api_job **out,
                                  api_report *rep,
                                  int *unit_failed);

/* Nonzero when creating and destroying a job of analysis type `type` (a request's "type")
 * must be serialized across threads: the analysis holds a process-wide resource (a spectrum
 * job's FFTW plan, core/spectrum.h). The server takes one lock around api_job_create* and
 * api_job_destroy for these types; NULL or an unknown type: 0. */
int api_job_type_serialized(const char *type);

/* "modal", "campbell", "unbalance_response", ... (static storage). */
const char *api_job_type(const api_job *job);

/* Number of chunks worth running in parallel, at most max_chunks (1 for single-speed types). */
size_t api_job_max_chunks(const api_job *job, size_t max_chunks);

/* Run chunk k of n_chunks (n_chunks the same for every call of this job). progress gets the
 * fraction of this chunk done; nonzero return cancels with CORE_E_CANCELLED. */
core_code api_job_run_chunk(
    api_job *job, size_t k, size_t n_chunks, core_progress_fn progress, void *ctx, core_err *err);

/* Nonzero when the job's chunks can run in other processes: its analysis saves and loads
 * chunk results (api_job_save_chunk / api_job_load_chunk). */
int api_job_chunks_portable(const api_job *job);

/* After api_job_run_chunk(job, k, n_chunks, ...) returned CORE_OK: chunk k's results as a
 * self-describing byte string (*blob malloc'd, caller frees with api_free; *len bytes). */
core_code api_job_save_chunk(
    api_job *job, size_t k, size_t n_chunks, unsigned char **blob, size_t *len, core_err *err);

/* Instead of api_job_run_chunk(job, k, n_chunks): take chunk k's results from a blob saved by
 * a job made from the same unit and request (possibly in another process or machine). A blob
 * of another analysis, another k or n_chunks, another model size, a truncated or corrupted
 * one is refused with CORE_E_INVALID and a detail naming what did not match; nothing is
 * written into the state then. May be called concurrently for different k. */
core_code api_job_load_chunk(
    api_job *job, size_t k, size_t n_chunks, const unsigned char *blob, size_t len, core_err *err);

/* After every chunk succeeded (run or loaded): merge and serialise. CORE_OK: *result_json is the
 * result document (docs/API.md shapes), NUL-terminated; caller frees with api_free. */
core_code api_job_finish(api_job *job, char **result_json, core_err *err);

/* Free a string returned by api/ (results, SVG, CSV, problem documents). NULL is fine. */
void api_free(void *p);

#endif
