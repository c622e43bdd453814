/* api/analysis/sweep/sweep.h — "sweep": a grid of static or modal analyses over one or two
 * unit parameters (stability maps, pull lines; api/analysis/sweep/sweep_job.c). */
#ifndef API_ANALYSIS_SWEEP_H
#define API_ANALYSIS_SWEEP_H

#include "api/analysis.h"

extern const api_analysis_ops api_sweep_ops;

#endif
