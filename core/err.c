/* core/err.c — first-error-wins error recording (STYLE E2). */
#include "core/err.h"

#include <stdarg.h>
#include <stdio.h>
#include <string.h>

void core_err_clear(core_err *err)
{
    if (!err)
        return;
    err->code = CORE_OK;
    err->where[0] = '\0';
    err->detail[0] = '\0';
    err->part = CORE_PART_NONE;
    err->index = 0;
    err->at_z = 0;
}

core_code core_err_set(core_err *err, core_code code, const char *where, const char *fmt, ...)
{
    if (!err || err->code != CORE_OK)
        return code;
    err->code = code;
    err->part = CORE_PART_NONE;
    err->index = 0;
    err->at_z = 0;
    snprintf(err->where, sizeof err->where, "%s", where ? where : "");
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(err->detail, sizeof err->detail, fmt, ap);
    va_end(ap);
    return code;
}

void core_err_at(core_err *err, core_part part, size_t index, int at_z)
{
    if (err && err->code != CORE_OK && err->part == CORE_PART_NONE) {
        err->part = part;
        err->index = index;
        err->at_z = at_z;
    }
}

const char *core_code_name(core_code code)
{
    switch (code) {
    case CORE_OK:
        return "CORE_OK";
    case CORE_E_NOMEM:
        return "CORE_E_NOMEM";
    case CORE_E_INVALID:
        return "CORE_E_INVALID";
    case CORE_E_DIM:
        return "CORE_E_DIM";
    case CORE_E_LIMIT:
        return "CORE_E_LIMIT";
    case CORE_E_SINGULAR:
        return "CORE_E_SINGULAR";
    case CORE_E_NOCONV:
        return "CORE_E_NOCONV";
    case CORE_E_NONFINITE:
        return "CORE_E_NONFINITE";
    case CORE_E_CANCELLED:
        return "CORE_E_CANCELLED";
    case CORE_E_INTERNAL:
        return "CORE_E_INTERNAL";
    case API_E_SYNTAX:
        return "API_E_SYNTAX";
    case API_E_SCHEMA:
        return "API_E_SCHEMA";
    case API_E_MEDIA_TYPE:
        return "API_E_MEDIA_TYPE";
    case API_E_TOO_LARGE:
        return "API_E_TOO_LARGE";
    case SRV_E_NOT_FOUND:
        return "SRV_E_NOT_FOUND";
    case SRV_E_METHOD:
        return "SRV_E_METHOD";
    case SRV_E_CONFLICT:
        return "SRV_E_CONFLICT";
    case SRV_E_QUEUE_FULL:
        return "SRV_E_QUEUE_FULL";
    case SRV_E_DB:
        return "SRV_E_DB";
    case SRV_E_IO:
        return "SRV_E_IO";
    case SRV_E_UNAUTHORIZED:
        return "SRV_E_UNAUTHORIZED";
    case SRV_E_FORBIDDEN:
        return "SRV_E_FORBIDDEN";
    case SRV_E_PRECONDITION:
        return "SRV_E_PRECONDITION";
    case SRV_E_NOT_ACCEPTABLE:
        return "SRV_E_NOT_ACCEPTABLE";
    case SRV_E_RATE_LIMITED:
        return "SRV_E_RATE_LIMITED";
    }
    return "CORE_E_INTERNAL";
}
