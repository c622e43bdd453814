/* core/spectrum.h — Welch-averaged one-sided spectra of measured records, peak finding and
 * labelling of peaks by their known sources (MODEL §9; paper A Fig 4: vortex rope 0.65 Hz,
 * running speed 2.08 Hz, blade passing 10.4 Hz).
 *
 * Welch: segments of seg_len samples, consecutive segments overlapping by `overlap` samples,
 * each optionally mean-removed, multiplied by a periodic Hann window w[j] = 0.5 - 0.5 cos(2 pi
 * j / seg_len), transformed by FFTW (r2c); |X_k|^2 averaged over segments (P_k). With
 * S1 = sum w, S2 = sum w^2, df = fs/seg_len:
 *   amplitude (peak, coherent-gain corrected)  amp_k = 2 sqrt(P_k) / S1   (k = 0, Nyquist: 1x)
 *   power spectral density (unit^2 s)         psd_k = 2 P_k / (fs S2)   (k = 0, Nyquist: 1x)
 * so a sine of amplitude a centred on a bin reads amp = a, and sum_k psd_k df equals the mean
 * square of the windowed record (Parseval).
 *
 * Threads: FFTW's planner is not thread-safe. Plans are made only in core_spectrum_ws_create
 * (FFTW_ESTIMATE, so the planner measures nothing and touches no data) and freed only in
 * core_spectrum_ws_destroy: the caller must serialize these two calls process-wide (the server
 * creates workspaces under its own lock). core_spectrum_welch executes the workspace's plan
 * with fftw_execute_dft_r2c on the workspace's own arrays, which FFTW documents as thread-safe,
 * so workspaces may run concurrently on different threads once made. */
#ifndef CORE_SPECTRUM_H
#define CORE_SPECTRUM_H

#include <stddef.h>

#include "core/err.h"

typedef struct core_spectrum_ws core_spectrum_ws; /* FFTW plan, window and segment buffers */

typedef enum core_spectrum_detrend {
    CORE_SPECTRUM_DETREND_MEAN = 0, /* subtract each segment's mean (scipy welch default) */
    CORE_SPECTRUM_DETREND_NONE
} core_spectrum_detrend;

/* Workspace for segments of seg_len samples (>= 8). NULL + err (CORE_E_INVALID, CORE_E_NOMEM
 * also when FFTW cannot plan) on failure. Not thread-safe (see above). Caller destroys with
 * core_spectrum_ws_destroy. */
core_spectrum_ws *core_spectrum_ws_create(size_t seg_len, core_err *err);

/* NULL is fine. Not thread-safe (FFTW plan destruction). */
void core_spectrum_ws_destroy(core_spectrum_ws *ws);

/* Bins of the one-sided spectrum: seg_len / 2 + 1; bin k is at k * fs / seg_len. */
size_t core_spectrum_n_bins(const core_spectrum_ws *ws);

/* Welch spectrum of x[0..n) sampled at fs (1/s) with the workspace's segment length and the
 * given overlap (0 <= overlap < seg_len samples; seg_len/2 is usual). amp and psd (either may
 * be NULL) receive core_spectrum_n_bins(ws) values as defined above (unit of x; unit^2 s).
 * *n_segments (may be NULL) gets the number averaged. x is read only.
 * Returns CORE_OK; CORE_E_INVALID (fs <= 0 or not finite, bad overlap), CORE_E_DIM (n < seg_len:
 * record too short), CORE_E_NONFINITE (NaN/Inf in x). */
core_code core_spectrum_welch(const double *x,
                              size_t n,
                              double fs,
                              size_t overlap,
                              core_spectrum_detrend detrend,
                              core_spectrum_ws *ws,
                              double *amp,
                              double *psd,
                              size_t *n_segments,
                              core_err *err);

typedef enum core_peak_label {
    CORE_PEAK_UNKNOWN = 0,
    CORE_PEAK_1X,          /* running speed */
    CORE_PEAK_2X,          /* twice running speed */
    CORE_PEAK_BLADE_PASS,  /* blades x running speed */
    CORE_PEAK_VORTEX_ROPE, /* draft-tube vortex rope band, about 0.2-0.4 x running speed */
    CORE_PEAK_MAINS,       /* mains frequency pick-up */
    CORE_PEAK_MAINS_2X     /* twice mains frequency */
} core_peak_label;

typedef struct core_peak {
    double freq;           /* 1/s, parabolic interpolation */
    double amp;            /* amplitude at the interpolated maximum, unit of the spectrum */
    size_t bin;            /* the local-maximum bin */
    core_peak_label label; /* set by core_spectrum_label_peaks */
} core_peak;

/* How a peak between bins is refined. */
typedef enum core_peak_interp {
    /* Parabola through the natural logarithms of the three bins around the maximum (Gaussian /
     * log-parabolic interpolation; J. O. Smith, "Spectral Audio Signal Processing",
     * "Quadratic Interpolation of Spectral Peaks"). Any window, amplitude or PSD. For a Hann
     * amplitude spectrum the frequency is within 0.015 bin, but the amplitude reads up to 3.8 %
     * high (tone midway between bins). */
    CORE_PEAK_INTERP_PARABOLIC = 0,
    /* Exact for a tone in a Hann-windowed AMPLITUDE spectrum (amp of core_spectrum_welch):
     * with the larger neighbour's ratio r = |X_k+-1| / |X_k| the offset is
     * delta = +-(2 r - 1) / (1 + r) and amp = |X_k| / W(delta), W(d) = sinc(d) / (1 - d^2)
     * the Hann kernel (large-segment form, error O(1/seg_len^2)); follows from the Hann
     * transform being three shifted Dirichlet kernels (Harris, Proc. IEEE 66, 1978). */
    CORE_PEAK_INTERP_HANN
} core_peak_interp;

/* Local maxima of spec[0..n_bins) (bins 1..n_bins-2; spec[k] > spec[k-1], spec[k] >= spec[k+1])
 * at or above min_level, refined by interp; freq = (k + delta) df. spec must be positive at the
 * maxima. The largest max_peaks peaks are written to peaks in order of decreasing amp,
 * *n_peaks their count, labels CORE_PEAK_UNKNOWN. Returns CORE_OK, CORE_E_INVALID (df <= 0,
 * NULL pointers, unknown interp), CORE_E_DIM (n_bins < 3), CORE_E_NONFINITE. No allocation. */
core_code core_spectrum_peaks(const double *spec,
                              size_t n_bins,
                              double df,
                              double min_level,
                              core_peak_interp interp,
                              size_t max_peaks,
                              core_peak *peaks,
                              size_t *n_peaks,
                              core_err *err);

/* The sources a spectrum's peaks are matched against. */
typedef struct core_peak_sources {
    double omega;      /* running speed, rad/s (> 0) */
    int blades;        /* turbine blades (0: no blade-passing label) */
    double mains_freq; /* mains frequency, 1/s (0: no mains labels) */
    double tol;        /* match tolerance, 1/s (e.g. two bins); > 0 */
    double rope_lo;    /* vortex-rope band as fractions of running speed: default 0.2 */
    double rope_hi;    /* default 0.4 */
} core_peak_sources;

/* Default bands (rope 0.2-0.4); omega, blades, mains_freq, tol left 0 for the caller. */
void core_peak_sources_init(core_peak_sources *src);

/* Labels peaks[0..n): the harmonic source (1x, 2x, blade passing, mains, 2x mains) whose
 * frequency is nearest to the peak and within tol wins; otherwise a peak inside
 * [rope_lo, rope_hi] x running frequency (widened by tol) is the vortex rope; else UNKNOWN.
 * Returns CORE_OK or CORE_E_INVALID (omega, tol not > 0, rope band empty, blades < 0). */
core_code
core_spectrum_label_peaks(const core_peak_sources *src, core_peak *peaks, size_t n, core_err *err);

#endif
