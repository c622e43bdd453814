/* api/unit.h — unit JSON (docs/API.md "Unit definition") -> core_unit, with every validation rule:
 * JSON Pointer per error, several errors per document, unknown fields refused by name,
 * nothing partial on failure. */
#ifndef API_UNIT_H
#define API_UNIT_H

#include <stddef.h>

#include <cjson/cJSON.h>

#include "api/report.h"
#include "core/err.h"
#include "core/unit.h"

typedef struct api_unit api_unit; /* opaque: the core_unit plus the storage of its arrays */

/* Parse and validate body (len bytes, need not be NUL-terminated).
 * CORE_OK: *out is a new unit the caller destroys. Else *out is NULL and rep lists up to
 * API_MAX_ERRORS errors, each with a JSON Pointer in where; rep->code is API_E_SYNTAX for
 * malformed JSON (400), API_E_SCHEMA for well-formed but invalid documents (422).
 * Read-only members a client may echo back ("id", "revision", "created_at", "updated_at")
 * are accepted and ignored. */
core_code api_unit_parse(const char *body, size_t len, api_unit **out, api_report *rep);
/* The same from a parsed document (quantity strings in it are resolved in place). */
core_code api_unit_parse_tree(cJSON *root, api_unit **out, api_report *rep);
void api_unit_destroy(api_unit *unit); /* NULL is fine */

/* The SI description (borrowed; lives as long as unit). */
const core_unit *api_unit_core(const api_unit *unit);

/* The unit's operating speed range and runaway speed (rpm; 0 where not given; issue 17). */
void api_unit_design_speeds(const api_unit *unit,
                            double *op_min_rpm,
                            double *op_max_rpm,
                            double *runaway_rpm);

/* The unit's name ("" when none). */
const char *api_unit_name(const api_unit *unit);

/* The node in model (of unit) of the component called name — a rigid body, then a bearing, by
 * name, then "generator" or "turbine" — or (size_t)-1 when there is none. */
struct core_model; /* core/fe.h (not included here: its <complex.h> would come with every unit) */
size_t
api_unit_component_node(const api_unit *unit, const struct core_model *model, const char *name);

#endif
