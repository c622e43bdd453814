/* api/analysis/calibration/calibration.h — the model against measurements: model_comparison,
 * calibrate (a least-squares fit of unit parameters) and pull_separation (magnetic pull from
 * records at several excitations). One engine, api/analysis/calibration/calib_job.c, reads the type
 * from the request; its rows share these operations. */
#ifndef API_ANALYSIS_CALIBRATION_H
#define API_ANALYSIS_CALIBRATION_H

#include "api/analysis.h"

extern const api_analysis_ops api_calibration_ops;

#endif
