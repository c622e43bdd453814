/* api/quantity.h — quantities with units in JSON documents: any dimensional number of a unit,
 * an analysis request or a measurement's metadata may also be a string "<number> <unit>"
 * ("1000 mm", "150 MN/m", "2.3 t", "300 rpm"), converted with UDUNITS-2 into the unit the
 * field is given in (SI, or rpm / Hz / degrees for the *_rpm, *_hz, *_deg fields; STYLE U1)
 * and refused at its JSON Pointer when its dimension is wrong ("expected a length (m), got
 * kg (a mass)").
 *
 * Which field has which dimension is one table (api/quantity.c, api_quantity_field), next to
 * the number reader of api/json_check.c: the parsers read plain numbers after
 * api_quantity_resolve has replaced every quantity string of the tree by its value.
 *
 * Threads: UDUNITS-2's parser keeps its state in globals (ut_parse, ut_get_status), so calls
 * that take a ut_system must be serialized by the caller — the server loads one system at
 * start (server/quantities.c) and holds a mutex around these calls, as it does for FFTW. */
#ifndef API_QUANTITY_H
#define API_QUANTITY_H

#include <stddef.h>

#include <cjson/cJSON.h>
#include <udunits2.h>

#include "api/report.h"

/* Which document a pointer belongs to (the same key means different things in each). */
typedef enum api_doc { API_DOC_UNIT = 0, API_DOC_REQUEST, API_DOC_MEASUREMENT } api_doc;

/* One dimension: the unit its fields are given in (UDUNITS-2 syntax) and its name. */
typedef struct api_dim {
    const char *unit; /* "m", "N/m", "rpm", ... */
    const char *what; /* "a length", ... for messages */
    int rotation;     /* 1: a rotational speed (needs an angle, Hz refused), 2: a frequency (angles
                       * refused), 3: an angle (needs an angle unit); see api/quantity.c */
} api_dim;

/* The dimension of the number at JSON Pointer ptr of a document of kind, or NULL when that
 * field takes a plain number only (counts, ratios, names) or is not known. */
const api_dim *api_quantity_field(api_doc kind, const char *ptr);

/* 1 when pointer ptr matches pattern: tokens compare equal or the pattern's token is "*". */
int api_ptr_match(const char *pattern, const char *ptr);

/* Add what the unit database lacks and this API's documents use ("deg", "rev").
 * Called once after ut_read_xml, before the system is shared. CORE_OK or CORE_E_NOMEM. */
core_code api_quantity_system_extend(ut_system *sys);

/* Convert text ("1000 mm") to the unit of dim. CORE_OK and *out; else API_E_SCHEMA and a
 * message in msg (cap bytes: "expected a length (m), got kg (a mass)"). */
core_code api_quantity_convert(
    ut_system *sys, const api_dim *dim, const char *text, double *out, char *msg, size_t cap);

/* Replace, in place, every string of root at a field of api_quantity_field(kind, ...) by its
 * converted number. Errors go to rep at their pointers (API_E_SCHEMA). Returns the number of
 * strings converted; -1 on out of memory (also reported). sys NULL: each quantity string is
 * refused at its pointer (no unit database). */
long api_quantity_resolve(ut_system *sys, api_doc kind, cJSON *root, api_report *rep);

/* Text in, text out: parse body (api_json_parse), resolve, and when anything was converted
 * set *out to the compact print of the new document (core_malloc'd, free with api_free) and
 * *out_len to its length; *out NULL when nothing changed (use body as it is). CORE_OK, else
 * rep->code (API_E_SYNTAX for invalid JSON, API_E_SCHEMA, CORE_E_NOMEM). */
core_code api_quantity_resolve_text(ut_system *sys,
                                    api_doc kind,
                                    const char *body,
                                    size_t len,
                                    char **out,
                                    size_t *out_len,
                                    api_report *rep);

#endif
