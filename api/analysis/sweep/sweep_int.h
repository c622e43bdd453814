/* api/analysis/sweep/sweep_int.h — private seam of the `sweep` analysis (issue 4): one or two unit
 * parameters addressed by JSON Pointer (RFC 6901) into the unit document, a `static` or
 * `modal` analysis per grid point. api/request.c and api/job.c call these for the
 * type; everything else lives in api/analysis/sweep/sweep_request.c,
 * api/analysis/sweep/sweep_job.c, api/analysis/sweep/sweep_result.c and api/plot/sweep.c. Not for
 * use outside api/ (STYLE L4).
 *
 * Request (defaults in brackets):
 *   {"type": "sweep",
 *    "parameters": [{"pointer": "/generator/hub_z", "from": a, "to": b, "steps": n} |
 *                   {"pointer": "...", "values": [v, ...]}]       (1 or 2 entries;
 *                   "pointers": [p, ...] instead of "pointer" writes the value at up to
 *                   API_SWEEP_MAX_LINKED places, e.g. ["/generator/hub_z", "/rigid_bodies/0/z"]),
 *    "analysis": {"type": "static" | "modal", "speed_rpm": N, "modes" [4],
 *                 "continuation_steps" (static only, as the static analysis)}}
 * The pointer must address a number in the unit document (checked by api_job against the
 * unit). Grid point (i0, i1) is flat index i0 + n0 i1: the first parameter varies fastest;
 * a "row" is one value of the second parameter. A point whose edited unit fails validation
 * (api_unit_parse, or the mesh: e.g. hub_z off the shaft) is reported invalid with the
 * reason, not a job failure. */
#ifndef API_SWEEP_INT_H
#define API_SWEEP_INT_H

#include <stddef.h>

#include <cjson/cJSON.h>

#include "api/chunk_blob.h"
#include "api/json_check.h"
#include "api/limits.h"
#include "api/report.h"
#include "api/request.h"
#include "api/unit.h"
#include "core/err.h"
#include "core/progress.h"

/* One swept parameter: one value written at each of its pointers (several pointers move
 * linked quantities together, e.g. the generator hub and the rotor body for paper B's alpha). */
typedef struct api_sweep_param {
    size_t n_ptr;                                    /* 1 .. API_SWEEP_MAX_LINKED */
    int list;                                        /* 1: given as "pointers" */
    char pointer[API_SWEEP_MAX_LINKED][API_PTR_MAX]; /* RFC 6901 pointers into the unit */
    size_t n;                                        /* values (>= 1) */
    double *values;                                  /* owned (core_malloc) */
} api_sweep_param;

/* The parsed sweep request, hung on api_request.sweep (owned by it). */
typedef struct api_sweep_request {
    size_t n_params; /* 1 or 2 */
    api_sweep_param p[API_SWEEP_MAX_PARAMS];
    api_analysis analysis; /* API_ANALYSIS_STATIC or API_ANALYSIS_MODAL */
    double speed_rpm;      /* as requested */
    double omega;          /* rad/s */
    size_t n_modes;        /* frequencies reported per point */
    size_t continuation_steps;
} api_sweep_request;

/* Parse the members of a sweep request (root: an object whose "type" was read) into
 * req->sweep (new; api_request_destroy frees it with api_sweep_request_destroy), and set
 * req->n_speeds = 1, req->omegas, req->speeds_rpm (the analysis speed) and req->n_modes.
 * Errors go to rep with JSON Pointers into the request. Returns 0, or -1 when out of memory. */
int api_sweep_request_parse(const cJSON *root, api_request *req, api_report *rep);
void api_sweep_request_destroy(struct api_sweep_request *r); /* NULL is fine */

typedef struct api_sweep_job api_sweep_job;

/* The analysis part of a sweep job: unit_json (the unit document, unit_len bytes) is parsed
 * again and every pointer checked to address a number (errors at /parameters/i/pointer).
 * req is borrowed and must outlive the job. full = 0: check only (no per-point storage).
 * CORE_OK: *out is new. */
core_code api_sweep_job_create(const char *unit_json,
                               size_t unit_len,
                               const api_request *req,
                               int full,
                               api_sweep_job **out,
                               api_report *rep);
void api_sweep_job_destroy(api_sweep_job *job); /* NULL is fine */

/* Chunks worth running: min(max_chunks, rows of the grid) (points for one parameter). */
size_t api_sweep_max_chunks(const api_sweep_job *job, size_t max_chunks);

/* Chunk k of n_chunks: flat points [k P / N, (k + 1) P / N). progress gets the chunk's
 * fraction done; nonzero cancels with CORE_E_CANCELLED. Each chunk edits its own copy of the
 * unit document, so chunks may run concurrently. Fails only for CORE_E_NOMEM,
 * CORE_E_CANCELLED and bad arguments: analysis failures at a point are point results. */
core_code api_sweep_run_chunk(api_sweep_job *job,
                              size_t k,
                              size_t n_chunks,
                              core_progress_fn progress,
                              void *ctx,
                              core_err *err);

/* Chunk k's points into a chunk blob (CORE_E_INVALID when it has not run), and back instead
 * of running it (api/analysis.h load_chunk: commit 0 reads and checks only). */
core_code api_sweep_save_chunk(
    const api_sweep_job *job, size_t k, size_t n_chunks, api_buf *w, core_err *err);
core_code api_sweep_load_chunk(
    api_sweep_job *job, size_t k, size_t n_chunks, api_blob_reader *r, int commit, core_err *err);

/* After every chunk: the result JSON (api/analysis/sweep/sweep_result.c shapes), caller frees with
 * api_free. CORE_E_INTERNAL when a point has not run. */
core_code api_sweep_finish(api_sweep_job *job, cJSON **out, core_err *err);

/* ---- points and the result document (api/analysis/sweep/sweep_result.c)
 * ----------------------------- */

/* Outcome of one grid point. */
typedef struct api_sweep_point {
    int done;
    int valid;          /* 0: the edited unit is invalid (reason) or the analysis failed */
    char reason[192];   /* why invalid: "<pointer>: <message>" */
    int found;          /* a stationary point exists (always 1 for linear units) */
    int stable;         /* every root has Re < 0 (0 when not found) */
    double max_real;    /* max Re(lambda), rad/s (at the last state reached when not found) */
    double min_zeta;    /* smallest damping ratio of the reported modes (NAN: none) */
    double load_factor; /* static: lambda reached (1 when found) */
    double disp_hub;    /* static: rotor displacement |q_hub| / dR (D's e') */
    double ecc_hub;     /* static: air-gap eccentricity at the hub */
    double disp_rim_top, disp_rim_bottom; /* static: rim ends' rotor displacement / dR */
    size_t n_freq;
    double freq_hz[API_SWEEP_MAX_MODES]; /* lowest damped frequencies, Hz */
    size_t n_brg;
    double brg_load[API_SWEEP_MAX_BEARINGS]; /* static: |bearing load|, N */
} api_sweep_point;

/* Result document of a finished sweep (pts: n0 x n1 points, flat i0 + n0 i1). */
core_code api_sweep_result(const api_sweep_request *r,
                           const api_sweep_point *pts,
                           cJSON **out,
                           core_err *err);

#endif
