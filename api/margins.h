/* api/margins.h — separation margins and a pass/fail verdict on a Campbell result's critical
 * speeds (issue 17; docs/separation_margins.md has the rule, its source and the choices). */
#ifndef API_MARGINS_H
#define API_MARGINS_H

#include "api/unit.h"
#include "core/err.h"

/* For rc == CORE_OK: add the member "separation_margins" to the Campbell result document
 * *json (in place: *json is replaced by a new document, api_free) using unit's rated speed,
 * operating_speed_range_rpm and runaway_speed_rpm; campbell_top_rpm is the sweep's highest
 * speed (criticals above it were not searched for). A unit without a rated speed or an
 * operating range gets no member (nothing to judge against). rc != CORE_OK is passed on
 * untouched. On failure *json is freed and NULL (CORE_E_NOMEM, CORE_E_INVALID for a document
 * that is not a Campbell result). Returns the resulting code. */
core_code api_margins_annotate(
    const api_unit *unit, double campbell_top_rpm, core_code rc, char **json, core_err *err);

#endif
