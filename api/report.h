/* api/report.h — a list of validation errors, one core_err each (STYLE E1, E6).
 * Filled by the parsers with JSON Pointers in `where`; turned into a problem document's
 * errors[] by api/problem.c. Caller's storage; no allocation. */
#ifndef API_REPORT_H
#define API_REPORT_H

#include <stddef.h>

#include "core/err.h"

#define API_MAX_ERRORS 32 /* errors[] entries kept per problem document */

typedef struct api_report {
    core_code code;   /* first error's code; CORE_OK when empty */
    size_t n;         /* entries in errors[] */
    size_t n_dropped; /* further errors beyond API_MAX_ERRORS */
    core_err errors[API_MAX_ERRORS];
} api_report;

void api_report_init(api_report *rep);
/* Add one error: pointer is a JSON Pointer ("/bearings/1/k/0/0", "" for the document).
 * rep may be NULL. Returns code. */
core_code api_report_add(api_report *rep, core_code code, const char *pointer, const char *fmt, ...)
    __attribute__((format(printf, 4, 5)));
/* Add a core_err as one entry (where becomes the pointer). */
core_code api_report_add_err(api_report *rep, const core_err *err);

#endif
