/* api/analysis/design/design_report.h — the printable design report of a unit (issue 17): one
 * self-contained HTML page (inline SVG, inline print stylesheet, no external assets) from the
 * analyses a design review runs, computed here in the caller's thread
 * (api/analysis/design/design_report.c). */
#ifndef API_DESIGN_REPORT_H
#define API_DESIGN_REPORT_H

#include <stddef.h>

#include "api/report.h"
#include "core/err.h"

/* Report on unit_json (len bytes): modal at the rated speed, Campbell with separation margins
 * from 0 to the runaway speed (else 1.3 x the top operating speed), the undamped critical
 * speed map and the unbalance response over the same range, with the unit's drawing (its first
 * mode shape); with a magnetic pull, the stationary point at the rated speed and its stability;
 * with a turbine clearance, the rub check (static offset plus the largest unbalance orbit at
 * the runner against the clearance). source names the input (file name, "unit 7 revision 3"; shown
 * as given). CORE_OK: *html NUL-terminated (api_free). A unit without rated_speed_rpm is refused
 * (API_E_SCHEMA at /rated_speed_rpm); unit errors as api_unit_parse; an analysis that fails
 * gives its error (rep, pointer "" and the analysis named). */
core_code api_design_report(
    const char *unit_json, size_t len, const char *source, char **html, api_report *rep);

#endif
