/* api/plausible.h — warnings for values that are valid but unlikely for a vertical hydro
 * unit (a 1000 m shaft diameter is a millimetre value typed as metres): reported in
 * warnings[] of unit responses and job results, never refused. The ranges and their reasons
 * are one table, api/plausible.c. A unit's rim offset is always explained (which way the rim
 * sits: its sign is easy to get backwards, docs/rim_offset.md). */
#ifndef API_PLAUSIBLE_H
#define API_PLAUSIBLE_H

#include <cjson/cJSON.h>

#include "api/quantity.h"

/* Append to warnings (a JSON array) one {"document", "pointer", "value", "message"} per number
 * of root (a document of kind, quantities already resolved: api_quantity_resolve) outside its
 * plausible range; "document" is "unit" or "request". Returns the number
 * appended, or -1 when out of memory. */
long api_plausible_check(api_doc kind, const cJSON *root, cJSON *warnings);

/* The warnings of a unit and (if request_json is not NULL) an analysis request as compact JSON
 * array text ("[...]", core_malloc'd, free with api_free) in *out, NULL when there are none
 * (or a text is not JSON: the parsers report that). CORE_OK, or CORE_E_NOMEM (*out NULL). */
core_code api_plausible_warnings_text(const char *unit_json,
                                      size_t unit_len,
                                      const char *request_json,
                                      size_t request_len,
                                      char **out);

/* The same for the generic job (api/job.c), whose request is already parsed: *out is the
 * array (a tree, the caller deletes it), NULL when there are none. CORE_OK or CORE_E_NOMEM. */
core_code
api_plausible_warnings(const char *unit_json, size_t unit_len, const cJSON *request, cJSON **out);

#endif
