/* api/analysis/time/time.h — the nonlinear time-domain analyses with rub on a reduced model
 * (paper F): reduction (full vs reduced eigenvalues), transient (a run in time), bifurcation
 * (speed-stepped Poincare sections). One engine, api/analysis/time/rub_job.c; the ops for their
 * rows. */
#ifndef API_ANALYSIS_TIME_H
#define API_ANALYSIS_TIME_H

#include "api/analysis.h"

extern const api_analysis_ops api_reduction_ops;
extern const api_analysis_ops api_transient_ops;
extern const api_analysis_ops api_bifurcation_ops;

#endif
