/* api/analysis/calibration/calibration.h — the model against measurements: model_comparison,
 * calibrate (a least-squares fit of unit parameters) and pull_separation (magnetic pull from
 * records at several excitations), one file each over the job they share
 * (api/analysis/calibration/calib_job.c); one operations object per row (calibration.c). */
#ifndef API_ANALYSIS_CALIBRATION_H
#define API_ANALYSIS_CALIBRATION_H

#include "api/analysis.h"

extern const api_analysis_ops api_model_comparison_ops;
extern const api_analysis_ops api_calibrate_ops;
extern const api_analysis_ops api_pull_separation_ops;

#endif
