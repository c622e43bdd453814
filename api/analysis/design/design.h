/* api/analysis/design/design.h — the design analyses: "ucs" (undamped critical speed map),
 * "frf" (frequency response functions), "design_report" (the HTML report, whose analyses are
 * jobs of their own) and "mass_properties" (mass, weight, centre of gravity, inertias). Engines:
 * api/analysis/design/ucs.c, api/analysis/design/frf.c, api/analysis/design/design_report.c over
 * api/analysis/design/design_job.c. */
#ifndef API_ANALYSIS_DESIGN_H
#define API_ANALYSIS_DESIGN_H

#include "api/analysis.h"

extern const api_analysis_ops api_ucs_ops;
extern const api_analysis_ops api_frf_ops;
extern const api_analysis_ops api_design_report_ops;
extern const api_analysis_ops api_mass_properties_ops; /* api/analysis/design/mass_properties.c */

#endif
