/* server/quantities.h — the process's one UDUNITS-2 unit system (api/quantity.h), loaded at
 * start and shared by every HTTP thread under a mutex: UDUNITS-2's parser keeps state in
 * globals, so conversions are serialized (they are rare and take microseconds). */
#ifndef SRV_QUANTITIES_H
#define SRV_QUANTITIES_H

#include <stddef.h>

#include "api/quantity.h"
#include "core/err.h"

typedef struct srv_units srv_units;

/* Load the unit database (ut_read_xml: $UDUNITS2_XML_PATH or the packaged udunits2.xml).
 * NULL + err when it cannot be read; callers go on without (quantity strings are then
 * refused with a message that says so). */
srv_units *srv_units_open(core_err *err);
void srv_units_close(srv_units *u); /* NULL is fine */

/* api_quantity_resolve_text under the lock (u NULL: no system, see above). */
core_code srv_units_resolve(srv_units *u,
                            api_doc kind,
                            const char *body,
                            size_t len,
                            char **out,
                            size_t *out_len,
                            api_report *rep);

/* For the CLI's files: *text (malloc'd, *len bytes) with its quantity strings converted,
 * replaced in place when anything changed. Loads a unit system for the call only when the
 * text has a string that starts like a number. CORE_OK, else rep filled. */
core_code srv_units_convert_text(api_doc kind, char **text, size_t *len, api_report *rep);

/* Print the plausibility warnings of a unit (api/plausible.h) to stderr, one line each:
 * "hydrorotor: warning: POINTER: MESSAGE". Returns how many. */
size_t srv_units_print_warnings(const char *unit_json, size_t len);

#endif
