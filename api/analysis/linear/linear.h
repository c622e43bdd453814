/* api/analysis/linear/linear.h — the linear analyses of the model at given speeds: modal,
 * campbell, unbalance_response and static (the stationary point). Each file exports its
 * operations for its row in api/analysis.c. */
#ifndef API_ANALYSIS_LINEAR_H
#define API_ANALYSIS_LINEAR_H

#include "api/analysis.h"

extern const api_analysis_ops api_modal_ops;
extern const api_analysis_ops api_campbell_ops;
extern const api_analysis_ops api_unbalance_ops;
extern const api_analysis_ops api_static_ops;

/* What every linear analysis's state starts with: the request, the unit, the model (node
 * positions for the result) and the model solved (the linearization's under a nonlinear pull). */
typedef struct api_linear_head {
    const api_request *req;
    const api_unit *unit;
    const core_model *model;
    const core_model *an_model;
} api_linear_head;

/* A zeroed state of `size` bytes (a struct whose first member is an api_linear_head) with the
 * head filled from env, also stored in *state (the generic job destroys it whatever happens
 * next); NULL after reporting out of memory in rep. */
void *api_linear_state_new(const api_job_env *env, size_t size, void **state, api_report *rep);

/* max_chunks of the speed-range analyses (state: an api_linear_head first). */
size_t api_linear_max_chunks(const void *state, size_t max_chunks);

/* The one split of a speed list into n_chunks contiguous ranges [k n / N, (k + 1) n / N):
 * chunks are independent, so the merged result is the same whatever the split. */
void api_linear_chunk_range(size_t n, size_t k, size_t n_chunks, size_t *i0, size_t *i1);

/* Chunks for a sweep of n_speeds: at least two speeds per chunk (a chunk costs a workspace,
 * worth it only with work), at most max_chunks. */
size_t api_linear_speed_chunks(size_t n_speeds, size_t max_chunks);

/* The core error as the job's error at JSON Pointer `pointer`. */
core_code api_linear_report_core(api_report *rep, const core_err *e, const char *pointer);

#endif
