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

/* max_chunks of the speed-range analyses (state: an api_linear_head first): two speeds a
 * chunk at least. */
size_t api_linear_max_chunks(const void *state, size_t max_chunks);

/* The core error as the job's error at JSON Pointer `pointer`. */
core_code api_linear_report_core(api_report *rep, const core_err *e, const char *pointer);

#endif
