/* api/analysis/measurement/measurement.h — the analyses of stored measurement records:
 * bearing_load, spectrum, shaft_loads, bearing_identification (papers A and C). One engine,
 * api/analysis/measurement/meas_job.c, reads the type from the request; its rows share these
 * operations. */
#ifndef API_ANALYSIS_MEASUREMENT_H
#define API_ANALYSIS_MEASUREMENT_H

#include "api/analysis.h"

extern const api_analysis_ops api_measurement_ops;

#endif
