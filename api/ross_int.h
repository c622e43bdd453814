/* api/ross_int.h — what ROSS import (api/ross_import.c) and export (api/ross_export.c) share.
 * Not for server/ (STYLE L4). */
#ifndef API_ROSS_INT_H
#define API_ROSS_INT_H

#include <cjson/cJSON.h>

#include "api/report.h"
#include "core/err.h"

/* A conversion's context: errors, the warnings array, the document the pointers point into
 * ("ross" or "unit"), and whether memory ran out. */
typedef struct rctx {
    api_report *rep;
    cJSON *warn; /* array */
    const char *doc;
    int oom;
} rctx;

/* Appends {"document", "pointer": ptr, "message"} to c->warn (c->oom when out of memory). */
void api_ross_warn(rctx *c, const char *ptr, const char *fmt, ...)
    __attribute__((format(printf, 3, 4)));

/* Print doc into *out and warn into *warn_out, consuming both; on failure neither is set. */
core_code api_ross_take_both(cJSON *doc, char **out, cJSON *warn, char **warn_out, api_report *rep);

/* ROSS's bearing coefficient keys: k, c, m (q = 0, 1, 2) at 4 q + 2 i + j. */
extern const char *const api_ross_coef_keys[12];

#endif
