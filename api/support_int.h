/* api/support_int.h — bearing supports in the unit JSON (issue 6; api/bearing_support.c).
 * Internal to api/. */
#ifndef API_SUPPORT_INT_H
#define API_SUPPORT_INT_H

#include <cjson/cJSON.h>

#include "api/report.h"
#include "core/unit.h"

/* Parse bearing item's optional "support": {"k": [[kxx, kxy], [kyx, kyy]] (N/m, required,
 * finite, kxx, kyy > 0), "c": [[...]] (N s/m, optional, finite, direct coefficients >= 0,
 * default 0), "m" (kg, optional, >= 0, default 0)} into b (has_support, support_k,
 * support_c, support_m). ptr is the bearing's JSON Pointer ("/bearings/2"); errors go to rep
 * at their pointers ("/bearings/2/support/k/0/0"). Absent: b is left without a support.
 * Returns 1 when absent or valid, 0 when an error was added. */
int api_bearing_support_parse(const cJSON *item, const char *ptr, core_bearing *b, api_report *rep);

#endif
