/* api/analysis/design/design_int.h — private parts of the design-review analyses of api/ (issue 17;
 * STYLE L4): "ucs", the undamped critical speed map (api/analysis/design/ucs.c, core/ucs.h, plot
 * api/plot/ucs.c), and "frf", frequency response functions (api/analysis/design/frf.c, core/frf.h,
 * plots api/plot/frf.c). They are wired the way the other analyses are (api/request.c, api/job.c
 * call the functions below, one line per dispatch site); api/analysis/design/design_job.c picks ucs
 * or frf. Not for server/.
 *
 * Requests (docs/API.md "Analysis requests"; api/openapi.yaml UcsRequest, FrfRequest):
 *   {"type":"ucs","stiffness":{"from","to","steps"} (N/m, log-spaced, both ends included),
 *    "modes"?: 1..API_MAX_MODES (default 4), "speed_rpm"?: {"from","to","steps"} — the speeds
 *    at which the real bearings' kxx, kyy are reported for the plot's overlay (default 0 to
 *    the unit's runaway_speed_rpm, else the top of its operating range, else its rated speed,
 *    31 steps), "bearings"?: "computed" | "typed"}
 *   {"type":"frf","speed_rpm": spin, "frequency_hz":{"from","to","steps"} (linear),
 *    "input":{"at","direction"}, "outputs":[{"at","direction"}, ...], "bearings"?}
 *   {"type":"design_report", "source"?: text shown as the report's input (the server writes
 *    "unit 7 revision 3 (hydrorotor 1.2.0)"), at most API_MAX_REPORT_SOURCE bytes}: the
 *   report of api/analysis/design/design_report.h rendered by the job (a worker, never an HTTP
 * thread: STYLE T3); its result is {"type":"design_report","html":"<!DOCTYPE html>..."} `at`: a
 * rigid body or bearing name, "generator", "turbine", or a node index; `direction`: "x", "y", "rx",
 * "ry". */
#ifndef API_DESIGN_INT_H
#define API_DESIGN_INT_H

#include <stddef.h>

#include <cjson/cJSON.h>

#include "api/analysis.h"
#include "api/limits.h"
#include "api/report.h"
#include "api/request.h"
#include "api/unit.h"
#include "core/err.h"
#include "core/fe.h"
#include "core/progress.h"

/* A DOF of the unit: a component (or node) and a direction. */
typedef struct api_dof_ref {
    api_point at; /* api/request.h: name or node index */
    int dir;      /* CORE_DOF_X, _Y, _RX, _RY */
} api_dof_ref;

typedef struct api_design_request {
    size_t n_k;
    double *k; /* ucs: stiffnesses, N/m (owned) */
    size_t n_freq;
    double *freq_hz; /* frf: excitation frequencies, Hz (owned) */
    api_dof_ref input;
    size_t n_out;
    api_dof_ref outputs[API_MAX_FRF_OUTPUTS];
    char source[API_MAX_REPORT_SOURCE + 1]; /* design_report: "" when not given */
} api_design_request;

/* ucs / frf members of root besides "type" and "bearings" into req->design (allocated here)
 * and, for ucs, req's speeds (the overlay's) and n_modes; checks member names. Returns 0, or
 * -1 when out of memory (errors in rep). */
/* The request's design members (req->design, zeroed) for the rows' parse; < 0 out of memory.
 * api_design_request_free is the rows' request-shape destroy. */
int api_design_request_new(api_request *req);
void api_design_request_free(api_request *req);

int api_ucs_request_parse(const cJSON *root,
                          const api_unit *unit,
                          api_request *req,
                          api_report *rep);
int api_frf_request_parse(const cJSON *root,
                          const api_unit *unit,
                          api_request *req,
                          api_report *rep);
void api_design_request_destroy(api_design_request *r); /* NULL is fine */

/* ---- jobs ------------------------------------------------------------------------------ */

typedef struct api_ucs_job api_ucs_job;
core_code api_ucs_job_create(const api_unit *unit,
                             const core_model *model,
                             const api_request *req,
                             api_ucs_job **out,
                             api_report *rep);
void api_ucs_job_destroy(api_ucs_job *job);
size_t api_ucs_n_items(const api_ucs_job *job);
core_code api_ucs_run_range(
    api_ucs_job *job, size_t i0, size_t i1, core_progress_fn progress, void *ctx, core_err *err);
core_code api_ucs_finish(const api_ucs_job *job, cJSON **out, core_err *err);
/* Items [i0, i1)' results into a chunk blob, and back (api/analysis.h load_chunk: commit 0
 * reads and checks only); ucs: every stiffness' criticals, frf: every frequency's H. */
void api_ucs_save_range(const api_ucs_job *job, size_t i0, size_t i1, api_buf *w);
core_code api_ucs_load_range(
    api_ucs_job *job, size_t i0, size_t i1, api_blob_reader *r, int commit, core_err *err);

typedef struct api_frf_job api_frf_job;
core_code api_frf_job_create(const api_unit *unit,
                             const core_model *model,
                             const api_request *req,
                             api_frf_job **out,
                             api_report *rep);
void api_frf_job_destroy(api_frf_job *job);
size_t api_frf_n_items(const api_frf_job *job);
core_code api_frf_run_range(
    api_frf_job *job, size_t i0, size_t i1, core_progress_fn progress, void *ctx, core_err *err);
core_code api_frf_finish(const api_frf_job *job, cJSON **out, core_err *err);
void api_frf_save_range(const api_frf_job *job, size_t i0, size_t i1, api_buf *w);
core_code api_frf_load_range(
    api_frf_job *job, size_t i0, size_t i1, api_blob_reader *r, int commit, core_err *err);

/* The row operations of a design analysis over items (ucs: stiffnesses, frf: frequencies),
 * from its typed api_NAME_* functions: parse (the design request's storage, then
 * api_NAME_request_parse), create on the model solved, at least two items a chunk, chunk k's
 * items by the one split (api/analysis.h), finish, destroy. Expands to api_NAME_ops. */
#define API_DESIGN_ITEMS_ROW(NAME, TYPE, SPEEDS)                                                   \
    static int NAME##_parse(const cJSON *root, const api_unit *unit, api_request *req,             \
                            api_report *rep)                                                       \
    {                                                                                              \
        return api_design_request_new(req) < 0 ? -1                                                \
                                               : api_##NAME##_request_parse(root, unit, req, rep); \
    }                                                                                              \
    static core_code NAME##_create(const api_job_env *env, void **state, api_report *rep)          \
    {                                                                                              \
        api_##NAME##_job *j = NULL;                                                                \
        core_code rc = api_##NAME##_job_create(env->unit, env->an_model, env->req, &j, rep);       \
        *state = j;                                                                                \
        return rc;                                                                                 \
    }                                                                                              \
    static size_t NAME##_max_chunks(const void *s, size_t max)                                     \
    {                                                                                              \
        return api_chunks_clamp(api_##NAME##_n_items(s) / 2, max);                                 \
    }                                                                                              \
    static core_code NAME##_run_chunk(void *s, size_t k, size_t n_chunks,                          \
                                      core_progress_fn progress, void *ctx, core_err *err)         \
    {                                                                                              \
        size_t i0, i1;                                                                             \
        api_chunk_range(api_##NAME##_n_items(s), k, n_chunks, &i0, &i1);                           \
        return api_##NAME##_run_range(s, i0, i1, progress, ctx, err);                              \
    }                                                                                              \
    static core_code NAME##_finish(void *s, cJSON **out, core_err *err)                            \
    {                                                                                              \
        return api_##NAME##_finish(s, out, err);                                                   \
    }                                                                                              \
    static void NAME##_destroy(void *s)                                                            \
    {                                                                                              \
        api_##NAME##_job_destroy(s);                                                               \
    }                                                                                              \
    /* a chunk's blob: its item range, then the items' results */                                  \
    static core_code NAME##_save_chunk(const void *s, size_t k, size_t n_chunks, api_buf *w,       \
                                       core_err *err)                                              \
    {                                                                                              \
        (void)err;                                                                                 \
        size_t i0, i1;                                                                             \
        api_blob_range(w, api_##NAME##_n_items(s), k, n_chunks, &i0, &i1);                         \
        api_##NAME##_save_range(s, i0, i1, w);                                                     \
        return CORE_OK;                                                                            \
    }                                                                                              \
    static core_code NAME##_load_chunk(void *s, size_t k, size_t n_chunks, api_blob_reader *r,     \
                                       int commit, core_err *err)                                  \
    {                                                                                              \
        size_t i0, i1;                                                                             \
        api_blob_expect_range(r, "item", api_##NAME##_n_items(s), k, n_chunks, &i0, &i1);          \
        return api_##NAME##_load_range(s, i0, i1, r, commit, err);                                 \
    }                                                                                              \
    static const api_request_shape NAME##_shape = {                                                \
        TYPE, NULL, SPEEDS, 0, NAME##_parse, api_design_request_free, NULL};                       \
    const api_analysis_ops api_##NAME##_ops = {                                                    \
        &NAME##_shape, NAME##_create,  NAME##_max_chunks, NAME##_run_chunk,                        \
        NAME##_finish, NAME##_destroy, NAME##_save_chunk, NAME##_load_chunk}

#endif
