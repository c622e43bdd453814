/* api/margins.h — separation margins and a pass/fail verdict on a Campbell result's critical
 * speeds (issue 17; docs/separation_margins.md has the rule, its source and the choices). */
#ifndef API_MARGINS_H
#define API_MARGINS_H

#include <cjson/cJSON.h>

#include "api/unit.h"
#include "core/err.h"

/* Add the member "separation_margins" to the Campbell result document doc (a tree, changed in
 * place) using unit's rated speed, operating_speed_range_rpm and runaway_speed_rpm;
 * campbell_top_rpm is the sweep's highest speed (criticals above it were not searched for). A
 * unit without a rated speed or an operating range gets no member (nothing to judge against).
 * CORE_OK, or CORE_E_INVALID for a document that is not a Campbell result, CORE_E_NOMEM, or
 * CORE_E_NONFINITE (then doc may hold a partial member: the caller drops it). */
core_code api_margins_add(const api_unit *unit, double campbell_top_rpm, cJSON *doc, core_err *err);

#endif
