/* api/analysis/bearing/bearing.h — "bearing_coefficients": fluid-film bearing coefficients of
 * the unit's geometry bearings at the requested speeds (api/job_bearing.c). */
#ifndef API_ANALYSIS_BEARING_H
#define API_ANALYSIS_BEARING_H

#include "api/analysis.h"

extern const api_analysis_ops api_bearing_coefficients_ops;

#endif
