/* api/analysis/measurement/measurement.h — the analyses of stored measurement records:
 * bearing_load, spectrum, shaft_loads, bearing_identification (papers A and C), one file each
 * over the job they share (api/analysis/measurement/meas_job.c); one operations object per row
 * (measurement.c). */
#ifndef API_ANALYSIS_MEASUREMENT_H
#define API_ANALYSIS_MEASUREMENT_H

#include "api/analysis.h"

extern const api_analysis_ops api_bearing_load_ops;
extern const api_analysis_ops api_spectrum_ops;
extern const api_analysis_ops api_shaft_loads_ops;
extern const api_analysis_ops api_bearing_identification_ops;

#endif
