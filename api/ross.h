/* api/ross.h — rotor files of ROSS (github.com/petrobras/ross, Rotor.save() as .json) to and
 * from hydrorotor units (issue 17; api/ross_import.c says how every element and field maps).
 *
 * Axis: ROSS numbers the nodes from 0 along the rotor axis, node n at the sum of the lengths
 * of shaft elements 0 .. n-1; hydrorotor's z runs down from the top end of the shaft (MODEL
 * §1). Node 0 becomes the top, z = ROSS's axial position; x, y keep their meaning. */
#ifndef API_ROSS_H
#define API_ROSS_H

#include <stddef.h>

#include "api/report.h"
#include "core/err.h"

/* ROSS rotor JSON (len bytes) -> *unit_json, a hydrorotor unit (NUL-terminated, api_free),
 * and *warnings_json, a JSON array of {"document": "ross", "pointer", "message"} naming every
 * element or field that was not mapped or was mapped by an approximation (never silently
 * dropped; "[]" when none; api_free). The unit is validated (api_unit_parse) before it is
 * returned. Errors at JSON Pointers into the ROSS document (or the unit's, for a unit that
 * does not validate): API_E_SYNTAX, API_E_SCHEMA, CORE_E_LIMIT, CORE_E_NOMEM. */
core_code api_ross_import(
    const char *ross, size_t len, char **unit_json, char **warnings_json, api_report *rep);

/* hydrorotor unit JSON -> *ross_json, a ROSS Rotor.save() JSON document (one ShaftElement per
 * element of the unit's mesh, so every component sits on a ROSS node), and *warnings_json as
 * for api_ross_import (document "unit": pointers into the unit). Errors as api_unit_parse. */
core_code api_ross_export(
    const char *unit, size_t len, char **ross_json, char **warnings_json, api_report *rep);

/* Append the warnings of a conversion (JSON array text `more`) to *warnings (a JSON array text
 * or NULL for none, core_malloc'd; replaced by the merged array). CORE_OK or CORE_E_NOMEM
 * (then *warnings is unchanged). */
core_code api_ross_merge_warnings(char **warnings, const char *more);

#endif
