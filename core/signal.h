/* core/signal.h — small signal-processing pieces of the measurement analyses (MODEL §9):
 * the least-squares sine fit of a tone of known frequency, and the revolutions marked by a
 * keyphasor. Pure functions on sample arrays; times are t_i = i / fs from the first sample. */
#ifndef CORE_SIGNAL_H
#define CORE_SIGNAL_H

#include <stddef.h>

#include "core/err.h"

/* x_i ~ offset + c cos(w t_i) + s sin(w t_i) in the least-squares sense, written as
 * offset + amp cos(w t + phase): amp = hypot(c, s), phase = atan2(-s, c) (rad, in (-pi, pi]).
 * Phases refer to t = 0 at the first sample (docs/API.md). */
typedef struct core_sine_fit {
    double offset, c, s;
    double amp, phase;
} core_sine_fit;

/* Fit x (n samples at fs Hz) at angular frequency w (rad/s). The 3 x 3 normal equations are
 * solved by Cholesky (LAPACK dpotrf, dpotrs): over whole periods their columns 1, cos, sin
 * are nearly orthogonal (condition ~2), so nothing is lost against a QR of the n x 3 design,
 * which a ten-minute record would have to copy. CORE_E_INVALID (n < 3, fs or w not finite
 * and > 0), CORE_E_SINGULAR (reciprocal condition number <= 1e3 eps: the columns are
 * dependent — w at a multiple of the Nyquist frequency pi fs, or far less than a period). */
core_code core_sine_fit_run(
    const double *x, size_t n, double fs, double w, core_sine_fit *out, core_err *err);

/* Keyphasor marks: the rising crossings of the mid level (min + max) / 2, sample j with
 * x[j-1] < mid <= x[j] — one per revolution, at its start. */
typedef struct core_keyphasor {
    size_t n_marks;         /* crossings found */
    size_t first, last;     /* sample index of the first and the last (0 when none) */
    double samples_per_rev; /* mean spacing (last - first) / (n_marks - 1); 0 with < 2 marks */
} core_keyphasor;

/* Scan x (n samples) for its marks: the first up to max_marks indices into marks (NULL with
 * max_marks 0), the count, first, last and spacing into kp. A constant signal has none. */
void core_keyphasor_scan(
    const double *x, size_t n, size_t *marks, size_t max_marks, core_keyphasor *kp);

/* Spin speed (rad/s) of marks spaced samples_per_rev at fs Hz: 2 pi fs / samples_per_rev;
 * 0 when kp has fewer than two marks. */
double core_keyphasor_speed(const core_keyphasor *kp, double fs);

/* Shaft displacement (ux, uy) from two proximity probes at angles a1, a2 (rad, from x toward
 * y) reading d1, d2 along their directions e(a) = (cos a, sin a): u . e(a1) = d1,
 * u . e(a2) = d2, solved by Cramer's rule sample by sample (n samples). CORE_E_SINGULAR when
 * the probes are parallel (|sin(a2 - a1)| <= 1e-6; callers choose probes 0.1 apart). */
core_code core_probe_displacement(const double *d1,
                                  const double *d2,
                                  size_t n,
                                  double a1,
                                  double a2,
                                  double *ux,
                                  double *uy,
                                  core_err *err);

/* Mean, sample standard deviation (n - 1 in the denominator; 0 for one sample), minimum and
 * maximum of n >= 1 values, by two passes (the mean first: no cancellation of large sums). */
typedef struct core_series_stats {
    double mean, std, min, max;
} core_series_stats;

void core_series_stats_of(const double *v, size_t n, core_series_stats *out);

#endif
