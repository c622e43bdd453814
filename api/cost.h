/* api/cost.h — what an analysis request will cost, estimated before it is queued (issue 11:
 * "a ~90-byte request runs ~21 min on both cores"). Every member is within its own cap
 * (api/limits.h, api/analysis/time/rub_int.h), but caps multiply: revolutions x speeds x sweep
 * points x the model's size. The estimate counts floating-point work, to within a small factor:
 *   eigen-solution of n DOF (modal, static, each Campbell / unbalance / reduction speed, each
 *     sweep point of those): 10 (2n)^3 (QZ on the first-order pencil, LAPACK dggev);
 *   one revolution of a transient (each bifurcation speed integrates its revolutions):
 *     350 right-hand sides x 2 (2m)^2, m the DOF integrated (the masters of a reduced
 *     model, else n; core/transient.h: ~350 right-hand sides per revolution at rtol 1e-8);
 *   a sweep: its points times the estimate of its analysis.
 * Types without a multiplying member (measurement analyses, bearing coefficients,
 * calibration) are bounded by their own caps and cost 0 here. */
#ifndef API_COST_H
#define API_COST_H

#include <stddef.h>

#include "api/report.h"
#include "core/unit.h"

/* Estimated work of request (JSON text) on unit u, in floating-point operations: CORE_OK
 * and *work. Over API_MAX_JOB_WORK: API_E_SCHEMA (422) with one error per member that
 * multiplies the work (e.g. /revolutions, /speed_rpm/steps, /parameters/0/steps), each
 * saying the estimate and the cap. A request that does not parse costs 0 here (its own
 * parser reports it). */
core_code api_request_cost(
    const char *request_json, size_t len, const core_unit *u, double *work, api_report *rep);

#endif
