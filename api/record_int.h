/* api/record_int.h — the parts of the measurement-record reader (api/measurement.c) that the
 * analyses reading records share (api/analysis/measurement/, api/analysis/calibration/).
 * Not for server/ (which uses api/measurement.h). */
#ifndef API_RECORD_INT_H
#define API_RECORD_INT_H

#include <stddef.h>

#include <cjson/cJSON.h>

#include "api/measurement.h"
#include "api/report.h"
#include "core/unit.h"

/* Parse the record object obj found at JSON Pointer ptr ("" for a document, "/measurement"
 * inline in a request). with_samples 0: metadata only (CSV upload, stored metadata): channel
 * "samples" must be absent and the arrays are left NULL. u may be NULL (no bearing check).
 * CORE_OK and *out, else *out NULL and errors in rep. */
core_code api_meas_parse_item(const cJSON *obj,
                              const char *ptr,
                              const core_unit *u,
                              int with_samples,
                              api_measurement **out,
                              api_report *rep);

/* Index of the channel called name in m, or (size_t)-1. */
size_t api_meas_channel_index(const api_measurement *m, const char *name);

#endif
