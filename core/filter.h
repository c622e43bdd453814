/* core/filter.h — zero-phase Butterworth filtering of measured records (MODEL §9, paper A:
 * 30 Hz low-pass against 50 Hz mains pick-up, 1.8–2.2 Hz band-pass around 2.08 Hz; paper C:
 * 8 Hz low-pass before identification).
 *
 * Design: analog Butterworth prototype poles, band edges prewarped (Omega = 2 fs tan(pi f/fs)),
 * bilinear transform, stored as a cascade of second-order sections (more robust than one
 * polynomial for narrow bands at high sample rates). Filtering runs the cascade forward and
 * backward (zero phase, squared magnitude) over a record extended at both ends by odd
 * reflection about the end samples, with each pass started from the steady-state section
 * state scaled by its first sample — the edge handling of scipy.signal.sosfiltfilt (padtype
 * "odd", default padlen). */
#ifndef CORE_FILTER_H
#define CORE_FILTER_H

#include <complex.h>
#include <stddef.h>

#include "core/err.h"

/* Largest accepted design order (prototype order; a band-pass has twice as many poles). */
#define CORE_FILTER_MAX_ORDER 16

typedef struct core_filter core_filter;       /* designed second-order sections */
typedef struct core_filter_ws core_filter_ws; /* padded record scratch for one filter */

/* Butterworth low-pass of the given order (1..CORE_FILTER_MAX_ORDER) with -3 dB cutoff fc
 * (1/s, 0 < fc < fs/2) at sample rate fs (1/s), one pass: |H(fc)| = 1/sqrt(2), H(0) = 1.
 * NULL + err (CORE_E_INVALID for bad order/frequencies, CORE_E_NONFINITE, CORE_E_NOMEM) on
 * failure; caller destroys with core_filter_destroy. */
core_filter *core_filter_lowpass_create(int order, double fc, double fs, core_err *err);

/* Butterworth band-pass with -3 dB edges f_lo < f_hi (1/s, inside (0, fs/2)); order is that of
 * the low-pass prototype (as scipy.signal.butter(order, [f_lo, f_hi], "band")): 2*order poles.
 * One pass: |H| = 1 at the centre f0 with tan(pi f0/fs)^2 = tan(pi f_lo/fs) tan(pi f_hi/fs),
 * 1/sqrt(2) at both edges. NULL + err as for the low-pass. */
core_filter *
core_filter_bandpass_create(int order, double f_lo, double f_hi, double fs, core_err *err);

/* NULL is fine. */
void core_filter_destroy(core_filter *f);

/* One-pass (causal) frequency response H(exp(i 2 pi freq/fs)) at freq (1/s), fs of the design;
 * f is read only. The zero-phase filter of core_filter_filtfilt has response |H|^2. */
double complex core_filter_response(const core_filter *f, double freq);

/* Samples added at each end by the reflection padding (3 * (2 * sections + 1), as scipy). A
 * record must be longer than this. */
size_t core_filter_padlen(const core_filter *f);

/* Scratch for filtering records of up to n_max samples with filter f (f is only read for its
 * size; any filter with no more sections may use the workspace). NULL + err (CORE_E_INVALID
 * for n_max == 0, CORE_E_LIMIT on size overflow, CORE_E_NOMEM) on failure. */
core_filter_ws *core_filter_ws_create(const core_filter *f, size_t n_max, core_err *err);

/* NULL is fine. */
void core_filter_ws_destroy(core_filter_ws *ws);

/* Zero-phase filtering of x[0..n) into y[0..n) (y may equal x). f and x are read only; ws is
 * scratch. Returns CORE_OK; CORE_E_DIM when n <= core_filter_padlen(f) (record too short) or
 * n exceeds the workspace; CORE_E_NONFINITE when x holds NaN or Inf (y untouched). */
core_code core_filter_filtfilt(
    const core_filter *f, const double *x, size_t n, double *y, core_filter_ws *ws, core_err *err);

#endif
