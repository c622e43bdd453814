/* api/report.c — validation error list (see api/report.h). */
#include "api/report.h"

#include <stdarg.h>
#include <stdio.h>
#include <string.h>

void api_report_init(api_report *rep)
{
    memset(rep, 0, sizeof *rep);
}

static core_err *next_slot(api_report *rep, core_code code)
{
    if (rep->code == CORE_OK)
        rep->code = code;
    if (rep->n >= API_MAX_ERRORS) {
        rep->n_dropped++;
        return NULL;
    }
    return &rep->errors[rep->n++];
}

core_code api_report_add(api_report *rep, core_code code, const char *pointer, const char *fmt, ...)
{
    if (!rep)
        return code;
    core_err *e = next_slot(rep, code);
    if (!e)
        return code;
    e->code = code;
    snprintf(e->where, sizeof e->where, "%s", pointer ? pointer : "");
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(e->detail, sizeof e->detail, fmt, ap);
    va_end(ap);
    return code;
}

core_code api_report_add_err(api_report *rep, const core_err *err)
{
    if (!rep || !err)
        return err ? err->code : CORE_E_INTERNAL;
    core_err *e = next_slot(rep, err->code);
    if (e)
        *e = *err;
    return err->code;
}
